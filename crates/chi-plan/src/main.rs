//! The `chi-plan` command-line tool. See `chi-plan --help`.

use std::io::Read;
use std::path::PathBuf;
use std::process::ExitCode;

use chi_core::prelude::*;
use chi_plan::planner::Planner;
use chi_plan::{InputError, chi_command, scene};
use clap::{Parser, Subcommand, ValueEnum};

/// Homotopy-aware path planning with the χ invariant.
#[derive(Parser)]
#[command(name = "chi-plan", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// χ of chains against singularities: reads JSON (a file, or - for stdin), prints JSON
    /// `{"chi": [[…]], "error": [[…]]}` with one row per chain and one column per component.
    Chi {
        /// The input file ({"singularities": [...], "chains": [...]}), or - for stdin.
        input: PathBuf,
        /// closed forms where they exist (D = 2, 3) or the general quadrature everywhere.
        #[arg(long, value_enum, default_value_t = MethodArg::Auto)]
        method: MethodArg,
        /// Target for the summed quadrature error estimate of each χ value.
        #[arg(long, default_value_t = 1e-8)]
        tolerance: f64,
        /// Pretty-print the JSON output.
        #[arg(long)]
        pretty: bool,
    },
    /// The k cheapest homotopy classes of paths from start to goal in a scene: reads a scene
    /// file (or - for stdin), prints JSON {"classes": [...], "stats": {...}}.
    Plan {
        /// The scene file (see README: workspace, grid, obstacles, start, goal, query).
        scene: PathBuf,
        /// Number of classes (overrides query.k).
        #[arg(long)]
        k: Option<usize>,
        /// Weighted A* inflation ε ≥ 1 (overrides query.epsilon).
        #[arg(long)]
        epsilon: Option<f64>,
        /// Pretty-print the JSON output.
        #[arg(long)]
        pretty: bool,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum MethodArg {
    Auto,
    Quadrature,
}

fn read_input(path: &PathBuf) -> Result<String, InputError> {
    if path.as_os_str() == "-" {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .map_err(|e| InputError::new("<stdin>", e))?;
        return Ok(s);
    }
    std::fs::read_to_string(path).map_err(|e| InputError::new(path.display().to_string(), e))
}

fn run(cli: Cli) -> Result<String, InputError> {
    match cli.command {
        Command::Chi {
            input,
            method,
            tolerance,
            pretty,
        } => {
            if !(tolerance.is_finite() && tolerance > 0.0) {
                return Err(InputError::new("--tolerance", "must be a positive number"));
            }
            let text = read_input(&input)?;
            let parsed = chi_command::parse(&text)?;
            let opts = ChiOptions {
                method: match method {
                    MethodArg::Auto => Method::Auto,
                    MethodArg::Quadrature => Method::Quadrature,
                },
                abs_tol: tolerance,
                ..ChiOptions::default()
            };
            let out = chi_command::run(&parsed, &opts)?;
            let json = if pretty {
                serde_json::to_string_pretty(&out)
            } else {
                serde_json::to_string(&out)
            };
            json.map_err(|e| InputError::new("output", e))
        }
        Command::Plan {
            scene,
            k,
            epsilon,
            pretty,
        } => {
            let text = read_input(&scene)?;
            let mut spec = scene::parse(&text)?;
            if k.is_some() {
                spec.query.k = k;
            }
            if epsilon.is_some() {
                spec.query.epsilon = epsilon;
            }
            let out = match spec.workspace.min.len() + usize::from(spec.time.is_some()) {
                2 => Planner::<2>::new(&spec)?.plan(&spec.start, &spec.goal, &spec.query)?,
                3 => Planner::<3>::new(&spec)?.plan(&spec.start, &spec.goal, &spec.query)?,
                4 if spec.workspace.min.len() == 3 => {
                    Planner::<4>::new(&spec)?.plan(&spec.start, &spec.goal, &spec.query)?
                }
                _ => {
                    let d = spec.workspace.min.len();
                    return Err(InputError::new(
                        "workspace.min",
                        format!("has {d} coordinates; scenes are 2-D or 3-D"),
                    ));
                }
            };
            let json = if pretty {
                serde_json::to_string_pretty(&out)
            } else {
                serde_json::to_string(&out)
            };
            json.map_err(|e| InputError::new("output", e))
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // Nothing user-facing may panic; should an internal bug do so, say it in one line.
    std::panic::set_hook(Box::new(|info| {
        eprintln!("chi-plan: internal error: {info}");
    }));
    match std::panic::catch_unwind(|| run(cli)) {
        Ok(Ok(json)) => {
            println!("{json}");
            ExitCode::SUCCESS
        }
        Ok(Err(e)) => {
            eprintln!("chi-plan: {e}");
            ExitCode::FAILURE
        }
        Err(_) => ExitCode::from(101),
    }
}
