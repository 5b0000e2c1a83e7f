//! The C ABI called directly: bad input through every entry point is a status and a message,
//! never a crash; results match the Rust API; χ of given polylines is the linking number.
#![expect(
    clippy::undocumented_unsafe_blocks,
    reason = "every call here passes live handles and arrays as long as their counts say"
)]

use std::ffi::{CStr, CString};
use std::ptr;

use chi_ffi::*;

fn message(e: *mut ChiError) -> String {
    // SAFETY: e is from the library (or NULL).
    let m = unsafe { CStr::from_ptr(chi_error_message(e)) }
        .to_string_lossy()
        .into_owned();
    // SAFETY: freed once.
    unsafe { chi_error_free(e) };
    m
}

const SCENE: &str = r#"{ "workspace": {"min": [0, 0], "max": [10, 10]}, "grid": {"cells": [20, 20]},
    "obstacles": [{"type": "ball", "center": [5.25, 5.25], "radius": 1.5}],
    "start": [1, 5], "goal": [9, 5] }"#;

fn planner() -> *mut ChiPlanner {
    let text = CString::new(SCENE).unwrap();
    let mut err = ptr::null_mut();
    // SAFETY: valid string and out-pointer.
    let p = unsafe { chi_planner_new_from_json(text.as_ptr(), &raw mut err) };
    assert!(!p.is_null() && err.is_null());
    p
}

#[test]
#[expect(
    clippy::too_many_lines,
    reason = "one case per entry point, in sequence"
)]
fn bad_input_is_an_error_code_with_a_message() {
    let mut err = ptr::null_mut();
    // Malformed JSON, NULL JSON.
    let bad = CString::new("{\"workspace\": ").unwrap();
    // SAFETY: valid arguments.
    let p = unsafe { chi_planner_new_from_json(bad.as_ptr(), &raw mut err) };
    assert!(p.is_null());
    // SAFETY: err is live.
    assert_eq!(unsafe { chi_error_status(err) }, ChiStatus::InvalidInput);
    assert!(message(err).contains("EOF"));
    // SAFETY: NULL is allowed and reported.
    let p = unsafe { chi_planner_new_from_json(ptr::null(), &raw mut err) };
    assert!(p.is_null());
    assert_eq!(message(err), "scene_json is NULL");

    let p = planner();
    let (start, goal) = ([1.0, 5.0], [9.0, 5.0]);
    let mut out = ptr::null_mut();
    // NaN start.
    let nan = [f64::NAN, 5.0];
    // SAFETY: valid pointers (q NULL means the default query).
    let s = unsafe {
        chi_plan(
            p,
            nan.as_ptr(),
            goal.as_ptr(),
            ptr::null(),
            &raw mut out,
            &raw mut err,
        )
    };
    assert_eq!(s, ChiStatus::InvalidInput);
    assert!(out.is_null());
    assert!(message(err).starts_with("start"));
    // Null handle, null goal, null out.
    // SAFETY: NULLs are reported, not dereferenced.
    let s = unsafe {
        chi_plan(
            ptr::null_mut(),
            start.as_ptr(),
            goal.as_ptr(),
            ptr::null(),
            &raw mut out,
            &raw mut err,
        )
    };
    assert_eq!(s, ChiStatus::NullPointer);
    assert_eq!(message(err), "planner is NULL");
    // SAFETY: as above.
    let s = unsafe {
        chi_plan(
            p,
            start.as_ptr(),
            ptr::null(),
            ptr::null(),
            &raw mut out,
            &raw mut err,
        )
    };
    assert_eq!(s, ChiStatus::NullPointer);
    assert_eq!(message(err), "goal is NULL");
    // SAFETY: as above; err NULL is allowed too.
    let s = unsafe {
        chi_plan(
            p,
            start.as_ptr(),
            goal.as_ptr(),
            ptr::null(),
            ptr::null_mut(),
            ptr::null_mut(),
        )
    };
    assert_eq!(s, ChiStatus::NullPointer);
    // k = 0.
    let mut q = chi_query_default();
    q.k = 0;
    // SAFETY: valid pointers.
    let s = unsafe {
        chi_plan(
            p,
            start.as_ptr(),
            goal.as_ptr(),
            &raw const q,
            &raw mut out,
            &raw mut err,
        )
    };
    assert_eq!(s, ChiStatus::InvalidInput);
    assert_eq!(message(err), "query.k: must be at least 1");
    // Accessors on NULL and out of range; a too-small buffer.
    // SAFETY: NULL handles are allowed.
    assert_eq!(unsafe { chi_result_count(ptr::null()) }, 0);
    let mut cost = 0.0;
    // SAFETY: NULL result is reported.
    assert_eq!(
        unsafe { chi_result_cost(ptr::null(), 0, &raw mut cost) },
        ChiStatus::NullPointer
    );
    q.k = 2;
    // SAFETY: valid pointers.
    let s = unsafe {
        chi_plan(
            p,
            start.as_ptr(),
            goal.as_ptr(),
            &raw const q,
            &raw mut out,
            &raw mut err,
        )
    };
    assert_eq!(s, ChiStatus::Ok);
    // SAFETY: out is live.
    assert_eq!(
        unsafe { chi_result_cost(out, 2, &raw mut cost) },
        ChiStatus::OutOfRange
    );
    let mut tiny = [0.0; 3];
    // SAFETY: the capacity says 3.
    assert_eq!(
        unsafe { chi_result_path_points(out, 0, tiny.as_mut_ptr(), 3) },
        ChiStatus::OutOfRange
    );
    // Moving an obstacle that does not exist; a translation of the wrong length.
    // SAFETY: valid pointers.
    let s = unsafe {
        chi_planner_set_obstacle_pose(p, 7, [1.0, 0.0].as_ptr(), 2, ptr::null(), &raw mut err)
    };
    assert_eq!(s, ChiStatus::OutOfRange);
    assert!(message(err).contains("obstacle 7 of 1"));
    // SAFETY: valid pointers.
    let s = unsafe {
        chi_planner_set_obstacle_pose(p, 0, [1.0].as_ptr(), 1, ptr::null(), &raw mut err)
    };
    assert_eq!(s, ChiStatus::InvalidInput);
    assert!(message(err).starts_with("translation"));
    // SAFETY: freed once; NULL frees are no-ops.
    unsafe {
        chi_result_free(out);
        chi_result_free(ptr::null_mut());
        chi_planner_free(p);
        chi_planner_free(ptr::null_mut());
        chi_error_free(ptr::null_mut());
    }
}

