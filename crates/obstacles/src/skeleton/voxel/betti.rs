//! Betti numbers of voxel sets, by counting: how many holes the blocked cells make, without
//! thinning or tracing anything. The planner uses them to check that the primitive skeletons
//! it picked carry every hole ([`hole_count`]); the voxel skeletoniser's loops are a second,
//! independent way to the same number (the tests compare the two).
//!
//! The space is Z = the solid voxels plus a shell standing for the outside of the box (as in
//! [`crate::skeleton::voxel::cycle_basis`]). Coning the shell to a point, as the skeletoniser does, leaves H₁
//! unchanged (the shell is a sphere: simply connected and connected), so
//!
//! b₁(Z) = b₀(Z) + b₂(Z) − χ(Z),
//!
//! with χ the Euler characteristic of the cubical complex, b₀ the number of components of Z
//! and, by Alexander duality in R³, b₂ the number of bounded components of its complement:
//! the components of the empty voxels, all of which the shell encloses.
//!
//! * [`Adjacency::Closed`]: Z is the union of the closed voxel boxes. χ counts the lattice
//!   vertices, edges, squares and cubes that lie in a solid box, summed per lattice vertex
//!   from the 2 × 2 × 2 voxels around it. Solid voxels join through corners (26), empty ones
//!   through faces (6).
//! * [`Adjacency::Face`]: Z is the cubical complex on the voxel centres: a vertex per solid
//!   voxel, an edge per face-adjacent pair, a square per 2 × 2 block, a cube per 2 × 2 × 2
//!   block. Solid voxels join through faces (6), empty ones through corners (26).
//!
//! In 2-D the holes are the bounded components of the solid cells (8- or 4-connected): each
//! is a puncture of the free plane.

use crate::skeleton::voxel::{Adjacency, EMPTY, N26, Padded, VoxelGrid};

/// The padded grid a byte per voxel, in flat index order: these counts visit the whole box.
struct Dense {
    dims: [usize; 3],
    cell: Vec<u8>,
}

impl Dense {
    fn new(g: &VoxelGrid) -> Self {
        let p = Padded::new(g);
        Self {
            dims: p.dims,
            cell: p.to_dense(),
        }
    }

    fn len(&self) -> usize {
        self.cell.len()
    }

    fn get(&self, i: usize) -> u8 {
        self.cell[i]
    }

    /// The neighbour of `i` at offset `o`, if inside the padded grid.
    fn step(&self, i: usize, o: [i8; 3]) -> Option<usize> {
        let (nx, ny) = (self.dims[0], self.dims[1]);
        let c = [i % nx, (i / nx) % ny, i / (nx * ny)];
        let n = crate::skeleton::voxel::offset_within(c, o, self.dims)?;
        Some((n[2] * ny + n[1]) * nx + n[0])
    }
}

/// The number of independent holes the solid voxels of `g` make in the free space, in the
/// topology `adjacency` names: the first Betti number of the solid voxels plus the outside
/// in 3-D, the number of bounded solid components in 2-D. It equals the number of loops
/// (points) [`VoxelGrid::loops_with`] ([`VoxelGrid::hole_points_with`]) returns.
///
/// ```
/// use obstacles::skeleton::voxel::betti::hole_count;
/// use obstacles::skeleton::voxel::{Adjacency, VoxelGrid};
/// // A square ring of voxels in an 8³ grid: one hole.
/// let g = VoxelGrid::from_fn([0.0; 3], [1.0; 3], [8, 8, 8], |c| {
///     let (x, y) = (c[0] - 4.0, c[1] - 4.0);
///     (c[2] - 4.5).abs() < 1.0 && x.abs().max(y.abs()) < 2.5 && x.abs().max(y.abs()) > 1.0
/// });
/// assert_eq!(hole_count(&g, Adjacency::Closed), 1);
/// ```
#[must_use]
pub fn hole_count(g: &VoxelGrid, adjacency: Adjacency) -> usize {
    let p = Dense::new(g);
    let occupied = |c: u8| c != EMPTY;
    if g.is_planar() {
        // Every component touching the shell is one with it.
        let (_, n) = components(&p, &adjacency_offsets(adjacency, true), occupied);
        return n - 1;
    }
    let (solid_join, empty_join) = match adjacency {
        Adjacency::Closed => (Adjacency::Closed, Adjacency::Face),
        Adjacency::Face => (Adjacency::Face, Adjacency::Closed),
    };
    let (_, b0) = components(&p, &adjacency_offsets(solid_join, false), occupied);
    let (_, b2) = components(&p, &adjacency_offsets(empty_join, false), |c| c == EMPTY);
    let chi = match adjacency {
        Adjacency::Closed => euler_closed(&p),
        Adjacency::Face => euler_face(&p),
    };
    let b1 = i64::try_from(b0 + b2).unwrap_or(i64::MAX) - chi;
    usize::try_from(b1).unwrap_or(0)
}

