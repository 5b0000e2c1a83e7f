//! A uniform D-dimensional lattice of cells, its free cells as graph vertices.
//!
//! Cell size h = (max − min)/cells per axis; cell i has centre min + (i + ½)h. Vertices are
//! the free cells. An edge u → v joins neighbours (`full`: the 3^D − 1 cells sharing at least
//! a corner; `axis`: the 2D face neighbours) and exists iff every cell of the axis-aligned
//! box spanned by u and v is free (no corner cutting); its weight is the Euclidean distance
//! between the centres.

use chi_core::prelude::Point;
use rayon::prelude::*;

use crate::graph::{BaseGraph, CsrGraph};
use crate::lattice_builder::LatticeBuilder;

/// Which neighbours a cell has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Connectivity {
    /// All 3^D − 1 cells that share at least a corner.
    Full,
    /// The 2D cells that share a face.
    Axis,
}

/// Why a point has no lattice vertex.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LocateError {
    /// The point lies outside the lattice's box.
    #[error("point {0} lies outside the workspace")]
    Outside(String),
    /// The cell holding the point is not free.
    #[error("point {0} lies in a blocked cell")]
    Blocked(String),
}

/// A lattice graph: a [`CsrGraph`] over the free cells plus the cell bookkeeping.
///
/// ```
/// use chi_graph::prelude::*;
/// use chi_core::prelude::Point;
/// // 4 × 4 cells on [0, 4]², the centre 2 × 2 blocked.
/// let lat = Lattice::<2>::new(Point::<2>::zeros(), Point::<2>::new(4.0, 4.0), [4, 4], Connectivity::Full,
///     |c| !(1.0..3.0).contains(&c.x) || !(1.0..3.0).contains(&c.y));
/// assert_eq!(lat.vertex_count(), 12);
/// assert!(lat.locate(&Point::<2>::new(2.0, 2.0)).is_err());
/// ```
#[derive(Debug, Clone)]
pub struct Lattice<const D: usize> {
    graph: CsrGraph<D>,
    min: Point<D>,
    h: Point<D>,
    cells: [usize; D],
    cell_of: Vec<u32>,
    vertex_of: Vec<u32>,
    /// For a spatial lattice, its moves (for the octile distance); `None` for space-time.
    moves: Option<Connectivity>,
}

const NONE: u32 = u32::MAX;

/// An exact edge rule: whether the edge between two cell centres is free.
pub(crate) type EdgeRule<'a, const D: usize> = &'a (dyn Fn(&Point<D>, &Point<D>) -> bool + Sync);

impl<const D: usize> Lattice<D> {
    /// Builds the lattice; `free(centre)` decides each cell (evaluated in parallel), edges by
    /// the box rule. Shorthand for [`LatticeBuilder`]`::new(min, max, cells)` with
    /// `connectivity`, then `build(free)`; the builder also makes space-time lattices,
    /// lattices with an exact edge rule and implicit ones.
    ///
    /// # Panics
    /// If a cell count is zero or the lattice has 2³² cells or more.
    pub fn new(
        min: Point<D>,
        max: Point<D>,
        cells: [usize; D],
        connectivity: Connectivity,
        free: impl Fn(&Point<D>) -> bool + Sync,
    ) -> Self {
        LatticeBuilder::new(min, max, cells)
            .connectivity(connectivity)
            .build(free)
    }

    /// What every [`LatticeBuilder`] build comes to: spatial moves of `connectivity`, or
    /// with `time_weight` the space-time moves, over the free cells of `mask`, edges by
    /// the box rule or `edge_free`.
    pub(crate) fn assemble(
        min: Point<D>,
        max: Point<D>,
        cells: [usize; D],
        connectivity: Connectivity,
        time_weight: Option<f64>,
        mask: &[bool],
        edge_free: Option<EdgeRule<'_, D>>,
    ) -> Self {
        match time_weight {
            None => {
                let offsets = neighbour_offsets::<D>(connectivity);
                let mut lat =
                    Self::build_with(min, max, cells, &offsets, &[1.0; D], mask, edge_free);
                lat.moves = Some(connectivity);
                lat
            }
            Some(w) => {
                let (offsets, metric) = space_time_moves::<D>(connectivity, w);
                Self::build_with(min, max, cells, &offsets, &metric, mask, edge_free)
            }
        }
    }

