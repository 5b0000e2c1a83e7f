//! The general (voxel) skeletoniser against known topology. For each obstacle set, voxelised
//! by cell centres on a grid, the number of loops must be the first Betti number of the free
//! space, every loop vertex must lie in an obstacle or outside the box, and every loop point
//! in a solid voxel or outside. Completeness (Alexander duality) is checked directly where a
//! set of free test loops is known: their linking matrix with the skeleton is unimodular.

#![expect(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "small grid indices, and linking numbers rounded after an integrality check"
)]

use chi_core::prelude::*;
use obstacles::skeleton::voxel::{Adjacency, VoxelGrid};
use obstacles::{ObstacleSet, Shape};

const N: usize = 24;

/// The obstacles voxelised on an N³ grid over [0, 12]³ (voxel 0.5) by cell centres.
fn grid(shapes: Vec<Shape>) -> (ObstacleSet, VoxelGrid) {
    let set = ObstacleSet::new(shapes, 0.0);
    let g = VoxelGrid::from_fn([0.0; 3], [0.5; 3], [N; 3], |c| set.blocked(c));
    (set, g)
}

fn outside(p: [f64; 3]) -> bool {
    p.iter().any(|&x| !(0.0..=12.0).contains(&x))
}

/// Whether `p` lies in a closed solid voxel of `g`.
fn in_solid_voxel(g: &VoxelGrid, p: [f64; 3]) -> bool {
    // The voxels whose closed box holds p (more than one on a shared face).
    let ranges: Vec<Vec<usize>> = (0..3)
        .map(|k| {
            let t = (p[k] - g.min[k]) / g.size[k];
            let lo = (t - 1e-9).floor().max(0.0) as usize;
            let hi = ((t + 1e-9).floor() as usize).min(g.dims[k] - 1);
            (lo..=hi).collect()
        })
        .collect();
    ranges[0].iter().any(|&x| {
        ranges[1]
            .iter()
            .any(|&y| ranges[2].iter().any(|&z| g.solid[g.index([x, y, z])]))
    })
}

/// The loops of both topologies ([`Adjacency::Closed`], [`Adjacency::Face`]), each checked to
/// stay in the obstacles (vertices) and solid voxels (all points); face loops step between
/// face neighbours only (axis-parallel segments inside the box).
fn loops(set: &ObstacleSet, g: &VoxelGrid) -> Vec<Vec<Vec<[f64; 3]>>> {
    [Adjacency::Closed, Adjacency::Face]
        .into_iter()
        .map(|adj| {
            let out = g.loops_with(adj);
            for l in &out {
                check_loop(set, g, &l.points, l.voxel, adj);
            }
            out.into_iter().map(|l| l.points).collect()
        })
        .collect()
}

fn check_loop(set: &ObstacleSet, g: &VoxelGrid, points: &[[f64; 3]], voxel: usize, adj: Adjacency) {
    assert!(g.solid[voxel], "the loop's named voxel {voxel} is solid");
    let n = points.len();
    assert!(n >= 3);
    for (i, &a) in points.iter().enumerate() {
        assert!(
            outside(a) || set.blocked(a),
            "loop vertex {a:?} is neither in an obstacle nor outside"
        );
        let b = points[(i + 1) % n];
        if adj == Adjacency::Face && !outside(a) && !outside(b) {
            let moved = (0..3).filter(|&k| (a[k] - b[k]).abs() > 1e-12).count();
            assert_eq!(moved, 1, "face loop steps diagonally from {a:?} to {b:?}");
        }
        for k in 0..=40 {
            let t = f64::from(k) / 40.0;
            let q: [f64; 3] = std::array::from_fn(|d| a[d] + (b[d] - a[d]) * t);
            assert!(
                outside(q) || in_solid_voxel(g, q),
                "loop point {q:?} (between {a:?} and {b:?}) leaves the solid voxels"
            );
        }
    }
}

fn sing(points: &[[f64; 3]]) -> Singularity<3> {
    let pts: Vec<Point<3>> = points.iter().map(|&p| Point::<3>::from(p)).collect();
    Singularity::closed_polyline(&pts).unwrap()
}

