//! The command line's map pieces: `chi-plan map-info FILE` and the scene that
//! `chi-plan plan --map FILE --start … --goal …` stands for.

use std::path::Path;

use serde::Serialize;

use chi_plan::InputError;
use chi_plan::map::{self, OccupancyGrid};
use chi_plan::scene::{self, SceneSpec};
use chi_plan::session::AnyPlanner;

/// A point on the command line: `X,Y` or `X,Y,Z`.
///
/// # Errors
/// An [`InputError`] at `flag` unless the text is 2 or 3 comma-separated finite numbers.
pub fn parse_point(flag: &str, text: &str) -> Result<Vec<f64>, InputError> {
    let p: Option<Vec<f64>> = text
        .split(',')
        .map(|w| w.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect();
    match p {
        Some(p) if (2..=3).contains(&p.len()) => Ok(p),
        _ => Err(InputError::new(
            flag,
            format!("expected X,Y or X,Y,Z (finite numbers), not {text:?}"),
        )),
    }
}

/// What `plan --map` takes besides the map.
pub struct MapScene<'a> {
    /// The map file.
    pub map: &'a Path,
    /// Start and goal in world coordinates.
    pub start: &'a [f64],
    /// The goal.
    pub goal: &'a [f64],
    /// Whether unknown cells are free (else blocked).
    pub unknown_free: bool,
    /// The robot's radius (0: a point).
    pub robot_radius: f64,
}

/// The scene `plan --map` stands for: the map (one lattice cell per map cell, full
/// connectivity), the start and goal, k = 1 unless `--k` says otherwise.
///
/// # Errors
/// As [`scene::parse_with_base`]: a map that cannot be read, a start or goal with the wrong
/// number of coordinates.
pub fn scene(m: &MapScene<'_>) -> Result<SceneSpec, InputError> {
    let text = serde_json::json!({
        "map": {
            "file": m.map,
            "unknown": if m.unknown_free { "free" } else { "blocked" },
        },
        "start": m.start,
        "goal": m.goal,
        "robot_radius": m.robot_radius,
    })
    .to_string();
    scene::parse_with_base(&text, None)
}

/// What `map-info` prints.
#[derive(Debug, Serialize)]
pub struct MapInfo {
    /// The file.
    pub file: String,
    /// Cells per axis.
    pub dims: Vec<usize>,
    /// Cell edge.
    pub resolution: f64,
    /// The box's lower corner.
    pub min: Vec<f64>,
    /// The box's upper corner.
    pub max: Vec<f64>,
    /// Occupied cells.
    pub occupied: usize,
    /// Free cells.
    pub free: usize,
    /// Unknown cells.
    pub unknown: usize,
    /// χ components of the map with unknown cells blocked (the holes a plan tells apart:
    /// blocked components in 2-D, skeleton loops in 3-D); `None` when the planner could not be
    /// built (the reason is in `holes_note`).
    pub holes: Option<usize>,
    /// Why `holes` is missing, or which skeletons counted them.
    pub holes_note: String,
    /// The sizes of the blocked components (unknown cells blocked; 2-D: 8-connected, those
    /// not touching the border, the holes; 3-D: 26-connected), in cells: (smallest, largest,
    /// how many) per power-of-two bucket. A `skeleton.min_size` (`--min-hole`) of s world
    /// units keeps those of at least s / resolution^D cells.
    pub component_sizes: Vec<(usize, usize, usize)>,
}

