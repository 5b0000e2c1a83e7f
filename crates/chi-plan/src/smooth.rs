//! The shortest path within a class (`query.smooth`).
//!
//! A lattice path zig-zags: around one disc of radius 30 the two cheapest 8-connected paths
//! are 7 % longer than the true shortest paths of their classes. Smoothing shortens each
//! returned path without leaving its class. Every change replaces a piece of the path by
//! another with the same ends, and is kept only if
//!
//! * **it is collision-free**: every cell whose closed box the new moves meet is free in
//!   the lattice (for a move between cell centres this is the lattice's own no-corner-cutting
//!   rule), *and* each new segment passes the exact segment test of the obstacles (the
//!   robot ball swept along it meets none), whatever the scene's collision rule — a
//!   smoothed path leaves the cell centres, where only the exact test can vouch for it;
//! * **its class delta is the piece's**: the crossing counts of the new moves with the
//!   spanning chains, summed per component, equal those of the moves they replace — an
//!   exact integer comparison (chi-core's predicates), so the class key cannot change;
//! * **it is no longer** (by the lattice's cost of a move).
//!
//! The steps: greedy any-angle shortcuts between path points (from each point, the farthest
//! later point it can reach, found by doubling then bisection), then, if asked
//! (`query.smooth_rounds`, default 0), rounds of a continuous relaxation: segments split at
//! their midpoints so that the path can bend around curved obstacles, each interior point
//! moved towards the midpoint of its neighbours as far as the checks allow, and shortcuts
//! again to drop the points no longer needed.
//!
//! **Space-time scenes** keep one point per lattice time, each at its time: a shortcut from
//! point i to point j moves the points between them onto the straight line in space and
//! time, and relaxation moves points in space only. Every step between consecutive times
//! must stay within one cell per spatial axis (the lattice's speed limit), its cells free at
//! both times, and it must pass the exact moving-obstacle test. Time therefore stays
//! monotone and no move is faster than the lattice allows.

use chi_core::prelude::{ClassKeys, Crossing, Point};
use chi_graph::prelude::AnyLattice;
use obstacles::ObstacleSet;

/// Greedy shortcut passes over the lattice path (a second pass shortened the 16³ scene's ten
/// paths by 0.1 % more and doubled the time).
const SHORTCUT_PASSES: usize = 1;

/// Up to this many components near a shortcut, its class is compared per component (each
/// component's simplices against every move); beyond, per move (each move's candidate
/// simplices, the exact tests for the near components only).
const FEW_COMPONENTS: usize = 4;

/// Sweeps of point moves per relaxation round.
const SWEEPS: usize = 2;

/// The fractions of the way to the neighbours' midpoint a point tries, largest first.
const STEPS: [f64; 4] = [1.0, 0.5, 0.25, 0.125];

/// Segments longer than this many cells (in the largest cell size) are split at their
/// midpoints between rounds (static scenes).
const SPLIT_CELLS: f64 = 2.0;

/// How close (in cells) a coordinate must be to a grid plane to count as on it: the cells
/// on both sides are then met.
const ON_PLANE: f64 = 1e-9;

/// What a smoothed path is checked against: the lattice (its free cells and geometry), the
/// class keys and the obstacles.
pub(crate) struct Smoother<'a, const D: usize> {
    lattice: &'a AnyLattice<D>,
    keys: &'a ClassKeys<D>,
    set: &'a ObstacleSet,
    /// Space-time scenes: the time weight of a move's cost; the last axis is time.
    time_weight: Option<f64>,
    /// Rounds of continuous relaxation after the shortcuts (`query.smooth_rounds`).
    rounds: usize,
    origin: Point<D>,
    h: Point<D>,
    cells: [usize; D],
    /// Whether free cells already imply the exact obstacle test (see [`cells_imply_exact`]).
    cells_suffice: bool,
}

