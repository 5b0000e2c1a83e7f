//! The workspace's integration tests in one binary, one module per file: the planner's
//! generic code is compiled and linked once instead of once per file (CI time). Run one
//! file's tests with `cargo test --test integration <module>::`, e.g.
//! `cargo test --test integration paper_d5::`. The fuzz harness (`fuzz/tests/fuzz_inputs.rs`)
//! stays its own binary: CI runs it in release with its own case budget.

mod adversarial;
mod bad_input;
mod benchmark_optima;
mod chi_closed_loops;
mod class_keys;
mod cli;
mod cli_bench;
mod cli_plan;
mod common;
mod concurrency;
mod dao_maps;
mod error_table;
mod hole_filter;
mod many_holes;
mod map_errors;
mod map_formats;
mod paper_d5;
mod pictures;
mod properties;
mod quadrature_calibration;
mod regression;
mod smoothing;
mod state_storage;
mod swept_collision;
mod torus_three_ways;
mod voxel_skeleton;
