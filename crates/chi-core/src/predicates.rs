//! Exact signs of determinants of small f64 matrices, for orientation tests.
//!
//! Every f64 is a dyadic rational, so a determinant of f64 entries has an exact sign. It is
//! found first in floating point with a rigorous error bound (Laplace expansion; the error is
//! at most 2 n² u · perm(|A|), u = 2⁻⁵³, perm the permanent of the absolute values); only when
//! the value is within that bound of zero is it recomputed exactly by fraction-free Gaussian
//! elimination (Bareiss) on big integers. The answer is therefore always the sign of the exact
//! determinant of the given f64 numbers.

use num_bigint::BigInt;
use num_traits::{Signed, ToPrimitive, Zero};

const U: f64 = f64::EPSILON / 2.0;

/// Room for the D × D minors of [`Hyperplane`] on the stack (D ≤ 8).
const MINOR_CAPACITY: usize = 64;

/// Value and permanent of the determinant of the `n × n` row-major matrix `a` restricted to
/// rows `row..n` and the columns in `cols` (a bit mask), by Laplace expansion along the row.
fn laplace(a: &[f64], n: usize, row: usize, cols: u32) -> (f64, f64) {
    if row == n - 1 {
        let c = cols.trailing_zeros() as usize;
        let v = a[row * n + c];
        return (v, v.abs());
    }
    let (mut det, mut perm) = (0.0, 0.0);
    let mut sign = 1.0;
    let mut rest = cols;
    while rest != 0 {
        let c = rest.trailing_zeros() as usize;
        rest &= rest - 1;
        let x = a[row * n + c];
        if x != 0.0 {
            let (d, p) = laplace(a, n, row + 1, cols & !(1 << c));
            det += sign * x * d;
            perm += x.abs() * p;
        }
        sign = -sign;
    }
    (det, perm)
}

/// Splits a finite f64 into (mantissa, exponent) with x = m · 2^e exactly.
fn decompose(x: f64) -> (i64, i32) {
    if x == 0.0 {
        return (0, 0);
    }
    let bits = x.to_bits();
    let sign = if bits >> 63 == 0 { 1 } else { -1 };
    let exp = i32::try_from((bits >> 52) & 0x7ff).unwrap_or(0);
    let frac = i64::try_from(bits & 0x000f_ffff_ffff_ffff).unwrap_or(0);
    let (m, e) = if exp == 0 {
        (frac, -1074)
    } else {
        (frac | (1 << 52), exp - 1075)
    };
    (sign * m, e)
}

/// The exact determinant of `a` (row-major, n × n) as (integer D, exponent E) with
/// det = D · 2^E. Rows are scaled to integers by their smallest exponent, then Bareiss.
fn exact_det(a: &[f64], n: usize) -> (BigInt, i64) {
    let mut m: Vec<BigInt> = Vec::with_capacity(n * n);
    let mut exp_total: i64 = 0;
    for r in 0..n {
        let parts: Vec<(i64, i32)> = (0..n).map(|c| decompose(a[r * n + c])).collect();
        let emin = parts
            .iter()
            .filter(|(mm, _)| *mm != 0)
            .map(|(_, e)| *e)
            .min()
            .unwrap_or(0);
        exp_total += i64::from(emin);
        for (mm, e) in parts {
            let v = BigInt::from(mm);
            m.push(if mm == 0 {
                v
            } else {
                v << usize::try_from(e - emin).unwrap_or(0)
            });
        }
    }
    let mut sign = 1;
    let mut prev = BigInt::from(1);
    for k in 0..n.saturating_sub(1) {
        if m[k * n + k].is_zero() {
            let Some(piv) = (k + 1..n).find(|&i| !m[i * n + k].is_zero()) else {
                return (BigInt::zero(), 0);
            };
            for c in 0..n {
                m.swap(k * n + c, piv * n + c);
            }
            sign = -sign;
        }
        for i in (k + 1)..n {
            for j in (k + 1)..n {
                let v = (&m[i * n + j] * &m[k * n + k] - &m[i * n + k] * &m[k * n + j]) / &prev;
                m[i * n + j] = v;
            }
        }
        prev.clone_from(&m[k * n + k]);
    }
    let d = &m[n * n - 1] * sign;
    (d, exp_total)
}

