//! Building: a lowered [`Scene`] turned into what the planner searches — the lattice over
//! its free cells, the skeletons of its obstacles (primitive, voxel or swept, as the scene's
//! skeleton choice says), the holes that count, and their class keys. The lattice is built on
//! the rayon pool while the skeletons and keys are.

use chi_core::prelude::{ClassKeys, KeyOptions, Point, Singularity};
use chi_graph::prelude::*;
use obstacles::skeleton::method::{BlockedCells, Method, Request, Skeletons};
use obstacles::skeleton::voxel::{Adjacency, VoxelGrid};
use obstacles::{ObstacleSet, Shape};

use crate::InputError;
use crate::holes::DroppedOut;
use crate::lower::{Scene, Storage};
use crate::scene::{CollisionSpec, SkeletonSpec};

/// What a scene is built into.
pub(crate) struct Built<const D: usize> {
    /// The lattice over the free cells.
    pub lattice: AnyLattice<D>,
    /// The obstacle each singularity component came from.
    pub owners: Vec<usize>,
    /// The singularity components that carry keys, in key order.
    pub singularities: Vec<Singularity<D>>,
    /// Their spanning chains.
    pub keys: ClassKeys<D>,
    /// Skeleton components left out of the keys (`skeleton.min_size`, `skeleton.ignore`).
    pub dropped: Vec<DroppedOut>,
}

