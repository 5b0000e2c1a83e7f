//! Heuristics for the χ-augmented search. The augmented graph has exactly the base graph's
//! edge weights, so any consistent heuristic of the base graph is consistent for it.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::graph::BaseGraph;
use crate::open_list::OpenList;
use crate::reversed::{Reversed, Successors};

/// Which lower bound on the cost to the goal the search uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Heuristic {
    /// None (Dijkstra order).
    Zero,
    /// Straight-line distance to the goal: consistent when every edge weighs at least the
    /// distance it spans (true of lattices).
    Euclidean,
    /// The octile distance of the lattice's moves ([`BaseGraph::octile`]): the cost on an
    /// empty lattice, computed per vertex with no table and no search (straight-line on
    /// graphs that are not lattices).
    Octile,
    /// The exact cost-to-go on the base graph, from one backward Dijkstra (a table of one
    /// value per vertex): the best possible consistent heuristic.
    Exact,
    /// The exact cost-to-go, computed on demand ([`LazyExact`]): a backward A* from the
    /// goal toward the start, resumed whenever the search asks for a vertex it has not
    /// closed yet. The same values as `Exact`, for the cost of the part of the graph the
    /// search looks at. Needs the start ([`CostToGo::for_query`]); without one it is `Exact`.
    Lazy,
    /// `Exact` on graphs of up to [`AUTO_EXACT_VERTICES`] vertices, `Octile` above (where
    /// the backward search over the whole graph costs more than the search it guides, and
    /// its table 8 bytes per vertex).
    #[default]
    Auto,
}

/// The most vertices for which [`Heuristic::Auto`] builds the exact table (4 Mi: 32 MB).
pub const AUTO_EXACT_VERTICES: usize = 1 << 22;

/// Up to this many vertices (64 Ki) a whole exact table costs a few milliseconds once and
/// is then the fastest to read: planners that choose between the table and [`LazyExact`]
/// (chi-plan's `auto`) take the table here, the lazy search above: on small lattices the
/// lazy search's lock and closed-bit test per read cost more than the table saves.
pub const AUTO_TABLE_VERTICES: usize = 1 << 16;

impl Heuristic {
    /// The heuristic `self` means on a graph of `vertices` vertices (`Auto` resolved).
    #[must_use]
    pub fn resolve(self, vertices: usize) -> Heuristic {
        match self {
            Heuristic::Auto if vertices <= AUTO_EXACT_VERTICES => Heuristic::Exact,
            Heuristic::Auto => Heuristic::Octile,
            Heuristic::Lazy => Heuristic::Exact,
            h => h,
        }
    }
}

/// A heuristic ready for one goal: a table of one value per vertex, or computed per vertex.
#[derive(Debug, Clone)]
pub enum CostToGo {
    /// h(v) = `table[v]`.
    Table(std::sync::Arc<[f64]>),
    /// h(v) = the graph's octile distance from v to `goal`.
    Octile {
        /// The goal vertex.
        goal: usize,
    },
    /// h(v) = the exact cost-to-go, found on demand and kept (shared by the clones).
    Lazy(std::sync::Arc<std::sync::Mutex<LazyExact>>),
}

impl CostToGo {
    /// h(v) on `graph`.
    #[inline]
    pub fn at<const D: usize, G: BaseGraph<D>>(&self, graph: &G, v: usize) -> f64 {
        match self {
            CostToGo::Table(t) => t[v],
            CostToGo::Octile { goal } => graph.octile(v, *goal),
            CostToGo::Lazy(l) => lock(l).at(graph, v),
        }
    }

    /// The heuristic `h` for a query from `start` to `goal`: as [`CostToGo::new`], and
    /// [`Heuristic::Lazy`] as a [`LazyExact`] aimed at `start`.
    #[must_use]
    pub fn for_query<const D: usize, G: BaseGraph<D>>(
        graph: &G,
        start: usize,
        goal: usize,
        h: Heuristic,
    ) -> Self {
        if h == Heuristic::Lazy {
            CostToGo::Lazy(std::sync::Arc::new(std::sync::Mutex::new(LazyExact::new(
                graph, start, goal,
            ))))
        } else {
            CostToGo::new(graph, goal, h)
        }
    }

    /// The heuristic `h` for `goal` on `graph`: a table (exact, Euclidean, zero) or the
    /// octile distance computed per vertex (`Auto` resolved by the graph's size).
    #[must_use]
    pub fn new<const D: usize, G: BaseGraph<D>>(graph: &G, goal: usize, h: Heuristic) -> Self {
        match h.resolve(graph.vertex_count()) {
            Heuristic::Octile => CostToGo::Octile { goal },
            h => CostToGo::Table(heuristic_table(graph, goal, h).into()),
        }
    }

    /// Bytes held (the table, if any).
    #[must_use]
    pub fn bytes(&self) -> usize {
        match self {
            CostToGo::Table(t) => t.len() * 8,
            CostToGo::Octile { .. } => 0,
            CostToGo::Lazy(l) => lock(l).bytes(),
        }
    }
}

