//! Oriented simplices in R^D: the building block of singularities and chains.

use nalgebra::{DMatrix, SVector};

use crate::error::ChiError;

/// A point (or vector) of R^D.
pub type Point<const D: usize> = SVector<f64, D>;

/// An oriented k-simplex in R^D: k + 1 vertices whose order gives the orientation.
///
/// Exchanging two vertices reverses the orientation. The dimension k is a run-time quantity
/// (0 ≤ k ≤ D) so that one type serves points, segments, triangles and higher simplices.
#[derive(Debug, Clone, PartialEq)]
pub struct Simplex<const D: usize> {
    vertices: Vec<Point<D>>,
}

impl<const D: usize> Simplex<D> {
    /// A simplex from its ordered vertices (no validation; see [`Simplex::validate`]).
    #[must_use]
    pub fn new(vertices: Vec<Point<D>>) -> Self {
        Self { vertices }
    }

    /// The ordered vertices.
    #[must_use]
    pub fn vertices(&self) -> &[Point<D>] {
        &self.vertices
    }

    /// The simplex dimension k (number of vertices − 1).
    #[must_use]
    pub fn dim(&self) -> usize {
        self.vertices.len().saturating_sub(1)
    }

    /// The same simplex with opposite orientation.
    #[must_use]
    pub fn reversed(&self) -> Self {
        let mut v = self.vertices.clone();
        if v.len() >= 2 {
            v.swap(0, 1);
        }
        Self { vertices: v }
    }

    /// The centroid.
    #[must_use]
    pub fn centroid(&self) -> Point<D> {
        let mut c = Point::<D>::zeros();
        for v in &self.vertices {
            c += v;
        }
        c / self.vertices.len().max(1) as f64
    }

    /// The radius of the smallest ball centred at the centroid that holds the simplex.
    #[must_use]
    pub fn radius(&self) -> f64 {
        let c = self.centroid();
        self.vertices
            .iter()
            .map(|v| (v - c).norm())
            .fold(0.0, f64::max)
    }

    /// Checks finiteness, the vertex count and non-degeneracy; `index` names the simplex in
    /// errors.
    ///
    /// Degenerate means: an edge of length zero, or a k-volume below `1e-12` of the product
    /// of its edge lengths from vertex 0 (the sine-like measure of how flat it is).
    ///
    /// # Errors
    /// [`ChiError::NonFinite`], [`ChiError::BadSimplex`] or [`ChiError::DegenerateSimplex`].
    pub fn validate(&self, index: usize) -> Result<(), ChiError> {
        if self.vertices.is_empty() {
            return Err(ChiError::BadSimplex {
                simplex: index,
                reason: "it has no vertices".into(),
            });
        }
        if self.vertices.len() > D + 1 {
            return Err(ChiError::BadSimplex {
                simplex: index,
                reason: format!(
                    "{} vertices is more than a simplex in R^{D} can have ({})",
                    self.vertices.len(),
                    D + 1
                ),
            });
        }
        for (vi, v) in self.vertices.iter().enumerate() {
            if v.iter().any(|x| !x.is_finite()) {
                return Err(ChiError::NonFinite {
                    simplex: index,
                    vertex: vi,
                });
            }
            // Squared lengths of such coordinates overflow, and χ with them (a fuzzed 1e300
            // singularity gave NaN through the C ABI once flatness stopped refusing it).
            if v.iter().any(|x| x.abs() > MAX_COORDINATE) {
                return Err(ChiError::BadSimplex {
                    simplex: index,
                    reason: format!(
                        "vertex {vi} has a coordinate beyond ±{MAX_COORDINATE:e}, where squared lengths overflow"
                    ),
                });
            }
        }
        let k = self.dim();
        if k == 0 {
            return Ok(());
        }
        for i in 0..=k {
            for j in (i + 1)..=k {
                if self.vertices[i] == self.vertices[j] {
                    return Err(ChiError::DegenerateSimplex {
                        simplex: index,
                        reason: format!("vertices {i} and {j} coincide"),
                    });
                }
            }
        }
        let ratio = self.flatness();
        if ratio < 1e-12 {
            return Err(ChiError::DegenerateSimplex {
                simplex: index,
                reason: format!("its {k}-volume is {ratio:e} of the product of its edge lengths"),
            });
        }
        Ok(())
    }

