//! Adaptive Gauss–Legendre quadrature over simplices, with an error estimate.
//!
//! A region is an m-simplex, integrated by the collapsed (Duffy / Stroud conical product)
//! tensor Gauss–Legendre rule of order 5 per axis. Its error estimate compares the rule on
//! the whole region with the rule on its two halves (bisection across the longest edge); the
//! halves' sum is kept as the value. Globally the region with the largest estimate is split
//! (its halves, already evaluated, become the new regions) until the summed estimate falls
//! below the tolerance or the region budget runs out. Integrands with a known nearby
//! singularity can force splits before an estimate is trusted
//! ([`integrate_simplex_separated`]).
//!
//! The estimate is a-posteriori, not a rigorous bound; `tests/integration/quadrature_calibration.rs`
//! measures how often it falls short (README, "How it is computed"). A result is flagged
//! [`Estimate::converged`] = false when regions the caller marked as too close to the
//! singularity remain unsplit at the end, since their estimates mean nothing.

use std::collections::BinaryHeap;
use std::sync::OnceLock;

use nalgebra::DMatrix;

/// A value and an estimate of its absolute error, and whether the method that produced it
/// met its target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The value.
    pub value: f64,
    /// An estimate of |value − exact|.
    pub error: f64,
    /// Whether the estimate can be trusted: false when an adaptive quadrature ran out of
    /// regions before its error target was met or while regions near a singularity still
    /// awaited the splits that make their estimates meaningful. A sum is converged iff all
    /// its terms are. Never report `error` as an error bar when this is false.
    pub converged: bool,
}

impl Default for Estimate {
    fn default() -> Self {
        Self::exact(0.0)
    }
}

impl Estimate {
    /// A converged estimate.
    #[must_use]
    pub fn new(value: f64, error: f64) -> Self {
        Self {
            value,
            error,
            converged: true,
        }
    }

    /// An exact value (error 0).
    #[must_use]
    pub fn exact(value: f64) -> Self {
        Self::new(value, 0.0)
    }
}

impl std::ops::Add for Estimate {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            value: self.value + o.value,
            error: self.error + o.error,
            converged: self.converged && o.converged,
        }
    }
}

impl std::ops::AddAssign for Estimate {
    fn add_assign(&mut self, o: Self) {
        self.value += o.value;
        self.error += o.error;
        self.converged &= o.converged;
    }
}

impl std::ops::Mul<f64> for Estimate {
    type Output = Self;
    fn mul(self, s: f64) -> Self {
        Self {
            value: self.value * s,
            error: self.error * s.abs(),
            converged: self.converged,
        }
    }
}

/// How hard the adaptive quadrature works.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadratureOptions {
    /// Absolute error target for one integral.
    pub abs_tol: f64,
    /// Relative error target for one integral (stop when either is met).
    pub rel_tol: f64,
    /// Upper bound on the number of regions (the answer then carries a larger estimate).
    pub max_regions: usize,
}

impl Default for QuadratureOptions {
    fn default() -> Self {
        Self {
            abs_tol: 1e-12,
            rel_tol: 1e-12,
            max_regions: 4096,
        }
    }
}

/// How many times the region budget a quadrature may use to split regions whose estimates
/// are not yet meaningful (near the integrand's singularity); past that the result is
/// flagged as not converged.
pub const FORCED_BUDGET: usize = 16;

/// Order of the rule per axis.
const ORDER: usize = 5;

/// The refinement difference is multiplied by this (calibrated by
/// `tests/integration/quadrature_calibration.rs`).
const SAFETY: f64 = 4.0;

/// Gauss–Legendre nodes and weights on [0, 1] of order `n` (Newton on P_n).
#[must_use]
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            // P_n(x) and its derivative by the three-term recurrence.
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 {
                1.0
            } else if n == 1 {
                x
            } else {
                p1
            };
            let pm = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (x * pn - pm) / (x * x - 1.0);
            let dx = pn / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        out.push((f64::midpoint(1.0, x), w / 2.0));
    }
    out
}

/// A collapsed tensor rule on the standard m-simplex {λ ≥ 0, Σλ ≤ 1}: barycentric λ_1..λ_m
/// and weights summing to 1/m!.
struct SimplexRule {
    points: Vec<Vec<f64>>,
    weights: Vec<f64>,
}

