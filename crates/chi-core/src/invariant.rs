//! χ of candidate chains against singularity components (the paper's ψ_S integrated).
//!
//! For a chain simplex e and a singularity simplex σ the integral of ψ_σ over e is
//! Ω(P)/A_{D−1}, the normalised signed solid angle of P = e − σ seen from the origin
//! ([`crate::product`] triangulates P). The orientation (σ × e, singularity first) makes the
//! special cases the classical ones: in D = 2 the counter-clockwise winding angle / 2π; in
//! D = 3, N = 2 the line integral of the Biot–Savart field of a unit current along S
//! (right-hand rule), so a loop threading S once along the field gives +1 (Ampère); in D = 3,
//! N = 3 the outward flux of a unit charge's field (Gauss).

use rayon::prelude::*;

use crate::chain::Chain;
use crate::distance::simplex_distance;
use crate::error::ChiError;
use crate::product::{Staircase, staircase};
use crate::quadrature::{Estimate, QuadratureOptions};
use crate::simplex::{Point, Simplex, bounding_box};
use crate::singularity::Singularity;
use crate::solid_angle::{
    closed_form, closed_form_error, segment_pair_3d, simplex_quadrature, simplex_solid_angle,
    sphere_area,
};

/// Which evaluation of χ to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// A closed chain (a cycle, N ≥ 2): the exact intersection number
    /// ([`crate::details::chi_intersection`]). Otherwise the closed forms in D = 2 and D = 3,
    /// Schläfli's one-dimensional form in D = 4 ([`crate::details::tetrahedron_4d`]) and the
    /// paper's quadrature from D = 5.
    #[default]
    Auto,
    /// The integral of ψ_S for every chain, closed or not: closed forms in D ≤ 3, the
    /// quadratures of `Auto` above (what `Auto` did before closed chains had an exact path).
    Integral,
    /// The paper's general quadrature in every dimension (for cross-checks).
    Quadrature,
    /// The exact intersection number; a chain that is not a cycle is an error.
    Intersection,
}

/// How [`chi`] evaluates a given chain: what [`Method::Auto`] resolves to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Evaluation {
    /// An exact integer: the intersection number with a spanning chain (error 0).
    Intersection,
    /// Closed-form solid angles (D ≤ 3), exact up to rounding.
    ClosedForm,
    /// The adaptive quadrature, with its error estimate.
    Quadrature,
}

impl Evaluation {
    /// The name used in outputs: `intersection`, `closed-form`, `quadrature`.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Intersection => "intersection",
            Self::ClosedForm => "closed-form",
            Self::Quadrature => "quadrature",
        }
    }
}

/// The evaluation [`chi`] applies to `chain` under `method`.
#[must_use]
pub fn evaluation<const D: usize>(chain: &Chain<D>, method: Method) -> Evaluation {
    match method {
        Method::Intersection => Evaluation::Intersection,
        Method::Auto if chain.is_closed() => Evaluation::Intersection,
        Method::Auto | Method::Integral if D <= 3 => Evaluation::ClosedForm,
        Method::Auto | Method::Integral | Method::Quadrature => Evaluation::Quadrature,
    }
}

/// Options of a χ evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChiOptions {
    /// Closed form or quadrature.
    pub method: Method,
    /// Target for the summed error estimate of one component's χ (quadrature only; the
    /// closed forms are exact up to rounding). It is split evenly over the simplex integrals;
    /// an integral also stops once its estimate is below `rel_tol` of its own magnitude.
    pub abs_tol: f64,
    /// Relative error target of one simplex integral.
    pub rel_tol: f64,
    /// Region budget of one simplex integral.
    pub max_regions: usize,
    /// A chain simplex closer than this fraction of the inputs' bounding-box diagonal to a
    /// singularity simplex is an error ([`ChiError::TouchesSingularity`]): χ is undefined on S
    /// and ill-conditioned next to it.
    pub rel_touch_tolerance: f64,
    /// Evaluate components in parallel once the number of simplex pairs exceeds this.
    pub parallel_threshold: usize,
}

impl Default for ChiOptions {
    fn default() -> Self {
        Self {
            method: Method::Auto,
            abs_tol: 1e-8,
            rel_tol: 1e-10,
            max_regions: 400,
            rel_touch_tolerance: 1e-9,
            parallel_threshold: 512,
        }
    }
}

/// The touch tolerance in force for these inputs: `rel_touch_tolerance` × the diagonal of the
/// bounding box of all chain and singularity vertices.
pub(crate) fn touch_tolerance<const D: usize>(
    chain: &Chain<D>,
    sings: &[Singularity<D>],
    rel: f64,
) -> f64 {
    let mut pts: Vec<Point<D>> = chain
        .simplices()
        .iter()
        .flat_map(|s| s.vertices().iter().copied())
        .collect();
    for s in sings {
        pts.extend(s.vertices().copied());
    }
    let (lo, hi) = bounding_box(&pts);
    rel * (hi - lo).norm()
}