/// Sign (−1, 0, +1) of the exact determinant of the row-major `n × n` matrix `a` of finite
/// f64 numbers (n ≤ 8).
///
/// ```
/// use chi_core::details::det_sign;
/// assert_eq!(det_sign(&[1.0, 2.0, 3.0, 4.0], 2), -1);
/// // fl(0.2) = 2·fl(0.1) and fl(0.6) = 2·fl(0.3) exactly, so this is exactly singular.
/// assert_eq!(det_sign(&[0.1, 0.3, 0.2, 0.6], 2), 0);
/// ```
#[must_use]
pub fn det_sign(a: &[f64], n: usize) -> i8 {
    debug_assert_eq!(a.len(), n * n);
    let (det, perm) = laplace(a, n, 0, (1u32 << n) - 1);
    let bound = 2.0 * (n * n) as f64 * U * perm;
    // Below ~1e-290 the bound itself loses meaning to underflow: go exact.
    if det.abs() > bound && perm > 1e-290 && perm.is_finite() {
        return if det > 0.0 { 1 } else { -1 };
    }
    exact_sign(a, n)
}

/// Sign of the exact determinant, always by big-integer arithmetic.
#[must_use]
pub fn exact_sign(a: &[f64], n: usize) -> i8 {
    let (d, _) = exact_det(a, n);
    if d.is_zero() {
        0
    } else if d.is_positive() {
        1
    } else {
        -1
    }
}

/// The determinant in floating point with a bound on its absolute error: (value, bound),
/// |value − det| ≤ bound. The bound is twice the one [`det_sign`] certifies signs with
/// (2n²u × the permanent), for margin.
#[must_use]
pub fn det_with_error(a: &[f64], n: usize) -> (f64, f64) {
    debug_assert_eq!(a.len(), n * n);
    if n == 0 {
        return (1.0, 0.0);
    }
    // A zero row or column makes it exactly 0; without this shortcut such minors (every
    // cone simplex of a D = 2 ray has them) went to the big integers, since their bound
    // underflows.
    let zero_row = (0..n).any(|r| a[r * n..(r + 1) * n].iter().all(|x| *x == 0.0));
    if zero_row || (0..n).any(|c| (0..n).all(|r| a[r * n + c] == 0.0)) {
        return (0.0, 0.0);
    }
    let (det, perm) = laplace(a, n, 0, (1u32 << n) - 1);
    let bound = 4.0 * (n * n) as f64 * U * perm;
    if perm.is_finite() && perm > 1e-290 {
        (det, bound)
    } else {
        // Out of the range where the bound means anything: round the exact value.
        (exact_det_f64(a, n), 2.0 * U * exact_det_f64(a, n).abs())
    }
}

/// The exact determinant rounded to f64 with relative error at most 2u (0 when exactly 0;
/// ±∞ or 0 if the magnitude is outside the f64 range).
#[must_use]
pub fn exact_det_f64(a: &[f64], n: usize) -> f64 {
    let (d, e) = exact_det(a, n);
    if d.is_zero() {
        return 0.0;
    }
    let bits = d.bits();
    let shift = bits.saturating_sub(64);
    let top: BigInt = &d >> usize::try_from(shift).unwrap_or(0);
    let mant = top.to_f64().unwrap_or(0.0);
    let mut scale = e + i64::try_from(shift).unwrap_or(0);
    let mut v = mant;
    // Scale by 2^scale in steps that cannot overflow the exponent of powi.
    while scale > 0 {
        let s = scale.min(1000);
        v *= 2f64.powi(i32::try_from(s).unwrap_or(0));
        scale -= s;
    }
    while scale < 0 {
        let s = (-scale).min(1000);
        v /= 2f64.powi(i32::try_from(s).unwrap_or(0));
        scale += s;
    }
    v
}

