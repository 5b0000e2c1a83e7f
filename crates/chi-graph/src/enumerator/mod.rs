//! The k-cheapest-classes enumerator: A* over the χ-augmented graph.
//!
//! States are (vertex, class key), the key being the vector of integer crossing counts of the
//! path so far (chi-core's [`ClassKeys`]); edges and weights are the base graph's. The goal is
//! tested when a state is *expanded*, not generated, so with ε = 1 and a consistent heuristic
//! each goal state (goal, c) is expanded at the least cost of class c, and goal states come out
//! in nondecreasing cost: the k cheapest classes, in order. Goal states are expanded further,
//! since the cheapest path of another class may pass through the goal.
//!
//! Weighted A* (f = g + ε h, ε ≥ 1, no re-expansion): every expanded state's g is at most ε
//! times its optimum (Likhachev et al.), so every returned cost is ≤ ε × the optimum of its
//! class; the order is then only approximately by cost.
//!
//! The augmented graph is infinite (a path can wind around a loop any number of times), so the
//! search is always bounded: by k, a cost limit, an expansion limit and a cap on stored states.
//!
//! Storage (the private `state_store` module): class keys are interned to small ids, stored sparsely
//! (their non-zero entries); states live in dense rows per key while keys × vertices stays
//! small, and in a hash table keyed by (key, vertex) once it would not — memory then grows
//! with the states created, whatever the number of components or vertices. A closed state's
//! cost reads −∞, so the common relaxation (a neighbour already closed or as cheap) is one
//! read. An edge that crosses a spanning chain (rare) maps (key, delta) to the next key
//! through a memoised transition.

mod exact_fallback;
mod outcome;
mod relax;

use std::collections::HashSet;

use chi_core::prelude::{ClassKeys, Point};

use crate::edge_keys::EdgeKeys;
use crate::graph::BaseGraph;
use crate::heuristic::CostToGo;
use crate::key_space::KeySpace;
use crate::open_list::OpenList;
use crate::query::{Query, StateStorage};
use crate::reachability::Reach;
use crate::state_store::{CLOSED, DenseRows, Marks, NONE, Probe, SparseStates, State, StateStore};
pub use outcome::{ClassKey, PathClass, ReferenceError, SearchStats, StopReason, reference_key};
use relax::{
    BYTES_PER_OPEN, OtherBytes, ROWS_PER_COMPONENT, Relax, Relaxation, SPARSE_STATE_BOUND, Store,
    dense_budget, priority, state_limit,
};

/// A sparse search first considers rows ([`ClassEnumerator::consider_rows`]) once it holds
/// this many states, or states for half the vertices if fewer (then at twice as many each
/// time): counting the pages its states touch is one pass over them, so looking early
/// costs little, and a search that covers a 7.8 M-cell map under tens of keys spends most
/// of its expansions in rows instead of the table.
const ROWS_CHECK_FIRST: usize = 1 << 16;

/// How many times the sparse table's bytes the rows may take when a search moves to them.
const ROWS_OVER_TABLE: usize = 4;

/// Beyond [`ROWS_SMALL`] bytes, the most bytes a state the paged rows may take when a
/// search moves to them: with the state's record and open-list entry (24 bytes) a stored
/// state of a large search stays under 64.
const ROWS_BYTES_PER_STATE: usize = 36;

/// Rows up to this size (4 MiB) need only fit [`ROWS_OVER_TABLE`].
const ROWS_SMALL: usize = 4 << 20;

/// The sparse table's marks may take at most this fraction (1/4) of its bytes.
const MARKS_OVER_TABLE: usize = 4;

/// Expansions between two looks at the clock when [`crate::query::Limits::max_time`] is set.
pub const TIME_CHECK_EVERY: usize = 1 << 10;

/// Expansions without a goal state after which the search first asks whether the goal can
/// be reached at all ([`crate::reachability`]); it asks again at twice as many while the
/// answer is unknown.
const REACH_CHECK_FIRST: usize = 1 << 16;

