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

mod cells;
use cells::Cells;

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

/// What a smoothed path is checked against: the lattice (its free cells and geometry), the
/// class keys and the obstacles.
pub(crate) struct Smoother<'a, const D: usize> {
    keys: &'a ClassKeys<D>,
    set: &'a ObstacleSet,
    /// Space-time scenes: the time weight of a move's cost; the last axis is time.
    time_weight: Option<f64>,
    /// Rounds of continuous relaxation after the shortcuts (`query.smooth_rounds`).
    rounds: usize,
    /// The cell size per axis.
    h: Point<D>,
    /// Which cells are free, and which a segment meets.
    cells: Cells<'a, D>,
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
        let spatial = if time_weight.is_some() { D - 1 } else { D };
        Self {
            keys,
            set,
            time_weight,
            rounds,
            h: lattice.geometry().1,
            cells: Cells::new(lattice, spatial),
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
    fn same_class(&self, new: &[Point<D>], old: &[Point<D>], scratch: &mut Scratch<D>) -> bool {
        let (mut lo, mut hi) = (new[0], new[0]);
        for x in new.iter().chain(old) {
            lo = lo.inf(x);
            hi = hi.sup(x);
        }
        let near = &mut scratch.near;
        near.clear();
        self.keys.components_meeting((&lo, &hi), near);
        if near.is_empty() {
            return true;
        }
        if near.len() <= FEW_COMPONENTS {
            // Each component's own simplices, for every move.
            return near.iter().all(|&c| {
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
        let buf = &mut scratch.crossings;
        buf.clear();
        let mut sum = |path: &[Point<D>], sign: i32| -> bool {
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
        if !(sum(new, 1) && sum(old, -1)) {
            return false;
        }
        buf.sort_unstable_by_key(|c| c.component);
        buf.chunk_by(|x, y| x.component == y.component)
            .all(|run| run.iter().map(|c| i64::from(c.delta)).sum::<i64>() == 0)
    }

    /// Whether the move a → b is allowed: its cells free, the exact obstacle test passed,
    /// and in space-time one lattice step at most per spatial axis.
    fn move_free(&self, a: &Point<D>, b: &Point<D>) -> bool {
        self.move_free_from(a, b, false)
    }

    /// [`Smoother::move_free`], where `ends_free` says that the cells around a and b are
    /// known to be free (static scenes: both are points of the path being smoothed, each a
    /// free cell's centre or the end of a move that passed the test).
    fn move_free_from(&self, a: &Point<D>, b: &Point<D>, ends_free: bool) -> bool {
        let sd = self.sd();
        let lift =
            |p: &Point<D>| -> [f64; 3] { std::array::from_fn(|k| if k < sd { p[k] } else { 0.0 }) };
        if self.time_weight.is_none() {
            let cells = if ends_free {
                self.cells.between_free(a, b, None)
            } else {
                self.cells.segment_free(a, b, None)
            };
            return cells && (self.cells_suffice || !self.set.segment_blocked(lift(a), lift(b)));
        }
        let (t0, t1) = (a[sd], b[sd]);
        (0..sd).all(|k| (b[k] - a[k]).abs() <= self.h[k] * (1.0 + 1e-9))
            && self.cells.segment_free(a, b, Some(t0))
            && self.cells.segment_free(a, b, Some(t1))
            && !self
                .set
                .segment_blocked_during((lift(a), t0), (lift(b), t1))
    }

    /// `path` shortened within its class (see the module docs). A lattice path's moves are
    /// search edges, each with a class delta; were one without (it met a singularity), every
    /// change replacing it would fail the class test, which counts the replaced moves too.
    pub(crate) fn smooth(&self, path: &[Point<D>]) -> Vec<Point<D>> {
        if path.len() < 3 {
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
    fn shortcut_ok(
        &self,
        p: &[Point<D>],
        pre: &Prefix,
        (i, j): (usize, usize),
        scratch: &mut Scratch<D>,
    ) -> bool {
        // The static shortcut is one segment, on the stack.
        let segment = [p[i], p[j]];
        let spaced;
        let q: &[Point<D>] = if self.time_weight.is_none() {
            &segment
        } else {
            spaced = self.shortcut(p, i, j);
            &spaced
        };
        let new_cost = self.cost(q);
        let old_cost = pre.cost[j] - pre.cost[i];
        if new_cost > old_cost + 1e-9
            || (new_cost > old_cost - 1e-9 && new_cost > self.cost(&p[i..=j]) + 1e-12)
        {
            return false;
        }
        // The moves first: most shortcuts that fail meet a blocked cell. Then the class
        // against the piece's straight runs (static scenes; in space-time every point has
        // its time).
        let static_ends = self.time_weight.is_none();
        if !q
            .windows(2)
            .all(|w| self.move_free_from(&w[0], &w[1], static_ends))
        {
            return false;
        }
        if self.time_weight.is_some() {
            return self.same_class(q, &p[i..=j], scratch);
        }
        let mut piece = std::mem::take(&mut scratch.piece);
        pre.piece_into(p, i, j, &mut piece);
        let same = self.same_class(q, &piece, scratch);
        scratch.piece = piece;
        same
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
        let mut scratch = Scratch::default();
        let mut ok = |i: usize, j: usize| self.shortcut_ok(p, &pre, (i, j), &mut scratch);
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
        let mut scratch = Scratch::default();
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
                        && self.same_class(&[a, y, b], &[a, x, b], &mut scratch)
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

/// Buffers reused across the checks of one pass (a check runs thousands of times a path).
#[derive(Default)]
struct Scratch<const D: usize> {
    /// The piece a shortcut replaces.
    piece: Vec<Point<D>>,
    /// The components near a loop.
    near: Vec<usize>,
    /// The crossings of a loop's moves.
    crossings: Vec<Crossing>,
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

    /// The piece p[i..=j] as the polyline through its ends and the corners between, into
    /// `out` (cleared first).
    fn piece_into<const D: usize>(
        &self,
        p: &[Point<D>],
        i: usize,
        j: usize,
        out: &mut Vec<Point<D>>,
    ) {
        out.clear();
        out.push(p[i]);
        let mut m = self.corner[i];
        while m < j {
            out.push(p[m]);
            m = self.corner[m];
        }
        out.push(p[j]);
    }
}