/// An oriented hyperplane through D points of R^D (or points at infinity): the linear form
/// `orient(x) = det[[t_0, w_0]; …; [t_{D−1}, w_{D−1}]; [x, 1]] = n·x + c`, where a finite
/// point has homogeneous weight w = 1 and a direction (a point at infinity) w = 0.
///
/// `n` and `c` are the cofactors in floating point, each with a bound on its absolute error
/// ([`det_with_error`]), so [`Hyperplane::side`] can certify most signs with D + 1
/// multiplications and falls back to the exact determinant only within its proven error
/// bound of zero. (Building a hyperplane costs no big-integer arithmetic.)
#[derive(Debug, Clone)]
pub struct Hyperplane<const D: usize> {
    /// Homogeneous rows of the defining points, D × (D + 1), row-major.
    rows: Vec<f64>,
    n: [f64; D],
    c: f64,
    /// Absolute error bounds of `n` and `c`.
    en: [f64; D],
    ec: f64,
}

impl<const D: usize> Hyperplane<D> {
    /// The hyperplane through D homogeneous rows (each of length D + 1), given row-major in
    /// one vector (kept: [`Hyperplane::rows`]).
    ///
    /// # Panics
    /// If `flat` does not hold D × (D + 1) numbers, or D > 8.
    #[must_use]
    pub fn new(flat: Vec<f64>) -> Self {
        assert_eq!(
            flat.len(),
            D * (D + 1),
            "a hyperplane takes D rows of D + 1"
        );
        let mut n = [0.0; D];
        let mut c = 0.0;
        let mut en = [0.0; D];
        let mut ec = 0.0;
        // Cofactor of column k in the last row: (−1)^{D+k} · minor(D, k).
        let mut storage = [0.0; MINOR_CAPACITY];
        let minor = &mut storage[..D * D];
        for k in 0..=D {
            for r in 0..D {
                let mut cc = 0;
                for col in 0..=D {
                    if col != k {
                        minor[r * D + cc] = flat[r * (D + 1) + col];
                        cc += 1;
                    }
                }
            }
            let (v, e) = det_with_error(minor, D);
            let v = if (D + k).is_multiple_of(2) { v } else { -v };
            if k < D {
                (n[k], en[k]) = (v, e);
            } else {
                (c, ec) = (v, e);
            }
        }
        Self {
            rows: flat,
            n,
            c,
            en,
            ec,
        }
    }

    /// The homogeneous rows it was built from, D × (D + 1), row-major.
    #[must_use]
    pub fn rows(&self) -> &[f64] {
        &self.rows
    }

    /// True when all cofactors vanish exactly: the defining points do not span a hyperplane.
    #[must_use]
    pub fn is_degenerate(&self) -> bool {
        // One cofactor certified non-zero settles it; otherwise ask the exact arithmetic.
        if self.c.abs() > self.ec || self.n.iter().zip(&self.en).any(|(v, e)| v.abs() > *e) {
            return false;
        }
        let mut storage = [0.0; MINOR_CAPACITY];
        let minor = &mut storage[..D * D];
        (0..=D).all(|k| {
            for r in 0..D {
                let mut cc = 0;
                for col in 0..=D {
                    if col != k {
                        minor[r * D + cc] = self.rows[r * (D + 1) + col];
                        cc += 1;
                    }
                }
            }
            exact_sign(minor, D) == 0
        })
    }

