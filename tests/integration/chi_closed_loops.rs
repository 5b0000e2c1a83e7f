//! χ of closed and open chains against known answers from physics and topology: Ampère's law
//! on a ring's axis, Gauss linking numbers, winding numbers, Gauss's law, and a 2-sphere
//! linked by a loop in R^4.

use crate::common::{embed, ring, uv_sphere, xz_loop};
use chi_core::prelude::*;
use std::f64::consts::TAU;

/// The integral of ψ (closed forms, quadrature) even on closed chains, which the default
/// method would count exactly by intersection: these tests check the integrals against
/// physics (tests/integration/paper_d5.rs and crates/chi-core/tests/intersection.rs check the
/// intersection numbers against them).
fn opts() -> ChiOptions {
    ChiOptions {
        method: Method::Integral,
        ..ChiOptions::default()
    }
}

/// Ampère: the unit-current field of a ring of radius R integrated along its axis from the
/// centre to height z is z / (2 √(R² + z²)). The ring is an inscribed n-gon; its axial value
/// differs from the circle's by less than (π/n)² (a second-order polygon error), so the error
/// must also shrink about fourfold per doubling of n.
#[test]
fn ampere_on_the_axis_of_a_ring() {
    let (radius, z): (f64, f64) = (1.3, 0.7);
    let exact = z / (2.0 * (radius * radius + z * z).sqrt());
    let mut last = f64::INFINITY;
    for n in [90, 180, 360, 720] {
        let s = Singularity::closed_polyline(&ring(n, radius, [0.0; 3])).unwrap();
        let path =
            Chain::polyline(&[Point::<3>::zeros(), Point::<3>::new(0.0, 0.0, z)], false).unwrap();
        let v = chi(&path, &[s], &opts()).unwrap()[0];
        let err = (v.value - exact).abs();
        let bound = (std::f64::consts::PI / n as f64).powi(2);
        assert!(
            v.value > 0.0,
            "right-hand rule: the field of a counter-clockwise ring points up"
        );
        assert!(
            err < bound,
            "n = {n}: error {err:e} ≥ polygon bound {bound:e}"
        );
        assert!(
            err < last / 3.5,
            "n = {n}: error {err:e} did not shrink ~4× from {last:e}"
        );
        last = err;
    }
}

#[test]
fn a_loop_through_a_ring_links_it_once() {
    let s = Singularity::closed_polyline(&ring(96, 1.0, [0.0; 3])).unwrap();
    let lp = Chain::polyline(&xz_loop(64, 1.0, 1.0), true).unwrap();
    let v = chi(&lp, std::slice::from_ref(&s), &opts()).unwrap()[0];
    // The loop goes down through the centre, against the ring's field: −1.
    assert!((v.value + 1.0).abs() < 1e-9, "{v:?}");
    assert!(v.error < 1e-9);
    // Reversing either orientation flips the sign.
    let v2 = chi(&lp, &[s.reversed()], &opts()).unwrap()[0];
    assert!((v2.value - 1.0).abs() < 1e-9, "{v2:?}");
}

#[test]
fn a_loop_winding_twice_gives_two() {
    let s = Singularity::closed_polyline(&ring(96, 1.0, [0.0; 3])).unwrap();
    // Twice around the ring's wire at (1, 0, 0), drifting along the ring so the laps differ.
    let pts: Vec<Point<3>> = (0..200)
        .map(|i| {
            let t = f64::from(i) / 200.0 * TAU;
            let (rho, drift) = (0.4, 0.3 * t.sin());
            let radial = 1.0 + rho * (2.0 * t).cos();
            Point::<3>::new(
                radial * drift.cos(),
                radial * drift.sin(),
                rho * (2.0 * t).sin(),
            )
        })
        .collect();
    let v = chi(&Chain::polyline(&pts, true).unwrap(), &[s], &opts()).unwrap()[0];
    assert!((v.value.abs() - 2.0).abs() < 1e-9, "{v:?}");
}

#[test]
fn a_far_loop_gives_zero() {
    let s = Singularity::closed_polyline(&ring(96, 1.0, [0.0; 3])).unwrap();
    let far = Chain::polyline(&ring(40, 0.5, [5.0, 5.0, 5.0]), true).unwrap();
    let v = chi(&far, &[s], &opts()).unwrap()[0];
    assert!(v.value.abs() < 1e-12, "{v:?}");
}

