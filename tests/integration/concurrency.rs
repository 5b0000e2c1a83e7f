//! Distinct planners used from several threads at once give exactly what each gives alone:
//! a planner shares nothing mutable (its caches and buffers are its own; rayon's pool is
//! shared and re-entrant).

use chi_plan::output::PlanOut;
use chi_plan::scene;
use chi_plan::session::AnyPlanner;

/// Scenes of every dimension: 2-D, 3-D, 2-D + time, with the torus moved per thread.
fn scene_text(i: usize) -> String {
    let x = 7.5 + 0.25 * i as f64;
    match i % 3 {
        0 => format!(
            r#"{{"workspace": {{"min": [0, 0], "max": [10, 10]}}, "grid": {{"cells": [20, 20]}},
                "obstacles": [{{"type": "ball", "center": [{}, 5.25], "radius": 1.5}}],
                "start": [1, 5], "goal": [9, 5], "query": {{"k": 4}}}}"#,
            x - 2.5
        ),
        1 => format!(
            r#"{{"workspace": {{"min": [0, 0, 0], "max": [16, 16, 16]}}, "grid": {{"cells": [16, 16, 16]}},
                "obstacles": [{{"type": "torus", "center": [{x}, 8, 8], "axis": [0, 0, 1], "major_radius": 3.6, "minor_radius": 0.9}}],
                "start": [1.5, 1.5, 1.5], "goal": [14.5, 14.5, 14.5], "query": {{"k": 10}}}}"#
        ),
        _ => format!(
            r#"{{"workspace": {{"min": [0, 0], "max": [8, 8]}}, "grid": {{"cells": [8, 8]}},
                "time": {{"steps": 8}},
                "obstacles": [{{"type": "ball", "center": [{}, 4], "radius": 1.0, "motion": {{"velocity": [0.1, 0]}}}}],
                "start": [0.5, 4], "goal": [7.5, 4], "query": {{"k": 3}}}}"#,
            x - 4.0
        ),
    }
}

fn run(i: usize) -> Vec<PlanOut> {
    let spec = scene::parse(&scene_text(i)).unwrap();
    let mut p = AnyPlanner::new(&spec).unwrap();
    (0..3)
        .map(|_| p.plan(&spec.start, &spec.goal, &spec.query).unwrap())
        .collect()
}

#[test]
fn planners_on_many_threads_agree_with_one_thread() {
    let n = 8;
    let alone: Vec<Vec<PlanOut>> = (0..n).map(run).collect();
    for round in 0..2 {
        let together: Vec<Vec<PlanOut>> = std::thread::scope(|s| {
            let handles: Vec<_> = (0..n).map(|i| s.spawn(move || run(i))).collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        for (i, (a, b)) in alone.iter().zip(&together).enumerate() {
            for (x, y) in a.iter().zip(b) {
                assert_eq!(x.classes, y.classes, "scene {i}, round {round}");
            }
        }
    }
}
