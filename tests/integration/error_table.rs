//! The README's error table is true: each row's input produces a one-line error holding the
//! row's message, and every message checked here appears in README.md. (The fixes are in the
//! README; the inputs are here.)

use chi_plan::session::AnyPlanner;
use chi_plan::{chi_command, scene};
use serde_json::{Value, json};

/// The base scene every case edits: one torus on 16³.
fn base() -> Value {
    json!({"workspace": {"min": [0, 0, 0], "max": [16, 16, 16]}, "grid": {"cells": [16, 16, 16]},
           "obstacles": [{"type": "torus", "center": [8, 8, 8], "axis": [0, 0, 1],
                          "major_radius": 3.6, "minor_radius": 0.9}],
           "start": [1.5, 1.5, 1.5], "goal": [14.5, 14.5, 14.5], "query": {"k": 10}})
}

/// The error a scene text gives, parsed, built and planned as `chi-plan plan` does.
fn scene_error(text: &str) -> String {
    let spec = match scene::parse(text) {
        Ok(s) => s,
        Err(e) => return e.to_string(),
    };
    let mut p = match AnyPlanner::new(&spec) {
        Ok(p) => p,
        Err(e) => return e.to_string(),
    };
    match p.plan(&spec.start, &spec.goal, &spec.query) {
        Ok(_) => panic!("no error for {text}"),
        Err(e) => e.to_string(),
    }
}

/// A mesh over the vertices of a tetrahedron at (8, 8, 8) with the given triangles.
fn tetrahedron(triangles: &[[u32; 3]]) -> Value {
    json!({"type": "mesh", "vertices": [[8, 8, 8], [10, 8, 8], [8, 10, 8], [8, 8, 10]],
           "triangles": triangles})
}

fn edit(f: impl FnOnce(&mut Value)) -> String {
    let mut v = base();
    f(&mut v);
    v.to_string()
}

fn readme() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap()
}

