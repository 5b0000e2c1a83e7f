//! Scene files: the workspace, lattice, obstacles, start, goal and query of a planning job.
//!
//! ```json
//! { "workspace": {"min": [0,0,0], "max": [16,16,16]},
//!   "grid": {"cells": [16,16,16], "connectivity": "full"},
//!   "robot_radius": 0.0,
//!   "obstacles": [ {"type": "torus", "center": [8,8,8], "axis": [0,0,1], "major_radius": 3.6, "minor_radius": 0.9} ],
//!   "start": [1.5,1.5,1.5], "goal": [14.5,14.5,14.5],
//!   "query": {"k": 10, "epsilon": 1.0} }
//! ```
//!
//! A `"time": {"steps": 20, "dt": 1.0, "weight": 1.0}` block makes it a space-time scene
//! (D = spatial dims + 1), where any obstacle may carry a `"motion"` (a rotation about an
//! axis, then a velocity). README.md states the exact semantics.
//!
//! (About 600 lines: one serde type per JSON object of the format, each field documented,
//! and the parse entry points; the whole format reads in one file.)

mod pose;

use serde::Deserialize;

use crate::InputError;

/// The workspace box.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkspaceSpec {
    /// Lower corner; its length is D (2 or 3).
    pub min: Vec<f64>,
    /// Upper corner.
    pub max: Vec<f64>,
}

/// The lattice.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// Cells per axis.
    pub cells: Vec<usize>,
    /// `full` (3^D − 1 neighbours, the default) or `axis` (2D).
    #[serde(default)]
    pub connectivity: ConnectivitySpec,
}

/// Lattice connectivity.
#[derive(Debug, Clone, Copy, Deserialize, Default, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ConnectivitySpec {
    /// All neighbours sharing a corner.
    #[default]
    Full,
    /// Face neighbours only.
    Axis,
}

/// One obstacle.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase", deny_unknown_fields)]
pub enum ObstacleSpec {
    /// A ball (disc in 2-D).
    Ball {
        /// Centre.
        center: Vec<f64>,
        /// Radius.
        radius: f64,
        /// How it moves (space-time scenes).
        #[serde(default)]
        motion: Option<MotionSpec>,
    },
    /// A box (rectangle in 2-D).
    Box {
        /// Centre.
        center: Vec<f64>,
        /// Half extents.
        half_extents: Vec<f64>,
        /// Rotation: an axis-angle vector in 3-D (radians), an angle about z in 2-D.
        #[serde(default)]
        rotation: Option<BoxRotation>,
        /// How it moves (space-time scenes).
        #[serde(default)]
        motion: Option<MotionSpec>,
    },
    /// A capsule.
    Capsule {
        /// One end.
        a: Vec<f64>,
        /// The other end.
        b: Vec<f64>,
        /// Radius.
        radius: f64,
        /// How it moves (space-time scenes).
        #[serde(default)]
        motion: Option<MotionSpec>,
    },
    /// A torus (3-D).
    Torus {
        /// Centre.
        center: Vec<f64>,
        /// Axis direction.
        axis: Vec<f64>,
        /// Radius of the core circle.
        major_radius: f64,
        /// Radius of the tube.
        minor_radius: f64,
        /// How it moves (space-time scenes).
        #[serde(default)]
        motion: Option<MotionSpec>,
    },
    /// A tube along a polyline (3-D).
    Tube {
        /// Vertices.
        points: Vec<Vec<f64>>,
        /// Radius.
        radius: f64,
        /// Whether it closes into a loop.
        #[serde(default)]
        closed: bool,
        /// How it moves (space-time scenes).
        #[serde(default)]
        motion: Option<MotionSpec>,
    },
    /// A closed triangle mesh (3-D): triangles counter-clockwise seen from outside.
    Mesh {
        /// Vertex positions.
        vertices: Vec<Vec<f64>>,
        /// Vertex indices per triangle.
        triangles: Vec<[u32; 3]>,
    },
    /// The convex hull of points (3-D).
    Convex {
        /// The points.
        points: Vec<Vec<f64>>,
    },
    /// An occupancy map: `dims` cubic voxels of edge `voxel_size` from `origin`, occupied
    /// ones listed by flat index (iz·ny + iy)·nx + ix (`occupied`) or as runs
    /// `[start, length]` of flat indices (`runs`).
    Voxels {
        /// Lower corner (one entry per axis).
        origin: Vec<f64>,
        /// Voxel edge.
        voxel_size: f64,
        /// Voxels per axis.
        dims: Vec<usize>,
        /// Occupied flat indices.
        #[serde(default)]
        occupied: Option<Vec<u64>>,
        /// Runs of occupied flat indices.
        #[serde(default)]
        runs: Option<Vec<[u64; 2]>>,
    },
}