/// Bytes a vertex visited by the reachability check holds (its hash-set entry and queue
/// slot, with the set's spare capacity).
const BYTES_PER_REACH_VISIT: usize = 32;

/// Bytes one stored state takes (parent, vertex, key, and its position in the open list).
/// Where it is recorded adds more: in dense rows a cost and a slot per vertex per key seen,
/// in the sparse table a cost and a hash slot per state; [`SearchStats::bytes`] counts both.
pub const BYTES_PER_STATE: usize = std::mem::size_of::<State>() + std::mem::size_of::<u32>();

/// The streaming enumerator: an iterator of [`PathClass`] in nondecreasing cost (ε = 1).
///
/// ```
/// use chi_core::prelude::*;
/// use chi_graph::prelude::*;
/// // A 7 × 7 grid around a blocked centre cell holding a point singularity.
/// let lat = Lattice::<2>::new(Point::<2>::zeros(), Point::<2>::new(7.0, 7.0), [7, 7], Connectivity::Full,
///     |c| (c - Point::<2>::new(3.5, 3.5)).norm() > 0.6);
/// let keys = ClassKeys::new(&[Singularity::point(Point::<2>::new(3.5, 3.5), 1.0).unwrap()], KeyOptions::default()).unwrap();
/// let (s, g) = (lat.locate(&Point::<2>::new(0.5, 3.5)).unwrap(), lat.locate(&Point::<2>::new(6.5, 3.5)).unwrap());
/// let mut memo = EdgeKeys::new(lat.edge_count());
/// let classes: Vec<PathClass> = ClassEnumerator::new(&lat, &keys, &mut memo, s, g, &Query { k: 3, ..Query::default() }).collect();
/// assert_eq!(classes.len(), 3);
/// assert!(classes[0].cost <= classes[1].cost && classes[1].cost <= classes[2].cost);
/// // The two cheapest pass on opposite sides: their keys differ by one winding.
/// assert_eq!((classes[0].class[0] - classes[1].class[0]).abs(), 1);
/// ```
pub struct ClassEnumerator<'a, const D: usize, G: BaseGraph<D>> {
    graph: &'a G,
    keys: &'a ClassKeys<D>,
    memo: &'a mut EdgeKeys,
    query: Query,
    goal: usize,
    h: CostToGo,
    start_vertex: usize,
    /// Φ(goal) − Φ(start) per component: computed when the first class is reported, unless
    /// given ([`ClassEnumerator::with_chi_offset`]).
    chi_offset: Option<Vec<f64>>,
    space: KeySpace,
    /// Whether the start state is in the open list yet: it is put there on the first step,
    /// so that recycled buffers can be handed over first.
    seeded: bool,
    /// Per (key, vertex): the state id and its best g so far (∞ if no state, [`CLOSED`] once
    /// expanded).
    store: Store,
    states: Vec<State>,
    /// The open states by f (to 2⁻³² relative), then larger g, one entry each (an
    /// improvement moves its entry up).
    heap: OpenList,
    stats: SearchStats,
    target: Option<ClassKey>,
    forbidden: HashSet<ClassKey>,
    allowed: Option<HashSet<ClassKey>>,
    pruned_by_cost: bool,
    progress: Option<ProgressFn<'a>>,
    /// States that may be stored before a cap is hit: `max_states`, lowered so that states,
    /// open-list entries and rows stay within `max_bytes` (recomputed when rows grow).
    state_limit: usize,
    /// Under [`StateStorage::Auto`] with the sparse table: the state count at which to
    /// consider moving to dense rows ([`ClassEnumerator::consider_rows`]); 0 never.
    rows_check: usize,
    /// When `max_time` runs out (set on the first step).
    deadline: Option<std::time::Instant>,
    /// What the edge memo has gained during this search, and what the caller holds of its
    /// results (counted against `max_bytes`).
    other: OtherBytes,
    /// The edges out of the state being expanded that may improve a state (a buffer the
    /// relaxation reuses).
    unsettled: Vec<(usize, usize, f64)>,
    /// The expansion count at which to check next whether the goal is reachable
    /// ([`ClassEnumerator::goal_unreachable`]); `usize::MAX` once no check is needed.
    next_reach_check: usize,
    /// The expansion count at which to look next whether to take exact values
    /// ([`ClassEnumerator::wants_exact_values`]); `usize::MAX` once no look is needed.
    next_fallback_check: usize,
}