impl<'a, const D: usize> Smoother<'a, D> {
    /// A smoother for paths on `lattice` with `keys` and the obstacles `set`; `time_weight`
    /// for space-time lattices; `rounds` of relaxation after the shortcuts; `cells_suffice`
    /// when free cells imply the exact obstacle test ([`cells_imply_exact`], static only).
    pub(crate) fn new(
        lattice: &'a AnyLattice<D>,
        keys: &'a ClassKeys<D>,
        set: &'a ObstacleSet,
        time_weight: Option<f64>,
        rounds: usize,
        cells_suffice: bool,
    ) -> Self {
        let (origin, h, cells) = lattice.geometry();
        Self {
            lattice,
            keys,
            set,
            time_weight,
            rounds,
            origin,
            h,
            cells,
            cells_suffice,
        }
    }

    /// Spatial coordinates.
    fn sd(&self) -> usize {
        if self.time_weight.is_some() { D - 1 } else { D }
    }

    /// The cost of the move a → b as the lattice weighs an edge: its length, and in
    /// space-time √(|Δx|² + (time weight · Δt)²).
    pub(crate) fn move_cost(&self, a: &Point<D>, b: &Point<D>) -> f64 {
        let d = b - a;
        match self.time_weight {
            None => d.norm(),
            Some(w) => {
                let sd = D - 1;
                let space: f64 = (0..sd).map(|k| d[k] * d[k]).sum();
                (space + (w * d[sd]).powi(2)).sqrt()
            }
        }
    }

    /// The cost of a path.
    pub(crate) fn cost(&self, path: &[Point<D>]) -> f64 {
        path.windows(2).map(|w| self.move_cost(&w[0], &w[1])).sum()
    }

    /// Whether the polylines `new` and `old`, with the same ends, are in one class: the
    /// closed loop `new` − `old` crosses the spanning chain of every component a net zero
    /// times (an exact integer comparison), and no move meets a singularity. Only the
    /// components meeting the bounding box of both are visited: for the others the net
    /// count is zero anyway (`ClassKeys::components_meeting` says why), and none of them
    /// comes within the touch tolerance of a move.
    fn same_class(&self, new: &[Point<D>], old: &[Point<D>]) -> bool {
        let (mut lo, mut hi) = (new[0], new[0]);
        for x in new.iter().chain(old) {
            lo = lo.inf(x);
            hi = hi.sup(x);
        }
        let mut near = Vec::new();
        self.keys.components_meeting((&lo, &hi), &mut near);
        if near.is_empty() {
            return true;
        }
        if near.len() <= FEW_COMPONENTS {
            // Each component's own simplices, for every move.
            return near.into_iter().all(|c| {
                let count = |path: &[Point<D>]| -> Option<i64> {
                    path.windows(2).try_fold(0i64, |n, w| {
                        Some(n + i64::from(self.keys.component_crossings(&w[0], &w[1], c).ok()?))
                    })
                };
                matches!((count(new), count(old)), (Some(x), Some(y)) if x == y)
            });
        }
        // Many: each move's candidates once, the exact tests for the near components only.
        let keep = |c: usize| near.binary_search(&c).is_ok();
        let mut buf: Vec<Crossing> = Vec::new();
        let sum = |path: &[Point<D>], sign: i32, buf: &mut Vec<Crossing>| -> bool {
            path.windows(2).all(|w| {
                let from = buf.len();
                let ok = self
                    .keys
                    .edge_crossings_where(&w[0], &w[1], keep, buf)
                    .is_ok();
                for c in &mut buf[from..] {
                    c.delta *= sign;
                }
                ok
            })
        };
        if !(sum(new, 1, &mut buf) && sum(old, -1, &mut buf)) {
            return false;
        }
        buf.sort_unstable_by_key(|c| c.component);
        buf.chunk_by(|x, y| x.component == y.component)
            .all(|run| run.iter().map(|c| i64::from(c.delta)).sum::<i64>() == 0)
    }

