//! `chi-plan plan` and the planner: classes against independent checks (direct χ integrals,
//! pathfinding's A*), the pillar's two sides, scene errors with JSON paths.

use chi_core::prelude::*;
use chi_graph::prelude::BaseGraph;
use chi_plan::planner::Planner;
use chi_plan::scene;
use ordered_float::OrderedFloat;

fn load(path: &str) -> scene::SceneSpec {
    let text =
        std::fs::read_to_string(format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    scene::parse(&text).unwrap()
}

#[test]
fn linked_tori_classes_are_consistent_with_direct_integrals() {
    let spec = load("examples/scenes/linked_tori.json");
    let mut planner = Planner::<3>::new(&spec).unwrap();
    let out = planner.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    assert_eq!(out.classes.len(), 10);
    assert_eq!(out.stats.stop, "found_k");
    // The planner's own skeletons, evaluated by chi-core's direct integral: an independent
    // method against the planner's keys-and-potential χ.
    let sings: Vec<Singularity<3>> = planner.singularities().to_vec();
    assert_eq!(sings.len(), 2);
    let mut seen = std::collections::HashSet::new();
    let mut last = 0.0;
    let mut directs: Vec<Vec<f64>> = Vec::new();
    for c in &out.classes {
        assert!(c.cost >= last - 1e-12, "nondecreasing");
        last = c.cost;
        assert!(seen.insert(c.class.clone()), "distinct classes");
        let pts: Vec<Point<3>> = c
            .path
            .iter()
            .map(|p| Point::<3>::from_column_slice(p))
            .collect();
        let direct = chi(
            &Chain::polyline(&pts, false).unwrap(),
            &sings,
            &ChiOptions::default(),
        )
        .unwrap();
        for (x, y) in c.chi.iter().zip(&direct) {
            assert!(
                (x - y.value).abs() < 1e-9,
                "reported χ {x} vs direct {}",
                y.value
            );
        }
        // The path's length is its cost.
        let len: f64 = pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
        assert!((len - c.cost).abs() < 1e-9);
        directs.push(direct.iter().map(|e| e.value).collect());
    }
    // Paths with common ends: their direct χ differ by integers (the linking numbers of the
    // loop one path and the other reversed make), and distinct classes by a non-zero one.
    for (i, a) in directs.iter().enumerate() {
        for b in &directs[..i] {
            let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
            assert!(d.iter().all(|x| (x - x.round()).abs() < 1e-9), "{d:?}");
            assert!(
                d.iter().any(|x| x.round() != 0.0),
                "two classes link alike: {d:?}"
            );
        }
    }
    // k = 1 is the base graph's optimum (pathfinding's A* on the same lattice).
    let lat = planner
        .lattice()
        .as_csr()
        .expect("a small lattice is a CSR one");
    let s = lat
        .locate(&Point::<3>::from_column_slice(&spec.start))
        .unwrap();
    let g = lat
        .locate(&Point::<3>::from_column_slice(&spec.goal))
        .unwrap();
    let goal = lat.position(g);
    let (_, best) = pathfinding::prelude::astar(
        &s,
        |v| {
            lat.edges(*v)
                .map(|e| (lat.target(e), OrderedFloat(lat.weight(e))))
                .collect::<Vec<_>>()
        },
        |v| OrderedFloat((lat.position(*v) - goal).norm()),
        |v| *v == g,
    )
    .unwrap();
    assert!((best.0 - out.classes[0].cost).abs() < 1e-9);
}

/// A floor-to-ceiling pillar splits paths into two classes passing on opposite sides.
#[test]
fn a_pillar_gives_two_classes_on_opposite_sides() {
    let text = r#"{ "workspace": {"min": [0,0,0], "max": [12,12,6]}, "grid": {"cells": [12,12,6]},
        "obstacles": [{"type": "box", "center": [6,6,3], "half_extents": [1.2,1.2,3]}],
        "start": [1.5,6.5,2.5], "goal": [10.5,6.5,2.5], "query": {"k": 2} }"#;
    let spec = scene::parse(text).unwrap();
    let out = Planner::<3>::new(&spec)
        .unwrap()
        .plan(&spec.start, &spec.goal, &spec.query)
        .unwrap();
    assert_eq!(out.stats.components, vec![0]);
    assert_eq!(out.classes.len(), 2);
    assert_ne!(out.classes[0].class, out.classes[1].class);
    // One passes at y > 6 (above the pillar in the plan view), the other at y < 6.
    let side = |c: &chi_plan::output::ClassOut| {
        c.path
            .iter()
            .map(|p| p[1] - 6.0)
            .find(|d| d.abs() > 1.0)
            .unwrap()
            .signum()
    };
    assert!((side(&out.classes[0]) > 0.0) != (side(&out.classes[1]) > 0.0));
    // Without the pillar touching the ceiling, both sides are one class (k = 2 finds the
    // second only by a winding, which costs much more).
    let low = scene::parse(&text.replace(
        "[6,6,3], \"half_extents\": [1.2,1.2,3]",
        "[6,6,2], \"half_extents\": [1.2,1.2,2]",
    ))
    .unwrap();
    let out = Planner::<3>::new(&low)
        .unwrap()
        .plan(&low.start, &low.goal, &low.query)
        .unwrap();
    assert!(out.stats.components.is_empty());
    assert_eq!(out.classes.len(), 1);
    assert_eq!(out.stats.stop, "exhausted");
}

