//! D = 4 solid angles by Schläfli's formula (`tetrahedron_4d`) against analytic volumes and
//! against the paper's quadrature, an independent method (two numerical levels over the
//! tetrahedron itself instead of one along a shrinking family).
//!
//! The analytic family: the cone over e₁, e₂, e₃ and cos α e₃ + sin α e₄ is the product of
//! the positive quadrant of the (e₁, e₂)-plane with the sector of angle α of the
//! (e₃, e₄)-plane, so it covers (1/4)(α/2π) of S³: a volume of πα/4. Rotations keep it,
//! positive scalings of the vertices keep the cone (and move the tetrahedron's hyperplane
//! anywhere, near the origin too), and a permutation of the vertices flips its sign by its
//! parity.

use std::f64::consts::PI;

use chi_core::details::{simplex_quadrature, tetrahedron_4d};
use chi_core::prelude::{Point, QuadratureOptions};
use nalgebra::Matrix4;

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

/// Absolute and relative tolerance `t`, with `max_regions` regions an integral.
fn tol(t: f64, max_regions: usize) -> QuadratureOptions {
    QuadratureOptions {
        abs_tol: t,
        rel_tol: t,
        max_regions,
    }
}

fn e(i: usize) -> Point<4> {
    Point::<4>::from_fn(|r, _| if r == i { 1.0 } else { 0.0 })
}

/// A random rotation (the Q of a random matrix's QR, with det +1).
fn rotation(next: &mut impl FnMut() -> f64) -> Matrix4<f64> {
    let a = Matrix4::<f64>::from_fn(|_, _| 2.0 * next() - 1.0);
    let mut q = a.qr().q();
    if q.determinant() < 0.0 {
        q.column_mut(0).neg_mut();
    }
    q
}

/// (cases whose true error exceeded the estimate, the worst true error / estimate, the
/// largest estimate) on `cases` random members of the analytic family, with vertex scales
/// in [10^−spread, 10^spread].
fn lunes(cases: usize, seed: u64, spread: f64, opts: &QuadratureOptions) -> (usize, f64, f64) {
    let mut next = uniform(seed);
    let (mut over, mut worst, mut largest) = (0, 0.0f64, 0.0f64);
    for case in 0..cases {
        let alpha = PI * (0.02 + 0.96 * next());
        let q = rotation(&mut next);
        let mut v = [e(0), e(1), e(2), e(2) * alpha.cos() + e(3) * alpha.sin()];
        for p in &mut v {
            *p = q * *p * 10f64.powf(spread * (2.0 * next() - 1.0));
        }
        // One of the six transpositions or none, in turn: the sign follows the parity.
        let swap = case % 7;
        let sign = if swap < 6 {
            let [i, j] = [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]][swap];
            v.swap(i, j);
            -1.0
        } else {
            1.0
        };
        let exact = sign * PI * alpha / 4.0;
        let got = tetrahedron_4d(&v, opts);
        assert!(got.converged, "not converged: {v:?}");
        let err = (got.value - exact).abs();
        largest = largest.max(got.error);
        if err > got.error {
            over += 1;
            worst = worst.max(err / got.error);
        }
    }
    (over, worst, largest)
}

#[test]
fn lune_volumes_hold_under_rotation_scaling_and_permutation() {
    // Catches a wrong formula (Schläfli's sign or factor, a dihedral angle taken as its
    // supplement, an edge paired with the wrong faces) and a wrong orientation: the volume
    // πα/4 is known for every α, and the sign by the permutation's parity.
    let opts = tol(1e-10, 400);
    // Vertex scales up to 10^±5 put the origin within 1e-10 of the hyperplane of a
    // tetrahedron 1e5 across; there 2 of 2 000 exceeded their estimates, by at most 1.75×.
    for (spread, seed, allowed) in [(0.0, 1u64, 2), (1.0, 2, 2), (3.0, 3, 2), (5.0, 4, 10)] {
        let (over, worst, largest) = lunes(2000, 0x5c41_0000_0000_0000 + seed, spread, &opts);
        println!(
            "scales within 10^±{spread}: the true error exceeded the estimate in {over} of 2000, by at most {worst:.2}×; largest estimate {largest:.1e}"
        );
        assert!(
            over <= allowed && worst <= 5.0,
            "{over} exceeded, worst {worst:.2}×"
        );
    }
}

#[test]
fn the_orthant_corner_is_a_sixteenth_of_the_sphere() {
    // The all-right spherical tetrahedron (every edge and dihedral angle π/2): 2π²/16.
    let v = tetrahedron_4d(&[e(0), e(1), e(2), e(3)], &QuadratureOptions::default());
    assert!((v.value - PI * PI / 8.0).abs() < 1e-13, "{v:?}");
    let w = tetrahedron_4d(&[e(1), e(0), e(2), e(3)], &QuadratureOptions::default());
    assert!((w.value + PI * PI / 8.0).abs() < 1e-13, "{w:?}");
}

