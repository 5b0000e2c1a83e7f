//! Regression: `same_class_as` with a reference that does not start on a cell centre. On a
//! 10 × 10 lattice around a disc at (5, 5), a reference drawn from the robot's pose
//! (7.01, 7.6) down the right side of the disc to (1.5, 1.5) made the planner return class
//! [−1], cost 22.24 — an extra lap around the disc — because the reference's key was
//! counted from (7.01, 7.6) while lattice paths start at the cell centre (7.5, 7.5), and the
//! spanning ray of the disc runs between the two. The reference is now closed up by straight
//! joins to the start and goal cell centres. The check below is independent of the class
//! keys: the returned path followed by the reversed reference (with its joins) is a closed
//! loop whose winding number around the disc's centre, integrated directly, must be 0.

use chi_core::prelude::{Chain, ChiOptions, Point, Singularity, chi};
use chi_plan::planner::Planner;
use chi_plan::scene;

const SCENE: &str = r#"{"workspace": {"min": [0, 0], "max": [10, 10]}, "grid": {"cells": [10, 10]},
  "obstacles": [{"type": "ball", "center": [5, 5], "radius": 1}],
  "start": [START], "goal": [1.5, 1.5],
  "query": {"k": 1, "same_class_as": [[START], [8.5, 5], [5, 2], [1.5, 1.5]]}}"#;

/// The winding number around (5, 5) of the closed loop: `path` (start cell centre to goal
/// cell centre), then the reference backwards, closed by straight joins.
fn winding(path: &[Vec<f64>], reference: &[[f64; 2]]) -> f64 {
    let mut loop_pts: Vec<Point<2>> = path.iter().map(|p| Point::<2>::new(p[0], p[1])).collect();
    loop_pts.extend(reference.iter().rev().map(|p| Point::<2>::new(p[0], p[1])));
    loop_pts.dedup();
    if loop_pts.first() == loop_pts.last() {
        loop_pts.pop();
    }
    let chain = Chain::polyline(&loop_pts, true).unwrap();
    let disc = Singularity::point(Point::<2>::new(5.0, 5.0), 1.0).unwrap();
    chi(&chain, &[disc], &ChiOptions::default()).unwrap()[0].value
}

#[test]
fn a_reference_from_the_robot_pose_keeps_the_side_it_was_drawn_on() {
    for start in ["7.01, 7.6", "7.5, 7.5", "7.99, 7.02", "7.2, 7.9"] {
        let spec = scene::parse(&SCENE.replace("START", start)).unwrap();
        let mut p = Planner::<2>::new(&spec).unwrap();
        let out = p.plan(&spec.start, &spec.goal, &spec.query).unwrap();
        assert_eq!(out.classes.len(), 1, "start {start}");
        let s: Vec<f64> = start
            .split(',')
            .map(|x| x.trim().parse().unwrap())
            .collect();
        let reference = [[s[0], s[1]], [8.5, 5.0], [5.0, 2.0], [1.5, 1.5]];
        let w = winding(&out.classes[0].path, &reference);
        assert!(
            w.abs() < 1e-9,
            "start {start}: the plan winds {w} times around the disc relative to the reference"
        );
        // A path on that side needs no lap: 4 + 6√2 = 12.49 bounds it (down the right
        // column and along the bottom row), while the bug's extra lap cost 12 more.
        assert!(
            out.classes[0].cost < 12.5,
            "start {start}: cost {}",
            out.classes[0].cost
        );
    }
}

#[test]
fn a_join_that_meets_a_skeleton_is_refused_by_name() {
    // The start cell's centre is (6.5, 6.5); the reference begins at (3.5, 3.5), across
    // the disc, so the straight join between them runs through the disc's point skeleton.
    let text = r#"{"workspace": {"min": [0, 0], "max": [10, 10]}, "grid": {"cells": [10, 10]},
      "obstacles": [{"type": "ball", "center": [5, 5], "radius": 1}],
      "start": [6.5, 6.5], "goal": [1.5, 1.5],
      "query": {"k": 1, "same_class_as": [[3.5, 3.5], [1.5, 1.5]]}}"#;
    let spec = scene::parse(text).unwrap();
    let mut p = Planner::<2>::new(&spec).unwrap();
    let e = p
        .plan(&spec.start, &spec.goal, &spec.query)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("query.same_class_as: the straight join from the start"),
        "{e}"
    );
    assert!(!e.contains('\n'), "{e}");
}
