//! Regression: on a map whose obstacles leave no hole (every wall joined to the border in
//! 2-D, solid blocks in 3-D) there are no class keys and exactly one class, yet asking for
//! k = 10 went on searching for nine more: it expanded every free cell before stopping
//! `exhausted` (a 200 × 200 × 120 Warframe-style map of 3 000 solid blocks took 8 s and
//! 4.8 M expansions per problem; k = 1 took 0.4 ms). With no keys the search now stops at
//! the first goal state, as k = 1 does, and says there is one class.

use chi_plan::planner::Planner;
use chi_plan::scene;

/// The classes, stop, reason and expansions of `k` classes across a 64 × 64 comb: walls
/// from the top border down to row 50 every 8 columns, so the free space is one simply
/// connected region.
fn comb(k: usize) -> (usize, String, String, usize) {
    let dir = std::env::temp_dir().join(format!("chi_comb_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let row = |y: usize| -> String {
        (0..64)
            .map(|x| if x % 8 == 4 && y <= 50 { '@' } else { '.' })
            .collect()
    };
    crate::common::write_movingai(&dir, "comb", 64, row, &[]);
    let text = format!(
        r#"{{"map": {{"file": {:?}}}, "start": [0.5, 0.5], "goal": [63.5, 0.5], "query": {{"k": {k}}}}}"#,
        dir.join("comb.map").to_string_lossy()
    );
    let spec = scene::parse(&text).unwrap();
    let mut p = Planner::<2>::new(&spec).unwrap();
    let out = p.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    assert!(out.stats.components.is_empty(), "the comb has no holes");
    (
        out.classes.len(),
        out.stats.stop.to_string(),
        out.stats.reason,
        out.stats.expansions,
    )
}

#[test]
fn a_hole_free_map_has_one_class_and_is_not_searched_for_more() {
    let (n1, stop1, _, one) = comb(1);
    let (n10, stop, reason, ten) = comb(10);
    assert_eq!((n1, n10), (1, 1));
    assert_eq!((stop1.as_str(), stop.as_str()), ("found_k", "exhausted"));
    assert!(reason.starts_with("there is one class"), "{reason}");
    // The path winds down and up past 7 walls: 3 000-odd free cells, of which an exact
    // heuristic expands the path's. Asking for more classes must not expand more.
    assert_eq!(ten, one);
}
