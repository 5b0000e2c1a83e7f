//! Bad input is a typed error naming what is wrong, never a panic or a silent value.

use crate::common::ring;
use chi_core::prelude::*;

#[test]
fn an_open_polyline_is_not_a_singularity() {
    let pts = ring(8, 1.0, [0.0; 3]);
    let e = Singularity::polyline(&pts, false).unwrap_err();
    assert!(matches!(e, ChiError::OpenPolyline { .. }), "{e}");
    assert!(e.to_string().contains("open polyline"), "{e}");
    // An open chain of segments given as simplices has a boundary too.
    let segs: Vec<Simplex<3>> = pts
        .windows(2)
        .map(|w| Simplex::new(vec![w[0], w[1]]))
        .collect();
    let e = Singularity::new(segs).unwrap_err();
    assert!(
        matches!(e, ChiError::OpenBoundary { net, .. } if net.abs() == 1),
        "{e}"
    );
}

#[test]
fn nan_is_rejected() {
    let mut pts = ring(8, 1.0, [0.0; 3]);
    pts[3].y = f64::NAN;
    let e = Singularity::closed_polyline(&pts).unwrap_err();
    assert_eq!(
        e,
        ChiError::NonFinite {
            simplex: 2,
            vertex: 1
        }
    );
    let e = Chain::polyline(
        &[
            Point::<2>::new(0.0, 0.0),
            Point::<2>::new(f64::INFINITY, 1.0),
        ],
        false,
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            ChiError::NonFinite {
                simplex: 0,
                vertex: 1
            }
        ),
        "{e}"
    );
}

#[test]
fn mixed_dimensions_are_rejected() {
    let p = |x: f64, y: f64| Point::<3>::new(x, y, 0.0);
    let e = Singularity::new(vec![
        Simplex::new(vec![p(0.0, 0.0), p(1.0, 0.0)]),
        Simplex::new(vec![p(1.0, 0.0), p(0.0, 1.0), p(0.0, 0.0)]),
    ])
    .unwrap_err();
    assert_eq!(
        e,
        ChiError::MixedDimension {
            simplex: 1,
            expected: 1,
            found: 2
        }
    );
    // A chain of segments against a surface singularity in R^3 does not add up to D − 1.
    let tri = ChiError::DimensionMismatch {
        d: 3,
        chain_dim: 1,
        n: 2,
        component: 0,
        singularity_dim: 0,
        expected: 1,
    };
    let charge = Singularity::point(Point::<3>::zeros(), 1.0).unwrap();
    let path = Chain::polyline(&[p(2.0, 0.0), p(3.0, 0.0)], false).unwrap();
    assert_eq!(
        chi(&path, &[charge], &ChiOptions::default()).unwrap_err(),
        tri
    );
}

#[test]
fn zero_length_and_flat_simplices_are_degenerate() {
    let p = |x: f64| Point::<3>::new(x, 0.0, 0.0);
    let e = Chain::new(vec![Simplex::new(vec![p(1.0), p(1.0)])]).unwrap_err();
    assert!(
        matches!(e, ChiError::DegenerateSimplex { simplex: 0, .. }),
        "{e}"
    );
    let flat = Simplex::new(vec![p(0.0), p(1.0), p(2.0)]);
    assert!(matches!(
        flat.validate(4),
        Err(ChiError::DegenerateSimplex { simplex: 4, .. })
    ));
}

#[test]
fn a_chain_touching_s_is_an_error() {
    let s = Singularity::closed_polyline(&ring(16, 1.0, [0.0; 3])).unwrap();
    let through = Chain::polyline(
        &[
            Point::<3>::new(1.0, 0.0, -1.0),
            Point::<3>::new(1.0, 0.0, 1.0),
        ],
        false,
    )
    .unwrap();
    let e = chi(&through, std::slice::from_ref(&s), &ChiOptions::default()).unwrap_err();
    assert!(
        matches!(
            e,
            ChiError::TouchesSingularity {
                chain_simplex: 0,
                component: 0,
                ..
            }
        ),
        "{e}"
    );
    // Just inside the tolerance (1e-9 of the bounding diagonal ≈ 3e-9) also counts.
    let grazing = Chain::polyline(
        &[
            Point::<3>::new(1.0 + 1e-10, 0.0, -1.0),
            Point::<3>::new(1.0 + 1e-10, 0.0, 1.0),
        ],
        false,
    )
    .unwrap();
    assert!(matches!(
        chi(&grazing, std::slice::from_ref(&s), &ChiOptions::default()),
        Err(ChiError::TouchesSingularity { .. })
    ));
    // Farther than the tolerance is a (large but finite) value.
    let near = Chain::polyline(
        &[
            Point::<3>::new(1.0 + 1e-6, 0.0, -1.0),
            Point::<3>::new(1.0 + 1e-6, 0.0, 1.0),
        ],
        false,
    )
    .unwrap();
    assert!(chi(&near, &[s], &ChiOptions::default()).is_ok());
}

#[test]
fn disconnected_components_and_bad_signs_are_rejected() {
    let mut two: Vec<Simplex<3>> = Vec::new();
    for c in [[0.0, 0.0, 0.0], [5.0, 0.0, 0.0]] {
        let r = ring(6, 1.0, c);
        two.extend((0..6).map(|i| Simplex::new(vec![r[i], r[(i + 1) % 6]])));
    }
    assert_eq!(
        Singularity::new(two).unwrap_err(),
        ChiError::Disconnected { simplex: 6 }
    );
    assert!(matches!(
        Singularity::point(Point::<2>::zeros(), 0.5),
        Err(ChiError::BadSimplex { .. })
    ));
}

#[test]
fn an_open_surface_names_its_boundary_face() {
    let p = |x: f64, y: f64| Point::<3>::new(x, y, 0.0);
    let e = Singularity::new(vec![Simplex::new(vec![
        p(0.0, 0.0),
        p(1.0, 0.0),
        p(0.0, 1.0),
    ])])
    .unwrap_err();
    let msg = e.to_string();
    assert!(
        matches!(e, ChiError::OpenBoundary { simplex: 0, .. }),
        "{msg}"
    );
    assert!(
        msg.contains("(1, 0, 0)"),
        "the message names the face's vertices: {msg}"
    );
}
