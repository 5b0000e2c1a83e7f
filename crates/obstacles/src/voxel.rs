//! Voxel grids: a box of equal cells, each solid or empty — the planner's blocked lattice
//! cells, or an occupancy map. The general skeletoniser ([`crate::thinning`],
//! [`crate::cycle_basis`]) works on them.
//!
//! Topology is that of the union of the solid voxels as *closed* boxes, which in digital
//! topology is 26-connectivity for the solid voxels and 6-connectivity for the empty ones
//! (8 and 4 in 2-D). Two solid voxels whose boxes share a corner are joined.

/// A voxel grid: `dims` cells of size `size` from `min`; flat index (iz·ny + iy)·nx + ix,
/// x fastest. A planar (2-D) grid has `dims[2] == 1` and `planar` set; a 3-D grid may be one
/// layer thick too.
#[derive(Debug, Clone, PartialEq)]
pub struct VoxelGrid {
    /// Lower corner of the grid's box.
    pub min: [f64; 3],
    /// Voxel edge lengths per axis.
    pub size: [f64; 3],
    /// Voxels per axis.
    pub dims: [usize; 3],
    /// Per voxel, whether it is solid.
    pub solid: Vec<bool>,
    /// Whether the grid is a 2-D one (in the plane z = `min[2]`).
    pub planar: bool,
}

impl VoxelGrid {
    /// A grid with every voxel decided by `solid(centre)`.
    ///
    /// # Panics
    /// If a dimension is zero.
    #[must_use]
    pub fn from_fn(
        min: [f64; 3],
        size: [f64; 3],
        dims: [usize; 3],
        solid: impl Fn([f64; 3]) -> bool,
    ) -> Self {
        assert!(dims.iter().all(|&d| d > 0), "a voxel grid needs cells");
        let mut g = Self {
            min,
            size,
            dims,
            solid: Vec::new(),
            planar: false,
        };
        g.solid = (0..g.len()).map(|i| solid(g.centre(g.coords(i)))).collect();
        g
    }

    /// Number of voxels.
    #[must_use]
    pub fn len(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }

    /// Whether the grid has no voxels (never, by construction).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether the grid is planar (2-D).
    #[must_use]
    pub fn is_planar(&self) -> bool {
        self.planar && self.dims[2] == 1
    }

    /// Flat index of integer coordinates.
    #[must_use]
    pub fn index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Integer coordinates of a flat index.
    #[must_use]
    pub fn coords(&self, i: usize) -> [usize; 3] {
        let (nx, ny) = (self.dims[0], self.dims[1]);
        [i % nx, (i / nx) % ny, i / (nx * ny)]
    }

    /// The centre of the voxel at integer coordinates `c`.
    #[must_use]
    pub fn centre(&self, c: [usize; 3]) -> [f64; 3] {
        std::array::from_fn(|k| self.min[k] + (c[k] as f64 + 0.5) * self.size[k])
    }

    /// Number of solid voxels.
    #[must_use]
    pub fn solid_count(&self) -> usize {
        self.solid.iter().filter(|&&s| s).count()
    }

    /// The skeleton loops of a 3-D grid: the solid voxels are thinned
    /// ([`crate::thinning`]), then a basis of the first homology of the solid voxels plus the
    /// outside of the box is traced ([`crate::cycle_basis`]). One loop per independent hole
    /// of the free space; each runs through solid voxels (vertices at their centres) or
    /// outside the box.
    ///
    /// ```
    /// use obstacles::voxel::VoxelGrid;
    /// // A square ring of voxels in the middle of an 8³ grid: one hole.
    /// let g = VoxelGrid::from_fn([0.0; 3], [1.0; 3], [8, 8, 8], |c| {
    ///     let (x, y) = (c[0] - 4.0, c[1] - 4.0);
    ///     (c[2] - 4.5).abs() < 1.0 && x.abs().max(y.abs()) < 2.5 && x.abs().max(y.abs()) > 1.0
    /// });
    /// assert_eq!(g.loops().len(), 1);
    /// ```
    #[must_use]
    pub fn loops(&self) -> Vec<crate::cycle_basis::VoxelLoop> {
        self.loops_with(Adjacency::Closed)
    }

    /// [`VoxelGrid::loops`] for the topology `adjacency` names.
    #[must_use]
    pub fn loops_with(&self, adjacency: Adjacency) -> Vec<crate::cycle_basis::VoxelLoop> {
        let mut p = Padded::new(self);
        crate::thinning::thin(&mut p, adjacency);
        crate::cycle_basis::loops(self, &p, adjacency)
    }

    /// The holes of a planar grid: one point per 8-connected part of the solid voxels that
    /// does not touch the grid's border, at the centre of its first voxel, with that
    /// voxel's index.
    #[must_use]
    pub fn hole_points(&self) -> Vec<([f64; 3], usize)> {
        self.hole_points_with(Adjacency::Closed)
    }

    /// [`VoxelGrid::hole_points`] with parts joined as `adjacency` says (8 or 4 neighbours).
    #[must_use]
    pub fn hole_points_with(&self, adjacency: Adjacency) -> Vec<([f64; 3], usize)> {
        crate::cycle_basis::points_2d(self, &Padded::new(self), adjacency)
    }
}

