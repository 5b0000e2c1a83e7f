//! Regression: `max_bytes` counted a search's states, open list, keys and store, but not the
//! edge deltas the memo computed on the way. On a map with thousands of one-cell holes an
//! edge crosses many holes' rays, so the deltas weigh as much as the states: on the shipped
//! 512² random map (16 694 holes) the file's longest problem at k = 10 holds 1.6 MB of states
//! and 1.2 MB of new deltas (2.3 MB before they were stored in 8 bytes an entry), so a cap
//! between the two figures was passed while the search ran on to `found_k`. The memo's growth is now `stats.memo_bytes` and counts against
//! the cap: the capped search stops at `memory_cap` with its states and the memo's growth
//! within the cap, and what it returned is the uncapped search's cheapest classes. The
//! growth reported is checked against the planner's own `held_bytes`, which measures the
//! memo's allocated capacity (at most about twice what is in use: vectors and hash tables
//! grow by doubling).

use std::path::Path;

use chi_plan::scene::{self, QuerySpec};
use chi_plan::session::AnyPlanner;

fn planner() -> AnyPlanner {
    let map =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/maps/movingai/random512-10-1.map");
    let text = format!(
        r#"{{"map": {{"file": {:?}}}, "start": [1.5, 1.5], "goal": [2.5, 2.5]}}"#,
        map.to_string_lossy()
    );
    AnyPlanner::new(&scene::parse(&text).unwrap()).unwrap()
}

#[test]
fn edge_memo_growth_counts_against_max_bytes() {
    // The file's last (longest) problem: 98 0 → 480 511, optimum 677.431.
    let (start, goal) = ([98.5, 0.5], [480.5, 511.5]);
    let query = |max_bytes| QuerySpec {
        k: Some(10),
        max_bytes,
        ..QuerySpec::default()
    };
    let mut free = planner();
    let memo_before = free.held_bytes().edge_memo;
    let all = free.plan(&start, &goal, &query(None)).unwrap();
    let grown = free.held_bytes().edge_memo - memo_before;
    assert_eq!(all.classes.len(), 10);
    assert!(
        (all.classes[0].cost - 677.431).abs() <= 1e-5 * 677.431,
        "{}",
        all.classes[0].cost
    );
    // The premise: here the memo weighs about as much as the states (`bytes` less the
    // returned classes'), and the stats report its growth.
    let used = all.stats.memo_bytes;
    let states = all.stats.bytes - all.stats.class_bytes;
    assert!(
        2 * used > states,
        "memo grew {used} bytes beside {states} of states: not the map this test is about"
    );
    assert!(
        used <= grown && grown <= 2 * used + 4096,
        "{used} bytes in use against {grown} allocated"
    );

    // A cap the states alone stay under, and states and deltas together pass.
    let cap = all.stats.bytes + used / 2;
    let mut capped = planner();
    let memo_before = capped.held_bytes().edge_memo;
    let out = capped.plan(&start, &goal, &query(Some(cap))).unwrap();
    let grown = capped.held_bytes().edge_memo - memo_before;
    let used = out.stats.memo_bytes;
    assert_eq!(out.stats.stop, "memory_cap", "{}", out.stats.reason);
    assert!(
        out.stats.bytes + used <= cap,
        "{} bytes of search and {used} of memo over a cap of {cap}",
        out.stats.bytes
    );
    assert!(
        used <= grown && grown <= 2 * used + 4096,
        "{used} against {grown}"
    );
    assert!(out.classes.len() < 10);
    crate::common::assert_same_costs(&out.classes, &all.classes);
    for (c, d) in out.classes.iter().zip(&all.classes) {
        assert_eq!(c.class, d.class);
    }
}
