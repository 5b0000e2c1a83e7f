//! Signed solid angles of (D − 1)-simplices seen from the origin of R^D.
//!
//! For vertices w_0 … w_{D−1} the signed solid angle is
//! `Ω = det[w_0, …, w_{D−1}] · ∫_{Δ^{D−1}} du / |x(u)|^D` (x(u) the point with barycentric
//! coordinates u), positive when the vertices are seen counter-clockwise from the origin in
//! D = 2 and in general when `det[w] > 0`. Divided by [`sphere_area`] it is the fraction of the
//! whole sphere of directions the simplex covers.

use crate::quadrature::{
    Estimate, MAX_DIM, QuadratureOptions, Simplex, integrate_simplex_separated,
};
use crate::simplex::Point;

/// The area A_{D−1} = D π^{D/2} / Γ(D/2 + 1) of the unit (D − 1)-sphere in R^D.
///
/// ```
/// assert!((chi_core::details::sphere_area(3) - 4.0 * std::f64::consts::PI).abs() < 1e-15);
/// ```
#[must_use]
pub fn sphere_area(d: usize) -> f64 {
    use std::f64::consts::PI;
    // A_{n} = 2π A_{n−2} / (n − 1) for the n-sphere, from A_0 = 2 and A_1 = 2π.
    let n = d.saturating_sub(1);
    let (mut a, mut k) = if n.is_multiple_of(2) {
        (2.0, 0)
    } else {
        (2.0 * PI, 1)
    };
    while k < n {
        k += 2;
        a *= 2.0 * PI / (k - 1) as f64;
    }
    a
}

/// Exact D = 2 form: the signed angle from w_0 to w_1 in (−π, π].
///
/// Error: a few units of rounding (atan2 of an exactly-rounded cross and dot product).
#[must_use]
pub fn angle_2d(w0: &Point<2>, w1: &Point<2>) -> f64 {
    let cross = w0.x * w1.y - w0.y * w1.x;
    let dot = w0.dot(w1);
    cross.atan2(dot)
}

/// Exact D = 3 form (Van Oosterom & Strackee, 1983): the signed solid angle of the triangle
/// (r1, r2, r3) seen from the origin, in (−2π, 2π].
///
/// Error: a few units of rounding relative to 2π, except within rounding distance of the
/// triangle's plane where the sign of the triple product itself is uncertain.
#[must_use]
pub fn triangle_3d(r1: &Point<3>, r2: &Point<3>, r3: &Point<3>) -> f64 {
    let (l1, l2, l3) = (r1.norm(), r2.norm(), r3.norm());
    let num = r1.dot(&r2.cross(r3));
    let den = l1 * l2 * l3 + r1.dot(r2) * l3 + r1.dot(r3) * l2 + r2.dot(r3) * l1;
    2.0 * num.atan2(den)
}

/// Exact D = 3, N = 2 kernel: the signed solid angle of the parallelogram
/// {x − x' : x ∈ [a0, a1], x' ∈ [b0, b1]} (oriented as σ × e) seen from the origin, i.e. 4π ×
/// χ of the segment a0 → a1 against the singularity segment b0 → b1.
///
/// The two Van Oosterom–Strackee triangles (p1, p2, p3) and (p1, p3, p4) share p1 and p3, so
/// four norms suffice, and the two half-angles are added inside one atan2: a convex planar
/// quadrilateral not containing the viewpoint subtends |Ω| < 2π, so the sum of the halves
/// stays in (−π, π), its sign the viewpoint's side of the plane (which picks the branch
/// next to the face, where the sum nears ±π). Error: rounding, bounded by
/// [`closed_form_error`].
#[must_use]
#[inline]
pub fn segment_pair_3d(a0: &Point<3>, a1: &Point<3>, b0: &Point<3>, b1: &Point<3>) -> f64 {
    let (p1, p2, p3, p4) = (a0 - b0, a0 - b1, a1 - b1, a1 - b0);
    let (l1, l2, l3, l4) = (p1.norm(), p2.norm(), p3.norm(), p4.norm());
    let d13 = p1.dot(&p3);
    let n1 = p1.dot(&p2.cross(&p3));
    let d1 = l1 * l2 * l3 + p1.dot(&p2) * l3 + d13 * l2 + p2.dot(&p3) * l1;
    let n2 = p1.dot(&p3.cross(&p4));
    let d2 = l1 * l3 * l4 + d13 * l4 + p1.dot(&p4) * l3 + p3.dot(&p4) * l1;
    let half = (n1 * d2 + n2 * d1).atan2(d1 * d2 - n1 * n2);
    // The true half-angle lies in (−π, π) with the sign of the viewpoint's side of the
    // (planar) quadrilateral, the sign of n1 + n2. Next to the face it nears ±π, where
    // rounding in the atan2's first argument can pick the other branch: a jump of 4π, one
    // whole unit of χ (seen 2.7e-9 from a ring edge).
    let side = n1 + n2;
    let half = if half.abs() > std::f64::consts::FRAC_PI_2
        && side != 0.0
        && half.signum() != side.signum()
    {
        half - std::f64::consts::TAU * half.signum()
    } else {
        half
    };
    2.0 * half
}

