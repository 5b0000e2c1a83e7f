//! Space-time planning: the rotating loop in 3-D + time and 2-D + time scenes, against
//! brute-force enumeration, direct χ integrals and topological facts.

use std::collections::HashMap;

use chi_core::prelude::*;
use chi_graph::prelude::BaseGraph;
use chi_plan::planner::Planner;
use chi_plan::scene;
use obstacles::skeleton::space_time::{sample_times, sweep_loop};
use obstacles::{Motion, ObstacleSet, Rotation, Shape, Workspace};

fn load(path: &str) -> scene::SceneSpec {
    let text =
        std::fs::read_to_string(format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    scene::parse(&text).unwrap()
}

/// The rotating loop of the shipped scene.
fn rotating() -> Motion {
    Motion {
        rotation: Rotation::new([0.0, 0.0, 1.0], [5.0, 5.0, 5.0], 0.17),
        velocity: [0.0; 3],
    }
}

#[test]
fn rotating_loop_gives_three_classes_moving_forward_in_time() {
    let spec = load("examples/scenes/rotating_loop_4d.json");
    let mut planner = Planner::<4>::new(&spec).unwrap();
    let out = planner.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    assert_eq!(out.classes.len(), 3);
    let mut keys: Vec<i64> = out.classes.iter().map(|c| c.class[0]).collect();
    keys.sort_unstable();
    keys.dedup();
    assert_eq!(keys.len(), 3, "distinct classes");
    for c in &out.classes {
        // One point per lattice time, t_j = j·dt, from the start cell to the goal cell.
        assert_eq!(c.path.len(), 20);
        for (j, p) in c.path.iter().enumerate() {
            assert!((p[3] - j as f64).abs() < 1e-12, "t = {} at step {j}", p[3]);
        }
        assert_eq!(&c.path[0][..3], &spec.start[..]);
        assert_eq!(&c.path[19][..3], &spec.goal[..]);
        // Each move is a wait or a step to a spatial neighbour.
        for w in c.path.windows(2) {
            assert!((0..3).all(|k| (w[1][k] - w[0][k]).abs() <= 1.0 + 1e-12));
        }
    }
    // Two of the classes differ by one passage through the loop: their difference links the
    // swept surface once.
    let (a, b) = (&out.classes[0], &out.classes[1]);
    assert_eq!((a.class[0] - b.class[0]).abs(), 1);
}

/// A small loop around the tube, in one time slice, links the swept surface exactly once — by
/// the exact crossing count and by chi-core's direct integral (quadrature in D = 4).
#[test]
fn a_loop_around_the_tube_in_one_time_slice_links_the_swept_loop_once() {
    let spec = load("examples/scenes/rotating_loop_4d.json");
    let planner = Planner::<4>::new(&spec).unwrap();
    let m = rotating();
    for t in [3.0, 11.5] {
        // The core point (5, 8.1, 5) at time t, the tube's direction there (x at t = 0) and
        // the radial direction: a circle of radius 0.5 < minor radius about the core.
        let c = m.apply([5.0, 8.1, 5.0], t);
        // The plane normal to the core there: the torus axis (x) and the radial direction
        // (y), both as turned by time t.
        let along = m.turn([1.0, 0.0, 0.0], t);
        let radial = m.turn([0.0, 1.0, 0.0], t);
        let circle: Vec<Point<4>> = (0..24)
            .map(|i| {
                let a = f64::from(i) / 24.0 * std::f64::consts::TAU;
                let (s, co) = a.sin_cos();
                Point::<4>::new(
                    c[0] + 0.5 * (co * along[0] + s * radial[0]),
                    c[1] + 0.5 * (co * along[1] + s * radial[1]),
                    c[2] + 0.5 * (co * along[2] + s * radial[2]),
                    t,
                )
            })
            .collect();
        let mut closed = circle.clone();
        closed.push(circle[0]);
        let key = planner.keys().path_key(&closed).unwrap();
        assert_eq!(key[0].abs(), 1, "crossings at t = {t}");
        let direct = chi(
            &Chain::polyline(&closed, false).unwrap(),
            planner.singularities(),
            &ChiOptions::default(),
        )
        .unwrap();
        assert!(
            (direct[0].value - key[0] as f64).abs() < 1e-5,
            "direct χ {} ± {} vs key {}",
            direct[0].value,
            direct[0].error,
            key[0]
        );
    }
}

/// The sweep's sampling step is fine enough: every lattice edge of the shipped scene crosses
/// the sampled sweep as it crosses a sweep sampled 4× finer, checked on a short closed loop
/// through each edge (all but the 0.2% of edges whose every such loop touches a sweep).
#[test]
fn sampling_step_changes_no_lattice_edge_crossing() {
    let spec = load("examples/scenes/rotating_loop_4d.json");
    let planner = Planner::<4>::new(&spec).unwrap();
    let torus = Shape::Torus {
        center: [5.0, 5.0, 5.0],
        axis: [1.0, 0.0, 0.0],
        major: 3.1,
        minor: 0.95,
    };
    let ws = Workspace {
        min: [0.0; 3],
        max: [10.0; 3],
    };
    let base =
        obstacles::skeleton::primitive::skeletons_3d(&ObstacleSet::new(vec![torus], 0.0), &ws, 1.0)
            .unwrap();
    let pts: Vec<[f64; 3]> = base[0]
        .1
        .simplices()
        .iter()
        .map(|s| {
            let v = s.vertices()[0];
            [v[0], v[1], v[2]]
        })
        .collect();
    let coarse = planner.singularities()[0].simplices().len();
    let m = rotating();
    let reach = pts
        .iter()
        .map(|&p| m.rotation.unwrap().reach(p))
        .fold(0.0, f64::max);
    let edge = (0..pts.len())
        .map(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
            (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
        })
        .fold(0.0, f64::max);
    let times = sample_times(&m, reach, edge, 0.95 / 8.0, -0.5, 19.5, f64::INFINITY);
    let fine_times: Vec<f64> = (0..=4 * (times.len() - 1))
        .map(|i| -0.5 + 20.0 * i as f64 / (4.0 * (times.len() - 1) as f64))
        .collect();
    let fine = sweep_loop(&pts, &m, &fine_times, 1.0).unwrap();
    assert!(fine.simplices().len() > 3 * coarse, "finer sweep");
    let fine_keys = ClassKeys::new(&[fine], KeyOptions::default()).unwrap();
    let lat = planner
        .lattice()
        .as_csr()
        .expect("a small lattice is a CSR one");
    // Keys depend on each sweep's own spanning cone; what is intrinsic is the linking number
    // of closed loops. Every lattice edge u → v is closed into a short loop u → v → w → u by a
    // next edge v → w and the chord w → u (two steps back in time, through the cells around
    // the two edges): both sweeps must link it alike, so no lattice edge passes between
    // them. Edges into the last time step, which have no next edge, are closed by a previous
    // edge instead: t → u → v → t.
    let mut preds: Vec<Vec<usize>> = vec![Vec::new(); lat.vertex_count()];
    for u in 0..lat.vertex_count() {
        for e in lat.edges(u) {
            preds[lat.target(e)].push(u);
        }
    }
    let same = |pts: &[Point<4>]| match (planner.keys().path_key(pts), fine_keys.path_key(pts)) {
        (Ok(ka), Ok(kb)) => Some(ka == kb),
        _ => None,
    };
    let mut unchecked = 0usize;
    for (u, before) in preds.iter().enumerate() {
        let pu = lat.position(u);
        for e in lat.edges(u) {
            let v = lat.target(e);
            let pv = lat.position(v);
            let closing = lat
                .edges(v)
                .map(|f| [pu, pv, lat.position(lat.target(f)), pu])
                .chain(
                    before
                        .iter()
                        .map(|&t| [lat.position(t), pu, pv, lat.position(t)]),
                )
                .find_map(|tri| same(&tri));
            match closing {
                Some(agree) => assert!(
                    agree,
                    "edge {e} from vertex {u}: the sweeps link its loop differently"
                ),
                None => unchecked += 1,
            }
        }
    }
    // An edge goes unchecked only if every such loop through it touches a sweep (a chord
    // cutting through the torus's cells): 676 of the 341 536 edges when this was written.
    assert!(
        unchecked * 100 < lat.edge_count(),
        "{unchecked} of {} edges unchecked",
        lat.edge_count()
    );
}

/// The loop sweeps through the goal cell at the last step: a clear error, not a search.
#[test]
fn goal_blocked_at_the_last_step_is_a_clear_error() {
    let spec = load("examples/scenes/rotating_loop_4d.json");
    let mut planner = Planner::<4>::new(&spec).unwrap();
    let core = rotating().apply([5.0, 8.1, 5.0], 19.0);
    let err = planner.plan(&spec.start, &core, &spec.query).unwrap_err();
    let msg = err.to_string();
    assert!(msg.starts_with("goal"), "{msg}");
    assert!(msg.contains("blocked at time t = 19"), "{msg}");
    // The cell is blocked then, but free half-way through (the loop sweeps through it).
    let set = ObstacleSet::with_motions(
        vec![Shape::Torus {
            center: [5.0, 5.0, 5.0],
            axis: [1.0, 0.0, 0.0],
            major: 3.1,
            minor: 0.95,
        }],
        vec![rotating()],
        0.0,
    );
    let centre = core.map(|x| x.floor() + 0.5);
    assert!(set.blocked_at(centre, 19.0));
    assert!(!set.blocked_at(centre, 10.0));
    // At t = 10 the same cell is a fine goal.
    let mut shorter = spec.clone();
    shorter.time.as_mut().unwrap().steps = 11;
    let mut planner = Planner::<4>::new(&shorter).unwrap();
    assert!(
        !planner
            .plan(&spec.start, &centre, &spec.query)
            .unwrap()
            .classes
            .is_empty()
    );
}

fn small_2d_time_scene() -> scene::SceneSpec {
    scene::parse(
        r#"{ "workspace": {"min": [0, 0], "max": [5, 5]},
             "grid": {"cells": [5, 5]},
             "time": {"steps": 8, "dt": 1.0, "weight": 0.7},
             "obstacles": [
               {"type": "ball", "center": [2.5, 1.5], "radius": 0.55,
                "motion": {"velocity": [0.04, 0.0]}},
               {"type": "ball", "center": [2.5, 3.5], "radius": 0.55,
                "motion": {"rotation": {"center": [2.5, 2.5], "angular_velocity": 0.05}}}
             ],
             "start": [0.5, 2.5], "goal": [4.5, 2.5],
             "query": {"k": 1000} }"#,
    )
    .unwrap()
}