    /// Whether every move of `path` can be given a class delta (none meets a singularity).
    fn moves_ok(&self, path: &[Point<D>]) -> bool {
        let mut near = Vec::new();
        path.windows(2).all(|w| {
            near.clear();
            let (lo, hi) = (w[0].inf(&w[1]), w[0].sup(&w[1]));
            self.keys.components_meeting((&lo, &hi), &mut near);
            near.iter()
                .all(|&c| self.keys.component_crossings(&w[0], &w[1], c).is_ok())
        })
    }

    /// Whether the move a → b is allowed: its cells free, the exact obstacle test passed,
    /// and in space-time one lattice step at most per spatial axis.
    fn move_free(&self, a: &Point<D>, b: &Point<D>) -> bool {
        let sd = self.sd();
        let lift =
            |p: &Point<D>| -> [f64; 3] { std::array::from_fn(|k| if k < sd { p[k] } else { 0.0 }) };
        if self.time_weight.is_none() {
            return self.cells_free(a, b, None)
                && (self.cells_suffice || !self.set.segment_blocked(lift(a), lift(b)));
        }
        let (t0, t1) = (a[sd], b[sd]);
        (0..sd).all(|k| (b[k] - a[k]).abs() <= self.h[k] * (1.0 + 1e-9))
            && self.cells_free(a, b, Some(t0))
            && self.cells_free(a, b, Some(t1))
            && !self
                .set
                .segment_blocked_during((lift(a), t0), (lift(b), t1))
    }

    /// Whether every cell whose closed box meets the spatial segment a → b is a free lattice
    /// cell (at time `t` in space-time). The segment is cut where it crosses grid planes:
    /// inside each piece it lies in one cell, and at each cut in the cells around the cut
    /// (its closed-box cells, which hold the pieces on both sides). The cuts are visited in
    /// order by merging each axis's crossings (no allocation).
    fn cells_free(&self, a: &Point<D>, b: &Point<D>, t: Option<f64>) -> bool {
        let sd = self.sd();
        // Per axis: the grid coordinates of the ends, the next plane crossed and its step.
        let mut g0 = [0.0; D];
        let mut g1 = [0.0; D];
        let mut plane = [0.0; D];
        let mut step = [0.0; D];
        let mut next = [f64::INFINITY; D];
        for k in 0..sd {
            g0[k] = (a[k] - self.origin[k]) / self.h[k];
            g1[k] = (b[k] - self.origin[k]) / self.h[k];
            if (g1[k] - g0[k]).abs() < ON_PLANE {
                continue;
            }
            // The planes strictly between the ends, from a's side.
            (plane[k], step[k]) = if g1[k] > g0[k] {
                (g0[k].floor() + 1.0, 1.0)
            } else {
                (g0[k].ceil() - 1.0, -1.0)
            };
            if (plane[k] - g0[k]) * step[k] > 0.0 && (g1[k] - plane[k]) * step[k] > 0.0 {
                next[k] = (plane[k] - g0[k]) / (g1[k] - g0[k]);
            }
        }
        let at = |s: f64| -> Point<D> { a + (b - a) * s };
        if !self.point_free(&at(0.0), t) {
            return false;
        }
        loop {
            let (k, s) = (0..sd)
                .map(|k| (k, next[k]))
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .filter(|&(_, s)| s < 1.0)
                .unwrap_or((usize::MAX, 1.0));
            // The piece from the last cut to this one lies in one cell, which is among the
            // cells around either end: the closed tests at the cuts cover it.
            if !self.point_free(&at(s), t) {
                return false;
            }
            if k == usize::MAX {
                return true;
            }
            plane[k] += step[k];
            next[k] = if (g1[k] - plane[k]) * step[k] > 0.0 {
                (plane[k] - g0[k]) / (g1[k] - g0[k])
            } else {
                f64::INFINITY
            };
        }
    }

