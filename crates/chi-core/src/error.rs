//! Typed errors for everything chi-core can reject.

use thiserror::Error;

/// Why a singularity, chain or χ evaluation was rejected.
///
/// Every variant renders as one human-readable line that names the offending simplex or face,
/// so that the command-line face can print it unchanged.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ChiError {
    /// A component or chain has no simplices.
    #[error("{what} is empty")]
    Empty {
        /// What was empty (e.g. "singularity", "chain").
        what: &'static str,
    },
    /// A coordinate is NaN or infinite.
    #[error("simplex {simplex}, vertex {vertex} has a non-finite coordinate")]
    NonFinite {
        /// Index of the simplex in its component or chain.
        simplex: usize,
        /// Index of the vertex in the simplex.
        vertex: usize,
    },
    /// Two simplices of one component or chain have different dimensions.
    #[error("simplex {simplex} has dimension {found}, expected {expected} like the others")]
    MixedDimension {
        /// Index of the offending simplex.
        simplex: usize,
        /// The dimension of the first simplex.
        expected: usize,
        /// The dimension of this one.
        found: usize,
    },
    /// A simplex has more vertices than the ambient space allows or is otherwise malformed.
    #[error("simplex {simplex}: {reason}")]
    BadSimplex {
        /// Index of the offending simplex.
        simplex: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// A simplex is degenerate: repeated vertices, zero length, zero area, …
    #[error("simplex {simplex} is degenerate ({reason})")]
    DegenerateSimplex {
        /// Index of the offending simplex.
        simplex: usize,
        /// Which measure vanished.
        reason: String,
    },
    /// The boundary of a singularity component does not cancel: it is not a cycle.
    #[error(
        "singularity is not closed: face {face} appears with net orientation {net} (first in simplex {simplex}); a singularity must be boundaryless"
    )]
    OpenBoundary {
        /// The face, as its vertex coordinates.
        face: String,
        /// The net signed count of the face (non-zero).
        net: i64,
        /// A simplex that contains the face.
        simplex: usize,
    },
    /// A chain given as closed (or evaluated by intersection) is not a cycle: a face of its
    /// simplices lacks its opposite.
    #[error(
        "chain is not closed: face {face} appears with net orientation {net} (first in simplex {simplex}); χ by intersection needs a cycle (every face matched by an opposite one)"
    )]
    OpenChain {
        /// The face, as its vertex coordinates.
        face: String,
        /// The net signed count of the face (non-zero).
        net: i64,
        /// A simplex that contains the face.
        simplex: usize,
    },
    /// An open polyline was given as a singularity.
    #[error(
        "an open polyline cannot be a singularity: its ends {first} and {last} are a boundary; close it"
    )]
    OpenPolyline {
        /// The first point.
        first: String,
        /// The last point.
        last: String,
    },
    /// The simplices of one component fall into several connected pieces.
    #[error(
        "singularity component is not connected: simplex {simplex} shares no vertex with simplex 0; give each piece as its own component"
    )]
    Disconnected {
        /// A simplex outside the piece that holds simplex 0.
        simplex: usize,
    },
    /// The dimensions of chain and singularity do not add up to D − 1.
    #[error(
        "dimension mismatch: chain simplices have dimension {chain_dim} (N = {n}) but singularity {component} has simplex dimension {singularity_dim}; in R^{d} it must be D − N = {expected}"
    )]
    DimensionMismatch {
        /// Ambient dimension D.
        d: usize,
        /// Chain simplex dimension N − 1.
        chain_dim: usize,
        /// N.
        n: usize,
        /// Index of the singularity component.
        component: usize,
        /// Its simplex dimension.
        singularity_dim: usize,
        /// D − N.
        expected: usize,
    },
    /// A chain simplex meets (or comes within the stated tolerance of) a singularity, where χ
    /// is undefined.
    #[error(
        "chain simplex {chain_simplex} touches singularity {component} (simplex {singularity_simplex}) at distance {distance:e} ≤ tolerance {tolerance:e}: χ is undefined there"
    )]
    TouchesSingularity {
        /// Index of the chain simplex (edge) in its chain.
        chain_simplex: usize,
        /// Index of the singularity component.
        component: usize,
        /// Index of the singularity simplex.
        singularity_simplex: usize,
        /// The distance found.
        distance: f64,
        /// The tolerance in force.
        tolerance: f64,
    },
    /// Class keys are defined only for paths (N = 2).
    #[error("{0}")]
    Unsupported(String),
}
