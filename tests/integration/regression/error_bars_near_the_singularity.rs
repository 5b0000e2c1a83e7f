//! Regression: error bars that lied near S.
//!
//! * Quadrature (D = 4, the paper's method, then the default in D = 4): an octahedron (a 2-sphere in the hyperplane x₄ = 0) linked once by a
//!   loop passing 1e-7 from one of its faces gave χ = 0.464 ± 0.072, and at 1e-5
//!   0.616 ± 0.28, where the truth is the linking number 1: the region budget ran out while
//!   regions next to the singularity still awaited the splits that make their estimates
//!   meaningful, and their estimates were summed anyway. Such regions are now split past the
//!   budget (up to 16 times it), and a result that still has one is flagged `converged =
//!   false`, which `chi-plan chi`, `verify`, C and Python report as an error.
//! * Closed forms (D = 3): the error claimed was 8ε·2π per simplex pair whatever the
//!   distance to S; 1e-8 from a ring vertex the true error was 40 000 times that. The bound
//!   is now 64ε·(1 + scale/d) per pair, d the pair's distance.
//!
//! The truth in both is an integer: χ of a closed chain is a linking number. Closed chains now
//! get it exactly by default (the intersection number); these tests ask for the integrals
//! (`Method::Integral`), whose error bars are what they check.

use chi_core::prelude::{Chain, ChiOptions, Method, Point, Simplex, Singularity, chi};

fn integral() -> ChiOptions {
    ChiOptions {
        method: Method::Integral,
        ..ChiOptions::default()
    }
}

/// The octahedron with vertices ±e₁, ±e₂, ±e₃ of R⁴, outward oriented.
fn octahedron() -> Singularity<4> {
    let mut tris = Vec::new();
    for sx in [1.0, -1.0] {
        for sy in [1.0, -1.0] {
            for sz in [1.0, -1.0] {
                let a = Point::<4>::new(sx, 0.0, 0.0, 0.0);
                let b = Point::<4>::new(0.0, sy, 0.0, 0.0);
                let c = Point::<4>::new(0.0, 0.0, sz, 0.0);
                // (b − a) × (c − a) · (sx, sy, sz) = sx·sy·sz: positive keeps a, b, c.
                tris.push(Simplex::new(if sx * sy * sz > 0.0 {
                    vec![a, b, c]
                } else {
                    vec![a, c, b]
                }));
            }
        }
    }
    Singularity::new(tris).unwrap()
}

/// A 16-gon in the plane spanned by n = (1, 1, 1)/√3 and e₄, crossing x₄ = 0 at the origin
/// (inside the octahedron) and at the point `gap` outside the face x + y + z = 1.
fn threading_loop(gap: f64) -> Chain<4> {
    let n = 1.0 / 3f64.sqrt();
    let far = n + gap; // distance of the outer crossing from the origin along n
    let (c, r) = (far / 2.0, far / 2.0);
    let pts: Vec<Point<4>> = (0..16)
        .map(|k| {
            let t = std::f64::consts::TAU * f64::from(k) / 16.0;
            let s = c + r * t.cos();
            Point::<4>::new(s * n, s * n, s * n, r * t.sin())
        })
        .collect();
    Chain::polyline(&pts, true).unwrap()
}

#[test]
fn a_loop_grazing_a_sphere_in_r4_gets_an_error_bar_that_holds() {
    let s = octahedron();
    // Schläfli's form (what `Integral` uses in D = 4) and the paper's quadrature.
    for method in [Method::Integral, Method::Quadrature] {
        let opts = ChiOptions {
            method,
            ..ChiOptions::default()
        };
        for gap in [1e-3, 1e-5, 1e-7] {
            let x = chi(&threading_loop(gap), std::slice::from_ref(&s), &opts).unwrap()[0];
            assert!(x.converged, "{method:?}, gap {gap}: {x:?}");
            assert!(
                (x.value.abs() - 1.0).abs() <= x.error,
                "{method:?}, gap {gap}: {x:?}"
            );
            // The default method counts the same loop exactly, and agrees.
            let exact = chi(
                &threading_loop(gap),
                std::slice::from_ref(&s),
                &ChiOptions::default(),
            )
            .unwrap()[0];
            assert!(
                exact.error == 0.0 && (exact.value - x.value.round()).abs() < 1e-12,
                "gap {gap}: {exact:?}"
            );
        }
    }
}

#[test]
fn a_budget_too_small_is_reported_not_hidden() {
    let s = octahedron();
    let run = |method| {
        let opts = ChiOptions {
            max_regions: 4,
            method,
            ..ChiOptions::default()
        };
        chi(&threading_loop(1e-7), std::slice::from_ref(&s), &opts).unwrap()[0]
    };
    // Either not converged, or converged with an error bar that holds.
    for method in [Method::Integral, Method::Quadrature] {
        let x = run(method);
        assert!(
            !x.converged || (x.value.abs() - 1.0).abs() <= x.error,
            "{method:?}: {x:?}"
        );
    }
    // The paper's quadrature cannot resolve a face 1e-7 away in 4 regions (its forced
    // splits exceed 16 times that). Schläfli's form can: its singularities near the face
    // are split on an interval, within the same allowance.
    let x = run(Method::Quadrature);
    assert!(
        !x.converged,
        "4 regions cannot resolve a face 1e-7 away: {x:?}"
    );
}

#[test]
fn the_closed_form_error_holds_next_to_a_ring_vertex() {
    // A unit ring (a 64-gon) at coordinates around 10, and a loop threading it that passes
    // `gap` from one of its vertices.
    let ring: Vec<Point<3>> = (0..64)
        .map(|k| {
            let t = std::f64::consts::TAU * f64::from(k) / 64.0;
            Point::<3>::new(10.0 + t.cos(), 10.0 + t.sin(), 10.0)
        })
        .collect();
    let s = Singularity::closed_polyline(&ring).unwrap();
    for gap in [1e-2, 1e-4, 1e-6, 1e-8] {
        // Through the vertex (11, 10, 10) offset by `gap` outwards, then around through the
        // ring's centre.
        let near = Point::<3>::new(11.0 + gap, 10.0, 10.0);
        let pts = [
            near + Point::<3>::new(0.0, 0.0, -0.5),
            near + Point::<3>::new(0.0, 0.0, 0.5),
            Point::<3>::new(10.0, 10.0, 10.5),
            Point::<3>::new(10.0, 10.0, 9.5),
        ];
        let x = chi(
            &Chain::polyline(&pts, true).unwrap(),
            std::slice::from_ref(&s),
            &integral(),
        )
        .unwrap()[0];
        let truth = x.value.round();
        assert!((truth.abs() - 1.0).abs() < 0.5, "gap {gap}: {x:?}");
        assert!(
            (x.value - truth).abs() <= x.error,
            "gap {gap}: χ {} is {:e} from {truth}, error bar {:e}",
            x.value,
            (x.value - truth).abs(),
            x.error
        );
    }
}
