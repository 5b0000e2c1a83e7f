//! # chi-graph — the χ-augmented graph and the k-cheapest-classes enumerator
//!
//! * [`augmented`]: the χ-augmented graph (base graph, class keys, edge memo) and the
//!   search in pathfinding's style, [`k_classes`](augmented::k_classes) and
//!   [`k_classes_collect`](augmented::k_classes_collect);
//! * [`graph`]: the base-graph abstraction (dense vertex and edge indices, edge geometry)
//!   and a CSR graph built from a successor closure;
//! * [`lattice`]: the D-dimensional uniform lattice over free cells, shaped and built by
//!   [`lattice_builder`] (static or space-time, box rule or exact edge rule, CSR or
//!   implicit);
//! * [`edge_keys`]: memoised integer crossing deltas of edges (from chi-core);
//! * [`heuristic`]: Euclidean, octile and exact heuristics (the exact one a Dijkstra over
//!   the [`reversed`] graph);
//! * [`query`]: what a search looks for ([`query::ClassFilters`]) and when it stops
//!   ([`query::Limits`]);
//! * [`enumerator`]: weighted A* over (vertex, class key) states, yielding classes in cost
//!   order with bounds on cost, expansions and memory.
//!
//! ```
//! use chi_core::prelude::*;
//! use chi_graph::prelude::*;
//! // A 9 × 9 grid with a blocked centre cell holding a puncture (a point singularity).
//! let hole = Point::<2>::new(4.5, 4.5);
//! let lat = Lattice::<2>::new(Point::<2>::zeros(), Point::<2>::new(9.0, 9.0), [9, 9],
//!     Connectivity::Full, |c| (c - hole).norm() > 0.6);
//! let keys = ClassKeys::new(&[Singularity::point(hole, 1.0).unwrap()], KeyOptions::default()).unwrap();
//! let (s, g) = (lat.locate(&Point::<2>::new(0.5, 4.5)).unwrap(), lat.locate(&Point::<2>::new(8.5, 4.5)).unwrap());
//! let mut memo = EdgeKeys::new(lat.edge_count());
//! let q = Query { k: 4, ..Query::default() };
//! let classes: Vec<PathClass> = ClassEnumerator::new(&lat, &keys, &mut memo, s, g, &q).collect();
//! // Above, below, and once around in each direction: winding numbers differ by integers.
//! assert_eq!(classes.len(), 4);
//! for c in &classes {
//!     assert!(((c.chi[0] - classes[0].chi[0]) - (c.class[0] - classes[0].class[0]) as f64).abs() < 1e-12);
//! }
//! ```

pub mod augmented;
mod divide;
pub mod edge_keys;
pub mod enumerator;
pub mod graph;
pub mod grid;
pub mod heuristic;
mod key_space;
pub mod lattice;
pub mod lattice_builder;
mod open_list;
pub mod query;
mod reachability;
pub mod reversed;
mod state_store;
mod tiles;
pub use state_store::DENSE_BUDGET;

/// The items most programs need.
pub mod prelude {
    pub use crate::augmented::{AugmentedGraph, k_classes, k_classes_collect};
    pub use crate::edge_keys::EdgeKeys;
    pub use crate::enumerator::{
        ClassEnumerator, ClassKey, PathClass, ReferenceError, SearchBuffers, SearchStats,
        StopReason, reference_key,
    };
    pub use crate::graph::{BaseGraph, CsrGraph};
    pub use crate::grid::{AnyLattice, GridGraph};
    pub use crate::heuristic::{CostToGo, Heuristic};
    pub use crate::lattice::{Connectivity, Lattice, LocateError, free_mask};
    pub use crate::lattice_builder::LatticeBuilder;
    pub use crate::query::{ClassFilters, Limits, Query, StateStorage};
    pub use crate::reversed::{Reversed, Successors};
}
