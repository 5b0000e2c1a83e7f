//! The χ-augmented graph, the paper's central object: a base graph, the class keys of its
//! singularities and the memo of its edges' crossing deltas. Its states are (vertex, class
//! key) and its edges the base graph's, with the same weights; a search on it meets the
//! goal once per homotopy class, in cost order.
//!
//! [`AugmentedGraph`] owns the three parts and keeps the memo across queries; the free
//! functions [`k_classes`] and [`k_classes_collect`] are the same search in the style of
//! pathfinding's `astar_bag` / `astar_bag_collect` (an iterator over borrowed parts, and a
//! one-call version that collects).

use chi_core::prelude::ClassKeys;

use crate::edge_keys::EdgeKeys;
use crate::enumerator::{ClassEnumerator, PathClass, SearchStats};
use crate::graph::BaseGraph;
use crate::query::Query;

/// A base graph augmented with class keys: search it with [`AugmentedGraph::classes`].
///
/// ```
/// use chi_core::prelude::*;
/// use chi_graph::prelude::*;
/// // A 9 × 9 grid around a puncture: the cheapest path above it and the cheapest below.
/// let hole = Point::<2>::new(4.5, 4.5);
/// let lattice = Lattice::<2>::new(Point::<2>::zeros(), Point::<2>::new(9.0, 9.0), [9, 9],
///     Connectivity::Full, |c| (c - hole).norm() > 0.6);
/// let keys = ClassKeys::new(&[Singularity::point(hole, 1.0).unwrap()], KeyOptions::default()).unwrap();
/// let (s, g) = (lattice.locate(&Point::<2>::new(0.5, 4.5)).unwrap(),
///               lattice.locate(&Point::<2>::new(8.5, 4.5)).unwrap());
/// let mut graph = AugmentedGraph::new(lattice, keys);
/// let q = Query { k: 2, ..Query::default() };
/// let two: Vec<PathClass> = graph.classes(s, g, &q).collect();
/// assert_eq!((two[0].class[0] - two[1].class[0]).abs(), 1);
/// // The edge deltas computed by the first query are reused by the next.
/// assert_eq!(graph.classes(s, g, &q).count(), 2);
/// ```
#[derive(Debug)]
pub struct AugmentedGraph<const D: usize, G> {
    graph: G,
    keys: ClassKeys<D>,
    memo: EdgeKeys,
}

impl<const D: usize, G: BaseGraph<D>> AugmentedGraph<D, G> {
    /// `graph` augmented with the class keys `keys` (of the singularities its paths wind
    /// around), with an empty edge memo.
    pub fn new(graph: G, keys: ClassKeys<D>) -> Self {
        let memo = EdgeKeys::new(graph.edge_count());
        Self { graph, keys, memo }
    }

    /// The base graph.
    pub fn graph(&self) -> &G {
        &self.graph
    }

    /// The class keys.
    pub fn keys(&self) -> &ClassKeys<D> {
        &self.keys
    }

    /// The memo of the edges' crossing deltas found so far.
    pub fn memo(&self) -> &EdgeKeys {
        &self.memo
    }

    /// The classes from `start` to `goal` in cost order, as [`k_classes`] finds them, with
    /// this graph's memo (kept for the next query).
    pub fn classes(
        &mut self,
        start: usize,
        goal: usize,
        query: &Query,
    ) -> ClassEnumerator<'_, D, G> {
        ClassEnumerator::new(&self.graph, &self.keys, &mut self.memo, start, goal, query)
    }

    /// The parts, for a search set up by hand ([`ClassEnumerator::with_heuristic`]).
    pub fn parts_mut(&mut self) -> (&G, &ClassKeys<D>, &mut EdgeKeys) {
        (&self.graph, &self.keys, &mut self.memo)
    }
}

/// The classes of paths from `start` to `goal` in `graph` around the singularities of `keys`,
/// cheapest first, one path each, as an iterator (see [`ClassEnumerator`]). `memo` holds the
/// edges' crossing deltas: pass the same one to later queries on the same graph and keys.
pub fn k_classes<'a, const D: usize, G: BaseGraph<D>>(
    graph: &'a G,
    keys: &'a ClassKeys<D>,
    memo: &'a mut EdgeKeys,
    start: usize,
    goal: usize,
    query: &Query,
) -> ClassEnumerator<'a, D, G> {
    ClassEnumerator::new(graph, keys, memo, start, goal, query)
}

/// [`k_classes`] run to its end (up to `query.k` classes) with a fresh memo: the classes and
/// the search's statistics.
pub fn k_classes_collect<const D: usize, G: BaseGraph<D>>(
    graph: &G,
    keys: &ClassKeys<D>,
    start: usize,
    goal: usize,
    query: &Query,
) -> (Vec<PathClass>, SearchStats) {
    let mut memo = EdgeKeys::new(graph.edge_count());
    let mut it = k_classes(graph, keys, &mut memo, start, goal, query);
    let found: Vec<PathClass> = it.by_ref().collect();
    (found, it.stats())
}

