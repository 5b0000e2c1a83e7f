//! Map files: the occupancy grids robots and benchmarks use, read into one [`OccupancyGrid`].
//!
//! * `.map` — MovingAI 2-D octile maps: `type octile`, `height H`, `width W`, `map`, then H
//!   rows of W characters; `.` `G` `S` are passable, everything else is blocked. Cell
//!   (x, y) — column x, row y of the file — is the world point (x + ½, y + ½).
//! * `.3dmap` — MovingAI Warframe voxel maps: `voxel X Y Z`, then one blocked `x y z` per
//!   line. Voxel (x, y, z) is the world point (x + ½, y + ½, z + ½).
//!
//! A grid has one lattice cell per map cell: a scene's `"map"` block sets its workspace, its
//! cell counts and its blocked cells from the file (see [`crate::scene`]).

use std::path::{Path, PathBuf};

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
    /// Per cell: 0 free, 1 occupied, 2 unknown.
    cells: Vec<u8>,
}

const FREE: u8 = 0;
const OCCUPIED: u8 = 1;
const UNKNOWN: u8 = 2;

/// The most cells a map may have: 2³², the lattice's vertex ids.
pub const MAX_MAP_CELLS: usize = 1 << 32;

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
        }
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

/// Reads a map file, its format chosen by its extension (`.map`, `.3dmap`).
///
/// # Errors
/// A [`MapError`] naming the file (and line) for a missing file, an unknown extension, a
/// truncated or malformed header, a wrong count, a cell out of range.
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
    let text =
        || std::fs::read_to_string(path).map_err(|e| fail(0, format!("cannot read the map: {e}")));
    match ext.as_str() {
        "map" => parse_movingai(&text()?).map_err(|(l, m)| fail(l, m)),
        "3dmap" => parse_warframe(&text()?).map_err(|(l, m)| fail(l, m)),
        other => Err(fail(
            0,
            format!(
                "unknown map type {:?}: expected .map (MovingAI), .3dmap (Warframe)",
                if other.is_empty() { "(none)" } else { other }
            ),
        )),
    }
}

/// A line-numbered failure of a parser.
type LineError = (usize, String);

/// `key value` at line `n` (1-based) of `lines`, the value parsed as a count.
fn header_count(lines: &[&str], n: usize, key: &str) -> Result<usize, LineError> {
    let line = lines
        .get(n - 1)
        .ok_or_else(|| (n, format!("the file ends before its `{key}` line")))?;
    let mut words = line.split_whitespace();
    match (words.next(), words.next(), words.next()) {
        (Some(k), Some(v), None) if k == key => {
            v.parse::<usize>().ok().filter(|&v| v > 0).ok_or_else(|| {
                (
                    n,
                    format!("`{key}` must be a positive whole number, not {v:?}"),
                )
            })
        }
        _ => Err((n, format!("expected `{key} <number>`, found {line:?}"))),
    }
}

/// A MovingAI octile map.
fn parse_movingai(text: &str) -> Result<OccupancyGrid, LineError> {
    let lines: Vec<&str> = text.lines().collect();
    match lines
        .first()
        .map(|l| l.split_whitespace().collect::<Vec<_>>())
    {
        Some(w) if w == ["type", "octile"] => {}
        Some(_) => return Err((1, format!("expected `type octile`, found {:?}", lines[0]))),
        None => return Err((1, "the file is empty: expected `type octile`".into())),
    }
    let h = header_count(&lines, 2, "height")?;
    let w = header_count(&lines, 3, "width")?;
    if lines.get(3).map(|l| l.trim()) != Some("map") {
        return Err((4, "expected the line `map` before the rows".into()));
    }
    if w.checked_mul(h).is_none_or(|n| n > MAX_MAP_CELLS) {
        return Err((2, format!("{w} × {h} cells are more than {MAX_MAP_CELLS}")));
    }
    let rows = &lines[4..];
    if rows.len() < h {
        return Err((
            4 + rows.len() + 1,
            format!("the file ends after {} of its {h} rows", rows.len()),
        ));
    }
    let mut g = OccupancyGrid::new(vec![w, h], vec![0.0, 0.0], 1.0, Cell::Free);
    for (y, row) in rows.iter().take(h).enumerate() {
        let row = row.trim_end_matches('\r');
        if row.len() != w {
            return Err((
                5 + y,
                format!("row {y} has {} characters, expected {w}", row.len()),
            ));
        }
        for (x, ch) in row.bytes().enumerate() {
            if !matches!(ch, b'.' | b'G' | b'S') {
                g.set(y * w + x, Cell::Occupied);
            }
        }
    }
    if let Some((i, extra)) = rows
        .iter()
        .enumerate()
        .skip(h)
        .find(|(_, r)| !r.trim().is_empty())
    {
        return Err((
            5 + i,
            format!("more rows than the height {h} says: {extra:?}"),
        ));
    }
    Ok(g)
}

