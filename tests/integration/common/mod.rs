//! Shapes shared by the integration tests: rings, loops, and parametric triangulations.
#![allow(
    dead_code,
    reason = "each test binary uses a different subset of the shapes"
)]

use chi_core::prelude::*;
use std::f64::consts::{PI, TAU};

/// A regular n-gon of radius r in the xy-plane, counter-clockwise seen from +z, centred at c.
pub fn ring(n: usize, r: f64, c: [f64; 3]) -> Vec<Point<3>> {
    (0..n)
        .map(|i| {
            let t = i as f64 / n as f64 * TAU;
            Point::<3>::new(c[0] + r * t.cos(), c[1] + r * t.sin(), c[2])
        })
        .collect()
}

/// A closed polygon in the xz-plane through the point (cx − r, 0, 0) … a circle of radius r
/// centred at (cx, 0, 0): it threads a unit ring at the origin once when cx = 1, r = 1.
pub fn xz_loop(n: usize, cx: f64, r: f64) -> Vec<Point<3>> {
    (0..n)
        .map(|i| {
            let t = i as f64 / n as f64 * TAU;
            Point::<3>::new(cx + r * t.cos(), 0.0, r * t.sin())
        })
        .collect()
}

/// Points of a UV sphere (radius r) as triangles with outward orientation: `bands` latitude
/// bands, `sectors` longitudes, poles as fan vertices. Coordinates (x, y, z).
pub fn uv_sphere(r: f64, bands: usize, sectors: usize) -> Vec<[[f64; 3]; 3]> {
    let p = |i: usize, j: usize| -> [f64; 3] {
        // i = 0 south pole … bands north pole.
        if i == 0 {
            return [0.0, 0.0, -r];
        }
        if i == bands {
            return [0.0, 0.0, r];
        }
        let th = -PI / 2.0 + PI * i as f64 / bands as f64;
        let ph = TAU * (j % sectors) as f64 / sectors as f64;
        [
            r * th.cos() * ph.cos(),
            r * th.cos() * ph.sin(),
            r * th.sin(),
        ]
    };
    let mut tris = Vec::new();
    for j in 0..sectors {
        tris.push([p(0, 0), p(1, j + 1), p(1, j)]);
        tris.push([p(bands - 1, j), p(bands - 1, j + 1), p(bands, 0)]);
        for i in 1..bands - 1 {
            tris.push([p(i, j), p(i, j + 1), p(i + 1, j + 1)]);
            tris.push([p(i, j), p(i + 1, j + 1), p(i + 1, j)]);
        }
    }
    tris
}

/// Embeds (x, y, z) triangles into R^D by a coordinate map.
pub fn embed<const D: usize>(
    tris: &[[[f64; 3]; 3]],
    f: impl Fn([f64; 3]) -> Point<D>,
) -> Vec<Simplex<D>> {
    tris.iter()
        .map(|t| Simplex::new(t.iter().map(|v| f(*v)).collect()))
        .collect()
}

/// The paper's section 4.1 torus in R^5 (x1 = x2 = 0), triangulated on an n × n grid of
/// (θ', φ'):
/// x3 = (R + r cos φ') cos θ' − (R + r), x4 = (R + r cos φ') sin θ', x5 = r sin φ'.
pub fn paper_torus(big_r: f64, r: f64, n: usize) -> Vec<Simplex<5>> {
    paper_torus_grid(big_r, r, n, n)
}

/// [`paper_torus`] on an `nt` × `np` grid of (θ', φ'): 2 nt np triangles.
pub fn paper_torus_grid(big_r: f64, r: f64, nt: usize, np: usize) -> Vec<Simplex<5>> {
    let p = |i: usize, j: usize| -> Point<5> {
        let th = TAU * (i % nt) as f64 / nt as f64;
        let ph = TAU * (j % np) as f64 / np as f64;
        let rho = big_r + r * ph.cos();
        Point::<5>::from_column_slice(&[
            0.0,
            0.0,
            rho * th.cos() - (big_r + r),
            rho * th.sin(),
            r * ph.sin(),
        ])
    };
    let mut out = Vec::new();
    for i in 0..nt {
        for j in 0..np {
            out.push(Simplex::new(vec![p(i, j), p(i + 1, j), p(i + 1, j + 1)]));
            out.push(Simplex::new(vec![p(i, j), p(i + 1, j + 1), p(i, j + 1)]));
        }
    }
    out
}

/// A pseudo-random occupancy mask of `cells` cells, about one in `one_in` blocked (an LCG
/// from `seed`, the top bits of each state), row-major like a map file.
pub fn random_blocked(cells: usize, seed: u64, one_in: u64) -> Vec<bool> {
    let mut x = seed;
    (0..cells)
        .map(|_| {
            x = x
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (x >> 33).is_multiple_of(one_in)
        })
        .collect()
}

