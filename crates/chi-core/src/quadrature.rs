//! Adaptive Gauss–Legendre quadrature over simplices, with an error estimate.
//!
//! A region is an m-simplex, integrated by the collapsed (Duffy / Stroud conical product)
//! tensor Gauss–Legendre rule ([`ORDERS`] points per axis). Its error estimate compares the
//! rule on the whole region with the rule on its descendants after m bisections across the
//! longest edge (at least 2 and at most 3 bisections: 4 to 8 descendants, see [`levels`]), whose sum
//! is kept as the value. Globally the region with the largest estimate is split (its
//! descendants, already evaluated, become the new regions) until the summed estimate falls
//! below the tolerance or the region budget runs out. Integrands with a known nearby
//! singularity can force splits before an estimate is trusted
//! ([`integrate_simplex_separated`]).
//!
//! The estimate is a-posteriori, not a rigorous bound; `tests/integration/quadrature_calibration.rs`
//! measures how often it falls short (README, "How it is computed"). It measures the
//! rule's truncation error only, not rounding (a few ε of the integral's magnitude), and
//! can be 0 for an integrand the rule integrates exactly. A result is flagged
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

/// How many bisections below the first region the forced splits of the paper's quadrature
/// may go (2⁻³⁰ of its diameter).
pub(crate) const SPLIT_DEPTH: i32 = 30;

/// Order of the rule per axis, by the dimension m of the region, measured with the estimate
/// of [`levels`]. m = 1 (D = 3), on the bench's triangles (tolerance 1e-10), with quarters:
/// orders 8, 9, 10 ran at 218, 207 and 179 k/s; 9 is kept for its margin (no case of
/// 600 000 random solid angles at tolerances 1e-6 to 1e-12 exceeded its estimate). m = 2
/// (D = 4), on the bench's tetrahedra (tolerance 1e-10): orders 5, 6, 7, 8 ran at 4.2,
/// 6.0, 15.6 and 13.5 k/s. m = 3 (D = 5): on the bench's 4-simplices near the origin
/// orders 5, 6, 7 ran at 37, 54 and 65 /s, but the paper's section 4.1 check
/// (`tests/integration/paper_d5.rs`, 20 736 mostly distant simplices a candidate, where
/// the first estimate usually suffices) took 22.5, 37.0 and 39.6 s for its three
/// candidates: 5 is kept for the workload. m ≥ 4 was not measured.
const ORDERS: [usize; MAX_DIM + 1] = [1, 9, 7, 5, 5, 5, 5];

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

/// The most descendants an estimate compares a region with (2^[`levels`]).
const MAX_PARTS: usize = 8;

/// How many bisections separate a region from the descendants its estimate compares it
/// with: m, at least 2 and at most 3. One bisection cuts a region across one edge only.
/// When the integrand varies mostly across the cut edge (seen from the vertex opposite it,
/// both halves are as deep as the whole) the rule on the halves repeats the whole region's
/// error and their difference does not see it: with halves only, 1/(0.3 + x + y)⁴ on the
/// unit triangle came out 1.7e-4 off with an estimate of exactly 0, and in D = 4 the true
/// error exceeded the estimate on 76 of 400 closed 3-spheres, by up to 226×. Each further
/// bisection cuts another edge (the longest left), so that m of them shrink the region
/// across all of its m directions for the shapes bisection makes here (not a theorem for
/// every sliver; the calibration is the evidence). On an interval (m = 1) two halves can
/// still err as much as the whole where the integrand's nearest complex singularity is
/// about as far as the interval is long (the rule is not yet in its asymptotic regime):
/// with halves, order 5 and the error × 4, 11 of 200 000 random D = 3 solid angles at
/// tolerance 1e-11 exceeded the estimate, by up to 57×, and at 1e-8 one was 5.9e-7 off with
/// an estimate of 7.9e-9. Quarters need the rule to fail alike on pieces four times
/// shorter. Past m = 3 (D ≥ 6) the count stays at 3, to bound the cost (8 rule
/// applications a region).
///
/// The estimate is the plain difference (× 1): the descendants are 4 to 8 times finer than
/// the whole, so the difference is nearly the whole region's own error, far above theirs
/// (with × 4 the D = 4 calibration ran more than five times longer).
fn levels(m: usize) -> usize {
    m.clamp(2, 3)
}

/// The descendants of `s` after [`levels`] bisections, into `out`; returns how many.
fn descendants(s: &Simplex, out: &mut [Simplex; MAX_PARTS]) -> usize {
    out[0] = *s;
    let mut n = 1;
    for _ in 0..levels(s.m) {
        for i in (0..n).rev() {
            let (a, b) = out[i].bisect();
            out[2 * i] = a;
            out[2 * i + 1] = b;
        }
        n *= 2;
    }
    n
}

