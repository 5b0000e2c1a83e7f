//! What an enumeration returns: the classes, the statistics and why it stopped; and the key
//! of a reference path.

use chi_core::prelude::{ClassKeys, Point};

/// A class key: signed crossing counts, one per singularity component.
pub type ClassKey = Vec<i64>;

/// Why a reference path given to [`ClassEnumerator::same_class_as`](super::ClassEnumerator::same_class_as) names no class.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReferenceError {
    /// The reference has no points.
    #[error("the reference path has no points")]
    Empty,
    /// The straight join from the start vertex to the reference's first point meets a
    /// singularity.
    #[error(
        "the straight join from the start cell's centre to the reference's first point meets a skeleton ({0}); begin the reference nearer the start"
    )]
    StartJoin(chi_core::prelude::ChiError),
    /// A segment of the reference itself meets a singularity.
    #[error("{0}")]
    Path(chi_core::prelude::ChiError),
    /// The straight join from the reference's last point to the goal vertex meets a
    /// singularity.
    #[error(
        "the straight join from the reference's last point to the goal cell's centre meets a skeleton ({0}); end the reference nearer the goal"
    )]
    GoalJoin(chi_core::prelude::ChiError),
}

/// The class key of `path` closed up by straight joins from `start` and to `goal` (see
/// [`ClassEnumerator::same_class_as`](super::ClassEnumerator::same_class_as)).
///
/// # Errors
/// As [`ClassEnumerator::same_class_as`](super::ClassEnumerator::same_class_as).
pub fn reference_key<const D: usize>(
    keys: &ClassKeys<D>,
    start: &Point<D>,
    path: &[Point<D>],
    goal: &Point<D>,
) -> Result<ClassKey, ReferenceError> {
    let (Some(first), Some(last)) = (path.first(), path.last()) else {
        return Err(ReferenceError::Empty);
    };
    let mut key = keys.path_key(path).map_err(ReferenceError::Path)?;
    for (seg, wrap) in [
        (
            keys.path_key(&[*start, *first]),
            ReferenceError::StartJoin as fn(_) -> _,
        ),
        (keys.path_key(&[*last, *goal]), ReferenceError::GoalJoin),
    ] {
        for (k, d) in key.iter_mut().zip(seg.map_err(wrap)?) {
            *k += d;
        }
    }
    Ok(key)
}

/// One returned class.
#[derive(Debug, Clone, PartialEq)]
pub struct PathClass {
    /// The cost of the path (sum of edge weights).
    pub cost: f64,
    /// χ of the path, per component (Φ(goal) − Φ(start) + key).
    pub chi: Vec<f64>,
    /// The integer class key.
    pub class: ClassKey,
    /// The vertices from start to goal.
    pub vertices: Vec<usize>,
}

/// Why the enumeration ended ([`SearchStats::stop`] is `None` while it runs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// k classes were returned.
    FoundK,
    /// No more classes exist: every reachable state was expanded, or there are no class
    /// keys (no singularities) and the one class has been returned; or the filters admit
    /// none (`same_class_as` names a class that `forbidden`, `allowed` or `max_abs_chi`
    /// refuses).
    Exhausted,
    /// Every state within the cost limit was expanded; more classes may exist beyond it.
    MaxCost,
    /// The expansion limit was reached.
    MaxExpansions,
    /// The state cap or the byte cap was reached.
    MemoryCap,
    /// The wall-clock limit was reached.
    TimeLimit,
}

impl StopReason {
    /// The reason's name in output: `found_k`, `exhausted`, `max_cost`, `max_expansions`,
    /// `memory_cap` or `time_limit`.
    #[must_use]
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::FoundK => "found_k",
            Self::Exhausted => "exhausted",
            Self::MaxCost => "max_cost",
            Self::MaxExpansions => "max_expansions",
            Self::MemoryCap => "memory_cap",
            Self::TimeLimit => "time_limit",
        }
    }
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Search statistics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SearchStats {
    /// States expanded.
    pub expansions: usize,
    /// States created.
    pub states: usize,
    /// Distinct class keys seen anywhere.
    pub keys: usize,
    /// Goal states expanded (classes reaching the goal, admitted or not).
    pub goal_states: usize,
    /// Classes returned.
    pub returned: usize,
    /// Edges skipped because they touch a singularity.
    pub blocked_edges: usize,
    /// Bytes held by states, state slots, the heap and the class keys (approximately).
    pub bytes: usize,
    /// The part of `bytes` the class keys take (per key its fingerprint, origin and table
    /// slot, and the bounded transition caches): `bytes − key_bytes` is what the states
    /// themselves take, a bounded number of bytes each whatever the number of components.
    pub key_bytes: usize,
    /// Bytes the edge memo gained during this search: the deltas of the edges it met for
    /// the first time (kept for later queries).
    pub memo_bytes: usize,
    /// Bytes the heuristic holds: its table, or the lazy search's distances and open list
    /// as they grow (kept for later queries to the same goal). `max_bytes` caps
    /// `bytes + memo_bytes + heuristic_bytes`.
    pub heuristic_bytes: usize,
    /// Why it stopped; `None` while it runs.
    pub stop: Option<StopReason>,
}
