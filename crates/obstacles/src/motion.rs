//! Rigid motions of obstacles over time: a rotation about a fixed axis at constant angular
//! velocity, then a translation at constant velocity.
//!
//! The pose at time t maps a point p of the obstacle's base pose to
//! `R(ω t) (p − c) + c + v t`, R(θ) being the rotation by θ about the unit `axis` (right-hand
//! rule) and c the motion centre. A point q is in the moved obstacle iff the inverse image
//! `R(−ω t) (q − v t − c) + c` is in the base obstacle, so collision never re-poses a shape.

/// A rotation about the line through `center` along `axis`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rotation {
    /// Unit axis direction (normalised on construction).
    pub axis: [f64; 3],
    /// A point of the axis.
    pub center: [f64; 3],
    /// Angular velocity, radians per time unit (right-hand rule about `axis`).
    pub angular_velocity: f64,
}

/// A rigid motion; the default is no motion.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Applied first.
    pub rotation: Option<Rotation>,
    /// Applied after the rotation: a translation by `velocity · t`.
    pub velocity: [f64; 3],
}

fn rotate(p: [f64; 3], axis: [f64; 3], angle: f64) -> [f64; 3] {
    // Rodrigues: p cos θ + (k × p) sin θ + k (k · p)(1 − cos θ).
    let (s, c) = angle.sin_cos();
    let k = axis;
    let kxp = [
        k[1] * p[2] - k[2] * p[1],
        k[2] * p[0] - k[0] * p[2],
        k[0] * p[1] - k[1] * p[0],
    ];
    let kp = k[0] * p[0] + k[1] * p[1] + k[2] * p[2];
    std::array::from_fn(|i| p[i] * c + kxp[i] * s + k[i] * kp * (1.0 - c))
}

impl Rotation {
    /// A rotation; `None` if the axis is zero or a value is not finite.
    #[must_use]
    pub fn new(axis: [f64; 3], center: [f64; 3], angular_velocity: f64) -> Option<Self> {
        let n = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
        let finite = axis.iter().chain(&center).all(|x| x.is_finite());
        (n > 0.0 && finite && angular_velocity.is_finite()).then(|| Self {
            axis: axis.map(|a| a / n),
            center,
            angular_velocity,
        })
    }

    /// Distance of `p` from the rotation axis.
    #[must_use]
    pub fn reach(&self, p: [f64; 3]) -> f64 {
        let d: [f64; 3] = std::array::from_fn(|i| p[i] - self.center[i]);
        let along: f64 = (0..3).map(|i| d[i] * self.axis[i]).sum();
        (0..3)
            .map(|i| (d[i] - along * self.axis[i]).powi(2))
            .sum::<f64>()
            .sqrt()
    }
}

impl Motion {
    /// The rotation part at time t as an axis-angle vector (zero if none).
    #[must_use]
    pub fn rotation_vector(&self, t: f64) -> [f64; 3] {
        self.rotation
            .map_or([0.0; 3], |r| r.axis.map(|a| a * r.angular_velocity * t))
    }

    /// Rotates a direction by the rotation part at time t.
    #[must_use]
    pub fn turn(&self, d: [f64; 3], t: f64) -> [f64; 3] {
        self.rotation
            .map_or(d, |r| rotate(d, r.axis, r.angular_velocity * t))
    }

    /// Whether the obstacle stands still.
    #[must_use]
    pub fn is_static(&self) -> bool {
        self.rotation.is_none_or(|r| r.angular_velocity == 0.0)
            && self.velocity.iter().all(|&v| v == 0.0)
    }

    /// Where the base-pose point `p` is at time `t`.
    #[must_use]
    pub fn apply(&self, p: [f64; 3], t: f64) -> [f64; 3] {
        let mut q = p;
        if let Some(r) = &self.rotation {
            let d: [f64; 3] = std::array::from_fn(|i| q[i] - r.center[i]);
            let d = rotate(d, r.axis, r.angular_velocity * t);
            q = std::array::from_fn(|i| d[i] + r.center[i]);
        }
        std::array::from_fn(|i| q[i] + self.velocity[i] * t)
    }

