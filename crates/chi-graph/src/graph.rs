//! The base graph: dense vertex indices, weighted directed edges, and each edge's geometry.

use chi_core::prelude::Point;

/// A weighted directed graph embedded in R^D, with edges numbered densely so that per-edge
/// data (crossing deltas) can live in plain arrays.
///
/// Every edge u → v is the straight segment between `position(u)` and `position(v)`; χ of a
/// path is computed on those segments.
pub trait BaseGraph<const D: usize> {
    /// Number of vertices; vertices are `0..vertex_count()`.
    fn vertex_count(&self) -> usize;
    /// Number of edges; edges are `0..edge_count()`.
    fn edge_count(&self) -> usize;
    /// Where vertex v sits.
    fn position(&self, v: usize) -> Point<D>;
    /// The edges leaving v, as a range of edge indices.
    fn edges(&self, v: usize) -> std::ops::Range<usize>;
    /// The head of edge e.
    fn target(&self, e: usize) -> usize;
    /// The weight of edge e (positive).
    fn weight(&self, e: usize) -> f64;
    /// The edges leaving v with their heads and weights, `(e, target(e), weight(e))`: the
    /// search's inner loop. Graphs stored as arrays override it to walk them without an
    /// index check per edge.
    fn out_edges(&self, v: usize) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        self.edges(v).map(|e| (e, self.target(e), self.weight(e)))
    }
    /// Calls `f(e, target(e), weight(e))` for every edge leaving v, in the order of
    /// [`BaseGraph::out_edges`]: the search's filter of the edges that cannot improve
    /// anything. Graphs that generate their edges (the implicit lattice) override it with a
    /// loop of their own, which compiles tighter than a walk of their iterator.
    #[inline]
    fn for_each_out_edge(&self, v: usize, mut f: impl FnMut(usize, usize, f64)) {
        for (e, w, we) in self.out_edges(v) {
            f(e, w, we);
        }
    }
    /// The heads and weights of the edges leaving v, in the order of [`BaseGraph::edges`]
    /// and as long as it, when the graph stores them as arrays (`None` by default): the
    /// search's filter of the edges that cannot improve anything walks them as slices. The
    /// search walks [`BaseGraph::out_edges`] instead when their lengths differ.
    fn out_arrays(&self, _v: usize) -> Option<(&[u32], &[f64])> {
        None
    }
    /// The edge v → u for the edge e = u → v, when the graph has it: its crossing deltas are
    /// the negated ones, so they are computed once.
    fn reverse(&self, e: usize) -> Option<usize>;
    /// Calls `f(u, w)` for every edge u → v (for backward searches).
    fn for_each_predecessor(&self, v: usize, f: &mut dyn FnMut(usize, f64));
    /// A consistent lower bound on the cost from u to v computed from their places alone:
    /// the straight-line distance, unless the graph knows better (lattices: the octile
    /// distance of their moves).
    fn octile(&self, u: usize, v: usize) -> f64 {
        (self.position(u) - self.position(v)).norm()
    }
    /// Vertex v's place in a store paged by locality (the lazy heuristic's on big graphs):
    /// distinct per vertex and below [`BaseGraph::locality_len`], vertices near each other
    /// sharing runs of 4 096 places where the graph knows its layout. v itself by default;
    /// the implicit lattice numbers its cells tile by tile (64² in 2-D, 16³ in 3-D).
    fn locality_index(&self, v: usize) -> usize {
        v
    }
    /// One past the largest [`BaseGraph::locality_index`].
    fn locality_len(&self) -> usize {
        self.vertex_count()
    }
    /// A box (lower and upper corners) holding v and the heads of all its out-edges: the
    /// edge memo asks once per vertex whether a singularity comes near any of them. By
    /// default the bounds of those points; the implicit lattice answers from v's cell and
    /// its moves' reach alone, a box that may be larger (it also holds blocked neighbours).
    fn neighbourhood_box(&self, v: usize) -> (Point<D>, Point<D>) {
        let p = self.position(v);
        let (mut lo, mut hi) = (p, p);
        for (_, w, _) in self.out_edges(v) {
            let q = self.position(w);
            lo = lo.inf(&q);
            hi = hi.sup(&q);
        }
        (lo, hi)
    }
}