/// Two classes around the disc, symmetric; after moving the disc up, the classes still differ
/// by one winding and the costs change.
#[test]
fn plan_and_move_an_obstacle() {
    let p = planner();
    let (start, goal) = ([1.0, 5.0], [9.0, 5.0]);
    let mut q = chi_query_default();
    q.k = 2;
    let (mut out, mut err) = (ptr::null_mut(), ptr::null_mut());
    // SAFETY: valid pointers throughout; each result freed once.
    unsafe {
        assert_eq!(
            chi_plan(
                p,
                start.as_ptr(),
                goal.as_ptr(),
                &raw const q,
                &raw mut out,
                &raw mut err
            ),
            ChiStatus::Ok
        );
        assert_eq!(chi_result_count(out), 2);
        assert_eq!((chi_result_components(out), chi_result_dim(out)), (1, 2));
        let (mut a, mut b) = (0.0, 0.0);
        chi_result_cost(out, 0, &raw mut a);
        chi_result_cost(out, 1, &raw mut b);
        assert!((a - b).abs() < 1e-9, "symmetric: {a} vs {b}");
        let (mut ka, mut kb) = ([0i64], [0i64]);
        chi_result_class_key(out, 0, ka.as_mut_ptr(), 1);
        chi_result_class_key(out, 1, kb.as_mut_ptr(), 1);
        assert_eq!((ka[0] - kb[0]).abs(), 1);
        chi_result_free(out);
        // Move the disc up by 1.5: passing below is now cheaper than above.
        assert_eq!(
            chi_planner_set_obstacle_pose(p, 0, [0.0, 1.5].as_ptr(), 2, ptr::null(), &raw mut err),
            ChiStatus::Ok
        );
        assert_eq!(
            chi_plan(
                p,
                start.as_ptr(),
                goal.as_ptr(),
                &raw const q,
                &raw mut out,
                &raw mut err
            ),
            ChiStatus::Ok
        );
        chi_result_cost(out, 0, &raw mut a);
        chi_result_cost(out, 1, &raw mut b);
        assert!(b > a + 0.5, "asymmetric now: {a} vs {b}");
        chi_result_free(out);
        chi_planner_free(p);
    }
}

