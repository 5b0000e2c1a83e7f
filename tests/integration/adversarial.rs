//! Adversarial scenes (`tests/scenes/adversarial/`), each with the outcome it must have and
//! the bound it must stay within. Bounds are on work and memory (expansions, the search's
//! byte count), which do not depend on the machine; each scene also sets a generous
//! `max_seconds`, and hitting it would show as `time_limit` and fail the test. Peak memory of
//! each scene through the CLI is in README.md. Debug builds check χ of every returned path
//! against its class key (`--verify` in release), so every plan here is also verified.

use chi_plan::output::PlanOut;
use chi_plan::planner::Planner;
use chi_plan::scene::{self, SceneSpec};
use chi_plan::session::AnyPlanner;

fn load(name: &str) -> SceneSpec {
    let path = format!(
        "{}/tests/scenes/adversarial/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    scene::parse(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

fn plan(spec: &SceneSpec) -> PlanOut {
    AnyPlanner::new(spec)
        .unwrap()
        .plan(&spec.start, &spec.goal, &spec.query)
        .unwrap()
}

/// Classes come in nondecreasing cost with distinct keys.
fn ordered_and_distinct(out: &PlanOut) {
    let mut keys = std::collections::HashSet::new();
    for w in out.classes.windows(2) {
        assert!(
            w[1].cost >= w[0].cost - 1e-9,
            "{} after {}",
            w[1].cost,
            w[0].cost
        );
    }
    for c in &out.classes {
        assert!(keys.insert(c.class.clone()), "key {:?} twice", c.class);
    }
}

#[test]
fn a_thousand_discs() {
    let spec = load("discs_1000");
    let out = plan(&spec);
    assert_eq!(out.stats.stop, "found_k");
    assert_eq!(out.classes.len(), 10);
    assert_eq!(out.classes[0].class.len(), 1000, "one key entry per disc");
    ordered_and_distinct(&out);
    // The cheapest class costs at least the straight line between the end cells.
    let straight = 199.0 * std::f64::consts::SQRT_2;
    assert!(out.classes[0].cost >= straight - 1e-9);
    assert!(out.stats.expansions <= 100_000, "{}", out.stats.expansions);
    assert!(out.stats.bytes <= 1 << 30, "{}", out.stats.bytes);
}

#[test]
fn a_128_cubed_grid() {
    let spec = load("grid_128");
    let out = plan(&spec);
    assert_eq!(out.stats.stop, "found_k");
    assert_eq!(out.classes.len(), 2);
    // Through the torus's hole or around it: keys one linking apart.
    assert_eq!((out.classes[0].class[0] - out.classes[1].class[0]).abs(), 1);
    // No path beats the straight line between the end cells' centres (13 · √3 · 1 less a cell).
    let (a, b) = (&out.classes[0].path[0], out.classes[0].path.last().unwrap());
    let line = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(out.classes[0].cost >= line - 1e-9);
    assert!(
        out.stats.expansions <= 1_000_000,
        "{}",
        out.stats.expansions
    );
    assert!(out.stats.bytes <= 256 << 20, "{}", out.stats.bytes);
}

#[test]
fn ten_thousand_classes_in_a_maze() {
    // 25 pillars: classes multiply (every gap between pillars on either side), so 10 000 of
    // them cost less than 2.5 times the straight line.
    let spec = load("k_10000");
    let out = plan(&spec);
    assert_eq!(out.stats.stop, "found_k");
    assert_eq!(out.classes.len(), 10_000);
    ordered_and_distinct(&out);
    assert!(out.classes[9_999].cost < 2.5 * out.classes[0].cost);
    assert!(
        out.stats.expansions <= 2_000_000,
        "{}",
        out.stats.expansions
    );
    assert!(out.stats.bytes <= 2 << 30, "{}", out.stats.bytes);
}

#[test]
fn the_byte_cap_returns_the_classes_found_so_far() {
    // One disc, k = 10 000: class n winds n/2 times around it, so paths grow without bound.
    // A 64 MiB cap stops the search with what it has, in winding order.
    let spec = load("windings_capped");
    let out = plan(&spec);
    assert_eq!(out.stats.stop, "memory_cap");
    assert!(out.stats.bytes <= 64 << 20, "{}", out.stats.bytes);
    assert!(out.classes.len() > 100);
    ordered_and_distinct(&out);
    // With one point singularity the keys are windings: the first n classes hold keys within
    // ±n of the first.
    let k0 = out.classes[0].class[0];
    for (n, c) in out.classes.iter().enumerate() {
        assert!(
            (c.class[0] - k0).unsigned_abs() <= n as u64,
            "class {n}: {:?}",
            c.class
        );
    }
}

#[test]
fn an_enclosed_goal_is_a_fast_clear_no() {
    let spec = load("enclosed_goal");
    let out = plan(&spec);
    assert!(out.classes.is_empty());
    assert_eq!(out.stats.stop, "exhausted");
    // The exact heuristic already knows the goal is unreachable: nothing is expanded.
    assert_eq!(out.stats.expansions, 0);
}

#[test]
fn start_equal_to_goal() {
    let spec = load("start_is_goal");
    let out = plan(&spec);
    assert_eq!(out.classes.len(), 3);
    // Staying put first (cost 0, one point, no winding), then once around the disc either way.
    assert!(
        out.classes[0].cost.abs() < f64::MIN_POSITIVE,
        "{}",
        out.classes[0].cost
    );
    assert_eq!(out.classes[0].path.len(), 1);
    assert_eq!(out.classes[0].class, vec![0]);
    let mut windings: Vec<i64> = out.classes[1..].iter().map(|c| c.class[0]).collect();
    windings.sort_unstable();
    assert_eq!(windings, vec![-1, 1]);
    // Around the disc clockwise or anticlockwise: mirror images about the line through the
    // start and the disc's centre, so equal costs.
    assert!((out.classes[1].cost - out.classes[2].cost).abs() < 1e-9);
}

#[test]
fn a_maze_where_classes_multiply_agrees_across_heuristics() {
    // The exact heuristic and none at all (Dijkstra over the χ-augmented graph) must give
    // the same cost sequence: two independent searches of the same order.
    let spec = load("pillar_maze");
    let exact = plan(&spec);
    assert_eq!(exact.classes.len(), 200);
    ordered_and_distinct(&exact);
    let mut zero = spec.clone();
    zero.query.heuristic = Some(chi_plan::scene::HeuristicSpec::Zero);
    let zero = plan(&zero);
    assert_eq!(zero.classes.len(), 200);
    for (a, b) in exact.classes.iter().zip(&zero.classes) {
        assert!((a.cost - b.cost).abs() < 1e-9, "{} vs {}", a.cost, b.cost);
    }
    assert!(zero.stats.expansions >= exact.stats.expansions);
}

#[test]
fn an_edge_grazing_a_skeleton_at_1e_12() {
    // The disc's centre (its primitive skeleton point) is 1e-12 above the edge between the
    // cells centred at (4.5, 5.5) and (5.5, 5.5); the disc (radius 0.3) blocks neither cell,
    // nor any other. (Found here first: the keys' tolerance was relative to the
    // singularities' own extent, 0 for a point, and the path's χ was then refused by
    // `verify`.) The lattice does not see the disc at all, and its blocked cells make no
    // hole, so `auto` gives it no skeleton: one class, the straight path through it, and no
    // edge is near a skeleton. Forcing the primitive skeleton is refused by name.
    let spec = load("grazing_edge");
    let out = plan(&spec);
    assert_eq!(out.classes.len(), 1);
    assert_eq!(out.stats.stop, "exhausted");
    assert_eq!(out.stats.blocked_edges, 0);
    assert!(out.stats.components.is_empty());
    assert!(
        (out.classes[0].cost - 9.0).abs() < 1e-12,
        "{}",
        out.classes[0].cost
    );
    let mut forced = spec.clone();
    forced.skeleton.method = chi_plan::scene::SkeletonSpec::Primitive;
    let e = Planner::<2>::new(&forced)
        .err()
        .expect("refused")
        .to_string();
    assert!(
        e.contains("obstacle 0: its blocked cells make 0 hole(s) in the free space but its primitive skeleton has 1"),
        "{e}"
    );
}

#[test]
fn coordinates_of_1e9_and_1e_9() {
    // The same scene translated by 1e9 and scaled by 1e-9: keys are the same, costs the same
    // (translated) or scaled by 1e-9.
    let text = |scale: f64, shift: f64| {
        let t = |v: f64| v * scale + shift;
        format!(
            r#"{{"workspace": {{"min": [{}, {}], "max": [{}, {}]}}, "grid": {{"cells": [20, 20]}},
                "obstacles": [{{"type": "ball", "center": [{}, {}], "radius": {}}}],
                "start": [{}, {}], "goal": [{}, {}], "query": {{"k": 4}}}}"#,
            t(0.0),
            t(0.0),
            t(10.0),
            t(10.0),
            t(5.25),
            t(5.25),
            1.4 * scale,
            t(1.0),
            t(5.0),
            t(9.0),
            t(5.0)
        )
    };
    let reference = plan(&scene::parse(&text(1.0, 0.0)).unwrap());
    assert_eq!(reference.classes.len(), 4);
    for (scale, shift) in [(1.0, 1e9), (1e-9, 0.0), (1e-9, 1e-9)] {
        let out = plan(&scene::parse(&text(scale, shift)).unwrap());
        assert_eq!(out.classes.len(), 4, "scale {scale}, shift {shift}");
        // Tied classes (above and below the disc) may come in either order: match by key.
        for a in &reference.classes {
            let b = out.classes.iter().find(|b| b.class == a.class);
            let b =
                b.unwrap_or_else(|| panic!("scale {scale}, shift {shift}: no class {:?}", a.class));
            let rel = (b.cost / scale - a.cost).abs() / a.cost;
            // Translating by 1e9 leaves about 7 significant digits of cell coordinates.
            assert!(
                rel < 1e-6,
                "scale {scale}, shift {shift}: {} vs {}",
                b.cost,
                a.cost
            );
        }
    }
}