/// A graph in compressed sparse row form, built from a successor closure in the spirit of
/// `pathfinding`: `CsrGraph::from_successors(points, |v| vec![(w, cost), …])`.
///
/// ```
/// use chi_graph::prelude::*;
/// use chi_core::prelude::Point;
/// let pts = vec![Point::<2>::new(0.0, 0.0), Point::<2>::new(1.0, 0.0), Point::<2>::new(1.0, 1.0)];
/// let g = CsrGraph::from_successors(pts, |v| if v < 2 { vec![(v + 1, 1.0)] } else { vec![] });
/// assert_eq!(g.edge_count(), 2);
/// assert_eq!(g.target(g.edges(1).start), 2);
/// ```
#[derive(Debug, Clone)]
pub struct CsrGraph<const D: usize> {
    positions: Vec<Point<D>>,
    starts: Vec<u32>,
    targets: Vec<u32>,
    weights: Vec<f64>,
    reverse: Vec<u32>,
    /// Incoming edges grouped by target, built on first use (a forward-only space-time
    /// lattice never needs them: its cost to go is a sweep).
    pred: std::sync::OnceLock<Predecessors>,
    /// Every edge u → v has its reverse v → u with the same weight: the predecessors of v
    /// are then its successors, read from the forward arrays (on the 128³ lattice this
    /// frees the 420 MB predecessor list and makes the backward Dijkstra read contiguous
    /// memory).
    symmetric: bool,
}

/// Incoming edges grouped by target: `list[starts[v]..starts[v + 1]]` holds (source, edge id)
/// for every edge into v.
#[derive(Debug, Clone)]
struct Predecessors {
    starts: Vec<u32>,
    list: Vec<(u32, u32)>,
}

const NONE: u32 = u32::MAX;

fn to_u32(x: usize) -> u32 {
    u32::try_from(x).unwrap_or(NONE)
}

impl<const D: usize> CsrGraph<D> {
    /// Builds the graph from vertex positions and a successor function.
    ///
    /// # Panics
    /// If a successor index is out of range or there are 2³² or more edges.
    pub fn from_successors<I>(
        positions: Vec<Point<D>>,
        mut successors: impl FnMut(usize) -> I,
    ) -> Self
    where
        I: IntoIterator<Item = (usize, f64)>,
    {
        let n = positions.len();
        let mut starts = Vec::with_capacity(n + 1);
        let mut targets = Vec::new();
        let mut weights = Vec::new();
        for v in 0..n {
            starts.push(to_u32(targets.len()));
            for (w, c) in successors(v) {
                assert!(w < n, "successor {w} of {v} is out of range");
                targets.push(to_u32(w));
                weights.push(c);
            }
        }
        starts.push(to_u32(targets.len()));
        assert!(targets.len() < NONE as usize, "too many edges");
        Self::assemble(positions, starts, targets, weights)
    }

