//! # chi-plan — the facade of chi
//!
//! Wires the crates together, low → high: [`scene`] (the JSON format, serde types) is
//! lowered by [`lower`] (every check: a validated [`lower::Scene`]), built once into a
//! lattice, skeletons and class keys, and planned on many times by [`planner`]; [`verify`]
//! checks χ of returned paths afresh, [`output`] holds what a plan returns and its formats.
//! [`session`] is the one facade the skins hold (the command line in the chi-cli crate, the
//! C ABI, the Python module): a scene, its planner of whichever dimension, query overrides
//! and obstacle moves. Besides: [`layers`] (what pictures draw of a planner's scene),
//! [`chi_command`] (χ of given chains), [`map`] (map files) and [`scenario`] (benchmark
//! scenario files).
//!
//! ```
//! use chi_plan::{planner::Planner, scene};
//! let spec = scene::parse(r#"{
//!     "workspace": {"min": [0, 0], "max": [10, 10]}, "grid": {"cells": [20, 20]},
//!     "obstacles": [{"type": "ball", "center": [5.25, 5.25], "radius": 1.5}],
//!     "start": [1, 5], "goal": [9, 5], "query": {"k": 2} }"#).unwrap();
//! let out = Planner::<2>::new(&spec).unwrap().plan(&spec.start, &spec.goal, &spec.query).unwrap();
//! // Above or below the disc: two classes, equally expensive by symmetry, keys one apart.
//! assert_eq!(out.classes.len(), 2);
//! assert!((out.classes[0].cost - out.classes[1].cost).abs() < 1e-9);
//! assert_eq!((out.classes[0].class[0] - out.classes[1].class[0]).abs(), 1);
//! ```

mod build;
pub mod chi_command;
pub mod holes;
pub mod layers;
pub mod lower;
pub mod map;
pub mod output;
pub mod planner;
mod potentials;
pub mod scenario;
pub mod scene;
pub mod session;
mod smooth;
pub mod verify;

use std::fmt;

/// What kind of failure an [`InputError`] is, for callers that act on it (the C ABI maps
/// each to a status); new kinds may be added.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The input is malformed, inconsistent or names something impossible (most errors).
    Invalid,
    /// An index or a count is out of range (an obstacle the scene does not list).
    OutOfRange,
    /// A value was asked for whose integral did not converge: no value is given rather
    /// than one with an error bar that does not hold.
    NotConverged,
}

/// A failure with the place in the input it concerns, shown as one line: `path: message`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputError {
    /// What kind of failure.
    pub kind: ErrorKind,
    /// Where in the input (a JSON path like `singularities[2].polyline`), or empty.
    pub path: String,
    /// What is wrong.
    pub message: String,
}

impl InputError {
    /// An [`ErrorKind::Invalid`] error at `path`.
    pub fn new(path: impl Into<String>, message: impl fmt::Display) -> Self {
        Self::of_kind(ErrorKind::Invalid, path, message)
    }

    /// An [`ErrorKind::OutOfRange`] error at `path`.
    pub fn out_of_range(path: impl Into<String>, message: impl fmt::Display) -> Self {
        Self::of_kind(ErrorKind::OutOfRange, path, message)
    }

    /// An error of `kind` at `path`.
    pub fn of_kind(kind: ErrorKind, path: impl Into<String>, message: impl fmt::Display) -> Self {
        Self {
            kind,
            path: path.into(),
            message: message.to_string(),
        }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // One line whatever the input held: a JSON key may contain a newline, and both the
        // path and serde's message quote it.
        let one_line = |t: &str| t.replace(['\n', '\r'], " ");
        let msg = one_line(&self.message);
        if self.path.is_empty() {
            write!(f, "{msg}")
        } else {
            write!(f, "{}: {msg}", one_line(&self.path))
        }
    }
}

impl std::error::Error for InputError {}

/// Parses JSON into `T`, reporting the JSON path of a type error or unknown field
/// (e.g. `obstacles[2].type`), with serde_json's line and column.
///
/// # Errors
/// An [`InputError`] at the offending path.
pub fn parse_json<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, InputError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        InputError::new(
            if path == "." { String::new() } else { path },
            e.into_inner(),
        )
    })
}

/// The largest coordinate or length magnitude an input may hold: 1e15. Beyond it, squared
/// distances in the χ closed forms and predicates overflow or lose every digit that tells a
/// path from an obstacle (a fuzzed workspace reaching −1e300 made simplices degenerate).
pub const MAX_COORDINATE: f64 = 1e15;

/// Checks that every coordinate at `path` is finite and within ±[`MAX_COORDINATE`].
///
/// # Errors
/// An [`InputError`] at `path` otherwise.
pub fn check_coordinates(v: &[f64], path: &str) -> Result<(), InputError> {
    if v.iter().any(|x| !x.is_finite()) {
        return Err(InputError::new(path, "coordinates must be finite"));
    }
    if v.iter().any(|x| x.abs() > MAX_COORDINATE) {
        return Err(InputError::new(
            path,
            format!("coordinates must lie within ±{MAX_COORDINATE:e}"),
        ));
    }
    Ok(())
}

/// A point of R^D from a JSON coordinate list at `path`; `d_from` says where D was read
/// (for the message).
///
/// # Errors
/// An [`InputError`] for a wrong length or a non-finite coordinate.
pub fn point<const D: usize>(
    v: &[f64],
    path: &str,
    d_from: &str,
) -> Result<chi_core::prelude::Point<D>, InputError> {
    if v.len() != D {
        return Err(InputError::new(
            path,
            format!(
                "expected {D} coordinates (D = {D} from {d_from}), found {}",
                v.len()
            ),
        ));
    }
    check_coordinates(v, path)?;
    Ok(chi_core::prelude::Point::<D>::from_column_slice(v))
}
