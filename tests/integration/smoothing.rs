//! `query.smooth`: each class's path shortened within its class. Checked against facts the
//! planner does not compute: the analytic shortest path around a disc (tangent – arc –
//! tangent), the winding angle of a path about each disc centre (summed here from the
//! points), the distance of every segment from every disc, and the lattice's speed limit.

use chi_plan::output::{ClassOut, PlanOut};
use chi_plan::scene;
use chi_plan::session::AnyPlanner;
use proptest::prelude::*;

fn plan(text: &str) -> PlanOut {
    let spec = scene::parse(text).unwrap();
    let mut planner = AnyPlanner::new(&spec).unwrap();
    planner.plan(&spec.start, &spec.goal, &spec.query).unwrap()
}

/// The angle a polyline turns about `c` (radians, counter-clockwise positive).
fn winding(path: &[Vec<f64>], c: [f64; 2]) -> f64 {
    path.windows(2)
        .map(|w| {
            let a = (w[0][1] - c[1]).atan2(w[0][0] - c[0]);
            let b = (w[1][1] - c[1]).atan2(w[1][0] - c[0]);
            let mut d = b - a;
            while d > std::f64::consts::PI {
                d -= 2.0 * std::f64::consts::PI;
            }
            while d < -std::f64::consts::PI {
                d += 2.0 * std::f64::consts::PI;
            }
            d
        })
        .sum()
}

/// The distance from `c` to the segment a → b.
fn segment_distance(a: &[f64], b: &[f64], c: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l = dx * dx + dy * dy;
    let t = if l > 0.0 {
        (((c[0] - a[0]) * dx + (c[1] - a[1]) * dy) / l).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a[0] + t * dx - c[0]).hypot(a[1] + t * dy - c[1])
}

fn length(path: &[Vec<f64>]) -> f64 {
    path.windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum()
}

/// The shortest path from p to g around a disc (centre c, radius r) on one side: the two
/// tangents and the arc between their touching points. `ccw`: passing with the disc on the
/// left of the path's turn, i.e. winding counter-clockwise about c.
fn around_disc(p: [f64; 2], g: [f64; 2], c: [f64; 2], r: f64, ccw: bool) -> f64 {
    let tau = 2.0 * std::f64::consts::PI;
    let a = (p[1] - c[1]).atan2(p[0] - c[0]);
    let b = (g[1] - c[1]).atan2(g[0] - c[0]);
    let phi = if ccw {
        (b - a).rem_euclid(tau)
    } else {
        (a - b).rem_euclid(tau)
    };
    let (dp, dg) = (
        (p[0] - c[0]).hypot(p[1] - c[1]),
        (g[0] - c[0]).hypot(g[1] - c[1]),
    );
    let arc = phi - (r / dp).acos() - (r / dg).acos();
    (dp * dp - r * r).sqrt() + (dg * dg - r * r).sqrt() + r * arc
}

/// One disc of radius 30 on a 400 × 400 grid: each smoothed class is no shorter than the
/// analytic shortest path of its side and within 1 % of it, never comes closer than the
/// radius to the centre, and winds about the centre as its lattice path does (the same
/// class, by a computation independent of the planner's keys).
#[test]
fn smoothed_paths_around_a_disc_are_within_one_percent_of_tangent_arc_tangent() {
    let (c, r) = ([100.0, 100.0], 30.0);
    let (p, g) = ([20.25, 90.25], [180.25, 110.25]);
    let scene = |smooth: bool| {
        serde_json::json!({
            "workspace": {"min": [0, 0], "max": [200, 200]}, "grid": {"cells": [400, 400]},
            "obstacles": [{"type": "ball", "center": c, "radius": r}],
            "start": p, "goal": g, "query": {"k": 2, "smooth": smooth, "verify": true}
        })
        .to_string()
    };
    let lattice = plan(&scene(false));
    let smoothed = plan(&scene(true));
    assert_eq!(smoothed.classes.len(), 2);
    let mut sides = Vec::new();
    for s in &smoothed.classes {
        let rank = s.lattice_rank.unwrap();
        let l: &ClassOut = &lattice.classes[rank];
        assert_eq!(s.class, l.class, "the class key is the lattice path's");
        assert_eq!(s.lattice_cost, Some(l.cost));
        let (ws, wl) = (winding(&s.path, c), winding(&l.path, c));
        assert!(
            (ws - wl).abs() < 1e-9,
            "winding {ws} against the lattice path's {wl}"
        );
        let ccw = ws > 0.0;
        sides.push(ccw);
        let best = around_disc(p, g, c, r, ccw);
        assert!((s.cost - length(&s.path)).abs() < 1e-9);
        assert!(
            s.cost >= best - 1e-9 && s.cost <= best * 1.01,
            "side ccw={ccw}: smoothed {} against the analytic {best} (lattice {})",
            s.cost,
            l.cost
        );
        for w in s.path.windows(2) {
            let d = segment_distance(&w[0], &w[1], c);
            assert!(d >= r, "a segment comes within {d} of the centre");
        }
    }
    assert_ne!(sides[0], sides[1], "the two classes pass on the two sides");
    assert!(smoothed.classes[0].cost <= smoothed.classes[1].cost);
}

