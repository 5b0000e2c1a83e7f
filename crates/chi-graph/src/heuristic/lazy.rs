//! The exact cost-to-go found on demand ([`LazyExact`]): a backward A* from the goal, run
//! only as far as the forward search asks, over one of two stores of its distances.

use super::AUTO_EXACT_VERTICES;
use super::radix_queue::RadixQueue;
use crate::graph::BaseGraph;
use crate::open_list::OpenList;
use crate::reversed::{Reversed, Successors};

/// The exact cost-to-go on demand: a backward A* from the goal whose heuristic is the octile
/// distance to the start (consistent, as edges weigh at least their octile span), resumed
/// until the vertex asked for is closed. A closed vertex's distance is final; vertices the
/// search never reaches are ∞. Asking only near the start-goal corridor closes only that
/// corridor (a Warframe map of 1.45 M cells: 111 expansions forward, a few thousand backward,
/// instead of a Dijkstra over every cell).
#[derive(Debug, Clone)]
pub struct LazyExact {
    start: usize,
    search: Backward,
    /// Vertices closed so far.
    settled: usize,
}

/// The backward search's distances, closed marks and open list.
#[derive(Debug, Clone)]
enum Backward {
    /// Arrays over every vertex: graphs of up to [`AUTO_EXACT_VERTICES`] vertices.
    Dense(Dense),
    /// Pages made where the search reaches: larger graphs.
    Paged(Paged),
}

/// The backward search's store as its loop ([`search_until`]) sees it. Vertices come with
/// their place in a store paged by locality ([`BaseGraph::locality_index`], `at`), which
/// the paged store keys by.
trait Frontier {
    /// v's distance if v (at `at`) is closed (final).
    fn closed(&self, v: usize, at: usize) -> Option<f64>;
    /// Closes the open vertex of least priority and returns it with its distance; `None`
    /// once none is open. `at` gives a vertex's place.
    fn close_next(&mut self, at: impl Fn(usize) -> usize) -> Option<(usize, f64)>;
    /// Lowers open or unseen `p`'s (at `at`) distance to `d`, queued at `priority()`; a
    /// closed vertex or one already as near is left alone.
    fn lower(&mut self, p: usize, at: usize, d: f64, priority: impl FnOnce() -> u64);
    /// Bytes held.
    fn bytes(&self) -> usize;
    /// Whether the store keys by place (else `at` is the vertex itself, not computed).
    const PAGED: bool;
}

/// Distances and closed bits over every vertex, with the decrease-key open list (12 bytes a
/// vertex besides the open list).
#[derive(Debug, Clone)]
struct Dense {
    /// Best known distance to the goal per vertex (∞ unknown).
    dist: Vec<f64>,
    /// Closed vertices, a bit each.
    closed: Vec<u64>,
    open: OpenList,
}

impl Dense {
    fn is_closed(&self, v: usize) -> bool {
        self.closed[v / 64] >> (v % 64) & 1 == 1
    }
}

impl Frontier for Dense {
    const PAGED: bool = false;

    fn closed(&self, v: usize, _: usize) -> Option<f64> {
        self.is_closed(v).then(|| self.dist[v])
    }

    fn close_next(&mut self, _: impl Fn(usize) -> usize) -> Option<(usize, f64)> {
        let u = self.open.pop()? as usize;
        self.closed[u / 64] |= 1 << (u % 64);
        Some((u, self.dist[u]))
    }

    fn lower(&mut self, p: usize, _: usize, d: f64, priority: impl FnOnce() -> u64) {
        if d < self.dist[p] && !self.is_closed(p) {
            self.dist[p] = d;
            self.open.push_or_decrease(priority(), vertex_id(p));
        }
    }

    fn bytes(&self) -> usize {
        self.dist.len() * 8 + self.closed.len() * 8 + self.open.capacity_bytes()
    }
}

/// Places a page of [`Paged`] holds (32 KiB of distances): a tile of the implicit lattice.
const PAGE: usize = 1 << 12;

/// Distances in pages of [`PAGE`] places ([`BaseGraph::locality_index`]) made where the
/// search reaches (a closed vertex's distance with its sign bit set), and a radix heap whose
/// stale entries are skipped (the priorities are consistent, so monotone): for graphs where
/// arrays over every vertex would cost more than the search (a Warframe map of 62 M cells:
/// 0.75 GB) and the search reaches a corridor. Pages by tile hold the region reached: on
/// DA1's problem of line 9395 the search closes 2.7 M vertices, and its store held 146 MB
/// with pages of rows (4 226 of them) and 52 MB with tiles; corner to corner on a 2 100²
/// map of rooms, k = 10, 36.2 MB became 11.6 MB.
#[derive(Debug, Clone)]
struct Paged {
    pages: Vec<Option<Box<[f64]>>>,
    /// Pages made so far.
    made: usize,
    open: RadixQueue,
}

