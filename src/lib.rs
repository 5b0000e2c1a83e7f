//! # chi — homotopy-aware path planning
//!
//! The umbrella crate: it re-exports [`chi_core`] (the χ invariant); the `chi-plan` binary,
//! `tests/`, `benches/` and `examples/` live here and exercise the workspace from the outside.
//!
//! ```
//! use chi::prelude::*;
//! // Two linked rings: a loop through a ring has χ = ±1 (its linking number).
//! let ring: Vec<Point<3>> = (0..64).map(|i| {
//!     let a = f64::from(i) / 64.0 * std::f64::consts::TAU;
//!     Point::<3>::new(a.cos(), a.sin(), 0.0)
//! }).collect();
//! let other: Vec<Point<3>> = (0..=64).map(|i| {
//!     let a = f64::from(i) / 64.0 * std::f64::consts::TAU;
//!     Point::<3>::new(1.0 + a.cos(), 0.0, a.sin())
//! }).collect();
//! let s = Singularity::closed_polyline(&ring).unwrap();
//! let x = chi(&Chain::polyline(&other, false).unwrap(), &[s], &ChiOptions::default()).unwrap();
//! assert!((x[0].value.abs() - 1.0).abs() < 1e-9);
//! ```

pub use chi_core as core;
pub use chi_core::prelude;
