//! Throughput of chi-core's kernels (criterion). Run: `cargo bench --bench chi_core`.
//!
//! * the D = 3 closed form: segment × segment pairs (target ≥ 20 M/s on one core);
//! * integer class keys: every edge of a 16³ 26-connected lattice against the cones of two
//!   linked 96-segment loops (target ≤ 5 ms);
//! * the general quadrature in D = 4: solid angles of tetrahedra in R^4, and the same
//!   D = 3 pairs by quadrature, for the cost ratio of the general method.

use chi_core::prelude::*;
use chi_core::quadrature::QuadratureOptions;
use chi_core::solid_angle::{segment_pair_3d, simplex_quadrature};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::f64::consts::TAU;
use std::hint::black_box;

fn circle(n: usize, c: Point<3>, u: Point<3>, v: Point<3>, r: f64) -> Vec<Point<3>> {
    (0..n)
        .map(|i| {
            let t = i as f64 / n as f64 * TAU;
            c + u * (r * t.cos()) + v * (r * t.sin())
        })
        .collect()
}

/// Two linked 96-gons of radius 3.6 in the 16³ box (the cores of two linked tori).
fn linked_loops() -> Vec<Singularity<3>> {
    let (x, y, z) = (Point::<3>::x(), Point::<3>::y(), Point::<3>::z());
    vec![
        Singularity::closed_polyline(&circle(96, Point::<3>::new(6.2, 8.1, 8.05), x, y, 3.6))
            .unwrap(),
        Singularity::closed_polyline(&circle(96, Point::<3>::new(9.8, 8.1, 8.05), x, z, 3.6))
            .unwrap(),
    ]
}

/// All directed edges between 26-neighbouring cell centres of a 16³ lattice.
fn lattice_edges(n: i32) -> Vec<(Point<3>, Point<3>)> {
    let c = |i: i32, j: i32, k: i32| {
        Point::<3>::new(f64::from(i) + 0.5, f64::from(j) + 0.5, f64::from(k) + 0.5)
    };
    let mut out = Vec::new();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                for di in -1..=1 {
                    for dj in -1..=1 {
                        for dk in -1..=1 {
                            let (a, b, d) = (i + di, j + dj, k + dk);
                            if (di, dj, dk) != (0, 0, 0)
                                && (0..n).contains(&a)
                                && (0..n).contains(&b)
                                && (0..n).contains(&d)
                            {
                                out.push((c(i, j, k), c(a, b, d)));
                            }
                        }
                    }
                }
            }
        }
    }
    out
}

fn closed_form(c: &mut Criterion) {
    let ring = circle(
        96,
        Point::<3>::zeros(),
        Point::<3>::x(),
        Point::<3>::y(),
        1.0,
    );
    let segs: Vec<(Point<3>, Point<3>)> = (0..96).map(|i| (ring[i], ring[(i + 1) % 96])).collect();
    let edges: Vec<(Point<3>, Point<3>)> = lattice_edges(4)
        .into_iter()
        .map(|(a, b)| (a - Point::<3>::repeat(2.0), b - Point::<3>::repeat(2.0)))
        .take(1000)
        .collect();
    let mut g = c.benchmark_group("d3_closed_form");
    g.throughput(Throughput::Elements((edges.len() * segs.len()) as u64));
    g.bench_function("segment_pairs", |bch| {
        bch.iter(|| {
            let mut sum = 0.0;
            for (a0, a1) in &edges {
                for (b0, b1) in &segs {
                    sum += segment_pair_3d(a0, a1, b0, b1);
                }
            }
            black_box(sum)
        });
    });
    g.finish();
}

fn class_keys(c: &mut Criterion) {
    let sings = linked_loops();
    let keys = ClassKeys::new(&sings, KeyOptions::default()).unwrap();
    let edges = lattice_edges(16);
    let mut g = c.benchmark_group("class_keys");
    g.throughput(Throughput::Elements(edges.len() as u64));
    g.bench_function("lattice_16cubed_two_loops", |bch| {
        bch.iter(|| {
            let mut buf = Vec::new();
            let mut crossings = 0usize;
            for (a, b) in &edges {
                buf.clear();
                keys.edge_crossings(a, b, &mut buf).unwrap();
                crossings += buf.len();
            }
            black_box(crossings)
        });
    });
    g.finish();
}

fn quadrature(c: &mut Criterion) {
    let opts = QuadratureOptions {
        abs_tol: 1e-10,
        rel_tol: 1e-10,
        max_regions: 400,
    };
    // Tetrahedra in R^4 at unit-ish distance from the origin (the D = 4 inner loop).
    let tets: Vec<[Point<4>; 4]> = (0..64)
        .map(|i| {
            let t = f64::from(i) * 0.37;
            [
                Point::<4>::new(1.0 + t.sin() * 0.2, 0.1, 0.2, 0.5),
                Point::<4>::new(0.3, 1.2, -0.1, 0.4 + 0.1 * t.cos()),
                Point::<4>::new(-0.2, 0.4, 1.1, 0.6),
                Point::<4>::new(0.5, 0.2, 0.3, 1.3),
            ]
        })
        .collect();
    let mut g = c.benchmark_group("quadrature");
    g.throughput(Throughput::Elements(tets.len() as u64));
    g.bench_function("d4_tetrahedron_solid_angles", |bch| {
        bch.iter(|| {
            black_box(
                tets.iter()
                    .map(|w| simplex_quadrature(w, &opts).value)
                    .sum::<f64>(),
            )
        });
    });
    let tris: Vec<[Point<3>; 3]> = (0..64)
        .map(|i| {
            let t = f64::from(i) * 0.37;
            [
                Point::<3>::new(1.0 + t.sin() * 0.2, 0.1, 0.2),
                Point::<3>::new(0.3, 1.2, -0.1 + 0.1 * t.cos()),
                Point::<3>::new(-0.2, 0.4, 1.1),
            ]
        })
        .collect();
    g.bench_function("d3_triangle_solid_angles_by_quadrature", |bch| {
        bch.iter(|| {
            black_box(
                tris.iter()
                    .map(|w| simplex_quadrature(w, &opts).value)
                    .sum::<f64>(),
            )
        });
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).warm_up_time(std::time::Duration::from_secs(1)).measurement_time(std::time::Duration::from_secs(3));
    targets = closed_form, class_keys, quadrature
}
criterion_main!(benches);
