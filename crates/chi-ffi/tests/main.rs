//! chi-ffi's integration tests in one binary, one module per file: the crate and its
//! dependencies are linked once instead of once per file (CI time). Run one file's tests
//! with `cargo test -p chi-ffi --test integration <module>::`.
//! The fuzz harness (`fuzz_abi.rs`) stays its own binary: CI runs it in release.

mod abi;
mod abi_threads;
mod c_examples;
mod regression_wrapping_lengths;
