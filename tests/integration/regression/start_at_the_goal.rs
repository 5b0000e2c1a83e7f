//! Regression: planning from a cell to itself printed the first class's length as "-0.000"
//! in `--format table`: the length summed its (no) moves with `f64`'s `Sum`, which starts
//! from −0.0. A user reading the table saw a negative length. The length is now summed from
//! +0.0; the stay-put class has length 0 and the loops around the map's pillar are as long
//! as they cost (a lattice path's cost is the Euclidean length of its moves).

use chi_plan::output::table;
use chi_plan::planner::Planner;
use chi_plan::scene;

#[test]
fn the_stay_put_class_has_length_zero_and_loops_their_cost() {
    // A 9 × 9 map with one blocked cell in the middle: one hole, so classes from a cell back
    // to itself are the loops winding round it.
    let rows: Vec<String> = (0..9)
        .map(|y| {
            (0..9)
                .map(|x| if (x, y) == (4, 4) { '@' } else { '.' })
                .collect()
        })
        .collect();
    let dir = std::env::temp_dir().join(format!("chi_start_at_goal_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("pillar.map");
    let map = format!("type octile\nheight 9\nwidth 9\nmap\n{}\n", rows.join("\n"));
    std::fs::write(&file, map).unwrap();
    let text = format!(
        r#"{{"map": {{"file": {:?}}}, "start": [1.5, 1.5], "goal": [1.5, 1.5], "query": {{"k": 3}}}}"#,
        file.to_string_lossy()
    );
    let spec = scene::parse(&text).unwrap();
    let mut p = Planner::<2>::new(&spec).unwrap();
    let out = p.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(out.classes.len(), 3);
    assert_eq!(out.classes[0].cost.to_bits(), 0.0f64.to_bits());
    assert_eq!(out.classes[0].path.len(), 1);
    let printed = table(&out, 2);
    let lengths: Vec<f64> = printed
        .lines()
        .skip(1)
        .take(3)
        .map(|l| {
            let cells: Vec<&str> = l.split_whitespace().collect();
            // rank, cost, class, chi, length, steps (class and chi hold no spaces here).
            cells[cells.len() - 2].parse().unwrap()
        })
        .collect();
    assert!(!printed.contains("-0.000"), "{printed}");
    assert_eq!(lengths[0].to_bits(), 0.0f64.to_bits(), "{printed}");
    for (c, l) in out.classes.iter().zip(&lengths).skip(1) {
        assert!(c.cost > 0.0);
        assert!(
            (l - c.cost).abs() < 1e-3,
            "length {l} against cost {}",
            c.cost
        );
    }
}
