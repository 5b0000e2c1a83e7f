//! The first headline job: k = 10 classes on the shipped 16³ linked-tori scene. Run:
//! `cargo bench --bench planning`. Reports, in one run:
//! * one `pathfinding::astar` query for a single path on the same base graph (the baseline);
//! * the k = 10 enumeration with a warm edge memo (a planner answering repeated queries);
//! * the k = 10 enumeration from a cold memo (first query on a scene);
//! * filling the whole edge-key table up front in parallel (the alternative to the lazy memo);
//! * end to end: scene text in, 10 paths out (parse, lattice, skeletons, keys, search);
//! * real maps (shared/maps): `pathfinding::astar` on the map, our k = 1 end to end, k = 10
//!   warm, and k = 10 smoothed.

use chi_core::prelude::Point;
use chi_graph::prelude::*;
use chi_plan::planner::Planner;
use chi_plan::scene;
use criterion::{Criterion, criterion_group, criterion_main};
use ordered_float::OrderedFloat;
use std::hint::black_box;

const SCENE: &str = include_str!("../examples/scenes/linked_tori.json");

fn planning(c: &mut Criterion) {
    let spec = scene::parse(SCENE).unwrap();
    let mut planner = Planner::<3>::new(&spec).unwrap();
    let lat = planner
        .lattice()
        .as_csr()
        .expect("a small lattice is a CSR one")
        .clone();
    let s = lat
        .locate(&Point::<3>::from_column_slice(&spec.start))
        .unwrap();
    let g = lat
        .locate(&Point::<3>::from_column_slice(&spec.goal))
        .unwrap();
    let goal = lat.position(g);
    // How much work the baseline does: successor calls = expansions of pathfinding's A*.
    let calls = std::cell::Cell::new(0usize);
    let one = pathfinding::prelude::astar(
        &s,
        |v| {
            calls.set(calls.get() + 1);
            lat.edges(*v)
                .map(|e| (lat.target(e), OrderedFloat(lat.weight(e))))
                .collect::<Vec<_>>()
        },
        |v| OrderedFloat((lat.position(*v) - goal).norm()),
        |v| *v == g,
    );
    eprintln!(
        "pathfinding::astar: cost {:.4}, {} expansions",
        one.map_or(f64::NAN, |(_, c)| c.0),
        calls.get()
    );
    let mut group = c.benchmark_group("linked_tori_16cubed");
    group.bench_function("pathfinding_astar_one_path", |b| {
        b.iter(|| {
            black_box(pathfinding::prelude::astar(
                &s,
                |v| {
                    lat.edges(*v)
                        .map(|e| (lat.target(e), OrderedFloat(lat.weight(e))))
                        .collect::<Vec<_>>()
                },
                |v| OrderedFloat((lat.position(*v) - goal).norm()),
                |v| *v == g,
            ))
        });
    });
    let out = planner.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    eprintln!(
        "k = 10: {} classes, {} expansions, {} states, {} bytes",
        out.classes.len(),
        out.stats.expansions,
        out.stats.states,
        out.stats.bytes
    );
    group.bench_function("k10_warm_memo", |b| {
        b.iter(|| black_box(planner.plan(&spec.start, &spec.goal, &spec.query).unwrap()));
    });
    group.bench_function("k10_cold_memo", |b| {
        b.iter_batched(
            || Planner::<3>::new(&spec).unwrap(),
            |mut p| black_box(p.plan(&spec.start, &spec.goal, &spec.query).unwrap()),
            criterion::BatchSize::LargeInput,
        );
    });
    // The alternative to the lazy memo: every edge's crossing delta up front, in parallel.
    group.bench_function("precompute_all_edge_keys_rayon", |b| {
        b.iter(|| {
            let mut memo = EdgeKeys::new(lat.edge_count());
            memo.precompute(&lat, planner.keys());
            black_box(memo.known())
        });
    });
    group.bench_function("end_to_end_scene_to_10_paths", |b| {
        b.iter(|| {
            let spec = scene::parse(SCENE).unwrap();
            black_box(
                Planner::<3>::new(&spec)
                    .unwrap()
                    .plan(&spec.start, &spec.goal, &spec.query)
                    .unwrap(),
            )
        });
    });
    group.finish();
}

