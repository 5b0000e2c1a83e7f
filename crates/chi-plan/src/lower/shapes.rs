//! Lowering of obstacle fields: shapes, motions, occupancy maps and the map obstacle.

use obstacles::shape::occupancy::VoxelMap;
use obstacles::{Motion, ObstacleSet, Rotation, Shape};

use super::{positive, vec3};
use crate::InputError;
use crate::scene::{BoxRotation, MotionSpec, ObstacleSpec, SceneSpec};

fn motion(m: Option<&MotionSpec>, sd: usize, path: &str) -> Result<Motion, InputError> {
    let Some(m) = m else {
        return Ok(Motion::default());
    };
    let velocity = match &m.velocity {
        None => [0.0; 3],
        Some(v) => vec3(v, sd, &format!("{path}.velocity"))?,
    };
    let rotation = match &m.rotation {
        None => None,
        Some(r) => {
            let rp = format!("{path}.rotation");
            let axis = match (&r.axis, sd) {
                (None, 2) => [0.0, 0.0, 1.0],
                (Some(_), 2) => {
                    return Err(InputError::new(
                        format!("{rp}.axis"),
                        "in 2-D a rotation is about z: give no axis",
                    ));
                }
                (None, _) => {
                    return Err(InputError::new(
                        format!("{rp}.axis"),
                        "a 3-D rotation needs an axis",
                    ));
                }
                (Some(a), _) => vec3(a, 3, &format!("{rp}.axis"))?,
            };
            let center = vec3(&r.center, sd, &format!("{rp}.center"))?;
            Some(
                Rotation::new(axis, center, r.angular_velocity).ok_or_else(|| {
                    InputError::new(
                        rp.clone(),
                        "needs a non-zero axis and a finite angular_velocity",
                    )
                })?,
            )
        }
    };
    Ok(Motion { rotation, velocity })
}

#[expect(
    clippy::too_many_lines,
    reason = "one arm per obstacle type, each validating its own fields"
)]
fn shape(o: &ObstacleSpec, sd: usize, path: &str) -> Result<Shape, InputError> {
    let p3 = |v: &[f64], field: &str| vec3(v, sd, &format!("{path}.{field}"));
    Ok(match o {
        ObstacleSpec::Ball { center, radius, .. } => Shape::Ball {
            center: p3(center, "center")?,
            radius: positive(*radius, &format!("{path}.radius"))?,
        },
        ObstacleSpec::Box {
            center,
            half_extents,
            rotation,
            ..
        } => {
            let he = p3(half_extents, "half_extents")?;
            let mut he3 = he;
            if sd == 2 {
                he3[2] = 1.0;
            }
            for (k, h) in he3.iter().enumerate().take(sd) {
                positive(*h, &format!("{path}.half_extents[{k}]"))?;
            }
            let wrong = |what: &str| InputError::new(format!("{path}.rotation"), what);
            let rot = match (rotation, sd) {
                (None, _) => [0.0; 3],
                (Some(BoxRotation::Angle(a)), 2) => [0.0, 0.0, *a],
                (Some(BoxRotation::AxisAngle(_)), 2) => {
                    return Err(wrong("in 2-D a rotation is one angle (radians)"));
                }
                (Some(BoxRotation::AxisAngle(v)), _) => *v,
                (Some(BoxRotation::Angle(_)), _) => {
                    return Err(wrong(
                        "in 3-D a rotation is an axis-angle vector [x, y, z] (radians)",
                    ));
                }
            };
            Shape::Box {
                center: p3(center, "center")?,
                half_extents: he3,
                rotation: rot,
            }
        }
        ObstacleSpec::Capsule { a, b, radius, .. } => Shape::Capsule {
            a: p3(a, "a")?,
            b: p3(b, "b")?,
            radius: positive(*radius, &format!("{path}.radius"))?,
        },
        ObstacleSpec::Torus {
            center,
            axis,
            major_radius,
            minor_radius,
            ..
        } => {
            if sd != 3 {
                return Err(InputError::new(
                    format!("{path}.type"),
                    "a torus needs a 3-D workspace",
                ));
            }
            let ax = p3(axis, "axis")?;
            let n = (ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]).sqrt();
            if n == 0.0 {
                return Err(InputError::new(format!("{path}.axis"), "must not be zero"));
            }
            let (major, minor) = (
                positive(*major_radius, &format!("{path}.major_radius"))?,
                positive(*minor_radius, &format!("{path}.minor_radius"))?,
            );
            if minor >= major {
                return Err(InputError::new(
                    format!("{path}.minor_radius"),
                    "must be smaller than major_radius",
                ));
            }
            Shape::Torus {
                center: p3(center, "center")?,
                axis: [ax[0] / n, ax[1] / n, ax[2] / n],
                major,
                minor,
            }
        }
        ObstacleSpec::Tube {
            points,
            radius,
            closed,
            ..
        } => {
            if sd != 3 {
                return Err(InputError::new(
                    format!("{path}.type"),
                    "a tube needs a 3-D workspace",
                ));
            }
            let pts: Vec<[f64; 3]> = points
                .iter()
                .enumerate()
                .map(|(i, p)| p3(p, &format!("points[{i}]")))
                .collect::<Result<_, _>>()?;
            if pts.len() < if *closed { 3 } else { 2 } {
                return Err(InputError::new(format!("{path}.points"), "too few points"));
            }
            Shape::Tube {
                points: pts,
                radius: positive(*radius, &format!("{path}.radius"))?,
                closed: *closed,
            }
        }
        ObstacleSpec::Mesh {
            vertices,
            triangles,
        } => {
            let pts = points_3d(vertices, sd, path, "a mesh", "vertices")?;
            Shape::mesh(pts, triangles.clone()).map_err(|e| InputError::new(path, e))?
        }
        ObstacleSpec::Convex { points } => {
            let pts = points_3d(points, sd, path, "a convex hull", "points")?;
            Shape::convex(pts).map_err(|e| InputError::new(path, e))?
        }
        ObstacleSpec::Voxels {
            origin,
            voxel_size,
            dims,
            occupied,
            runs,
        } => Shape::Voxels(voxel_map(
            origin,
            *voxel_size,
            dims,
            occupied.as_deref(),
            runs.as_deref(),
            sd,
            path,
        )?),
    })
}