/// The lazy heuristic, locked (a panic elsewhere leaves its values valid: each is final
/// once its vertex is closed).
pub(crate) fn lock(l: &std::sync::Mutex<LazyExact>) -> std::sync::MutexGuard<'_, LazyExact> {
    l.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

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

/// Vertices a page of [`Backward::Paged`] holds (32 KiB of distances).
const LAZY_PAGE: usize = 1 << 12;

/// The distance slot of vertex `v`, its page made (all ∞) if it had none.
fn page_slot(pages: &mut [Option<Box<[f64]>>], v: usize) -> &mut f64 {
    let page = pages[v / LAZY_PAGE].get_or_insert_with(|| vec![f64::INFINITY; LAZY_PAGE].into());
    &mut page[v % LAZY_PAGE]
}

/// The backward search's distances, closed marks and open list.
#[derive(Debug, Clone)]
enum Backward {
    /// Arrays over every vertex and the decrease-key open list: graphs of up to
    /// [`AUTO_EXACT_VERTICES`] vertices (12 bytes a vertex).
    Dense {
        /// Best known distance to the goal per vertex (∞ unknown).
        dist: Vec<f64>,
        /// Closed vertices, a bit each.
        closed: Vec<u64>,
        open: OpenList,
    },
    /// Distances in pages of [`LAZY_PAGE`] vertices made where the search reaches (a closed
    /// vertex's distance with its sign bit set), and a heap whose stale entries are
    /// skipped: larger graphs, where arrays over every vertex would cost more than the
    /// search (a Warframe map of 62 M cells: 0.75 GB) and the search reaches a corridor.
    Paged {
        pages: Vec<Option<Box<[f64]>>>,
        open: BinaryHeap<Reverse<(u64, u32)>>,
    },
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
        #[expect(
            clippy::cast_possible_truncation,
            reason = "vertex ids are below u32::MAX (the graph stores them as u32)"
        )]
        let goal32 = goal as u32;
        let search = if sparse {
            let mut pages = vec![None; n.div_ceil(LAZY_PAGE)];
            *page_slot(&mut pages, goal) = 0.0;
            Backward::Paged {
                pages,
                open: BinaryHeap::from([Reverse((first, goal32))]),
            }
        } else {
            let mut dist = vec![f64::INFINITY; n];
            dist[goal] = 0.0;
            let mut open = OpenList::default();
            open.push_or_decrease(first, goal32);
            Backward::Dense {
                dist,
                closed: vec![0; n.div_ceil(64)],
                open,
            }
        };
        Self {
            start,
            search,
            settled: 0,
        }
    }

    /// The cost from `v` to the goal, searching on until `v` is closed.
    pub fn at<const D: usize, G: BaseGraph<D>>(&mut self, graph: &G, v: usize) -> f64 {
        let start = self.start;
        match &mut self.search {
            Backward::Dense { dist, closed, open } => {
                let is_closed = |closed: &[u64], v: usize| closed[v / 64] >> (v % 64) & 1 == 1;
                while !is_closed(closed, v) {
                    let Some(u) = open.pop() else {
                        return f64::INFINITY;
                    };
                    let u = u as usize;
                    closed[u / 64] |= 1 << (u % 64);
                    self.settled += 1;
                    let d = dist[u];
                    Reversed(graph).for_each_successor(u, &mut |p, w| {
                        let nd = d + w;
                        if nd < dist[p] && !is_closed(closed, p) {
                            dist[p] = nd;
                            #[expect(
                                clippy::cast_possible_truncation,
                                reason = "vertex ids are below u32::MAX (the graph stores them as u32)"
                            )]
                            open.push_or_decrease(
                                (nd + graph.octile(p, start)).to_bits(),
                                p as u32,
                            );
                        }
                    });
                }
                dist[v]
            }
            Backward::Paged { pages, open } => {
                let get = |pages: &[Option<Box<[f64]>>], v: usize| {
                    pages[v / LAZY_PAGE]
                        .as_ref()
                        .map_or(f64::INFINITY, |p| p[v % LAZY_PAGE])
                };
                loop {
                    let d = get(pages, v);
                    if d.is_sign_negative() {
                        return -d;
                    }
                    let Some(Reverse((_, u))) = open.pop() else {
                        return f64::INFINITY;
                    };
                    let slot = page_slot(pages, u as usize);
                    if slot.is_sign_negative() {
                        continue; // closed already: a stale entry
                    }
                    let d = *slot;
                    *slot = -d;
                    self.settled += 1;
                    Reversed(graph).for_each_successor(u as usize, &mut |p, w| {
                        let nd = d + w;
                        let slot = page_slot(pages, p);
                        if !slot.is_sign_negative() && nd < *slot {
                            *slot = nd;
                            #[expect(
                                clippy::cast_possible_truncation,
                                reason = "vertex ids are below u32::MAX (the graph stores them as u32)"
                            )]
                            open.push(Reverse(((nd + graph.octile(p, start)).to_bits(), p as u32)));
                        }
                    });
                }
            }
        }
    }

    /// Vertices closed so far.
    #[must_use]
    pub fn settled(&self) -> usize {
        self.settled
    }

    /// Bytes held.
    #[must_use]
    pub fn bytes(&self) -> usize {
        match &self.search {
            Backward::Dense { dist, closed, open } => {
                dist.len() * 8 + closed.len() * 8 + open.capacity_bytes()
            }
            Backward::Paged { pages, open } => {
                pages.iter().flatten().count() * LAZY_PAGE * 8
                    + pages.len() * 8
                    + open.capacity() * 16
            }
        }
    }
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
        dijkstra(&Reversed(g), goal)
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