    /// The base-pose point that is at `q` at time `t` (the inverse of [`Motion::apply`]).
    #[must_use]
    pub fn invert(&self, q: [f64; 3], t: f64) -> [f64; 3] {
        let mut p: [f64; 3] = std::array::from_fn(|i| q[i] - self.velocity[i] * t);
        if let Some(r) = &self.rotation {
            let d: [f64; 3] = std::array::from_fn(|i| p[i] - r.center[i]);
            let d = rotate(d, r.axis, -r.angular_velocity * t);
            p = std::array::from_fn(|i| d[i] + r.center[i]);
        }
        p
    }

    /// The time step that keeps a sampled sweep of a skeleton within `tolerance` of the true
    /// moving skeleton, for skeleton points within `reach` of the rotation axis and skeleton
    /// edges no longer than `edge`. `None` means any step will do (no rotation: a translation
    /// is reproduced exactly by linear interpolation).
    ///
    /// Between samples Δt apart, a point's true path is an arc of angle x = |ω|Δt; the chord
    /// deviates from it by the sagitta reach·(1 − cos(x/2)) ≤ reach·x²/8, and splitting the
    /// twisted quadrilateral of one skeleton edge into two triangles deviates from the ruled
    /// surface by at most edge·x/4. The step solves reach·x²/8 + edge·x/4 = tolerance.
    #[must_use]
    pub fn time_step(&self, reach: f64, edge: f64, tolerance: f64) -> Option<f64> {
        let w = self.rotation.map_or(0.0, |r| r.angular_velocity.abs());
        if w == 0.0 {
            return None;
        }
        let (a, b, c) = (reach / 8.0, edge / 4.0, -tolerance);
        let x = if a > 0.0 {
            (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a)
        } else if b > 0.0 {
            -c / b
        } else {
            return None;
        };
        Some(x / w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invert_undoes_apply_and_rotation_is_right_handed() {
        let m = Motion {
            rotation: Rotation::new([0.0, 0.0, 2.0], [1.0, 1.0, 0.0], 0.5),
            velocity: [0.1, -0.2, 0.3],
        };
        let p = [2.0, 1.0, 0.5];
        for t in [0.0, 0.7, -3.0, 10.0] {
            let q = m.apply(p, t);
            let back = m.invert(q, t);
            for i in 0..3 {
                assert!((back[i] - p[i]).abs() < 1e-12);
            }
        }
        // A quarter turn about +z takes +x to +y.
        let quarter = Motion {
            rotation: Rotation::new([0.0, 0.0, 1.0], [0.0; 3], std::f64::consts::FRAC_PI_2),
            velocity: [0.0; 3],
        };
        let q = quarter.apply([1.0, 0.0, 0.0], 1.0);
        assert!((q[0]).abs() < 1e-12 && (q[1] - 1.0).abs() < 1e-12);
    }

    /// The deviation bound the step is derived from, checked against the exact sagitta of
    /// sampled circles.
    #[test]
    fn time_step_keeps_sagitta_within_tolerance() {
        let m = Motion {
            rotation: Rotation::new([0.0, 0.0, 1.0], [0.0; 3], 0.3),
            velocity: [0.0; 3],
        };
        for (reach, tol) in [(1.0, 0.01), (5.0, 0.2), (40.0, 0.5)] {
            let dt = m.time_step(reach, 0.0, tol).unwrap();
            let x = 0.3 * dt;
            let sagitta = reach * (1.0 - (x / 2.0).cos());
            assert!(sagitta <= tol, "{sagitta} > {tol}");
            // Not needlessly fine: the bound x²/8 is within 1% of the sagitta here.
            assert!(sagitta > 0.99 * tol, "{sagitta} ≪ {tol}");
        }
    }
}