    /// Like [`CsrGraph::from_successors`], with the successor function evaluated in parallel
    /// (rayon) over blocks of vertices: for large lattices.
    ///
    /// # Panics
    /// As [`CsrGraph::from_successors`].
    pub fn from_successors_par(
        positions: Vec<Point<D>>,
        successors: impl Fn(usize, &mut Vec<(usize, f64)>) + Sync,
    ) -> Self {
        use rayon::prelude::*;
        /// Vertices per parallel block.
        const BLOCK: usize = 1024;
        /// A block's targets, weights and each of its vertices' edge count.
        type Block = (Vec<u32>, Vec<f64>, Vec<u32>);
        let n = positions.len();
        let blocks: Vec<Block> = (0..n.div_ceil(BLOCK))
            .into_par_iter()
            .map(|b| {
                let mut scratch = Vec::new();
                let (mut targets, mut weights, mut counts) = (Vec::new(), Vec::new(), Vec::new());
                for v in b * BLOCK..((b + 1) * BLOCK).min(n) {
                    scratch.clear();
                    successors(v, &mut scratch);
                    for &(w, c) in &scratch {
                        assert!(w < n, "successor {w} of {v} is out of range");
                        targets.push(to_u32(w));
                        weights.push(c);
                    }
                    counts.push(to_u32(scratch.len()));
                }
                (targets, weights, counts)
            })
            .collect();
        let total: usize = blocks.iter().map(|b| b.0.len()).sum();
        assert!(total < NONE as usize, "too many edges");
        let mut starts = Vec::with_capacity(n + 1);
        let mut at = 0u32;
        for &c in blocks.iter().flat_map(|b| &b.2) {
            starts.push(at);
            at += c;
        }
        starts.push(at);
        let mut targets = Vec::with_capacity(total);
        let mut weights = Vec::with_capacity(total);
        for b in &blocks {
            targets.extend_from_slice(&b.0);
            weights.extend_from_slice(&b.1);
        }
        Self::assemble(positions, starts, targets, weights)
    }

    /// The graph from its CSR arrays, with the reverse-edge index built.
    fn assemble(
        positions: Vec<Point<D>>,
        starts: Vec<u32>,
        targets: Vec<u32>,
        weights: Vec<f64>,
    ) -> Self {
        let mut g = Self {
            positions,
            starts,
            targets,
            weights,
            reverse: Vec::new(),
            pred: std::sync::OnceLock::new(),
            symmetric: false,
        };
        g.index_reverse();
        g
    }

    /// The incoming edges, built on first use.
    fn predecessors(&self) -> &Predecessors {
        self.pred.get_or_init(|| {
            let n = self.positions.len();
            let mut count = vec![0u32; n + 1];
            for &t in &self.targets {
                count[t as usize + 1] += 1;
            }
            for i in 0..n {
                count[i + 1] += count[i];
            }
            let mut fill = count.clone();
            let mut list = vec![(0u32, 0u32); self.targets.len()];
            for u in 0..n {
                for e in self.edges(u) {
                    let t = self.targets[e] as usize;
                    list[fill[t] as usize] = (to_u32(u), to_u32(e));
                    fill[t] += 1;
                }
            }
            Predecessors {
                starts: count,
                list,
            }
        })
    }

    fn index_reverse(&mut self) {
        let n = self.positions.len();
        let mut reverse = vec![NONE; self.targets.len()];
        // When every edge ascends in vertex index no edge has a reverse: skip the search.
        let ascending = (0..n).all(|u| self.edges(u).all(|e| self.targets[e] as usize > u));
        if !ascending {
            // Reverse edges in O(E): per vertex v, mark its out-edges by target in a scratch
            // array, then each edge u → v into v finds v → u with one lookup.
            let pred = self.predecessors();
            let mut scratch = vec![NONE; n];
            for v in 0..n {
                for r in self.edges(v) {
                    scratch[self.targets[r] as usize] = to_u32(r);
                }
                let into_v = &pred.list[pred.starts[v] as usize..pred.starts[v + 1] as usize];
                for &(u, e) in into_v {
                    reverse[e as usize] = scratch[u as usize];
                }
                for r in self.edges(v) {
                    scratch[self.targets[r] as usize] = NONE;
                }
            }
        }
        self.symmetric = !ascending
            && reverse.iter().enumerate().all(|(e, &r)| {
                r != NONE && self.weights[r as usize].to_bits() == self.weights[e].to_bits()
            });
        if self.symmetric {
            self.pred = std::sync::OnceLock::new();
        }
        self.reverse = reverse;
    }
}

