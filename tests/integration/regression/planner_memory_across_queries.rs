//! Regression: a planner kept Φ (one value per singularity component) at every start and
//! goal cell it was ever asked about. On the shipped 512² random map (16 694 holes: 133 kB a
//! cell) `chi-plan scenarios` grew to 866 MB peak RSS over the file's 1 690 problems, and a
//! robot replanning from a moving start would grow without bound. The cache now keeps the
//! most recently used cells within 16 MiB: after 150 queries between distinct cells, what the
//! planner holds between queries stays within that plus the search's storage and heuristic
//! (about 3 MB), while 300 cached cells would be 40 MB. Every answer still equals the published optimum.

use std::path::Path;

use chi_plan::scene::{self, QuerySpec};
use chi_plan::session::AnyPlanner;

#[test]
fn many_queries_on_a_map_with_thousands_of_holes_hold_bounded_memory() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/maps/movingai");
    let scen = std::fs::read_to_string(dir.join("random512-10-1.map.scen")).unwrap();
    // (start, goal, optimum) of the file's problems: columns sx sy gx gy optimal.
    let problems: Vec<([f64; 2], [f64; 2], f64)> = scen
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<f64> = l.split('\t').skip(4).map(|x| x.parse().unwrap()).collect();
            ([f[0] + 0.5, f[1] + 0.5], [f[2] + 0.5, f[3] + 0.5], f[4])
        })
        .collect();
    let text = format!(
        r#"{{"map": {{"file": {:?}}}, "start": [1.5, 1.5], "goal": [2.5, 2.5]}}"#,
        dir.join("random512-10-1.map").to_string_lossy()
    );
    let mut planner = AnyPlanner::new(&scene::parse(&text).unwrap()).unwrap();
    let m = planner.components();
    assert!(m > 10_000, "{m} components");
    let query = QuerySpec {
        k: Some(1),
        ..QuerySpec::default()
    };
    // Short problems first (the file is sorted by length): 150 queries between distinct
    // cells.
    let mut most = 0;
    for (start, goal, optimal) in problems.iter().take(150) {
        let out = planner.plan(start, goal, &query).unwrap();
        let cost = out.classes[0].cost;
        assert!(
            (cost - optimal).abs() <= 1e-5 * optimal.max(1.0),
            "{cost} against {optimal}"
        );
        let held = planner.held_bytes();
        most = most.max(held.potentials);
    }
    let cached_all = 300 * m * 8;
    assert!(
        most <= 16 << 20,
        "Φ at {most} bytes of cells between queries (every cell cached: {cached_all})"
    );
}