    /// Whether every cell whose closed box holds `x` is free (up to 2^D on a grid corner;
    /// within [`ON_PLANE`] of a grid plane counts as on it).
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "cell indices, range-checked against the cell counts"
    )]
    fn point_free(&self, x: &Point<D>, t: Option<f64>) -> bool {
        let sd = self.sd();
        // Per axis the lower cell index; `two` marks the axes where the point is on a grid
        // plane (within ON_PLANE), whose cells on both sides hold it.
        let mut idx = [0usize; D];
        let mut two = 0u32;
        for k in 0..sd {
            let g = (x[k] - self.origin[k]) / self.h[k];
            let r = g.round();
            let (lo, hi) = if (g - r).abs() <= ON_PLANE {
                two |= 1 << k;
                (r - 1.0, r)
            } else {
                (g.floor(), g.floor())
            };
            // A cell outside the box (the segment meets the workspace boundary) is not free.
            if !(lo >= 0.0 && hi < self.cells[k] as f64) {
                return false;
            }
            idx[k] = lo as usize;
        }
        if let Some(t) = t {
            let g = (t - self.origin[D - 1]) / self.h[D - 1];
            if !(g >= 0.0 && g < self.cells[D - 1] as f64) {
                return false;
            }
            idx[D - 1] = g.floor() as usize;
        }
        // Every subset of the two-sided axes, stepped to their upper cell.
        let mut sub = two;
        loop {
            let cell: [usize; D] = std::array::from_fn(|k| idx[k] + usize::from(sub >> k & 1 == 1));
            if !self.lattice.cell_free(cell) {
                return false;
            }
            if sub == 0 {
                return true;
            }
            sub = (sub - 1) & two;
        }
    }

    /// `path` shortened within its class (see the module docs). A path whose own moves
    /// cannot be given a delta is returned as it is.
    pub(crate) fn smooth(&self, path: &[Point<D>]) -> Vec<Point<D>> {
        if path.len() < 3 || !self.moves_ok(path) {
            return path.to_vec();
        }
        let mut p = path.to_vec();
        for _ in 0..SHORTCUT_PASSES {
            p = self.shortcuts(&p);
        }
        for _ in 0..self.rounds {
            if self.time_weight.is_none() {
                p = self.split(&p);
            }
            let moved = self.relax(&mut p);
            p = self.shortcuts(&p);
            if !moved {
                break;
            }
        }
        p
    }

    /// The points replacing path[i..=j] by a shortcut: the segment (static), or the points
    /// at path[i..=j]'s times on the straight space-time line (space-time).
    fn shortcut(&self, p: &[Point<D>], i: usize, j: usize) -> Vec<Point<D>> {
        if self.time_weight.is_none() {
            return vec![p[i], p[j]];
        }
        let sd = D - 1;
        let (t0, t1) = (p[i][sd], p[j][sd]);
        p[i..=j]
            .iter()
            .map(|q| {
                let s = if t1 > t0 {
                    (q[sd] - t0) / (t1 - t0)
                } else {
                    0.0
                };
                let mut x = p[i] + (p[j] - p[i]) * s;
                x[sd] = q[sd];
                x
            })
            .collect()
    }

    /// Whether the shortcut of path[i..=j] is allowed: no longer (against the prefix sums of
    /// the move costs; near a tie the piece's own sum decides), free moves, the same class.
    fn shortcut_ok(&self, p: &[Point<D>], pre: &Prefix, i: usize, j: usize) -> bool {
        let q = self.shortcut(p, i, j);
        let new_cost = self.cost(&q);
        let old_cost = pre.cost[j] - pre.cost[i];
        if new_cost > old_cost + 1e-9
            || (new_cost > old_cost - 1e-9 && new_cost > self.cost(&p[i..=j]) + 1e-12)
        {
            return false;
        }
        // The moves first: most shortcuts that fail meet a blocked cell. Then the class
        // against the piece's straight runs (static scenes; in space-time every point has
        // its time).
        q.windows(2).all(|w| self.move_free(&w[0], &w[1]))
            && if self.time_weight.is_none() {
                self.same_class(&q, &pre.piece(p, i, j))
            } else {
                self.same_class(&q, &p[i..=j])
            }
    }

    /// One greedy pass: from each point, the farthest later point a shortcut reaches. The
    /// search doubles the span while shortcuts succeed, then bisects; on a static lattice it
    /// runs over the path's corners first, then over the points of the straight run after
    /// the farthest corner reached.
    fn shortcuts(&self, p: &[Point<D>]) -> Vec<Point<D>> {
        let n = p.len();
        if n < 3 {
            return p.to_vec();
        }
        let pre = Prefix::new(self, p);
        // Indices of the corners (and both ends), ascending.
        let corners: Vec<usize> = (0..n)
            .filter(|&m| m == 0 || m == n - 1 || pre.corner[m - 1] == m)
            .collect();
        let ok = |i: usize, j: usize| self.shortcut_ok(p, &pre, i, j);
        let mut out = vec![p[0]];
        let mut i = 0;
        while i < n - 1 {
            let good = if self.time_weight.is_none() {
                // Candidates: the next point (a lattice move, kept as it is), then the
                // corners after i.
                let r = corners.partition_point(|&c| c <= i);
                let cand = |t: usize| if t == 0 { i + 1 } else { corners[r + t - 1] };
                let count = corners.len() - r + 1;
                let (g, b) = farthest(0, count, |t| ok(i, cand(t)));
                // Then the points between the farthest corner reached and the next.
                let hi = if b < count { cand(b) } else { n };
                farthest(cand(g), hi, |j| ok(i, j)).0
            } else {
                farthest(i + 1, n, |j| ok(i, j)).0
            };
            if good == i + 1 {
                out.push(p[good]);
            } else {
                out.extend(self.shortcut(p, i, good).into_iter().skip(1));
            }
            i = good;
        }
        out
    }

    /// Segments longer than [`SPLIT_CELLS`] cells split at their midpoints (the halves'
    /// deltas sum to the whole's, and their cells are the whole's).
    fn split(&self, p: &[Point<D>]) -> Vec<Point<D>> {
        let cell = self.h.iter().copied().fold(0.0, f64::max);
        let mut out = vec![p[0]];
        for w in p.windows(2) {
            if (w[1] - w[0]).norm() > SPLIT_CELLS * cell {
                out.push((w[0] + w[1]) * 0.5);
            }
            out.push(w[1]);
        }
        out
    }

    /// Sweeps moving each interior point towards its neighbours' midpoint (time kept in
    /// space-time) as far as the checks allow; whether any point moved.
    fn relax(&self, p: &mut [Point<D>]) -> bool {
        let mut any = false;
        for _ in 0..SWEEPS {
            let mut moved = false;
            for m in 1..p.len().saturating_sub(1) {
                let (a, x, b) = (p[m - 1], p[m], p[m + 1]);
                let before = self.move_cost(&a, &x) + self.move_cost(&x, &b);
                let mut target = (a + b) * 0.5;
                if self.time_weight.is_some() {
                    target[D - 1] = x[D - 1];
                }
                for s in STEPS {
                    let y = x + (target - x) * s;
                    if self.move_cost(&a, &y) + self.move_cost(&y, &b) >= before - 1e-12 {
                        continue;
                    }
                    if self.move_free(&a, &y)
                        && self.move_free(&y, &b)
                        && self.same_class(&[a, y, b], &[a, x, b])
                    {
                        p[m] = y;
                        moved = true;
                        break;
                    }
                }
            }
            any |= moved;
            if !moved {
                break;
            }
        }
        any
    }
}

