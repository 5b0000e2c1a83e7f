//! The planner: a scene turned into a lattice, singularities and class keys, ready for
//! repeated queries (the edge crossing deltas are memoised across them).

use chi_core::prelude::{ClassKeys, KeyOptions, Point, Singularity};
use chi_graph::prelude::*;
use obstacles::{ObstacleSet, Shape, Workspace};
use serde::Serialize;

use crate::InputError;
use crate::scene::{ConnectivitySpec, ObstacleSpec, QuerySpec, SceneSpec};

/// A planner for one scene in R^D (D = 2 or 3).
pub struct Planner<const D: usize> {
    lattice: Lattice<D>,
    keys: ClassKeys<D>,
    memo: EdgeKeys,
    /// The obstacle each singularity component came from.
    owners: Vec<usize>,
    /// The singularity components (the obstacles' skeletons), in key order.
    singularities: Vec<Singularity<D>>,
    /// The heuristic table of the last (goal, heuristic) asked for: repeated queries to one
    /// goal skip the backward Dijkstra.
    heuristic: Option<(usize, Heuristic, std::sync::Arc<[f64]>)>,
}

/// One returned class, as written to the output.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ClassOut {
    /// Path cost.
    pub cost: f64,
    /// χ per component.
    pub chi: Vec<f64>,
    /// Integer class key.
    pub class: Vec<i64>,
    /// Cell centres from start to goal.
    pub path: Vec<Vec<f64>>,
}

/// Search statistics, as written to the output.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct StatsOut {
    /// Why the search stopped: `found_k`, `exhausted`, `max_cost`, `max_expansions`, `memory_cap`.
    pub stop: &'static str,
    /// The same in words.
    pub reason: String,
    /// States expanded.
    pub expansions: usize,
    /// States stored.
    pub states: usize,
    /// Approximate bytes held by the search.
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

fn lift<const D: usize>(p: &Point<D>) -> [f64; 3] {
    std::array::from_fn(|k| if k < D { p[k] } else { 0.0 })
}

fn positive(x: f64, path: &str) -> Result<f64, InputError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(InputError::new(
            path,
            format!("must be a positive number, not {x}"),
        ))
    }
}