fn simplex_rule(m: usize, k: usize) -> SimplexRule {
    let gl = gauss_legendre(k);
    let total = (0..m).fold(1usize, |acc, _| acc * k);
    let mut points = Vec::with_capacity(total);
    let mut weights = Vec::with_capacity(total);
    for idx in 0..total {
        let mut rem = idx;
        let mut lam = vec![0.0; m];
        let mut w = 1.0;
        let mut left = 1.0;
        for l in &mut lam {
            let (xi, wi) = gl[rem % k];
            rem /= k;
            // λ_i = Π_{j<i}(1 − ξ_j) ξ_i; the Jacobian is the product of those prefactors.
            *l = left * xi;
            w *= wi * left;
            left *= 1.0 - xi;
        }
        points.push(lam);
        weights.push(w);
    }
    SimplexRule { points, weights }
}

/// The rule for dimension m, built once.
fn rule(m: usize) -> &'static SimplexRule {
    static CACHE: OnceLock<Vec<SimplexRule>> = OnceLock::new();
    let cache = CACHE.get_or_init(|| (0..=MAX_DIM).map(|m| simplex_rule(m, ORDER)).collect());
    &cache[m]
}

/// Largest outer dimension supported (D − 2 for D ≤ 8).
pub const MAX_DIM: usize = 6;

struct Region {
    /// The region's two halves (its bisection) and the order-5 value on each.
    halves: [(Vec<Vec<f64>>, f64); 2],
    /// Value (the halves' sum) and error (its difference from the whole-region value).
    est: Estimate,
    /// Priority: the error estimate, or +∞ while the region must be split regardless.
    priority: f64,
}

impl PartialEq for Region {
    fn eq(&self, o: &Self) -> bool {
        self.priority.total_cmp(&o.priority).is_eq()
    }
}
impl Eq for Region {}
impl PartialOrd for Region {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Region {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.priority.total_cmp(&o.priority)
    }
}

fn volume_factor(vertices: &[Vec<f64>]) -> f64 {
    let m = vertices.len() - 1;
    if m == 0 {
        return 1.0;
    }
    let mat = DMatrix::from_fn(m, m, |i, j| vertices[j + 1][i] - vertices[0][i]);
    mat.determinant().abs()
}

fn apply_rule(rule: &SimplexRule, vertices: &[Vec<f64>], f: &mut impl FnMut(&[f64]) -> f64) -> f64 {
    let m = vertices.len() - 1;
    let mut y = vec![0.0; m];
    let mut sum = 0.0;
    for (lam, w) in rule.points.iter().zip(&rule.weights) {
        for (d, yd) in y.iter_mut().enumerate() {
            let mut v = vertices[0][d];
            for (i, l) in lam.iter().enumerate() {
                v += l * (vertices[i + 1][d] - vertices[0][d]);
            }
            *yd = v;
        }
        sum += w * f(&y);
    }
    sum * volume_factor(vertices)
}

/// Estimates a region whose order-5 value `whole` is known: the rule on its two halves, the
/// halves' sum as the value and its difference from `whole` as the error.
fn estimate_region(
    vertices: &[Vec<f64>],
    whole: f64,
    f: &mut impl FnMut(&[f64]) -> f64,
    must_split: &mut impl FnMut(&[Vec<f64>]) -> bool,
    depth_ok: bool,
) -> Region {
    let rule = rule(vertices.len() - 1);
    let (a, b) = bisect(vertices);
    let (qa, qb) = (apply_rule(rule, &a, f), apply_rule(rule, &b, f));
    let value = qa + qb;
    let error = SAFETY * (value - whole).abs();
    let priority = if depth_ok && must_split(vertices) {
        f64::INFINITY
    } else {
        error
    };
    Region {
        halves: [(a, qa), (b, qb)],
        est: Estimate::new(value, error),
        priority,
    }
}

fn diameter(vertices: &[Vec<f64>]) -> f64 {
    let mut d: f64 = 0.0;
    for (i, a) in vertices.iter().enumerate() {
        for b in &vertices[i + 1..] {
            d = d.max(
                a.iter()
                    .zip(b)
                    .map(|(x, y)| (x - y) * (x - y))
                    .sum::<f64>()
                    .sqrt(),
            );
        }
    }
    d
}

