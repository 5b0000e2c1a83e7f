//! The hole count by Euler characteristic ([`obstacles::skeleton::voxel::betti::hole_count`]) against the
//! voxel skeletoniser's loops (thinning, then a GF(2) cycle basis): two independent ways to
//! the first Betti number, on random voxel sets in both topologies, 3-D and 2-D, and on
//! shapes whose count is known (a ring 1, a cage of 12 bars 5, a hollow ball 0).

use obstacles::skeleton::voxel::betti::hole_count;
use obstacles::skeleton::voxel::{Adjacency, VoxelGrid};
use proptest::prelude::*;

fn grid(dims: [usize; 3], solid: Vec<bool>, planar: bool) -> VoxelGrid {
    VoxelGrid {
        min: [0.0; 3],
        size: [1.0; 3],
        dims,
        solid,
        planar,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn euler_count_equals_the_cycle_basis_in_3d(
        nx in 1usize..7, ny in 1usize..7, nz in 1usize..6, fill in 0.1f64..0.7,
        seed in any::<u64>(),
    ) {
        let mut x = seed | 1;
        let solid: Vec<bool> = (0..nx * ny * nz)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x % 1000) as f64 / 1000.0 < fill
            })
            .collect();
        let g = grid([nx, ny, nz], solid, false);
        for adj in [Adjacency::Closed, Adjacency::Face] {
            prop_assert_eq!(hole_count(&g, adj), g.loops_with(adj).len(), "{:?}", adj);
        }
    }

    #[test]
    fn euler_count_equals_the_hole_points_in_2d(
        nx in 1usize..12, ny in 1usize..12, fill in 0.1f64..0.7, seed in any::<u64>(),
    ) {
        let mut x = seed | 1;
        let solid: Vec<bool> = (0..nx * ny)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x % 1000) as f64 / 1000.0 < fill
            })
            .collect();
        let g = grid([nx, ny, 1], solid, true);
        for adj in [Adjacency::Closed, Adjacency::Face] {
            prop_assert_eq!(hole_count(&g, adj), g.hole_points_with(adj).len(), "{:?}", adj);
        }
    }
}

#[test]
fn known_shapes_have_their_known_counts() {
    // A square ring (one hole), floating in a 9³ box.
    let ring = VoxelGrid::from_fn([0.0; 3], [1.0; 3], [9, 9, 9], |c| {
        let (x, y) = (c[0] - 4.5, c[1] - 4.5);
        (c[2] - 4.5).abs() < 0.6 && x.abs().max(y.abs()) < 2.6 && x.abs().max(y.abs()) > 1.4
    });
    // The 12 edges of a cube as bars: the free space has 5 independent loops through its
    // faces (6 faces, one relation).
    let cage = VoxelGrid::from_fn([0.0; 3], [1.0; 3], [9, 9, 9], |c| {
        let on = |v: f64| (v - 2.5).abs() < 0.6 || (v - 6.5).abs() < 0.6;
        let inside = |v: f64| (2.0..7.0).contains(&v);
        let k = (0..3).filter(|&k| on(c[k])).count();
        (0..3).all(|k| inside(c[k])) && k >= 2
    });
    // A hollow ball: a cavity (b₂ of the solid), no loop.
    let hollow = VoxelGrid::from_fn([0.0; 3], [1.0; 3], [11, 11, 11], |c| {
        let r = ((c[0] - 5.5).powi(2) + (c[1] - 5.5).powi(2) + (c[2] - 5.5).powi(2)).sqrt();
        (2.0..4.0).contains(&r)
    });
    // A pillar from floor to ceiling: one loop through the outside.
    let pillar = VoxelGrid::from_fn([0.0; 3], [1.0; 3], [5, 5, 5], |c| {
        (c[0] - 2.5).abs() < 0.6 && (c[1] - 2.5).abs() < 0.6
    });
    for adj in [Adjacency::Closed, Adjacency::Face] {
        assert_eq!(hole_count(&ring, adj), 1);
        assert_eq!(hole_count(&cage, adj), 5);
        assert_eq!(hole_count(&hollow, adj), 0);
        assert_eq!(hole_count(&pillar, adj), 1);
    }
}
