//! The `chi-plan chi` command as a user runs it: JSON in, JSON out, one-line errors.

use std::io::Write;
use std::process::{Command, Stdio};

fn run(args: &[&str], stdin: Option<&str>) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_chi-plan"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    if let Some(s) = stdin {
        child.stdin.take().unwrap().write_all(s.as_bytes()).unwrap();
    } else {
        drop(child.stdin.take());
    }
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn chi_rows(stdout: &str) -> Vec<Vec<f64>> {
    let v: serde_json::Value = serde_json::from_str(stdout).unwrap();
    v["chi"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

#[test]
fn linked_rings_give_linking_numbers() {
    let (code, out, err) = run(&["chi", "examples/chi/linked_rings.json"], None);
    assert_eq!(code, 0, "{err}");
    let rows = chi_rows(&out);
    let expect = [[-1.0, 0.0], [1.0, -1.0], [0.0, 0.0]];
    for (row, e) in rows.iter().zip(expect) {
        for (x, y) in row.iter().zip(e) {
            assert!((x - y).abs() < 1e-9, "{rows:?}");
        }
    }
    // The open axial path from the centre: Ampère's z / (2 √(R² + z²)) for the unit ring, up
    // to the 96-gon's error (< (π/96)²).
    let z: f64 = 0.75;
    assert!(
        (rows[3][0] - z / (2.0 * (1.0 + z * z).sqrt())).abs()
            < (std::f64::consts::PI / 96.0).powi(2)
    );
}

/// Closed chains are counted exactly (`method: intersection`, error 0) and equal the
/// integral's values rounded (`--method integral` evaluates the same chains by closed forms
/// and quadrature); an open chain under `--method intersection` is refused naming the face
/// without its opposite.
#[test]
fn closed_chains_are_exact_intersection_numbers() {
    for file in [
        "examples/chi/linked_rings.json",
        "examples/chi/sphere_4d.json",
    ] {
        let (code, out, err) = run(&["chi", file], None);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let (_, integral, err) = run(&["chi", "--method", "integral", file], None);
        let w: serde_json::Value = serde_json::from_str(&integral).expect(&err);
        for (i, method) in v["method"].as_array().unwrap().iter().enumerate() {
            let (exact, approx) = (&v["chi"][i], &w["chi"][i]);
            if method == "intersection" {
                for (j, x) in exact.as_array().unwrap().iter().enumerate() {
                    let (x, y) = (x.as_f64().unwrap(), approx[j].as_f64().unwrap());
                    assert!(x.fract() == 0.0 && v["error"][i][j] == 0.0, "{out}");
                    assert!(
                        (x - y).abs() < 1e-6,
                        "{file} chain {i}: {x} vs integral {y}"
                    );
                }
            } else {
                assert_eq!(exact, approx, "{file} chain {i}: open chains as before");
            }
            assert_ne!(w["method"][i], "intersection");
        }
    }
    let open = r#"{"singularities": [{"points": [[0, 0]]}],
        "chains": [{"polyline": [[1, 1], [-1, 1], [-1, -1]]}]}"#;
    let (code, _, err) = run(&["chi", "--method", "intersection", "-"], Some(open));
    assert_ne!(code, 0);
    assert!(
        err.contains("chains[0]") && err.contains("not closed") && err.contains("face [(1, 1)]"),
        "{err}"
    );
}

#[test]
fn two_dimensional_and_four_dimensional_inputs() {
    let (code, out, err) = run(&["chi", "examples/chi/winding_2d.json"], None);
    assert_eq!(code, 0, "{err}");
    let rows = chi_rows(&out);
    assert!(
        (rows[0][0] + 1.0).abs() < 1e-12 && (rows[0][1] - 1.0).abs() < 1e-12,
        "{rows:?}"
    );
    assert!((rows[1][0] - 0.5).abs() < 1e-15, "{rows:?}");
    let (code, out, err) = run(&["chi", "examples/chi/sphere_4d.json"], None);
    assert_eq!(code, 0, "{err}");
    assert!((chi_rows(&out)[0][0].abs() - 1.0).abs() < 1e-6, "{out}");
}

#[test]
fn quadrature_method_agrees_with_closed_forms() {
    let (_, a, _) = run(&["chi", "examples/chi/linked_rings.json"], None);
    let (code, b, err) = run(
        &[
            "chi",
            "--method",
            "quadrature",
            "examples/chi/linked_rings.json",
        ],
        None,
    );
    assert_eq!(code, 0, "{err}");
    for (ra, rb) in chi_rows(&a).iter().zip(chi_rows(&b)) {
        for (x, y) in ra.iter().zip(rb) {
            assert!((x - y).abs() < 1e-8, "{a} vs {b}");
        }
    }
}

#[test]
fn bad_input_is_one_line_on_stderr_and_a_failure_code() {
    let cases = [
        (
            r#"{"singularities":[{"polyline":[[0,0,0],[1,0,0],[0,1,0]]}],"chains":[]}"#,
            "singularities[0]: an open polyline",
        ),
        (
            r#"{"singularities":[{"polyline":[[0,0,0],[1,0,0],[0,1]],"closed":true}],"chains":[]}"#,
            "singularities[0].polyline[2]",
        ),
        (
            r#"{"singularities":[{"polyline":[[0,0,0],[1,0,0],[0,1,0]],"closed":true,"colour":1}],"chains":[]}"#,
            "singularities[0].colour",
        ),
        (
            r#"{"singularities":[{"points":[[0,0]]}],"chains":[{"polyline":[[0,-1],[0,1]]}]}"#,
            "chains[0]: chain simplex 0 touches singularity 0",
        ),
        (
            r#"{"singularities":[{"points":[[0,0]],"polyline":[[1,1]]}],"chains":[]}"#,
            "give exactly one of",
        ),
        (
            r#"{"singularities":[{"points":[[0,0,0]]}],"chains":[{"polyline":[[1,0,0],[2,0,0]]}]}"#,
            "dimension mismatch",
        ),
        (
            r#"{"singularities":[{"simplices":[[[0,0,0],[1,0,0],[0,1,0]]]}],"chains":[]}"#,
            "not closed: face",
        ),
        (
            r#"{"singularities":[],"chains":[]}"#,
            "singularities: give at least one",
        ),
        ("{not json", "key must be a string"),
    ];
    for (input, needle) in cases {
        let (code, out, err) = run(&["chi", "-"], Some(input));
        assert_ne!(code, 0, "{input}");
        assert!(out.is_empty(), "{input}: {out}");
        assert_eq!(err.lines().count(), 1, "{input}: {err}");
        assert!(err.contains(needle), "{input}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    let (code, _, err) = run(&["chi", "/nonexistent/input.json"], None);
    assert_ne!(code, 0);
    assert_eq!(err.lines().count(), 1, "{err}");
}
