//! Skeletons: closed singularities that carry the holes the obstacles make in free space,
//! three ways — [`primitive`] (per-shape cores: a torus's circle, a closed tube's axis,
//! pillars closed through the outside), [`voxel`] (any union of obstacles, from its blocked
//! cells: thinning and a cycle basis, with Betti counts to check the others) and
//! [`space_time`] (skeletons swept along their obstacle's motion), chosen by [`method`]
//! ([`crate::ObstacleSet::skeletons`], the one entry point), with [`complete`] checking
//! primitive skeletons against the blocked cells' Betti counts. This module holds what they
//! share: their errors and the completeness rule.

pub mod complete;
pub mod method;
pub mod primitive;
pub mod space_time;
pub mod voxel;

/// Why skeletons could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SkeletonError {
    /// Overlapping obstacles whose union may hold loops the primitives do not.
    #[error(
        "obstacles {a} and {b} overlap and {cause}; such unions need the voxel skeletoniser: use \"skeleton\": \"auto\" or \"voxel\", or separate them"
    )]
    Overlap {
        /// One obstacle.
        a: usize,
        /// Another.
        b: usize,
        /// What makes the overlap unsafe.
        cause: OverlapCause,
    },
    /// An obstacle touches the workspace boundary in a way that cannot be closed yet.
    #[error(
        "obstacle {obstacle} touches the workspace boundary in {patches} separate places{}; this cannot be closed through the outside yet",
        .cause.map(|c| format!(" and {c}")).unwrap_or_default()
    )]
    Boundary {
        /// The obstacle.
        obstacle: usize,
        /// Number of separate contact patches.
        patches: usize,
        /// What else keeps it from being closed, if anything.
        cause: Option<BoundaryCause>,
    },
    /// A shape that has no skeleton in this dimension.
    #[error("obstacle {obstacle}: {why}")]
    Unsupported {
        /// The obstacle.
        obstacle: usize,
        /// Detail.
        why: String,
    },
    /// The primitive skeletons do not carry the holes of the blocked cells
    /// ([`complete::check`]).
    #[error("{0}; use \"skeleton\": \"auto\" or \"voxel\"")]
    Incomplete(Incompleteness),
    /// The skeleton failed chi-core's validation (a degenerate polyline, …).
    #[error("obstacle {obstacle}: its skeleton is invalid: {why}")]
    Invalid {
        /// The obstacle.
        obstacle: usize,
        /// chi-core's message.
        why: String,
    },
    /// Voxel skeletons were asked of a 3-D + time scene, which only sweeps primitives.
    #[error(
        "\"voxel\" skeletons are for static and 2-D + time scenes; 3-D + time scenes sweep the primitive skeletons"
    )]
    VoxelInSpaceTime3d,
}

/// The primitive skeletons miss holes the blocked cells have, or have loops the cells do
/// not (see [`complete::check`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Incompleteness {
    /// One obstacle's own blocked cells disagree with its own skeleton.
    Obstacle {
        /// The obstacle.
        obstacle: usize,
        /// Holes its blocked cells make in the free space.
        holes: usize,
        /// Loops (2-D: points) of its primitive skeleton.
        loops: usize,
    },
    /// Each obstacle agrees with its skeleton, but their blocked cells touch (each other or
    /// the workspace boundary) and make another number of holes together.
    Contact {
        /// Obstacles whose blocked cells form one connected piece (empty if none is found).
        obstacles: Vec<usize>,
        /// Holes of all the blocked cells.
        holes: usize,
        /// Loops of all the primitive skeletons.
        loops: usize,
    },
}

impl std::fmt::Display for Incompleteness {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Obstacle {
                obstacle,
                holes,
                loops,
            } => write!(
                f,
                "obstacle {obstacle}: its blocked cells make {holes} hole(s) in the free space but its primitive skeleton has {loops} (a tube closed on itself but not marked closed, a tube crossing itself, or an obstacle the cells do not resolve)"
            ),
            Self::Contact {
                obstacles,
                holes,
                loops,
            } => {
                write!(
                    f,
                    "the blocked cells make {holes} hole(s) in the free space but the primitive skeletons have {loops}"
                )?;
                match obstacles.as_slice() {
                    [] => Ok(()),
                    list => write!(
                        f,
                        " (the cells of obstacles {} touch and form one piece)",
                        list.iter()
                            .map(ToString::to_string)
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                }
            }
        }
    }
}

/// What makes an overlap of two obstacles unsafe for the primitive skeletons.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OverlapCause {
    /// One of them is not convex (a torus or tube).
    NotConvex,
    /// One of them overlaps a third obstacle (an arch, a ring of pieces).
    ThirdObstacle,
    /// They touch the workspace boundary (a loop through the outside).
    Boundary,
}

impl std::fmt::Display for OverlapCause {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::NotConvex => "one of them is not convex (a torus or tube)",
            Self::ThirdObstacle => {
                "one of them overlaps a third obstacle (an arch, a ring of pieces)"
            }
            Self::Boundary => "they touch the workspace boundary (a loop through the outside)",
        })
    }
}

/// What else keeps an obstacle touching the workspace boundary from being closed through
/// the outside.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoundaryCause {
    /// It has a hole of its own (a closed tube).
    OwnHole,
    /// It is not convex.
    NotConvex,
    /// Only the obstacle grown by the robot radius reaches the boundary.
    GrownOnly,
}

impl std::fmt::Display for BoundaryCause {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::OwnHole => "has a hole of its own",
            Self::NotConvex => "is not convex",
            Self::GrownOnly => "only the grown obstacle reaches it",
        })
    }
}

/// What [`complete::check`] asks of the primitive skeletons.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Completeness {
    /// As many loops as the blocked cells have holes (cell-centre collision).
    Exact,
    /// At least as many loops as the blocked cells have holes, for every obstacle and for
    /// all together (swept collision).
    NoneMissing,
}