/// The farthest k in [lo, hi) that `reach` accepts, `lo` taken as accepted, with the first
/// refused one (or `hi`): doubling the step from `lo` while `reach` holds, then bisecting.
/// Assumes that `reach` holds up to some k and fails after it (as a greedy search does).
fn farthest(lo: usize, hi: usize, mut reach: impl FnMut(usize) -> bool) -> (usize, usize) {
    let (mut good, mut bad) = (lo, hi);
    let mut step = 1;
    while good + 1 < hi {
        let k = (lo + step).min(hi - 1);
        if reach(k) {
            good = k;
            step *= 2;
        } else {
            bad = k;
            break;
        }
    }
    while bad - good > 1 {
        let m = good + (bad - good) / 2;
        if reach(m) {
            good = m;
        } else {
            bad = m;
        }
    }
    (good, bad)
}

/// Whether, on a static lattice, "every cell whose closed box meets the segment is free"
/// implies that the exact obstacle test passes: the robot is a point, every obstacle is an
/// occupancy map whose voxels are the lattice's cells (the same origin and edge in every
/// axis of the lattice), and each occupied voxel's cell is blocked. Then an occupied voxel's
/// closed box that met the segment would be a blocked cell's box, which the cell test
/// refuses, so the exact test is not run (on a map it is most of the smoothing's time).
pub(crate) fn cells_imply_exact<const D: usize>(
    lattice: &AnyLattice<D>,
    set: &ObstacleSet,
) -> bool {
    let (origin, h, cells) = lattice.geometry();
    if D > 3 || set.robot_radius() != 0.0 {
        return false;
    }
    set.obstacles().iter().all(|o| {
        let obstacles::Shape::Voxels(m) = o.shape() else {
            return false;
        };
        let (mo, dims) = (m.origin(), m.dims());
        #[expect(clippy::float_cmp, reason = "the same grid, bit for bit")]
        let aligned = (0..D).all(|k| mo[k] == origin[k] && m.voxel_size() == h[k])
            && (D..3).all(|k| dims[k] == 1);
        aligned
            && m.occupied().iter().all(|&i| {
                let c = [
                    i % dims[0],
                    (i / dims[0]) % dims[1],
                    i / (dims[0] * dims[1]),
                ];
                // A voxel beyond the lattice's box: the cell test refuses leaving the box.
                (0..D).any(|k| c[k] >= cells[k])
                    || !lattice.cell_free(std::array::from_fn(|k| c[k]))
            })
    })
}

