//! The calibration behind the quadrature's error estimate (README, "How it is computed"):
//! random D = 3 solid angles of parallelograms e − σ (segments in the box of the property
//! tests, at least 0.05 apart) by the general quadrature at tolerance 1e-11, against the
//! Van Oosterom–Strackee closed form. Counts the cases whose true error exceeds the
//! returned estimate, and by how much.
//!
//! `cargo test --release --test integration quadrature_calibration:: -- --nocapture` prints the README's
//! figures (20 000 cases, under a second).

use chi_core::details::simplex_distance;
use chi_core::details::{simplex_quadrature, triangle_3d};
use chi_core::prelude::Point;
use chi_core::prelude::QuadratureOptions;

/// (cases, cases whose true error exceeded the estimate, the largest true error / estimate).
fn calibrate(cases: usize, seed: u64) -> (usize, usize, f64) {
    let mut x = seed;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut pt = || {
        Point::<3>::new(
            -3.0 + 7.0 * next(),
            -2.0 + 4.5 * next(),
            -2.0 + 4.0 * next(),
        )
    };
    let opts = QuadratureOptions {
        abs_tol: 1e-11,
        rel_tol: 1e-11,
        max_regions: 40_000,
    };
    let (mut done, mut over, mut worst) = (0, 0, 0.0f64);
    while done < cases {
        let (a0, a1, b0, b1) = (pt(), pt(), pt(), pt());
        if simplex_distance(&[a0, a1], &[b0, b1]) <= 0.05 {
            continue;
        }
        done += 1;
        let (p1, p2, p3, p4) = (a0 - b0, a0 - b1, a1 - b1, a1 - b0);
        let exact = triangle_3d(&p1, &p2, &p3) + triangle_3d(&p1, &p3, &p4);
        let q = simplex_quadrature(&[p1, p2, p3], &opts) + simplex_quadrature(&[p1, p3, p4], &opts);
        assert!(q.converged);
        let err = (q.value - exact).abs();
        if err > q.error {
            over += 1;
            worst = worst.max(err / q.error);
        }
    }
    (done, over, worst)
}

#[test]
fn the_error_estimate_holds_on_random_solid_angles() {
    let (n, over, worst) = calibrate(20_000, 0x5eed_1234_abcd_0002);
    println!(
        "{n} solid angles: the true error exceeded the estimate in {over}, by at most {worst:.2}×"
    );
    // The README states 1 case, by 1.81× (this seed); a regression of the estimator shows as
    // more cases or a larger factor.
    assert!(
        over <= 2 && worst <= 5.0,
        "{over} of {n} exceeded, worst {worst:.2}×"
    );
}
