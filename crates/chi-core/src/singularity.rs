//! Singularity components: connected, oriented, boundaryless simplicial cycles in R^D.

use std::collections::HashMap;

use crate::error::ChiError;
use crate::simplex::{Point, Simplex};

/// One connected component S of the singularity manifold, as an oriented simplicial
/// (D − N)-cycle in R^D.
///
/// * D − N = 0: a signed point (a charge in D = 3, a puncture in D = 2);
/// * D − N = 1: a closed polyline (a current loop in D = 3);
/// * D − N = 2: an oriented triangle surface (a swept loop in space-time, a 2-torus in R^5);
/// * and in general any oriented k-simplices whose boundary cancels.
///
/// Construction validates finite coordinates, one simplex dimension, non-degenerate simplices,
/// connectedness (through shared vertices), and that the boundary cancels: every (k − 1)-face
/// appears with opposite orientations equally often. Vertices are shared by exact coordinate
/// equality.
///
/// ```
/// use chi_core::prelude::*;
/// let ring: Vec<Point<3>> = (0..32)
///     .map(|i| {
///         let t = f64::from(i) / 32.0 * std::f64::consts::TAU;
///         Point::<3>::new(t.cos(), t.sin(), 0.0)
///     })
///     .collect();
/// let s = Singularity::closed_polyline(&ring).unwrap();
/// assert_eq!(s.simplex_dim(), 1);
/// assert_eq!(s.simplices().len(), 32);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Singularity<const D: usize> {
    simplices: Vec<Simplex<D>>,
    sign: f64,
}

impl<const D: usize> Singularity<D> {
    /// A component from oriented simplices, validated.
    ///
    /// # Errors
    /// Any of [`ChiError::Empty`], [`ChiError::NonFinite`], [`ChiError::MixedDimension`],
    /// [`ChiError::BadSimplex`], [`ChiError::DegenerateSimplex`], [`ChiError::Disconnected`],
    /// [`ChiError::OpenBoundary`]. A 0-dimensional component must hold exactly one point.
    pub fn new(simplices: Vec<Simplex<D>>) -> Result<Self, ChiError> {
        Self::with_sign(simplices, 1.0)
    }

    /// A signed point singularity (D − N = 0), `sign` ±1.
    ///
    /// # Errors
    /// [`ChiError::NonFinite`] for a non-finite coordinate, [`ChiError::BadSimplex`] for a sign
    /// other than ±1.
    #[expect(clippy::float_cmp, reason = "the sign must be exactly +1 or -1")]
    pub fn point(p: Point<D>, sign: f64) -> Result<Self, ChiError> {
        if sign != 1.0 && sign != -1.0 {
            return Err(ChiError::BadSimplex {
                simplex: 0,
                reason: format!("a point singularity has sign +1 or -1, not {sign}"),
            });
        }
        Self::with_sign(vec![Simplex::new(vec![p])], sign)
    }

    /// A closed polyline p0 → p1 → … → p_{n−1} → p0. A repeated first point at the end is
    /// accepted and dropped.
    ///
    /// # Errors
    /// As [`Singularity::new`]; fewer than 3 distinct points is degenerate.
    pub fn closed_polyline(points: &[Point<D>]) -> Result<Self, ChiError> {
        let mut pts = points.to_vec();
        if pts.len() >= 2 && pts.first() == pts.last() {
            pts.pop();
        }
        if pts.len() < 3 {
            return Err(ChiError::DegenerateSimplex {
                simplex: 0,
                reason: format!(
                    "a closed polyline needs at least 3 distinct points, got {}",
                    pts.len()
                ),
            });
        }
        let n = pts.len();
        let simplices = (0..n)
            .map(|i| Simplex::new(vec![pts[i], pts[(i + 1) % n]]))
            .collect();
        Self::new(simplices)
    }

    fn with_sign(simplices: Vec<Simplex<D>>, sign: f64) -> Result<Self, ChiError> {
        if simplices.is_empty() {
            return Err(ChiError::Empty {
                what: "singularity",
            });
        }
        let k = simplices[0].dim();
        for (i, s) in simplices.iter().enumerate() {
            s.validate(i)?;
            if s.dim() != k {
                return Err(ChiError::MixedDimension {
                    simplex: i,
                    expected: k,
                    found: s.dim(),
                });
            }
        }
        if k >= D {
            return Err(ChiError::BadSimplex {
                simplex: 0,
                reason: format!(
                    "a singularity in R^{D} has simplex dimension at most {}, not {k}",
                    D - 1
                ),
            });
        }
        if k == 0 {
            if simplices.len() != 1 {
                return Err(ChiError::Disconnected { simplex: 1 });
            }
        } else {
            check_connected(&simplices)?;
            check_boundary(&simplices)?;
        }
        Ok(Self { simplices, sign })
    }

    /// The oriented simplices.
    #[must_use]
    pub fn simplices(&self) -> &[Simplex<D>] {
        &self.simplices
    }

    /// The simplex dimension k = D − N.
    #[must_use]
    pub fn simplex_dim(&self) -> usize {
        self.simplices[0].dim()
    }

    /// The orientation sign of a point singularity (always +1 for k ≥ 1, where orientation
    /// lives in the vertex order).
    #[must_use]
    pub fn sign(&self) -> f64 {
        self.sign
    }

