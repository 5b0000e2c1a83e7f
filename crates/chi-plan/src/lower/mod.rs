//! Lowering: a parsed [`SceneSpec`] checked field by field and turned into a [`Scene`], the
//! validated values the planner builds from (workspace box, lattice shape and storage, time
//! span, obstacles, skeleton choice, map). Every check of a scene and its message lives
//! here (obstacle fields in `lower/shapes.rs`, query fields in `lower/query.rs`); nothing later reads the
//! spec again.

mod query;
mod shapes;

use std::sync::Arc;

use chi_graph::prelude::Connectivity;
use obstacles::skeleton::space_time::TimeSpan;
use obstacles::{ObstacleSet, Workspace};

pub(crate) use query::check_key_lengths;
pub(crate) use query::to_query;
pub use shapes::obstacle_set;

use crate::InputError;
use crate::map::OccupancyGrid;
use crate::scene::{CollisionSpec, ConnectivitySpec, SceneSpec, SkeletonChoice, SkeletonSpec};

/// A scene checked for a planner in R^D: what [`lower`] makes of a [`SceneSpec`].
#[derive(Debug, Clone)]
pub struct Scene {
    /// Spatial dimension, 2 or 3 (D, or D − 1 with time).
    pub space_dim: usize,
    /// The workspace box (z = 0 in 2-D).
    pub workspace: Workspace,
    /// Lattice cells per spatial axis.
    pub cells: Vec<usize>,
    /// The lattice's moves.
    pub connectivity: Connectivity,
    /// Whether a move is blocked by its end cells or by its swept segment.
    pub collision: CollisionSpec,
    /// Whether the lattice keeps its edges in arrays or generates them.
    pub storage: Storage,
    /// The shortest side of a lattice cell (skeletons are sampled at it).
    pub shortest_cell: f64,
    /// Space-time scenes: the lattice times, the time weight and the step count.
    pub time: Option<Time>,
    /// The obstacles, the map (if any) last.
    pub obstacles: ObstacleSet,
    /// How skeletons are built and which holes carry keys.
    pub skeleton: SkeletonChoice,
    /// The scene's map and whether its unknown cells are blocked.
    pub map: Option<(Arc<OccupancyGrid>, bool)>,
    /// The number of obstacles listed in the scene (the map, if any, comes after them).
    pub listed_obstacles: usize,
}

/// The time axis of a space-time scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Time {
    /// The lattice times (start at the first, goal at the last).
    pub span: TimeSpan,
    /// The cost of a unit of time against a unit of distance.
    pub weight: f64,
    /// The number of lattice times.
    pub steps: usize,
}

/// Checks `spec` for a planner in R^D (D = 2 or 3, or 3 or 4 with time) and lowers it.
///
/// # Errors
/// An [`InputError`] naming the first offending field.
pub fn lower<const D: usize>(spec: &SceneSpec) -> Result<Scene, InputError> {
    let space_dim = spec.workspace.min.len();
    let (smin, smax) = workspace_box::<D>(spec)?;
    let time = time_span(spec)?;
    let storage = lattice_storage::<D>(spec, time.map_or(1, |t| t.steps))?;
    if !(spec.robot_radius.is_finite()
        && spec.robot_radius >= 0.0
        && spec.robot_radius <= crate::MAX_COORDINATE)
    {
        return Err(InputError::new(
            "robot_radius",
            "must be a non-negative number",
        ));
    }
    let obstacles = obstacle_set(spec)?;
    let shortest_cell = shortest_cell(spec, &smin, &smax, time.map(|t| t.span.dt))?;
    let workspace = Workspace {
        min: smin,
        max: smax,
    };
    if let Some(t) = &time {
        obstacles
            .check_speeds(&workspace, t.span.dt)
            .map_err(|e| InputError::new("obstacles", e))?;
    }
    if time.is_some() && space_dim == 3 && spec.skeleton.method == SkeletonSpec::Voxel {
        return Err(InputError::new(
            "skeleton",
            "\"voxel\" skeletons are for static and 2-D + time scenes; 3-D + time scenes sweep the primitive skeletons",
        ));
    }
    let unknown_blocked = spec
        .map
        .as_ref()
        .map(|m| m.unknown == crate::scene::UnknownSpec::Blocked);
    Ok(Scene {
        space_dim,
        workspace,
        cells: spec.grid.cells.clone(),
        connectivity: match spec.grid.connectivity {
            ConnectivitySpec::Full => Connectivity::Full,
            ConnectivitySpec::Axis => Connectivity::Axis,
        },
        collision: spec.collision,
        storage,
        shortest_cell,
        time,
        obstacles,
        skeleton: spec.skeleton.clone(),
        map: spec.map_grid.clone().zip(unknown_blocked),
        listed_obstacles: spec.obstacles.len(),
    })
}

/// A spatial vector of `sd` coordinates, in 3-D (z = 0 in 2-D).
pub(crate) fn vec3(v: &[f64], sd: usize, path: &str) -> Result<[f64; 3], InputError> {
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

/// `x` if it is a positive, finite number no larger than [`crate::MAX_COORDINATE`].
pub(crate) fn positive(x: f64, path: &str) -> Result<f64, InputError> {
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

/// The time axis of a space-time scene.
fn time_span(spec: &SceneSpec) -> Result<Option<Time>, InputError> {
    Ok(match &spec.time {
        None => None,
        Some(t) => {
            if t.steps < 2 {
                return Err(InputError::new("time.steps", "must be at least 2"));
            }
            let dt = positive(t.dt, "time.dt")?;
            let weight = positive(t.weight, "time.weight")?;
            Some(Time {
                span: TimeSpan {
                    first: 0.0,
                    last: (t.steps - 1) as f64 * dt,
                    dt,
                },
                weight,
                steps: t.steps,
            })
        }
    })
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
/// lattice is already the faster and the smaller above that (most of the arrays' time is
/// building them).
pub const CSR_LIMIT_BYTES: usize = 32 << 20;

/// How a scene's lattice is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Storage {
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
