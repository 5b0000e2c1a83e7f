//! Headline job 1 with the library API: the 10 cheapest homotopy classes on a 16³
//! 26-connected lattice around two linked tori.
//!
//! `cargo run --release --example k_classes_16cubed`

use chi::prelude::*;
use chi_graph::prelude::*;
use obstacles::{ObstacleSet, Shape, Workspace};

fn main() {
    // Two linked tori: one about z, one about y, each threading the other's hole.
    let shapes = vec![
        Shape::Torus {
            center: [6.2, 8.0, 8.0],
            axis: [0.0, 0.0, 1.0],
            major: 3.6,
            minor: 0.9,
        },
        Shape::Torus {
            center: [9.8, 8.0, 8.0],
            axis: [0.0, 1.0, 0.0],
            major: 3.6,
            minor: 0.9,
        },
    ];
    let set = ObstacleSet::new(shapes, 0.0);
    let ws = Workspace {
        min: [0.0; 3],
        max: [16.0; 3],
    };
    // Skeletons (the tori's core circles) → class keys (spanning cones, exact crossings).
    let skeletons: Vec<Singularity<3>> =
        obstacles::skeleton::primitive::skeletons_3d(&set, &ws, 1.0)
            .expect("skeletons")
            .into_iter()
            .map(|(_, s)| s)
            .collect();
    let keys = ClassKeys::new(&skeletons, KeyOptions::default()).expect("keys");
    // The lattice over the free cells (cell-centre collision).
    let lattice = LatticeBuilder::new(
        Point::<3>::zeros(),
        Point::<3>::new(16.0, 16.0, 16.0),
        [16, 16, 16],
    )
    .build(|c| !set.blocked([c.x, c.y, c.z]));
    let start = lattice.locate(&Point::<3>::new(1.5, 1.5, 1.5)).unwrap();
    let goal = lattice.locate(&Point::<3>::new(14.5, 14.5, 14.5)).unwrap();
    let query = Query {
        k: 10,
        ..Query::default()
    };
    // The augmented graph: the lattice, the keys and the edges' crossing deltas.
    let mut graph = AugmentedGraph::new(lattice, keys);
    let classes: Vec<PathClass> = graph.classes(start, goal, &query).collect();
    println!("rank  cost      class     chi");
    for (i, c) in classes.iter().enumerate() {
        let class = format!("{:?}", c.class);
        println!("{:>4}  {:<8.4}  {class:<8}  {:.3?}", i + 1, c.cost, c.chi);
    }
    // What a user can rely on: 10 distinct classes in nondecreasing cost.
    assert_eq!(classes.len(), 10);
    assert!(classes.windows(2).all(|w| w[0].cost <= w[1].cost));
    let distinct: std::collections::HashSet<_> = classes.iter().map(|c| &c.class).collect();
    assert_eq!(distinct.len(), 10);
}
