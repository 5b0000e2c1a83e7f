//! D = 4 solid angles as volumes of spherical tetrahedra, by Schläfli's differential formula:
//! one level of quadrature instead of the paper's three (one analytic, two numerical).
//!
//! The solid angle of a tetrahedron w_0 … w_3 ⊂ R⁴ seen from the origin is the volume V of
//! the spherical tetrahedron its vertices' directions span on S³ (2π² in all). Shrink the
//! tetrahedron towards its centroid g inside its own hyperplane, w_i(t) = g + t (w_i − g)
//! for t ∈ (0, 1]: every member is a spherical tetrahedron, its volume vanishes as t → 0,
//! and Schläfli's formula on S³, dV = ½ Σ_e ℓ_e dθ_e over the six edges (ℓ_e the edge's arc
//! length, θ_e its interior dihedral angle), gives
//!
//! V = ½ ∫₀¹ Σ_e ℓ_e(t) θ_e′(t) dt,
//!
//! with ℓ_e, θ_e and θ_e′ in closed form at every t (an atan2 for ℓ_e, a rational expression
//! for θ_e′). The integrand is analytic on the real segment; its singularities in the
//! complex t-plane are the roots of fourteen quadratics |r₀ + t r₁|²: the squared norms of
//! the vertices w_i(t), of the edges' bivectors w_i(t) ∧ w_j(t) / t and of the faces' normals
//! (each root at an imaginary distance proportional to how near the feature's affine span
//! passes to the origin). They are computed once per tetrahedron, and an interval is split
//! before its estimate counts while one of them lies inside the interval's Bernstein
//! ellipse of parameter [`RHO`] (where the Gauss rule and its quarters could both miss it
//! alike). The quadrature is [`crate::details::integrate_simplex`]'s on an interval: Gauss–
//! Legendre of order 9 compared with the same rule on the interval's quarters.
//!
//! A tetrahedron with such a root within [`FALLBACK_DISTANCE`] of [0, 1] (the origin within
//! about that fraction of the tetrahedron's size from its hyperplane, near a feature's span)
//! is handed to the paper's quadrature instead ([`crate::details::simplex_quadrature`]),
//! whose own singularity (an inner line through the origin) is elsewhere; so is a flat cone
//! ([`FLAT`]), whose faces have no normals to take dihedral angles between.

use std::f64::consts::PI;

use crate::quadrature::{Estimate, QuadratureOptions, integrate_simplex_separated};
use crate::simplex::Point;

type P4 = Point<4>;

/// A bivector of R⁴ in the basis e01, e02, e03, e12, e13, e23.
type Bivector = [f64; 6];

/// The Bernstein-ellipse parameter inside which a singularity forces an interval's split:
/// ρ = 3 keeps every singularity at least 4/3 of the interval's half-length away from its
/// midpoint (the nine-point rule's error then decays like 3⁻¹⁸ of the integrand's scale).
/// Measured on one sample of 2 000 lunes a scale (`crates/chi-core/tests/schlafli.rs`
/// before its transpositions were taken in turn): with 2, 3 at vertex scales 10^±3
/// exceeded their estimates (by up to 2.35×), none with 3; 4 ran at 59.7 k/s against 63.2
/// on the bench, with 1 and 3 exceeding at 10^±3 and 10^±5 against 0 and 5 with 3.
pub const RHO: f64 = 3.0;

/// The largest sine of a tetrahedron's corners below which it counts as flat and goes to
/// the paper's quadrature (whose integrand carries det[w] as a factor): the face normals'
/// rounding, relative to their size, grows as ε over it.
pub const FLAT: f64 = 1e-6;

/// The largest over the four corners of 6 volume / (product of the corner's three edges).
fn corner_sine(w: &[P4]) -> f64 {
    (0..4)
        .map(|c| {
            let [d1, d2, d3] = [1, 2, 3].map(|o| w[(c + o) % 4] - w[c]);
            cross4(&d1, &d2, &d3).norm() / (d1.norm() * d2.norm() * d3.norm())
        })
        .fold(0.0, f64::max)
}

/// How many bisections the forced splits may make below [0, 1]: 2⁻⁵⁰ ≈ 9e-16, near the
/// spacing of doubles at t = 1 (the paper's quadrature stops at 2⁻³⁰ of its region).
const SPLIT_DEPTH: i32 = 50;

/// How near to [0, 1] (in units of t) a singularity may come before the tetrahedron goes to
/// the paper's quadrature instead: closer, the forced splits (about 2 log₂(1/distance)
/// intervals) could not reach the singularity's scale above [`SPLIT_DEPTH`].
pub const FALLBACK_DISTANCE: f64 = 1e-13;