/// Linking number of a closed polyline with a skeleton loop, by χ (an integer up to its
/// error bound, which is asserted).
fn linking(test: &[[f64; 3]], skeleton: &[[f64; 3]]) -> i64 {
    let pts: Vec<Point<3>> = test.iter().map(|&p| Point::<3>::from(p)).collect();
    let chain = Chain::polyline(&pts, true).unwrap();
    let v = chi(&chain, &[sing(skeleton)], &ChiOptions::default()).unwrap()[0];
    let k = v.value.round();
    assert!(
        (v.value - k).abs() <= 1e-6 + 4.0 * v.error,
        "χ = {} is not integral",
        v.value
    );
    k as i64
}

/// A circle in the plane normal to `axis` (0, 1, 2) through `c`.
fn circle(c: [f64; 3], axis: usize, r: f64) -> Vec<[f64; 3]> {
    let (u, w) = ((axis + 1) % 3, (axis + 2) % 3);
    (0..64)
        .map(|i| {
            let t = f64::from(i) / 64.0 * std::f64::consts::TAU;
            let mut p = c;
            p[u] += r * t.cos();
            p[w] += r * t.sin();
            p
        })
        .collect()
}

/// |det| of a small integer matrix (Laplace expansion).
fn det(m: &[Vec<i64>]) -> i64 {
    if m.len() == 1 {
        return m[0][0];
    }
    (0..m.len())
        .map(|j| {
            let minor: Vec<Vec<i64>> = m[1..]
                .iter()
                .map(|r| {
                    r.iter()
                        .enumerate()
                        .filter(|&(k, _)| k != j)
                        .map(|(_, &x)| x)
                        .collect()
                })
                .collect();
            let sign = if j % 2 == 0 { 1 } else { -1 };
            sign * m[0][j] * det(&minor)
        })
        .sum()
}

/// The skeleton is complete for the given free test loops: their linking matrix is
/// unimodular (so the test loops' classes are exactly told apart by the skeleton's).
fn assert_unimodular(tests: &[Vec<[f64; 3]>], sk: &[Vec<[f64; 3]>]) {
    assert_eq!(tests.len(), sk.len());
    let m: Vec<Vec<i64>> = tests
        .iter()
        .map(|t| sk.iter().map(|s| linking(t, s)).collect())
        .collect();
    assert_eq!(det(&m).abs(), 1, "linking matrix {m:?}");
}

fn torus(center: [f64; 3], axis: [f64; 3], major: f64, minor: f64) -> Shape {
    Shape::Torus {
        center,
        axis,
        major,
        minor,
    }
}

fn cuboid(min: [f64; 3], max: [f64; 3]) -> Shape {
    Shape::Box {
        center: std::array::from_fn(|k| f64::midpoint(min[k], max[k])),
        half_extents: std::array::from_fn(|k| (max[k] - min[k]) / 2.0),
        rotation: [0.0; 3],
    }
}

#[test]
fn a_torus_has_one_loop_and_it_links_the_hole() {
    let (set, g) = grid(vec![torus([6.0; 3], [0.0, 0.0, 1.0], 3.0, 1.0)]);
    let all = loops(&set, &g);
    for sk in &all {
        assert_eq!(sk.len(), 1);
    }
    // A small circle around the tube, in free space.
    let around_tube = circle([9.0, 6.0, 6.0], 1, 1.7);
    for sk in &all {
        assert_unimodular(std::slice::from_ref(&around_tube), sk);
    }
}

#[test]
fn a_double_torus_has_two() {
    // Two tori side by side whose tubes overlap: a genus-2 surface's solid.
    let (set, g) = grid(vec![
        torus([4.0, 6.0, 6.0], [0.0, 0.0, 1.0], 2.2, 0.9),
        torus([8.0, 6.0, 6.0], [0.0, 0.0, 1.0], 2.2, 0.9),
    ]);
    let all = loops(&set, &g);
    for sk in &all {
        assert_eq!(sk.len(), 2);
    }
    // Meridians of the two outer tubes (each threads one hole).
    let left = circle([1.8, 6.0, 6.0], 1, 1.45);
    let right = circle([10.2, 6.0, 6.0], 1, 1.45);
    for sk in &all {
        assert_unimodular(&[left.clone(), right.clone()], sk);
    }
}

