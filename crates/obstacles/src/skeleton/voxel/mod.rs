//! Voxel grids: a box of equal cells, each solid or empty — the planner's blocked lattice
//! cells, or an occupancy map. The general skeletoniser ([`thinning`],
//! [`cycle_basis`], with [`betti`] counts to check other skeletons) works on them.
//!
//! Topology is that of the union of the solid voxels as *closed* boxes, which in digital
//! topology is 26-connectivity for the solid voxels and 6-connectivity for the empty ones
//! (8 and 4 in 2-D). Two solid voxels whose boxes share a corner are joined.

pub mod betti;
pub mod cycle_basis;
pub mod thinning;

use chi_core::prelude::{Point, Singularity};

use crate::set::ObstacleSet;
use crate::skeleton::SkeletonError;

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
    /// ([`thinning`]), then a basis of the first homology of the solid voxels plus the
    /// outside of the box is traced ([`cycle_basis`]). One loop per independent hole
    /// of the free space; each runs through solid voxels (vertices at their centres) or
    /// outside the box.
    ///
    /// ```
    /// use obstacles::skeleton::voxel::VoxelGrid;
    /// // A square ring of voxels in the middle of an 8³ grid: one hole.
    /// let g = VoxelGrid::from_fn([0.0; 3], [1.0; 3], [8, 8, 8], |c| {
    ///     let (x, y) = (c[0] - 4.0, c[1] - 4.0);
    ///     (c[2] - 4.5).abs() < 1.0 && x.abs().max(y.abs()) < 2.5 && x.abs().max(y.abs()) > 1.0
    /// });
    /// assert_eq!(g.loops().len(), 1);
    /// ```
    #[must_use]
    pub fn loops(&self) -> Vec<cycle_basis::VoxelLoop> {
        self.loops_with(Adjacency::Closed)
    }

    /// [`VoxelGrid::loops`] for the topology `adjacency` names.
    #[must_use]
    pub fn loops_with(&self, adjacency: Adjacency) -> Vec<cycle_basis::VoxelLoop> {
        let mut p = Padded::new(self);
        thinning::thin(&mut p, adjacency);
        cycle_basis::loops(self, &p, adjacency)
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
        cycle_basis::points_2d(self, &mut Padded::new(self), adjacency)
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

/// Coordinates `c` moved by `o`, if they stay within a box of `dims`.
pub(crate) fn offset_within(c: [usize; 3], o: [i8; 3], dims: [usize; 3]) -> Option<[usize; 3]> {
    let mut n = [0usize; 3];
    for k in 0..3 {
        n[k] = c[k]
            .checked_add_signed(isize::from(o[k]))
            .filter(|&v| v < dims[k])?;
    }
    Some(n)
}

/// A grid padded by one voxel on every side (in 2-D, in x and y only) with a solid shell
/// standing for everything outside the grid's box: thinning never removes the shell, and the
/// cycle basis collapses it to one point at infinity.
///
/// Stored sparsely, so that skeletonising a big map costs what its solid voxels and their
/// neighbourhood cost, not its whole box: the padded box is cut into bricks of 8 × 8 × 8
/// voxels (8 × 8 in 2-D), only bricks holding a solid voxel are allocated, and a brick
/// directory (4 bytes per brick, a 128th of a byte per voxel) finds them. A voxel outside
/// every allocated brick is empty; the shell is decided by position and never stored.
/// Voxels are named by their padded coordinates packed into one number, x | y << 21 |
/// z << 42: no division to recover them, and ids sort as the flat index (z · ny + y) · nx + x
/// does, which fixes every order the skeletoniser depends on.
#[derive(Debug, Clone)]
pub(crate) struct Padded {
    /// Padded dimensions.
    pub dims: [usize; 3],
    /// Whether z is padded (3-D).
    pub pad_z: bool,
    /// Bricks per axis.
    bricks: [usize; 3],
    /// Per brick, 1 + its index in `cells`, or 0 if it holds no solid voxel.
    directory: Vec<u32>,
    /// The allocated bricks' voxels, `BRICK_VOXELS` (or a 2-D brick's 64) each: the state in
    /// the low bits, [`MARK`] above.
    cells: Vec<u8>,
    /// Voxels per brick (512, or 64 in 2-D).
    brick_len: usize,
    /// The solid voxels at construction, in increasing index order.
    solid: Vec<usize>,
}

/// What [`Padded::mark_if_solid_at`] found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Visit {
    /// The shell.
    Shell,
    /// An unmarked solid voxel, marked now.
    Marked,
    /// Anything else: empty, or solid and already marked.
    Other,
}

