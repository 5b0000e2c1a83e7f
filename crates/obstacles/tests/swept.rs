//! Swept collision against dense sampling: for random obstacles of every kind, random
//! segments between free points and random robot radii, `segment_blocked` must never
//! admit a segment along which some sampled point lies within the radius of the obstacle,
//! and whenever it blocks one, sampling must find a point within the radius plus half the
//! sampling step (so it is exact, not merely conservative).

use obstacles::voxel_map::VoxelMap;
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
            let (v, t) = obstacles::mesh::torus(c, major, minor, 24, 12);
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