/// Query options as written in the scene (all optional).
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct QuerySpec {
    /// Number of classes (default 10).
    pub k: Option<usize>,
    /// Weighted A* inflation ε ≥ 1 (default 1).
    pub epsilon: Option<f64>,
    /// Cost limit.
    pub max_cost: Option<f64>,
    /// Expansion limit (default 10 000 000).
    pub max_expansions: Option<usize>,
    /// State cap (default 20 000 000).
    pub max_states: Option<usize>,
    /// Byte cap on the search: states, open list and per-class rows (default 4 GiB).
    pub max_bytes: Option<usize>,
    /// Wall-clock limit on the search in seconds (default none).
    pub max_seconds: Option<f64>,
    /// The A* heuristic (default `auto`).
    pub heuristic: Option<HeuristicSpec>,
    /// Only this class key.
    pub target: Option<Vec<i64>>,
    /// Never these class keys.
    pub forbidden: Option<Vec<Vec<i64>>>,
    /// Only these class keys.
    pub allowed: Option<Vec<Vec<i64>>>,
    /// Per component, the largest admitted |χ|.
    pub max_abs_chi: Option<Vec<f64>>,
    /// Only the class of this path (points from start to goal).
    pub same_class_as: Option<Vec<Vec<f64>>>,
    /// Check χ of every returned path against its class key (always on in debug builds;
    /// `--verify` on the command line). A disagreement is an error.
    pub verify: Option<bool>,
    /// Where the search keeps its states: `auto` (default: dense rows while they fit 32 MiB,
    /// then a hash table), `dense` (rows up to a quarter of `max_bytes`) or `sparse` (the
    /// table from the start). Results are the same; time and memory differ.
    pub state_storage: Option<StateStorageSpec>,
    /// Shorten each returned path within its class (any-angle shortcuts and a continuous
    /// relaxation, each step kept only if collision-free and of the same class delta): the
    /// class's `cost` is then the smoothed length, `lattice_cost` the lattice path's, and
    /// classes are re-sorted by `cost` with `lattice_rank` their place in lattice order.
    pub smooth: Option<bool>,
    /// With `smooth`: rounds of continuous relaxation after the shortcuts (default 0; each
    /// round splits long segments, moves points towards their neighbours' midpoints and
    /// shortcuts again — shorter paths in 3-D, at several times the shortcuts' cost).
    pub smooth_rounds: Option<usize>,
}

/// A box's rotation, radians: one angle about z (2-D scenes) or an axis-angle vector
/// (3-D scenes).
#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(
    untagged,
    expecting = "a rotation: one angle about z in 2-D or an axis-angle vector [x, y, z] in 3-D (radians)"
)]
pub enum BoxRotation {
    /// An angle about z.
    Angle(f64),
    /// An axis-angle vector: the axis scaled by the angle.
    AxisAngle([f64; 3]),
}

impl BoxRotation {
    /// The rotation as an axis-angle vector (an angle about z is (0, 0, angle)).
    #[must_use]
    pub fn scaled_axis(self) -> [f64; 3] {
        match self {
            Self::Angle(a) => [0.0, 0.0, a],
            Self::AxisAngle(v) => v,
        }
    }
}

/// `query.heuristic`: see the README's query section for what `auto` picks.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum HeuristicSpec {
    /// `exact` on small and space-time lattices, `lazy` on larger static ones, `octile` above
    /// (with a switch to `lazy` in mid-search where it widens over classes).
    Auto,
    /// The exact cost-to-go from a backward search over the whole lattice.
    Exact,
    /// Exact values computed on demand by a backward search resumed as needed.
    Lazy,
    /// The distance on an empty lattice of the scene's moves.
    Octile,
    /// The straight-line distance.
    Euclidean,
    /// None (Dijkstra).
    Zero,
}

