//! Euclidean distance between two simplices (or from the origin to a small point set's hull).

use nalgebra::DMatrix;

use crate::simplex::Point;

/// Distance from the origin to the convex hull of `points` (a handful of points of R^D).
///
/// Exact up to rounding: the nearest point lies in the relative interior of the hull of some
/// affinely independent subset; every subset's affine projection of the origin is tried and
/// the nearest one with non-negative barycentric coordinates kept (at least the nearest
/// vertex always qualifies). Cost is 2^n small solves, so n must stay small (n ≤ 12).
#[must_use]
pub fn hull_distance<const D: usize>(points: &[Point<D>]) -> f64 {
    let n = points.len();
    let mut best = points.iter().map(nalgebra::Matrix::norm).fold(f64::INFINITY, f64::min);
    for mask in 1u32..(1u32 << n) {
        let k = mask.count_ones() as usize;
        if k < 2 || k > D + 1 {
            continue;
        }
        let sub: Vec<&Point<D>> = (0..n).filter(|i| mask & (1 << i) != 0).map(|i| &points[i]).collect();
        let base = sub[0];
        let edges: Vec<Point<D>> = sub[1..].iter().map(|p| *p - base).collect();
        let m = edges.len();
        // Minimise |base + Σ μ_i e_i|²: (EᵀE) μ = −Eᵀ base.
        let gram = DMatrix::from_fn(m, m, |i, j| edges[i].dot(&edges[j]));
        let rhs = nalgebra::DVector::from_fn(m, |i, _| -edges[i].dot(base));
        let Some(mu) = gram.lu().solve(&rhs) else { continue };
        let sum: f64 = mu.iter().sum();
        if mu.iter().any(|x| !x.is_finite() || *x < 0.0) || sum > 1.0 {
            continue;
        }
        let mut p = *base;
        for (e, x) in edges.iter().zip(mu.iter()) {
            p += e * *x;
        }
        best = best.min(p.norm());
    }
    best
}

/// Distance between the simplices with vertex sets `a` and `b`.
#[must_use]
pub fn simplex_distance<const D: usize>(a: &[Point<D>], b: &[Point<D>]) -> f64 {
    let diff: Vec<Point<D>> = a.iter().flat_map(|x| b.iter().map(move |y| x - y)).collect();
    hull_distance(&diff)
}
