//! χ of closed candidates by exact intersection, checked against independent values: the
//! linking number of two linked cross-polytope spheres (±1 by construction, sign from the
//! quadrature of the paper's integral), winding numbers of random closed polygons (their
//! angle sums), Gauss linking numbers of random polygons in R^3 (the closed-form solid
//! angles), and degenerate positions (vertices exactly on the cone, edges through its faces'
//! boundaries) that must give the same integers as generic ones.

use chi_core::details::chi_intersection;
use chi_core::prelude::*;
use proptest::prelude::*;

use crate::common::int_points;

/// The boundary of the cross-polytope conv{c ± r e_a : a ∈ axes} of R^D, an oriented
/// (|axes| − 1)-sphere: one simplex per sign pattern, oriented by the product of the signs.
fn cross_sphere<const D: usize>(axes: &[usize], c: Point<D>, r: f64) -> Vec<Simplex<D>> {
    let k = axes.len();
    (0..1u32 << k)
        .map(|signs| {
            let mut vs: Vec<Point<D>> = axes
                .iter()
                .enumerate()
                .map(|(i, &a)| {
                    let mut p = c;
                    p[a] += if signs >> i & 1 == 1 { -r } else { r };
                    p
                })
                .collect();
            if signs.count_ones() % 2 == 1 && k > 1 {
                vs.swap(0, 1);
            }
            Simplex::new(vs)
        })
        .collect()
}

/// A map x ↦ A x + b applied to every vertex, with A = I + a pseudo-random matrix of entries
/// below 0.15 in magnitude (diagonally dominant for D ≤ 6, so det A > 0: linking numbers
/// keep their signs) and b pseudo-random.
fn transform<const D: usize>(s: &[Simplex<D>], seed: u64) -> Vec<Simplex<D>> {
    let mut x = seed | 1;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x % 1_000_003) as f64 / 1_000_003.0 - 0.5
    };
    let a =
        nalgebra::SMatrix::<f64, D, D>::from_fn(|i, j| f64::from(u8::from(i == j)) + 0.3 * next());
    let b = Point::<D>::from_fn(|_, _| next());
    s.iter()
        .map(|t| Simplex::new(t.vertices().iter().map(|v| a * v + b).collect()))
        .collect()
}

/// A p-sphere and a (D − 1 − p)-sphere that link once: the first in axes 0..=p about the
/// origin, the second in axes p..D about e_p.
fn linked<const D: usize>(p: usize) -> (Vec<Simplex<D>>, Vec<Simplex<D>>) {
    let a: Vec<usize> = (0..=p).collect();
    let b: Vec<usize> = (p..D).collect();
    let mut c = Point::<D>::zeros();
    c[p] = 1.0;
    (
        cross_sphere(&a, Point::zeros(), 1.0),
        cross_sphere(&b, c, 1.0),
    )
}

fn quadrature_chi<const D: usize>(chain: &Chain<D>, s: &Singularity<D>) -> f64 {
    let opts = ChiOptions {
        abs_tol: 1e-3,
        rel_tol: 1e-4,
        max_regions: 4000,
        method: Method::Quadrature,
        ..ChiOptions::default()
    };
    let e = chi(chain, std::slice::from_ref(s), &opts).unwrap()[0];
    assert!(e.converged && e.error < 0.05, "{e:?}");
    e.value
}

fn check_linked<const D: usize>() {
    for p in 1..D {
        let (w, s) = linked::<D>(p);
        for (tag, w, s) in [
            ("axis-aligned", w.clone(), s.clone()),
            (
                "moved",
                transform(&w, 7 + p as u64),
                transform(&s, 7 + p as u64),
            ),
        ] {
            let chain = Chain::new(w).unwrap();
            let sing = if D - 1 - p == 0 {
                // The 0-sphere's point inside the first sphere (e_p − e_p = the origin).
                Singularity::point(s[1].vertices()[0], 1.0).unwrap()
            } else {
                Singularity::new(s).unwrap()
            };
            let exact =
                chi_intersection(&chain, std::slice::from_ref(&sing), &ChiOptions::default())
                    .unwrap()[0];
            let quad = quadrature_chi(&chain, &sing);
            assert_eq!(exact.abs(), 1, "D = {D}, N = {}, {tag}", p + 1);
            assert!(
                (quad - exact as f64).abs() < 0.05,
                "D = {D}, N = {}, {tag}: intersection {exact} vs quadrature {quad}",
                p + 1
            );
            // Reversing either orientation flips the sign.
            let rev = Singularity::new(sing.reversed().simplices().to_vec());
            let rev = if D - 1 - p == 0 {
                sing.reversed()
            } else {
                rev.unwrap()
            };
            let flipped = chi_intersection(&chain, &[rev], &ChiOptions::default()).unwrap()[0];
            assert_eq!(flipped, -exact, "D = {D}, N = {}, {tag}", p + 1);
        }
    }
}

#[test]
fn linked_spheres_in_every_dimension_match_the_quadrature() {
    check_linked::<2>();
    check_linked::<3>();
    check_linked::<4>();
    check_linked::<5>();
}

