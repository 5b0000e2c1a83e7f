//! Regression (found by `fuzz/tests/fuzz_inputs.rs`): a torus with a 1e-12 tube made the
//! skeletoniser build a 5.8-million-segment polygon (its sagitta has to stay inside the tube),
//! and planning did not finish in two minutes. Such a torus is now refused with a one-line
//! error; a thin one within the limit still gets a polygon inside its tube.

use chi_plan::planner::Planner;
use chi_plan::scene;

fn torus(minor: f64) -> scene::SceneSpec {
    scene::parse(&format!(
        r#"{{"workspace": {{"min": [0, 0, 0], "max": [8, 8, 8]}}, "grid": {{"cells": [8, 8, 8]}},
            "obstacles": [{{"type": "torus", "center": [4, 4, 4], "axis": [0, 0, 1],
                            "major_radius": 3.5, "minor_radius": {minor:e}}}],
            "start": [0.5, 0.5, 0.5], "goal": [7.5, 7.5, 7.5]}}"#
    ))
    .unwrap()
}

#[test]
fn a_torus_too_thin_for_its_skeleton_is_refused() {
    let e = Planner::<3>::new(&torus(1e-12)).err().unwrap();
    let m = e.to_string();
    assert!(m.contains("obstacle 0") && m.contains("thicken"), "{m}");
    assert!(!m.contains('\n'));
}

#[test]
fn a_thin_torus_within_the_limit_keeps_its_skeleton_inside_the_tube() {
    // The primitive skeletoniser itself: the planner's `auto` drops this torus, whose tube
    // blocks no lattice cell (it is invisible to the lattice).
    let minor = 3.5e-6;
    let set = obstacles::ObstacleSet::new(
        vec![obstacles::Shape::Torus {
            center: [4.0; 3],
            axis: [0.0, 0.0, 1.0],
            major: 3.5,
            minor,
        }],
        0.0,
    );
    let ws = obstacles::Workspace {
        min: [0.0; 3],
        max: [8.0; 3],
    };
    let sk = obstacles::skeleton::primitive::skeletons_3d(&set, &ws, 1.0).unwrap();
    assert_eq!(sk.len(), 1);
    // Every point of every skeleton segment lies within the tube: its distance from the core
    // circle (radius 3.5 about z through (4, 4, 4)) is below the minor radius. A chord's
    // midpoint is its farthest point from the circle.
    let core = |x: f64, y: f64, z: f64| ((x - 4.0).hypot(y - 4.0) - 3.5).hypot(z - 4.0);
    for s in sk[0].1.simplices() {
        let [a, b] = [s.vertices()[0], s.vertices()[1]];
        let m = (a + b) / 2.0;
        assert!(
            core(m.x, m.y, m.z) < minor,
            "chord midpoint {m:?} leaves the tube"
        );
        assert!(core(a.x, a.y, a.z) < minor);
    }
}
