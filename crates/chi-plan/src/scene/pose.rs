//! Moving an obstacle of a parsed scene (replanning after it moved): the rigid pose update
//! the session applies for `set_obstacle_pose`.

use super::{BoxRotation, ObstacleSpec, SceneSpec};
use crate::InputError;

impl SceneSpec {
    /// The scene with obstacle `index` moved rigidly: rotated by the axis-angle vector
    /// `rotation` (radians; in 2-D only its z entry counts) about its reference point (its
    /// centre; a capsule's midpoint; a tube's vertex centroid), then translated by
    /// `translation` (one entry per spatial axis). For replanning after an obstacle moved.
    ///
    /// # Errors
    /// An [`InputError`] for an index out of range or vectors of the wrong length.
    pub fn with_obstacle_pose(
        &self,
        index: usize,
        translation: &[f64],
        rotation: [f64; 3],
    ) -> Result<SceneSpec, InputError> {
        let sd = self.workspace.min.len();
        let path = format!("obstacles[{index}]");
        if translation.len() != sd || translation.iter().any(|x| !x.is_finite()) {
            return Err(InputError::new(
                "translation",
                format!("give {sd} finite numbers"),
            ));
        }
        if rotation.iter().any(|x| !x.is_finite()) {
            return Err(InputError::new("rotation", "give finite numbers"));
        }
        let rotation = if sd == 2 {
            [0.0, 0.0, rotation[2]]
        } else {
            rotation
        };
        let mut out = self.clone();
        let o = out
            .obstacles
            .get_mut(index)
            .ok_or_else(|| InputError::new(path, "no such obstacle"))?;
        let q = nalgebra::UnitQuaternion::from_scaled_axis(nalgebra::Vector3::from(rotation));
        let reference = reference_point(o, rotation)?;
        let t = three(translation);
        let moved = |p: &mut Vec<f64>| {
            let r = q * (three(p) - reference) + reference + t;
            for (k, x) in p.iter_mut().enumerate() {
                *x = r[k];
            }
        };
        match o {
            ObstacleSpec::Ball { center, .. } => moved(center),
            ObstacleSpec::Box {
                center,
                rotation: r,
                ..
            } => {
                moved(center);
                let own = nalgebra::Vector3::from(r.map_or([0.0; 3], BoxRotation::scaled_axis));
                let composed = (q * nalgebra::UnitQuaternion::from_scaled_axis(own)).scaled_axis();
                *r = Some(if sd == 2 {
                    BoxRotation::Angle(composed.z)
                } else {
                    BoxRotation::AxisAngle([composed.x, composed.y, composed.z])
                });
            }
            ObstacleSpec::Capsule { a, b, .. } => {
                moved(a);
                moved(b);
            }
            ObstacleSpec::Torus { center, axis, .. } => {
                moved(center);
                let turned = q * three(axis);
                for (k, x) in axis.iter_mut().enumerate() {
                    *x = turned[k];
                }
            }
            ObstacleSpec::Tube { points, .. }
            | ObstacleSpec::Mesh {
                vertices: points, ..
            }
            | ObstacleSpec::Convex { points } => points.iter_mut().for_each(moved),
            ObstacleSpec::Voxels { origin, .. } => moved(origin),
        }
        Ok(out)
    }
}

fn three(v: &[f64]) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::new(v[0], v[1], v.get(2).copied().unwrap_or(0.0))
}

/// The point an obstacle is rotated about: its centre, a capsule's midpoint, the centroid
/// of a tube's, mesh's or hull's points, a voxel map's origin (which only translates).
fn reference_point(
    o: &ObstacleSpec,
    rotation: [f64; 3],
) -> Result<nalgebra::Vector3<f64>, InputError> {
    Ok(match o {
        ObstacleSpec::Ball { center, .. }
        | ObstacleSpec::Box { center, .. }
        | ObstacleSpec::Torus { center, .. } => three(center),
        ObstacleSpec::Capsule { a, b, .. } => (three(a) + three(b)) / 2.0,
        ObstacleSpec::Tube { points, .. }
        | ObstacleSpec::Mesh {
            vertices: points, ..
        }
        | ObstacleSpec::Convex { points } => {
            points
                .iter()
                .map(|p| three(p))
                .sum::<nalgebra::Vector3<f64>>()
                / points.len().max(1) as f64
        }
        ObstacleSpec::Voxels { origin, .. } => {
            if rotation.iter().any(|&r| r != 0.0) {
                return Err(InputError::new(
                    "rotation",
                    "a voxel map stays axis-aligned: it can only be translated",
                ));
            }
            three(origin)
        }
    })
}
