//! Which lattice cells a segment meets: smoothing's cell test.
//!
//! A segment is allowed only if every cell whose *closed* box it meets is free. Between cell
//! centres this is the lattice's no-corner-cutting rule: a diagonal move through a grid
//! corner meets the four cells around the corner. A coordinate within [`ON_PLANE`] cells of
//! a grid plane counts as on it, so that the cells on both sides are met.
//!
//! Two walks give the same answer:
//!
//! * [`Cells::segment_free`], the one smoothing runs: a grid traversal (Amanatides and Woo)
//!   that steps a flat cell index from plane crossing to plane crossing and tests one bit
//!   per cell entered; only where two planes are crossed at one point (a grid corner) does
//!   it look at the cells around that point;
//! * [`Cells::segment_free_by_cuts`], the definition made executable: the segment cut at
//!   every plane crossing, the cells around each cut (every closed box holding the point)
//!   and around both ends tested from their coordinates. The traversal falls back to it for
//!   a segment lying along a grid plane, and the tests compare the two on random segments.

use chi_core::prelude::Point;
use chi_graph::prelude::AnyLattice;

/// How close (in cells) a coordinate must be to a grid plane to count as on it: the cells
/// on both sides are then met.
pub(super) const ON_PLANE: f64 = 1e-9;

/// A lattice's cells as smoothing sees them: the box's geometry and which cells are free.
/// In space-time the last axis is time and a test is at one time's cells.
pub(super) struct Cells<'a, const D: usize> {
    lattice: &'a AnyLattice<D>,
    origin: Point<D>,
    h: Point<D>,
    /// The cell counts per axis.
    counts: [usize; D],
    /// Flat-index steps per axis (axis 0 fastest).
    stride: [usize; D],
    /// Spatial axes: D, or D − 1 in space-time.
    spatial: usize,
}

impl<'a, const D: usize> Cells<'a, D> {
    /// The cells of `lattice`, of which the first `spatial` axes are space (the rest, if
    /// any, is time).
    pub(super) fn new(lattice: &'a AnyLattice<D>, spatial: usize) -> Self {
        let (origin, h, counts) = lattice.geometry();
        let mut stride = [1usize; D];
        for k in 1..D {
            stride[k] = stride[k - 1] * counts[k - 1];
        }
        Self {
            lattice,
            origin,
            h,
            counts,
            stride,
            spatial,
        }
    }

