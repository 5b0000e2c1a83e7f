//! Swept collision: whether the robot ball, moved along a segment, meets an obstacle — the
//! capsule of the segment and the robot radius against the obstacle, with no sampling.
//!
//! * parry shapes (balls, boxes, capsules, tubes, convex hulls, meshes): parry's exact
//!   segment–shape distance (GJK for convex parts; for a mesh the distance to its surface,
//!   which a segment between two free points must cross to enter it);
//! * tori: the distance from the segment to the core circle, by a certified bisection on the
//!   segment parameter (distance is |b − a|-Lipschitz in it): a piece is dropped only when
//!   its lower bound clears the tube; pieces shorter than 1e-12 of the segment that cannot
//!   be decided count as a contact (conservative, never optimistic);
//! * occupancy maps: the exact segment–box distance for the occupied voxels near the
//!   segment.
//!
//! An axis-aligned box around each obstacle (grown by the radius) skips far obstacles
//! first.

use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::{Cuboid, Segment};

use crate::shape::{Obstacle, ObstacleSet, Shape};

fn v(p: [f64; 3]) -> Vector {
    Vector::new(p[0], p[1], p[2])
}

/// Distance from `p` to the circle of radius `major` about the unit `axis` through `center`.
fn circle_distance(p: [f64; 3], center: [f64; 3], axis: [f64; 3], major: f64) -> f64 {
    let d: [f64; 3] = std::array::from_fn(|k| p[k] - center[k]);
    let along: f64 = (0..3).map(|k| d[k] * axis[k]).sum();
    let radial: f64 = (0..3)
        .map(|k| (d[k] - along * axis[k]).powi(2))
        .sum::<f64>()
        .sqrt();
    // Coordinates are within ±1e15 (scenes refuse more), so the squares cannot overflow and
    // the plain root is as accurate as `hypot` at a fraction of the cost.
    let off = radial - major;
    (off * off + along * along).sqrt()
}

/// Whether the segment a–b comes within `reach` of the circle (certified bisection).
fn segment_near_circle(
    a: [f64; 3],
    b: [f64; 3],
    circle: ([f64; 3], [f64; 3], f64),
    reach: f64,
) -> bool {
    let (center, axis, major) = circle;
    let len = (0..3).map(|k| (b[k] - a[k]).powi(2)).sum::<f64>().sqrt();
    let at = |t: f64| -> [f64; 3] { std::array::from_fn(|k| a[k] + (b[k] - a[k]) * t) };
    let mut stack = vec![(0.0_f64, 1.0_f64)];
    while let Some((t0, t1)) = stack.pop() {
        let m = 0.5 * (t0 + t1);
        let d = circle_distance(at(m), center, axis, major);
        if d <= reach {
            return true;
        }
        // Every point of the piece is within len·(t1 − t0)/2 of its middle.
        let half = 0.5 * (t1 - t0) * len;
        if d - half > reach {
            continue;
        }
        if t1 - t0 < 1e-12 {
            return true; // undecidable in f64: count it as a contact
        }
        stack.push((t0, m));
        stack.push((m, t1));
    }
    false
}

impl Obstacle {
    /// Whether the segment a–b passes within `grow` of the obstacle (its capsule of radius
    /// `grow` meets it). The ends should be free points: a segment entirely inside a mesh
    /// does not meet its surface.
    #[must_use]
    pub fn segment_within(&self, a: [f64; 3], b: [f64; 3], grow: f64) -> bool {
        match self.shape() {
            Shape::Torus {
                center,
                axis,
                major,
                minor,
            } => segment_near_circle(a, b, (*center, *axis, *major), minor + grow),
            Shape::Voxels(m) => {
                let lo: [f64; 3] = std::array::from_fn(|k| a[k].min(b[k]) - grow);
                let hi: [f64; 3] = std::array::from_fn(|k| a[k].max(b[k]) + grow);
                let seg = Segment::new(v(a), v(b));
                let half = m.voxel_size() / 2.0;
                let cube = Cuboid::new(Vector::splat(half));
                m.voxels_meeting(lo, hi).any(|c| {
                    let pose = Pose::from_translation(v(c));
                    parry3d_f64::query::distance(&Pose::identity(), &seg, &pose, &cube)
                        .map_or(true, |d| d.distance <= grow)
                })
            }
            _ => {
                let seg = Segment::new(v(a), v(b));
                self.parry_parts().any(|(pose, shape)| {
                    // A pair parry cannot measure counts as a contact.
                    parry3d_f64::query::distance(&Pose::identity(), &seg, &pose, shape)
                        .map_or(true, |d| d.distance <= grow)
                })
            }
        }
    }
}

impl ObstacleSet {
    /// Swept semantics for an edge: whether the robot ball moved from `a` to `b` meets any
    /// obstacle (see the module docs). `a` and `b` should be free.
    ///
    /// ```
    /// use obstacles::{ObstacleSet, Shape};
    /// let set = ObstacleSet::new(vec![Shape::Ball { center: [0.0, 0.0, 0.0], radius: 1.0 }], 0.25);
    /// assert!(set.segment_blocked([-2.0, 1.2, 0.0], [2.0, 1.2, 0.0])); // 1.2 < 1.25
    /// assert!(!set.segment_blocked([-2.0, 1.3, 0.0], [2.0, 1.3, 0.0]));
    /// ```
    #[must_use]
    pub fn segment_blocked(&self, a: [f64; 3], b: [f64; 3]) -> bool {
        let r = self.robot_radius();
        let lo: [f64; 3] = std::array::from_fn(|k| a[k].min(b[k]));
        let hi: [f64; 3] = std::array::from_fn(|k| a[k].max(b[k]));
        self.candidates(lo, hi).into_iter().any(|i| {
            let o = &self.obstacles()[i];
            let (olo, ohi) = o.bounds();
            let near = (0..3).all(|k| lo[k] <= ohi[k] + r && hi[k] >= olo[k] - r);
            near && o.segment_within(a, b, r)
        })
    }
}
