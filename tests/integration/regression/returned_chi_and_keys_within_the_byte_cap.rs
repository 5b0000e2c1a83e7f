//! Regression: `max_bytes` counted the returned classes at their paths' points only, not
//! their χ and class keys, which hold one entry per component each. On the shipped 512²
//! random map (16 541 components) that is 265 kB a class, a hundred times its path: with
//! `max_bytes` at 512 MiB and k = 1 000 000 the file's longest problem returned 10 583
//! classes — 2.8 GB of χ and keys — while `stats.bytes` said 523 MB (peak RSS 7.1 GB). Each
//! class now counts at its path, χ and key; this test sums them from the output itself.

use std::path::Path;

use chi_plan::scene::{self, QuerySpec};
use chi_plan::session::AnyPlanner;

#[test]
fn returned_chi_and_keys_count_against_max_bytes() {
    let map =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/maps/movingai/random512-10-1.map");
    let text = format!(
        r#"{{"map": {{"file": {:?}}}, "start": [1.5, 1.5], "goal": [2.5, 2.5]}}"#,
        map.to_string_lossy()
    );
    let mut planner = AnyPlanner::new(&scene::parse(&text).unwrap()).unwrap();
    let max_bytes = 8 << 20;
    let query = QuerySpec {
        k: Some(1000),
        max_bytes: Some(max_bytes),
        ..QuerySpec::default()
    };
    // The file's last (longest) problem: 98 0 → 480 511.
    let out = planner.plan(&[98.5, 0.5], &[480.5, 511.5], &query).unwrap();
    assert_eq!(out.stats.stop, "memory_cap");
    assert!(out.classes.len() > 5, "{} classes", out.classes.len());
    // What the classes returned hold, read off them: 8 bytes a χ entry, a key entry and a
    // path coordinate (the cap's own count is larger still: a point's vertex id and vector).
    let held: usize = out
        .classes
        .iter()
        .map(|c| 8 * (c.chi.len() + c.class.len() + c.path.iter().map(Vec::len).sum::<usize>()))
        .sum();
    assert!(
        held <= max_bytes,
        "{} classes hold {held} bytes, over max_bytes = {max_bytes}",
        out.classes.len()
    );
    assert!(out.stats.bytes + out.stats.memo_bytes <= max_bytes);
}
