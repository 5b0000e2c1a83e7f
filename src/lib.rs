//! # chi — homotopy-aware path planning
//!
//! The umbrella crate: it re-exports [`chi_core`] (the χ invariant) and, as they land, the
//! graph search and obstacle crates. Its `tests/`, `benches/` and `examples/` exercise the
//! library from the outside.

pub use chi_core as core;
pub use chi_core::prelude;
