//! An implicit uniform lattice for large grids: a bit per cell, successors generated on the
//! fly. [`crate::lattice::Lattice`] stores every edge (a CSR graph: fast to walk, about
//! 20 bytes an edge); a 62-million-cell voxel map with 26 neighbours per cell would need
//! 32 GB that way, and this needs 8 MB.
//!
//! Vertices are all cells (flat index, axis 0 fastest); blocked cells have no edges and are
//! never reached. Edge ids are `cell · moves + move`, so that per-edge data (the crossing
//! deltas) can still be keyed by edge. The edge rule is the lattice's: u → v between
//! neighbours (`Full` or `Axis`) exists iff every cell of the axis-aligned box they span is
//! free (no corner cutting); its weight is the Euclidean distance between the centres.

use chi_core::prelude::Point;

use crate::divide::Divisor;
use crate::graph::BaseGraph;
use crate::lattice::{Connectivity, LocateError, neighbour_offsets};
use crate::tiles::Tiles;

/// A cell around a vertex: its flat shift, per-axis offset and bit in the mask of the cells
/// around (see `GridGraph::around`).
type AroundCell<const D: usize> = (i64, [i64; D], u32);

/// An implicit lattice over a free-cell bitset.
///
/// ```
/// use chi_graph::prelude::*;
/// use chi_core::prelude::Point;
/// // 3 × 3 cells, the middle one blocked: the corners' diagonals past it are cut.
/// let free: Vec<bool> = (0..9).map(|c| c != 4).collect();
/// let g = LatticeBuilder::new(Point::<2>::zeros(), Point::<2>::new(3.0, 3.0), [3, 3])
///     .build_implicit(&free);
/// let corner = g.locate(&Point::<2>::new(0.5, 0.5)).unwrap();
/// let mut next: Vec<usize> = g.out_edges(corner).map(|(_, w, _)| w).collect();
/// next.sort();
/// assert_eq!(next, vec![1, 3]); // right and up; the diagonal to the centre is blocked
/// ```
#[derive(Debug, Clone)]
pub struct GridGraph<const D: usize> {
    min: Point<D>,
    h: Point<D>,
    cells: [usize; D],
    stride: [usize; D],
    free: Vec<u64>,
    free_count: usize,
    offsets: Vec<[i64; D]>,
    /// Per move: the flat shift to the target.
    shift: Vec<i64>,
    /// Per move: its weight.
    weights: Vec<f64>,
    /// Per move: the opposite move.
    mirror: Vec<usize>,
    /// Per move: the flat shifts of the cells of its box besides its two ends.
    corners: Vec<Vec<i64>>,
    /// The cells around a vertex that some move's box holds: their flat shift, per-axis
    /// offset and bit in [`GridGraph::free_around`]'s mask ([`block_bit`]: the 3^D block
    /// around the vertex in rows along axis 0, four bits a row). Empty when D ≥ 5: the moves
    /// are then tested one by one.
    around: Vec<AroundCell<D>>,
    /// The block's rows along axis 0 whose bits fall in the mask's low and high 64 bits: the
    /// flat shift of each row's first cell (o[0] = −1) and its bit within that half, so that
    /// an interior vertex reads its mask three bits at a time.
    rows: [Vec<(i64, u32)>; 2],
    /// Per move, the bits of the block its box needs free (its target and corners).
    need: Vec<u128>,
    /// The cells numbered tile by tile ([`BaseGraph::locality_index`]).
    tiles: Tiles<D>,
    /// Per axis: its cell count as a divisor, for [`GridGraph::coords`].
    div: [Divisor; D],
    /// Per axis: the largest offset of a move along it (1 for the `Full` and `Axis` moves).
    reach: [usize; D],
}

