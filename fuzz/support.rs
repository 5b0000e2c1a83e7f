//! Input generators for the fuzz harnesses (`fuzz/tests/fuzz_inputs.rs`,
//! `crates/chi-ffi/tests/fuzz_abi.rs`): corpus texts under mutation, and structured scenes and
//! χ inputs built from numbers chosen to break things. Driven by proptest so that a failing
//! input shrinks to a small one and is printed.
//!
//! Budget: `CHI_FUZZ_CASES` cases per harness (default 200, what `cargo test` runs), and
//! optionally `CHI_FUZZ_SECONDS`, after which the remaining cases are skipped; at least
//! `CHI_FUZZ_MIN_CASES` must have run by then ([`run_harness`]). A case running longer than
//! `CHI_FUZZ_SLOW` seconds (20) fails its harness, and one running four times that ends the
//! process.
#![allow(
    clippy::must_use_candidate,
    clippy::missing_panics_doc,
    reason = "a test kit: the harnesses use every value, and a panic is how a harness fails"
)]

use proptest::prelude::*;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Cases per harness.
pub fn cases() -> u32 {
    std::env::var("CHI_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(200)
}

/// The moment after which a harness stops doing work (`CHI_FUZZ_SECONDS`), if set.
pub fn deadline() -> Option<Instant> {
    let s: f64 = std::env::var("CHI_FUZZ_SECONDS").ok()?.parse().ok()?;
    Some(Instant::now() + Duration::from_secs_f64(s))
}

/// Notes the input of the case about to run on this thread.
///
/// - With `CHI_FUZZ_LAST` set, it is written to `$CHI_FUZZ_LAST.<test name>` first, so the
///   input of a hang or an abort (which no harness can catch) is on disk.
/// - A watchdog thread reports any case still running after `CHI_FUZZ_SLOW` seconds
///   (default 20): it writes the input to `target/fuzz-slow/<test name>-<n>.txt` and says so
///   on stderr (uncaptured, so CI logs show it), and [`run_harness`] then fails. A slow
///   input is a bug to chase like a crash.
///
/// The case ends when the returned guard drops.
#[must_use = "the case ends when the guard drops"]
pub fn note_input(input: &[u8]) -> watchdog::InFlight {
    let name = std::thread::current()
        .name()
        .unwrap_or("fuzz")
        .replace("::", "-");
    if let Some(path) = std::env::var_os("CHI_FUZZ_LAST") {
        let mut path = path;
        path.push(format!(".{name}"));
        std::fs::write(path, input).expect("CHI_FUZZ_LAST is writable");
    }
    watchdog::start(name, input)
}

/// Reports cases that run too long.
pub mod watchdog {
    use std::collections::HashMap;
    use std::io::Write;
    use std::sync::{LazyLock, Mutex};
    use std::time::{Duration, Instant};

    /// The case in flight per test thread: when it started, its input, whether reported.
    struct Case {
        started: Instant,
        input: Vec<u8>,
        reported: bool,
    }

    /// Slow cases seen, per test thread name.
    static SLOW: LazyLock<Mutex<HashMap<String, usize>>> = LazyLock::new(Mutex::default);

    /// The number of slow cases seen on test threads whose name ends with `harness`.
    pub fn slow_cases(harness: &str) -> usize {
        SLOW.lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .iter()
            .filter(|(name, _)| name.ends_with(harness))
            .map(|(_, n)| n)
            .sum()
    }

    static CASES: LazyLock<Mutex<HashMap<String, Case>>> = LazyLock::new(|| {
        std::thread::spawn(watch);
        Mutex::new(HashMap::new())
    });

    fn slow_after() -> Duration {
        let s = std::env::var("CHI_FUZZ_SLOW")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(20.0_f64);
        Duration::from_secs_f64(s.max(0.1))
    }

    /// A case in flight; dropping it ends the case.
    pub struct InFlight(String);

    impl Drop for InFlight {
        fn drop(&mut self) {
            CASES
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner)
                .remove(&self.0);
        }
    }

    pub(super) fn start(name: String, input: &[u8]) -> InFlight {
        let case = Case {
            started: Instant::now(),
            input: input.to_vec(),
            reported: false,
        };
        CASES
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .insert(name.clone(), case);
        InFlight(name)
    }

    fn watch() {
        let limit = slow_after();
        let dir = super::root().join("target").join("fuzz-slow");
        let mut count = 0usize;
        loop {
            std::thread::sleep(Duration::from_millis(500));
            let mut cases = CASES
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            for (name, case) in cases.iter_mut() {
                if case.reported && case.started.elapsed() >= 4 * limit {
                    // A hang: no harness can end it, so end the process, loudly (the input
                    // was saved when the case was first reported).
                    let _ = writeln!(
                        std::io::stderr(),
                        "fuzz: a case of {name} has run {:.0} s: giving up (a hang is a failure)",
                        case.started.elapsed().as_secs_f64()
                    );
                    std::process::exit(101);
                }
                if case.reported || case.started.elapsed() < limit {
                    continue;
                }
                case.reported = true;
                *SLOW
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner)
                    .entry(name.clone())
                    .or_default() += 1;
                count += 1;
                let file = dir.join(format!("{name}-{count}.txt"));
                let saved = std::fs::create_dir_all(&dir)
                    .and_then(|()| std::fs::write(&file, &case.input))
                    .is_ok();
                // Straight to stderr: the test harness captures eprintln! only.
                // The input itself too when short: a CI log is all that survives a CI run.
                let text = if case.input.len() <= 4096 {
                    format!(": {}", String::from_utf8_lossy(&case.input))
                } else {
                    String::new()
                };
                let where_ = if saved {
                    file.display().to_string()
                } else {
                    "no file".into()
                };
                let _ = writeln!(
                    std::io::stderr(),
                    "fuzz: a case of {name} has run {:.0} s; its input is in {where_}{text}",
                    case.started.elapsed().as_secs_f64(),
                );
            }
        }
    }
}

