//! The calibration behind the quadrature's error estimate (README, "How it is computed"):
//! random D = 3 solid angles of parallelograms e − σ (segments in the box of the property
//! tests, at least 0.05 apart) by the general quadrature at tolerances 1e-11 and 1e-8,
//! against the Van Oosterom–Strackee closed form. Counts the cases whose true error exceeds
//! the returned estimate plus the closed form's own rounding bound, and by how much.
//!
//! `cargo test --release --test integration quadrature_calibration:: -- --nocapture` prints the README's
//! figures (2 × 20 000 cases, about a second).
//!
//! In D = 4 and 5 (where the outer integral is two- and three-dimensional, each with its own
//! rule order) the exact values come from topology: the D + 1 boundary facets of a
//! D-simplex, summed with their boundary signs, subtend the whole sphere (2π² in D = 4,
//! 8π²/3 in D = 5) when the origin lies inside and nothing when it lies outside, which
//! barycentric coordinates decide.

use chi_core::details::simplex_distance;
use chi_core::details::{
    closed_form_error, simplex_quadrature, sphere_area, tetrahedron_4d, triangle_3d,
};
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
fn calibrate(cases: usize, seed: u64, tol: f64) -> (usize, usize, f64) {
    let mut next = uniform(seed);
    let mut pt = || {
        Point::<3>::new(
            -3.0 + 7.0 * next(),
            -2.0 + 4.5 * next(),
            -2.0 + 4.0 * next(),
        )
    };
    let opts = QuadratureOptions {
        abs_tol: tol,
        rel_tol: tol,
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
        // The closed form's own rounding bound (README; checked against mpmath by the Python
        // tests): a difference below it says nothing about the quadrature.
        let reference = [[p1, p2, p3], [p1, p3, p4]]
            .iter()
            .map(|t| {
                let scale = t.iter().map(nalgebra::Matrix::amax).fold(0.0, f64::max);
                closed_form_error(scale, simplex_distance(t, &[Point::<3>::zeros()]))
            })
            .sum::<f64>();
        let q = simplex_quadrature(&[p1, p2, p3], &opts) + simplex_quadrature(&[p1, p3, p4], &opts);
        assert!(q.converged);
        let err = (q.value - exact).abs();
        if err > q.error + reference {
            over += 1;
            worst = worst.max(err / q.error);
        }
    }
    (done, over, worst)
}

#[test]
fn the_error_estimate_holds_on_random_solid_angles() {
    // At the property tests' tolerance and at the library's default (1e-8), where the old
    // halves-only estimate fell shortest.
    for (tol, seed) in [
        (1e-11, 0x5eed_1234_abcd_0002),
        (1e-8, 0x5eed_1234_abcd_0003),
    ] {
        let (n, over, worst) = calibrate(20_000, seed, tol);
        println!(
            "{n} solid angles at tolerance {tol:e}: the true error exceeded the estimate in \
             {over}, by at most {worst:.2}×"
        );
        // The README states none; a regression of the estimator shows as cases.
        assert!(
            over <= 2 && worst <= 5.0,
            "tolerance {tol:e}: {over} of {n} exceeded, worst {worst:.2}×"
        );
    }
}

