//! `"collision": "swept"` end to end: edges exist iff the robot ball swept along them misses
//! every obstacle. It admits the direct edge past an obstacle that cell-centre admits too,
//! refuses edges through a wall too thin to block any cell centre, and plans with the voxel
//! skeleton joined by faces (every returned path is χ-verified in debug builds).

use chi_plan::planner::{AnyPlanner, PlanOut};
use chi_plan::scene;
use obstacles::{ObstacleSet, Shape};
use serde_json::{Value, json};

fn plan(v: &Value) -> PlanOut {
    let spec = scene::parse(&v.to_string()).unwrap();
    let mut p = AnyPlanner::new(&spec).unwrap();
    p.plan(&spec.start, &spec.goal, &spec.query).unwrap()
}

fn plane(obstacle: &Value, collision: &str) -> Value {
    json!({"workspace": {"min": [0, 0], "max": [10, 10]}, "grid": {"cells": [10, 10]},
           "robot_radius": 0.2, "obstacles": [obstacle], "collision": collision,
           "start": [0.5, 5.5], "goal": [9.5, 5.5], "query": {"k": 3}})
}

#[test]
fn the_direct_edge_past_a_disc_is_admitted_by_both() {
    // The row y = 5.5 passes 1.5 from the disc's centre: clear of 1 + 0.2.
    let disc = json!({"type": "ball", "center": [5, 4], "radius": 1});
    for collision in ["cell-centre", "swept"] {
        let out = plan(&plane(&disc, collision));
        assert!(
            (out.classes[0].cost - 9.0).abs() < 1e-9,
            "{collision}: {}",
            out.classes[0].cost
        );
    }
}

#[test]
fn a_wall_thinner_than_the_cells_blocks_swept_edges_only() {
    // 0.1 thick at x = 5, between the cell centres 4.5 and 5.5, from y = 2.3 to 8.3.
    let wall = json!({"type": "box", "center": [5.0, 5.3], "half_extents": [0.05, 3.0]});
    let centre = plan(&plane(&wall, "cell-centre"));
    assert!(
        (centre.classes[0].cost - 9.0).abs() < 1e-9,
        "cell-centre goes straight through"
    );
    let swept = plan(&plane(&wall, "swept"));
    let best = swept.classes[0].cost;
    assert!(best > 9.5, "swept goes around: {best}");
    // No segment of any returned path meets the wall grown by the robot radius.
    let set = ObstacleSet::new(
        vec![Shape::Box {
            center: [5.0, 5.3, 0.0],
            half_extents: [0.05, 3.0, 1.0],
            rotation: [0.0; 3],
        }],
        0.2,
    );
    for c in &swept.classes {
        for w in c.path.windows(2) {
            let (a, b) = ([w[0][0], w[0][1], 0.0], [w[1][0], w[1][1], 0.0]);
            assert!(!set.segment_blocked(a, b), "{a:?} → {b:?} meets the wall");
        }
    }
}

#[test]
fn swept_plans_an_arch_with_the_face_joined_skeleton() {
    let arch = json!({"workspace": {"min": [0, 0, 0], "max": [16, 16, 16]},
        "grid": {"cells": [16, 16, 16]}, "collision": "swept",
        "obstacles": [{"type": "box", "center": [4, 8, 4], "half_extents": [1, 1, 4]},
                      {"type": "box", "center": [12, 8, 4], "half_extents": [1, 1, 4]},
                      {"type": "box", "center": [8, 8, 9], "half_extents": [5, 1, 1]}],
        "start": [8.5, 2.5, 4.5], "goal": [8.5, 13.5, 4.5], "query": {"k": 4}});
    let out = plan(&arch);
    assert_eq!(out.classes.len(), 4);
    assert!(out.classes.iter().all(|c| c.class.len() == 1));
    assert!((out.classes[0].cost - 11.0).abs() < 1e-9);
}

/// A disc crossing a corridor at three cells per step is between cell centres at every
/// lattice time, so cell-centre collision never sees it; swept collision (parry's
/// nonlinear time of impact for moving shapes) does, and no returned path meets it.
#[test]
fn a_fast_disc_between_lattice_times_is_seen_by_swept_collision_only() {
    let scene = |collision: &str| {
        json!({"workspace": {"min": [0, 0], "max": [12, 4]}, "grid": {"cells": [12, 4]},
               "time": {"steps": 16, "dt": 1.0, "weight": 1.0}, "collision": collision,
               "obstacles": [{"type": "ball", "center": [6, -15], "radius": 0.45,
                              "motion": {"velocity": [0, 3]}}],
               "start": [0.5, 1.5], "goal": [11.5, 1.5], "query": {"k": 3}})
    };
    let set = ObstacleSet::with_motions(
        vec![Shape::Ball {
            center: [6.0, -15.0, 0.0],
            radius: 0.45,
        }],
        vec![obstacles::Motion {
            rotation: None,
            velocity: [0.0, 3.0, 0.0],
        }],
        0.0,
    );
    let hits = |out: &PlanOut| {
        out.classes
            .iter()
            .flat_map(|c| c.path.windows(2))
            .filter(|w| {
                let (a, b) = ([w[0][0], w[0][1], 0.0], [w[1][0], w[1][1], 0.0]);
                set.segment_blocked_during((a, w[0][2]), (b, w[1][2]))
            })
            .count()
    };
    let centre = plan(&scene("cell-centre"));
    let swept = plan(&scene("swept"));
    assert!(
        hits(&centre) > 0,
        "cell-centre paths run through the disc between steps"
    );
    assert_eq!(hits(&swept), 0);
    assert_eq!(centre.classes.len(), swept.classes.len());
    // Swept admits a subset of the edges here (no edge cuts a corner: one obstacle, clear
    // of the cells), so each class costs at least as much.
    for a in &centre.classes {
        let b = swept
            .classes
            .iter()
            .find(|b| b.class == a.class)
            .expect("same classes");
        assert!(b.cost >= a.cost - 1e-9, "{} < {}", b.cost, a.cost);
    }
}
