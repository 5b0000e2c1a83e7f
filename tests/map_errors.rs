//! Bad map input on the command line: each case is one line on stderr naming the file (and
//! line where there is one), exit status 1, and no picture half-written.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_chi-plan");

fn scratch() -> PathBuf {
    let d = std::env::temp_dir().join(format!("chi-map-errors-{}", std::process::id()));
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
    let dir = scratch();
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
    let dir = scratch();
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
