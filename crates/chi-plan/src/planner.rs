//! The planner: a scene lowered ([`crate::lower`]) and built (`build.rs`) once into a
//! lattice, singularities and class keys, then queried many times (the edge crossing deltas,
//! the heuristic table and Φ at queried cells are kept across queries).

use chi_core::prelude::{ClassKeys, Point, Singularity};
use chi_graph::prelude::*;
use rayon::prelude::*;

use crate::InputError;
use crate::lower::{Scene, check_key_lengths, to_query, vec3};
use crate::output::{ClassOut, PlanOut, StatsOut, describe_stop};
use crate::scene::{QuerySpec, SceneSpec};
use crate::verify::verify_classes;

/// A planner for one scene in R^D (D = 2 or 3, or 3 or 4 with time).
pub struct Planner<const D: usize> {
    /// The scene it was built from, checked.
    scene: Scene,
    /// The lattice augmented with the class keys and the memo of its edges' crossing
    /// deltas (kept across queries).
    graph: AugmentedGraph<D, AnyLattice<D>>,
    /// The obstacle each singularity component came from.
    owners: Vec<usize>,
    /// The singularity components (the obstacles' skeletons), in key order.
    singularities: Vec<Singularity<D>>,
    /// The heuristic table of the last (goal, heuristic) asked for: repeated queries to one
    /// goal skip the backward Dijkstra.
    heuristic: Option<(HeuristicFor, CostToGo)>,
    /// The last search's storage, reused by the next (no fresh pages per query).
    buffers: SearchBuffers,
    /// Φ per component at recently queried start and goal cells.
    potentials: crate::potentials::Potentials,
    /// Skeleton components left out of the keys (`skeleton.min_size`, `skeleton.ignore`).
    dropped: Vec<crate::holes::DroppedOut>,
    /// Whether free lattice cells imply smoothing's exact obstacle test (found at the first
    /// smoothing: a pass over the occupied voxels).
    cells_suffice: std::sync::OnceLock<bool>,
}

fn arr<const D: usize>(v: &[f64], path: &str) -> Result<Point<D>, InputError> {
    crate::point::<D>(v, path, "workspace.min")
}

/// The most bytes of search storage, and of the edge memo's deltas, a planner keeps from
/// one query to the next (256 MiB each): beyond, they are given back and rebuilt as needed.
const KEEP_BETWEEN_QUERIES: usize = 256 << 20;

/// The bytes a [`Planner`] keeps between queries ([`Planner::held_bytes`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HeldBytes {
    /// The edge memo: a slot per edge (4 bytes on graphs of up to 2²⁵ edges, 2 bits in
    /// pages where searches went above) and the deltas of the crossing edges met, which are
    /// forgotten after a query once they take over 256 MiB.
    pub edge_memo: usize,
    /// The last search's storage, kept for reuse when it took at most 256 MiB.
    pub search: usize,
    /// The last goal's heuristic.
    pub heuristic: usize,
    /// Φ at recent start and goal cells: at most 16 MiB (the last query's two cells
    /// whatever their size), least recently used dropped first.
    pub potentials: usize,
}

impl HeldBytes {
    /// The sum.
    #[must_use]
    pub fn total(&self) -> usize {
        self.edge_memo + self.search + self.heuristic + self.potentials
    }
}

/// What a cached heuristic was built for: the goal, the kind, and for the lazy one the
/// start it is aimed at.
type HeuristicFor = (usize, Heuristic, Option<usize>);

