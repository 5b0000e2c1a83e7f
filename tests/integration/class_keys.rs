//! Integer class keys: crossing counts with spanning chains against the direct χ integral.
//!
//! Facts checked: on every closed path the key equals χ (an integer); on open paths
//! Φ(end) − Φ(start) + key equals the direct integral; degenerate positions (lattice points
//! on the lines and planes of S, edges through the cone's apex) neither double-count nor
//! miss a crossing; an edge through S is an error.

use crate::common::{embed, ring, uv_sphere, xz_loop};
use chi_core::prelude::*;
use std::f64::consts::TAU;

fn direct<const D: usize>(pts: &[Point<D>], closed: bool, s: &[Singularity<D>]) -> Vec<Estimate> {
    chi(
        &Chain::polyline(pts, closed).unwrap(),
        s,
        &ChiOptions::default(),
    )
    .unwrap()
}

fn closed(mut pts: Vec<Point<3>>) -> Vec<Point<3>> {
    pts.push(pts[0]);
    pts
}

#[test]
fn keys_equal_linking_numbers_on_closed_loops() {
    let a = Singularity::closed_polyline(&ring(96, 1.0, [0.0; 3])).unwrap();
    let b = Singularity::closed_polyline(&ring(96, 1.0, [5.0, 0.0, 0.0])).unwrap();
    let sings = [a, b];
    let keys = ClassKeys::new(&sings, KeyOptions::default()).unwrap();
    let loops = [
        closed(xz_loop(64, 1.0, 1.0)),
        closed(xz_loop(64, 6.0, 1.0)),
        closed(xz_loop(64, 2.5, 3.0)),
        closed(ring(30, 0.5, [9.0, 9.0, 9.0])),
    ];
    for lp in &loops {
        let key = keys.path_key(lp).unwrap();
        let chi = direct(lp, false, &sings);
        for (k, c) in key.iter().zip(&chi) {
            assert!(
                (*k as f64 - c.value).abs() < 1e-9,
                "key {key:?} vs χ {chi:?}"
            );
        }
    }
    // The loop through both: up through A, down through B.
    assert_eq!(
        keys.path_key(&loops[2])
            .unwrap()
            .iter()
            .map(|k| k.abs())
            .collect::<Vec<_>>(),
        vec![1, 1]
    );
}

#[test]
fn potential_plus_crossings_equals_the_direct_integral_on_open_paths() {
    let s = [Singularity::closed_polyline(&ring(64, 1.2, [0.3, -0.1, 0.2])).unwrap()];
    let keys = ClassKeys::new(&s, KeyOptions::default()).unwrap();
    let paths: Vec<Vec<Point<3>>> = vec![
        vec![
            Point::<3>::new(-2.0, 0.1, -1.0),
            Point::<3>::new(0.2, 0.0, 1.5),
            Point::<3>::new(2.0, 2.0, 0.3),
        ],
        xz_loop(64, 1.3, 1.0)[..41].to_vec(),
        (0..50)
            .map(|i| {
                let t = f64::from(i) / 10.0;
                Point::<3>::new(t.cos() * 0.6, t.sin() * 0.6, t - 2.5)
            })
            .collect(),
    ];
    for p in &paths {
        let by_keys = keys.path_chi(p).unwrap()[0];
        let by_integral = direct(p, false, &s)[0];
        assert!(
            (by_keys.value - by_integral.value).abs() < 1e-10,
            "{by_keys:?} vs {by_integral:?}"
        );
    }
}

