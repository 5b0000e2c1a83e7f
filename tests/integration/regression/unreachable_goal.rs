//! Regression: with the goal in a pocket cut off from the start (a MovingAI-style map whose
//! far corner is walled in), the answer was no class and the reason "no further classes
//! exist that the filters admit …", which reads as if a filter had refused the paths. With
//! no filter set, no class means the goal cannot be reached, and the reason now says so; with
//! a filter the old wording stays (the filter may be what refused them).

use chi_plan::planner::Planner;
use chi_plan::scene;

fn walled_goal(query: &str) -> (usize, String, String) {
    // A 10 × 10 map; the goal cell (8, 8) is boxed in by blocked cells (7..=9, 7..=9 less
    // itself), and a pillar in the middle makes a hole, so there would be classes to find.
    let blocked = |x: usize, y: usize| {
        ((7..10).contains(&x) && (7..10).contains(&y) && (x, y) != (8, 8)) || (x, y) == (4, 4)
    };
    let rows: Vec<Vec<char>> = (0..10)
        .map(|y| {
            (0..10)
                .map(|x| if blocked(x, y) { '@' } else { '.' })
                .collect()
        })
        .collect();
    let dir = std::env::temp_dir().join(format!("chi_unreachable_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("walled.map");
    let body: Vec<String> = rows.iter().map(|r| r.iter().collect()).collect();
    std::fs::write(
        &file,
        format!(
            "type octile\nheight 10\nwidth 10\nmap\n{}\n",
            body.join("\n")
        ),
    )
    .unwrap();
    let text = format!(
        r#"{{"map": {{"file": {:?}}}, "start": [0.5, 0.5], "goal": [8.5, 8.5], "query": {query}}}"#,
        file.to_string_lossy()
    );
    let spec = scene::parse(&text).unwrap();
    let mut p = Planner::<2>::new(&spec).unwrap();
    let out = p.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    (
        out.classes.len(),
        out.stats.stop.to_string(),
        out.stats.reason,
    )
}

#[test]
fn an_unreachable_goal_is_reported_as_such() {
    let (n, stop, reason) = walled_goal(r#"{"k": 3}"#);
    assert_eq!((n, stop.as_str()), (0, "exhausted"));
    assert!(reason.starts_with("the goal cannot be reached"), "{reason}");
    // A filter could be what refused every path: the reason then names the filters.
    let (n, _, reason) = walled_goal(r#"{"k": 3, "forbidden": [[0]]}"#);
    assert_eq!(n, 0);
    assert!(reason.contains("filters"), "{reason}");
}
