//! Obstacle shapes ([`Shape`]: primitives, [`mesh`]es, [`occupancy`] maps), an obstacle ready
//! for queries, the set of a scene's obstacles and its cell-centre collision predicate.

use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{Ball, Capsule, ConvexPolyhedron, Cuboid, TriMesh, TriMeshFlags};

pub mod mesh;
pub mod occupancy;

use crate::motion::Motion;
use mesh::MeshError;
use occupancy::VoxelMap;

/// One obstacle primitive, in world coordinates (3-D; 2-D scenes use z = 0).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A ball (a disc in 2-D).
    Ball {
        /// Centre.
        center: [f64; 3],
        /// Radius.
        radius: f64,
    },
    /// A box: centre, half extents, and a rotation as an axis-angle vector (radians; in 2-D a
    /// rotation about z).
    Box {
        /// Centre.
        center: [f64; 3],
        /// Half extents along the box's own axes.
        half_extents: [f64; 3],
        /// Axis-angle rotation (direction = axis, length = angle).
        rotation: [f64; 3],
    },
    /// A capsule: the segment a–b grown by `radius`.
    Capsule {
        /// One end of the axis.
        a: [f64; 3],
        /// The other end.
        b: [f64; 3],
        /// Radius.
        radius: f64,
    },
    /// A torus: the circle of radius `major` about `axis` through `center`, grown by `minor`.
    Torus {
        /// Centre.
        center: [f64; 3],
        /// Unit axis (normalised on construction).
        axis: [f64; 3],
        /// Major radius (of the core circle).
        major: f64,
        /// Minor radius (of the tube), smaller than `major`.
        minor: f64,
    },
    /// A tube of `radius` along a polyline, closed (a loop) or open.
    Tube {
        /// The polyline's vertices.
        points: Vec<[f64; 3]>,
        /// Radius.
        radius: f64,
        /// Whether the last point joins the first.
        closed: bool,
    },
    /// A closed triangle mesh, triangles counter-clockwise seen from outside (build it with
    /// [`Shape::mesh`], which checks that; an unchecked mesh that parry rejects blocks
    /// nothing).
    Mesh {
        /// Vertex positions.
        vertices: Vec<[f64; 3]>,
        /// Vertex indices per triangle.
        triangles: Vec<[u32; 3]>,
    },
    /// The convex hull of points (build it with [`Shape::convex`]).
    Convex {
        /// The points (the hull's vertices and any inside it).
        points: Vec<[f64; 3]>,
    },
    /// An occupancy map.
    Voxels(VoxelMap),
}

/// Why a convex hull cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConvexError {
    /// Fewer than four points, a coordinate that is not finite, or all points in a plane.
    #[error(
        "the convex hull of these {0} points has no volume: give four or more finite points not all in one plane"
    )]
    Flat(usize),
}

impl Shape {
    /// A mesh obstacle, checked to be closed and outward-oriented ([`crate::shape::mesh::check`]).
    ///
    /// # Errors
    /// The [`MeshError`] naming the first defect.
    pub fn mesh(vertices: Vec<[f64; 3]>, triangles: Vec<[u32; 3]>) -> Result<Shape, MeshError> {
        crate::shape::mesh::check(&vertices, &triangles)?;
        Ok(Shape::Mesh {
            vertices,
            triangles,
        })
    }

    /// A convex polyhedron: the hull of `points`.
    ///
    /// # Errors
    /// [`ConvexError::Flat`] if the hull has no volume.
    pub fn convex(points: Vec<[f64; 3]>) -> Result<Shape, ConvexError> {
        let finite = points.iter().flatten().all(|x| x.is_finite());
        if points.len() < 4 || !finite || hull(&points).is_none() {
            return Err(ConvexError::Flat(points.len()));
        }
        Ok(Shape::Convex { points })
    }

    /// Whether the shape has a primitive skeleton (see [`crate::skeleton`]); the others
    /// need the voxel skeletoniser.
    #[must_use]
    pub fn is_primitive(&self) -> bool {
        matches!(
            self,
            Shape::Ball { .. }
                | Shape::Box { .. }
                | Shape::Capsule { .. }
                | Shape::Torus { .. }
                | Shape::Tube { .. }
        )
    }

