//! Heuristics for the χ-augmented search. The augmented graph has exactly the base graph's
//! edge weights, so any consistent heuristic of the base graph is consistent for it.

use crate::graph::BaseGraph;
use crate::open_list::OpenList;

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

/// Cost from every vertex to `goal` (∞ where unreachable): by Dijkstra on reversed edges, or,
/// when every edge leads to a higher vertex index (a space-time lattice, whose edges all go
/// forward in time), by one backward sweep over the vertices in that order — no heap, O(E).
/// Both compute h(u) = min over edges u → v of (h(v) + w) from final h(v), so they agree bit
/// for bit.
#[must_use]
pub fn cost_to_go<const D: usize, G: BaseGraph<D>>(g: &G, goal: usize) -> Vec<f64> {
    let n = g.vertex_count();
    if (0..n).all(|u| g.out_edges(u).all(|(_, v, _)| v > u)) {
        sweep(g, goal)
    } else {
        dijkstra(g, goal)
    }
}

/// Cost to go on a graph whose edges all ascend in vertex index.
fn sweep<const D: usize, G: BaseGraph<D>>(g: &G, goal: usize) -> Vec<f64> {
    let mut dist = vec![f64::INFINITY; g.vertex_count()];
    dist[goal] = 0.0;
    // Vertices above the goal cannot reach it.
    for u in (0..goal).rev() {
        let mut best = f64::INFINITY;
        for (_, v, w) in g.out_edges(u) {
            let d = dist[v] + w;
            if d < best {
                best = d;
            }
        }
        dist[u] = best;
    }
    dist
}

/// Cost to go by Dijkstra on the reversed edges, over the enumerator's 4-ary open list with
/// decrease-key (distances ≥ 0 order like their IEEE bits).
fn dijkstra<const D: usize, G: BaseGraph<D>>(g: &G, goal: usize) -> Vec<f64> {
    let mut dist = vec![f64::INFINITY; g.vertex_count()];
    dist[goal] = 0.0;
    let mut open = OpenList::default();
    #[expect(
        clippy::cast_possible_truncation,
        reason = "vertex ids are below u32::MAX (the graph stores them as u32)"
    )]
    open.push_or_decrease(0.0f64.to_bits(), goal as u32);
    while let Some(v) = open.pop() {
        let v = v as usize;
        let d = dist[v];
        g.for_each_predecessor(v, &mut |u, w| {
            let nd = d + w;
            if nd < dist[u] {
                dist[u] = nd;
                #[expect(
                    clippy::cast_possible_truncation,
                    reason = "vertex ids are below u32::MAX (the graph stores them as u32)"
                )]
                open.push_or_decrease(nd.to_bits(), u as u32);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::{Connectivity, Lattice};
    use chi_core::prelude::Point;

    /// The heap-free sweep and Dijkstra agree bit for bit on a space-time lattice with
    /// blocked cells (2-D space + time, waits and diagonal moves), for every goal vertex.
    #[test]
    fn sweep_equals_dijkstra_on_a_space_time_lattice() {
        let lat = Lattice::<3>::space_time(
            Point::<3>::zeros(),
            Point::<3>::new(6.0, 5.0, 7.0),
            [6, 5, 8],
            Connectivity::Full,
            0.7,
            |p: &Point<3>| (p.x - 3.0).powi(2) + (p.y - 2.5 + 0.3 * p.z).powi(2) > 1.2,
        );
        let n = lat.vertex_count();
        assert!((0..n).all(|u| lat.out_edges(u).all(|(_, v, _)| v > u)));
        let mut reached = 0;
        for goal in (0..n).step_by(7) {
            let (a, b) = (sweep(&lat, goal), dijkstra(&lat, goal));
            assert_eq!(
                a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                b.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                "goal {goal}"
            );
            reached += a.iter().filter(|x| x.is_finite() && **x > 0.0).count();
        }
        assert!(reached > n, "the goals are reached from many vertices");
    }
}
