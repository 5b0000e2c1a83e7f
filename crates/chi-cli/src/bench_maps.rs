//! The real-map rows of `chi-plan bench`: the MovingAI 2-D and Warframe 3-D benchmark maps
//! (shared/maps), each against `pathfinding::astar` on the same implicit grid (the same moves,
//! the octile heuristic) in the same run, on the map's longest scenario problem.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use chi_core::prelude::Point;
use chi_graph::prelude::*;
use ordered_float::OrderedFloat;

use chi_plan::InputError;
use chi_plan::scenario;
use chi_plan::scene::{self, QuerySpec};
use chi_plan::session::AnyPlanner;

/// The maps measured, by scenario file under the maps folder.
const SCENARIOS: &[&str] = &[
    "movingai/Berlin_0_256.map.scen",
    "movingai/16room_001.map.scen",
    "movingai/random512-10-1.map.scen",
    "warframe/Simple.3dmap.3dscen",
    "warframe/DA1.3dmap.3dscen",
];

/// The shared maps folder: `CHI_MAPS`, else `../shared/maps` or `shared/maps` from the
/// working directory, if there.
#[must_use]
pub fn maps_folder() -> Option<PathBuf> {
    let env = std::env::var_os("CHI_MAPS").map(PathBuf::from);
    env.into_iter()
        .chain(["../shared/maps", "shared/maps"].map(PathBuf::from))
        .find(|p| p.join("movingai").is_dir())
}

/// `pathfinding::astar` on `grid` from vertex `s` to `g` (octile heuristic, the grid's
/// moves): (seconds, cost, expansions). The baseline of the real-map rows.
#[must_use]
pub fn astar_on<const D: usize>(grid: &GridGraph<D>, s: usize, g: usize) -> (f64, f64, usize) {
    let expansions = std::cell::Cell::new(0usize);
    let t = Instant::now();
    let found = pathfinding::prelude::astar(
        &s,
        |&v| {
            expansions.set(expansions.get() + 1);
            grid.out_edges(v)
                .map(|(_, w, c)| (w, OrderedFloat(c)))
                .collect::<Vec<_>>()
        },
        |&v| OrderedFloat(grid.octile(v, g)),
        |&v| v == g,
    );
    let secs = t.elapsed().as_secs_f64();
    (secs, found.map_or(f64::NAN, |(_, c)| c.0), expansions.get())
}

/// `pathfinding::astar` as the reference of `chi-plan scenarios --astar`: the cost of each
/// problem on its map's grid (unknown cells blocked), the grid built once per map.
#[derive(Default)]
pub struct AstarReference {
    /// The last map's address and its grid.
    plane: Option<(usize, GridGraph<2>)>,
    space: Option<(usize, GridGraph<3>)>,
}

impl AstarReference {
    /// The A* cost of problem `p` on `map`: NaN if a point is off the grid or there is no
    /// path.
    pub fn cost(&mut self, map: &chi_plan::map::OccupancyGrid, p: &scenario::Problem) -> f64 {
        fn on<const D: usize>(
            cache: &mut Option<(usize, GridGraph<D>)>,
            map: &chi_plan::map::OccupancyGrid,
            p: &scenario::Problem,
        ) -> f64 {
            let id = std::ptr::from_ref(map) as usize;
            if cache.as_ref().is_none_or(|(m, _)| *m != id) {
                *cache = Some((id, grid_of::<D>(map)));
            }
            let Some((_, grid)) = cache.as_ref() else {
                return f64::NAN;
            };
            let at = |x: &[f64]| grid.locate(&Point::<D>::from_column_slice(x)).ok();
            match (at(&p.start), at(&p.goal)) {
                (Some(s), Some(g)) => astar_on(grid, s, g).1,
                _ => f64::NAN,
            }
        }
        if map.dims.len() == 3 {
            on::<3>(&mut self.space, map, p)
        } else {
            on::<2>(&mut self.plane, map, p)
        }
    }
}

/// A `D`-dimensional grid with the map's blocked cells (unknown cells blocked), all moves:
/// the baseline's graph.
#[must_use]
pub fn grid_of<const D: usize>(map: &chi_plan::map::OccupancyGrid) -> GridGraph<D> {
    let mut cells = [1usize; D];
    cells.copy_from_slice(&map.dims[..D]);
    let min = Point::<D>::from_fn(|k, _| map.origin[k]);
    let max = Point::<D>::from_fn(|k, _| map.max()[k]);
    let free: Vec<bool> = map.blocked(true).into_iter().map(|b| !b).collect();
    LatticeBuilder::new(min, max, cells).build_implicit(&free)
}

