//! Bad map input on the command line: each case is one line on stderr naming the file (and
//! line where there is one), exit status 1, and no picture half-written.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_chi-plan");

/// A fresh folder per test (tests run in parallel in one process).
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("chi-map-errors-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `chi-plan` in `dir`; returns (exit status, stderr).
fn run(dir: &Path, args: &[&str]) -> (i32, String) {
    let out = Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// Plans on `file` (written with `text` unless empty) from (1.5, 1.5) to (2.5, 1.5) with a
/// picture asked for; checks the refusal holds every `expect`ed piece and drew nothing.
fn refused(dir: &Path, file: &str, text: &[u8], start: &str, expect: &[&str]) {
    if !text.is_empty() {
        std::fs::write(dir.join(file), text).unwrap();
    }
    let png = dir.join("picture.png");
    let (code, err) = run(
        dir,
        &[
            "plan",
            "--map",
            file,
            "--start",
            start,
            "--goal",
            "2.5,1.5",
            "--png",
            "picture.png",
        ],
    );
    assert_eq!(code, 1, "{file}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{file}: {err}");
    for e in expect {
        assert!(err.contains(e), "{file}: {err:?} lacks {e:?}");
    }
    assert!(!png.exists(), "{file}: a picture was written");
}

const YAML: &str = "image: m.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

#[test]
fn bad_maps_are_one_line_naming_the_file_and_line() {
    let dir = scratch("maps");
    // A 4 × 3 image, white (free) but for one black (occupied) and one grey (unknown) pixel.
    let mut pgm = b"P5\n4 3\n255\n".to_vec();
    pgm.extend_from_slice(&[255, 255, 255, 255, 255, 0, 205, 255, 255, 255, 255, 255]);
    std::fs::write(dir.join("m.pgm"), &pgm).unwrap();
    refused(
        &dir,
        "nothing.map",
        b"",
        "1.5,1.5",
        &["nothing.map", "cannot read the map"],
    );
    refused(
        &dir,
        "map.txt",
        b"x",
        "1.5,1.5",
        &["map.txt", "unknown map type"],
    );
    refused(
        &dir,
        "short.map",
        b"type octile\nheight 4\n",
        "1.5,1.5",
        &["short.map:3:", "width"],
    );
    refused(
        &dir,
        "rows.map",
        b"type octile\nheight 3\nwidth 4\nmap\n....\n....\n",
        "1.5,1.5",
        &["rows.map:7:", "2 of its 3 rows"],
    );
    refused(
        &dir,
        "voxel.3dmap",
        b"voxel 4 4 4\n1 1 1\n4 0 0\n",
        "1.5,1.5,1.5",
        &["voxel.3dmap:3:", "outside"],
    );
    refused(
        &dir,
        "huge.3dmap",
        b"voxel 100000 100000 1000\n",
        "1.5,1.5,1.5",
        &["huge.3dmap:1:", "GiB", "more than the 4.0 GiB supported"],
    );
    refused(
        &dir,
        "noimage.yaml",
        YAML.replace("image: m.pgm\n", "").as_bytes(),
        "0.25,0.25",
        &["noimage.yaml", "has no `image`"],
    );
    refused(
        &dir,
        "thresh.yaml",
        YAML.replace("0.65", "1.65").as_bytes(),
        "0.25,0.25",
        &["thresh.yaml:5:", "[0, 1]"],
    );
    refused(
        &dir,
        "rotated.yaml",
        YAML.replace("0.0]", "0.5]").as_bytes(),
        "0.25,0.25",
        &["rotated.yaml:3:", "yaw"],
    );
    refused(
        &dir,
        "lostimage.yaml",
        YAML.replace("m.pgm", "gone.pgm").as_bytes(),
        "0.25,0.25",
        &["gone.pgm", "cannot read the map's image"],
    );
    let mut bt = b"# Octomap OcTree binary file\nid OcTree\nsize 9\nres 0.1\ndata\n".to_vec();
    bt.extend_from_slice(&[0xff, 0xff, 0x00]);
    refused(
        &dir,
        "cut.bt",
        &bt,
        "0.05,0.05,0.05",
        &["cut.bt", "truncated"],
    );
    // Start on a blocked cell and on an unknown one: the map cell is named. Pixel (1, 1) —
    // second row from the top of three — is grid cell (1, 1); pixel (2, 1) is unknown.
    std::fs::write(dir.join("ok.yaml"), YAML).unwrap();
    refused(
        &dir,
        "ok.yaml",
        b"",
        "0.75,0.75",
        &["start: ", "map cell (1, 1)", "ok.yaml", "occupied"],
    );
    refused(
        &dir,
        "ok.yaml",
        b"",
        "1.25,0.75",
        &["map cell (2, 1)", "unknown"],
    );
}

#[test]
fn a_scenario_naming_a_missing_map_is_refused() {
    let dir = scratch("lost");
    std::fs::write(
        dir.join("lost.map.scen"),
        "version 1\n0\tnowhere.map\t4\t4\t0\t0\t3\t3\t4.24264069\n",
    )
    .unwrap();
    let (code, err) = run(&dir, &["scenarios", "lost.map.scen"]);
    assert_eq!(code, 1, "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("nowhere.map"), "{err}");
}

#[test]
fn scenarios_exits_1_when_a_published_optimum_is_perturbed() {
    // The first 20 problems of arena.map.scen, its map found with --maps; then the same with
    // one optimum 1e-4 off (relative): the run must fail, naming how many differ.
    let dir = scratch("perturbed");
    let maps = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/maps/movingai");
    let text = std::fs::read_to_string(maps.join("arena.map.scen")).unwrap();
    let lines: Vec<&str> = text.lines().take(21).collect();
    std::fs::write(dir.join("ok.scen"), lines.join("\n")).unwrap();
    let maps_arg = maps.display().to_string();
    let (code, err) = run(&dir, &["scenarios", "ok.scen", "--maps", &maps_arg]);
    assert_eq!(code, 0, "{err}");
    let mut bad: Vec<String> = lines.iter().map(ToString::to_string).collect();
    let mut fields: Vec<String> = bad[10].split('\t').map(ToString::to_string).collect();
    let optimal: f64 = fields[8].parse().unwrap();
    fields[8] = format!("{}", optimal * (1.0 + 1e-4));
    bad[10] = fields.join("\t");
    std::fs::write(dir.join("bad.scen"), bad.join("\n")).unwrap();
    let (code, err) = run(&dir, &["scenarios", "bad.scen", "--maps", &maps_arg]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("1 of 20 problems differ from their published optimum"),
        "{err}"
    );
}

#[test]
fn scenarios_against_astar_need_no_published_optimum() {
    // `scenarios --astar` takes its reference from `pathfinding::astar` on the same grid,
    // for maps whose optimum is not published: with the optimum column zeroed a plain run
    // fails on every problem and the --astar run passes, and on the file as published the
    // A* costs it reports equal the published optima (an outside check of the reference).
    let dir = scratch("astar");
    let maps = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/maps/movingai");
    let text = std::fs::read_to_string(maps.join("arena.map.scen")).unwrap();
    let lines: Vec<String> = text.lines().take(21).map(ToString::to_string).collect();
    let zeroed: Vec<String> = lines
        .iter()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                return l.clone();
            }
            let mut f: Vec<&str> = l.split('\t').collect();
            f[8] = "0";
            f.join("\t")
        })
        .collect();
    std::fs::write(dir.join("zero.scen"), zeroed.join("\n")).unwrap();
    std::fs::write(dir.join("ok.scen"), lines.join("\n")).unwrap();
    let maps_arg = maps.display().to_string();
    let (code, err) = run(&dir, &["scenarios", "zero.scen", "--maps", &maps_arg]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("20 of 20 problems differ"), "{err}");
    let (code, err) = run(
        &dir,
        &["scenarios", "zero.scen", "--maps", &maps_arg, "--astar"],
    );
    assert_eq!(code, 0, "{err}");
    let out = crate::common::chi_plan_ok(
        &dir,
        &[
            "scenarios",
            "ok.scen",
            "--maps",
            &maps_arg,
            "--astar",
            "--format",
            "json",
        ],
    );
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let problems = json["problems"].as_array().unwrap();
    assert_eq!(problems.len(), 20);
    for (p, line) in problems.iter().zip(&lines[1..]) {
        let published: f64 = line.split('\t').nth(8).unwrap().parse().unwrap();
        let astar = p["optimal"].as_f64().unwrap();
        assert!(
            (astar - published).abs() <= 1e-5 * published,
            "{line}: A* {astar}"
        );
        assert_eq!(p["reference"], "A* cost");
    }
}

