//! Swept collision: whether the robot ball, moved along a segment, meets an obstacle — the
//! capsule of the segment and the robot radius against the obstacle, with no sampling.
//!
//! * parry shapes (balls, boxes, capsules, tubes, convex hulls, meshes): parry's exact
//!   segment–shape distance (GJK for convex parts; for a mesh the distance to its surface,
//!   which a segment between two free points must cross to enter it);
//! * tori: the distance from the segment to the core circle, by a certified bisection on the
//!   segment parameter (distance is |b − a|-Lipschitz in it): a piece is dropped only when
//!   its lower bound clears the tube; pieces shorter than 1e-12 of the segment that cannot
//!   be decided, and bisections past [`MAX_BISECTION_STEPS`], count as a contact
//!   (conservative, never optimistic);
//! * occupancy maps: the exact segment–box distance (a convex piecewise quadratic minimised
//!   in closed form) for the occupied voxels in the segment's corridor
//!   ([`crate::shape::occupancy::VoxelMap::segment_within`]).
//!
//! An axis-aligned box around each obstacle (grown by the radius) skips far obstacles
//! first.
//!
//! Moving obstacles ([`crate::ObstacleSet::segment_blocked_during`]: the robot moves linearly from
//! a at t₀ to b at t₁ while each obstacle moves rigidly): a translating obstacle is the
//! static test in its base pose (the robot's relative path is still a segment); a turning
//! one, whatever its shape, takes the same certified bisection as above on the robot's
//! position mapped back to the obstacle's base pose, which moves at most
//! |ẋ − v| + |ω|·max |x − vt − c| per unit time. (parry's nonlinear time of impact missed a
//! contact of a rotating mesh, so it is not used.)

use parry3d_f64::math::Pose;
use parry3d_f64::shape::Segment;

use crate::motion::Motion;

use crate::shape::{Obstacle, Shape};

use crate::geometry::parry_vector as v;

/// Most distance evaluations one certified bisection may spend. Passing a tube 1e-9 outside
/// its reach at a quadratic closest point takes about 10⁵ (the pieces there must shrink to
/// 1e-10 of the segment); along the tangent of the core circle the contact is of fourth
/// order and the budget resolves gaps down to about 1e-7 of the segment's length; within a
/// hair of the reach along a whole stretch (a plateau, as beside a spinning torus) it would
/// take unboundedly many. Past this budget the segment counts as a contact: conservative,
/// and bounded (≈ 0.1 s in release).
pub const MAX_BISECTION_STEPS: usize = 1 << 20;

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
    // Distance to the circle is 1-Lipschitz in space, so len-Lipschitz in t.
    near_somewhere(|t| circle_distance(at(t), center, axis, major), len, reach)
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
            Shape::Voxels(m) => m.segment_within(a, b, grow),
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

/// Certified bisection on [0, 1]: whether `dist(t) ≤ reach` somewhere, `dist` being
/// `lipschitz`-Lipschitz in t. Pieces shorter than 1e-12 that cannot be decided count as a
/// contact.
fn near_somewhere(dist: impl Fn(f64) -> f64, lipschitz: f64, reach: f64) -> bool {
    let mut stack = vec![(0.0_f64, 1.0_f64)];
    let mut budget = MAX_BISECTION_STEPS;
    while let Some((t0, t1)) = stack.pop() {
        budget -= 1;
        if budget == 0 {
            return true; // a long near-contact: counted as a contact
        }
        let m = 0.5 * (t0 + t1);
        let d = dist(m);
        if d <= reach {
            return true;
        }
        if d - 0.5 * (t1 - t0) * lipschitz > reach {
            continue;
        }
        if t1 - t0 < 1e-12 {
            return true;
        }
        stack.push((t0, m));
        stack.push((m, t1));
    }
    false
}

impl Obstacle {
    /// Whether the robot ball of radius `grow`, moving linearly from `a` at `t0` to `b` at
    /// `t1`, meets the obstacle moving by `motion` (see the module docs).
    #[must_use]
    pub fn moving_segment_within(
        &self,
        motion: &Motion,
        (a, t0): ([f64; 3], f64),
        (b, t1): ([f64; 3], f64),
        grow: f64,
    ) -> bool {
        if motion.is_static() {
            return self.segment_within(a, b, grow);
        }
        let spins = motion.rotation.is_some_and(|r| r.angular_velocity != 0.0);
        if !spins {
            // A translation: in the obstacle's base pose the robot still moves on a straight
            // segment, so the static test is exact.
            let back = |p: [f64; 3], t: f64| -> [f64; 3] {
                std::array::from_fn(|k| p[k] - motion.velocity[k] * t)
            };
            return self.segment_within(back(a, t0), back(b, t1), grow);
        }
        // Every turning shape by certified bisection on the robot's position mapped back to
        // the obstacle's base pose, over s ∈ [0, 1]. (parry's nonlinear shape cast, used here
        // for shapes other than tori and maps before, missed a contact of a rotating mesh:
        // tests/integration/regression/rotating_mesh_passed_through_by_the_swept_test.rs.)
        let dt = t1 - t0;
        let at = |s: f64| -> [f64; 3] { std::array::from_fn(|k| a[k] + (b[k] - a[k]) * s) };
        let (w, c) = motion
            .rotation
            .map_or((0.0, [0.0; 3]), |r| (r.angular_velocity.abs(), r.center));
        let y = |s: f64| -> [f64; 3] {
            let t = t0 + dt * s;
            let p = at(s);
            std::array::from_fn(|k| p[k] - motion.velocity[k] * t - c[k])
        };
        let rel: [f64; 3] =
            std::array::from_fn(|k| (b[k] - a[k]) / dt.max(f64::MIN_POSITIVE) - motion.velocity[k]);
        let norm = |p: [f64; 3]| crate::geometry::vec3(p).norm();
        let speed = norm(rel) + w * norm(y(0.0)).max(norm(y(1.0)));
        let dist = |s: f64| self.distance(motion.invert(at(s), t0 + dt * s));
        near_somewhere(dist, speed * dt, grow)
    }
}
