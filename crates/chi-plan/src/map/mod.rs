//! Map files: the occupancy grids robots and benchmarks use, read into one [`OccupancyGrid`].
//!
//! * `.map` — MovingAI 2-D octile maps: `type octile`, `height H`, `width W`, `map`, then H
//!   rows of W characters; `.` `G` `S` are passable, everything else is blocked. Cell
//!   (x, y) — column x, row y of the file — is the world point (x + ½, y + ½).
//! * `.3dmap` — MovingAI Warframe voxel maps: `voxel X Y Z`, then one blocked `x y z` per
//!   line. Voxel (x, y, z) is the world point (x + ½, y + ½, z + ½).
//!
//! * `.yaml` / `.yml` — ROS map_server / nav2 maps and their PGM (P5, P2) or PNG image
//!   (see [`ros_cell`] and the rules in the `ros` module's docs): pixel (i, j) from the
//!   image's top-left is grid cell (i, H − 1 − j) at [ox + i·r, ox + (i+1)·r] ×
//!   [oy + (H−1−j)·r, oy + (H−j)·r].
//! * `.bt` — OctoMap binary trees: the voxel grid at the tree's resolution over its leaves'
//!   bounding box (voxel boundaries at multiples of the resolution, as OctoMap's keys);
//!   a voxel is occupied or free as the leaf covering it, unknown where no leaf does.
//!
//! A grid has one lattice cell per map cell: a scene's `"map"` block sets its workspace, its
//! cell counts and its blocked cells from the file (see [`crate::scene`]).

use std::path::{Path, PathBuf};

mod movingai;
mod octomap;
mod ros;

pub use ros::{OCCUPIED_VALUE, ros_cell};

/// What a map cell is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cell {
    /// Free space.
    Free,
    /// Occupied.
    Occupied,
    /// Not known to the map (ROS unknown, OctoMap space without a node).
    Unknown,
}

/// An occupancy grid read from a map file: cells of edge `resolution` from `origin`, flat
/// index (z·ny + y)·nx + x (x fastest); 2-D grids have two dims.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    /// Cells per axis (2 or 3 entries).
    pub dims: Vec<usize>,
    /// The lower corner of cell 0 (one entry per axis).
    pub origin: Vec<f64>,
    /// Cell edge length.
    pub resolution: f64,
    /// The file it was read from (empty for a grid made in code).
    pub file: PathBuf,
    /// Per cell: 0 free, 1 occupied, 2 unknown.
    cells: Vec<u8>,
}

const FREE: u8 = 0;
const OCCUPIED: u8 = 1;
const UNKNOWN: u8 = 2;

/// The most memory a map may need to be read and planned on, estimated before anything
/// big is allocated: 4 GiB.
pub const MAX_MAP_BYTES: usize = 4 << 30;

/// Estimated bytes a map cell costs: its code here (1), and in the planner the blocked-cell
/// masks and the free-cell bit of the implicit lattice (3 and a bit, see
/// `planner::MAX_LATTICE_BYTES`).
pub const BYTES_PER_MAP_CELL: usize = 4;

/// The number of cells of a map of `dims`, if its estimated memory is within
/// [`MAX_MAP_BYTES`]; else what it would need, as a message.
///
/// # Errors
/// The message, naming the cells, the estimate and the limit.
pub fn check_size(dims: &[usize]) -> Result<usize, String> {
    let gib = |b: f64| b / f64::from(1u32 << 30);
    let n = dims.iter().try_fold(1usize, |n, &d| n.checked_mul(d));
    match n {
        Some(n) if n.saturating_mul(BYTES_PER_MAP_CELL) <= MAX_MAP_BYTES => Ok(n),
        _ => {
            let cells: f64 = dims.iter().map(|&d| d as f64).product();
            let shown: Vec<String> = dims.iter().map(ToString::to_string).collect();
            Err(format!(
                "a map of {} cells ({:.3e}) needs about {:.1} GiB to read and plan on ({BYTES_PER_MAP_CELL} bytes a cell), more than the {:.1} GiB supported",
                shown.join(" × "),
                cells,
                gib(cells * BYTES_PER_MAP_CELL as f64),
                gib(MAX_MAP_BYTES as f64)
            ))
        }
    }
}

/// Why a map file was refused: the file, the line (0 when it is not about one line), and
/// what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MapError {
    /// The file.
    pub file: PathBuf,
    /// 1-based line number, or 0.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for MapError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line == 0 {
            write!(f, "{}: {}", self.file.display(), self.message)
        } else {
            write!(f, "{}:{}: {}", self.file.display(), self.line, self.message)
        }
    }
}

impl std::error::Error for MapError {}

impl OccupancyGrid {
    /// A grid of `dims` cells, all `fill`.
    ///
    /// # Panics
    /// If the dims are empty or hold a zero.
    #[must_use]
    pub fn new(dims: Vec<usize>, origin: Vec<f64>, resolution: f64, fill: Cell) -> Self {
        assert!(!dims.is_empty() && dims.iter().all(|&d| d > 0));
        let n = dims.iter().product();
        Self {
            origin,
            resolution,
            cells: vec![code(fill); n],
            dims,
            file: PathBuf::new(),
        }
    }

