//! Two faults of 2-D maps just beyond the exact heuristic's 4 Mi cells (2 100 × 2 050 here),
//! where `auto` took the octile distance:
//!
//! * on a map of many holes (a 2 % random map: tens of thousands of one-cell holes) k = 1
//!   found no path at all: the octile distance leaves the search thousands of classes of
//!   nearly equal f to widen over (10 M expansions, 3.5 M class keys, 44 s). Now `auto`
//!   takes the lazy exact search there (paged beyond 4 Mi cells), and k = 1 is the optimum
//!   by `pathfinding`'s A* within a few thousand expansions;
//! * on a map of few holes with the goal walled in, the search flooded the start's whole
//!   component in every class until `max_expansions` (10 M, 40 s, 1.1 GB) and said
//!   `max_expansions`, not that no path exists. Now it asks whether the goal can be reached
//!   at all after 2¹⁶ expansions and stops `exhausted` with no class;
//! * on a map of rooms with few holes (56 pillars, under the 1 000 components from which
//!   `auto` took the lazy search there) k = 1 found no path either: the octile distance
//!   misses the detours through the doors by hundreds of cells, and the search widened over
//!   the classes of every room it could reach (10 M expansions, 21 s). Now `auto` takes the
//!   lazy search on every 2-D lattice beyond 4 Mi cells, and k = 1 is A*'s cost;
//! * the same in 3-D, a one-storey building of 800 × 800 × 7 voxels (113 holes): no path in
//!   10 M expansions (57 s). Warframe maps keep the octile distance below 1 000 holes (it
//!   is faster there), so the search itself now leaves it for exact values once it has met
//!   8 class keys without a goal state (looked at after 2¹⁶ expansions, then at twice as
//!   many), and k = 1 and k = 3 equal the lazy search's from the start.

use std::fmt::Write as _;

use chi_plan::scene::{self, HeuristicSpec};
use chi_plan::session::AnyPlanner;

const W: usize = 2100;
const H: usize = 2050;

/// A planner on the map `blocked` (row-major, `true` blocked), written as a MovingAI file.
fn planner(name: &str, blocked: &[bool]) -> AnyPlanner {
    let dir = std::env::temp_dir().join(format!("chi-big-map-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(format!("{name}.map"));
    let mut text = format!("type octile\nheight {H}\nwidth {W}\nmap\n");
    for row in blocked.chunks(W) {
        text.extend(row.iter().map(|&b| if b { '@' } else { '.' }));
        text.push('\n');
    }
    std::fs::write(&file, text).unwrap();
    let spec = scene::parse(
        &serde_json::json!({"map": {"file": file}, "start": [1.5, 1.5], "goal": [1.5, 1.5]})
            .to_string(),
    )
    .unwrap();
    let planner = AnyPlanner::new(&spec).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    planner
}

/// The shortest cost by `pathfinding::astar` (8-connected, no corner cutting, costs 1 and
/// √2 in nanometres of a cell, the octile distance rounded down as its heuristic).
fn astar(blocked: &[bool], s: (usize, usize), g: (usize, usize)) -> Option<f64> {
    const UNIT: f64 = 1e9;
    let free = |x: usize, y: usize| x < W && y < H && !blocked[y * W + x];
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "costs in nanometres of a cell, far below 2⁶⁴"
    )]
    let nm = |c: f64| (c * UNIT) as u64;
    let diagonal = nm(std::f64::consts::SQRT_2).saturating_add(1);
    let successors = |&(x, y): &(usize, usize)| {
        let mut out = Vec::new();
        for (dx, dy) in (-1isize..=1).flat_map(|dx| (-1isize..=1).map(move |dy| (dx, dy))) {
            let (Some(nx), Some(ny)) = (x.checked_add_signed(dx), y.checked_add_signed(dy)) else {
                continue;
            };
            let diag = dx != 0 && dy != 0;
            if (dx, dy) == (0, 0) || !free(nx, ny) || (diag && !(free(nx, y) && free(x, ny))) {
                continue;
            }
            out.push(((nx, ny), if diag { diagonal } else { nm(1.0) }));
        }
        out
    };
    let octile = |&(x, y): &(usize, usize)| {
        let (dx, dy) = (x.abs_diff(g.0) as f64, y.abs_diff(g.1) as f64);
        nm(dx.max(dy) + (std::f64::consts::SQRT_2 - 1.0) * dx.min(dy))
    };
    let (_, c) = pathfinding::prelude::astar(&s, successors, octile, |&n| n == g)?;
    Some(c as f64 / UNIT)
}

/// Asserts that k = 1 from `s` to `g` within `max_expansions` is `pathfinding::astar`'s cost
/// on `blocked`.
fn k1_is_astars(
    planner: &mut AnyPlanner,
    blocked: &[bool],
    (s, g): ((usize, usize), (usize, usize)),
    max_expansions: usize,
) {
    let query = scene::QuerySpec {
        k: Some(1),
        max_expansions: Some(max_expansions),
        ..scene::QuerySpec::default()
    };
    let at = |(x, y): (usize, usize)| vec![x as f64 + 0.5, y as f64 + 0.5];
    let out = planner.plan(&at(s), &at(g), &query).unwrap();
    assert_eq!(out.stats.stop, "found_k", "{:?}", out.stats);
    // The reference's diagonal is rounded up by at most 1 nm: 3 000 moves, 3e-6 in all.
    let want = astar(blocked, s, g).unwrap();
    let got = out.classes[0].cost;
    assert!(
        (got - want).abs() <= 1e-8 * want,
        "{got} against A*'s {want}"
    );
}

