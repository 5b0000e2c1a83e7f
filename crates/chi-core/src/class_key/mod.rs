//! Integer class keys for paths (N = 2): exact signed crossing counts with spanning chains.
//!
//! For each component S build a chain C with ∂C = S: the cone from an apex o over S,
//! C = Σ_σ [o, σ] (D ≥ 3; o near the centroid of S, moved off every degenerate position), or
//! for D = 2 the ray from the point to infinity along a fixed generic direction (apex at
//! infinity). Away from C, ψ_S = dΦ with Φ(x) = Ω_C(x)/A_{D−1} the normalised solid angle of C
//! seen from x, and Φ jumps by exactly 1 across C. Hence for a path γ from p to q avoiding S
//!
//! `χ_S(γ) = Φ(q) − Φ(p) + Σ (signed crossings of γ's edges with C)`,
//!
//! so two paths with the same ends are in the same χ-class iff their crossing vectors agree:
//! an integer comparison, no rounding, no threshold.
//!
//! Crossings are decided by exact orientation predicates ([`crate::predicates`]). The apex is
//! perturbed symbolically (o + Σ ε^k e_k), which resolves every coincidence that involves
//! it: an edge through a face shared by two cone simplices, or a vertex on a cone simplex's
//! hyperplane. The coincidences that remain either mean the edge meets S itself (reported as
//! [`ChiError::TouchesSingularity`]) or provably are not crossings. A point that lies exactly
//! in the affine hull of a singularity simplex is counted on the positive side of every cone
//! simplex over it; the rule is a function of the point alone, so counts stay additive along
//! paths. Edges are also tested against S with a distance tolerance, like [`crate::invariant`].

mod cone;
mod ray_index;

use rayon::prelude::*;

use crate::bvh::{Aabb, Bvh};
use crate::error::ChiError;
use crate::quadrature::{Estimate, QuadratureOptions};
use crate::simplex::{Point, bounding_box};
use crate::singularity::Singularity;
use crate::solid_angle::{simplex_solid_angle, sphere_area};
use cone::{ConeSimplex, build_cone, cone_box, on_plane_limit, to_array};
use ray_index::RayIndex;

/// A non-zero signed crossing count of one edge with one component's spanning chain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Crossing {
    /// The component index.
    pub component: usize,
    /// The signed number of crossings (usually ±1).
    pub delta: i32,
}

/// Options for [`ClassKeys::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeyOptions {
    /// An edge closer than this fraction of the diagonal of the singularities' bounding box
    /// to S counts as touching it (an error), as `rel_touch_tolerance` in
    /// [`crate::invariant::ChiOptions`].
    pub rel_touch_tolerance: f64,
    /// The size of the region the paths live in (e.g. the workspace diagonal; default 0).
    /// The touch tolerance is `rel_touch_tolerance` × (the singularities' diagonal + this),
    /// which is at least what [`crate::invariant::chi`] applies to any chain inside that
    /// region: an edge the keys admit then always has a defined χ. (With only the
    /// singularities' own extent a single point singularity had tolerance 0, and an edge
    /// passing 1e-12 from it got a key while χ of its path was refused.)
    pub scale: f64,
    /// Quadrature settings for the potential Φ in D ≥ 4, per cone simplex (default abs and
    /// rel tolerance 1e-9 on each solid angle; Φ sums n of them divided by the sphere area,
    /// and returns the summed error estimate). Class keys do not depend on it: it only
    /// affects the real-valued χ reported with a path.
    pub quadrature: QuadratureOptions,
}

impl Default for KeyOptions {
    fn default() -> Self {
        Self {
            rel_touch_tolerance: 1e-9,
            scale: 0.0,
            quadrature: QuadratureOptions {
                abs_tol: 1e-9,
                rel_tol: 1e-9,
                max_regions: 20_000,
            },
        }
    }
}