/// The sizes of the map's blocked components, bucketed by powers of two (see
/// [`MapInfo::component_sizes`]).
fn component_sizes(grid: &OccupancyGrid) -> Vec<(usize, usize, usize)> {
    let sd = grid.dims.len();
    let mut dims = [1usize; 3];
    dims[..sd].copy_from_slice(&grid.dims);
    // The blocked cells only: a Warframe map of 240 M cells has a few hundred thousand.
    let blocked: Vec<usize> = grid
        .codes()
        .iter()
        .enumerate()
        .filter(|&(_, &c)| c != 0)
        .map(|(i, _)| i)
        .collect();
    let (labels, n) = obstacles::skeleton::voxel::betti::solid_components_of(
        &blocked,
        dims,
        sd == 2,
        obstacles::skeleton::voxel::Adjacency::Closed,
    );
    let mut count = vec![0usize; n];
    let mut border = vec![false; n];
    for (&i, &l) in blocked.iter().zip(&labels) {
        count[l as usize] += 1;
        let c = [i % dims[0], (i / dims[0]) % dims[1]];
        if sd == 2 && (c[0] == 0 || c[1] == 0 || c[0] + 1 == dims[0] || c[1] + 1 == dims[1]) {
            border[l as usize] = true;
        }
    }
    let mut buckets: Vec<(usize, usize, usize)> = Vec::new();
    for (l, &c) in count.iter().enumerate() {
        if border[l] {
            continue;
        }
        let b = usize::BITS - 1 - c.leading_zeros();
        let lo = 1usize << b;
        match buckets.iter_mut().find(|(a, _, _)| *a == lo) {
            Some(e) => e.2 += 1,
            None => buckets.push((lo, 2 * lo - 1, 1)),
        }
    }
    buckets.sort_unstable();
    buckets
}

/// Reads a map and counts its cells and holes.
///
/// # Errors
/// A [`map::MapError`] as an [`InputError`] at the file.
pub fn info(file: &Path) -> Result<MapInfo, InputError> {
    let grid = map::read(file).map_err(|e| InputError::new("map", e))?;
    let [free, occupied, unknown] = grid.counts();
    let (holes, holes_note) = match holes(file, &grid) {
        Ok(n) => (Some(n), "unknown cells blocked, a point robot".to_string()),
        Err(e) => (None, e.to_string()),
    };
    Ok(MapInfo {
        file: file.display().to_string(),
        dims: grid.dims.clone(),
        resolution: grid.resolution,
        min: grid.origin.clone(),
        max: grid.max(),
        occupied,
        free,
        unknown,
        holes,
        holes_note,
        component_sizes: component_sizes(&grid),
    })
}

/// The planner's χ components on the map (unknown blocked), start and goal unused.
fn holes(file: &Path, grid: &OccupancyGrid) -> Result<usize, InputError> {
    let centre: Vec<f64> = grid
        .origin
        .iter()
        .zip(grid.max())
        .map(|(a, b)| f64::midpoint(*a, b))
        .collect();
    let spec = scene(&MapScene {
        map: file,
        start: &centre,
        goal: &centre,
        unknown_free: false,
        robot_radius: 0.0,
    })?;
    Ok(AnyPlanner::new(&spec)?.components())
}

impl MapInfo {
    /// The human-readable form.
    #[must_use]
    pub fn text(&self) -> String {
        let dims: Vec<String> = self.dims.iter().map(ToString::to_string).collect();
        let corner = |v: &[f64]| {
            // Rounded to 1e-9 for show: origin + n·resolution carries float noise.
            let s: Vec<String> = v
                .iter()
                .map(|x| format!("{}", (x * 1e9).round() / 1e9))
                .collect();
            format!("({})", s.join(", "))
        };
        let total = (self.occupied + self.free + self.unknown).max(1) as f64;
        let pct = |n: usize| 100.0 * n as f64 / total;
        let holes = self
            .holes
            .map_or_else(|| "unknown".to_string(), |n| n.to_string());
        let sizes: Vec<String> = self
            .component_sizes
            .iter()
            .map(|(lo, hi, n)| {
                if lo == hi {
                    format!("{lo}: {n}")
                } else {
                    format!("{lo}–{hi}: {n}")
                }
            })
            .collect();
        format!(
            "map        {}\ncells      {} ({} in all), resolution {}\nbounds     {} to {}\noccupied   {} ({:.1} %)\nfree       {} ({:.1} %)\nunknown    {} ({:.1} %)\nholes      {holes} ({})\nsizes      {} (blocked components, cells each: how many)",
            self.file,
            dims.join(" × "),
            self.occupied + self.free + self.unknown,
            self.resolution,
            corner(&self.min),
            corner(&self.max),
            self.occupied,
            pct(self.occupied),
            self.free,
            pct(self.free),
            self.unknown,
            pct(self.unknown),
            self.holes_note,
            if sizes.is_empty() {
                "none".to_string()
            } else {
                sizes.join(", ")
            },
        )
    }
}