impl<const D: usize> GridGraph<D> {
    /// The lattice of `cells` cells on [min, max] with free cells `free` (flat order, axis 0
    /// fastest).
    ///
    /// # Panics
    /// If `free.len()` is not the number of cells, or there are 2³² cells or more.
    #[must_use]
    pub(crate) fn from_mask(
        min: Point<D>,
        max: Point<D>,
        cells: [usize; D],
        connectivity: Connectivity,
        free: &[bool],
    ) -> Self {
        let total: usize = cells.iter().product();
        assert_eq!(free.len(), total, "mask length");
        assert!(
            total < u32::MAX as usize,
            "lattice size {total} out of range"
        );
        // 64 cells a word, with no branch on the cell (a Warframe map is 62 M cells).
        let mut bits: Vec<u64> = free
            .chunks(64)
            .map(|run| {
                run.iter()
                    .enumerate()
                    .fold(0, |w, (i, &f)| w | u64::from(f) << i)
            })
            .collect();
        let free_count = bits.iter().map(|w| w.count_ones() as usize).sum();
        let h = Point::<D>::from_fn(|k, _| (max[k] - min[k]) / cells[k] as f64);
        let stride: [usize; D] = std::array::from_fn(|k| cells[..k].iter().product());
        let flat = |o: &[i64; D]| -> i64 {
            (0..D)
                .map(|k| o[k] * i64::try_from(stride[k]).unwrap_or(i64::MAX))
                .sum()
        };
        let offsets = neighbour_offsets::<D>(connectivity);
        let reach: [usize; D] = std::array::from_fn(|k| {
            offsets
                .iter()
                .map(|o| usize::try_from(o[k].unsigned_abs()).unwrap_or(usize::MAX))
                .max()
                .unwrap_or(0)
        });
        let shift: Vec<i64> = offsets.iter().map(flat).collect();
        let weights = offsets
            .iter()
            .map(|o| {
                (0..D)
                    .map(|k| (o[k] as f64 * h[k]).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .collect();
        let mirror = offsets
            .iter()
            .map(|o| {
                offsets
                    .iter()
                    .position(|p| (0..D).all(|k| p[k] == -o[k]))
                    .unwrap_or(usize::MAX)
            })
            .collect();
        // The box of move o: every combination of 0 or o[k] per axis, ends excluded.
        let corners = offsets
            .iter()
            .map(|o| {
                let moved: Vec<usize> = (0..D).filter(|&k| o[k] != 0).collect();
                (1..(1usize << moved.len()) - 1)
                    .map(|m| {
                        let mut c = [0i64; D];
                        for (b, &k) in moved.iter().enumerate() {
                            if m & (1 << b) != 0 {
                                c[k] = o[k];
                            }
                        }
                        flat(&c)
                    })
                    .collect()
            })
            .collect();
        let (around, need) = around_and_need(&offsets, &flat);
        let rows = if around.is_empty() {
            [Vec::new(), Vec::new()]
        } else {
            let (lo, hi): (Vec<_>, Vec<_>) = block_rows::<D>(&flat)
                .into_iter()
                .partition(|&(_, b)| b < 64);
            [lo, hi.into_iter().map(|(s, b)| (s, b - 64)).collect()]
        };
        // One word past the cells: a row's three bits are read from two words, and the last
        // row's second word is then there (a read past the end would read as blocked).
        bits.push(0);
        Self {
            min,
            h,
            cells,
            stride,
            free: bits,
            free_count,
            offsets,
            shift,
            weights,
            mirror,
            corners,
            around,
            rows,
            need,
            tiles: Tiles::new(cells),
            // (A lattice of no cells never asks for coordinates.)
            div: cells.map(|n| Divisor::new(n.max(1))),
            reach,
        }
    }

    /// The free cells among [`GridGraph::around`]'s of v (at coordinates c), as bits: one
    /// pass serves all of v's moves, whose boxes share cells (26 moves in 3-D test 98 box
    /// cells, 26 of them distinct).
    #[inline]
    fn free_around(&self, v: usize, c: &[usize; D]) -> u128 {
        let base = i64::try_from(v).unwrap_or(i64::MAX);
        let mut mask = 0u128;
        // Away from the box's faces the whole block is inside: three bits a row, from the
        // two words that hold them (a 64³ warm query spent 239 M of its 1.07 G instructions
        // here when it read the 26 cells bit by bit, callgrind).
        if (0..D).all(|k| c[k] > 0 && c[k] + 1 < self.cells[k]) {
            let half = |rows: &[(i64, u32)]| {
                let mut bits = 0u64;
                for &(s, bit) in rows {
                    #[expect(
                        clippy::cast_sign_loss,
                        clippy::cast_possible_truncation,
                        reason = "a row around an interior vertex: 0 ≤ x < cells < 2³²"
                    )]
                    let x = (base + s) as usize;
                    let (w, off) = (x / 64, x % 64);
                    let lo = self.free.get(w).copied().unwrap_or(0);
                    let hi = self.free.get(w + 1).copied().unwrap_or(0);
                    // hi << (64 − off) without the shift by 64 when off = 0.
                    let three = ((lo >> off) | ((hi << 1) << (63 - off))) & 7;
                    bits |= three << bit;
                }
                bits
            };
            let hi = if self.rows[1].is_empty() {
                0
            } else {
                half(&self.rows[1])
            };
            return u128::from(half(&self.rows[0])) | (u128::from(hi) << 64);
        }
        for &(s, o, bit) in &self.around {
            let inside = (0..D).all(|k| match o[k] {
                -1 => c[k] > 0,
                1 => c[k] + 1 < self.cells[k],
                _ => true,
            });
            if inside && usize::try_from(base + s).is_ok_and(|x| self.is_free(x)) {
                mask |= 1 << bit;
            }
        }
        mask
    }

    /// Move `m` out of v (at coordinates c), its box tested cell by cell: for lattices with
    /// more cells around a vertex than a mask holds (no [`GridGraph::around`]).
    #[inline(never)]
    fn move_by_cells(&self, v: usize, c: &[usize; D], m: usize) -> Option<(usize, usize, f64)> {
        let n = self.offsets.len();
        let base = i64::try_from(v).unwrap_or(i64::MAX);
        let o = &self.offsets[m];
        let inside = (0..D).all(|k| match o[k] {
            -1 => c[k] > 0,
            1 => c[k] + 1 < self.cells[k],
            _ => true,
        });
        if !inside {
            return None;
        }
        let free = |s: i64| usize::try_from(base + s).is_ok_and(|x| self.is_free(x));
        let t = base + self.shift[m];
        if !free(self.shift[m]) || !self.corners[m].iter().all(|&s| free(s)) {
            return None;
        }
        #[expect(
            clippy::cast_sign_loss,
            clippy::cast_possible_truncation,
            reason = "inside the lattice: 0 ≤ t < cells < 2³²"
        )]
        Some((v * n + m, t as usize, self.weights[m]))
    }

    /// Whether cell `c` (flat index) is free.
    #[inline]
    #[must_use]
    pub fn is_free(&self, c: usize) -> bool {
        self.free[c / 64] & (1 << (c % 64)) != 0
    }

    /// Number of free cells.
    #[must_use]
    pub fn free_count(&self) -> usize {
        self.free_count
    }

    /// The cell counts per axis.
    #[must_use]
    pub fn cells(&self) -> [usize; D] {
        self.cells
    }

    /// The cell size per axis.
    #[must_use]
    pub fn cell_size(&self) -> Point<D> {
        self.h
    }

    /// The lower corner of the box.
    #[must_use]
    pub fn origin(&self) -> Point<D> {
        self.min
    }

    /// Moves per cell (the neighbour count of an interior cell).
    #[must_use]
    pub fn moves(&self) -> usize {
        self.offsets.len()
    }

    /// Integer coordinates of flat cell `c`.
    #[inline]
    fn coords(&self, mut c: usize) -> [usize; D] {
        std::array::from_fn(|k| {
            let (q, i) = self.div[k].div_rem(c);
            c = q;
            i
        })
    }

    /// The vertex (cell) holding `p`; cells are half-open, the upper faces of the box belong
    /// to the last cells.
    ///
    /// # Errors
    /// [`LocateError::Outside`] or [`LocateError::Blocked`].
    pub fn locate(&self, p: &Point<D>) -> Result<usize, LocateError> {
        let flat = crate::lattice::cell_at(&self.min, &self.h, &self.cells, p)?;
        if self.is_free(flat) {
            Ok(flat)
        } else {
            Err(LocateError::Blocked(crate::lattice::show_point(p)))
        }
    }
}