#[test]
fn an_arch_of_three_boxes_has_one() {
    // Two legs on the floor and a lintel overlapping both: one loop, through the arch and
    // the outside under the floor.
    let (set, g) = grid(vec![
        cuboid([3.0, 5.0, 0.0], [4.0, 7.0, 7.0]),
        cuboid([8.0, 5.0, 0.0], [9.0, 7.0, 7.0]),
        cuboid([2.5, 5.0, 6.5], [9.5, 7.0, 8.0]),
    ]);
    let all = loops(&set, &g);
    for sk in &all {
        assert_eq!(sk.len(), 1);
    }
    // A loop through the arch's opening, around the lintel.
    let through = circle([6.0, 6.0, 7.25], 0, 2.0);
    for sk in &all {
        assert_unimodular(std::slice::from_ref(&through), sk);
    }
}

#[test]
fn a_free_standing_wall_with_two_windows_has_two() {
    let wall = |x0: f64, x1: f64, z0: f64, z1: f64| cuboid([x0, 5.5, z0], [x1, 6.5, z1]);
    // A wall from x 2 to 10, z 2 to 10, with windows x 3.5–5.5 and 6.5–8.5 at z 4.5–7.5.
    let (set, g) = grid(vec![
        wall(2.0, 10.0, 2.0, 4.5),
        wall(2.0, 10.0, 7.5, 10.0),
        wall(2.0, 3.5, 4.0, 8.0),
        wall(5.5, 6.5, 4.0, 8.0),
        wall(8.5, 10.0, 4.0, 8.0),
    ]);
    let all = loops(&set, &g);
    for sk in &all {
        assert_eq!(sk.len(), 2);
    }
    // Horizontal circles through window 1 and around the post at x 2–3.5, and through
    // window 2 and around the post at x 8.5–10.
    let around = |x: f64| circle([x, 6.0, 6.0], 2, 1.4);
    for sk in &all {
        assert_unimodular(&[around(3.0), around(9.0)], sk);
    }
}

#[test]
fn a_ball_and_a_hollow_ball_have_none() {
    let ball = Shape::Ball {
        center: [6.0; 3],
        radius: 3.0,
    };
    let (set, g) = grid(vec![ball]);
    assert!(loops(&set, &g).iter().all(Vec::is_empty));
    // A hollow ball (a cavity: second homology, no loops).
    let set = ObstacleSet::new(
        vec![Shape::Ball {
            center: [6.0; 3],
            radius: 4.0,
        }],
        0.0,
    );
    let g = VoxelGrid::from_fn([0.0; 3], [0.5; 3], [N; 3], |c| {
        set.blocked(c) && (0..3).map(|k| (c[k] - 6.0).powi(2)).sum::<f64>() > 4.0
    });
    let voxels = g.solid_count();
    assert!(voxels > 1000);
    assert!(g.loops().is_empty() && g.loops_with(Adjacency::Face).is_empty());
}

#[test]
fn a_pillar_from_floor_to_ceiling_has_one() {
    let (set, g) = grid(vec![cuboid([5.0, 5.0, 0.0], [7.0, 7.0, 12.0])]);
    let all = loops(&set, &g);
    for sk in &all {
        assert_eq!(sk.len(), 1);
        assert_unimodular(&[circle([6.0, 6.0, 6.0], 2, 2.0)], sk);
    }
    // A stub standing on the floor only has none.
    let (set, g) = grid(vec![cuboid([5.0, 5.0, 0.0], [7.0, 7.0, 6.0])]);
    assert!(loops(&set, &g).iter().all(Vec::is_empty));
}

#[test]
fn a_voxel_cage_has_five() {
    // The 12 edges of a cube as voxel bars: a graph with 8 corners and 12 edges, so
    // 12 − 8 + 1 = 5 independent loops.
    let g = VoxelGrid::from_fn([0.0; 3], [1.0; 3], [12, 12, 12], |c| {
        let on = |x: f64| (x - 3.5).abs() < 0.1 || (x - 8.5).abs() < 0.1;
        let inside = |x: f64| (3.0..=9.0).contains(&x);
        let edges_on = c.iter().filter(|&&x| on(x)).count();
        c.iter().all(|&x| inside(x)) && edges_on >= 2
    });
    for adj in [Adjacency::Closed, Adjacency::Face] {
        cage_basis(&g.loops_with(adj));
    }
}

