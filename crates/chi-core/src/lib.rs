//! # chi-core — the χ homotopy-class invariant in any dimension
//!
//! Singularities S (skeletons of obstacles) are oriented simplicial (D − N)-cycles in R^D;
//! candidate chains are (N − 1)-dimensional (paths for N = 2). The paper's form ψ_S integrates
//! over a chain to χ_S; over a closed chain χ is an integer, the intersection number of S with
//! any N-chain the candidate bounds (Gauss linking number, winding number, Gauss's law).
//!
//! * [`invariant`]: χ of chains, by exact closed forms (D = 2, D = 3) or the paper's general
//!   quadrature (any D, N), with error estimates;
//! * [`class_key`]: integer class keys for paths — exact signed crossing counts with a
//!   spanning chain of each component, plus the potential that turns them into χ;
//! * [`predicates`]: the exact orientation tests behind the keys.
//!
//! ```
//! use chi_core::prelude::*;
//! use std::f64::consts::TAU;
//! // A unit ring in the xy-plane and a loop threading it once: χ = ±1 (Ampère's law).
//! let ring: Vec<Point<3>> = (0..64)
//!     .map(|i| { let t = f64::from(i) / 64.0 * TAU; Point::<3>::new(t.cos(), t.sin(), 0.0) })
//!     .collect();
//! let s = Singularity::closed_polyline(&ring).unwrap();
//! let lp: Vec<Point<3>> = (0..64)
//!     .map(|i| { let t = f64::from(i) / 64.0 * TAU; Point::<3>::new(1.0 + t.cos(), 0.0, t.sin()) })
//!     .collect();
//! let chain = Chain::polyline(&lp, true).unwrap();
//! let chi = chi(&chain, &[s], &ChiOptions::default()).unwrap();
//! assert!((chi[0].value.abs() - 1.0).abs() < 1e-9);
//! ```

pub mod bvh;
pub mod chain;
pub mod class_key;
pub mod distance;
pub mod error;
pub mod intersection;
pub mod invariant;
pub mod predicates;
pub mod product;
pub mod quadrature;
pub mod simplex;
pub mod singularity;
pub mod solid_angle;

/// The items most programs need.
pub mod prelude {
    pub use crate::chain::Chain;
    pub use crate::class_key::{ClassKeys, Crossing, KeyOptions};
    pub use crate::error::ChiError;
    pub use crate::invariant::{ChiOptions, Evaluation, Method, chi, chi_component, evaluation};
    pub use crate::quadrature::Estimate;
    pub use crate::simplex::{Point, Simplex};
    pub use crate::singularity::Singularity;
}

pub use prelude::*;