pub(crate) const EMPTY: u8 = 0;
pub(crate) const SOLID: u8 = 1;
pub(crate) const SHELL: u8 = 2;
/// A per-voxel flag for the passes over solid voxels (queued, seen); never set on the shell
/// or on an unallocated voxel.
const MARK: u8 = 0x80;
/// log₂ of a brick's side.
const BRICK_SHIFT: usize = 3;
const BRICK_MASK: usize = (1 << BRICK_SHIFT) - 1;
/// Bits per coordinate in a voxel id.
const COORD_BITS: usize = 21;

impl Padded {
    pub fn new(g: &VoxelGrid) -> Self {
        let pad_z = !g.is_planar();
        let dims = [
            g.dims[0] + 2,
            g.dims[1] + 2,
            if pad_z { g.dims[2] + 2 } else { 1 },
        ];
        let bricks = [
            dims[0].div_ceil(1 << BRICK_SHIFT),
            dims[1].div_ceil(1 << BRICK_SHIFT),
            if pad_z {
                dims[2].div_ceil(1 << BRICK_SHIFT)
            } else {
                1
            },
        ];
        let brick_len = if pad_z { 512 } else { 64 };
        let mut p = Self {
            dims,
            pad_z,
            bricks,
            directory: vec![0; bricks[0] * bricks[1] * bricks[2]],
            cells: Vec::new(),
            brick_len,
            solid: Vec::new(),
        };
        assert!(
            dims.iter().all(|&d| d <= 1 << COORD_BITS),
            "at most 2²¹ − 2 voxels per axis"
        );
        let z0 = usize::from(pad_z);
        let (nx, ny) = (g.dims[0], g.dims[1]);
        // Row by row: a row's solid voxels are found without dividing every index.
        for (r, row) in g.solid.chunks(nx).enumerate() {
            let (y, z) = (r % ny, r / ny);
            for (x, _) in row.iter().enumerate().filter(|(_, s)| **s) {
                let i = Self::id([x + 1, y + 1, z + z0]);
                p.set(i, SOLID);
                p.solid.push(i);
            }
        }
        p
    }

    /// The id of the voxel at padded coordinates `c`.
    #[inline]
    pub fn id(c: [usize; 3]) -> usize {
        c[0] | c[1] << COORD_BITS | c[2] << (2 * COORD_BITS)
    }

    /// Every voxel's state in flat index order ((z · ny + y) · nx + x): a byte per voxel, for
    /// the counts that visit the whole box ([`betti`]).
    pub fn to_dense(&self) -> Vec<u8> {
        let [nx, ny, nz] = self.dims;
        let mut out = Vec::with_capacity(self.len());
        for z in 0..nz {
            for y in 0..ny {
                for x in 0..nx {
                    out.push(self.get_at([x, y, z]));
                }
            }
        }
        out
    }

    /// Number of padded voxels.
    pub fn len(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }

    /// The solid voxels the grid had (before any thinning), in increasing index order.
    pub fn initial_solid(&self) -> &[usize] {
        &self.solid
    }

    /// The padded coordinates of voxel `i`.
    #[inline]
    pub fn coords(i: usize) -> [usize; 3] {
        let m = (1 << COORD_BITS) - 1;
        [i & m, (i >> COORD_BITS) & m, i >> (2 * COORD_BITS)]
    }

    fn on_shell(&self, c: [usize; 3]) -> bool {
        c[0] == 0
            || c[1] == 0
            || c[0] + 1 == self.dims[0]
            || c[1] + 1 == self.dims[1]
            || (self.pad_z && (c[2] == 0 || c[2] + 1 == self.dims[2]))
    }

    /// The brick of coordinates `c` and the voxel's offset in it.
    fn brick_of(&self, c: [usize; 3]) -> (usize, usize) {
        let b = ((c[2] >> BRICK_SHIFT) * self.bricks[1] + (c[1] >> BRICK_SHIFT)) * self.bricks[0]
            + (c[0] >> BRICK_SHIFT);
        let zl = if self.pad_z { c[2] & BRICK_MASK } else { 0 };
        let off =
            (((zl << BRICK_SHIFT) | (c[1] & BRICK_MASK)) << BRICK_SHIFT) | (c[0] & BRICK_MASK);
        (b, off)
    }

    /// The stored byte of an interior voxel, if its brick is allocated.
    fn slot(&self, c: [usize; 3]) -> Option<usize> {
        let (b, off) = self.brick_of(c);
        match self.directory[b] {
            0 => None,
            k => Some((k as usize - 1) * self.brick_len + off),
        }
    }