/// The connected pieces of the solid voxels of `g` (joined as `adjacency` says, in the
/// plane for a planar grid): a label per voxel of `g` (`u32::MAX` for empty ones) and the
/// number of pieces.
#[must_use]
pub fn solid_components(g: &VoxelGrid, adjacency: Adjacency) -> (Vec<u32>, usize) {
    let p = Dense::new(g);
    let (label, n) = components(&p, &adjacency_offsets(adjacency, g.is_planar()), |c| {
        c == crate::skeleton::voxel::SOLID
    });
    let out = (0..g.len())
        .map(|i| {
            let c = g.coords(i);
            let z0 = usize::from(!g.is_planar());
            label[((c[2] + z0) * p.dims[1] + c[1] + 1) * p.dims[0] + c[0] + 1]
        })
        .collect();
    (out, n)
}

/// As [`solid_components`] for the solid voxels listed in `solid` (flat indices, x fastest,
/// of a grid of `dims`, ascending): a label per listed voxel and the number of pieces, in
/// time and memory proportional to the listed voxels, not to the box (a union-find over
/// them, neighbours found by binary search). Pieces are numbered in the order of their first
/// voxel, as [`solid_components`] numbers them.
///
/// ```
/// use obstacles::skeleton::voxel::Adjacency;
/// use obstacles::skeleton::voxel::betti::solid_components_of;
/// // Two voxels touching at a corner, and one apart, in a 4 × 4 × 1 plane.
/// let (label, n) = solid_components_of(&[0, 5, 15], [4, 4, 1], true, Adjacency::Closed);
/// assert_eq!((label, n), (vec![0, 0, 1], 2));
/// ```
///
/// # Panics
/// If `solid` is not ascending or holds an index outside the grid.
#[must_use]
pub fn solid_components_of(
    solid: &[usize],
    dims: [usize; 3],
    planar: bool,
    adjacency: Adjacency,
) -> (Vec<u32>, usize) {
    assert!(
        solid.windows(2).all(|w| w[0] < w[1]),
        "solid voxels must be listed in ascending order"
    );
    assert!(
        solid.last().is_none_or(|&i| i < dims.iter().product()),
        "a solid voxel lies outside the grid"
    );
    // Half the offsets: each joined pair is seen once, from its lower index.
    let forward: Vec<[i8; 3]> = adjacency_offsets(adjacency, planar)
        .into_iter()
        .filter(|o| (o[2], o[1], o[0]) > (0, 0, 0))
        .collect();
    let mut parent: Vec<u32> = (0..solid.len())
        .map(|i| u32::try_from(i).unwrap_or(u32::MAX))
        .collect();
    let (nx, ny) = (dims[0], dims[1]);
    for (a, &i) in solid.iter().enumerate() {
        let c = [i % nx, (i / nx) % ny, i / (nx * ny)];
        for &o in &forward {
            let Some(n) = crate::skeleton::voxel::offset_within(c, o, dims) else {
                continue;
            };
            let j = (n[2] * ny + n[1]) * nx + n[0];
            if let Ok(b) = solid[a + 1..].binary_search(&j) {
                let (ra, rb) = (
                    root(&mut parent, u32::try_from(a).unwrap_or(u32::MAX)),
                    root(&mut parent, u32::try_from(a + 1 + b).unwrap_or(u32::MAX)),
                );
                // The lower root stays: a piece's root is its first voxel.
                let (lo, hi) = (ra.min(rb), ra.max(rb));
                parent[hi as usize] = lo;
            }
        }
    }
    let mut label = vec![u32::MAX; solid.len()];
    let mut n = 0u32;
    for a in 0..solid.len() {
        let r = root(&mut parent, u32::try_from(a).unwrap_or(u32::MAX)) as usize;
        if label[r] == u32::MAX {
            label[r] = n;
            n += 1;
        }
        label[a] = label[r];
    }
    (label, n as usize)
}

