//! The calibration behind the quadrature's error estimate (README, "How it is computed"):
//! random D = 3 solid angles of parallelograms e − σ (segments in the box of the property
//! tests, at least 0.05 apart) by the general quadrature at tolerance 1e-11, against the
//! Van Oosterom–Strackee closed form. Counts the cases whose true error exceeds the
//! returned estimate, and by how much.
//!
//! `cargo test --release --test integration quadrature_calibration:: -- --nocapture` prints the README's
//! figures (20 000 cases, under a second).
//!
//! In D = 4 (where the outer integral is two-dimensional and has its own rule order) the
//! exact values come from topology: the five boundary tetrahedra of a 4-simplex, summed with
//! their boundary signs, subtend the whole 3-sphere (area 2π²) when the origin lies inside
//! and nothing when it lies outside, which barycentric coordinates decide.

use chi_core::details::simplex_distance;
use chi_core::details::{simplex_quadrature, sphere_area, triangle_3d};
use chi_core::prelude::Point;
use chi_core::prelude::QuadratureOptions;

/// Uniform numbers in [0, 1) from `seed` (xorshift64).
fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut x = seed;
    move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// (cases, cases whose true error exceeded the estimate, the largest true error / estimate).
fn calibrate(cases: usize, seed: u64) -> (usize, usize, f64) {
    let mut next = uniform(seed);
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

/// (cases, cases whose true error exceeded the summed estimate, the largest true error /
/// estimate, the cases with the origin inside) on random 4-simplices whose boundary keeps
/// at least `gap` from the origin.
fn calibrate_d4(cases: usize, seed: u64, gap: f64) -> (usize, usize, f64, usize) {
    let mut next = uniform(seed);
    let opts = QuadratureOptions {
        abs_tol: 1e-10,
        rel_tol: 1e-10,
        max_regions: 4000,
    };
    let area = sphere_area(4);
    let (mut done, mut over, mut worst, mut inside_count) = (0, 0, 0.0f64, 0);
    let mut orientation_sign: Option<bool> = None;
    while done < cases {
        let v: Vec<Point<4>> = (0..5)
            .map(|_| Point::<4>::from_fn(|_, _| -1.5 + 3.0 * next()))
            .collect();
        let facets: Vec<Vec<Point<4>>> = (0..5)
            .map(|i| (0..5).filter(|&j| j != i).map(|j| v[j]).collect())
            .collect();
        if facets
            .iter()
            .any(|f| chi_core::details::simplex_distance(f, &[Point::<4>::zeros()]) <= gap)
        {
            continue;
        }
        // The origin's barycentric coordinates: v0 + E λ = 0.
        let e = nalgebra::Matrix4::from_fn(|r, c| v[c + 1][r] - v[0][r]);
        let Some(lambda) = e.lu().solve(&(-v[0])) else {
            continue;
        };
        let inside = lambda.iter().all(|&l| l > 0.0) && lambda.sum() < 1.0;
        done += 1;
        let mut q = chi_core::prelude::Estimate::exact(0.0);
        for (i, f) in facets.iter().enumerate() {
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            q += simplex_quadrature(f, &opts) * sign;
        }
        assert!(q.converged);
        let exact = if inside {
            inside_count += 1;
            // The boundary's orientation times one sign convention, the same for every case.
            let s = (q.value > 0.0) == (e.determinant() > 0.0);
            assert_eq!(
                *orientation_sign.get_or_insert(s),
                s,
                "sign convention changed: {v:?}"
            );
            q.value.signum() * area
        } else {
            0.0
        };
        let err = (q.value - exact).abs();
        if err > q.error {
            over += 1;
            worst = worst.max(err / q.error);
        }
    }
    (done, over, worst, inside_count)
}

#[test]
fn d4_estimates_fall_short_on_at_most_a_quarter_of_closed_3_spheres() {
    // A known defect, measured here so that it cannot grow unseen: in D = 4 the estimate is
    // optimistic on many inputs (with the order-5 outer rule the true error exceeded it on
    // 243 of these 400 boundaries, by up to 579×; with order 7 on 76, by up to 226×). A
    // correct estimator would pass `over <= 2` as D = 3 does; this asserts the order-7 state.
    let (n, over, worst, inside) = calibrate_d4(400, 0x5eed_4444_0000_0001, 0.05);
    println!(
        "{n} 4-simplex boundaries ({inside} around the origin): the true error exceeded the estimate in {over}, by at most {worst:.2}×"
    );
    assert!(inside >= 5 && n - inside >= 5, "{inside} of {n} inside");
    assert!(over <= 100, "{over} of {n} exceeded, worst {worst:.2}×");
}
