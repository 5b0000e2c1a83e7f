//! Regression: the checks on returned classes could not fail. χ is reported as key +
//! Φ(goal) − Φ(start), so "one χ offset for all classes" and "classes differ by integers"
//! hold whatever the keys are; the fuzzers and tests asserted exactly those. `verify`
//! integrates χ afresh along each returned path, independently of the keys; these tests
//! show that it fails when the keys are wrong: one edge's delta off by one (every class
//! through that edge shifts by a winding) and a skeleton dropped from the keys (its
//! component's keys all zero), on a plan of the shipped `discs_2d.json`.

use chi_plan::output::ClassOut;
use chi_plan::planner::Planner;
use chi_plan::scene;
use chi_plan::verify::verify_classes;

fn plan() -> (Planner<2>, Vec<ClassOut>) {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/scenes/discs_2d.json"
    ))
    .unwrap();
    let spec = scene::parse(&text).unwrap();
    let mut p = Planner::<2>::new(&spec).unwrap();
    let out = p.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    assert!(out.classes.len() >= 4);
    (p, out.classes)
}

#[test]
fn verify_accepts_the_planners_classes() {
    let (p, classes) = plan();
    verify_classes(&classes, p.singularities()).unwrap();
}

#[test]
fn verify_catches_a_wrong_edge_delta() {
    let (p, classes) = plan();
    // A wrong delta on an edge that the last class uses shifts that class's key and χ by
    // one winding; the shift is applied to every class too (the classes still differ by
    // integers and share one χ − key offset, which is all the old checks looked at).
    for only_one in [true, false] {
        let mut wrong = classes.clone();
        for c in wrong
            .iter_mut()
            .skip(if only_one { classes.len() - 1 } else { 0 })
        {
            c.class[0] += 1;
            c.chi[0] += 1.0;
        }
        let e = verify_classes(&wrong, p.singularities())
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("verify: class "), "{e}");
    }
}

#[test]
fn verify_catches_a_dropped_skeleton() {
    let (p, classes) = plan();
    // Keys computed without skeleton j: its entry is 0 in every key, and χ_j is Φ(goal) −
    // Φ(start) alone. Some returned class winds differently around that disc, so χ of its
    // path disagrees.
    let caught = (0..classes[0].class.len()).any(|j| {
        let offset = classes[0].chi[j] - classes[0].class[j] as f64;
        let mut wrong = classes.clone();
        for c in &mut wrong {
            c.class[j] = 0;
            c.chi[j] = offset;
        }
        verify_classes(&wrong, p.singularities()).is_err()
    });
    assert!(caught, "no dropped skeleton was noticed");
    // And dropping each skeleton whose classes do differ around it is noticed.
    for j in 0..classes[0].class.len() {
        let differs = classes.iter().any(|c| c.class[j] != classes[0].class[j]);
        let offset = classes[0].chi[j] - classes[0].class[j] as f64;
        let mut wrong = classes.clone();
        for c in &mut wrong {
            c.class[j] = 0;
            c.chi[j] = offset;
        }
        if differs {
            assert!(
                verify_classes(&wrong, p.singularities()).is_err(),
                "skeleton {j}"
            );
        }
    }
}
