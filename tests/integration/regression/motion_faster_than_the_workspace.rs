//! Regression (found by `fuzz/tests/fuzz_inputs.rs` through its slow-case watchdog): a
//! torus rotating at 0.17 rad per time unit about an axis 10⁵ away moves ~17 000 per step
//! in a 10-unit workspace. Its swept skeleton needed ~660 time samples of triangles some
//! 300 long and 0.02 thin, and Φ at start and goal over them had not finished after two
//! minutes. A lattice with this dt cannot resolve such a motion anyway (the obstacle jumps
//! across the workspace between steps), so it is now refused by name, with the fix.

use chi_plan::scene;
use chi_plan::session::AnyPlanner;

fn rotating_torus(axis_x: f64, dt: f64) -> scene::SceneSpec {
    scene::parse(&format!(
        r#"{{"workspace": {{"min": [0, 0, 0], "max": [10, 10, 10]}},
            "grid": {{"cells": [10, 10, 10]}}, "time": {{"dt": {dt}, "steps": 12}},
            "obstacles": [{{"type": "torus", "axis": [1, 0, 0], "center": [5, 5, 5],
                "major_radius": 3.1, "minor_radius": 0.95,
                "motion": {{"rotation": {{"angular_velocity": 0.17, "axis": [0, 0, 1],
                                          "center": [{axis_x}, 5, 5]}}}}}}],
            "start": [0.5, 5.5, 5.5], "goal": [9.5, 5.5, 5.5], "query": {{"k": 3}}}}"#
    ))
    .unwrap()
}

#[test]
fn an_obstacle_faster_than_the_lattice_can_see_is_refused() {
    let e = AnyPlanner::new(&rotating_torus(100_000.0, 1.0))
        .err()
        .expect("a torus moving ~17 000 per step in a 10-unit workspace");
    let m = e.to_string();
    assert!(
        m.contains("obstacle 0") && m.contains("per time step"),
        "{m}"
    );
    assert!(m.contains("time.dt"), "the message names the fix: {m}");
    assert!(!m.contains('\n'), "{m}");
}

/// The same rotation about an axis through the workspace moves at most 0.17 · 8.2 per step:
/// it plans, and the torus's swept loop is its one χ component.
#[test]
fn the_same_rotation_about_a_near_axis_plans() {
    let spec = rotating_torus(5.0, 1.0);
    let mut p = AnyPlanner::new(&spec).unwrap();
    let out = p.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    assert!(!out.classes.is_empty());
    assert!(out.classes.iter().all(|c| c.class.len() == 1));
}
