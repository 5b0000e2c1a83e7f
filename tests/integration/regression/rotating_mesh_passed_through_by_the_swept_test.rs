//! Regression (found by the property test `swept::moving_swept_agrees_with_dense_sampling` in
//! `crates/obstacles/tests/swept.rs`): under swept collision a robot moving along a segment
//! while a torus-shaped mesh rotated past it was admitted, although dense sampling of the
//! motion finds the robot ball 0.563 from the mesh with a radius of 0.579 — it passes
//! through the obstacle. Rotating obstacles other than tori and voxel maps were tested with
//! parry's nonlinear shape cast (conservative advancement), which missed this contact; every
//! rotating shape now takes the certified bisection on the distance that tori already used,
//! which never admits a contact.

use obstacles::shape::mesh::torus;
use obstacles::{Motion, ObstacleSet, Rotation, Shape};

#[test]
fn a_rotating_mesh_is_not_passed_through() {
    let (v, t) = torus(
        [
            1.749_800_656_343_645,
            3.675_835_931_293_09,
            -0.048_997_986_794_558_8,
        ],
        1.308_453_042_084_214,
        0.804_799_088_815_212_7,
        24,
        12,
    );
    let motion = Motion {
        rotation: Rotation::new(
            [
                -0.499_073_162_618_788,
                0.825_846_795_391_861_3,
                -0.262_493_902_585_705_15,
            ],
            [
                1.331_592_612_770_010_4,
                -0.718_774_670_238_210_8,
                0.992_767_232_723_010_3,
            ],
            1.199_562_844_549_835_6,
        ),
        velocity: [
            0.431_433_045_081_073_94,
            0.677_002_378_208_657_2,
            -0.706_213_352_441_393,
        ],
    };
    let (a, b) = (
        [
            2.778_470_671_878_739_8,
            4.791_989_173_809_929,
            -5.337_421_423_242_976,
        ],
        [
            1.000_681_805_977_362_1,
            2.090_130_260_699_847_8,
            -4.953_688_664_863_896,
        ],
    );
    let (t0, dt, r) = (
        0.496_636_364_099_352_3,
        1.545_587_123_286_351_6,
        0.579_351_601_441_739_5,
    );
    let set = ObstacleSet::with_motions(vec![Shape::mesh(v, t).unwrap()], vec![motion], r);
    assert!(
        !set.blocked_at(a, t0) && !set.blocked_at(b, t0 + dt),
        "both ends free"
    );
    // The nearest approach, sampled: the robot ball overlaps the mesh.
    let o = &set.obstacles()[0];
    let nearest = (0..=4000)
        .map(|i| {
            let u = f64::from(i) / 4000.0;
            let p = std::array::from_fn(|k| a[k] + (b[k] - a[k]) * u);
            o.distance(motion.invert(p, t0 + dt * u))
        })
        .fold(f64::INFINITY, f64::min);
    assert!(
        nearest < r,
        "the sampled approach {nearest} is within the radius {r}"
    );
    assert!(set.segment_blocked_during((a, t0), (b, t0 + dt)));
}
