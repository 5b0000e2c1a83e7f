//! The `chi-plan` command line (the binary is the workspace root's `src/bin/chi-plan.rs`).
//! See `chi-plan --help`.
//!
//! (About 600 lines: clap's argument types, whose doc comments are the `--help` text, and
//! the few lines that hand each subcommand to the library; a reader finds a flag and what
//! it does in one place.)

use std::io::Read;
use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use std::fmt::Write;

use chi_core::prelude::*;

use crate::{map_command, progress, render};
use chi_plan::output::{ClassOut, PlanOut};
use chi_plan::session::Session;
use chi_plan::{InputError, chi_command, output, scene};
use clap::{Parser, Subcommand, ValueEnum};

/// Homotopy-aware path planning with the χ invariant: the k cheapest paths in distinct
/// homotopy classes around obstacles. With no subcommand, plans the embedded default scene (the
/// 16³ two-linked-tori scene, k = 10), prints a table and writes pictures to `out/`.
#[derive(Parser)]
#[command(name = "chi-plan", version)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// No progress display on stderr (it is shown only on a terminal, and only for work that
    /// takes more than half a second).
    #[arg(long, global = true)]
    quiet: bool,
}

#[derive(Subcommand)]
enum Command {
    /// χ of chains against singularities: reads JSON (a file, or - for stdin), prints JSON
    /// `{"chi": [[…]], "error": [[…]]}` with one row per chain and one column per component.
    Chi {
        /// The input file ({"singularities": [...], "chains": [...]}), or - for stdin.
        input: PathBuf,
        /// auto: the exact intersection number for closed chains, else closed forms
        /// (D = 2, 3) or the quadrature; integral: closed forms or quadrature for every chain;
        /// quadrature: the general quadrature everywhere; intersection: exact, closed chains
        /// only.
        #[arg(long, value_enum, default_value_t = MethodArg::Auto)]
        method: MethodArg,
        /// Target for the summed quadrature error estimate of each χ value.
        #[arg(long, default_value_t = 1e-8)]
        tolerance: f64,
        /// Region budget of each simplex integral (quadrature); a value that needs more is
        /// an error, never a small error bar on a wrong value.
        #[arg(long, default_value_t = ChiOptions::default().max_regions)]
        max_regions: usize,
        /// Pretty-print the JSON output.
        #[arg(long)]
        pretty: bool,
    },
    /// The k cheapest homotopy classes of paths from start to goal in a scene: reads a scene
    /// file (or - for stdin), prints {"classes": [...], "stats": {...}} (or CSV, poses, a
    /// table) and optionally draws the classes.
    Plan(PlanArgs),
    /// Measures the planner on the shipped scenes and scaled variants, against pathfinding's
    /// A* and Yen, and prints one table (under two minutes; `--quick`: seconds).
    Bench {
        /// Fewer repetitions, no 64³ grid, no k = 100, no real maps.
        #[arg(long)]
        quick: bool,
        /// Only the real-map rows (the maps from CHI_MAPS or ../shared/maps).
        #[arg(long)]
        maps_only: bool,
        /// A MovingAI scenario file (.scen, .3dscen) to measure instead of the shipped maps
        /// (repeatable; implies --maps-only): its longest problem, A* beside the planner.
        #[arg(long, value_name = "FILE")]
        scenario: Vec<PathBuf>,
    },
    /// Runs the problems of a MovingAI scenario file (.scen 2-D, .3dscen 3-D) and compares
    /// each k = 1 cost with the published optimum; exits 1 if any differs by more than 1e-5
    /// relative. The map is found as the file names it, then beside the scenario file, then
    /// under --maps.
    Scenarios {
        /// The scenario file.
        file: PathBuf,
        /// At most this many problems (from the first).
        #[arg(long)]
        limit: Option<usize>,
        /// Classes per problem (reported: their number and the k-th cost).
        #[arg(long, default_value_t = 1)]
        k: usize,
        /// A folder holding the maps.
        #[arg(long)]
        maps: Option<PathBuf>,
        /// `table` (default) or `json`.
        #[arg(long, value_enum, default_value_t = ScenarioFormat::Table)]
        format: ScenarioFormat,
        /// Compare with `pathfinding::astar` on the same grid (the map's moves, octile
        /// heuristic) instead of the file's optimum column: for scenario files of maps whose
        /// optimum is not published.
        #[arg(long)]
        astar: bool,
    },
    /// What a map file holds: cells, resolution, bounds, occupied/free/unknown counts and
    /// the number of holes a plan tells apart.
    MapInfo {
        /// The map file (.map, .3dmap, .yaml, .bt).
        file: PathBuf,
        /// `text` (default) or `json`.
        #[arg(long, value_enum, default_value_t = InfoFormat::Text)]
        format: InfoFormat,
    },
    /// Draws a saved plan result (the JSON `plan` prints) on its scene.
    Render {
        /// The scene the result was planned on.
        scene: PathBuf,
        /// The result JSON, or - for stdin.
        result: PathBuf,
        /// Draw to this SVG file.
        #[arg(long)]
        svg: Option<PathBuf>,
        /// Draw to this PNG file.
        #[arg(long)]
        png: Option<PathBuf>,
    },
}