    /// The state of voxel `i`: [`EMPTY`], [`SOLID`] or [`SHELL`].
    pub fn get(&self, i: usize) -> u8 {
        self.get_at(Self::coords(i))
    }

    /// [`Padded::get`] by coordinates.
    #[inline]
    pub fn get_at(&self, c: [usize; 3]) -> u8 {
        if self.on_shell(c) {
            return SHELL;
        }
        self.slot(c).map_or(EMPTY, |k| self.cells[k] & !MARK)
    }

    /// The states of the 26 neighbours of interior voxel `i`, in [`N26`]'s order (a voxel
    /// beyond the padded grid, which only the shell borders, reads as [`SHELL`]).
    pub fn neighbourhood(&self, i: usize) -> [u8; 26] {
        let c = Self::coords(i);
        let mut out = [SHELL; 26];
        for (o, slot) in N26.iter().zip(&mut out) {
            if let Some(n) = offset_within(c, *o, self.dims) {
                *slot = self.get_at(n);
            }
        }
        out
    }

    /// Sets an interior voxel's state (its mark is kept).
    ///
    /// # Panics
    /// If `i` is on the shell.
    pub fn set(&mut self, i: usize, state: u8) {
        let c = Self::coords(i);
        assert!(!self.on_shell(c), "the shell is fixed");
        let k = match self.slot(c) {
            Some(k) => k,
            None if state == EMPTY => return,
            None => {
                let (b, off) = self.brick_of(c);
                self.cells.resize(self.cells.len() + self.brick_len, EMPTY);
                let id = self.cells.len() / self.brick_len;
                self.directory[b] = u32::try_from(id).expect("fewer than 2³² bricks");
                (id - 1) * self.brick_len + off
            }
        };
        self.cells[k] = (self.cells[k] & MARK) | state;
    }

    /// Whether solid voxel `i` is marked.
    pub fn marked(&self, i: usize) -> bool {
        self.slot(Self::coords(i))
            .is_some_and(|k| self.cells[k] & MARK != 0)
    }

    /// Marks or unmarks voxel `i`, which must be stored (solid now or before).
    ///
    /// # Panics
    /// If `i` is in no allocated brick.
    pub fn mark(&mut self, i: usize, on: bool) {
        let k = self
            .slot(Self::coords(i))
            .expect("only stored voxels are marked");
        if on {
            self.cells[k] |= MARK;
        } else {
            self.cells[k] &= !MARK;
        }
    }

    /// For the flood fills: marks the voxel at padded coordinates `c` if it is solid and not
    /// marked yet, and says what it found (one brick lookup for what [`Padded::get_at`],
    /// [`Padded::marked`] and [`Padded::mark`] would take three).
    #[inline]
    pub fn mark_if_solid_at(&mut self, c: [usize; 3]) -> Visit {
        if self.on_shell(c) {
            return Visit::Shell;
        }
        let Some(k) = self.slot(c) else {
            return Visit::Other;
        };
        let b = self.cells[k];
        if b == SOLID {
            self.cells[k] = SOLID | MARK;
            Visit::Marked
        } else {
            Visit::Other
        }
    }

    /// Bytes held (directory, bricks and the solid list).
    #[cfg(test)]
    pub fn bytes(&self) -> usize {
        self.directory.len() * 4 + self.cells.len() + self.solid.len() * 8
    }

    /// The neighbour of `i` at offset `o`, if inside the padded grid.
    pub fn step(&self, i: usize, o: [i8; 3]) -> Option<usize> {
        offset_within(Self::coords(i), o, self.dims).map(Self::id)
    }

    /// Coordinates of padded voxel `i` in the original grid's frame (the shell at -1 and
    /// `dims`), as the centre of that voxel.
    pub fn centre(&self, g: &VoxelGrid, i: usize) -> [f64; 3] {
        let c = Self::coords(i);
        let z0 = if self.pad_z { 1.0 } else { 0.0 };
        let shift = [1.0, 1.0, z0];
        std::array::from_fn(|k| g.min[k] + (c[k] as f64 - shift[k] + 0.5) * g.size[k])
    }

    /// The original grid index of an interior padded voxel.
    pub fn original(&self, g: &VoxelGrid, i: usize) -> usize {
        let c = Self::coords(i);
        let z0 = usize::from(self.pad_z);
        g.index([c[0] - 1, c[1] - 1, c[2] - z0])
    }
}