    /// The time axis's cell index of time `t`, or `None` outside the box (static: 0).
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "a cell index, range-checked against the cell count"
    )]
    fn time_cell(&self, t: Option<f64>) -> Option<usize> {
        let Some(t) = t else { return Some(0) };
        let g = (t - self.origin[D - 1]) / self.h[D - 1];
        (g >= 0.0 && g < self.counts[D - 1] as f64).then(|| g.floor() as usize)
    }

    /// Whether every cell whose closed box meets the spatial segment a → b is free (at time
    /// `t` in space-time): the traversal of the module docs.
    pub(super) fn segment_free(&self, a: &Point<D>, b: &Point<D>, t: Option<f64>) -> bool {
        self.point_free(a, t) && self.between_free(a, b, t) && self.point_free(b, t)
    }

    /// [`Cells::segment_free`] but for the cells around a and b, which the caller knows to
    /// be free (some of them may be tested all the same).
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        clippy::cast_possible_wrap,
        reason = "cell indices, range-checked against the cell counts"
    )]
    pub(super) fn between_free(&self, a: &Point<D>, b: &Point<D>, t: Option<f64>) -> bool {
        let sd = self.spatial;
        let Some(tc) = self.time_cell(t) else {
            return false;
        };
        // Per axis: the grid coordinate of a, the direction, the cell the walk is in, the
        // plane ahead, how many planes the segment crosses before b, and where (as
        // fractions of the segment, unbounded) the planes just ahead and just behind lie,
        // with the fraction of ON_PLANE cells.
        let mut g0 = [0.0; D];
        let mut inv = [0.0; D];
        let mut dir = [0isize; D];
        let mut cell = [0isize; D];
        let mut plane = [0.0; D];
        let mut left = [0usize; D];
        let mut ahead = [f64::INFINITY; D];
        let mut behind = [f64::NEG_INFINITY; D];
        let mut tol = [0.0; D];
        for k in 0..sd {
            g0[k] = (a[k] - self.origin[k]) / self.h[k];
            let g1 = (b[k] - self.origin[k]) / self.h[k];
            let d = g1 - g0[k];
            if d.abs() < ON_PLANE {
                // Along a grid plane the cells on both sides are met all the way.
                if (g0[k] - g0[k].round()).abs() <= ON_PLANE {
                    return self.segment_free_by_cuts(a, b, t);
                }
                cell[k] = g0[k].floor() as isize;
                continue;
            }
            let last;
            (plane[k], dir[k], last) = if d > 0.0 {
                (g0[k].floor() + 1.0, 1, g1.ceil() - 1.0)
            } else {
                (g0[k].ceil() - 1.0, -1, g1.floor() + 1.0)
            };
            // The planes strictly between the ends: from `plane` to `last`.
            left[k] = ((last - plane[k]) * dir[k] as f64 + 1.0).max(0.0) as usize;
            // The first piece's cell: below the first plane crossed upwards, above it
            // downwards. It holds a, whose cells are tested apart.
            cell[k] = plane[k] as isize - isize::from(dir[k] > 0);
            inv[k] = 1.0 / d;
            tol[k] = ON_PLANE * inv[k].abs();
            ahead[k] = (plane[k] - g0[k]) * inv[k];
            behind[k] = (plane[k] - dir[k] as f64 - g0[k]) * inv[k];
        }
        let mut flat = if sd < D { tc * self.stride[D - 1] } else { 0 };
        for (c, stride) in cell[..sd].iter().zip(&self.stride) {
            flat += *c as usize * stride;
        }
        for _ in 0..left.iter().sum::<usize>() {
            // The next crossing: the nearest plane ahead among the axes with planes left.
            let mut k = usize::MAX;
            let mut s = f64::INFINITY;
            for j in 0..sd {
                if left[j] > 0 && ahead[j] < s {
                    (k, s) = (j, ahead[j]);
                }
            }
            cell[k] += dir[k];
            if cell[k] < 0 || cell[k] as usize >= self.counts[k] {
                return false;
            }
            flat = flat.wrapping_add_signed(dir[k] * self.stride[k] as isize);
            // A corner: another axis is on a plane here too (within ON_PLANE of the plane
            // just ahead of it or just behind). The cells around the point are then tested
            // from its coordinates; otherwise the cell entered is the only new one.
            let corner = (0..sd).any(|j| {
                j != k && ((ahead[j] - s).abs() <= tol[j] || (s - behind[j]).abs() <= tol[j])
            });
            let free = if corner {
                self.point_free(&(a + (b - a) * s), t)
            } else {
                self.lattice.is_free(flat)
            };
            if !free {
                return false;
            }
            left[k] -= 1;
            behind[k] = s;
            plane[k] += dir[k] as f64;
            ahead[k] = (plane[k] - g0[k]) * inv[k];
        }
        true
    }

    /// The same test as [`Cells::segment_free`] by the definition: the cells around a,
    /// around b and around every point where the segment crosses a grid plane. Inside the
    /// piece between two cuts the segment lies in one cell, which is among the cells around
    /// either end of the piece. The cuts are visited in order by merging each axis's
    /// crossings.
    pub(super) fn segment_free_by_cuts(&self, a: &Point<D>, b: &Point<D>, t: Option<f64>) -> bool {
        let sd = self.spatial;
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
    /// within [`ON_PLANE`] of a grid plane counts as on it), at time `t` in space-time.
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "cell indices, range-checked against the cell counts"
    )]
    pub(super) fn point_free(&self, x: &Point<D>, t: Option<f64>) -> bool {
        let sd = self.spatial;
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
            if !(lo >= 0.0 && hi < self.counts[k] as f64) {
                return false;
            }
            idx[k] = lo as usize;
        }
        if sd < D {
            let Some(tc) = self.time_cell(t) else {
                return false;
            };
            idx[D - 1] = tc;
        }
        // Every subset of the two-sided axes, stepped to their upper cell.
        let flat: usize = (0..D).map(|k| idx[k] * self.stride[k]).sum();
        let mut sub = two;
        loop {
            let up: usize = (0..sd)
                .filter(|&k| sub >> k & 1 == 1)
                .map(|k| self.stride[k])
                .sum();
            if !self.lattice.is_free(flat + up) {
                return false;
            }
            if sub == 0 {
                return true;
            }
            sub = (sub - 1) & two;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use chi_graph::prelude::LatticeBuilder;

    /// A 2-D lattice of `n` × `n` unit cells with the blocked cells `blocked` (x, y).
    fn lattice(n: usize, blocked: &[(usize, usize)]) -> AnyLattice<2> {
        let mask: Vec<bool> = (0..n * n)
            .map(|c| !blocked.contains(&(c % n, c / n)))
            .collect();
        #[expect(clippy::cast_precision_loss, reason = "a small test lattice")]
        let max = Point::<2>::new(n as f64, n as f64);
        AnyLattice::Implicit(
            LatticeBuilder::new(Point::<2>::zeros(), max, [n, n]).build_implicit(&mask),
        )
    }

    #[test]
    fn a_diagonal_through_a_corner_meets_the_four_cells_around_it() {
        // (0.5, 0.5) → (1.5, 1.5) passes the corner (1, 1): the cells (1, 0) and (0, 1)
        // touch it there, so either blocked refuses the move (no corner cutting).
        for cell in [(1, 0), (0, 1)] {
            let l = lattice(3, &[cell]);
            let c = Cells::new(&l, 2);
            let (a, b) = (Point::<2>::new(0.5, 0.5), Point::<2>::new(1.5, 1.5));
            assert!(!c.segment_free(&a, &b, None));
            assert!(!c.segment_free_by_cuts(&a, &b, None));
        }
        // Off the corner by a tenth of a cell it meets (1, 0) but not (0, 1).
        let (a, b) = (Point::<2>::new(0.6, 0.5), Point::<2>::new(1.6, 1.5));
        let c01 = lattice(3, &[(0, 1)]);
        assert!(Cells::new(&c01, 2).segment_free(&a, &b, None));
        let c10 = lattice(3, &[(1, 0)]);
        assert!(!Cells::new(&c10, 2).segment_free(&a, &b, None));
    }

    #[test]
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_precision_loss,
        reason = "small random test coordinates"
    )]
    fn the_traversal_agrees_with_the_cut_by_cut_test_on_random_segments() {
        // Random maps (a quarter of the cells blocked) and random segments: between cell
        // centres (many through grid corners), between arbitrary points, along grid planes
        // and leaving the box. The two walks must agree on every one.
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        let n = 12;
        let (mut refused, mut total) = (0, 0);
        for _ in 0..40 {
            let blocked: Vec<(usize, usize)> = (0..n * n / 4)
                .map(|_| ((rnd() % n as u64) as usize, (rnd() % n as u64) as usize))
                .collect();
            let l = lattice(n, &blocked);
            let c = Cells::new(&l, 2);
            for m in 0..500 {
                let coord = |r: u64| -> f64 {
                    match m % 4 {
                        0 => (r % n as u64) as f64 + 0.5,
                        1 => (r % (4 * n as u64)) as f64 * 0.25,
                        2 => (r % (n as u64 + 1)) as f64,
                        _ => (r % 1_000_000) as f64 * 1e-6 * (n as f64 + 2.0) - 1.0,
                    }
                };
                let a = Point::<2>::new(coord(rnd()), coord(rnd()));
                let mut b = Point::<2>::new(coord(rnd()), coord(rnd()));
                if m % 7 == 0 {
                    b[0] = a[0];
                }
                let fast = c.segment_free(&a, &b, None);
                assert_eq!(
                    fast,
                    c.segment_free_by_cuts(&a, &b, None),
                    "{a:?} → {b:?} on {blocked:?}"
                );
                refused += usize::from(!fast);
                total += 1;
            }
        }
        // Both answers occur often: the comparison is not between two constant answers.
        assert!(
            refused > total / 10 && refused < total * 9 / 10,
            "{refused} / {total}"
        );
    }
}