/// The octile distance between the cells at integer coordinates a and b of a lattice with
/// cells of size h and `axis` (face) or full moves: the cost of the cheapest move sequence
/// on an empty lattice of cubic cells (Σ over the sorted per-axis cell differences
/// d₁ ≥ d₂ ≥ … of (√j − √(j−1))·d_j, times the cell size) — a consistent lower bound on the
/// cost to go. For `Axis` moves the Manhattan distance; for cells that are not cubic the
/// Euclidean distance between the centres.
pub(crate) fn octile_cells<const D: usize>(
    a: &[usize; D],
    b: &[usize; D],
    h: &Point<D>,
    axis: bool,
) -> f64 {
    if axis {
        return (0..D).map(|k| a[k].abs_diff(b[k]) as f64 * h[k]).sum();
    }
    // Cubic cells only: the octile form assumes one move length per axis count.
    if !(1..D).all(|k| h[k].to_bits() == h[0].to_bits()) {
        return (0..D)
            .map(|k| (a[k].abs_diff(b[k]) as f64 * h[k]).powi(2))
            .sum::<f64>()
            .sqrt();
    }
    let mut d: [usize; D] = std::array::from_fn(|k| a[k].abs_diff(b[k]));
    d.sort_unstable_by(|x, y| y.cmp(x));
    let mut sum = 0.0;
    for (j, &dj) in d.iter().enumerate() {
        let j = j as f64 + 1.0;
        sum += (j.sqrt() - (j - 1.0).sqrt()) * dj as f64;
    }
    sum * h[0]
}