pub(crate) fn check_dims<const D: usize>(
    chain: &Chain<D>,
    s: &Singularity<D>,
    component: usize,
) -> Result<(), ChiError> {
    let p = chain.simplex_dim();
    let q = s.simplex_dim();
    if p + q + 1 != D {
        return Err(ChiError::DimensionMismatch {
            d: D,
            chain_dim: p,
            n: p + 1,
            component,
            singularity_dim: q,
            expected: D.saturating_sub(p + 1),
        });
    }
    Ok(())
}

/// χ_S of `chain` for one component S, with an error estimate (exact, error 0, when the
/// chain is closed and `opts.method` is `Auto` or `Intersection`: see [`evaluation`]).
///
/// `component` only names S in errors.
///
/// # Errors
/// [`ChiError::DimensionMismatch`] unless (chain simplex dim) + (singularity simplex dim) =
/// D − 1; [`ChiError::TouchesSingularity`] when a chain simplex comes within the touch
/// tolerance of S.
pub fn chi_component<const D: usize>(
    chain: &Chain<D>,
    s: &Singularity<D>,
    component: usize,
    opts: &ChiOptions,
) -> Result<Estimate, ChiError> {
    if evaluation(chain, opts.method) == Evaluation::Intersection {
        return exact_chi(chain, std::slice::from_ref(s), opts)
            .map(|v| v[0])
            .map_err(|e| match e {
                ChiError::TouchesSingularity {
                    chain_simplex,
                    singularity_simplex,
                    distance,
                    tolerance,
                    ..
                } => ChiError::TouchesSingularity {
                    chain_simplex,
                    component,
                    singularity_simplex,
                    distance,
                    tolerance,
                },
                ChiError::DimensionMismatch {
                    d,
                    chain_dim,
                    n,
                    singularity_dim,
                    expected,
                    ..
                } => ChiError::DimensionMismatch {
                    d,
                    chain_dim,
                    n,
                    component,
                    singularity_dim,
                    expected,
                },
                other => other,
            });
    }
    let tol = touch_tolerance(chain, std::slice::from_ref(s), opts.rel_touch_tolerance);
    chi_component_with(
        chain,
        &bounds_of(chain.simplices()),
        s,
        component,
        opts,
        tol,
    )
}

/// What the pair loop reads of a simplex, computed once: its centroid, the radius of the
/// ball there holding it, and its largest coordinate magnitude.
struct Bounds<const D: usize> {
    centroid: Point<D>,
    radius: f64,
    amax: f64,
}

fn bounds_of<const D: usize>(simplices: &[Simplex<D>]) -> Vec<Bounds<D>> {
    simplices
        .iter()
        .map(|t| Bounds {
            centroid: t.centroid(),
            radius: t.radius(),
            amax: t
                .vertices()
                .iter()
                .map(nalgebra::Matrix::amax)
                .fold(0.0, f64::max),
        })
        .collect()
}

fn exact_chi<const D: usize>(
    chain: &Chain<D>,
    singularities: &[Singularity<D>],
    opts: &ChiOptions,
) -> Result<Vec<Estimate>, ChiError> {
    let counts = crate::intersection::chi_intersection(chain, singularities, opts)?;
    Ok(counts
        .into_iter()
        .map(|c| Estimate::exact(c as f64))
        .collect())
}

fn chi_component_with<const D: usize>(
    chain: &Chain<D>,
    chain_bounds: &[Bounds<D>],
    s: &Singularity<D>,
    component: usize,
    opts: &ChiOptions,
    touch: f64,
) -> Result<Estimate, ChiError> {
    check_dims(chain, s, component)?;
    let p = chain.simplex_dim();
    let q = s.simplex_dim();
    let stairs = staircase(q, p);
    let pairs = chain.simplices().len() * s.simplices().len();
    let quad = QuadratureOptions {
        abs_tol: opts.abs_tol * sphere_area(D) / (pairs * stairs.len()).max(1) as f64,
        rel_tol: opts.rel_tol,
        max_regions: opts.max_regions,
    };
    let bounds = bounds_of(s.simplices());
    // χ is undefined on S: check every pair first (bounding balls, then the exact distance).
    for (ei, (e, be)) in chain.simplices().iter().zip(chain_bounds).enumerate() {
        let (ec, er) = (be.centroid, be.radius);
        for (si, sigma) in s.simplices().iter().enumerate() {
            let (sc, sr) = (bounds[si].centroid, bounds[si].radius);
            if (ec - sc).norm() - er - sr <= touch {
                let dist = simplex_distance(e.vertices(), sigma.vertices());
                if dist <= touch {
                    return Err(ChiError::TouchesSingularity {
                        chain_simplex: ei,
                        component,
                        singularity_simplex: si,
                        distance: dist,
                        tolerance: touch,
                    });
                }
            }
        }
    }
    let per_edge = |(e, be): (&Simplex<D>, &Bounds<D>)| {
        let mut sum = Estimate::default();
        for (sigma, bs) in s.simplices().iter().zip(&bounds) {
            sum += pair_solid_angle((e, be), (sigma, bs), &stairs, opts.method, &quad);
        }
        sum
    };
    let total = if pairs > opts.parallel_threshold {
        chain
            .simplices()
            .par_iter()
            .zip(chain_bounds)
            .map(per_edge)
            .reduce(Estimate::default, |a, b| a + b)
    } else {
        chain
            .simplices()
            .iter()
            .zip(chain_bounds)
            .map(per_edge)
            .fold(Estimate::default(), |a, b| a + b)
    };
    Ok(total * (s.sign() / sphere_area(D)))
}

