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

/// A class delta: (component, count), ascending by component, no zeros.
type Delta = Vec<(usize, i64)>;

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
}

impl<'a, const D: usize> Smoother<'a, D> {
    /// A smoother for paths on `lattice` with `keys` and the obstacles `set`; `time_weight`
    /// for space-time lattices; `rounds` of relaxation after the shortcuts.
    pub(crate) fn new(
        lattice: &'a AnyLattice<D>,
        keys: &'a ClassKeys<D>,
        set: &'a ObstacleSet,
        time_weight: Option<f64>,
        rounds: usize,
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

    /// The class delta of the move a → b; `None` if it meets a singularity.
    fn delta(&self, a: &Point<D>, b: &Point<D>) -> Option<Delta> {
        let mut out: Vec<Crossing> = Vec::new();
        self.keys.edge_crossings(a, b, &mut out).ok()?;
        Some(canonical(
            out.iter().map(|c| (c.component, i64::from(c.delta))),
        ))
    }

    /// The summed class delta of the moves of `path`; `None` if one meets a singularity.
    fn path_delta(&self, path: &[Point<D>]) -> Option<Delta> {
        let mut all = Vec::new();
        for w in path.windows(2) {
            all.extend(self.delta(&w[0], &w[1])?);
        }
        Some(canonical(all.into_iter()))
    }

    /// Whether the move a → b is allowed: its cells free, the exact obstacle test passed,
    /// and in space-time one lattice step at most per spatial axis.
    fn move_free(&self, a: &Point<D>, b: &Point<D>) -> bool {
        let sd = self.sd();
        let lift =
            |p: &Point<D>| -> [f64; 3] { std::array::from_fn(|k| if k < sd { p[k] } else { 0.0 }) };
        if self.time_weight.is_none() {
            return self.cells_free(a, b, None) && !self.set.segment_blocked(lift(a), lift(b));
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
    /// inside each piece it lies in one cell, and at each cut in the cells around the cut.
    fn cells_free(&self, a: &Point<D>, b: &Point<D>, t: Option<f64>) -> bool {
        let sd = self.sd();
        let mut cuts = vec![0.0, 1.0];
        for k in 0..sd {
            let (g0, g1) = (
                (a[k] - self.origin[k]) / self.h[k],
                (b[k] - self.origin[k]) / self.h[k],
            );
            if (g1 - g0).abs() < ON_PLANE {
                continue;
            }
            let (lo, hi) = (g0.min(g1), g0.max(g1));
            let mut p = lo.floor() + 1.0;
            while p < hi {
                cuts.push((p - g0) / (g1 - g0));
                p += 1.0;
            }
        }
        cuts.sort_by(f64::total_cmp);
        let at = |s: f64| -> Point<D> { a + (b - a) * s };
        cuts.iter().all(|&s| self.point_free(&at(s), true, t))
            && cuts
                .windows(2)
                .filter(|w| w[1] - w[0] > 1e-12)
                .all(|w| self.point_free(&at(0.5 * (w[0] + w[1])), false, t))
    }

    /// Whether the cells holding `x` are free: the one cell of its open box, or (`closed`)
    /// every cell whose closed box holds it (up to 2^D on a grid corner).
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "cell indices, range-checked against the cell counts"
    )]
    fn point_free(&self, x: &Point<D>, closed: bool, t: Option<f64>) -> bool {
        let sd = self.sd();
        // Per axis the one or two cell indices, as [low, high].
        let mut choices = [[0usize; 2]; D];
        for (k, c) in choices.iter_mut().enumerate().take(sd) {
            let g = (x[k] - self.origin[k]) / self.h[k];
            let r = g.round();
            let (lo, hi) = if closed && (g - r).abs() <= ON_PLANE {
                (r - 1.0, r)
            } else {
                (g.floor(), g.floor())
            };
            // A cell outside the box (the segment meets the workspace boundary) is not free.
            if !(lo >= 0.0 && hi < self.cells[k] as f64) {
                return false;
            }
            *c = [lo as usize, hi as usize];
        }
        let mut idx = [0usize; D];
        if let Some(t) = t {
            let g = (t - self.origin[D - 1]) / self.h[D - 1];
            if !(g >= 0.0 && g < self.cells[D - 1] as f64) {
                return false;
            }
            idx[D - 1] = g.floor() as usize;
        }
        (0..1usize << sd).all(|bits| {
            for (k, c) in choices.iter().enumerate().take(sd) {
                idx[k] = c[(bits >> k) & 1];
            }
            self.lattice.cell_free(idx)
        })
    }

    /// `path` shortened within its class (see the module docs). A path whose own moves
    /// cannot be given a delta is returned as it is.
    pub(crate) fn smooth(&self, path: &[Point<D>]) -> Vec<Point<D>> {
        if path.len() < 3 || self.path_delta(path).is_none() {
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

    /// Whether the shortcut of path[i..=j] is allowed: free moves, the same class delta, no
    /// longer.
    fn shortcut_ok(&self, p: &[Point<D>], deltas: &[Delta], i: usize, j: usize) -> bool {
        let q = self.shortcut(p, i, j);
        if self.cost(&q) > self.cost(&p[i..=j]) + 1e-12 {
            return false;
        }
        if !q.windows(2).all(|w| self.move_free(&w[0], &w[1])) {
            return false;
        }
        let old = canonical(deltas[i..j].iter().flatten().copied());
        self.path_delta(&q).is_some_and(|d| d == old)
    }

    /// One greedy pass: from each point, the farthest later point a shortcut reaches
    /// (doubling the span while it succeeds, then bisecting).
    fn shortcuts(&self, p: &[Point<D>]) -> Vec<Point<D>> {
        let n = p.len();
        if n < 3 {
            return p.to_vec();
        }
        let deltas: Vec<Delta> = p
            .windows(2)
            .map(|w| self.delta(&w[0], &w[1]).unwrap_or_default())
            .collect();
        let mut out = vec![p[0]];
        let mut i = 0;
        while i < n - 1 {
            let mut good = i + 1;
            let mut bad = n;
            let mut span = 2;
            while good < n - 1 {
                let j = (i + span).min(n - 1);
                if self.shortcut_ok(p, &deltas, i, j) {
                    good = j;
                    span *= 2;
                } else {
                    bad = j;
                    break;
                }
            }
            while bad - good > 1 {
                let m = good + (bad - good) / 2;
                if self.shortcut_ok(p, &deltas, i, m) {
                    good = m;
                } else {
                    bad = m;
                }
            }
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
                let Some(old) = self.path_delta(&[a, x, b]) else {
                    continue;
                };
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
                        && self.path_delta(&[a, y, b]).is_some_and(|d| d == old)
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

/// Entries summed per component, zeros dropped, ascending by component.
fn canonical(entries: impl Iterator<Item = (usize, i64)>) -> Delta {
    let mut v: Vec<(usize, i64)> = entries.collect();
    v.sort_unstable_by_key(|&(c, _)| c);
    let mut out: Delta = Vec::with_capacity(v.len());
    for (c, n) in v {
        match out.last_mut() {
            Some(last) if last.0 == c => last.1 += n,
            _ => out.push((c, n)),
        }
    }
    out.retain(|&(_, n)| n != 0);
    out
}