/// The spanning chains of a set of (D − 2)-dimensional singularity components, ready to count
/// crossings of path edges and to evaluate χ of paths.
///
/// ```
/// use chi_core::prelude::*;
/// use std::f64::consts::TAU;
/// let ring: Vec<Point<3>> = (0..48)
///     .map(|i| { let t = f64::from(i) / 48.0 * TAU; Point::<3>::new(t.cos(), t.sin(), 0.0) })
///     .collect();
/// let keys = ClassKeys::new(&[Singularity::closed_polyline(&ring).unwrap()], Default::default()).unwrap();
/// // Up through the ring: one crossing; beside it: none.
/// let up = keys.crossings(&Point::<3>::new(0.1, 0.2, -1.0), &Point::<3>::new(0.1, 0.2, 1.0)).unwrap();
/// let beside = keys.crossings(&Point::<3>::new(3.0, 0.0, -1.0), &Point::<3>::new(3.0, 0.0, 1.0)).unwrap();
/// assert_eq!(up[0].abs(), 1);
/// assert_eq!(beside[0], 0);
/// ```
#[derive(Debug, Clone)]
pub struct ClassKeys<const D: usize> {
    cones: Vec<ConeSimplex<D>>,
    bvh: Bvh<D>,
    /// The absolute touch tolerance: `rel_touch_tolerance` × the bounding-box diagonal of S.
    touch: f64,
    components: usize,
    opts: KeyOptions,
    /// Apex per component (finite, D ≥ 3) or the direction at infinity (D = 2).
    apexes: Vec<Point<D>>,
    /// D = 2 with every ray along one direction (the default): the rays sorted by their
    /// offset along the normal, which finds the few an edge can cross by binary search.
    /// (Their boxes reach infinity, so a BVH over them finds nearly all of them: on a map
    /// with 16 541 holes every edge met thousands of boxes.)
    rays: Option<RayIndex>,
    /// Per component, the bounding box of its singularity, and a BVH over them (for
    /// [`ClassKeys::components_meeting`], built on its first call: a plan that never asks
    /// does not pay for it, 16 694 boxes on the random 512² map).
    component_boxes: Vec<Aabb<D>>,
    component_bvh: std::sync::OnceLock<Bvh<D>>,
    /// Component c's cone simplices are `cones[first_cone[c]..first_cone[c + 1]]`.
    first_cone: Vec<usize>,
}

impl<const D: usize> ClassKeys<D> {
    /// Builds spanning chains for `singularities` (each of simplex dimension D − 2).
    ///
    /// # Errors
    /// [`ChiError::Unsupported`] for D < 2 or components of another dimension.
    pub fn new(singularities: &[Singularity<D>], opts: KeyOptions) -> Result<Self, ChiError> {
        Self::build(singularities, None, opts)
    }

    /// Like [`ClassKeys::new`] with the cone apex of each component given (for D = 2: the ray
    /// direction). Any apex off the affine hull of every singularity simplex spans a valid C;
    /// the keys of two paths with the same ends compare equal for every choice (the class does
    /// not depend on C), while the key values themselves do.
    ///
    /// # Errors
    /// As [`ClassKeys::new`]; [`ChiError::Unsupported`] when an apex makes a cone simplex
    /// degenerate or the number of apexes differs from the number of components.
    pub fn with_apexes(
        singularities: &[Singularity<D>],
        apexes: &[Point<D>],
        opts: KeyOptions,
    ) -> Result<Self, ChiError> {
        if apexes.len() != singularities.len() {
            return Err(ChiError::Unsupported(format!(
                "{} apexes for {} components",
                apexes.len(),
                singularities.len()
            )));
        }
        Self::build(singularities, Some(apexes), opts)
    }