/// A square ring whose corners and edges lie on the lattice of cell centres (x.5
/// coordinates): lattice walks run along the lines of S's edges, through the plane of S and
/// the cone faces over it. Every closed walk's key must still equal its χ exactly.
#[test]
fn lattice_walks_along_the_lines_of_a_square_ring() {
    let sq =
        [[2.5, 2.5], [5.5, 2.5], [5.5, 5.5], [2.5, 5.5]].map(|[x, y]| Point::<3>::new(x, y, 2.5));
    let s = [Singularity::closed_polyline(&sq).unwrap()];
    let keys = ClassKeys::new(&s, KeyOptions::default()).unwrap();
    let p = |x: f64, y: f64, z: f64| Point::<3>::new(x, y, z);
    let walks: Vec<Vec<Point<3>>> = vec![
        // On the line of the bottom edge (outside it) on both sides, looping around the wire.
        vec![
            p(0.5, 2.5, 2.5),
            p(1.5, 2.5, 2.5),
            p(1.5, 2.5, 0.5),
            p(7.5, 2.5, 0.5),
            p(7.5, 2.5, 2.5),
            p(6.5, 2.5, 2.5),
            p(6.5, 2.5, 4.5),
            p(0.5, 2.5, 4.5),
            p(0.5, 2.5, 2.5),
        ],
        // Down through the inside of the square, back up outside along its plane.
        vec![
            p(4.5, 4.5, 4.5),
            p(4.5, 4.5, 0.5),
            p(8.5, 4.5, 0.5),
            p(8.5, 4.5, 2.5),
            p(8.5, 4.5, 4.5),
            p(4.5, 4.5, 4.5),
        ],
        // Across the square's plane exactly through cell centres on the lines of two edges.
        vec![
            p(3.5, 1.5, 2.5),
            p(3.5, 2.0, 3.5),
            p(3.5, 6.5, 3.5),
            p(3.5, 6.5, 1.5),
            p(3.5, 1.5, 1.5),
            p(3.5, 1.5, 2.5),
        ],
        // Diagonal steps through the square's corner region, never touching it.
        vec![
            p(1.5, 1.5, 3.5),
            p(2.0, 2.0, 2.5),
            p(1.5, 1.5, 1.5),
            p(0.5, 0.5, 2.5),
            p(1.5, 1.5, 3.5),
        ],
    ];
    for w in &walks {
        let key = keys.path_key(w).unwrap()[0];
        let chi = direct(w, false, &s)[0];
        assert!(
            (key as f64 - chi.value).abs() < 1e-9,
            "walk {w:?}: key {key} vs χ {chi:?}"
        );
    }
    // Walk 0 is coplanar with the bottom edge and holds both corners where the ring leaves
    // that plane on the same side: not linked. Walk 1 threads the square: linked once.
    assert_eq!(keys.path_key(&walks[0]).unwrap()[0], 0);
    assert_eq!(keys.path_key(&walks[1]).unwrap()[0].abs(), 1);
    // Running along the line of an edge onto the edge itself touches S.
    let onto = keys.path_key(&[p(0.5, 2.5, 2.5), p(7.5, 2.5, 2.5)]);
    assert!(
        matches!(onto, Err(ChiError::TouchesSingularity { .. })),
        "{onto:?}"
    );
}

/// Edges through the apex of the cone and through the faces between cone simplices are the
/// coincidences the symbolic perturbation resolves.
#[test]
fn edges_through_the_apex_count_once() {
    let s = [Singularity::closed_polyline(&ring(8, 1.0, [0.0; 3])).unwrap()];
    let keys = ClassKeys::new(&s, KeyOptions::default()).unwrap();
    let o = keys.apexes()[0];
    for dir in [
        Point::<3>::new(0.0, 0.0, 1.0),
        Point::<3>::new(0.3, -0.2, 1.0),
        Point::<3>::new(1.0, 0.0, 0.0),
    ] {
        // a, o, b collinear in exact arithmetic: b = o + (o − a) is not exact, so use the apex
        // itself as a path vertex.
        let a = o - dir * 2.0;
        let b = o + dir * 2.0;
        let far = Point::<3>::new(3.0, 3.0, 0.0);
        let lp = vec![a, o, b, far, a];
        let key = keys.path_key(&lp).unwrap()[0];
        let chi = direct(&lp, false, &s)[0];
        assert!(
            (key as f64 - chi.value).abs() < 1e-9,
            "dir {dir:?}: key {key} vs χ {chi:?}"
        );
    }
}

#[test]
fn d2_keys_count_windings() {
    let s = [
        Singularity::<2>::point(Point::<2>::new(0.0, 0.0), 1.0).unwrap(),
        Singularity::<2>::point(Point::<2>::new(3.0, 0.0), -1.0).unwrap(),
    ];
    let keys = ClassKeys::new(&s, KeyOptions::default()).unwrap();
    let twice: Vec<Point<2>> = (0..=200)
        .map(|i| {
            let t = f64::from(i) / 200.0 * 2.0 * TAU;
            Point::<2>::new(
                t.cos() * (1.0 + 0.1 * (t / 2.0).sin()),
                t.sin() * (1.0 + 0.1 * (t / 2.0).sin()),
            )
        })
        .collect();
    assert_eq!(keys.path_key(&twice).unwrap(), vec![2, 0]);
    // Around both, clockwise: −1 for the positive point, +1 for the negative one.
    let both: Vec<Point<2>> = (0..=64)
        .map(|i| {
            let t = -f64::from(i) / 64.0 * TAU;
            Point::<2>::new(1.5 + 3.0 * t.cos(), 2.0 * t.sin())
        })
        .collect();
    assert_eq!(keys.path_key(&both).unwrap(), vec![-1, 1]);
    let chi = direct(&both, false, &s);
    assert!(
        (chi[0].value + 1.0).abs() < 1e-12 && (chi[1].value - 1.0).abs() < 1e-12,
        "{chi:?}"
    );
}