impl<const D: usize> BaseGraph<D> for GridGraph<D> {
    fn vertex_count(&self) -> usize {
        self.cells.iter().product()
    }
    fn edge_count(&self) -> usize {
        self.vertex_count() * self.offsets.len()
    }
    fn position(&self, v: usize) -> Point<D> {
        let c = self.coords(v);
        Point::<D>::from_fn(|k, _| self.min[k] + (c[k] as f64 + 0.5) * self.h[k])
    }
    /// Every move slot of v; the moves that exist are those [`BaseGraph::out_edges`] yields.
    fn edges(&self, v: usize) -> std::ops::Range<usize> {
        v * self.offsets.len()..(v + 1) * self.offsets.len()
    }
    fn target(&self, e: usize) -> usize {
        let n = self.offsets.len();
        let t = i64::try_from(e / n).unwrap_or(i64::MAX) + self.shift[e % n];
        usize::try_from(t).unwrap_or(usize::MAX)
    }
    fn weight(&self, e: usize) -> f64 {
        self.weights[e % self.offsets.len()]
    }
    #[inline]
    fn out_edges(&self, v: usize) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        let c = self.coords(v);
        let n = self.offsets.len();
        let base = i64::try_from(v).unwrap_or(i64::MAX);
        let masked = !self.around.is_empty();
        let mask = if masked { self.free_around(v, &c) } else { 0 };
        // The closure stays small (one test a move) so that it is inlined into the
        // relaxation's loop: with the box-by-box case in it, it was a call a move (a 64³
        // warm query spent 0.47 G of its 1.69 G instructions in those calls, callgrind).
        (0..n).filter_map(move |m| {
            if masked {
                let need = self.need[m];
                #[expect(
                    clippy::cast_sign_loss,
                    clippy::cast_possible_truncation,
                    reason = "a free target is inside the lattice: 0 ≤ t < cells < 2³²"
                )]
                return (mask & need == need)
                    .then(|| (v * n + m, (base + self.shift[m]) as usize, self.weights[m]));
            }
            self.move_by_cells(v, &c, m)
        })
    }
    /// One mask of the cells around v, then one test a move over the moves' arrays.
    #[inline]
    fn for_each_out_edge(&self, v: usize, mut f: impl FnMut(usize, usize, f64)) {
        let c = self.coords(v);
        let n = self.offsets.len();
        if self.around.is_empty() {
            for m in 0..n {
                if let Some((e, w, we)) = self.move_by_cells(v, &c, m) {
                    f(e, w, we);
                }
            }
            return;
        }
        let mask = self.free_around(v, &c);
        let base = i64::try_from(v).unwrap_or(i64::MAX);
        let first = v * n;
        let moves = self.need.iter().zip(&self.shift).zip(&self.weights);
        for (m, ((&need, &shift), &we)) in moves.enumerate() {
            if mask & need == need {
                #[expect(
                    clippy::cast_sign_loss,
                    clippy::cast_possible_truncation,
                    reason = "a free target is inside the lattice: 0 ≤ t < cells < 2³²"
                )]
                f(first + m, (base + shift) as usize, we);
            }
        }
    }
    fn reverse(&self, e: usize) -> Option<usize> {
        let n = self.offsets.len();
        let m = self.mirror[e % n];
        (m != usize::MAX).then(|| self.target(e) * n + m)
    }
    fn for_each_predecessor(&self, v: usize, f: &mut dyn FnMut(usize, f64)) {
        // Every move has its reverse with the same weight and box: the predecessors are the
        // successors (the heuristics' backward searches call this for every vertex they close).
        self.for_each_out_edge(v, |_, u, w| f(u, w));
    }
    /// The octile distance of the lattice's moves (see `octile_cells`).
    fn octile(&self, u: usize, v: usize) -> f64 {
        octile_cells(
            &self.coords(u),
            &self.coords(v),
            &self.h,
            self.offsets.len() == 2 * D,
        )
    }
    fn locality_index(&self, v: usize) -> usize {
        self.tiles.index(&self.coords(v))
    }
    /// v's cell ± the moves' reach along each axis, clipped to the lattice, from v's
    /// coordinates alone: the edge memo asked for the positions of all 26 neighbours in
    /// 3-D, which took 11 % of a 7.7 M-cell map's k = 10 search (callgrind).
    fn neighbourhood_box(&self, v: usize) -> (Point<D>, Point<D>) {
        let c = self.coords(v);
        let at = |k: usize, i: usize| self.min[k] + (i as f64 + 0.5) * self.h[k];
        let lo = Point::<D>::from_fn(|k, _| at(k, c[k].saturating_sub(self.reach[k])));
        let hi = Point::<D>::from_fn(|k, _| {
            at(
                k,
                c[k].saturating_add(self.reach[k])
                    .min(self.cells[k].saturating_sub(1)),
            )
        });
        (lo, hi)
    }
    fn locality_len(&self) -> usize {
        self.tiles.len()
    }
}

