//! A 2-D map with thousands of holes (a 256² random map, 10 % blocked): the planner's k
//! cheapest classes against an independent enumeration written here — A* over (cell,
//! signature) states, whose signature counts signed crossings of rays going *up* from one
//! blocked cell of each hole (the planner's rays share another direction and are its own
//! code) — and its memory against what one dense row per class key would take.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

use chi_plan::scene;
use chi_plan::session::AnyPlanner;
use ordered_float::OrderedFloat;

const W: usize = 256;
const H: usize = 256;
const K: usize = 10;
const START: (usize, usize) = (3, 4);
const GOAL: (usize, usize) = (250, 247);

/// The map: a fixed pseudo-random 10 % of cells blocked (an LCG), start and goal free.
fn blocked() -> Vec<bool> {
    let mut b = crate::common::random_blocked(W * H, 0x2026_1215, 10);
    for (cx, cy) in [START, GOAL] {
        b[cy * W + cx] = false;
    }
    b
}

/// The cell (x + dx, y + dy), if it is on the map.
fn step(x: usize, y: usize, dx: isize, dy: isize) -> Option<(usize, usize)> {
    let (nx, ny) = (x.checked_add_signed(dx)?, y.checked_add_signed(dy)?);
    (nx < W && ny < H).then_some((nx, ny))
}

/// The moves: 8-connected, a diagonal only if both cells beside it are free; costs 1, √2.
fn moves(b: &[bool], x: usize, y: usize) -> Vec<(usize, usize, f64)> {
    let free = |dx: isize, dy: isize| step(x, y, dx, dy).filter(|&(nx, ny)| !b[ny * W + nx]);
    let mut out = Vec::new();
    for dy in -1..=1 {
        for dx in -1..=1 {
            let Some((nx, ny)) = free(dx, dy) else {
                continue;
            };
            if (dx, dy) == (0, 0)
                || (dx != 0 && dy != 0 && (free(dx, 0).is_none() || free(0, dy).is_none()))
            {
                continue;
            }
            let cost = if dx != 0 && dy != 0 { 2f64.sqrt() } else { 1.0 };
            out.push((nx, ny, cost));
        }
    }
    out
}

/// The holes whose upward ray the move from cell a to cell b crosses, with the sign (+1
/// left to right). The ray of the hole at cell (c, r) is the half-line x = c + ¾, y > r + ½;
/// moves join cell centres (x + ½, y + ½), so they cross x = c + ¾ at quarter points, never
/// at a ray's foot.
fn crossed(
    by_column: &[Vec<(usize, u32)>],
    a: (usize, usize),
    b: (usize, usize),
) -> (Vec<u32>, i32) {
    if a.0 == b.0 {
        return (Vec::new(), 0);
    }
    let c = a.0.min(b.0);
    let (ax, ay) = (a.0 as f64 + 0.5, a.1 as f64 + 0.5);
    let (bx, by) = (b.0 as f64 + 0.5, b.1 as f64 + 0.5);
    let x = c as f64 + 0.75;
    let y = ay + (by - ay) * (x - ax) / (bx - ax);
    let holes = by_column[c]
        .iter()
        .filter(|&&(r, _)| y > r as f64 + 0.5)
        .map(|&(_, h)| h)
        .collect();
    (holes, if b.0 > a.0 { 1 } else { -1 })
}

/// A signature: (hole, signed crossings), non-zero entries by hole.
type Signature = Vec<(u32, i32)>;

fn add(sig: &Signature, holes: &[u32], sign: i32) -> Signature {
    let mut m: std::collections::BTreeMap<u32, i32> = sig.iter().copied().collect();
    for &h in holes {
        *m.entry(h).or_default() += sign;
    }
    m.into_iter().filter(|&(_, n)| n != 0).collect()
}

/// The exact cost to the goal of every cell (Dijkstra from the goal; the moves are
/// symmetric), ∞ where it cannot be reached.
fn cost_to_goal(b: &[bool]) -> Vec<f64> {
    let mut d = vec![f64::INFINITY; W * H];
    let g = GOAL.1 * W + GOAL.0;
    d[g] = 0.0;
    let mut heap = BinaryHeap::from([Reverse((OrderedFloat(0.0), g))]);
    while let Some(Reverse((OrderedFloat(c), i))) = heap.pop() {
        if c > d[i] {
            continue;
        }
        for (nx, ny, cost) in moves(b, i % W, i / W) {
            let j = ny * W + nx;
            if c + cost < d[j] {
                d[j] = c + cost;
                heap.push(Reverse((OrderedFloat(d[j]), j)));
            }
        }
    }
    d
}