/// `chi-plan plan`'s arguments.
#[derive(clap::Args)]
#[expect(
    clippy::struct_excessive_bools,
    reason = "independent command-line flags"
)]
struct PlanArgs {
    /// The scene file (see README: workspace, grid, obstacles, start, goal, query, time),
    /// or - for stdin; leave it out with --map.
    #[arg(required_unless_present = "map", conflicts_with = "map")]
    scene: Option<PathBuf>,
    /// Plan on this map file instead of a scene (.map, .3dmap, .yaml, .bt): one lattice
    /// cell per map cell, full connectivity; needs --start and --goal.
    #[arg(long, requires_all = ["start", "goal"])]
    map: Option<PathBuf>,
    /// The start, X,Y or X,Y,Z in world coordinates (overrides the scene's).
    #[arg(long, allow_hyphen_values = true)]
    start: Option<String>,
    /// The goal, X,Y or X,Y,Z (overrides the scene's).
    #[arg(long, allow_hyphen_values = true)]
    goal: Option<String>,
    /// With --map: whether cells the map does not know are blocked or free.
    #[arg(long, value_enum, default_value_t = UnknownArg::Blocked, requires = "map")]
    unknown: UnknownArg,
    /// With --map: the robot's radius (blocked cells grow by it).
    #[arg(long, default_value_t = 0.0, requires = "map")]
    robot_radius: f64,
    /// Holes smaller than this (area in 2-D, volume in 3-D, world units) carry no class key
    /// (overrides skeleton.min_size).
    #[arg(long)]
    min_hole: Option<f64>,
    /// Number of classes (overrides query.k).
    #[arg(long)]
    k: Option<usize>,
    /// Weighted A* inflation ε ≥ 1 (overrides query.epsilon).
    #[arg(long)]
    epsilon: Option<f64>,
    /// Check χ of every returned path against its class key (always on in debug
    /// builds); a disagreement is an error.
    #[arg(long)]
    verify: bool,
    /// Stop the search after this many seconds, returning the classes found so far
    /// (overrides query.max_seconds).
    #[arg(long)]
    max_seconds: Option<f64>,
    /// Shorten each path within its class (any-angle shortcuts, kept only if collision-free
    /// and of the same class); cost is then the smoothed length, lattice_cost the lattice
    /// path's (sets query.smooth).
    #[arg(long)]
    smooth: bool,
    /// With --smooth: rounds of continuous relaxation after the shortcuts (overrides
    /// query.smooth_rounds).
    #[arg(long, requires = "smooth")]
    smooth_rounds: Option<usize>,
    /// Output format on stdout.
    #[arg(long, value_enum, default_value_t = Format::Json)]
    format: Format,
    /// Shorthand for --format csv.
    #[arg(long)]
    csv: bool,
    /// Pretty-print JSON output.
    #[arg(long)]
    pretty: bool,
    /// Also draw the classes to this SVG file.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Also draw the classes to this PNG file.
    #[arg(long)]
    png: Option<PathBuf>,
    /// Poses format: the frame id.
    #[arg(long, default_value = "map")]
    frame_id: String,
    /// Poses format, static scenes: the speed (world units per second) that times a path.
    #[arg(long, default_value_t = 1.0)]
    speed: f64,
}

/// What `plan --map` makes of unknown cells.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum UnknownArg {
    /// Obstacles (the safe reading).
    Blocked,
    /// Free space.
    Free,
}

