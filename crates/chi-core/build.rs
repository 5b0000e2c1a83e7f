//! Empty: chi-core's build-dependencies exist for feature unification only (see Cargo.toml).

fn main() {}