/// D = 4: the cone over a 2-sphere in x4 = 0 is a 3-ball; a loop through it once has key ±1,
/// equal to the quadrature χ.
#[test]
fn d4_keys_match_quadrature() {
    let sphere = [Singularity::new(embed(&uv_sphere(1.0, 6, 8), |v| {
        Point::<4>::new(v[0], v[1], v[2], 0.0)
    }))
    .unwrap()];
    let keys = ClassKeys::new(&sphere, KeyOptions::default()).unwrap();
    let lp: Vec<Point<4>> = (0..=24)
        .map(|i| {
            let t = f64::from(i % 24) / 24.0 * TAU;
            Point::<4>::new(1.0 + t.cos(), 0.05, -0.03, t.sin())
        })
        .collect();
    let key = keys.path_key(&lp).unwrap()[0];
    let chi = direct(&lp, false, &sphere)[0];
    assert_eq!(key.abs(), 1);
    assert!(
        (key as f64 - chi.value).abs() <= chi.error.max(1e-9),
        "key {key} vs {chi:?}"
    );
    // Open half of it: potential + crossings against the direct integral.
    let half = &lp[..13];
    let by_keys = keys.path_chi(half).unwrap()[0];
    let by_integral = direct(half, false, &sphere)[0];
    assert!(
        (by_keys.value - by_integral.value).abs() <= by_keys.error + by_integral.error + 1e-9,
        "{by_keys:?} vs {by_integral:?}"
    );
}

#[test]
fn an_edge_through_the_singularity_is_an_error() {
    let s = [Singularity::closed_polyline(&ring(16, 1.0, [0.0; 3])).unwrap()];
    let keys = ClassKeys::new(&s, KeyOptions::default()).unwrap();
    // Through the vertex (1, 0, 0) of the ring.
    let e = keys.crossings(
        &Point::<3>::new(1.0, 0.0, -1.0),
        &Point::<3>::new(1.0, 0.0, 1.0),
    );
    assert!(
        matches!(e, Err(ChiError::TouchesSingularity { component: 0, .. })),
        "{e:?}"
    );
    // Through the middle of an edge of the ring.
    let m = (ring(16, 1.0, [0.0; 3])[0] + ring(16, 1.0, [0.0; 3])[1]) / 2.0;
    let e = keys.path_key(&[
        Point::<3>::new(0.0, 0.0, 3.0),
        m + Point::<3>::new(0.0, 0.0, 1.0),
        m - Point::<3>::new(0.0, 0.0, 1.0),
    ]);
    assert!(
        matches!(
            e,
            Err(ChiError::TouchesSingularity {
                chain_simplex: 1,
                ..
            })
        ),
        "{e:?}"
    );
}

mod shared_faces {
    //! An apex placed on purpose so that lattice points and edges lie exactly on the faces
    //! shared by neighbouring cone simplices (and on the apex itself): the cases the symbolic
    //! perturbation exists for. Every closed lattice walk's key must equal its χ.
    use super::*;
    use proptest::prelude::*;

    fn square() -> Singularity<3> {
        let sq = [[2.5, 2.5], [5.5, 2.5], [5.5, 5.5], [2.5, 5.5]]
            .map(|[x, y]| Point::<3>::new(x, y, 2.5));
        Singularity::closed_polyline(&sq).unwrap()
    }

    /// A closed lattice walk: random 26-neighbour steps from `start`, then straight back.
    fn walk(start: [i32; 3], steps: &[(i32, i32, i32)]) -> Vec<Point<3>> {
        let mut p = start;
        let mut pts = vec![p];
        for &(dx, dy, dz) in steps {
            p = [
                (p[0] + dx).clamp(0, 8),
                (p[1] + dy).clamp(0, 8),
                (p[2] + dz).clamp(0, 8),
            ];
            pts.push(p);
        }
        while p != start {
            p = [
                p[0] + (start[0] - p[0]).signum(),
                p[1] + (start[1] - p[1]).signum(),
                p[2] + (start[2] - p[2]).signum(),
            ];
            pts.push(p);
        }
        pts.into_iter()
            .map(|[x, y, z]| {
                Point::<3>::new(f64::from(x) + 0.5, f64::from(y) + 0.5, f64::from(z) + 0.5)
            })
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        #[test]
        fn lattice_walks_through_shared_faces_and_the_apex(
            start in (0..9i32, 0..9i32, 0..9i32),
            steps in proptest::collection::vec((-1..=1i32, -1..=1i32, -1..=1i32), 1..24),
            apex_kind in 0..3u8,
        ) {
            let s = [square()];
            // (4, 4, 4): the face from the apex to corner (2.5, 2.5, 2.5) holds the cell centre
            // (3.5, 3.5, 3.5). (4.5, 4.5, 4.5): the apex is itself a cell centre. (4, 4, 2.5):
            // a flat cone, the square's own disk, on which a whole layer of cell centres lies.
            let apex = match apex_kind {
                0 => Point::<3>::new(4.0, 4.0, 4.0),
                1 => Point::<3>::new(4.5, 4.5, 4.5),
                _ => Point::<3>::new(4.0, 4.0, 2.5),
            };
            let keys = ClassKeys::with_apexes(&s, &[apex], KeyOptions::default()).unwrap();
            let w = walk([start.0, start.1, start.2], &steps);
            // Steps clamped at the box can leave the walk where it started: no path to test.
            prop_assume!(w.windows(2).any(|p| p[0] != p[1]));
            match keys.path_key(&w) {
                Ok(key) => {
                    let chi = direct(&w, false, &s)[0];
                    prop_assert!((key[0] as f64 - chi.value).abs() < 1e-9, "key {key:?} χ {chi:?} walk {w:?}");
                }
                Err(ChiError::TouchesSingularity { .. }) => {
                    // The walk meets the square itself; the direct integral must refuse too.
                    prop_assert!(chi(&Chain::polyline(&w, false).unwrap(), &s, &ChiOptions::default()).is_err());
                }
                Err(e) => prop_assert!(false, "{e}"),
            }
        }
    }

