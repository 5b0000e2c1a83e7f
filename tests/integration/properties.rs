//! Property tests (proptest): additivity, integrality, deformation invariance, closed form
//! against quadrature, and integer keys against χ, on random inputs.

use crate::common::{ring, xz_loop};
use chi_core::details::simplex_distance;
use chi_core::details::{segment_pair_3d, simplex_quadrature, triangle_3d};
use chi_core::prelude::QuadratureOptions;
use chi_core::prelude::*;
use proptest::prelude::*;

fn rings() -> Vec<Singularity<3>> {
    vec![
        Singularity::closed_polyline(&ring(48, 1.0, [0.0; 3])).unwrap(),
        Singularity::closed_polyline(&ring(40, 0.8, [3.0, 0.5, 0.3])).unwrap(),
    ]
}

fn pt() -> impl Strategy<Value = Point<3>> {
    (-3.0..4.0f64, -2.0..2.5f64, -2.0..2.0f64).prop_map(|(x, y, z)| Point::<3>::new(x, y, z))
}

/// Distance of a polyline from every singularity simplex (to skip inputs that touch S).
fn clearance(pts: &[Point<3>], closed: bool, s: &[Singularity<3>]) -> f64 {
    let mut segs: Vec<[Point<3>; 2]> = pts.windows(2).map(|w| [w[0], w[1]]).collect();
    if closed {
        segs.push([pts[pts.len() - 1], pts[0]]);
    }
    let mut d = f64::INFINITY;
    for seg in &segs {
        for c in s {
            for t in c.simplices() {
                d = d.min(simplex_distance(seg, t.vertices()));
            }
        }
    }
    d
}

