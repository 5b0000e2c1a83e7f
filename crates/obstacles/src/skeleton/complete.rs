//! Whether primitive skeletons carry the holes of the blocked cells: the Betti count of the
//! cells ([`betti::hole_count`]) against the number of loops, for all obstacles together and
//! for each alone, with the obstacles whose touching cells make a difference named. The
//! primitive rules see each obstacle alone; an open tube whose ends meet, a tube crossing
//! itself, an obstacle thinner than a cell, or obstacles whose cells touch can make the cells'
//! topology another.

use super::voxel::{Adjacency, VoxelGrid, betti};
use super::{Completeness, Incompleteness, SkeletonError};
use crate::set::ObstacleSet;

/// Checks that primitive skeletons owned by `owners` (one entry per loop or point, its
/// obstacle) carry the holes of the blocked cells `grid` in the topology `adjacency`
/// ([`betti::hole_count`]). The primitive rules see each obstacle alone; an open
/// tube whose ends meet, a tube crossing itself, an obstacle thinner than a cell, or
/// obstacles whose cells touch can make the cells' topology another.
///
/// `rule` says what must hold: [`Completeness::Exact`] (cell-centre collision, where the
/// lattice sees exactly the blocked cells) asks for as many holes as loops;
/// [`Completeness::NoneMissing`] (swept collision, where edges also avoid obstacles that
/// block no cell centre, such as a wall thinner than a cell) asks only that no obstacle,
/// and no set of them, has more holes in its cells than loops.
///
/// # Errors
/// [`SkeletonError::Incomplete`], naming the first obstacle whose own cells disagree
/// with its own skeleton, else the obstacles whose touching cells make the difference.
pub fn check(
    set: &ObstacleSet,
    grid: &VoxelGrid,
    adjacency: Adjacency,
    owners: &[usize],
    rule: Completeness,
) -> Result<(), SkeletonError> {
    let grow = set.robot_radius();
    check_with(
        set,
        grid,
        adjacency,
        owners,
        rule,
        |i, c| set.obstacles()[i].contains(c, grow),
        |i| {
            let (lo, hi) = set.obstacles()[i].bounds();
            Some((lo.map(|x| x - grow), hi.map(|x| x + grow)))
        },
    )
}

/// [`check`] with `blocks(i, centre)` saying whether obstacle i
/// blocks the voxel at `centre`, and `bounds(i)` a box holding every voxel it blocks
/// (`None`: anywhere in the grid).
pub(crate) fn check_with(
    set: &ObstacleSet,
    grid: &VoxelGrid,
    adjacency: Adjacency,
    owners: &[usize],
    rule: Completeness,
    blocks: impl Fn(usize, [f64; 3]) -> bool,
    bounds: impl Fn(usize) -> Option<([f64; 3], [f64; 3])>,
) -> Result<(), SkeletonError> {
    let holes = betti::hole_count(grid, adjacency);
    let fits = |holes: usize, loops: usize| match rule {
        Completeness::Exact => holes == loops,
        Completeness::NoneMissing => holes <= loops,
    };
    let all_fit = fits(holes, owners.len());
    if all_fit && rule == Completeness::Exact {
        return Ok(());
    }
    for i in 0..set.obstacles().len() {
        let own = own_cells(grid, bounds(i), |c| blocks(i, c));
        let (h, l) = (
            betti::hole_count(&own, adjacency),
            owners.iter().filter(|&&w| w == i).count(),
        );
        if !fits(h, l) {
            return Err(SkeletonError::Incomplete(Incompleteness::Obstacle {
                obstacle: i,
                holes: h,
                loops: l,
            }));
        }
    }
    if all_fit {
        return Ok(());
    }
    Err(SkeletonError::Incomplete(Incompleteness::Contact {
        obstacles: touching_piece(grid, adjacency, set.obstacles().len(), &blocks),
        holes,
        loops: owners.len(),
    }))
}