    #[test]
    fn walks_that_stop_on_the_spanning_chain() {
        let s = [square()];
        let p = |x: f64, y: f64, z: f64| Point::<3>::new(x, y, z);
        // Down through the square, pausing on its disk (flat apex) and passing the cell centre
        // on the apex-corner face (raised apex), then back up outside.
        let threading = vec![
            p(3.5, 3.5, 4.5),
            p(3.5, 3.5, 3.5),
            p(3.5, 3.5, 2.5),
            p(4.5, 4.5, 2.5),
            p(4.5, 4.5, 0.5),
            p(8.5, 4.5, 0.5),
            p(8.5, 4.5, 4.5),
            p(3.5, 3.5, 4.5),
        ];
        // Onto the disk and back off on the same side: not linked.
        let bouncing = vec![
            p(4.5, 3.5, 4.5),
            p(4.5, 3.5, 2.5),
            p(3.5, 4.5, 2.5),
            p(3.5, 4.5, 4.5),
            p(4.5, 3.5, 4.5),
        ];
        for apex in [
            p(4.0, 4.0, 4.0),
            p(4.5, 4.5, 4.5),
            p(4.0, 4.0, 2.5),
            p(3.5, 3.5, 3.5),
        ] {
            let keys = ClassKeys::with_apexes(&s, &[apex], KeyOptions::default()).unwrap();
            assert_eq!(
                keys.path_key(&threading).unwrap()[0].abs(),
                1,
                "apex {apex:?}"
            );
            assert_eq!(keys.path_key(&bouncing).unwrap()[0], 0, "apex {apex:?}");
            let chi = direct(&threading, false, &s)[0];
            assert!((keys.path_key(&threading).unwrap()[0] as f64 - chi.value).abs() < 1e-9);
        }
    }

    #[test]
    fn a_degenerate_apex_is_refused() {
        // On the line of the bottom edge the cone triangle over that edge collapses.
        let e = ClassKeys::with_apexes(
            &[square()],
            &[Point::<3>::new(7.0, 2.5, 2.5)],
            KeyOptions::default(),
        );
        assert!(matches!(e, Err(ChiError::Unsupported(_))), "{e:?}");
    }
}

/// The same linked pair at the scales of 1e9 and 1e-9: keys still equal χ, and the touch
/// tolerance scales with the geometry (an edge passing at 1e-12 of the ring's size touches).
#[test]
fn keys_are_scale_free() {
    for scale in [1e9, 1e-9] {
        let r: Vec<Point<3>> = ring(48, 1.0, [0.0; 3]).iter().map(|p| p * scale).collect();
        let s = [Singularity::closed_polyline(&r).unwrap()];
        let keys = ClassKeys::new(&s, KeyOptions::default()).unwrap();
        let lp: Vec<Point<3>> = closed(xz_loop(40, 1.0, 1.0))
            .iter()
            .map(|p| p * scale)
            .collect();
        let key = keys.path_key(&lp).unwrap()[0];
        let chi = direct(&lp, false, &s)[0];
        assert_eq!(key.abs(), 1, "scale {scale}");
        assert!(
            (key as f64 - chi.value).abs() < 1e-9,
            "scale {scale}: {chi:?}"
        );
        assert!((keys.touch_tolerance() / (scale * 2.0 * 2f64.sqrt()) - 1e-9).abs() < 1e-12);
        let graze = r[0] + Point::<3>::new(1e-12 * scale, 0.0, 0.0);
        let e = keys.crossings(
            &(graze - Point::<3>::z() * scale),
            &(graze + Point::<3>::z() * scale),
        );
        assert!(
            matches!(e, Err(ChiError::TouchesSingularity { .. })),
            "scale {scale}: {e:?}"
        );
    }
}
