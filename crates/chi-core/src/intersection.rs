//! χ of a closed candidate as an exact integer, in any D and N: an intersection number.
//!
//! For a closed (N − 1)-cycle ω and a component S (a (D − N)-cycle), χ_S(ω) is the linking
//! number of ω and S, which is the intersection number of ω with any (D − N + 1)-chain C whose
//! boundary is S. Here C is the cone over S from an apex a: for each simplex σ of S the
//! simplex κ = [a, σ]; the faces through the apex cancel between neighbours (S is a cycle),
//! so ∂C = S. The apex is S's centroid, or for a point singularity (D − N = 0, where a finite
//! apex would be a second boundary point) the point at infinity in the direction e₀, whose
//! cone is the ray { s + t e₀ : t ≥ 0 }; homogeneous coordinates (weight 0 for a direction)
//! treat both alike.
//!
//! An (N − 1)-simplex τ of ω and a (D − N + 1)-simplex κ meet, in general position, in at most
//! one point. With the homogeneous rows of M = [T_0 … T_p, K_0 … K_q] ((D + 2) × (D + 1);
//! p + q = D) the cofactors c_m = (−1)^m det(M without row m) satisfy Σ c_m M_m = 0, so the
//! meeting point has barycentric coordinates ∝ c_0 … c_p in τ and ∝ −c_{p+1} … −c_{D+1} in
//! κ: τ and κ cross iff the first p + 1 cofactors share a sign s and the others all have −s,
//! and the crossing counts s (times one orientation convention per D and N, fixed so that the
//! result is the χ of [`crate::invariant`]).
//!
//! Every sign is exact: cofactors are expanded in the precomputed minors of τ and κ
//! (generalised Laplace expansion along τ's rows) with a rigorous floating-point error bound,
//! and recomputed exactly ([`crate::predicates::det_sign`]) when the bound does not settle
//! them. Degenerate positions (a vertex of ω on a face of C, an edge through the boundary of a
//! cone face) are resolved by Simulation of Simplicity: every point, the direction included,
//! moves by its own infinitesimal perturbation, so all cofactors are non-zero and the count is
//! the intersection number of the perturbed cycle with the perturbed cone, which equals χ
//! because χ is locally constant while ω stays away from S. ω must be a cycle and must keep
//! its distance from S (the touch tolerance of [`crate::invariant::ChiOptions`]).
//!
//! A bounding-volume hierarchy over the cone simplices' boxes limits the pairs tested; the
//! chain's simplices are processed in parallel.

use std::collections::HashMap;

use rayon::prelude::*;

use crate::bvh::{Aabb, Bvh};
use crate::chain::Chain;
use crate::distance::simplex_distance;
use crate::error::ChiError;
use crate::invariant::ChiOptions;
use crate::predicates::{det_with_error, sos_sign};
use crate::simplex::{Point, bounding_box};
use crate::singularity::{Singularity, vertex_key};

const U: f64 = f64::EPSILON / 2.0;

/// Subsets of the D + 1 homogeneous columns, by size, with the index of each mask in its list.
struct Columns {
    by_size: Vec<Vec<u32>>,
    index: Vec<usize>,
}

impl Columns {
    fn new(n: usize) -> Self {
        let mut by_size = vec![Vec::new(); n + 1];
        let mut index = vec![0; 1 << n];
        for mask in 0..(1u32 << n) {
            let k = mask.count_ones() as usize;
            index[mask as usize] = by_size[k].len();
            by_size[k].push(mask);
        }
        Self { by_size, index }
    }
}

/// All a × a minors of the a rows `rows` (each n long), one per a-subset of columns in the
/// order of [`Columns::by_size`], as (value, absolute error bound).
fn minors(rows: &[&[f64]], cols: &Columns) -> Vec<(f64, f64)> {
    let a = rows.len();
    let mut m = vec![0.0; a * a];
    cols.by_size[a]
        .iter()
        .map(|&mask| {
            let mut c = 0;
            let mut rest = mask;
            while rest != 0 {
                let col = rest.trailing_zeros() as usize;
                rest &= rest - 1;
                for (r, row) in rows.iter().enumerate() {
                    m[r * a + c] = row[col];
                }
                c += 1;
            }
            det_with_error(&m, a)
        })
        .collect()
}