/// `query.state_storage`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum StateStorageSpec {
    /// Dense rows while they fit 32 MiB, then a hash table.
    Auto,
    /// Dense rows while they fit a quarter of `max_bytes`.
    Dense,
    /// A hash table from the start.
    Sparse,
}

impl QuerySpec {
    /// These options with every field that `over` sets taken from `over` (how the skins
    /// apply a call's options over the scene's query). One place, so that no skin forgets a
    /// field.
    #[must_use]
    pub fn overridden_by(&self, over: QuerySpec) -> QuerySpec {
        // Destructured so that a new field does not compile until it is merged here.
        let QuerySpec {
            k,
            epsilon,
            max_cost,
            max_expansions,
            max_states,
            max_bytes,
            max_seconds,
            heuristic,
            target,
            forbidden,
            allowed,
            max_abs_chi,
            same_class_as,
            verify,
            state_storage,
            smooth,
            smooth_rounds,
        } = over;
        let base = self.clone();
        QuerySpec {
            k: k.or(base.k),
            epsilon: epsilon.or(base.epsilon),
            max_cost: max_cost.or(base.max_cost),
            max_expansions: max_expansions.or(base.max_expansions),
            max_states: max_states.or(base.max_states),
            max_bytes: max_bytes.or(base.max_bytes),
            max_seconds: max_seconds.or(base.max_seconds),
            heuristic: heuristic.or(base.heuristic),
            target: target.or(base.target),
            forbidden: forbidden.or(base.forbidden),
            allowed: allowed.or(base.allowed),
            max_abs_chi: max_abs_chi.or(base.max_abs_chi),
            same_class_as: same_class_as.or(base.same_class_as),
            verify: verify.or(base.verify),
            state_storage: state_storage.or(base.state_storage),
            smooth: smooth.or(base.smooth),
            smooth_rounds: smooth_rounds.or(base.smooth_rounds),
        }
    }
}

/// A whole scene.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// The workspace box.
    pub workspace: WorkspaceSpec,
    /// The lattice.
    pub grid: GridSpec,
    /// The robot's radius: obstacles are grown by it (default 0).
    #[serde(default)]
    pub robot_radius: f64,
    /// The obstacles.
    #[serde(default)]
    pub obstacles: Vec<ObstacleSpec>,
    /// Start point.
    pub start: Vec<f64>,
    /// Goal point.
    pub goal: Vec<f64>,
    /// Query options.
    #[serde(default)]
    pub query: QuerySpec,
    /// Present in space-time scenes: the lattice's time axis.
    #[serde(default)]
    pub time: Option<TimeSpec>,
    /// How skeletons are built (default `auto`), and which holes count.
    #[serde(default)]
    pub skeleton: SkeletonChoice,
    /// Which edges are free (default `cell-centre`).
    #[serde(default)]
    pub collision: CollisionSpec,
    /// A map file whose grid is the lattice (it sets `workspace` and `grid.cells`).
    #[serde(default)]
    pub map: Option<MapSpec>,
    /// The map file's grid, read when the scene was parsed.
    #[serde(skip)]
    pub map_grid: Option<std::sync::Arc<crate::map::OccupancyGrid>>,
}

/// A scene's `"map"` block: `{"file": "depot.3dmap", "unknown": "blocked"}`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapSpec {
    /// The map file (its type from its extension); relative paths resolve against the scene
    /// file's folder.
    pub file: std::path::PathBuf,
    /// Whether cells the map does not know are `blocked` (default) or `free`.
    #[serde(default)]
    pub unknown: UnknownSpec,
}

/// What cells a map does not know are.
#[derive(Debug, Clone, Copy, Deserialize, Default, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum UnknownSpec {
    /// Obstacles (the safe reading).
    #[default]
    Blocked,
    /// Free space.
    Free,
}

/// Collision semantics.
#[derive(Debug, Clone, Copy, Deserialize, Default, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum CollisionSpec {
    /// A cell is blocked iff its centre is in an obstacle grown by the robot radius; an edge
    /// exists iff every cell of the box it spans is free (no corner cutting).
    #[default]
    CellCentre,
    /// Cells as `cell-centre`; an edge exists iff the robot ball swept along it (a capsule)
    /// meets no obstacle — exact, no sampling (static scenes).
    Swept,
}