/// The root of `a` in the union-find `parent`, halving the path on the way.
fn root(parent: &mut [u32], mut a: u32) -> u32 {
    while parent[a as usize] != a {
        let up = parent[parent[a as usize] as usize];
        parent[a as usize] = up;
        a = up;
    }
    a
}

/// The offsets joining voxels in `adjacency` (in the plane z = 0 when `planar`).
fn adjacency_offsets(adjacency: Adjacency, planar: bool) -> Vec<[i8; 3]> {
    N26.iter()
        .copied()
        .filter(|o| adjacency.joins(*o) && (!planar || o[2] == 0))
        .collect()
}

/// Labels the components of the padded voxels whose code satisfies `member`, joined through
/// `offsets`: a label per voxel (`u32::MAX` for non-members) and the number of components.
fn components(p: &Dense, offsets: &[[i8; 3]], member: impl Fn(u8) -> bool) -> (Vec<u32>, usize) {
    let mut label = vec![u32::MAX; p.len()];
    let mut n = 0u32;
    let mut stack = Vec::new();
    for i in 0..p.len() {
        if label[i] != u32::MAX || !member(p.get(i)) {
            continue;
        }
        label[i] = n;
        stack.push(i);
        while let Some(a) = stack.pop() {
            for &o in offsets {
                if let Some(b) = p.step(a, o)
                    && label[b] == u32::MAX
                    && member(p.get(b))
                {
                    label[b] = n;
                    stack.push(b);
                }
            }
        }
        n += 1;
    }
    (label, n as usize)
}

/// 8 × the Euler characteristic contribution of a lattice vertex whose 2 × 2 × 2 voxels are
/// occupied as the bits of `c` say (bit dx + 2·dy + 4·dz): the vertex (if any voxel is
/// occupied), half of each of its 6 edges, a quarter of each of its 12 squares, an eighth of
/// each of its 8 cubes, each counted when an occupied voxel contains it.
const fn vertex_weight(c: u8) -> i64 {
    const fn hit(c: u8, mask: u8) -> i64 {
        (c & mask != 0) as i64
    }
    // Voxels with d_k = s, for axis k and side s.
    const fn side(k: usize, s: usize) -> u8 {
        let mut m = 0u8;
        let mut b = 0;
        while b < 8 {
            if (b >> k) & 1 == s {
                m |= 1 << b;
            }
            b += 1;
        }
        m
    }
    let v = hit(c, 0xff);
    let mut e = 0;
    let mut k = 0;
    while k < 3 {
        e += hit(c, side(k, 0)) + hit(c, side(k, 1));
        k += 1;
    }
    // A square perpendicular to axis k, on sides (s, t) of the other two axes.
    let mut f = 0;
    let mut k = 0;
    while k < 3 {
        let (a, b) = ((k + 1) % 3, (k + 2) % 3);
        let mut s = 0;
        while s < 2 {
            let mut t = 0;
            while t < 2 {
                f += hit(c, side(a, s) & side(b, t));
                t += 1;
            }
            s += 1;
        }
        k += 1;
    }
    let cubes = c.count_ones() as i64;
    8 * v - 4 * e + 2 * f - cubes
}

/// [`vertex_weight`] of every configuration.
const WEIGHTS: [i64; 256] = {
    let mut w = [0i64; 256];
    let mut c = 0;
    while c < 256 {
        #[expect(clippy::cast_possible_truncation, reason = "c < 256")]
        {
            w[c] = vertex_weight(c as u8);
        }
        c += 1;
    }
    w
};

