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
//! Storage is dense: class keys are interned to small ids, and each key id owns a row of best
//! costs and a row of state slots indexed by vertex. A closed state's cost reads −∞, so the
//! common relaxation (a neighbour already closed or as cheap) is one array read next to the
//! neighbours' entries. An edge that crosses a spanning chain (rare) maps (key, delta) to the
//! next key through a small transition table.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap, HashSet};

use chi_core::prelude::{ClassKeys, Point};

use crate::edge_keys::{Delta, EdgeKeys};
use crate::graph::BaseGraph;
use crate::heuristic::{Heuristic, heuristic_table};

/// A class key: signed crossing counts, one per singularity component.
pub type ClassKey = Vec<i64>;

/// What to look for and when to stop.
#[derive(Debug, Clone, PartialEq)]
pub struct Query {
    /// Number of classes to return.
    pub k: usize,
    /// Heuristic inflation ε ≥ 1 (1 = exact order).
    pub epsilon: f64,
    /// Paths costing more than this are not explored.
    pub max_cost: f64,
    /// Stop after this many expansions.
    pub max_expansions: usize,
    /// Stop before storing more states than this (the memory cap; each state costs
    /// [`BYTES_PER_STATE`] bytes plus its heap entries).
    pub max_states: usize,
    /// Which lower bound to use.
    pub heuristic: Heuristic,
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

impl Default for Query {
    fn default() -> Self {
        Self {
            k: 10,
            epsilon: 1.0,
            max_cost: f64::INFINITY,
            max_expansions: 10_000_000,
            max_states: 20_000_000,
            heuristic: Heuristic::Exact,
            target: None,
            allowed: None,
            forbidden: Vec::new(),
            max_abs_chi: None,
        }
    }
}

/// Bytes one stored state takes (parent, vertex, key). Each class key seen also holds a cost
/// and a state slot per base vertex (12 bytes × vertices), counted in [`SearchStats::bytes`].
pub const BYTES_PER_STATE: usize = std::mem::size_of::<State>();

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

/// Why the enumeration ended (or has not yet).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// Still running.
    Running,
    /// k classes were returned.
    FoundK,
    /// Every reachable state was expanded: no more classes exist.
    Exhausted,
    /// Every state within the cost limit was expanded; more classes may exist beyond it.
    MaxCost,
    /// The expansion limit was reached.
    MaxExpansions,
    /// The state cap was reached.
    MemoryCap,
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
    /// Bytes held by states, state slots and the heap (approximately).
    pub bytes: usize,
    /// Why it stopped.
    pub stop: StopReason,
}

const NONE: u32 = u32::MAX;

/// One search state (vertex, class key) with its best cost so far.
#[derive(Debug, Clone, Copy)]
struct State {
    parent: u32,
    vertex: u32,
    key: u32,
}

/// Class keys interned to dense ids, with the memoised "key + edge delta" transitions.
#[derive(Debug, Default)]
struct KeySpace {
    table: Vec<Box<[i32]>>,
    ids: HashMap<Box<[i32]>, u32>,
    transitions: HashMap<(u32, u32), u32>,
}

impl KeySpace {
    fn intern(&mut self, k: Box<[i32]>) -> u32 {
        if let Some(&id) = self.ids.get(&k) {
            return id;
        }
        let id = u32::try_from(self.table.len()).unwrap_or(NONE);
        self.table.push(k.clone());
        self.ids.insert(k, id);
        id
    }

    /// The key reached from `key` over an edge whose delta is pool entry `slot`.
    #[cold]
    fn next(&mut self, key: u32, slot: u32, crossings: &[chi_core::prelude::Crossing]) -> u32 {
        if let Some(&k) = self.transitions.get(&(key, slot)) {
            return k;
        }
        let mut k = self.table[key as usize].clone();
        for c in crossings {
            k[c.component] += c.delta;
        }
        let id = self.intern(k);
        self.transitions.insert((key, slot), id);
        id
    }
}

/// Gives every interned key its row of state slots and costs.
fn grow(slots: &mut Vec<u32>, costs: &mut Vec<f64>, space: &KeySpace, nv: usize) {
    let n = space.table.len() * nv;
    if slots.len() < n {
        slots.resize(n, NONE);
        costs.resize(n, f64::INFINITY);
    }
}

/// The g value of a closed state in the per-key cost arrays: no relaxation can beat it.
const CLOSED: f64 = f64::NEG_INFINITY;

