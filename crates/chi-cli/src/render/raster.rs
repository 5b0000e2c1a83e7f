//! A map as filled rectangles: the occupancy image of a 2-D map, and for a 3-D map its
//! occupied voxels projected along one axis, shaded by how many lie behind each pixel.
//!
//! Runs of equal cells along x merge into one rectangle, so a 256² city map is a few
//! thousand rectangles, not 65 536 (an SVG stays small).

use plotters::style::RGBColor;

use chi_plan::map::{Cell, OccupancyGrid};

/// An occupied map cell.
pub(super) const OCCUPIED: RGBColor = RGBColor(95, 95, 95);
/// A cell the map does not know, when unknown cells are blocked.
pub(super) const UNKNOWN_BLOCKED: RGBColor = RGBColor(196, 196, 210);
/// A cell the map does not know, when unknown cells are free.
pub(super) const UNKNOWN_FREE: RGBColor = RGBColor(232, 232, 240);

/// One filled rectangle: [x0, y0] to [x1, y1] in world coordinates of the view's axes.
pub(super) struct Rect {
    pub lo: [f64; 2],
    pub hi: [f64; 2],
    pub colour: RGBColor,
}

/// Merges runs of equal shades along the first axis of a `w` × `h` image of shade codes
/// (0 = nothing drawn) into rectangles, cell (i, j) covering `origin + (i, j)·size`.
fn runs(
    w: usize,
    h: usize,
    shade: impl Fn(usize, usize) -> u8,
    colour: impl Fn(u8) -> RGBColor,
    origin: [f64; 2],
    size: [f64; 2],
) -> Vec<Rect> {
    let mut out = Vec::new();
    for j in 0..h {
        let mut i = 0;
        while i < w {
            let s = shade(i, j);
            let start = i;
            while i < w && shade(i, j) == s {
                i += 1;
            }
            if s != 0 {
                out.push(Rect {
                    lo: [
                        origin[0] + start as f64 * size[0],
                        origin[1] + j as f64 * size[1],
                    ],
                    hi: [
                        origin[0] + i as f64 * size[0],
                        origin[1] + (j + 1) as f64 * size[1],
                    ],
                    colour: colour(s),
                });
            }
        }
    }
    out
}

/// A 2-D map's occupied and unknown cells.
pub(super) fn image_2d(g: &OccupancyGrid, unknown_blocked: bool) -> Vec<Rect> {
    let (w, h) = (g.dims[0], g.dims[1]);
    let unknown = if unknown_blocked {
        UNKNOWN_BLOCKED
    } else {
        UNKNOWN_FREE
    };
    runs(
        w,
        h,
        |i, j| match g.get(j * w + i) {
            Cell::Free => 0,
            Cell::Occupied => 1,
            Cell::Unknown => 2,
        },
        |s| if s == 1 { OCCUPIED } else { unknown },
        [g.origin[0], g.origin[1]],
        [g.resolution; 2],
    )
}

/// A value in [0, 255] as a byte (clamped there first).
#[expect(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "clamped to [0, 255]"
)]
fn byte(v: f64) -> u8 {
    v.round().clamp(0.0, 255.0) as u8
}

/// Shades of a projection: 1 (one voxel deep) to `LEVELS` (a solid column).
const LEVELS: u8 = 6;

/// A 3-D map's occupied voxels seen along the axis other than `a` and `b`: each (a, b)
/// pixel shaded by the fraction of its column that is occupied (darker is more).
pub(super) fn projection_3d(g: &OccupancyGrid, a: usize, b: usize) -> Vec<Rect> {
    let c = 3 - a - b;
    let d = &g.dims;
    let mut count = vec![0u32; d[a] * d[b]];
    let mut at = [0usize; 3];
    for z in 0..d[2] {
        at[2] = z;
        for y in 0..d[1] {
            at[1] = y;
            let row = (z * d[1] + y) * d[0];
            for x in 0..d[0] {
                if g.get(row + x) == Cell::Occupied {
                    at[0] = x;
                    count[at[b] * d[a] + at[a]] += 1;
                }
            }
        }
    }
    let depth = d[c] as f64;
    runs(
        d[a],
        d[b],
        |i, j| {
            let n = count[j * d[a] + i];
            if n == 0 {
                0
            } else {
                // 1 voxel → shade 1; a full column → LEVELS; logarithmic between.
                let f = (f64::from(n).ln_1p() / depth.ln_1p()).clamp(0.0, 1.0);
                1 + byte(f * f64::from(LEVELS - 1))
            }
        },
        |s| {
            let f = f64::from(s - 1) / f64::from(LEVELS - 1);
            let v = byte(200.0 - 150.0 * f);
            RGBColor(v, v, v)
        },
        [g.origin[a], g.origin[b]],
        [g.resolution; 2],
    )
}
