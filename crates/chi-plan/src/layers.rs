//! What a picture draws of a built planner: the skeletons it keyed and the map it read.
//!
//! Pictures take these from the planner ([`crate::planner::Planner::layers`]) rather than
//! rebuild anything from the scene, so a picture shows exactly the singularities whose
//! winding the class keys count — voxel skeletons of a map as well as primitive ones.

use std::sync::Arc;

use crate::map::OccupancyGrid;

/// One singularity component as drawn: the obstacle it came from and its simplices, each a
/// list of vertices in world coordinates (x, y, z, t): z = 0 in 2-D, t = 0 in static scenes.
#[derive(Debug, Clone, PartialEq)]
pub struct SkeletonLayer {
    /// The obstacle's index in the scene (the map is the last obstacle).
    pub obstacle: usize,
    /// The component's simplices: points (2-D), edges (3-D, 2-D + time), triangles
    /// (3-D + time).
    pub simplices: Vec<Vec<[f64; 4]>>,
}

/// A built planner's layers.
#[derive(Debug, Clone, Default)]
pub struct Layers {
    /// The singularity components, in key order.
    pub skeletons: Vec<SkeletonLayer>,
    /// The scene's map, if it has one, and whether its unknown cells are blocked.
    pub map: Option<(Arc<OccupancyGrid>, bool)>,
    /// The map's obstacle index (the last obstacle), so its voxels are drawn as a raster.
    pub map_obstacle: Option<usize>,
}

/// Pads a lattice point of `D` coordinates to (x, y, z, t): `space` coordinates are space,
/// a further one is time.
pub(crate) fn pad(p: &[f64], space: usize) -> [f64; 4] {
    let mut out = [0.0; 4];
    out[..space].copy_from_slice(&p[..space]);
    if p.len() > space {
        out[3] = p[space];
    }
    out
}