    /// A tube's axis segments (the last joins the first when it is closed); none for other
    /// shapes.
    pub fn tube_segments(&self) -> impl Iterator<Item = ([f64; 3], [f64; 3])> + '_ {
        let (points, closed): (&[[f64; 3]], bool) = match self {
            Shape::Tube { points, closed, .. } => (points, *closed),
            _ => (&[], false),
        };
        let n = points.len();
        let segs = if closed { n } else { n.saturating_sub(1) };
        (0..segs).map(move |i| (points[i], points[(i + 1) % n]))
    }

    /// The shape in its pose at time t under `motion`.
    #[must_use]
    pub fn moved(&self, motion: &Motion, t: f64) -> Shape {
        let at = |p: &[f64; 3]| motion.apply(*p, t);
        match self {
            Shape::Ball { center, radius } => Shape::Ball {
                center: at(center),
                radius: *radius,
            },
            Shape::Box {
                center,
                half_extents,
                rotation,
            } => {
                let q = |r: [f64; 3]| {
                    nalgebra::UnitQuaternion::from_scaled_axis(nalgebra::Vector3::from(r))
                };
                let r = (q(motion.rotation_vector(t)) * q(*rotation)).scaled_axis();
                Shape::Box {
                    center: at(center),
                    half_extents: *half_extents,
                    rotation: [r.x, r.y, r.z],
                }
            }
            Shape::Capsule { a, b, radius } => Shape::Capsule {
                a: at(a),
                b: at(b),
                radius: *radius,
            },
            Shape::Torus {
                center,
                axis,
                major,
                minor,
            } => Shape::Torus {
                center: at(center),
                axis: motion.turn(*axis, t),
                major: *major,
                minor: *minor,
            },
            Shape::Tube {
                points,
                radius,
                closed,
            } => Shape::Tube {
                points: points.iter().map(at).collect(),
                radius: *radius,
                closed: *closed,
            },
            Shape::Mesh {
                vertices,
                triangles,
            } => Shape::Mesh {
                vertices: vertices.iter().map(at).collect(),
                triangles: triangles.clone(),
            },
            Shape::Convex { points } => Shape::Convex {
                points: points.iter().map(at).collect(),
            },
            // A map stays axis-aligned: only the motion's translation applies (scenes refuse
            // a rotating map).
            Shape::Voxels(m) => Shape::Voxels(m.translated(motion.velocity.map(|v| v * t))),
        }
    }
}

/// An axis-aligned box around a shape: its parts' boxes, a torus's box around its outer
/// sphere, a map's extent.
fn bounds(shape: &Shape, parts: &[Part]) -> ([f64; 3], [f64; 3]) {
    match shape {
        Shape::Torus {
            center,
            major,
            minor,
            ..
        } => (
            center.map(|c| c - major - minor),
            center.map(|c| c + major + minor),
        ),
        Shape::Voxels(m) => {
            let (o, s, d) = (m.origin(), m.voxel_size(), m.dims());
            (o, std::array::from_fn(|k| o[k] + s * d[k] as f64))
        }
        _ => {
            let mut lo = [f64::INFINITY; 3];
            let mut hi = [f64::NEG_INFINITY; 3];
            for part in parts {
                let (pose, s) = part.parry();
                let b = s.compute_aabb(&pose);
                for k in 0..3 {
                    lo[k] = lo[k].min(b.mins[k]);
                    hi[k] = hi[k].max(b.maxs[k]);
                }
            }
            (lo, hi)
        }
    }
}

/// The convex hull of `points` as a triangle mesh (for drawing), if it has volume.
#[must_use]
pub fn hull_mesh(points: &[[f64; 3]]) -> Option<crate::shape::mesh::TriangleMesh> {
    let h = hull(points)?;
    let (v, t) = h.to_trimesh();
    Some((v.iter().map(|p| [p.x, p.y, p.z]).collect(), t))
}

/// parry's convex hull of `points`, if it has volume.
fn hull(points: &[[f64; 3]]) -> Option<ConvexPolyhedron> {
    let pts: Vec<Vector> = points.iter().map(|&p| v(p)).collect();
    let h = ConvexPolyhedron::from_convex_hull(&pts)?;
    // A flat hull comes back with no volume; the mass properties say so.
    let vol = parry3d_f64::shape::Shape::mass_properties(&h, 1.0).mass();
    (vol > 0.0).then_some(h)
}

use crate::geometry::parry_vector as v;

/// An obstacle ready for queries.
#[derive(Debug, Clone)]
pub struct Obstacle {
    shape: Shape,
    /// Parry parts: the shape itself, or the capsules of a tube (a torus has none: it is
    /// queried analytically).
    parts: Vec<Part>,
    /// An axis-aligned box holding the obstacle (lower, upper corner).
    bounds: ([f64; 3], [f64; 3]),
}

