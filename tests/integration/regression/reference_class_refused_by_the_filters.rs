//! Regression: a query whose `same_class_as` names a class that `forbidden` also lists can
//! admit nothing, yet the search enumerated classes until the expansion limit: 10 M
//! expansions and 15 s on a 10 × 10 grid (found by the C ABI fuzz harness, whose case then
//! took 25 s). Such a query now stops at once with no class and stop `exhausted`.

use chi_plan::scene;
use chi_plan::session::AnyPlanner;

#[test]
fn a_forbidden_reference_class_stops_at_once() {
    let text = r#"{"workspace": {"min": [0, 0], "max": [10, 10]},
        "grid": {"cells": [10, 10], "connectivity": "axis"},
        "obstacles": [{"type": "ball", "center": [5.25, 5.25], "radius": 1.5}],
        "start": [3.75, 7.25], "goal": [1.25, 5.75], "query": {"k": 8}}"#;
    let spec = scene::parse(text).unwrap();
    let mut planner = AnyPlanner::new(&spec).unwrap();
    // The reference passes above the disc from start to goal; find its class first.
    let mut q = spec.query.clone();
    q.same_class_as = Some(vec![vec![3.75, 9.5], vec![1.25, 9.5]]);
    let found = planner.plan(&spec.start, &spec.goal, &q).unwrap();
    assert_eq!(found.classes.len(), 1);
    let class = found.classes[0].class.clone();
    // Forbid exactly that class: nothing is admissible.
    q.forbidden = Some(vec![class]);
    let out = planner.plan(&spec.start, &spec.goal, &q).unwrap();
    assert!(out.classes.is_empty());
    assert_eq!(out.stats.stop, "exhausted");
    assert_eq!(out.stats.expansions, 0, "{:?}", out.stats);
}
