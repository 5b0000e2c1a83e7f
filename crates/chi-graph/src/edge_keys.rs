//! Crossing deltas of the base graph's edges, memoised: the integer class-key change of each
//! edge, from chi-core's exact crossing counts.
//!
//! Deltas are computed lazily, on first use, and kept: a search touches a fraction of the
//! edges (9,276 expansions read 43 k of the 16³ linked-tori scene's 86,256 edges for k = 10),
//! so an eager table spends much of its time on edges no search reads. Measured in one run
//! of `cargo bench` (2 cores): the first query takes 7.34 ms against 1.29 ms warm (the
//! difference is the lazy memo plus the exact heuristic's Dijkstra, 1.4 ms), and filling the
//! whole table in parallel takes 4.06 ms — about the same, so lazy stays the default. The
//! reverse edge gets the negated delta at the same time. [`EdgeKeys::precompute`] fills the
//! table in parallel (rayon) for callers that want no first-query cost.

use chi_core::prelude::{ChiError, ClassKeys, Crossing};
use rayon::prelude::*;

use crate::graph::BaseGraph;

/// What one edge does to a class key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Delta<'a> {
    /// No crossing (most edges).
    Zero,
    /// The edge meets a singularity: χ is undefined along it, so the search skips it.
    Blocked,
    /// Non-zero crossing counts, one entry per crossed component.
    Crossings(&'a [Crossing], u32),
}

const UNKNOWN: u32 = 0;
const ZERO: u32 = 1;
const BLOCKED: u32 = 2;
const FIRST: u32 = 3;

/// The memo table: one `u32` per edge (unknown, zero, blocked, or an index into a pool of
/// sparse deltas) — a flat array for graphs of up to [`DENSE_EDGES`] edges, else a hash table
/// holding only the edges a search has touched (an implicit 62-million-cell lattice has
/// 1.6 billion edge slots).
#[derive(Debug, Clone, Default)]
pub struct EdgeKeys {
    slot: Slots,
    /// Distinct non-zero deltas; edges with equal deltas share an entry, so a search can
    /// cache "key + delta" per entry.
    pool: Vec<Box<[Crossing]>>,
    pool_ids: std::collections::HashMap<Box<[Crossing]>, u32>,
    blocked: usize,
}

/// The most edges whose memo is a flat array (4 bytes an edge: 128 MiB).
pub const DENSE_EDGES: usize = 1 << 25;

/// Per-edge slots: a flat array (empty for large graphs), and a hash table for the edges
/// beyond it.
#[derive(Debug, Clone, Default)]
struct Slots {
    flat: Vec<u32>,
    hashed: rustc_hash::FxHashMap<usize, u32>,
}

impl Slots {
    #[inline]
    fn get(&self, e: usize) -> u32 {
        match self.flat.get(e) {
            Some(&s) => s,
            None => self.hashed.get(&e).copied().unwrap_or(UNKNOWN),
        }
    }
    #[inline]
    fn set(&mut self, e: usize, s: u32) {
        match self.flat.get_mut(e) {
            Some(slot) => *slot = s,
            None => {
                self.hashed.insert(e, s);
            }
        }
    }
}

impl EdgeKeys {
    /// An empty table for `edges` edges.
    #[must_use]
    pub fn new(edges: usize) -> Self {
        Self {
            slot: Slots {
                flat: if edges <= DENSE_EDGES {
                    vec![UNKNOWN; edges]
                } else {
                    Vec::new()
                },
                hashed: rustc_hash::FxHashMap::default(),
            },
            pool: Vec::new(),
            pool_ids: std::collections::HashMap::new(),
            blocked: 0,
        }
    }

    /// Number of edges found to touch a singularity so far.
    #[must_use]
    pub fn blocked_edges(&self) -> usize {
        self.blocked
    }

    /// Number of edges whose delta is known.
    #[must_use]
    pub fn known(&self) -> usize {
        self.slot.flat.iter().filter(|&&s| s != UNKNOWN).count() + self.slot.hashed.len()
    }

