//! The paper's section 4.1 check (D = 5, N = 3), by the general quadrature and by the exact
//! intersection number, which must agree.
//!
//! S is the 2-torus x1 = x2 = 0, x3 = (R_T + r cos φ') cos θ' − (R_T + r),
//! x4 = (R_T + r cos φ') sin θ', x5 = r sin φ' with r = 0.8, R_T = 1.6, and the candidates are
//! 2-spheres: ω(R_C) of radius R_C in x4 = x5 = 0, and ω'(T_C) of radius √2 in x4 = 0,
//! x5 = T_C. Both are triangulated on (θ, φ) parameter grids as in the paper's figure. The
//! paper reports χ(ω(1.0)) = ±1, χ(ω(2.0)) = 0 and χ(ω'(1.0)) = 0: the balls they bound meet
//! S once (at the origin), twice with opposite signs (origin and x3 = −2r), and not at all.

use crate::common::{embed, paper_torus, paper_torus_grid, uv_sphere};
use chi_core::prelude::*;

fn torus() -> Singularity<5> {
    Singularity::new(paper_torus(1.6, 0.8, 6)).unwrap()
}

fn sphere_mesh(radius: f64, x5: f64, bands: usize, sectors: usize) -> Chain<5> {
    Chain::new(embed(&uv_sphere(radius, bands, sectors), |v| {
        Point::<5>::from_column_slice(&[v[0], v[1], v[2], 0.0, x5])
    }))
    .unwrap()
}

fn sphere(radius: f64, x5: f64) -> Chain<5> {
    sphere_mesh(radius, x5, 4, 8)
}

/// The exact intersection number, which the default method gives for these closed spheres.
#[expect(
    clippy::float_cmp,
    clippy::cast_possible_truncation,
    reason = "exact values: an integer with error exactly 0"
)]
fn exact5(c: &Chain<5>, s: &Singularity<5>) -> i64 {
    assert_eq!(evaluation(c, Method::Auto), Evaluation::Intersection);
    let v = chi(c, std::slice::from_ref(s), &ChiOptions::default()).unwrap()[0];
    assert_eq!(v.error, 0.0);
    assert_eq!(v.value.fract(), 0.0);
    v.value as i64
}

/// A total error target of 1e-5 is five orders of magnitude inside what telling integers
/// apart needs, and keeps the 20 736 four-dimensional quadratures of each check quick.
fn chi5(c: &Chain<5>) -> Estimate {
    chi(
        c,
        &[torus()],
        &ChiOptions {
            abs_tol: 1e-5,
            method: Method::Integral,
            ..ChiOptions::default()
        },
    )
    .unwrap()[0]
}

/// A quadrature value near an integer, as that integer.
#[expect(clippy::cast_possible_truncation, reason = "|x| ≤ 2 here")]
fn rounded(x: f64) -> i64 {
    x.round() as i64
}

#[test]
fn paper_section_4_1_unit_sphere_links_once() {
    let v = chi5(&sphere(1.0, 0.0));
    println!("χ(ω(1.0)) = {} ± {:.1e} (README)", v.value, v.error);
    assert!(
        (v.value.abs() - 1.0).abs() <= v.error.max(1e-9),
        "χ(ω(1.0)) = {v:?}"
    );
    assert!(v.error < 1e-5, "{v:?}");
    assert_eq!(exact5(&sphere(1.0, 0.0), &torus()), rounded(v.value));
}

#[test]
fn paper_section_4_1_radius_two_gives_zero() {
    let v = chi5(&sphere(2.0, 0.0));
    println!("χ(ω(2.0)) = {} ± {:.1e} (README)", v.value, v.error);
    assert!(v.value.abs() <= v.error.max(1e-9), "χ(ω(2.0)) = {v:?}");
    assert!(v.error < 1e-5, "{v:?}");
    assert_eq!(exact5(&sphere(2.0, 0.0), &torus()), 0);
}

#[test]
fn paper_section_4_1_lifted_sphere_gives_zero() {
    let v = chi5(&sphere(2f64.sqrt(), 1.0));
    println!("χ(ω'(1.0)) = {} ± {:.1e} (README)", v.value, v.error);
    assert!(v.value.abs() <= v.error.max(1e-9), "χ(ω'(1.0)) = {v:?}");
    assert!(v.error < 1e-5, "{v:?}");
    assert_eq!(exact5(&sphere(2f64.sqrt(), 1.0), &torus()), 0);
}

/// At the mesh of the issue that asked for exact χ (1 920 torus triangles on a 40 × 24
/// grid, 528 sphere triangles on 12 bands × 24 sectors), and finer, the intersection numbers
/// are the paper's: the balls the spheres bound meet S once, twice with opposite signs, and
/// not at all, so |χ| = 1, 0, 0; and the sign is the coarse mesh's quadrature sign (the sign
/// follows the orientation of the triangulations, which the meshes share).
#[test]
fn paper_section_4_1_exact_on_fine_meshes() {
    let quad_sign = rounded(chi5(&sphere(1.0, 0.0)).value);
    for (nt, np, bands, sectors) in [(40, 24, 12, 24), (64, 48, 24, 48)] {
        let s = Singularity::new(paper_torus_grid(1.6, 0.8, nt, np)).unwrap();
        assert_eq!(s.simplices().len(), 2 * nt * np);
        let got = [
            exact5(&sphere_mesh(1.0, 0.0, bands, sectors), &s),
            exact5(&sphere_mesh(2.0, 0.0, bands, sectors), &s),
            exact5(&sphere_mesh(2f64.sqrt(), 1.0, bands, sectors), &s),
        ];
        assert_eq!(
            got,
            [quad_sign, 0, 0],
            "mesh {nt} × {np}, spheres {bands} × {sectors}"
        );
    }
}
