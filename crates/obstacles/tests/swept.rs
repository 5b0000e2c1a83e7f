//! Swept collision against dense sampling: for random obstacles of every kind, random
//! segments between free points and random robot radii, `segment_blocked` must never
//! admit a segment along which some sampled point lies within the radius of the obstacle,
//! and whenever it blocks one, sampling must find a point within the radius plus half the
//! sampling step (so it is exact, not merely conservative).

use obstacles::shape::occupancy::VoxelMap;
use obstacles::{ObstacleSet, Shape};
use proptest::prelude::*;

fn point() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-4.0..4.0_f64)
}

fn shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        (point(), 0.2..2.0_f64).prop_map(|(center, radius)| Shape::Ball { center, radius }),
        (
            point(),
            prop::array::uniform3(0.1..1.5_f64),
            prop::array::uniform3(-1.0..1.0_f64)
        )
            .prop_map(|(center, half_extents, rotation)| Shape::Box {
                center,
                half_extents,
                rotation
            }),
        (point(), point(), 0.1..1.0_f64).prop_map(|(a, b, radius)| Shape::Capsule { a, b, radius }),
        (
            point(),
            prop::array::uniform3(-1.0..1.0_f64),
            1.0..2.5_f64,
            0.1..0.9_f64
        )
            .prop_map(|(center, axis, major, minor)| {
                let n = axis.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-3);
                Shape::Torus {
                    center,
                    axis: if n > 1e-3 {
                        axis.map(|x| x / n)
                    } else {
                        [0.0, 0.0, 1.0]
                    },
                    major,
                    minor,
                }
            }),
        prop::collection::vec(point(), 4..12)
            .prop_filter_map("flat hull", |p| Shape::convex(p).ok()),
        (point(), 1.0..2.5_f64, 0.2..0.9_f64).prop_map(|(c, major, minor)| {
            let (v, t) = obstacles::shape::mesh::torus(c, major, minor, 24, 12);
            Shape::mesh(v, t).expect("a torus mesh is closed")
        }),
        (
            point(),
            0.2..1.0_f64,
            prop::collection::vec(0u64..64, 1..20)
        )
            .prop_map(|(origin, size, occupied)| Shape::Voxels(
                VoxelMap::new(origin, size, [4, 4, 4], &occupied).expect("in range")
            )),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn swept_agrees_with_dense_sampling(
        s in shape(),
        a in prop::array::uniform3(-6.0..6.0_f64),
        b in prop::array::uniform3(-6.0..6.0_f64),
        r in 0.0..0.6_f64,
    ) {
        let set = ObstacleSet::new(vec![s], r);
        prop_assume!(!set.blocked(a) && !set.blocked(b));
        let o = &set.obstacles()[0];
        let n = 4000;
        let len = (0..3).map(|k| (b[k] - a[k]).powi(2)).sum::<f64>().sqrt();
        let nearest = (0..=n)
            .map(|i| {
                let t = f64::from(i) / f64::from(n);
                o.distance(std::array::from_fn(|k| a[k] + (b[k] - a[k]) * t))
            })
            .fold(f64::INFINITY, f64::min);
        let blocked = set.segment_blocked(a, b);
        if blocked {
            // Distance is 1-Lipschitz: the true minimum is within half a step of a sample.
            let slack = 0.5 * len / f64::from(n) + 1e-9;
            prop_assert!(nearest <= r + slack, "blocked, but no sample is nearer than {nearest} (radius {r})");
        } else {
            prop_assert!(nearest > r, "admitted, but a sample is {nearest} from it (radius {r})");
        }
    }
}

/// Segments passing each kind of obstacle at a known distance d: blocked iff d ≤ radius,
/// checked 1e-9 either side of the threshold.
#[test]
fn thresholds_at_known_distances() {
    let cases: Vec<(Shape, [f64; 3], [f64; 3], f64)> = vec![
        // A torus about z (R = 2, r = 0.5): the line y = 2.6 in z = 0 passes 0.1 from it.
        (
            Shape::Torus {
                center: [0.0; 3],
                axis: [0.0, 0.0, 1.0],
                major: 2.0,
                minor: 0.5,
            },
            [-5.0, 2.6, 0.0],
            [5.0, 2.6, 0.0],
            0.1,
        ),
        // Over the tube at height 0.8: 0.3 from it.
        (
            Shape::Torus {
                center: [0.0; 3],
                axis: [0.0, 0.0, 1.0],
                major: 2.0,
                minor: 0.5,
            },
            [-5.0, 0.0, 0.8],
            [5.0, 0.0, 0.8],
            0.3,
        ),
        // A unit cube's edge at (1, 1, z), passed diagonally at distance 0.25.
        (
            Shape::Box {
                center: [0.0; 3],
                half_extents: [1.0; 3],
                rotation: [0.0; 3],
            },
            [
                1.0 + 0.25 / 2f64.sqrt() + 3.0,
                1.0 + 0.25 / 2f64.sqrt() - 3.0,
                0.0,
            ],
            [
                1.0 + 0.25 / 2f64.sqrt() - 3.0,
                1.0 + 0.25 / 2f64.sqrt() + 3.0,
                0.0,
            ],
            0.25,
        ),
        // One voxel [1, 2]³ of a map, passed along x at y = 2.4, z = 1.5: 0.4 from it.
        (
            Shape::Voxels(VoxelMap::new([0.0; 3], 1.0, [3, 3, 3], &[13]).unwrap()),
            [-3.0, 2.4, 1.5],
            [6.0, 2.4, 1.5],
            0.4,
        ),
    ];
    for (shape, a, b, d) in cases {
        let near = ObstacleSet::new(vec![shape.clone()], d + 1e-9);
        let far = ObstacleSet::new(vec![shape.clone()], d - 1e-9);
        assert!(near.segment_blocked(a, b), "{shape:?} at {d} + 1e-9");
        assert!(!far.segment_blocked(a, b), "{shape:?} at {d} − 1e-9");
    }
}

