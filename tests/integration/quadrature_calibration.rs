//! The calibration behind the quadrature's error estimate (README, "How it is computed"):
//! random D = 3 solid angles of parallelograms e − σ (segments in the box of the property
//! tests, at least 0.05 apart) by the general quadrature at tolerance 1e-11, against the
//! Van Oosterom–Strackee closed form. Counts the cases whose true error exceeds the
//! returned estimate, and by how much.
//!
//! `cargo test --release --test integration quadrature_calibration:: -- --nocapture` prints the README's
//! figures (20 000 cases, under a second).
//!
//! In D = 4 and 5 (where the outer integral is two- and three-dimensional, each with its own
//! rule order) the exact values come from topology: the D + 1 boundary facets of a
//! D-simplex, summed with their boundary signs, subtend the whole sphere (2π² in D = 4,
//! 8π²/3 in D = 5) when the origin lies inside and nothing when it lies outside, which
//! barycentric coordinates decide.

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
/// estimate, the cases with the origin inside) on random D-simplices whose boundary keeps
/// at least `gap` from the origin. With `centred`, every second simplex is moved to have
/// its centroid at the origin (so that it lies inside; random simplices in a box rarely
/// hold it in D = 5).
fn calibrate_closed<const D: usize>(
    cases: usize,
    seed: u64,
    gap: f64,
    centred: bool,
) -> (usize, usize, f64, usize) {
    let mut next = uniform(seed);
    let opts = QuadratureOptions {
        abs_tol: 1e-10,
        rel_tol: 1e-10,
        max_regions: 4000,
    };
    let area = sphere_area(D);
    let (mut done, mut over, mut worst, mut inside_count) = (0, 0, 0.0f64, 0);
    let mut orientation_sign: Option<bool> = None;
    while done < cases {
        let mut v: Vec<Point<D>> = (0..=D)
            .map(|_| Point::<D>::from_fn(|_, _| -1.5 + 3.0 * next()))
            .collect();
        if centred && done % 2 == 1 {
            let c = v.iter().fold(Point::<D>::zeros(), |a, p| a + p) / (D + 1) as f64;
            for p in &mut v {
                *p -= c;
            }
        }
        let facets: Vec<Vec<Point<D>>> = (0..=D)
            .map(|i| (0..=D).filter(|&j| j != i).map(|j| v[j]).collect())
            .collect();
        if facets
            .iter()
            .any(|f| chi_core::details::simplex_distance(f, &[Point::<D>::zeros()]) <= gap)
        {
            continue;
        }
        // The origin's barycentric coordinates: v0 + E λ = 0.
        let e = nalgebra::DMatrix::from_fn(D, D, |r, c| v[c + 1][r] - v[0][r]);
        let rhs = nalgebra::DVector::from_fn(D, |r, _| -v[0][r]);
        let Some(lambda) = e.clone().lu().solve(&rhs) else {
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
fn d4_estimates_hold_on_closed_3_spheres() {
    // Catches an estimate that repeats the rule's own error. When the estimate compared a
    // region with its two halves only, the halves could repeat the whole region's error (a
    // bisection cuts one edge; `levels` in quadrature.rs), and the true error exceeded the
    // estimate on 76 of the first 400 of these boundaries, by up to 226× (243, by up to
    // 579×, with the order-5 rule before that). The README states 1 of 1 000, by 1.11×.
    let (n, over, worst, inside) = calibrate_closed::<4>(1000, 0x5eed_4444_0000_0001, 0.05, false);
    println!(
        "{n} 4-simplex boundaries ({inside} around the origin): the true error exceeded the estimate in {over}, by at most {worst:.2}×"
    );
    assert!(inside >= 5 && n - inside >= 5, "{inside} of {n} inside");
    assert!(
        over <= 2 && worst <= 5.0,
        "{over} of {n} exceeded, worst {worst:.2}×"
    );
}

#[test]
fn d5_estimates_hold_on_closed_4_spheres() {
    // The same in D = 5 (three-dimensional outer regions, 8π²/3 or 0). With halves only,
    // the true error exceeded the estimate on 41 of 60 random boundaries, by up to 24×. The
    // README states this seed's figures (12 boundaries, 6 around the origin: none).
    let (n, over, worst, inside) = calibrate_closed::<5>(12, 0x5eed_5555_0000_0001, 0.1, true);
    println!(
        "{n} 5-simplex boundaries ({inside} around the origin): the true error exceeded the estimate in {over}, by at most {worst:.2}×"
    );
    assert!(inside >= 5 && n - inside >= 5, "{inside} of {n} inside");
    assert!(
        over <= 1 && worst <= 5.0,
        "{over} of {n} exceeded, worst {worst:.2}×"
    );
}

#[test]
fn halves_that_repeat_the_whole_rule_do_not_hide_its_error() {
    // The bug behind `levels`, on an integrand with an analytic value: a function of x + y
    // on the unit triangle, constant along the hypotenuse the first bisection cuts. Its two
    // halves are cones from the right-angle vertex as deep as the whole, and their rule
    // summed to the whole triangle's bit for bit: for a = 1 an error of 6e-10 with an
    // estimate of exactly 0, for a = 0.3 an error of 1.7e-4 with an estimate of exactly 0.
    // ∫_T (a + x + y)⁻⁴ = ∫_0^1 s (a + s)⁻⁴ ds = 1/(6a²) − 1/(2(a+1)²) + a/(3(a+1)³).
    let tri = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![0.0, 1.0]];
    for a in [0.3, 0.5, 1.0, 2.0] {
        let exact = 1.0 / (6.0 * a * a) - 1.0 / (2.0 * (a + 1.0) * (a + 1.0))
            + a / (3.0 * (a + 1.0) * (a + 1.0) * (a + 1.0));
        for tol in [1e-8, 1e-10, 1e-12] {
            let opts = QuadratureOptions {
                abs_tol: tol,
                rel_tol: tol,
                max_regions: 4000,
            };
            let q =
                chi_core::details::integrate_simplex(&tri, &opts, |p| (a + p[0] + p[1]).powi(-4));
            let err = (q.value - exact).abs();
            assert!(
                err <= q.error.max(1e-15),
                "a = {a}, tol {tol:e}: {} ± {:.2e}, exact {exact}, error {err:.2e}",
                q.value,
                q.error
            );
        }
    }
}
