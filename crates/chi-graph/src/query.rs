//! What a search looks for and when it stops: [`Query`], split into its [`Limits`] (cost,
//! expansions, states, bytes, time) and its [`ClassFilters`] (which classes may be
//! returned), with the search's own knobs (k, ε, heuristic, state storage).

use crate::enumerator::ClassKey;
use crate::heuristic::Heuristic;

/// What to look for and when to stop.
///
/// ```
/// use chi_graph::prelude::*;
/// // The five cheapest classes costing at most 40, none winding around anything twice.
/// let q = Query {
///     k: 5,
///     limits: Limits { max_cost: 40.0, ..Limits::default() },
///     filters: ClassFilters { max_abs_chi: Some(vec![1.5, 1.5]), ..ClassFilters::default() },
///     ..Query::default()
/// };
/// assert!(q.filters.is_active() && q.epsilon == 1.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Query {
    /// Number of classes to return.
    pub k: usize,
    /// Heuristic inflation ε ≥ 1 (1 = exact order).
    pub epsilon: f64,
    /// Which lower bound to use.
    pub heuristic: Heuristic,
    /// Where the search keeps its states (default [`StateStorage::Auto`]). Results do not
    /// depend on it; `tests/integration/state_storage.rs` checks that on every shipped scene.
    pub storage: StateStorage,
    /// When the search stops short of k classes.
    pub limits: Limits,
    /// Which classes may be returned.
    pub filters: ClassFilters,
}

impl Default for Query {
    fn default() -> Self {
        Self {
            k: 10,
            epsilon: 1.0,
            heuristic: Heuristic::Auto,
            storage: StateStorage::Auto,
            limits: Limits::default(),
            filters: ClassFilters::default(),
        }
    }
}

/// When a search stops short of k classes (its [`SearchStats::stop`](crate::enumerator::SearchStats::stop) says which limit).
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// Paths costing more than this are not explored.
    pub max_cost: f64,
    /// Stop after this many expansions.
    pub max_expansions: usize,
    /// Stop before storing more states than this (each state costs [`BYTES_PER_STATE`](crate::enumerator::BYTES_PER_STATE)
    /// bytes plus its open-list entry).
    pub max_states: usize,
    /// Stop before the search holds more bytes than this: states, open-list entries and
    /// the per-key rows together (the total [`SearchStats::bytes`](crate::enumerator::SearchStats::bytes) reports), with the
    /// edge deltas the memo gains on the way ([`SearchStats::memo_bytes`](crate::enumerator::SearchStats::memo_bytes)) and the
    /// heuristic's table or lazy search ([`SearchStats::heuristic_bytes`](crate::enumerator::SearchStats::heuristic_bytes)). Default 4 GiB.
    pub max_bytes: usize,
    /// Stop once this much wall-clock time has passed since the search started (its first
    /// `next`; the clock is read every [`TIME_CHECK_EVERY`](crate::enumerator::TIME_CHECK_EVERY) expansions). Default: no limit.
    pub max_time: Option<std::time::Duration>,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_cost: f64::INFINITY,
            max_expansions: 10_000_000,
            max_states: 20_000_000,
            max_bytes: DEFAULT_MAX_BYTES,
            max_time: None,
        }
    }
}

/// Which classes a search may return (all by default).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ClassFilters {
    /// Return only this class.
    pub target: Option<ClassKey>,
    /// Return only classes in this set.
    pub allowed: Option<Vec<ClassKey>>,
    /// Never return these classes.
    pub forbidden: Vec<ClassKey>,
    /// Per component, the largest admitted |χ_i| of a returned path (e.g. 1.5: "never loop
    /// around anything twice"). Applied to the real χ, which does not depend on the spanning
    /// chains.
    pub max_abs_chi: Option<Vec<f64>>,
}

impl ClassFilters {
    /// Whether any filter is set (a search that finds nothing then says so differently).
    #[must_use]
    pub fn is_active(&self) -> bool {
        self.target.is_some()
            || self.allowed.is_some()
            || !self.forbidden.is_empty()
            || self.max_abs_chi.is_some()
    }
}

/// Where a search keeps its states: dense rows (a slot and a cost per vertex, one row per
/// class key: fastest while few keys exist) or a hash table keyed by (key, vertex) whose
/// size follows the states created.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StateStorage {
    /// Dense rows while they fit [`DENSE_BUDGET`](crate::DENSE_BUDGET) (and a quarter of `max_bytes`), then the
    /// table; the table from the start if the rows of 4 keys per singularity component (and
    /// one) would not fit. A search in the table that comes to hold states for half the
    /// vertices moves to rows once those of the keys met so far take at most four times the
    /// table's bytes and fit a quarter of `max_bytes` (and back to the table, for good, if
    /// new keys outgrow that).
    #[default]
    Auto,
    /// Dense rows while they fit a quarter of `max_bytes`, then the table.
    Dense,
    /// The table from the start.
    Sparse,
}

/// The default [`Limits::max_bytes`]: 4 GiB.
pub const DEFAULT_MAX_BYTES: usize = 4 << 30;
