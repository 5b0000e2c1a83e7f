//! MovingAI scenario files: benchmark problems with their published optimal costs.
//!
//! * `.scen` (2-D): `version 1`, then one problem per line, tab-separated:
//!   `bucket map width height sx sy gx gy optimal`, with (x, y) = (column, row).
//! * `.3dscen` (3-D, Warframe): `version 1`, the map's name, then `sx sy sz gx gy gz optimal
//!   ratio` per line.
//!
//! Cells are the world points (x + ½, y + ½[, z + ½]) of the map (see [`crate::map`]).

use std::path::{Path, PathBuf};

use crate::map::MapError;

/// One benchmark problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// The 1-based line of the scenario file.
    pub line: usize,
    /// The map, as the file names it.
    pub map: String,
    /// Start cell (world point of its centre).
    pub start: Vec<f64>,
    /// Goal cell (world point of its centre).
    pub goal: Vec<f64>,
    /// The published optimal cost.
    pub optimal: f64,
}

/// Skips the `version 1` (or `1.0`) line; the oldest 2-D files have none and start with a
/// problem.
fn skip_version<'a>(
    lines: &mut std::iter::Peekable<impl Iterator<Item = (usize, &'a str)>>,
    three: bool,
) -> Result<(), (usize, String)> {
    let words = lines
        .peek()
        .map(|(_, l)| l.split_whitespace().collect::<Vec<_>>());
    match words {
        Some(w) if w.first() == Some(&"version") => {
            if w.len() != 2 || w[1].parse::<f64>().ok() != Some(1.0) {
                return Err((1, format!("expected `version 1`, found {:?}", w.join(" "))));
            }
            lines.next();
            Ok(())
        }
        Some(_) if !three => Ok(()),
        Some(w) => Err((1, format!("expected `version 1`, found {:?}", w.join(" ")))),
        None => Err((1, "the file is empty: expected `version 1`".into())),
    }
}

/// Reads a scenario file (`.scen` or `.3dscen`, by extension).
///
/// # Errors
/// A [`MapError`] naming the file and line for a missing file, a wrong header or a
/// malformed problem.
pub fn read(path: &Path) -> Result<Vec<Problem>, MapError> {
    let fail = |line: usize, message: String| MapError {
        file: path.to_path_buf(),
        line,
        message,
    };
    let text = std::fs::read_to_string(path)
        .map_err(|e| fail(0, format!("cannot read the scenarios: {e}")))?;
    let three = match path.extension().and_then(|e| e.to_str()) {
        Some("scen") => false,
        Some("3dscen") => true,
        _ => {
            return Err(fail(
                0,
                "unknown scenario type: expected .scen (2-D) or .3dscen (3-D)".into(),
            ));
        }
    };
    let mut lines = text.lines().enumerate().peekable();
    skip_version(&mut lines, three).map_err(|(l, m)| fail(l, m))?;
    let map3d = if three {
        match lines.next() {
            Some((_, name)) if !name.trim().is_empty() => Some(name.trim().to_string()),
            _ => return Err(fail(2, "expected the map's name on line 2".into())),
        }
    } else {
        None
    };
    let mut out = Vec::new();
    for (n, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let at = n + 1;
        // 2-D fields are tab-separated (a map's name may then hold spaces); files without
        // tabs are split at whitespace.
        let words: Vec<&str> = if three || !line.contains('\t') {
            line.split_whitespace().collect()
        } else {
            line.split('\t').collect()
        };
        let num = |i: usize, what: &str| -> Result<f64, MapError> {
            words
                .get(i)
                .and_then(|w| w.trim().parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    fail(
                        at,
                        format!("field {} ({what}) is not a number: {line:?}", i + 1),
                    )
                })
        };
        let p = if three {
            if words.len() != 8 {
                return Err(fail(
                    at,
                    format!(
                        "expected `sx sy sz gx gy gz optimal ratio`, found {} fields",
                        words.len()
                    ),
                ));
            }
            let c = |i: usize| num(i, "coordinate").map(|v| v + 0.5);
            Problem {
                line: at,
                map: map3d.clone().unwrap_or_default(),
                start: vec![c(0)?, c(1)?, c(2)?],
                goal: vec![c(3)?, c(4)?, c(5)?],
                optimal: num(6, "optimal")?,
            }
        } else {
            if words.len() != 9 {
                return Err(fail(
                    at,
                    format!(
                        "expected 9 tab-separated fields `bucket map width height sx sy gx gy optimal`, found {}",
                        words.len()
                    ),
                ));
            }
            let c = |i: usize| num(i, "coordinate").map(|v| v + 0.5);
            Problem {
                line: at,
                map: words[1].trim().to_string(),
                start: vec![c(4)?, c(5)?],
                goal: vec![c(6)?, c(7)?],
                optimal: num(8, "optimal")?,
            }
        };
        out.push(p);
    }
    Ok(out)
}

