//! A harness's budget and watch: how many cases, until when, which case is in flight (so
//! that a hang or an abort leaves its input behind), and the runner that enforces them.

use proptest::prelude::*;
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
        let dir = crate::root().join("target").join("fuzz-slow");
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
/// a regression test in `tests/integration/regression/` instead).
pub fn config() -> ProptestConfig {
    ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        max_shrink_iters: 2000,
        ..ProptestConfig::default()
    }
}
