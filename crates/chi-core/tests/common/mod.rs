//! Helpers shared by chi-core's test binaries.

use chi_core::prelude::Point;
use proptest::prelude::*;

/// Integer points in [lo, hi]^D, `n` of them.
pub fn int_points<const D: usize>(
    lo: i32,
    hi: i32,
    n: std::ops::Range<usize>,
) -> impl Strategy<Value = Vec<Point<D>>> {
    prop::collection::vec(prop::collection::vec(lo..=hi, D), n).prop_map(|vs| {
        vs.into_iter()
            .map(|v| Point::<D>::from_iterator(v.into_iter().map(f64::from)))
            .collect()
    })
}
