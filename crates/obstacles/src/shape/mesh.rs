//! Closed triangle meshes: the checks that make a mesh a solid whose inside is well defined.
//!
//! A mesh obstacle must bound a solid: every edge shared by exactly two triangles that run
//! it in opposite directions (closed and consistently oriented), no degenerate triangle, and
//! the triangles facing outward (counter-clockwise seen from outside, so the signed volume
//! is positive). parry's pseudo-normal inside test relies on all of it.

use crate::geometry::vec3;

/// A triangle mesh: vertex positions and vertex indices per triangle.
pub type TriangleMesh = (Vec<[f64; 3]>, Vec<[u32; 3]>);

/// Why a mesh is not a closed, outward-oriented solid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// Too few vertices or triangles to close a solid.
    #[error(
        "a closed mesh needs at least 4 vertices and 4 triangles, not {vertices} and {triangles}"
    )]
    TooSmall {
        /// Vertices given.
        vertices: usize,
        /// Triangles given.
        triangles: usize,
    },
    /// A vertex coordinate is not finite.
    #[error("vertex {0} has a coordinate that is not a finite number")]
    NonFinite(usize),
    /// A triangle names a vertex that does not exist.
    #[error("triangle {triangle} names vertex {vertex}, but there are only {count} vertices")]
    Index {
        /// The triangle.
        triangle: usize,
        /// The index it names.
        vertex: u64,
        /// Number of vertices.
        count: usize,
    },
    /// A triangle with a repeated vertex or no area.
    #[error("triangle {0} is degenerate (a repeated vertex, or no area)")]
    Degenerate(usize),
    /// An edge used by one triangle only: the mesh has a hole.
    #[error("edge ({a}, {b}) borders only triangle {triangle}: the mesh is not closed")]
    Open {
        /// One end.
        a: u32,
        /// The other end.
        b: u32,
        /// The triangle that has it.
        triangle: usize,
    },
    /// Two triangles run an edge the same way: one is flipped (or the edge is shared by more
    /// than two triangles).
    #[error(
        "edge {a}→{b} runs the same way in triangles {first} and {second}: one of them is flipped, or more than two triangles share the edge"
    )]
    Flipped {
        /// Edge start.
        a: u32,
        /// Edge end.
        b: u32,
        /// One triangle.
        first: usize,
        /// The other.
        second: usize,
    },
    /// Consistently oriented, but inward.
    #[error(
        "the triangles face inward (signed volume {volume:.3e}): reverse each triangle's vertex order"
    )]
    Inward {
        /// The (negative) signed volume.
        volume: f64,
    },
}

/// Checks that `triangles` over `vertices` bound a solid (see the module docs).
///
/// ```
/// use obstacles::shape::mesh::{check, MeshError};
/// let v = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
/// let t = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
/// assert_eq!(check(&v, &t), Ok(()));
/// // One triangle reversed: its edges now run the same way as its neighbours'.
/// let flipped = [[0, 1, 2], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
/// assert!(matches!(check(&v, &flipped), Err(MeshError::Flipped { .. })));
/// ```
///
/// # Errors
/// The first [`MeshError`] found.
pub fn check(vertices: &[[f64; 3]], triangles: &[[u32; 3]]) -> Result<(), MeshError> {
    if let Some(i) = vertices
        .iter()
        .position(|v| v.iter().any(|x| !x.is_finite()))
    {
        return Err(MeshError::NonFinite(i));
    }
    for (t, tri) in triangles.iter().enumerate() {
        if let Some(&v) = tri.iter().find(|&&v| v as usize >= vertices.len()) {
            return Err(MeshError::Index {
                triangle: t,
                vertex: u64::from(v),
                count: vertices.len(),
            });
        }
        let [a, b, c] = tri.map(|v| vec3(vertices[v as usize]));
        let (u, w) = (b - a, c - a);
        let area2 = u.cross(&w).norm();
        let longest = u.norm().max(w.norm()).max((c - b).norm());
        if tri[0] == tri[1]
            || tri[1] == tri[2]
            || tri[0] == tri[2]
            || area2 <= 1e-12 * longest * longest
        {
            return Err(MeshError::Degenerate(t));
        }
    }
    let mut directed: std::collections::HashMap<(u32, u32), usize> =
        std::collections::HashMap::with_capacity(3 * triangles.len());
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            let e = (tri[k], tri[(k + 1) % 3]);
            if let Some(&first) = directed.get(&e) {
                return Err(MeshError::Flipped {
                    a: e.0,
                    b: e.1,
                    first,
                    second: t,
                });
            }
            directed.insert(e, t);
        }
    }
    // In triangle order, so the error names the first open edge found.
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            if !directed.contains_key(&(b, a)) {
                return Err(MeshError::Open { a, b, triangle: t });
            }
        }
    }
    // Closed and consistent but too small to hold volume (two triangles back to back).
    if vertices.len() < 4 || triangles.len() < 4 {
        return Err(MeshError::TooSmall {
            vertices: vertices.len(),
            triangles: triangles.len(),
        });
    }
    let volume = signed_volume(vertices, triangles);
    if volume <= 0.0 {
        return Err(MeshError::Inward { volume });
    }
    Ok(())
}