    /// A grid from cell codes in flat order, x fastest (0 free, 1 occupied, 2 unknown): a
    /// map held in memory (a numpy array, a ROS message).
    ///
    /// # Errors
    /// A message for 2 or 3 dims with a zero, codes of another length or value, a resolution
    /// that is not positive and finite, an origin of another length or not finite, a grid
    /// too large ([`check_size`]).
    pub fn from_codes(
        dims: Vec<usize>,
        origin: Vec<f64>,
        resolution: f64,
        codes: Vec<u8>,
    ) -> Result<Self, String> {
        if !(2..=3).contains(&dims.len()) || dims.contains(&0) {
            return Err(format!("a map has 2 or 3 positive sizes, not {dims:?}"));
        }
        let n = check_size(&dims)?;
        if codes.len() != n {
            return Err(format!(
                "{} cells given for a {dims:?} grid of {n}",
                codes.len()
            ));
        }
        if let Some(i) = codes.iter().position(|&c| c > UNKNOWN) {
            return Err(format!(
                "cell {i} has code {}: 0 free, 1 occupied, 2 unknown",
                codes[i]
            ));
        }
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(format!(
                "the resolution must be a positive number, not {resolution}"
            ));
        }
        if origin.len() != dims.len() || origin.iter().any(|o| !o.is_finite()) {
            return Err(format!(
                "the origin must be {} finite numbers, not {origin:?}",
                dims.len()
            ));
        }
        Ok(Self {
            dims,
            origin,
            resolution,
            file: PathBuf::from("<grid>"),
            cells: codes,
        })
    }

    /// Number of cells.
    #[must_use]
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Whether the grid has no cells (never, by construction).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// The flat index of integer cell coordinates (missing ones 0).
    #[must_use]
    pub fn index(&self, c: &[usize]) -> usize {
        let mut i = 0;
        for k in (0..self.dims.len()).rev() {
            i = i * self.dims[k] + c.get(k).copied().unwrap_or(0);
        }
        i
    }

    /// The cell at flat index `i`.
    #[must_use]
    pub fn get(&self, i: usize) -> Cell {
        match self.cells[i] {
            FREE => Cell::Free,
            OCCUPIED => Cell::Occupied,
            _ => Cell::Unknown,
        }
    }

    /// Sets the cell at flat index `i`.
    pub fn set(&mut self, i: usize, c: Cell) {
        self.cells[i] = code(c);
    }

    /// The cells in flat order, one code each: 0 free, 1 occupied, 2 unknown.
    #[must_use]
    pub fn codes(&self) -> &[u8] {
        &self.cells
    }

    /// How many cells are free, occupied and unknown.
    #[must_use]
    pub fn counts(&self) -> [usize; 3] {
        let mut n = [0; 3];
        for &c in &self.cells {
            n[usize::from(c)] += 1;
        }
        n
    }

    /// The blocked cells when unknown ones count as `unknown_blocked` says.
    #[must_use]
    pub fn blocked(&self, unknown_blocked: bool) -> Vec<bool> {
        self.cells
            .iter()
            .map(|&c| c == OCCUPIED || (c == UNKNOWN && unknown_blocked))
            .collect()
    }

    /// The upper corner of the grid's box.
    #[must_use]
    pub fn max(&self) -> Vec<f64> {
        self.origin
            .iter()
            .zip(&self.dims)
            .map(|(o, &d)| o + d as f64 * self.resolution)
            .collect()
    }
}

fn code(c: Cell) -> u8 {
    match c {
        Cell::Free => FREE,
        Cell::Occupied => OCCUPIED,
        Cell::Unknown => UNKNOWN,
    }
}

/// A line-numbered failure of a parser: (1-based line, or 0; what is wrong).
type LineError = (usize, String);

/// Reads a map file, its format chosen by its extension: `.map` (MovingAI), `.3dmap`
/// (Warframe), `.yaml`/`.yml` (ROS map_server, with its PGM or PNG image), `.bt` (OctoMap).
///
/// # Errors
/// A [`MapError`] naming the file (and line) for a missing file, an unknown extension, a
/// truncated or malformed header, a wrong count, a cell out of range, a bad threshold, a
/// rotated origin, a truncated tree, a map too large for memory.
pub fn read(path: &Path) -> Result<OccupancyGrid, MapError> {
    let fail = |line: usize, message: String| MapError {
        file: path.to_path_buf(),
        line,
        message,
    };
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or_default()
        .to_ascii_lowercase();
    let bytes = || std::fs::read(path).map_err(|e| fail(0, format!("cannot read the map: {e}")));
    let text = || {
        String::from_utf8(bytes()?).map_err(|_| fail(0, "the map is not UTF-8 text".to_string()))
    };
    let grid = match ext.as_str() {
        "map" => movingai::parse_movingai(&text()?).map_err(|(l, m)| fail(l, m)),
        "3dmap" => movingai::parse_warframe(&text()?).map_err(|(l, m)| fail(l, m)),
        "yaml" | "yml" => ros::read(path, &text()?),
        "bt" => octomap::parse(&bytes()?).map_err(|(l, m)| fail(l, m)),
        other => Err(fail(
            0,
            format!(
                "unknown map type {:?}: expected .map (MovingAI), .3dmap (Warframe), .yaml (ROS map_server), .bt (OctoMap)",
                if other.is_empty() { "(none)" } else { other }
            ),
        )),
    };
    grid.map(|g| OccupancyGrid {
        file: path.to_path_buf(),
        ..g
    })
}