/// A value within 1e-6 of an integer (asserted by the caller), as that integer.
#[expect(
    clippy::cast_possible_truncation,
    reason = "small winding and linking numbers"
)]
fn rounded(x: f64) -> i64 {
    x.round() as i64
}

/// The winding number of a closed polygon about `c` from its angle sum (atan2 per edge).
fn winding(pts: &[Point<2>], c: &Point<2>) -> f64 {
    let n = pts.len();
    let mut sum = 0.0;
    for i in 0..n {
        let (a, b) = (pts[i] - c, pts[(i + 1) % n] - c);
        sum += (a.x * b.y - a.y * b.x).atan2(a.dot(&b));
    }
    sum / std::f64::consts::TAU
}

fn min_distance<const D: usize>(chain: &Chain<D>, s: &Singularity<D>) -> f64 {
    chain
        .simplices()
        .iter()
        .flat_map(|t| {
            s.simplices()
                .iter()
                .map(move |u| chi_core::details::simplex_distance(t.vertices(), u.vertices()))
        })
        .fold(f64::INFINITY, f64::min)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    /// D = 2: winding numbers of polygons on a small integer grid about an integer point, so
    /// that vertices and edges lie exactly on the ray to infinity most of the time.
    #[test]
    fn winding_numbers_of_lattice_polygons(
        pts in int_points::<2>(-3, 3, 2..9),
        c in int_points::<2>(-2, 2, 1..2),
    ) {
        let chain = Chain::polyline(&pts, true);
        prop_assume!(chain.is_ok());
        let chain = chain.unwrap();
        let s = Singularity::point(c[0], 1.0).unwrap();
        let got = chi_intersection(&chain, std::slice::from_ref(&s), &ChiOptions::default());
        if min_distance(&chain, &s) == 0.0 {
            prop_assert!(matches!(got, Err(ChiError::TouchesSingularity { .. })), "{got:?}");
        } else {
            let mut ring: Vec<Point<2>> = chain.simplices().iter().map(|t| t.vertices()[0]).collect();
            ring.dedup();
            let w = winding(&ring, &c[0]);
            prop_assert!((w - w.round()).abs() < 1e-9);
            prop_assert_eq!(got.unwrap(), vec![rounded(w)]);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// D = 3: linking numbers of two lattice polygons against the closed-form χ (solid
    /// angles of segment pairs), with exact coincidences of vertices and cone faces.
    #[test]
    fn linking_numbers_of_lattice_polygons(
        w in int_points::<3>(-2, 2, 3..8),
        s in int_points::<3>(-2, 2, 3..7),
    ) {
        let chain = Chain::polyline(&w, true);
        let sing = Singularity::closed_polyline(&s);
        prop_assume!(chain.is_ok() && sing.is_ok());
        let (chain, sing) = (chain.unwrap(), sing.unwrap());
        let got = chi_intersection(&chain, std::slice::from_ref(&sing), &ChiOptions::default());
        let integral = ChiOptions { method: Method::Integral, ..ChiOptions::default() };
        let closed = chi(&chain, std::slice::from_ref(&sing), &integral);
        match closed {
            Err(ChiError::TouchesSingularity { .. }) => {
                prop_assert!(matches!(got, Err(ChiError::TouchesSingularity { .. })), "{got:?}");
            }
            Err(e) => prop_assert!(false, "closed form failed: {e}"),
            Ok(v) => {
                let v = v[0].value;
                prop_assert!((v - v.round()).abs() < 1e-6, "closed form {v}");
                prop_assert_eq!(got.unwrap(), vec![rounded(v)]);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    /// D = 4: a lattice loop against a 2-sphere (an octahedron in three of the four axes),
    /// against the path class keys (a cone from a finite apex, crossings by Plücker forms: a
    /// second algorithm), whose sum over a closed path is χ.
    #[test]
    fn loops_against_two_spheres_in_r4(
        w in int_points::<4>(-2, 2, 3..8),
        c in int_points::<4>(-1, 1, 1..2),
        r in 1..3i32,
        skip in 0..4usize,
    ) {
        let chain = Chain::polyline(&w, true);
        prop_assume!(chain.is_ok());
        let chain = chain.unwrap();
        let axes: Vec<usize> = (0..4).filter(|&a| a != skip).collect();
        let sing = Singularity::new(cross_sphere(&axes, c[0], f64::from(r))).unwrap();
        let got = chi_intersection(&chain, std::slice::from_ref(&sing), &ChiOptions::default());
        if min_distance(&chain, &sing) == 0.0 {
            prop_assert!(matches!(got, Err(ChiError::TouchesSingularity { .. })), "{got:?}");
        } else {
            let keys = ClassKeys::new(std::slice::from_ref(&sing), KeyOptions::default()).unwrap();
            let mut closed = w.clone();
            closed.push(w[0]);
            let key = keys.path_key(&closed);
            prop_assume!(key.is_ok());
            prop_assert_eq!(got.unwrap(), key.unwrap());
        }
    }
}
