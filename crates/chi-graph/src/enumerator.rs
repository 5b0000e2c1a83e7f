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
//! Storage is dense: class keys are interned to small ids, and each key id owns an array of
//! state slots indexed by vertex, so a relaxation costs two array reads unless the edge
//! crosses a spanning chain (rare), when a small transition table maps (key, delta) to the
//! next key.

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

/// Bytes one stored state takes (g, parent, vertex, key, closed flag, slot).
pub const BYTES_PER_STATE: usize = 8 + 4 + 4 + 4 + 1 + 4;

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
    key_table: Vec<Box<[i32]>>,
    key_ids: HashMap<Box<[i32]>, u32>,
    transitions: HashMap<(u32, u32), u32>,
    slots: Vec<Box<[u32]>>,
    g: Vec<f64>,
    parent: Vec<u32>,
    vertex: Vec<u32>,
    key: Vec<u32>,
    closed: Vec<bool>,
    /// Min-heap of packed entries: f's IEEE bits (f ≥ 0, where bits order like values), then
    /// the complement of g's upper 32 bits (ties in f go to the larger g, i.e. deeper states),
    /// then the state id. One u128 compare per comparison, 16 bytes per entry.
    heap: BinaryHeap<std::cmp::Reverse<u128>>,
    stats: SearchStats,
    target: Option<ClassKey>,
    forbidden: HashSet<ClassKey>,
    allowed: Option<HashSet<ClassKey>>,
    pruned_by_cost: bool,
}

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
            key_table: Vec::new(),
            key_ids: HashMap::new(),
            transitions: HashMap::new(),
            slots: Vec::new(),
            g: Vec::new(),
            parent: Vec::new(),
            vertex: Vec::new(),
            key: Vec::new(),
            closed: Vec::new(),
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
        };
        let zero = e.intern(vec![0; m].into_boxed_slice());
        if e.h[start].is_finite() && e.h[start] <= e.query.max_cost {
            let s = e.new_state(start, zero, 0.0, NONE);
            e.push(s);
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

    /// The statistics so far.
    #[must_use]
    pub fn stats(&self) -> SearchStats {
        let mut s = self.stats;
        s.states = self.g.len();
        s.keys = self.key_table.len();
        s.blocked_edges = self.memo.blocked_edges();
        s.bytes = self.g.len() * BYTES_PER_STATE
            + self.slots.len() * self.graph.vertex_count() * 4
            + self.heap.len() * 24;
        s
    }

    fn intern(&mut self, k: Box<[i32]>) -> u32 {
        if let Some(&id) = self.key_ids.get(&k) {
            return id;
        }
        let id = u32::try_from(self.key_table.len()).unwrap_or(NONE);
        self.key_table.push(k.clone());
        self.key_ids.insert(k, id);
        self.slots
            .push(vec![NONE; self.graph.vertex_count()].into_boxed_slice());
        id
    }

    fn new_state(&mut self, v: usize, key: u32, g: f64, parent: u32) -> u32 {
        let id = u32::try_from(self.g.len()).unwrap_or(NONE);
        self.g.push(g);
        self.parent.push(parent);
        self.vertex.push(u32::try_from(v).unwrap_or(NONE));
        self.key.push(key);
        self.closed.push(false);
        self.slots[key as usize][v] = id;
        id
    }

    fn push(&mut self, s: u32) {
        let g = self.g[s as usize];
        let f = g + self.query.epsilon * self.h[self.vertex[s as usize] as usize];
        self.heap.push(std::cmp::Reverse(pack(f, g, s)));
    }

    fn next_key(&mut self, key: u32, slot: u32, crossings: &[chi_core::prelude::Crossing]) -> u32 {
        if let Some(&k) = self.transitions.get(&(key, slot)) {
            return k;
        }
        let mut k = self.key_table[key as usize].clone();
        for c in crossings {
            k[c.component] += c.delta;
        }
        let id = self.intern(k);
        self.transitions.insert((key, slot), id);
        id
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
            out.push(self.vertex[s as usize] as usize);
            s = self.parent[s as usize];
        }
        out.reverse();
        out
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
        while let Some(std::cmp::Reverse(entry)) = self.heap.pop() {
            #[expect(
                clippy::cast_possible_truncation,
                reason = "the low 32 bits hold the state id"
            )]
            let s = entry as u32;
            let g = self.g[s as usize];
            let si = s as usize;
            if self.closed[si] {
                continue;
            }
            if self.stats.expansions >= self.query.max_expansions {
                self.stats.stop = StopReason::MaxExpansions;
                return None;
            }
            self.closed[si] = true;
            self.stats.expansions += 1;
            let v = self.vertex[si] as usize;
            let key = self.key[si];
            for e in self.graph.edges(v) {
                let w = self.graph.target(e);
                let ng = g + self.graph.weight(e);
                if !self.h[w].is_finite() {
                    continue;
                }
                if ng + self.h[w] > self.query.max_cost {
                    self.pruned_by_cost = true;
                    continue;
                }
                let nk = match self.memo.get(self.graph, self.keys, v, e) {
                    Delta::Zero => key,
                    Delta::Blocked => continue,
                    Delta::Crossings(c, slot) => {
                        let c = c.to_vec();
                        self.next_key(key, slot, &c)
                    }
                };
                let t = self.slots[nk as usize][w];
                if t == NONE {
                    if self.g.len() >= self.query.max_states {
                        self.stats.stop = StopReason::MemoryCap;
                        return None;
                    }
                    let t = self.new_state(w, nk, ng, s);
                    self.push(t);
                } else if !self.closed[t as usize] && ng < self.g[t as usize] {
                    self.g[t as usize] = ng;
                    self.parent[t as usize] = s;
                    self.push(t);
                }
            }
            if v == self.goal {
                self.stats.goal_states += 1;
                let class: ClassKey = self.key_table[key as usize]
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