/// A Warframe voxel map.
fn parse_warframe(text: &str) -> Result<OccupancyGrid, LineError> {
    let mut lines = text.lines().enumerate();
    let (_, head) = lines
        .next()
        .ok_or_else(|| (1, "the file is empty: expected `voxel X Y Z`".to_string()))?;
    let words: Vec<&str> = head.split_whitespace().collect();
    let dims: Vec<usize> = match words.as_slice() {
        ["voxel", x, y, z] => [x, y, z]
            .iter()
            .map(|v| v.parse::<usize>().ok().filter(|&v| v > 0))
            .collect::<Option<_>>()
            .ok_or_else(|| {
                (
                    1,
                    format!("voxel counts must be positive whole numbers: {head:?}"),
                )
            })?,
        _ => return Err((1, format!("expected `voxel X Y Z`, found {head:?}"))),
    };
    if dims
        .iter()
        .try_fold(1usize, |n, &d| n.checked_mul(d))
        .is_none_or(|n| n > MAX_MAP_CELLS)
    {
        return Err((1, format!("{dims:?} voxels are more than {MAX_MAP_CELLS}")));
    }
    let mut g = OccupancyGrid::new(dims.clone(), vec![0.0; 3], 1.0, Cell::Free);
    for (n, line) in lines {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let mut c = [0usize; 3];
        let mut words = line.split_whitespace();
        for (k, slot) in c.iter_mut().enumerate() {
            let v = words
                .next()
                .and_then(|w| w.parse::<usize>().ok())
                .ok_or_else(|| {
                    (
                        n + 1,
                        format!("expected three voxel coordinates `x y z`, found {line:?}"),
                    )
                })?;
            if v >= dims[k] {
                return Err((
                    n + 1,
                    format!("voxel {line:?} lies outside the map's {dims:?} voxels"),
                ));
            }
            *slot = v;
        }
        if words.next().is_some() {
            return Err((
                n + 1,
                format!("expected three voxel coordinates `x y z`, found {line:?}"),
            ));
        }
        let i = g.index(&c);
        g.set(i, Cell::Occupied);
    }
    Ok(g)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_small_octile_map_reads_row_by_row() {
        let g = parse_movingai("type octile\nheight 2\nwidth 3\nmap\n.@.\nT.G\n").unwrap();
        assert_eq!(g.dims, vec![3, 2]);
        let blocked: Vec<usize> = (0..6).filter(|&i| g.get(i) == Cell::Occupied).collect();
        assert_eq!(blocked, vec![1, 3]);
        assert_eq!(
            parse_movingai("type octile\nheight 2\nwidth 3\nmap\n.@.\n")
                .unwrap_err()
                .0,
            6
        );
        assert_eq!(
            parse_movingai("type octile\nheight 2\nwidth 3\nmap\n.@\nT.G\n")
                .unwrap_err()
                .0,
            5
        );
    }

    #[test]
    fn a_small_voxel_map_reads_voxel_by_voxel() {
        let g = parse_warframe("voxel 2 3 4\n1 2 3\n0 0 0\n").unwrap();
        assert_eq!(g.counts(), [22, 2, 0]);
        assert_eq!(g.get(g.index(&[1, 2, 3])), Cell::Occupied);
        assert_eq!(parse_warframe("voxel 2 3 4\n2 0 0\n").unwrap_err().0, 2);
        assert_eq!(parse_warframe("voxel 2 3\n").unwrap_err().0, 1);
    }
}
