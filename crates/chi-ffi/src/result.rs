//! Reading a [`ChiResult`]: counts, each class's cost, χ, key and path, and freeing it.

use std::ffi::c_char;
use std::ptr;

use super::{ChiError, ChiResult, ChiStatus, error, guard, null};

/// Number of classes in a result (0 for NULL).
///
/// # Safety
/// `r` NULL or live.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn chi_result_count(r: *const ChiResult) -> usize {
    // SAFETY: NULL or live.
    unsafe { r.as_ref() }.map_or(0, |r| r.out.classes.len())
}

/// Entries of each χ vector and class key: the number of singularity components (0 for NULL).
///
/// # Safety
/// `r` NULL or live.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn chi_result_components(r: *const ChiResult) -> usize {
    // SAFETY: NULL or live.
    unsafe { r.as_ref() }.map_or(0, |r| r.components)
}

/// Coordinates per path point (2, 3, or 4 with time; 0 for NULL).
///
/// # Safety
/// `r` NULL or live.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn chi_result_dim(r: *const ChiResult) -> usize {
    // SAFETY: NULL or live.
    unsafe { r.as_ref() }.map_or(0, |r| r.dim)
}

/// Why the search stopped, as a NUL-terminated string owned by the result (`found_k`,
/// `exhausted`, `max_cost`, `max_expansions`, `memory_cap`, `time_limit`), or NULL for NULL.
///
/// # Safety
/// `r` NULL or live; the string lives as long as `r`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn chi_result_stop_reason(r: *const ChiResult) -> *const c_char {
    // SAFETY: NULL or live.
    match unsafe { r.as_ref() } {
        None => ptr::null(),
        Some(r) => r.stop.as_ptr(),
    }
}

/// Class `i` of `r`, or an error.
///
/// # Safety
/// `r` NULL or live.
unsafe fn class<'a>(r: *const ChiResult, i: usize) -> Result<(&'a ChiResult, usize), ChiError> {
    // SAFETY: NULL or live.
    let r = unsafe { r.as_ref() }.ok_or_else(|| null("result"))?;
    if i >= r.out.classes.len() {
        return Err(error(
            ChiStatus::OutOfRange,
            &format!("index: class {i} of {}", r.out.classes.len()),
        ));
    }
    Ok((r, i))
}

/// Writes `values` to `out` (capacity `cap`).
///
/// # Safety
/// `out` NULL or `cap` writable elements.
pub(crate) unsafe fn write<T: Copy>(
    values: &[T],
    out: *mut T,
    cap: usize,
    what: &str,
) -> Result<(), ChiError> {
    if out.is_null() {
        return Err(null(what));
    }
    if cap < values.len() {
        return Err(error(
            ChiStatus::OutOfRange,
            &format!(
                "capacity: {what} needs {} elements, got {cap}",
                values.len()
            ),
        ));
    }
    // SAFETY: out has cap ≥ len writable elements; the regions cannot overlap (ours is Rust's).
    unsafe { ptr::copy_nonoverlapping(values.as_ptr(), out, values.len()) };
    Ok(())
}

/// The cost of class `i` into `*out`.
///
/// # Safety
/// `r` NULL or live; `out` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn chi_result_cost(
    r: *const ChiResult,
    i: usize,
    out: *mut f64,
) -> ChiStatus {
    guard(ptr::null_mut(), || {
        // SAFETY: as documented.
        let (r, i) = unsafe { class(r, i) }?;
        // SAFETY: out NULL or one writable double.
        unsafe { write(&[r.out.classes[i].cost], out, 1, "out") }
    })
}

/// The lattice cost of class `i` into `*out`: the cost of the path the search found before
/// smoothing (equal to [`chi_result_cost`] when the query did not smooth).
///
/// # Safety
/// `r` NULL or live; `out` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn chi_result_lattice_cost(
    r: *const ChiResult,
    i: usize,
    out: *mut f64,
) -> ChiStatus {
    guard(ptr::null_mut(), || {
        // SAFETY: as documented.
        let (r, i) = unsafe { class(r, i) }?;
        let c = &r.out.classes[i];
        // SAFETY: out NULL or one writable double.
        unsafe { write(&[c.lattice_cost.unwrap_or(c.cost)], out, 1, "out") }
    })
}

/// χ of class `i` (one value per component) into `out` (capacity `cap` doubles).
///
/// # Safety
/// `r` NULL or live; `out` NULL or `cap` writable doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn chi_result_chi(
    r: *const ChiResult,
    i: usize,
    out: *mut f64,
    cap: usize,
) -> ChiStatus {
    guard(ptr::null_mut(), || {
        // SAFETY: as documented.
        let (r, i) = unsafe { class(r, i) }?;
        // SAFETY: as documented.
        unsafe { write(&r.out.classes[i].chi, out, cap, "out") }
    })
}

/// The integer class key of class `i` into `out` (capacity `cap`).
///
/// # Safety
/// `r` NULL or live; `out` NULL or `cap` writable int64s.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn chi_result_class_key(
    r: *const ChiResult,
    i: usize,
    out: *mut i64,
    cap: usize,
) -> ChiStatus {
    guard(ptr::null_mut(), || {
        // SAFETY: as documented.
        let (r, i) = unsafe { class(r, i) }?;
        // SAFETY: as documented.
        unsafe { write(&r.out.classes[i].class, out, cap, "out") }
    })
}

/// The number of points of class `i`'s path into `*out`.
///
/// # Safety
/// `r` NULL or live; `out` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn chi_result_path_len(
    r: *const ChiResult,
    i: usize,
    out: *mut usize,
) -> ChiStatus {
    guard(ptr::null_mut(), || {
        // SAFETY: as documented.
        let (r, i) = unsafe { class(r, i) }?;
        // SAFETY: out NULL or one writable size_t.
        unsafe { write(&[r.out.classes[i].path.len()], out, 1, "out") }
    })
}

/// The points of class `i`'s path, flat (path_len × dim doubles), into `out` (capacity `cap`).
///
/// # Safety
/// `r` NULL or live; `out` NULL or `cap` writable doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn chi_result_path_points(
    r: *const ChiResult,
    i: usize,
    out: *mut f64,
    cap: usize,
) -> ChiStatus {
    guard(ptr::null_mut(), || {
        // SAFETY: as documented.
        let (r, i) = unsafe { class(r, i) }?;
        let flat: Vec<f64> = r.out.classes[i].path.iter().flatten().copied().collect();
        // SAFETY: as documented.
        unsafe { write(&flat, out, cap, "out") }
    })
}

/// Frees a result (NULL is ignored).
///
/// # Safety
/// `r` NULL or from [`chi_plan()`](crate::chi_plan), not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn chi_result_free(r: *mut ChiResult) {
    if !r.is_null() {
        // SAFETY: from Box::into_raw in chi_plan, freed once.
        drop(unsafe { Box::from_raw(r) });
    }
}