/// The fewest cases a harness must run before its deadline (`CHI_FUZZ_MIN_CASES`; default:
/// all of them when there is no deadline, none otherwise).
pub fn min_cases() -> u32 {
    std::env::var("CHI_FUZZ_MIN_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| if deadline().is_some() { 0 } else { cases() })
}

/// Runs one harness: `test` on [`cases`] inputs drawn from `strategy` by proptest's runner (a
/// failure shrinks and is reported with its input), skipping the inputs left once the
/// [`deadline`] passes. Then it fails if fewer than [`min_cases`] cases ran, or if the
/// watchdog saw a case of this harness run longer than `CHI_FUZZ_SLOW` seconds (its input
/// is saved in `target/fuzz-slow/`). Prints how many cases ran, on uncaptured stderr.
///
/// # Panics
/// On a failing case, too few cases, or a slow one: the test fails.
pub fn run_harness<S>(name: &str, strategy: S, test: impl Fn(S::Value) -> Result<(), TestCaseError>)
where
    S: Strategy,
    S::Value: std::fmt::Debug,
{
    use std::io::Write;
    use std::sync::atomic::{AtomicU32, Ordering};
    let deadline = deadline();
    let ran = AtomicU32::new(0);
    let started = Instant::now();
    let mut runner = proptest::test_runner::TestRunner::new(config());
    let result = runner.run(&strategy, |v| {
        if deadline.is_some_and(|d| Instant::now() >= d) {
            return Ok(());
        }
        ran.fetch_add(1, Ordering::Relaxed);
        test(v)
    });
    let n = ran.load(Ordering::Relaxed);
    let _ = writeln!(
        std::io::stderr(),
        "fuzz: {name}: {n} of {} cases ran in {:.1} s",
        cases(),
        started.elapsed().as_secs_f64()
    );
    if let Err(e) = result {
        panic!("fuzz: {name}: {e}");
    }
    let slow = watchdog::slow_cases(name);
    assert!(
        slow == 0,
        "fuzz: {name}: {slow} case(s) ran longer than CHI_FUZZ_SLOW seconds; their inputs are in target/fuzz-slow/"
    );
    assert!(
        n >= min_cases(),
        "fuzz: {name}: only {n} cases ran before the deadline, fewer than the {} required (CHI_FUZZ_MIN_CASES)",
        min_cases()
    );
}

/// The proptest configuration of a harness: no persisted failures (a failure is turned into
/// a `tests/issue_<n>_<what>.rs` regression test instead).
pub fn config() -> ProptestConfig {
    ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        max_shrink_iters: 2000,
        ..ProptestConfig::default()
    }
}

