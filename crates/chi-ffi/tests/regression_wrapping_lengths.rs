//! Regression: array lengths in `chi_query` were products computed without overflow checks
//! (`forbidden_count * key_len`, `same_class_as_points * dim`). In release builds they
//! wrapped: a `forbidden_count` of 2⁶³ with `key_len` 2 read an empty array, so the planner
//! silently forbade nothing, and `same_class_as_points` 2⁶³ + 1 in 2-D read one point and
//! planned with it. Both are now `CHI_STATUS_INVALID_INPUT` with a message naming the field.
#![expect(
    clippy::undocumented_unsafe_blocks,
    reason = "every call passes live handles; the bogus counts are the point of the test"
)]

use std::ffi::{CStr, CString};
use std::ptr;

use chi_ffi::*;

const SCENE: &str = r#"{ "workspace": {"min": [0, 0], "max": [10, 10]}, "grid": {"cells": [20, 20]},
    "obstacles": [{"type": "ball", "center": [5.25, 5.25], "radius": 1.5}],
    "start": [1, 5], "goal": [9, 5] }"#;

/// Plans with `edit` applied to the default query; the status and the error message.
fn plan_with(edit: impl FnOnce(&mut ChiQuery)) -> (ChiStatus, String) {
    let text = CString::new(SCENE).unwrap();
    let mut err = ptr::null_mut();
    let p = unsafe { chi_planner_new_from_json(text.as_ptr(), &raw mut err) };
    assert!(!p.is_null());
    let mut q = chi_query_default();
    edit(&mut q);
    let (s, g) = ([1.0, 5.0], [9.0, 5.0]);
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
    let msg = if err.is_null() {
        String::new()
    } else {
        let m = unsafe { CStr::from_ptr(chi_error_message(err)) }
            .to_string_lossy()
            .into_owned();
        unsafe { chi_error_free(err) };
        m
    };
    unsafe {
        chi_result_free(r);
        chi_planner_free(p);
    }
    (st, msg)
}

#[test]
fn a_forbidden_count_whose_length_wraps_is_refused() {
    let keys = [0i64, 0];
    let (st, msg) = plan_with(|q| {
        q.forbidden = keys.as_ptr();
        q.forbidden_count = 1 << 63;
        q.key_len = 2;
    });
    assert_eq!(st, ChiStatus::InvalidInput, "{msg}");
    assert!(msg.starts_with("query.forbidden: "), "{msg}");
}

#[test]
fn a_reference_point_count_whose_length_wraps_is_refused() {
    let point = [1.0f64, 5.0];
    let (st, msg) = plan_with(|q| {
        q.same_class_as = point.as_ptr();
        q.same_class_as_points = (1 << 63) + 1;
    });
    assert_eq!(st, ChiStatus::InvalidInput, "{msg}");
    assert!(msg.starts_with("query.same_class_as: "), "{msg}");
}

#[test]
fn a_chain_count_beyond_any_array_is_refused() {
    let counts = [2usize];
    let pts = [0.0f64, 0.0];
    let mut out = [0.0f64];
    let mut err = ptr::null_mut();
    // n_sing = 1 point singularity; n_chains huge: its count array cannot be that long.
    let st = unsafe {
        chi_chi(
            2,
            pts.as_ptr(),
            [1usize].as_ptr(),
            1,
            pts.as_ptr(),
            counts.as_ptr(),
            usize::MAX / 2,
            out.as_mut_ptr(),
            &raw mut err,
        )
    };
    assert_eq!(st, ChiStatus::InvalidInput);
    unsafe { chi_error_free(err) };
}