#[test]
fn many_holes_just_beyond_the_exact_table_still_plan_optimally() {
    let mut blocked = crate::common::random_blocked(W * H, 7, 50);
    let (s, g) = ((1, 1), (W - 3, H - 3));
    for (x, y) in [s, g] {
        blocked[y * W + x] = false;
    }
    let mut planner = planner("random", &blocked);
    assert!(
        planner.components() > 10_000,
        "{} holes",
        planner.components()
    );
    k1_is_astars(&mut planner, &blocked, (s, g), 200_000);
}

#[test]
fn a_walled_in_goal_on_a_big_map_is_exhausted_early() {
    // Open ground and one ring of blocked cells (a hole) around the goal.
    let mut blocked = vec![false; W * H];
    let (gx, gy) = (W - 60, H - 60);
    for y in gy - 3..=gy + 3 {
        for x in gx - 3..=gx + 3 {
            blocked[y * W + x] = x.abs_diff(gx) == 3 || y.abs_diff(gy) == 3;
        }
    }
    let mut planner = planner("walled", &blocked);
    assert_eq!(planner.components(), 1);
    let query = scene::QuerySpec {
        k: Some(10),
        ..scene::QuerySpec::default()
    };
    let centre = |x: usize, y: usize| vec![x as f64 + 0.5, y as f64 + 0.5];
    let out = planner
        .plan(&centre(1, 1), &centre(gx, gy), &query)
        .unwrap();
    assert_eq!(out.stats.stop, "exhausted", "{:?}", out.stats);
    assert!(out.classes.is_empty());
    assert!(out.stats.expansions <= 1 << 16, "{:?}", out.stats);
}

#[test]
fn rooms_of_few_holes_just_beyond_the_exact_table_still_plan_optimally() {
    // Walls every 300 columns and 250 rows with a 3-cell door in every stretch between two
    // junctions, and a 3 × 3 pillar in every room (the only holes: the walls meet the
    // border).
    let door = |i: usize, j: usize| (i * 7919 + j * 104_729) % 200 + 25;
    let mut blocked = vec![false; W * H];
    for y in 0..H {
        for x in 0..W {
            let mut b = false;
            if x % 300 == 150 {
                let d = door(x / 300, (y + 125) / 250);
                b = !(d..d + 3).contains(&((y + 125) % 250));
            }
            if y % 250 == 125 {
                let d = door((x + 150) / 300, y / 250 + 17) + 25;
                b = b || x % 300 == 150 || !(d..d + 3).contains(&((x + 150) % 300));
            }
            b = b || ((40..43).contains(&(x % 300)) && (60..63).contains(&(y % 250)));
            blocked[y * W + x] = b;
        }
    }
    let mut planner = planner("rooms", &blocked);
    let holes = planner.components();
    assert!((50..1000).contains(&holes), "{holes} holes");
    let (s, g) = ((W - 3, 1), (1, H - 3));
    k1_is_astars(&mut planner, &blocked, (s, g), 2_000_000);
}

#[test]
fn a_one_storey_building_beyond_the_exact_table_leaves_the_octile_distance() {
    // Walls every 100 voxels in x and y, floor to ceiling, with a 3-voxel door in every
    // stretch between two junctions, and a 3 × 3 pillar in every room.
    let (w, h, z) = (800usize, 800usize, 7usize);
    let door = |i: usize, j: usize| (i * 7919 + j * 104_729) % 60 + 10;
    let mut text = format!("voxel {w} {h} {z}\n");
    for y in 0..h {
        for x in 0..w {
            let mut b = x % 100 == 0 && x > 0 && {
                let d = door(x / 100, y / 100);
                !(d..d + 3).contains(&(y % 100))
            };
            if y % 100 == 0 && y > 0 {
                let d = door(x / 100, y / 100 + 17);
                b = b || (x % 100 == 0 && x > 0) || !(d..d + 3).contains(&(x % 100));
            }
            b = b || ((20..23).contains(&(x % 100)) && (30..33).contains(&(y % 100)));
            if b {
                for k in 0..z {
                    writeln!(text, "{x} {y} {k}").unwrap();
                }
            }
        }
    }
    let dir = std::env::temp_dir().join(format!("chi-big-map-{}-storey", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("storey.3dmap");
    std::fs::write(&file, text).unwrap();
    let spec = scene::parse(
        &serde_json::json!({"map": {"file": file}, "start": [1.5, 1.5, 1.5], "goal": [1.5, 1.5, 1.5]})
            .to_string(),
    )
    .unwrap();
    let mut planner = AnyPlanner::new(&spec).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let holes = planner.components();
    assert!((50..1000).contains(&holes), "{holes} holes");
    let (s, g) = (vec![1.5, 1.5, 1.5], vec![797.5, 797.5, 5.5]);
    let query = |k, heuristic| scene::QuerySpec {
        k: Some(k),
        heuristic: Some(heuristic),
        max_expansions: Some(1_000_000),
        ..scene::QuerySpec::default()
    };
    for k in [1, 3] {
        let auto = planner
            .plan(&s, &g, &query(k, HeuristicSpec::Auto))
            .unwrap();
        let lazy = planner
            .plan(&s, &g, &query(k, HeuristicSpec::Lazy))
            .unwrap();
        assert_eq!(auto.stats.stop, "found_k", "{:?}", auto.stats);
        assert_eq!(auto.classes.len(), lazy.classes.len());
        crate::common::assert_same_costs(&auto.classes, &lazy.classes);
    }
}