/// One map's row: the longest problem of its scenario file, A* and the enumerator (k = 1 and
/// k = 10, end to end and warm).
fn row<const D: usize>(file: &Path, reps: usize) -> Result<String, InputError> {
    let problems = scenario::read(file).map_err(|e| InputError::new("bench", e))?;
    let p = problems
        .last()
        .ok_or_else(|| InputError::new("bench", "an empty scenario file"))?;
    let map_file =
        scenario::resolve_map(&p.map, file, None).map_err(|e| InputError::new("bench", e))?;
    let text = serde_json::json!({"map": {"file": map_file}, "start": p.start, "goal": p.goal})
        .to_string();
    let spec = scene::parse(&text)?;
    let map = spec
        .map_grid
        .clone()
        .ok_or_else(|| InputError::new("bench", "the scene has its map"))?;
    let grid = grid_of::<D>(&map);
    let at = |x: &[f64]| grid.locate(&Point::<D>::from_column_slice(x));
    let (s, g) = (
        at(&p.start).map_err(|e| InputError::new("bench", e))?,
        at(&p.goal).map_err(|e| InputError::new("bench", e))?,
    );
    let mut astar = (f64::INFINITY, f64::NAN, 0);
    for _ in 0..reps.max(1) {
        let r = astar_on(&grid, s, g);
        if r.0 < astar.0 {
            astar = r;
        }
    }
    let query = |k: usize| QuerySpec {
        k: Some(k),
        ..QuerySpec::default()
    };
    // End to end: scene text to paths (map read, lattice, skeletons, keys, search).
    let mut e2e = [f64::INFINITY; 2];
    let mut warm = [f64::INFINITY; 2];
    let mut outs = Vec::new();
    for (i, k) in [1usize, 10].into_iter().enumerate() {
        let mut last = None;
        for _ in 0..reps.max(1) {
            let t = Instant::now();
            let spec = scene::parse(&text)?;
            let mut planner = AnyPlanner::new(&spec)?;
            let out = planner.plan(&p.start, &p.goal, &query(k))?;
            e2e[i] = e2e[i].min(t.elapsed().as_secs_f64());
            let t = Instant::now();
            let again = planner.plan(&p.start, &p.goal, &query(k))?;
            warm[i] = warm[i].min(t.elapsed().as_secs_f64());
            last = Some((out, again));
        }
        outs.push(last.ok_or_else(|| InputError::new("bench", "no repetition ran"))?);
    }
    let (one, ten) = (&outs[0].1, &outs[1].1);
    let smooth_txt = smoothing(&text, p, warm[1])?;
    let name = file
        .file_name()
        .map(|n| {
            n.to_string_lossy()
                .replace(".map.scen", "")
                .replace(".3dmap.3dscen", "")
        })
        .unwrap_or_default();
    let [_, occupied, _] = map.counts();
    // The bytes of the states themselves (record, table slot, open-list entry) a state, and
    // beside them the class keys' and the returned classes'.
    let memory = |o: &chi_plan::output::PlanOut| {
        let st = &o.stats;
        let own = st.bytes.saturating_sub(st.key_bytes + st.class_bytes);
        format!(
            "{:.1} MB: {:.0} B/state, keys {:.2} MB, classes {:.2} MB",
            st.bytes as f64 / 1e6,
            own as f64 / st.states.max(1) as f64,
            st.key_bytes as f64 / 1e6,
            st.class_bytes as f64 / 1e6
        )
    };
    Ok(format!(
        "| {name} ({} cells, {occupied} blocked, {} holes), line {} | {:.2} ms, {} (published {}), {} expansions | {:.2} ms = {:.1} × A*, warm {:.2} ms; {}, {} expansions, {} | {:.2} ms, warm {:.2} ms; {}, {} expansions, {}; {smooth_txt} |",
        dims(&map.dims),
        one.stats.components.len(),
        p.line,
        astar.0 * 1e3,
        cost_text(astar.1),
        p.optimal,
        astar.2,
        e2e[0] * 1e3,
        e2e[0] / astar.0,
        warm[0] * 1e3,
        found_text(one, 1),
        one.stats.expansions,
        memory(one),
        e2e[1] * 1e3,
        warm[1] * 1e3,
        found_text(ten, 10),
        ten.stats.expansions,
        memory(ten),
    ))
}