impl Paged {
    /// The distance slot at place `at`, its page made (all ∞) if it had none.
    fn slot(&mut self, at: usize) -> &mut f64 {
        let page = &mut self.pages[at / PAGE];
        if page.is_none() {
            self.made += 1;
        }
        let page = page.get_or_insert_with(|| vec![f64::INFINITY; PAGE].into());
        &mut page[at % PAGE]
    }
}

impl Frontier for Paged {
    const PAGED: bool = true;

    fn closed(&self, _: usize, at: usize) -> Option<f64> {
        let d = self.pages[at / PAGE].as_ref()?[at % PAGE];
        d.is_sign_negative().then_some(-d)
    }

    fn close_next(&mut self, at: impl Fn(usize) -> usize) -> Option<(usize, f64)> {
        loop {
            let (_, u) = self.open.pop()?;
            let slot = self.slot(at(u as usize));
            // A closed vertex's entry is a stale one: skipped.
            if !slot.is_sign_negative() {
                let d = *slot;
                *slot = -d;
                return Some((u as usize, d));
            }
        }
    }

    fn lower(&mut self, p: usize, at: usize, d: f64, priority: impl FnOnce() -> u64) {
        let slot = self.slot(at);
        if !slot.is_sign_negative() && d < *slot {
            *slot = d;
            self.open.push(priority(), vertex_id(p));
        }
    }

    fn bytes(&self) -> usize {
        self.made * PAGE * 8 + self.pages.len() * 8 + self.open.capacity_bytes()
    }
}

/// `v` as the u32 the open lists hold.
#[expect(
    clippy::cast_possible_truncation,
    reason = "vertex ids are below u32::MAX (the graph stores them as u32)"
)]
fn vertex_id(v: usize) -> u32 {
    v as u32
}

/// Runs the backward search in `f` until `v` is closed and returns v's distance (∞ if the
/// search ends first: the goal cannot be reached from v), counting closed vertices in
/// `settled`. Priorities are distance + octile distance to `start`, as IEEE bits.
fn search_until<const D: usize, G: BaseGraph<D>, F: Frontier>(
    f: &mut F,
    graph: &G,
    start: usize,
    v: usize,
    settled: &mut usize,
) -> f64 {
    let at = |v| if F::PAGED { graph.locality_index(v) } else { v };
    let v_at = at(v);
    loop {
        if let Some(d) = f.closed(v, v_at) {
            return d;
        }
        let Some((u, d)) = f.close_next(at) else {
            return f64::INFINITY;
        };
        *settled += 1;
        Reversed(graph).for_each_successor(u, &mut |p, w| {
            let nd = d + w;
            f.lower(p, at(p), nd, || (nd + graph.octile(p, start)).to_bits());
        });
    }
}

impl LazyExact {
    /// A backward search from `goal`, aimed at `start`, not yet run.
    #[must_use]
    pub fn new<const D: usize, G: BaseGraph<D>>(graph: &G, start: usize, goal: usize) -> Self {
        Self::with_storage(
            graph,
            start,
            goal,
            graph.vertex_count() > AUTO_EXACT_VERTICES,
        )
    }

    /// [`LazyExact::new`] with the storage chosen: `sparse` for the pages and heap.
    fn with_storage<const D: usize, G: BaseGraph<D>>(
        graph: &G,
        start: usize,
        goal: usize,
        sparse: bool,
    ) -> Self {
        let n = graph.vertex_count();
        let first = graph.octile(goal, start).to_bits();
        let search = if sparse {
            let mut paged = Paged {
                pages: vec![None; graph.locality_len().div_ceil(PAGE)],
                made: 0,
                open: RadixQueue::default(),
            };
            paged.open.push(first, vertex_id(goal));
            *paged.slot(graph.locality_index(goal)) = 0.0;
            Backward::Paged(paged)
        } else {
            let mut dense = Dense {
                dist: vec![f64::INFINITY; n],
                closed: vec![0; n.div_ceil(64)],
                open: OpenList::default(),
            };
            dense.dist[goal] = 0.0;
            dense.open.push_or_decrease(first, vertex_id(goal));
            Backward::Dense(dense)
        };
        Self {
            start,
            search,
            settled: 0,
        }
    }

    /// The cost from `v` to the goal, searching on until `v` is closed.
    pub fn at<const D: usize, G: BaseGraph<D>>(&mut self, graph: &G, v: usize) -> f64 {
        let (start, settled) = (self.start, &mut self.settled);
        match &mut self.search {
            Backward::Dense(f) => search_until(f, graph, start, v, settled),
            Backward::Paged(f) => search_until(f, graph, start, v, settled),
        }
    }

    /// Vertices closed so far.
    #[must_use]
    pub fn settled(&self) -> usize {
        self.settled
    }