/// The repository root.
pub fn root() -> PathBuf {
    let mut p = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    while !p.join("fuzz").join("corpus").is_dir() {
        assert!(
            p.pop(),
            "fuzz/corpus not found above {}",
            env!("CARGO_MANIFEST_DIR")
        );
    }
    p
}

/// The texts of every `.json` file in the given directories (relative to the root).
pub fn corpus(dirs: &[&str]) -> Vec<String> {
    let mut out = Vec::new();
    for d in dirs {
        let dir = root().join(d);
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "json"))
            .collect();
        files.sort();
        out.extend(files.iter().map(|p| read(p)));
    }
    assert!(!out.is_empty(), "empty corpus {dirs:?}");
    out
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Numbers that break arithmetic: zero and signed zero, tiny and huge magnitudes, values at
/// integer boundaries, and ordinary ones.
pub const NASTY: &[&str] = &[
    "0",
    "-0",
    "-0.0",
    "1",
    "-1",
    "0.5",
    "2",
    "3",
    "7",
    "16",
    "1e-9",
    "1e9",
    "-1e9",
    "1e-12",
    "1e-300",
    "4.9e-324",
    "1e300",
    "-1e300",
    "1.7976931348623157e308",
    "1e400",
    "-1e400",
    "4294967295",
    "4294967296",
    "18446744073709551615",
    "18446744073709551616",
    "9007199254740993",
    "100000",
    "0.1",
    "-7.5",
    "1e5",
    "123456789012",
];

/// One edit of a text.
#[derive(Debug, Clone)]
pub enum Edit {
    /// Replace the `n`-th number token (mod count) by `NASTY[k]`.
    Number(usize, usize),
    /// Delete `len` bytes at `at` (mod length).
    Delete(usize, u8),
    /// Copy `len` bytes from `from` to `at`.
    Duplicate(usize, u8, usize),
    /// Insert a byte at `at`.
    Insert(usize, u8),
    /// Replace the `n`-th string token by one of the format's words.
    Word(usize, usize),
    /// Cut the text at `at`.
    Truncate(usize),
}

/// Words of the input formats, to swap for each other.
const WORDS: &[&str] = &[
    "ball",
    "box",
    "capsule",
    "torus",
    "tube",
    "full",
    "axis",
    "exact",
    "euclidean",
    "zero",
    "type",
    "center",
    "radius",
    "points",
    "closed",
    "polyline",
    "simplices",
    "sign",
    "motion",
    "rotation",
    "velocity",
    "time",
    "steps",
    "dt",
    "weight",
    "k",
    "target",
    "",
    "\u{0}",
    "é",
];

/// A random edit.
pub fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        4 => (any::<usize>(), 0..NASTY.len()).prop_map(|(n, k)| Edit::Number(n, k)),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(a, l)| Edit::Delete(a, l % 16 + 1)),
        1 => (any::<usize>(), any::<u8>(), any::<usize>())
            .prop_map(|(f, l, a)| Edit::Duplicate(f, l % 32 + 1, a)),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(a, b)| Edit::Insert(a, b)),
        2 => (any::<usize>(), 0..WORDS.len()).prop_map(|(n, k)| Edit::Word(n, k)),
        1 => any::<usize>().prop_map(Edit::Truncate),
    ]
}

/// Byte ranges (start, end) in a text.
type Spans = Vec<(usize, usize)>;