/// The k cheapest classes by A* over (cell, signature) with the exact cost to the goal as
/// heuristic (so only states on near-cheapest paths are expanded): (cost, signature).
fn independent(b: &[bool], by_column: &[Vec<(usize, u32)>], k: usize) -> Vec<(f64, Signature)> {
    let to_goal = cost_to_goal(b);
    let h = |x: usize, y: usize| to_goal[y * W + x];
    let mut sigs: Vec<Signature> = vec![Vec::new()];
    let mut ids: HashMap<Signature, u32> = HashMap::from([(Vec::new(), 0)]);
    let mut best: HashMap<(usize, u32), f64> = HashMap::new();
    let mut heap = BinaryHeap::new();
    let s = START.1 * W + START.0;
    best.insert((s, 0), 0.0);
    heap.push(Reverse((
        OrderedFloat(h(START.0, START.1)),
        OrderedFloat(0.0),
        s,
        0u32,
    )));
    let mut found = Vec::new();
    while let Some(Reverse((_, OrderedFloat(g), cell, sig))) = heap.pop() {
        if best.get(&(cell, sig)).is_some_and(|&b| b < g) {
            continue;
        }
        let (x, y) = (cell % W, cell / W);
        if (x, y) == GOAL {
            found.push((g, sigs[sig as usize].clone()));
            if found.len() == k {
                return found;
            }
            continue;
        }
        for (nx, ny, cost) in moves(b, x, y) {
            let (holes, sign) = crossed(by_column, (x, y), (nx, ny));
            let nsig = if holes.is_empty() {
                sig
            } else {
                let s = add(&sigs[sig as usize], &holes, sign);
                *ids.entry(s.clone()).or_insert_with(|| {
                    sigs.push(s);
                    u32::try_from(sigs.len() - 1).unwrap()
                })
            };
            let ng = g + cost;
            let j = ny * W + nx;
            if !to_goal[j].is_finite() {
                continue;
            }
            if best.get(&(j, nsig)).is_none_or(|&b| ng < b - 1e-12) {
                best.insert((j, nsig), ng);
                heap.push(Reverse((
                    OrderedFloat(ng + h(nx, ny)),
                    OrderedFloat(ng),
                    j,
                    nsig,
                )));
            }
        }
    }
    found
}

/// The cell whose centre is at coordinate `x` (a path point).
#[expect(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "path points are cell centres inside the map"
)]
fn cell_of(x: f64) -> usize {
    x.floor() as usize
}

/// The scene of map `b` from START to GOAL with `query`.
fn scene_text(b: &[bool], query: &serde_json::Value) -> String {
    crate::common::occupancy_scene((W, H), b, START, GOAL, query)
}

#[test]
fn k_classes_on_thousands_of_holes_match_an_independent_enumeration_in_little_memory() {
    let b = blocked();
    // One cell of each blocked component (column, row).
    let reps: Vec<(usize, usize)> = crate::common::blocked_components((W, H), &b)
        .iter()
        .map(|c| c.first)
        .collect();
    let mut by_column: Vec<Vec<(usize, u32)>> = vec![Vec::new(); W];
    for (h, &(c, r)) in reps.iter().enumerate() {
        by_column[c].push((r, u32::try_from(h).unwrap()));
    }
    let text = scene_text(&b, &serde_json::json!({"k": K}));
    let spec = scene::parse(&text).unwrap();
    let mut planner = AnyPlanner::new(&spec).unwrap();
    assert!(
        planner.components() > 2000,
        "{} holes",
        planner.components()
    );
    let out = planner.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    let want = independent(&b, &by_column, K);
    assert_eq!(out.classes.len(), K);
    assert_eq!(want.len(), K);
    for (i, (c, (cost, _))) in out.classes.iter().zip(&want).enumerate() {
        assert!(
            (c.cost - cost).abs() < 1e-9,
            "class {i}: {} against {cost}",
            c.cost
        );
    }
    // Each planner path's own signature, by the rays here: pairwise distinct, and one of the
    // independent classes (below the k-th cost, where ties cannot swap classes in or out).
    let kth = want[K - 1].0;
    let mut seen = Vec::new();
    for c in &out.classes {
        let cells: Vec<(usize, usize)> = c
            .path
            .iter()
            .map(|p| (cell_of(p[0]), cell_of(p[1])))
            .collect();
        let mut sig = Vec::new();
        for w in cells.windows(2) {
            let (holes, sign) = crossed(&by_column, w[0], w[1]);
            sig = add(&sig, &holes, sign);
        }
        assert!(!seen.contains(&sig), "two returned paths are in one class");
        if c.cost < kth - 1e-9 {
            assert!(
                want.iter().any(|(_, s)| *s == sig),
                "cost {}: not an independent class",
                c.cost
            );
        }
        seen.push(sig);
    }
    // Memory: one dense row per class key would take 12 bytes a vertex per key.
    let dense = out.stats.keys * out.stats.vertices * 12;
    assert!(
        out.stats.bytes * 100 < dense && out.stats.bytes < 64 << 20,
        "{} bytes for {} states and {} keys (dense rows: {dense})",
        out.stats.bytes,
        out.stats.states,
        out.stats.keys
    );
}

