//! Nothing but a home for `tests/header.rs`: the check that `crates/chi-ffi/include/chi_plan.h`
//! is what cbindgen generates from chi-ffi's sources now. Regenerate the header with
//! `CHI_BLESS=1 cargo test -p chi-ffi-header`.