/// How a scene's skeletons are built.
#[derive(Debug, Clone, Copy, Deserialize, Default, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum SkeletonSpec {
    /// `primitive` where it is exact (separate primitives), else `voxel`.
    #[default]
    Auto,
    /// Per-primitive skeletons (torus core circles, closed tube axes, pillars closed through
    /// the outside); overlapping obstacles and many boundary contacts are errors.
    Primitive,
    /// The blocked lattice cells thinned to a cycle basis: any obstacle union (static scenes).
    Voxel,
}

/// A scene's `"skeleton"`: a method (`"auto"`, `"primitive"`, `"voxel"`), or
/// `{"method": …, "min_size": 300.0, "ignore": [2, 5]}`: holes smaller than `min_size` (the
/// area in 2-D, the volume in 3-D, of the blocked component a skeleton lies in; 0 = all)
/// and the skeletons of the obstacles listed in `ignore` still block cells but carry no
/// class key, so paths around them on either side are one class.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SkeletonChoice {
    /// How skeletons are built.
    pub method: SkeletonSpec,
    /// Holes smaller than this carry no key (static scenes; 0 = every hole counts).
    pub min_size: f64,
    /// Obstacles (scene indices) whose skeletons carry no key.
    pub ignore: Vec<usize>,
}

impl<'de> Deserialize<'de> for SkeletonChoice {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Full {
            #[serde(default)]
            method: SkeletonSpec,
            #[serde(default)]
            min_size: f64,
            #[serde(default)]
            ignore: Vec<usize>,
        }
        let value = serde_json::Value::deserialize(d)?;
        if value.is_string() {
            let method = SkeletonSpec::deserialize(value).map_err(D::Error::custom)?;
            return Ok(Self {
                method,
                ..Self::default()
            });
        }
        if !value.is_object() {
            return Err(D::Error::custom(
                "expected a method (\"auto\", \"primitive\", \"voxel\") or {\"method\", \"min_size\", \"ignore\"}",
            ));
        }
        let f = Full::deserialize(value).map_err(D::Error::custom)?;
        if !(f.min_size.is_finite() && f.min_size >= 0.0) {
            return Err(D::Error::custom(format!(
                "min_size must be a number ≥ 0, not {}",
                f.min_size
            )));
        }
        Ok(Self {
            method: f.method,
            min_size: f.min_size,
            ignore: f.ignore,
        })
    }
}

/// The time axis of a space-time scene: lattice times t_j = j·dt, j = 0 … steps − 1.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// Number of time steps (≥ 2).
    pub steps: usize,
    /// Time between steps (default 1).
    #[serde(default = "one")]
    pub dt: f64,
    /// Cost weight of time: an edge costs √(|Δx|² + (weight·dt)²) (default 1).
    #[serde(default = "one")]
    pub weight: f64,
}

fn one() -> f64 {
    1.0
}

/// An obstacle's motion: its pose at time t is its given pose rotated by ω·t about the
/// rotation axis, then translated by velocity·t.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionSpec {
    /// A rotation about a fixed axis.
    #[serde(default)]
    pub rotation: Option<RotationSpec>,
    /// A constant velocity (one entry per spatial axis).
    #[serde(default)]
    pub velocity: Option<Vec<f64>>,
}

/// A rotation at constant angular velocity.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotationSpec {
    /// Axis direction (3-D; omitted in 2-D, where the rotation is about z).
    #[serde(default)]
    pub axis: Option<Vec<f64>>,
    /// A point of the axis.
    pub center: Vec<f64>,
    /// Radians per time unit, right-hand rule about the axis.
    pub angular_velocity: f64,
}

impl ObstacleSpec {
    /// The obstacle's motion, if it has one.
    #[must_use]
    pub fn motion(&self) -> Option<&MotionSpec> {
        match self {
            ObstacleSpec::Ball { motion, .. }
            | ObstacleSpec::Box { motion, .. }
            | ObstacleSpec::Capsule { motion, .. }
            | ObstacleSpec::Torus { motion, .. }
            | ObstacleSpec::Tube { motion, .. } => motion.as_ref(),
            ObstacleSpec::Mesh { .. }
            | ObstacleSpec::Convex { .. }
            | ObstacleSpec::Voxels { .. } => None,
        }
    }
}

