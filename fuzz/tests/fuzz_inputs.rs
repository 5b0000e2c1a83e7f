//! Fuzz harnesses (proptest-driven, bounded): the scene parser and planner, the `chi` input
//! parser, and singularity validation, fed mutated corpus files (`fuzz/corpus`,
//! `examples/`) and structured inputs built from nasty numbers. Each input must give either
//! a result that satisfies the invariants below or a one-line error — never a panic.
//!
//! Every plan is verified (χ integrated afresh along each returned path against its key).
//!
//! `cargo test` runs 200 cases per harness; CI runs more (`CHI_FUZZ_CASES`, with
//! `CHI_FUZZ_SECONDS` to bound the time and `CHI_FUZZ_MIN_CASES` the fewest that must run;
//! each harness prints how many did). A failure prints the shrunk input; it becomes a
//! regression test in `tests/regression/` before it is fixed. A slow case fails its harness;
//! a hang or an abort (which no harness can catch) leaves its input in `target/fuzz-slow/`
//! or in the file `CHI_FUZZ_LAST` names.

use chi_fuzz as support;

use chi_core::prelude::*;
use chi_plan::output::PlanOut;
use chi_plan::session::AnyPlanner;
use chi_plan::{InputError, chi_command, scene};
use proptest::prelude::*;
use serde_json::Value;

/// A one-line, non-empty message.
fn one_line(e: &InputError) -> Result<(), TestCaseError> {
    let m = e.to_string();
    prop_assert!(
        !m.trim().is_empty() && !m.contains('\n'),
        "bad message {m:?}"
    );
    Ok(())
}

/// What every returned plan must satisfy. (χ of each class is checked by the planner's
/// `verify`, turned on for every case: χ integrated afresh along the returned polyline
/// must match the class key, so a wrong key fails the case.)
fn plan_invariants(out: &PlanOut, exact_order: bool) -> Result<(), TestCaseError> {
    let mut keys = std::collections::HashSet::new();
    for (i, c) in out.classes.iter().enumerate() {
        prop_assert!(c.cost.is_finite() && c.cost >= 0.0);
        prop_assert!(!c.path.is_empty());
        prop_assert!(c.path.iter().flatten().all(|x| x.is_finite()));
        prop_assert!(
            keys.insert(c.class.clone()),
            "class {:?} returned twice",
            c.class
        );
        prop_assert_eq!(c.chi.len(), c.class.len());
        prop_assert!(c.chi.iter().all(|x| x.is_finite()));
        if exact_order && i > 0 {
            let prev = out.classes[i - 1].cost;
            prop_assert!(c.cost >= prev - 1e-9 * (1.0 + prev), "costs out of order");
        }
    }
    Ok(())
}

/// Parses, builds and plans `text`; checks the outcome.
fn run_scene(text: &[u8]) -> Result<(), TestCaseError> {
    let Ok(text) = std::str::from_utf8(text) else {
        return Ok(()); // the CLI and the skins take UTF-8 text (the C ABI checks it)
    };
    // Clamp sizes in the JSON tree when it is one, then parse as a user's text would be.
    let text = match serde_json::from_str::<Value>(text) {
        Ok(mut v) => {
            support::keep_cheap(&mut v);
            v.to_string()
        }
        Err(_) => text.to_string(),
    };
    let _case = support::note_input(text.as_bytes());
    let spec = match scene::parse(&text) {
        Ok(s) => s,
        Err(e) => return one_line(&e),
    };
    let mut planner = match AnyPlanner::new(&spec) {
        Ok(p) => p,
        Err(e) => return one_line(&e),
    };
    let mut query = spec.query.clone();
    query.verify = Some(true);
    match planner.plan(&spec.start, &spec.goal, &query) {
        Ok(out) => plan_invariants(&out, spec.query.epsilon.is_none_or(|e| e <= 1.0)),
        // χ recomputed from a returned path disagrees with its key: a bug, never an answer.
        // (A path χ whose quadrature did not converge cannot confirm anything; that is
        // reported as an error too, and is not a wrong answer.)
        Err(e) if e.path == "verify" && e.kind != chi_plan::ErrorKind::NotConverged => {
            Err(TestCaseError::fail(format!("verify failed: {e}")))
        }
        Err(e) => one_line(&e),
    }
}

/// Parses and evaluates a `chi` input; checks the outcome.
fn run_chi(text: &[u8]) -> Result<(), TestCaseError> {
    let Ok(text) = std::str::from_utf8(text) else {
        return Ok(());
    };
    let _case = support::note_input(text.as_bytes());
    let input = match chi_command::parse(text) {
        Ok(i) => i,
        Err(e) => return one_line(&e),
    };
    match chi_command::run(&input, &ChiOptions::default()) {
        Ok(out) => {
            prop_assert_eq!(out.chi.len(), input.chains.len());
            for (row, err) in out.chi.iter().zip(&out.error) {
                prop_assert_eq!(row.len(), input.singularities.len());
                prop_assert!(row.iter().all(|x| x.is_finite()), "χ {row:?}");
                prop_assert!(
                    err.iter().all(|x| x.is_finite() && *x >= 0.0),
                    "error {err:?}"
                );
            }
            Ok(())
        }
        Err(e) => one_line(&e),
    }
}

