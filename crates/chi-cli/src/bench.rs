//! `chi-plan bench`: one table of figures measured in the same run, on the shipped scenes and
//! on scaled variants of them — the enumerator against `pathfinding`'s A* and Yen, the cost
//! of a class, expansions per second, bytes per state, the rotating loop end to end, and how
//! time grows with the grid, k and the number of loops.
//!
//! Each figure is the best of a few repetitions (the machine is shared; the minimum is the
//! least disturbed run). Ratios are taken within the run.

use std::fmt::Write as _;
use std::time::{Duration, Instant};

use chi_core::prelude::Point;
use chi_graph::prelude::*;
use ordered_float::OrderedFloat;

use chi_plan::InputError;
use chi_plan::output::PlanOut;
use chi_plan::planner::Planner;
use chi_plan::scene::{self, SceneSpec};

const LINKED_TORI: &str = include_str!("../../../examples/scenes/linked_tori.json");
const ROTATING: &str = include_str!("../../../examples/scenes/rotating_loop_4d.json");

/// How much work the run does.
#[derive(Debug, Clone, Copy)]
pub struct BenchOptions {
    /// Repetitions per figure (the best is reported).
    pub reps: usize,
    /// Paths Yen's algorithm may produce while looking for 10 classes.
    pub yen_paths: usize,
    /// Include the 64³ grid, k = 100 and the real maps (the slow rows).
    pub large: bool,
}

impl BenchOptions {
    /// The full run (under two minutes on a 2-core machine).
    #[must_use]
    pub fn full() -> Self {
        Self {
            reps: 5,
            yen_paths: 1000,
            large: true,
        }
    }

    /// A quick run for tests and CI (seconds).
    #[must_use]
    pub fn quick() -> Self {
        Self {
            reps: 1,
            yen_paths: 50,
            large: false,
        }
    }
}

/// The best of `reps` runs of `f`, and the last result.
fn best<R>(
    reps: usize,
    mut f: impl FnMut() -> Result<R, InputError>,
) -> Result<(Duration, R), InputError> {
    let mut out = None;
    let mut best = Duration::MAX;
    for _ in 0..reps.max(1) {
        let t = Instant::now();
        let r = f()?;
        best = best.min(t.elapsed());
        out = Some(r);
    }
    let Some(r) = out else {
        unreachable!("at least one repetition ran")
    };
    Ok((best, r))
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// The linked-tori scene on an n³ grid over the same workspace (finer cells, same geometry).
fn linked_tori_at(n: usize, k: usize) -> Result<SceneSpec, InputError> {
    let mut spec = scene::parse(LINKED_TORI)?;
    spec.grid.cells = vec![n; 3];
    spec.query.k = Some(k);
    Ok(spec)
}

/// A 16³ scene with `loops` small tori on a 4 × 4 × 4 grid of slots 3.5 apart (axes cycling
/// x, y, z), start and goal in opposite corners.
fn many_loops(loops: usize) -> Result<SceneSpec, InputError> {
    let slots = [2.25, 5.75, 9.25, 12.75];
    let mut obstacles = Vec::new();
    for i in 0..loops.min(64) {
        // A fixed scatter over the 64 slots (7 is coprime to 64).
        let j = (i * 7) % 64;
        let c = [slots[j % 4], slots[(j / 4) % 4], slots[j / 16]];
        let axis = match i % 3 {
            0 => [1, 0, 0],
            1 => [0, 1, 0],
            _ => [0, 0, 1],
        };
        obstacles.push(format!(
            r#"{{"type": "torus", "center": [{}, {}, {}], "axis": [{}, {}, {}], "major_radius": 1.2, "minor_radius": 0.5}}"#,
            c[0], c[1], c[2], axis[0], axis[1], axis[2]
        ));
    }
    scene::parse(&format!(
        r#"{{"workspace": {{"min": [0, 0, 0], "max": [16, 16, 16]}},
            "grid": {{"cells": [16, 16, 16]}},
            "obstacles": [{}],
            "start": [0.5, 0.5, 0.5], "goal": [15.5, 15.5, 15.5],
            "query": {{"k": 10}}}}"#,
        obstacles.join(", ")
    ))
}