/// The solid voxels of `grid` that `blocks` says one obstacle blocks, as a grid of their own:
/// the part of `grid` within `bounds` widened by a voxel on every side (so that the
/// obstacle's cells touch that grid's outside only where they touch `grid`'s), or all of it.
fn own_cells(
    grid: &VoxelGrid,
    bounds: Option<([f64; 3], [f64; 3])>,
    blocks: impl Fn([f64; 3]) -> bool,
) -> VoxelGrid {
    let (lo, hi): ([usize; 3], [usize; 3]) = match bounds {
        None => ([0; 3], grid.dims.map(|d| d - 1)),
        Some((blo, bhi)) => {
            let index = |x: f64, k: usize| {
                let i = ((x - grid.min[k]) / grid.size[k]).floor();
                #[expect(
                    clippy::cast_possible_truncation,
                    clippy::cast_sign_loss,
                    reason = "clamped to the grid's index range"
                )]
                let i = i.clamp(0.0, (grid.dims[k] - 1) as f64) as usize;
                i
            };
            let lo = std::array::from_fn(|k| {
                if grid.size[k] > 0.0 && blo[k].is_finite() {
                    index(blo[k], k).saturating_sub(1)
                } else {
                    0
                }
            });
            let hi = std::array::from_fn(|k| {
                if grid.size[k] > 0.0 && bhi[k].is_finite() {
                    (index(bhi[k], k) + 1).min(grid.dims[k] - 1)
                } else {
                    grid.dims[k] - 1
                }
            });
            (lo, hi)
        }
    };
    let dims: [usize; 3] = std::array::from_fn(|k| hi[k] - lo[k] + 1);
    let min = std::array::from_fn(|k| grid.min[k] + lo[k] as f64 * grid.size[k]);
    let mut solid = vec![false; dims[0] * dims[1] * dims[2]];
    for z in 0..dims[2] {
        for y in 0..dims[1] {
            for x in 0..dims[0] {
                let c = [x + lo[0], y + lo[1], z + lo[2]];
                let v = grid.index(c);
                solid[(z * dims[1] + y) * dims[0] + x] = grid.solid[v] && blocks(grid.centre(c));
            }
        }
    }
    // The widened box reaches the grid's border only where the obstacle's box does: there
    // its outside is the grid's outside; elsewhere a layer of free voxels separates the two.
    VoxelGrid {
        min,
        size: grid.size,
        dims,
        solid,
        planar: grid.planar,
    }
}

/// The obstacles blocking the first connected piece of `grid`'s solid voxels that more than
/// one of the `n` obstacles blocks (empty if there is none).
fn touching_piece(
    grid: &VoxelGrid,
    adjacency: Adjacency,
    n: usize,
    blocks: &impl Fn(usize, [f64; 3]) -> bool,
) -> Vec<usize> {
    let (label, pieces) = betti::solid_components(grid, adjacency);
    let mut owners: Vec<Vec<usize>> = vec![Vec::new(); pieces];
    for (v, &l) in label.iter().enumerate() {
        let Some(piece) = owners.get_mut(l as usize) else {
            continue;
        };
        let c = grid.centre(grid.coords(v));
        for i in (0..n).filter(|&i| blocks(i, c)) {
            if !piece.contains(&i) {
                piece.push(i);
            }
        }
    }
    owners
        .into_iter()
        .find(|o| o.len() > 1)
        .map(|mut o| {
            o.sort_unstable();
            o
        })
        .unwrap_or_default()
}

/// Checks that swept skeletons owned by `owners` carry exactly the holes of the cells the
/// obstacles block in space-time: `grid` is the (x, y, t) grid of a 2-D + time lattice
/// (its last axis time, a voxel per lattice time), its outside standing for the rest of
/// space and time, as the sweeps close there ([`check`] in
/// space-time).
///
/// # Errors
/// As [`check`].
pub fn check_space_time_2d(
    set: &ObstacleSet,
    grid: &VoxelGrid,
    adjacency: Adjacency,
    owners: &[usize],
    rule: Completeness,
) -> Result<(), SkeletonError> {
    let grow = set.robot_radius();
    check_with(
        set,
        grid,
        adjacency,
        owners,
        rule,
        |i, c| set.obstacles()[i].contains(set.motion(i).invert([c[0], c[1], 0.0], c[2]), grow),
        |_| None,
    )
}
