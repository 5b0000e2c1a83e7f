//! The spanning cone over one singularity component: its simplices, with the exact
//! crossing test of a path edge against one of them (Plücker-form filter, exact determinant
//! and symbolic apex perturbation behind it).

use crate::bvh::Aabb;
use crate::distance::simplex_distance;
use crate::error::ChiError;
use crate::predicates::{Hyperplane, det_sign, perturbed_sign};
use crate::simplex::{Point, bounding_box};
use crate::singularity::Singularity;

/// One simplex [o, σ] of a component's spanning cone (for D = 2 the ray from σ's point along
/// the direction o at infinity), with what the crossing test needs precomputed.
#[derive(Debug, Clone)]
pub(super) struct ConeSimplex<const D: usize> {
    pub(super) component: usize,
    pub(super) singularity_simplex: usize,
    pub(super) weight: i32,
    /// The hyperplane of the simplex; its homogeneous rows ([`Hyperplane::rows`]), apex
    /// first, D × (D + 1), are the simplex's.
    pub(super) plane: Hyperplane<D>,
    /// For each i < D the coefficients K_jk of g_i = det[A, B, T without row i] as a linear
    /// form in the Plücker coordinates L_jk of the line a b (j < k ≤ D), exact and rounded.
    pub(super) pluecker: Vec<f64>,
    pub(super) sigma: Vec<Point<D>>,
    pub(super) sigma_box: Aabb<D>,
}

/// Number of Plücker coordinates of a line in homogeneous R^{D+1}: C(D + 1, 2).
pub(super) const fn pair_count(d: usize) -> usize {
    (d + 1) * d / 2
}

/// The Plücker coordinates L_jk = A_j B_k − A_k B_j (A = (a, 1), B = (b, 1)), j < k ≤ D,
/// and for each the magnitude |A_j B_k| + |A_k B_j| for error bounds.
pub(super) fn line_coordinates<const D: usize>(
    a: &[f64; D],
    b: &[f64; D],
    l: &mut [f64],
    mag: &mut [f64],
) {
    let h = |x: &[f64; D], j: usize| if j == D { 1.0 } else { x[j] };
    let mut idx = 0;
    for j in 0..=D {
        for k in (j + 1)..=D {
            let (x, y) = (h(a, j) * h(b, k), h(a, k) * h(b, j));
            l[idx] = x - y;
            mag[idx] = x.abs() + y.abs();
            idx += 1;
        }
    }
}

/// K_jk = (−1)^{j+k+1} det(rows without columns j, k), from the generalised Laplace expansion
/// of det[A, B, rows] along its first two rows, appended to `out`.
///
/// Each comes with a bound on its absolute error (floating-point minors, [`det_with_error`]):
/// `out` gains the values, then the bounds.
///
/// [`det_with_error`]: crate::predicates::det_with_error
fn pluecker_coefficients<const D: usize>(rows: &[f64], out: &mut Vec<f64>) {
    let n = D + 1;
    let r = rows.len() / n; // D − 1 rows
    let mut errs = [0.0; MAX_PAIRS];
    let mut storage = [0.0; (MAX_ROW - 2) * (MAX_ROW - 2)];
    let minor = &mut storage[..r * r];
    let mut idx = 0;
    for j in 0..n {
        for k in (j + 1)..n {
            for row in 0..r {
                let mut c = 0;
                for col in 0..n {
                    if col != j && col != k {
                        minor[row * r + c] = rows[row * n + col];
                        c += 1;
                    }
                }
            }
            let (v, e) = if r == 0 {
                (1.0, 0.0)
            } else {
                crate::predicates::det_with_error(minor, r)
            };
            out.push(if (j + k) % 2 == 0 { -v } else { v });
            errs[idx] = e;
            idx += 1;
        }
    }
    out.extend_from_slice(&errs[..idx]);
}

/// Room on the stack for the Plücker coordinates of a line, D ≤ 8: C(9, 2).
const MAX_PAIRS: usize = 36;

/// Room on the stack for one homogeneous row, D ≤ 8.
const MAX_ROW: usize = 9;