/// χ of a loop through a ring, by chi_chi: ±1 (a linking number), in the loop's direction.
#[test]
fn chi_of_given_polylines() {
    let ring: Vec<f64> = (0..64)
        .flat_map(|i| {
            let a = f64::from(i) / 64.0 * std::f64::consts::TAU;
            [a.cos(), a.sin(), 0.0]
        })
        .collect();
    let through: Vec<f64> = (0..=64)
        .flat_map(|i| {
            let a = f64::from(i) / 64.0 * std::f64::consts::TAU;
            [1.0 + a.cos(), 0.0, a.sin()]
        })
        .collect();
    let far: Vec<f64> = vec![5.0, 5.0, 0.0, 6.0, 5.0, 0.0, 6.0, 6.0, 0.0, 5.0, 5.0, 0.0];
    let chains: Vec<f64> = through.iter().chain(&far).copied().collect();
    let mut out = [0.0; 2];
    let mut err = ptr::null_mut();
    // SAFETY: the counts match the arrays.
    let s = unsafe {
        chi_chi(
            3,
            ring.as_ptr(),
            [64usize].as_ptr(),
            1,
            chains.as_ptr(),
            [65usize, 4].as_ptr(),
            2,
            out.as_mut_ptr(),
            &raw mut err,
        )
    };
    assert_eq!(s, ChiStatus::Ok);
    assert!((out[0].abs() - 1.0).abs() < 1e-9, "{out:?}");
    assert!(out[1].abs() < 1e-9);
    // Dimension 7 is refused; a singularity of 2 points is degenerate.
    // SAFETY: as above.
    let s = unsafe {
        chi_chi(
            7,
            ring.as_ptr(),
            [1usize].as_ptr(),
            1,
            chains.as_ptr(),
            [1usize].as_ptr(),
            1,
            out.as_mut_ptr(),
            &raw mut err,
        )
    };
    assert_eq!(s, ChiStatus::InvalidInput);
    assert!(message(err).starts_with("dim"));
    // SAFETY: as above.
    let s = unsafe {
        chi_chi(
            3,
            ring.as_ptr(),
            [2usize].as_ptr(),
            1,
            chains.as_ptr(),
            [65usize].as_ptr(),
            1,
            out.as_mut_ptr(),
            &raw mut err,
        )
    };
    assert_eq!(s, ChiStatus::InvalidInput);
    assert!(message(err).starts_with("singularities[0]"));
}

/// The shortest path around a disc of radius `r` centred at `c` from `a` to `b`, passing on
/// the side `side` (+1: left of a → b): tangent, arc, tangent.
fn around_disc(a: [f64; 2], b: [f64; 2], c: [f64; 2], r: f64, side: f64) -> f64 {
    let d = |p: [f64; 2]| ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt();
    let (da, db) = (d(a), d(b));
    let ang = |p: [f64; 2]| (p[1] - c[1]).atan2(p[0] - c[0]);
    // The angle swept around the centre from a's to b's direction on the chosen side.
    let mut sweep = side * (ang(b) - ang(a));
    while sweep < 0.0 {
        sweep += std::f64::consts::TAU;
    }
    let sweep = std::f64::consts::TAU - sweep;
    let arc = sweep - (r / da).acos() - (r / db).acos();
    (da * da - r * r).sqrt() + (db * db - r * r).sqrt() + r * arc.max(0.0)
}

