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
    let mut best = points
        .iter()
        .map(nalgebra::Matrix::norm)
        .fold(f64::INFINITY, f64::min);
    for mask in 1u32..(1u32 << n) {
        let k = mask.count_ones() as usize;
        if k < 2 || k > D + 1 {
            continue;
        }
        let sub: Vec<&Point<D>> = (0..n)
            .filter(|i| mask & (1 << i) != 0)
            .map(|i| &points[i])
            .collect();
        let base = sub[0];
        let edges: Vec<Point<D>> = sub[1..].iter().map(|p| *p - base).collect();
        let m = edges.len();
        // Minimise |base + Σ μ_i e_i|²: (EᵀE) μ = −Eᵀ base.
        let gram = DMatrix::from_fn(m, m, |i, j| edges[i].dot(&edges[j]));
        let rhs = nalgebra::DVector::from_fn(m, |i, _| -edges[i].dot(base));
        let Some(mu) = gram.lu().solve(&rhs) else {
            continue;
        };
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

/// Distance from p to the segment [a, b] (closed form, clamped projection).
#[must_use]
pub fn point_segment_distance<const D: usize>(p: &Point<D>, a: &Point<D>, b: &Point<D>) -> f64 {
    let d = b - a;
    let len2 = d.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + d * t - p).norm()
}

/// Distance between the segments [p0, p1] and [q0, q1] in R^D (closed form: the clamped
/// closest-point parameters of the two lines, Ericson's method), exact up to rounding.
#[must_use]
pub fn segment_segment_distance<const D: usize>(
    p0: &Point<D>,
    p1: &Point<D>,
    q0: &Point<D>,
    q1: &Point<D>,
) -> f64 {
    let (d1, d2, r) = (p1 - p0, q1 - q0, p0 - q0);
    let (a, e, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&r));
    if a == 0.0 || e == 0.0 {
        return if a == 0.0 {
            point_segment_distance(p0, q0, q1)
        } else {
            point_segment_distance(q0, p0, p1)
        };
    }
    let (b, c) = (d1.dot(&d2), d1.dot(&r));
    let denom = a * e - b * b;
    let mut s = if denom > 0.0 {
        ((b * f - c * e) / denom).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut t = (b * s + f) / e;
    if t < 0.0 {
        t = 0.0;
        s = (-c / a).clamp(0.0, 1.0);
    } else if t > 1.0 {
        t = 1.0;
        s = ((b - c) / a).clamp(0.0, 1.0);
    }
    // The closest pair on the lines is unique unless they are parallel; in every case the
    // four end-to-segment distances bound the answer from above, so take the least.
    let inner = (p0 + d1 * s - (q0 + d2 * t)).norm();
    inner
        .min(point_segment_distance(p0, q0, q1))
        .min(point_segment_distance(p1, q0, q1))
        .min(point_segment_distance(q0, p0, p1))
        .min(point_segment_distance(q1, p0, p1))
}

/// Distance between the simplices with vertex sets `a` and `b`: closed forms for points and
/// segments, the distance of the Minkowski difference's hull to the origin otherwise.
#[must_use]
pub fn simplex_distance<const D: usize>(a: &[Point<D>], b: &[Point<D>]) -> f64 {
    match (a.len(), b.len()) {
        (1, 1) => return (a[0] - b[0]).norm(),
        (1, 2) => return point_segment_distance(&a[0], &b[0], &b[1]),
        (2, 1) => return point_segment_distance(&b[0], &a[0], &a[1]),
        (2, 2) => return segment_segment_distance(&a[0], &a[1], &b[0], &b[1]),
        _ => {}
    }
    let diff: Vec<Point<D>> = a
        .iter()
        .flat_map(|x| b.iter().map(move |y| x - y))
        .collect();
    hull_distance(&diff)
}