/// The storage of one enumeration (state table, per-key rows, open list), kept between
/// queries so that the next one reuses its allocations: see
/// [`ClassEnumerator::with_buffers`]. Holds the capacity of the largest search so far.
#[derive(Debug, Default)]
pub struct SearchBuffers {
    rows: DenseRows,
    states: Vec<State>,
    heap: OpenList,
}

impl SearchBuffers {
    /// Bytes of capacity held.
    #[must_use]
    pub fn capacity_bytes(&self) -> usize {
        self.rows.capacity_bytes()
            + self.states.capacity() * std::mem::size_of::<State>()
            + self.heap.capacity_bytes()
    }
}

/// A progress callback.
type ProgressFn<'a> = Box<dyn FnMut(&SearchStats) + 'a>;

/// Expansions between two progress reports.
pub const PROGRESS_EVERY: usize = 1 << 16;

impl<'a, const D: usize, G: BaseGraph<D>> ClassEnumerator<'a, D, G> {
    /// Starts an enumeration from `start` to `goal`. `memo` holds edge deltas across queries
    /// on the same graph and singularities.
    pub fn new(
        graph: &'a G,
        keys: &'a ClassKeys<D>,
        memo: &'a mut EdgeKeys,
        start: usize,
        goal: usize,
        query: &Query,
    ) -> Self {
        let h = CostToGo::for_query(graph, start, goal, query.heuristic);
        Self::with_heuristic(graph, keys, memo, start, goal, query, h)
    }

    /// Like [`ClassEnumerator::new`] with the heuristic given: h(v) must be a consistent
    /// lower bound on the cost from v to `goal` (e.g. [`CostToGo::new`] for this goal, kept
    /// across queries).
    ///
    /// # Panics
    /// If `h` is a table without one entry per vertex.
    pub fn with_heuristic(
        graph: &'a G,
        keys: &'a ClassKeys<D>,
        memo: &'a mut EdgeKeys,
        start: usize,
        goal: usize,
        query: &Query,
        h: CostToGo,
    ) -> Self {
        if let CostToGo::Table(t) = &h {
            assert_eq!(
                t.len(),
                graph.vertex_count(),
                "one heuristic value per vertex"
            );
        }
        let other = OtherBytes::new(memo);
        Self {
            graph,
            keys,
            memo,
            query: query.clone(),
            goal,
            h,
            start_vertex: start,
            chi_offset: None,
            space: KeySpace::new(),
            seeded: false,
            store: Store::default(),
            states: Vec::new(),
            heap: OpenList::default(),
            stats: SearchStats {
                expansions: 0,
                states: 0,
                keys: 0,
                goal_states: 0,
                returned: 0,
                blocked_edges: 0,
                bytes: 0,
                key_bytes: 0,
                memo_bytes: 0,
                heuristic_bytes: 0,
                stop: None,
            },
            target: query.filters.target.clone(),
            forbidden: query.filters.forbidden.iter().cloned().collect(),
            allowed: query
                .filters
                .allowed
                .as_ref()
                .map(|a| a.iter().cloned().collect()),
            pruned_by_cost: false,
            progress: None,
            state_limit: 0,
            rows_check: 0,
            deadline: None,
            other,
            unsettled: Vec::new(),
            next_reach_check: REACH_CHECK_FIRST,
            next_fallback_check: exact_fallback::EXACT_FALLBACK_AT,
        }
    }

