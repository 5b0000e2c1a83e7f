//! Regression: `"skeleton": "auto"` trusted the primitive skeletons whenever obstacles did not
//! overlap one another, but a single obstacle can have a topology its primitive rule misses.
//! A tube whose last point equals its first with `"closed": false` (a ring drawn as an open
//! polyline) got no skeleton: 0 components, one class, `stop = exhausted`, although paths
//! through the ring and around it differ. A closed tube crossing itself (a figure eight)
//! bounds two independent loops of free space and got one. `auto` now counts the holes of
//! the blocked cells (their first Betti number) and falls back to the voxel skeletoniser
//! when the primitive skeletons have another number of loops; `"primitive"` reports the
//! disagreement naming the obstacle.
//!
//! The checks are independent of the planner's keys: χ of each returned path is integrated
//! directly against the ring's centre line, and the figure eight's two lobes are counted by
//! hand.

use chi_core::prelude::{Chain, ChiOptions, Point, Singularity, chi};
use chi_plan::planner::Planner;
use chi_plan::scene;

/// A square ring of side 8 at height 8, as tube points (closed up by repeating the first).
const RING: &str = "[[4,4,8],[12,4,8],[12,12,8],[4,12,8],[4,4,8]]";

fn scene_text(points: &str, closed: bool, skeleton: &str) -> String {
    format!(
        r#"{{"workspace": {{"min": [0,0,0], "max": [16,16,16]}}, "grid": {{"cells": [16,16,16]}},
        "obstacles": [{{"type": "tube", "points": {points}, "radius": 0.9, "closed": {closed}}}],
        "start": [1.5,1.5,1.5], "goal": [14.5,14.5,14.5], "skeleton": "{skeleton}", "query": {{"k": 5}}}}"#
    )
}

#[test]
fn a_ring_drawn_as_an_open_tube_still_separates_through_from_around() {
    let spec = scene::parse(&scene_text(RING, false, "auto")).unwrap();
    let mut p = Planner::<3>::new(&spec).unwrap();
    let out = p.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    assert_eq!(out.classes.len(), 5, "stop {}", out.stats.stop);
    // χ of each path against the ring's centre line: start and goal are common, so two
    // paths are in one class iff their χ differ by 0; five classes, five distinct χ.
    let ring: Vec<Point<3>> = [[4.0, 4.0], [12.0, 4.0], [12.0, 12.0], [4.0, 12.0]]
        .iter()
        .map(|p| Point::<3>::new(p[0], p[1], 8.0))
        .collect();
    let s = Singularity::closed_polyline(&ring).unwrap();
    let mut chis: Vec<f64> = out
        .classes
        .iter()
        .map(|c| {
            let pts: Vec<Point<3>> = c
                .path
                .iter()
                .map(|q| Point::<3>::from_column_slice(q))
                .collect();
            chi(
                &Chain::polyline(&pts, false).unwrap(),
                std::slice::from_ref(&s),
                &ChiOptions::default(),
            )
            .unwrap()[0]
                .value
        })
        .collect();
    chis.sort_by(f64::total_cmp);
    for w in chis.windows(2) {
        let d = w[1] - w[0];
        assert!(
            (d - d.round()).abs() < 1e-9 && d.round() >= 1.0,
            "χ {chis:?}"
        );
    }
}

#[test]
fn primitive_skeletons_name_the_open_ring() {
    let spec = scene::parse(&scene_text(RING, false, "primitive")).unwrap();
    let e = Planner::<3>::new(&spec).err().expect("refused").to_string();
    assert!(
        e.starts_with("obstacles: obstacle 0: its blocked cells make 1 hole(s) in the free space but its primitive skeleton has 0"),
        "{e}"
    );
    // Marked closed, the same ring's primitive skeleton is complete.
    let spec = scene::parse(&scene_text(RING, true, "primitive")).unwrap();
    assert!(Planner::<3>::new(&spec).is_ok());
}

#[test]
fn a_figure_eight_tube_has_two_loops() {
    // A closed polyline through (8, 8, 8) twice: the right lobe counter-clockwise, the left
    // one clockwise, crossing itself at the centre. Its free space has two independent
    // loops, one through each lobe.
    let eight = "[[8,8,8],[13,4,8],[13,12,8],[8,8,8],[3,4,8],[3,12,8]]";
    let spec = scene::parse(&scene_text(eight, true, "auto")).unwrap();
    let p = Planner::<3>::new(&spec).unwrap();
    assert_eq!(p.singularities().len(), 2);
    let spec = scene::parse(&scene_text(eight, true, "primitive")).unwrap();
    let e = Planner::<3>::new(&spec).err().expect("refused").to_string();
    assert!(
        e.contains("obstacle 0: its blocked cells make 2 hole(s)") && e.contains("has 1"),
        "{e}"
    );
}
