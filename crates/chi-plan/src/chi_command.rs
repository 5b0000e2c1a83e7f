//! `chi-plan chi`: χ of chains against singularities, JSON in and JSON out.
//!
//! ```json
//! { "singularities": [ {"polyline": [[x,y,z], ...], "closed": true},
//!                      {"points": [[x,y]], "sign": 1},
//!                      {"simplices": [[[..],[..],[..]], ...]} ],
//!   "chains":        [ {"polyline": [[..], ...], "closed": false},
//!                      {"simplices": [[[..],[..],[..]], ...]} ] }
//! ```
//! Each singularity entry is one component; each chain one row of the output
//! `{"chi": [[χ_1, …, χ_m], …], "error": [[…], …], "method": ["intersection", …]}` (values
//! and error estimates, rows per chain in input order, one column per component; how each
//! chain was evaluated: `intersection` — a closed chain's exact integer, error 0 —,
//! `closed-form` or `quadrature`).

use chi_core::prelude::*;
use serde::{Deserialize, Serialize};

use crate::InputError;

/// Largest ambient dimension the command (and the C ABI's `chi_chi`) accepts: chi-core's
/// quadrature tables stop there.
pub const MAX_D: usize = chi_core::details::MAX_DIM;

// `run` has one arm per dimension up to MAX_D.
const _: () = assert!(MAX_D == 6, "give `run` an arm for each D up to MAX_D");

/// One singularity component as written in the input.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SingularityEntry {
    /// Vertices of a polyline (must be closed).
    pub polyline: Option<Vec<Vec<f64>>>,
    /// Whether the polyline is closed (default false, which is an error for singularities).
    pub closed: Option<bool>,
    /// One point (D − N = 0).
    pub points: Option<Vec<Vec<f64>>>,
    /// Sign of a point singularity, ±1 (default +1).
    pub sign: Option<f64>,
    /// Oriented simplices, each a list of vertices.
    pub simplices: Option<Vec<Vec<Vec<f64>>>>,
}

/// One candidate chain as written in the input.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChainEntry {
    /// Vertices of a path.
    pub polyline: Option<Vec<Vec<f64>>>,
    /// Whether the path returns to its first point (default false).
    pub closed: Option<bool>,
    /// Oriented (N − 1)-simplices.
    pub simplices: Option<Vec<Vec<Vec<f64>>>>,
}

/// The whole input.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChiInput {
    /// The components S_1 … S_m.
    pub singularities: Vec<SingularityEntry>,
    /// The chains to evaluate.
    pub chains: Vec<ChainEntry>,
}

/// The output: one row per chain.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ChiOutput {
    /// χ values, `chi[chain][component]`.
    pub chi: Vec<Vec<f64>>,
    /// Error estimates of the same shape (rounding-level for the closed forms, 0 for the
    /// intersection numbers).
    pub error: Vec<Vec<f64>>,
    /// How each chain was evaluated ([`Evaluation::as_str`]).
    pub method: Vec<&'static str>,
}

/// Parses the input text, reporting the JSON path of a type error or unknown field.
///
/// # Errors
/// An [`InputError`] whose path names the offending field.
pub fn parse(text: &str) -> Result<ChiInput, InputError> {
    crate::parse_json(text)
}

/// The ambient dimension D: the length of the first coordinate anywhere in the input.
fn dimension(input: &ChiInput) -> Option<usize> {
    let first_sing = input.singularities.iter().find_map(|s| {
        s.polyline
            .as_ref()
            .and_then(|p| p.first())
            .or_else(|| s.points.as_ref().and_then(|p| p.first()))
            .or_else(|| {
                s.simplices
                    .as_ref()
                    .and_then(|s| s.first())
                    .and_then(|s| s.first())
            })
    });
    let first_chain = || {
        input.chains.iter().find_map(|c| {
            c.polyline.as_ref().and_then(|p| p.first()).or_else(|| {
                c.simplices
                    .as_ref()
                    .and_then(|s| s.first())
                    .and_then(|s| s.first())
            })
        })
    };
    first_sing.or_else(first_chain).map(Vec::len)
}

fn point<const D: usize>(v: &[f64], path: &str) -> Result<Point<D>, InputError> {
    crate::point::<D>(v, path, "the first point")
}

fn points<const D: usize>(vs: &[Vec<f64>], path: &str) -> Result<Vec<Point<D>>, InputError> {
    vs.iter()
        .enumerate()
        .map(|(i, v)| point::<D>(v, &format!("{path}[{i}]")))
        .collect()
}

fn simplices<const D: usize>(
    ss: &[Vec<Vec<f64>>],
    path: &str,
) -> Result<Vec<Simplex<D>>, InputError> {
    ss.iter()
        .enumerate()
        .map(|(i, s)| Ok(Simplex::new(points::<D>(s, &format!("{path}[{i}]"))?)))
        .collect()
}

