//! # chi-core — the χ homotopy-class invariant in any dimension
//!
//! Singularities S (skeletons of obstacles) are oriented simplicial (D − N)-cycles in R^D;
//! candidate chains are (N − 1)-dimensional (paths for N = 2). The paper's form ψ_S integrates
//! over a chain to χ_S; over a closed chain χ is an integer, the intersection number of S with
//! any N-chain the candidate bounds (Gauss linking number, winding number, Gauss's law).
//!
//! Two doors, as parry has `query` and `query::details`: [`prelude`] holds what programs use
//! — singularities, chains, [`chi`] (exact closed forms in D = 2 and 3, exact
//! intersection numbers for closed chains, the paper's quadrature with error estimates
//! otherwise) and [`ClassKeys`] (integer class keys for paths: exact
//! signed crossings with a spanning chain of each component, plus the potential that turns
//! them into χ); [`details`] the specific evaluators underneath, for tests, benches and
//! oracles. The modules themselves are private.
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

mod bvh;
mod chain;
mod class_key;
mod distance;
mod error;
mod intersection;
mod invariant;
mod predicates;
mod product;
mod quadrature;
mod schlafli;
mod simplex;
mod singularity;
mod solid_angle;

/// The items most programs need.
pub mod prelude {
    pub use crate::chain::Chain;
    pub use crate::class_key::{ClassKeys, Crossing, KeyOptions};
    pub use crate::error::ChiError;
    pub use crate::invariant::{ChiOptions, Evaluation, Method, chi, chi_component, evaluation};
    pub use crate::quadrature::{Estimate, QuadratureOptions};
    pub use crate::simplex::{Point, Simplex};
    pub use crate::singularity::Singularity;
}

pub use prelude::*;

/// The specific evaluators under [`chi`] and the keys, each with its own
/// contract: the closed forms and the simplex quadrature of solid angles, the exact
/// intersection number of a closed chain, distances between simplices, exact orientation
/// predicates and the BVH over simplices.
pub mod details {
    pub use crate::bvh::{Aabb, Bvh};
    pub use crate::distance::simplex_distance;
    pub use crate::intersection::chi_intersection;
    pub use crate::predicates::det_sign;
    pub use crate::product::{Staircase, staircase};
    pub use crate::quadrature::{MAX_DIM, integrate_simplex};
    pub use crate::schlafli::tetrahedron_4d;
    pub use crate::simplex::MAX_COORDINATE;
    pub use crate::solid_angle::{
        CLOSED_FORM_ULPS, closed_form_error, segment_pair_3d, simplex_quadrature, sphere_area,
        triangle_3d,
    };
}