/// The bit of the cell at offset `o` (each entry −1, 0 or 1) in the 3^D block around a
/// vertex, in rows along axis 0 of four bits each (so that no row straddles the mask's
/// halves): o[0] + 1 + 4 · Σ_{k ≥ 1} (o[k] + 1)·3^(k−1), below 128 for D ≤ 4.
fn block_bit<const D: usize>(o: &[i64; D]) -> u32 {
    let digit = |x: i64| u32::try_from(x + 1).unwrap_or(u32::MAX);
    let mut row = 0;
    for k in (1..D).rev() {
        row = 3 * row + digit(o[k]);
    }
    digit(o[0]) + 4 * row
}

/// The cells around a vertex that the boxes of `offsets`' moves hold (flat shift by `flat`,
/// per-axis offset, [`block_bit`]), and per move the bits of those cells its box needs:
/// every combination of 0 or o[k] per axis but the start. Empty for D ≥ 5, whose block's
/// rows take more than a mask's 128 bits.
fn around_and_need<const D: usize>(
    offsets: &[[i64; D]],
    flat: &impl Fn(&[i64; D]) -> i64,
) -> (Vec<AroundCell<D>>, Vec<u128>) {
    if D > 4 {
        return (Vec::new(), Vec::new());
    }
    let mut around: Vec<AroundCell<D>> = Vec::new();
    let mut need = Vec::with_capacity(offsets.len());
    for o in offsets {
        let moved: Vec<usize> = (0..D).filter(|&k| o[k] != 0).collect();
        let mut bits = 0u128;
        for m in 1..1usize << moved.len() {
            let mut c = [0i64; D];
            for (b, &k) in moved.iter().enumerate() {
                if m & (1 << b) != 0 {
                    c[k] = o[k];
                }
            }
            let bit = block_bit(&c);
            if !around.iter().any(|&(_, _, b)| b == bit) {
                around.push((flat(&c), c, bit));
            }
            bits |= 1 << bit;
        }
        need.push(bits);
    }
    (around, need)
}