    /// sqrt(Gram determinant of the edge vectors from vertex 0) / product of their lengths:
    /// 1 for an orthogonal corner, 0 for a flat simplex.
    fn flatness(&self) -> f64 {
        let k = self.dim();
        let edges: Vec<Point<D>> = (1..=k)
            .map(|i| self.vertices[i] - self.vertices[0])
            .collect();
        // Scale by the largest coordinate before normalising: the norm of an edge as short as
        // 1e-300 underflows to zero (its squares do), which made it look degenerate.
        let unit: Vec<Point<D>> = edges
            .iter()
            .map(|e| {
                let s = e / e.amax();
                s / s.norm()
            })
            .collect();
        let gram = DMatrix::from_fn(k, k, |i, j| unit[i].dot(&unit[j]));
        let det = gram.determinant().max(0.0);
        det.sqrt()
    }
}

/// The axis-aligned bounding box of a set of points: (lower, upper).
#[must_use]
pub fn bounding_box<const D: usize>(points: &[Point<D>]) -> (Point<D>, Point<D>) {
    let mut lo = Point::<D>::repeat(f64::INFINITY);
    let mut hi = Point::<D>::repeat(f64::NEG_INFINITY);
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (lo, hi)
}

/// Floating-point determinant of the matrix whose columns are `cols` (D of them), by Gaussian
/// elimination with partial pivoting on the stack.
#[must_use]
pub fn det_columns<const D: usize>(cols: &[Point<D>]) -> f64 {
    let mut a = [[0.0f64; D]; D];
    for (j, c) in cols.iter().enumerate().take(D) {
        for i in 0..D {
            a[i][j] = c[i];
        }
    }
    let mut det = 1.0;
    for k in 0..D {
        let p = (k..D)
            .max_by(|&x, &y| a[x][k].abs().total_cmp(&a[y][k].abs()))
            .unwrap_or(k);
        if a[p][k] == 0.0 {
            return 0.0;
        }
        if p != k {
            a.swap(p, k);
            det = -det;
        }
        det *= a[k][k];
        let pivot = a[k];
        for row in a.iter_mut().skip(k + 1) {
            let f = row[k] / pivot[k];
            for (x, p) in row.iter_mut().zip(pivot.iter()).skip(k) {
                *x -= f * p;
            }
        }
    }
    det
}

/// The largest coordinate magnitude a simplex may have: the squares of larger ones (and
/// their products in determinants) overflow f64.
pub const MAX_COORDINATE: f64 = 1e150;

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression: a path segment one time step of 1e-300 long (a fuzzed space-time scene) was
    /// called degenerate: its squared length underflowed to zero in the flatness measure. Size
    /// does not make a simplex flat; shape does.
    #[test]
    fn tiny_simplices_are_not_called_degenerate() {
        // Beyond MAX_COORDINATE squares overflow: refused by name, not measured.
        let huge = Simplex::new(vec![Point::<3>::zeros(), Point::<3>::new(1e300, 0.0, 0.0)]);
        assert!(matches!(huge.validate(0), Err(ChiError::BadSimplex { .. })));
        for s in [1e-300, 1e-200, 1e-160, 1.0, 1e100, 1e149] {
            let seg = Simplex::new(vec![
                Point::<3>::new(4.0, 4.0, 0.0),
                Point::<3>::new(4.0, 4.0, s),
            ]);
            assert!(seg.validate(0).is_ok(), "segment of length {s}");
            let tri = Simplex::new(vec![
                Point::<3>::zeros(),
                Point::<3>::new(s, 0.0, 0.0),
                Point::<3>::new(0.0, s, 0.0),
            ]);
            assert!(tri.validate(0).is_ok(), "right triangle of legs {s}");
            // Flat at any size: the third vertex on the line through the first two.
            let flat = Simplex::new(vec![
                Point::<3>::zeros(),
                Point::<3>::new(s, 0.0, 0.0),
                Point::<3>::new(2.0 * s, 0.0, 0.0),
            ]);
            assert!(
                matches!(flat.validate(0), Err(ChiError::DegenerateSimplex { .. })),
                "collinear triangle of size {s}"
            );
        }
    }
}
