//! Regression (found by `fuzz/tests/fuzz_inputs.rs` through its slow-case watchdog): a
//! robot radius of 4294967295 in a flat workspace (10 × 10 × 0.5, cells 0.05 high) put all
//! ~330 000 boundary samples inside the grown torus, and grouping them into contact patches
//! compared every pair: 5·10¹⁰ distance tests, minutes before any answer. Patches are now
//! grouped through a hash grid of the sampling step (each sample meets only its neighbours),
//! and the scene gets its one-line answer at once.

use chi_plan::scene;
use chi_plan::session::AnyPlanner;

fn flat_scene(robot_radius: f64, time: bool) -> scene::SceneSpec {
    let time_field = if time {
        r#""time": {"dt": 1.0, "steps": 12, "weight": 1.0},"#
    } else {
        ""
    };
    let motion = if time {
        r#","motion": {"rotation": {"angular_velocity": 0.17, "axis": [0, 0, 1], "center": [5, 5, 5]}}"#
    } else {
        ""
    };
    scene::parse(&format!(
        r#"{{"workspace": {{"min": [0, 0, 0], "max": [10, 10, 0.5]}},
            "grid": {{"cells": [10, 10, 10], "connectivity": "full"}}, {time_field}
            "obstacles": [{{"type": "torus", "axis": [1, 0, 0], "center": [5, 5, 5],
                            "major_radius": 3.1, "minor_radius": 0.95 {motion}}}],
            "robot_radius": {robot_radius}, "start": [0.5, 5.5, 0.25], "goal": [9.5, 5.5, 0.25]}}"#
    ))
    .unwrap()
}

/// The error a scene gives, from building the planner or from planning.
fn answer(spec: &scene::SceneSpec) -> String {
    match AnyPlanner::new(spec) {
        Err(e) => e.to_string(),
        Ok(mut p) => match p.plan(&spec.start, &spec.goal, &spec.query) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("the grown torus covers every cell"),
        },
    }
}

/// The grown torus covers the whole workspace boundary in one patch while it has a hole of
/// its own: the primitive skeletoniser says so by name (space-time scenes, and static ones
/// asked for primitive skeletons); the voxel one (static `auto`) finds every cell blocked,
/// and the start is refused.
#[test]
fn a_robot_radius_covering_the_workspace_is_answered_at_once() {
    for (time, primitive, want) in [
        (false, true, "1 separate places"),
        (true, false, "1 separate places"),
        (false, false, "lies in a blocked cell"),
    ] {
        let mut spec = flat_scene(4_294_967_295.0, time);
        if primitive {
            spec.skeleton.method = scene::SkeletonSpec::Primitive;
        }
        let m = answer(&spec);
        assert!(m.contains(want), "{m}");
        assert!(!m.contains('\n'), "{m}");
    }
}

/// With a robot radius that keeps the torus (which lies above z = 0.5) out of the flat
/// workspace, the same sampling finds no contact and the straight run is free.
#[test]
fn the_same_flat_workspace_with_a_small_robot_plans() {
    let spec = flat_scene(0.1, false);
    let mut p = AnyPlanner::new(&spec).unwrap();
    let out = p.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    assert!(!out.classes.is_empty());
    // Start and goal are 9 apart on one lattice row: the cheapest path runs straight.
    assert!(
        (out.classes[0].cost - 9.0).abs() < 1e-9,
        "{}",
        out.classes[0].cost
    );
}