    /// The box rule, or `edge_free` between free cells when given.
    #[expect(
        clippy::too_many_lines,
        reason = "one pass: vertices, weights, the box masks or the edge table, the CSR"
    )]
    fn build_with(
        min: Point<D>,
        max: Point<D>,
        cells: [usize; D],
        offsets: &[[i64; D]],
        metric: &[f64; D],
        mask: &[bool],
        edge_free: Option<EdgeRule<'_, D>>,
    ) -> Self {
        let total: usize = cells.iter().product();
        assert_eq!(mask.len(), total, "mask length");
        let h = Point::<D>::from_fn(|k, _| (max[k] - min[k]) / cells[k] as f64);
        let mut vertex_of = vec![NONE; total];
        let mut cell_of = Vec::new();
        for (c, free) in mask.iter().enumerate() {
            if *free {
                vertex_of[c] = u32::try_from(cell_of.len()).unwrap_or(NONE);
                cell_of.push(u32::try_from(c).unwrap_or(NONE));
            }
        }
        let weights: Vec<f64> = offsets
            .iter()
            .map(|o| {
                (0..D)
                    .map(|k| (o[k] as f64 * h[k] * metric[k]).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .collect();
        let positions: Vec<Point<D>> = cell_of
            .iter()
            .map(|&c| {
                let idx = unflatten(c as usize, &cells);
                Point::<D>::from_fn(|k, _| min[k] + (idx[k] as f64 + 0.5) * h[k])
            })
            .collect();
        let stride: [usize; D] = std::array::from_fn(|k| cells[..k].iter().product());
        let blocks = block_masks(mask, &cells, &stride);
        // Per offset: which block pattern its box is (bit k: it moves along axis k), and the
        // flat shift from the cell to the box's lowest corner.
        let shapes: Vec<(usize, i64)> = offsets
            .iter()
            .map(|o| {
                let pattern = (0..D).filter(|&k| o[k] != 0).map(|k| 1 << k).sum();
                let low = (0..D)
                    .filter(|&k| o[k] < 0)
                    .map(|k| o[k] * i64::try_from(stride[k]).unwrap_or(i64::MAX))
                    .sum();
                (pattern, low)
            })
            .collect();
        // Per offset: the flat shift to the target.
        let shift: Vec<i64> = offsets
            .iter()
            .map(|o| {
                (0..D)
                    .map(|k| o[k] * i64::try_from(stride[k]).unwrap_or(i64::MAX))
                    .sum()
            })
            .collect();
        // A cell's centre, for the edge rule.
        let centre = |c: usize| {
            let idx = unflatten(c, &cells);
            Point::<D>::from_fn(|k, _| min[k] + (idx[k] as f64 + 0.5) * h[k])
        };
        // The flat target of offset `oi` from flat cell `flat` (at per-axis indices `base`),
        // if inside the lattice.
        let target_of = |flat: usize, base: &[usize; D], oi: usize| -> Option<usize> {
            let inside = (0..D).all(|k| match offsets[oi][k] {
                -1 => base[k] > 0,
                1 => base[k] + 1 < cells[k],
                _ => true,
            });
            let t = i64::try_from(flat).ok()? + shift[oi];
            inside.then(|| usize::try_from(t).ok()).flatten()
        };
        // An exact edge rule is evaluated once per undirected edge: for the offsets whose
        // first non-zero entry is positive; the reverse edge reads the same answer.
        let mirror: Vec<Option<usize>> = offsets
            .iter()
            .map(|o| offsets.iter().position(|p| (0..D).all(|k| p[k] == -o[k])))
            .collect();
        let forward: Vec<bool> = offsets
            .iter()
            .map(|o| o.iter().find(|&&x| x != 0).is_some_and(|&x| x > 0))
            .collect();
        let n_off = offsets.len();
        let table: Option<Vec<bool>> = edge_free.map(|f| {
            (0..cell_of.len() * n_off)
                .into_par_iter()
                .map(|i| {
                    let (v, oi) = (i / n_off, i % n_off);
                    let from = cell_of[v] as usize;
                    (forward[oi] || mirror[oi].is_none())
                        && target_of(from, &unflatten(from, &cells), oi)
                            .is_some_and(|t| vertex_of[t] != NONE && f(&centre(from), &centre(t)))
                })
                .collect()
        });
        let graph = CsrGraph::from_successors_par(positions, |v, out| {
            let flat = cell_of[v] as usize;
            // The cell's indices once, for all its offsets (a division per axis).
            let base = unflatten(flat, &cells);
            for oi in 0..n_off {
                let Some(target) = target_of(flat, &base, oi) else {
                    continue;
                };
                let open = match &table {
                    // The target is in range, so the whole box is: one read decides it.
                    None => {
                        let (pattern, low) = shapes[oi];
                        let corner = i64::try_from(flat).unwrap_or(i64::MAX) + low;
                        usize::try_from(corner).is_ok_and(|c| blocks[pattern][c])
                    }
                    Some(table) => {
                        let t = vertex_of[target];
                        t != NONE
                            && match mirror[oi] {
                                Some(m) if !forward[oi] => table[t as usize * n_off + m],
                                _ => table[v * n_off + oi],
                            }
                    }
                };
                if open {
                    out.push((vertex_of[target] as usize, weights[oi]));
                }
            }
        });
        Self {
            graph,
            min,
            h,
            cells,
            cell_of,
            vertex_of,
            moves: None,
        }
    }

    /// The vertex whose cell holds `p` (cells are half-open, the upper faces of the box
    /// belong to the last cells).
    ///
    /// # Errors
    /// [`LocateError::Outside`] or [`LocateError::Blocked`].
    pub fn locate(&self, p: &Point<D>) -> Result<usize, LocateError> {
        let flat = cell_at(&self.min, &self.h, &self.cells, p)?;
        match self.vertex_of[flat] {
            NONE => Err(LocateError::Blocked(show_point(p))),
            v => Ok(v as usize),
        }
    }

    /// The flat cell index of a vertex.
    #[must_use]
    pub fn cell(&self, v: usize) -> usize {
        self.cell_of[v] as usize
    }

    /// The cell size per axis.
    #[must_use]
    pub fn cell_size(&self) -> Point<D> {
        self.h
    }

    /// The cell counts per axis.
    #[must_use]
    pub fn cells(&self) -> [usize; D] {
        self.cells
    }

    /// The lower corner of the box.
    #[must_use]
    pub fn origin(&self) -> Point<D> {
        self.min
    }

    /// Whether cell `c` (flat index, axis 0 fastest) is free.
    #[inline]
    #[must_use]
    pub fn is_free(&self, c: usize) -> bool {
        self.vertex_of[c] != NONE
    }

    /// The underlying graph.
    #[must_use]
    pub fn graph(&self) -> &CsrGraph<D> {
        &self.graph
    }
}

/// A point's coordinates, for messages.
pub(crate) fn show_point<const D: usize>(p: &Point<D>) -> String {
    format!("{:?}", p.iter().collect::<Vec<_>>())
}

/// The flat index of the cell holding `p` in the lattice of `cells` cells of size `h` from
/// `min` (cells are half-open; the upper faces of the box belong to the last cells).
///
/// # Errors
/// [`LocateError::Outside`] for a point outside the box (or not finite).
pub(crate) fn cell_at<const D: usize>(
    min: &Point<D>,
    h: &Point<D>,
    cells: &[usize; D],
    p: &Point<D>,
) -> Result<usize, LocateError> {
    let mut flat = 0usize;
    for k in (0..D).rev() {
        let x = (p[k] - min[k]) / h[k];
        if !x.is_finite() || x < 0.0 || x > cells[k] as f64 {
            return Err(LocateError::Outside(show_point(p)));
        }
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "x is finite, in [0, cells]"
        )]
        let i = (x.floor() as usize).min(cells[k] - 1);
        flat = flat * cells[k] + i;
    }
    Ok(flat)
}

