//! `skeleton.min_size` and `skeleton.ignore`: holes too small to matter, and obstacles
//! listed, block cells but carry no class key. On the shipped random map the kept components
//! are exactly the bounded blocked components of at least that size (counted here by a flood
//! fill of the map file's characters), the classes differ in those keys, and with no filter
//! the answer is today's.

use std::path::{Path, PathBuf};

use chi_plan::scene;
use chi_plan::session::AnyPlanner;
use serde_json::json;

fn map() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/maps/movingai/random512-10-1.map")
}

/// Sizes (cells) of the 8-connected blocked components of the map that do not touch its
/// border, by a flood fill over the file's characters.
fn bounded_component_sizes() -> Vec<usize> {
    let text = std::fs::read_to_string(map()).unwrap();
    let rows: Vec<&[u8]> = text.lines().skip(4).map(str::as_bytes).collect();
    let (h, w) = (rows.len(), rows[0].len());
    let blocked = |x: usize, y: usize| !b".GS".contains(&rows[y][x]);
    let mut seen = vec![false; w * h];
    let mut sizes = Vec::new();
    for y0 in 0..h {
        for x0 in 0..w {
            if !blocked(x0, y0) || seen[y0 * w + x0] {
                continue;
            }
            let (mut n, mut border) = (0, false);
            let mut stack = vec![(x0, y0)];
            seen[y0 * w + x0] = true;
            while let Some((x, y)) = stack.pop() {
                n += 1;
                border |= x == 0 || y == 0 || x + 1 == w || y + 1 == h;
                for (dx, dy) in [
                    (-1, -1),
                    (0, -1),
                    (1, -1),
                    (-1, 0),
                    (1, 0),
                    (-1, 1),
                    (0, 1),
                    (1, 1),
                ] {
                    let (Some(nx), Some(ny)) = (x.checked_add_signed(dx), y.checked_add_signed(dy))
                    else {
                        continue;
                    };
                    if nx < w && ny < h && blocked(nx, ny) && !seen[ny * w + nx] {
                        seen[ny * w + nx] = true;
                        stack.push((nx, ny));
                    }
                }
            }
            if !border {
                sizes.push(n);
            }
        }
    }
    sizes
}

fn plan(skeleton: Option<serde_json::Value>) -> chi_plan::output::PlanOut {
    let mut v = json!({"map": {"file": map()}, "start": [10.5, 20.5], "goal": [500.5, 480.5],
                       "query": {"k": 5}});
    if let Some(s) = skeleton {
        v["skeleton"] = s;
    }
    let spec = scene::parse(&v.to_string()).unwrap();
    let mut p = AnyPlanner::new(&spec).unwrap();
    p.plan(&spec.start, &spec.goal, &spec.query).unwrap()
}

#[test]
fn min_size_keeps_exactly_the_holes_at_least_that_large() {
    let sizes = bounded_component_sizes();
    let plain = plan(None);
    assert_eq!(plain.stats.components.len(), sizes.len());
    // No filter spelled out is today's answer.
    assert_eq!(
        plan(Some(json!({"method": "auto", "min_size": 0.0}))),
        plain
    );
    for min in [2.0, 5.0, 8.0] {
        let out = plan(Some(json!({"method": "auto", "min_size": min})));
        let want = sizes.iter().filter(|&&n| n as f64 >= min).count();
        assert_eq!(out.stats.components.len(), want, "min_size {min}");
        assert_eq!(out.stats.dropped.len(), sizes.len() - want);
        assert!(
            out.stats
                .dropped
                .iter()
                .all(|d| d.size.is_some_and(|s| s < min))
        );
        // The classes differ in their kept (large-obstacle) keys.
        let keys: std::collections::HashSet<Vec<i64>> =
            out.classes.iter().map(|c| c.class.clone()).collect();
        assert_eq!(keys.len(), out.classes.len());
        assert!(out.classes[0].cost >= plain.classes[0].cost - 1e-9);
    }
    // Every hole dropped: one class, the shortest path.
    let none = plan(Some(json!({"min_size": 1e9})));
    assert_eq!(none.classes.len(), 1);
    assert!((none.classes[0].cost - plain.classes[0].cost).abs() < 1e-9);
}

#[test]
fn ignored_obstacles_carry_no_key_and_bad_filters_are_refused() {
    let base = json!({"workspace": {"min": [0, 0], "max": [20, 10]}, "grid": {"cells": [40, 20]},
        "obstacles": [{"type": "ball", "center": [6.1, 5.1], "radius": 1.5},
                      {"type": "ball", "center": [14.1, 5.1], "radius": 1.5}],
        "start": [1.25, 5.25], "goal": [18.75, 5.25], "query": {"k": 4}});
    let run = |v: &serde_json::Value| {
        let spec = scene::parse(&v.to_string())?;
        let mut p = AnyPlanner::new(&spec)?;
        p.plan(&spec.start, &spec.goal, &spec.query)
    };
    let both = run(&base).unwrap();
    assert_eq!(both.classes.len(), 4, "two discs: above/below each");
    let mut one = base.clone();
    one["skeleton"] = json!({"ignore": [1]});
    let out = run(&one).unwrap();
    assert_eq!(out.stats.components, vec![0]);
    assert_eq!(out.stats.dropped[0].obstacle, 1);
    assert_eq!(out.stats.dropped[0].reason, "ignore");
    // Disc 1 no longer splits classes: passing it above or below is one class, so the two
    // cheapest classes are the cheapest path and the cheapest one on disc 0's other side.
    assert!(out.classes.iter().all(|c| c.class.len() == 1));
    assert!((out.classes[0].cost - both.classes[0].cost).abs() < 1e-9);
    let side = both.classes[0].class[0];
    let other = both
        .classes
        .iter()
        .filter(|c| c.class[0] != side)
        .map(|c| c.cost)
        .fold(f64::INFINITY, f64::min);
    assert!(
        (out.classes[1].cost - other).abs() < 1e-9,
        "{} vs {other}",
        out.classes[1].cost
    );
    for (skeleton, want) in [
        (
            json!({"ignore": [7]}),
            "skeleton.ignore[0]: obstacle 7 does not exist",
        ),
        (json!({"min_size": -1}), "min_size must be a number ≥ 0"),
        (json!({"method": "pyramid"}), "unknown variant `pyramid`"),
        (json!({"minsize": 3}), "unknown field `minsize`"),
    ] {
        let mut v = base.clone();
        v["skeleton"] = skeleton;
        let err = run(&v).unwrap_err().to_string();
        assert!(err.contains(want), "{err}");
    }
}