/// Ω(e − σ), un-normalised, summed over the staircase simplices.
fn pair_solid_angle<const D: usize>(
    (e, be): (&Simplex<D>, &Bounds<D>),
    (sigma, bs): (&Simplex<D>, &Bounds<D>),
    stairs: &[Staircase],
    method: Method,
    quad: &QuadratureOptions,
) -> Estimate {
    let (a, b) = (e.vertices(), sigma.vertices());
    if D <= 3 && method != Method::Quadrature {
        let value = if D == 3 && a.len() == 2 && b.len() == 2 {
            let p = |x: &Point<D>| Point::<3>::from_iterator(x.iter().copied());
            segment_pair_3d(&p(&a[0]), &p(&a[1]), &p(&b[0]), &p(&b[1]))
        } else {
            let mut w = [Point::<D>::zeros(); D];
            let mut sum = 0.0;
            for st in stairs {
                for (slot, &(i, j)) in w.iter_mut().zip(&st.vertices) {
                    *slot = a[j] - b[i];
                }
                sum += closed_form(&w).unwrap_or(0.0) * f64::from(st.sign);
            }
            sum
        };
        // The inputs' magnitude: their coordinates, and the differences of their vertices
        // (at most twice that).
        let scale = 2.0 * be.amax.max(bs.amax);
        let error =
            stairs.len().max(1) as f64 * closed_form_error(scale, pair_gap((e, be), (sigma, bs)));
        return Estimate::new(value, error);
    }
    let mut w = [Point::<D>::zeros(); D];
    let mut sum = Estimate::default();
    for st in stairs {
        for (slot, &(i, j)) in w.iter_mut().zip(&st.vertices) {
            *slot = a[j] - b[i];
        }
        let omega = match method {
            Method::Quadrature => simplex_quadrature(&w, quad),
            Method::Auto | Method::Integral | Method::Intersection => simplex_solid_angle(&w, quad),
        };
        sum += omega * f64::from(st.sign);
    }
    sum
}

/// A lower bound on the distance between two simplices: their bounding balls' gap when that
/// is already large (the error bound it gives is then a few ulp), else the exact distance.
fn pair_gap<const D: usize>(
    (e, be): (&Simplex<D>, &Bounds<D>),
    (sigma, bs): (&Simplex<D>, &Bounds<D>),
) -> f64 {
    let (ce, cs) = (be.centroid, bs.centroid);
    let gap = (ce - cs).norm() - be.radius - bs.radius;
    if gap > 1e-3 * (ce - cs).norm() {
        gap
    } else {
        simplex_distance(e.vertices(), sigma.vertices())
    }
}

/// The χ vector [χ_S1, …, χ_Sm] of `chain`, one estimate per component, in input order.
///
/// A closed chain under [`Method::Auto`] gets exact integers (the intersection number,
/// error 0); an open one the closed forms or the quadrature ([`evaluation`] tells which).
/// Components are independent and are evaluated in parallel (rayon) when the work is large.
///
/// # Errors
/// As [`chi_component`]; the first failing component in input order is reported.
pub fn chi<const D: usize>(
    chain: &Chain<D>,
    singularities: &[Singularity<D>],
    opts: &ChiOptions,
) -> Result<Vec<Estimate>, ChiError> {
    if evaluation(chain, opts.method) == Evaluation::Intersection {
        return exact_chi(chain, singularities, opts);
    }
    let touch = touch_tolerance(chain, singularities, opts.rel_touch_tolerance);
    let work: usize = singularities
        .iter()
        .map(|s| s.simplices().len() * chain.simplices().len())
        .sum();
    let chain_bounds = bounds_of(chain.simplices());
    let eval = |(i, s): (usize, &Singularity<D>)| {
        chi_component_with(chain, &chain_bounds, s, i, opts, touch)
    };
    if work > opts.parallel_threshold && singularities.len() > 1 {
        singularities.par_iter().enumerate().map(eval).collect()
    } else {
        singularities.iter().enumerate().map(eval).collect()
    }
}