#[test]
fn two_dimensional_scene_around_a_disc() {
    // Cell centres are symmetric about the disc: h = 0.5, centres at 0.25 + 0.5 i.
    let text = r#"{ "workspace": {"min": [0,0], "max": [10.5,10.5]}, "grid": {"cells": [21,21], "connectivity": "axis"},
        "obstacles": [{"type": "ball", "center": [5.25,5.25], "radius": 2}],
        "start": [1.25,5.25], "goal": [9.25,5.25], "query": {"k": 3} }"#;
    let spec = scene::parse(text).unwrap();
    let out = Planner::<2>::new(&spec)
        .unwrap()
        .plan(&spec.start, &spec.goal, &spec.query)
        .unwrap();
    assert_eq!(out.classes.len(), 3);
    // Above and below cost the same by symmetry; χ = ∓½ for them (half a turn each way).
    assert!((out.classes[0].cost - out.classes[1].cost).abs() < 1e-9);
    let mut halves: Vec<f64> = out.classes[..2].iter().map(|c| c.chi[0]).collect();
    halves.sort_by(f64::total_cmp);
    assert!(
        (halves[0] + 0.5).abs() < 1e-9 && (halves[1] - 0.5).abs() < 1e-9,
        "{halves:?}"
    );
}

#[test]
fn scene_errors_name_their_place() {
    let base = r#"{ "workspace": {"min": [0,0,0], "max": [8,8,8]}, "grid": {"cells": [8,8,8]},
        "obstacles": [OBST], "start": START, "goal": [7.5,7.5,7.5] }"#;
    let cases = [
        (
            r#"{"type": "cone", "center": [1,1,1]}"#,
            "[0.5,0.5,0.5]",
            "obstacles[0]",
        ),
        (
            r#"{"type": "ball", "center": [4,4,4], "radius": 1, "colour": 2}"#,
            "[0.5,0.5,0.5]",
            "obstacles[0]",
        ),
        (
            r#"{"type": "ball", "center": [4,4], "radius": 1}"#,
            "[0.5,0.5,0.5]",
            "obstacles[0].center",
        ),
        (
            r#"{"type": "ball", "center": [4,4,4], "radius": -1}"#,
            "[0.5,0.5,0.5]",
            "obstacles[0].radius",
        ),
        (
            r#"{"type": "ball", "center": [4,4,4], "radius": 1}"#,
            "[4.2,4.2,4.2]",
            "start: point",
        ),
        (
            r#"{"type": "ball", "center": [4,4,4], "radius": 1}"#,
            "[9,1,1]",
            "start: point",
        ),
        (
            r#"{"type": "torus", "center": [4,4,4], "axis": [0,0,1], "major_radius": 1, "minor_radius": 2}"#,
            "[0.5,0.5,0.5]",
            "obstacles[0].minor_radius",
        ),
    ];
    for (obst, start, needle) in cases {
        let text = base.replace("OBST", obst).replace("START", start);
        let err = scene::parse(&text)
            .and_then(|spec| Planner::<3>::new(&spec)?.plan(&spec.start, &spec.goal, &spec.query))
            .unwrap_err();
        assert!(err.to_string().starts_with(needle), "{obst} {start}: {err}");
    }
}

/// A planner answering repeated queries reuses its cached Φ and search buffers: the second
/// answer equals the first bit for bit, and a query with a |χ| bound (which needs Φ before
/// the search) reports the same χ for the classes it keeps.
#[test]
fn repeated_queries_reuse_their_cache_and_agree() {
    let spec = load("examples/scenes/linked_tori.json");
    let mut planner = Planner::<3>::new(&spec).unwrap();
    let first = planner.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    let again = planner.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    let bits = |o: &chi_plan::output::PlanOut| -> Vec<(u64, Vec<u64>, Vec<i64>)> {
        o.classes
            .iter()
            .map(|c| {
                (
                    c.cost.to_bits(),
                    c.chi.iter().map(|x| x.to_bits()).collect(),
                    c.class.clone(),
                )
            })
            .collect()
    };
    assert_eq!(bits(&first), bits(&again));
    assert_eq!(first.stats.expansions, again.stats.expansions);
    // A fresh planner whose first query needs χ during the search. Nine classes have
    // |χ| ≤ 1.5: asking for ten would search on to the expansion limit (10 M, 22 s in a
    // debug build) for a tenth that does not exist.
    let mut q = spec.query.clone();
    q.max_abs_chi = Some(vec![1.5, 1.5]);
    q.k = Some(5);
    let mut fresh = Planner::<3>::new(&spec).unwrap();
    let bounded = fresh.plan(&spec.start, &spec.goal, &q).unwrap();
    assert!(!bounded.classes.is_empty());
    let mut shared = 0;
    for c in &bounded.classes {
        assert!(c.chi.iter().all(|x| x.abs() <= 1.5));
        if let Some(d) = first.classes.iter().find(|d| d.class == c.class) {
            assert_eq!(c.chi, d.chi, "class {:?}", c.class);
            shared += 1;
        }
    }
    assert!(shared > 0, "some classes are in both answers");
}
