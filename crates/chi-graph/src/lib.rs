//! # chi-graph — the χ-augmented graph and the k-cheapest-classes enumerator
//!
//! * [`graph`]: the base-graph abstraction (dense vertex and edge indices, edge geometry)
//!   and a CSR graph built from a successor closure;
//! * [`lattice`]: the D-dimensional uniform lattice over free cells;
//! * [`edge_keys`]: memoised integer crossing deltas of edges (from chi-core);
//! * [`heuristic`]: Euclidean and exact (backward Dijkstra) heuristics;
//! * [`enumerator`]: weighted A* over (vertex, class key) states, yielding classes in cost
//!   order with bounds on cost, expansions and memory.

pub mod edge_keys;
pub mod enumerator;
pub mod graph;
pub mod heuristic;
pub mod lattice;

/// The items most programs need.
pub mod prelude {
    pub use crate::edge_keys::EdgeKeys;
    pub use crate::enumerator::{
        ClassEnumerator, ClassKey, PathClass, Query, SearchStats, StopReason,
    };
    pub use crate::graph::{BaseGraph, CsrGraph};
    pub use crate::heuristic::Heuristic;
    pub use crate::lattice::{Connectivity, Lattice, LocateError};
}