    /// Approximate bytes held (the slots, and the pool of deltas).
    #[must_use]
    pub fn bytes(&self) -> usize {
        let slots = self.slot.flat.len() * 4 + self.slot.hashed.capacity() * 17;
        slots
            + self
                .pool
                .iter()
                .map(|p| 2 * (p.len() * 16 + 16))
                .sum::<usize>()
    }

    /// Whether edge `e` is known to cross nothing (most edges): the search's fast path.
    #[inline]
    #[must_use]
    pub fn is_zero(&self, e: usize) -> bool {
        self.slot.get(e) == ZERO
    }

    /// The delta of edge `e` (leaving vertex `u`), computing and memoising it (and its
    /// reverse) on first use.
    #[inline]
    pub fn get<const D: usize, G: BaseGraph<D>>(
        &mut self,
        g: &G,
        keys: &ClassKeys<D>,
        u: usize,
        e: usize,
    ) -> Delta<'_> {
        match self.slot.get(e) {
            ZERO => return Delta::Zero,
            UNKNOWN => self.fill(g, keys, u, e),
            _ => {}
        }
        self.view(e)
    }

    #[cold]
    #[inline(never)]
    fn fill<const D: usize, G: BaseGraph<D>>(
        &mut self,
        g: &G,
        keys: &ClassKeys<D>,
        u: usize,
        e: usize,
    ) {
        let (s, r) = self.compute(g, keys, u, e);
        self.slot.set(e, s);
        if let Some(rev) = g.reverse(e) {
            self.slot.set(rev, r);
        }
    }

    #[inline]
    fn view(&self, e: usize) -> Delta<'_> {
        match self.slot.get(e) {
            ZERO => Delta::Zero,
            BLOCKED => Delta::Blocked,
            s => Delta::Crossings(&self.pool[(s - FIRST) as usize], s),
        }
    }

    fn intern(&mut self, c: Vec<Crossing>) -> u32 {
        let c = c.into_boxed_slice();
        if let Some(&id) = self.pool_ids.get(&c) {
            return id;
        }
        self.pool.push(c.clone());
        let id = u32::try_from(self.pool.len() - 1).unwrap_or(u32::MAX - FIRST) + FIRST;
        self.pool_ids.insert(c, id);
        id
    }

    fn compute<const D: usize, G: BaseGraph<D>>(
        &mut self,
        g: &G,
        keys: &ClassKeys<D>,
        u: usize,
        e: usize,
    ) -> (u32, u32) {
        match edge_delta(g, keys, u, e) {
            Ok(c) if c.is_empty() => (ZERO, ZERO),
            Ok(c) => {
                let neg: Vec<Crossing> = c
                    .iter()
                    .map(|x| Crossing {
                        component: x.component,
                        delta: -x.delta,
                    })
                    .collect();
                (self.intern(c), self.intern(neg))
            }
            Err(_) => {
                self.blocked += 1;
                (BLOCKED, BLOCKED)
            }
        }
    }

    /// Computes every edge's delta in parallel and fills the table.
    pub fn precompute<const D: usize, G: BaseGraph<D> + Sync>(
        &mut self,
        g: &G,
        keys: &ClassKeys<D>,
    ) {
        let results: Vec<(usize, Result<Vec<Crossing>, ChiError>)> = (0..g.vertex_count())
            .into_par_iter()
            .flat_map_iter(|u| {
                g.out_edges(u)
                    .map(move |(e, _, _)| (e, edge_delta(g, keys, u, e)))
            })
            .collect();
        for (e, r) in results {
            let s = match r {
                Ok(c) if c.is_empty() => ZERO,
                Ok(c) => self.intern(c),
                Err(_) => {
                    self.blocked += 1;
                    BLOCKED
                }
            };
            self.slot.set(e, s);
        }
    }
}

fn edge_delta<const D: usize, G: BaseGraph<D>>(
    g: &G,
    keys: &ClassKeys<D>,
    u: usize,
    e: usize,
) -> Result<Vec<Crossing>, ChiError> {
    let mut out = Vec::new();
    keys.edge_crossings(&g.position(u), &g.position(g.target(e)), &mut out)?;
    Ok(out)
}