#[cfg(test)]
mod tests {
    use chi_core::prelude::*;

    use super::*;
    use crate::enumerator::ClassKey;
    use crate::lattice::{Connectivity, Lattice};

    #[test]
    fn the_three_entry_points_find_the_same_classes() {
        // Two punctures on a 12 × 7 grid: the owning graph, the iterator over borrowed parts
        // and the collecting call must agree class for class.
        let holes = [Point::<2>::new(4.5, 3.5), Point::<2>::new(7.5, 3.5)];
        let lattice = Lattice::<2>::new(
            Point::<2>::zeros(),
            Point::<2>::new(12.0, 7.0),
            [12, 7],
            Connectivity::Full,
            |c| holes.iter().all(|h| (c - h).norm() > 0.6),
        );
        let sings: Vec<Singularity<2>> = holes
            .iter()
            .map(|&h| Singularity::point(h, 1.0).unwrap())
            .collect();
        let keys = ClassKeys::new(&sings, KeyOptions::default()).unwrap();
        let s = lattice.locate(&Point::<2>::new(0.5, 3.5)).unwrap();
        let g = lattice.locate(&Point::<2>::new(11.5, 3.5)).unwrap();
        let q = Query {
            k: 6,
            ..Query::default()
        };
        let (collected, stats) = k_classes_collect(&lattice, &keys, s, g, &q);
        let mut memo = EdgeKeys::new(lattice.edge_count());
        let iterated: Vec<PathClass> = k_classes(&lattice, &keys, &mut memo, s, g, &q).collect();
        let mut owned = AugmentedGraph::new(lattice.clone(), keys.clone());
        let first: Vec<PathClass> = owned.classes(s, g, &q).collect();
        let again: Vec<PathClass> = owned.classes(s, g, &q).collect();
        assert_eq!(collected.len(), 6, "{stats:?}");
        // Six classes (above or below each puncture, and windings), every key distinct.
        let mut keys_seen: Vec<ClassKey> = collected.iter().map(|c| c.class.clone()).collect();
        keys_seen.sort();
        keys_seen.dedup();
        assert_eq!(keys_seen.len(), 6);
        for other in [&iterated, &first, &again] {
            assert_eq!(other.len(), collected.len());
            for (a, b) in collected.iter().zip(other.iter()) {
                assert_eq!(a.class, b.class);
                assert!((a.cost - b.cost).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn any_lattice_as_one_graph_finds_what_each_storage_finds() {
        // AnyLattice's BaseGraph impl dispatches every call on the storage; a dispatch that
        // mixed up vertex numbering (CSR numbers free cells, the implicit grid all cells)
        // or edge ids would change the classes or their costs.
        let hole = Point::<2>::new(5.5, 4.5);
        let free = |c: &Point<2>| (c - hole).norm() > 1.2;
        let builder = crate::lattice_builder::LatticeBuilder::new(
            Point::<2>::zeros(),
            Point::<2>::new(11.0, 9.0),
            [11, 9],
        );
        let csr = builder.build(free);
        let mask: Vec<bool> = (0..11 * 9)
            .map(|i| {
                free(&Point::<2>::new(
                    f64::from(i % 11) + 0.5,
                    f64::from(i / 11) + 0.5,
                ))
            })
            .collect();
        let implicit = builder.build_implicit(&mask);
        let keys = ClassKeys::new(
            &[Singularity::point(hole, 1.0).unwrap()],
            KeyOptions::default(),
        )
        .unwrap();
        let q = Query {
            k: 5,
            ..Query::default()
        };
        let (a, b) = (Point::<2>::new(0.5, 4.5), Point::<2>::new(10.5, 4.5));
        let run = |g: &crate::grid::AnyLattice<2>| {
            let (s, t) = (g.locate(&a).unwrap(), g.locate(&b).unwrap());
            k_classes_collect(g, &keys, s, t, &q).0
        };
        let direct = {
            let (s, t) = (csr.locate(&a).unwrap(), csr.locate(&b).unwrap());
            k_classes_collect(&csr, &keys, s, t, &q).0
        };
        let through_csr = run(&crate::grid::AnyLattice::Csr(csr.clone()));
        let through_implicit = run(&crate::grid::AnyLattice::Implicit(implicit));
        assert_eq!(direct.len(), 5);
        for other in [&through_csr, &through_implicit] {
            assert_eq!(other.len(), direct.len());
            for (x, y) in direct.iter().zip(other.iter()) {
                assert_eq!(x.class, y.class);
                assert!((x.cost - y.cost).abs() < 1e-12, "{} vs {}", x.cost, y.cost);
            }
        }
    }
}