#[expect(
    clippy::too_many_lines,
    reason = "one arm per obstacle type, each validating its own fields"
)]
fn shape<const D: usize>(o: &ObstacleSpec, path: &str) -> Result<Shape, InputError> {
    let p3 = |v: &[f64], field: &str| -> Result<[f64; 3], InputError> {
        Ok(lift(&arr::<D>(v, &format!("{path}.{field}"))?))
    };
    Ok(match o {
        ObstacleSpec::Ball { center, radius } => Shape::Ball {
            center: p3(center, "center")?,
            radius: positive(*radius, &format!("{path}.radius"))?,
        },
        ObstacleSpec::Box {
            center,
            half_extents,
            rotation,
        } => {
            let he = p3(half_extents, "half_extents")?;
            let mut he3 = he;
            if D == 2 {
                he3[2] = 1.0;
            }
            for (k, h) in he3.iter().enumerate().take(D) {
                positive(*h, &format!("{path}.half_extents[{k}]"))?;
            }
            let rot = match rotation {
                None => [0.0; 3],
                Some(v) if D == 2 => [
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
        ObstacleSpec::Capsule { a, b, radius } => Shape::Capsule {
            a: p3(a, "a")?,
            b: p3(b, "b")?,
            radius: positive(*radius, &format!("{path}.radius"))?,
        },
        ObstacleSpec::Torus {
            center,
            axis,
            major_radius,
            minor_radius,
        } => {
            if D != 3 {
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
        } => {
            if D != 3 {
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
    })
}

impl<const D: usize> Planner<D> {
    /// Builds the lattice, skeletons and class keys of a scene.
    ///
    /// # Errors
    /// An [`InputError`] naming the offending field.
    pub fn new(spec: &SceneSpec) -> Result<Self, InputError> {
        let min = arr::<D>(&spec.workspace.min, "workspace.min")?;
        let max = arr::<D>(&spec.workspace.max, "workspace.max")?;
        if (0..D).any(|k| max[k] <= min[k]) {
            return Err(InputError::new(
                "workspace",
                "max must exceed min on every axis",
            ));
        }
        if spec.grid.cells.len() != D || spec.grid.cells.contains(&0) {
            return Err(InputError::new(
                "grid.cells",
                format!("give {D} positive cell counts"),
            ));
        }
        let total: usize = spec.grid.cells.iter().product();
        if total > 50_000_000 {
            return Err(InputError::new(
                "grid.cells",
                format!("{total} cells is more than the 50 000 000 supported"),
            ));
        }
        if !(spec.robot_radius.is_finite() && spec.robot_radius >= 0.0) {
            return Err(InputError::new(
                "robot_radius",
                "must be a non-negative number",
            ));
        }
        let shapes: Vec<Shape> = spec
            .obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| shape::<D>(o, &format!("obstacles[{i}]")))
            .collect::<Result<_, _>>()?;
        let set = ObstacleSet::new(shapes, spec.robot_radius);
        let cells: [usize; D] = std::array::from_fn(|k| spec.grid.cells[k]);
        let h = (0..D)
            .map(|k| (max[k] - min[k]) / cells[k] as f64)
            .fold(f64::INFINITY, f64::min);
        let (owners, sings): (Vec<usize>, Vec<Singularity<D>>) = if D == 2 {
            let s = set
                .skeletons_2d()
                .map_err(|e| InputError::new("obstacles", e))?;
            s.into_iter()
                .map(|(i, s)| reembed::<2, D>(&s).map(|s| (i, s)))
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| InputError::new("obstacles", e))?
                .into_iter()
                .unzip()
        } else {
            let ws = Workspace {
                min: lift(&min),
                max: lift(&max),
            };
            let s = set
                .skeletons_3d(&ws, h)
                .map_err(|e| InputError::new("obstacles", e))?;
            s.into_iter()
                .map(|(i, s)| reembed::<3, D>(&s).map(|s| (i, s)))
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| InputError::new("obstacles", e))?
                .into_iter()
                .unzip()
        };
        let keys = ClassKeys::new(&sings, KeyOptions::default())
            .map_err(|e| InputError::new("obstacles", e))?;
        let conn = match spec.grid.connectivity {
            ConnectivitySpec::Full => Connectivity::Full,
            ConnectivitySpec::Axis => Connectivity::Axis,
        };
        let lattice = Lattice::new(min, max, cells, conn, |c| !set.blocked(lift(c)));
        let memo = EdgeKeys::new(lattice.edge_count());
        Ok(Self {
            lattice,
            keys,
            memo,
            owners,
            singularities: sings,
            heuristic: None,
        })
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

    /// The lattice.
    #[must_use]
    pub fn lattice(&self) -> &Lattice<D> {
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
        let locate = |p: &[f64], name: &str| -> Result<usize, InputError> {
            let pt = arr::<D>(p, name)?;
            self.lattice
                .locate(&pt)
                .map_err(|e| InputError::new(name, e))
        };
        let (s, g) = (locate(start, "start")?, locate(goal, "goal")?);
        let query = to_query(q)?;
        let reference: Option<Vec<Point<D>>> = match &q.same_class_as {
            None => None,
            Some(pts) => Some(
                pts.iter()
                    .enumerate()
                    .map(|(i, p)| arr::<D>(p, &format!("query.same_class_as[{i}]")))
                    .collect::<Result<_, _>>()?,
            ),
        };
        let h = match &self.heuristic {
            Some((goal, kind, table)) if *goal == g && *kind == query.heuristic => table.clone(),
            _ => {
                let table: std::sync::Arc<[f64]> =
                    chi_graph::heuristic::heuristic_table(&self.lattice, g, query.heuristic).into();
                self.heuristic = Some((g, query.heuristic, table.clone()));
                table
            }
        };
        let mut it = ClassEnumerator::with_heuristic(
            &self.lattice,
            &self.keys,
            &mut self.memo,
            s,
            g,
            &query,
            h,
        );
        if let Some(r) = reference {
            it = it
                .same_class_as(&r)
                .map_err(|e| InputError::new("query.same_class_as", e))?;
        }
        let found: Vec<PathClass> = it.by_ref().collect();
        let st = it.stats();
        let classes = found
            .into_iter()
            .map(|c| ClassOut {
                cost: c.cost,
                chi: c.chi,
                class: c.class,
                path: c
                    .vertices
                    .iter()
                    .map(|&v| self.lattice.position(v).iter().copied().collect())
                    .collect(),
            })
            .collect();
        let (stop, reason) = match st.stop {
            StopReason::FoundK | StopReason::Running => (
                "found_k",
                "the requested number of classes was found".to_string(),
            ),
            StopReason::Exhausted => (
                "exhausted",
                "no further classes exist (every reachable state was expanded)".to_string(),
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
                format!("the state cap of {} was reached", query.max_states),
            ),
        };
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
                vertices: self.lattice.vertex_count(),
                edges: self.lattice.edge_count(),
                components: self.owners.clone(),
            },
        })
    }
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
        out.max_cost = positive(c, "query.max_cost")?;
    }
    if let Some(x) = q.max_expansions {
        out.max_expansions = x;
    }
    if let Some(x) = q.max_states {
        out.max_states = x;
    }
    if let Some(h) = &q.heuristic {
        out.heuristic = match h.as_str() {
            "exact" => Heuristic::Exact,
            "euclidean" => Heuristic::Euclidean,
            "zero" => Heuristic::Zero,
            other => {
                return Err(InputError::new(
                    "query.heuristic",
                    format!("unknown heuristic `{other}`, expected exact, euclidean or zero"),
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
