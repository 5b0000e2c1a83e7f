//! Headline job 2 with the library API: 3-D space + time around a loop rotating about an
//! axis (10³ cells × 20 time steps), the 3 cheapest classes.
//!
//! `cargo run --release --example rotating_loop_space_time`

use chi::prelude::*;
use chi_graph::prelude::*;
use obstacles::skeleton::space_time::TimeSpan;
use obstacles::{Motion, ObstacleSet, Rotation, Shape, Workspace};

fn main() {
    let torus = Shape::Torus {
        center: [5.0, 5.0, 5.0],
        axis: [1.0, 0.0, 0.0],
        major: 3.1,
        minor: 0.95,
    };
    let spin = Motion {
        rotation: Rotation::new([0.0, 0.0, 1.0], [5.0, 5.0, 5.0], 0.17),
        velocity: [0.0; 3],
    };
    let set = ObstacleSet::with_motions(vec![torus], vec![spin], 0.0);
    let ws = Workspace {
        min: [0.0; 3],
        max: [10.0; 3],
    };
    // Lattice times 0, 1, …, 19; the loop's core swept over them (a surface in R⁴) and capped
    // beyond them so it has no boundary.
    let span = TimeSpan {
        first: 0.0,
        last: 19.0,
        dt: 1.0,
    };
    let swept: Vec<Singularity<4>> =
        obstacles::skeleton::space_time::skeletons_3d(&set, &ws, 1.0, &span)
            .expect("swept skeletons")
            .into_iter()
            .map(|(_, s)| s)
            .collect();
    let keys = ClassKeys::new(&swept, KeyOptions::default()).expect("keys");
    // Space-time lattice: the time axis has one cell per step, centred on the lattice times.
    let lattice = LatticeBuilder::new(
        Point::<4>::new(0.0, 0.0, 0.0, -0.5),
        Point::<4>::new(10.0, 10.0, 10.0, 19.5),
        [10, 10, 10, 20],
    )
    .space_time(1.0)
    .build(|c| !set.blocked_at([c[0], c[1], c[2]], c[3]));
    let start = lattice
        .locate(&Point::<4>::new(0.5, 5.5, 5.5, 0.0))
        .unwrap();
    let goal = lattice
        .locate(&Point::<4>::new(9.5, 5.5, 5.5, 19.0))
        .unwrap();
    let mut memo = EdgeKeys::new(lattice.edge_count());
    let query = Query {
        k: 3,
        ..Query::default()
    };
    let classes: Vec<PathClass> =
        ClassEnumerator::new(&lattice, &keys, &mut memo, start, goal, &query).collect();
    for (i, c) in classes.iter().enumerate() {
        // When does the path cross the plane x = 5 (where the loop spins)?
        let cross = c
            .vertices
            .iter()
            .map(|&v| lattice.position(v))
            .find(|p| p[0] > 5.0)
            .map_or(f64::NAN, |p| p[3]);
        println!(
            "#{} cost {:.4} class {:?} χ {:.3?}  passes x = 5 at t ≈ {cross}",
            i + 1,
            c.cost,
            c.class,
            c.chi
        );
        // Time only goes forward, one step per edge.
        for w in c.vertices.windows(2) {
            let (a, b) = (lattice.position(w[0]), lattice.position(w[1]));
            assert!((b[3] - a[3] - 1.0).abs() < 1e-12);
        }
    }
    assert_eq!(classes.len(), 3);
}