/// The moves of a space-time lattice — one step forward in time, to the same cell or a
/// spatial neighbour — and its metric (time weighted by `time_weight`).
fn space_time_moves<const D: usize>(
    spatial: Connectivity,
    time_weight: f64,
) -> (Vec<[i64; D]>, [f64; D]) {
    let mut offsets: Vec<[i64; D]> = neighbour_offsets::<D>(spatial)
        .into_iter()
        .filter(|o| o[D - 1] == 0)
        .collect();
    offsets.push([0; D]);
    for o in &mut offsets {
        o[D - 1] = 1;
    }
    let mut metric = [1.0; D];
    metric[D - 1] = time_weight;
    (offsets, metric)
}

/// `free(centre)` of every cell, in flat order, evaluated in parallel.
///
/// # Panics
/// If a cell count is zero or there are 2³² cells or more.
pub fn free_mask<const D: usize>(
    min: &Point<D>,
    max: &Point<D>,
    cells: &[usize; D],
    free: impl Fn(&Point<D>) -> bool + Sync,
) -> Vec<bool> {
    let total: usize = cells.iter().product();
    assert!(
        total > 0 && total < NONE as usize,
        "lattice size {total} out of range"
    );
    let h = Point::<D>::from_fn(|k, _| (max[k] - min[k]) / cells[k] as f64);
    (0..total)
        .into_par_iter()
        .map(|c| {
            let idx = unflatten(c, cells);
            free(&Point::<D>::from_fn(|k, _| {
                min[k] + (idx[k] as f64 + 0.5) * h[k]
            }))
        })
        .collect()
}

