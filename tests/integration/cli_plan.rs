//! `chi-plan` as a user runs it: the default job, the output formats, pictures, `render`, and
//! the progress display (shown on a terminal only, never with `--quiet`).

use std::path::PathBuf;
use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_chi-plan");

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn run_in(dir: &std::path::Path, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("chi-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn scene(name: &str) -> String {
    root()
        .join("examples/scenes")
        .join(name)
        .display()
        .to_string()
}

/// With no arguments: the embedded default scene, a table of 10 classes, pictures in out/.
#[test]
fn default_job_prints_a_table_and_writes_pictures() {
    let dir = scratch("default");
    let (code, stdout, stderr) = run_in(&dir, &[]);
    assert_eq!(code, 0, "{stderr}");
    // stderr is not a terminal here: no progress display at all.
    assert!(stderr.is_empty(), "{stderr}");
    let rows: Vec<&str> = stdout.lines().filter(|l| l.contains('[')).collect();
    assert_eq!(rows.len(), 10, "{stdout}");
    // The table's costs are the JSON plan's costs on the same scene, in order.
    let (_, json, _) = run_in(&dir, &["plan", &scene("linked_tori.json")]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    for (row, class) in rows.iter().zip(v["classes"].as_array().unwrap()) {
        let cost: f64 = row.split_whitespace().nth(1).unwrap().parse().unwrap();
        assert!((cost - class["cost"].as_f64().unwrap()).abs() < 1e-4);
    }
    for f in ["out/linked_tori.svg", "out/linked_tori.png"] {
        let bytes = std::fs::read(dir.join(f)).unwrap();
        assert!(bytes.len() > 10_000, "{f} is {} bytes", bytes.len());
    }
    let png = std::fs::read(dir.join("out/linked_tori.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let svg = std::fs::read_to_string(dir.join("out/linked_tori.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("cost 23.30"));
}

#[test]
fn csv_and_poses_carry_the_same_paths_as_json() {
    let dir = scratch("formats");
    let s = scene("rotating_loop_4d.json");
    let (_, json, _) = run_in(&dir, &["plan", &s]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let classes = v["classes"].as_array().unwrap();
    let (code, csv, err) = run_in(&dir, &["plan", &s, "--csv"]);
    assert_eq!(code, 0, "{err}");
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("rank,cost,class,step,x,y,z,t"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let points: usize = classes
        .iter()
        .map(|c| c["path"].as_array().unwrap().len())
        .sum();
    assert_eq!(rows.len(), points);
    for r in &rows {
        let (rank, step): (usize, usize) = (r[0].parse().unwrap(), r[3].parse().unwrap());
        let p = &classes[rank - 1]["path"][step];
        for k in 0..4 {
            // The same f64, bit for bit (both print round-trip forms).
            let (a, b) = (r[4 + k].parse::<f64>().unwrap(), p[k].as_f64().unwrap());
            assert_eq!(a.to_bits(), b.to_bits());
        }
    }
    let (code, poses, err) = run_in(
        &dir,
        &["plan", &s, "--format", "poses", "--frame-id", "odom"],
    );
    assert_eq!(code, 0, "{err}");
    let p: serde_json::Value = serde_json::from_str(&poses).unwrap();
    assert_eq!(p["frame_id"], "odom");
    for (c, pc) in classes.iter().zip(p["classes"].as_array().unwrap()) {
        let path = c["path"].as_array().unwrap();
        let ps = pc["poses"].as_array().unwrap();
        assert_eq!(ps.len(), path.len());
        for (a, b) in path.iter().zip(ps) {
            // Space-time: the stamp is the point's time.
            assert_eq!(b["stamp"], a[3]);
            assert_eq!(b["position"]["x"], a[0]);
            let o = &b["orientation"];
            let norm: f64 = ["x", "y", "z", "w"]
                .iter()
                .map(|k| o[*k].as_f64().unwrap().powi(2))
                .sum();
            assert!((norm - 1.0).abs() < 1e-12, "unit quaternion");
        }
    }
}

#[test]
fn pictures_from_plan_and_from_a_saved_result() {
    let dir = scratch("render");
    for name in ["discs_2d.json", "crossing_discs_2d_time.json"] {
        let s = scene(name);
        let (code, json, err) = run_in(&dir, &["plan", &s, "--svg", "a.svg", "--png", "a.png"]);
        assert_eq!(code, 0, "{err}");
        std::fs::write(dir.join("result.json"), &json).unwrap();
        let (code, out, err) = run_in(&dir, &["render", &s, "result.json", "--svg", "b.svg"]);
        assert_eq!((code, out.as_str()), (0, ""), "{err}");
        // Rendering the saved result draws the same picture.
        assert_eq!(
            std::fs::read(dir.join("a.svg")).unwrap(),
            std::fs::read(dir.join("b.svg")).unwrap()
        );
        assert!(std::fs::metadata(dir.join("a.png")).unwrap().len() > 10_000);
    }
    let s = scene("discs_2d.json");
    let (code, _, err) = run_in(&dir, &["plan", &s, "--svg", "a.pdf"]);
    assert_eq!(code, 1);
    assert!(err.contains("pictures are .svg or .png"), "{err}");
    let (code, _, err) = run_in(&dir, &["render", &s, "result.json"]);
    assert_eq!(code, 1);
    assert!(err.contains("--svg"), "{err}");
}

/// Runs the binary on a pseudo-terminal (util-linux `script`), returning what it drew there.
fn on_terminal(args: &str) -> String {
    let cmd = format!("{BIN} {args} > /dev/null");
    let out = Command::new("script")
        .args(["-qec", &cmd, "/dev/null"])
        .current_dir(root())
        .stdin(Stdio::null())
        .output()
        .expect("util-linux `script` runs the binary on a pseudo-terminal");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A search of more than half a second shows a spinner on a terminal, none with --quiet, and
/// none when stderr is not a terminal.
#[test]
fn progress_only_on_a_terminal_and_never_when_quiet() {
    // About 2.5 s in a debug build, five times the half second (0.6 s at k = 400 came too
    // close; k = 1500 took 8.7 s of the test run for no more certainty).
    let long = format!("plan {} --k 800 --format table", scene("linked_tori.json"));
    let drawn = on_terminal(&long);
    assert!(
        drawn.contains("expansions"),
        "no progress on a terminal: {drawn:?}"
    );
    let quiet = on_terminal(&format!("{long} --quiet"));
    assert!(quiet.is_empty(), "--quiet drew {quiet:?}");
    let short = on_terminal(&format!("plan {} --format table", scene("discs_2d.json")));
    assert!(short.is_empty(), "a short job drew {short:?}");
    let (code, _, stderr) = run_in(
        &root(),
        &[
            "plan",
            &scene("linked_tori.json"),
            "--k",
            "400",
            "--format",
            "table",
        ],
    );
    assert_eq!(code, 0);
    assert!(stderr.is_empty(), "non-terminal stderr got {stderr:?}");
}
