//! Regression: in the shipped 2-D + time scene `crossing_discs_2d_time.json` the two discs'
//! space-time tubes meet (at t ≈ 15 the discs overlap as one passes the other's path), which
//! adds a hole: two tubes from the first lattice time to the last, joined once in the middle,
//! together with the outside of space-time bound 3 independent loops (a graph with the
//! outside and the joint as vertices and four arcs). The swept points carried 2, so passing
//! between the discs before they meet and after was one class. 2-D + time scenes now count
//! the holes of their blocked (x, y, t) cells and thin those cells when the sweeps miss one.

use chi_plan::planner::Planner;
use chi_plan::scene;

fn scene_text(skeleton: &str) -> String {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/scenes/crossing_discs_2d_time.json"
    ))
    .unwrap();
    text.replacen('{', &format!(r#"{{"skeleton": "{skeleton}","#), 1)
}

#[test]
fn two_discs_meeting_in_space_time_make_three_holes() {
    let spec = scene::parse(&scene_text("auto")).unwrap();
    let mut p = Planner::<3>::new(&spec).unwrap();
    assert_eq!(p.singularities().len(), 3);
    let mut q = spec.query.clone();
    q.verify = Some(true);
    let out = p.plan(&spec.start, &spec.goal, &q).unwrap();
    assert!(!out.classes.is_empty());
    // The primitive sweeps are refused by name.
    let spec = scene::parse(&scene_text("primitive")).unwrap();
    let e = Planner::<3>::new(&spec).err().expect("refused").to_string();
    assert!(
        e.contains(
            "the blocked cells make 3 hole(s) in the free space but the primitive skeletons have 2"
        ) && e.contains("obstacles 0, 1 touch"),
        "{e}"
    );
}
