//! Regression: `--max-seconds 1e300` was refused with "must be a number ≥ 0" (the value
//! does not fit a `Duration`), and a limit that fits a `Duration` but not the clock
//! (1e18 s) panicked when the enumerator added it to `Instant::now()`. A limit beyond what
//! the clock can represent now means no limit; negative and NaN limits are still refused.

use chi_plan::planner::Planner;
use chi_plan::scene;

fn plan(max_seconds: &str) -> Result<usize, String> {
    let text = format!(
        r#"{{"workspace": {{"min": [0, 0], "max": [10, 10]}}, "grid": {{"cells": [10, 10]}},
        "obstacles": [{{"type": "ball", "center": [5, 5], "radius": 1}}],
        "start": [1.5, 1.5], "goal": [8.5, 8.5], "query": {{"k": 3, "max_seconds": {max_seconds}}}}}"#
    );
    let spec = scene::parse(&text).map_err(|e| e.to_string())?;
    let mut p = Planner::<2>::new(&spec).map_err(|e| e.to_string())?;
    p.plan(&spec.start, &spec.goal, &spec.query)
        .map(|o| o.classes.len())
        .map_err(|e| e.to_string())
}

#[test]
fn a_time_limit_beyond_the_clock_means_no_limit() {
    for t in ["1e300", "1e18", "1.7976931348623157e308"] {
        assert_eq!(plan(t), Ok(3), "max_seconds {t}");
    }
    assert_eq!(plan("5"), Ok(3));
    let e = plan("-1").unwrap_err();
    assert_eq!(e, "query.max_seconds: must be a number ≥ 0");
}