/// Without `smooth` the output has no `lattice_cost`/`lattice_rank` and the classes are the
/// lattice paths, as before smoothing existed.
#[test]
fn unsmoothed_output_is_unchanged() {
    let text = std::fs::read_to_string("examples/scenes/discs_2d.json").unwrap();
    let out = plan(&text);
    let json = serde_json::to_string(&out.classes).unwrap();
    assert!(!json.contains("lattice_cost") && !json.contains("lattice_rank"));
    for c in &out.classes {
        assert!(c.lattice_cost.is_none());
    }
}

/// Space-time: smoothed paths keep one point per lattice time, in order, and no step moves
/// more than one cell per axis (the lattice's speed); each is no costlier than its lattice
/// path and has the same key, and χ of the smoothed polyline integrated afresh agrees with
/// it (`verify`).
#[test]
fn space_time_smoothing_keeps_time_monotone_and_the_lattice_speed() {
    let text = std::fs::read_to_string("examples/scenes/crossing_discs_2d_time.json").unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["query"]["verify"] = true.into();
    let lattice = plan(&v.to_string());
    v["query"]["smooth"] = true.into();
    v["query"]["smooth_rounds"] = 2.into();
    let smoothed = plan(&v.to_string());
    assert_eq!(smoothed.classes.len(), lattice.classes.len());
    let cell = 1.0; // 12 cells on [0, 12]
    for s in &smoothed.classes {
        let l = &lattice.classes[s.lattice_rank.unwrap()];
        assert_eq!(s.class, l.class);
        assert!(s.cost <= l.cost + 1e-9, "{} > {}", s.cost, l.cost);
        assert_eq!(s.path.len(), l.path.len(), "one point per lattice time");
        for (a, b) in s.path.iter().zip(&l.path) {
            assert!((a[2] - b[2]).abs() < 1e-12, "times kept");
        }
        for w in s.path.windows(2) {
            assert!((w[1][2] - w[0][2] - 1.0).abs() < 1e-9, "one step of dt");
            let fast = (0..2).any(|k| (w[1][k] - w[0][k]).abs() > cell * (1.0 + 1e-9));
            assert!(!fast, "a step faster than one cell per axis: {w:?}");
        }
    }
    let costs: Vec<f64> = smoothed.classes.iter().map(|c| c.cost).collect();
    assert!(
        costs.windows(2).all(|w| w[0] <= w[1]),
        "re-sorted: {costs:?}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Random disc scenes: every smoothed path is no longer than its lattice path, keeps its
    /// winding about every disc (its class), stays outside every disc, and the classes come
    /// back sorted by smoothed cost with their lattice ranks a permutation.
    #[test]
    fn smoothing_never_lengthens_or_changes_class_on_random_discs(
        discs in proptest::collection::vec((8.0f64..32.0, 8.0f64..32.0, 1.0f64..4.0), 1..9),
        rounds in 0usize..3,
    ) {
        let obstacles: Vec<serde_json::Value> = discs
            .iter()
            .map(|&(x, y, r)| serde_json::json!({"type": "ball", "center": [x, y], "radius": r}))
            .collect();
        let scene = |smooth: bool| serde_json::json!({
            "workspace": {"min": [0, 0], "max": [40, 40]}, "grid": {"cells": [80, 80]},
            "obstacles": obstacles, "skeleton": "voxel",
            "start": [1.25, 1.25], "goal": [38.75, 38.75],
            "query": {"k": 4, "smooth": smooth, "smooth_rounds": rounds, "verify": true}
        }).to_string();
        let lattice = plan(&scene(false));
        let smoothed = plan(&scene(true));
        prop_assert_eq!(smoothed.classes.len(), lattice.classes.len());
        let mut ranks: Vec<usize> = smoothed.classes.iter().map(|c| c.lattice_rank.unwrap()).collect();
        ranks.sort_unstable();
        prop_assert_eq!(ranks, (0..lattice.classes.len()).collect::<Vec<_>>());
        for s in &smoothed.classes {
            let l = &lattice.classes[s.lattice_rank.unwrap()];
            prop_assert_eq!(&s.class, &l.class);
            prop_assert!(s.cost <= l.cost + 1e-9, "{} > {}", s.cost, l.cost);
            for &(x, y, r) in &discs {
                let (ws, wl) = (winding(&s.path, [x, y]), winding(&l.path, [x, y]));
                prop_assert!((ws - wl).abs() < 1e-6, "disc ({x}, {y}): winding {ws} against {wl}");
                // A segment the smoother made clears the disc; one it kept from the lattice
                // path may clip it, as lattice moves may under the cell-centre rule.
                for w in s.path.windows(2) {
                    let kept = l.path.windows(2).any(|m| m[0] == w[0] && m[1] == w[1]);
                    prop_assert!(
                        kept || segment_distance(&w[0], &w[1], [x, y]) >= r,
                        "segment {:?} → {:?} enters disc ({x}, {y}, {r})", w[0], w[1]
                    );
                }
            }
        }
        let costs: Vec<f64> = smoothed.classes.iter().map(|c| c.cost).collect();
        prop_assert!(costs.windows(2).all(|w| w[0] <= w[1]));
    }
}

/// Whether the segment a → b meets the closed unit box [x, x + 1] × [y, y + 1], by clipping
/// the segment's parameter to each slab (Liang–Barsky; the smoother walks grid planes).
fn meets_cell(a: &[f64], b: &[f64], x: f64, y: f64) -> bool {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for k in 0..2 {
        let (lo, hi) = if k == 0 { (x, x + 1.0) } else { (y, y + 1.0) };
        let d = b[k] - a[k];
        if d == 0.0 {
            if a[k] < lo || a[k] > hi {
                return false;
            }
        } else {
            let (u, w) = ((lo - a[k]) / d, (hi - a[k]) / d);
            t0 = t0.max(u.min(w));
            t1 = t1.min(u.max(w));
        }
    }
    t0 <= t1
}

/// Smooths the k cheapest classes on an N × N occupancy map (one voxel per cell) and checks
/// them from the geometry alone: every smoothed segment misses every blocked cell's closed
/// box (a slab test), and the smoothed path winds about every blocked cell centre exactly as
/// the lattice path does (so about every hole: the class), while no longer. Returns the
/// summed lattice and smoothed costs and the number of holes.
fn check_map(
    n: usize,
    blocked: &[bool],
    start: (usize, usize),
    goal: (usize, usize),
    k: usize,
) -> (f64, f64, usize) {
    let occupied: Vec<usize> = (0..n * n).filter(|&i| blocked[i]).collect();
    let scene = |smooth: bool| {
        let query = serde_json::json!({"k": k, "smooth": smooth});
        crate::common::occupancy_scene((n, n), blocked, start, goal, &query)
    };
    let lattice = plan(&scene(false));
    let smoothed = plan(&scene(true));
    assert_eq!(smoothed.classes.len(), k);
    let cells: Vec<(f64, f64)> = occupied
        .iter()
        .map(|&i| ((i % n) as f64, (i / n) as f64))
        .collect();
    let (mut before, mut after) = (0.0, 0.0);
    for s in &smoothed.classes {
        let l = &lattice.classes[s.lattice_rank.unwrap()];
        assert!(s.cost <= l.cost + 1e-9, "{} > {}", s.cost, l.cost);
        (before, after) = (before + l.cost, after + s.cost);
        for w in s.path.windows(2) {
            for &(cx, cy) in &cells {
                assert!(
                    !meets_cell(&w[0], &w[1], cx, cy),
                    "segment {:?} → {:?} meets blocked cell ({cx}, {cy})",
                    w[0],
                    w[1]
                );
            }
        }
        for &(cx, cy) in &cells {
            let c = [cx + 0.5, cy + 0.5];
            let turn = winding(&s.path, c) - winding(&l.path, c);
            assert!(
                turn.abs() < 1e-6,
                "the class changed about cell ({cx}, {cy}): {turn}"
            );
        }
    }
    (before, after, lattice.stats.components.len())
}

/// Maps: smoothing there may skip the exact obstacle test (the cells imply it) and compares
/// classes only over the holes near each shortcut ([`check_map`] checks both from the
/// geometry). A 96² random map with hundreds of holes, where the classes differ by which
/// pebbles they pass; and a cluster of pebbles in an open map, where the costlier classes
/// loop around some of them and a shortcut across a loop would change the class.
#[test]
fn smoothing_on_maps_keeps_every_class_and_misses_every_cell() {
    const N: usize = 96;
    const M: usize = 24;
    let mut blocked = crate::common::random_blocked(N * N, 0x5eed_2026, 10);
    let (start, goal) = ((2, 3), (92, 90));
    for (cx, cy) in [start, goal] {
        blocked[cy * N + cx] = false;
    }
    let (before, after, holes) = check_map(N, &blocked, start, goal, 6);
    assert!(holes > 300, "{holes} holes");
    assert!(
        after < before * 0.99,
        "shortened by < 1 %: {before} → {after}"
    );
    // A cluster of six pebbles in the middle of a 24² map: loops around the cluster hold
    // more of them than smoothing compares one by one.
    let mut cluster = vec![false; M * M];
    for (cx, cy) in [(10, 10), (12, 10), (14, 10), (10, 13), (12, 13), (14, 13)] {
        cluster[cy * M + cx] = true;
    }
    let (_, _, holes) = check_map(M, &cluster, (2, 11), (21, 12), 12);
    assert_eq!(holes, 6);
}
