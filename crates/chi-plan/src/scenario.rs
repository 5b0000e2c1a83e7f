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
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, l)) if l.split_whitespace().collect::<Vec<_>>() == ["version", "1"] => {}
        Some((_, l)) => return Err(fail(1, format!("expected `version 1`, found {l:?}"))),
        None => return Err(fail(1, "the file is empty: expected `version 1`".into())),
    }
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
        let words: Vec<&str> = if three {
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
