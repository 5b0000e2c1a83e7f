//! Fuzz harness for the C ABI (proptest-driven, bounded like `fuzz/tests/fuzz_inputs.rs`): scene
//! texts under mutation and structured scenes go through `chi_planner_new_from_json`, then
//! random queries (NaN points, k = 0, inconsistent key lengths, bad indices, small buffers)
//! through `chi_plan`, the result accessors and `chi_planner_set_obstacle_pose`; random
//! polylines through `chi_chi`. Every call must return a status other than
//! `CHI_STATUS_INTERNAL` (a caught panic) with a one-line message, and every array the
//! harness hands over is as long as the counts say (the ABI's contract), so that a failure
//! here is the library's fault.
#![expect(
    clippy::undocumented_unsafe_blocks,
    reason = "every call passes live handles, NULL, or arrays as long as their counts say"
)]

use chi_fuzz as support;

use std::ffi::{CStr, CString, c_char};
use std::ptr;

use chi_ffi::*;
use proptest::prelude::*;

/// Checks a status and its error: never a caught panic; a one-line message when not OK.
fn check(status: ChiStatus, err: *mut ChiError) -> Result<(), TestCaseError> {
    prop_assert_ne!(status, ChiStatus::Internal);
    if status == ChiStatus::Ok {
        prop_assert!(err.is_null());
        return Ok(());
    }
    prop_assert!(!err.is_null(), "status {status:?} without an error");
    prop_assert_eq!(unsafe { chi_error_status(err) }, status);
    let m = unsafe { CStr::from_ptr(chi_error_message(err)) }
        .to_string_lossy()
        .into_owned();
    unsafe { chi_error_free(err) };
    prop_assert!(
        !m.trim().is_empty() && !m.contains('\n'),
        "bad message {m:?}"
    );
    Ok(())
}

/// A random query: every field from the nasty numbers, arrays with their own lengths.
#[derive(Debug, Clone)]
struct Q {
    k: usize,
    epsilon: f64,
    max_cost: f64,
    max_expansions: usize,
    target: Option<Vec<i64>>,
    forbidden: Option<(Vec<i64>, usize)>,
    same_class_as: Option<Vec<f64>>,
    max_seconds: f64,
}

fn float() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => (-8..40i32).prop_map(|x| f64::from(x) / 4.0),
        1 => prop::sample::select(vec![f64::NAN, f64::INFINITY, -f64::INFINITY, 1e300, -0.0, 1e-300]),
    ]
}

fn query() -> impl Strategy<Value = Q> {
    (
        (
            0..12usize,
            prop_oneof![3 => Just(1.0), 1 => float()],
            prop_oneof![3 => Just(f64::INFINITY), 1 => float()],
        ),
        prop_oneof![Just(0usize), 1..5000usize],
        prop::option::of(prop::collection::vec(-2..3i64, 0..4)),
        prop::option::of((prop::collection::vec(-2..3i64, 0..8), 0..4usize)),
        prop::option::of(prop::collection::vec(float(), 0..12)),
        prop_oneof![3 => Just(f64::INFINITY), 1 => float()],
    )
        .prop_map(
            |(
                (k, epsilon, max_cost),
                max_expansions,
                target,
                forbidden,
                same_class_as,
                max_seconds,
            )| Q {
                k,
                epsilon,
                max_cost,
                max_expansions,
                target,
                forbidden,
                same_class_as,
                max_seconds,
            },
        )
}

