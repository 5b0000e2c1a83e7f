//! The `chi-plan` command-line tool (`chi_cli::cli`). With no arguments it plans the embedded
//! default scene, so `cargo run --release` at the top of the workspace runs the main job.

fn main() -> std::process::ExitCode {
    chi_cli::cli::main()
}
