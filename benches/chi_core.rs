//! Throughput of chi-core's kernels (criterion). Run: `cargo bench --bench chi_core`.
//!
//! * the D = 3 closed form: segment × segment pairs (target ≥ 20 M/s on one core);
//! * integer class keys: every edge of a 16³ 26-connected lattice against the cones of two
//!   linked 96-segment loops (target ≤ 5 ms);
//! * the general quadrature in D = 4 and 5: solid angles of tetrahedra in R^4 and of
//!   4-simplices in R^5, and D = 3 triangles by quadrature, for the cost ratio of the
//!   general method;
//! * exact χ of closed candidates: the paper's section 4.1 (D = 5, N = 3) three spheres
//!   (528 triangles each) against the 1 920-triangle torus (target ≤ 1 s for the three).

use chi_core::details::{segment_pair_3d, simplex_quadrature, tetrahedron_4d};
use chi_core::prelude::QuadratureOptions;
use chi_core::prelude::*;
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
    // The same tetrahedra by Schläfli's formula (what `chi` uses in D = 4).
    g.bench_function("d4_tetrahedron_solid_angles_schlafli", |bch| {
        bch.iter(|| {
            black_box(
                tets.iter()
                    .map(|w| tetrahedron_4d(w, &opts).value)
                    .sum::<f64>(),
            )
        });
    });
    // 4-simplices in R^5 at unit-ish distance (the D = 5 inner loop: a three-dimensional
    // outer region), fewer of them: each takes about as long as 20 tetrahedra in R^4.
    let fours: Vec<[Point<5>; 5]> = (0..16)
        .map(|i| {
            let t = f64::from(i) * 0.37;
            [
                Point::<5>::new(1.0 + t.sin() * 0.2, 0.1, 0.2, 0.5, 0.1),
                Point::<5>::new(0.3, 1.2, -0.1, 0.4 + 0.1 * t.cos(), 0.2),
                Point::<5>::new(-0.2, 0.4, 1.1, 0.6, -0.1),
                Point::<5>::new(0.5, 0.2, 0.3, 1.3, 0.3),
                Point::<5>::new(0.2, -0.3, 0.1, 0.2, 1.2),
            ]
        })
        .collect();
    g.throughput(Throughput::Elements(fours.len() as u64));
    g.bench_function("d5_4_simplex_solid_angles", |bch| {
        bch.iter(|| {
            black_box(
                fours
                    .iter()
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
    g.throughput(Throughput::Elements(tris.len() as u64));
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

/// The paper's section 4.1 torus (x1 = x2 = 0) on an nt × np grid of (θ', φ').
fn paper_torus(nt: usize, np: usize) -> Singularity<5> {
    let (big_r, r) = (1.6, 0.8);
    let p = |i: usize, j: usize| {
        let th = TAU * (i % nt) as f64 / nt as f64;
        let ph = TAU * (j % np) as f64 / np as f64;
        let rho = big_r + r * ph.cos();
        Point::<5>::from_column_slice(&[
            0.0,
            0.0,
            rho * th.cos() - (big_r + r),
            rho * th.sin(),
            r * ph.sin(),
        ])
    };
    let mut out = Vec::new();
    for i in 0..nt {
        for j in 0..np {
            out.push(Simplex::new(vec![p(i, j), p(i + 1, j), p(i + 1, j + 1)]));
            out.push(Simplex::new(vec![p(i, j), p(i + 1, j + 1), p(i, j + 1)]));
        }
    }
    Singularity::new(out).unwrap()
}

/// A UV 2-sphere of radius `r` in x4 = 0, x5 = `x5`: 2 · sectors · (bands − 1) triangles.
fn uv_sphere5(r: f64, x5: f64, bands: usize, sectors: usize) -> Chain<5> {
    let p = |i: usize, j: usize| {
        let th = -TAU / 4.0 + TAU / 2.0 * i as f64 / bands as f64;
        let ph = TAU * (j % sectors) as f64 / sectors as f64;
        let (x, y, z) = match i {
            0 => (0.0, 0.0, -r),
            _ if i == bands => (0.0, 0.0, r),
            _ => (
                r * th.cos() * ph.cos(),
                r * th.cos() * ph.sin(),
                r * th.sin(),
            ),
        };
        Point::<5>::from_column_slice(&[x, y, z, 0.0, x5])
    };
    let mut tris = Vec::new();
    for j in 0..sectors {
        tris.push(Simplex::new(vec![p(0, 0), p(1, j + 1), p(1, j)]));
        tris.push(Simplex::new(vec![
            p(bands - 1, j),
            p(bands - 1, j + 1),
            p(bands, 0),
        ]));
        for i in 1..bands - 1 {
            tris.push(Simplex::new(vec![p(i, j), p(i, j + 1), p(i + 1, j + 1)]));
            tris.push(Simplex::new(vec![p(i, j), p(i + 1, j + 1), p(i + 1, j)]));
        }
    }
    Chain::new(tris).unwrap()
}

fn intersection(c: &mut Criterion) {
    let torus = [paper_torus(40, 24)];
    let spheres = [
        uv_sphere5(1.0, 0.0, 12, 24),
        uv_sphere5(2.0, 0.0, 12, 24),
        uv_sphere5(2f64.sqrt(), 1.0, 12, 24),
    ];
    let mut g = c.benchmark_group("intersection");
    let pairs =
        spheres.iter().map(|s| s.simplices().len()).sum::<usize>() * torus[0].simplices().len();
    g.throughput(Throughput::Elements(pairs as u64));
    g.bench_function("paper_d5_three_spheres_1920_torus_triangles", |bch| {
        bch.iter(|| {
            let v: Vec<i64> = spheres
                .iter()
                .map(|s| {
                    chi_core::details::chi_intersection(s, &torus, &ChiOptions::default()).unwrap()
                        [0]
                })
                .collect();
            assert!(v[0].abs() == 1 && v[1] == 0 && v[2] == 0, "{v:?}");
            black_box(v)
        });
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).warm_up_time(std::time::Duration::from_secs(1)).measurement_time(std::time::Duration::from_secs(3));
    targets = closed_form, class_keys, quadrature, intersection
}
criterion_main!(benches);
