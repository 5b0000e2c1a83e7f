//! chi's fuzz kit (not published): input generators for the fuzz harnesses
//! (`fuzz/tests/fuzz_inputs.rs`, `crates/chi-ffi/tests/fuzz_abi.rs`) — corpus texts under
//! [`mutation`] with words from the format's own [`vocabulary`](mod@vocabulary), and [`structured`] scenes and
//! χ inputs built from numbers chosen to break things — and the [`budget`] they run under.
//! Driven by proptest so that a failing input shrinks to a small one and is printed.
//!
//! Budget: `CHI_FUZZ_CASES` cases per harness (default 200, what `cargo test` runs), and
//! optionally `CHI_FUZZ_SECONDS`, after which the remaining cases are skipped; at least
//! `CHI_FUZZ_MIN_CASES` must have run by then ([`run_harness`]). A case running longer than
//! `CHI_FUZZ_SLOW` seconds (20) fails its harness, and one running four times that ends the
//! process.
#![allow(
    clippy::must_use_candidate,
    clippy::missing_panics_doc,
    reason = "a test kit: the harnesses use every value, and a panic is how a harness fails"
)]

pub mod budget;
pub mod corpus;
pub mod mutation;
pub mod structured;
pub mod vocabulary;

pub use budget::{cases, config, deadline, min_cases, note_input, run_harness, watchdog};
pub use corpus::{chi_corpus, chi_words, corpus, root, scene_corpus, scene_words};
pub use mutation::{Edit, NASTY, edit, mutate, mutated};
pub use structured::{chi_input, keep_cheap, scene};
pub use vocabulary::vocabulary;