/// On a small 2-D + time lattice every path from start to goal is enumerated (the graph is
/// acyclic: time only goes forward); grouping them by their direct χ integral (closed form in
/// D = 3, independent of the class keys) gives the cheapest cost per class, which the
/// enumerator must reproduce in order.
#[test]
fn space_time_classes_match_brute_force_enumeration() {
    let spec = small_2d_time_scene();
    let mut planner = Planner::<3>::new(&spec).unwrap();
    let out = planner.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    assert_eq!(out.stats.stop, "exhausted");
    let lat = planner
        .lattice()
        .as_csr()
        .expect("a small lattice is a CSR one")
        .clone();
    let sings = planner.singularities().to_vec();
    let locate = |p: &[f64], t: f64| lat.locate(&Point::<3>::new(p[0], p[1], t)).unwrap();
    let (s, g) = (locate(&spec.start, 0.0), locate(&spec.goal, 7.0));
    // χ per edge, memoised; a path's χ is the sum over its edges.
    let mut edge_chi: HashMap<usize, Vec<f64>> = HashMap::new();
    let mut best: Vec<(Vec<f64>, f64)> = Vec::new();
    let mut stack = vec![(s, 0.0, vec![0.0; sings.len()])];
    let mut paths = 0usize;
    while let Some((v, cost, x)) = stack.pop() {
        if v == g {
            paths += 1;
            match best.iter_mut().find(|(y, _)| {
                x.iter()
                    .zip(y.iter())
                    .all(|(a, b)| ((a - b) - (a - b).round()).abs() < 1e-6 && (a - b).abs() < 0.5)
            }) {
                Some(entry) => entry.1 = entry.1.min(cost),
                None => best.push((x, cost)),
            }
            continue;
        }
        for e in lat.edges(v) {
            let w = lat.target(e);
            let ex = edge_chi.entry(e).or_insert_with(|| {
                let seg = Chain::polyline(&[lat.position(v), lat.position(w)], false).unwrap();
                chi(&seg, &sings, &ChiOptions::default())
                    .unwrap()
                    .iter()
                    .map(|c| c.value)
                    .collect()
            });
            let nx: Vec<f64> = x.iter().zip(ex.iter()).map(|(a, b)| a + b).collect();
            stack.push((w, cost + lat.weight(e), nx));
        }
    }
    eprintln!("{paths} paths, {} classes", best.len());
    assert!(paths > 500, "{paths} paths");
    assert!(best.len() >= 3, "{} classes", best.len());
    let mut costs: Vec<f64> = best.iter().map(|b| b.1).collect();
    costs.sort_by(f64::total_cmp);
    let found: Vec<f64> = out.classes.iter().map(|c| c.cost).collect();
    assert_eq!(found.len(), costs.len(), "number of classes");
    for (a, b) in found.iter().zip(&costs) {
        assert!((a - b).abs() < 1e-9, "{found:?} vs {costs:?}");
    }
    // And each returned class's χ is one of the brute-force classes.
    for c in &out.classes {
        assert!(best.iter().any(|(y, cost)| {
            (cost - c.cost).abs() < 1e-9 && y.iter().zip(&c.chi).all(|(a, b)| (a - b).abs() < 1e-6)
        }));
    }
}