    fn build(
        singularities: &[Singularity<D>],
        given: Option<&[Point<D>]>,
        opts: KeyOptions,
    ) -> Result<Self, ChiError> {
        if D < 2 {
            return Err(ChiError::Unsupported("class keys need D ≥ 2".into()));
        }
        if let Some((ci, s)) = singularities
            .iter()
            .enumerate()
            .find(|(_, s)| s.simplex_dim() != D - 2)
        {
            return Err(ChiError::Unsupported(format!(
                "class keys are for paths (N = 2): singularity {ci} has simplex dimension {} but R^{D} needs {}",
                s.simplex_dim(),
                D - 2
            )));
        }
        // Components are independent: their cones are built in parallel (a map has
        // thousands), then concatenated in component order; the first error in that order
        // is the one reported.
        let built: Vec<Result<(Point<D>, Vec<ConeSimplex<D>>), ChiError>> = singularities
            .par_iter()
            .enumerate()
            .with_min_len(64)
            .map(|(ci, s)| build_cone(ci, s, given.map(|g| g[ci])))
            .collect();
        let mut cones = Vec::with_capacity(
            built
                .iter()
                .map(|b| b.as_ref().map_or(0, |b| b.1.len()))
                .sum(),
        );
        let mut apexes = Vec::with_capacity(built.len());
        let mut first_cone = Vec::with_capacity(built.len() + 1);
        for b in built {
            let (apex, c) = b?;
            apexes.push(apex);
            first_cone.push(cones.len());
            cones.extend(c);
        }
        first_cone.push(cones.len());
        let all: Vec<Point<D>> = singularities
            .iter()
            .flat_map(|s| s.vertices().copied())
            .collect();
        let (lo, hi) = bounding_box(&all);
        let touch = if all.is_empty() {
            0.0
        } else {
            opts.rel_touch_tolerance * ((hi - lo).norm() + opts.scale.max(0.0))
        };
        let component_boxes: Vec<Aabb<D>> = singularities
            .iter()
            .map(|s| {
                let (mut lo, mut hi) = ([f64::INFINITY; D], [f64::NEG_INFINITY; D]);
                for v in s.vertices() {
                    for k in 0..D {
                        lo[k] = lo[k].min(v[k]);
                        hi[k] = hi[k].max(v[k]);
                    }
                }
                (lo, hi)
            })
            .collect();
        // Rays along one direction are found through their index; a BVH over their boxes
        // (which reach infinity) would not be read.
        let rays = RayIndex::of(&cones);
        let bvh = if rays.is_some() {
            Bvh::new(&[])
        } else {
            Bvh::new(&cones.iter().map(cone_box).collect::<Vec<_>>())
        };
        Ok(Self {
            bvh,
            rays,
            component_bvh: std::sync::OnceLock::new(),
            component_boxes,
            first_cone,
            cones,
            touch,
            components: singularities.len(),
            opts,
            apexes,
        })
    }

    /// Number of components (the length of a class key).
    #[must_use]
    pub fn len(&self) -> usize {
        self.components
    }

