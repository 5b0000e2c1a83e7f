//! Regression (found by `fuzz/tests/fuzz_inputs.rs`): a workspace 1e-9 thin in x and 10
//! wide in y and z, with ten cells per axis, had the skeletoniser sample the boundary faces at
//! the thin axis's cell size: 4096² samples per face, minutes of work before an error about
//! 60 284 contact patches. Cells that are far longer on one axis than on another are now
//! refused up front, and a face's samples are capped.

use chi_plan::planner::Planner;
use chi_plan::scene;

fn slab(x_max: &str) -> scene::SceneSpec {
    scene::parse(&format!(
        r#"{{"workspace": {{"min": [0, 0, 0], "max": [{x_max}, 10, 10]}}, "grid": {{"cells": [10, 10, 10]}},
            "obstacles": [{{"type": "ball", "center": [0.5, 5, 5], "radius": 1.0}}],
            "start": [0.05, 0.5, 0.5], "goal": [0.05, 9.5, 9.5]}}"#
    ))
    .unwrap()
}

#[test]
fn cells_of_extreme_aspect_are_refused_by_name() {
    let e = Planner::<3>::new(&slab("1e-9")).err().unwrap();
    assert_eq!(e.path, "grid.cells");
    assert!(e.to_string().contains("times longer"), "{e}");
}

#[test]
fn a_thin_slab_within_the_limit_plans() {
    // Cells 0.1 × 1 × 1 (aspect 10). The ball fills the slab's thickness, touching both
    // x faces: a pillar through the slab, one loop through the outside, and paths pass it on
    // either side (keys one winding apart).
    let spec = slab("1");
    let mut p = Planner::<3>::new(&spec).unwrap();
    assert_eq!(p.singularities().len(), 1);
    let out = p.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    assert!(out.classes.len() >= 2);
    assert_eq!((out.classes[0].class[0] - out.classes[1].class[0]).abs(), 1);
}