/// The bytes a stored search state costs do not grow with the number of holes. Class keys
/// used to be stored as their non-zero entries (a path's key on this map has hundreds: every
/// hole whose ray it crossed), so a wide search held about 4 kB per state, and the memo of
/// every (key, edge delta) transition another 40 B. Here a deliberately wide search (the
/// plain octile heuristic, which does not see the walls, and 40 000 expansions) meets tens of
/// thousands of keys on a map with thousands of holes; everything it holds — state records,
/// the state index, open list, keys and transition tables — stays under 64 bytes per state.
#[test]
fn wide_search_on_thousands_of_holes_stays_under_64_bytes_per_state() {
    let b = blocked();
    let query = serde_json::json!({"k": 1000, "heuristic": "octile", "max_expansions": 400_000,
                                   "state_storage": "sparse"});
    let text = scene_text(&b, &query);
    let spec = scene::parse(&text).unwrap();
    let mut planner = AnyPlanner::new(&spec).unwrap();
    let out = planner.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    let s = &out.stats;
    assert!(
        s.keys > 20_000 && planner.components() > 2000,
        "{} keys, {} holes: not the wide search this test is about",
        s.keys,
        planner.components()
    );
    let per_state = s.bytes as f64 / s.states as f64;
    assert!(
        per_state <= 64.0,
        "{per_state:.1} bytes per state ({} bytes, {} states, {} keys)",
        s.bytes,
        s.states,
        s.keys
    );
}

/// A narrow search on thousands of holes, where nearly every state has a class key of its
/// own: the states themselves (record, table slot, open-list entry) take at most 64 bytes
/// each, and the keys a bounded number each (fingerprint, origin and table slot, 28 bytes;
/// their share of the transition caches, at most 24 for the direct-mapped cache and 128 for
/// the flat table of the first 1 024 keys; the cache's first 256 entries), whatever the
/// number of holes. Keys used to hold copies of the deltas they were reached by (on this map
/// an edge crosses tens of holes' rays), which made the key space grow with the holes a path
/// passes: on the 512² random map a k = 1 search held 356 bytes a state, most of them those
/// copies.
#[test]
fn narrow_search_on_thousands_of_holes_takes_bounded_bytes_per_state_and_key() {
    let b = blocked();
    let text = scene_text(&b, &serde_json::json!({"k": 3}));
    let spec = scene::parse(&text).unwrap();
    let mut planner = AnyPlanner::new(&spec).unwrap();
    let out = planner.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    let s = &out.stats;
    assert!(
        s.keys * 4 > s.states && planner.components() > 2000,
        "{} keys for {} states, {} holes: not the search this test is about",
        s.keys,
        s.states,
        planner.components()
    );
    let own = s.bytes - s.key_bytes - s.class_bytes;
    assert!(own <= 64 * s.states, "{own} bytes for {} states", s.states);
    let per_key_bound = 28 + 24 + 128;
    assert!(
        s.key_bytes <= per_key_bound * s.keys + 256 * 12,
        "{} bytes for {} keys",
        s.key_bytes,
        s.keys
    );
}
