//! `ClassKeys::components_meeting`, `component_crossings` and `edge_crossings_where`: what
//! smoothing relies on to compare two paths' classes over the few components near them.
//!
//! The fact used: around a closed polygon L, the summed crossing counts of a component whose
//! singularity misses L's bounding box are zero (its winding or linking number with L). It is
//! checked here against the full crossing vectors of every edge, whose sums around closed
//! polygons are the winding and linking numbers (`intersection.rs` checks those against
//! angle sums and closed forms).

use chi_core::prelude::*;
use proptest::prelude::*;

use crate::common::int_points;

/// Checks the three entry points on the closed polygon `ring` against `keys`' full
/// crossings. `None` when an edge touches a singularity (the case is skipped).
fn check<const D: usize>(keys: &ClassKeys<D>, ring: &[Point<D>]) -> Option<()> {
    let n = ring.len();
    let mut total = vec![0i64; keys.len()];
    for i in 0..n {
        let (a, b) = (&ring[i], &ring[(i + 1) % n]);
        let full = keys.crossings(a, b).ok()?;
        for (c, &x) in full.iter().enumerate() {
            total[c] += i64::from(x);
            // One component's own simplices give its entry of the full vector.
            assert_eq!(
                keys.component_crossings(a, b, c).unwrap(),
                x,
                "component {c}"
            );
        }
        // Filtering by component gives the full list's entries for those components.
        let mut odd = Vec::new();
        keys.edge_crossings_where(a, b, |c| c % 2 == 1, &mut odd)
            .unwrap();
        let want: Vec<(usize, i32)> = full
            .iter()
            .enumerate()
            .filter(|&(c, &x)| c % 2 == 1 && x != 0)
            .map(|(c, &x)| (c, x))
            .collect();
        let got: Vec<(usize, i32)> = odd.iter().map(|c| (c.component, c.delta)).collect();
        assert_eq!(got, want);
    }
    let (mut lo, mut hi) = (ring[0], ring[0]);
    for p in ring {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let mut near = Vec::new();
    keys.components_meeting((&lo, &hi), &mut near);
    assert!(near.windows(2).all(|w| w[0] < w[1]), "ascending: {near:?}");
    for (c, &t) in total.iter().enumerate() {
        if near.binary_search(&c).is_err() {
            assert_eq!(
                t, 0,
                "component {c} misses the box {lo:?}–{hi:?} but winds {t}"
            );
        }
    }
    Some(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1500))]

    /// D = 2: polygons on an integer grid around holes at half-integer points.
    #[test]
    fn far_holes_have_zero_winding_and_the_filters_agree(
        ring in int_points::<2>(-4, 4, 3..10),
        holes in int_points::<2>(-5, 4, 1..12),
    ) {
        let s: Vec<Singularity<2>> = holes
            .iter()
            .map(|h| Singularity::point(h + Point::<2>::new(0.5, 0.5), 1.0).unwrap())
            .collect();
        let keys = ClassKeys::new(&s, KeyOptions::default()).unwrap();
        let _ = check(&keys, &ring);
    }

    /// D = 3: polygons against small square rings (closed polylines), some linked.
    #[test]
    fn far_rings_have_zero_linking_and_the_filters_agree(
        ring in int_points::<3>(-3, 3, 3..9),
        corners in int_points::<3>(-4, 3, 1..6),
        sizes in prop::collection::vec(1i32..3, 6),
    ) {
        let s: Vec<Singularity<3>> = corners
            .iter()
            .zip(&sizes)
            .map(|(c, &e)| {
                let (o, e) = (c + Point::<3>::new(0.5, 0.5, 0.5), f64::from(e));
                let sq = [
                    o,
                    o + Point::<3>::new(e, 0.0, 0.0),
                    o + Point::<3>::new(e, e, 0.0),
                    o + Point::<3>::new(0.0, e, 0.0),
                ];
                Singularity::closed_polyline(&sq).unwrap()
            })
            .collect();
        let keys = ClassKeys::new(&s, KeyOptions::default()).unwrap();
        let _ = check(&keys, &ring);
    }
}

/// The claim is not vacuous: loops around near holes do wind (the cases above meet both).
#[test]
fn a_square_around_a_hole_winds_once_and_the_hole_is_near() {
    let s = [
        Singularity::point(Point::<2>::new(0.5, 0.5), 1.0).unwrap(),
        Singularity::point(Point::<2>::new(9.5, 0.5), 1.0).unwrap(),
    ];
    let keys = ClassKeys::new(&s, KeyOptions::default()).unwrap();
    let sq = [
        Point::<2>::new(0.0, 0.0),
        Point::<2>::new(1.0, 0.0),
        Point::<2>::new(1.0, 1.0),
        Point::<2>::new(0.0, 1.0),
    ];
    let total: i32 = (0..4)
        .map(|i| {
            keys.component_crossings(&sq[i], &sq[(i + 1) % 4], 0)
                .unwrap()
        })
        .sum();
    assert_eq!(total.abs(), 1);
    let mut near = Vec::new();
    keys.components_meeting((&sq[0], &sq[2]), &mut near);
    assert_eq!(near, [0]);
}
