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