/// Plans `spec` once cold (fresh planner) and `reps` times warm; returns (build + first plan,
/// best warm plan, the warm answer).
fn cold_and_warm<const D: usize>(
    spec: &SceneSpec,
    reps: usize,
) -> Result<(Duration, Duration, PlanOut), InputError> {
    let (cold, mut planner) = best(1, || {
        let mut p = Planner::<D>::new(spec)?;
        p.plan(&spec.start, &spec.goal, &spec.query)?;
        Ok(p)
    })?;
    let (warm, out) = best(reps, || planner.plan(&spec.start, &spec.goal, &spec.query))?;
    Ok((cold, warm, out))
}

/// Runs the benchmarks and returns the table (Markdown).
///
/// # Errors
/// If a shipped or generated scene fails to plan (a bug: they are all valid).
#[expect(
    clippy::too_many_lines,
    reason = "one straight sequence of measurements, one table row each"
)]
pub fn run(opts: BenchOptions, mut progress: impl FnMut(&str)) -> Result<String, InputError> {
    let mut t = String::new();
    let row = |t: &mut String, what: &str, figure: String| {
        let _ = writeln!(t, "| {what} | {figure} |");
    };
    t.push_str("| measurement | figure |\n|---|---|\n");

    // The 16³ job against pathfinding on the same base graph.
    progress("16³: A*, k = 1, k = 10");
    let spec = scene::parse(LINKED_TORI)?;
    let mut planner = Planner::<3>::new(&spec)?;
    let lat = planner
        .lattice()
        .as_csr()
        .ok_or_else(|| InputError::new("bench", "the 16³ lattice is a CSR one"))?
        .clone();
    let locate = |p: &[f64]| {
        lat.locate(&Point::<3>::from_column_slice(p))
            .map_err(|e| InputError::new("bench", e))
    };
    let (s, g) = (locate(&spec.start)?, locate(&spec.goal)?);
    let goal = lat.position(g);
    let successors = |v: &usize| {
        lat.edges(*v)
            .map(|e| (lat.target(e), OrderedFloat(lat.weight(e))))
            .collect::<Vec<_>>()
    };
    let (astar, one) = best(opts.reps * 20, || {
        Ok(pathfinding::prelude::astar(
            &s,
            successors,
            |v| OrderedFloat((lat.position(*v) - goal).norm()),
            |v| *v == g,
        ))
    })?;
    let one_cost = one.map_or(f64::NAN, |(_, c)| c.0);
    let mut q1 = spec.query.clone();
    q1.k = Some(1);
    let (k1, out1) = best(opts.reps * 5, || planner.plan(&spec.start, &spec.goal, &q1))?;
    let (k10, out10) = best(opts.reps * 5, || {
        planner.plan(&spec.start, &spec.goal, &spec.query)
    })?;
    row(
        &mut t,
        "16³ linked tori: one `pathfinding::astar` path (Euclidean heuristic)",
        format!("{:.1} µs, cost {one_cost:.4}", ms(astar) * 1e3),
    );
    row(
        &mut t,
        "k = 1 (our enumerator, warm)",
        format!(
            "{:.3} ms, cost {:.4}, {} expansions",
            ms(k1),
            out1.classes.first().map_or(f64::NAN, |c| c.cost),
            out1.stats.expansions
        ),
    );
    let exp_rate = out10.stats.expansions as f64 / k10.as_secs_f64();
    row(
        &mut t,
        "k = 10 (warm)",
        format!(
            "{:.3} ms = {:.1} × the A* path, {:.2} × k = 1; {} expansions = {:.2} M/s",
            ms(k10),
            k10.as_secs_f64() / astar.as_secs_f64(),
            k10.as_secs_f64() / k1.as_secs_f64(),
            out10.stats.expansions,
            exp_rate / 1e6
        ),
    );
    row(
        &mut t,
        "k = 10: marginal cost of a class beyond the first",
        format!("{:.3} ms", (ms(k10) - ms(k1)) / 9.0),
    );
    row(
        &mut t,
        "k = 10: memory",
        format!(
            "{} states × {} B + {} key rows × {} vertices × 12 B = {:.2} MB ({:.0} B per state all told)",
            out10.stats.states,
            chi_graph::enumerator::BYTES_PER_STATE,
            out10.stats.keys,
            out10.stats.vertices,
            out10.stats.bytes as f64 / 1e6,
            out10.stats.bytes as f64 / out10.stats.states as f64
        ),
    );
    let mut qs = spec.query.clone();
    qs.smooth = Some(true);
    // The search alone again, with as many repetitions as the smoothed runs: the least of
    // more runs is lower, and the difference is what smoothing adds.
    let (k10, _) = best(opts.reps * 5, || {
        planner.plan(&spec.start, &spec.goal, &spec.query)
    })?;
    let (k10s, out10s) = best(opts.reps * 5, || planner.plan(&spec.start, &spec.goal, &qs))?;
    let lattice_total: f64 = out10.classes.iter().map(|c| c.cost).sum();
    let smooth_total: f64 = out10s.classes.iter().map(|c| c.cost).sum();
    row(
        &mut t,
        "k = 10 smoothed within each class (`query.smooth`, warm)",
        format!(
            "{:.3} ms: smoothing adds {:.3} ms = {:.0} % of the search; total length {:.2} → {:.2} ({:.1} % shorter)",
            ms(k10s),
            ms(k10s) - ms(k10),
            100.0 * (ms(k10s) - ms(k10)) / ms(k10),
            lattice_total,
            smooth_total,
            100.0 * (1.0 - smooth_total / lattice_total)
        ),
    );
    qs.smooth_rounds = Some(3);
    let (k10r, out10r) = best(opts.reps * 5, || planner.plan(&spec.start, &spec.goal, &qs))?;
    let relaxed_total: f64 = out10r.classes.iter().map(|c| c.cost).sum();
    row(
        &mut t,
        "k = 10 smoothed with 3 relaxation rounds (`query.smooth_rounds`, warm)",
        format!(
            "{:.3} ms: smoothing adds {:.3} ms = {:.0} % of the search; total length {:.2} → {:.2} ({:.1} % shorter)",
            ms(k10r),
            ms(k10r) - ms(k10),
            100.0 * (ms(k10r) - ms(k10)) / ms(k10),
            lattice_total,
            relaxed_total,
            100.0 * (1.0 - relaxed_total / lattice_total)
        ),
    );
    let (e2e, _) = best(opts.reps, || {
        let spec = scene::parse(LINKED_TORI)?;
        Planner::<3>::new(&spec)?.plan(&spec.start, &spec.goal, &spec.query)
    })?;
    row(
        &mut t,
        "16³ end to end: scene text → 10 paths",
        format!("{:.2} ms", ms(e2e)),
    );

    // Yen's k shortest paths, deduplicated by class.
    progress("16³: Yen");
    let keys = planner.keys();
    let t0 = Instant::now();
    let paths = pathfinding::prelude::yen(&s, successors, |v| *v == g, opts.yen_paths);
    let yen_time = t0.elapsed();
    let mut classes: Vec<Vec<i64>> = Vec::new();
    let mut tenth = None;
    for (i, (p, _)) in paths.iter().enumerate() {
        let pts: Vec<Point<3>> = p.iter().map(|&v| lat.position(v)).collect();
        let key = keys
            .path_key(&pts)
            .map_err(|e| InputError::new("bench", e))?;
        if !classes.contains(&key) {
            classes.push(key);
            if classes.len() == 10 && tenth.is_none() {
                tenth = Some(i + 1);
            }
        }
    }
    row(
        &mut t,
        &format!(
            "`pathfinding::yen`, first {} paths, classified",
            paths.len()
        ),
        match tenth {
            Some(n) => format!(
                "{:.0} ms; 10 classes after {n} paths ({:.0} × our k = 10)",
                ms(yen_time),
                yen_time.as_secs_f64() / k10.as_secs_f64()
            ),
            None => format!(
                "{:.0} ms ({:.0} × our k = 10) and only {} classes: did not reach 10",
                ms(yen_time),
                yen_time.as_secs_f64() / k10.as_secs_f64(),
                classes.len()
            ),
        },
    );

    // The rotating loop.
    progress("rotating loop");
    let rot = scene::parse(ROTATING)?;
    let (rot_e2e, rot_out) = best(opts.reps, || {
        let spec = scene::parse(ROTATING)?;
        Planner::<4>::new(&spec)?.plan(&spec.start, &spec.goal, &spec.query)
    })?;
    let (_, rot_warm, _) = cold_and_warm::<4>(&rot, opts.reps * 5)?;
    row(
        &mut t,
        "rotating loop 10³ × 20: end to end, scene text → 3 paths",
        format!(
            "{:.1} ms ({} classes, {} expansions); warm replan {:.3} ms",
            ms(rot_e2e),
            rot_out.classes.len(),
            rot_out.stats.expansions,
            ms(rot_warm)
        ),
    );

    // Scaling with the grid.
    let grids: &[usize] = if opts.large { &[16, 32, 64] } else { &[16, 32] };
    let mut first: Option<(f64, f64)> = None;
    for &n in grids {
        progress(&format!("grid {n}³"));
        let spec = linked_tori_at(n, 10)?;
        let (cold, warm, out) = cold_and_warm::<3>(&spec, opts.reps)?;
        let v = out.stats.vertices as f64;
        let growth = first.map_or(String::new(), |(v0, w0)| {
            format!(
                "; time ∝ V^{:.2}, expansions ∝ V^{:.2}",
                (warm.as_secs_f64() / w0).ln() / (v / v0).ln(),
                (out.stats.expansions as f64 / out10.stats.expansions as f64).ln() / (v / v0).ln()
            )
        });
        if first.is_none() {
            first = Some((v, warm.as_secs_f64()));
        }
        row(
            &mut t,
            &format!("{n}³ linked tori, k = 10"),
            format!(
                "build + first plan {:.0} ms, warm {:.2} ms, {} expansions, {} vertices{growth}",
                ms(cold),
                ms(warm),
                out.stats.expansions,
                out.stats.vertices
            ),
        );
    }

    // Scaling with k.
    let ks: &[usize] = if opts.large {
        &[1, 10, 100]
    } else {
        &[1, 10, 30]
    };
    for &k in ks {
        progress(&format!("k = {k}"));
        let mut q = spec.query.clone();
        q.k = Some(k);
        let (d, out) = best(opts.reps, || planner.plan(&spec.start, &spec.goal, &q))?;
        row(
            &mut t,
            &format!("16³, k = {k} (warm)"),
            format!(
                "{:.2} ms, {} expansions, {} keys, last cost {:.3}",
                ms(d),
                out.stats.expansions,
                out.stats.keys,
                out.classes.last().map_or(f64::NAN, |c| c.cost)
            ),
        );
    }

    // Scaling with the number of loops.
    for loops in [1, 10, 50] {
        progress(&format!("{loops} loops"));
        let spec = many_loops(loops)?;
        let (cold, warm, out) = cold_and_warm::<3>(&spec, opts.reps)?;
        row(
            &mut t,
            &format!("16³ with {loops} small tori (loops), k = 10"),
            format!(
                "build + first plan {:.0} ms, warm {:.2} ms, {} expansions, {} classes",
                ms(cold),
                ms(warm),
                out.stats.expansions,
                out.classes.len()
            ),
        );
    }
    if opts.large {
        // Real maps, one repetition each (the large ones take seconds).
        t.push('\n');
        t.push_str(&crate::bench_maps::table(1, |m| progress(m))?);
    }
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The generated many-loop scenes are valid and their loops are all separate classes'
    /// sources: a single torus gives at least the two sides of its hole.
    #[test]
    fn generated_scenes_plan() {
        for loops in [1, 10, 50] {
            let spec = many_loops(loops).unwrap();
            assert_eq!(spec.obstacles.len(), loops);
            let mut p = Planner::<3>::new(&spec).unwrap();
            let out = p.plan(&spec.start, &spec.goal, &spec.query).unwrap();
            assert_eq!(out.classes.len(), 10, "{loops} loops");
            assert_eq!(out.stats.components.len(), loops);
        }
        let spec = linked_tori_at(32, 3).unwrap();
        let out = Planner::<3>::new(&spec)
            .unwrap()
            .plan(&spec.start, &spec.goal, &spec.query)
            .unwrap();
        assert_eq!(out.classes.len(), 3);
        // The tori block some of the 32³ cells, not most.
        assert!(out.stats.vertices < 32 * 32 * 32 && out.stats.vertices > 32 * 32 * 16);
    }
}