    /// Hands over the storage of an earlier enumeration ([`ClassEnumerator::into_buffers`]):
    /// repeated queries then reuse its allocations instead of faulting in fresh pages and
    /// regrowing rows. Call before the first [`Iterator::next`]; later it only drops
    /// `buffers`.
    #[must_use]
    pub fn with_buffers(mut self, buffers: SearchBuffers) -> Self {
        if !self.seeded {
            let SearchBuffers {
                mut rows,
                mut states,
                mut heap,
            } = buffers;
            rows.reset(0, true);
            states.clear();
            heap.clear();
            self.store = Store::Dense(rows);
            (self.states, self.heap) = (states, heap);
        }
        self
    }

    /// Gives Φ(goal) − Φ(start) per component (the real part of every returned χ beyond its
    /// integer key), e.g. from a cache: the enumerator then evaluates no potentials, which in
    /// D ≥ 4 cost quadratures.
    ///
    /// # Panics
    /// If `offset` does not have one entry per singularity component.
    #[must_use]
    pub fn with_chi_offset(mut self, offset: Vec<f64>) -> Self {
        assert_eq!(offset.len(), self.keys.len(), "one offset per component");
        self.chi_offset = Some(offset);
        self
    }

    /// Φ(goal) − Φ(start), computed on first use.
    fn chi_offset(&mut self) -> &[f64] {
        let (graph, keys, s, g) = (self.graph, self.keys, self.start_vertex, self.goal);
        self.chi_offset.get_or_insert_with(|| {
            let (ps, pg) = (
                keys.potential(&graph.position(s)),
                keys.potential(&graph.position(g)),
            );
            ps.iter().zip(&pg).map(|(a, b)| b.value - a.value).collect()
        })
    }

    /// Ends the enumeration and returns its storage for the next one
    /// ([`ClassEnumerator::with_buffers`]).
    #[must_use]
    pub fn into_buffers(self) -> SearchBuffers {
        SearchBuffers {
            // Rows adopted from the sparse table may be a quarter of `max_bytes`: not kept.
            rows: match self.store {
                Store::Dense(rows) if rows.budget.is_none() => rows,
                Store::Dense(_) | Store::Sparse(_) => DenseRows::default(),
            },
            states: self.states,
            heap: self.heap,
        }
    }

    /// Puts the start state in the open list (once).
    fn seed(&mut self) {
        if self.seeded {
            return;
        }
        self.seeded = true;
        let start = self.start_vertex;
        // A limit past what the clock can represent is no limit (adding it would panic).
        self.deadline = self
            .query
            .limits
            .max_time
            .and_then(|t| std::time::Instant::now().checked_add(t));
        // Dense rows while those of the keys expected fit the budget (one row, if the
        // storage is forced dense); the sparse table from the start otherwise.
        let nv = self.graph.vertex_count();
        let budget = dense_budget(&self.query);
        let expected = match self.query.storage {
            StateStorage::Auto => self.keys.len().saturating_mul(ROWS_PER_COMPONENT) + 1,
            StateStorage::Dense | StateStorage::Sparse => 1,
        };
        let dense = match std::mem::take(&mut self.store) {
            Store::Dense(mut rows) => {
                rows.reset(nv, true);
                (rows.fits(expected, budget) && rows.grow(1, budget)).then_some(rows)
            }
            Store::Sparse(_) => None,
        };
        self.store = dense.map_or_else(|| Store::Sparse(SparseStates::default()), Store::Dense);
        // The lazy heuristic's growth from here on is counted as the relaxations ask it.
        self.other.heuristic = self.h.bytes();
        self.state_limit = self.limit();
        if self.is_sparse() && self.query.storage == StateStorage::Auto {
            self.rows_check = (nv / 2).clamp(1, ROWS_CHECK_FIRST);
        }
        if self.state_limit == 0 {
            self.stats.stop = Some(StopReason::MemoryCap);
            return;
        }
        let h = self.h.at(self.graph, start);
        if h.is_finite() && h <= self.query.limits.max_cost {
            let s = self.new_state(start, 0, 0.0, NONE);
            self.push(s, 0.0, h);
        }
    }