#[test]
fn shipped_2d_scenes_plan() {
    let spec = load("examples/scenes/crossing_discs_2d_time.json");
    let out = Planner::<3>::new(&spec)
        .unwrap()
        .plan(&spec.start, &spec.goal, &spec.query)
        .unwrap();
    assert!(out.classes.len() >= 2);
    for c in &out.classes {
        assert_eq!(c.path.len(), 24);
    }
    let spec = load("examples/scenes/discs_2d.json");
    let out = Planner::<2>::new(&spec)
        .unwrap()
        .plan(&spec.start, &spec.goal, &spec.query)
        .unwrap();
    assert_eq!(out.classes.len(), 8);
    // The capsule touching the top edge is joined to the outside: four holes, not five.
    assert_eq!(out.stats.components, vec![0, 1, 2, 3]);
}

#[test]
fn motion_without_time_and_bad_time_are_errors() {
    let bad = |text: &str, want: &str| {
        let spec = scene::parse(text).unwrap();
        let err = match spec.workspace.min.len() + usize::from(spec.time.is_some()) {
            2 => Planner::<2>::new(&spec).err(),
            _ => Planner::<3>::new(&spec).err(),
        }
        .expect("an error");
        assert!(err.to_string().contains(want), "{err} lacks {want}");
    };
    bad(
        r#"{"workspace": {"min": [0,0], "max": [4,4]}, "grid": {"cells": [4,4]},
            "obstacles": [{"type": "ball", "center": [2,2], "radius": 0.5,
                           "motion": {"velocity": [1, 0]}}],
            "start": [0.5,0.5], "goal": [3.5,3.5]}"#,
        "obstacles[0].motion",
    );
    bad(
        r#"{"workspace": {"min": [0,0], "max": [4,4]}, "grid": {"cells": [4,4]},
            "time": {"steps": 1}, "start": [0.5,0.5], "goal": [3.5,3.5]}"#,
        "time.steps",
    );
    bad(
        r#"{"workspace": {"min": [0,0], "max": [4,4]}, "grid": {"cells": [4,4]},
            "time": {"steps": 5, "dt": -1}, "start": [0.5,0.5], "goal": [3.5,3.5]}"#,
        "time.dt",
    );
    bad(
        r#"{"workspace": {"min": [0,0], "max": [4,4]}, "grid": {"cells": [4,4]},
            "time": {"steps": 5},
            "obstacles": [{"type": "ball", "center": [2,2], "radius": 0.5,
                           "motion": {"rotation": {"axis": [0,0,1], "center": [2,2], "angular_velocity": 1}}}],
            "start": [0.5,0.5], "goal": [3.5,3.5]}"#,
        "rotation.axis",
    );
}