/// Checks five cage loops against the meridians of the bars.
fn cage_basis(sk: &[obstacles::skeleton::voxel::cycle_basis::VoxelLoop]) {
    assert_eq!(sk.len(), 5);
    // The complement's first homology is generated by meridians of the bars, one relation
    // per corner; the meridians of the bars outside a spanning tree are a basis. Tree: the
    // four vertical bars and three of the bottom square's; the other five are the bottom
    // y-bar at x = 8.5 and the four top bars.
    // A circle of radius 0.9 around the bar along `axis` at ((axis+1)%3, (axis+2)%3) = (a, b),
    // at its middle (the bar's square section reaches 0.71 from its axis).
    let meridian = |axis: usize, a: f64, b: f64| {
        let mut centre = [6.0; 3];
        centre[(axis + 1) % 3] = a;
        centre[(axis + 2) % 3] = b;
        circle(centre, axis, 0.9)
    };
    let tests = vec![
        // y-bar (axis 1) at x = 8.5, z = 3.5: (u, w) = (z, x).
        meridian(1, 3.5, 8.5),
        // Top x-bars (axis 0) at z = 8.5, y = 3.5 and 8.5: (u, w) = (y, z).
        meridian(0, 3.5, 8.5),
        meridian(0, 8.5, 8.5),
        // Top y-bars at z = 8.5, x = 3.5 and 8.5.
        meridian(1, 8.5, 3.5),
        meridian(1, 8.5, 8.5),
    ];
    let pts: Vec<Vec<[f64; 3]>> = sk.iter().map(|l| l.points.clone()).collect();
    assert_unimodular(&tests, &pts);
}

#[test]
fn a_ring_closed_only_through_a_corner_contact_is_a_loop_in_closed_topology_only() {
    // A square ring of voxels in the plane z = 5.5 whose one corner is missing, its two
    // arms touching only along an edge: the union of closed voxels is a ring (one loop);
    // joined by faces only it is an arc (none) — a swept edge may pass through that
    // corner gap.
    let g = VoxelGrid::from_fn([0.0; 3], [1.0; 3], [12, 12, 12], |c| {
        let (x, y) = (c[0], c[1]);
        let ring = (c[2] - 5.5).abs() < 0.1
            && (3.5..=8.5).contains(&x)
            && (3.5..=8.5).contains(&y)
            && ((x - 3.5).abs() < 0.1
                || (x - 8.5).abs() < 0.1
                || (y - 3.5).abs() < 0.1
                || (y - 8.5).abs() < 0.1);
        ring && !((x - 8.5).abs() < 0.1 && (y - 8.5).abs() < 0.1)
    });
    assert_eq!(g.loops_with(Adjacency::Closed).len(), 1);
    assert_eq!(g.loops_with(Adjacency::Face).len(), 0);
}

#[test]
fn a_torus_mesh_has_one_loop_like_the_primitive() {
    let (v, t) = obstacles::shape::mesh::torus([6.0; 3], 3.0, 1.0, 96, 32);
    let (set, g) = grid(vec![Shape::mesh(v, t).unwrap()]);
    let all = loops(&set, &g);
    for sk in &all {
        assert_eq!(sk.len(), 1);
        assert_unimodular(&[circle([9.0, 6.0, 6.0], 1, 1.7)], sk);
    }
}

#[test]
fn a_cage_given_as_an_occupancy_map_has_five() {
    // The cage of `a_voxel_cage_has_five` as a map obstacle (voxel 1, from the origin),
    // voxelised again by cell centres on a grid twice as fine.
    let dims = 12usize;
    let occupied: Vec<u64> = (0..dims * dims * dims)
        .filter(|&i| {
            let c = [i % dims, (i / dims) % dims, i / (dims * dims)];
            let on = |x: usize| x == 3 || x == 8;
            c.iter().all(|x| (3..=8).contains(x)) && c.iter().filter(|&&x| on(x)).count() >= 2
        })
        .map(|i| i as u64)
        .collect();
    let map =
        obstacles::shape::occupancy::VoxelMap::new([0.0; 3], 1.0, [dims; 3], &occupied).unwrap();
    let set = ObstacleSet::new(vec![Shape::Voxels(map)], 0.0);
    let g = VoxelGrid::from_fn([0.0; 3], [0.5; 3], [N; 3], |c| set.blocked(c));
    for adj in [Adjacency::Closed, Adjacency::Face] {
        let sk = g.loops_with(adj);
        for l in &sk {
            check_loop(&set, &g, &l.points, l.voxel, adj);
        }
        cage_basis(&sk);
    }
}