#[test]
fn two_components_give_the_vector_of_linking_numbers() {
    let a = Singularity::closed_polyline(&ring(96, 1.0, [0.0; 3])).unwrap();
    let b = Singularity::closed_polyline(&ring(96, 1.0, [5.0, 0.0, 0.0])).unwrap();
    // Up through A's centre, across, down through B's centre, back.
    let pts = [
        Point::<3>::new(0.0, 0.0, -1.0),
        Point::<3>::new(0.0, 0.0, 1.0),
        Point::<3>::new(5.0, 0.0, 1.0),
        Point::<3>::new(5.0, 0.0, -1.0),
    ];
    let v = chi(&Chain::polyline(&pts, true).unwrap(), &[a, b], &opts()).unwrap();
    assert!(
        (v[0].value - 1.0).abs() < 1e-9 && (v[1].value + 1.0).abs() < 1e-9,
        "{v:?}"
    );
}

#[test]
fn d2_winding_twice_and_an_exact_half_turn() {
    let s = Singularity::<2>::point(Point::<2>::new(0.1, -0.2), 1.0).unwrap();
    let twice: Vec<Point<2>> = (0..300)
        .map(|i| {
            let t = f64::from(i) / 300.0 * 2.0 * TAU;
            let rho = 1.0 + 0.1 * (t / 2.0).sin();
            Point::<2>::new(rho * t.cos(), rho * t.sin())
        })
        .collect();
    let v = chi(
        &Chain::polyline(&twice, true).unwrap(),
        std::slice::from_ref(&s),
        &opts(),
    )
    .unwrap()[0];
    assert!((v.value - 2.0).abs() < 1e-12, "{v:?}");
    // From (1, 0) over the top to (−1, 0) around the origin: exactly half a turn for any
    // polygon, since χ of a segment is the angle it subtends.
    let o = Singularity::<2>::point(Point::<2>::zeros(), 1.0).unwrap();
    let half: Vec<Point<2>> = (0..=7)
        .map(|i| {
            let t = f64::from(i) / 7.0 * std::f64::consts::PI;
            Point::<2>::new(t.cos(), t.sin())
        })
        .collect();
    let h = chi(&Chain::polyline(&half, false).unwrap(), &[o], &opts()).unwrap()[0];
    assert!((h.value - 0.5).abs() <= 4.0 * f64::EPSILON, "{h:?}");
}

/// Gauss's law (D = 3, N = 3): the outward flux of a unit charge through a closed surface is 1
/// if the surface encloses it, else 0.
#[test]
fn d3_gauss_law_for_a_point_charge() {
    let surface = Chain::new(embed(&uv_sphere(1.0, 8, 12), |v| {
        Point::<3>::new(v[0], v[1], v[2])
    }))
    .unwrap();
    let inside = Singularity::point(Point::<3>::new(0.1, 0.2, -0.15), 1.0).unwrap();
    let outside = Singularity::point(Point::<3>::new(1.7, 0.2, -0.15), 1.0).unwrap();
    let v = chi(&surface, &[inside, outside], &opts()).unwrap();
    assert!((v[0].value - 1.0).abs() < 1e-12, "{v:?}");
    assert!(v[1].value.abs() < 1e-12, "{v:?}");
}

/// D = 4, N = 2: S is a 2-sphere in the hyperplane x4 = 0; a loop crossing that hyperplane once
/// inside the ball S bounds and once outside links S once. Evaluated by the general quadrature
/// (there is no closed form in D = 4), its error estimate must be honest.
#[test]
fn d4_a_loop_through_the_ball_of_a_two_sphere() {
    let sphere = Singularity::new(embed(&uv_sphere(1.0, 6, 8), |v| {
        Point::<4>::new(v[0], v[1], v[2], 0.0)
    }))
    .unwrap();
    let lp: Vec<Point<4>> = (0..24)
        .map(|i| {
            let t = f64::from(i) / 24.0 * TAU;
            Point::<4>::new(1.0 + t.cos(), 0.05, -0.03, t.sin())
        })
        .collect();
    let v = chi(
        &Chain::polyline(&lp, true).unwrap(),
        std::slice::from_ref(&sphere),
        &opts(),
    )
    .unwrap()[0];
    assert!((v.value.abs() - 1.0).abs() <= v.error.max(1e-9), "{v:?}");
    assert!(v.error < 1e-6, "{v:?}");
    // Moved beyond the ball it does not link.
    let away: Vec<Point<4>> = lp
        .iter()
        .map(|p| p + Point::<4>::new(3.0, 0.0, 0.0, 0.0))
        .collect();
    let w = chi(&Chain::polyline(&away, true).unwrap(), &[sphere], &opts()).unwrap()[0];
    assert!(w.value.abs() <= w.error.max(1e-9), "{w:?}");
}
