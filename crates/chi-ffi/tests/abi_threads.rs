//! The C ABI from several threads at once, one planner per thread: the same costs and keys
//! as one thread alone, and no error.
#![expect(
    clippy::undocumented_unsafe_blocks,
    reason = "every call passes live handles and arrays as long as their counts say"
)]

use std::ffi::CString;
use std::ptr;

use chi_ffi::*;

fn scene(i: usize) -> String {
    format!(
        r#"{{"workspace": {{"min": [0, 0, 0], "max": [16, 16, 16]}}, "grid": {{"cells": [16, 16, 16]}},
            "obstacles": [{{"type": "torus", "center": [{}, 8, 8], "axis": [0, 0, 1], "major_radius": 3.6, "minor_radius": 0.9}}],
            "start": [1.5, 1.5, 1.5], "goal": [14.5, 14.5, 14.5]}}"#,
        7.0 + 0.5 * i as f64
    )
}

/// (cost, key) of each class, for k = 6, planned twice on one planner.
fn run(i: usize) -> Vec<(f64, i64)> {
    let text = CString::new(scene(i)).unwrap();
    let mut err = ptr::null_mut();
    let p = unsafe { chi_planner_new_from_json(text.as_ptr(), &raw mut err) };
    assert!(!p.is_null() && err.is_null());
    let mut q = chi_query_default();
    q.k = 6;
    let (s, g) = ([1.5, 1.5, 1.5], [14.5, 14.5, 14.5]);
    let mut all = Vec::new();
    for _ in 0..2 {
        let mut r = ptr::null_mut();
        let st = unsafe {
            chi_plan(
                p,
                s.as_ptr(),
                g.as_ptr(),
                &raw const q,
                &raw mut r,
                &raw mut err,
            )
        };
        assert_eq!(st, ChiStatus::Ok);
        for c in 0..unsafe { chi_result_count(r) } {
            let (mut cost, mut key) = (0.0, [0i64; 1]);
            assert_eq!(
                unsafe { chi_result_cost(r, c, &raw mut cost) },
                ChiStatus::Ok
            );
            assert_eq!(
                unsafe { chi_result_class_key(r, c, key.as_mut_ptr(), 1) },
                ChiStatus::Ok
            );
            all.push((cost, key[0]));
        }
        unsafe { chi_result_free(r) };
    }
    unsafe { chi_planner_free(p) };
    all
}

#[test]
fn c_planners_on_many_threads_agree_with_one_thread() {
    let n = 6;
    let alone: Vec<_> = (0..n).map(run).collect();
    let together: Vec<_> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..n).map(|i| s.spawn(move || run(i))).collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(alone, together);
    assert!(alone.iter().all(|v| v.len() == 12));
}