/// `smooth` through the C ABI: each class keeps its key, its cost is the smoothed length
/// (never more than `chi_result_lattice_cost`, never less than the true shortest path of its
/// class around the disc), and the lattice cost is the unsmoothed query's cost.
#[test]
fn smoothing_through_the_abi_shortens_within_the_class() {
    let p = planner();
    let (start, goal) = ([1.0, 5.0], [9.0, 5.0]);
    let run = |smooth: bool| {
        let mut q = chi_query_default();
        q.k = 2;
        q.smooth = smooth;
        let (mut out, mut err) = (ptr::null_mut(), ptr::null_mut());
        let mut rows = Vec::new();
        // SAFETY: valid pointers throughout; the result freed once.
        unsafe {
            let st = chi_plan(
                p,
                start.as_ptr(),
                goal.as_ptr(),
                &raw const q,
                &raw mut out,
                &raw mut err,
            );
            assert_eq!(st, ChiStatus::Ok);
            for i in 0..chi_result_count(out) {
                let (mut cost, mut lattice) = (0.0, 0.0);
                let mut key = [0i64];
                chi_result_cost(out, i, &raw mut cost);
                chi_result_lattice_cost(out, i, &raw mut lattice);
                chi_result_class_key(out, i, key.as_mut_ptr(), 1);
                rows.push((key[0], cost, lattice));
            }
            chi_result_free(out);
        }
        rows.sort_by_key(|r| r.0);
        rows
    };
    let (plain, smooth) = (run(false), run(true));
    assert_eq!(plain.len(), 2);
    assert_eq!(smooth.len(), 2);
    for ((kp, cp, lp), (ks, cs, ls)) in plain.iter().zip(&smooth) {
        assert_eq!(kp, ks, "same classes");
        assert!(
            (cp - lp).abs() < 1e-12,
            "unsmoothed: lattice cost is the cost"
        );
        assert!(
            (ls - cp).abs() < 1e-9,
            "smoothed lattice cost {ls} is the plain cost {cp}"
        );
        assert!(cs < ls, "smoothing shortened {ls} to {cs}");
    }
    // The two sides: the analytic shortest lengths bound the smoothed costs from below.
    let sides = [
        around_disc(start, goal, [5.25, 5.25], 1.5, 1.0),
        around_disc(start, goal, [5.25, 5.25], 1.5, -1.0),
    ];
    let (lo, hi) = (sides[0].min(sides[1]), sides[0].max(sides[1]));
    let (mut a, mut b) = (smooth[0].1, smooth[1].1);
    if a > b {
        std::mem::swap(&mut a, &mut b);
    }
    assert!(
        a >= lo - 1e-9 && b >= hi - 1e-9,
        "{a}, {b} vs shortest {lo}, {hi}"
    );
    assert!(b < hi * 1.05, "{b} within 5 % of {hi} on a 20² grid");
    // SAFETY: p live, freed once.
    unsafe { chi_planner_free(p) };
}

/// Keys and costs of every class `chi_plan` returns for `scene` with the default C query.
fn plan_default(scene: &str) -> Vec<(i64, f64)> {
    let text = CString::new(scene).unwrap();
    let mut err = ptr::null_mut();
    let (start, goal) = ([1.0, 5.0], [9.0, 5.0]);
    let mut rows = Vec::new();
    unsafe {
        let p = chi_planner_new_from_json(text.as_ptr(), &raw mut err);
        assert!(!p.is_null(), "{}", message(err));
        let q = chi_query_default();
        let mut out = ptr::null_mut();
        let s = chi_plan(
            p,
            start.as_ptr(),
            goal.as_ptr(),
            &raw const q,
            &raw mut out,
            &raw mut err,
        );
        assert_eq!(s, ChiStatus::Ok);
        for i in 0..chi_result_count(out) {
            let (mut key, mut cost) = ([0i64], 0.0);
            chi_result_class_key(out, i, key.as_mut_ptr(), 1);
            chi_result_cost(out, i, &raw mut cost);
            rows.push((key[0], cost));
        }
        chi_result_free(out);
        chi_planner_free(p);
    }
    rows
}

#[test]
fn unset_query_fields_keep_the_scenes_query() {
    // A NULL target in the C query used to clear the scene's query.target (and an INFINITY
    // max_cost its query.max_cost), while a NULL forbidden kept the scene's: the C query now
    // overrides only what it sets, as the Python overrides do.
    let all = plan_default(SCENE);
    assert!(all.len() >= 3, "{all:?}");
    let with_query =
        |query: &str| SCENE.replacen("\"start\"", &format!("\"query\": {query}, \"start\""), 1);
    let (key, cost) = all[1];
    let only = plan_default(&with_query(&format!("{{\"target\": [{key}]}}")));
    assert_eq!(only.len(), 1, "{only:?}");
    assert_eq!(only[0].0, key);
    assert!((only[0].1 - cost).abs() < 1e-9);
    let cheap = plan_default(&with_query(&format!(
        "{{\"max_cost\": {}}}",
        all[1].1 + 1e-6
    )));
    let within = all.iter().filter(|c| c.1 <= all[1].1 + 1e-6).count();
    assert_eq!(cheap.len(), within, "{cheap:?}");
}
