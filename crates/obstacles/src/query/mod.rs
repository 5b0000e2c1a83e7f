//! Collision queries beyond a point's (which [`crate::ObstacleSet::blocked`] and, for moving
//! obstacles, [`crate::ObstacleSet::blocked_at`] answer): [`segment`], whether the robot ball
//! moved along a segment meets an obstacle, in the base pose or while the obstacles move.

pub mod segment;