/// One planner's life: build from `text`, plan with `q` from `start`/`goal`, read every
/// result entry through buffers of `cap` entries, move obstacle `index`, plan again.
fn run(
    text: &[u8],
    q: &Q,
    start: &[f64],
    goal: &[f64],
    cap: usize,
    index: usize,
) -> Result<(), TestCaseError> {
    let text = match serde_json::from_slice::<serde_json::Value>(text) {
        Ok(mut v) => {
            support::keep_cheap(&mut v);
            v.to_string().into_bytes()
        }
        Err(_) => text.to_vec(),
    };
    let _case = support::note_input(&text);
    // A C string ends at its first NUL.
    let cut: Vec<u8> = text.iter().copied().take_while(|&b| b != 0).collect();
    let c = CString::new(cut).expect("no NUL left");
    let mut err = ptr::null_mut();
    let p = unsafe { chi_planner_new_from_json(c.as_ptr(), &raw mut err) };
    if p.is_null() {
        prop_assert!(!err.is_null());
        let st = unsafe { chi_error_status(err) };
        prop_assert_ne!(st, ChiStatus::Ok);
        return check(st, err);
    }
    prop_assert!(err.is_null());
    let dim = unsafe { chi_planner_point_dim(p) };
    prop_assert!(dim == 2 || dim == 3);
    // Points of the planner's dimension, from the generated ones (the ABI reads `dim`).
    let pad =
        |v: &[f64]| -> Vec<f64> { (0..dim).map(|i| v.get(i).copied().unwrap_or(0.5)).collect() };
    let (s, g) = (pad(start), pad(goal));
    let mut cq = chi_query_default();
    cq.k = q.k;
    cq.epsilon = q.epsilon;
    cq.max_cost = q.max_cost;
    cq.max_expansions = q.max_expansions;
    cq.max_seconds = q.max_seconds;
    if let Some(t) = &q.target {
        (cq.target, cq.target_len) = (t.as_ptr(), t.len());
    }
    if let Some((f, key_len)) = &q.forbidden {
        let count = if *key_len == 0 { 1 } else { f.len() / key_len };
        let count = if *key_len == 0 && f.is_empty() {
            0
        } else {
            count
        };
        // The harness keeps its side of the contract: count · key_len entries exist.
        if count * key_len <= f.len() {
            (cq.forbidden, cq.forbidden_count, cq.key_len) = (f.as_ptr(), count, *key_len);
        }
    }
    if let Some(pts) = &q.same_class_as {
        // Space-time planners read dim + 1 values per point: hold enough for either.
        let n = pts.len() / (dim + 1);
        (cq.same_class_as, cq.same_class_as_points) = (pts.as_ptr(), n);
    }
    for _ in 0..2 {
        let mut out = ptr::null_mut();
        let mut err = ptr::null_mut();
        let st = unsafe {
            chi_plan(
                p,
                s.as_ptr(),
                g.as_ptr(),
                &raw const cq,
                &raw mut out,
                &raw mut err,
            )
        };
        check(st, err)?;
        if st == ChiStatus::Ok {
            read_all(out, cap)?;
            unsafe { chi_result_free(out) };
        } else {
            prop_assert!(out.is_null());
        }
        // Move an obstacle (maybe one that does not exist) and plan again.
        let t = vec![0.25; dim];
        let r = [0.0, 0.0, 0.3];
        let mut err = ptr::null_mut();
        let st = unsafe {
            chi_planner_set_obstacle_pose(p, index, t.as_ptr(), t.len(), r.as_ptr(), &raw mut err)
        };
        check(st, err)?;
    }
    unsafe { chi_planner_free(p) };
    Ok(())
}

/// Reads every entry of a result through buffers of `cap` entries, and one index past the end.
fn read_all(r: *mut ChiResult, cap: usize) -> Result<(), TestCaseError> {
    let n = unsafe { chi_result_count(r) };
    let m = unsafe { chi_result_components(r) };
    let d = unsafe { chi_result_dim(r) };
    let reason = unsafe { chi_result_stop_reason(r) };
    prop_assert!(!reason.is_null());
    let mut f = vec![0.0f64; cap];
    let mut k = vec![0i64; cap];
    for i in 0..=n {
        let ok_index = i < n;
        let mut cost = 0.0;
        let st = unsafe { chi_result_cost(r, i, &raw mut cost) };
        prop_assert_eq!(st == ChiStatus::Ok, ok_index);
        let st = unsafe { chi_result_chi(r, i, f.as_mut_ptr(), cap) };
        prop_assert_eq!(st == ChiStatus::Ok, ok_index && cap >= m, "chi {:?}", st);
        let st = unsafe { chi_result_class_key(r, i, k.as_mut_ptr(), cap) };
        prop_assert_eq!(st == ChiStatus::Ok, ok_index && cap >= m);
        let mut len = 0usize;
        let st = unsafe { chi_result_path_len(r, i, &raw mut len) };
        prop_assert_eq!(st == ChiStatus::Ok, ok_index);
        let st = unsafe { chi_result_path_points(r, i, f.as_mut_ptr(), cap) };
        prop_assert_eq!(st == ChiStatus::Ok, ok_index && cap >= len * d);
        // NULL buffers are refused, whatever the capacity says.
        let st = unsafe { chi_result_chi(r, i, ptr::null_mut(), cap) };
        prop_assert_ne!(st, ChiStatus::Ok);
    }
    Ok(())
}

