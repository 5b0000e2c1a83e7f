//! Regression (found by `fuzz/tests/fuzz_inputs.rs`, a fresh seed on CI): a space-time scene with
//! `time.dt` 1e-300 failed `--verify` with "simplex 0 is degenerate": the flatness measure of
//! a path segment one time step long squared its 1e-300 length to zero. That fixed, the same
//! scene with a disc still gave wrong answers: with steps of 1e-10 (unit cells) the swept
//! skeleton's closing caps, one time step past the last lattice time, lay within χ's touch
//! tolerance of lattice edges, which were dropped, and one class came back instead of two;
//! with steps of 1e10 the tolerance (a fraction of the singularities' extent over all axes)
//! grew larger than a cell and no path was left. A time step more than `MAX_CELL_ASPECT`
//! times shorter or longer than a cell is now refused by name; within that, both sides of the
//! disc come back.

use chi_plan::planner::Planner;
use chi_plan::scene;

fn disc_in_time(dt: &str) -> Result<Vec<Vec<i64>>, (String, String)> {
    let spec = scene::parse(&format!(
        r#"{{"workspace": {{"min": [0, 0], "max": [8, 8]}}, "grid": {{"cells": [8, 8]}},
            "obstacles": [{{"type": "ball", "center": [4, 4], "radius": 1}}],
            "start": [0.5, 0.5], "goal": [7.5, 7.5], "time": {{"dt": {dt}, "steps": 20, "weight": 2.25}},
            "query": {{"k": 3, "verify": true}}}}"#
    ))
    .unwrap();
    let mut p = Planner::<3>::new(&spec).map_err(|e| (e.path.clone(), e.to_string()))?;
    let out = p
        .plan(&spec.start, &spec.goal, &spec.query)
        .map_err(|e| (e.path.clone(), e.to_string()))?;
    Ok(out.classes.into_iter().map(|c| c.class).collect())
}

#[test]
fn a_time_step_out_of_proportion_with_the_cells_is_refused_by_name() {
    for dt in ["1e-300", "1e-10", "1e-4", "1e4", "1e10"] {
        let (path, msg) = disc_in_time(dt).unwrap_err();
        assert_eq!(path, "time.dt", "dt {dt}: {msg}");
        assert!(msg.contains("times"), "dt {dt}: {msg}");
    }
}

#[test]
fn within_proportion_both_sides_of_the_disc_come_back() {
    // A static disc in (x, y, t): time only moves forward, so a path passes it on the left or
    // on the right, and nothing else: exactly two classes, one winding apart.
    for dt in ["1e-3", "0.1", "1", "1e3"] {
        let keys = disc_in_time(dt).unwrap();
        assert_eq!(keys.len(), 2, "dt {dt}: {keys:?}");
        assert_eq!((keys[0][0] - keys[1][0]).abs(), 1, "dt {dt}: {keys:?}");
    }
}
