//! Heuristics for the χ-augmented search. The augmented graph has exactly the base graph's
//! edge weights, so any consistent heuristic of the base graph is consistent for it.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::graph::BaseGraph;

/// Which lower bound on the cost to the goal the search uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Heuristic {
    /// None (Dijkstra order).
    Zero,
    /// Straight-line distance to the goal: consistent when every edge weighs at least the
    /// distance it spans (true of lattices).
    Euclidean,
    /// The exact cost-to-go on the base graph, from one backward Dijkstra: the best possible
    /// consistent heuristic.
    #[default]
    Exact,
}

/// A total order on non-NaN f64 for heaps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Cost(pub f64);
impl Eq for Cost {}
impl PartialOrd for Cost {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Cost {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0)
    }
}

/// Cost from every vertex to `goal` (∞ where unreachable), by Dijkstra on reversed edges.
#[must_use]
pub fn cost_to_go<const D: usize, G: BaseGraph<D>>(g: &G, goal: usize) -> Vec<f64> {
    let mut dist = vec![f64::INFINITY; g.vertex_count()];
    dist[goal] = 0.0;
    let mut heap = BinaryHeap::new();
    heap.push(Reverse((Cost(0.0), goal)));
    while let Some(Reverse((Cost(d), v))) = heap.pop() {
        if d > dist[v] {
            continue;
        }
        g.for_each_predecessor(v, &mut |u, w| {
            let nd = d + w;
            if nd < dist[u] {
                dist[u] = nd;
                heap.push(Reverse((Cost(nd), u)));
            }
        });
    }
    dist
}

/// The heuristic values of every vertex for `goal`.
#[must_use]
pub fn heuristic_table<const D: usize, G: BaseGraph<D>>(
    g: &G,
    goal: usize,
    h: Heuristic,
) -> Vec<f64> {
    match h {
        Heuristic::Zero => vec![0.0; g.vertex_count()],
        Heuristic::Euclidean => {
            let q = g.position(goal);
            (0..g.vertex_count())
                .map(|v| (g.position(v) - q).norm())
                .collect()
        }
        Heuristic::Exact => cost_to_go(g, goal),
    }
}
