//! The independent check of a plan: χ of every returned path integrated afresh against the
//! singularities (chi-core's closed forms or quadrature, not the class keys), compared with
//! the class's reported χ.

use chi_core::prelude::{Point, Singularity};

use crate::InputError;
use crate::output::ClassOut;

/// The slack of [`crate::planner::Planner`]'s χ check beyond the integral's own error estimate: the offset
/// Φ(goal) − Φ(start) carries the potentials' rounding (and in D = 4 their quadrature error).
pub const VERIFY_TOLERANCE: f64 = 1e-6;

/// Checks every class against χ computed afresh from its path, independently of the class
/// keys: the polyline through its cell centres, integrated against `singularities` by
/// chi-core (closed forms in D ≤ 3, quadrature in D = 4), must equal the class's χ (integer
/// key plus Φ(goal) − Φ(start)) within [`VERIFY_TOLERANCE`] plus four times the integral's
/// error bound. A wrong key is off by a whole winding, far beyond that. This is what
/// `query.verify` (`--verify`) runs on every plan; `tests/integration/regression/verify_catches_wrong_keys.rs`
/// shows it failing on a wrong edge delta and on a dropped skeleton.
///
/// # Errors
/// An [`InputError`] at `verify` naming the class and component that disagree, or whose
/// integral did not converge.
pub fn verify_classes<const D: usize>(
    classes: &[ClassOut],
    singularities: &[Singularity<D>],
) -> Result<(), InputError> {
    {
        // The integral, as for any path: a class path that returns to its start is a cycle, and
        // the exact count refuses its zero-length back-and-forth segments (fuzz seed 1797499291).
        let opts = chi_core::prelude::ChiOptions {
            method: chi_core::prelude::Method::Integral,
            ..chi_core::prelude::ChiOptions::default()
        };
        for (i, c) in classes.iter().enumerate() {
            if c.path.len() < 2 {
                // A path that stays put winds around nothing.
                if c.class.iter().any(|&k| k != 0) {
                    return Err(InputError::new(
                        "verify",
                        format!("class {i} stays at the start but has key {:?}", c.class),
                    ));
                }
                continue;
            }
            let pts: Vec<Point<D>> = c
                .path
                .iter()
                .map(|p| Point::<D>::from_column_slice(p))
                .collect();
            let fresh = chi_core::prelude::Chain::polyline(&pts, false)
                .and_then(|chain| chi_core::prelude::chi(&chain, singularities, &opts))
                .map_err(|e| InputError::new("verify", format!("class {i}: {e}")))?;
            for (j, (e, want)) in fresh.iter().zip(&c.chi).enumerate() {
                if !e.converged {
                    return Err(InputError::of_kind(
                        crate::ErrorKind::NotConverged,
                        "verify",
                        format!(
                            "class {i}, component {j}: χ of its path did not converge (its quadrature ran out of regions), so it cannot confirm the key {:?}",
                            c.class
                        ),
                    ));
                }
                let tol = VERIFY_TOLERANCE + 4.0 * e.error;
                if (e.value - want).abs() > tol || e.value.is_nan() {
                    return Err(InputError::new(
                        "verify",
                        format!(
                            "class {i}, component {j}: χ of its path is {} but its key {:?} gives {want} (a bug in chi; please report it)",
                            e.value, c.class
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}