/// Byte spans of the number tokens and of the string contents of a JSON text.
fn tokens(text: &[u8]) -> (Spans, Spans) {
    let (mut nums, mut strs) = (Vec::new(), Vec::new());
    let mut i = 0;
    while i < text.len() {
        let c = text[i];
        if c == b'"' {
            let s = i + 1;
            i = s;
            while i < text.len() && text[i] != b'"' {
                i += 1 + usize::from(text[i] == b'\\');
            }
            strs.push((s, i.min(text.len())));
            i += 1;
        } else if c == b'-' || c.is_ascii_digit() {
            let s = i;
            while i < text.len()
                && matches!(text[i], b'0'..=b'9' | b'-' | b'+' | b'.' | b'e' | b'E')
            {
                i += 1;
            }
            nums.push((s, i));
        } else {
            i += 1;
        }
    }
    (nums, strs)
}

/// `text` with `edits` applied in order (the result may be invalid UTF-8 or JSON: both are
/// inputs a parser must refuse cleanly).
pub fn mutate(text: &str, edits: &[Edit]) -> Vec<u8> {
    let mut t = text.as_bytes().to_vec();
    for e in edits {
        let n = t.len().max(1);
        match *e {
            Edit::Number(k, v) | Edit::Word(k, v) => {
                let (nums, strs) = tokens(&t);
                let (list, word) = if matches!(e, Edit::Number(..)) {
                    (nums, NASTY[v])
                } else {
                    (strs, WORDS[v])
                };
                if let Some(&(a, b)) = list.get(k % list.len().max(1)) {
                    t.splice(a..b, word.bytes());
                }
            }
            Edit::Delete(a, l) => {
                let a = a % n;
                let b = (a + usize::from(l)).min(t.len());
                t.drain(a.min(b)..b);
            }
            Edit::Duplicate(f, l, a) => {
                let f = f % n;
                let piece: Vec<u8> = t[f.min(t.len())..(f + usize::from(l)).min(t.len())].to_vec();
                let a = a % (t.len() + 1);
                t.splice(a..a, piece);
            }
            Edit::Insert(a, b) => {
                let a = a % (t.len() + 1);
                t.insert(a, b);
            }
            Edit::Truncate(a) => t.truncate(a % n),
        }
    }
    t
}

/// A corpus text (by index) under up to 6 edits.
pub fn mutated(corpus_len: usize) -> impl Strategy<Value = (usize, Vec<Edit>)> {
    (0..corpus_len, prop::collection::vec(edit(), 0..6))
}

/// A number: usually ordinary (quarters in −8 … 16, so that geometry lands on cell centres
/// and faces), sometimes nasty. Values of the wrong JSON type are left to the mutation
/// harnesses: here they would stop almost every scene at the parser.
pub fn number() -> impl Strategy<Value = Value> {
    prop_oneof![
        20 => (-32..64i32).prop_map(|x| json!(f64::from(x) / 4.0)),
        1 => (0..NASTY.len()).prop_map(|k| serde_json::from_str::<Value>(NASTY[k]).unwrap_or(json!(1e308))),
    ]
}

/// A length: usually a positive quarter up to 4, sometimes a nasty number.
pub fn positive() -> impl Strategy<Value = Value> {
    prop_oneof![
        20 => (1..16i32).prop_map(|x| json!(f64::from(x) / 4.0)),
        1 => (0..NASTY.len()).prop_map(|k| serde_json::from_str::<Value>(NASTY[k]).unwrap_or(json!(1e308))),
    ]
}

/// A coordinate list of (almost always) `d` numbers.
pub fn coords(d: usize) -> impl Strategy<Value = Value> {
    prop_oneof![
        40 => prop::collection::vec(number(), d..=d).prop_map(Value::Array),
        1 => prop::collection::vec(number(), 0..5).prop_map(Value::Array),
    ]
}