    /// True when there are no components.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.components == 0
    }

    /// The absolute touch tolerance in force (see [`KeyOptions::rel_touch_tolerance`]).
    #[must_use]
    pub fn touch_tolerance(&self) -> f64 {
        self.touch
    }

    /// The apex of each component's cone (for D = 2: the direction of its ray).
    #[must_use]
    pub fn apexes(&self) -> &[Point<D>] {
        &self.apexes
    }

    /// Appends the non-zero crossing counts of the edge a → b to `out`, one entry per
    /// component that it crosses (counts of one component summed).
    ///
    /// # Errors
    /// [`ChiError::TouchesSingularity`] when the edge meets S or comes within the touch
    /// tolerance (`chain_simplex` is 0: the caller knows which edge it asked about).
    pub fn edge_crossings(
        &self,
        a: &Point<D>,
        b: &Point<D>,
        out: &mut Vec<Crossing>,
    ) -> Result<(), ChiError> {
        self.edge_crossings_where(a, b, |_| true, out)
    }

    /// Appends to `out` the components whose singularity's bounding box meets the box
    /// [lo, hi] widened by the touch tolerance, ascending.
    ///
    /// What it is for: the class delta of a *closed* polyline L (the difference of two paths
    /// with the same ends) is zero for every component whose singularity misses L's bounding
    /// box — it is the linking of L with the component, which is the intersection of the
    /// component with the cone over L from one of L's points, and that cone lies in the box.
    /// So two paths with the same ends are in one class iff their crossings agree for the
    /// components meeting the box around both ([`ClassKeys::component_crossings`]), and the
    /// far components need not be visited: on a map with thousands of holes an edge crosses
    /// the rays of hundreds, a box around a short detour holds a few.
    ///
    /// ```
    /// use chi_core::prelude::*;
    /// // Two holes; the path below both and the path above both differ by a loop around
    /// // both, each one's rays crossed once.
    /// let holes = [Point::<2>::new(0.0, 0.0), Point::<2>::new(10.0, 0.0)];
    /// let s: Vec<_> = holes.iter().map(|p| Singularity::point(*p, 1.0).unwrap()).collect();
    /// let keys = ClassKeys::new(&s, Default::default()).unwrap();
    /// let mut near = Vec::new();
    /// keys.components_meeting((&Point::<2>::new(-2.0, -2.0), &Point::<2>::new(2.0, 2.0)), &mut near);
    /// assert_eq!(near, [0]);
    /// let (a, b) = (Point::<2>::new(-1.0, -50.0), Point::<2>::new(11.0, 50.0));
    /// let all = keys.crossings(&a, &b).unwrap();
    /// assert_eq!(keys.component_crossings(&a, &b, 0).unwrap(), all[0]);
    /// ```
    pub fn components_meeting(&self, (lo, hi): (&Point<D>, &Point<D>), out: &mut Vec<usize>) {
        let t = self.touch;
        let region: Aabb<D> = (
            std::array::from_fn(|k| lo[k] - t),
            std::array::from_fn(|k| hi[k] + t),
        );
        let first = out.len();
        let bvh = self
            .component_bvh
            .get_or_init(|| Bvh::new(&self.component_boxes));
        bvh.query(&region, |c| {
            let bx = &self.component_boxes[c];
            if (0..D).all(|k| bx.0[k] <= region.1[k] && region.0[k] <= bx.1[k]) {
                out.push(c);
            }
        });
        out[first..].sort_unstable();
    }

    /// The crossing count of the edge a → b with component `c`'s spanning chain (its entry
    /// of [`ClassKeys::crossings`]), visiting that component's simplices only.
    ///
    /// # Errors
    /// As [`ClassKeys::edge_crossings`].
    ///
    /// # Panics
    /// If `c` is not a component (`c >= self.len()`).
    pub fn component_crossings(
        &self,
        a: &Point<D>,
        b: &Point<D>,
        c: usize,
    ) -> Result<i32, ChiError> {
        let (aa, bb) = (to_array(a), to_array(b));
        let t = self.touch;
        let qbox: Aabb<D> = (
            std::array::from_fn(|k| aa[k].min(bb[k]) - t),
            std::array::from_fn(|k| aa[k].max(bb[k]) + t),
        );
        self.cones[self.first_cone[c]..self.first_cone[c + 1]]
            .iter()
            .try_fold(0i32, |n, cone| {
                Ok(n + cone.crossing(a, b, &aa, &bb, &qbox, self.touch)?)
            })
    }

    /// Whether a segment inside the box [lo, hi] may cross a cone or touch a singularity:
    /// false only when no cone simplex's bounding box meets [lo, hi] widened by the touch
    /// tolerance, so that [`ClassKeys::edge_crossings`] of every segment in the box visits
    /// no cone and finds a zero delta. In D = 2, whose cones are rays along one direction,
    /// false only when the ray index holds no candidate for any segment in the box (the
    /// rays' offsets across the box, widened the same way, and none starting beyond it). A
    /// graph's memo asks it once for all the edges out of a vertex.
    ///
    /// ```
    /// use chi_core::prelude::*;
    /// // A unit square loop in the plane z = 0: an edge through its middle may cross its
    /// // cone; a box that misses every cone holds no crossing edge.
    /// let p = |x: f64, y: f64, z: f64| Point::<3>::new(x, y, z);
    /// let sq = [p(0.0, 0.0, 0.0), p(1.0, 0.0, 0.0), p(1.0, 1.0, 0.0), p(0.0, 1.0, 0.0)];
    /// let keys = ClassKeys::new(&[Singularity::closed_polyline(&sq).unwrap()], Default::default())
    ///     .unwrap();
    /// assert!(keys.may_cross_in(&p(0.4, 0.4, -0.1), &p(0.6, 0.6, 0.1)));
    /// let mut out = Vec::new();
    /// for far in [p(50.0, 50.0, 50.0), p(-50.0, -50.0, -50.0)] {
    ///     let near = far + p(1.0, 1.0, 1.0);
    ///     if !keys.may_cross_in(&far, &near) {
    ///         keys.edge_crossings(&far, &near, &mut out).unwrap();
    ///         assert!(out.is_empty());
    ///     }
    /// }
    /// assert!(!keys.may_cross_in(&p(50.0, 50.0, 50.0), &p(51.0, 51.0, 51.0))
    ///     || !keys.may_cross_in(&p(-50.0, -50.0, -50.0), &p(-49.0, -49.0, -49.0)));
    /// ```
    #[must_use]
    pub fn may_cross_in(&self, lo: &Point<D>, hi: &Point<D>) -> bool {
        if let Some(rays) = &self.rays {
            // The rays' own index: their boxes span the map, a box query would meet them
            // everywhere.
            return rays.any_in(lo.as_slice(), hi.as_slice(), self.touch);
        }
        let t = self.touch;
        let qbox: Aabb<D> = (
            std::array::from_fn(|k| lo[k] - t),
            std::array::from_fn(|k| hi[k] + t),
        );
        let mut any = false;
        self.bvh.query(&qbox, |_| any = true);
        any
    }

    /// [`ClassKeys::edge_crossings`] for only the components `keep` admits: the same
    /// candidates are found, and the exact tests run only for those admitted (for a few
    /// components out of thousands, [`ClassKeys::component_crossings`] visits fewer).
    ///
    /// # Errors
    /// As [`ClassKeys::edge_crossings`], for the admitted components.
    pub fn edge_crossings_where(
        &self,
        a: &Point<D>,
        b: &Point<D>,
        keep: impl Fn(usize) -> bool,
        out: &mut Vec<Crossing>,
    ) -> Result<(), ChiError> {
        let (aa, bb) = (to_array(a), to_array(b));
        let t = self.touch;
        let qbox: Aabb<D> = (
            std::array::from_fn(|k| aa[k].min(bb[k]) - t),
            std::array::from_fn(|k| aa[k].max(bb[k]) + t),
        );
        let mut err = None;
        let first = out.len();
        let visit = |i: usize| {
            if err.is_some() || !keep(self.cones[i].component) {
                return;
            }
            match self.cones[i].crossing(a, b, &aa, &bb, &qbox, self.touch) {
                Ok(0) => {}
                Ok(delta) => out.push(Crossing {
                    component: self.cones[i].component,
                    delta,
                }),
                Err(e) => err = Some(e),
            }
        };
        match &self.rays {
            Some(rays) => rays.query(&aa, &bb, t, visit),
            None => self.bvh.query(&qbox, visit),
        }
        if let Some(e) = err {
            out.truncate(first);
            return Err(e);
        }
        // Canonical order (the spatial index visits candidates in its own order), one entry
        // per component (a component's cones each add theirs), no zeros: sorting first
        // keeps this O(n log n) for an edge that crosses hundreds of components.
        out[first..].sort_unstable_by_key(|c| c.component);
        let mut w = first;
        for r in first..out.len() {
            let c = out[r];
            if w > first && out[w - 1].component == c.component {
                out[w - 1].delta += c.delta;
                if out[w - 1].delta == 0 {
                    w -= 1;
                }
            } else if c.delta != 0 {
                out[w] = c;
                w += 1;
            }
        }
        out.truncate(w);
        Ok(())
    }

    /// The dense crossing vector of the edge a → b (one entry per component).
    ///
    /// # Errors
    /// As [`ClassKeys::edge_crossings`].
    pub fn crossings(&self, a: &Point<D>, b: &Point<D>) -> Result<Vec<i32>, ChiError> {
        let mut sparse = Vec::new();
        self.edge_crossings(a, b, &mut sparse)?;
        let mut dense = vec![0; self.components];
        for c in sparse {
            dense[c.component] += c.delta;
        }
        Ok(dense)
    }

    /// The class key of a polyline: its summed crossing vector.
    ///
    /// # Errors
    /// [`ChiError::TouchesSingularity`] naming the first offending segment.
    pub fn path_key(&self, points: &[Point<D>]) -> Result<Vec<i64>, ChiError> {
        let mut key = vec![0i64; self.components];
        let mut buf = Vec::new();
        for (i, w) in points.windows(2).enumerate() {
            buf.clear();
            self.edge_crossings(&w[0], &w[1], &mut buf)
                .map_err(|e| rename_edge(e, i))?;
            for c in &buf {
                key[c.component] += i64::from(c.delta);
            }
        }
        Ok(key)
    }

    /// The potential Φ(x) = Ω_C(x)/A_{D−1} of every component at x (exact closed forms in
    /// D = 2, 3; quadrature with an error estimate in D ≥ 4). On C itself the one-sided value
    /// that agrees with the crossing convention is returned.
    #[must_use]
    pub fn potential(&self, x: &Point<D>) -> Vec<Estimate> {
        let xa = to_array(x);
        let area = sphere_area(D);
        let one = |c: &ConeSimplex<D>| -> (usize, Estimate) {
            let side = c.plane.side(&xa);
            let omega = if side == 0 {
                Estimate::exact(on_plane_limit(c, x) * area)
            } else {
                // On the stack, not a Vec per cone simplex (16 694 of them on the random 512²
                // map; no gain was measurable end to end).
                let w: [Point<D>; D] = std::array::from_fn(|r| {
                    let row = &c.plane.rows()[r * (D + 1)..(r + 1) * (D + 1)];
                    let p = Point::<D>::from_fn(|k, _| row[k]);
                    if row[D] == 0.0 { p } else { p - x }
                });
                simplex_solid_angle(&w, &self.opts.quadrature)
            };
            (
                c.component,
                Estimate {
                    value: omega.value / area,
                    error: omega.error / area,
                    converged: omega.converged,
                } * f64::from(c.weight),
            )
        };
        let mut phi = vec![Estimate::default(); self.components];
        // Closed forms are cheap; quadrature (D ≥ 4) is worth spreading over the cores.
        let terms: Vec<(usize, Estimate)> = if D >= 4 {
            self.cones.par_iter().map(one).collect()
        } else {
            self.cones.iter().map(one).collect()
        };
        for (k, e) in terms {
            phi[k] += e;
        }
        phi
    }

    /// χ of the polyline through `points` by the keys: Φ(end) − Φ(start) + crossings.
    ///
    /// # Errors
    /// As [`ClassKeys::path_key`].
    pub fn path_chi(&self, points: &[Point<D>]) -> Result<Vec<Estimate>, ChiError> {
        let key = self.path_key(points)?;
        let (Some(p), Some(q)) = (points.first(), points.last()) else {
            return Ok(vec![Estimate::default(); self.components]);
        };
        let (a, b) = (self.potential(p), self.potential(q));
        Ok((0..self.components)
            .map(|i| Estimate {
                value: b[i].value - a[i].value + key[i] as f64,
                error: a[i].error + b[i].error,
                converged: a[i].converged && b[i].converged,
            })
            .collect())
    }
}

fn rename_edge(e: ChiError, edge: usize) -> ChiError {
    match e {
        ChiError::TouchesSingularity {
            component,
            singularity_simplex,
            distance,
            tolerance,
            ..
        } => ChiError::TouchesSingularity {
            chain_simplex: edge,
            component,
            singularity_simplex,
            distance,
            tolerance,
        },
        other => other,
    }
}