/// Output formats of `map-info`.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum InfoFormat {
    /// Aligned lines.
    Text,
    /// One JSON object.
    Json,
}

/// Output formats of `scenarios`.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ScenarioFormat {
    /// One row per problem and a summary.
    Table,
    /// {"problems": [...], "summary": "..."}.
    Json,
}

/// Output formats of `plan`.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Format {
    /// {"classes": [...], "stats": {...}}.
    Json,
    /// One row per path point: rank,cost,class,step,coordinates.
    Csv,
    /// Stamped poses per class (the shape of nav_msgs/Path), JSON.
    Poses,
    /// A human-readable table.
    Table,
}

#[derive(Clone, Copy, ValueEnum)]
enum MethodArg {
    Auto,
    Integral,
    Quadrature,
    Intersection,
}

/// The folder a scene file's relative map path resolves against (none for stdin: the working
/// directory).
fn scene_folder(path: &std::path::Path) -> Option<PathBuf> {
    (path.as_os_str() != "-").then(|| {
        path.parent()
            .map_or_else(PathBuf::new, std::path::Path::to_path_buf)
    })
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
    let quiet = cli.quiet;
    let Some(command) = cli.command else {
        return default_job(quiet);
    };
    match command {
        Command::Chi {
            input,
            method,
            tolerance,
            max_regions,
            pretty,
        } => chi(&input, method, tolerance, max_regions, pretty),
        Command::Plan(args) => plan_command(args, quiet),
        Command::Bench { scenario, .. } if !scenario.is_empty() => {
            crate::bench_maps::table_of(&scenario, 1, |m| {
                if !quiet {
                    eprintln!("bench: {m}");
                }
            })
        }
        Command::Bench {
            maps_only: true, ..
        } => crate::bench_maps::table(1, |m| {
            if !quiet {
                eprintln!("bench: {m}");
            }
        }),
        Command::Bench { quick, .. } => {
            let opts = if quick {
                crate::bench::BenchOptions::quick()
            } else {
                crate::bench::BenchOptions::full()
            };
            crate::bench::run(opts, |phase| {
                if !quiet {
                    eprintln!("bench: {phase}");
                }
            })
        }
        Command::Scenarios {
            file,
            limit,
            k,
            maps,
            format,
            astar,
        } => scenarios(&file, (limit, k, maps), format, astar, quiet),
        Command::MapInfo { file, format } => {
            let info = map_command::info(&file)?;
            match format {
                InfoFormat::Text => Ok(info.text()),
                InfoFormat::Json => {
                    serde_json::to_string(&info).map_err(|e| InputError::new("output", e))
                }
            }
        }
        Command::Render {
            scene,
            result,
            svg,
            png,
        } => {
            let spec =
                scene::parse_with_base(&read_input(&scene)?, scene_folder(&scene).as_deref())?;
            let saved: SavedPlan = chi_plan::parse_json(&read_input(&result)?)?;
            if svg.is_none() && png.is_none() {
                return Err(InputError::new(
                    "render",
                    "give --svg FILE and/or --png FILE",
                ));
            }
            // The picture shows the planner's skeletons and map: build it (no search).
            let planner = chi_plan::session::AnyPlanner::new(&spec)?;
            for file in svg.iter().chain(png.iter()) {
                render::render(&planner, &saved.classes, file)?;
            }
            Ok(String::new())
        }
    }
}