/// ∫_θ0^θ1 cos^k θ dθ by the Wallis recurrence, from sines and cosines at both ends.
fn cos_power_integral(k: usize, t0: (f64, f64, f64), t1: (f64, f64, f64)) -> f64 {
    // t = (θ, sin θ, cos θ)
    let mut jm2 = t1.0 - t0.0; // J_0
    if k == 0 {
        return jm2;
    }
    let mut jm1 = t1.1 - t0.1; // J_1
    if k == 1 {
        return jm1;
    }
    let (mut c0k, mut c1k) = (t0.2, t1.2); // cos^{j−1}
    for j in 2..=k {
        let j_f = j as f64;
        let jj = (c1k * t1.1 - c0k * t0.1) / j_f + (j_f - 1.0) / j_f * jm2;
        jm2 = jm1;
        jm1 = jj;
        c0k *= t0.2;
        c1k *= t1.2;
    }
    jm1
}

/// The first level done analytically: ∫_0^L dt / |c + t g|^D.
///
/// With a = |g|, u = a (t + c·g/a²) and h the distance from the origin to the line, the
/// integral is h^{1−D}/a ∫ cos^{D−2} θ dθ between θ = atan(u/h) at both ends (the paper's
/// ∫ (p z + q)/(a z² + b z + c)^{D/2} dz in a numerically stable form). h is computed from
/// the 2 × 2 minors of (c, g) (Lagrange's identity) to avoid cancellation.
///
/// When both ends lie on one side of the foot of the perpendicular and at least 2h from it,
/// both angles crowd ±π/2 and the difference of the antiderivatives would cancel
/// catastrophically (then multiplied by h^{1−D}); there the substitution v = 1/|u| gives
/// (1/a) ∫ v^{D−2} (1 + h² v²)^{−D/2} dv, whose integrand is analytic with h v ≤ ½, and a
/// 10-point Gauss–Legendre rule is exact to ~1e-18 relative (Bernstein ellipse ρ > 8).
///
/// `a` is |g| (the same for every line of a quadrature, so computed once).
fn line_integral<const D: usize>(c: &Point<D>, g: &Point<D>, a: f64, len: f64) -> f64 {
    let a2 = a * a;
    let mut minors = 0.0;
    for i in 0..D {
        for j in (i + 1)..D {
            let m = c[i] * g[j] - c[j] * g[i];
            minors += m * m;
        }
    }
    let h = (minors / a2).sqrt();
    let u0 = c.dot(g) / a;
    let u1 = u0 + a * len;
    let (near, far) = if u0 > 0.0 { (u0, u1) } else { (-u1, -u0) };
    if near >= 2.0 * h && u0.signum() == u1.signum() {
        let (v0, v1) = (1.0 / far, 1.0 / near);
        let half = 0.5 * (v1 - v0);
        let mid = 0.5 * (v1 + v0);
        let mut sum = 0.0;
        let (k, half_power) = (i32::try_from(D / 2).unwrap_or(i32::MAX), D % 2 == 1);
        for (x, w) in GL10 {
            for v in [mid - half * x, mid + half * x] {
                // q^(−D/2) by multiplications (and one square root for odd D): powf costs
                // more than the rest of the node together.
                let q = 1.0 + h * h * v * v;
                let mut f = q.powi(-k);
                if half_power {
                    f /= q.sqrt();
                }
                sum += w * v.powi(i32::try_from(D - 2).unwrap_or(0)) * f;
            }
        }
        return sum * half / a;
    }
    if D == 4 {
        // ∫ cos²θ dθ = (θ1 − θ0 + sin θ1 cos θ1 − sin θ0 cos θ0) / 2 with sin θ cos θ =
        // u h / (u² + h²): the general path's sines and cosines without their square roots.
        let dtheta = (h * (u1 - u0)).atan2(h * h + u0 * u1);
        let sc = |u: f64| u * h / (u * u + h * h);
        return 0.5 * (dtheta + sc(u1) - sc(u0)) / (a * h * h * h);
    }
    if D == 5 {
        // ∫ cos³θ dθ = sin θ − sin³θ / 3 with sin θ = u / √(u² + h²): the Wallis recurrence
        // below without its loop (it was a fifth of the D = 5 bench).
        let j = |u: f64| {
            let s = u / (u * u + h * h).sqrt();
            s * (1.0 - s * s / 3.0)
        };
        let h2 = h * h;
        return (j(u1) - j(u0)) / (a * h2 * h2);
    }
    // ∫ cos^k needs θ itself only for even k (D even), and then only θ1 − θ0.
    let ends = |u: f64| {
        let r = (u * u + h * h).sqrt();
        (0.0, u / r, h / r)
    };
    let (t0, mut t1) = (ends(u0), ends(u1));
    if D.is_multiple_of(2) {
        // θ1 − θ0 with θ = atan(u / h) in one atan2 (the difference formula; both angles lie
        // in (−π/2, π/2), so the difference is in (−π, π) where atan2 is exact).
        t1.0 = (h * (u1 - u0)).atan2(h * h + u0 * u1);
    }
    let dj = cos_power_integral(D - 2, t0, t1);
    dj / (a * h.powi(i32::try_from(D - 1).unwrap_or(i32::MAX)))
}