#[test]
fn scenes_and_queries_through_the_c_abi() {
    let strategy = (
        prop_oneof![
            support::mutated(corpus().len()).prop_map(|(i, e)| support::mutate(
                &corpus()[i],
                &e,
                support::scene_words()
            )),
            support::scene().prop_map(|s| s.to_string().into_bytes()),
        ],
        query(),
        prop::collection::vec(float(), 3..=3),
        prop::collection::vec(float(), 3..=3),
        prop_oneof![Just(0usize), 1..4usize, Just(4096usize)],
        0..6usize,
    );
    support::run_harness(
        "scenes_and_queries_through_the_c_abi",
        strategy,
        |(pick, q, start, goal, cap, index)| run(&pick, &q, &start, &goal, cap, index),
    );
}

#[test]
fn polylines_through_chi_chi() {
    let strategy = (
        1..8usize,
        prop::collection::vec(prop::collection::vec(float(), 0..30), 0..3),
        prop::collection::vec(prop::collection::vec(float(), 0..30), 0..3),
        any::<bool>(),
    );
    support::run_harness(
        "polylines_through_chi_chi",
        strategy,
        |(dim, sings, chains, null_out)| {
            // Flatten, with counts in points (the harness's arrays always hold count · dim values).
            let flat = |v: &[Vec<f64>]| -> (Vec<f64>, Vec<usize>) {
                let mut pts = Vec::new();
                let mut counts = Vec::new();
                for p in v {
                    let n = p.len() / dim;
                    pts.extend_from_slice(&p[..n * dim]);
                    counts.push(n);
                }
                (pts, counts)
            };
            let (sp, sc) = flat(&sings);
            let (cp, cc) = flat(&chains);
            let mut out = vec![0.0; sc.len() * cc.len()];
            let out_ptr = if null_out {
                ptr::null_mut()
            } else {
                out.as_mut_ptr()
            };
            let mut err = ptr::null_mut();
            let st = unsafe {
                chi_chi(
                    dim,
                    sp.as_ptr(),
                    sc.as_ptr(),
                    sc.len(),
                    cp.as_ptr(),
                    cc.as_ptr(),
                    cc.len(),
                    out_ptr,
                    &raw mut err,
                )
            };
            check(st, err)?;
            if st == ChiStatus::Ok {
                prop_assert!(out.iter().all(|x| x.is_finite()), "{out:?}");
            }
            Ok(())
        },
    );
}

/// NULL everywhere a pointer goes: a status, never a crash.
#[test]
fn null_pointers_everywhere() {
    let mut err = ptr::null_mut();
    let p = unsafe { chi_planner_new_from_json(ptr::null::<c_char>(), &raw mut err) };
    assert!(p.is_null());
    check(ChiStatus::NullPointer, err).unwrap();
    let st = unsafe {
        chi_plan(
            ptr::null_mut(),
            ptr::null(),
            ptr::null(),
            ptr::null(),
            ptr::null_mut(),
            ptr::null_mut(),
        )
    };
    assert_eq!(st, ChiStatus::NullPointer);
    assert!(unsafe { chi_result_stop_reason(ptr::null()) }.is_null());
    assert_eq!(unsafe { chi_result_count(ptr::null()) }, 0);
    unsafe { chi_result_free(ptr::null_mut()) };
    unsafe { chi_planner_free(ptr::null_mut()) };
    unsafe { chi_error_free(ptr::null_mut()) };
}

fn corpus() -> &'static [String] {
    support::scene_corpus()
}