#[test]
fn schlafli_agrees_with_the_paper_quadrature_on_random_tetrahedra() {
    // Two independent methods on the same tetrahedra (random in a box, so some pass near
    // the origin): their difference must stay within the sum of their estimates.
    let opts = tol(1e-10, 4000);
    let mut next = uniform(0x5c41_aaaa_0000_0001);
    let (mut done, mut over) = (0, 0);
    while done < 500 {
        let v: [Point<4>; 4] =
            std::array::from_fn(|_| Point::<4>::from_fn(|_, _| -1.5 + 3.0 * next()));
        if chi_core::details::simplex_distance(&v, &[Point::<4>::zeros()]) < 0.05 {
            continue;
        }
        done += 1;
        let a = tetrahedron_4d(&v, &opts);
        let b = simplex_quadrature(&v, &opts);
        assert!(a.converged && b.converged);
        if (a.value - b.value).abs() > a.error + b.error + 1e-14 {
            over += 1;
        }
    }
    println!("{over} of {done} differed by more than the two estimates");
    assert!(over <= 2, "{over} of {done}");
}

#[test]
fn flat_and_nearly_flat_tetrahedra_agree_with_the_paper_quadrature() {
    // Three collinear vertices (a triangle swept along time meets its own copies so) gave
    // NaN: the faces of a flat tetrahedron have no normals. Tetrahedra squashed towards a
    // face's plane by 10⁻¹ … 10⁻¹⁵, and exactly flat ones, against the paper's method.
    let opts = tol(1e-10, 4000);
    let mut next = uniform(0x5c41_f1a7_0000_0001);
    let mut done = 0;
    while done < 300 {
        let mut v: [Point<4>; 4] =
            std::array::from_fn(|_| Point::<4>::from_fn(|_, _| -1.5 + 3.0 * next()));
        // v3 towards the plane of v0, v1, v2 (its offset from that plane shrunk).
        let (a, b) = (v[1] - v[0], v[2] - v[0]);
        let q = nalgebra::Matrix4x2::from_columns(&[a, b]);
        let r = v[3] - v[0];
        let Some(coef) = (q.transpose() * q)
            .try_inverse()
            .map(|m| m * q.transpose() * r)
        else {
            continue;
        };
        let foot = v[0] + a * coef[0] + b * coef[1];
        let k = done % 16;
        v[3] = if k == 15 {
            // Exactly flat: v3 on the line through v0 and v1.
            v[0] + a * 2.0
        } else {
            foot + (v[3] - foot) * 10f64.powi(-(k + 1))
        };
        if chi_core::details::simplex_distance(&v, &[Point::<4>::zeros()]) < 0.05 {
            continue;
        }
        done += 1;
        let s = tetrahedron_4d(&v, &opts);
        let p = simplex_quadrature(&v, &opts);
        assert!(s.value.is_finite() && s.converged, "{s:?} for {v:?}");
        assert!(
            (s.value - p.value).abs() <= s.error + p.error + 1e-14,
            "squashed 1e-{}: {s:?} against {p:?}",
            k + 1
        );
    }
}

#[test]
fn a_face_of_two_near_vertices_and_one_far_keeps_its_normal() {
    // Three vertices 1e-3 from the origin and one 800 away (a member of the analytic
    // family). Expanded in powers of t, the family's edge bivectors and face normals lost
    // digits to cancellation near t = 1 (the volume 1.2e-6 off, estimate 3e-8); with
    // the normal of the face of the far vertex and two near ones taken from differences at
    // the far vertex (nearly parallel), its dihedral angles at t = 1 were 4.7e-7 off π/2 and
    // the volume 6.6e-7 off with an estimate of 1.1e-10.
    let v = [
        Point::<4>::new(
            -4.726_763_053_735_073_5e-4,
            -3.258_903_061_047_149_6e-3,
            1.113_781_945_725_859_5e-3,
            -3.243_880_141_892_139e-3,
        ),
        Point::<4>::new(
            391.143_676_622_223_9,
            -521.803_841_565_243_1,
            -155.332_847_144_419_3,
            413.892_255_308_896_67,
        ),
        Point::<4>::new(
            -1.006_233_486_005_731e-3,
            -3.684_894_773_027_312e-4,
            9.531_631_981_141_378e-4,
            8.440_848_778_853_303e-4,
        ),
        Point::<4>::new(
            5.004_240_919_893_463e-3,
            1.751_685_471_126_921_1e-3,
            9.960_013_934_191_337e-4,
            -2.147_006_232_816_922_3e-3,
        ),
    ];
    // The family's exact volume: every pair of directions is orthogonal but (2, 3), whose
    // angle is α; the vertex order makes the sign negative.
    let (a, b) = (v[2].normalize(), v[3].normalize());
    let alpha = (a.dot(&b)).acos();
    for (i, j) in [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3)] {
        assert!(v[i].normalize().dot(&v[j].normalize()).abs() < 1e-14);
    }
    let exact = -PI * alpha / 4.0;
    let opts = tol(1e-10, 400);
    let got = tetrahedron_4d(&v, &opts);
    assert!(
        (got.value - exact).abs() <= got.error && got.error < 1e-9,
        "{got:?} against {exact}"
    );
}