/// Positive nodes and weights of the 10-point Gauss–Legendre rule on [−1, 1].
const GL10: [(f64, f64); 5] = [
    (0.148_874_338_981_631_2, 0.295_524_224_714_752_9),
    (0.433_395_394_129_247_2, 0.269_266_719_309_996_4),
    (0.679_409_568_299_024_4, 0.219_086_362_515_982),
    (0.865_063_366_688_984_5, 0.149_451_349_150_580_6),
    (0.973_906_528_517_171_7, 0.066_671_344_308_688_14),
];

/// The signed solid angle of the simplex `w` (D vertices) seen from the origin, by the
/// paper's method: first level analytic, the remaining D − 2 levels by adaptive
/// Gauss–Legendre (see [`crate::details::integrate_simplex`]). Works for every D ≥ 2 (D = 2 needs no
/// quadrature at all). Returns the value and an error estimate.
///
/// A simplex whose hyperplane passes exactly through the origin has solid angle 0 (the
/// origin must not lie on the simplex itself; callers check that).
#[must_use]
pub fn simplex_quadrature<const D: usize>(w: &[Point<D>], opts: &QuadratureOptions) -> Estimate {
    debug_assert_eq!(w.len(), D);
    let det = crate::simplex::det_columns(w);
    if det == 0.0 {
        return Estimate::default();
    }
    let n = D - 1;
    // x(z) = w_0 + z_n (w_1 − w_0) + … + z_2 (w_{n−1} − w_{n−2}) + z_1 (w_n − w_{n−1}),
    // 0 ≤ z_1 ≤ … ≤ z_n ≤ 1; the inner variable z_1 runs along g = w_n − w_{n−1}.
    let g = w[n] - w[n - 1];
    let m = n - 1;
    // Outer coordinates y = (z_2, …, z_n); the region is the simplex with vertices
    // V_j = (0, …, 0, 1, …, 1) (j trailing ones).
    let vertices: Vec<Vec<f64>> = (0..=m)
        .map(|j| (0..m).map(|i| if i + j >= m { 1.0 } else { 0.0 }).collect())
        .collect();
    let steps: Vec<Point<D>> = (2..=n).map(|j| w[n + 1 - j] - w[n - j]).collect();
    // Scale the tolerance into the units of the raw integral.
    let scaled = QuadratureOptions {
        abs_tol: opts.abs_tol / det.abs(),
        ..*opts
    };
    // The inner integral is analytic along g, so the outer integrand is singular only where an
    // inner line passes through the origin: seen across g (projected on the plane ⊥ g), a
    // region's lines fill the hull of its vertices' projections. Until that hull lies at least
    // its own radius from the origin, the region is split before its estimate is trusted.
    let a = g.norm();
    let gh = g / a;
    let slab_too_close = |region: &Simplex| {
        let mut pts = [Point::<D>::zeros(); MAX_DIM + 1];
        let mut n = 0;
        for (p, y) in pts.iter_mut().zip(region.vertices()) {
            let mut c = w[0];
            for (yj, s) in y.iter().zip(&steps) {
                c += s * *yj;
            }
            *p = c - gh * c.dot(&gh);
            n += 1;
        }
        let pts = &pts[..n];
        let centre = pts.iter().fold(Point::<D>::zeros(), |a, p| a + p) / n as f64;
        let radius = pts.iter().map(|p| (p - centre).norm()).fold(0.0, f64::max);
        centre.norm() < 2.0 * radius
    };
    let est = integrate_simplex_separated(
        &vertices,
        &scaled,
        |y| {
            let mut c = w[0];
            for (yj, s) in y.iter().zip(&steps) {
                c += s * *yj;
            }
            let len = if m == 0 { 1.0 } else { y[0] };
            if len <= 0.0 {
                return 0.0;
            }
            line_integral(&c, &g, a, len)
        },
        slab_too_close,
        crate::quadrature::SPLIT_DEPTH,
    );
    est * det
}

