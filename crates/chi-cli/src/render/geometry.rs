//! The geometry behind the pictures, free of plotters: the slices of skeleton simplices,
//! offset paths, clipping to the workspace and the views' projections.

use obstacles::Workspace;

/// A simplex's spatial pieces to draw: static scenes (`t` is `None`) its vertices — a
/// point, a segment, a triangle's outline; space-time scenes its slice at time `t` — a
/// point of an edge, a segment of a triangle.
pub(super) fn pieces(simplex: &[[f64; 4]], t: Option<f64>) -> Vec<[f64; 3]> {
    let space = |p: &[f64; 4]| [p[0], p[1], p[2]];
    let Some(t) = t else {
        let mut pts: Vec<[f64; 3]> = simplex.iter().map(space).collect();
        if pts.len() == 3 {
            pts.push(pts[0]);
        }
        return pts;
    };
    let mut out = Vec::new();
    for i in 0..simplex.len() {
        for j in i + 1..simplex.len() {
            let (a, b) = (simplex[i], simplex[j]);
            let (lo, hi) = if a[3] <= b[3] { (a, b) } else { (b, a) };
            if lo[3] <= t && t < hi[3] {
                let f = (t - lo[3]) / (hi[3] - lo[3]);
                out.push(std::array::from_fn(|k| lo[k] + f * (hi[k] - lo[k])));
            }
        }
    }
    out
}

/// A polyline moved sideways by `d` (left of its direction when positive): each vertex
/// along the mean of its segments' normals, scaled so the segments stay `d` away (up to a
/// factor 2 at sharp corners).
pub(super) fn offset_polyline(pts: &[(f64, f64)], d: f64) -> Vec<(f64, f64)> {
    if d == 0.0 || pts.len() < 2 {
        return pts.to_vec();
    }
    let normal = |a: (f64, f64), b: (f64, f64)| {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let n = dx.hypot(dy);
        if n == 0.0 {
            None
        } else {
            Some((-dy / n, dx / n))
        }
    };
    let normals: Vec<Option<(f64, f64)>> = pts.windows(2).map(|w| normal(w[0], w[1])).collect();
    (0..pts.len())
        .map(|i| {
            let before = i.checked_sub(1).and_then(|j| normals[j]);
            let after = normals.get(i).copied().flatten();
            let (nx, ny) = match (before, after) {
                (Some(a), Some(b)) => {
                    let (x, y) = (a.0 + b.0, a.1 + b.1);
                    let n = x.hypot(y);
                    if n < 1e-9 {
                        a
                    } else {
                        // The mean normal, lengthened by 1/cos of half the turn (at most 2).
                        let cos = (n / 2.0).max(0.5);
                        (x / n / cos, y / n / cos)
                    }
                }
                (Some(a), None) | (None, Some(a)) => a,
                (None, None) => (0.0, 0.0),
            };
            (pts[i].0 + d * nx, pts[i].1 + d * ny)
        })
        .collect()
}

/// Whether `p` lies in the workspace box (its first `sd` coordinates).
pub(super) fn inside(p: [f64; 3], ws: &Workspace, sd: usize) -> bool {
    (0..sd).all(|k| ws.min[k] <= p[k] && p[k] <= ws.max[k])
}

/// The part of segment a–b inside the workspace box (Liang–Barsky), if any. Skeletons that
/// reach the workspace's boundary are closed outside it, far away; pictures show the part
/// inside.
pub(super) fn clip(a: [f64; 3], b: [f64; 3], ws: &Workspace, sd: usize) -> Option<Vec<[f64; 3]>> {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for k in 0..sd {
        let d = b[k] - a[k];
        for (q, p) in [(a[k] - ws.min[k], -d), (ws.max[k] - a[k], d)] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
    }
    let at = |t: f64| std::array::from_fn(|k| a[k] + t * (b[k] - a[k]));
    (t0 <= t1).then(|| vec![at(t0), at(t1)])
}

/// Joins consecutive segments that share an end into polylines (a skeleton loop then draws
/// as one dashed line).
pub(super) fn chain(segments: impl IntoIterator<Item = Vec<[f64; 3]>>) -> Vec<Vec<[f64; 3]>> {
    let mut out: Vec<Vec<[f64; 3]>> = Vec::new();
    for s in segments {
        match (out.last_mut(), s.as_slice()) {
            (Some(line), [a, b]) if line.len() >= 2 && line.last() == Some(a) => line.push(*b),
            _ => out.push(s),
        }
    }
    out
}

/// A view: a projection of world points to the plane.
#[derive(Clone, Copy)]
pub(super) enum View {
    /// Cabinet-style oblique: x right, z up, y receding at 30°, halved.
    Oblique,
    /// Two world axes.
    Axes(usize, usize),
}

impl View {
    pub(super) fn project(self, p: [f64; 3]) -> (f64, f64) {
        match self {
            View::Oblique => {
                let (s, c) = (std::f64::consts::PI / 6.0).sin_cos();
                (p[0] + 0.5 * c * p[1], p[2] + 0.5 * s * p[1])
            }
            View::Axes(a, b) => (p[a], p[b]),
        }
    }

    pub(super) fn name(self) -> String {
        match self {
            View::Oblique => "oblique view".into(),
            View::Axes(a, b) => format!("{}–{} view", AXIS[a], AXIS[b]),
        }
    }
}

pub(super) const AXIS: [&str; 3] = ["x", "y", "z"];

/// The workspace box's edges (3-D) or rectangle (2-D).
pub(super) fn workspace_edges(ws: &Workspace, sd: usize) -> Vec<Vec<[f64; 3]>> {
    let (lo, hi) = (ws.min, ws.max);
    let c = |i: usize| -> [f64; 3] {
        [
            if i & 1 == 0 { lo[0] } else { hi[0] },
            if i & 2 == 0 { lo[1] } else { hi[1] },
            if i & 4 == 0 { lo[2] } else { hi[2] },
        ]
    };
    let mut out = Vec::new();
    let corners = if sd == 2 { 4 } else { 8 };
    for i in 0..corners {
        for bit in [1, 2, 4] {
            if i & bit == 0 && i | bit < corners {
                out.push(vec![c(i), c(i | bit)]);
            }
        }
    }
    out
}
