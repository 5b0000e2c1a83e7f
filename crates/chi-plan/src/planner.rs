//! The planner: a scene turned into a lattice, singularities and class keys, ready for
//! repeated queries (the edge crossing deltas are memoised across them).

use chi_core::prelude::{ClassKeys, KeyOptions, Point, Singularity};
use chi_graph::prelude::*;
use obstacles::space_time::TimeSpan;
use obstacles::voxel::{Adjacency, VoxelGrid};
use obstacles::voxel_map::VoxelMap;
use obstacles::{Motion, ObstacleSet, Rotation, Shape, SkeletonError, Workspace};
use rayon::prelude::*;
use serde::Serialize;

use crate::InputError;
use crate::scene::{
    CollisionSpec, ConnectivitySpec, MotionSpec, ObstacleSpec, QuerySpec, SceneSpec, SkeletonSpec,
};

/// A planner for one scene in R^D (D = 2 or 3).
pub struct Planner<const D: usize> {
    lattice: AnyLattice<D>,
    keys: ClassKeys<D>,
    memo: EdgeKeys,
    /// The obstacle each singularity component came from.
    owners: Vec<usize>,
    /// The singularity components (the obstacles' skeletons), in key order.
    singularities: Vec<Singularity<D>>,
    /// The heuristic table of the last (goal, heuristic) asked for: repeated queries to one
    /// goal skip the backward Dijkstra.
    heuristic: Option<(HeuristicFor, CostToGo)>,
    /// The last search's storage, reused by the next (no fresh pages per query).
    buffers: SearchBuffers,
    /// Φ per component at the vertices queried so far (start and goal cells).
    potentials: std::collections::HashMap<usize, Vec<f64>>,
    /// Space-time scenes: the lattice times (start at the first, goal at the last) and the
    /// time weight.
    time: Option<(TimeSpan, f64)>,
    /// The scene's map and whether its unknown cells are blocked (pictures, messages).
    map: Option<(std::sync::Arc<crate::map::OccupancyGrid>, bool)>,
    /// The number of obstacles listed in the scene (the map, if any, comes after them).
    listed_obstacles: usize,
    /// Skeleton components left out of the keys (`skeleton.min_size`, `skeleton.ignore`).
    dropped: Vec<crate::holes::DroppedOut>,
    /// The obstacles (smoothing tests its segments against them exactly).
    set: ObstacleSet,
    /// Whether free lattice cells imply smoothing's exact obstacle test (found at the first
    /// smoothing: a pass over the occupied voxels).
    cells_suffice: std::sync::OnceLock<bool>,
}

/// The scene's map and whether its unknown cells are blocked.
fn map_layer(spec: &SceneSpec) -> Option<(std::sync::Arc<crate::map::OccupancyGrid>, bool)> {
    let unknown_blocked = spec
        .map
        .as_ref()
        .map(|m| m.unknown == crate::scene::UnknownSpec::Blocked);
    spec.map_grid.clone().zip(unknown_blocked)
}

/// What a cached heuristic was built for: the goal, the kind, and for the lazy one the
/// start it is aimed at.
type HeuristicFor = (usize, Heuristic, Option<usize>);

/// The heuristic a query's `kind` means here: `auto` is the exact table up to
/// [`chi_graph::heuristic::AUTO_TABLE_VERTICES`] vertices and on space-time lattices (one
/// backward sweep), the lazy exact search on larger static lattices of up to
/// [`chi_graph::heuristic::AUTO_EXACT_VERTICES`] (exact values for the part of the lattice
/// the search looks at: a 1.45 M-cell Warframe map's k = 1 fell from 0.58 s, nearly all of it
/// a backward Dijkstra over every cell, to 23 ms), octile above.
fn resolve_heuristic(kind: Heuristic, space_time: bool, vertices: usize) -> Heuristic {
    use chi_graph::heuristic::{AUTO_EXACT_VERTICES, AUTO_TABLE_VERTICES};
    match kind {
        Heuristic::Auto
            if !space_time
                && (AUTO_TABLE_VERTICES + 1..=AUTO_EXACT_VERTICES).contains(&vertices) =>
        {
            Heuristic::Lazy
        }
        h => h,
    }
}

/// One returned class, as written to the output.
#[derive(Debug, Clone, Serialize, serde::Deserialize, PartialEq)]
pub struct ClassOut {
    /// Path cost: the sum of its moves' lattice weights (the length of the smoothed path
    /// when `query.smooth` is on).
    pub cost: f64,
    /// χ per component.
    pub chi: Vec<f64>,
    /// Integer class key.
    pub class: Vec<i64>,
    /// Cell centres from start to goal (the smoothed path's points when smoothed).
    pub path: Vec<Vec<f64>>,
    /// Smoothed classes only: the cost of the lattice path the search found.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lattice_cost: Option<f64>,
    /// Smoothed classes only: the class's place (from 0) in the search's order, by lattice
    /// cost; smoothed classes are sorted by their smoothed `cost`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lattice_rank: Option<usize>,
}

/// Search statistics, as written to the output.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct StatsOut {
    /// Why the search stopped: `found_k`, `exhausted`, `max_cost`, `max_expansions`,
    /// `memory_cap`, `time_limit`.
    pub stop: &'static str,
    /// The same in words.
    pub reason: String,
    /// States expanded.
    pub expansions: usize,
    /// States stored.
    pub states: usize,
    /// Approximate bytes held by the search and the returned paths (what `max_bytes` caps).
    pub bytes: usize,
    /// Distinct class keys seen.
    pub keys: usize,
    /// Edges skipped because they touch a singularity.
    pub blocked_edges: usize,
    /// Free cells (graph vertices) and edges of the lattice.
    pub vertices: usize,
    /// Edges of the lattice.
    pub edges: usize,
    /// The obstacle each χ component belongs to.
    pub components: Vec<usize>,
    /// Components left out of the keys by `skeleton.min_size` or `skeleton.ignore` (absent
    /// when none were).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub dropped: Vec<crate::holes::DroppedOut>,
}

/// The output of `chi-plan plan`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct PlanOut {
    /// Classes in nondecreasing cost.
    pub classes: Vec<ClassOut>,
    /// Statistics.
    pub stats: StatsOut,
}

fn arr<const D: usize>(v: &[f64], path: &str) -> Result<Point<D>, InputError> {
    crate::point::<D>(v, path, "workspace.min")
}

/// The spatial part (first `sd` coordinates) of a lattice point, in 3-D (z = 0 in 2-D).
fn lift<const D: usize>(p: &Point<D>, sd: usize) -> [f64; 3] {
    std::array::from_fn(|k| if k < sd { p[k] } else { 0.0 })
}

/// A spatial vector of `sd` coordinates, in 3-D (z = 0 in 2-D).
fn vec3(v: &[f64], sd: usize, path: &str) -> Result<[f64; 3], InputError> {
    if v.len() != sd {
        return Err(InputError::new(
            path,
            format!(
                "expected {sd} coordinates (the length of workspace.min), found {}",
                v.len()
            ),
        ));
    }
    crate::check_coordinates(v, path)?;
    Ok(std::array::from_fn(|k| v.get(k).copied().unwrap_or(0.0)))
}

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