/// An obstacle of a random type with random (sometimes missing or wrong) fields.
pub fn obstacle(d: usize, timed: bool) -> impl Strategy<Value = Value> {
    let motion = prop_oneof![
        if timed { 3 } else { 20 } => Just(Value::Null),
        1 => (coords(d), coords(d), number()).prop_map(|(v, c, w)| {
            json!({"velocity": v, "rotation": {"center": c, "angular_velocity": w}})
        }),
    ];
    let halves = prop_oneof![
        20 => prop::collection::vec(positive(), d..=d).prop_map(Value::Array),
        1 => coords(d),
    ];
    // Tori, tubes, hulls and meshes are 3-D shapes: mostly not offered in 2-D.
    let kinds = if d == 3 { 0..9usize } else { 0..4usize };
    (
        prop_oneof![20 => kinds, 1 => 0..9usize],
        coords(d),
        halves,
        positive(),
        positive(),
        prop::collection::vec(coords(d), 2..6),
        any::<bool>(),
        motion,
    )
        .prop_map(move |(kind, a, b, r, r2, pts, closed, motion)| {
            let mut o = match kind {
                0 => json!({"type": "ball", "center": a, "radius": r}),
                1 if d == 2 => json!({"type": "box", "center": a, "half_extents": b, "rotation": r2}),
                1 => json!({"type": "box", "center": a, "half_extents": b, "rotation": [0, r2, 0]}),
                2 => json!({"type": "capsule", "a": a, "b": b, "radius": r}),
                // An occupancy map (also in 2-D): small dims, indices some out of range.
                3 => {
                    let n = pts.len();
                    let dims = vec![n; d];
                    let occupied: Vec<usize> = (0..n * 2).map(|i| (i * 7 + usize::from(closed)) % (n.pow(2) + 2)).collect();
                    if closed {
                        json!({"type": "voxels", "origin": a, "voxel_size": r, "dims": dims, "occupied": occupied})
                    } else {
                        json!({"type": "voxels", "origin": a, "voxel_size": r, "dims": dims, "runs": [[1, n], [n * 2, 3]]})
                    }
                }
                4 => json!({"type": "torus", "center": a, "axis": b, "major_radius": r, "minor_radius": r2}),
                5 => json!({"type": "convex", "points": pts}),
                // A mesh over the points: a closed tetrahedron when there are four of them
                // (sometimes flipped), else a fan that is open.
                6 => {
                    let n = u32::try_from(pts.len()).unwrap_or(4);
                    let tris: Vec<[u32; 3]> = if n == 4 {
                        if closed { vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]] } else { vec![[0, 1, 2], [0, 1, 3], [0, 3, 2], [1, 2, 3]] }
                    } else {
                        (1..n - 1).map(|i| [0, i, i + 1]).collect()
                    };
                    json!({"type": "mesh", "vertices": pts, "triangles": tris})
                }
                _ => json!({"type": "tube", "points": pts, "radius": r, "closed": closed}),
            };
            if !motion.is_null() {
                o["motion"] = motion;
            }
            o
        })
}

/// A whole scene: workspace, a small grid (sometimes a huge or empty one), obstacles, start,
/// goal, query options and sometimes a time axis.
pub fn scene() -> impl Strategy<Value = Value> {
    (2..=3usize).prop_flat_map(|d| {
        let cells = prop_oneof![
            30 => prop::collection::vec(1..10usize, d..=d).prop_map(|c| json!(c)),
            1 => prop::collection::vec(0..3usize, 0..4).prop_map(|c| json!(c)),
            1 => Just(json!(vec![1_000_000_000usize; d])),
        ];
        let query = (
            prop_oneof![Just(Value::Null), (0..30usize).prop_map(|k| json!(k))],
            prop_oneof![Just(Value::Null), number()],
            prop_oneof![Just(Value::Null), number()],
            prop_oneof![Just(Value::Null), prop::collection::vec(-3..3i64, 0..3).prop_map(|k| json!(k))],
            prop_oneof![Just(Value::Null), prop::collection::vec(coords(d), 0..4).prop_map(Value::Array)],
            prop::sample::select(vec!["exact", "euclidean", "zero", "astar"]),
        )
            .prop_map(|(k, eps, max_cost, target, same, h)| {
                let mut q = json!({"heuristic": h, "max_expansions": 200_000});
                for (name, v) in [("k", k), ("epsilon", eps), ("max_cost", max_cost), ("target", target), ("same_class_as", same)] {
                    if !v.is_null() {
                        q[name] = v;
                    }
                }
                q
            });
        let time = prop_oneof![
            2 => Just(Value::Null),
            1 => (prop_oneof![10 => 2..8usize, 1 => 0..2usize], positive(), positive())
                .prop_map(|(s, dt, w)| json!({"steps": s, "dt": dt, "weight": w})),
        ];
        (time, any::<u64>()).prop_flat_map(move |(time, _)| {
            let timed = !time.is_null();
            (
                prop_oneof![20 => Just(json!(vec![0.0; d])), 1 => coords(d)],
                prop_oneof![20 => Just(json!(vec![8.0; d])), 1 => coords(d)],
                cells.clone(),
                prop::sample::select(vec!["full", "axis"]),
                prop_oneof![3 => Just(json!(0.0)), 1 => (0..4i32).prop_map(|r| json!(f64::from(r) / 4.0))],
                (prop::collection::vec(obstacle(d, timed), 0..4), 0..6usize),
                prop_oneof![3 => Just(json!(vec![0.5; d])), 1 => coords(d)],
                prop_oneof![3 => Just(json!(vec![7.5; d])), 1 => coords(d)],
                query.clone(),
                Just(time),
            )
        })
            .prop_map(|(min, max, cells, conn, rr, (obs, mode), start, goal, query, time)| {
                let mut s = json!({
                    "workspace": {"min": min, "max": max},
                    "grid": {"cells": cells, "connectivity": conn},
                    "robot_radius": rr, "obstacles": obs,
                    "start": start, "goal": goal, "query": query,
                });
                // Collision and skeleton methods: mostly the defaults.
                match mode {
                    1 => s["collision"] = json!("swept"),
                    2 => s["skeleton"] = json!("voxel"),
                    3 => s["skeleton"] = json!("primitive"),
                    4 => {
                        s["collision"] = json!("swept");
                        s["skeleton"] = json!("voxel");
                    }
                    _ => {}
                }
                if !time.is_null() {
                    s["time"] = time;
                }
                s
            })
    })
}

