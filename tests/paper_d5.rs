//! The paper's section 4.1 check (D = 5, N = 3), by the general quadrature.
//!
//! S is the 2-torus x1 = x2 = 0, x3 = (R_T + r cos φ') cos θ' − (R_T + r),
//! x4 = (R_T + r cos φ') sin θ', x5 = r sin φ' with r = 0.8, R_T = 1.6, and the candidates are
//! 2-spheres: ω(R_C) of radius R_C in x4 = x5 = 0, and ω'(T_C) of radius √2 in x4 = 0,
//! x5 = T_C. Both are triangulated on (θ, φ) parameter grids as in the paper's figure. The
//! paper reports χ(ω(1.0)) = ±1, χ(ω(2.0)) = 0 and χ(ω'(1.0)) = 0: the balls they bound meet
//! S once (at the origin), twice with opposite signs (origin and x3 = −2r), and not at all.

mod common;

use chi_core::prelude::*;
use common::{embed, paper_torus, uv_sphere};

fn torus() -> Singularity<5> {
    Singularity::new(paper_torus(1.6, 0.8, 6)).unwrap()
}

fn sphere(radius: f64, x5: f64) -> Chain<5> {
    Chain::new(embed(&uv_sphere(radius, 4, 8), |v| {
        Point::<5>::from_column_slice(&[v[0], v[1], v[2], 0.0, x5])
    }))
    .unwrap()
}

/// A total error target of 1e-5 is five orders of magnitude inside what telling integers
/// apart needs, and keeps the 20 736 four-dimensional quadratures of each check quick.
fn chi5(c: &Chain<5>) -> Estimate {
    chi(
        c,
        &[torus()],
        &ChiOptions {
            abs_tol: 1e-5,
            ..ChiOptions::default()
        },
    )
    .unwrap()[0]
}

#[test]
fn paper_section_4_1_unit_sphere_links_once() {
    let v = chi5(&sphere(1.0, 0.0));
    assert!(
        (v.value.abs() - 1.0).abs() <= v.error.max(1e-9),
        "χ(ω(1.0)) = {v:?}"
    );
    assert!(v.error < 1e-5, "{v:?}");
}

#[test]
fn paper_section_4_1_radius_two_gives_zero() {
    let v = chi5(&sphere(2.0, 0.0));
    assert!(v.value.abs() <= v.error.max(1e-9), "χ(ω(2.0)) = {v:?}");
    assert!(v.error < 1e-5, "{v:?}");
}

#[test]
fn paper_section_4_1_lifted_sphere_gives_zero() {
    let v = chi5(&sphere(2f64.sqrt(), 1.0));
    assert!(v.value.abs() <= v.error.max(1e-9), "χ(ω'(1.0)) = {v:?}");
    assert!(v.error < 1e-5, "{v:?}");
}
