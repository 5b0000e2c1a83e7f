//! # obstacles — geometry for chi: collision predicates and skeletons
//!
//! Turns obstacle shapes into what the planner needs: a cell-centre collision predicate
//! ([`ObstacleSet::blocked`]: a point is blocked iff it lies inside an obstacle grown by the
//! robot radius) and closed chi-core singularities ([`ObstacleSet::skeletons`]: curves inside the obstacles, or
//! outside the workspace, carrying each hole the obstacles make).
//!
//! Moving obstacles ([`Motion`]: a rotation about a fixed axis, then a translation) are
//! tested by mapping the query point back to the base pose ([`ObstacleSet::blocked_at`]);
//! [`skeleton::space_time`] sweeps their skeletons into closed singularities of space + time.
//!
//! Shapes are evaluated with parry (`parry3d-f64`, so collision and χ agree in f64): balls,
//! boxes and capsules directly, tubes as chains of capsules; the torus, which parry lacks, by
//! its exact distance to the core circle. Two-dimensional scenes use the same shapes in the
//! plane z = 0 (discs, rectangles, capsules).
//!
//! Laid out like parry's shape/query split: [`set`] (the obstacle set: every question asked
//! of a scene's obstacles, in one impl), [`shape`] (shapes, meshes, occupancy maps),
//! [`query`] (segments, static and moving),
//! [`skeleton`] ([`skeleton::primitive`], [`skeleton::voxel`] with thinning, cycle basis and
//! Betti counts, [`skeleton::space_time`]), with [`motion`], [`workspace`] and [`geometry`].
//!
//! ```
//! use obstacles::{ObstacleSet, Shape, Workspace};
//! let set = ObstacleSet::new(vec![
//!     Shape::Torus { center: [5.0, 5.0, 5.0], axis: [0.0, 0.0, 1.0], major: 3.0, minor: 0.8 },
//!     Shape::Ball { center: [2.0, 2.0, 8.0], radius: 1.0 },
//! ], 0.0);
//! assert!(set.blocked([8.0, 5.0, 5.0]) && !set.blocked([5.0, 5.0, 5.0]));
//! let ws = Workspace { min: [0.0; 3], max: [10.0; 3] };
//! // One hole (the torus's core loop); the ball has none.
//! let sk = obstacles::skeleton::primitive::skeletons_3d(&set, &ws, 1.0).unwrap();
//! assert_eq!(sk.len(), 1);
//! assert_eq!(sk[0].0, 0);
//! ```

pub mod geometry;
pub mod motion;
pub mod query;
pub mod set;
pub mod shape;
pub mod skeleton;
pub mod workspace;

pub use motion::{Motion, Rotation};
pub use set::ObstacleSet;
pub use shape::{ConvexError, Obstacle, Shape};
pub use skeleton::{Completeness, Incompleteness, SkeletonError};
pub use workspace::Workspace;