/// `chi-plan plan`: a scene file or `--map`, start and goal overrides, the query options;
/// prints the plan and draws the pictures asked for.
fn plan_command(args: PlanArgs, quiet: bool) -> Result<String, InputError> {
    let PlanArgs {
        scene,
        map,
        start,
        goal,
        unknown,
        robot_radius,
        min_hole,
        k,
        epsilon,
        verify,
        max_seconds,
        smooth,
        smooth_rounds,
        format,
        csv,
        pretty,
        svg,
        png,
        frame_id,
        speed,
    } = args;
    let start = start
        .map(|s| map_command::parse_point("--start", &s))
        .transpose()?;
    let goal = goal
        .map(|s| map_command::parse_point("--goal", &s))
        .transpose()?;
    let mut spec = match (&scene, &map) {
        (_, Some(file)) => map_command::scene(&map_command::MapScene {
            map: file,
            start: start.as_deref().unwrap_or_default(),
            goal: goal.as_deref().unwrap_or_default(),
            unknown_free: unknown == UnknownArg::Free,
            robot_radius,
        })?,
        (Some(scene), None) => {
            let text = read_input(scene)?;
            let mut spec = scene::parse_with_base(&text, scene_folder(scene).as_deref())?;
            if let Some(s) = start {
                spec.start = s;
            }
            if let Some(g) = goal {
                spec.goal = g;
            }
            spec
        }
        (None, None) => return Err(InputError::new("plan", "give a scene or --map")),
    };
    if let Some(m) = min_hole {
        if !(m.is_finite() && m >= 0.0) {
            return Err(InputError::new("--min-hole", "must be a number ≥ 0"));
        }
        spec.skeleton.min_size = m;
    }
    // The command line's query options over the scene's.
    let over = scene::QuerySpec {
        k,
        epsilon,
        verify: verify.then_some(true),
        max_seconds,
        smooth: smooth.then_some(true),
        smooth_rounds,
        ..scene::QuerySpec::default()
    };
    if !(speed.is_finite() && speed > 0.0) {
        return Err(InputError::new("--speed", "must be a positive number"));
    }
    let (out, session) = plan(spec, &over, quiet)?;
    for file in svg.iter().chain(png.iter()) {
        render::render(session.planner(), &out.classes, file)?;
    }
    let format = if csv { Format::Csv } else { format };
    let text = format_plan(session.spec(), &out, format, pretty, &frame_id, speed);
    // The process ends once the answer is written: freeing the planner's many small
    // allocations (a map's thousands of skeletons, cones and keys) took a tenth of a
    // `plan --map` run on the 512² random map, so the operating system reclaims them instead.
    std::mem::forget(session);
    text
}