/// The six edges (i, j) with the two faces that meet on each, as the vertices opposite them
/// (k, l): the faces opposite k and l are the two that contain both i and j.
const EDGES: [[usize; 4]; 6] = [
    [0, 1, 2, 3],
    [0, 2, 1, 3],
    [0, 3, 1, 2],
    [1, 2, 0, 3],
    [1, 3, 0, 2],
    [2, 3, 0, 1],
];

/// x ∧ y.
fn wedge(x: &P4, y: &P4) -> Bivector {
    [
        x[0] * y[1] - x[1] * y[0],
        x[0] * y[2] - x[2] * y[0],
        x[0] * y[3] - x[3] * y[0],
        x[1] * y[2] - x[2] * y[1],
        x[1] * y[3] - x[3] * y[1],
        x[2] * y[3] - x[3] * y[2],
    ]
}

fn dot6(a: &Bivector, b: &Bivector) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The cofactor vector n of (x, y, z): n · q = det[x, y, z, q] for every q (normal to the
/// three, of length their 3-volume).
fn cross4(x: &P4, y: &P4, z: &P4) -> P4 {
    let m = |r0: usize, r1: usize, r2: usize| {
        x[r0] * (y[r1] * z[r2] - y[r2] * z[r1]) - y[r0] * (x[r1] * z[r2] - x[r2] * z[r1])
            + z[r0] * (x[r1] * y[r2] - x[r2] * y[r1])
    };
    P4::new(-m(1, 2, 3), m(0, 2, 3), -m(0, 1, 3), m(0, 1, 2))
}

/// The root in the upper half-plane of |r(t)|² for the affine r(t) = (1 − t) r₀ + t r₁ (real
/// vectors), as (real, imaginary) parts; `None` when r is constant. Taken about the end
/// where |r| is smaller (the root is nearer to it), with the imaginary part |r_e ∧ r′| / |r′|²
/// from the 2 × 2 minors (Lagrange's identity) rather than by cancellation.
fn root(r0: &[f64], r1: &[f64]) -> Option<(f64, f64)> {
    let norm2 = |r: &[f64]| r.iter().map(|x| x * x).sum::<f64>();
    let (base, at) = if norm2(r1) < norm2(r0) {
        (r1, 1.0)
    } else {
        (r0, 0.0)
    };
    let mut dr = [0.0; 6];
    for (q, (a, b)) in dr.iter_mut().zip(r0.iter().zip(r1)) {
        *q = b - a;
    }
    let dr = &dr[..r0.len()];
    let n1 = norm2(dr);
    if n1 == 0.0 {
        return None;
    }
    let mut minors = 0.0;
    for i in 0..base.len() {
        for j in (i + 1)..base.len() {
            let m = base[i] * dr[j] - base[j] * dr[i];
            minors += m * m;
        }
    }
    let d: f64 = base.iter().zip(dr).map(|(x, y)| x * y).sum();
    Some((at - d / n1, minors.sqrt() / n1))
}

/// The shrinking family of one tetrahedron, precomputed for the integrand. Every quantity
/// that is affine in t is kept by its values at both ends, t = 0 (the centroid) and t = 1
/// (the tetrahedron), and interpolated: expanded in powers of t instead, a tetrahedron with
/// three vertices 1e-3 from the origin and one 800 away lost digits to cancellation near
/// t = 1 (products of the centroid's coordinates, about 200, cancelling to those of
/// vertices 1e-3 long), and its volume came out 1.2e-6 off with an estimate of 3e-8.
struct Family {
    /// The centroid and the vertices: w_i(t) = (1 − t) g + t w_i.
    g: P4,
    w: [P4; 4],
    /// Per edge: w_i(t) ∧ (w_j − w_i) at t = 0 and 1 (w_i(t) ∧ w_j(t) is t times it).
    b0: [Bivector; 6],
    b1: [Bivector; 6],
    /// Per face (by its opposite vertex): an inward normal (n · w_k > 0) at t = 0 and 1,
    /// and its derivative n1 − n0.
    n0: [P4; 4],
    n1: [P4; 4],
    dn: [P4; 4],
}

impl Family {
    fn new(w: &[P4]) -> Self {
        let g = (w[0] + w[1] + w[2] + w[3]) / 4.0;
        let mut fam = Self {
            g,
            w: [w[0], w[1], w[2], w[3]],
            b0: [[0.0; 6]; 6],
            b1: [[0.0; 6]; 6],
            n0: [P4::zeros(); 4],
            n1: [P4::zeros(); 4],
            dn: [P4::zeros(); 4],
        };
        for (e, &[i, j, _, _]) in EDGES.iter().enumerate() {
            fam.b0[e] = wedge(&g, &(w[j] - w[i]));
            // w_i ∧ (w_j − w_i), from the vertices themselves.
            fam.b1[e] = wedge(&w[i], &w[j]);
        }
        for k in 0..4 {
            let [b, c, d] = {
                let mut f = (0..4).filter(|&v| v != k);
                let f = [0; 3].map(|_| f.next().unwrap_or(0));
                // The base opposite the face's longest edge: its two edges are then not the
                // nearly parallel pair of a sliver (a face with one vertex 800 away and two
                // 1e-3 from the origin lost 1e-4 of its normal from that vertex).
                let long = (0..3)
                    .max_by(|&p, &q| {
                        let len = |r: usize| (w[f[(r + 1) % 3]] - w[f[(r + 2) % 3]]).norm_squared();
                        len(p).total_cmp(&len(q))
                    })
                    .unwrap_or(0);
                [f[long], f[(long + 1) % 3], f[(long + 2) % 3]]
            };
            let (u, v) = (w[c] - w[b], w[d] - w[b]);
            // n(t) = cross4(w_b(t), u, v) and n(t) · w_k(t) = t n(t) · (w_k − w_b), where
            // n(t) · (w_k − w_b) = det[w_b(t), u, v, w_k − w_b] does not depend on t (w_b(t)
            // moves within the span of u, v and w_k − w_b): one sign for every t. At t = 1,
            // cross4(w_b, u, v) = cross4(w_b, w_c, w_d), from the vertices themselves.
            let n0 = cross4(&g, &u, &v);
            let n1 = cross4(&w[b], &w[c], &w[d]);
            let side = (n0 + n1).dot(&(w[k] - w[b]));
            let s = if side < 0.0 { -1.0 } else { 1.0 };
            fam.n0[k] = n0 * s;
            fam.n1[k] = n1 * s;
            fam.dn[k] = cross4(&(w[b] - g), &u, &v) * s;
        }
        fam
    }

    /// ½ Σ_e ℓ_e(t) θ_e′(t).
    fn integrand(&self, t: f64) -> f64 {
        let s = 1.0 - t;
        let p: [P4; 4] = std::array::from_fn(|i| self.g * s + self.w[i] * t);
        let n: [P4; 4] = std::array::from_fn(|k| self.n0[k] * s + self.n1[k] * t);
        let mut sum = 0.0;
        for (e, &[i, j, k, l]) in EDGES.iter().enumerate() {
            let mut b = [0.0; 6];
            for (q, (p0, p1)) in b.iter_mut().zip(self.b0[e].iter().zip(&self.b1[e])) {
                *q = p0 * s + p1 * t;
            }
            let ell = (t * dot6(&b, &b).sqrt()).atan2(p[i].dot(&p[j]));
            // θ = atan2(|n_k ∧ n_l|, −n_k · n_l), differentiated.
            let (nk, nl, dk, dl) = (&n[k], &n[l], &self.dn[k], &self.dn[l]);
            let x = -nk.dot(nl);
            let xp = -(dk.dot(nl) + nk.dot(dl));
            let c = wedge(nk, nl);
            let (c1, c2) = (wedge(dk, nl), wedge(nk, dl));
            let mut cp = [0.0; 6];
            for (q, (p1, p2)) in cp.iter_mut().zip(c1.iter().zip(&c2)) {
                *q = p1 + p2;
            }
            let y2 = dot6(&c, &c);
            let y = y2.sqrt();
            // (x y′ − y x′) / (x² + y²) with y′ = c · c′ / y.
            let thp = (x * dot6(&c, &cp) / y - y * xp) / (x * x + y2);
            sum += ell * thp;
        }
        0.5 * sum
    }

    /// The integrand's singularities (upper half-plane roots of the fourteen quadratics).
    fn singularities(&self) -> Vec<(f64, f64)> {
        let mut out = Vec::with_capacity(14);
        for p in &self.w {
            out.extend(root(self.g.as_slice(), p.as_slice()));
        }
        for e in 0..6 {
            out.extend(root(&self.b0[e], &self.b1[e]));
        }
        for k in 0..4 {
            out.extend(root(self.n0[k].as_slice(), self.n1[k].as_slice()));
        }
        out
    }

    /// ½ Σ_e ℓ_e(1) · π: the scale of the integrand's rounding, integrated (each θ_e moves
    /// within [0, π]).
    fn rounding_scale(&self) -> f64 {
        let mut s = 0.0;
        for (e, &[i, j, _, _]) in EDGES.iter().enumerate() {
            let b = &self.b1[e];
            s += dot6(b, b).sqrt().atan2(self.w[i].dot(&self.w[j]));
        }
        0.5 * s * PI
    }
}

/// The signed solid angle of the tetrahedron `w` (four points of R⁴) seen from the origin —
/// the signed volume of the spherical tetrahedron it spans, 2π² for the whole of S³, positive
/// when `det[w] > 0` — by Schläfli's formula integrated along a shrinking family: each
/// vertex moved towards the centroid inside the tetrahedron's hyperplane, V = ½ ∫₀¹ Σ_e ℓ_e
/// θ_e′ dt over the six edges' arc lengths ℓ_e and dihedral angles θ_e. The error estimate
/// is the quadrature's (Gauss–Legendre of order 9 on intervals against their quarters,
/// intervals split first while a complex singularity of the integrand lies within their
/// Bernstein ellipse of parameter 3) plus 8 ε times the integrand's rounding scale over the
/// largest sine of the tetrahedron's corners (the face normals' conditioning).
///
/// Two cases go to the paper's quadrature ([`crate::details::simplex_quadrature`]): a
/// singularity within 1e-13 of [0, 1] in t (the origin that close, relatively, to the
/// hyperplane near the span of a vertex, edge or face), and a nearly flat tetrahedron
/// (every corner's sine below 1e-6). Returns 0 (exactly) when `det[w] = 0`.
///
/// ```
/// use chi_core::details::tetrahedron_4d;
/// use chi_core::prelude::{Point, QuadratureOptions};
/// // The positive orthant's corner e₁ … e₄ spans 1/16 of S³: 2π²/16.
/// let e = |i: usize| Point::<4>::from_fn(|r, _| if r == i { 1.0 } else { 0.0 });
/// let v = tetrahedron_4d(&[e(0), e(1), e(2), e(3)], &QuadratureOptions::default());
/// assert!((v.value - std::f64::consts::PI.powi(2) / 8.0).abs() < 1e-12);
/// ```
#[must_use]
pub fn tetrahedron_4d(w: &[P4], opts: &QuadratureOptions) -> Estimate {
    debug_assert_eq!(w.len(), 4);
    let det = crate::simplex::det_columns(w);
    if det == 0.0 {
        return Estimate::default();
    }
    // A flat tetrahedron (three collinear vertices of a swept triangle: the first such gave
    // NaN) spans a flat cone whose faces' normals are parallel, and a nearly flat one has a
    // face whose normal carries rounding of ε over its flatness. Its corners' sines (6
    // volume over the product of the three edges at the corner) measure it: all are small
    // only when it is nearly flat, not when it is merely long (a far vertex sees the near
    // ones along nearly one direction, but a near vertex's corner stays open).
    let sine = corner_sine(w);
    if sine.is_nan() || sine < FLAT {
        return crate::solid_angle::simplex_quadrature(w, opts);
    }
    let fam = Family::new(w);
    let roots = fam.singularities();
    let near = roots.iter().any(|&(re, im)| {
        let out = (-re).max(re - 1.0).max(0.0);
        out.hypot(im) < FALLBACK_DISTANCE
    });
    if near {
        return crate::solid_angle::simplex_quadrature(w, opts);
    }
    let threshold = RHO + 1.0 / RHO;
    let must_split = |region: &crate::quadrature::Simplex| {
        let mut ends = region.vertices().map(|v| v[0]);
        let (t0, t1) = (ends.next().unwrap_or(0.0), ends.next().unwrap_or(1.0));
        let (mid, half) = (0.5 * (t0 + t1), 0.5 * (t1 - t0).abs());
        roots.iter().any(|&(re, im)| {
            let (zr, zi) = ((re - mid) / half, im / half);
            (zr - 1.0).hypot(zi) + (zr + 1.0).hypot(zi) < threshold
        })
    };
    let interval = [vec![0.0], vec![1.0]];
    let mut est = integrate_simplex_separated(
        &interval,
        opts,
        |t| fam.integrand(t[0]),
        must_split,
        SPLIT_DEPTH,
    );
    est.error += 8.0 * f64::EPSILON * fam.rounding_scale() / sine;
    if !(est.value.is_finite() && est.error.is_finite()) {
        return crate::solid_angle::simplex_quadrature(w, opts);
    }
    est * det.signum()
}