#[test]
fn obstacles_exactly_on_cell_centres() {
    // A unit disc centred on the cell centre (4.5, 4.5) reaches the four face-neighbour
    // centres exactly; a box with half extents 1 centred on (7.5, 7.5) reaches the 3 × 3
    // centres around it exactly. Closed shapes contain their boundary: 5 + 9 = 14 cells of
    // 100 are blocked.
    let spec = load("cell_centre_obstacle");
    let out = plan(&spec);
    assert_eq!(out.stats.vertices, 100 - 14);
    assert_eq!(out.classes.len(), 6);
    ordered_and_distinct(&out);
}

#[test]
fn nearly_degenerate_singularity_triangles() {
    use chi_core::prelude::*;
    // The boundary of the tetrahedron (0, 3e0, 3e1, 3e2) in the hyperplane x₄ = 0 of R⁴, a
    // 2-sphere that the square loop below links once. Then the same sphere with its face
    // (v1, v2, v3) split at a point p just off the edge v1 v2: (v1, p, v3), (p, v2, v3) and
    // the sliver (v1, v2, p). The surface stays closed and barely moves, so χ must stay ±1
    // within its error estimate, and the class key of the closed loop (exact crossing
    // counts, through cones over the sliver) must equal it. A sliver 1e-6 of its base high
    // is accepted; at 1e-9 its area is below what f64 can tell from zero (the Gram
    // determinant cancels to 0), and it is refused with a typed error naming it.
    let p4 = |a: f64, b: f64, c: f64, d: f64| Point::<4>::new(a, b, c, d);
    let (v0, v1, v2, v3) = (
        p4(0.0, 0.0, 0.0, 0.0),
        p4(3.0, 0.0, 0.0, 0.0),
        p4(0.0, 3.0, 0.0, 0.0),
        p4(0.0, 0.0, 3.0, 0.0),
    );
    let t = |a: Point<4>, b: Point<4>, c: Point<4>| Simplex::new(vec![a, b, c]);
    let rest = vec![t(v0, v3, v2), t(v0, v1, v3), t(v0, v2, v1)];
    let whole = [rest.clone(), vec![t(v1, v2, v3)]].concat();
    let split = |h: f64| {
        let p = p4(1.5, 1.5 + h, 0.0, 0.0);
        [rest.clone(), vec![t(v1, p, v3), t(p, v2, v3), t(v1, v2, p)]].concat()
    };
    assert!(matches!(
        Singularity::new(split(1e-9)),
        Err(ChiError::DegenerateSimplex { simplex: 5, .. })
    ));
    let square = [
        p4(-1.5, 0.5, 0.5, -1.0),
        p4(0.5, 0.5, 0.5, -1.0),
        p4(0.5, 0.5, 0.5, 1.0),
        p4(-1.5, 0.5, 0.5, 1.0),
    ];
    let chain = Chain::polyline(&square, true).unwrap();
    let mut closed = square.to_vec();
    closed.push(square[0]);
    let mut values = Vec::new();
    for surface in [whole, split(1e-6)] {
        let s = Singularity::new(surface).unwrap();
        let e = chi(&chain, std::slice::from_ref(&s), &ChiOptions::default()).unwrap()[0];
        assert!(
            (e.value.abs() - 1.0).abs() <= e.error.max(1e-9),
            "χ = {} ± {}",
            e.value,
            e.error
        );
        let keys = ClassKeys::new(std::slice::from_ref(&s), KeyOptions::default()).unwrap();
        let key = keys.path_key(&closed).unwrap();
        #[expect(
            clippy::cast_possible_truncation,
            reason = "χ is ±1 here, checked above"
        )]
        let rounded = e.value.round() as i64;
        assert_eq!(key[0], rounded, "key {key:?}, χ {}", e.value);
        values.push(rounded);
    }
    assert_eq!(values[0], values[1]);
}
