//! Regression (found by the closed-form calibration against mpmath, see
//! `crates/chi-py/tests/test_closed_form_bounds.py`): the fused segment × segment kernel adds
//! the two triangles' half solid angles inside one atan2. Seen from 2.7e-9 off the
//! parallelogram's face the sum nears ±π, and rounding in the atan2's first argument picked
//! the other branch: χ of a segment passing just outside a hexagonal ring's edge came out
//! 0.4202 instead of −0.5798, one whole unit off, with an error bar of 1e-13. The branch is
//! now fixed by the side of the plane the viewpoint is on. The reference is chi's own general
//! quadrature (a different method: no closed form, no atan2 of the sum).

#![expect(
    clippy::unreadable_literal,
    reason = "the f64 inputs exactly as the calibration found them"
)]

use chi_core::prelude::{Chain, ChiOptions, Method, Point, Singularity, chi};

#[test]
fn a_segment_just_outside_a_ring_edge_is_not_a_whole_winding_off() {
    let ring: Vec<Point<3>> = [
        [-20.346295309682777, -14.271729768918126],
        [-20.846295309682777, -13.405704365133687],
        [-21.846295309682777, -13.405704365133687],
        [-22.346295309682777, -14.271729768918126],
        [-21.846295309682777, -15.137755172702565],
        [-20.846295309682777, -15.137755172702565],
    ]
    .iter()
    .map(|p| Point::<3>::new(p[0], p[1], -13.54463458163728))
    .collect();
    let s = Singularity::closed_polyline(&ring).unwrap();
    let chain = Chain::polyline(
        &[
            Point::<3>::new(-22.096295312029667, -13.838717065670929, -13.76365192327743),
            Point::<3>::new(-22.096295312029667, -13.838717065670929, -13.32561723999713),
        ],
        false,
    )
    .unwrap();
    let closed = chi(&chain, std::slice::from_ref(&s), &ChiOptions::default()).unwrap()[0];
    let quad = chi(
        &chain,
        std::slice::from_ref(&s),
        &ChiOptions {
            method: Method::Quadrature,
            ..ChiOptions::default()
        },
    )
    .unwrap()[0];
    assert!(quad.converged);
    assert!(
        (closed.value - quad.value).abs() <= closed.error + 5.0 * quad.error,
        "closed form {closed:?}, quadrature {quad:?}"
    );
    assert!((quad.value + 0.394_360_4).abs() < 1e-6, "{quad:?}");
}