    /// The exact sign of `orient(x)`.
    #[must_use]
    pub fn side(&self, x: &[f64; D]) -> i8 {
        let mut f = self.c;
        let mut mag = self.c.abs();
        // The coefficients' own errors, propagated: Σ e_k |x_k| + e_c.
        let mut coef = self.ec;
        for ((nk, ek), xk) in self.n.iter().zip(&self.en).zip(x) {
            f += nk * xk;
            mag += (nk * xk).abs();
            coef += ek * xk.abs();
        }
        // Rounding of the sum (as for coefficients exact to 2u) plus the coefficients' errors,
        // the latter with a margin for the rounding of their own accumulation.
        let bound = (2 * D + 8) as f64 * U * mag + coef * (1.0 + 4.0 * (D + 2) as f64 * U);
        if f.abs() > bound && mag.is_finite() && mag > 1e-290 {
            return if f > 0.0 { 1 } else { -1 };
        }
        let mut m = self.rows.clone();
        m.extend_from_slice(x);
        m.push(1.0);
        det_sign(&m, D + 1)
    }

    /// The exact sign of `orient(x)` with row `perturbed` moved by Σ_k ε^k e_k for an
    /// infinitesimal ε > 0 (Simulation of Simplicity restricted to one point): the first
    /// non-zero of the unperturbed sign and the signs with that row replaced by (e_k, 0).
    /// Returns 0 only when the perturbation cannot help (the other D rows are dependent).
    #[must_use]
    pub fn side_perturbed(&self, x: &[f64; D], perturbed: usize) -> i8 {
        let s = self.side(x);
        if s != 0 {
            return s;
        }
        let mut m = self.rows.clone();
        m.extend_from_slice(x);
        m.push(1.0);
        perturbed_sign(&mut m, D + 1, perturbed)
    }
}

/// Sign of the determinant of `m` (n × n, row-major) once row `row` is replaced by
/// `row + Σ_k ε^k (e_k, 0)`, assuming the unperturbed determinant is zero.
pub(crate) fn perturbed_sign(m: &mut [f64], n: usize, row: usize) -> i8 {
    for k in 0..n - 1 {
        for c in 0..n {
            m[row * n + c] = if c == k { 1.0 } else { 0.0 };
        }
        let s = det_sign(m, n);
        if s != 0 {
            return s;
        }
    }
    0
}

