//! `"collision": "swept"` end to end: edges exist iff the robot ball swept along them misses
//! every obstacle. It admits the direct edge past an obstacle that cell-centre admits too,
//! refuses edges through a wall too thin to block any cell centre, and plans with the voxel
//! skeleton joined by faces (every returned path is χ-verified in debug builds).

use chi_plan::output::PlanOut;
use chi_plan::scene;
use chi_plan::session::AnyPlanner;
use serde_json::{Value, json};

fn plan(v: &Value) -> PlanOut {
    let spec = scene::parse(&v.to_string()).unwrap();
    let mut p = AnyPlanner::new(&spec).unwrap();
    p.plan(&spec.start, &spec.goal, &spec.query).unwrap()
}

fn plane(obstacle: &Value, collision: &str) -> Value {
    json!({"workspace": {"min": [0, 0], "max": [10, 10]}, "grid": {"cells": [10, 10]},
           "robot_radius": 0.2, "obstacles": [obstacle], "collision": collision,
           "start": [0.5, 5.5], "goal": [9.5, 5.5], "query": {"k": 3}})
}

#[test]
fn the_direct_edge_past_a_disc_is_admitted_by_both() {
    // The row y = 5.5 passes 1.5 from the disc's centre: clear of 1 + 0.2.
    let disc = json!({"type": "ball", "center": [5, 4], "radius": 1});
    for collision in ["cell-centre", "swept"] {
        let out = plan(&plane(&disc, collision));
        assert!(
            (out.classes[0].cost - 9.0).abs() < 1e-9,
            "{collision}: {}",
            out.classes[0].cost
        );
    }
}

#[test]
fn a_wall_thinner_than_the_cells_blocks_swept_edges_only() {
    // 0.1 thick at x = 5, between the cell centres 4.5 and 5.5, from y = 2.3 to 8.3.
    let wall = json!({"type": "box", "center": [5.0, 5.3], "half_extents": [0.05, 3.0]});
    let centre = plan(&plane(&wall, "cell-centre"));
    assert!(
        (centre.classes[0].cost - 9.0).abs() < 1e-9,
        "cell-centre goes straight through"
    );
    let swept = plan(&plane(&wall, "swept"));
    let best = swept.classes[0].cost;
    assert!(best > 9.5, "swept goes around: {best}");
    // No segment of any returned path comes within the robot radius of the wall: sampled,
    // with the box distance written out here (not the predicate that built the edges).
    let wall_distance = |x: f64, y: f64| {
        let dx = (x - 5.0).abs() - 0.05;
        let dy = (y - 5.3).abs() - 3.0;
        dx.max(0.0).hypot(dy.max(0.0)) + dx.max(dy).min(0.0)
    };
    for c in &swept.classes {
        for w in c.path.windows(2) {
            for s in 0..=1000 {
                let u = f64::from(s) / 1000.0;
                let (x, y) = (
                    w[0][0] + (w[1][0] - w[0][0]) * u,
                    w[0][1] + (w[1][1] - w[0][1]) * u,
                );
                assert!(
                    wall_distance(x, y) > 0.2,
                    "({x}, {y}) is within the robot radius of the wall"
                );
            }
        }
    }
}

#[test]
fn swept_plans_an_arch_with_the_face_joined_skeleton() {
    let arch = json!({"workspace": {"min": [0, 0, 0], "max": [16, 16, 16]},
        "grid": {"cells": [16, 16, 16]}, "collision": "swept",
        "obstacles": [{"type": "box", "center": [4, 8, 4], "half_extents": [1, 1, 4]},
                      {"type": "box", "center": [12, 8, 4], "half_extents": [1, 1, 4]},
                      {"type": "box", "center": [8, 8, 9], "half_extents": [5, 1, 1]}],
        "start": [8.5, 2.5, 4.5], "goal": [8.5, 13.5, 4.5], "query": {"k": 4}});
    let out = plan(&arch);
    assert_eq!(out.classes.len(), 4);
    assert!(out.classes.iter().all(|c| c.class.len() == 1));
    assert!((out.classes[0].cost - 11.0).abs() < 1e-9);
}

/// A disc on a circular orbit (a turning obstacle, so parry's nonlinear time of impact
/// decides its edges) crosses a corridor at about three cells per step, between lattice
/// times: at every lattice time it is outside the corridor or between cell centres, so the
/// cell-centre lattice never sees it, while swept collision drops the edges it crosses.
/// Every returned swept path is checked against the disc by dense sampling in time, with
/// the orbit computed here (not with the predicate that built the edges).
#[test]
fn a_fast_turning_disc_between_lattice_times_is_seen_by_swept_collision_only() {
    // Orbit: centre C = (36, 1.5), radius 30, ω = −0.1 rad/step; the disc passes (6, 1.5),
    // the orbit's leftmost point, moving +y at 3 per step at t = 5.5.
    let (cx, cy, rr, w) = (36.0_f64, 1.5_f64, 30.0_f64, -0.1_f64);
    let angle = |t: f64| std::f64::consts::PI + w * (t - 5.5);
    let disc = |t: f64| (cx + rr * angle(t).cos(), cy + rr * angle(t).sin());
    let (x0, y0) = disc(0.0);
    let radius = 0.45;
    let scene = |collision: &str| {
        json!({"workspace": {"min": [0, 0], "max": [12, 4]}, "grid": {"cells": [12, 4]},
               "time": {"steps": 16, "dt": 1.0, "weight": 1.0}, "collision": collision,
               "obstacles": [{"type": "ball", "center": [x0, y0], "radius": radius,
                              "motion": {"rotation": {"center": [cx, cy], "angular_velocity": w}}}],
               "start": [0.5, 1.5], "goal": [11.5, 1.5], "query": {"k": 3}})
    };
    // No cell centre is within the disc at any lattice time.
    for j in 0..16 {
        let (x, y) = disc(f64::from(j));
        for (i, k) in (0..12).flat_map(|i| (0..4).map(move |k| (i, k))) {
            let d = (f64::from(i) + 0.5 - x).hypot(f64::from(k) + 0.5 - y);
            assert!(d > radius, "cell ({i}, {k}) is blocked at t = {j}");
        }
    }
    let centre = plan(&scene("cell-centre"));
    let swept = plan(&scene("swept"));
    // The cell-centre lattice keeps every edge; swept drops those the disc crosses.
    assert!(
        swept.stats.edges < centre.stats.edges,
        "swept {} edges, cell-centre {}",
        swept.stats.edges,
        centre.stats.edges
    );
    // The robot moves linearly along each edge while the disc orbits: sample both.
    assert!(!swept.classes.is_empty());
    for c in &swept.classes {
        for seg in c.path.windows(2) {
            let (a, b) = (&seg[0], &seg[1]);
            for s in 0..=2000 {
                let u = f64::from(s) / 2000.0;
                let t = a[2] + (b[2] - a[2]) * u;
                let (x, y) = (a[0] + (b[0] - a[0]) * u, a[1] + (b[1] - a[1]) * u);
                let (dx, dy) = disc(t);
                assert!(
                    (x - dx).hypot(y - dy) > radius,
                    "a swept path meets the disc at t = {t}"
                );
            }
        }
    }
}