/// The signed volume a closed mesh encloses (positive when its triangles face outward).
#[must_use]
pub fn signed_volume(vertices: &[[f64; 3]], triangles: &[[u32; 3]]) -> f64 {
    triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| vec3(vertices[v as usize]));
            let bc = b.cross(&c);
            (0..3).map(|k| a[k] * bc[k]).sum::<f64>() / 6.0
        })
        .sum()
}

/// A torus as a closed outward mesh: `n` segments around the axis (z, through `center`),
/// `m` around the tube. For tests and examples that compare a mesh with the primitive.
#[must_use]
pub fn torus(center: [f64; 3], major: f64, minor: f64, n: u32, m: u32) -> TriangleMesh {
    let mut vertices = Vec::new();
    for i in 0..n {
        let u = f64::from(i) / f64::from(n) * std::f64::consts::TAU;
        for j in 0..m {
            let w = f64::from(j) / f64::from(m) * std::f64::consts::TAU;
            let r = major + minor * w.cos();
            vertices.push([
                center[0] + r * u.cos(),
                center[1] + r * u.sin(),
                center[2] + minor * w.sin(),
            ]);
        }
    }
    let id = |i: u32, j: u32| (i % n) * m + (j % m);
    let mut triangles = Vec::new();
    for i in 0..n {
        for j in 0..m {
            // Counter-clockwise seen from outside: (u, w) increasing is outward-right-handed.
            triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    (vertices, triangles)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube() -> TriangleMesh {
        let v: Vec<[f64; 3]> = (0..8)
            .map(|i| [f64::from(i & 1), f64::from((i >> 1) & 1), f64::from(i >> 2)])
            .collect();
        let quads = [
            [0, 2, 3, 1], // z = 0, seen from below
            [4, 5, 7, 6], // z = 1
            [0, 1, 5, 4], // y = 0
            [2, 6, 7, 3], // y = 1
            [0, 4, 6, 2], // x = 0
            [1, 3, 7, 5], // x = 1
        ];
        let t = quads
            .iter()
            .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .collect();
        (v, t)
    }

    #[test]
    fn a_cube_is_a_unit_solid() {
        let (v, t) = cube();
        assert_eq!(check(&v, &t), Ok(()));
        assert!((signed_volume(&v, &t) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn each_defect_is_named() {
        let (v, t) = cube();
        let mut open = t.clone();
        open.pop();
        assert!(matches!(check(&v, &open), Err(MeshError::Open { .. })));
        let mut flipped = t.clone();
        flipped[3].swap(0, 1);
        assert!(matches!(
            check(&v, &flipped),
            Err(MeshError::Flipped { .. })
        ));
        let inward: Vec<[u32; 3]> = t.iter().map(|&[a, b, c]| [a, c, b]).collect();
        assert!(matches!(check(&v, &inward), Err(MeshError::Inward { .. })));
        let mut bad = t.clone();
        bad[0][1] = 99;
        assert!(matches!(
            check(&v, &bad),
            Err(MeshError::Index { vertex: 99, .. })
        ));
        let mut degenerate = t;
        degenerate[0] = [0, 0, 1];
        assert!(matches!(
            check(&v, &degenerate),
            Err(MeshError::Degenerate(0))
        ));
    }

    #[test]
    fn a_torus_mesh_is_closed_and_encloses_about_its_volume() {
        let (v, t) = torus([0.0; 3], 3.0, 1.0, 64, 32);
        assert_eq!(check(&v, &t), Ok(()));
        // 2π² R r², less the faceting (inscribed polygons): within 1 %.
        let exact = 2.0 * std::f64::consts::PI.powi(2) * 3.0;
        let vol = signed_volume(&v, &t);
        assert!(vol < exact && vol > 0.99 * exact, "{vol} vs {exact}");
    }
}