    /// Restricts the enumeration to the class of `path` (points from near the start to near
    /// the goal, e.g. the rest of the path a robot is following): replanning that keeps the
    /// side the robot was on.
    ///
    /// The reference need not begin or end at a vertex: a robot's path starts at its pose.
    /// Its class is that of the closed-up path *start vertex → `path` → goal vertex*, the
    /// two joins being straight segments from the start vertex's position to `path[0]` and
    /// from the last point to the goal vertex's position. (Without the joins, a reference
    /// starting beside the start cell's centre could have a key that no lattice path from
    /// that centre has, one crossing of a spanning chain apart.)
    ///
    /// # Errors
    /// [`ReferenceError`]: an empty reference, or a join or the reference itself meeting a
    /// singularity (χ is undefined there, so no class can be named).
    pub fn same_class_as(mut self, path: &[Point<D>]) -> Result<Self, ReferenceError> {
        self.target = Some(reference_key(
            self.keys,
            &self.graph.position(self.start_vertex),
            path,
            &self.graph.position(self.goal),
        )?);
        Ok(self)
    }

    /// Calls `f` with the statistics every [`PROGRESS_EVERY`] expansions (for a progress
    /// display on long searches).
    #[must_use]
    pub fn on_progress(mut self, f: impl FnMut(&SearchStats) + 'a) -> Self {
        self.progress = Some(Box::new(f));
        self
    }

    /// The statistics so far.
    #[must_use]
    pub fn stats(&self) -> SearchStats {
        let mut s = self.stats;
        s.states = self.states.len();
        s.keys = self.space.len();
        s.blocked_edges = self.memo.blocked_edges();
        s.bytes = self.states.len() * BYTES_PER_STATE
            + self.store.bytes()
            + self.space.bytes()
            + self.heap.len() * BYTES_PER_OPEN;
        s.key_bytes = self.space.bytes();
        s.memo_bytes = self.other.bytes();
        s.heuristic_bytes = self.other.heuristic;
        s
    }

    /// Counts `bytes` held by the caller (e.g. the paths of the classes returned so far)
    /// against `max_bytes` from now on, in place of any count given before: the search then
    /// stops at `memory_cap` before it and they together pass the cap.
    pub fn hold_outside(&mut self, bytes: usize) {
        self.other.outside = bytes;
        if self.seeded {
            self.state_limit = self.limit();
        }
    }

    /// Whether the states live in the sparse table (rather than dense rows per key).
    #[must_use]
    pub fn is_sparse(&self) -> bool {
        matches!(self.store, Store::Sparse(_))
    }

    /// The state limit for the store in use (see `state_limit`).
    fn limit(&self) -> usize {
        let fixed = self.space.bytes() + self.other.counted();
        match &self.store {
            Store::Dense(rows) => state_limit(fixed + rows.bytes(), 0, &self.query),
            Store::Sparse(sp) => {
                state_limit(fixed + sp.marks_bytes(), SPARSE_STATE_BOUND, &self.query)
            }
        }
    }

    /// Moves the states from the dense rows to the sparse table (once the rows outgrow their
    /// budget).
    fn go_sparse(&mut self) {
        if let Store::Dense(rows) = &self.store {
            // Rows adopted mid-search that outgrow a quarter of `max_bytes` are not tried again.
            if rows.budget.is_none() && self.query.storage == StateStorage::Auto {
                let nv = self.graph.vertex_count();
                self.rows_check = (2 * self.states.len()).max((nv / 2).min(ROWS_CHECK_FIRST));
            }
            let sparse = SparseStates::from_dense(rows, &self.states);
            self.store = Store::Sparse(sparse);
        }
        self.state_limit = self.limit();
    }

