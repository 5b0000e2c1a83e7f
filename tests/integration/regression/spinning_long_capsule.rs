//! Regression (found in CI by the fuzz watchdog, `structured_scenes`): in a 2-D +
//! time scene with swept collision, a capsule reaching y = 4294967296 turned at 4.25 rad per
//! unit time; each swept edge's nonlinear time of impact against it crawled (conservative
//! advancement at ~1.8e10 per unit time), and building the lattice ran for minutes before
//! the skeleton check could refuse the motion. Space-time scenes now refuse an obstacle any
//! point of which moves further per step than the workspace diagonal before building.

use chi_plan::scene;
use chi_plan::session::AnyPlanner;

const FOUND: &str = r#"{"collision":"swept","goal":[7.5,7.5],"grid":{"cells":[1,2],"connectivity":"axis"},"obstacles":[{"a":[-5.25,-6.25],"b":[2.25,4294967296],"motion":{"rotation":{"angular_velocity":4.25,"center":[5.25,11.75]},"velocity":[-5.75,1.5]},"radius":1.5,"type":"capsule"},{"a":[12.75,0.25],"b":[2.75,2.0],"radius":0.75,"type":"capsule"}],"query":{"epsilon":-0.75,"heuristic":"exact","k":12,"max_cost":9.25,"max_expansions":200000},"robot_radius":0.0,"start":[-4.0,13.25],"time":{"dt":1.5,"steps":7,"weight":1.0},"workspace":{"max":[8.0,8.0],"min":[0.0,0.0]}}"#;

#[test]
fn a_long_fast_spinning_obstacle_is_refused_before_the_lattice_is_built() {
    for collision in ["swept", "cell-centre"] {
        let text = FOUND.replace(
            r#""collision":"swept""#,
            &format!(r#""collision":"{collision}""#),
        );
        let spec = scene::parse(&text).unwrap();
        let m = AnyPlanner::new(&spec).err().expect("refused").to_string();
        assert!(
            m.contains("obstacle 0") && m.contains("per time step"),
            "{m}"
        );
        assert!(!m.contains('\n'), "{m}");
    }
}

/// The same capsule, short and slow, plans under swept collision: from a start and goal
/// inside the workspace (the fuzzed ones lie outside), with χ of every returned path
/// verified against its key.
#[test]
fn the_capsule_short_and_slow_plans() {
    let text = FOUND
        .replace("4294967296", "4")
        .replace(r#""angular_velocity":4.25"#, r#""angular_velocity":0.25"#)
        .replace(r#""velocity":[-5.75,1.5]"#, r#""velocity":[0.5,0.0]"#)
        .replace(r#""epsilon":-0.75"#, r#""epsilon":1.0"#)
        .replace(r#""cells":[1,2]"#, r#""cells":[8,8]"#)
        .replace(r#""max_cost":9.25,"#, "");
    let spec = scene::parse(&text).unwrap();
    let mut p = AnyPlanner::new(&spec).unwrap();
    let mut q = spec.query.clone();
    q.verify = Some(true);
    let out = p.plan(&[0.5, 7.5], &[3.5, 7.5], &q).unwrap();
    assert!(!out.classes.is_empty(), "stop {}", out.stats.stop);
    // Every path ends at the goal cell at the last lattice time (6 steps of 1.5).
    for c in &out.classes {
        let last = c.path.last().unwrap();
        assert_eq!((last[0], last[1], last[2]), (3.5, 7.5, 9.0));
    }
}