/// A path's move costs, summed from its start, and where its straight runs end.
struct Prefix {
    /// cost[i]: the cost of the moves before point i.
    cost: Vec<f64>,
    /// corner[i]: the first point after i where the path turns (its move into and out of
    /// it differ, bit for bit), or the last point. A piece of the path is the polyline
    /// through its corners: a run of one repeated lattice move is one segment over the same
    /// points, with the same cells and crossings, and fewer moves to count.
    corner: Vec<usize>,
}

impl Prefix {
    fn new<const D: usize>(sm: &Smoother<'_, D>, p: &[Point<D>]) -> Self {
        let n = p.len();
        let mut cost = vec![0.0; n];
        for (m, w) in p.windows(2).enumerate() {
            cost[m + 1] = cost[m] + sm.move_cost(&w[0], &w[1]);
        }
        let mut corner = vec![n - 1; n];
        for m in (1..n.saturating_sub(1)).rev() {
            let turns = (p[m] - p[m - 1]) != (p[m + 1] - p[m]);
            corner[m - 1] = if turns { m } else { corner[m] };
        }
        Self { cost, corner }
    }

    /// The piece p[i..=j] as the polyline through its ends and the corners between.
    fn piece<const D: usize>(&self, p: &[Point<D>], i: usize, j: usize) -> Vec<Point<D>> {
        let mut out = vec![p[i]];
        let mut m = self.corner[i];
        while m < j {
            out.push(p[m]);
            m = self.corner[m];
        }
        out.push(p[j]);
        out
    }
}