/// The heap entry for a state: see [`ClassEnumerator`]'s `heap` field.
fn pack(f: f64, g: f64, s: u32) -> u128 {
    (u128::from(f.to_bits()) << 64)
        | (u128::from(!(g.to_bits() >> 32) & 0xffff_ffff) << 32)
        | u128::from(s)
}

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
    h: std::sync::Arc<[f64]>,
    chi_offset: Vec<f64>,
    space: KeySpace,
    /// Per key id, per vertex (index key · V + v): the state id (or `NONE`).
    slots: Vec<u32>,
    /// Per key id, per vertex (same index): the best g so far (∞ if no state, [`CLOSED`] once expanded), so
    /// that the common relaxation — a neighbour already as cheap or closed — reads one value
    /// next to its neighbours'.
    costs: Vec<f64>,
    states: Vec<State>,
    /// Open list of packed entries: f's IEEE bits (f ≥ 0, where bits order like values), then
    /// the complement of g's upper 32 bits (ties in f go to the larger g, i.e. deeper states),
    /// then the state id. One u128 compare per comparison, 16 bytes per entry. (A radix heap
    /// for the monotone ε = 1 case measured 7% slower here: the heap holds a few thousand
    /// entries, and redistributing 96-bit keys costs more than the sifts it saves.)
    heap: BinaryHeap<Reverse<u128>>,
    stats: SearchStats,
    target: Option<ClassKey>,
    forbidden: HashSet<ClassKey>,
    allowed: Option<HashSet<ClassKey>>,
    pruned_by_cost: bool,
    progress: Option<ProgressFn<'a>>,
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
        let h: std::sync::Arc<[f64]> = heuristic_table(graph, goal, query.heuristic).into();
        Self::with_heuristic(graph, keys, memo, start, goal, query, h)
    }

    /// Like [`ClassEnumerator::new`] with the heuristic table given: `h[v]` must be a
    /// consistent lower bound on the cost from v to `goal` (e.g.
    /// [`crate::heuristic::heuristic_table`] for this goal, kept across queries).
    ///
    /// # Panics
    /// If `h` does not have one entry per vertex.
    pub fn with_heuristic(
        graph: &'a G,
        keys: &'a ClassKeys<D>,
        memo: &'a mut EdgeKeys,
        start: usize,
        goal: usize,
        query: &Query,
        h: std::sync::Arc<[f64]>,
    ) -> Self {
        assert_eq!(
            h.len(),
            graph.vertex_count(),
            "one heuristic value per vertex"
        );
        let (ps, pg) = (
            keys.potential(&graph.position(start)),
            keys.potential(&graph.position(goal)),
        );
        let chi_offset = ps.iter().zip(&pg).map(|(a, b)| b.value - a.value).collect();
        let m = keys.len();
        let mut e = Self {
            graph,
            keys,
            memo,
            query: query.clone(),
            goal,
            h,
            chi_offset,
            space: KeySpace::default(),
            slots: Vec::new(),
            costs: Vec::new(),
            states: Vec::new(),
            heap: BinaryHeap::new(),
            stats: SearchStats {
                expansions: 0,
                states: 0,
                keys: 0,
                goal_states: 0,
                returned: 0,
                blocked_edges: 0,
                bytes: 0,
                stop: StopReason::Running,
            },
            target: query.target.clone(),
            forbidden: query.forbidden.iter().cloned().collect(),
            allowed: query.allowed.as_ref().map(|a| a.iter().cloned().collect()),
            pruned_by_cost: false,
            progress: None,
        };
        let zero = e.intern(vec![0; m].into_boxed_slice());
        if e.h[start].is_finite() && e.h[start] <= e.query.max_cost {
            let s = e.new_state(start, zero, 0.0, NONE);
            let h = e.h[start];
            e.push(s, 0.0, h);
        }
        e
    }

    /// Restricts the enumeration to the class of `path` (points from start to goal, e.g. the
    /// previous plan): replanning that keeps the side the robot was on.
    ///
    /// # Errors
    /// When the path touches a singularity.
    pub fn same_class_as(mut self, path: &[Point<D>]) -> Result<Self, chi_core::prelude::ChiError> {
        self.target = Some(self.keys.path_key(path)?);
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
        s.keys = self.space.table.len();
        s.blocked_edges = self.memo.blocked_edges();
        s.bytes =
            self.states.len() * BYTES_PER_STATE + self.slots.len() * (4 + 8) + self.heap.len() * 16;
        s
    }

    fn intern(&mut self, k: Box<[i32]>) -> u32 {
        let id = self.space.intern(k);
        grow(
            &mut self.slots,
            &mut self.costs,
            &self.space,
            self.graph.vertex_count(),
        );
        id
    }

    fn new_state(&mut self, v: usize, key: u32, g: f64, parent: u32) -> u32 {
        let id = u32::try_from(self.states.len()).unwrap_or(NONE);
        self.states.push(State {
            parent,
            vertex: u32::try_from(v).unwrap_or(NONE),
            key,
        });
        let i = key as usize * self.graph.vertex_count() + v;
        self.slots[i] = id;
        self.costs[i] = g;
        id
    }

    #[inline]
    fn push(&mut self, s: u32, g: f64, h: f64) {
        let f = g + self.query.epsilon * h;
        self.heap.push(Reverse(pack(f, g, s)));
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
        if let Some(b) = &self.query.max_abs_chi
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

    /// Relaxes every edge out of state `s` = (v, key) at cost g: the hot loop. The fields are
    /// borrowed apart so that the loop keeps them in registers.
    #[inline]
    fn relax_all(&mut self, s: u32, v: usize, key: u32, g: f64) -> Result<(), StopReason> {
        let Self {
            graph,
            keys,
            memo,
            query,
            h,
            space,
            slots,
            costs,
            states,
            heap,
            pruned_by_cost,
            ..
        } = self;
        let graph: &G = graph;
        let h: &[f64] = h;
        let nv = graph.vertex_count();
        let (eps, max_cost, max_states) = (query.epsilon, query.max_cost, query.max_states);
        let row = key as usize * nv;
        for e in graph.edges(v) {
            let w = graph.target(e);
            let hw = h[w];
            if !hw.is_finite() {
                continue; // the goal is unreachable from w
            }
            let ng = g + graph.weight(e);
            if ng + hw > max_cost {
                *pruned_by_cost = true;
                continue;
            }
            let nrow = match memo.get(graph, keys, v, e) {
                Delta::Zero => row,
                Delta::Blocked => continue,
                Delta::Crossings(c, slot) => {
                    let nk = space.next(key, slot, c);
                    grow(slots, costs, space, nv);
                    nk as usize * nv
                }
            };
            let i = nrow + w;
            let old = costs[i];
            if ng >= old {
                continue; // closed (−∞) or already as cheap
            }
            let t = if old == f64::INFINITY {
                if states.len() >= max_states {
                    return Err(StopReason::MemoryCap);
                }
                let t = u32::try_from(states.len()).unwrap_or(NONE);
                #[expect(
                    clippy::cast_possible_truncation,
                    reason = "vertex and key ids are below u32::MAX by construction"
                )]
                states.push(State {
                    parent: s,
                    vertex: w as u32,
                    key: (nrow / nv) as u32,
                });
                slots[i] = t;
                t
            } else {
                let t = slots[i];
                states[t as usize].parent = s;
                t
            };
            costs[i] = ng;
            heap.push(Reverse(pack(ng + eps * hw, ng, t)));
        }
        Ok(())
    }

    /// Expands states until the next admitted goal state; `None` when stopped.
    fn step(&mut self) -> Option<PathClass> {
        if self.stats.stop != StopReason::Running {
            return None;
        }
        if self.stats.returned >= self.query.k {
            self.stats.stop = StopReason::FoundK;
            return None;
        }
        while let Some(Reverse(entry)) = self.heap.pop() {
            #[expect(
                clippy::cast_possible_truncation,
                reason = "the low 32 bits hold the state id"
            )]
            let s = entry as u32;
            let si = s as usize;
            let st = self.states[si];
            let (v, key) = (st.vertex as usize, st.key);
            let nv = self.graph.vertex_count();
            let g = self.costs[key as usize * nv + v];
            if g == CLOSED {
                continue; // a stale entry: the state was expanded at a lower cost
            }
            if self.stats.expansions >= self.query.max_expansions {
                self.stats.stop = StopReason::MaxExpansions;
                return None;
            }
            self.costs[key as usize * nv + v] = CLOSED;
            self.stats.expansions += 1;
            if self.stats.expansions.is_multiple_of(PROGRESS_EVERY)
                && let Some(mut f) = self.progress.take()
            {
                f(&self.stats());
                self.progress = Some(f);
            }
            if let Err(stop) = self.relax_all(s, v, key, g) {
                self.stats.stop = stop;
                return None;
            }
            if v == self.goal {
                self.stats.goal_states += 1;
                let class: ClassKey = self.space.table[key as usize]
                    .iter()
                    .map(|&x| i64::from(x))
                    .collect();
                let chi: Vec<f64> = class
                    .iter()
                    .zip(&self.chi_offset)
                    .map(|(k, o)| *k as f64 + o)
                    .collect();
                if self.admitted(&class, &chi) {
                    self.stats.returned += 1;
                    if self.target.is_some() {
                        // The only admitted class has been found.
                        self.stats.stop = StopReason::FoundK;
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
        self.stats.stop = if self.pruned_by_cost {
            StopReason::MaxCost
        } else {
            StopReason::Exhausted
        };
        None
    }
}

impl<const D: usize, G: BaseGraph<D>> Iterator for ClassEnumerator<'_, D, G> {
    type Item = PathClass;
    fn next(&mut self) -> Option<PathClass> {
        self.step()
    }
}