/// The skeletons of a 3-D scene by the general skeletoniser: the solid voxels of `grid`
/// (the blocked lattice cells) thinned to a cycle basis of the obstacles plus the
/// outside ([`VoxelGrid::loops_with`]), in the topology `adjacency` names
/// (closed voxels for cell-centre collision, face neighbours for swept). Any union of obstacles works; each loop
/// is owned by the obstacle blocking its named voxel.
///
/// # Errors
/// [`SkeletonError::Invalid`] if a loop fails chi-core's validation.
pub fn skeletons_3d(
    set: &ObstacleSet,
    grid: &VoxelGrid,
    adjacency: Adjacency,
) -> Result<Vec<(usize, Singularity<3>)>, SkeletonError> {
    grid.loops_with(adjacency)
        .into_iter()
        .map(|l| {
            let owner = owner_of(set, grid.centre(grid.coords(l.voxel)));
            let pts: Vec<Point<3>> = l.points.iter().map(|&p| Point::<3>::from(p)).collect();
            Singularity::closed_polyline(&pts)
                .map(|s| (owner, s))
                .map_err(|e| SkeletonError::Invalid {
                    obstacle: owner,
                    why: e.to_string(),
                })
        })
        .collect()
}

/// The obstacle that owns a skeleton through voxel centre `c`: the first blocking it, else
/// the first. With one obstacle (a map scene) that is obstacle 0 whatever `c`, and nothing
/// is looked up (on a 512² random map a lookup per hole was a tenth of the skeletons' time).
fn owner_of(set: &ObstacleSet, c: [f64; 3]) -> usize {
    if set.obstacles().len() <= 1 {
        0
    } else {
        set.blocking(c).unwrap_or(0)
    }
}

/// The skeletons of a 2-D scene by the general skeletoniser: one point per connected
/// part of the solid voxels of `grid` that does not touch its border
/// ([`VoxelGrid::hole_points`]), owned by the obstacle blocking it.
///
/// # Errors
/// [`SkeletonError::Invalid`] if a point fails chi-core's validation.
pub fn skeletons_2d(
    set: &ObstacleSet,
    grid: &VoxelGrid,
    adjacency: Adjacency,
) -> Result<Vec<(usize, Singularity<2>)>, SkeletonError> {
    grid.hole_points_with(adjacency)
        .into_iter()
        .map(|(c, _)| {
            let owner = owner_of(set, c);
            Singularity::point(Point::<2>::new(c[0], c[1]), 1.0)
                .map(|s| (owner, s))
                .map_err(|e| SkeletonError::Invalid {
                    obstacle: owner,
                    why: e.to_string(),
                })
        })
        .collect()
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
        let first = Padded::id([1, 1, 1]);
        assert_eq!(p.get(first), EMPTY);
        assert_eq!(p.original(&g, first), 0);
        assert_eq!(p.centre(&g, first), g.centre([0, 0, 0]));
        assert_eq!(p.get(0), SHELL);
        assert_eq!(p.centre(&g, 0), [0.75, 1.5, 2.0]);
        assert_eq!(p.bytes(), 4 * p.directory.len(), "no solid voxel, no brick");
        assert_eq!(N26.len(), 26);
        assert!(N26.iter().all(|o| o.iter().any(|&x| x != 0)));
    }

    /// The skeletoniser's storage follows the solid voxels: on a 16.7 M-voxel box holding
    /// three small rings it allocates a brick per ring (plus the 4-byte-per-brick directory),
    /// not a byte per voxel, and still finds the three loops (one per ring, by duality).
    #[test]
    fn skeleton_storage_follows_the_solid_voxels() {
        let dims = [512, 512, 64];
        let centres = [
            [20.0, 30.0, 10.0],
            [400.0, 250.0, 40.0],
            [250.0, 480.0, 55.0],
        ];
        let g = VoxelGrid::from_fn([0.0; 3], [1.0; 3], dims, |c| {
            centres.iter().any(|m| {
                let (x, y) = (c[0] - m[0], c[1] - m[1]);
                let r = x.abs().max(y.abs());
                (c[2] - m[2]).abs() < 0.6 && r < 2.5 && r > 1.0
            })
        });
        assert_eq!(g.solid_count(), 3 * 24); // 4 × 4 squares less their 2 × 2 middles, 2 layers
        let p = Padded::new(&g);
        let dense = p.len();
        assert!(
            p.bytes() < dense / 100,
            "{} bytes for {dense} voxels",
            p.bytes()
        );
        assert!(
            p.cells.len() <= 3 * 8 * 512,
            "{} brick bytes",
            p.cells.len()
        );
        assert_eq!(g.loops().len(), 3);
    }
}
