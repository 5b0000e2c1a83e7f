//! Replanning that keeps the class: a robot follows the cheapest path past a pillar; an
//! obstacle appears, making the other side cheaper. Plain replanning flips sides; replanning
//! with `same_class_as` (the path the robot is on) keeps it.
//!
//! `cargo run --release --example replan_same_class`

use chi_plan::planner::Planner;
use chi_plan::scene;

fn scene_text(extra: &str) -> String {
    format!(
        r#"{{ "workspace": {{"min": [0, 0, 0], "max": [12, 12, 6]}},
             "grid": {{"cells": [24, 24, 12]}},
             "obstacles": [
               {{"type": "box", "center": [6, 6, 3], "half_extents": [1, 1, 3.5]}} {extra} ],
             "start": [1.25, 5.75, 2.25], "goal": [10.75, 6.75, 2.25],
             "query": {{"k": 2}} }}"#
    )
}

fn main() {
    // The floor-to-ceiling pillar makes two classes: left or right of it.
    let spec = scene::parse(&scene_text("")).unwrap();
    let mut planner = Planner::<3>::new(&spec).unwrap();
    let first = planner.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    let followed = first.classes[0].clone();
    println!(
        "initial plan: class {:?} cost {:.3}",
        followed.class, followed.cost
    );

    // The robot has moved a few cells along it, and a wall has appeared across that side,
    // from the floor up to just below the ceiling: that side is still passable (over the
    // wall), but now longer than the other.
    let here = followed.path[4].clone();
    let below = followed.path.iter().any(|p| p[1] < 5.0);
    let side = format!(
        r#", {{"type": "box", "center": [7, {}, 2.75], "half_extents": [0.4, 2.4, 2.75]}}"#,
        if below { 2.5 } else { 9.5 }
    );
    let spec2 = scene::parse(&scene_text(&side)).unwrap();
    let mut planner2 = Planner::<3>::new(&spec2).unwrap();

    let mut plain = spec2.query.clone();
    plain.k = Some(1);
    let flipped = planner2.plan(&here, &spec2.goal, &plain).unwrap();
    // The guard: same class as the rest of the path being followed.
    let mut keep = plain.clone();
    keep.same_class_as = Some(followed.path[4..].to_vec());
    let kept = planner2.plan(&here, &spec2.goal, &keep).unwrap();
    println!(
        "replanned, cheapest:        class {:?} cost {:.3}",
        flipped.classes[0].class, flipped.classes[0].cost
    );
    println!(
        "replanned, same class kept: class {:?} cost {:.3}",
        kept.classes[0].class, kept.classes[0].cost
    );
    // Plain replanning flips to the other side; the guarded plan stays on the followed side
    // and pays for it.
    assert_ne!(flipped.classes[0].class, kept.classes[0].class);
    assert!(kept.classes[0].cost > flipped.classes[0].cost);
    // Where each passes the pillar (x within its half-width), which side is it on?
    let passes_below = |c: &chi_plan::output::ClassOut| {
        c.path
            .iter()
            .filter(|p| (p[0] - 6.0).abs() < 1.0)
            .all(|p| p[1] < 6.0)
    };
    assert_eq!(passes_below(&kept.classes[0]), below);
    assert_eq!(passes_below(&flipped.classes[0]), !below);
}
