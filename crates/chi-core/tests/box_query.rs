//! `ClassKeys::may_cross_in` in the plane, where the cones are rays along one direction and
//! the answer comes from the ray index over the box's corners: a box it calls clear must hold
//! no segment that crosses a ray or touches a point, by `edge_crossings` of each segment
//! (the per-segment query and the exact predicates, a separate path). A graph's memo gives
//! every edge of a vertex a zero delta on the box's word, so a clear box with a crossing
//! segment inside would be a wrong class key.

use chi_core::prelude::*;
use proptest::prelude::*;

use crate::common::int_points;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn no_segment_in_a_clear_box_crosses_a_ray(
        holes in int_points::<2>(0, 12, 1..30),
        boxes in prop::collection::vec((0.0f64..13.0, 0.0f64..13.0, 0.0f64..3.0, 0.0f64..3.0), 20),
        fractions in prop::collection::vec((0.0f64..=1.0, 0.0f64..=1.0, 0.0f64..=1.0, 0.0f64..=1.0), 12),
    ) {
        // Holes at cell centres (x + ½), boxes and segments anywhere around them.
        let mut sings = Vec::new();
        for h in &holes {
            let p = Point::<2>::new(h[0] + 0.5, h[1] + 0.5);
            if sings.iter().all(|s: &Singularity<2>| (s.simplices()[0].vertices()[0] - p).norm() > 0.0) {
                sings.push(Singularity::point(p, 1.0).unwrap());
            }
        }
        let keys = ClassKeys::new(&sings, KeyOptions::default()).unwrap();
        let mut out = Vec::new();
        for (x, y, w, h) in boxes {
            let (lo, hi) = (Point::<2>::new(x, y), Point::<2>::new(x + w, y + h));
            if keys.may_cross_in(&lo, &hi) {
                continue;
            }
            let at = |fx: f64, fy: f64| Point::<2>::new(x + fx * w, y + fy * h);
            // The box's sides and diagonals, and segments between points inside it.
            let mut segments = vec![
                (at(0.0, 0.0), at(1.0, 0.0)),
                (at(1.0, 0.0), at(1.0, 1.0)),
                (at(1.0, 1.0), at(0.0, 1.0)),
                (at(0.0, 1.0), at(0.0, 0.0)),
                (at(0.0, 0.0), at(1.0, 1.0)),
                (at(1.0, 0.0), at(0.0, 1.0)),
            ];
            segments.extend(fractions.iter().map(|&(a, b, c, d)| (at(a, b), at(c, d))));
            for (a, b) in segments {
                if a == b {
                    continue;
                }
                let r = keys.edge_crossings(&a, &b, &mut out);
                prop_assert!(r.is_ok(), "clear box {lo:?}–{hi:?}: {a:?}–{b:?} touches: {r:?}");
                prop_assert!(
                    out.is_empty(),
                    "clear box {lo:?}–{hi:?}: {a:?}–{b:?} crosses {out:?}"
                );
            }
        }
    }
}

/// Not vacuous: on a map-like set of holes most small boxes away from the rays are clear,
/// and a box around a hole never is.
#[test]
fn small_boxes_away_from_the_rays_are_clear_and_boxes_at_a_hole_are_not() {
    let holes = [(3.5, 3.5), (8.5, 2.5), (5.5, 9.5)];
    let sings: Vec<Singularity<2>> = holes
        .iter()
        .map(|&(x, y)| Singularity::point(Point::<2>::new(x, y), 1.0).unwrap())
        .collect();
    let keys = ClassKeys::new(&sings, KeyOptions::default()).unwrap();
    let mut clear = 0;
    for i in 0..20 {
        for j in 0..20 {
            let lo = Point::<2>::new(f64::from(i) * 0.6, f64::from(j) * 0.6);
            let hi = lo + Point::<2>::new(1.0, 1.0);
            clear += usize::from(!keys.may_cross_in(&lo, &hi));
        }
    }
    assert!(clear > 200, "only {clear} of 400 boxes clear");
    for &(x, y) in &holes {
        let p = Point::<2>::new(x, y);
        let d = Point::<2>::new(0.5, 0.5);
        assert!(keys.may_cross_in(&(p - d), &(p + d)));
    }
}