/// The rows of the 3^D block along axis 0 (see [`GridGraph::rows`]): per combination of
/// offsets −1, 0, 1 on axes 1.., the flat shift (by `flat`) of its cell at o[0] = −1 and
/// its [`block_bit`].
fn block_rows<const D: usize>(flat: &impl Fn(&[i64; D]) -> i64) -> Vec<(i64, u32)> {
    let count = 3usize.pow(u32::try_from(D.saturating_sub(1)).unwrap_or(u32::MAX));
    (0..count)
        .map(|r| {
            let mut o = [0i64; D];
            o[0] = -1;
            let mut rest = r;
            for ok in o.iter_mut().skip(1) {
                #[expect(clippy::cast_possible_wrap, reason = "a base-3 digit: 0, 1 or 2")]
                let digit = (rest % 3) as i64;
                *ok = digit - 1;
                rest /= 3;
            }
            (flat(&o), block_bit(&o))
        })
        .collect()
}

impl<const D: usize> GridGraph<D> {
    /// The stride of axis k in flat indices.
    #[must_use]
    pub fn stride(&self, k: usize) -> usize {
        self.stride[k]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice_builder::LatticeBuilder;

    /// A 70 %-free random mask of `total` cells (xorshift from `seed`).
    fn random_mask(total: usize, mut x: u64) -> Vec<bool> {
        (0..total)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                x % 10 < 7
            })
            .collect()
    }

    /// Checks the implicit lattice of `cells` cells against the CSR lattice of the same mask:
    /// the same edges and weights out of every free cell through `out_edges`,
    /// `for_each_out_edge` and (reversed) `for_each_predecessor`, edge ids that name their
    /// targets and reverses.
    fn check_against_csr<const D: usize>(cells: [usize; D], conn: Connectivity, seed: u64) {
        let total: usize = cells.iter().product();
        let mask = random_mask(total, seed);
        let hi = Point::<D>::from_fn(|k, _| cells[k] as f64);
        let shape = LatticeBuilder::new(Point::<D>::zeros(), hi, cells).connectivity(conn);
        let (csr, grid) = (shape.build_from_mask(&mask), shape.build_implicit(&mask));
        for v in 0..csr.vertex_count() {
            let c = csr.cell(v);
            let mut want: Vec<(usize, u64)> = csr
                .out_edges(v)
                .map(|(_, w, wt)| (csr.cell(w), wt.to_bits()))
                .collect();
            want.sort_unstable();
            let mut walked: Vec<(usize, u64)> = grid
                .out_edges(c)
                .map(|(_, w, wt)| (w, wt.to_bits()))
                .collect();
            walked.sort_unstable();
            assert_eq!(walked, want, "out_edges of cell {c}");
            let mut called = Vec::new();
            grid.for_each_out_edge(c, |e, w, wt| called.push((e, w, wt)));
            let listed: Vec<(usize, usize, f64)> = grid.out_edges(c).collect();
            assert_eq!(called, listed, "for_each_out_edge of cell {c}");
            let mut preds = Vec::new();
            grid.for_each_predecessor(c, &mut |u, wt| preds.push((u, wt.to_bits())));
            preds.sort_unstable();
            assert_eq!(preds, want, "predecessors of cell {c}");
            for (e, w, _) in grid.out_edges(c) {
                assert_eq!(grid.target(e), w);
                let r = grid.reverse(e).unwrap();
                assert_eq!(grid.target(r), c);
                assert!(grid.out_edges(w).any(|(f, _, _)| f == r));
            }
            assert_eq!(csr.position(v), grid.position(c));
            // The box the edge memo queries holds the cell and every head (the CSR
            // lattice's box is their exact bounds), and lies within one cell of the cell.
            let (lo, hi) = grid.neighbourhood_box(c);
            let (exact_lo, exact_hi) = csr.neighbourhood_box(v);
            let p = grid.position(c);
            for k in 0..D {
                assert!(
                    lo[k] <= exact_lo[k] && exact_hi[k] <= hi[k],
                    "box of cell {c}"
                );
                assert!(p[k] - lo[k] <= 1.0 + 1e-12 && hi[k] - p[k] <= 1.0 + 1e-12);
            }
        }
    }

    /// The implicit lattice has exactly the CSR lattice's edges and weights (the CSR numbers
    /// free cells, this one all cells), on random masks in 2-D, 3-D and 4-D, both
    /// connectivities. The first axis is longer than a bitset word, so that the rows the
    /// interior mask reads three bits at a time straddle words; in 4-D the mask's rows fill
    /// both its halves.
    #[test]
    fn implicit_edges_equal_the_csr_lattice() {
        for conn in [Connectivity::Full, Connectivity::Axis] {
            check_against_csr([70, 9], conn, 0x9e37_79b9_7f4a_7c15);
            check_against_csr([6, 5, 4], conn, 0x2545_f491_4f6c_dd1d);
            check_against_csr([67, 4, 3], conn, 0x1234_5678_9abc_def1);
            check_against_csr([7, 5, 4, 3], conn, 0x0bad_5eed_0bad_5eed);
        }
    }

    /// The octile distance is the shortest path length on an empty lattice (Dijkstra).
    #[test]
    fn octile_is_the_empty_lattice_distance() {
        let cells = [7, 6, 5];
        let free = vec![true; 210];
        let (lo, hi) = (Point::<3>::zeros(), Point::<3>::new(7.0, 6.0, 5.0));
        let grid = LatticeBuilder::new(lo, hi, cells).build_implicit(&free);
        let goal = grid.locate(&Point::<3>::new(1.5, 4.5, 2.5)).unwrap();
        let d = crate::heuristic::cost_to_go(&grid, goal);
        for (v, dv) in d.iter().enumerate() {
            assert!((grid.octile(v, goal) - dv).abs() < 1e-12, "cell {v}");
        }
    }
}