impl<const D: usize> BaseGraph<D> for CsrGraph<D> {
    fn vertex_count(&self) -> usize {
        self.positions.len()
    }
    fn edge_count(&self) -> usize {
        self.targets.len()
    }
    fn position(&self, v: usize) -> Point<D> {
        self.positions[v]
    }
    fn edges(&self, v: usize) -> std::ops::Range<usize> {
        self.starts[v] as usize..self.starts[v + 1] as usize
    }
    fn target(&self, e: usize) -> usize {
        self.targets[e] as usize
    }
    fn weight(&self, e: usize) -> f64 {
        self.weights[e]
    }
    fn out_edges(&self, v: usize) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        let r = self.edges(v);
        self.targets[r.clone()]
            .iter()
            .zip(&self.weights[r.clone()])
            .zip(r)
            .map(|((&t, &w), e)| (e, t as usize, w))
    }
    #[inline]
    fn out_arrays(&self, v: usize) -> Option<(&[u32], &[f64])> {
        let r = self.edges(v);
        Some((&self.targets[r.clone()], &self.weights[r]))
    }
    fn reverse(&self, e: usize) -> Option<usize> {
        let r = self.reverse[e];
        (r != NONE).then_some(r as usize)
    }
    fn for_each_predecessor(&self, v: usize, f: &mut dyn FnMut(usize, f64)) {
        if self.symmetric {
            for e in self.edges(v) {
                f(self.targets[e] as usize, self.weights[e]);
            }
            return;
        }
        let pred = self.predecessors();
        for &(u, e) in &pred.list[pred.starts[v] as usize..pred.starts[v + 1] as usize] {
            f(u as usize, self.weights[e as usize]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Predecessors against a brute-force scan of every edge, on a graph whose edges all come
    /// in pairs of equal weight (read from the forward arrays) and on one with a one-way
    /// edge (read from the predecessor list).
    #[test]
    fn predecessors_match_brute_force() {
        let n = 30usize;
        for one_way in [false, true] {
            let g = CsrGraph::<1>::from_successors(
                (0..n).map(|i| Point::<1>::new(i as f64)).collect(),
                |v| {
                    let mut out = Vec::new();
                    for w in [(v + 1) % n, (v + 7) % n, (v + n - 1) % n, (v + n - 7) % n] {
                        let cost = 1.0 + ((v.min(w) * 13 + v.max(w) * 5) % 11) as f64;
                        if !(one_way && v == 3 && w == 4) {
                            out.push((w, cost));
                        }
                    }
                    out
                },
            );
            assert_eq!(g.symmetric, !one_way);
            for v in 0..n {
                let mut got = Vec::new();
                g.for_each_predecessor(v, &mut |u, w| got.push((u, w.to_bits())));
                let mut want: Vec<(usize, u64)> = (0..n)
                    .flat_map(|u| g.edges(u).map(move |e| (u, e)))
                    .filter(|&(_, e)| g.target(e) == v)
                    .map(|(u, e)| (u, g.weight(e).to_bits()))
                    .collect();
                got.sort_unstable();
                want.sort_unstable();
                assert_eq!(got, want, "vertex {v}, one-way {one_way}");
            }
        }
    }

    /// Reverse edges against a brute-force search, on a graph with one-way edges.
    #[test]
    fn reverse_edges_match_brute_force() {
        let n = 40;
        let g = CsrGraph::<1>::from_successors(
            (0..n).map(|i| Point::<1>::new(f64::from(i))).collect(),
            |v| {
                let v32 = u32::try_from(v).unwrap();
                // Two-way neighbours, plus one-way jumps forward.
                let mut out = Vec::new();
                if v > 0 {
                    out.push((v - 1, 1.0));
                }
                if v + 1 < 40 {
                    out.push((v + 1, 1.0));
                }
                if (v32 * 7) % 5 == 0 && v + 3 < 40 {
                    out.push((v + 3, 3.0));
                }
                out
            },
        );
        for u in 0..g.vertex_count() {
            for e in g.edges(u) {
                let v = g.target(e);
                let brute = g.edges(v).find(|&r| g.target(r) == u);
                assert_eq!(g.reverse(e), brute, "edge {u} -> {v}");
            }
        }
    }
}