/// χ of the union of the closed occupied voxel boxes of `p`.
fn euler_closed(p: &Dense) -> i64 {
    let [nx, ny, nz] = p.dims;
    let occupied = |x: usize, y: usize, z: usize| -> bool {
        // Voxel (x − 1, y − 1, z − 1) of the padded grid, empty beyond it.
        x >= 1
            && y >= 1
            && z >= 1
            && x <= nx
            && y <= ny
            && z <= nz
            && p.get(((z - 1) * ny + (y - 1)) * nx + (x - 1)) != EMPTY
    };
    let mut eight_chi = 0i64;
    for z in 0..=nz {
        for y in 0..=ny {
            for x in 0..=nx {
                let mut c = 0u8;
                for b in 0..8 {
                    if occupied(x + (b & 1), y + ((b >> 1) & 1), z + ((b >> 2) & 1)) {
                        c |= 1 << b;
                    }
                }
                eight_chi += WEIGHTS[c as usize];
            }
        }
    }
    debug_assert_eq!(eight_chi % 8, 0, "χ is an integer");
    eight_chi / 8
}

/// χ of the cubical complex on the occupied voxel centres of `p` (face topology).
fn euler_face(p: &Dense) -> i64 {
    let [nx, ny, nz] = p.dims;
    let occ = |x: usize, y: usize, z: usize| p.get((z * ny + y) * nx + x) != EMPTY;
    let mut chi = 0i64;
    for z in 0..nz {
        for y in 0..ny {
            for x in 0..nx {
                if !occ(x, y, z) {
                    continue;
                }
                // Cells whose lowest corner is this voxel: the vertex, the edges, squares
                // and cube towards +x, +y, +z.
                let (px, py, pz) = (x + 1 < nx, y + 1 < ny, z + 1 < nz);
                let e = [
                    px && occ(x + 1, y, z),
                    py && occ(x, y + 1, z),
                    pz && occ(x, y, z + 1),
                ];
                let sq = |a: bool, b: bool, far: bool| a && b && far;
                let xy = px && py && sq(e[0], e[1], occ(x + 1, y + 1, z));
                let xz = px && pz && sq(e[0], e[2], occ(x + 1, y, z + 1));
                let yz = py && pz && sq(e[1], e[2], occ(x, y + 1, z + 1));
                let cube = xy && xz && yz && occ(x + 1, y + 1, z + 1);
                chi += 1 - i64::from(e[0]) - i64::from(e[1]) - i64::from(e[2])
                    + i64::from(xy)
                    + i64::from(xz)
                    + i64::from(yz)
                    - i64::from(cube);
            }
        }
    }
    chi
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A lone occupied voxel is a cube: χ = 1; the weights of its 8 corners sum to 8.
    #[test]
    fn one_cube_has_euler_characteristic_one() {
        let sum: i64 = (0..8).map(|b| WEIGHTS[1 << b]).sum();
        assert_eq!(sum, 8);
        assert_eq!(WEIGHTS[0], 0);
        // A vertex inside a solid block contributes nothing.
        assert_eq!(WEIGHTS[255], 0);
    }

    /// The union-find over listed voxels numbers the same pieces as the flood fill over the
    /// whole box, on random grids in 3-D and in the plane, in both adjacencies.
    #[test]
    fn listed_voxels_label_as_the_whole_box_does() {
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for case in 0..200 {
            let planar = case % 2 == 0;
            let dims = [
                2 + (next() % 9) as usize,
                2 + (next() % 9) as usize,
                if planar { 1 } else { 1 + (next() % 7) as usize },
            ];
            let fill = next() % 60;
            let n: usize = dims.iter().product();
            let solid: Vec<bool> = (0..n).map(|_| next() % 100 < fill).collect();
            let g = VoxelGrid {
                min: [0.0; 3],
                size: [1.0; 3],
                dims,
                solid: solid.clone(),
                planar,
            };
            let listed: Vec<usize> = (0..n).filter(|&i| solid[i]).collect();
            for adjacency in [Adjacency::Closed, Adjacency::Face] {
                let (whole, pieces) = solid_components(&g, adjacency);
                let (mine, count) = solid_components_of(&listed, dims, planar, adjacency);
                assert_eq!(count, pieces, "case {case} {dims:?}");
                let expect: Vec<u32> = listed.iter().map(|&i| whole[i]).collect();
                assert_eq!(mine, expect, "case {case} {dims:?}");
            }
        }
    }
}