/// Where the map a scenario names is: as given (relative to the working directory), then
/// by its base name beside the scenario file, then under `maps`.
///
/// # Errors
/// A [`MapError`] listing the places tried.
pub fn resolve_map(name: &str, scenario: &Path, maps: Option<&Path>) -> Result<PathBuf, MapError> {
    let given = PathBuf::from(name);
    let base = given.file_name().map(PathBuf::from).unwrap_or_default();
    let mut tried = vec![given.clone()];
    if let Some(dir) = scenario.parent() {
        tried.push(dir.join(&base));
    }
    if let Some(dir) = maps {
        tried.push(dir.join(&base));
    }
    tried
        .iter()
        .find(|p| p.is_file())
        .cloned()
        .ok_or_else(|| MapError {
            file: scenario.to_path_buf(),
            line: 0,
            message: format!(
                "the map {name:?} is not at {}; pass --maps DIR",
                tried
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        })
}

/// What a scenario run plans: at most `limit` problems (all if `None`), the `k` cheapest
/// classes of each (the first is the shortest path, compared with the published optimum).
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// At most this many problems, from the first.
    pub limit: Option<usize>,
    /// Classes per problem (≥ 1).
    pub k: usize,
    /// Where else to look for maps (see [`resolve_map`]).
    pub maps: Option<PathBuf>,
}

/// One problem's outcome.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Outcome {
    /// Its line in the scenario file.
    pub line: usize,
    /// Our cheapest cost (`None`: no path found).
    pub cost: Option<f64>,
    /// The reference cost: the published optimum, or a second method's ([`run_against`]);
    /// `None` where the second method finds no path.
    pub optimal: Option<f64>,
    /// What `optimal` is ("published optimum", "A* cost").
    pub reference: &'static str,
    /// |cost − optimal| / max(optimal, 1); 0 where neither finds a path, ∞ where only one
    /// does.
    pub relative_difference: f64,
    /// Wall time of the query (the planner is built once per map).
    pub seconds: f64,
    /// States expanded.
    pub expansions: usize,
    /// Classes found.
    pub classes: usize,
    /// The cost of the k-th class, when k > 1 and found.
    pub kth_cost: Option<f64>,
    /// Why the search stopped.
    pub stop: &'static str,
}

/// The largest relative difference from a published optimum that counts as equal: the files
/// print 5–8 significant digits.
pub const MATCH_TOLERANCE: f64 = 1e-5;

impl Outcome {
    /// Whether our cost equals the published optimum (within [`MATCH_TOLERANCE`]).
    #[must_use]
    pub fn matched(&self) -> bool {
        self.relative_difference <= MATCH_TOLERANCE
    }
}

/// Plans the problems of scenario file `file`, each map's planner built once; `progress`
/// hears (done, total) after each problem.
///
/// # Errors
/// An [`crate::InputError`] for an unreadable scenario file, a map that cannot be found or
/// read, or a problem whose start or goal the map blocks (naming its line).
pub fn run(
    file: &Path,
    opts: &RunOptions,
    progress: impl FnMut(usize, usize),
) -> Result<Vec<Outcome>, crate::InputError> {
    run_against(
        file,
        opts,
        ("published optimum", |_, p| p.optimal),
        progress,
    )
}

/// A map's planner and its grid, built once per map of a scenario run.
type Built = (
    crate::session::AnyPlanner,
    Option<std::sync::Arc<crate::map::OccupancyGrid>>,
);

