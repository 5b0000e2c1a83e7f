//! Where the search keeps its states (dense rows per class key, or a hash table keyed by
//! (key, vertex)) does not change what it returns: every shipped scene and two real maps
//! give the same classes — costs, keys and paths — with `auto`, `dense` and `sparse`.

use std::path::PathBuf;

use chi_plan::output::ClassOut;
use chi_plan::scene::{self, SceneSpec, StateStorageSpec};
use chi_plan::session::AnyPlanner;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The classes of `spec`'s query with `storage`, from `planner` (one per scene: the storage
/// is the query's, and the planner's caches — edge deltas, the heuristic table, Φ — hold
/// nothing a storage writes).
fn classes(
    planner: &mut Result<AnyPlanner, String>,
    spec: &SceneSpec,
    storage: StateStorageSpec,
) -> Result<Vec<ClassOut>, String> {
    let mut q = spec.query.clone();
    q.state_storage = Some(storage);
    // `auto`'s answer is verified (χ along each path afresh, as every debug-build plan is);
    // the others must equal it, which verifies them too.
    if storage != StateStorageSpec::Auto {
        q.verify = Some(false);
    }
    planner
        .as_mut()
        .map_err(|e| e.clone())?
        .plan(&spec.start, &spec.goal, &q)
        .map(|o| o.classes)
        .map_err(|e| e.to_string())
}

/// Checks the three storages agree; returns how many classes came back (0 for a scene whose
/// query is refused, identically).
fn same_everywhere(name: &str, spec: &SceneSpec) -> usize {
    let mut planner = AnyPlanner::new(spec).map_err(|e| e.to_string());
    let auto = classes(&mut planner, spec, StateStorageSpec::Auto);
    for storage in [StateStorageSpec::Dense, StateStorageSpec::Sparse] {
        assert_eq!(
            classes(&mut planner, spec, storage),
            auto,
            "{name}: {storage:?} against auto"
        );
    }
    auto.map_or(0, |c| c.len())
}

#[test]
fn shipped_scenes_give_the_same_classes_in_dense_and_sparse_storage() {
    for folder in ["examples/scenes", "tests/scenes/adversarial"] {
        for entry in std::fs::read_dir(root().join(folder)).unwrap() {
            let path = entry.unwrap().path();
            let mut spec = scene::parse(&std::fs::read_to_string(&path).unwrap()).unwrap();
            // Enough classes for many keys; some adversarial scenes ask for thousands.
            spec.query.k = Some(spec.query.k.unwrap_or(10).min(20));
            let n = same_everywhere(&path.display().to_string(), &spec);
            if folder == "examples/scenes" {
                assert!(n > 1, "{}: {n} classes", path.display());
            }
        }
    }
}

#[test]
fn real_maps_give_the_same_classes_in_dense_and_sparse_storage() {
    let maps = root().join("../shared/maps/movingai");
    for (map, start, goal) in [
        ("Berlin_0_256.map", [3.5, 3.5], [250.5, 250.5]),
        ("random512-10-1.map", [10.5, 20.5], [500.5, 480.5]),
    ] {
        let text = serde_json::json!({"map": {"file": maps.join(map)}, "start": start,
                                      "goal": goal, "query": {"k": 10}})
        .to_string();
        assert_eq!(
            same_everywhere(map, &scene::parse(&text).unwrap()),
            10,
            "{map}"
        );
    }
}
