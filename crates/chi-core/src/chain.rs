//! Candidate chains: the (N − 1)-dimensional objects χ is evaluated on (paths for N = 2).

use crate::error::ChiError;
use crate::simplex::{Point, Simplex};

/// A candidate chain: a set of oriented (N − 1)-simplices in R^D.
///
/// For paths (N = 2) these are the segments of a polyline; for N = 3 oriented triangles of a
/// surface, and so on. A chain need not be closed: χ of an open path is the real-valued
/// h-signature whose differences between paths with the same ends are integers.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain<const D: usize> {
    simplices: Vec<Simplex<D>>,
}

impl<const D: usize> Chain<D> {
    /// A chain from oriented simplices of one dimension, validated like singularity simplices
    /// (finite, non-degenerate), but with no closedness requirement.
    ///
    /// # Errors
    /// [`ChiError::Empty`], [`ChiError::NonFinite`], [`ChiError::MixedDimension`],
    /// [`ChiError::BadSimplex`], [`ChiError::DegenerateSimplex`].
    pub fn new(simplices: Vec<Simplex<D>>) -> Result<Self, ChiError> {
        if simplices.is_empty() {
            return Err(ChiError::Empty { what: "chain" });
        }
        let k = simplices[0].dim();
        for (i, s) in simplices.iter().enumerate() {
            s.validate(i)?;
            if s.dim() != k {
                return Err(ChiError::MixedDimension {
                    simplex: i,
                    expected: k,
                    found: s.dim(),
                });
            }
        }
        if k >= D {
            return Err(ChiError::BadSimplex {
                simplex: 0,
                reason: format!(
                    "a chain in R^{D} has simplex dimension at most {}, not {k}",
                    D - 1
                ),
            });
        }
        Ok(Self { simplices })
    }

    /// The polyline p0 → p1 → … (and back to p0 when `closed`). Consecutive repeated points
    /// are dropped: a robot that waits adds no segment.
    ///
    /// ```
    /// use chi_core::prelude::*;
    /// let c = Chain::polyline(&[Point::<2>::new(0.0, 0.0), Point::<2>::new(1.0, 0.0)], false).unwrap();
    /// assert_eq!(c.simplices().len(), 1);
    /// ```
    ///
    /// # Errors
    /// As [`Chain::new`]; fewer than two distinct points is [`ChiError::Empty`].
    pub fn polyline(points: &[Point<D>], closed: bool) -> Result<Self, ChiError> {
        let mut pts: Vec<Point<D>> = Vec::with_capacity(points.len());
        for p in points {
            if pts.last() != Some(p) {
                pts.push(*p);
            }
        }
        if closed && pts.len() >= 2 && pts.first() == pts.last() {
            pts.pop();
        }
        let mut simplices: Vec<Simplex<D>> = pts
            .windows(2)
            .map(|w| Simplex::new(vec![w[0], w[1]]))
            .collect();
        if closed && pts.len() >= 2 {
            simplices.push(Simplex::new(vec![pts[pts.len() - 1], pts[0]]));
        }
        Self::new(simplices)
    }

    /// The oriented simplices.
    #[must_use]
    pub fn simplices(&self) -> &[Simplex<D>] {
        &self.simplices
    }

    /// Whether the chain is a cycle (its boundary cancels: every (N − 2)-face appears with
    /// opposite orientations equally often, vertices shared by exact coordinates). A closed
    /// polyline is one; a 0-chain (N = 1) never is (points carry no orientation here).
    ///
    /// # Errors
    /// [`ChiError::OpenChain`] naming the first unmatched face.
    pub fn check_closed(&self) -> Result<(), ChiError> {
        if self.simplex_dim() == 0 {
            return Err(ChiError::OpenChain {
                face: "()".into(),
                net: 1,
                simplex: 0,
            });
        }
        match crate::singularity::open_face(&self.simplices) {
            Some((face, net, simplex)) => Err(ChiError::OpenChain { face, net, simplex }),
            None => Ok(()),
        }
    }

    /// True when [`Chain::check_closed`] passes.
    #[must_use]
    pub fn is_closed(&self) -> bool {
        self.check_closed().is_ok()
    }

    /// The chain simplex dimension N − 1.
    #[must_use]
    pub fn simplex_dim(&self) -> usize {
        self.simplices[0].dim()
    }
}
