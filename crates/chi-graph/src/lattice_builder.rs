//! The lattice builder: a lattice's shape (box, cells, moves, and for space-time the time
//! weight) set step by step, then built over the free cells — as a CSR [`Lattice`] (by the
//! box rule or an exact edge rule) or an implicit [`GridGraph`].

use chi_core::prelude::Point;

use crate::grid::GridGraph;
use crate::lattice::{Connectivity, EdgeRule, Lattice, free_mask};

/// A lattice to be built: the box `[min, max]` split into `cells`, with its moves.
///
/// ```
/// use chi_graph::prelude::*;
/// use chi_core::prelude::Point;
/// let shape = LatticeBuilder::new(Point::<2>::zeros(), Point::<2>::new(2.0, 2.0), [2, 2]);
/// // 2 × 2 cells, one blocked: the box rule drops the diagonal past it; an edge rule that
/// // admits everything keeps it.
/// let mask = [true, true, true, false];
/// let boxed = shape.build_from_mask(&mask);
/// let exact = shape.build_with_edges(&mask, |_, _| true);
/// assert_eq!((boxed.edge_count(), exact.edge_count()), (4, 6));
/// // Axis moves only, in arrays and without them (a bit per cell, successors generated).
/// let axis = shape.connectivity(Connectivity::Axis);
/// let (csr, implicit) = (axis.build_from_mask(&mask), axis.build_implicit(&mask));
/// let corner = Point::<2>::new(0.5, 0.5);
/// let (a, b) = (csr.locate(&corner).unwrap(), implicit.locate(&corner).unwrap());
/// let mut ends: Vec<[f64; 2]> = csr.out_edges(a).map(|(_, w, _)| csr.position(w).into()).collect();
/// let mut same: Vec<[f64; 2]> = implicit.out_edges(b).map(|(_, w, _)| implicit.position(w).into()).collect();
/// ends.sort_by(|p, q| p.partial_cmp(q).unwrap());
/// same.sort_by(|p, q| p.partial_cmp(q).unwrap());
/// assert_eq!((ends.len(), ends), (2, same));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatticeBuilder<const D: usize> {
    min: Point<D>,
    max: Point<D>,
    cells: [usize; D],
    connectivity: Connectivity,
    time_weight: Option<f64>,
}

impl<const D: usize> LatticeBuilder<D> {
    /// The box `[min, max]` split into `cells` (axis 0 fastest in flat order), every
    /// neighbour a move ([`Connectivity::Full`]), static.
    #[must_use]
    pub fn new(min: Point<D>, max: Point<D>, cells: [usize; D]) -> Self {
        Self {
            min,
            max,
            cells,
            connectivity: Connectivity::Full,
            time_weight: None,
        }
    }

    /// The moves (in space-time, the spatial moves).
    #[must_use]
    pub fn connectivity(self, connectivity: Connectivity) -> Self {
        Self {
            connectivity,
            ..self
        }
    }

    /// A space-time lattice: axes 0 … D − 2 are space, axis D − 1 is time with one cell per
    /// time step (give the time axis's `min`/`max` as t₀ − dt/2 and t_last + dt/2, so the
    /// cell centres are the lattice times). Every edge advances one step, to the same cell
    /// (waiting) or to a spatial neighbour, and weighs √(|Δx|² + (time_weight · dt)²).
    ///
    /// ```
    /// use chi_graph::prelude::*;
    /// use chi_core::prelude::Point;
    /// // 3 cells on [0, 3] over times 0, 1, 2, 3 (dt = 1).
    /// let lat = LatticeBuilder::new(Point::<2>::new(0.0, -0.5), Point::<2>::new(3.0, 3.5), [3, 4])
    ///     .space_time(1.0)
    ///     .build(|_| true);
    /// // Per step: the end cells wait or move inwards (2 edges), the middle one has 3.
    /// assert_eq!(lat.edge_count(), 3 * (2 + 3 + 2));
    /// // Time only goes forward: the last step has no edges.
    /// let last = lat.locate(&Point::<2>::new(1.5, 3.0)).unwrap();
    /// assert_eq!(lat.edges(last).len(), 0);
    /// ```
    #[must_use]
    pub fn space_time(self, time_weight: f64) -> Self {
        Self {
            time_weight: Some(time_weight),
            ..self
        }
    }

    /// The lattice over the cells whose centre `free` accepts (evaluated in parallel; in
    /// space-time the centre's last coordinate is its time), edges by the box rule: a move
    /// exists iff every cell of the box it spans is free.
    ///
    /// # Panics
    /// If a cell count is zero or the lattice has 2³² cells or more.
    #[must_use]
    pub fn build(&self, free: impl Fn(&Point<D>) -> bool + Sync) -> Lattice<D> {
        self.build_from_mask(&free_mask(&self.min, &self.max, &self.cells, free))
    }

    /// The lattice over a free-cell mask in flat order, edges by the box rule.
    ///
    /// # Panics
    /// If `mask.len()` is not the number of cells.
    #[must_use]
    pub fn build_from_mask(&self, mask: &[bool]) -> Lattice<D> {
        self.assemble(mask, None)
    }

    /// The lattice over a free-cell mask with an exact edge rule instead of the box rule: a
    /// move u → v between neighbours exists iff both cells are free and
    /// `edge_free(centre u, centre v)` (evaluated in parallel; it should be symmetric). For
    /// swept collision, where an edge may pass a blocked cell's corner if the robot clears
    /// the obstacle.
    ///
    /// # Panics
    /// If `mask.len()` is not the number of cells.
    #[must_use]
    pub fn build_with_edges(
        &self,
        mask: &[bool],
        edge_free: impl Fn(&Point<D>, &Point<D>) -> bool + Sync,
    ) -> Lattice<D> {
        self.assemble(mask, Some(&edge_free))
    }

    /// The CSR lattice of this shape over `mask`, by the box rule or `edge_free`.
    fn assemble(&self, mask: &[bool], edge_free: Option<EdgeRule<'_, D>>) -> Lattice<D> {
        Lattice::assemble(
            self.min,
            self.max,
            self.cells,
            self.connectivity,
            self.time_weight,
            mask,
            edge_free,
        )
    }

    /// The same static lattice without edge arrays: a bit per cell, successors generated
    /// (see [`GridGraph`]).
    ///
    /// # Panics
    /// For a space-time builder, or if `mask.len()` is not the number of cells.
    #[must_use]
    pub fn build_implicit(&self, mask: &[bool]) -> GridGraph<D> {
        assert!(
            self.time_weight.is_none(),
            "implicit lattices are static: build space-time lattices with build or build_from_mask"
        );
        GridGraph::from_mask(self.min, self.max, self.cells, self.connectivity, mask)
    }
}