/// Writes `v` as JSON straight to stdout, with a final newline, and returns no text for
/// `main` to print: a plan of thousands of classes on a map of thousands of components is
/// hundreds of megabytes of χ and keys, which a `String` would hold a second time (the 512²
/// random map, `max_bytes` 512 MiB, k = 1 000 000: peak RSS 1.16 GB with the text held,
/// 0.55 GB written as it goes). A reader that stops reading ends the command quietly.
fn write_json(v: &impl serde::Serialize, pretty: bool) -> Result<String, InputError> {
    let mut w = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    let written = if pretty {
        serde_json::to_writer_pretty(&mut w, v)
    } else {
        serde_json::to_writer(&mut w, v)
    };
    match written
        .map_err(std::io::Error::from)
        .and_then(|()| writeln!(w))
        .and_then(|()| w.flush())
    {
        Ok(()) => Ok(String::new()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(String::new()),
        Err(e) => Err(InputError::new("writing the output", e)),
    }
}

/// The part of a saved plan result that `render` reads.
#[derive(serde::Deserialize)]
struct SavedPlan {
    classes: Vec<ClassOut>,
}

/// The embedded default scene: two linked tori on a 16³ lattice, k = 10.
const DEFAULT_SCENE: &str = include_str!("../../../examples/scenes/linked_tori.json");

/// The main job: plan the default scene, print the table, draw `out/linked_tori.{svg,png}`.
fn default_job(quiet: bool) -> Result<String, InputError> {
    let spec = scene::parse(DEFAULT_SCENE)?;
    let (out, session) = plan(spec, &scene::QuerySpec::default(), quiet)?;
    std::fs::create_dir_all("out").map_err(|e| InputError::new("out", e))?;
    let mut table = output::table(&out, 3);
    for file in ["out/linked_tori.svg", "out/linked_tori.png"] {
        render::render(session.planner(), &out.classes, std::path::Path::new(file))?;
        let _ = writeln!(table, "wrote {file}");
    }
    Ok(table.trim_end().to_string())
}

/// The plan in `format`: JSON and poses written to stdout as they serialise ([`write_json`],
/// returning no text), the table and CSV as text for `main` to print.
fn format_plan(
    spec: &scene::SceneSpec,
    out: &PlanOut,
    format: Format,
    pretty: bool,
    frame_id: &str,
    speed: f64,
) -> Result<String, InputError> {
    let sd = spec.workspace.min.len();
    match format {
        Format::Json => write_json(out, pretty),
        Format::Table => Ok(output::table(out, sd).trim_end().to_string()),
        Format::Csv => {
            let mut coords: Vec<&str> = ["x", "y", "z"][..sd].to_vec();
            if spec.time.is_some() {
                coords.push("t");
            }
            Ok(output::csv(out, &coords).trim_end().to_string())
        }
        Format::Poses => write_json(
            &output::poses(out, sd, spec.time.is_some(), speed, frame_id),
            pretty,
        ),
    }
}

/// Builds the planner for the scene and plans with its query overridden by `over`, with a
/// progress display; returns the plan and the session (for pictures and output formats).
fn plan(
    spec: scene::SceneSpec,
    over: &scene::QuerySpec,
    quiet: bool,
) -> Result<(PlanOut, Session), InputError> {
    let mut bar = progress::Progress::new(quiet);
    let out = Session::new_with_progress(spec, &mut |phase| bar.phase(phase)).and_then(|mut s| {
        bar.phase("search");
        let out = s.plan_with_progress(None, None, over, &mut |st, found| {
            bar.search(st.expansions, found);
        })?;
        Ok((out, s))
    });
    bar.finish();
    out
}

/// `chi-plan chi`: χ of the input's chains as JSON.
fn chi(
    input: &PathBuf,
    method: MethodArg,
    tolerance: f64,
    max_regions: usize,
    pretty: bool,
) -> Result<String, InputError> {
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(InputError::new("--tolerance", "must be a positive number"));
    }
    let text = read_input(input)?;
    let parsed = chi_command::parse(&text)?;
    let opts = ChiOptions {
        method: match method {
            MethodArg::Auto => Method::Auto,
            MethodArg::Integral => Method::Integral,
            MethodArg::Quadrature => Method::Quadrature,
            MethodArg::Intersection => Method::Intersection,
        },
        abs_tol: tolerance,
        max_regions: max_regions.max(1),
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

/// `chi-plan scenarios`: the outcomes on stdout; an error (exit 1) when any k = 1 cost
/// differs from its published optimum.
fn scenarios(
    file: &std::path::Path,
    (limit, k, maps): (Option<usize>, usize, Option<PathBuf>),
    format: ScenarioFormat,
    astar: bool,
    quiet: bool,
) -> Result<String, InputError> {
    use chi_plan::scenario;
    if k == 0 {
        return Err(InputError::new("--k", "must be at least 1"));
    }
    let bar = progress::Counter::new(quiet, "problems");
    let opts = scenario::RunOptions { limit, k, maps };
    let progress = |done, total| bar.set(done, total);
    let outcomes = if astar {
        let mut reference = crate::bench_maps::AstarReference::default();
        scenario::run_against(
            file,
            &opts,
            ("A* cost", |map, p| reference.cost(map, p)),
            progress,
        )?
    } else {
        scenario::run(file, &opts, progress)?
    };
    bar.finish();
    let text = match format {
        ScenarioFormat::Table => scenario::table(&outcomes, k),
        ScenarioFormat::Json => serde_json::json!({
            "problems": outcomes,
            "summary": scenario::summary(&outcomes),
        })
        .to_string(),
    };
    let differ = outcomes.iter().filter(|o| !o.matched()).count();
    if differ > 0 {
        // A closed pipe loses only the report; the error below still says what differs.
        let _ = writeln!(std::io::stdout().lock(), "{text}");
        return Err(InputError::new(
            "scenarios",
            format!(
                "{differ} of {} problems differ from their {}",
                outcomes.len(),
                if astar {
                    "A* cost"
                } else {
                    "published optimum"
                }
            ),
        ));
    }
    Ok(text)
}

/// Runs the command line on the process's arguments: the binary's whole `main`.
#[must_use]
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    // Nothing user-facing may panic; should an internal bug do so, say it in one line.
    std::panic::set_hook(Box::new(|info| {
        eprintln!("chi-plan: internal error: {info}");
    }));
    match std::panic::catch_unwind(|| run(cli)) {
        Ok(Ok(text)) => {
            if text.is_empty() {
                return ExitCode::SUCCESS;
            }
            let mut stdout = std::io::stdout().lock();
            match writeln!(stdout, "{text}").and_then(|()| stdout.flush()) {
                Ok(()) => ExitCode::SUCCESS,
                // The reader stopped reading (`| head`): nothing more is wanted.
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("chi-plan: writing the output: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Ok(Err(e)) => {
            eprintln!("chi-plan: {e}");
            ExitCode::FAILURE
        }
        Err(_) => ExitCode::from(101),
    }
}
