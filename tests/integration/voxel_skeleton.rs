//! The voxel skeletoniser against the primitive one, end to end: on scenes both can handle,
//! the k cheapest classes must cost the same (two independent constructions of the χ
//! components, so the same partition of lattice paths into classes), and on unions only the
//! voxel one handles (an arch of three boxes), `auto` plans while `primitive` refuses.

use chi_plan::output::PlanOut;
use chi_plan::scene;
use chi_plan::session::AnyPlanner;
use serde_json::{Value, json};

fn plan(v: &Value) -> PlanOut {
    let spec = scene::parse(&v.to_string()).unwrap();
    let mut p = AnyPlanner::new(&spec).unwrap();
    p.plan(&spec.start, &spec.goal, &spec.query).unwrap()
}

fn example(name: &str) -> Value {
    let path = format!("{}/examples/scenes/{name}.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Costs in order (ties may come in either order, so compare the sorted lists).
fn costs(out: &PlanOut) -> Vec<f64> {
    let mut c: Vec<f64> = out.classes.iter().map(|c| c.cost).collect();
    c.sort_by(f64::total_cmp);
    c
}

fn assert_same_costs(mut scene: Value) {
    scene["skeleton"] = json!("primitive");
    let a = plan(&scene);
    scene["skeleton"] = json!("voxel");
    let b = plan(&scene);
    assert_eq!(a.classes.len(), b.classes.len());
    for (x, y) in costs(&a).iter().zip(costs(&b)) {
        assert!((x - y).abs() <= 1e-9 * x.max(1.0), "costs {x} and {y}");
    }
    // The same number of χ components: one per hole either way.
    assert_eq!(a.classes[0].class.len(), b.classes[0].class.len());
}

#[test]
fn discs_in_the_plane_agree() {
    assert_same_costs(example("discs_2d"));
}

#[test]
fn linked_tori_agree() {
    let mut s = example("linked_tori");
    s["query"]["k"] = json!(6);
    assert_same_costs(s);
}

fn arch() -> Value {
    json!({"workspace": {"min": [0, 0, 0], "max": [16, 16, 16]}, "grid": {"cells": [16, 16, 16]},
           "obstacles": [{"type": "box", "center": [4, 8, 4], "half_extents": [1, 1, 4]},
                         {"type": "box", "center": [12, 8, 4], "half_extents": [1, 1, 4]},
                         {"type": "box", "center": [8, 8, 9], "half_extents": [5, 1, 1]}],
           "start": [8.5, 2.5, 4.5], "goal": [8.5, 13.5, 4.5], "query": {"k": 4}})
}

#[test]
fn an_arch_of_three_boxes_plans_with_one_component() {
    let out = plan(&arch());
    assert_eq!(out.classes.len(), 4);
    assert!(out.classes.iter().all(|c| c.class.len() == 1));
    // Straight through the arch (11 cells) is the cheapest; going around it is another
    // class, one linking apart.
    assert!((out.classes[0].cost - 11.0).abs() < 1e-9);
    let first = out.classes[0].class[0];
    assert!(
        out.classes[1..]
            .iter()
            .any(|c| (c.class[0] - first).abs() == 1)
    );
    let mut s = arch();
    s["skeleton"] = json!("primitive");
    let spec = scene::parse(&s.to_string()).unwrap();
    let e = AnyPlanner::new(&spec).err().unwrap().to_string();
    assert!(e.contains("overlaps a third obstacle"), "{e}");
}
