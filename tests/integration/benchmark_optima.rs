//! k = 1 on the shipped MovingAI benchmark maps equals the published optimum of each sampled
//! scenario (relative 1e-5: the files print 5–8 digits). The maps and scenario files are
//! nobody's here: MovingAI's 2-D octile maps and the Warframe voxel maps (../shared/maps,
//! README there), read through a scene's `"map"` block.

use std::path::{Path, PathBuf};

use chi_plan::scenario::{self, Problem};
use chi_plan::scene;
use chi_plan::session::AnyPlanner;

fn maps() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/maps")
}

/// Every `step`-th problem of a scenario file, and its last (the longest).
fn sample(file: &Path, step: usize) -> Vec<Problem> {
    let all = scenario::read(file).unwrap();
    let mut out: Vec<Problem> = all.iter().step_by(step).cloned().collect();
    if let Some(last) = all.last()
        && out.last() != Some(last)
    {
        out.push(last.clone());
    }
    out
}

/// Plans every sampled problem of `scen` with k = 1; returns how many matched.
fn check(scen: &str, step: usize) -> usize {
    let file = maps().join(scen);
    let problems = sample(&file, step);
    let map = scenario::resolve_map(&problems[0].map, &file, None).unwrap();
    let text = format!(
        r#"{{"map": {{"file": {:?}}}, "start": {:?}, "goal": {:?}, "query": {{"k": 1}}}}"#,
        map.display().to_string(),
        problems[0].start,
        problems[0].goal
    );
    let spec = scene::parse(&text).unwrap();
    let mut planner = AnyPlanner::new(&spec).unwrap();
    for p in &problems {
        let out = planner.plan(&p.start, &p.goal, &spec.query).unwrap();
        let got = out.classes.first().map_or(f64::NAN, |c| c.cost);
        assert!(
            ((got - p.optimal) / p.optimal.max(1.0)).abs() <= 1e-5,
            "{scen} line {}: k = 1 costs {got}, the published optimum is {} (stop {})",
            p.line,
            p.optimal,
            out.stats.stop
        );
    }
    problems.len()
}

#[test]
fn arena_optima() {
    assert!(check("movingai/arena.map.scen", 10) > 10);
}

#[test]
fn berlin_city_optima() {
    assert!(check("movingai/Berlin_0_256.map.scen", 100) > 5);
}

#[test]
fn rooms_optima() {
    assert!(check("movingai/16room_001.map.scen", 200) > 5);
}

#[test]
fn random_map_optima() {
    assert!(check("movingai/random512-10-1.map.scen", 200) > 5);
}

#[test]
fn warframe_simple_optima() {
    assert!(check("warframe/Simple.3dmap.3dscen", 800) > 5);
}
