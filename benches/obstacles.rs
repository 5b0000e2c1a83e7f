//! Obstacle-side work, issue 5's benchmarks. Run: `cargo bench --bench obstacles`. In one run:
//! * the voxel skeletoniser on a 64³ map (four tori, a cage and pillars): thinning plus the
//!   cycle basis, closed (cell-centre) and face (swept) topology;
//! * the 16³ k = 10 job with 50 obstacles (balls, boxes and capsules, some overlapping, so
//!   the voxel skeletoniser runs), end to end, with cell-centre and with swept collision.

use chi_plan::planner::Planner;
use chi_plan::scene;
use criterion::{Criterion, criterion_group, criterion_main};
use obstacles::skeleton::voxel::{Adjacency, VoxelGrid};
use serde_json::json;
use std::hint::black_box;

/// The 64³ map: a voxel is solid in a torus (four of them, about different axes), on a cube
/// cage's bars, or in a floor-to-ceiling pillar.
fn map_64() -> VoxelGrid {
    let tori: [([f64; 3], usize); 4] = [
        ([16.0, 16.0, 16.0], 2),
        ([48.0, 16.0, 16.0], 0),
        ([16.0, 48.0, 48.0], 1),
        ([48.0, 48.0, 16.0], 2),
    ];
    VoxelGrid::from_fn([0.0; 3], [1.0; 3], [64, 64, 64], |c| {
        let in_torus = tori.iter().any(|&(o, axis)| {
            let d: [f64; 3] = std::array::from_fn(|k| c[k] - o[k]);
            let (u, w) = ((axis + 1) % 3, (axis + 2) % 3);
            (d[u].hypot(d[w]) - 8.0).hypot(d[axis]) <= 2.5
        });
        let bar = |x: f64| (x - 36.5).abs() < 1.6 || (x - 56.5).abs() < 1.6;
        let within = |x: f64| (35.0..=58.0).contains(&x);
        let cage = c[..2].iter().chain(&c[2..]).all(|&x| within(x))
            && c.iter().filter(|&&x| bar(x)).count() >= 2
            && c[2] > 34.0;
        let pillar = (c[0] - 8.5).abs() < 2.0 && (c[1] - 56.5).abs() < 2.0;
        in_torus || cage || pillar
    })
}

/// 50 obstacles in a 16³ workspace: the two linked tori of the shipped scene (so that there
/// are classes to tell apart) and 48 balls, boxes and capsules from a fixed linear
/// congruential sequence, some overlapping the tori and each other.
fn scene_50(collision: &str) -> String {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut obstacles = vec![
        json!({"type": "torus", "center": [6.2, 8.0, 8.0], "axis": [0, 0, 1],
               "major_radius": 3.6, "minor_radius": 0.9}),
        json!({"type": "torus", "center": [9.8, 8.0, 8.0], "axis": [0, 1, 0],
               "major_radius": 3.6, "minor_radius": 0.9}),
    ];
    while obstacles.len() < 50 {
        let c: [f64; 3] = std::array::from_fn(|_| 2.5 + 11.0 * next());
        let size = 0.4 + 0.6 * next();
        let o = match obstacles.len() % 3 {
            0 => json!({"type": "ball", "center": c, "radius": size}),
            1 => json!({"type": "box", "center": c, "half_extents": [size, size * 0.6, size * 1.4],
                        "rotation": [next(), next(), next()]}),
            _ => json!({"type": "capsule", "a": c, "b": [c[0] + 2.0 * next(), c[1], c[2] + 1.5],
                        "radius": size * 0.6}),
        };
        obstacles.push(o);
    }
    json!({"workspace": {"min": [0, 0, 0], "max": [16, 16, 16]}, "grid": {"cells": [16, 16, 16]},
           "obstacles": obstacles, "collision": collision,
           "start": [0.5, 0.5, 0.5], "goal": [15.5, 15.5, 15.5], "query": {"k": 10}})
    .to_string()
}

fn benches_obstacles(c: &mut Criterion) {
    let g = map_64();
    for adj in [Adjacency::Closed, Adjacency::Face] {
        eprintln!(
            "64³ map: {} solid voxels, {:?} topology: {} loops",
            g.solid_count(),
            adj,
            g.loops_with(adj).len()
        );
    }
    let mut group = c.benchmark_group("voxel_skeleton_64cubed");
    group.sample_size(10);
    group.bench_function("closed", |b| {
        b.iter(|| black_box(g.loops_with(Adjacency::Closed)));
    });
    group.bench_function("face", |b| {
        b.iter(|| black_box(g.loops_with(Adjacency::Face)));
    });
    group.finish();

    let mut group = c.benchmark_group("k10_16cubed_50_obstacles");
    group.sample_size(10);
    for collision in ["cell-centre", "swept"] {
        let text = scene_50(collision);
        let spec = scene::parse(&text).unwrap();
        let mut p = Planner::<3>::new(&spec).unwrap();
        let out = p.plan(&spec.start, &spec.goal, &spec.query).unwrap();
        eprintln!(
            "50 obstacles, {collision}: {} χ components, {} vertices, {} edges, {} classes, best {:.3}",
            p.singularities().len(),
            out.stats.vertices,
            out.stats.edges,
            out.classes.len(),
            out.classes.first().map_or(f64::NAN, |c| c.cost)
        );
        group.bench_function(format!("end_to_end_{collision}"), |b| {
            b.iter(|| {
                let spec = scene::parse(&text).unwrap();
                let mut p = Planner::<3>::new(&spec).unwrap();
                black_box(p.plan(&spec.start, &spec.goal, &spec.query).unwrap())
            });
        });
    }
    group.finish();
}

criterion_group!(benches, benches_obstacles);
criterion_main!(benches);