/// Builds the lattice, skeletons and class keys of `scene`, naming each phase to `progress`
/// as it starts (blocked cells, skeletons, class keys, lattice).
///
/// # Errors
/// An [`InputError`] from the skeletonisers (at `obstacles`), the hole filter (at
/// `skeleton`) or the class keys.
pub(crate) fn build<const D: usize>(
    scene: &Scene,
    progress: &mut dyn FnMut(&str),
) -> Result<Built<D>, InputError> {
    // A static scene's blocked cells are found first: the voxel skeletoniser thins them
    // when the primitive skeletons cannot serve.
    if scene.time.is_none() {
        progress("blocked cells");
    }
    let voxels = scene.time.is_none().then(|| voxel_grid::<D>(scene));
    // The lattice needs neither skeletons nor keys: it is built on the pool meanwhile.
    let mut lattice = None;
    let built = rayon::in_place_scope(|scope| {
        let out = &mut lattice;
        let free: Option<Vec<bool>> = voxels
            .as_ref()
            .map(|g| g.solid.iter().map(|&b| !b).collect());
        scope.spawn(move |_| *out = Some(build_lattice::<D>(scene, free.as_deref())));
        progress("skeletons");
        let (owners, sings) = skeletons_of::<D>(scene, voxels.as_ref())?;
        let (owners, sings, dropped) = crate::holes::holes_that_count(
            scene,
            scene.obstacles.obstacles().len(),
            owners,
            sings,
            voxels.as_ref(),
        )?;
        progress("class keys");
        // The touch tolerance scales with the lattice's box as well as the skeletons', so
        // that every edge given a key has a defined χ (what `verify` checks).
        let ws = &scene.workspace;
        let scale = (0..scene.space_dim)
            .map(|k| (ws.max[k] - ws.min[k]).powi(2))
            .sum::<f64>()
            .sqrt()
            .hypot(scene.time.map_or(0.0, |t| {
                let ts = t.span;
                ts.last - ts.first + ts.dt
            }));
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
    let (owners, singularities, keys, dropped) = built?;
    let Some(lattice) = lattice else {
        unreachable!("the scope ends after the lattice job")
    };
    Ok(Built {
        lattice,
        owners,
        singularities,
        keys,
        dropped,
    })
}

/// The spatial part (first `sd` coordinates) of a lattice point, in 3-D (z = 0 in 2-D).
fn lift<const D: usize>(p: &Point<D>, sd: usize) -> [f64; 3] {
    std::array::from_fn(|k| if k < sd { p[k] } else { 0.0 })
}

/// The lattice box and cell counts over the spatial axes (the rest zero).
fn lattice_box<const D: usize, const F: usize>(scene: &Scene) -> (Point<D>, Point<D>, [usize; D]) {
    let mut min = Point::<D>::zeros();
    let mut max = Point::<D>::zeros();
    let mut cells = [F; D];
    for k in 0..scene.space_dim {
        (min[k], max[k], cells[k]) = (
            scene.workspace.min[k],
            scene.workspace.max[k],
            scene.cells[k],
        );
    }
    (min, max, cells)
}

/// The lattice over the free cells (space-time: over free (cell, step) pairs).
fn build_lattice<const D: usize>(scene: &Scene, static_free: Option<&[bool]>) -> AnyLattice<D> {
    let (sd, set) = (scene.space_dim, &scene.obstacles);
    let (mut min, mut max, mut cells) = lattice_box::<D, 0>(scene);
    match scene.time {
        None => {
            let free = static_free.map_or_else(
                || free_mask(&min, &max, &cells, |c| !set.blocked(lift(c, sd))),
                <[bool]>::to_vec,
            );
            let shape = LatticeBuilder::new(min, max, cells).connectivity(scene.connectivity);
            match (scene.collision, scene.storage) {
                (CollisionSpec::CellCentre, Storage::Implicit) => {
                    AnyLattice::Implicit(shape.build_implicit(&free))
                }
                (CollisionSpec::CellCentre, Storage::Csr) => {
                    AnyLattice::Csr(shape.build_from_mask(&free))
                }
                (CollisionSpec::Swept, _) => {
                    AnyLattice::Csr(shape.build_with_edges(&free, |a, b| {
                        !set.segment_blocked(lift(a, sd), lift(b, sd))
                    }))
                }
            }
        }
        Some(t) => {
            // Time cells centred on the lattice times.
            let ts = t.span;
            (min[sd], max[sd], cells[sd]) =
                (ts.first - ts.dt / 2.0, ts.last + ts.dt / 2.0, t.steps);
            let shape = LatticeBuilder::new(min, max, cells)
                .connectivity(scene.connectivity)
                .space_time(t.weight);
            let free = free_mask(&min, &max, &cells, |c: &Point<D>| {
                !set.blocked_at(lift(c, sd), c[sd])
            });
            AnyLattice::Csr(match scene.collision {
                CollisionSpec::CellCentre => shape.build_from_mask(&free),
                CollisionSpec::Swept => shape.build_with_edges(&free, |a, b| {
                    !set.segment_blocked_during((lift(a, sd), a[sd]), (lift(b, sd), b[sd]))
                }),
            })
        }
    }
}

/// The blocked lattice cells of a static scene as a voxel grid (cell-centre semantics,
/// evaluated exactly as the lattice's own mask; a 2-D scene is one layer thick, at z = 0).
fn voxel_grid<const D: usize>(scene: &Scene) -> VoxelGrid {
    let (sd, set) = (scene.space_dim, &scene.obstacles);
    let (smin, smax) = (scene.workspace.min, scene.workspace.max);
    let (min, max, cells) = lattice_box::<D, 1>(scene);
    let mut dims = [1usize; 3];
    let mut size = [0.0; 3];
    for k in 0..sd {
        dims[k] = cells[k];
        size[k] = (smax[k] - smin[k]) / cells[k] as f64;
    }
    let solid = match (scene.map.is_some(), set.obstacles().split_last()) {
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

/// The skeletons of a scene with their owners, by the scene's method (see
/// [`ObstacleSet::skeletons`](obstacles::ObstacleSet::skeletons)): static ones checked
/// against `voxels` (its blocked cells), 2-D + time ones against its blocked (x, y, t) cells,
/// 3-D + time ones swept.
fn skeletons_of<const D: usize>(
    scene: &Scene,
    voxels: Option<&VoxelGrid>,
) -> Result<(Vec<usize>, Vec<Singularity<D>>), InputError> {
    let (set, workspace, step) = (&scene.obstacles, &scene.workspace, scene.shortest_cell);
    let method = match scene.skeleton.method {
        SkeletonSpec::Auto => Method::Auto,
        SkeletonSpec::Primitive => Method::Primitive,
        SkeletonSpec::Voxel => Method::Voxel,
    };
    let cells = |grid| BlockedCells {
        grid,
        adjacency: adjacency_of(scene.collision),
        completeness: completeness_of(scene.collision),
    };
    let space_time_cells;
    let request = match (scene.space_dim, &scene.time, voxels) {
        (_, None, Some(g)) => Request::Static {
            workspace,
            step,
            cells: cells(g),
        },
        (2, Some(t), _) => {
            // The blocked (x, y, t) cells: the swept points must carry their holes, or the
            // voxel skeletoniser thins them instead.
            let (ts, n) = (&t.span, &scene.cells);
            let ws = workspace;
            space_time_cells = VoxelGrid::from_fn(
                [ws.min[0], ws.min[1], ts.first - ts.dt / 2.0],
                [
                    (ws.max[0] - ws.min[0]) / n[0] as f64,
                    (ws.max[1] - ws.min[1]) / n[1] as f64,
                    ts.dt,
                ],
                [n[0], n[1], t.steps],
                |c| set.blocked_at([c[0], c[1], 0.0], c[2]),
            );
            Request::SpaceTime2d {
                workspace,
                step,
                span: ts,
                cells: cells(&space_time_cells),
            }
        }
        (_, Some(t), _) => Request::SpaceTime3d {
            workspace,
            step,
            span: &t.span,
        },
        (_, None, None) => unreachable!("a static scene has its blocked cells"),
    };
    match set
        .skeletons(method, request)
        .map_err(|e| InputError::new("obstacles", e))?
    {
        Skeletons::D2(sk) => reembed_all::<2, D>(sk),
        Skeletons::D3(sk) => reembed_all::<3, D>(sk),
        Skeletons::D4(sk) => reembed_all::<4, D>(sk),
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