fn motion() -> impl Strategy<Value = obstacles::Motion> {
    (
        prop::array::uniform3(-1.0..1.0_f64),
        prop::array::uniform3(-2.0..2.0_f64),
        -1.5..1.5_f64,
        prop::array::uniform3(-0.8..0.8_f64),
    )
        .prop_map(|(axis, center, w, velocity)| obstacles::Motion {
            rotation: obstacles::Rotation::new(axis, center, w),
            velocity,
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// The same for moving obstacles: the robot moves linearly from a at t0 to b at t0 + dt
    /// while the obstacle moves rigidly; sampled in time.
    #[test]
    fn moving_swept_agrees_with_dense_sampling(
        s in shape(),
        m in motion(),
        a in prop::array::uniform3(-6.0..6.0_f64),
        b in prop::array::uniform3(-6.0..6.0_f64),
        t0 in -2.0..2.0_f64,
        dt in 0.2..2.0_f64,
        r in 0.0..0.6_f64,
    ) {
        let set = ObstacleSet::with_motions(vec![s], vec![m], r);
        prop_assume!(!set.blocked_at(a, t0) && !set.blocked_at(b, t0 + dt));
        let o = &set.obstacles()[0];
        let n = 4000;
        let at = |u: f64| -> ([f64; 3], f64) {
            (std::array::from_fn(|k| a[k] + (b[k] - a[k]) * u), t0 + dt * u)
        };
        let dist = |u: f64| {
            let (p, t) = at(u);
            o.distance(m.invert(p, t))
        };
        let nearest = (0..=n).map(|i| dist(f64::from(i) / f64::from(n))).fold(f64::INFINITY, f64::min);
        let blocked = set.segment_blocked_during((a, t0), (b, t0 + dt));
        if blocked {
            // Between samples the mapped point moves at most |ẋ − v| + |ω| · reach.
            let w = m.rotation.map_or(0.0, |r| r.angular_velocity.abs());
            let speed = (0..3).map(|k| ((b[k] - a[k]) / dt - m.velocity[k]).powi(2)).sum::<f64>().sqrt()
                + w * 20.0;
            let slack = 0.5 * speed * dt / f64::from(n) + 1e-6;
            prop_assert!(nearest <= r + slack, "blocked, but no sample is nearer than {nearest} (radius {r}, slack {slack})");
        } else {
            prop_assert!(nearest > r, "admitted, but a sample is {nearest} from it (radius {r})");
        }
    }
}

/// A robot waiting at a point while a torus (and a voxel map) slides past at a known
/// closest distance: blocked iff that distance ≤ the radius, 1e-6 either side (the robot's
/// relative path runs along the core circle's tangent there, a fourth-order contact, which
/// the bisection resolves to about 1e-7 within its budget and counts as contact below).
/// Then beside a torus spinning about its own axis (the distance a plateau): exact 1e-3
/// either side, and 1e-9 inside the reach still blocked.
#[test]
fn moving_thresholds_at_known_distances() {
    let slide = obstacles::Motion {
        rotation: None,
        velocity: [1.0, 0.0, 0.0],
    };
    // Core circle radius 2 about z through (−5 + t, 0, 0): it passes (0, 2, 0) at t = 5; the
    // robot waits at (0, 2, 0.8) over t ∈ [0, 10]: closest distance to the tube 0.3.
    let torus = Shape::Torus {
        center: [-5.0, 0.0, 0.0],
        axis: [0.0, 0.0, 1.0],
        major: 2.0,
        minor: 0.5,
    };
    // Voxel [1, 2]³ of a map sliding from origin (−6, 0, 0): its box passes x ∈ [−5 + t,
    // −4 + t] over y, z ∈ [1, 2]; the robot waits at (0, 2.4, 1.5): closest 0.4.
    let map = Shape::Voxels(VoxelMap::new([-6.0, 0.0, 0.0], 1.0, [3, 3, 3], &[13]).unwrap());
    for (shape, p, d) in [(torus, [0.0, 2.0, 0.8], 0.3), (map, [0.0, 2.4, 1.5], 0.4)] {
        for (r, want) in [(d + 1e-6, true), (d - 1e-6, false)] {
            let set = ObstacleSet::with_motions(vec![shape.clone()], vec![slide], r);
            assert_eq!(
                set.segment_blocked_during((p, 0.0), (p, 10.0)),
                want,
                "{shape:?}, radius {r}"
            );
        }
    }
    let spin = obstacles::Motion {
        rotation: obstacles::Rotation::new([0.0, 0.0, 1.0], [0.0; 3], 0.7),
        velocity: [0.0; 3],
    };
    let torus = Shape::Torus {
        center: [0.0; 3],
        axis: [0.0, 0.0, 1.0],
        major: 2.0,
        minor: 0.5,
    };
    let p = [0.0, 2.0, 0.8];
    for (r, want) in [(0.3 + 1e-3, true), (0.3 - 1e-3, false), (0.3 + 1e-9, true)] {
        let set = ObstacleSet::with_motions(vec![torus.clone()], vec![spin], r);
        assert_eq!(
            set.segment_blocked_during((p, 0.0), (p, 10.0)),
            want,
            "radius {r}"
        );
    }
}
