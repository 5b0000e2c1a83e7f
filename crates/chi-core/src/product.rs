//! The staircase triangulation of a product of simplices Δ^q × Δ^p.
//!
//! The integral of ψ_σ over a chain simplex e is the normalised solid angle of the polytope
//! P = {x − x' : x ∈ e, x' ∈ σ}, oriented as the image of σ × e (singularity first, as in the
//! paper's η̄). P is a product of simplices, triangulated here into C(p + q, p) simplices, one
//! per monotone lattice path from (0, 0) to (q, p): a σ-step advances the singularity vertex,
//! an e-step the chain vertex. A simplex's sign is the sign of the shuffle of σ- and e-steps
//! relative to "all σ-steps first", i.e. (−1)^(number of e-steps taken before a σ-step).

/// One simplex of the staircase triangulation: its vertices as (singularity vertex index,
/// chain vertex index) pairs, and its orientation sign relative to σ × e.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Staircase {
    /// The path's lattice points, p + q + 1 of them.
    pub vertices: Vec<(usize, usize)>,
    /// +1 or −1.
    pub sign: i8,
}

/// All simplices of the staircase triangulation of Δ^q × Δ^p.
///
/// ```
/// // A square (segment × segment) splits into two triangles of opposite shuffle sign.
/// let t = chi_core::details::staircase(1, 1);
/// assert_eq!(t.len(), 2);
/// assert_eq!(t.iter().map(|s| i32::from(s.sign)).sum::<i32>(), 0);
/// ```
#[must_use]
pub fn staircase(q: usize, p: usize) -> Vec<Staircase> {
    let mut out = Vec::new();
    let mut path = vec![(0, 0)];
    walk(q, p, &mut path, 0, 0, &mut out);
    out
}

fn walk(
    q: usize,
    p: usize,
    path: &mut Vec<(usize, usize)>,
    e_steps: usize,
    inversions: usize,
    out: &mut Vec<Staircase>,
) {
    let &(i, j) = path.last().unwrap_or(&(0, 0));
    if i == q && j == p {
        out.push(Staircase {
            vertices: path.clone(),
            sign: if inversions.is_multiple_of(2) { 1 } else { -1 },
        });
        return;
    }
    if i < q {
        // A σ-step after `e_steps` e-steps makes that many inversions.
        path.push((i + 1, j));
        walk(q, p, path, e_steps, inversions + e_steps, out);
        path.pop();
    }
    if j < p {
        path.push((i, j + 1));
        walk(q, p, path, e_steps + 1, inversions, out);
        path.pop();
    }
}
