//! A graph with its edges turned around, as petgraph's `Reversed`: the successors of v in
//! [`Reversed`] are the predecessors of v in the graph it views, with the same weights. A
//! backward search (the cost to go from every vertex to a goal) is then an ordinary forward
//! search over the view, and the searches in [`crate::heuristic`] are written once, over
//! [`Successors`].

use crate::graph::BaseGraph;

/// What a Dijkstra-like search walks: vertices `0..vertex_count()` and weighted successors.
pub trait Successors {
    /// Number of vertices.
    fn vertex_count(&self) -> usize;
    /// Calls `f(w, weight)` for every edge v → w.
    fn for_each_successor(&self, v: usize, f: &mut dyn FnMut(usize, f64));
}

/// A base graph with every edge reversed: the edge u → v of weight w is here v → u of
/// weight w. Reading it costs what the graph's predecessor lists cost
/// ([`BaseGraph::for_each_predecessor`]: the forward arrays again when every edge has its
/// reverse of equal weight, as on lattices).
///
/// ```
/// use chi_core::prelude::Point;
/// use chi_graph::graph::CsrGraph;
/// use chi_graph::reversed::{Reversed, Successors};
/// // 0 → 1 → 2: reversed, 2's only successor is 1, and 0 has none.
/// let pts = vec![Point::<1>::new(0.0), Point::<1>::new(1.0), Point::<1>::new(2.0)];
/// let g = CsrGraph::from_successors(pts, |v| if v < 2 { vec![(v + 1, 0.5)] } else { vec![] });
/// let mut next = Vec::new();
/// Reversed(&g).for_each_successor(2, &mut |w, weight| next.push((w, weight)));
/// assert_eq!(next, [(1, 0.5)]);
/// Reversed(&g).for_each_successor(0, &mut |_, _| panic!("0 has no predecessor"));
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Reversed<'g, const D: usize, G>(pub &'g G);

impl<const D: usize, G: BaseGraph<D>> Successors for Reversed<'_, D, G> {
    fn vertex_count(&self) -> usize {
        self.0.vertex_count()
    }
    fn for_each_successor(&self, v: usize, f: &mut dyn FnMut(usize, f64)) {
        self.0.for_each_predecessor(v, f);
    }
}

#[cfg(test)]
mod tests {
    use chi_core::prelude::Point;

    use super::*;
    use crate::graph::CsrGraph;

    /// Every edge of the graph appears, with its weight, as an edge of the reversed view the
    /// other way, and nothing else does, on a graph with one-way
    /// edges and weights that differ per direction.
    #[test]
    fn the_reversed_view_holds_every_edge_turned_around() {
        let n = 12usize;
        let pts: Vec<Point<1>> = (0..n).map(|i| Point::<1>::new(i as f64)).collect();
        let g = CsrGraph::from_successors(pts, |v| {
            let mut out = vec![((v * 5 + 3) % n, 1.0 + v as f64)];
            if v % 3 == 0 {
                out.push(((v + 1) % n, 0.25));
            }
            out
        });
        let mut forward: Vec<(usize, usize, u64)> = (0..g.vertex_count())
            .flat_map(|v| g.out_edges(v).map(move |(_, w, x)| (v, w, x.to_bits())))
            .collect();
        forward.sort_unstable();
        let back = Reversed(&g);
        let mut turned = Vec::new();
        for v in 0..back.vertex_count() {
            back.for_each_successor(v, &mut |w, x| turned.push((w, v, x.to_bits())));
        }
        turned.sort_unstable();
        assert_eq!(forward.len(), g.edge_count());
        assert_eq!(forward, turned);
    }
}
