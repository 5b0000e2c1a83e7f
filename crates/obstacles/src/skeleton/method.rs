//! The one entry point to the skeletonisers: [`ObstacleSet::skeletons`] builds the
//! skeletons a scene asks for — primitive, voxel or swept — by a [`Method`], checking
//! primitive skeletons against the blocked cells.

use chi_core::prelude::Singularity;

use super::voxel::{self, Adjacency, VoxelGrid};
use super::{Completeness, SkeletonError, complete, primitive, space_time};
use crate::set::ObstacleSet;
use crate::skeleton::space_time::TimeSpan;
use crate::workspace::Workspace;

/// Which skeletoniser builds the skeletons.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// The primitive skeletons when every shape has one and they carry exactly the blocked
    /// cells' holes ([`Completeness`]); the voxel skeletons otherwise (also when the
    /// primitives overlap or touch the boundary in ways only the voxel skeletoniser handles).
    #[default]
    Auto,
    /// The primitive skeletons, or an error saying why they do not serve.
    Primitive,
    /// The blocked cells thinned to a cycle basis (any union of obstacles).
    Voxel,
}

/// The blocked cells skeletons are taken from ([`Method::Voxel`]) or checked against
/// ([`Method::Primitive`], [`Method::Auto`]).
#[derive(Debug, Clone, Copy)]
pub struct BlockedCells<'a> {
    /// The cells.
    pub grid: &'a VoxelGrid,
    /// How blocked cells join (closed boxes, or faces only under swept collision).
    pub adjacency: Adjacency,
    /// What the primitive skeletons must carry of the cells' holes.
    pub completeness: Completeness,
}

/// What to build skeletons of.
#[derive(Debug, Clone, Copy)]
pub enum Request<'a> {
    /// A static scene (2-D when its cells are planar), sampled at `step`.
    Static {
        /// The workspace.
        workspace: &'a Workspace,
        /// The sampling step of boundary contacts (the shortest cell side).
        step: f64,
        /// Its blocked cells.
        cells: BlockedCells<'a>,
    },
    /// A 2-D + time scene: skeletons swept in (x, y, t), or its blocked (x, y, t) cells
    /// thinned.
    SpaceTime2d {
        /// The workspace.
        workspace: &'a Workspace,
        /// The sampling step.
        step: f64,
        /// The lattice times.
        span: &'a TimeSpan,
        /// Its blocked (x, y, t) cells.
        cells: BlockedCells<'a>,
    },
    /// A 3-D + time scene: the primitive skeletons swept (the only method in R⁴).
    SpaceTime3d {
        /// The workspace.
        workspace: &'a Workspace,
        /// The sampling step.
        step: f64,
        /// The lattice times.
        span: &'a TimeSpan,
    },
}

/// Skeletons with the obstacle each came from, in the dimension they were built in.
#[derive(Debug, Clone)]
pub enum Skeletons {
    /// Points of the plane (static 2-D scenes).
    D2(Vec<(usize, Singularity<2>)>),
    /// Loops of space, or swept points of 2-D + time.
    D3(Vec<(usize, Singularity<3>)>),
    /// Swept loops of 3-D + time.
    D4(Vec<(usize, Singularity<4>)>),
}

/// The skeletons `request` asks for, by `method`.
///
/// # Errors
/// What the skeletoniser used reports ([`SkeletonError`]); [`Method::Voxel`] for a
/// 3-D + time request, which only sweeps primitives.
pub(crate) fn skeletons(
    set: &ObstacleSet,
    method: Method,
    request: Request<'_>,
) -> Result<Skeletons, SkeletonError> {
    match request {
        Request::Static {
            workspace,
            step,
            cells,
        } => {
            let general = set.obstacles().iter().any(|o| !o.shape().is_primitive());
            // Primitive skeletons are kept only if they carry exactly the cells' holes.
            let complete = |owners: &[usize]| {
                complete::check(set, cells.grid, cells.adjacency, owners, cells.completeness)
            };
            if cells.grid.is_planar() {
                pick(
                    method,
                    general,
                    || primitive::skeletons_2d(set, workspace, step),
                    || voxel::skeletons_2d(set, cells.grid, cells.adjacency),
                    complete,
                )
                .map(Skeletons::D2)
            } else {
                pick(
                    method,
                    general,
                    || primitive::skeletons_3d(set, workspace, step),
                    || voxel::skeletons_3d(set, cells.grid, cells.adjacency),
                    complete,
                )
                .map(Skeletons::D3)
            }
        }
        Request::SpaceTime2d {
            workspace,
            step,
            span,
            cells,
        } => pick(
            method,
            false,
            || space_time::skeletons_2d(set, workspace, step, span),
            || space_time::voxel_skeletons_2d(set, cells.grid, cells.adjacency),
            |owners| {
                complete::check_space_time_2d(
                    set,
                    cells.grid,
                    cells.adjacency,
                    owners,
                    cells.completeness,
                )
            },
        )
        .map(Skeletons::D3),
        Request::SpaceTime3d { .. } if method == Method::Voxel => {
            Err(SkeletonError::VoxelInSpaceTime3d)
        }
        Request::SpaceTime3d {
            workspace,
            step,
            span,
        } => space_time::skeletons_3d(set, workspace, step, span).map(Skeletons::D4),
    }
}