/// χ by the integral (closed forms), even of closed chains: these properties are the
/// integral's. (The default method counts closed chains exactly by intersection.)
fn chi_of(pts: &[Point<3>], closed: bool, s: &[Singularity<3>]) -> Vec<Estimate> {
    chi(
        &Chain::polyline(pts, closed).unwrap(),
        s,
        &ChiOptions {
            method: Method::Integral,
            ..ChiOptions::default()
        },
    )
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn additive_under_splitting_an_edge(a in pt(), b in pt(), t in 0.05..0.95f64) {
        let s = rings();
        prop_assume!((a - b).norm() > 1e-3 && clearance(&[a, b], false, &s) > 1e-3);
        let c = a + (b - a) * t;
        let whole = chi_of(&[a, b], false, &s);
        let parts = chi_of(&[a, c, b], false, &s);
        for (w, p) in whole.iter().zip(&parts) {
            prop_assert!((w.value - p.value).abs() < 1e-12, "{w:?} vs {p:?}");
        }
    }

    #[test]
    fn closed_chains_are_integral_and_keys_agree(pts in proptest::collection::vec(pt(), 3..9)) {
        let s = rings();
        prop_assume!(clearance(&pts, true, &s) > 1e-3);
        let chi = chi_of(&pts, true, &s);
        let keys = ClassKeys::new(&s, KeyOptions::default()).unwrap();
        let mut lp = pts.clone();
        lp.push(pts[0]);
        let key = keys.path_key(&lp).unwrap();
        let exact = chi_core::details::chi_intersection(
            &Chain::polyline(&pts, true).unwrap(),
            &s,
            &ChiOptions::default(),
        )
        .unwrap();
        for ((c, k), e) in chi.iter().zip(&key).zip(&exact) {
            prop_assert!((c.value - *k as f64).abs() < 1e-9, "χ {chi:?} key {key:?}");
            prop_assert_eq!(k, e, "keys {:?} vs intersection {:?}", key, exact);
        }
    }

    #[test]
    fn deforming_a_loop_away_from_s_keeps_chi(
        moves in proptest::collection::vec((-0.1..0.1f64, -0.1..0.1f64, -0.1..0.1f64), 32)
    ) {
        let s = rings();
        let base = xz_loop(32, 1.0, 0.6);
        // The loop keeps ≥ 0.3 from both rings, so moving vertices by < 0.18 sweeps no point
        // of S: the loops are homotopic in the complement.
        prop_assert!(clearance(&base, true, &s) > 0.3);
        let moved: Vec<Point<3>> = base.iter().zip(&moves).map(|(p, (x, y, z))| p + Point::<3>::new(*x, *y, *z)).collect();
        let a = chi_of(&base, true, &s);
        let b = chi_of(&moved, true, &s);
        for (x, y) in a.iter().zip(&b) {
            prop_assert!((x.value - y.value).abs() < 1e-9, "{a:?} vs {b:?}");
        }
        prop_assert!((a[0].value.abs() - 1.0).abs() < 1e-9);
    }

    #[test]
    fn closed_form_equals_quadrature_in_d3(a0 in pt(), a1 in pt(), b0 in pt(), b1 in pt()) {
        prop_assume!(simplex_distance(&[a0, a1], &[b0, b1]) > 0.05);
        // Ω of the parallelogram e − σ by Van Oosterom–Strackee and by the general quadrature.
        let (p1, p2, p3, p4) = (a0 - b0, a0 - b1, a1 - b1, a1 - b0);
        let exact = triangle_3d(&p1, &p2, &p3) + triangle_3d(&p1, &p3, &p4);
        let opts = QuadratureOptions { abs_tol: 1e-11, rel_tol: 1e-11, max_regions: 40_000 };
        let q = simplex_quadrature(&[p1, p2, p3], &opts) + simplex_quadrature(&[p1, p3, p4], &opts);
        // The estimate is calibrated (tests/integration/quadrature_calibration.rs: none of
        // 40 000 random cases exceeded it); 5× is the standard it must meet.
        prop_assert!((q.value - exact).abs() <= 5.0 * q.error + 1e-13, "quad {q:?} exact {exact}");
        prop_assert!(q.error < 1e-9, "{q:?}");
    }

    #[test]
    fn fused_segment_kernel_equals_two_triangles(a0 in pt(), a1 in pt(), b0 in pt(), b1 in pt()) {
        prop_assume!(simplex_distance(&[a0, a1], &[b0, b1]) > 1e-3);
        let (p1, p2, p3, p4) = (a0 - b0, a0 - b1, a1 - b1, a1 - b0);
        let two = triangle_3d(&p1, &p2, &p3) + triangle_3d(&p1, &p3, &p4);
        prop_assert!((segment_pair_3d(&a0, &a1, &b0, &b1) - two).abs() < 1e-12);
    }

    #[test]
    fn keys_plus_potential_equal_the_integral_on_open_paths(pts in proptest::collection::vec(pt(), 2..7)) {
        let s = rings();
        prop_assume!(clearance(&pts, false, &s) > 1e-3 && pts.windows(2).all(|w| (w[0] - w[1]).norm() > 1e-6));
        let keys = ClassKeys::new(&s, KeyOptions::default()).unwrap();
        let by_keys = keys.path_chi(&pts).unwrap();
        let direct = chi_of(&pts, false, &s);
        for (k, d) in by_keys.iter().zip(&direct) {
            prop_assert!((k.value - d.value).abs() < 1e-10, "{by_keys:?} vs {direct:?}");
        }
    }

    #[test]
    fn d2_winding_numbers_by_keys_and_angles(
        pts in proptest::collection::vec((-2.0..2.0f64, -2.0..2.0f64), 3..10),
        sx in -1.0..1.0f64, sy in -1.0..1.0f64,
    ) {
        let s = [Singularity::<2>::point(Point::<2>::new(sx, sy), 1.0).unwrap()];
        let poly: Vec<Point<2>> = pts.iter().map(|(x, y)| Point::<2>::new(*x, *y)).collect();
        let near = poly.iter().zip(poly.iter().cycle().skip(1)).map(|(a, b)| simplex_distance(&[*a, *b], s[0].simplices()[0].vertices())).fold(f64::INFINITY, f64::min);
        prop_assume!(near > 1e-3);
        let chi = chi(&Chain::polyline(&poly, true).unwrap(), &s, &ChiOptions::default()).unwrap()[0];
        let keys = ClassKeys::new(&s, KeyOptions::default()).unwrap();
        let mut lp = poly.clone();
        lp.push(poly[0]);
        let key = keys.path_key(&lp).unwrap()[0];
        prop_assert!((chi.value - key as f64).abs() < 1e-12, "χ {chi:?} key {key}");
    }
}