/// (cases, cases whose true error exceeded the summed estimate, the largest true error /
/// estimate, the cases with the origin inside) on random D-simplices whose boundary keeps
/// at least `gap` from the origin. With `centred`, every second simplex is moved to have
/// its centroid at the origin (so that it lies inside; random simplices in a box rarely
/// hold it in D = 5). With `near = Some(d)`, each simplex is moved so that the origin lies
/// about d from a point of one of its facets. `solid_angle` is the method under test.
fn calibrate_closed<const D: usize>(
    cases: usize,
    seed: u64,
    gap: f64,
    centred: bool,
    near: Option<f64>,
    solid_angle: fn(&[Point<D>], &QuadratureOptions) -> chi_core::prelude::Estimate,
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
        if let Some(d) = near {
            // The origin at distance d (along a random direction) from a random point of a
            // facet (each facet in turn).
            let skip = done % (D + 1);
            let mut lam: Vec<f64> = (0..D).map(|_| next() + 1e-3).collect();
            let total: f64 = lam.iter().sum();
            for l in &mut lam {
                *l /= total;
            }
            let on = (0..=D)
                .filter(|&j| j != skip)
                .zip(&lam)
                .fold(Point::<D>::zeros(), |a, (j, l)| a + v[j] * *l);
            let dir = Point::<D>::from_fn(|_, _| 2.0 * next() - 1.0).normalize();
            let shift = on + dir * d;
            for p in &mut v {
                *p -= shift;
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
            q += solid_angle(f, &opts) * sign;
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
    let (n, over, worst, inside) = calibrate_closed::<4>(
        1000,
        0x5eed_4444_0000_0001,
        0.05,
        false,
        None,
        simplex_quadrature::<4>,
    );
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
fn d4_schlafli_estimates_hold_on_closed_3_spheres() {
    // The same boundaries by Schläfli's formula (`tetrahedron_4d`, what `chi` uses in
    // D = 4), and more with the origin about 1e-3 and 1e-6 from a facet, where the integrand's
    // complex singularities near the segment force splits (one within 1e-13 of it would hand
    // its tetrahedron to the paper's quadrature). Catches a forced-split rule that lets a
    // singularity hide between the rule's nodes (then both rules miss it alike).
    for (cases, seed, gap, near) in [
        (1000, 0x5eed_4444_0000_0001, 0.05, None),
        (1000, 0x5eed_4444_0000_0002, 1e-4, Some(1e-3)),
        (1000, 0x5eed_4444_0000_0003, 1e-7, Some(1e-6)),
    ] {
        let (n, over, worst, inside) =
            calibrate_closed::<4>(cases, seed, gap, false, near, tetrahedron_4d);
        println!(
            "gap {gap:.0e}: {n} 4-simplex boundaries ({inside} around the origin): the true error exceeded the estimate in {over}, by at most {worst:.2}×"
        );
        assert!(inside >= 5 && n - inside >= 5, "{inside} of {n} inside");
        assert!(
            over <= 2 && worst <= 5.0,
            "gap {gap:.0e}: {over} of {n} exceeded, worst {worst:.2}×"
        );
    }
}

#[test]
fn d5_estimates_hold_on_closed_4_spheres() {
    // The same in D = 5 (three-dimensional outer regions, 8π²/3 or 0). With halves only,
    // the true error exceeded the estimate on 41 of 60 random boundaries, by up to 24×. The
    // README states this seed's figures (12 boundaries, 6 around the origin: none).
    let (n, over, worst, inside) = calibrate_closed::<5>(
        12,
        0x5eed_5555_0000_0001,
        0.1,
        true,
        None,
        simplex_quadrature::<5>,
    );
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

#[test]
#[expect(
    clippy::unreadable_literal,
    reason = "the inputs as proptest and the harness printed them, digit for digit"
)]
fn interval_halves_that_repeat_the_whole_rule_do_not_hide_its_error() {
    // In D = 3 the outer region is an interval. Its estimate compared the rule (order 5) on
    // it with the rule on its two halves, × 4; where the integrand's nearest complex
    // singularity is about as far as the interval is long, the halves erred as much as the
    // whole and the difference missed it. Two solid angles against Van Oosterom–Strackee:
    // the first, found by CI's random property test, came out 8.6e-11 off with an estimate
    // of 1.0e-11 at tolerance 1e-11 (one region, [0.5, 0.75], 5.3e-11 off in the whole and
    // in the halves alike, with 1.2e-13 as their difference); the second 1.2e-7 off with an
    // estimate of 6.8e-9 at tolerance 1e-8.
    let p = |x: f64, y: f64, z: f64| Point::<3>::new(x, y, z);
    let (a0, a1) = (
        p(-0.2082054199443064, 0.3429682199297398, 0.3622057386568037),
        p(0.4337273017268404, 1.2920555697647487, -0.29932058934901745),
    );
    let (b0, b1) = (
        p(-1.0021318401091381, 2.411667199235458, -0.20271534426883164),
        p(
            -0.06327340951343954,
            0.6403316633459665,
            -0.6103637386510593,
        ),
    );
    let ci = [a0 - b0, a0 - b1, a1 - b1];
    let loose = [
        p(-5.081846677604091, 1.6420698854643172, 3.3578191848730397),
        p(5.401426116411904, -0.06505611017742385, -3.0826867918798193),
        p(0.5052572371703947, 2.2800560127184477, 0.24792411789099367),
    ];
    for (w, tol) in [(ci, 1e-11), (loose, 1e-8)] {
        let opts = QuadratureOptions {
            abs_tol: tol,
            rel_tol: tol,
            max_regions: 40_000,
        };
        let q = simplex_quadrature(&w, &opts);
        let exact = triangle_3d(&w[0], &w[1], &w[2]);
        let err = (q.value - exact).abs();
        // 1e-13: the closed form's own rounding (64ε(1 + s/d), README).
        assert!(
            err <= q.error + 1e-13,
            "tolerance {tol:e}: {} ± {:.2e}, exact {exact}, error {err:.2e}",
            q.value,
            q.error
        );
    }
}
#[test]
#[ignore = "a measurement for the README (about 40 s in release): run with --ignored"]
fn d4_paper_estimates_near_a_facet() {
    // The paper's method on the near-origin boundaries of
    // `d4_schlafli_estimates_hold_on_closed_3_spheres`: with the origin about 1e-6 from a
    // facet its estimate falls short on 88 of 1 000 (by at most 3.5×); at 1e-3, on none.
    // Those 88 exhaust their 4 000 regions (estimates 1.8e-9 to 4.8e-9 against the 1e-10
    // target; true errors 1.9e-9 to 1.05e-8). Splitting slab regions until their lines'
    // hull lies 4 (not 2) radii from the origin made it worse at 1e-3 (78 short, by 2.6×).
    // Schläfli's form (the default in D = 4) falls short on none of either. Asserts that
    // this does not get worse.
    for (seed, gap, near, allowed) in [
        (0x5eed_4444_0000_0002, 1e-4, 1e-3, 2),
        (0x5eed_4444_0000_0003, 1e-7, 1e-6, 100),
    ] {
        let (n, over, worst, inside) =
            calibrate_closed::<4>(1000, seed, gap, false, Some(near), simplex_quadrature::<4>);
        println!(
            "the paper's method, origin about {near:.0e} from a facet: {n} 4-simplex boundaries ({inside} around the origin): the true error exceeded the estimate in {over}, by at most {worst:.2}×"
        );
        assert!(
            over <= allowed && worst <= 5.0,
            "{over} of {n} exceeded, worst {worst:.2}×"
        );
    }
}