fn exactly_one(path: &str, kinds: &[(&str, bool)]) -> Result<(), InputError> {
    let given: Vec<&str> = kinds.iter().filter(|(_, g)| *g).map(|(k, _)| *k).collect();
    if given.len() == 1 {
        return Ok(());
    }
    let names: Vec<&str> = kinds.iter().map(|(k, _)| *k).collect();
    Err(InputError::new(
        path,
        format!(
            "give exactly one of {}, found {}",
            names.join(", "),
            if given.is_empty() {
                "none".into()
            } else {
                given.join(" and ")
            }
        ),
    ))
}

fn singularity<const D: usize>(
    e: &SingularityEntry,
    path: &str,
) -> Result<Singularity<D>, InputError> {
    exactly_one(
        path,
        &[
            ("polyline", e.polyline.is_some()),
            ("points", e.points.is_some()),
            ("simplices", e.simplices.is_some()),
        ],
    )?;
    let wrap = |r: Result<Singularity<D>, ChiError>| r.map_err(|err| InputError::new(path, err));
    if let Some(p) = &e.polyline {
        let pts = points::<D>(p, &format!("{path}.polyline"))?;
        return wrap(Singularity::polyline(&pts, e.closed.unwrap_or(false)));
    }
    if let Some(p) = &e.points {
        let pts = points::<D>(p, &format!("{path}.points"))?;
        if pts.len() != 1 {
            return Err(InputError::new(
                format!("{path}.points"),
                format!(
                    "a component is one connected cycle: give one point per entry, found {}",
                    pts.len()
                ),
            ));
        }
        return wrap(Singularity::point(pts[0], e.sign.unwrap_or(1.0)));
    }
    let s = simplices::<D>(
        e.simplices.as_deref().unwrap_or_default(),
        &format!("{path}.simplices"),
    )?;
    wrap(Singularity::new(s))
}

fn chain<const D: usize>(e: &ChainEntry, path: &str) -> Result<Chain<D>, InputError> {
    exactly_one(
        path,
        &[
            ("polyline", e.polyline.is_some()),
            ("simplices", e.simplices.is_some()),
        ],
    )?;
    let wrap = |r: Result<Chain<D>, ChiError>| r.map_err(|err| InputError::new(path, err));
    if let Some(p) = &e.polyline {
        let pts = points::<D>(p, &format!("{path}.polyline"))?;
        return wrap(Chain::polyline(&pts, e.closed.unwrap_or(false)));
    }
    let s = simplices::<D>(
        e.simplices.as_deref().unwrap_or_default(),
        &format!("{path}.simplices"),
    )?;
    wrap(Chain::new(s))
}

fn run_d<const D: usize>(input: &ChiInput, opts: &ChiOptions) -> Result<ChiOutput, InputError> {
    let sings: Vec<Singularity<D>> = input
        .singularities
        .iter()
        .enumerate()
        .map(|(i, e)| singularity::<D>(e, &format!("singularities[{i}]")))
        .collect::<Result<_, _>>()?;
    let mut out = ChiOutput {
        chi: Vec::new(),
        error: Vec::new(),
        method: Vec::new(),
    };
    for (i, e) in input.chains.iter().enumerate() {
        let path = format!("chains[{i}]");
        let c = chain::<D>(e, &path)?;
        let row = chi(&c, &sings, opts).map_err(|err| InputError::new(&path, err))?;
        if let Some((j, x)) = row.iter().enumerate().find(|(_, x)| !x.converged) {
            return Err(InputError::of_kind(
                crate::ErrorKind::NotConverged,
                &path,
                format!(
                    "χ against singularity {j} did not converge: a simplex integral ran out of its {} regions (the value {} ± {:.1e} is not to be trusted); raise --max-regions, loosen --tolerance, or keep the chain further from the singularity",
                    opts.max_regions, x.value, x.error
                ),
            ));
        }
        out.method.push(evaluation(&c, opts.method).as_str());
        out.chi.push(row.iter().map(|x| x.value).collect());
        out.error.push(row.iter().map(|x| x.error).collect());
    }
    Ok(out)
}

/// Evaluates a parsed input.
///
/// # Errors
/// An [`InputError`] naming the entry (`singularities[i]`, `chains[j]`, with the coordinate
/// path for wrong lengths) and what is wrong with it.
pub fn run(input: &ChiInput, opts: &ChiOptions) -> Result<ChiOutput, InputError> {
    if input.singularities.is_empty() {
        return Err(InputError::new(
            "singularities",
            "give at least one singularity component",
        ));
    }
    let d = dimension(input).ok_or_else(|| InputError::new("", "no coordinates found"))?;
    match d {
        2 => run_d::<2>(input, opts),
        3 => run_d::<3>(input, opts),
        4 => run_d::<4>(input, opts),
        5 => run_d::<5>(input, opts),
        6 => run_d::<6>(input, opts),
        _ => Err(InputError::new(
            "",
            format!("points have {d} coordinates; D must be 2 … {MAX_D}"),
        )),
    }
}
