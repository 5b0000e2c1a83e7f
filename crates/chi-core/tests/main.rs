//! chi-core's integration tests in one binary, one module per file: the crate and its
//! dependencies are linked once instead of once per file (CI time). Run one file's tests
//! with `cargo test -p chi-core --test integration <module>::`.

mod box_query;
mod common;
mod intersection;
mod near_components;
mod schlafli;
