//! The planner's cache of Φ (one value per singularity component) at the vertices its
//! queries started or ended at, bounded in bytes.
//!
//! A query's χ needs Φ(goal) − Φ(start); evaluating Φ at a vertex is a quadrature per
//! component (milliseconds on a map with thousands of holes), and a robot replanning to
//! one goal, or a benchmark running many problems on one map, asks for the same vertices
//! again. One entry takes 8 bytes a component (133 kB on a 512² random map's 16 694
//! holes), so the cache keeps the most recently used entries within [`BUDGET`] bytes
//! instead of every vertex ever asked for.

use std::collections::HashMap;

/// The most bytes the cache keeps between queries (at least the last query's two entries
/// are kept whatever their size).
pub(crate) const BUDGET: usize = 16 << 20;

/// Φ per component at recently queried vertices, least recently used evicted first.
#[derive(Debug, Default)]
pub(crate) struct Potentials {
    /// Per vertex: Φ per component and when it was last used.
    entries: HashMap<usize, (Vec<f64>, u64)>,
    /// The use counter.
    clock: u64,
    /// Bytes held by the entries.
    bytes: usize,
}

/// Bytes an entry of `phi` takes.
fn entry_bytes(phi: &[f64]) -> usize {
    phi.len() * 8 + 32
}

impl Potentials {
    /// Φ at vertex `v`, if cached.
    pub(crate) fn get(&self, v: usize) -> Option<&Vec<f64>> {
        self.entries.get(&v).map(|(p, _)| p)
    }

    /// Marks `v` as just used (a no-op if it is not cached).
    pub(crate) fn touch(&mut self, v: usize) {
        self.clock += 1;
        if let Some((_, used)) = self.entries.get_mut(&v) {
            *used = self.clock;
        }
    }

    /// Caches Φ at `v` as just used, then evicts the least recently used entries other
    /// than the two newest until the cache is within [`BUDGET`].
    pub(crate) fn insert(&mut self, v: usize, phi: Vec<f64>) {
        self.clock += 1;
        self.bytes += entry_bytes(&phi);
        if let Some((old, _)) = self.entries.insert(v, (phi, self.clock)) {
            self.bytes -= entry_bytes(&old);
        }
        while self.bytes > BUDGET && self.entries.len() > 2 {
            let oldest = self.entries.iter().min_by_key(|(_, (_, used))| *used);
            let Some((&old, _)) = oldest else { break };
            if let Some((phi, _)) = self.entries.remove(&old) {
                self.bytes -= entry_bytes(&phi);
            }
        }
    }

    /// Bytes held by the cached values.
    pub(crate) fn bytes(&self) -> usize {
        self.bytes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stays_within_its_budget_and_keeps_the_most_recently_used() {
        // 1 000 components: 8 kB an entry, so the budget holds about 2 000 of them.
        let m = 1_000;
        let per = m * 8 + 32;
        let mut c = Potentials::default();
        #[expect(clippy::cast_precision_loss, reason = "small test values")]
        for v in 0..10_000 {
            c.insert(v, vec![v as f64; m]);
            if v % 7 == 0 {
                // A goal asked for again and again stays.
                c.touch(0);
            }
        }
        assert!(c.bytes() <= BUDGET, "{} > {BUDGET}", c.bytes());
        assert!(c.bytes() + per > BUDGET, "evicted more than needed");
        assert!(
            c.get(0).is_some(),
            "the goal used every seventh query was evicted"
        );
        assert!(c.get(9_999).is_some() && c.get(9_998).is_some());
        assert!(c.get(1).is_none(), "an entry never used again was kept");
        assert_eq!(
            c.get(9_999).map(|p| p[0].to_bits()),
            Some(9_999f64.to_bits())
        );
    }

    #[test]
    fn keeps_the_last_two_entries_even_when_they_exceed_the_budget() {
        let big = BUDGET / 8;
        let mut c = Potentials::default();
        for v in 0..3 {
            c.insert(v, vec![0.0; big]);
        }
        assert!(c.get(0).is_none());
        assert!(c.get(1).is_some() && c.get(2).is_some());
    }
}
