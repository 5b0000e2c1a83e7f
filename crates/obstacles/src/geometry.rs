//! The few vector helpers the shapes, queries and skeletons share, on nalgebra's types (and
//! parry's, where a parry shape is queried).

use nalgebra::Vector3;

/// An array as nalgebra's 3-vector.
#[must_use]
pub fn vec3(p: [f64; 3]) -> Vector3<f64> {
    Vector3::from(p)
}

/// An array as parry's vector type.
#[must_use]
pub fn parry_vector(p: [f64; 3]) -> parry3d_f64::math::Vector {
    parry3d_f64::math::Vector::new(p[0], p[1], p[2])
}

/// A unit vector perpendicular to the unit vector `a`: `a` × x, or `a` × y when `a` is
/// nearly along x (so the product is never short), normalised.
#[must_use]
pub fn perpendicular(a: &Vector3<f64>) -> Vector3<f64> {
    let helper = if a.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    a.cross(&helper).normalize()
}

/// Two unit vectors orthogonal to the direction `a` and to each other, right-handed with it:
/// (u, w) with u = [`perpendicular`], w = â × u. A zero `a` is taken as x.
#[must_use]
pub fn frame(a: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let a = vec3(a).try_normalize(0.0).unwrap_or_else(Vector3::x);
    let u = perpendicular(&a);
    let w = a.cross(&u);
    (u.into(), w.into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_orthonormal_for_every_direction() {
        for a in [
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 2.0],
            [0.95, 0.1, 0.0],
            [-3.0, 4.0, 12.0],
        ] {
            let (u, w) = frame(a);
            let (a, u, w) = (vec3(a).normalize(), vec3(u), vec3(w));
            assert!((u.norm() - 1.0).abs() < 1e-12 && (w.norm() - 1.0).abs() < 1e-12);
            assert!(a.dot(&u).abs() < 1e-12 && a.dot(&w).abs() < 1e-12 && u.dot(&w).abs() < 1e-12);
            // Right-handed: a = u × w.
            assert!((u.cross(&w) - a).norm() < 1e-12);
        }
    }
}