/// One side of a pair: the rows of a simplex, their ids, and the minors the cofactors need.
struct Side {
    /// Homogeneous rows, each D + 1 long.
    rows: Vec<f64>,
    /// Global point ids (the perturbation order).
    ids: Vec<usize>,
    /// Minors of all rows.
    whole: Vec<(f64, f64)>,
    /// Minors of the rows without row i, for each i.
    facets: Vec<Vec<(f64, f64)>>,
}

impl Side {
    fn new(rows: Vec<f64>, ids: Vec<usize>, cols: &Columns) -> Self {
        let n = cols.by_size.len() - 1;
        let r: Vec<&[f64]> = rows.chunks(n).collect();
        let whole = minors(&r, cols);
        let facets = (0..r.len())
            .map(|i| {
                let f: Vec<&[f64]> = r
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| *j != i)
                    .map(|(_, x)| *x)
                    .collect();
                minors(&f, cols)
            })
            .collect();
        Self {
            rows,
            ids,
            whole,
            facets,
        }
    }

    fn len(&self) -> usize {
        self.ids.len()
    }
}

/// Signs of det[x; y] (x's rows above y's) for the rows of a pair, from x's and y's minors
/// by the generalised Laplace expansion, with the exact perturbed determinant as fallback.
/// `x_skip` and `y_skip` name a row left out of that side (its facet minors are used).
struct PairSigns<'a> {
    cols: &'a Columns,
    n: usize,
    budget: u64,
}

