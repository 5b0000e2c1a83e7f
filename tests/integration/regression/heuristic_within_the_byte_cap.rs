//! Regression: `max_bytes` did not count the heuristic. On lattices beyond 64 Ki cells the
//! `auto` heuristic is the lazy exact search, whose arrays take 12 bytes a cell (beyond
//! 4 Mi cells, 8 bytes a cell of the pages it reaches), besides its open list; a query
//! capped below that still ran to `found_k`, holding more than its cap (on a 400² map with
//! a 1.3 MB cap: 0.7 MB of states and classes beside 2.0 MB of heuristic). The heuristic's
//! bytes are now `stats.heuristic_bytes`, counted against the cap as the lazy search grows;
//! a query whose heuristic alone passes the cap stops at `memory_cap`, and `auto` takes the
//! octile distance (which holds nothing) where the lazy arrays would take over half of the
//! cap.

use chi_plan::planner::Planner;
use chi_plan::scene;

const N: usize = 400;

/// The outcome of a corner-to-corner query for 10 classes with `heuristic` under `max_bytes`
/// on a 400² map
/// of open ground with a pillar every 50 cells (49 holes).
fn capped(heuristic: &str, max_bytes: usize) -> chi_plan::output::PlanOut {
    let dir = std::env::temp_dir().join(format!("chi_heuristic_cap_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let row = |y: usize| -> String {
        (0..N)
            .map(|x| {
                if x % 50 == 25 && y % 50 == 25 {
                    '@'
                } else {
                    '.'
                }
            })
            .collect()
    };
    crate::common::write_movingai(&dir, "pillars", N, row, &[]);
    let text = format!(
        r#"{{"map": {{"file": {:?}}}, "start": [0.5, 0.5], "goal": [399.5, 399.5],
            "query": {{"k": 10, "heuristic": "{heuristic}", "max_bytes": {max_bytes}}}}}"#,
        dir.join("pillars.map").to_string_lossy()
    );
    let spec = scene::parse(&text).unwrap();
    let mut p = Planner::<2>::new(&spec).unwrap();
    p.plan(&spec.start, &spec.goal, &spec.query).unwrap()
}

#[test]
fn the_lazy_heuristic_counts_against_max_bytes() {
    // Uncapped: the lazy search's arrays over all 160 000 cells are held.
    let free = capped("auto", usize::MAX);
    assert_eq!(free.stats.stop, "found_k", "{:?}", free.stats);
    let cells = N * N;
    assert!(
        free.stats.heuristic_bytes >= 12 * cells,
        "{} heuristic bytes for {cells} cells",
        free.stats.heuristic_bytes
    );
    // Capped below the lazy heuristic alone: asked for, nothing fits; under `auto`, the
    // octile distance finds the classes within the cap.
    let half = free.stats.heuristic_bytes / 2;
    let lazy = capped("lazy", half);
    assert_eq!(lazy.stats.stop, "memory_cap", "{:?}", lazy.stats);
    let auto = capped("auto", half);
    assert_eq!(auto.stats.stop, "found_k", "{:?}", auto.stats);
    assert_eq!(auto.stats.heuristic_bytes, 0);
    // The k cheapest classes' costs do not depend on the heuristic (paths of equal cost may
    // sum their steps in another order: 1e-9 relative).
    assert_eq!(auto.classes.len(), free.classes.len());
    crate::common::assert_same_costs(&auto.classes, &free.classes);
    // Capped between: whatever is returned, everything counted stays within the cap.
    for cap in [
        free.stats.heuristic_bytes + 20_000,
        2 * free.stats.heuristic_bytes,
    ] {
        let out = capped("lazy", cap);
        let st = &out.stats;
        assert!(
            st.bytes + st.memo_bytes + st.heuristic_bytes <= cap,
            "cap {cap}: {st:?}"
        );
    }
}