/// `scenarios --astar` on a problem without a path: the planner and A* agreed (none), yet
/// the problem counted as differing (A*'s NaN against the planner's none: relative
/// difference ∞) and the command exited 1. Agreeing on no path is a match; one method
/// finding a path the other does not is not.
#[test]
fn scenarios_against_astar_agree_on_no_path() {
    let dir = std::env::temp_dir().join(format!("chi-scen-no-path-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Two rooms split by a full wall (column 5).
    let problems = [(1, 1, 9, 4, "0"), (1, 1, 3, 4, "0")];
    crate::common::write_movingai(&dir, "split", 6, |_| ".....@.....".into(), &problems);
    let out = crate::common::chi_plan_ok(
        &dir,
        &["scenarios", "split.map.scen", "--astar", "--format", "json"],
    );
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let p = json["problems"].as_array().unwrap();
    assert!(
        p[0]["cost"].is_null() && p[0]["optimal"].is_null(),
        "{}",
        p[0]
    );
    assert_eq!(p[0]["relative_difference"], 0.0);
    // Across the room: 3 + (√2 − 1)·2 by the octile formula.
    let octile = 3.0 + (2f64.sqrt() - 1.0) * 2.0;
    assert!(
        (p[1]["cost"].as_f64().unwrap() - octile).abs() < 1e-9,
        "{}",
        p[1]
    );
    assert!(
        (p[1]["optimal"].as_f64().unwrap() - octile).abs() < 1e-9,
        "{}",
        p[1]
    );
    // Against the published column (0 for both), neither matches.
    let (code, err) = run(&dir, &["scenarios", "split.map.scen"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("2 of 2 problems differ"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
