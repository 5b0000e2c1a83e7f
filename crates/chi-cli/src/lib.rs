//! # chi-cli — the `chi-plan` command line
//!
//! A skin over [`chi_plan::session`], like the C ABI and the Python module: [`cli`] (the
//! subcommands and their arguments), [`render`] (pictures of a planner's scene and its
//! classes, plotters), [`progress`] (the terminal spinner), [`map_command`] (`map-info`),
//! and the measurement table [`bench`](mod@bench) with its real-map rows [`bench_maps`] (against
//! pathfinding's A* and Yen). A crate of its own so that the planner and the other skins
//! build without plotters, fonts or clap.

pub mod bench;
pub mod bench_maps;
pub mod cli;
pub mod map_command;
pub mod progress;
pub mod render;