/// Runs the skeletoniser `method` names. `auto` takes the primitive skeletons when every
/// shape has one (`general` is false) and `complete` accepts them (the blocked cells have as
/// many holes as they have loops), and the voxel ones otherwise (also on the errors only the
/// latter avoid); `primitive` reports what `complete` finds as an error.
fn pick<T>(
    method: Method,
    general: bool,
    primitive: impl FnOnce() -> Result<Vec<(usize, T)>, SkeletonError>,
    voxel: impl FnOnce() -> Result<Vec<(usize, T)>, SkeletonError>,
    complete: impl FnOnce(&[usize]) -> Result<(), SkeletonError>,
) -> Result<Vec<(usize, T)>, SkeletonError> {
    let owners = |sk: &[(usize, T)]| sk.iter().map(|(i, _)| *i).collect::<Vec<_>>();
    match method {
        Method::Voxel => voxel(),
        Method::Primitive => {
            let sk = primitive()?;
            complete(&owners(&sk))?;
            Ok(sk)
        }
        Method::Auto if general => voxel(),
        Method::Auto => match primitive() {
            Err(SkeletonError::Overlap { .. } | SkeletonError::Boundary { .. }) => voxel(),
            Ok(sk) if complete(&owners(&sk)).is_err() => voxel(),
            other => other,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::Shape;

    fn ring() -> ObstacleSet {
        ObstacleSet::new(
            vec![Shape::Torus {
                center: [5.0, 5.0, 5.0],
                axis: [0.0, 0.0, 1.0],
                major: 3.0,
                minor: 1.0,
            }],
            0.0,
        )
    }

    #[test]
    fn every_method_finds_the_one_loop_of_a_ring_and_voxel_sweeps_are_refused() {
        // One torus: one hole, whichever skeletoniser builds it; the cells are 0.5 wide.
        let set = ring();
        let workspace = Workspace {
            min: [0.0; 3],
            max: [10.0; 3],
        };
        let grid = VoxelGrid::from_fn([0.0; 3], [0.5; 3], [20; 3], |c| set.blocked(c));
        let cells = BlockedCells {
            grid: &grid,
            adjacency: Adjacency::Closed,
            completeness: Completeness::Exact,
        };
        for method in [Method::Auto, Method::Primitive, Method::Voxel] {
            let request = Request::Static {
                workspace: &workspace,
                step: 0.5,
                cells,
            };
            match set.skeletons(method, request) {
                Ok(Skeletons::D3(sk)) => {
                    assert_eq!(sk.len(), 1, "{method:?}");
                    assert_eq!(sk[0].0, 0, "{method:?}");
                }
                other => panic!("{method:?}: {other:?}"),
            }
        }
        let span = TimeSpan {
            first: 0.0,
            last: 1.0,
            dt: 0.5,
        };
        let swept = Request::SpaceTime3d {
            workspace: &workspace,
            step: 0.5,
            span: &span,
        };
        assert!(matches!(
            set.skeletons(Method::Voxel, swept),
            Err(SkeletonError::VoxelInSpaceTime3d)
        ));
        assert!(matches!(
            set.skeletons(Method::Auto, swept),
            Ok(Skeletons::D4(sk)) if sk.len() == 1
        ));
    }
}