impl<const D: usize> ConeSimplex<D> {
    /// The signed crossing of the edge a b (`aa`, `bb` the same points as arrays, `qbox`
    /// their box) with this cone simplex: 0 or ±its weight, or an error if the edge comes
    /// within `touch` of the singularity simplex.
    pub(super) fn crossing(
        &self,
        a: &Point<D>,
        b: &Point<D>,
        aa: &[f64; D],
        bb: &[f64; D],
        qbox: &Aabb<D>,
        touch: f64,
    ) -> Result<i32, ChiError> {
        let c = self;
        // Distance to S itself when the edge comes near σ.
        if (0..D).all(|k| c.sigma_box.0[k] <= qbox.1[k] && qbox.0[k] <= c.sigma_box.1[k]) {
            let d = simplex_distance(&[*a, *b], &c.sigma);
            if d <= touch {
                return Err(ChiError::TouchesSingularity {
                    chain_simplex: 0,
                    component: c.component,
                    singularity_simplex: c.singularity_simplex,
                    distance: d,
                    tolerance: touch,
                });
            }
        }
        let side = |x: &[f64; D]| match c.plane.side_perturbed(x, 0) {
            0 => 1,
            s => s,
        };
        let sa = side(aa);
        if sa == side(bb) {
            return Ok(0);
        }
        // Does the line a b pass through the interior of the cone simplex? (−1)^i g_i are the
        // barycentric signs of the crossing point, g_i = det[A, B, T without row i]; each is
        // first evaluated as Σ L_jk K_jk with a proven error bound, exactly only if needed.
        let n = D + 1;
        let pc = pair_count(D);
        let mut l = [0.0f64; MAX_PAIRS];
        let mut lmag = [0.0f64; MAX_PAIRS];
        line_coordinates(aa, bb, &mut l[..pc], &mut lmag[..pc]);
        let mut signs = 0i8;
        let mut zero = false;
        for i in 0..D {
            let k = &c.pluecker[2 * i * pc..(2 * i + 1) * pc];
            let ke = &c.pluecker[(2 * i + 1) * pc..(2 * i + 2) * pc];
            let (mut g, mut mag, mut coef) = (0.0, 0.0, 0.0);
            for t in 0..pc {
                g += l[t] * k[t];
                mag += lmag[t] * k[t].abs();
                coef += lmag[t] * ke[t];
            }
            // Rounding of the form, plus the coefficients' own errors times |L| ≤ lmag (1 + 2u),
            // with a margin for the rounding of that accumulation.
            let u = f64::EPSILON * 0.5;
            let bound = (2 * pc + 10) as f64 * u * mag + coef * (1.0 + 4.0 * (pc + 2) as f64 * u);
            let mut g = if g.abs() > bound && mag.is_finite() && mag > 1e-290 {
                if g > 0.0 { 1 } else { -1 }
            } else {
                let mut storage = [0.0f64; 81];
                let m = &mut storage[..n * n];
                m[..D].copy_from_slice(aa);
                m[D] = 1.0;
                m[n..n + D].copy_from_slice(bb);
                m[n + D] = 1.0;
                let mut r = 2;
                for t in 0..D {
                    if t != i {
                        m[r * n..(r + 1) * n].copy_from_slice(&c.plane.rows()[t * n..(t + 1) * n]);
                        r += 1;
                    }
                }
                let mut e = det_sign(m, n);
                if e == 0 && i != 0 {
                    // The apex sits at row 2 whenever it is present.
                    e = perturbed_sign(m, n, 2);
                }
                e
            };
            if g == 0 {
                zero = true;
                continue;
            }
            if i % 2 == 1 {
                g = -g;
            }
            if signs == 0 {
                signs = g;
            } else if signs != g {
                return Ok(0);
            }
        }
        if zero {
            // The crossing point lies on the boundary of the cone simplex away from the
            // (perturbed) apex: on S itself.
            return Err(ChiError::TouchesSingularity {
                chain_simplex: 0,
                component: c.component,
                singularity_simplex: c.singularity_simplex,
                distance: 0.0,
                tolerance: touch,
            });
        }
        Ok(i32::from(sa) * c.weight)
    }
}

/// A fixed generic direction: irrational-looking, no zero coordinate, unit length.
fn generic_direction<const D: usize>(attempt: usize) -> Point<D> {
    let seeds = [0.577, 0.313, 0.727, 0.683, 0.367, 0.449, 0.311, 0.241];
    let v = Point::<D>::from_fn(|k, _| {
        let s = seeds[(k + attempt) % seeds.len()];
        (s * (k as f64 + 1.0) * (attempt as f64 * 0.731 + 1.0)).sin() + 0.1 * (k as f64 + 1.0)
    });
    v / v.norm()
}