/// Sign of the determinant of the homogeneous point rows `m` ((D + 1) × (D + 1), row-major,
/// n = D + 1, the last column the weights) under Simulation of Simplicity: point `ids[r]`'s
/// coordinate k moves by ε^(2^(ids\[r\]·D + k)) for an infinitesimal ε > 0 (weights stay). The
/// perturbed determinant is Σ_S Π ε · det(m with row r replaced by e_k for (r, k) ∈ S) over
/// sets S of distinct rows and columns; its sign is that of the first non-zero coefficient in
/// increasing order of the exponent, which is binary counting over the positions sorted by
/// priority. Rows with distinct ids never give an identically zero polynomial (perturbed
/// points are affinely independent), so this is never 0; `None` only if `budget` subsets
/// were tried without a non-zero term (a pathological input, reported by the caller).
pub(crate) fn sos_sign(m: &[f64], n: usize, ids: &[usize], budget: u64) -> Option<i8> {
    let s = det_sign(m, n);
    if s != 0 {
        return Some(s);
    }
    let d = n - 1;
    // Positions (row, column) by priority: lower id·D + k is a larger perturbation.
    let mut pos: Vec<(usize, usize)> = (0..n).flat_map(|r| (0..d).map(move |k| (r, k))).collect();
    pos.sort_unstable_by_key(|&(r, k)| ids[r] * d + k);
    let bits = pos.len().min(63);
    let mut work = m.to_vec();
    for mask in 1..(1u64 << bits).min(budget.saturating_add(1)) {
        let (mut rows, mut cols) = (0u64, 0u64);
        let mut ok = true;
        let mut rest = mask;
        while rest != 0 {
            let (r, k) = pos[rest.trailing_zeros() as usize];
            rest &= rest - 1;
            if rows >> r & 1 == 1 || cols >> k & 1 == 1 {
                ok = false;
                break;
            }
            rows |= 1 << r;
            cols |= 1 << k;
        }
        if !ok {
            continue;
        }
        work.copy_from_slice(m);
        let mut rest = mask;
        while rest != 0 {
            let (r, k) = pos[rest.trailing_zeros() as usize];
            rest &= rest - 1;
            for c in 0..n {
                work[r * n + c] = if c == k { 1.0 } else { 0.0 };
            }
        }
        let s = det_sign(&work, n);
        if s != 0 {
            return Some(s);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rng(seed: u64) -> impl FnMut() -> f64 {
        let mut x = seed;
        move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x % 2_000_001) as f64 / 1_000_000.0 - 1.0
        }
    }

    /// `Hyperplane::side` (filtered, with floating-point cofactors) against the exact sign
    /// of the full determinant, on random, nearly coplanar and exactly coplanar points at
    /// scales 1e-9 … 1e9, in D = 3 and 4.
    #[test]
    fn hyperplane_side_matches_exact_sign() {
        fn check<const D: usize>(seed: u64) {
            let mut next = rng(seed);
            let mut zeros = 0;
            for case in 0..3000 {
                let scale = [1e-9, 1.0, 1e9][case % 3];
                let rows: Vec<Vec<f64>> = (0..D)
                    .map(|_| {
                        (0..D)
                            .map(|_| next() * scale)
                            .chain(std::iter::once(1.0))
                            .collect()
                    })
                    .collect();
                let plane = Hyperplane::<D>::new(rows.concat());
                assert!(!plane.is_degenerate());
                // x: random, or an affine combination of the rows (on the plane up to
                // rounding, often exactly), or nudged off it by one ulp.
                let w: Vec<f64> = (0..D).map(|_| next()).collect();
                let sum: f64 = w.iter().sum();
                let mut x: [f64; D] =
                    std::array::from_fn(|k| (0..D).map(|r| rows[r][k] * w[r]).sum::<f64>() / sum);
                match case % 4 {
                    0 => x = std::array::from_fn(|_| next() * scale),
                    1 => x[0] = x[0].next_up(),
                    2 => x = std::array::from_fn(|k| rows[0][k]),
                    _ => {}
                }
                let mut full: Vec<f64> = rows.iter().flatten().copied().collect();
                full.extend_from_slice(&x);
                full.push(1.0);
                let exact = exact_sign(&full, D + 1);
                assert_eq!(plane.side(&x), exact, "case {case}");
                zeros += usize::from(exact == 0);
            }
            assert!(zeros > 500, "exactly coplanar cases exercised: {zeros}");
        }
        check::<3>(0x9e37_79b9_7f4a_7c15);
        check::<4>(0xd1b5_4a32_d192_ed03);
    }

    /// Degenerate defining points (a repeated point) are recognised exactly.
    #[test]
    fn degenerate_hyperplane_is_recognised() {
        let p = vec![0.1, 0.7, 0.3, 1.0];
        let q = vec![0.9, 0.2, 0.4, 1.0];
        assert!(Hyperplane::<3>::new([p.clone(), p.clone(), q.clone()].concat()).is_degenerate());
        // Three collinear points with exactly representable coordinates.
        let a = vec![1.0, 2.0, 3.0, 1.0];
        let b = vec![2.0, 4.0, 6.0, 1.0];
        let c = vec![3.0, 6.0, 9.0, 1.0];
        assert!(Hyperplane::<3>::new([a, b, c].concat()).is_degenerate());
        assert!(!Hyperplane::<3>::new([p, q, vec![0.0, 0.0, 1.0, 1.0]].concat()).is_degenerate());
    }

    /// The zero-row and zero-column shortcut of `det_with_error` agrees with the exact
    /// determinant.
    #[test]
    fn zero_rows_and_columns_give_an_exact_zero() {
        let row = [0.3, -1.5, 2.0, 0.0, 0.0, 0.0, 7.0, 1.0, 4.0];
        let col = [0.0, 1.0, 2.0, 0.0, 3.0, 4.0, 0.0, 5.0, 6.0];
        for a in [row, col] {
            assert_eq!(det_with_error(&a, 3), (0.0, 0.0));
            assert_eq!(exact_sign(&a, 3), 0);
        }
    }
}