const ROTATING: &str = include_str!("../examples/scenes/rotating_loop_4d.json");

/// The second headline job: 3-D space + time around a rotating loop (10³ cells × 20 steps).
fn space_time(c: &mut Criterion) {
    let spec = scene::parse(ROTATING).unwrap();
    let mut group = c.benchmark_group("rotating_loop_4d");
    group.bench_function("build_planner", |b| {
        b.iter(|| black_box(Planner::<4>::new(&spec).unwrap()));
    });
    let mut planner = Planner::<4>::new(&spec).unwrap();
    group.bench_function("plan_k3_warm", |b| {
        b.iter(|| black_box(planner.plan(&spec.start, &spec.goal, &spec.query).unwrap()));
    });
    group.bench_function("end_to_end_scene_to_3_paths", |b| {
        b.iter(|| {
            let spec = scene::parse(ROTATING).unwrap();
            black_box(
                Planner::<4>::new(&spec)
                    .unwrap()
                    .plan(&spec.start, &spec.goal, &spec.query)
                    .unwrap(),
            )
        });
    });
    group.finish();
}

/// Real maps (shared/maps, if present): a 512² rooms map with 553 holes and a 512² random map
/// with 16 694, on the longest problem of each scenario file. Beside each, the baseline a
/// user would pick: `pathfinding::astar` on the same implicit grid with the octile heuristic.
fn real_maps(c: &mut Criterion) {
    let Some(dir) = chi_cli::bench_maps::maps_folder() else {
        eprintln!("real maps: no shared/maps folder (set CHI_MAPS); skipped");
        return;
    };
    for name in ["16room_001", "random512-10-1"] {
        let scen = dir.join(format!("movingai/{name}.map.scen"));
        let Ok(problems) = chi_plan::scenario::read(&scen) else {
            continue;
        };
        let p = problems.last().expect("a scenario file lists problems");
        let map_file = dir.join(format!("movingai/{name}.map"));
        let text = serde_json::json!({"map": {"file": map_file}, "start": p.start, "goal": p.goal})
            .to_string();
        let spec = scene::parse(&text).unwrap();
        let map = spec.map_grid.clone().expect("a map scene has its grid");
        let grid = chi_cli::bench_maps::grid_of::<2>(&map);
        let at = |x: &[f64]| grid.locate(&Point::<2>::from_column_slice(x)).unwrap();
        let (s, g) = (at(&p.start), at(&p.goal));
        let mut group = c.benchmark_group(format!("map_{name}"));
        group.bench_function("pathfinding_astar_octile", |b| {
            b.iter(|| black_box(chi_cli::bench_maps::astar_on(&grid, s, g)));
        });
        let q = |k: usize, smooth: bool| scene::QuerySpec {
            k: Some(k),
            smooth: smooth.then_some(true),
            ..scene::QuerySpec::default()
        };
        group.bench_function("k1_end_to_end_scene_to_path", |b| {
            b.iter(|| {
                let spec = scene::parse(&text).unwrap();
                let mut planner = Planner::<2>::new(&spec).unwrap();
                black_box(planner.plan(&p.start, &p.goal, &q(1, false)).unwrap())
            });
        });
        let mut planner = Planner::<2>::new(&spec).unwrap();
        group.bench_function("k10_warm", |b| {
            b.iter(|| black_box(planner.plan(&p.start, &p.goal, &q(10, false)).unwrap()));
        });
        group.bench_function("k10_warm_smoothed", |b| {
            b.iter(|| black_box(planner.plan(&p.start, &p.goal, &q(10, true)).unwrap()));
        });
        group.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).warm_up_time(std::time::Duration::from_secs(1)).measurement_time(std::time::Duration::from_secs(3));
    targets = planning, space_time, real_maps
}
criterion_main!(benches);