fn unflatten<const D: usize>(mut flat: usize, cells: &[usize; D]) -> [usize; D] {
    let mut idx = [0; D];
    for k in 0..D {
        idx[k] = flat % cells[k];
        flat /= cells[k];
    }
    idx
}

pub(crate) fn neighbour_offsets<const D: usize>(c: Connectivity) -> Vec<[i64; D]> {
    let mut out = Vec::new();
    match c {
        Connectivity::Axis => {
            for k in 0..D {
                for s in [-1, 1] {
                    let mut o = [0; D];
                    o[k] = s;
                    out.push(o);
                }
            }
        }
        Connectivity::Full => {
            let n = 3usize.pow(u32::try_from(D).unwrap_or(0));
            for i in 0..n {
                let mut r = i;
                let o: [i64; D] = std::array::from_fn(|_| {
                    let d = i64::try_from(r % 3).unwrap_or(0) - 1;
                    r /= 3;
                    d
                });
                if o.iter().any(|&x| x != 0) {
                    out.push(o);
                }
            }
        }
    }
    out
}

/// Block masks for the no-corner-cutting rule: `blocks[p][c]` is true iff every cell of the
/// box with lowest corner c and extent 2 along the axes in bit set p (1 along the others) is
/// free. Each is one AND of a smaller block with its shift, so an edge test is one read.
fn block_masks<const D: usize>(
    mask: &[bool],
    cells: &[usize; D],
    stride: &[usize; D],
) -> Vec<Vec<bool>> {
    let total = mask.len();
    let mut blocks: Vec<Vec<bool>> = vec![mask.to_vec()];
    for p in 1usize..(1 << D) {
        let k = p.trailing_zeros() as usize;
        let prev = &blocks[p & !(1 << k)];
        let next: Vec<bool> = (0..total)
            .map(|c| {
                // The neighbour along axis k must exist (not past the last cell).
                let i = (c / stride[k]) % cells[k];
                prev[c] && i + 1 < cells[k] && prev[c + stride[k]]
            })
            .collect();
        blocks.push(next);
    }
    blocks
}

