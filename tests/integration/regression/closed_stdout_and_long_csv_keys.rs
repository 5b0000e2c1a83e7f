//! Two faults of `chi-plan plan` output on a map with many holes, found by piping a random
//! map's CSV into `head`:
//!
//! * a reader that stops reading (`| head`) made the final print panic ("internal error:
//!   failed printing to stdout: Broken pipe"); now the command ends quietly with success;
//! * the CSV repeated the class key densely on every row — 16 694 entries on the 512²
//!   random map, 176 MB for k = 10 — where the table already showed non-zero entries; now
//!   keys of more than 8 components are written as their non-zero `component:count`
//!   entries, which must equal the JSON key's.

use std::io::Read;
use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_chi-plan");

/// A 2-D scene with `holes` single-cell obstacles in a row across a 200-cell corridor, the
/// path passing above some and below others.
fn scene(holes: usize) -> String {
    let occupied: Vec<usize> = (0..holes).map(|i| 100 * 200 + 10 + 6 * i).collect();
    serde_json::json!({
        "workspace": {"min": [0, 0], "max": [200, 200]}, "grid": {"cells": [200, 200]},
        "obstacles": [{"type": "voxels", "origin": [0, 0], "voxel_size": 1, "dims": [200, 200],
                       "occupied": occupied}],
        "start": [2.5, 20.5], "goal": [197.5, 180.5], "query": {"k": 10}
    })
    .to_string()
}

#[test]
fn a_reader_closing_early_ends_the_command_quietly() {
    let dir = std::env::temp_dir().join(format!("chi-closed-stdout-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("scene.json");
    std::fs::write(&file, scene(20)).unwrap();
    // CSV is printed from a string, JSON and poses written as they are serialised: all end
    // quietly.
    for format in ["csv", "json", "poses"] {
        let mut child = Command::new(BIN)
            .args([
                "plan",
                file.to_str().unwrap(),
                "--format",
                format,
                "--quiet",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Read the header line's worth, then close the pipe: the rest (hundreds of kB) has
        // nowhere to go.
        let mut first = [0u8; 16];
        child.stdout.take().unwrap().read_exact(&mut first).unwrap();
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{format}: {:?}: {err}", out.status);
        assert!(!err.contains("internal error"), "{format}: {err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn csv_keys_of_many_components_are_their_non_zero_entries() {
    let spec = chi_plan::scene::parse(&scene(20)).unwrap();
    let mut planner = chi_plan::session::AnyPlanner::new(&spec).unwrap();
    let out = planner.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    assert!(out.classes[0].class.len() > 8);
    let csv = chi_plan::output::csv(&out, &["x", "y"]);
    let mut rows = csv.lines();
    assert_eq!(rows.next(), Some("rank,cost,class,step,x,y"));
    let mut seen = 0;
    for row in rows {
        let cols: Vec<&str> = row.split(',').collect();
        let rank: usize = cols[0].parse().unwrap();
        let key = &out.classes[rank - 1].class;
        let want: Vec<String> = key
            .iter()
            .enumerate()
            .filter(|&(_, &n)| n != 0)
            .map(|(c, n)| format!("{c}:{n}"))
            .collect();
        assert_eq!(cols[2], want.join(";"), "row {row}");
        seen += 1;
    }
    let points: usize = out.classes.iter().map(|c| c.path.len()).sum();
    assert_eq!(seen, points);
    // Some class passes holes on both sides (non-zero entries of both signs, or zero ones).
    assert!(out.classes.iter().any(|c| c.class.iter().any(|&n| n != 0)));
}