/// Parses a scene, reporting the JSON path of a type error or unknown field. A `"map"` file
/// is read relative to the working directory ([`parse_with_base`] for a scene file's folder).
///
/// # Errors
/// An [`InputError`] at the offending path.
pub fn parse(text: &str) -> Result<SceneSpec, InputError> {
    parse_with_base(text, None)
}

/// Parses a scene whose relative `"map"` path resolves against `base` (the scene file's
/// folder). The map sets `workspace` (its box) and `grid.cells` (one lattice cell per map
/// cell); giving them too is an error.
///
/// # Errors
/// An [`InputError`] at the offending path; for the map, at `map.file`, with the file and
/// line.
pub fn parse_with_base(
    text: &str,
    base: Option<&std::path::Path>,
) -> Result<SceneSpec, InputError> {
    let Ok(value) = serde_json::from_str::<serde_json::Value>(text) else {
        // Not JSON: the typed parse reports where.
        return crate::parse_json(text);
    };
    let Some(map) = value.get("map").cloned() else {
        return crate::parse_json(text);
    };
    let spec: MapSpec = crate::parse_json(&map.to_string())
        .map_err(|e| InputError::new(format!("map.{}", e.path).trim_end_matches('.'), e.message))?;
    let file = match base {
        Some(b) if spec.file.is_relative() => b.join(&spec.file),
        _ => spec.file.clone(),
    };
    let grid = crate::map::read(&file).map_err(|e| InputError::new("map.file", e))?;
    with_map(value, grid)
}

/// Parses a scene (JSON text without a `"map"` block) on an occupancy grid given in memory
/// (a numpy array from Python, a ROS message): as a `"map"` block naming a file would, the
/// grid sets `workspace` and `grid.cells`, and `unknown` says what its unknown cells are.
///
/// # Errors
/// An [`InputError`] at the offending path, `map` if the text has a `"map"` block too.
pub fn parse_with_grid(
    text: &str,
    grid: crate::map::OccupancyGrid,
    unknown: UnknownSpec,
) -> Result<SceneSpec, InputError> {
    let Ok(mut value) = serde_json::from_str::<serde_json::Value>(text) else {
        return crate::parse_json(text);
    };
    if value.get("map").is_some() {
        return Err(InputError::new(
            "map",
            "the map is given as a grid: leave the \"map\" block out",
        ));
    }
    let unknown = match unknown {
        UnknownSpec::Blocked => "blocked",
        UnknownSpec::Free => "free",
    };
    if let Some(obj) = value.as_object_mut() {
        obj.insert(
            "map".into(),
            serde_json::json!({"file": grid.file, "unknown": unknown}),
        );
    }
    with_map(value, grid)
}

/// A scene's JSON with its `"map"` block read into `grid`: the map's box and cells put in,
/// the rest parsed.
fn with_map(
    mut value: serde_json::Value,
    grid: crate::map::OccupancyGrid,
) -> Result<SceneSpec, InputError> {
    for (key, what) in [("workspace", "workspace"), ("cells", "grid.cells")] {
        let given = if key == "cells" {
            value.get("grid").and_then(|g| g.get("cells")).is_some()
        } else {
            value.get(key).is_some()
        };
        if given {
            return Err(InputError::new(
                what,
                "is set by the map (its box and one lattice cell per map cell): leave it out",
            ));
        }
    }
    let obj = value
        .as_object_mut()
        .ok_or_else(|| InputError::new("", "a scene is a JSON object"))?;
    obj.insert(
        "workspace".into(),
        serde_json::json!({"min": grid.origin, "max": grid.max()}),
    );
    let grid_block = obj.entry("grid").or_insert_with(|| serde_json::json!({}));
    match grid_block.as_object_mut() {
        Some(g) => {
            g.insert("cells".into(), serde_json::json!(grid.dims));
        }
        None => return Err(InputError::new("grid", "must be an object")),
    }
    let mut out: SceneSpec = crate::parse_json(&value.to_string())?;
    out.map_grid = Some(std::sync::Arc::new(grid));
    Ok(out)
}