/// Bisects a simplex across its longest edge.
fn bisect(vertices: &[Vec<f64>]) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let n = vertices.len();
    let (mut bi, mut bj, mut best) = (0, 1, -1.0);
    for i in 0..n {
        for j in (i + 1)..n {
            let l: f64 = vertices[i]
                .iter()
                .zip(&vertices[j])
                .map(|(a, b)| (a - b) * (a - b))
                .sum();
            if l > best {
                (bi, bj, best) = (i, j, l);
            }
        }
    }
    let mid: Vec<f64> = vertices[bi]
        .iter()
        .zip(&vertices[bj])
        .map(|(a, b)| f64::midpoint(*a, *b))
        .collect();
    let mut a = vertices.to_vec();
    let mut b = vertices.to_vec();
    a[bi].clone_from(&mid);
    b[bj] = mid;
    (a, b)
}

/// Integrates `f` over the m-simplex with the given vertices (m + 1 points of R^m), adaptively.
///
/// Returns the value and the summed error estimate (see the module docs for what it means).
/// With m = 0 the "simplex" is a point and the result is `f` there, exactly.
///
/// # Panics
/// If m exceeds [`MAX_DIM`] (the rule tables stop there; D ≤ 8 for the solid angles).
///
/// ```
/// use chi_core::details::integrate_simplex;
/// use chi_core::prelude::QuadratureOptions;
/// // ∫ over the unit triangle of x·y = 1/24.
/// let tri = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![0.0, 1.0]];
/// let r = integrate_simplex(&tri, &QuadratureOptions::default(), |p| p[0] * p[1]);
/// assert!((r.value - 1.0 / 24.0).abs() < 1e-15);
/// ```
pub fn integrate_simplex(
    vertices: &[Vec<f64>],
    opts: &QuadratureOptions,
    f: impl FnMut(&[f64]) -> f64,
) -> Estimate {
    integrate_simplex_separated(vertices, opts, f, |_| false)
}

/// [`integrate_simplex`] for integrands with a known nearby singularity: a region for which
/// `must_split(vertices)` holds is bisected before its error estimate is trusted (down to
/// 2⁻³⁰ of the initial diameter). Callers say "too close to the singularity for the rule
/// pair to see it" — where the order-4/order-5 difference can miss a peak that both rules
/// miss alike.
///
/// # Panics
/// As [`integrate_simplex`].
pub fn integrate_simplex_separated(
    vertices: &[Vec<f64>],
    opts: &QuadratureOptions,
    mut f: impl FnMut(&[f64]) -> f64,
    mut must_split: impl FnMut(&[Vec<f64>]) -> bool,
) -> Estimate {
    let m = vertices.len().saturating_sub(1);
    if m == 0 {
        return Estimate::exact(f(&[]));
    }
    assert!(m <= MAX_DIM, "quadrature dimension {m} exceeds {MAX_DIM}");
    let floor = diameter(vertices) * 2f64.powi(-30);
    let rule = rule(m);
    let whole = apply_rule(rule, vertices, &mut f);
    let first = estimate_region(vertices, whole, &mut f, &mut must_split, true);
    let mut total = first.est;
    let mut forced = usize::from(first.priority.is_infinite());
    let mut heap = BinaryHeap::new();
    heap.push(first);
    // Regions still too close to the singularity are split past the budget (up to
    // [`FORCED_BUDGET`] times it): until they are, the sum has no meaningful estimate.
    let hard = opts.max_regions.saturating_mul(FORCED_BUDGET);
    while (forced > 0 && heap.len() < hard)
        || (total.error > opts.abs_tol.max(opts.rel_tol * total.value.abs())
            && heap.len() < opts.max_regions)
    {
        let Some(worst) = heap.pop() else { break };
        if worst.priority.is_infinite() {
            forced -= 1;
        }
        let [(a, qa), (b, qb)] = worst.halves;
        let depth_ok = diameter(&a) > floor;
        let ra = estimate_region(&a, qa, &mut f, &mut must_split, depth_ok);
        let rb = estimate_region(&b, qb, &mut f, &mut must_split, depth_ok);
        forced += usize::from(ra.priority.is_infinite()) + usize::from(rb.priority.is_infinite());
        total.value += ra.est.value + rb.est.value - worst.est.value;
        total.error += ra.est.error + rb.est.error - worst.est.error;
        heap.push(ra);
        heap.push(rb);
    }
    // Re-sum to shed the drift of the running updates.
    let mut sum = Estimate::default();
    for r in &heap {
        sum += r.est;
    }
    // Out of regions while some region was still too close to the singularity for the rule
    // pair to see it: its estimate, and so the sum's, is not a measure of the error. (Out of
    // regions with every estimate meaningful, the error is large but honest.)
    sum.converged = forced == 0;
    sum
}