/// A lattice stored either way: as a CSR graph ([`crate::lattice::Lattice`]: every edge in
/// arrays, vertices numbered over the free cells; fastest to search) or implicitly
/// ([`GridGraph`]: a bit per cell, vertices numbered over all cells; for lattices whose
/// edges would not fit in memory). The planner picks by size.
#[derive(Debug, Clone)]
pub enum AnyLattice<const D: usize> {
    /// Edges in arrays.
    Csr(crate::lattice::Lattice<D>),
    /// Edges generated on the fly.
    Implicit(GridGraph<D>),
}

impl<const D: usize> AnyLattice<D> {
    /// The vertex holding `p`.
    ///
    /// # Errors
    /// [`LocateError::Outside`] or [`LocateError::Blocked`].
    pub fn locate(&self, p: &Point<D>) -> Result<usize, LocateError> {
        match self {
            AnyLattice::Csr(l) => l.locate(p),
            AnyLattice::Implicit(g) => g.locate(p),
        }
    }

    /// Where vertex v sits.
    #[must_use]
    pub fn position(&self, v: usize) -> Point<D> {
        match self {
            AnyLattice::Csr(l) => l.position(v),
            AnyLattice::Implicit(g) => g.position(v),
        }
    }

    /// Number of free cells (the vertices a search can reach).
    #[must_use]
    pub fn free_count(&self) -> usize {
        match self {
            AnyLattice::Csr(l) => l.vertex_count(),
            AnyLattice::Implicit(g) => g.free_count(),
        }
    }

    /// Number of vertex ids (CSR: the free cells; implicit: every cell), the length of a
    /// per-vertex table.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        match self {
            AnyLattice::Csr(l) => l.vertex_count(),
            AnyLattice::Implicit(g) => BaseGraph::vertex_count(g),
        }
    }

    /// Number of edges: stored (CSR), or move slots (implicit).
    #[must_use]
    pub fn edge_count(&self) -> usize {
        match self {
            AnyLattice::Csr(l) => l.edge_count(),
            AnyLattice::Implicit(g) => g.edge_count(),
        }
    }

    /// The lower corner of the box, the cell size and the cell counts per axis.
    #[must_use]
    pub fn geometry(&self) -> (Point<D>, Point<D>, [usize; D]) {
        match self {
            AnyLattice::Csr(l) => (l.origin(), l.cell_size(), l.cells()),
            AnyLattice::Implicit(g) => (g.origin(), g.cell_size(), g.cells()),
        }
    }

    /// Whether the cell with flat index `c` (axis 0 fastest, as [`AnyLattice::cell_free`]
    /// numbers them) is free.
    #[inline]
    #[must_use]
    pub fn is_free(&self, c: usize) -> bool {
        match self {
            AnyLattice::Csr(l) => l.is_free(c),
            AnyLattice::Implicit(g) => g.is_free(c),
        }
    }

    /// Whether the cell with per-axis indices `idx` is free (false outside the box).
    #[must_use]
    pub fn cell_free(&self, idx: [usize; D]) -> bool {
        let (_, _, cells) = self.geometry();
        let mut flat = 0usize;
        for k in (0..D).rev() {
            if idx[k] >= cells[k] {
                return false;
            }
            flat = flat * cells[k] + idx[k];
        }
        match self {
            AnyLattice::Csr(l) => l.is_free(flat),
            AnyLattice::Implicit(g) => g.is_free(flat),
        }
    }

    /// The CSR lattice, if it is one.
    #[must_use]
    pub fn as_csr(&self) -> Option<&crate::lattice::Lattice<D>> {
        match self {
            AnyLattice::Csr(l) => Some(l),
            AnyLattice::Implicit(_) => None,
        }
    }
}