impl PairSigns<'_> {
    /// The sign of det[x; y] when the floating-point expansion certifies it, else None.
    fn filtered(
        &self,
        x: &Side,
        x_skip: Option<usize>,
        y: &Side,
        y_skip: Option<usize>,
    ) -> Option<i8> {
        let xm = x_skip.map_or(&x.whole, |i| &x.facets[i]);
        let ym = y_skip.map_or(&y.whole, |i| &y.facets[i]);
        let a = x.len() - usize::from(x_skip.is_some());
        let full = (1u32 << self.n) - 1;
        let base = (a * a.saturating_sub(1) / 2) % 2;
        let (mut val, mut mag, mut err) = (0.0, 0.0, 0.0);
        for (j, &mask) in self.cols.by_size[a].iter().enumerate() {
            let (xv, xe) = xm[j];
            let (yv, ye) = ym[self.cols.index[(full & !mask) as usize]];
            let odd = (base + bit_positions_sum(mask)) % 2 == 1;
            let t = xv * yv;
            val += if odd { -t } else { t };
            mag += t.abs();
            err += xe * yv.abs() + xv.abs() * ye + xe * ye;
        }
        let terms = self.cols.by_size[a].len();
        let bound = (2 * terms + 4) as f64 * U * mag + err * (1.0 + (4 * terms + 8) as f64 * U);
        (val.abs() > bound && mag.is_finite() && mag > 1e-290).then_some(if val > 0.0 {
            1
        } else {
            -1
        })
    }

    /// The sign of det[x; y] under the symbolic perturbation, exactly.
    fn exact(
        &self,
        x: &Side,
        x_skip: Option<usize>,
        y: &Side,
        y_skip: Option<usize>,
    ) -> Result<i8, ChiError> {
        let mut m = Vec::with_capacity(self.n * self.n);
        let mut ids = Vec::with_capacity(self.n);
        for (side, skip) in [(x, x_skip), (y, y_skip)] {
            for (r, row) in side.rows.chunks(self.n).enumerate() {
                if Some(r) != skip {
                    m.extend_from_slice(row);
                    ids.push(side.ids[r]);
                }
            }
        }
        sos_sign(&m, self.n, &ids, self.budget).ok_or_else(|| {
            ChiError::Unsupported(format!(
                "a determinant stayed zero through {} terms of its symbolic perturbation; the input is degenerate beyond what the intersection count resolves (use the quadrature)",
                self.budget
            ))
        })
    }

    /// The crossing of τ (p + 1 rows) with κ (q + 1 rows): s when every cofactor of τ's rows
    /// has sign s and every cofactor of κ's rows −s, else 0. The cofactors are
    /// c_i = (−1)^i det[T without T_i; K] and c_{p+1+j} = (−1)^{p+1+j} det[T; K without K_j];
    /// a crossing needs the wanted signs w_m = ±s, so all signs are first taken from the
    /// floating-point filter, and only when those certified agree are the others decided
    /// exactly (a degenerate pair is nearly always rejected by a certified sign).
    fn crossing(&self, tau: &Side, kappa: &Side) -> Result<i8, ChiError> {
        let p1 = tau.len();
        let total = p1 + kappa.len();
        // (x_skip, y_skip) of cofactor m, and its sign factor relative to s.
        let args = |m: usize| -> (Option<usize>, Option<usize>) {
            if m < p1 {
                (Some(m), None)
            } else {
                (None, Some(m - p1))
            }
        };
        // Normalised sign: the cofactor's sign times +1 for τ's rows and −1 for κ's, so
        // that a crossing has every normalised sign equal to s.
        let norm = |m: usize, det: i8| -> i8 {
            let c = if m.is_multiple_of(2) { det } else { -det };
            if m < p1 { c } else { -c }
        };
        let mut signs = [0i8; 16];
        let mut s = 0i8;
        for (m, slot) in signs.iter_mut().enumerate().take(total) {
            let (xs, ys) = args(m);
            if let Some(d) = self.filtered(tau, xs, kappa, ys) {
                let v = norm(m, d);
                if s == 0 {
                    s = v;
                } else if v != s {
                    return Ok(0);
                }
                *slot = v;
            }
        }
        for (m, &known) in signs.iter().enumerate().take(total) {
            if known != 0 {
                continue;
            }
            let (xs, ys) = args(m);
            let v = norm(m, self.exact(tau, xs, kappa, ys)?);
            if s == 0 {
                s = v;
            } else if v != s {
                return Ok(0);
            }
        }
        Ok(s)
    }
}

fn bit_positions_sum(mask: u32) -> usize {
    let mut rest = mask;
    let mut sum = 0;
    while rest != 0 {
        sum += rest.trailing_zeros() as usize;
        rest &= rest - 1;
    }
    sum
}

/// The orientation convention relating the signed crossing count to χ of
/// [`crate::invariant`] (singularity first, ψ_S normalised by the sphere area): (−1)^{(D+1)p}
/// for chain simplices of dimension p. Checked against the quadrature on linked spheres for
/// every D ≤ 5 and N (tests/intersection.rs), and against the closed-form winding and
/// linking numbers.
fn convention(d: usize, p: usize) -> i64 {
    if ((d + 1) * p).is_multiple_of(2) {
        1
    } else {
        -1
    }
}

/// The apex of a component's cone: the point at infinity in the direction e₀ for a point
/// singularity (the cone is then a ray, whose only finite boundary point is S), else the
/// centroid of S's vertices (the cone over a cycle has boundary S whatever the apex; a
/// nearby one keeps the cone simplices' boxes small).
enum Apex<const D: usize> {
    Infinite,
    Finite(Point<D>),
}

impl<const D: usize> Apex<D> {
    fn of(s: &Singularity<D>) -> Self {
        if s.simplex_dim() == 0 {
            return Self::Infinite;
        }
        let (mut sum, mut n) = (Point::<D>::zeros(), 0.0);
        for v in s.vertices() {
            sum += v;
            n += 1.0;
        }
        Self::Finite(sum / n)
    }