/// The points of a mesh or hull, in a 3-D workspace.
fn points_3d(
    points: &[Vec<f64>],
    sd: usize,
    path: &str,
    what: &str,
    field: &str,
) -> Result<Vec<[f64; 3]>, InputError> {
    if sd != 3 {
        return Err(InputError::new(
            format!("{path}.type"),
            format!("{what} needs a 3-D workspace"),
        ));
    }
    points
        .iter()
        .enumerate()
        .map(|(i, p)| vec3(p, 3, &format!("{path}.{field}[{i}]")))
        .collect()
}

/// An occupancy map from its scene fields (2-D maps are one voxel thick about z = 0).
fn voxel_map(
    origin: &[f64],
    voxel_size: f64,
    dims: &[usize],
    occupied: Option<&[u64]>,
    runs: Option<&[[u64; 2]]>,
    sd: usize,
    path: &str,
) -> Result<VoxelMap, InputError> {
    let mut o = vec3(origin, sd, &format!("{path}.origin"))?;
    let size = positive(voxel_size, &format!("{path}.voxel_size"))?;
    if dims.len() != sd {
        return Err(InputError::new(
            format!("{path}.dims"),
            format!("give {sd} voxel counts"),
        ));
    }
    // The map is a byte a voxel before anything is planned on it: refused, like a map file,
    // before a voxel is allocated when that is more than can be afforded.
    crate::map::check_size(dims).map_err(|e| InputError::new(format!("{path}.dims"), e))?;
    let mut d = [1usize; 3];
    d[..sd].copy_from_slice(dims);
    if sd == 2 {
        o[2] = -size / 2.0;
    }
    let m = match (occupied, runs) {
        (Some(list), None) => VoxelMap::new(o, size, d, list),
        (None, Some(r)) => VoxelMap::from_runs(o, size, d, r),
        _ => {
            return Err(InputError::new(
                path,
                "give the occupied voxels as \"occupied\" (flat indices) or \"runs\" ([start, length] pairs), one of the two",
            ));
        }
    };
    m.map_err(|e| InputError::new(path, e))
}

/// The scene's obstacles (shapes in their base pose and their motions), validated.
///
/// # Errors
/// An [`InputError`] naming the offending field.
pub fn obstacle_set(spec: &SceneSpec) -> Result<ObstacleSet, InputError> {
    let sd = spec.workspace.min.len();
    if !(2..=3).contains(&sd) {
        return Err(InputError::new(
            "workspace.min",
            format!("has {sd} coordinates; scenes are 2-D or 3-D"),
        ));
    }
    let mut shapes: Vec<Shape> = spec
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| shape(o, sd, &format!("obstacles[{i}]")))
        .collect::<Result<_, _>>()?;
    let mut motions = motions(spec, sd)?;
    if let Some(m) = map_obstacle(spec)? {
        shapes.push(m);
        motions.push(Motion::default());
    }
    Ok(ObstacleSet::with_motions(
        shapes,
        motions,
        spec.robot_radius,
    ))
}

/// The scene's map as one more obstacle (after the listed ones): an occupancy map over the
/// map's cells, unknown cells blocked or free as the scene says.
fn map_obstacle(spec: &SceneSpec) -> Result<Option<Shape>, InputError> {
    let (Some(grid), Some(m)) = (&spec.map_grid, &spec.map) else {
        return Ok(None);
    };
    if spec.time.is_some() {
        return Err(InputError::new(
            "map",
            "maps are for static scenes: space-time scenes sweep primitive obstacles only",
        ));
    }
    let sd = grid.dims.len();
    let mut dims = [1usize; 3];
    dims[..sd].copy_from_slice(&grid.dims);
    let mut origin = [0.0; 3];
    origin[..sd].copy_from_slice(&grid.origin);
    if sd == 2 {
        // A 2-D map is one voxel thick about z = 0, like a 2-D voxels obstacle.
        origin[2] = -grid.resolution / 2.0;
    }
    let blocked = grid.blocked(m.unknown == crate::scene::UnknownSpec::Blocked);
    VoxelMap::from_mask(origin, grid.resolution, dims, blocked)
        .map(|v| Some(Shape::Voxels(v)))
        .map_err(|e| InputError::new("map.file", e))
}

/// Each obstacle's motion (none without a time block, where a motion is an error).
fn motions(spec: &SceneSpec, sd: usize) -> Result<Vec<Motion>, InputError> {
    spec.obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let path = format!("obstacles[{i}].motion");
            if o.motion().is_some() && spec.time.is_none() {
                return Err(InputError::new(
                    path,
                    "a moving obstacle needs a space-time scene (add a \"time\" block)",
                ));
            }
            motion(o.motion(), sd, &path)
        })
        .collect()
}