/// [`run`] with each problem's reference cost from `reference` = (its name, the cost given
/// the map and the problem, NaN or ∞ for no path) instead of the file's `optimal` column: a
/// second method's shortest path, for scenario files whose optimum is not published (and
/// whose problems may have no path: then the planner must find none).
///
/// # Errors
/// As [`run`].
pub fn run_against(
    file: &Path,
    opts: &RunOptions,
    (name, mut reference): (
        &'static str,
        impl FnMut(&crate::map::OccupancyGrid, &Problem) -> f64,
    ),
    mut progress: impl FnMut(usize, usize),
) -> Result<Vec<Outcome>, crate::InputError> {
    use crate::InputError;
    let problems = read(file).map_err(|e| InputError::new("scenarios", e))?;
    let take = opts.limit.unwrap_or(problems.len()).min(problems.len());
    let mut planners: std::collections::HashMap<PathBuf, Built> = std::collections::HashMap::new();
    let mut out = Vec::with_capacity(take);
    let query = crate::scene::QuerySpec {
        k: Some(opts.k.max(1)),
        ..crate::scene::QuerySpec::default()
    };
    for (done, p) in problems.iter().take(take).enumerate() {
        let map = resolve_map(&p.map, file, opts.maps.as_deref())
            .map_err(|e| InputError::new("scenarios", e))?;
        if !planners.contains_key(&map) {
            let text = serde_json::json!({"map": {"file": map}, "start": p.start, "goal": p.goal})
                .to_string();
            let spec = crate::scene::parse(&text)?;
            let planner = crate::session::AnyPlanner::new(&spec)?;
            planners.insert(map.clone(), (planner, spec.map_grid));
        }
        let (planner, grid) = planners
            .get_mut(&map)
            .ok_or_else(|| InputError::new("scenarios", "the planner was just built"))?;
        let optimal = match grid {
            Some(g) => Some(reference(g, p)).filter(|c| c.is_finite()),
            None => Some(p.optimal),
        };
        let t = std::time::Instant::now();
        let plan = planner
            .plan(&p.start, &p.goal, &query)
            .map_err(|e| InputError::new(format!("{}:{}", file.display(), p.line), e))?;
        let seconds = t.elapsed().as_secs_f64();
        let cost = plan.classes.first().map(|c| c.cost);
        out.push(Outcome {
            line: p.line,
            cost,
            optimal,
            reference: name,
            relative_difference: match (cost, optimal) {
                (Some(c), Some(o)) => (c - o).abs() / o.max(1.0),
                (None, None) => 0.0,
                _ => f64::INFINITY,
            },
            seconds,
            expansions: plan.stats.expansions,
            classes: plan.classes.len(),
            kth_cost: (opts.k > 1)
                .then(|| plan.classes.get(opts.k - 1).map(|c| c.cost))
                .flatten(),
            stop: plan.stats.stop,
        });
        progress(done + 1, take);
    }
    Ok(out)
}

/// A table of the outcomes and a summary line: problems, matched, the largest relative
/// difference, median and total query time.
#[must_use]
pub fn table(outcomes: &[Outcome], k: usize) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = write!(
        s,
        "{:>6}  {:>12}  {:>12}  {:>9}  {:>9}  {:>10}",
        "line", "cost", "optimal", "rel diff", "ms", "expanded"
    );
    if k > 1 {
        let _ = write!(s, "  {:>7}  {:>12}", "classes", format!("cost #{k}"));
    }
    s.push('\n');
    for o in outcomes {
        let text = |c: Option<f64>| c.map_or_else(|| "none".to_string(), |c| format!("{c:.6}"));
        let (cost, optimal) = (text(o.cost), text(o.optimal));
        let _ = write!(
            s,
            "{:>6}  {cost:>12}  {optimal:>12}  {:>9.1e}  {:>9.2}  {:>10}",
            o.line,
            o.relative_difference,
            o.seconds * 1e3,
            o.expansions
        );
        if k > 1 {
            let kth = o
                .kth_cost
                .map_or_else(|| "-".to_string(), |c| format!("{c:.6}"));
            let _ = write!(s, "  {:>7}  {kth:>12}", o.classes);
        }
        s.push('\n');
    }
    let _ = write!(s, "{}", summary(outcomes));
    s
}

/// The summary of a run, one line.
#[must_use]
pub fn summary(outcomes: &[Outcome]) -> String {
    let matched = outcomes.iter().filter(|o| o.matched()).count();
    let worst = outcomes
        .iter()
        .map(|o| o.relative_difference)
        .fold(0.0, f64::max);
    let mut times: Vec<f64> = outcomes.iter().map(|o| o.seconds).collect();
    times.sort_by(f64::total_cmp);
    let median = times.get(times.len() / 2).copied().unwrap_or(0.0);
    let total: f64 = times.iter().sum();
    let reference = outcomes
        .first()
        .map_or("published optimum", |o| o.reference);
    format!(
        "{} problems, {matched} equal to the {reference} (within {MATCH_TOLERANCE:e} relative); largest relative difference {worst:.1e}; query time median {:.2} ms, total {:.3} s",
        outcomes.len(),
        median * 1e3,
        total
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn problems(name: &str, text: &str) -> Result<Vec<Problem>, MapError> {
        let dir = std::env::temp_dir().join(format!("chi-scen-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join(name);
        std::fs::write(&file, text).unwrap();
        read(&file)
    }

    #[test]
    fn version_lines_old_files_and_spaces_all_read() {
        let line = "0\tarena.map\t49\t49\t1\t11\t1\t12\t1";
        for (name, text) in [
            ("v1.scen", format!("version 1\n{line}\n")),
            ("v10.scen", format!("version 1.0\n{line}\n")),
            ("old.scen", format!("{line}\n")),
            (
                "spaces.scen",
                format!("version 1\n{}\n", line.replace('\t', " ")),
            ),
            ("crlf.scen", format!("version 1\r\n{line}\r\n")),
        ] {
            let p = problems(name, &text).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(p.len(), 1, "{name}");
            assert_eq!(p[0].start, vec![1.5, 11.5], "{name}");
            assert_eq!(p[0].map, "arena.map", "{name}");
        }
        let e = problems("v2.scen", &format!("version 2\n{line}\n")).unwrap_err();
        assert_eq!(e.line, 1);
    }
}
