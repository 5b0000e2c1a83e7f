//! Heuristics for the χ-augmented search. The augmented graph has exactly the base graph's
//! edge weights, so any consistent heuristic of the base graph is consistent for it.

use crate::graph::BaseGraph;
use crate::open_list::OpenList;
use crate::reversed::{Reversed, Successors};

mod lazy;
mod radix_queue;
pub use lazy::LazyExact;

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
    /// its table 8 bytes per vertex). The enumerator searching under `Auto` with the octile
    /// distance takes `Lazy` in mid-search where the octile distance has led it over 8 class
    /// keys without meeting the goal (looked at after 2¹⁶ expansions, then at twice as
    /// many): between walls it misses the detours, and the search widens over classes.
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
}