    /// Bytes held: the distances (every vertex's, or the pages made) and the open list.
    #[must_use]
    pub fn bytes(&self) -> usize {
        match &self.search {
            Backward::Dense(f) => f.bytes(),
            Backward::Paged(f) => f.bytes(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::GridGraph;
    use crate::heuristic::cost_to_go;
    use crate::lattice::{Connectivity, Lattice};
    use chi_core::prelude::Point;

    /// The lazy backward A* gives the exact table's values at every vertex, asked in any
    /// order (vertices the goal cannot be reached from: ∞), from several starts and goals:
    /// on a 2-D lattice with a wall and pillars, stored as arrays and as the implicit grid
    /// (whose pages hold tiles), and on an implicit 3-D grid with a slab and pillars.
    #[test]
    fn lazy_exact_equals_the_exact_table() {
        let blocked2 = |p: &Point<2>| {
            let wall = (p.x - 15.0).abs() < 1.0 && p.y > 4.0;
            let pillar = ((p.x * 0.7).sin() * (p.y * 0.9).cos()) > 0.8;
            wall || pillar
        };
        let (min, max) = (Point::<2>::zeros(), Point::<2>::new(30.0, 20.0));
        let lat = Lattice::<2>::new(min, max, [30, 20], Connectivity::Full, |p| !blocked2(p));
        agrees_with_the_table(&lat);
        let mask: Vec<bool> = (0..600)
            .map(|i| {
                !blocked2(&Point::<2>::new(
                    f64::from(i % 30) + 0.5,
                    f64::from(i / 30) + 0.5,
                ))
            })
            .collect();
        let grid = GridGraph::from_mask(min, max, [30, 20], Connectivity::Full, &mask);
        agrees_with_the_table(&grid);
        let cells = [21, 18, 17];
        let mask: Vec<bool> = (0..21 * 18 * 17)
            .map(|i| {
                let (x, y, z) = (i % 21, (i / 21) % 18, i / (21 * 18));
                let slab = z == 8 && !(3..6).contains(&x);
                let pillar = (x * 7 + y * 3) % 11 == 0;
                !(slab || pillar)
            })
            .collect();
        let grid = GridGraph::from_mask(
            Point::<3>::zeros(),
            Point::<3>::new(21.0, 18.0, 17.0),
            cells,
            Connectivity::Full,
            &mask,
        );
        agrees_with_the_table(&grid);
    }

    /// Pages of rows: the paged store kept runs of 4 096 vertices in row order, so a search
    /// along a diagonal made a page for every two rows it crossed. On an open 2 100² grid
    /// (beyond 4 Mi cells: the paged store), corner to corner along the diagonal, the
    /// search closes the diagonal's 2 100 cells and made 1 077 pages, 35 MB; pages that
    /// hold 64² tiles make those the diagonal crosses and their neighbours (97, 3.4 MB).
    #[test]
    fn pages_along_a_diagonal_are_the_tiles_it_crosses() {
        let n = 2100;
        let grid = GridGraph::from_mask(
            Point::<2>::zeros(),
            Point::<2>::new(n as f64, n as f64),
            [n, n],
            Connectivity::Full,
            &vec![true; n * n],
        );
        let (start, goal) = (0, n * n - 1);
        let mut lazy = LazyExact::new(&grid, start, goal);
        assert!(matches!(lazy.search, Backward::Paged(_)));
        let d = lazy.at(&grid, start);
        let diagonal = (n - 1) as f64 * std::f64::consts::SQRT_2;
        assert!((d - diagonal).abs() < 1e-9 * diagonal, "{d}");
        // 33 tiles along the diagonal, each with at most two neighbours it spills into.
        let Backward::Paged(paged) = &lazy.search else {
            unreachable!()
        };
        assert!(paged.made <= 3 * n.div_ceil(64), "{} pages", paged.made);
        assert!(lazy.bytes() < 4 << 20, "{} bytes", lazy.bytes());
    }

    /// [`lazy_exact_equals_the_exact_table`] on one graph, with both storages: arrays over
    /// every vertex, and the pages and heap of graphs beyond AUTO_EXACT_VERTICES.
    fn agrees_with_the_table<const D: usize>(g: &impl BaseGraph<D>) {
        let n = g.vertex_count();
        for sparse in [false, true] {
            for (start, goal) in [(0, n - 1), (n / 3, 7), (n - 1, n / 2)] {
                let table = cost_to_go(g, goal);
                let mut lazy = LazyExact::with_storage(g, start, goal, sparse);
                // The start first (the corridor), then the rest scattered.
                let order = std::iter::once(start).chain((0..n).map(|i| (i * 7919) % n));
                for v in order {
                    let (a, b) = (lazy.at(g, v), table[v]);
                    assert!(
                        a.to_bits() == b.to_bits() || (a - b).abs() <= 1e-12 * b.abs(),
                        "D = {D}, sparse {sparse}, vertex {v}: lazy {a}, table {b}"
                    );
                }
                assert!(lazy.settled() <= n);
            }
        }
    }
}