/// The heuristic a query's `kind` means here: `auto` is the exact table up to
/// [`chi_graph::heuristic::AUTO_TABLE_VERTICES`] vertices and on space-time lattices (one
/// backward sweep), the lazy exact search on larger static lattices (exact values for the
/// part of the lattice the search looks at, instead of a backward Dijkstra over every cell),
/// and beyond [`chi_graph::heuristic::AUTO_EXACT_VERTICES`] vertices the lazy search (which
/// there stores only the pages of vertices it reaches) on 2-D lattices and on lattices of at
/// least [`LAZY_COMPONENTS`] components, the octile distance on the others (from which a
/// search that widens over 8 class keys without meeting the goal moves to the lazy search:
/// see `chi_graph::enumerator`'s `exact_fallback`). In 2-D the octile distance misses every
/// detour around a wall, and the lazy search costs about one plain A* more: on a 2 304² map
/// (Berlin_0_256 scaled 9 ×, 18 holes) k = 1 on five problems took 12.2 s with the octile
/// distance and 1.5 s with exact values, k = 10 26.3 s (one problem stopped at 10 M
/// expansions with 6 classes) and 14.4 s; on open ground with 499 one-cell holes, k = 10 on
/// two problems, 0.25 s against 0.57 s. The lazy search's
/// arrays over every vertex (12 bytes each, up to 4 Mi vertices) count against `max_bytes`:
/// where they would take more than half of it, `auto` is the octile distance, which holds
/// nothing (below that the lazy search is kept: on a map of many holes the octile distance
/// finds no class within such a cap: on the 512² random map's longest problem within
/// 8 MiB, none in 54 723 expansions, where the lazy search, holding 4.3 MB, returns 8).
fn resolve_heuristic(
    kind: Heuristic,
    lattice: LatticeShape,
    components: usize,
    max_bytes: usize,
) -> Heuristic {
    use chi_graph::heuristic::{AUTO_EXACT_VERTICES, AUTO_TABLE_VERTICES};
    let LatticeShape {
        space_time,
        planar,
        vertices,
    } = lattice;
    if kind != Heuristic::Auto || space_time || vertices <= AUTO_TABLE_VERTICES {
        // Chi-graph resolves `auto` there: the exact table, octile beyond 4 Mi vertices.
        return kind;
    }
    let lazy = if vertices <= AUTO_EXACT_VERTICES {
        vertices.saturating_mul(12) <= max_bytes / 2
    } else {
        planar || components >= LAZY_COMPONENTS
    };
    if lazy {
        Heuristic::Lazy
    } else {
        Heuristic::Octile
    }
}

/// What [`resolve_heuristic`] asks of the lattice.
#[derive(Debug, Clone, Copy)]
struct LatticeShape {
    /// A space-time lattice (edges forward in time).
    space_time: bool,
    /// Two dimensions of space and no time.
    planar: bool,
    /// Its vertices.
    vertices: usize,
}