impl<const D: usize> BaseGraph<D> for Lattice<D> {
    fn vertex_count(&self) -> usize {
        self.graph.vertex_count()
    }
    fn edge_count(&self) -> usize {
        self.graph.edge_count()
    }
    fn position(&self, v: usize) -> Point<D> {
        self.graph.position(v)
    }
    fn edges(&self, v: usize) -> std::ops::Range<usize> {
        self.graph.edges(v)
    }
    fn target(&self, e: usize) -> usize {
        self.graph.target(e)
    }
    fn weight(&self, e: usize) -> f64 {
        self.graph.weight(e)
    }
    fn out_edges(&self, v: usize) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        self.graph.out_edges(v)
    }
    #[inline]
    fn out_arrays(&self, v: usize) -> Option<(&[u32], &[f64])> {
        self.graph.out_arrays(v)
    }
    fn reverse(&self, e: usize) -> Option<usize> {
        self.graph.reverse(e)
    }
    fn for_each_predecessor(&self, v: usize, f: &mut dyn FnMut(usize, f64)) {
        self.graph.for_each_predecessor(v, f);
    }
    /// The octile distance of the lattice's moves; straight-line for a space-time lattice.
    fn octile(&self, u: usize, v: usize) -> f64 {
        match self.moves {
            Some(conn) => crate::grid::octile_cells(
                &unflatten(self.cell(u), &self.cells),
                &unflatten(self.cell(v), &self.cells),
                &self.h,
                conn == Connectivity::Axis,
            ),
            None => (self.position(u) - self.position(v)).norm(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Edges against the definition, by brute force: u → v exists iff every cell of the box
    /// they span is free — on random masks, for full, axis and space-time connectivity.
    #[test]
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        clippy::cast_possible_wrap,
        reason = "small non-negative cell indices"
    )]
    fn edges_follow_the_no_corner_cutting_rule() {
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut coin = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x % 10 < 7
        };
        let cells = [5, 4, 6];
        let total: usize = cells.iter().product();
        for round in 0..6 {
            let mask: Vec<bool> = (0..total).map(|_| coin()).collect();
            let (min, max) = (Point::<3>::zeros(), Point::<3>::new(5.0, 4.0, 6.0));
            let lat = match round % 3 {
                0 => LatticeBuilder::new(min, max, cells).build_from_mask(&mask),
                1 => LatticeBuilder::new(min, max, cells)
                    .connectivity(Connectivity::Axis)
                    .build_from_mask(&mask),
                _ => LatticeBuilder::new(min, max, cells)
                    .space_time(1.0)
                    .build(|c| {
                        let i: [usize; 3] = std::array::from_fn(|k| c[k].floor() as usize);
                        mask[(i[2] * cells[1] + i[1]) * cells[0] + i[0]]
                    }),
            };
            let idx = |c: usize| unflatten(c, &cells).map(|v| v as i64);
            let flat = |i: [i64; 3]| -> Option<usize> {
                (0..3)
                    .all(|k| (0..cells[k] as i64).contains(&i[k]))
                    .then(|| {
                        ((i[2] as usize * cells[1]) + i[1] as usize) * cells[0] + i[0] as usize
                    })
            };
            for u in 0..lat.vertex_count() {
                let a = idx(lat.cell(u));
                let mut expect = Vec::new();
                for o in neighbour_offsets::<3>(Connectivity::Full) {
                    let moves = o.iter().filter(|&&d| d != 0).count();
                    let allowed = match round % 3 {
                        0 => true,
                        1 => moves == 1,
                        // Space-time: one step forward in time, waiting (0, 0, 1) included.
                        _ => o[2] == 1,
                    };
                    if !allowed {
                        continue;
                    }
                    let b: [i64; 3] = std::array::from_fn(|k| a[k] + o[k]);
                    if flat(b).is_none() {
                        continue;
                    }
                    // Every corner of the box spanned by a and b.
                    let free = (0..8).all(|m: usize| {
                        let c: [i64; 3] =
                            std::array::from_fn(|k| if m & (1 << k) != 0 { b[k] } else { a[k] });
                        flat(c).is_some_and(|f| mask[f])
                    });
                    if free {
                        expect.push(flat(b).unwrap());
                    }
                }
                let mut got: Vec<usize> = lat.edges(u).map(|e| lat.cell(lat.target(e))).collect();
                expect.sort_unstable();
                got.sort_unstable();
                assert_eq!(got, expect, "round {round}, cell {a:?}");
            }
        }
    }
}