    /// A sparse search that has come to hold many states moves them to rows when those take
    /// at most [`ROWS_OVER_TABLE`] times the table's bytes, beyond [`ROWS_SMALL`] at most
    /// [`ROWS_BYTES_PER_STATE`] bytes a state, fit a quarter of `max_bytes` and leave room
    /// for at least as many states: whole rows if they pass (a probe is one array read),
    /// else rows in pages where its states are (three reads), instead of a hash lookup. On the
    /// Warframe map Simple (1.45 M cells, 1 hole) k = 10 stores 10 M states under 10 keys;
    /// all in rows it ran in 13.7 s, all in the table 34.5 s. A search that stays in the
    /// table starts keeping its [`Marks`](crate::state_store::Marks) once they take at most
    /// a [`MARKS_OVER_TABLE`]th of the table's bytes. Otherwise it looks again at twice as
    /// many states.
    fn consider_rows(&mut self) {
        let Store::Sparse(sparse) = &mut self.store else {
            self.rows_check = 0;
            return;
        };
        let (nv, keys) = (self.graph.vertex_count(), self.space.len());
        let budget = self.query.limits.max_bytes / 4;
        // Whole rows if they pass (a probe is then one read), else pages where the states
        // are (see `DenseRows::reset`).
        let mut paged = DenseRows::default();
        paged.reset(nv, false);
        let whole = DenseRows::whole_bytes(nv, keys);
        let passes = |bytes: usize| {
            bytes <= budget
                && bytes <= ROWS_OVER_TABLE.saturating_mul(sparse.bytes())
                && (bytes <= ROWS_SMALL
                    || bytes <= ROWS_BYTES_PER_STATE.saturating_mul(self.states.len()))
                && state_limit(
                    self.space.bytes() + self.other.counted() + bytes,
                    0,
                    &self.query,
                ) >= self.state_limit
        };
        // The pages are counted (a sort of the states' (key, page) ids) only if rows with a
        // page a key would pass: with many keys their page tables alone do not, and that
        // least figure stands for them below.
        let least = paged.bytes_with(keys, (keys, keys));
        let pages = if passes(least) {
            paged.bytes_with(keys, paged.pages_of(&self.states))
        } else {
            least
        };
        let choice = if passes(whole) {
            Some(true)
        } else if passes(pages) {
            Some(false)
        } else {
            None
        };
        if let Some(whole) = choice {
            let rows = DenseRows::from_sparse(sparse, &self.states, keys, (nv, whole), budget);
            self.store = Store::Dense(rows);
            self.state_limit = self.limit();
            self.rows_check = 0;
            return;
        }
        let bytes = pages;
        let marks_fit = |bytes: usize| bytes.saturating_mul(MARKS_OVER_TABLE) <= sparse.bytes();
        if !sparse.has_marks()
            && marks_fit(Marks::bytes_with(nv, keys, keys))
            && marks_fit(Marks::bytes_for(nv, keys, &self.states))
        {
            sparse.start_marks(nv, &self.states);
        }
        let marks = sparse.has_marks();
        self.state_limit = self.limit();
        // Keys are never dropped: rows over the budget will not fit later either.
        self.rows_check = if bytes > budget && marks {
            0
        } else {
            self.states.len().saturating_mul(2)
        };
    }

    fn new_state(&mut self, v: usize, key: u32, g: f64, parent: u32) -> u32 {
        let id = u32::try_from(self.states.len()).unwrap_or(NONE);
        self.states.push(State {
            parent,
            vertex: u32::try_from(v).unwrap_or(NONE),
            key,
        });
        match &mut self.store {
            Store::Dense(rows) => rows.insert(key, v, id, g, &self.states),
            Store::Sparse(sp) => sp.insert(key, v, id, g, &self.states),
        }
        id
    }

    #[inline]
    fn push(&mut self, s: u32, g: f64, h: f64) {
        let f = g + self.query.epsilon * h;
        debug_assert!(f >= 0.0, "priorities need f ≥ 0");
        self.heap.push_or_decrease(priority(f, g), s);
    }