#[test]
fn scene_files_under_mutation() {
    support::run_harness(
        "scene_files_under_mutation",
        support::mutated(scene_corpus().len()),
        |(i, edits)| {
            run_scene(&support::mutate(
                &scene_corpus()[i],
                &edits,
                support::scene_words(),
            ))
        },
    );
}

#[test]
fn structured_scenes() {
    support::run_harness("structured_scenes", support::scene(), |s| {
        run_scene(s.to_string().as_bytes())
    });
}

#[test]
fn chi_inputs_under_mutation() {
    support::run_harness(
        "chi_inputs_under_mutation",
        support::mutated(chi_corpus().len()),
        |(i, edits)| {
            run_chi(&support::mutate(
                &chi_corpus()[i],
                &edits,
                support::chi_words(),
            ))
        },
    );
}

#[test]
fn structured_chi_inputs() {
    support::run_harness("structured_chi_inputs", support::chi_input(), |s| {
        run_chi(s.to_string().as_bytes())
    });
}

/// Singularity validation straight through the library: random simplices of mixed size
/// with nasty coordinates. Whatever `Singularity::new` accepts, class keys and χ of a
/// segment must handle without panicking, and give finite values or an error.
#[test]
fn singularity_validation() {
    let strategy = (
        prop::collection::vec(
            prop::collection::vec(prop::collection::vec(nasty(), 3..=3), 1..4),
            0..6,
        ),
        prop::collection::vec(prop::collection::vec(nasty(), 3..=3), 2..=2),
    );
    support::run_harness("singularity_validation", strategy, |(simplices, seg)| {
        let pt = |v: &Vec<f64>| Point::<3>::new(v[0], v[1], v[2]);
        let s: Vec<Simplex<3>> = simplices
            .iter()
            .map(|t| Simplex::new(t.iter().map(pt).collect()))
            .collect();
        let Ok(sing) = Singularity::new(s) else {
            return Ok(());
        };
        let Ok(keys) = ClassKeys::new(std::slice::from_ref(&sing), KeyOptions::default()) else {
            return Ok(());
        };
        let path = [pt(&seg[0]), pt(&seg[1])];
        if let Ok(k) = keys.path_key(&path) {
            prop_assert_eq!(k.len(), 1);
        }
        if let Ok(c) = Chain::polyline(&path, false)
            && let Ok(v) = chi(&c, std::slice::from_ref(&sing), &ChiOptions::default())
        {
            prop_assert!(
                v.iter()
                    .all(|e| e.value.is_finite() || e.error.is_infinite())
            );
        }
        Ok(())
    });
}

/// A coordinate: mostly small integers and halves (so that vertices repeat and simplices
/// degenerate), sometimes a nasty value.
fn nasty() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => (-2..3i32).prop_map(f64::from),
        2 => (-4..5i32).prop_map(|x| f64::from(x) / 2.0),
        1 => prop::sample::select(vec![1e-12, -1e-300, 1e300, 1e9, -1e9, 1e-9, f64::NAN, f64::INFINITY]),
    ]
}

use support::{chi_corpus, scene_corpus};

/// The derived words of both formats name what their documentation (README, "Scene
/// format" and `chi-plan chi`) lists: every obstacle type, collision rule, skeletoniser,
/// connectivity and heuristic, and the χ input's singularity and chain forms. The hand list
/// this replaced had drifted (no `mesh`, `convex`, `voxels` or `swept`).
#[test]
fn the_mutation_words_cover_both_formats() {
    let scene = support::scene_words();
    for w in [
        "ball",
        "box",
        "capsule",
        "torus",
        "tube",
        "mesh",
        "convex",
        "voxels",
        "map",
        "cell-centre",
        "swept",
        "auto",
        "primitive",
        "voxel",
        "full",
        "axis",
        "octile",
        "exact",
        "workspace",
        "grid",
        "obstacles",
        "query",
        "time",
        "motion",
        "robot_radius",
    ] {
        assert!(
            scene.iter().any(|s| s == w),
            "scene words lack {w:?}: {scene:?}"
        );
    }
    let chi = support::chi_words();
    for w in [
        "singularities",
        "chains",
        "polyline",
        "closed",
        "simplices",
        "points",
        "sign",
    ] {
        assert!(chi.iter().any(|s| s == w), "chi words lack {w:?}: {chi:?}");
    }
}