/// Which solid voxels are joined: the topology the skeleton keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Adjacency {
    /// Voxels sharing a face, an edge or a corner (26; 8 in 2-D): the union of closed voxel
    /// boxes. Right for cell-centre collision, where an edge never cuts past a blocked cell.
    #[default]
    Closed,
    /// Voxels sharing a face only (6; 4 in 2-D), the empty ones joined by corners. Right for
    /// swept collision, where an edge may pass between two blocked cells that only touch
    /// at a corner: a loop then steps only between face neighbours, which no lattice edge
    /// between other cells crosses.
    Face,
}

impl Adjacency {
    /// Whether offset `o` joins solid voxels.
    pub(crate) fn joins(self, o: [i8; 3]) -> bool {
        match self {
            Adjacency::Closed => true,
            Adjacency::Face => o.iter().map(|x| x.abs()).sum::<i8>() == 1,
        }
    }
}

/// The 26 offsets of a 3 × 3 × 3 neighbourhood (without the centre), in a fixed order.
#[expect(clippy::cast_possible_truncation, reason = "0, 1 or 2")]
pub(crate) const N26: [[i8; 3]; 26] = {
    let mut out = [[0i8; 3]; 26];
    let mut n = 0;
    let mut i = 0;
    while i < 27 {
        let o = [
            (i % 3) as i8 - 1,
            ((i / 3) % 3) as i8 - 1,
            (i / 9) as i8 - 1,
        ];
        if i != 13 {
            out[n] = o;
            n += 1;
        }
        i += 1;
    }
    out
};

/// A grid padded by one voxel on every side (in 2-D, in x and y only) with a solid shell
/// standing for everything outside the grid's box: thinning never removes the shell, and the
/// cycle basis collapses it to one point at infinity.
#[derive(Debug, Clone)]
pub(crate) struct Padded {
    /// Padded dimensions.
    pub dims: [usize; 3],
    /// 0 empty, 1 solid, 2 shell.
    pub cell: Vec<u8>,
    /// Whether z is padded (3-D).
    pub pad_z: bool,
}

pub(crate) const EMPTY: u8 = 0;
pub(crate) const SOLID: u8 = 1;
pub(crate) const SHELL: u8 = 2;

impl Padded {
    pub fn new(g: &VoxelGrid) -> Self {
        let pad_z = !g.is_planar();
        let dims = [
            g.dims[0] + 2,
            g.dims[1] + 2,
            if pad_z { g.dims[2] + 2 } else { 1 },
        ];
        let mut cell = vec![SHELL; dims[0] * dims[1] * dims[2]];
        let z0 = usize::from(pad_z);
        for i in 0..g.len() {
            let c = g.coords(i);
            let p = (c[2] + z0) * dims[1] * dims[0] + (c[1] + 1) * dims[0] + c[0] + 1;
            cell[p] = if g.solid[i] { SOLID } else { EMPTY };
        }
        Self { dims, cell, pad_z }
    }

    pub fn coords(&self, i: usize) -> [usize; 3] {
        let (nx, ny) = (self.dims[0], self.dims[1]);
        [i % nx, (i / nx) % ny, i / (nx * ny)]
    }

    /// The neighbour of `i` at offset `o`, if inside the padded grid.
    pub fn step(&self, i: usize, o: [i8; 3]) -> Option<usize> {
        let c = self.coords(i);
        let mut n = [0usize; 3];
        for k in 0..3 {
            let v = c[k].checked_add_signed(isize::from(o[k]))?;
            if v >= self.dims[k] {
                return None;
            }
            n[k] = v;
        }
        Some((n[2] * self.dims[1] + n[1]) * self.dims[0] + n[0])
    }

    /// Coordinates of padded voxel `i` in the original grid's frame (the shell at -1 and
    /// `dims`), as the centre of that voxel.
    pub fn centre(&self, g: &VoxelGrid, i: usize) -> [f64; 3] {
        let c = self.coords(i);
        let z0 = if self.pad_z { 1.0 } else { 0.0 };
        let shift = [1.0, 1.0, z0];
        std::array::from_fn(|k| g.min[k] + (c[k] as f64 - shift[k] + 0.5) * g.size[k])
    }

    /// The original grid index of an interior padded voxel.
    pub fn original(&self, g: &VoxelGrid, i: usize) -> usize {
        let c = self.coords(i);
        let z0 = usize::from(self.pad_z);
        g.index([c[0] - 1, c[1] - 1, c[2] - z0])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[expect(clippy::float_cmp, reason = "exact binary fractions")]
    fn indices_round_trip_and_centres_sit_in_their_cells() {
        let g = VoxelGrid::from_fn([1.0, 2.0, 3.0], [0.5, 1.0, 2.0], [3, 4, 5], |_| false);
        for i in 0..g.len() {
            assert_eq!(g.index(g.coords(i)), i);
        }
        assert_eq!(g.centre([0, 0, 0]), [1.25, 2.5, 4.0]);
        let p = Padded::new(&g);
        assert_eq!(p.dims, [5, 6, 7]);
        // The padded voxel (1, 1, 1) is the original (0, 0, 0); (0, 0, 0) is shell outside.
        let first = (6 + 1) * 5 + 1; // (z · ny + y) · nx + x at (1, 1, 1)
        assert_eq!(p.cell[first], EMPTY);
        assert_eq!(p.original(&g, first), 0);
        assert_eq!(p.centre(&g, first), g.centre([0, 0, 0]));
        assert_eq!(p.cell[0], SHELL);
        assert_eq!(p.centre(&g, 0), [0.75, 1.5, 2.0]);
        assert_eq!(N26.len(), 26);
        assert!(N26.iter().all(|o| o.iter().any(|&x| x != 0)));
    }
}
