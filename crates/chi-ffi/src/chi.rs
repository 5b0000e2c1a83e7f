//! χ of given polylines from C: [`chi_chi`], through the `chi-plan chi` evaluator.

use chi_core::prelude::ChiOptions;

use super::{ChiError, ChiStatus, elements, error, guard, input, slice};
use crate::result::write;

/// χ of polylines against closed polyline singularities in R^`dim` (dim = 2: singularities
/// are single points; 3 … 6: closed polylines, the last point joining the first), evaluated
/// as `chi-plan chi` evaluates the same input (its messages name `singularities[i]` and
/// `chains[j]`).
///
/// `sing_points` holds all singularity points back to back (dim doubles each), `sing_counts`
/// the number of points of each of the `n_sing` singularities; likewise `chain_points` /
/// `chain_counts` / `n_chains` for the (open) polylines. `out` receives n_chains × n_sing
/// values, row-major (one row per chain). A polyline that ends at its first point is a cycle
/// and gets its exact intersection number (an integer); otherwise the closed forms are used in
/// D = 2 and 3, and the quadrature with the default tolerance above.
///
/// # Safety
/// Every pointer NULL or pointing to as many elements as the counts say; `err` NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn chi_chi(
    dim: usize,
    sing_points: *const f64,
    sing_counts: *const usize,
    n_sing: usize,
    chain_points: *const f64,
    chain_counts: *const usize,
    n_chains: usize,
    out: *mut f64,
    err: *mut *mut ChiError,
) -> ChiStatus {
    guard(err, || {
        // SAFETY: as documented.
        let sc = unsafe { slice(sing_counts, n_sing, "sing_counts") }?;
        // SAFETY: as documented.
        let cc = unsafe { slice(chain_counts, n_chains, "chain_counts") }?;
        let total = |c: &[usize]| {
            c.iter()
                .try_fold(0usize, |a, &b| a.checked_add(b.checked_mul(dim)?))
        };
        let (ns, nc) = (
            total(sc).ok_or_else(|| error(ChiStatus::OutOfRange, "sing_counts overflow"))?,
            total(cc).ok_or_else(|| error(ChiStatus::OutOfRange, "chain_counts overflow"))?,
        );
        // SAFETY: as documented.
        let sp = unsafe { slice(sing_points, ns, "sing_points") }?;
        // SAFETY: as documented.
        let cp = unsafe { slice(chain_points, nc, "chain_points") }?;
        let values = chi_of_flat(dim, sp, sc, cp, cc)?;
        // SAFETY: out has n_chains × n_sing doubles by contract.
        unsafe { write(&values, out, elements(n_chains, n_sing, "out")?, "out") }
    })
}

/// [`chi_chi`]'s arrays as a `chi-plan chi` input, evaluated there (one dimension dispatch
/// for the command line and the C ABI).
fn chi_of_flat(
    dim: usize,
    sp: &[f64],
    sc: &[usize],
    cp: &[f64],
    cc: &[usize],
) -> Result<Vec<f64>, ChiError> {
    use chi_plan::chi_command::{ChainEntry, ChiInput, MAX_D, SingularityEntry};
    if !(2..=MAX_D).contains(&dim) {
        return Err(error(
            ChiStatus::InvalidInput,
            &format!("dim: must be 2 … {MAX_D}"),
        ));
    }
    // Each item's points, from the flat array and the per-item counts.
    let split = |flat: &[f64], counts: &[usize]| -> Vec<Vec<Vec<f64>>> {
        let mut at = 0;
        counts
            .iter()
            .map(|&n| {
                let item = flat[at * dim..(at + n) * dim]
                    .chunks(dim)
                    .map(<[f64]>::to_vec)
                    .collect();
                at += n;
                item
            })
            .collect()
    };
    let singularities = split(sp, sc)
        .into_iter()
        .enumerate()
        .map(|(i, pts)| {
            let none = SingularityEntry {
                polyline: None,
                closed: None,
                points: None,
                sign: None,
                simplices: None,
            };
            if dim > 2 {
                return Ok(SingularityEntry {
                    polyline: Some(pts),
                    closed: Some(true),
                    ..none
                });
            }
            if pts.len() != 1 {
                return Err(error(
                    ChiStatus::InvalidInput,
                    &format!("singularities[{i}]: in 2-D a singularity is one point"),
                ));
            }
            Ok(SingularityEntry {
                points: Some(pts),
                ..none
            })
        })
        .collect::<Result<_, _>>()?;
    let chains = split(cp, cc)
        .into_iter()
        .map(|pts| ChainEntry {
            polyline: Some(pts),
            closed: None,
            simplices: None,
        })
        .collect();
    let input_chi = ChiInput {
        singularities,
        chains,
    };
    let out =
        chi_plan::chi_command::run(&input_chi, &ChiOptions::default()).map_err(|e| input(&e))?;
    Ok(out.chi.concat())
}