#[derive(Debug, Clone)]
enum Part {
    Ball(Pose, Ball),
    Cuboid(Pose, Cuboid),
    Capsule(Capsule),
    Convex(ConvexPolyhedron),
    Mesh(Box<TriMesh>),
}

impl Part {
    fn distance(&self, p: Vector) -> f64 {
        if let Part::Mesh(m) = self {
            // An oriented mesh: inside by its pseudo-normals, else the distance to the
            // surface.
            if m.contains_local_point(p) {
                return 0.0;
            }
            return m.distance_to_local_point(p, false);
        }
        let (pose, shape) = self.parry();
        shape.distance_to_point(&pose, p, true)
    }

    /// The part as a parry shape and its pose.
    fn parry(&self) -> (Pose, &dyn parry3d_f64::shape::Shape) {
        match self {
            Part::Ball(pose, b) => (*pose, b),
            Part::Cuboid(pose, c) => (*pose, c),
            Part::Capsule(c) => (Pose::identity(), c),
            Part::Convex(c) => (Pose::identity(), c),
            Part::Mesh(m) => (Pose::identity(), m.as_ref()),
        }
    }
}

impl Obstacle {
    /// Prepares a shape for queries.
    #[must_use]
    pub fn new(shape: Shape) -> Self {
        let parts = match &shape {
            Shape::Ball { center, radius } => vec![Part::Ball(
                Pose::from_translation(v(*center)),
                Ball::new(*radius),
            )],
            Shape::Box {
                center,
                half_extents,
                rotation,
            } => vec![Part::Cuboid(
                Pose::new(v(*center), v(*rotation)),
                Cuboid::new(v(*half_extents)),
            )],
            Shape::Capsule { a, b, radius } => {
                vec![Part::Capsule(Capsule::new(v(*a), v(*b), *radius))]
            }
            Shape::Torus { .. } | Shape::Voxels(_) => Vec::new(),
            Shape::Mesh {
                vertices,
                triangles,
            } => TriMesh::with_flags(
                vertices.iter().map(|&p| v(p)).collect(),
                triangles.clone(),
                TriMeshFlags::ORIENTED,
            )
            .map(|m| vec![Part::Mesh(Box::new(m))])
            .unwrap_or_default(),
            Shape::Convex { points } => hull(points).map(Part::Convex).into_iter().collect(),
            Shape::Tube { radius, .. } => shape
                .tube_segments()
                .map(|(a, b)| Part::Capsule(Capsule::new(v(a), v(b), *radius)))
                .collect(),
        };
        let bounds = bounds(&shape, &parts);
        Self {
            shape,
            parts,
            bounds,
        }
    }

    /// An axis-aligned box holding the obstacle: (lower corner, upper corner).
    #[must_use]
    pub fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        self.bounds
    }

    /// The parry parts (none for a torus, which is queried analytically).
    pub(crate) fn parry_parts(
        &self,
    ) -> impl Iterator<Item = (Pose, &dyn parry3d_f64::shape::Shape)> {
        self.parts.iter().map(Part::parry)
    }

    /// The shape.
    #[must_use]
    pub fn shape(&self) -> &Shape {
        &self.shape
    }

    /// Distance from `p` to the obstacle (0 inside).
    #[must_use]
    pub fn distance(&self, p: [f64; 3]) -> f64 {
        if let Shape::Torus {
            center,
            axis,
            major,
            minor,
        } = &self.shape
        {
            let d = [p[0] - center[0], p[1] - center[1], p[2] - center[2]];
            let along = d[0] * axis[0] + d[1] * axis[1] + d[2] * axis[2];
            let radial = [
                d[0] - along * axis[0],
                d[1] - along * axis[1],
                d[2] - along * axis[2],
            ];
            let rho =
                (radial[0] * radial[0] + radial[1] * radial[1] + radial[2] * radial[2]).sqrt();
            return ((rho - major).hypot(along) - minor).max(0.0);
        }
        if let Shape::Voxels(m) = &self.shape {
            return m.distance(p);
        }
        self.parts
            .iter()
            .map(|part| part.distance(v(p)))
            .fold(f64::INFINITY, f64::min)
    }

    /// Cell-centre semantics: `p` is blocked iff it lies inside the obstacle grown by `grow`
    /// (closed: distance ≤ grow).
    #[must_use]
    pub fn contains(&self, p: [f64; 3], grow: f64) -> bool {
        if let Shape::Voxels(m) = &self.shape {
            return m.contains(p, grow);
        }
        self.distance(p) <= grow
    }
}