pub(super) fn to_array<const D: usize>(p: &Point<D>) -> [f64; D] {
    std::array::from_fn(|k| p[k])
}

/// Φ contribution (in units of the whole sphere) of a cone simplex whose hyperplane holds x:
/// ±½ when x lies inside the simplex (the side given by the perturbation), 0 outside.
pub(super) fn on_plane_limit<const D: usize>(c: &ConeSimplex<D>, x: &Point<D>) -> f64 {
    // Barycentric coordinates of x in the simplex, in floating point (a rare, reporting-only
    // path: the integer key never depends on it).
    let finite: Vec<(Point<D>, bool)> = (0..D)
        .map(|r| {
            let row = &c.plane.rows()[r * (D + 1)..(r + 1) * (D + 1)];
            (Point::<D>::from_fn(|k, _| row[k]), row[D] != 0.0)
        })
        .collect();
    let base = finite
        .iter()
        .find(|(_, f)| *f)
        .map_or_else(Point::<D>::zeros, |(p, _)| *p);
    let cols: Vec<Point<D>> = finite
        .iter()
        .filter(|(p, f)| !*f || *p != base)
        .map(|(p, f)| if *f { p - base } else { *p })
        .collect();
    let m = nalgebra::DMatrix::from_fn(D, cols.len(), |i, j| cols[j][i]);
    let rhs = nalgebra::DVector::from_fn(D, |i, _| x[i] - base[i]);
    let Ok(sol) = m.clone().svd(true, true).solve(&rhs, 1e-14) else {
        return 0.0;
    };
    let finite_sum: f64 = finite
        .iter()
        .filter(|(p, f)| *f && *p != base)
        .zip(sol.iter())
        .map(|(_, v)| *v)
        .sum();
    let inside = sol.iter().all(|v| *v > 0.0) && finite_sum < 1.0;
    if !inside {
        return 0.0;
    }
    let s = c.plane.side_perturbed(&to_array(x), 0);
    0.5 * f64::from(if s == 0 { 1 } else { s })
}

pub(super) fn cone_box<const D: usize>(c: &ConeSimplex<D>) -> Aabb<D> {
    let mut lo = [f64::INFINITY; D];
    let mut hi = [f64::NEG_INFINITY; D];
    for r in 0..D {
        let row = &c.plane.rows()[r * (D + 1)..(r + 1) * (D + 1)];
        for k in 0..D {
            if row[D] == 0.0 {
                // A direction: the box extends to infinity where it points.
                if row[k] > 0.0 {
                    hi[k] = f64::INFINITY;
                } else if row[k] < 0.0 {
                    lo[k] = f64::NEG_INFINITY;
                }
            } else {
                lo[k] = lo[k].min(row[k]);
                hi[k] = hi[k].max(row[k]);
            }
        }
    }
    (lo, hi)
}

