//! Lowering of query fields: a [`QuerySpec`] checked and turned into the search's [`Query`].

use chi_graph::prelude::{Heuristic, Query, StateStorage};

use crate::InputError;
use crate::scene::{HeuristicSpec, QuerySpec};

/// Class keys and |χ| bounds in a query must have one entry per χ component: a key of the
/// wrong length would match nothing and silently return no classes.
pub(crate) fn check_key_lengths(q: &Query, m: usize) -> Result<(), InputError> {
    let wrong = |path: String, n: usize| {
        InputError::new(
            path,
            format!(
                "has {n} entries; the scene has {m} χ components (one per skeleton, see stats.components)"
            ),
        )
    };
    if let Some(t) = &q.filters.target
        && t.len() != m
    {
        return Err(wrong("query.target".into(), t.len()));
    }
    for (name, list) in [
        ("forbidden", Some(&q.filters.forbidden)),
        ("allowed", q.filters.allowed.as_ref()),
    ] {
        for (i, k) in list.into_iter().flatten().enumerate() {
            if k.len() != m {
                return Err(wrong(format!("query.{name}[{i}]"), k.len()));
            }
        }
    }
    if let Some(b) = &q.filters.max_abs_chi
        && b.len() != m
    {
        return Err(wrong("query.max_abs_chi".into(), b.len()));
    }
    Ok(())
}

/// The search query a scene's `query` block asks for, each field checked.
///
/// # Errors
/// An [`InputError`] at the offending `query.` field.
pub(crate) fn to_query(q: &QuerySpec) -> Result<Query, InputError> {
    let mut out = Query::default();
    if let Some(k) = q.k {
        if k == 0 {
            return Err(InputError::new("query.k", "must be at least 1"));
        }
        out.k = k;
    }
    if let Some(e) = q.epsilon {
        if !(e.is_finite() && e >= 1.0) {
            return Err(InputError::new("query.epsilon", "must be a number ≥ 1"));
        }
        out.epsilon = e;
    }
    if let Some(c) = q.max_cost {
        if !(c.is_finite() && c > 0.0) {
            return Err(InputError::new(
                "query.max_cost",
                format!("must be a positive number, not {c}"),
            ));
        }
        out.limits.max_cost = c;
    }
    if let Some(x) = q.max_expansions {
        out.limits.max_expansions = x;
    }
    if let Some(x) = q.max_states {
        out.limits.max_states = x;
    }
    if let Some(x) = q.max_bytes {
        out.limits.max_bytes = x;
    }
    if let Some(s) = q.state_storage {
        out.storage = match s {
            crate::scene::StateStorageSpec::Auto => StateStorage::Auto,
            crate::scene::StateStorageSpec::Dense => StateStorage::Dense,
            crate::scene::StateStorageSpec::Sparse => StateStorage::Sparse,
        };
    }
    if let Some(t) = q.max_seconds {
        if t.is_nan() || t < 0.0 {
            return Err(InputError::new("query.max_seconds", "must be a number ≥ 0"));
        }
        // Beyond what a `Duration` holds (about 1.8e19 s) is no limit at all.
        out.limits.max_time = std::time::Duration::try_from_secs_f64(t).ok();
    }
    if let Some(h) = q.heuristic {
        out.heuristic = match h {
            HeuristicSpec::Auto => Heuristic::Auto,
            HeuristicSpec::Exact => Heuristic::Exact,
            HeuristicSpec::Lazy => Heuristic::Lazy,
            HeuristicSpec::Octile => Heuristic::Octile,
            HeuristicSpec::Euclidean => Heuristic::Euclidean,
            HeuristicSpec::Zero => Heuristic::Zero,
        };
    }
    out.filters.target.clone_from(&q.target);
    out.filters.forbidden = q.forbidden.clone().unwrap_or_default();
    out.filters.allowed.clone_from(&q.allowed);
    out.filters.max_abs_chi.clone_from(&q.max_abs_chi);
    Ok(out)
}
