//! One torus given three ways — as the primitive, as a closed triangle mesh and as an
//! occupancy map (run-length form) — on the same 16³ lattice. The primitive takes the
//! primitive skeleton (its core circle), the other two the voxel skeletoniser, so the χ
//! components come from independent constructions; the blocked cells are the same, so the
//! k cheapest classes must cost the same.

use chi_plan::output::PlanOut;
use chi_plan::scene;
use chi_plan::session::AnyPlanner;
use serde_json::{Value, json};

const C: [f64; 3] = [8.0, 8.0, 8.0];
const R: f64 = 3.6;
const RT: f64 = 0.9;

/// Signed distance to the torus surface (about z through C).
fn torus_sdf(p: [f64; 3]) -> f64 {
    let rho = (p[0] - C[0]).hypot(p[1] - C[1]);
    (rho - R).hypot(p[2] - C[2]) - RT
}

fn scene_with(obstacle: &Value) -> Value {
    json!({"workspace": {"min": [0, 0, 0], "max": [16, 16, 16]}, "grid": {"cells": [16, 16, 16]},
           "obstacles": [obstacle], "start": [1.5, 1.5, 1.5], "goal": [14.5, 14.5, 14.5],
           "query": {"k": 6}})
}

fn plan(v: &Value) -> PlanOut {
    let spec = scene::parse(&v.to_string()).unwrap();
    let mut p = AnyPlanner::new(&spec).unwrap();
    p.plan(&spec.start, &spec.goal, &spec.query).unwrap()
}

fn sorted_costs(out: &PlanOut) -> Vec<f64> {
    let mut c: Vec<f64> = out.classes.iter().map(|c| c.cost).collect();
    c.sort_by(f64::total_cmp);
    c
}

#[test]
fn primitive_mesh_and_voxels_give_the_same_classes() {
    // The mesh's facets lie within (R + r)(1 − cos π/n) + r(1 − cos π/m) of the torus; no
    // lattice cell centre is that close to the surface, so all three block the same cells.
    let (n, m) = (256u32, 64u32);
    let facet = (R + RT) * (1.0 - (std::f64::consts::PI / f64::from(n)).cos())
        + RT * (1.0 - (std::f64::consts::PI / f64::from(m)).cos());
    let centres = (0..16 * 16 * 16).map(|i: u32| {
        let c = [i % 16, (i / 16) % 16, i / 256];
        c.map(|x| f64::from(x) + 0.5)
    });
    let closest = centres
        .map(|c| torus_sdf(c).abs())
        .fold(f64::INFINITY, f64::min);
    assert!(closest > 2.0 * facet, "{closest} vs {facet}");

    let primitive = plan(&scene_with(
        &json!({"type": "torus", "center": C, "axis": [0, 0, 1],
                                            "major_radius": R, "minor_radius": RT}),
    ));

    let (vertices, triangles) = obstacles::shape::mesh::torus(C, R, RT, n, m);
    let mesh = plan(&scene_with(
        &json!({"type": "mesh", "vertices": vertices, "triangles": triangles}),
    ));

    // A map three times finer than the lattice: each lattice centre is the centre of a voxel,
    // occupied iff that centre is in the torus. Encoded as runs along x.
    let (size, dims) = (1.0 / 3.0, 48usize);
    let mut runs: Vec<[usize; 2]> = Vec::new();
    for i in 0..dims * dims * dims {
        let c = [i % dims, (i / dims) % dims, i / (dims * dims)];
        if torus_sdf(c.map(|x| (x as f64 + 0.5) * size)) <= 0.0 {
            match runs.last_mut() {
                Some(r) if r[0] + r[1] == i => r[1] += 1,
                _ => runs.push([i, 1]),
            }
        }
    }
    let voxels = plan(&scene_with(&json!({"type": "voxels", "origin": [0, 0, 0],
        "voxel_size": size, "dims": [dims, dims, dims], "runs": runs})));

    for other in [&mesh, &voxels] {
        assert_eq!(
            other.stats.vertices, primitive.stats.vertices,
            "same free cells"
        );
        assert_eq!(other.classes.len(), primitive.classes.len());
        assert!(other.classes.iter().all(|c| c.class.len() == 1));
        for (a, b) in sorted_costs(&primitive).iter().zip(sorted_costs(other)) {
            assert!((a - b).abs() <= 1e-9 * a, "costs {a} and {b}");
        }
    }
}