    fn row(&self) -> Vec<f64> {
        match self {
            Self::Infinite => {
                let mut e0 = Point::<D>::zeros();
                e0[0] = 1.0;
                homogeneous(&e0, 0.0).collect()
            }
            Self::Finite(a) => homogeneous(a, 1.0).collect(),
        }
    }

    /// The box of the cone simplex over `sigma` (closed; unbounded towards +e₀ for the ray).
    fn cone_box(&self, sigma: &[Point<D>]) -> Aabb<D> {
        let (lo, hi) = bounding_box(sigma);
        let (mut lo, mut hi): ([f64; D], [f64; D]) = (lo.into(), hi.into());
        match self {
            Self::Infinite => hi[0] = f64::INFINITY,
            Self::Finite(a) => {
                for k in 0..D {
                    lo[k] = lo[k].min(a[k]);
                    hi[k] = hi[k].max(a[k]);
                }
            }
        }
        (lo, hi)
    }
}

/// Assigns global ids to points by exact coordinates.
struct Ids<const D: usize> {
    map: HashMap<[u64; D], usize>,
    next: usize,
}

impl<const D: usize> Ids<D> {
    fn id(&mut self, p: &Point<D>) -> usize {
        let n = self.next;
        let id = *self.map.entry(vertex_key(p)).or_insert(n);
        if id == n {
            self.next += 1;
        }
        id
    }
}

fn homogeneous<const D: usize>(p: &Point<D>, w: f64) -> impl Iterator<Item = f64> + '_ {
    p.iter().copied().chain(std::iter::once(w))
}

/// The first chain simplex (in order) within `tol` of a singularity simplex.
fn check_touch<const D: usize>(
    chain: &Chain<D>,
    sings: &[Singularity<D>],
    tol: f64,
) -> Result<(), ChiError> {
    let mut items = Vec::new();
    let mut boxes: Vec<Aabb<D>> = Vec::new();
    for (c, s) in sings.iter().enumerate() {
        for (i, sigma) in s.simplices().iter().enumerate() {
            let (lo, hi) = bounding_box(sigma.vertices());
            boxes.push((
                std::array::from_fn(|k| lo[k] - tol),
                std::array::from_fn(|k| hi[k] + tol),
            ));
            items.push((c, i));
        }
    }
    let bvh = Bvh::new(&boxes);
    let hit = chain
        .simplices()
        .par_iter()
        .enumerate()
        .find_map_first(|(ti, tau)| {
            let (lo, hi) = bounding_box(tau.vertices());
            let mut found: Option<ChiError> = None;
            bvh.query(&(lo.into(), hi.into()), |item| {
                let (c, i) = items[item];
                let sigma = &sings[c].simplices()[i];
                let dist = simplex_distance(tau.vertices(), sigma.vertices());
                let better = match &found {
                    Some(ChiError::TouchesSingularity {
                        component,
                        singularity_simplex,
                        ..
                    }) => (c, i) < (*component, *singularity_simplex),
                    _ => true,
                };
                if dist <= tol && better {
                    found = Some(ChiError::TouchesSingularity {
                        chain_simplex: ti,
                        component: c,
                        singularity_simplex: i,
                        distance: dist,
                        tolerance: tol,
                    });
                }
            });
            found
        });
    hit.map_or(Ok(()), Err)
}