/// The signed solid angle of `w` seen from the origin: exact closed forms in D = 2 and 3,
/// Schläfli's formula by a one-dimensional quadrature in D = 4
/// ([`crate::details::tetrahedron_4d`]), [`simplex_quadrature`] otherwise. The closed forms' error is [`closed_form_error`] with the
/// magnitude of `w` and its distance from the origin.
#[must_use]
pub fn simplex_solid_angle<const D: usize>(w: &[Point<D>], opts: &QuadratureOptions) -> Estimate {
    match closed_form(w) {
        Some(value) => {
            let scale = w.iter().map(nalgebra::Matrix::amax).fold(0.0, f64::max);
            let d = if D == 2 {
                // An angle depends on its two ends only.
                w.iter().map(Point::norm).fold(f64::INFINITY, f64::min)
            } else {
                crate::distance::hull_distance(w)
            };
            Estimate::new(value, closed_form_error(scale, d))
        }
        None if D == 4 => {
            let p: [Point<4>; 4] =
                std::array::from_fn(|i| Point::<4>::from_iterator(w[i].iter().copied()));
            crate::schlafli::tetrahedron_4d(&p, opts)
        }
        None => simplex_quadrature(w, opts),
    }
}

/// The closed-form solid angle of `w` in D = 2 (the angle of its two vectors) or D = 3 (Van
/// Oosterom–Strackee), `None` in other dimensions.
#[must_use]
pub fn closed_form<const D: usize>(w: &[Point<D>]) -> Option<f64> {
    match D {
        2 => {
            let a = Point::<2>::from_iterator(w[0].iter().copied());
            let b = Point::<2>::from_iterator(w[1].iter().copied());
            Some(angle_2d(&a, &b))
        }
        3 => {
            let p = |i: usize| Point::<3>::from_iterator(w[i].iter().copied());
            Some(triangle_3d(&p(0), &p(1), &p(2)))
        }
        _ => None,
    }
}

/// How many units of ε·(1 + scale/d) [`closed_form_error`] allows. A first-order analysis
/// gives a few units: the inputs' rounding moves a vertex of P by ε·scale, which turns the
/// angle by ε·scale/d, and the formulas' own rounding is ε relative to products of |r_i|,
/// a few ε·|r|/d of angle near P's boundary; 64 leaves room for every term.
/// `python/calibrate_closed_forms.py` (run by the Python tests) checks the bound against
/// the exact solid angle (mpmath, 50 digits) on inputs from 1e-14 to 1 away from S.
pub const CLOSED_FORM_ULPS: f64 = 64.0;

/// An upper bound on the rounding error of a closed-form solid angle (D = 2, 3) of
/// P = e − σ for a chain simplex e and a singularity simplex σ whose coordinates are at most
/// `scale` in magnitude (with their differences), at distance at least `d` apart:
/// [`CLOSED_FORM_ULPS`] · ε · (1 + scale/d). Far from S it is a few hundred ulp; it grows
/// as the chain nears S (1e-8 from a ring vertex at coordinates ~10: about 1e-5), where χ
/// itself becomes ill-conditioned; on S (d = 0) it is infinite and χ is undefined.
#[must_use]
pub fn closed_form_error(scale: f64, d: f64) -> f64 {
    CLOSED_FORM_ULPS * f64::EPSILON * (1.0 + scale / d)
}