struct Region {
    /// The region.
    simplex: Simplex,
    /// The rule's value on each of its [`descendants`], in their order; `None` for a region
    /// split before any estimate (nothing evaluated on it).
    parts: Option<[f64; MAX_PARTS]>,
    /// Value (the descendants' sum) and error (its difference from the whole-region value);
    /// zero while `parts` is `None`.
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

/// The region `s`, whose rule value `whole` may be known (from its parent's descendants).
/// If `must_split(s)` holds (and `depth_ok`) it is to be split before its estimate counts,
/// and nothing is evaluated on it; otherwise it is estimated: the rule on its
/// [`descendants`], their sum as the value, and its difference from the rule on `s` as the
/// error. Skipping the rule on regions split anyway took the D = 4 bench from 23 to 18 rule
/// applications a tetrahedron (all its 5 splits were forced).
fn region(
    s: &Simplex,
    whole: Option<f64>,
    scratch: &mut [Simplex; MAX_PARTS],
    f: &mut impl FnMut(&[f64]) -> f64,
    must_split: &mut impl FnMut(&Simplex) -> bool,
    depth_ok: bool,
) -> Region {
    if depth_ok && must_split(s) {
        return Region {
            simplex: *s,
            parts: None,
            est: Estimate::exact(0.0),
            priority: f64::INFINITY,
        };
    }
    estimated(s, whole, scratch, f)
}

/// The region `s` estimated (see [`region`]).
/// `scratch` holds the descendants (reused: filling a fresh array each time cost the D = 3
/// bench about 4 %).
fn estimated(
    s: &Simplex,
    whole: Option<f64>,
    scratch: &mut [Simplex; MAX_PARTS],
    f: &mut impl FnMut(&[f64]) -> f64,
) -> Region {
    let rule = rule(s.m);
    let whole = whole.unwrap_or_else(|| apply_rule(rule, s, f));
    let n = descendants(s, scratch);
    let mut parts = [0.0; MAX_PARTS];
    for (q, d) in parts.iter_mut().zip(&scratch[..n]) {
        *q = apply_rule(rule, d, f);
    }
    let value: f64 = parts[..n].iter().sum();
    let error = (value - whole).abs();
    Region {
        simplex: *s,
        parts: Some(parts),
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
    integrate_simplex_separated(vertices, opts, f, |_| false, SPLIT_DEPTH)
}

/// [`integrate_simplex`] for integrands with a known nearby singularity: a region `s` for
/// which `must_split(s)` holds is bisected before its error estimate is trusted (down to
/// 2^−`depth` of the initial diameter: [`SPLIT_DEPTH`] for the paper's quadrature). Callers say "too close to the singularity for the rule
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
    depth: i32,
) -> Estimate {
    let m = vertices.len().saturating_sub(1);
    if m == 0 {
        return Estimate::exact(f(&[]));
    }
    assert!(m <= MAX_DIM, "quadrature dimension {m} exceeds {MAX_DIM}");
    let simplex = Simplex::new(vertices);
    let floor = simplex.diameter() * 2f64.powi(-depth);
    let mut scratch = [simplex; MAX_PARTS];
    let first = region(&simplex, None, &mut scratch, &mut f, &mut must_split, true);
    let mut total = first.est;
    let mut forced = usize::from(first.parts.is_none());
    let mut heap = BinaryHeap::new();
    heap.push(first);
    // Regions still too close to the singularity are split past the budget (up to
    // [`FORCED_BUDGET`] times it): until they are, the sum has no meaningful estimate.
    let hard = opts.max_regions.saturating_mul(FORCED_BUDGET);
    let mut below = [simplex; MAX_PARTS];
    while (forced > 0 && heap.len() < hard)
        || (total.error > opts.abs_tol.max(opts.rel_tol * total.value.abs())
            && heap.len() < opts.max_regions)
    {
        let Some(worst) = heap.pop() else { break };
        let (n, parts) = if let Some(parts) = worst.parts {
            (descendants(&worst.simplex, &mut below), Some(parts))
        } else {
            forced -= 1;
            (below[0], below[1]) = worst.simplex.bisect();
            (2, None)
        };
        total.value -= worst.est.value;
        total.error -= worst.est.error;
        let depth_ok = below[0].diameter() > floor;
        for (i, d) in below[..n].iter().enumerate() {
            let whole = parts.map(|p| p[i]);
            let r = region(d, whole, &mut scratch, &mut f, &mut must_split, depth_ok);
            forced += usize::from(r.parts.is_none());
            total.value += r.est.value;
            total.error += r.est.error;
            heap.push(r);
        }
    }
    // Re-sum to shed the drift of the running updates; regions still to be split (out of
    // budget) are estimated now, so that the value stays the rule's best.
    let mut sum = Estimate::default();
    for r in heap {
        sum += match r.parts {
            Some(_) => r.est,
            None => estimated(&r.simplex, None, &mut scratch, &mut f).est,
        };
    }
    // Out of regions while some region was still too close to the singularity for the rule
    // pair to see it: its estimate, and so the sum's, is not a measure of the error. (Out of
    // regions with every estimate meaningful, the error is large but honest.)
    sum.converged = forced == 0;
    sum
}
