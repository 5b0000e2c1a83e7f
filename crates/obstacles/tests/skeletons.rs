//! Skeletons against known topology: each lies inside its obstacle or outside the workspace,
//! and the number of loops is the first Betti number of the obstacle's complement.

use chi_core::prelude::Point;
use obstacles::skeleton::primitive::skeletons_3d;
use obstacles::{ObstacleSet, Shape, SkeletonError, Workspace};

const WS: Workspace = Workspace {
    min: [0.0; 3],
    max: [16.0; 3],
};

fn torus() -> Shape {
    Shape::Torus {
        center: [8.0, 8.0, 8.0],
        axis: [0.0, 0.0, 1.0],
        major: 3.6,
        minor: 0.9,
    }
}

/// Every point of every skeleton segment (sampled finely) is inside the obstacle it came from
/// or outside the workspace.
fn check_inside(set: &ObstacleSet, skel: &[(usize, chi_core::prelude::Singularity<3>)]) {
    for (i, s) in skel {
        for simplex in s.simplices() {
            let (a, b) = (simplex.vertices()[0], simplex.vertices()[1]);
            for k in 0..=50 {
                let p: Point<3> = a + (b - a) * (f64::from(k) / 50.0);
                let outside = (0..3).any(|d| p[d] < WS.min[d] || p[d] > WS.max[d]);
                assert!(
                    outside || set.obstacles()[*i].contains([p.x, p.y, p.z], 1e-9),
                    "skeleton of {i} leaves its obstacle at {p:?}"
                );
            }
        }
    }
}

#[test]
fn betti_numbers_of_primitives() {
    let tube = Shape::Tube {
        points: vec![
            [3.0, 3.0, 3.0],
            [6.0, 3.0, 3.0],
            [6.0, 6.0, 4.0],
            [3.0, 6.0, 3.0],
        ],
        radius: 0.6,
        closed: true,
    };
    let cases: Vec<(Shape, usize)> = vec![
        (torus(), 1),
        (tube, 1),
        (
            Shape::Tube {
                points: vec![[3.0, 3.0, 3.0], [6.0, 3.0, 3.0], [6.0, 6.0, 4.0]],
                radius: 0.6,
                closed: false,
            },
            0,
        ),
        (
            Shape::Ball {
                center: [5.0, 5.0, 5.0],
                radius: 2.0,
            },
            0,
        ),
        (
            Shape::Box {
                center: [5.0, 5.0, 5.0],
                half_extents: [1.0, 2.0, 1.5],
                rotation: [0.3, 0.1, 0.0],
            },
            0,
        ),
        (
            Shape::Capsule {
                a: [3.0, 3.0, 3.0],
                b: [9.0, 5.0, 4.0],
                radius: 1.0,
            },
            0,
        ),
        // A pillar from floor to ceiling: one loop, closed through the outside.
        (
            Shape::Box {
                center: [8.0, 8.0, 8.0],
                half_extents: [0.8, 0.8, 8.0],
                rotation: [0.0; 3],
            },
            1,
        ),
        // A box touching only the floor: no loop.
        (
            Shape::Box {
                center: [8.0, 8.0, 2.0],
                half_extents: [0.8, 0.8, 2.0],
                rotation: [0.0; 3],
            },
            0,
        ),
        // A beam through a corner region (one connected contact): no loop.
        (
            Shape::Ball {
                center: [0.0, 0.0, 0.0],
                radius: 3.0,
            },
            0,
        ),
    ];
    for (shape, betti) in cases {
        let set = ObstacleSet::new(vec![shape.clone()], 0.0);
        let skel = skeletons_3d(&set, &WS, 1.0).unwrap();
        assert_eq!(skel.len(), betti, "{shape:?}");
        check_inside(&set, &skel);
    }
}

#[test]
fn overlaps_that_may_make_loops_are_errors() {
    let b = |c: [f64; 3], h: [f64; 3]| Shape::Box {
        center: c,
        half_extents: h,
        rotation: [0.0; 3],
    };
    // An arch: two legs and a lintel.
    let arch = vec![
        b([5.0, 8.0, 3.0], [0.5, 0.5, 3.0]),
        b([11.0, 8.0, 3.0], [0.5, 0.5, 3.0]),
        b([8.0, 8.0, 6.5], [3.5, 0.5, 0.5]),
    ];
    let e = skeletons_3d(&ObstacleSet::new(arch, 0.0), &WS, 1.0).unwrap_err();
    assert!(matches!(e, SkeletonError::Overlap { .. }), "{e}");
    // A ball through the torus' tube.
    let through = ObstacleSet::new(
        vec![
            torus(),
            Shape::Ball {
                center: [11.6, 8.0, 8.0],
                radius: 1.0,
            },
        ],
        0.0,
    );
    let e = skeletons_3d(&through, &WS, 1.0).unwrap_err();
    assert!(
        matches!(e, SkeletonError::Overlap { a: 0, b: 1, .. }),
        "{e}"
    );
    // Two overlapping balls: a contractible union, accepted.
    let ok = ObstacleSet::new(
        vec![
            Shape::Ball {
                center: [5.0, 5.0, 5.0],
                radius: 1.0,
            },
            Shape::Ball {
                center: [6.5, 5.0, 5.0],
                radius: 1.0,
            },
        ],
        0.0,
    );
    assert_eq!(skeletons_3d(&ok, &WS, 1.0).unwrap().len(), 0);
    // Separate balls that overlap once grown by the robot radius count as overlapping.
    let grown = ObstacleSet::new(
        vec![
            torus(),
            Shape::Ball {
                center: [11.6, 8.0, 10.9],
                radius: 1.0,
            },
        ],
        0.8,
    );
    let apart = ObstacleSet::new(
        vec![
            torus(),
            Shape::Ball {
                center: [11.6, 8.0, 10.9],
                radius: 1.0,
            },
        ],
        0.0,
    );
    assert!(skeletons_3d(&apart, &WS, 1.0).is_ok());
    assert!(matches!(
        skeletons_3d(&grown, &WS, 1.0),
        Err(SkeletonError::Overlap { .. })
    ));
}

#[test]
fn cell_centre_collision() {
    let set = ObstacleSet::new(vec![torus()], 0.25);
    // On the core circle, inside the tube, just outside the tube, and the free centre.
    assert!(set.blocked([11.6, 8.0, 8.0]));
    assert!(set.blocked([11.6 + 0.9 + 0.2, 8.0, 8.0]));
    assert!(!set.blocked([11.6 + 0.9 + 0.3, 8.0, 8.0]));
    assert!(!set.blocked([8.0, 8.0, 8.0]));
    let rotated = ObstacleSet::new(
        vec![Shape::Box {
            center: [0.0; 3],
            half_extents: [2.0, 0.5, 0.5],
            rotation: [0.0, 0.0, std::f64::consts::FRAC_PI_2],
        }],
        0.0,
    );
    assert!(rotated.blocked([0.0, 1.9, 0.0]) && !rotated.blocked([1.9, 0.0, 0.0]));
}