    fn admitted(&self, class: &ClassKey, chi: &[f64]) -> bool {
        if self.target.as_ref().is_some_and(|t| t != class) {
            return false;
        }
        if self.forbidden.contains(class) {
            return false;
        }
        if self.allowed.as_ref().is_some_and(|a| !a.contains(class)) {
            return false;
        }
        if let Some(b) = &self.query.filters.max_abs_chi
            && chi.iter().zip(b).any(|(x, lim)| x.abs() > *lim)
        {
            return false;
        }
        true
    }

    fn path(&self, mut s: u32) -> Vec<usize> {
        let mut out = Vec::new();
        while s != NONE {
            let st = &self.states[s as usize];
            out.push(st.vertex as usize);
            s = st.parent;
        }
        out.reverse();
        out
    }

    /// Relaxes every edge out of state `s` = (v, key) at cost g, in the store in use. When
    /// dense rows would outgrow their budget the states move to the sparse table and the
    /// relaxation runs again (the edges already relaxed find nothing to improve).
    fn relax_all(&mut self, s: u32, v: usize, key: u32, g: f64) -> Result<(), StopReason> {
        loop {
            // The fields borrowed apart, so that the loop keeps them in registers.
            let Self {
                graph,
                keys,
                memo,
                query,
                h,
                space,
                store,
                states,
                heap,
                pruned_by_cost,
                state_limit,
                other,
                unsettled,
                ..
            } = self;
            let search = Relaxation {
                graph: *graph,
                keys,
                memo,
                query,
                h,
                space,
                states,
                heap,
                pruned_by_cost,
                state_limit,
                other,
                unsettled,
            };
            let r = match store {
                Store::Dense(rows) => search.relax(rows, s, v, key, g),
                Store::Sparse(sp) => search.relax(sp, s, v, key, g),
            };
            match r {
                Err(Relax::RowsFull) => self.go_sparse(),
                Err(Relax::Stop(stop)) => return Err(stop),
                Ok(()) => return Ok(()),
            }
        }
    }

    /// Whether the goal is known to be unreachable from the start over the graph's edges,
    /// asked after [`REACH_CHECK_FIRST`] expansions and then at twice as many while the
    /// answer is unknown, each time within as many vertices as the search has expanded (and
    /// the bytes `max_bytes` leaves): so the check costs at most about what the search has
    /// done. Only under the octile distance, which would flood the start's component in
    /// every class first: under exact values (a table or the lazy search) an unreachable
    /// start has h = ∞ and the search ends before it asks, and the zero and Euclidean
    /// tables, asked for by name, are searched as asked.
    fn goal_unreachable(&mut self) -> bool {
        // Exact values (a table or the lazy search) have said ∞ already where the goal is
        // out of reach; asking would only build a directed graph's predecessor index.
        if self.stats.goal_states > 0 || !matches!(self.h, CostToGo::Octile { .. }) {
            self.next_reach_check = usize::MAX;
            return false;
        }
        let left = self
            .query
            .limits
            .max_bytes
            .saturating_sub(self.stats().bytes + self.other.counted());
        let budget = self.stats.expansions.min(left / BYTES_PER_REACH_VISIT);
        match crate::reachability::connected(self.graph, self.start_vertex, self.goal, budget) {
            Reach::Apart => true,
            Reach::Connected => {
                self.next_reach_check = usize::MAX;
                false
            }
            Reach::Unknown => {
                self.next_reach_check = self.next_reach_check.saturating_mul(2);
                false
            }
        }
    }

