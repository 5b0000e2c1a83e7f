//! Regression (found by `fuzz/tests/fuzz_inputs.rs`): a workspace far longer on one axis
//! than its smallest cell (z from −1e300 to 8, cells 1.3 wide in x) made the skeletoniser
//! sample the boundary faces at the smallest cell size along every axis: ~1e300 samples, an
//! allocation failure that aborted the process. Now boundary sampling is capped per axis
//! (the scene below, z from −5300 with cells 1327 tall and 1.33 wide, asks for 7960 samples
//! along z and gets 4096), cells more than 1000 times longer on one axis than another are
//! refused, and so are coordinates beyond ±1e15 (where squared distances overflow).

use chi_plan::planner::Planner;
use chi_plan::scene;

fn pillar(z_min: &str) -> String {
    // A box through the whole height: floor to ceiling, one loop through the outside.
    format!(
        r#"{{"workspace": {{"min": [0, 0, {z_min}], "max": [8, 8, 8]}}, "grid": {{"cells": [6, 6, 4]}},
            "obstacles": [{{"type": "box", "center": [4, 4, 0], "half_extents": [1.2, 1.2, 1e15]}}],
            "start": [0.5, 4, 4], "goal": [7.5, 4, 4], "query": {{"k": 2}}}}"#
    )
}

#[test]
fn a_pillar_in_a_workspace_of_extreme_aspect_still_has_its_loop() {
    let spec = scene::parse(&pillar("-5300")).unwrap();
    let mut p = Planner::<3>::new(&spec).unwrap();
    assert_eq!(p.singularities().len(), 1);
    let out = p.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    // Around either side of the pillar: two classes one winding apart.
    assert_eq!(out.classes.len(), 2);
    assert_eq!((out.classes[0].class[0] - out.classes[1].class[0]).abs(), 1);
}

#[test]
fn coordinates_beyond_the_supported_range_are_refused_by_name() {
    let spec = scene::parse(&pillar("-1e300")).unwrap();
    let e = Planner::<3>::new(&spec).err().unwrap();
    assert_eq!(e.path, "workspace.min");
    assert!(e.to_string().contains("±1e15"), "{e}");
}