/// The cone (or D = 2 ray) over one component, with a non-degenerate apex.
///
/// Each cone simplex owns its hyperplane's rows, its Plücker coefficients and σ (three
/// allocations); everything else is on the stack. With 16 694 point
/// components (the random 512² map) the twenty-odd temporaries a simplex used to take were
/// most of the class keys' build.
pub(super) fn build_cone<const D: usize>(
    ci: usize,
    s: &Singularity<D>,
    given: Option<Point<D>>,
) -> Result<(Point<D>, Vec<ConeSimplex<D>>), ChiError> {
    let (mut lo, mut hi) = (
        Point::<D>::repeat(f64::INFINITY),
        Point::<D>::repeat(f64::NEG_INFINITY),
    );
    let (mut sum, mut count) = (Point::<D>::zeros(), 0usize);
    for v in s.vertices() {
        lo = lo.inf(v);
        hi = hi.sup(v);
        sum += v;
        count += 1;
    }
    let diam = (hi - lo).norm().max(f64::MIN_POSITIVE);
    let centroid = sum / count as f64;
    let attempts = if given.is_some() { 1 } else { 16 };
    let n = D + 1;
    for attempt in 0..attempts {
        let dir = generic_direction::<D>(attempt);
        // The apex's homogeneous row: a point (weight 1), or for D = 2 a direction (0).
        let (apex, weight) = if let Some(g) = given {
            (g, if D == 2 { 0.0 } else { 1.0 })
        } else if D == 2 {
            (dir, 0.0)
        } else {
            (centroid + dir * (diam * 1e-3 * (attempt as f64 + 1.0)), 1.0)
        };
        let mut apex_row = [0.0; MAX_ROW];
        apex_row[..D].copy_from_slice(apex.as_slice());
        apex_row[D] = weight;
        let mut out = Vec::with_capacity(s.simplices().len());
        let mut ok = true;
        for (si, sigma) in s.simplices().iter().enumerate() {
            let mut rows = Vec::with_capacity(D * n);
            rows.extend_from_slice(&apex_row[..n]);
            for v in sigma.vertices() {
                rows.extend_from_slice(v.as_slice());
                rows.push(1.0);
            }
            let plane = Hyperplane::<D>::new(rows);
            if plane.is_degenerate() {
                ok = false;
                break;
            }
            let (slo, shi) = bounding_box(sigma.vertices());
            let mut pluecker = Vec::with_capacity(2 * D * pair_count(D));
            let mut others = [0.0; MAX_ROW * (MAX_ROW - 2)];
            let rows = plane.rows();
            for i in 0..D {
                let mut len = 0;
                for t in (0..D).filter(|t| *t != i) {
                    others[len..len + n].copy_from_slice(&rows[t * n..(t + 1) * n]);
                    len += n;
                }
                pluecker_coefficients::<D>(&others[..len], &mut pluecker);
            }
            out.push(ConeSimplex {
                pluecker,
                component: ci,
                singularity_simplex: si,
                weight: if s.sign() < 0.0 { -1 } else { 1 },
                plane,
                sigma: sigma.vertices().to_vec(),
                sigma_box: (to_array(&slo), to_array(&shi)),
            });
        }
        if ok {
            return Ok((apex, out));
        }
    }
    Err(ChiError::Unsupported(if given.is_some() {
        format!("the given apex spans a degenerate cone simplex over singularity {ci}")
    } else {
        format!("could not place a non-degenerate cone apex for singularity {ci}")
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Plücker form Σ L_jk K_jk is the Laplace expansion of det[A, B, R]: compare it with
    /// the exact determinant on a spread of lines and rows (D = 3 and 4).
    #[test]
    fn pluecker_form_equals_the_determinant() {
        fn check<const D: usize>(seed: u64) {
            let mut x = seed;
            let mut next = || {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x % 20_000) as f64 / 1000.0 - 10.0
            };
            for _ in 0..200 {
                let a: [f64; D] = std::array::from_fn(|_| next());
                let b: [f64; D] = std::array::from_fn(|_| next());
                let rows: Vec<f64> = (0..D - 1)
                    .flat_map(|_| {
                        (0..D)
                            .map(|_| next())
                            .chain(std::iter::once(1.0))
                            .collect::<Vec<_>>()
                    })
                    .collect();
                let mut k = Vec::new();
                pluecker_coefficients::<D>(&rows, &mut k);
                let pc = pair_count(D);
                let (mut l, mut m) = (vec![0.0; pc], vec![0.0; pc]);
                line_coordinates(&a, &b, &mut l, &mut m);
                let g: f64 = l.iter().zip(&k).map(|(x, y)| x * y).sum();
                // The error bound the crossing test relies on.
                let u = f64::EPSILON * 0.5;
                let mag: f64 = m.iter().zip(&k).map(|(x, y)| x * y.abs()).sum();
                let coef: f64 = m.iter().zip(&k[pc..]).map(|(x, e)| x * e).sum();
                let bound =
                    (2 * pc + 10) as f64 * u * mag + coef * (1.0 + 4.0 * (pc + 2) as f64 * u);
                let n = D + 1;
                let mut full: Vec<f64> = a
                    .iter()
                    .copied()
                    .chain([1.0])
                    .chain(b.iter().copied())
                    .chain([1.0])
                    .collect();
                full.extend_from_slice(&rows);
                let exact = crate::predicates::exact_det_f64(&full, n);
                assert!(
                    (g - exact).abs() <= 1e-9 * exact.abs().max(1.0),
                    "{g} vs {exact}"
                );
                // exact is itself rounded (2u relative).
                assert!(
                    (g - exact).abs() <= bound + 2.0 * u * exact.abs(),
                    "|{g} − {exact}| > bound {bound}"
                );
            }
        }
        check::<3>(0x9e37_79b9_7f4a_7c15);
        check::<4>(0x2545_f491_4f6c_dd1d);
    }
}