/// (scene text, message excerpt) for every scene error in the table.
#[expect(clippy::too_many_lines, reason = "one row per table entry")]
fn scene_cases() -> Vec<(String, &'static str)> {
    vec![
        (r#"{"workspace": "#.into(), "EOF while parsing"),
        (edit(|v| v["colour"] = json!(1)), "unknown field `colour`"),
        (
            edit(|v| v["grid"]["cells"] = json!("16")),
            "invalid type: string",
        ),
        (
            edit(|v| v["obstacles"][0]["type"] = json!("cone")),
            "unknown variant `cone`",
        ),
        (
            edit(|v| v["workspace"]["min"] = json!([0, 0, 0, 0])),
            "scenes are 2-D or 3-D",
        ),
        (
            edit(|v| v["workspace"]["max"] = json!([16, 16, -1])),
            "max must exceed min on every axis",
        ),
        (
            edit(|v| v["workspace"]["max"] = json!([16, 16, 1e16])),
            "coordinates must lie within ±1e15",
        ),
        (
            edit(|v| v["grid"]["cells"] = json!([16, 16])),
            "positive cell counts",
        ),
        (
            edit(|v| v["grid"]["cells"] = json!([2000, 2000, 2000])),
            "lattice cells supported (vertex ids are 32-bit)",
        ),
        (
            edit(|v| v["grid"]["cells"] = json!([1200, 1200, 1200])),
            "even as a bitset lattice, more than the 4.0 GiB supported",
        ),
        (
            edit(|v| {
                v["grid"]["cells"] = json!([300, 300, 300]);
                v["collision"] = json!("swept");
            }),
            "GiB supported (swept-collision lattices store their edges)",
        ),
        (
            edit(|v| {
                v["workspace"]["max"] = json!([16, 16, 16000]);
                v["grid"]["cells"] = json!([16, 16, 1]);
            }),
            "times longer on one axis than on another",
        ),
        (
            edit(|v| v["robot_radius"] = json!(-1)),
            "must be a non-negative number",
        ),
        (
            edit(|v| v["obstacles"][0]["minor_radius"] = json!(0)),
            "must be a positive number up to 1e15",
        ),
        (
            edit(|v| v["obstacles"][0]["minor_radius"] = json!(4)),
            "must be smaller than major_radius",
        ),
        (
            edit(|v| v["obstacles"][0]["minor_radius"] = json!(1e-9)),
            "needs more than 4096 skeleton segments",
        ),
        (
            edit(|v| v["obstacles"][0]["axis"] = json!([0, 0, 0])),
            "must not be zero",
        ),
        (
            edit(|v| {
                v["obstacles"]
                    .as_array_mut()
                    .unwrap()
                    .push(json!({"type": "ball", "center": [11.6, 8, 8], "radius": 1}));
                v["skeleton"] = json!("primitive");
            }),
            "overlap and one of them is not convex",
        ),
        (
            edit(|v| {
                v["obstacles"] = json!([
                    {"type": "box", "center": [4, 8, 4], "half_extents": [1, 1, 4]},
                    {"type": "box", "center": [12, 8, 4], "half_extents": [1, 1, 4]},
                    {"type": "box", "center": [8, 8, 9], "half_extents": [5, 1, 1]}]);
                v["skeleton"] = json!("primitive");
            }),
            "overlaps a third obstacle",
        ),
        (
            edit(|v| v["obstacles"] = json!([tetrahedron(&[[0, 2, 1], [0, 1, 3], [0, 3, 2]])])),
            "borders only triangle",
        ),
        (
            edit(|v| {
                v["obstacles"] =
                    json!([tetrahedron(&[[0, 1, 2], [0, 1, 3], [0, 3, 2], [1, 2, 3]])]);
            }),
            "runs the same way in triangles",
        ),
        (
            edit(|v| {
                v["obstacles"] =
                    json!([tetrahedron(&[[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]])]);
            }),
            "the triangles face inward",
        ),
        (
            edit(|v| {
                v["obstacles"] = json!([{"type": "voxels", "origin": [0, 0, 0], "voxel_size": 1,
                                         "dims": [4, 4, 4], "occupied": [3, 64]}]);
            }),
            "occupied[1] = 64 is out of range: the map has 64 voxels",
        ),
        (
            edit(|v| {
                v["obstacles"] = json!([{"type": "voxels", "origin": [0, 0, 0], "voxel_size": 0,
                                         "dims": [4, 4, 4], "occupied": [3]}]);
            }),
            "voxel_size: must be a positive number",
        ),
        (
            edit(|v| {
                v["obstacles"] = json!([{"type": "convex", "points": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]}]);
            }),
            "has no volume",
        ),
        (
            edit(|v| {
                v["obstacles"] =
                    json!([tetrahedron(&[[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])]);
                v["skeleton"] = json!("primitive");
            }),
            "have no primitive skeleton",
        ),
        (
            edit(|v| {
                v["time"] = json!({"steps": 4});
                v["skeleton"] = json!("voxel");
            }),
            "skeletons are for static and 2-D + time scenes",
        ),
        (
            edit(|v| {
                v["obstacles"][0] = json!({"type": "tube", "radius": 0.9, "closed": false,
                    "points": [[4, 4, 8], [12, 4, 8], [12, 12, 8], [4, 12, 8], [4, 4, 8]]});
                v["skeleton"] = json!("primitive");
            }),
            "obstacle 0: its blocked cells make 1 hole(s) in the free space but its primitive skeleton has 0",
        ),
        (
            edit(|v| v["obstacles"][0]["motion"] = json!({"velocity": [1, 0, 0]})),
            "a moving obstacle needs a space-time scene",
        ),
        (
            edit(|v| v["start"] = json!([-1, 1, 1])),
            "lies outside the workspace",
        ),
        (
            edit(|v| v["start"] = json!([8, 11.6, 8])),
            "lies in a blocked cell",
        ),
        (
            edit(|v| v["start"] = json!([1, 1])),
            "expected 3 coordinates",
        ),
        (edit(|v| v["query"]["k"] = json!(0)), "must be at least 1"),
        (
            edit(|v| v["query"]["epsilon"] = json!(0.5)),
            "must be a number ≥ 1",
        ),
        (
            edit(|v| v["query"]["max_cost"] = json!(-1)),
            "must be a positive number, not",
        ),
        (
            edit(|v| v["query"]["heuristic"] = json!("manhattan")),
            "unknown variant `manhattan`, expected one of `auto`, `exact`, `lazy`, `octile`, `euclidean`, `zero`",
        ),
        (
            edit(|v| v["query"]["max_seconds"] = json!(-1)),
            "must be a number ≥ 0",
        ),
        (
            edit(|v| v["query"]["target"] = json!([1, 2])),
            "entries; the scene has 1 χ components",
        ),
        (
            edit(|v| {
                v["query"]["same_class_as"] =
                    json!([[1.5, 1.5, 1.5], [8, 4.4, 8], [14.5, 14.5, 14.5]]);
            }),
            "χ is undefined there",
        ),
        (
            // The join from the start cell's centre to the reference's first point runs
            // through a vertex of the torus's core polygon.
            edit(|v| {
                let spec = scene::parse(&base().to_string()).unwrap();
                let AnyPlanner::D3(p) = AnyPlanner::new(&spec).unwrap() else {
                    unreachable!("a 3-D scene")
                };
                let c = p.singularities()[0].simplices()[0].vertices()[0];
                let first: Vec<f64> = (0..3).map(|k| 2.0 * c[k] - 1.5).collect();
                v["query"]["same_class_as"] = json!([first, [14.5, 14.5, 14.5]]);
            }),
            "the straight join from the start cell's centre to the reference's first point meets a skeleton",
        ),
        (
            edit(|v| v["time"] = json!({"steps": 1})),
            "time.steps: must be at least 2",
        ),
        (
            edit(|v| {
                v["time"] = json!({"steps": 5, "weight": 0.5});
                v["query"]["heuristic"] = json!("euclidean");
            }),
            "the euclidean heuristic overestimates",
        ),
        (
            edit(|v| {
                v["time"] = json!({"steps": 400});
                v["grid"]["cells"] = json!([8, 8, 8]);
                v["obstacles"][0]["minor_radius"] = json!(0.05);
                v["obstacles"][0]["motion"] = json!({"rotation": {"axis": [1, 0, 0], "center": [8, 8, 8], "angular_velocity": 5}});
            }),
            "sweeping its skeleton over the time span needs",
        ),
        (
            edit(|v| {
                v["time"] = json!({"steps": 5});
                v["obstacles"][0]["motion"] = json!({"rotation": {"axis": [1, 0, 0], "center": [8, 8, 8], "angular_velocity": 30}});
            }),
            "per time step, more than the workspace diagonal",
        ),
    ]
}

#[test]
fn every_scene_error_in_the_readme_table_is_what_the_planner_says() {
    let readme = readme();
    let cases = scene_cases();
    for (text, want) in &cases {
        let got = scene_error(text);
        assert!(got.contains(want), "{want:?} not in {got:?}");
        assert!(!got.contains('\n'), "{got:?} is not one line");
        assert!(
            readme.contains(want),
            "README.md's error table lacks {want:?}"
        );
    }
}

#[test]
fn every_chi_input_error_in_the_readme_table_is_what_the_command_says() {
    let readme = readme();
    let chi_cases = [
        (
            r#"{"singularities": [{"polyline": [[0,0,0],[1,0,0],[0,1,0]]}], "chains": []}"#,
            "an open polyline cannot be a singularity",
        ),
        (
            r#"{"singularities": [], "chains": []}"#,
            "give at least one singularity component",
        ),
        (
            r#"{"singularities": [{"points": [[0,0,0,0,0,0,0]]}], "chains": [{"polyline": [[1,0,0,0,0,0,0],[2,0,0,0,0,0,0]]}]}"#,
            "D must be 2",
        ),
    ];
    for (text, want) in chi_cases {
        let got = match chi_command::parse(text) {
            Err(e) => e.to_string(),
            Ok(i) => chi_command::run(&i, &chi_core::prelude::ChiOptions::default())
                .err()
                .unwrap_or_else(|| panic!("no error for {text}"))
                .to_string(),
        };
        assert!(got.contains(want), "{want:?} not in {got:?}");
        assert!(
            readme.contains(want),
            "README.md's error table lacks {want:?}"
        );
    }
}

/// (file name, contents, message excerpt) for every map error in the table; the scene names
/// the file in a `"map"` block.
fn map_cases() -> Vec<(&'static str, Vec<u8>, &'static str)> {
    let yaml = "image: m.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let mut bt = b"# Octomap OcTree binary file\nid OcTree\nsize 9\nres 0.1\ndata\n".to_vec();
    bt.extend_from_slice(&[0xff, 0xff]);
    vec![
        ("gone.map", Vec::new(), "cannot read the map: No such file"),
        (
            "m.txt",
            b"x".to_vec(),
            "unknown map type \"txt\": expected .map (MovingAI), .3dmap (Warframe), .yaml (ROS map_server), .bt (OctoMap)",
        ),
        (
            "short.map",
            b"type octile\nheight 4\n".to_vec(),
            ":3: the file ends before its `width` line",
        ),
        (
            "rows.map",
            b"type octile\nheight 3\nwidth 4\nmap\n....\n".to_vec(),
            ":6: the file ends after 1 of its 3 rows",
        ),
        (
            "huge.3dmap",
            b"voxel 100000 100000 1000\n".to_vec(),
            "needs about 37252.9 GiB to read and plan on (4 bytes a cell), more than the 4.0 GiB supported",
        ),
        (
            "noimage.yaml",
            yaml.replace("image: m.pgm\n", "").into_bytes(),
            "has no `image` (map_server requires it)",
        ),
        (
            "thresh.yaml",
            yaml.replace("0.65", "1.65").into_bytes(),
            ":5: `occupied_thresh` must be a number in [0, 1]",
        ),
        (
            "yaw.yaml",
            yaml.replace("0.0]", "0.5]").into_bytes(),
            ":3: the origin's yaw is 0.5: rotated maps are not supported yet",
        ),
        ("cut.bt", bt, "inside a node at depth 1 (truncated file)"),
        (
            "tiny.map",
            b"type octile\nheight 1\nwidth 3\nmap\n.@.\n".to_vec(),
            "lies in map cell (1, 0) of",
        ),
    ]
}

#[test]
fn every_map_error_in_the_readme_table_is_what_the_planner_says() {
    let readme = readme();
    let dir = std::env::temp_dir().join(format!("chi-error-table-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for (name, contents, want) in map_cases() {
        if !contents.is_empty() {
            std::fs::write(dir.join(name), contents).unwrap();
        }
        let start = if name.ends_with("3dmap") || name.ends_with("bt") {
            json!([0.05, 0.05, 0.05])
        } else {
            json!([1.5, 0.5])
        };
        let text = json!({"map": {"file": dir.join(name)}, "start": start, "goal": [0.5, 0.5]})
            .to_string();
        let got = scene_error(&text);
        assert!(got.contains(want), "{name}: {want:?} not in {got:?}");
        assert!(!got.contains('\n'), "{got:?} is not one line");
        assert!(
            readme.contains(want),
            "README.md's error table lacks {want:?}"
        );
    }
}
