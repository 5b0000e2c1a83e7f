//! Classify recorded trajectories by homotopy class with χ alone (no lattice): trajectories
//! with the same ends are in the same class iff χ of their difference is 0, and χ differences
//! are integers — here the number of extra turns around a pillar and a ring.
//!
//! `cargo run --release --example classify_trajectories`

use chi::prelude::*;

/// A closed polygon approximating a circle (a ring obstacle's core, or a pillar's axis closed
/// far away), in R³.
fn ring(c: [f64; 3], r: f64, n: usize, vertical: bool) -> Vec<Point<3>> {
    (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            let (s, co) = a.sin_cos();
            if vertical {
                Point::<3>::new(c[0] + r * co, c[1], c[2] + r * s)
            } else {
                Point::<3>::new(c[0] + r * co, c[1] + r * s, c[2])
            }
        })
        .collect()
}

fn main() {
    // A horizontal ring around the origin and a vertical one beside it.
    let skeletons = vec![
        Singularity::closed_polyline(&ring([0.0, 0.0, 0.0], 2.0, 64, false)).unwrap(),
        Singularity::closed_polyline(&ring([6.0, 0.0, 0.0], 1.5, 64, true)).unwrap(),
    ];
    let (a, b) = (
        Point::<3>::new(-5.0, -3.0, 1.0),
        Point::<3>::new(9.0, 3.0, 1.0),
    );
    // "Recorded" trajectories from a to b: over the ring, through it, through both, and one
    // that loops through the first ring twice.
    let through = |p: [f64; 3]| Point::<3>::new(p[0], p[1], p[2]);
    let recorded: Vec<(&str, Vec<Point<3>>)> = vec![
        (
            "over both",
            vec![a, through([0.0, 0.0, 3.0]), through([6.0, 3.0, 3.0]), b],
        ),
        (
            "through ring 1",
            vec![
                a,
                through([0.0, 0.0, 2.5]),
                through([0.0, 0.0, -1.0]),
                through([3.0, 0.0, -2.5]),
                through([6.0, 3.0, 3.0]),
                b,
            ],
        ),
        (
            "through both",
            vec![
                a,
                through([0.0, 0.0, 2.5]),
                through([0.0, 0.0, -1.0]),
                through([6.0, -2.0, 0.3]),
                through([6.0, 2.0, 0.3]),
                b,
            ],
        ),
        (
            "over both, wiggly",
            vec![
                a,
                through([-2.0, -3.0, 3.5]),
                through([1.0, 1.0, 2.6]),
                through([5.0, 2.5, 3.5]),
                b,
            ],
        ),
        (
            "ring 1 twice",
            vec![
                a,
                through([0.0, 0.0, 2.5]),
                through([0.0, 0.0, -1.0]),
                through([3.0, 0.0, -1.0]),
                through([3.0, 0.0, 2.5]),
                through([0.0, 0.0, 2.5]),
                through([0.0, 0.0, -1.0]),
                through([3.0, 0.0, -2.5]),
                through([6.0, 3.0, 3.0]),
                b,
            ],
        ),
    ];
    let opts = ChiOptions::default();
    let chis: Vec<Vec<f64>> = recorded
        .iter()
        .map(|(_, pts)| {
            let chain = Chain::polyline(pts, false).unwrap();
            chi(&chain, &skeletons, &opts)
                .unwrap()
                .iter()
                .map(|e| e.value)
                .collect()
        })
        .collect();
    // Classes relative to the first trajectory: rounded χ differences.
    let mut classes: Vec<Vec<i64>> = Vec::new();
    for ((name, _), x) in recorded.iter().zip(&chis) {
        #[expect(clippy::cast_possible_truncation, reason = "small integers")]
        let rel: Vec<i64> = x
            .iter()
            .zip(&chis[0])
            .map(|(a, b)| (a - b).round() as i64)
            .collect();
        for (v, w) in x.iter().zip(&chis[0]) {
            // The difference of two trajectories with the same ends is a closed chain: its χ
            // is an integer up to the closed form's rounding.
            assert!(((v - w) - (v - w).round()).abs() < 1e-9);
        }
        let id = classes.iter().position(|c| *c == rel).unwrap_or_else(|| {
            classes.push(rel.clone());
            classes.len() - 1
        });
        println!("{name:<18} χ = {x:>7.3?}  class {id} (relative key {rel:?})");
    }
    assert_eq!(
        classes.len(),
        4,
        "over/wiggly share a class; the others differ"
    );
}