    /// The same component with opposite orientation.
    #[must_use]
    pub fn reversed(&self) -> Self {
        if self.simplex_dim() == 0 {
            return Self {
                simplices: self.simplices.clone(),
                sign: -self.sign,
            };
        }
        Self {
            simplices: self.simplices.iter().map(Simplex::reversed).collect(),
            sign: self.sign,
        }
    }

    /// All vertices (with repetition).
    pub fn vertices(&self) -> impl Iterator<Item = &Point<D>> {
        self.simplices.iter().flat_map(|s| s.vertices().iter())
    }
}

/// Exact identity of a vertex: its coordinate bits, with −0 folded onto +0.
pub(crate) fn vertex_key<const D: usize>(p: &Point<D>) -> [u64; D] {
    let mut k = [0u64; D];
    for (slot, x) in k.iter_mut().zip(p.iter()) {
        *slot = if *x == 0.0 { 0 } else { x.to_bits() };
    }
    k
}

fn vertex_ids<const D: usize>(simplices: &[Simplex<D>]) -> Vec<Vec<usize>> {
    let mut ids: HashMap<[u64; D], usize> = HashMap::new();
    simplices
        .iter()
        .map(|s| {
            s.vertices()
                .iter()
                .map(|v| {
                    let n = ids.len();
                    *ids.entry(vertex_key(v)).or_insert(n)
                })
                .collect()
        })
        .collect()
}

/// Union-find root with path halving.
fn find(p: &mut [usize], mut x: usize) -> usize {
    while p[x] != x {
        p[x] = p[p[x]];
        x = p[x];
    }
    x
}

fn check_connected<const D: usize>(simplices: &[Simplex<D>]) -> Result<(), ChiError> {
    let ids = vertex_ids(simplices);
    let n = ids.iter().flatten().max().map_or(0, |m| m + 1);
    let mut parent: Vec<usize> = (0..n).collect();
    for s in &ids {
        for w in s.windows(2) {
            let (a, b) = (find(&mut parent, w[0]), find(&mut parent, w[1]));
            parent[a] = b;
        }
    }
    let root = find(&mut parent, ids[0][0]);
    for (i, s) in ids.iter().enumerate() {
        if find(&mut parent, s[0]) != root {
            return Err(ChiError::Disconnected { simplex: i });
        }
    }
    Ok(())
}

/// Sign of the permutation that sorts `v` (v has distinct entries).
fn sort_with_parity(v: &mut [usize]) -> i64 {
    let mut sign = 1;
    for i in 0..v.len() {
        for j in 0..v.len() - 1 - i {
            if v[j] > v[j + 1] {
                v.swap(j, j + 1);
                sign = -sign;
            }
        }
    }
    sign
}

/// Net orientation, first simplex holding the face, the vertex it drops, occurrences.
type FaceTally = (i64, usize, usize, usize);

/// The first face (in simplex order) whose signed count in the boundary of `simplices` is not
/// zero: (the face as vertex coordinates, its net count, the first simplex holding it). None
/// when the boundary cancels, i.e. the simplices form a cycle.
pub(crate) fn open_face<const D: usize>(simplices: &[Simplex<D>]) -> Option<(String, i64, usize)> {
    let ids = vertex_ids(simplices);
    // face (sorted vertex ids) -> (net orientation, first simplex, dropped vertex, count)
    let mut faces: HashMap<Vec<usize>, FaceTally> = HashMap::new();
    for (si, s) in ids.iter().enumerate() {
        for drop in 0..s.len() {
            let mut face: Vec<usize> = s
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != drop)
                .map(|(_, v)| *v)
                .collect();
            let parity = sort_with_parity(&mut face);
            let sign = if drop % 2 == 0 { parity } else { -parity };
            let e = faces.entry(face).or_insert((0, si, drop, 0));
            e.0 += sign;
            e.3 += 1;
        }
    }
    let mut bad: Vec<(&Vec<usize>, &FaceTally)> = faces.iter().filter(|(_, v)| v.0 != 0).collect();
    bad.sort_by_key(|(_, v)| (v.1, v.2));
    let &(_, &(net, si, drop, _)) = bad.first()?;
    let verts: Vec<String> = simplices[si]
        .vertices()
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != drop)
        .map(|(_, v)| format_point(v))
        .collect();
    Some((format!("[{}]", verts.join(", ")), net, si))
}

fn check_boundary<const D: usize>(simplices: &[Simplex<D>]) -> Result<(), ChiError> {
    match open_face(simplices) {
        Some((face, net, simplex)) => Err(ChiError::OpenBoundary { face, net, simplex }),
        None => Ok(()),
    }
}

/// A point as `(x, y, …)` for messages.
pub(crate) fn format_point<const D: usize>(p: &Point<D>) -> String {
    let parts: Vec<String> = p.iter().map(|x| format!("{x}")).collect();
    format!("({})", parts.join(", "))
}

impl<const D: usize> Singularity<D> {
    /// A polyline singularity; `closed = false` is rejected, since an open curve has a boundary
    /// and χ would depend on more than the class of the chain.
    ///
    /// # Errors
    /// [`ChiError::OpenPolyline`] when `closed` is false, else as [`Singularity::closed_polyline`].
    pub fn polyline(points: &[Point<D>], closed: bool) -> Result<Self, ChiError> {
        if !closed && (points.len() < 2 || points.first() != points.last()) {
            let first = points.first().map_or_else(|| "()".into(), format_point);
            let last = points.last().map_or_else(|| "()".into(), format_point);
            return Err(ChiError::OpenPolyline { first, last });
        }
        Self::closed_polyline(points)
    }
}
