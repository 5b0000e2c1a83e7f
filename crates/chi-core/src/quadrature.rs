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

/// Order of the rule per axis, by the dimension m of the region. Measured on the D = 4
/// bench's tetrahedra (m = 2, tolerance 1e-10; `cargo bench --bench chi_core --
/// quadrature/d4` with this table edited, before the regions moved to the stack): orders
/// 5, 6, 7, 8, 9 took 47, 23–27, 11, 11 and 11 regions a tetrahedron (5 of them forced
/// splits near the singular lines) and ran at 8.8, 10.7, 19.4, 15.1 and 12.0 k/s; order 7
/// also halved how often the estimate fell short on closed 3-spheres
/// (`tests/integration/quadrature_calibration.rs`). m = 1 keeps the order the D = 3
/// calibration was made with; m ≥ 3 was not measured.
const ORDERS: [usize; MAX_DIM + 1] = [1, 5, 7, 5, 5, 5, 5];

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
/// (the first m entries of each point) and weights summing to 1/m!.
struct SimplexRule {
    points: Vec<[f64; MAX_DIM]>,
    weights: Vec<f64>,
}

fn simplex_rule(m: usize, k: usize) -> SimplexRule {
    let gl = gauss_legendre(k);
    let total = (0..m).fold(1usize, |acc, _| acc * k);
    let mut points = Vec::with_capacity(total);
    let mut weights = Vec::with_capacity(total);
    for idx in 0..total {
        let mut rem = idx;
        let mut lam = [0.0; MAX_DIM];
        let mut w = 1.0;
        let mut left = 1.0;
        for l in &mut lam[..m] {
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
    let cache = CACHE.get_or_init(|| (0..=MAX_DIM).map(|m| simplex_rule(m, ORDERS[m])).collect());
    &cache[m]
}

/// Largest outer dimension supported (D − 2 for D ≤ 8).
pub const MAX_DIM: usize = 6;

/// A region: an m-simplex of R^m (m ≤ [`MAX_DIM`]) on the stack, with m! times its volume
/// (|det| of its edges; a bisection halves it exactly).
#[derive(Clone, Copy)]
pub(crate) struct Simplex {
    m: usize,
    v: [[f64; MAX_DIM]; MAX_DIM + 1],
    volume: f64,
}

impl Simplex {
    /// The simplex with `vertices` (m + 1 points of R^m).
    fn new(vertices: &[Vec<f64>]) -> Self {
        let m = vertices.len() - 1;
        let mut v = [[0.0; MAX_DIM]; MAX_DIM + 1];
        for (row, x) in v.iter_mut().zip(vertices) {
            row[..m].copy_from_slice(&x[..m]);
        }
        let volume = if m == 0 {
            1.0
        } else {
            DMatrix::from_fn(m, m, |i, j| vertices[j + 1][i] - vertices[0][i])
                .determinant()
                .abs()
        };
        Self { m, v, volume }
    }

    /// The vertices, each m coordinates.
    pub(crate) fn vertices(&self) -> impl Iterator<Item = &[f64]> {
        self.v[..=self.m].iter().map(|x| &x[..self.m])
    }

    fn dist2(&self, i: usize, j: usize) -> f64 {
        (0..self.m)
            .map(|d| (self.v[i][d] - self.v[j][d]).powi(2))
            .sum()
    }

    fn diameter(&self) -> f64 {
        let mut d: f64 = 0.0;
        for i in 0..=self.m {
            for j in (i + 1)..=self.m {
                d = d.max(self.dist2(i, j));
            }
        }
        d.sqrt()
    }

    /// The two halves across the longest edge.
    fn bisect(&self) -> (Self, Self) {
        let (mut bi, mut bj, mut best) = (0, 1, -1.0);
        for i in 0..=self.m {
            for j in (i + 1)..=self.m {
                let l = self.dist2(i, j);
                if l > best {
                    (bi, bj, best) = (i, j, l);
                }
            }
        }
        let mut mid = [0.0; MAX_DIM];
        for (d, x) in mid[..self.m].iter_mut().enumerate() {
            *x = f64::midpoint(self.v[bi][d], self.v[bj][d]);
        }
        let (mut a, mut b) = (*self, *self);
        a.v[bi] = mid;
        b.v[bj] = mid;
        a.volume *= 0.5;
        b.volume *= 0.5;
        (a, b)
    }
}

struct Region {
    /// The region.
    simplex: Simplex,
    /// Its two halves (its bisection) and the rule's value on each; `None` for a region
    /// split before any estimate (nothing evaluated on it).
    halves: Option<[(Simplex, f64); 2]>,
    /// Value (the halves' sum) and error (its difference from the whole-region value); zero
    /// while `halves` is `None`.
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

fn apply_rule(rule: &SimplexRule, s: &Simplex, f: &mut impl FnMut(&[f64]) -> f64) -> f64 {
    let m = s.m;
    let v0 = s.v[0];
    let mut edges = [[0.0; MAX_DIM]; MAX_DIM];
    for (i, e) in edges[..m].iter_mut().enumerate() {
        for d in 0..m {
            e[d] = s.v[i + 1][d] - v0[d];
        }
    }
    let mut sum = 0.0;
    for (lam, w) in rule.points.iter().zip(&rule.weights) {
        let mut y = v0;
        for (l, e) in lam[..m].iter().zip(&edges[..m]) {
            for d in 0..m {
                y[d] += l * e[d];
            }
        }
        sum += w * f(&y[..m]);
    }
    sum * s.volume
}

/// The region `s`, whose rule value `whole` may be known (from its parent's halves). If
/// `must_split(s)` holds (and `depth_ok`) it is to be split before its estimate counts, and
/// nothing is evaluated on it; otherwise it is estimated: the rule on its two halves, their
/// sum as the value, and its difference from the rule on `s` as the error. Skipping the rule
/// on regions split anyway took the D = 4 bench from 23 to 18 rule applications a
/// tetrahedron (all its 5 splits were forced).
fn region(
    s: &Simplex,
    whole: Option<f64>,
    f: &mut impl FnMut(&[f64]) -> f64,
    must_split: &mut impl FnMut(&Simplex) -> bool,
    depth_ok: bool,
) -> Region {
    if depth_ok && must_split(s) {
        return Region {
            simplex: *s,
            halves: None,
            est: Estimate::exact(0.0),
            priority: f64::INFINITY,
        };
    }
    estimated(s, whole, f)
}

/// The region `s` estimated (see [`region`]).
fn estimated(s: &Simplex, whole: Option<f64>, f: &mut impl FnMut(&[f64]) -> f64) -> Region {
    let rule = rule(s.m);
    let whole = whole.unwrap_or_else(|| apply_rule(rule, s, f));
    let (a, b) = s.bisect();
    let (qa, qb) = (apply_rule(rule, &a, f), apply_rule(rule, &b, f));
    let value = qa + qb;
    let error = SAFETY * (value - whole).abs();
    Region {
        simplex: *s,
        halves: Some([(a, qa), (b, qb)]),
        est: Estimate::new(value, error),
        priority: error,
    }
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

/// [`integrate_simplex`] for integrands with a known nearby singularity: a region `s` for
/// which `must_split(s)` holds is bisected before its error estimate is trusted (down to
/// 2⁻³⁰ of the initial diameter). Callers say "too close to the singularity for the rule
/// pair to see it" — where the order-4/order-5 difference can miss a peak that both rules
/// miss alike.
///
/// # Panics
/// As [`integrate_simplex`].
pub(crate) fn integrate_simplex_separated(
    vertices: &[Vec<f64>],
    opts: &QuadratureOptions,
    mut f: impl FnMut(&[f64]) -> f64,
    mut must_split: impl FnMut(&Simplex) -> bool,
) -> Estimate {
    let m = vertices.len().saturating_sub(1);
    if m == 0 {
        return Estimate::exact(f(&[]));
    }
    assert!(m <= MAX_DIM, "quadrature dimension {m} exceeds {MAX_DIM}");
    let simplex = Simplex::new(vertices);
    let floor = simplex.diameter() * 2f64.powi(-30);
    let first = region(&simplex, None, &mut f, &mut must_split, true);
    let mut total = first.est;
    let mut forced = usize::from(first.halves.is_none());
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
        let [(a, qa), (b, qb)] = if let Some([(a, qa), (b, qb)]) = worst.halves {
            [(a, Some(qa)), (b, Some(qb))]
        } else {
            forced -= 1;
            let (a, b) = worst.simplex.bisect();
            [(a, None), (b, None)]
        };
        let depth_ok = a.diameter() > floor;
        let ra = region(&a, qa, &mut f, &mut must_split, depth_ok);
        let rb = region(&b, qb, &mut f, &mut must_split, depth_ok);
        forced += usize::from(ra.halves.is_none()) + usize::from(rb.halves.is_none());
        total.value += ra.est.value + rb.est.value - worst.est.value;
        total.error += ra.est.error + rb.est.error - worst.est.error;
        heap.push(ra);
        heap.push(rb);
    }
    // Re-sum to shed the drift of the running updates; regions still to be split (out of
    // budget) are estimated now, so that the value stays the rule's best.
    let mut sum = Estimate::default();
    for r in heap {
        sum += match r.halves {
            Some(_) => r.est,
            None => estimated(&r.simplex, None, &mut f).est,
        };
    }
    // Out of regions while some region was still too close to the singularity for the rule
    // pair to see it: its estimate, and so the sum's, is not a measure of the error. (Out of
    // regions with every estimate meaningful, the error is large but honest.)
    sum.converged = forced == 0;
    sum
}