/// Either storage as one graph, each call dispatched on the storage. A search over it pays
/// a branch per call; the planner matches on the storage once and searches the lattice
/// inside instead.
impl<const D: usize> BaseGraph<D> for AnyLattice<D> {
    fn vertex_count(&self) -> usize {
        AnyLattice::vertex_count(self)
    }
    fn edge_count(&self) -> usize {
        AnyLattice::edge_count(self)
    }
    fn position(&self, v: usize) -> Point<D> {
        AnyLattice::position(self, v)
    }
    fn edges(&self, v: usize) -> std::ops::Range<usize> {
        match self {
            AnyLattice::Csr(l) => l.edges(v),
            AnyLattice::Implicit(g) => g.edges(v),
        }
    }
    fn target(&self, e: usize) -> usize {
        match self {
            AnyLattice::Csr(l) => l.target(e),
            AnyLattice::Implicit(g) => g.target(e),
        }
    }
    fn weight(&self, e: usize) -> f64 {
        match self {
            AnyLattice::Csr(l) => l.weight(e),
            AnyLattice::Implicit(g) => g.weight(e),
        }
    }
    fn out_edges(&self, v: usize) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        match self {
            AnyLattice::Csr(l) => Either::Left(l.out_edges(v)),
            AnyLattice::Implicit(g) => Either::Right(g.out_edges(v)),
        }
    }
    fn for_each_out_edge(&self, v: usize, f: impl FnMut(usize, usize, f64)) {
        match self {
            AnyLattice::Csr(l) => l.for_each_out_edge(v, f),
            AnyLattice::Implicit(g) => g.for_each_out_edge(v, f),
        }
    }
    fn out_arrays(&self, v: usize) -> Option<(&[u32], &[f64])> {
        match self {
            AnyLattice::Csr(l) => l.out_arrays(v),
            AnyLattice::Implicit(_) => None,
        }
    }
    fn reverse(&self, e: usize) -> Option<usize> {
        match self {
            AnyLattice::Csr(l) => l.reverse(e),
            AnyLattice::Implicit(g) => g.reverse(e),
        }
    }
    fn for_each_predecessor(&self, v: usize, f: &mut dyn FnMut(usize, f64)) {
        match self {
            AnyLattice::Csr(l) => l.for_each_predecessor(v, f),
            AnyLattice::Implicit(g) => g.for_each_predecessor(v, f),
        }
    }
    fn octile(&self, u: usize, v: usize) -> f64 {
        match self {
            AnyLattice::Csr(l) => l.octile(u, v),
            AnyLattice::Implicit(g) => g.octile(u, v),
        }
    }
    fn locality_index(&self, v: usize) -> usize {
        match self {
            AnyLattice::Csr(l) => l.locality_index(v),
            AnyLattice::Implicit(g) => g.locality_index(v),
        }
    }
    fn locality_len(&self) -> usize {
        match self {
            AnyLattice::Csr(l) => l.locality_len(),
            AnyLattice::Implicit(g) => g.locality_len(),
        }
    }
    fn neighbourhood_box(&self, v: usize) -> (Point<D>, Point<D>) {
        match self {
            AnyLattice::Csr(l) => l.neighbourhood_box(v),
            AnyLattice::Implicit(g) => g.neighbourhood_box(v),
        }
    }
}

/// One of two iterators of the same items.
enum Either<A, B> {
    Left(A),
    Right(B),
}

impl<T, A: Iterator<Item = T>, B: Iterator<Item = T>> Iterator for Either<A, B> {
    type Item = T;
    #[inline]
    fn next(&mut self) -> Option<T> {
        match self {
            Either::Left(a) => a.next(),
            Either::Right(b) => b.next(),
        }
    }
}