/// The least cost from `source` to every vertex of `g` (∞ where unreachable) by Dijkstra,
/// over the enumerator's 4-ary open list with decrease-key (distances ≥ 0 order like their
/// IEEE bits). Over a [`Reversed`] graph: the cost from every vertex to `source`.
fn dijkstra(g: &impl Successors, source: usize) -> Vec<f64> {
    let mut dist = vec![f64::INFINITY; g.vertex_count()];
    dist[source] = 0.0;
    let mut open = OpenList::default();
    #[expect(
        clippy::cast_possible_truncation,
        reason = "vertex ids are below u32::MAX (the graph stores them as u32)"
    )]
    open.push_or_decrease(0.0f64.to_bits(), source as u32);
    while let Some(v) = open.pop() {
        let v = v as usize;
        let d = dist[v];
        g.for_each_successor(v, &mut |u, w| {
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
    match h.resolve(g.vertex_count()) {
        Heuristic::Zero => vec![0.0; g.vertex_count()],
        Heuristic::Euclidean => {
            let q = g.position(goal);
            (0..g.vertex_count())
                .map(|v| (g.position(v) - q).norm())
                .collect()
        }
        Heuristic::Octile => (0..g.vertex_count()).map(|v| g.octile(v, goal)).collect(),
        Heuristic::Exact | Heuristic::Auto | Heuristic::Lazy => cost_to_go(g, goal),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::{Connectivity, Lattice};
    use crate::lattice_builder::LatticeBuilder;
    use chi_core::prelude::Point;

    /// The heap-free sweep and Dijkstra agree bit for bit on a space-time lattice with
    /// blocked cells (2-D space + time, waits and diagonal moves), for every goal vertex.
    #[test]
    fn sweep_equals_dijkstra_on_a_space_time_lattice() {
        let lat = LatticeBuilder::new(
            Point::<3>::zeros(),
            Point::<3>::new(6.0, 5.0, 7.0),
            [6, 5, 8],
        )
        .space_time(0.7)
        .build(|p: &Point<3>| (p.x - 3.0).powi(2) + (p.y - 2.5 + 0.3 * p.z).powi(2) > 1.2);
        let n = lat.vertex_count();
        assert!((0..n).all(|u| lat.out_edges(u).all(|(_, v, _)| v > u)));
        let mut reached = 0;
        for goal in (0..n).step_by(7) {
            let (a, b) = (sweep(&lat, goal), dijkstra(&Reversed(&lat), goal));
            assert_eq!(
                a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                b.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                "goal {goal}"
            );
            reached += a.iter().filter(|x| x.is_finite() && **x > 0.0).count();
        }
        assert!(reached > n, "the goals are reached from many vertices");
    }

    /// The lazy backward A* gives the exact table's values at every vertex, asked in any
    /// order (vertices the goal cannot be reached from: ∞), on a 2-D lattice with a wall
    /// and pillars, from several starts and goals.
    #[test]
    fn lazy_exact_equals_the_exact_table() {
        let lat = Lattice::<2>::new(
            Point::<2>::zeros(),
            Point::<2>::new(30.0, 20.0),
            [30, 20],
            Connectivity::Full,
            |p: &Point<2>| {
                let wall = (p.x - 15.0).abs() < 1.0 && p.y > 4.0;
                let pillar = ((p.x * 0.7).sin() * (p.y * 0.9).cos()) > 0.8;
                !(wall || pillar)
            },
        );
        let n = lat.vertex_count();
        // Both storages: arrays over every vertex, and the pages and heap of graphs beyond
        // AUTO_EXACT_VERTICES.
        for sparse in [false, true] {
            for (start, goal) in [(0, n - 1), (n / 3, 7), (n - 1, n / 2)] {
                let table = cost_to_go(&lat, goal);
                let mut lazy = LazyExact::with_storage(&lat, start, goal, sparse);
                // The start first (the corridor), then the rest scattered.
                let order = std::iter::once(start).chain((0..n).map(|i| (i * 7919) % n));
                for v in order {
                    let (a, b) = (lazy.at(&lat, v), table[v]);
                    assert!(
                        a.to_bits() == b.to_bits() || (a - b).abs() <= 1e-12 * b.abs(),
                        "sparse {sparse}, vertex {v}: lazy {a}, table {b}"
                    );
                }
                assert!(lazy.settled() <= n);
            }
        }
    }
}
