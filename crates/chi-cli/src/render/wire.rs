//! Wireframes of the scene's shapes: polylines on their surfaces, in the base pose.

use obstacles::Shape;
use obstacles::geometry::frame;

fn circle(c: [f64; 3], u: [f64; 3], v: [f64; 3], r: f64, n: usize) -> Vec<[f64; 3]> {
    (0..=n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            let (s, co) = a.sin_cos();
            std::array::from_fn(|k| c[k] + r * (co * u[k] + s * v[k]))
        })
        .collect()
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    if n == 0.0 { a } else { a.map(|x| x / n) }
}

/// A box's edges (a rectangle in 2-D).
fn box_wire(
    center: [f64; 3],
    half_extents: [f64; 3],
    rotation: [f64; 3],
    sd: usize,
) -> Vec<Vec<[f64; 3]>> {
    let q = nalgebra::UnitQuaternion::from_scaled_axis(nalgebra::Vector3::from(rotation));
    let corner = |sx: f64, sy: f64, sz: f64| {
        let local = nalgebra::Vector3::new(
            sx * half_extents[0],
            sy * half_extents[1],
            if sd == 2 { 0.0 } else { sz * half_extents[2] },
        );
        let p = q * local;
        [center[0] + p.x, center[1] + p.y, center[2] + p.z]
    };
    let face = |sz: f64| {
        vec![
            corner(-1.0, -1.0, sz),
            corner(1.0, -1.0, sz),
            corner(1.0, 1.0, sz),
            corner(-1.0, 1.0, sz),
            corner(-1.0, -1.0, sz),
        ]
    };
    let mut out = vec![face(-1.0)];
    if sd == 3 {
        out.push(face(1.0));
        for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            out.push(vec![corner(sx, sy, -1.0), corner(sx, sy, 1.0)]);
        }
    }
    out
}

/// A wireframe of a shape: polylines on its surface.
pub(super) fn wireframe(shape: &Shape, sd: usize) -> Vec<Vec<[f64; 3]>> {
    const X: [f64; 3] = [1.0, 0.0, 0.0];
    const Y: [f64; 3] = [0.0, 1.0, 0.0];
    const Z: [f64; 3] = [0.0, 0.0, 1.0];
    match shape {
        Shape::Ball { center, radius } => {
            if sd == 2 {
                vec![circle(*center, X, Y, *radius, 48)]
            } else {
                vec![
                    circle(*center, X, Y, *radius, 48),
                    circle(*center, X, Z, *radius, 48),
                    circle(*center, Y, Z, *radius, 48),
                ]
            }
        }
        Shape::Box {
            center,
            half_extents,
            rotation,
        } => box_wire(*center, *half_extents, *rotation, sd),
        Shape::Capsule { a, b, radius } => {
            let d: [f64; 3] = std::array::from_fn(|k| b[k] - a[k]);
            let (u, v) = if sd == 2 {
                let n = unit([-d[1], d[0], 0.0]);
                (n, unit(d))
            } else {
                frame(d)
            };
            let mut out = vec![circle(*a, u, v, *radius, 32), circle(*b, u, v, *radius, 32)];
            for s in [-1.0, 1.0] {
                out.push(vec![
                    std::array::from_fn(|k| a[k] + s * radius * u[k]),
                    std::array::from_fn(|k| b[k] + s * radius * u[k]),
                ]);
            }
            out
        }
        Shape::Torus {
            center,
            axis,
            major,
            minor,
        } => {
            let (u, v) = frame(*axis);
            let mut out = vec![
                circle(*center, u, v, major + minor, 64),
                circle(*center, u, v, major - minor, 64),
            ];
            for s in [-1.0, 1.0] {
                let c: [f64; 3] = std::array::from_fn(|k| center[k] + s * minor * axis[k]);
                out.push(circle(c, u, v, *major, 64));
            }
            for i in 0..12 {
                let a = f64::from(i) / 12.0 * std::f64::consts::TAU;
                let (s, co) = a.sin_cos();
                let dir: [f64; 3] = std::array::from_fn(|k| co * u[k] + s * v[k]);
                let c: [f64; 3] = std::array::from_fn(|k| center[k] + major * dir[k]);
                out.push(circle(c, dir, *axis, *minor, 16));
            }
            out
        }
        Shape::Tube { radius, .. } => {
            let mut out = Vec::new();
            for (a, b) in shape.tube_segments() {
                let d: [f64; 3] = std::array::from_fn(|k| b[k] - a[k]);
                let (u, v) = frame(d);
                out.push(circle(a, u, v, *radius, 16));
                for w in [u, v] {
                    for s in [-1.0, 1.0] {
                        out.push(vec![
                            std::array::from_fn(|k| a[k] + s * radius * w[k]),
                            std::array::from_fn(|k| b[k] + s * radius * w[k]),
                        ]);
                    }
                }
            }
            out
        }
        Shape::Mesh {
            vertices,
            triangles,
        } => mesh_wire(vertices, triangles),
        Shape::Convex { points } => obstacles::shape::hull_mesh(points)
            .map(|(v, t)| mesh_wire(&v, &t))
            .unwrap_or_default(),
        Shape::Voxels(m) => voxels_wire(m, sd),
    }
}

/// The boxes of a map's occupied voxels, up to a few thousand; beyond, the map's bounds.
fn voxels_wire(m: &obstacles::shape::occupancy::VoxelMap, sd: usize) -> Vec<Vec<[f64; 3]>> {
    let (o, s, d) = (m.origin(), m.voxel_size(), m.dims());
    let voxel_box = |lo: [f64; 3], size: [f64; 3]| {
        let c: [f64; 3] = std::array::from_fn(|k| lo[k] + size[k] / 2.0);
        box_wire(c, size.map(|x| x / 2.0), [0.0; 3], sd)
    };
    if m.occupied().len() > 4096 {
        return voxel_box(o, std::array::from_fn(|k| s * d[k] as f64));
    }
    m.occupied()
        .iter()
        .flat_map(|&i| {
            let c = [i % d[0], (i / d[0]) % d[1], i / (d[0] * d[1])];
            voxel_box(std::array::from_fn(|k| o[k] + c[k] as f64 * s), [s; 3])
        })
        .collect()
}

/// A mesh's edges, each once.
fn mesh_wire(vertices: &[[f64; 3]], triangles: &[[u32; 3]]) -> Vec<Vec<[f64; 3]>> {
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]));
            if seen.insert((a, b)) {
                out.push(vec![vertices[a as usize], vertices[b as usize]]);
            }
        }
    }
    out
}