fn positive(x: f64, path: &str) -> Result<f64, InputError> {
    if x.is_finite() && x > 0.0 && x <= crate::MAX_COORDINATE {
        Ok(x)
    } else {
        Err(InputError::new(
            path,
            format!(
                "must be a positive number up to {:e}, not {x}",
                crate::MAX_COORDINATE
            ),
        ))
    }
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
            let rot = match rotation {
                None => [0.0; 3],
                Some(v) if sd == 2 => [
                    0.0,
                    0.0,
                    v.as_f64().ok_or_else(|| {
                        InputError::new(
                            format!("{path}.rotation"),
                            "in 2-D a rotation is one angle (radians)",
                        )
                    })?,
                ],
                Some(v) => {
                    let a: Option<Vec<f64>> = v
                        .as_array()
                        .map(|a| a.iter().filter_map(serde_json::Value::as_f64).collect());
                    match a {
                        Some(a) if a.len() == 3 => [a[0], a[1], a[2]],
                        _ => {
                            return Err(InputError::new(
                                format!("{path}.rotation"),
                                "in 3-D a rotation is an axis-angle vector [x, y, z] (radians)",
                            ));
                        }
                    }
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

/// The lattice times of a space-time scene, its time weight and step count.
fn time_span(spec: &SceneSpec) -> Result<Option<(TimeSpan, f64, usize)>, InputError> {
    Ok(match &spec.time {
        None => None,
        Some(t) => {
            if t.steps < 2 {
                return Err(InputError::new("time.steps", "must be at least 2"));
            }
            let dt = positive(t.dt, "time.dt")?;
            let weight = positive(t.weight, "time.weight")?;
            Some((
                TimeSpan {
                    first: 0.0,
                    last: (t.steps - 1) as f64 * dt,
                    dt,
                },
                weight,
                t.steps,
            ))
        }
    })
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

/// The largest lattice a scene may ask for, in estimated bytes (positions, edges, edge
/// deltas, heuristic): 4 GiB. A robot fed a mistyped cell count gets an error, not an
/// allocation failure that aborts the process.
pub const MAX_LATTICE_BYTES: usize = 4 << 30;

/// The shortest side of a lattice cell, after checking that no side is more than
/// [`MAX_CELL_ASPECT`] times another, the time step `dt` of a space-time scene included.
///
/// Time is one more axis of the space-time cells, and χ's touch tolerance is a fraction of the
/// singularities' extent over all axes alike. A fuzzed dt of 1e-300 (and 1e-10 with unit
/// cells) put the swept skeletons' closing caps, a time step past the last lattice time,
/// within that tolerance of lattice edges, which were then dropped (one class instead of two
/// around a disc); a dt of 1e10 made the tolerance larger than a cell, and no path was left.
fn shortest_cell(
    spec: &SceneSpec,
    smin: &[f64; 3],
    smax: &[f64; 3],
    dt: Option<f64>,
) -> Result<f64, InputError> {
    let sd = spec.grid.cells.len();
    if (0..sd).any(|k| !(smax[k] - smin[k]).is_finite()) {
        return Err(InputError::new(
            "workspace",
            "max − min overflows on some axis: give a smaller box",
        ));
    }
    let sizes: Vec<f64> = (0..sd)
        .map(|k| (smax[k] - smin[k]) / spec.grid.cells[k] as f64)
        .collect();
    let h = sizes.iter().copied().fold(f64::INFINITY, f64::min);
    let longest = sizes.iter().copied().fold(0.0, f64::max);
    if longest > MAX_CELL_ASPECT * h {
        return Err(InputError::new(
            "grid.cells",
            format!(
                "cells are {:.1e} times longer on one axis than on another (sizes {sizes:?}); at most {MAX_CELL_ASPECT} is supported",
                longest / h
            ),
        ));
    }
    if let Some(dt) = dt {
        let ratio = (longest / dt).max(dt / h);
        if ratio > MAX_CELL_ASPECT {
            return Err(InputError::new(
                "time.dt",
                format!(
                    "{dt:e} is {ratio:.1e} times {} than a cell (sides {h:e} to {longest:e}); space-time cells at most {MAX_CELL_ASPECT} times longer on one axis than another are supported: measure time in other units",
                    if dt < longest { "shorter" } else { "longer" }
                ),
            ));
        }
    }
    Ok(h)
}

/// The largest ratio of a cell's longest side to its shortest. The obstacles' boundary
/// contacts are sampled at the shortest: a fuzzed workspace 1e-9 thin and 10 wide took
/// seconds to sample and found 60 284 contact patches.
pub const MAX_CELL_ASPECT: f64 = 1000.0;

/// The most lattice cells a scene may ask for: vertex ids are 32-bit.
pub const MAX_LATTICE_CELLS: usize = u32::MAX as usize - 1;

/// A static cell-centre lattice whose edges in arrays (CSR) would take more than this is
/// built implicitly instead (a bit per cell, successors on the fly): 32 MiB, about 40³ with
/// 26 neighbours or 450² with 8. Measured end to end (scene to 10 classes), the implicit
/// lattice is already the faster above that: 64³ linked tori 0.45 s and 91 MB against
/// 0.81 s and 249 MB in arrays; the 512² rooms map 0.06 s and 42 MB against 0.23 s and
/// 348 MB (most of the arrays' time is building them).
pub const CSR_LIMIT_BYTES: usize = 32 << 20;

/// How a scene's lattice is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Storage {
    /// Every edge in arrays.
    Csr,
    /// Successors generated from a free-cell bitset.
    Implicit,
}

/// Decides how the lattice `spec` asks for (`steps` time layers) is stored and checks that
/// its estimated memory is within [`MAX_LATTICE_BYTES`], before anything is allocated.
fn lattice_storage<const D: usize>(spec: &SceneSpec, steps: usize) -> Result<Storage, InputError> {
    let too_big = |what: String| InputError::new("grid.cells", what);
    let cells = spec
        .grid
        .cells
        .iter()
        .try_fold(steps, |n, &c| n.checked_mul(c))
        .filter(|&n| n <= MAX_LATTICE_CELLS)
        .ok_or_else(|| {
            too_big(format!(
                "{:?} × {steps} time steps is more than the {MAX_LATTICE_CELLS} lattice cells supported (vertex ids are 32-bit)",
                spec.grid.cells
            ))
        })?;
    let sd = spec.workspace.min.len();
    // Edges out of a vertex: every neighbour (3^sd − 1, or 2·sd on the axes); a space-time
    // lattice steps forward to the same moves plus waiting.
    let moves = match spec.grid.connectivity {
        ConnectivitySpec::Full => 3usize.pow(u32::try_from(sd).unwrap_or(3)) - 1,
        ConnectivitySpec::Axis => 2 * sd,
    } + usize::from(spec.time.is_some());
    // CSR, per vertex: position (8·D), CSR start, cell ↔ vertex maps, heuristic; per edge:
    // target, weight, reverse index, memoised delta slot.
    let csr = cells
        .saturating_mul(8 * D + 4 + 8 + 8)
        .saturating_add(cells.saturating_mul(moves).saturating_mul(4 + 8 + 4 + 4));
    // Implicit: the free-cell bitset, and while building the blocked-cell masks (a byte a
    // cell each: the obstacles' mask, the voxel grid and its padded copy).
    let implicit = cells.saturating_mul(3) + cells / 8;
    let can_be_implicit = spec.time.is_none() && spec.collision == CollisionSpec::CellCentre;
    let gib = |b: usize| b as f64 / f64::from(1u32 << 30);
    if csr <= CSR_LIMIT_BYTES || (!can_be_implicit && csr <= MAX_LATTICE_BYTES) {
        return Ok(Storage::Csr);
    }
    if can_be_implicit && implicit <= MAX_LATTICE_BYTES {
        return Ok(Storage::Implicit);
    }
    Err(too_big(if can_be_implicit {
        format!(
            "{cells} cells need about {:.1} GiB even as a bitset lattice, more than the {:.1} GiB supported",
            gib(implicit),
            gib(MAX_LATTICE_BYTES)
        )
    } else {
        format!(
            "{cells} cells with {moves} edges each need about {:.1} GiB, more than the {:.1} GiB supported ({} lattices store their edges)",
            gib(csr),
            gib(MAX_LATTICE_BYTES),
            if spec.time.is_some() {
                "space-time"
            } else {
                "swept-collision"
            }
        )
    }))
}

/// The lattice over the free cells (space-time: over free (cell, step) pairs).
fn build_lattice<const D: usize>(
    spec: &SceneSpec,
    set: &ObstacleSet,
    span: Option<&(TimeSpan, f64, usize)>,
    (smin, smax): ([f64; 3], [f64; 3]),
    static_free: Option<&[bool]>,
    storage: Storage,
) -> AnyLattice<D> {
    let sd = spec.workspace.min.len();
    let conn = match spec.grid.connectivity {
        ConnectivitySpec::Full => Connectivity::Full,
        ConnectivitySpec::Axis => Connectivity::Axis,
    };
    let mut min = Point::<D>::zeros();
    let mut max = Point::<D>::zeros();
    let mut cells = [0usize; D];
    for k in 0..sd {
        (min[k], max[k], cells[k]) = (smin[k], smax[k], spec.grid.cells[k]);
    }
    match span {
        None => {
            let free = static_free.map_or_else(
                || free_mask(&min, &max, &cells, |c| !set.blocked(lift(c, sd))),
                <[bool]>::to_vec,
            );
            match (spec.collision, storage) {
                (CollisionSpec::CellCentre, Storage::Implicit) => {
                    AnyLattice::Implicit(GridGraph::from_mask(min, max, cells, conn, &free))
                }
                (CollisionSpec::CellCentre, Storage::Csr) => {
                    AnyLattice::Csr(Lattice::from_mask(min, max, cells, conn, &free))
                }
                (CollisionSpec::Swept, _) => AnyLattice::Csr(Lattice::from_mask_with_edges(
                    min,
                    max,
                    cells,
                    conn,
                    &free,
                    |a, b| !set.segment_blocked(lift(a, sd), lift(b, sd)),
                )),
            }
        }
        Some((ts, weight, steps)) => {
            // Time cells centred on the lattice times.
            (min[sd], max[sd], cells[sd]) = (ts.first - ts.dt / 2.0, ts.last + ts.dt / 2.0, *steps);
            let free = |c: &Point<D>| !set.blocked_at(lift(c, sd), c[sd]);
            AnyLattice::Csr(match spec.collision {
                CollisionSpec::CellCentre => {
                    Lattice::space_time(min, max, cells, conn, *weight, free)
                }
                CollisionSpec::Swept => {
                    Lattice::space_time_with_edges(min, max, cells, conn, *weight, free, |a, b| {
                        !set.segment_blocked_during((lift(a, sd), a[sd]), (lift(b, sd), b[sd]))
                    })
                }
            })
        }
    }
}

impl<const D: usize> Planner<D> {
    /// Builds the lattice, skeletons and class keys of a scene.
    ///
    /// # Errors
    /// An [`InputError`] naming the offending field.
    pub fn new(spec: &SceneSpec) -> Result<Self, InputError> {
        Self::new_with_progress(spec, &mut |_| {})
    }

    /// Like [`Planner::new`], naming each phase to `progress` as it starts (for a progress
    /// display: blocked cells, skeletons, class keys, lattice).
    ///
    /// # Errors
    /// An [`InputError`] naming the offending field.
    pub fn new_with_progress(
        spec: &SceneSpec,
        progress: &mut dyn FnMut(&str),
    ) -> Result<Self, InputError> {
        let sd = spec.workspace.min.len();
        let (smin, smax) = workspace_box::<D>(spec)?;
        let span = time_span(spec)?;
        let storage = lattice_storage::<D>(spec, span.as_ref().map_or(1, |s| s.2))?;
        if !(spec.robot_radius.is_finite()
            && spec.robot_radius >= 0.0
            && spec.robot_radius <= crate::MAX_COORDINATE)
        {
            return Err(InputError::new(
                "robot_radius",
                "must be a non-negative number",
            ));
        }
        let set = obstacle_set(spec)?;
        let h = shortest_cell(spec, &smin, &smax, span.as_ref().map(|s| s.0.dt))?;
        let ws = Workspace {
            min: smin,
            max: smax,
        };
        if let Some((ts, ..)) = &span {
            set.check_speeds(&ws, ts.dt)
                .map_err(|e| InputError::new("obstacles", e))?;
        }
        if span.is_some() && sd == 3 && spec.skeleton.method == SkeletonSpec::Voxel {
            return Err(InputError::new(
                "skeleton",
                "\"voxel\" skeletons are for static and 2-D + time scenes; 3-D + time scenes sweep the primitive skeletons",
            ));
        }
        // A static scene's blocked cells are found first: the voxel skeletoniser thins them
        // when the primitive skeletons cannot serve.
        if span.is_none() {
            progress("blocked cells");
        }
        let voxels = span
            .is_none()
            .then(|| voxel_grid::<D>(spec, &set, (smin, smax)));
        // The lattice needs neither skeletons nor keys: it is built on the pool meanwhile.
        let mut lattice = None;
        let built = rayon::in_place_scope(|scope| {
            let (set, span, out) = (&set, span.as_ref(), &mut lattice);
            let free: Option<Vec<bool>> = voxels
                .as_ref()
                .map(|g| g.solid.iter().map(|&b| !b).collect());
            scope.spawn(move |_| {
                *out = Some(build_lattice::<D>(
                    spec,
                    set,
                    span,
                    (smin, smax),
                    free.as_deref(),
                    storage,
                ));
            });
            progress("skeletons");
            let (owners, sings) = skeletons_of::<D>(spec, set, &ws, h, span, voxels.as_ref())?;
            let (owners, sings, dropped) = crate::holes::holes_that_count(
                spec,
                set.obstacles().len(),
                owners,
                sings,
                voxels.as_ref(),
            )?;
            progress("class keys");
            // The touch tolerance scales with the lattice's box as well as the skeletons', so
            // that every edge given a key has a defined χ (what `verify` checks).
            let scale = (0..sd)
                .map(|k| (smax[k] - smin[k]).powi(2))
                .sum::<f64>()
                .sqrt()
                .hypot(
                    span.as_ref()
                        .map_or(0.0, |(ts, ..)| ts.last - ts.first + ts.dt),
                );
            let keys = ClassKeys::new(
                &sings,
                KeyOptions {
                    scale,
                    ..KeyOptions::default()
                },
            )
            .map_err(|e| InputError::new("obstacles", e))?;
            progress("lattice");
            Ok::<_, InputError>((owners, sings, keys, dropped))
        });
        let (owners, sings, keys, dropped) = built?;
        let Some(lattice) = lattice else {
            unreachable!("the scope ends after the lattice job")
        };
        Ok(Self {
            memo: EdgeKeys::new(lattice.edge_count()),
            lattice,
            keys,
            owners,
            singularities: sings,
            heuristic: None,
            buffers: SearchBuffers::default(),
            potentials: std::collections::HashMap::new(),
            time: span.map(|(ts, w, _)| (ts, w)),
            map: map_layer(spec),
            listed_obstacles: spec.obstacles.len(),
            dropped,
            set,
            cells_suffice: std::sync::OnceLock::new(),
        })
    }

    /// Why a blocked point of a map scene is blocked, naming its map cell.
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "a cell index, clamped to the grid"
    )]
    fn why_blocked(&self, p: &[f64]) -> String {
        let Some((grid, unknown_blocked)) = &self.map else {
            return "lies in a blocked cell".into();
        };
        let cell: Vec<usize> = p
            .iter()
            .zip(&grid.origin)
            .zip(&grid.dims)
            .map(|((x, o), &n)| {
                let c = ((x - o) / grid.resolution).floor();
                (c.max(0.0) as usize).min(n - 1)
            })
            .collect();
        let named: Vec<String> = cell.iter().map(ToString::to_string).collect();
        let what = match grid.get(grid.index(&cell)) {
            crate::map::Cell::Occupied => "occupied".to_string(),
            crate::map::Cell::Unknown if *unknown_blocked => {
                "unknown (unknown cells are blocked: \"unknown\": \"free\" in the map block, or --unknown free, says otherwise)".to_string()
            }
            _ => "free on the map, but within the robot radius of an occupied cell or inside another obstacle".to_string(),
        };
        format!(
            "lies in map cell ({}) of {}, which is {what}",
            named.join(", "),
            grid.file.display()
        )
    }

    /// What a picture of this planner draws: its singularity components (world
    /// coordinates, padded to x, y, z, t) and its map.
    #[must_use]
    pub fn layers(&self) -> crate::layers::Layers {
        let space = if self.time.is_some() { D - 1 } else { D };
        let skeletons = self
            .singularities
            .iter()
            .zip(&self.owners)
            .map(|(s, &obstacle)| crate::layers::SkeletonLayer {
                obstacle,
                simplices: s
                    .simplices()
                    .iter()
                    .map(|simplex| {
                        simplex
                            .vertices()
                            .iter()
                            .map(|v| crate::layers::pad(v.as_slice(), space))
                            .collect()
                    })
                    .collect(),
            })
            .collect();
        crate::layers::Layers {
            skeletons,
            map: self.map.clone(),
            map_obstacle: self.map.as_ref().map(|_| self.listed_obstacles),
        }
    }

    /// Runs the enumeration, with Φ at start and goal evaluated alongside when not cached;
    /// returns the classes, the statistics and Φ(goal) − Φ(start).
    fn search(
        &mut self,
        s: usize,
        g: usize,
        query: &Query,
        h: CostToGo,
        reference: Option<Vec<Point<D>>>,
        progress: &mut dyn FnMut(&SearchStats, usize),
    ) -> Result<(Vec<PathClass>, SearchStats, Vec<f64>), InputError> {
        // Φ at start and goal gives the real part of χ. Cached per vertex; when missing it is
        // evaluated on another core while the search runs (in D = 4 both take milliseconds),
        // unless the search itself needs χ (a |χ| bound).
        let m = self.keys.len();
        let known = match (self.potentials.get(&s), self.potentials.get(&g)) {
            (Some(a), Some(b)) => Some(a.iter().zip(b).map(|(a, b)| b - a).collect::<Vec<_>>()),
            _ => None,
        };
        let known = match known {
            Some(o) => Some(o),
            None if query.max_abs_chi.is_some() => {
                let (a, b) = self.potentials_at(s, g);
                Some(a.iter().zip(&b).map(|(a, b)| b - a).collect())
            }
            None => None,
        };
        let mut missing: Option<(Vec<f64>, Vec<f64>)> = None;
        let (keys, lattice, potentials) = (&self.keys, &self.lattice, &self.potentials);
        let (found, st, buffers) = rayon::in_place_scope(|scope| {
            if known.is_none() {
                let out = &mut missing;
                scope.spawn(move |_| *out = Some(potentials_of(keys, lattice, potentials, s, g)));
            }
            // Without the offset the search reports χ = key; the offset is added below.
            let run = Enumeration {
                keys,
                memo: &mut self.memo,
                buffers: std::mem::take(&mut self.buffers),
                start: s,
                goal: g,
                query,
                h,
                offset: known.clone().unwrap_or_else(|| vec![0.0; m]),
                reference,
                progress,
            };
            match lattice {
                AnyLattice::Csr(l) => run.on(l),
                AnyLattice::Implicit(l) => run.on(l),
            }
        })?;
        // Keep at most 256 MiB between queries: one huge search should not pin its memory.
        if buffers.capacity_bytes() <= 256 << 20 {
            self.buffers = buffers;
        }
        let offset = match (known, missing) {
            (Some(o), _) => o,
            (None, Some((a, b))) => {
                let o = a.iter().zip(&b).map(|(a, b)| b - a).collect();
                self.potentials.insert(s, a);
                self.potentials.insert(g, b);
                o
            }
            (None, None) => unreachable!("the spawned job has finished when the scope ends"),
        };
        if let Some(j) = offset.iter().position(|x| x.is_nan()) {
            return Err(InputError::new(
                "start",
                format!(
                    "Φ of component {j} at the start or goal cell did not converge (the cell centre lies too close to the spanning chain of a skeleton): the class keys are exact, but χ cannot be reported; move the start or goal by a fraction of a cell"
                ),
            ));
        }
        Ok((found, st, offset))
    }

    /// Φ at vertices s and g, from the cache or evaluated (both at once) and cached.
    fn potentials_at(&mut self, s: usize, g: usize) -> (Vec<f64>, Vec<f64>) {
        let (a, b) = potentials_of(&self.keys, &self.lattice, &self.potentials, s, g);
        self.potentials.insert(s, a.clone());
        self.potentials.insert(g, b.clone());
        (a, b)
    }

    /// The class keys (spanning chains of the singularities).
    #[must_use]
    pub fn keys(&self) -> &ClassKeys<D> {
        &self.keys
    }

    /// The singularity components (skeletons), one per χ component, in key order.
    #[must_use]
    pub fn singularities(&self) -> &[Singularity<D>] {
        &self.singularities
    }

    /// The lattice (stored as a CSR graph, or implicitly for large static scenes).
    #[must_use]
    pub fn lattice(&self) -> &AnyLattice<D> {
        &self.lattice
    }

    /// Plans from `start` to `goal` with the scene's query options.
    ///
    /// # Errors
    /// An [`InputError`] for a start or goal outside the workspace or blocked, or bad query
    /// options.
    pub fn plan(
        &mut self,
        start: &[f64],
        goal: &[f64],
        q: &QuerySpec,
    ) -> Result<PlanOut, InputError> {
        self.plan_with_progress(start, goal, q, &mut |_, _| {})
    }

    /// Like [`Planner::plan`], reporting (search statistics, classes found so far) to
    /// `progress` every [`chi_graph::enumerator::PROGRESS_EVERY`] expansions.
    ///
    /// # Errors
    /// As [`Planner::plan`].
    pub fn plan_with_progress(
        &mut self,
        start: &[f64],
        goal: &[f64],
        q: &QuerySpec,
        progress: &mut dyn FnMut(&SearchStats, usize),
    ) -> Result<PlanOut, InputError> {
        let locate = |p: &[f64], name: &str, t: Option<f64>| -> Result<usize, InputError> {
            let pt = match t {
                None => arr::<D>(p, name)?,
                Some(t) => {
                    let sp = vec3(p, D - 1, name)?;
                    Point::<D>::from_fn(|k, _| if k < D - 1 { sp[k] } else { t })
                }
            };
            self.lattice.locate(&pt).map_err(|e| match (e, t) {
                (LocateError::Blocked(at), Some(t)) => InputError::new(
                    name,
                    format!("{at} is blocked at time t = {t} (an obstacle occupies the cell then)"),
                ),
                (LocateError::Blocked(at), None) if self.map.is_some() => {
                    InputError::new(name, format!("{at} {}", self.why_blocked(p)))
                }
                (e, _) => InputError::new(name, e),
            })
        };
        let (t0, t1) = match &self.time {
            None => (None, None),
            Some((ts, _)) => (Some(ts.first), Some(ts.last)),
        };
        let (s, g) = (locate(start, "start", t0)?, locate(goal, "goal", t1)?);
        let query = to_query(q)?;
        check_key_lengths(&query, self.keys.len())?;
        if let Some((_, w)) = &self.time
            && query.heuristic == Heuristic::Euclidean
            && *w < 1.0
        {
            return Err(InputError::new(
                "query.heuristic",
                "the euclidean heuristic overestimates when time.weight < 1: use \"exact\"",
            ));
        }
        let reference: Option<Vec<Point<D>>> = match &q.same_class_as {
            None => None,
            Some(pts) => Some(
                pts.iter()
                    .enumerate()
                    .map(|(i, p)| arr::<D>(p, &format!("query.same_class_as[{i}]")))
                    .collect::<Result<_, _>>()?,
            ),
        };
        let kind = resolve_heuristic(
            query.heuristic,
            self.time.is_some(),
            self.lattice.vertex_count(),
        );
        let wanted: HeuristicFor = (g, kind, (kind == Heuristic::Lazy).then_some(s));
        let h = match &self.heuristic {
            Some((built, table)) if *built == wanted => table.clone(),
            _ => {
                let table = match &self.lattice {
                    AnyLattice::Csr(l) => CostToGo::for_query(l, s, g, kind),
                    AnyLattice::Implicit(l) => CostToGo::for_query(l, s, g, kind),
                };
                self.heuristic = Some((wanted, table.clone()));
                table
            }
        };
        let (found, st, offset) = self.search(s, g, &query, h, reference, progress)?;
        let classes = self.class_outs(found, &offset);
        let classes = if q.smooth == Some(true) {
            self.smoothed(classes, q.smooth_rounds.unwrap_or(0))
        } else {
            classes
        };
        if cfg!(debug_assertions) || q.verify == Some(true) {
            self.verify(&classes)?;
        }
        let (stop, reason) = describe_stop(st.stop, &query, classes.len());
        Ok(PlanOut {
            classes,
            stats: StatsOut {
                stop,
                reason,
                expansions: st.expansions,
                states: st.states,
                bytes: st.bytes,
                keys: st.keys,
                blocked_edges: st.blocked_edges,
                vertices: self.lattice.free_count(),
                edges: self.lattice.edge_count(),
                components: self.owners.clone(),
                dropped: self.dropped.clone(),
            },
        })
    }
}

impl<const D: usize> Planner<D> {
    /// The enumerator's classes as written out: χ = key + `offset`, paths as points.
    fn class_outs(&self, found: Vec<PathClass>, offset: &[f64]) -> Vec<ClassOut> {
        found
            .into_iter()
            .map(|c| ClassOut {
                cost: c.cost,
                chi: c
                    .class
                    .iter()
                    .zip(offset)
                    .map(|(k, o)| *k as f64 + o)
                    .collect(),
                class: c.class,
                path: c
                    .vertices
                    .iter()
                    .map(|&v| self.lattice.position(v).iter().copied().collect())
                    .collect(),
                lattice_cost: None,
                lattice_rank: None,
            })
            .collect()
    }

    /// Each class's path shortened within its class (see [`crate::smooth`]), its lattice
    /// cost and rank kept, the classes re-sorted by the smoothed cost (ties in lattice
    /// order).
    fn smoothed(&self, classes: Vec<ClassOut>, rounds: usize) -> Vec<ClassOut> {
        let time_weight = self.time.as_ref().map(|(_, w)| *w);
        let cells_suffice = *self.cells_suffice.get_or_init(|| {
            time_weight.is_none() && crate::smooth::cells_imply_exact(&self.lattice, &self.set)
        });
        let smoother = crate::smooth::Smoother::new(
            &self.lattice,
            &self.keys,
            &self.set,
            time_weight,
            rounds,
            cells_suffice,
        );
        let smooth_one = |rank: usize, c: ClassOut| -> ClassOut {
            let pts: Vec<Point<D>> = c
                .path
                .iter()
                .map(|p| Point::<D>::from_column_slice(p))
                .collect();
            let short = smoother.smooth(&pts);
            ClassOut {
                cost: smoother.cost(&short),
                path: short.iter().map(|p| p.iter().copied().collect()).collect(),
                lattice_cost: Some(c.cost),
                lattice_rank: Some(rank),
                ..c
            }
        };
        // The paths are independent: one task each (rayon keeps the order).
        let mut out: Vec<ClassOut> = classes
            .into_par_iter()
            .with_max_len(1)
            .enumerate()
            .map(|(rank, c)| smooth_one(rank, c))
            .collect();
        out.sort_by(|a, b| a.cost.total_cmp(&b.cost));
        out
    }

    /// [`verify_classes`] against this planner's singularities.
    fn verify(&self, classes: &[ClassOut]) -> Result<(), InputError> {
        verify_classes(classes, &self.singularities)
    }
}

/// Checks every class against χ computed afresh from its path, independently of the class
/// keys: the polyline through its cell centres, integrated against `singularities` by
/// chi-core (closed forms in D ≤ 3, quadrature in D = 4), must equal the class's χ (integer
/// key plus Φ(goal) − Φ(start)) within [`VERIFY_TOLERANCE`] plus four times the integral's
/// error bound. A wrong key is off by a whole winding, far beyond that. This is what
/// `query.verify` (`--verify`) runs on every plan; `tests/integration/regression/verify_catches_wrong_keys.rs`
/// shows it failing on a wrong edge delta and on a dropped skeleton.
///
/// # Errors
/// An [`InputError`] at `verify` naming the class and component that disagree, or whose
/// integral did not converge.
pub fn verify_classes<const D: usize>(
    classes: &[ClassOut],
    singularities: &[Singularity<D>],
) -> Result<(), InputError> {
    {
        // The integral, as for any path: a class path that returns to its start is a cycle, and
        // the exact count refuses its zero-length back-and-forth segments (fuzz seed 1797499291).
        let opts = chi_core::prelude::ChiOptions {
            method: chi_core::prelude::Method::Integral,
            ..chi_core::prelude::ChiOptions::default()
        };
        for (i, c) in classes.iter().enumerate() {
            if c.path.len() < 2 {
                // A path that stays put winds around nothing.
                if c.class.iter().any(|&k| k != 0) {
                    return Err(InputError::new(
                        "verify",
                        format!("class {i} stays at the start but has key {:?}", c.class),
                    ));
                }
                continue;
            }
            let pts: Vec<Point<D>> = c
                .path
                .iter()
                .map(|p| Point::<D>::from_column_slice(p))
                .collect();
            let fresh = chi_core::prelude::Chain::polyline(&pts, false)
                .and_then(|chain| chi_core::prelude::chi(&chain, singularities, &opts))
                .map_err(|e| InputError::new("verify", format!("class {i}: {e}")))?;
            for (j, (e, want)) in fresh.iter().zip(&c.chi).enumerate() {
                if !e.converged {
                    return Err(InputError::new(
                        "verify",
                        format!(
                            "class {i}, component {j}: χ of its path did not converge (its quadrature ran out of regions), so it cannot confirm the key {:?}",
                            c.class
                        ),
                    ));
                }
                let tol = VERIFY_TOLERANCE + 4.0 * e.error;
                if (e.value - want).abs() > tol || e.value.is_nan() {
                    return Err(InputError::new(
                        "verify",
                        format!(
                            "class {i}, component {j}: χ of its path is {} but its key {:?} gives {want} (a bug in chi; please report it)",
                            e.value, c.class
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// One run of the enumerator with everything but the lattice, which it runs [`on`]
/// (either storage: the search is generic over the base graph).
///
/// [`on`]: Enumeration::on
struct Enumeration<'a, 'p, const D: usize> {
    keys: &'a ClassKeys<D>,
    memo: &'a mut EdgeKeys,
    buffers: SearchBuffers,
    start: usize,
    goal: usize,
    query: &'a Query,
    h: CostToGo,
    offset: Vec<f64>,
    reference: Option<Vec<Point<D>>>,
    progress: &'p mut dyn FnMut(&SearchStats, usize),
}

impl<const D: usize> Enumeration<'_, '_, D> {
    /// The classes, the statistics and the search's storage (for the next query).
    fn on<G: BaseGraph<D>>(
        self,
        lattice: &G,
    ) -> Result<(Vec<PathClass>, SearchStats, SearchBuffers), InputError> {
        let Self {
            keys,
            memo,
            buffers,
            start,
            goal,
            query,
            h,
            offset,
            reference,
            progress,
        } = self;
        let mut it = ClassEnumerator::with_heuristic(lattice, keys, memo, start, goal, query, h)
            .with_buffers(buffers)
            .with_chi_offset(offset);
        if let Some(r) = reference {
            it = it
                .same_class_as(&r)
                .map_err(|e| InputError::new("query.same_class_as", e))?;
        }
        let mut it = it.on_progress(|st| progress(st, st.returned));
        // The returned paths count against the byte cap too: 10 000 classes winding
        // thousands of times around one disc are gigabytes of points.
        let mut found: Vec<PathClass> = Vec::new();
        let mut out_bytes = 0usize;
        let mut over = false;
        while let Some(c) = it.next() {
            let more = c.vertices.len() * BYTES_PER_PATH_POINT;
            if it.stats().bytes + out_bytes + more > query.max_bytes {
                over = true;
                break;
            }
            out_bytes += more;
            found.push(c);
        }
        let mut st = it.stats();
        st.bytes += out_bytes;
        if over {
            st.stop = StopReason::MemoryCap;
        }
        Ok((found, st, it.into_buffers()))
    }
}

/// Bytes a returned path point takes in the output (its vertex id, its coordinates and the
/// vector holding them), counted against [`Query::max_bytes`].
pub const BYTES_PER_PATH_POINT: usize = 8 + 24 + 8 * 4;

/// The slack of [`Planner`]'s χ check beyond the integral's own error estimate: the offset
/// Φ(goal) − Φ(start) carries the potentials' rounding (and in D = 4 their quadrature error).
pub const VERIFY_TOLERANCE: f64 = 1e-6;

/// Φ per component at vertices s and g: cached values, or both evaluated in parallel.
fn potentials_of<const D: usize>(
    keys: &ClassKeys<D>,
    lattice: &AnyLattice<D>,
    cache: &std::collections::HashMap<usize, Vec<f64>>,
    s: usize,
    g: usize,
) -> (Vec<f64>, Vec<f64>) {
    let at = |v: usize| {
        cache.get(&v).cloned().unwrap_or_else(|| {
            // A potential whose quadrature did not converge is unknown (NaN): `search`
            // refuses to report a χ built on it.
            keys.potential(&lattice.position(v))
                .iter()
                .map(|e| if e.converged { e.value } else { f64::NAN })
                .collect()
        })
    };
    rayon::join(|| at(s), || at(g))
}

/// The stop reason's name and a sentence for the output.
fn describe_stop(stop: StopReason, query: &Query, found: usize) -> (&'static str, String) {
    let filtered = query.target.is_some()
        || query.allowed.is_some()
        || !query.forbidden.is_empty()
        || query.max_abs_chi.is_some();
    match stop {
        StopReason::Exhausted if found == 0 && !filtered => (
            "exhausted",
            "the goal cannot be reached from the start: every state reachable from the start was expanded without meeting it (they lie in separate parts of the free space)".to_string(),
        ),
        StopReason::FoundK | StopReason::Running => (
            "found_k",
            "the requested number of classes was found".to_string(),
        ),
        StopReason::Exhausted => (
            "exhausted",
            "no further classes exist that the filters admit (every reachable state was expanded, or same_class_as names a class the other filters refuse)".to_string(),
        ),
        StopReason::MaxCost => (
            "max_cost",
            format!("no further classes cost at most {}", query.max_cost),
        ),
        StopReason::MaxExpansions => (
            "max_expansions",
            format!(
                "the expansion limit of {} was reached",
                query.max_expansions
            ),
        ),
        StopReason::MemoryCap => (
            "memory_cap",
            format!(
                "the memory cap was reached (max_states {}, max_bytes {})",
                query.max_states, query.max_bytes
            ),
        ),
        StopReason::TimeLimit => (
            "time_limit",
            format!(
                "the time limit of {} s was reached",
                query.max_time.map_or(0.0, |t| t.as_secs_f64())
            ),
        ),
    }
}

/// The blocked lattice cells of a static scene as a voxel grid (cell-centre semantics,
/// evaluated exactly as the lattice's own mask; a 2-D scene is one layer thick, at z = 0).
fn voxel_grid<const D: usize>(
    spec: &SceneSpec,
    set: &ObstacleSet,
    (smin, smax): ([f64; 3], [f64; 3]),
) -> VoxelGrid {
    let sd = spec.workspace.min.len();
    let mut min = Point::<D>::zeros();
    let mut max = Point::<D>::zeros();
    let mut cells = [1usize; D];
    let mut dims = [1usize; 3];
    let mut size = [0.0; 3];
    for k in 0..sd {
        (min[k], max[k], cells[k]) = (smin[k], smax[k], spec.grid.cells[k]);
        dims[k] = cells[k];
        size[k] = (smax[k] - smin[k]) / cells[k] as f64;
    }
    let solid = match (spec.map_grid.is_some(), set.obstacles().split_last()) {
        // The map is the last obstacle and its voxels are the lattice's cells: its blocked
        // cells come from its occupied voxels outwards, the other obstacles cell by cell.
        (true, Some((map, others))) => {
            let Shape::Voxels(m) = map.shape() else {
                unreachable!("the map obstacle is an occupancy map")
            };
            let mut solid = m.blocked_centres(set.robot_radius());
            if !others.is_empty() {
                let rest = ObstacleSet::new(
                    others.iter().map(|o| o.shape().clone()).collect(),
                    set.robot_radius(),
                );
                let free = free_mask(&min, &max, &cells, |c| !rest.blocked(lift(c, sd)));
                for (s, f) in solid.iter_mut().zip(free) {
                    *s |= !f;
                }
            }
            solid
        }
        _ => free_mask(&min, &max, &cells, |c| !set.blocked(lift(c, sd)))
            .into_iter()
            .map(|f| !f)
            .collect(),
    };
    let mut origin = smin;
    if sd == 2 {
        origin[2] = 0.0;
    }
    VoxelGrid {
        min: origin,
        size,
        dims,
        solid,
        planar: sd == 2,
    }
}

/// The workspace corners (z = 0 in 2-D), after checking the dimension, the corners' order
/// and the cell counts.
fn workspace_box<const D: usize>(spec: &SceneSpec) -> Result<([f64; 3], [f64; 3]), InputError> {
    let sd = spec.workspace.min.len();
    let with_time = usize::from(spec.time.is_some());
    if !(2..=3).contains(&sd) || sd + with_time != D {
        return Err(InputError::new(
            "workspace.min",
            format!(
                "has {sd} coordinates; this planner is for {D}-D {}",
                if with_time == 1 {
                    "space-time scenes"
                } else {
                    "scenes"
                }
            ),
        ));
    }
    let smin = vec3(&spec.workspace.min, sd, "workspace.min")?;
    let smax = vec3(&spec.workspace.max, sd, "workspace.max")?;
    if (0..sd).any(|k| smax[k] <= smin[k]) {
        return Err(InputError::new(
            "workspace",
            "max must exceed min on every axis",
        ));
    }

    if spec.grid.cells.len() != sd || spec.grid.cells.contains(&0) {
        return Err(InputError::new(
            "grid.cells",
            format!("give {sd} positive cell counts"),
        ));
    }
    Ok((smin, smax))
}

/// The skeletons of a scene, with their owners: static ones from `voxels` (its blocked
/// cells) by [`static_skeletons`], space-time ones swept.
fn skeletons_of<const D: usize>(
    spec: &SceneSpec,
    set: &ObstacleSet,
    ws: &Workspace,
    h: f64,
    span: Option<&(TimeSpan, f64, usize)>,
    voxels: Option<&VoxelGrid>,
) -> Result<(Vec<usize>, Vec<Singularity<D>>), InputError> {
    let err = |e| InputError::new("obstacles", e);
    match (spec.workspace.min.len(), span, voxels) {
        (_, None, Some(g)) => static_skeletons::<D>(spec, set, ws, h, g),
        (2, Some((ts, _, steps)), _) => {
            // The blocked (x, y, t) cells: the swept points must carry their holes, or the
            // voxel skeletoniser thins them instead.
            let cells = &spec.grid.cells;
            let g = VoxelGrid::from_fn(
                [ws.min[0], ws.min[1], ts.first - ts.dt / 2.0],
                [
                    (ws.max[0] - ws.min[0]) / cells[0] as f64,
                    (ws.max[1] - ws.min[1]) / cells[1] as f64,
                    ts.dt,
                ],
                [cells[0], cells[1], *steps],
                |c| set.blocked_at([c[0], c[1], 0.0], c[2]),
            );
            let adjacency = adjacency_of(spec.collision);
            let sk = pick(
                spec.skeleton.method,
                false,
                || set.skeletons_space_time_2d(ws, h, ts),
                || set.skeletons_voxel_space_time_2d(&g, adjacency),
                |owners| {
                    set.check_complete_space_time_2d(
                        &g,
                        adjacency,
                        owners,
                        completeness_of(spec.collision),
                    )
                },
            );
            reembed_all::<3, D>(sk.map_err(err)?)
        }
        (_, Some((ts, ..)), _) => {
            reembed_all::<4, D>(set.skeletons_space_time_3d(ws, h, ts).map_err(err)?)
        }
        (_, None, None) => unreachable!("a static scene has its blocked cells"),
    }
}

/// The skeletons of a static scene by the method asked for: `auto` takes the primitive ones
/// unless a shape has none or overlaps and boundary contacts need the voxel skeletoniser.
fn static_skeletons<const D: usize>(
    spec: &SceneSpec,
    set: &ObstacleSet,
    ws: &Workspace,
    h: f64,
    g: &VoxelGrid,
) -> Result<(Vec<usize>, Vec<Singularity<D>>), InputError> {
    let err = |e| InputError::new("obstacles", e);
    let method = spec.skeleton.method;
    let adjacency = adjacency_of(spec.collision);
    let general = set.obstacles().iter().any(|o| !o.shape().is_primitive());
    // Primitive skeletons are kept only if they carry exactly the blocked cells' holes.
    let complete = |owners: &[usize]| {
        set.check_complete(g, adjacency, owners, completeness_of(spec.collision))
    };
    if g.is_planar() {
        let sk = pick(
            method,
            general,
            || set.skeletons_2d(ws, h),
            || set.skeletons_voxel_2d(g, adjacency),
            complete,
        );
        reembed_all::<2, D>(sk.map_err(err)?)
    } else {
        let sk = pick(
            method,
            general,
            || set.skeletons_3d(ws, h),
            || set.skeletons_voxel_3d(g, adjacency),
            complete,
        );
        reembed_all::<3, D>(sk.map_err(err)?)
    }
}

/// The voxel topology that matches a collision rule: swept edges may pass between blocked
/// cells that touch only at a corner, so the voxel skeleton then joins face neighbours only,
/// which no edge crosses.
pub(crate) fn adjacency_of(collision: CollisionSpec) -> Adjacency {
    match collision {
        CollisionSpec::CellCentre => Adjacency::Closed,
        CollisionSpec::Swept => Adjacency::Face,
    }
}

/// What the primitive skeletons must carry of the blocked cells' holes: all and no more
/// under cell-centre collision (the lattice sees exactly the cells); under swept collision
/// at least all (edges also avoid obstacles that block no cell centre).
fn completeness_of(collision: CollisionSpec) -> obstacles::skeleton::Completeness {
    match collision {
        CollisionSpec::CellCentre => obstacles::skeleton::Completeness::Exact,
        CollisionSpec::Swept => obstacles::skeleton::Completeness::NoneMissing,
    }
}

/// Runs the skeletoniser `method` names. `auto` takes the primitive skeletons when every
/// shape has one and `complete` accepts them (the blocked cells have as many holes as they
/// have loops), and the voxel ones otherwise (also on the errors only the latter avoid);
/// `primitive` reports what `complete` finds as an error.
fn pick<T>(
    method: SkeletonSpec,
    general: bool,
    primitive: impl FnOnce() -> Result<Vec<(usize, T)>, SkeletonError>,
    voxel: impl FnOnce() -> Result<Vec<(usize, T)>, SkeletonError>,
    complete: impl FnOnce(&[usize]) -> Result<(), SkeletonError>,
) -> Result<Vec<(usize, T)>, SkeletonError> {
    let owners = |sk: &[(usize, T)]| sk.iter().map(|(i, _)| *i).collect::<Vec<_>>();
    match method {
        SkeletonSpec::Voxel => voxel(),
        SkeletonSpec::Primitive => {
            let sk = primitive()?;
            complete(&owners(&sk))?;
            Ok(sk)
        }
        SkeletonSpec::Auto if general => voxel(),
        SkeletonSpec::Auto => match primitive() {
            Err(SkeletonError::Overlap { .. } | SkeletonError::Boundary { .. }) => voxel(),
            Ok(sk) if complete(&owners(&sk)).is_err() => voxel(),
            other => other,
        },
    }
}

/// Skeletons built in R^A as singularities of R^D, with their owners.
fn reembed_all<const A: usize, const D: usize>(
    sk: Vec<(usize, Singularity<A>)>,
) -> Result<(Vec<usize>, Vec<Singularity<D>>), InputError> {
    sk.into_iter()
        .map(|(i, s)| reembed::<A, D>(&s).map(|s| (i, s)))
        .collect::<Result<Vec<_>, _>>()
        .map(|v| v.into_iter().unzip())
        .map_err(|e| InputError::new("obstacles", e))
}

/// A singularity built in R^A (A = B: the scene's D picked the branch) as one of R^B.
fn reembed<const A: usize, const B: usize>(
    s: &Singularity<A>,
) -> Result<Singularity<B>, chi_core::prelude::ChiError> {
    let lift = |v: &Point<A>| Point::<B>::from_fn(|k, _| v[k]);
    if s.simplex_dim() == 0 {
        return Singularity::point(lift(&s.simplices()[0].vertices()[0]), s.sign());
    }
    Singularity::new(
        s.simplices()
            .iter()
            .map(|t| chi_core::prelude::Simplex::new(t.vertices().iter().map(lift).collect()))
            .collect(),
    )
}

/// Class keys and |χ| bounds in a query must have one entry per χ component: a key of the
/// wrong length would match nothing and silently return no classes.
fn check_key_lengths(q: &Query, m: usize) -> Result<(), InputError> {
    let wrong = |path: String, n: usize| {
        InputError::new(
            path,
            format!(
                "has {n} entries; the scene has {m} χ components (one per skeleton, see stats.components)"
            ),
        )
    };
    if let Some(t) = &q.target
        && t.len() != m
    {
        return Err(wrong("query.target".into(), t.len()));
    }
    for (name, list) in [
        ("forbidden", Some(&q.forbidden)),
        ("allowed", q.allowed.as_ref()),
    ] {
        for (i, k) in list.into_iter().flatten().enumerate() {
            if k.len() != m {
                return Err(wrong(format!("query.{name}[{i}]"), k.len()));
            }
        }
    }
    if let Some(b) = &q.max_abs_chi
        && b.len() != m
    {
        return Err(wrong("query.max_abs_chi".into(), b.len()));
    }
    Ok(())
}

fn to_query(q: &QuerySpec) -> Result<Query, InputError> {
    let mut out = Query::default();
    if let Some(k) = q.k {
        if k == 0 {
            return Err(InputError::new("query.k", "must be at least 1"));
        }
        out.k = k;
    }
    if let Some(e) = q.epsilon {
        if !(e.is_finite() && e >= 1.0) {
            return Err(InputError::new("query.epsilon", "must be a number ≥ 1"));
        }
        out.epsilon = e;
    }
    if let Some(c) = q.max_cost {
        if !(c.is_finite() && c > 0.0) {
            return Err(InputError::new(
                "query.max_cost",
                format!("must be a positive number, not {c}"),
            ));
        }
        out.max_cost = c;
    }
    if let Some(x) = q.max_expansions {
        out.max_expansions = x;
    }
    if let Some(x) = q.max_states {
        out.max_states = x;
    }
    if let Some(x) = q.max_bytes {
        out.max_bytes = x;
    }
    if let Some(s) = q.state_storage {
        out.storage = match s {
            crate::scene::StateStorageSpec::Auto => StateStorage::Auto,
            crate::scene::StateStorageSpec::Dense => StateStorage::Dense,
            crate::scene::StateStorageSpec::Sparse => StateStorage::Sparse,
        };
    }
    if let Some(t) = q.max_seconds {
        if t.is_nan() || t < 0.0 {
            return Err(InputError::new("query.max_seconds", "must be a number ≥ 0"));
        }
        // Beyond what a `Duration` holds (about 1.8e19 s) is no limit at all.
        out.max_time = std::time::Duration::try_from_secs_f64(t).ok();
    }
    if let Some(h) = &q.heuristic {
        out.heuristic = match h.as_str() {
            "auto" => Heuristic::Auto,
            "exact" => Heuristic::Exact,
            "lazy" => Heuristic::Lazy,
            "octile" => Heuristic::Octile,
            "euclidean" => Heuristic::Euclidean,
            "zero" => Heuristic::Zero,
            other => {
                return Err(InputError::new(
                    "query.heuristic",
                    format!(
                        "unknown heuristic `{other}`, expected auto, exact, lazy, octile, euclidean or zero"
                    ),
                ));
            }
        };
    }
    out.target.clone_from(&q.target);
    out.forbidden = q.forbidden.clone().unwrap_or_default();
    out.allowed.clone_from(&q.allowed);
    out.max_abs_chi.clone_from(&q.max_abs_chi);
    Ok(out)
}

/// A planner of whichever dimension the scene asks for: 2-D, 3-D, 2-D + time or 3-D + time.
/// For callers that do not know the dimension at compile time (the C and Python skins).
pub enum AnyPlanner {
    /// 2-D.
    D2(Planner<2>),
    /// 3-D, or 2-D + time.
    D3(Planner<3>),
    /// 3-D + time.
    D4(Planner<4>),
}

impl AnyPlanner {
    /// The planner for `spec`'s dimension.
    ///
    /// # Errors
    /// An [`InputError`] naming the offending field.
    pub fn new(spec: &SceneSpec) -> Result<Self, InputError> {
        let sd = spec.workspace.min.len();
        Ok(match sd + usize::from(spec.time.is_some()) {
            2 => Self::D2(Planner::new(spec)?),
            3 => Self::D3(Planner::new(spec)?),
            4 if sd == 3 => Self::D4(Planner::new(spec)?),
            _ => {
                return Err(InputError::new(
                    "workspace.min",
                    format!("has {sd} coordinates; scenes are 2-D or 3-D"),
                ));
            }
        })
    }

    /// As [`Planner::plan`].
    ///
    /// # Errors
    /// As [`Planner::plan`].
    pub fn plan(
        &mut self,
        start: &[f64],
        goal: &[f64],
        q: &QuerySpec,
    ) -> Result<PlanOut, InputError> {
        match self {
            Self::D2(p) => p.plan(start, goal, q),
            Self::D3(p) => p.plan(start, goal, q),
            Self::D4(p) => p.plan(start, goal, q),
        }
    }

    /// Coordinates of a lattice point (space, and time in space-time scenes).
    #[must_use]
    pub fn dim(&self) -> usize {
        match self {
            Self::D2(_) => 2,
            Self::D3(_) => 3,
            Self::D4(_) => 4,
        }
    }

    /// As [`Planner::layers`].
    #[must_use]
    pub fn layers(&self) -> crate::layers::Layers {
        match self {
            Self::D2(p) => p.layers(),
            Self::D3(p) => p.layers(),
            Self::D4(p) => p.layers(),
        }
    }

    /// Number of singularity components (entries of a class key).
    #[must_use]
    pub fn components(&self) -> usize {
        match self {
            Self::D2(p) => p.keys().len(),
            Self::D3(p) => p.keys().len(),
            Self::D4(p) => p.keys().len(),
        }
    }
}