/// An 8-connected component of a grid's blocked cells: its first cell in row-major order
/// (column, row) and whether any of its cells is on the grid's edge.
pub struct BlockedComponent {
    pub first: (usize, usize),
    pub on_edge: bool,
}

/// The 8-connected components of the blocked cells of a `w` × `h` row-major mask, by a
/// flood fill, in the order of their first cells.
pub fn blocked_components((w, h): (usize, usize), blocked: &[bool]) -> Vec<BlockedComponent> {
    assert_eq!(blocked.len(), w * h);
    let mut seen = vec![false; w * h];
    let mut out = Vec::new();
    for start in 0..w * h {
        if !blocked[start] || seen[start] {
            continue;
        }
        let (mut stack, mut on_edge) = (vec![start], false);
        seen[start] = true;
        while let Some(i) = stack.pop() {
            let (x, y) = (i % w, i / w);
            on_edge |= x == 0 || y == 0 || x == w - 1 || y == h - 1;
            for (dx, dy) in (-1..=1).flat_map(|dx| (-1..=1).map(move |dy| (dx, dy))) {
                let (Some(nx), Some(ny)) = (x.checked_add_signed(dx), y.checked_add_signed(dy))
                else {
                    continue;
                };
                let j = ny * w + nx;
                if nx < w && ny < h && blocked[j] && !seen[j] {
                    seen[j] = true;
                    stack.push(j);
                }
            }
        }
        out.push(BlockedComponent {
            first: (start % w, start / w),
            on_edge,
        });
    }
    out
}

/// The scene of a `w` × `h` occupancy map (`blocked`, row-major: a voxel obstacle with a
/// lattice cell per map cell) from the centre of cell `start` to that of cell `goal`, with
/// `query`.
pub fn occupancy_scene(
    (w, h): (usize, usize),
    blocked: &[bool],
    start: (usize, usize),
    goal: (usize, usize),
    query: &serde_json::Value,
) -> String {
    let occupied: Vec<usize> = (0..w * h).filter(|&i| blocked[i]).collect();
    serde_json::json!({
        "workspace": {"min": [0, 0], "max": [w, h]}, "grid": {"cells": [w, h]},
        "obstacles": [{"type": "voxels", "origin": [0, 0], "voxel_size": 1, "dims": [w, h],
                       "occupied": occupied}],
        "start": [start.0 as f64 + 0.5, start.1 as f64 + 0.5],
        "goal": [goal.0 as f64 + 0.5, goal.1 as f64 + 0.5],
        "query": query
    })
    .to_string()
}

/// Writes the MovingAI map `{name}.map` into `dir`, `h` rows of `row(y)` (`.` free, `@`
/// blocked), and its scenario file `{name}.map.scen` with one line per problem (start x, y,
/// goal x, y, the optimum column as given).
pub fn write_movingai(
    dir: &std::path::Path,
    name: &str,
    h: usize,
    row: impl Fn(usize) -> String,
    problems: &[(usize, usize, usize, usize, &str)],
) {
    let rows: Vec<String> = (0..h).map(row).collect();
    let w = rows.first().map_or(0, String::len);
    let mut map = format!("type octile\nheight {h}\nwidth {w}\nmap\n");
    for r in &rows {
        map.push_str(r);
        map.push('\n');
    }
    std::fs::write(dir.join(format!("{name}.map")), map).unwrap();
    let mut scen = String::from("version 1\n");
    for (sx, sy, gx, gy, optimal) in problems {
        let line = format!("0\t{name}.map\t{w}\t{h}\t{sx}\t{sy}\t{gx}\t{gy}\t{optimal}\n");
        scen.push_str(&line);
    }
    std::fs::write(dir.join(format!("{name}.map.scen")), scen).unwrap();
}

/// Runs `chi-plan` with `args` in `dir` and returns its stdout; panics with its stderr if
/// it fails.
pub fn chi_plan_ok(dir: &std::path::Path, args: &[&str]) -> String {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_chi-plan"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Asserts that the classes of `a` and `b`, taken pairwise in rank order, cost the same
/// within 1e-9 relative (paths of equal cost may sum their steps in another order). The
/// caller checks the counts: this compares as many as both hold.
pub fn assert_same_costs(a: &[chi_plan::output::ClassOut], b: &[chi_plan::output::ClassOut]) {
    for (x, y) in a.iter().zip(b) {
        assert!(
            (x.cost - y.cost).abs() <= 1e-9 * y.cost,
            "{} against {}",
            x.cost,
            y.cost
        );
    }
}