/// Components from which `auto` takes the lazy exact search over the octile distance on
/// 3-D lattices beyond [`chi_graph::heuristic::AUTO_EXACT_VERTICES`] vertices (2-D ones
/// take it whatever their components). Between holes
/// the octile distance leaves many classes of nearly equal f, over which the search widens
/// (2 100² maps, k = 1, 2026-12-24: rooms with 10 093 holes and a 2 % random map with 81 571
/// stopped after 10 M expansions without a path, 13 s and 44 s; with exact values 0.6 s and
/// 0.3 s); with few it guides as well for less (Warframe-style maps of 36–131 holes, k = 10:
/// the lazy search took 1.5–2 × as long, 8.7 s → 13.2 s on the slowest; 2 000 one-cell holes
/// in open ground: both at once; 3-D, 200 × 200 × 120 with 2 000 square rings: 0.15 s
/// against 0.58 s; a 170³ map of 5 % random voxels, 1 648 holes: 4.1 s against 0.7 s),
/// except between walls, which the search under the octile distance meets by widening over
/// classes and then leaves for the lazy search (an 800 × 800 × 8 one-storey building of
/// 115 holes: no path in 10 M expansions, 48 s, before; k = 1 as a process in 3.0 and 5.7 s
/// with the switch, 1.6 and 1.9 s with exact values from the start).
const LAZY_COMPONENTS: usize = 1000;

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
        let scene = crate::lower::lower::<D>(spec)?;
        let built = crate::build::build::<D>(&scene, progress)?;
        Ok(Self {
            graph: AugmentedGraph::new(built.lattice, built.keys),
            owners: built.owners,
            singularities: built.singularities,
            heuristic: None,
            buffers: SearchBuffers::default(),
            potentials: crate::potentials::Potentials::default(),
            dropped: built.dropped,
            scene,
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
        let Some((grid, unknown_blocked)) = &self.scene.map else {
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
        let space = self.scene.space_dim;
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
            map: self.scene.map.clone(),
            map_obstacle: self.scene.map.as_ref().map(|_| self.scene.listed_obstacles),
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
        let m = self.graph.keys().len();
        self.potentials.touch(s);
        self.potentials.touch(g);
        let known = match (self.potentials.get(s), self.potentials.get(g)) {
            (Some(a), Some(b)) => Some(a.iter().zip(b).map(|(a, b)| b - a).collect::<Vec<_>>()),
            _ => None,
        };
        let known = match known {
            Some(o) => Some(o),
            None if query.filters.max_abs_chi.is_some() => {
                let (a, b) = self.potentials_at(s, g);
                Some(a.iter().zip(&b).map(|(a, b)| b - a).collect())
            }
            None => None,
        };
        let mut missing: Option<(Vec<f64>, Vec<f64>)> = None;
        let potentials = &self.potentials;
        let (lattice, keys, memo) = self.graph.parts_mut();
        let (found, st, buffers) = rayon::in_place_scope(|scope| {
            if known.is_none() {
                let out = &mut missing;
                scope.spawn(move |_| *out = Some(potentials_of(keys, lattice, potentials, s, g)));
            }
            // Without the offset the search reports χ = key; the offset is added below.
            let run = Enumeration {
                keys,
                memo,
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
        if buffers.capacity_bytes() <= KEEP_BETWEEN_QUERIES {
            self.buffers = buffers;
        }
        // The memo grows with the edges the queries have crossed: on a map with thousands
        // of holes nearly every crossing edge has a delta of its own.
        let (_, _, memo) = self.graph.parts_mut();
        if memo.cache_bytes() > KEEP_BETWEEN_QUERIES {
            memo.clear();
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
            return Err(InputError::of_kind(
                crate::ErrorKind::NotConverged,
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
        let (a, b) = potentials_of(
            self.graph.keys(),
            self.graph.graph(),
            &self.potentials,
            s,
            g,
        );
        self.potentials.insert(s, a.clone());
        self.potentials.insert(g, b.clone());
        (a, b)
    }

    /// The scene this planner was built from, as lowered (checked).
    #[must_use]
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The class keys (spanning chains of the singularities).
    #[must_use]
    pub fn keys(&self) -> &ClassKeys<D> {
        self.graph.keys()
    }

    /// The singularity components (skeletons), one per χ component, in key order.
    #[must_use]
    pub fn singularities(&self) -> &[Singularity<D>] {
        &self.singularities
    }

    /// The lattice (stored as a CSR graph, or implicitly for large static scenes).
    #[must_use]
    pub fn lattice(&self) -> &AnyLattice<D> {
        self.graph.graph()
    }

    /// What this planner keeps from one query to the next besides its scene, lattice and
    /// keys; bounded however many queries are planned.
    #[must_use]
    pub fn held_bytes(&self) -> HeldBytes {
        HeldBytes {
            edge_memo: self.graph.memo().bytes(),
            search: self.buffers.capacity_bytes(),
            heuristic: self.heuristic.as_ref().map_or(0, |(_, h)| h.bytes()),
            potentials: self.potentials.bytes(),
        }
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
            self.graph.graph().locate(&pt).map_err(|e| match (e, t) {
                (LocateError::Blocked(at), Some(t)) => InputError::new(
                    name,
                    format!("{at} is blocked at time t = {t} (an obstacle occupies the cell then)"),
                ),
                (LocateError::Blocked(at), None) if self.scene.map.is_some() => {
                    InputError::new(name, format!("{at} {}", self.why_blocked(p)))
                }
                (e, _) => InputError::new(name, e),
            })
        };
        let (t0, t1) = match &self.scene.time {
            None => (None, None),
            Some(t) => (Some(t.span.first), Some(t.span.last)),
        };
        let (s, g) = (locate(start, "start", t0)?, locate(goal, "goal", t1)?);
        let query = to_query(q)?;
        check_key_lengths(&query, self.graph.keys().len())?;
        if let Some(t) = &self.scene.time
            && query.heuristic == Heuristic::Euclidean
            && t.weight < 1.0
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
        let shape = LatticeShape {
            space_time: self.scene.time.is_some(),
            planar: D == 2,
            vertices: self.graph.graph().vertex_count(),
        };
        let kind = resolve_heuristic(
            query.heuristic,
            shape,
            self.graph.keys().len(),
            query.limits.max_bytes,
        );
        let wanted: HeuristicFor = (g, kind, (kind == Heuristic::Lazy).then_some(s));
        let h = match &self.heuristic {
            Some((built, table)) if *built == wanted => table.clone(),
            _ => {
                let table = match self.graph.graph() {
                    AnyLattice::Csr(l) => CostToGo::for_query(l, s, g, kind),
                    AnyLattice::Implicit(l) => CostToGo::for_query(l, s, g, kind),
                };
                self.heuristic = Some((wanted, table.clone()));
                table
            }
        };
        let (found, st, offset) = self.search(s, g, &query, h, reference, progress)?;
        // As the search counted them in `st.bytes`.
        let class_bytes = found.iter().map(class_bytes).sum();
        let classes = if q.smooth == Some(true) {
            self.smoothed(found, &offset, q.smooth_rounds.unwrap_or(0))
        } else {
            self.class_outs(found, &offset)
        };
        if cfg!(debug_assertions) || q.verify == Some(true) {
            self.verify(&classes)?;
        }
        let (stop, reason) = describe_stop(st.stop, &query, classes.len(), self.graph.keys().len());
        Ok(PlanOut {
            classes,
            stats: StatsOut {
                stop,
                reason,
                expansions: st.expansions,
                states: st.states,
                bytes: st.bytes,
                key_bytes: st.key_bytes,
                class_bytes,
                memo_bytes: st.memo_bytes,
                heuristic_bytes: st.heuristic_bytes,
                keys: st.keys,
                blocked_edges: st.blocked_edges,
                vertices: self.graph.graph().free_count(),
                edges: self.graph.graph().edge_count(),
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
            .map(|c| {
                let path = c
                    .vertices
                    .iter()
                    .map(|&v| self.graph.graph().position(v).iter().copied().collect())
                    .collect();
                class_out(c, offset, path)
            })
            .collect()
    }

    /// [`Planner::class_outs`] with each class's path shortened within its class (see
    /// [`crate::smooth`]), its lattice cost and rank kept, the classes re-sorted by the
    /// smoothed cost (ties in lattice order).
    fn smoothed(&self, found: Vec<PathClass>, offset: &[f64], rounds: usize) -> Vec<ClassOut> {
        let time_weight = self.scene.time.map(|t| t.weight);
        let cells_suffice = *self.cells_suffice.get_or_init(|| {
            time_weight.is_none()
                && crate::smooth::cells_imply_exact(self.graph.graph(), &self.scene.obstacles)
        });
        let smoother = crate::smooth::Smoother::new(
            self.graph.graph(),
            self.graph.keys(),
            &self.scene.obstacles,
            time_weight,
            rounds,
            cells_suffice,
        );
        let smooth_one = |rank: usize, c: PathClass| -> ClassOut {
            let pts: Vec<Point<D>> = c
                .vertices
                .iter()
                .map(|&v| self.graph.graph().position(v))
                .collect();
            let short = smoother.smooth(&pts);
            let lattice_cost = c.cost;
            let path = short.iter().map(|p| p.iter().copied().collect()).collect();
            ClassOut {
                cost: smoother.cost(&short),
                lattice_cost: Some(lattice_cost),
                lattice_rank: Some(rank),
                ..class_out(c, offset, path)
            }
        };
        // The paths are independent. The first is smoothed here; the others too if at its
        // time each they would take less than [`PARALLEL_SMOOTHING`], else one rayon task
        // each. Either way the results are the same.
        let mut out: Vec<ClassOut> = Vec::with_capacity(found.len());
        let mut rest = found.into_iter().enumerate();
        if let Some((rank, c)) = rest.next() {
            let t = std::time::Instant::now();
            out.push(smooth_one(rank, c));
            if t.elapsed() * u32::try_from(rest.len()).unwrap_or(u32::MAX) < PARALLEL_SMOOTHING {
                out.extend(rest.map(|(rank, c)| smooth_one(rank, c)));
            } else {
                out.par_extend(
                    rest.collect::<Vec<_>>()
                        .into_par_iter()
                        .with_max_len(1)
                        .map(|(rank, c)| smooth_one(rank, c)),
                );
            }
        }
        out.sort_by(|a, b| a.cost.total_cmp(&b.cost));
        out
    }

    /// [`verify_classes`] against this planner's singularities.
    fn verify(&self, classes: &[ClassOut]) -> Result<(), InputError> {
        verify_classes(classes, &self.singularities)
    }
}

/// Smoothing the paths after the first in parallel pays when, at the first one's time each,
/// they would take longer than this one after the other. Handing work to a sleeping pool
/// costs: on the 2-core machine of the benches, of ten paths of the random 512² map
/// (0.2–0.45 ms each) given to rayon, the first began 0.27 ms after the hand-off and the
/// second worker's first 0.77 ms after, so that parallel smoothing took no less time than
/// one path after the other (1.85–2.0 ms against 1.9–2.0 ms); ten paths of the 16³ scene
/// (0.17 ms in all) took 0.26–0.34 ms in parallel.
const PARALLEL_SMOOTHING: std::time::Duration = std::time::Duration::from_millis(3);

/// One class as written out, with `path`: χ = key + `offset`.
fn class_out(c: PathClass, offset: &[f64], path: Vec<Vec<f64>>) -> ClassOut {
    ClassOut {
        cost: c.cost,
        chi: c
            .class
            .iter()
            .zip(offset)
            .map(|(k, o)| *k as f64 + o)
            .collect(),
        class: c.class,
        path,
        lattice_cost: None,
        lattice_rank: None,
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
            let more = class_bytes(&c);
            let st = it.stats();
            if st.bytes + st.memo_bytes + st.heuristic_bytes + out_bytes + more
                > query.limits.max_bytes
            {
                over = true;
                break;
            }
            out_bytes += more;
            it.hold_outside(out_bytes);
            found.push(c);
        }
        let mut st = it.stats();
        st.bytes += out_bytes;
        if over {
            st.stop = Some(StopReason::MemoryCap);
        }
        Ok((found, st, it.into_buffers()))
    }
}

/// Bytes a returned path point takes in the output (its vertex id, its coordinates and the
/// vector holding them), counted against [`chi_graph::query::Limits::max_bytes`].
pub const BYTES_PER_PATH_POINT: usize = 8 + 24 + 8 * 4;

/// The bytes a returned class is counted at against the byte cap: its path's points, and its
/// χ and key, 8 bytes a component each (on the 512² random map, 16 541 components: 265 kB a
/// class, more than its path).
fn class_bytes(c: &PathClass) -> usize {
    c.vertices.len() * BYTES_PER_PATH_POINT + (c.chi.len() + c.class.len()) * 8 + 2 * 24
}

/// Φ per component at vertices s and g: cached values, or both evaluated in parallel.
fn potentials_of<const D: usize>(
    keys: &ClassKeys<D>,
    lattice: &AnyLattice<D>,
    cache: &crate::potentials::Potentials,
    s: usize,
    g: usize,
) -> (Vec<f64>, Vec<f64>) {
    let at = |v: usize| {
        cache.get(v).cloned().unwrap_or_else(|| {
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
