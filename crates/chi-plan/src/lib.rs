//! # chi-plan — the facade of chi
//!
//! Reads the JSON inputs of the `chi-plan` command-line tool, runs chi-core on them and
//! writes JSON results: [`chi_command`] (χ of chains against singularities, `chi-plan chi`)
//! and [`planner`] with [`scene`] (the k cheapest classes on a lattice, `chi-plan plan`).

pub mod chi_command;
pub mod planner;
pub mod scene;

use std::fmt;

/// A failure with the place in the input it concerns, shown as one line: `path: message`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputError {
    /// Where in the input (a JSON path like `singularities[2].polyline`), or empty.
    pub path: String,
    /// What is wrong.
    pub message: String,
}

impl InputError {
    /// An error at `path`.
    pub fn new(path: impl Into<String>, message: impl fmt::Display) -> Self {
        Self {
            path: path.into(),
            message: message.to_string(),
        }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let msg = self.message.replace('\n', " ");
        if self.path.is_empty() {
            write!(f, "{msg}")
        } else {
            write!(f, "{}: {msg}", self.path)
        }
    }
}

impl std::error::Error for InputError {}
