//! The C and C++ examples, compiled with the system cc / c++ against the C ABI and run: their
//! printed costs must equal the Rust API's on the same scene, and their error paths must be
//! errors, not crashes.

use std::path::{Path, PathBuf};
use std::process::Command;

use chi_plan::planner::Planner;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The directory holding libchi_ffi.so: `cargo test` leaves it in deps/ (beside this test
/// binary); `cargo build` also copies it one level up.
fn lib_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap().to_path_buf();
    [deps.clone(), deps.parent().unwrap().to_path_buf()]
        .into_iter()
        .find(|d| d.join("libchi_ffi.so").exists())
        .unwrap_or_else(|| {
            panic!(
                "libchi_ffi.so not built in {} or its parent",
                deps.display()
            )
        })
}

fn compile(compiler: &str, source: &str, extra: &[&str]) -> PathBuf {
    let out = std::env::temp_dir().join(format!(
        "chi-{}-{}",
        source.replace(['/', '.'], "-"),
        std::process::id()
    ));
    let lib = lib_dir();
    let status = Command::new(compiler)
        .args(extra)
        .arg("-Wall")
        .arg("-Werror")
        .arg("-I")
        .arg(root().join("crates/chi-ffi/include"))
        .arg(root().join(source))
        .arg("-L")
        .arg(&lib)
        .arg("-lchi_ffi")
        .arg(format!("-Wl,-rpath,{}", lib.display()))
        .arg("-o")
        .arg(&out)
        .status()
        .unwrap_or_else(|e| panic!("{compiler}: {e}"));
    assert!(status.success(), "{compiler} {source} failed");
    out
}

fn run(exe: &Path) -> String {
    let out = Command::new(exe)
        .arg(root().join("examples/scenes/linked_tori.json"))
        .arg("10")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}: {}",
        exe.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// (cost, key) per "class" line.
fn classes(stdout: &str) -> Vec<(f64, Vec<i64>)> {
    stdout
        .lines()
        .filter(|l| l.starts_with("class "))
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            let cost: f64 = w[3].parse().unwrap();
            let key = w[5..]
                .iter()
                .take_while(|x| **x != "points")
                .map(|x| x.parse().unwrap())
                .collect();
            (cost, key)
        })
        .collect()
}

fn rust_api() -> Vec<(f64, Vec<i64>)> {
    let text = std::fs::read_to_string(root().join("examples/scenes/linked_tori.json")).unwrap();
    let spec = chi_plan::scene::parse(&text).unwrap();
    let out = Planner::<3>::new(&spec)
        .unwrap()
        .plan(&[1.5, 1.5, 1.5], &[14.5, 14.5, 14.5], &spec.query)
        .unwrap();
    out.classes.into_iter().map(|c| (c.cost, c.class)).collect()
}

#[test]
fn c_example_prints_the_rust_costs() {
    let exe = compile("cc", "examples/c/plan.c", &["-std=c11"]);
    let stdout = run(&exe);
    let expect = rust_api();
    let got = classes(&stdout);
    assert_eq!(got.len(), 10, "{stdout}");
    for ((a, ka), (b, kb)) in got.iter().zip(&expect) {
        assert_eq!(a.to_bits(), b.to_bits(), "cost {a} vs {b}");
        assert_eq!(ka, kb);
    }
    assert!(stdout.contains("stop found_k"));
    assert!(stdout.contains("null planner: planner is NULL"), "{stdout}");
    assert!(
        stdout.contains("k = 0: query.k: must be at least 1"),
        "{stdout}"
    );
}

#[test]
fn cpp_example_prints_the_rust_costs_and_keeps_the_class() {
    let exe = compile("c++", "examples/cpp/plan.cpp", &["-std=c++17"]);
    let stdout = run(&exe);
    let expect = rust_api();
    let got = classes(&stdout);
    assert_eq!(got.len(), 10, "{stdout}");
    for ((a, ka), (b, kb)) in got.iter().zip(&expect) {
        assert_eq!(a.to_bits(), b.to_bits());
        assert_eq!(ka, kb);
    }
    // After the torus moved, the kept path has the first class's key.
    let kept = stdout.lines().find(|l| l.starts_with("kept ")).unwrap();
    let key: Vec<i64> = kept
        .split_whitespace()
        .skip(3)
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(key, expect[0].1, "{kept}");
    assert!(stdout.contains("bad scene: "), "{stdout}");
}