/// A cost for the table, or "no path" where there is none (NaN or ∞).
fn cost_text(c: f64) -> String {
    if c.is_finite() {
        format!("cost {c:.4}")
    } else {
        "no path".into()
    }
}

/// What a search for `k` classes returned: the cost of the first (k = 1) or the k-th, or how
/// many classes it found and why it stopped when it found fewer.
fn found_text(out: &chi_plan::output::PlanOut, k: usize) -> String {
    let n = out.classes.len();
    match out.classes.last() {
        None => format!("no path ({})", out.stats.stop),
        Some(c) if n == k && k == 1 => format!("cost {:.4}", c.cost),
        Some(c) if n == k => format!("{k}th cost {:.4}", c.cost),
        Some(c) => format!(
            "{n} of {k} classes ({}), last cost {:.4}",
            out.stats.stop, c.cost
        ),
    }
}

/// Smoothing the ten classes of problem `p` of the map scene `text`: the warm search with and
/// without `query.smooth`, alternated, the least of [`smooth_reps`] each (one planner, so
/// the heuristic is built once; not timed where the search takes seconds; the text says so).
fn smoothing(text: &str, p: &scenario::Problem, search: f64) -> Result<String, InputError> {
    if search >= 2.0 {
        return Ok("smoothing not timed (the search alone takes seconds)".into());
    }
    let spec = scene::parse(text)?;
    let mut planner = AnyPlanner::new(&spec)?;
    let query = |smooth: bool| QuerySpec {
        k: Some(10),
        smooth: Some(smooth),
        ..QuerySpec::default()
    };
    planner.plan(&p.start, &p.goal, &query(true))?;
    let reps = smooth_reps(search);
    let mut best = [f64::INFINITY; 2];
    for _ in 0..reps {
        for (i, smooth) in [false, true].into_iter().enumerate() {
            let t = Instant::now();
            planner.plan(&p.start, &p.goal, &query(smooth))?;
            best[i] = best[i].min(t.elapsed().as_secs_f64());
        }
    }
    Ok(format!(
        "smoothed: {:+.2} ms = {:.0} % of the warm search ({:.2} ms, least of {reps})",
        (best[1] - best[0]) * 1e3,
        100.0 * (best[1] - best[0]) / best[0],
        best[0] * 1e3
    ))
}

/// Repetitions of the warm search (`search` seconds) with and without smoothing: about a
/// second in all, 5 to 50 each. Single runs of a few milliseconds vary by 2× on the bench
/// machine; the least of 5 still varied from 10 to 28 % on the rooms map.
#[expect(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "a small positive count"
)]
fn smooth_reps(search: f64) -> usize {
    ((0.5 / search.max(1e-6)) as usize).clamp(5, 50)
}

fn dims(d: &[usize]) -> String {
    d.iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(" × ")
}

/// The real-map table, or a note that the maps are not there.
///
/// # Errors
/// If a map or scenario file there fails to read or plan.
pub fn table(reps: usize, progress: impl FnMut(&str)) -> Result<String, InputError> {
    let Some(dir) = maps_folder() else {
        return Ok("(real maps: no shared/maps folder found; set CHI_MAPS)\n".into());
    };
    let files: Vec<PathBuf> = SCENARIOS
        .iter()
        .map(|s| dir.join(s))
        .filter(|f| f.is_file())
        .collect();
    table_of(&files, reps, progress)
}

/// The real-map table of the scenario files `files` (`.3dscen` 3-D, else 2-D): a row each,
/// on its longest problem.
///
/// # Errors
/// If a map or scenario file fails to read or plan.
pub fn table_of(
    files: &[PathBuf],
    reps: usize,
    mut progress: impl FnMut(&str),
) -> Result<String, InputError> {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "| map, problem (its longest) | `pathfinding::astar`, same grid, octile | k = 1: scene → path | k = 10 |"
    );
    let _ = writeln!(t, "|---|---|---|---|");
    for file in files {
        progress(&file.display().to_string());
        let r = if file.extension().is_some_and(|e| e == "3dscen") {
            row::<3>(file, reps)?
        } else {
            row::<2>(file, reps)?
        };
        let _ = writeln!(t, "{r}");
    }
    Ok(t)
}