    /// Whether the reference class is one the other filters refuse (forbidden, outside
    /// `allowed`, over max_abs_chi): then nothing is admitted, which the search says at
    /// once rather than search every class up to the expansion limit (a fuzz case spent
    /// 10 M expansions, 15 s, on a 10 × 10 grid).
    fn target_refused(&mut self) -> bool {
        let Some(t) = self.target.clone() else {
            return false;
        };
        let chi: Vec<f64> = t
            .iter()
            .zip(self.chi_offset())
            .map(|(k, o)| *k as f64 + o)
            .collect();
        !self.admitted(&t, &chi)
    }

    /// Expands states until the next admitted goal state; `None` when stopped.
    fn step(&mut self) -> Option<PathClass> {
        if self.stats.stop.is_some() {
            return None;
        }
        self.seed();
        if self.stats.stop.is_some() {
            return None;
        }
        if self.stats.returned >= self.query.k {
            self.stats.stop = Some(StopReason::FoundK);
            return None;
        }
        if self.target_refused() {
            self.stats.stop = Some(StopReason::Exhausted);
            return None;
        }
        while let Some(s) = self.heap.pop() {
            let si = s as usize;
            let st = self.states[si];
            let (v, key) = (st.vertex as usize, st.key);
            if self.stats.expansions >= self.query.limits.max_expansions {
                self.stats.stop = Some(StopReason::MaxExpansions);
                return None;
            }
            if self.stats.expansions.is_multiple_of(TIME_CHECK_EVERY)
                && self
                    .deadline
                    .is_some_and(|d| std::time::Instant::now() >= d)
            {
                self.stats.stop = Some(StopReason::TimeLimit);
                return None;
            }
            // Its cost, and the state closed: in rows through the one probe.
            let g = match &mut self.store {
                Store::Dense(rows) => {
                    let at = rows.probe(key, v, &self.states);
                    rows.improve_at(at, s, CLOSED);
                    at.cost()
                }
                Store::Sparse(sp) => {
                    let g = sp.costs[si];
                    sp.close(s, &self.states);
                    g
                }
            };
            debug_assert!(g != CLOSED, "the open list holds one entry per open state");
            self.stats.expansions += 1;
            if self.stats.expansions.is_multiple_of(PROGRESS_EVERY)
                && let Some(mut f) = self.progress.take()
            {
                f(&self.stats());
                self.progress = Some(f);
            }
            if let Err(stop) = self.relax_all(s, v, key, g) {
                self.stats.stop = Some(stop);
                return None;
            }
            if self.stats.expansions == self.next_reach_check && self.goal_unreachable() {
                self.stats.stop = Some(StopReason::Exhausted);
                return None;
            }
            if self.stats.expansions == self.next_fallback_check && self.wants_exact_values() {
                self.take_exact_values();
            }
            if self.rows_check != 0 && self.states.len() >= self.rows_check {
                self.consider_rows();
            }
            if v == self.goal {
                self.stats.goal_states += 1;
                let class: ClassKey = self.space.dense(key, self.keys.len(), &*self.memo);
                let chi: Vec<f64> = class
                    .iter()
                    .zip(self.chi_offset())
                    .map(|(k, o)| *k as f64 + o)
                    .collect();
                if self.admitted(&class, &chi) {
                    self.stats.returned += 1;
                    if self.target.is_some() {
                        // The only admitted class has been found.
                        self.stats.stop = Some(StopReason::FoundK);
                    } else if self.keys.is_empty() && self.stats.returned < self.query.k {
                        // No class keys: every path is in the one class just found, and
                        // searching on for more would flood the free space.
                        self.stats.stop = Some(StopReason::Exhausted);
                    }
                    return Some(PathClass {
                        cost: g,
                        chi,
                        class,
                        vertices: self.path(s),
                    });
                }
            }
        }
        self.stats.stop = Some(if self.pruned_by_cost {
            StopReason::MaxCost
        } else {
            StopReason::Exhausted
        });
        None
    }
}

impl<const D: usize, G: BaseGraph<D>> Iterator for ClassEnumerator<'_, D, G> {
    type Item = PathClass;
    fn next(&mut self) -> Option<PathClass> {
        self.step()
    }
}
