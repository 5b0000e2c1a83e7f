//! `chi-plan bench --quick` as a user runs it: one table, every row filled, the answers it
//! times agreeing with the planner's own (the A* path and k = 1 find the same optimum).

use std::process::Command;

#[test]
fn quick_bench_prints_one_filled_table() {
    let out = Command::new(env!("CARGO_BIN_EXE_chi-plan"))
        .args(["--quiet", "bench", "--quick"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty(), "--quiet prints nothing on stderr");
    let table = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<&str> = table.lines().filter(|l| l.starts_with("| ")).collect();
    // Header plus 18 measurements, each "| what | figure |" with a figure.
    assert_eq!(rows.len(), 19, "{table}");
    for r in &rows {
        let cells: Vec<&str> = r.split(" | ").collect();
        assert!(
            cells.len() >= 2 && !cells[1].trim_end_matches(" |").is_empty(),
            "{r}"
        );
    }
    // pathfinding's A* and our k = 1 report the same optimal cost.
    let cost = |row: &str| -> f64 {
        let at = row.find("cost ").unwrap() + 5;
        row[at..]
            .split([',', ' ', '|'])
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let astar = rows
        .iter()
        .find(|r| r.contains("pathfinding::astar"))
        .unwrap();
    let k1 = rows
        .iter()
        .find(|r| r.contains("k = 1 (our enumerator"))
        .unwrap();
    assert!((cost(astar) - cost(k1)).abs() < 1e-9, "{astar} / {k1}");
    assert!(table.contains("pathfinding::yen"));
    assert!(table.contains("rotating loop"));
}

/// A map row's problem without a path, or with fewer classes than the row asks, reads as
/// such: `bench --scenario` printed "cost NaN" for a goal walled off from the start (a
/// 35 % random map's corner-to-corner problem) and "10th cost" for the last of fewer.
#[test]
fn map_rows_say_no_path_and_how_many_classes() {
    let dir = std::env::temp_dir().join(format!("chi-bench-rows-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Two rooms split by a full wall (column 5): no path from the left one to the right.
    crate::common::write_movingai(
        &dir,
        "split",
        6,
        |_| ".....@.....".into(),
        &[(1, 1, 9, 4, "0")],
    );
    // One room and no hole: one class only.
    crate::common::write_movingai(
        &dir,
        "open",
        6,
        |_| "...........".into(),
        &[(1, 1, 9, 4, "9.24264069")],
    );
    let scen = |name: &str| dir.join(format!("{name}.map.scen")).display().to_string();
    let (split_scen, open_scen) = (scen("split"), scen("open"));
    let table = crate::common::chi_plan_ok(
        &dir,
        &[
            "--quiet",
            "bench",
            "--scenario",
            &split_scen,
            "--scenario",
            &open_scen,
        ],
    );
    assert!(!table.contains("NaN"), "{table}");
    let row = |name: &str| {
        table
            .lines()
            .find(|l| l.starts_with(&format!("| {name} ")))
            .unwrap_or_else(|| panic!("no row for {name}: {table}"))
            .to_string()
    };
    let split = row("split");
    // A*'s column, k = 1's and k = 10's.
    assert_eq!(split.matches("no path").count(), 3, "{split}");
    assert!(split.contains("no path (exhausted)"), "{split}");
    let open = row("open");
    // 8 + (√2 − 1)·3 = 9.2426 by the octile formula: A*, k = 1 and k = 10's one class.
    assert_eq!(open.matches("cost 9.2426").count(), 3, "{open}");
    assert!(
        open.contains("1 of 10 classes (exhausted), last cost 9.2426"),
        "{open}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