/// A χ input: singularities (points, polylines, simplices) and chains in R^d, d = 2 … 4,
/// with nasty coordinates, repeated vertices and open loops among them.
pub fn chi_input() -> impl Strategy<Value = Value> {
    (2..=4usize).prop_flat_map(|d| {
        let pts = move |n: std::ops::Range<usize>| prop::collection::vec(coords(d), n);
        let sing = prop_oneof![
            2 => (pts(1..2), prop_oneof![Just(json!(1)), number()]).prop_map(|(p, s)| json!({"points": p, "sign": s})),
            3 => (pts(0..7), any::<bool>()).prop_map(|(p, c)| json!({"polyline": p, "closed": c})),
            1 => prop::collection::vec(pts(1..4), 0..4).prop_map(|s| json!({"simplices": s})),
            1 => Just(json!({})),
        ];
        let chain = prop_oneof![
            4 => (pts(0..7), any::<bool>()).prop_map(|(p, c)| json!({"polyline": p, "closed": c})),
            1 => prop::collection::vec(pts(1..4), 0..4).prop_map(|s| json!({"simplices": s})),
        ];
        (prop::collection::vec(sing, 0..3), prop::collection::vec(chain, 0..3))
            .prop_map(|(s, c)| json!({"singularities": s, "chains": c}))
    })
}

/// Clamps the lattice and the search of a parsed scene so that one case stays cheap, keeping
/// sizes the planner must refuse (over its cell cap) as they are.
pub fn keep_cheap(v: &mut Value) {
    if let Some(cells) = v.pointer_mut("/grid/cells").and_then(Value::as_array_mut) {
        let total = cells
            .iter()
            .map(|c| c.as_u64().unwrap_or(1))
            .fold(1u64, u64::saturating_mul);
        if (4096..=100_000_000).contains(&total) {
            for c in cells.iter_mut() {
                if c.as_u64().is_some_and(|n| n > 12) {
                    *c = json!(12);
                }
            }
        }
    }
    if let Some(steps) = v.pointer_mut("/time/steps")
        && steps.as_u64().is_some_and(|s| s > 12)
    {
        *steps = json!(12);
    }
    if let Some(q) = v.get_mut("query").and_then(Value::as_object_mut) {
        let capped = q
            .get("max_expansions")
            .and_then(Value::as_u64)
            .is_some_and(|x| x <= 200_000);
        if !capped {
            q.insert("max_expansions".into(), json!(200_000));
        }
    }
}
