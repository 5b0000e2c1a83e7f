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
}

const NONE: u32 = u32::MAX;

impl<const D: usize> Lattice<D> {
    /// Builds the lattice; `free(centre)` decides each cell (evaluated in parallel).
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
        let total: usize = cells.iter().product();
        assert!(
            total > 0 && total < NONE as usize,
            "lattice size {total} out of range"
        );
        let h = Point::<D>::from_fn(|k, _| (max[k] - min[k]) / cells[k] as f64);
        let centre = |flat: usize| {
            let idx = unflatten(flat, &cells);
            Point::<D>::from_fn(|k, _| min[k] + (idx[k] as f64 + 0.5) * h[k])
        };
        let mask: Vec<bool> = (0..total)
            .into_par_iter()
            .map(|c| free(&centre(c)))
            .collect();
        Self::from_mask(min, max, cells, connectivity, &mask)
    }

    /// Builds the lattice from a free-cell mask in flat order (axis 0 fastest).
    ///
    /// # Panics
    /// If `mask.len()` is not the number of cells.
    #[must_use]
    pub fn from_mask(
        min: Point<D>,
        max: Point<D>,
        cells: [usize; D],
        connectivity: Connectivity,
        mask: &[bool],
    ) -> Self {
        let offsets = neighbour_offsets::<D>(connectivity);
        Self::build(min, max, cells, &offsets, &[1.0; D], mask)
    }

    /// A space-time lattice: axes 0 … D − 2 are space, axis D − 1 is time, with one cell per
    /// time step (give `min`/`max` of the time axis as t₀ − dt/2 and t_last + dt/2, so the
    /// cell centres are the lattice times). Every edge advances one time step, to the same
    /// cell (wait) or to a spatial neighbour (`spatial`: `Full` or `Axis` in the D − 1 spatial
    /// dimensions), and exists iff every cell of the space-time box it spans is free — the
    /// spatial move box at both steps. Its weight is √(|Δx|² + (time_weight · dt)²).
    /// `free(centre)` sees the centre's time as its last coordinate.
    ///
    /// ```
    /// use chi_graph::prelude::*;
    /// use chi_core::prelude::Point;
    /// // 3 cells on [0, 3] over times 0, 1, 2, 3 (dt = 1).
    /// let lat = Lattice::<2>::space_time(Point::<2>::new(0.0, -0.5), Point::<2>::new(3.0, 3.5),
    ///     [3, 4], Connectivity::Full, 1.0, |_| true);
    /// // Per step: the end cells wait or move inwards (2 edges), the middle one has 3.
    /// assert_eq!(lat.edge_count(), 3 * (2 + 3 + 2));
    /// // Time only goes forward: the last step has no edges.
    /// let last = lat.locate(&Point::<2>::new(1.5, 3.0)).unwrap();
    /// assert_eq!(lat.edges(last).len(), 0);
    /// ```
    ///
    /// # Panics
    /// As [`Lattice::new`].
    pub fn space_time(
        min: Point<D>,
        max: Point<D>,
        cells: [usize; D],
        spatial: Connectivity,
        time_weight: f64,
        free: impl Fn(&Point<D>) -> bool + Sync,
    ) -> Self {
        let total: usize = cells.iter().product();
        assert!(
            total > 0 && total < NONE as usize,
            "lattice size {total} out of range"
        );
        let h = Point::<D>::from_fn(|k, _| (max[k] - min[k]) / cells[k] as f64);
        let mask: Vec<bool> = (0..total)
            .into_par_iter()
            .map(|c| {
                let idx = unflatten(c, &cells);
                free(&Point::<D>::from_fn(|k, _| {
                    min[k] + (idx[k] as f64 + 0.5) * h[k]
                }))
            })
            .collect();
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
        Self::build(min, max, cells, &offsets, &metric, &mask)
    }

    fn build(
        min: Point<D>,
        max: Point<D>,
        cells: [usize; D],
        offsets: &[[i64; D]],
        metric: &[f64; D],
        mask: &[bool],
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
        // For each offset, the cells of its box other than the origin (no corner cutting).
        let boxes: Vec<Vec<[i64; D]>> = offsets.iter().map(box_cells).collect();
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
        let lookup = |idx: &[i64; D]| -> Option<usize> {
            let mut flat = 0usize;
            for k in (0..D).rev() {
                let i = usize::try_from(idx[k]).ok().filter(|&i| i < cells[k])?;
                flat = flat * cells[k] + i;
            }
            Some(flat)
        };
        // Flat index offsets of each box's cells: once the far corner is in bounds, the whole
        // box is, so the inner loop is one mask read per cell.
        let stride: [i64; D] = std::array::from_fn(|k| {
            cells[..k]
                .iter()
                .map(|&c| i64::try_from(c).unwrap_or(i64::MAX))
                .product()
        });
        let flat_boxes: Vec<Vec<i64>> = boxes
            .iter()
            .map(|b| {
                b.iter()
                    .map(|c| (0..D).map(|k| c[k] * stride[k]).sum())
                    .collect()
            })
            .collect();
        let graph = CsrGraph::from_successors_par(positions, |v, out| {
            let flat = cell_of[v] as usize;
            let base = unflatten(flat, &cells).map(|x| i64::try_from(x).unwrap_or(i64::MAX));
            let flat = i64::try_from(flat).unwrap_or(i64::MAX);
            for (oi, o) in offsets.iter().enumerate() {
                let t: [i64; D] = std::array::from_fn(|k| base[k] + o[k]);
                let Some(c) = lookup(&t) else { continue };
                let free = flat_boxes[oi]
                    .iter()
                    .all(|&d| usize::try_from(flat + d).is_ok_and(|i| mask[i]));
                if free {
                    out.push((vertex_of[c] as usize, weights[oi]));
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
        }
    }

    /// The vertex whose cell holds `p` (cells are half-open, the upper faces of the box
    /// belong to the last cells).
    ///
    /// # Errors
    /// [`LocateError::Outside`] or [`LocateError::Blocked`].
    pub fn locate(&self, p: &Point<D>) -> Result<usize, LocateError> {
        let show = || format!("{:?}", p.iter().collect::<Vec<_>>());
        let mut flat = 0usize;
        for k in (0..D).rev() {
            let x = (p[k] - self.min[k]) / self.h[k];
            if !x.is_finite() || x < 0.0 || x > self.cells[k] as f64 {
                return Err(LocateError::Outside(show()));
            }
            #[expect(
                clippy::cast_possible_truncation,
                clippy::cast_sign_loss,
                reason = "x is finite, in [0, cells]"
            )]
            let i = (x.floor() as usize).min(self.cells[k] - 1);
            flat = flat * self.cells[k] + i;
        }
        match self.vertex_of[flat] {
            NONE => Err(LocateError::Blocked(show())),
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

    /// The underlying graph.
    #[must_use]
    pub fn graph(&self) -> &CsrGraph<D> {
        &self.graph
    }
}

fn unflatten<const D: usize>(mut flat: usize, cells: &[usize; D]) -> [usize; D] {
    let mut idx = [0; D];
    for k in 0..D {
        idx[k] = flat % cells[k];
        flat /= cells[k];
    }
    idx
}

fn neighbour_offsets<const D: usize>(c: Connectivity) -> Vec<[i64; D]> {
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

/// The cells of the box spanned by the origin and `o`, except the origin.
fn box_cells<const D: usize>(o: &[i64; D]) -> Vec<[i64; D]> {
    let mut out = Vec::new();
    for mask in 1usize..(1 << D) {
        let c: [i64; D] = std::array::from_fn(|k| if mask & (1 << k) != 0 { o[k] } else { 0 });
        if (0..D).all(|k| mask & (1 << k) == 0 || o[k] != 0) {
            out.push(c);
        }
    }
    out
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
    fn reverse(&self, e: usize) -> Option<usize> {
        self.graph.reverse(e)
    }
    fn for_each_predecessor(&self, v: usize, f: &mut dyn FnMut(usize, f64)) {
        self.graph.for_each_predecessor(v, f);
    }
}
