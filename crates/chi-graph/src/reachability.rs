//! Whether a goal can be reached at all, decided within a budget: the enumerator's way out
//! of a search that can never succeed.
//!
//! With an exact cost-to-go a start that cannot reach the goal has h = ∞ and the search
//! ends at once; with the octile distance (lattices beyond the exact table's size) it does
//! not, and the search floods the start's whole component in every class before it stops:
//! a 2 108 × 2 048 random map with the goal walled into a 5 × 5 pocket ran 10 M expansions
//! for 40 s and 1.1 GB without an answer. Searching from both ends in turn settles it as
//! soon as the smaller side runs out of vertices. Each side visits first the vertex nearest
//! the other end ([`BaseGraph::octile`]): where the ends are connected that walks towards
//! it and meets in about the path's length, where a breadth-first search visited the ball
//! around each end (on the first 300 problems of the 62 M-cell Warframe map DA1, k = 1, the
//! check took 12 % of the time, perf: a hash insert per vertex of balls of up to 65 k
//! vertices, most of them asked again at twice the budget).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use rustc_hash::FxHashSet;

use crate::graph::BaseGraph;

/// What [`connected`] found out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Reach {
    /// A path from the start to the goal exists (over the graph's edges).
    Connected,
    /// None exists: one side's search ran out of vertices.
    Apart,
    /// Neither, within the budget.
    Unknown,
}

/// Searches forward from `start` and backward from `goal` (over
/// [`BaseGraph::for_each_predecessor`]), each side taking next the vertex it has seen that
/// is nearest the other end, the side that has seen fewer vertices first, until they meet,
/// one runs out, or `budget` vertices have been visited on both sides together.
pub(crate) fn connected<const D: usize, G: BaseGraph<D>>(
    graph: &G,
    start: usize,
    goal: usize,
    budget: usize,
) -> Reach {
    if start == goal {
        return Reach::Connected;
    }
    let ends = [goal, start];
    // The distance to the other end as its IEEE bits (it is ≥ 0, so they order like it).
    let near = |side: usize, v: usize| Reverse((graph.octile(v, ends[side]).to_bits(), v));
    let mut seen: [FxHashSet<usize>; 2] =
        [[start].into_iter().collect(), [goal].into_iter().collect()];
    let mut open = [
        BinaryHeap::from([near(0, start)]),
        BinaryHeap::from([near(1, goal)]),
    ];
    let mut visited = 2;
    while visited < budget {
        let side = usize::from(seen[1].len() < seen[0].len());
        let Some(Reverse((_, v))) = open[side].pop() else {
            return Reach::Apart;
        };
        let mut met = false;
        let mut visit = |u: usize| {
            if seen[1 - side].contains(&u) {
                met = true;
            } else if seen[side].insert(u) {
                open[side].push(near(side, u));
                visited += 1;
            }
        };
        if side == 0 {
            graph.for_each_out_edge(v, |_, u, _| visit(u));
        } else {
            graph.for_each_predecessor(v, &mut |u, _| visit(u));
        }
        if met {
            return Reach::Connected;
        }
    }
    Reach::Unknown
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::CsrGraph;
    use chi_core::prelude::Point;

    /// A path graph 0 → 1 → … → n − 1, edges one way.
    fn chain(n: usize) -> CsrGraph<2> {
        let pts = (0..n).map(|i| Point::<2>::new(i as f64, 0.0)).collect();
        CsrGraph::from_successors(pts, |v| {
            if v + 1 < n {
                vec![(v + 1, 1.0)]
            } else {
                vec![]
            }
        })
    }

    #[test]
    fn one_way_edges_decide_reachability() {
        let g = chain(50);
        assert_eq!(connected(&g, 3, 40, 1000), Reach::Connected);
        // Against the edges' direction: the backward side from 3 runs out at 0.
        assert_eq!(connected(&g, 40, 3, 1000), Reach::Apart);
        assert_eq!(connected(&g, 7, 7, 0), Reach::Connected);
        // Too small a budget to tell.
        assert_eq!(connected(&g, 0, 49, 10), Reach::Unknown);
    }

    #[test]
    fn a_walled_pocket_is_apart_within_its_size() {
        // Two components: a long chain 0..1000 and a pocket {1000, 1001}.
        let n: usize = 1002;
        let pts = (0..n).map(|i| Point::<2>::new(i as f64, 0.0)).collect();
        let g = CsrGraph::from_successors(pts, |v| match v {
            999 | 1001 => vec![],
            1000 => vec![(1001, 1.0)],
            v => vec![(v + 1, 1.0)],
        });
        // The pocket's side runs out after its two vertices, long before the chain's.
        assert_eq!(connected(&g, 0, 1001, 20), Reach::Apart);
        assert_eq!(connected(&g, 1000, 999, 20), Reach::Apart);
    }
}
