//! obstacles's integration tests in one binary, one module per file: the crate and its
//! dependencies are linked once instead of once per file (CI time). Run one file's tests
//! with `cargo test -p obstacles --test integration <module>::`.

mod betti;
mod skeletons;
mod swept;
mod voxel_skeletons;