/// χ of the closed chain `chain` against each component, exactly, as integers in input order.
///
/// ```
/// use chi_core::prelude::*;
/// use chi_core::details::chi_intersection;
/// // A square loop around the origin, twice: winding number 2 about a point singularity.
/// let sq = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)];
/// let pts: Vec<Point<2>> = sq.iter().chain(&sq).map(|&(x, y)| Point::<2>::new(x, y)).collect();
/// let loop2 = Chain::polyline(&pts, true).unwrap();
/// let origin = Singularity::point(Point::<2>::zeros(), 1.0).unwrap();
/// assert_eq!(chi_intersection(&loop2, &[origin], &ChiOptions::default()).unwrap(), vec![2]);
/// ```
///
/// # Errors
/// [`ChiError::OpenChain`] when the chain is not a cycle (naming the face without its
/// opposite); [`ChiError::DimensionMismatch`] unless the dimensions add up to D − 1;
/// [`ChiError::TouchesSingularity`] when a chain simplex comes within the touch tolerance of
/// S (naming both simplices).
pub fn chi_intersection<const D: usize>(
    chain: &Chain<D>,
    singularities: &[Singularity<D>],
    opts: &ChiOptions,
) -> Result<Vec<i64>, ChiError> {
    chain.check_closed()?;
    for (c, s) in singularities.iter().enumerate() {
        crate::invariant::check_dims(chain, s, c)?;
    }
    let tol = crate::invariant::touch_tolerance(chain, singularities, opts.rel_touch_tolerance);
    check_touch(chain, singularities, tol)?;

    let n = D + 1;
    let cols = Columns::new(n);
    let mut ids = Ids::<D> {
        map: HashMap::new(),
        next: 0,
    };
    let taus: Vec<Side> = chain
        .simplices()
        .iter()
        .map(|t| {
            let rows = t
                .vertices()
                .iter()
                .flat_map(|v| homogeneous(v, 1.0))
                .collect();
            let id = t.vertices().iter().map(|v| ids.id(v)).collect();
            (rows, id)
        })
        .collect::<Vec<_>>()
        .into_iter()
        .map(|(rows, id)| Side::new(rows, id, &cols))
        .collect();
    // Each component's apex, then its vertices (ids per component: components never share
    // rows in one determinant).
    let apex_id = ids.next;
    let mut kappas = Vec::new();
    let mut owners = Vec::new();
    let mut boxes: Vec<Aabb<D>> = Vec::new();
    for (c, s) in singularities.iter().enumerate() {
        let mut local = Ids::<D> {
            map: HashMap::new(),
            next: apex_id + 1,
        };
        let apex = Apex::of(s);
        for sigma in s.simplices() {
            let mut rows: Vec<f64> = apex.row();
            let mut id = vec![apex_id];
            for v in sigma.vertices() {
                rows.extend(homogeneous(v, 1.0));
                id.push(local.id(v));
            }
            boxes.push(apex.cone_box(sigma.vertices()));
            kappas.push(Side::new(rows, id, &cols));
            owners.push(c);
        }
    }
    let bvh = Bvh::new(&boxes);
    let signs: Vec<i64> = singularities
        .iter()
        .map(|s| {
            let w = convention(D, chain.simplex_dim());
            if s.sign() < 0.0 { -w } else { w }
        })
        .collect();
    let pairs = PairSigns {
        cols: &cols,
        n,
        budget: 1 << 22,
    };
    let m = singularities.len();
    let per_tau = |(ti, tau): (usize, &Side)| -> Result<Vec<i64>, ChiError> {
        let mut acc = vec![0i64; m];
        let t = &chain.simplices()[ti];
        let (lo, hi) = bounding_box(t.vertices());
        let mut err = None;
        bvh.query(&(lo.into(), hi.into()), |k| {
            if err.is_some() {
                return;
            }
            match pairs.crossing(tau, &kappas[k]) {
                Ok(s) => acc[owners[k]] += i64::from(s) * signs[owners[k]],
                Err(e) => err = Some(e),
            }
        });
        err.map_or(Ok(acc), Err)
    };
    let add = |a: Vec<i64>, b: Vec<i64>| a.iter().zip(&b).map(|(x, y)| x + y).collect();
    let work = taus.len() * kappas.len();
    if work > opts.parallel_threshold {
        taus.par_iter()
            .enumerate()
            .map(per_tau)
            .try_reduce(|| vec![0; m], |a, b| Ok(add(a, b)))
    } else {
        taus.iter()
            .enumerate()
            .map(per_tau)
            .try_fold(vec![0; m], |a, b| Ok(add(a, b?)))
    }
}
