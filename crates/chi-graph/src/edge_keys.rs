//! Crossing deltas of the base graph's edges, memoised: the integer class-key change of each
//! edge, from chi-core's exact crossing counts.
//!
//! Deltas are computed lazily, on first use, and kept: a search touches a fraction of the
//! edges, so an eager table spends much of its time on edges no search reads, and filling it
//! in parallel costs about what the lazy first query does (the README's performance section
//! has the figures), so lazy stays the default. The reverse edge gets the negated delta at
//! the same time. [`EdgeKeys::precompute`] fills the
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
    Crossings(&'a [EdgeCrossing], u32),
}

/// One entry of a memoised edge delta: a component and its signed crossing count, in 8
/// bytes where a [`Crossing`] (whose component is a `usize`) takes 16. On maps with
/// thousands of holes the deltas are most of what the memo holds: an edge of a 2048² random
/// map crosses about 65 holes' rays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct EdgeCrossing {
    /// The component index.
    pub component: u32,
    /// The signed number of crossings.
    pub delta: i32,
}

/// `c` as memo entries, each count times `sign`.
fn compact(c: &[Crossing], sign: i32) -> Vec<EdgeCrossing> {
    c.iter()
        .map(|x| EdgeCrossing {
            // Component ids index per-component tables: far below 2³² in any key set
            // that fits in memory.
            component: u32::try_from(x.component).unwrap_or(u32::MAX),
            delta: sign * x.delta,
        })
        .collect()
}

const UNKNOWN: u32 = 0;
const ZERO: u32 = 1;
/// The slot of a zero-delta edge in [`EdgeKeys::flat_slots`].
pub(crate) const ZERO_SLOT: u32 = ZERO;
const BLOCKED: u32 = 2;
const FIRST: u32 = 3;

/// The memo table: one `u32` per edge (unknown, zero, blocked, or an index into a pool of
/// sparse deltas) — a flat array for graphs of up to [`DENSE_EDGES`] edges; beyond, two bits
/// an edge in pages allocated where a search has been (an implicit 62-million-cell lattice
/// has 1.6 billion edge slots), and the pool index of the few edges that cross something in
/// a hash table.
#[derive(Debug, Clone)]
pub struct EdgeKeys {
    slot: Slots,
    /// Distinct non-zero deltas, end to end: delta i is `pool[starts[i]..starts[i + 1]]`.
    /// Edges with equal deltas share an entry, so a search can cache "key + delta" per
    /// entry. On a map with thousands of holes most crossing edges have a delta of their own
    /// (a 512² random map's rays are 32 to a unit of width), so each is stored once, with
    /// no allocation of its own.
    pool: Vec<EdgeCrossing>,
    starts: Vec<usize>,
    /// Delta ids (from 0) by the hash of their entries.
    pool_ids: hashbrown::HashTable<u32>,
    blocked: usize,
    /// Times a vertex's deltas were computed ([`EdgeKeys::fills`]).
    fills: u64,
}

impl Default for EdgeKeys {
    fn default() -> Self {
        Self::new(0)
    }
}

/// The hash of a delta's entries.
fn hash_of(c: &[EdgeCrossing]) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = rustc_hash::FxHasher::default();
    c.hash(&mut h);
    h.finish()
}

/// The most edges whose memo is a flat array (4 bytes an edge: 128 MiB).
pub const DENSE_EDGES: usize = 1 << 25;

/// Edges per page of the paged memo (two bits each: a 1 KiB page).
const PAGE_EDGES: usize = 4096;
/// The 2-bit code of an edge whose slot is in `Slots::crossing`.
const CROSSES: u64 = 3;

/// Per-edge slots: a flat array (empty for large graphs); for large graphs, 2-bit codes
/// (unknown, zero, blocked, crosses) in pages, and the slot of each crossing edge.
#[derive(Debug, Clone, Default)]
struct Slots {
    flat: Vec<u32>,
    pages: Vec<Option<Box<[u64; PAGE_EDGES / 32]>>>,
    /// Pages allocated (so that [`Slots::bytes`] costs no walk over `pages`).
    paged: usize,
    crossing: rustc_hash::FxHashMap<usize, u32>,
}

impl Slots {
    #[expect(
        clippy::inline_always,
        reason = "the search's zero-delta test on every edge: left to itself the compiler \
                  made it a call (1.2 M a 16³ query, callgrind)"
    )]
    #[inline(always)]
    fn get(&self, e: usize) -> u32 {
        if let Some(&s) = self.flat.get(e) {
            return s;
        }
        self.get_paged(e)
    }

    /// [`Slots::get`] beyond the flat table.
    #[inline]
    fn get_paged(&self, e: usize) -> u32 {
        let Some(Some(page)) = self.pages.get(e / PAGE_EDGES) else {
            return self.crossing.get(&e).copied().unwrap_or(UNKNOWN);
        };
        let i = e % PAGE_EDGES;
        match (page[i / 32] >> (2 * (i % 32))) & 3 {
            CROSSES => self.crossing.get(&e).copied().unwrap_or(UNKNOWN),
            #[expect(clippy::cast_possible_truncation, reason = "a 2-bit code")]
            c => c as u32,
        }
    }

    #[inline]
    fn set(&mut self, e: usize, s: u32) {
        if let Some(slot) = self.flat.get_mut(e) {
            *slot = s;
            return;
        }
        let Some(entry) = self.pages.get_mut(e / PAGE_EDGES) else {
            // Beyond the edges the table was made for: kept all the same.
            self.crossing.insert(e, s);
            return;
        };
        let page = entry.get_or_insert_with(|| {
            self.paged += 1;
            Box::new([0u64; PAGE_EDGES / 32])
        });
        let code = if s >= FIRST {
            self.crossing.insert(e, s);
            CROSSES
        } else {
            u64::from(s)
        };
        let i = e % PAGE_EDGES;
        let shift = 2 * (i % 32);
        page[i / 32] = (page[i / 32] & !(3 << shift)) | (code << shift);
    }

    /// Marks edge `e` as crossing nothing unless its slot is known already: [`Slots::get`]
    /// then [`Slots::set`] in one page lookup, for the memo's fill of a vertex far from
    /// every singularity (each of its 26 edges in 3-D looked its page up twice: about 10 %
    /// of a 7.7 M-cell voxel map's k = 10 search, callgrind).
    #[inline]
    fn zero_if_unknown(&mut self, e: usize) {
        if let Some(slot) = self.flat.get_mut(e) {
            if *slot == UNKNOWN {
                *slot = ZERO;
            }
            return;
        }
        match self.pages.get_mut(e / PAGE_EDGES) {
            Some(Some(page)) => {
                let i = e % PAGE_EDGES;
                let shift = 2 * (i % 32);
                if (page[i / 32] >> shift) & 3 == u64::from(UNKNOWN) {
                    page[i / 32] |= u64::from(ZERO) << shift;
                }
            }
            _ => {
                if self.get(e) == UNKNOWN {
                    self.set(e, ZERO);
                }
            }
        }
    }

    /// [`Slots::zero_if_unknown`] for the edges `first..first + n` (a vertex's edges),
    /// 32 edges a word of a page at a time.
    fn zero_unknown_run(&mut self, first: usize, n: usize) {
        /// The low bit of every 2-bit code of a word.
        const LOW: u64 = 0x5555_5555_5555_5555;
        if let Some(run) = self.flat.get_mut(first..first + n) {
            for slot in run.iter_mut().filter(|s| **s == UNKNOWN) {
                *slot = ZERO;
            }
            return;
        }
        let end = first + n;
        let mut e = first;
        while e < end {
            let within = e % PAGE_EDGES;
            let (word, field) = (within / 32, within % 32);
            let take = (32 - field).min(end - e);
            if let Some(Some(page)) = self.pages.get_mut(e / PAGE_EDGES) {
                let w = page[word];
                // Codes 00 (unknown) become 01 (zero); the others stay.
                let unknown = !(w | (w >> 1)) & LOW;
                let fields = if take == 32 {
                    LOW
                } else {
                    (((1u64 << (2 * take)) - 1) & LOW) << (2 * field)
                };
                page[word] = w | (unknown & fields);
            } else {
                for f in e..e + take {
                    self.zero_if_unknown(f);
                }
            }
            e += take;
        }
    }

    /// Number of edges whose slot is known.
    fn known(&self) -> usize {
        let paged: usize = self
            .pages
            .iter()
            .flatten()
            .flat_map(|p| p.iter())
            // A 2-bit code is known when either of its bits is set.
            .map(|w| ((w | (w >> 1)) & 0x5555_5555_5555_5555).count_ones() as usize)
            .sum();
        let beyond = if self.pages.is_empty() {
            self.crossing.len()
        } else {
            0
        };
        self.flat.iter().filter(|&&s| s != UNKNOWN).count() + paged + beyond
    }

    /// Bytes of the entries stored (see [`EdgeKeys::used_bytes`]).
    fn used_bytes(&self) -> usize {
        self.flat.len() * 4
            + self.pages.len() * 8
            + self.paged * (PAGE_EDGES / 4)
            + self.crossing.len() * 17
    }

    /// Approximate bytes held.
    fn bytes(&self) -> usize {
        self.flat.len() * 4
            + self.pages.len() * 8
            + self.paged * (PAGE_EDGES / 4)
            + self.crossing.capacity() * 17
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
                pages: if edges <= DENSE_EDGES {
                    Vec::new()
                } else {
                    vec![None; edges.div_ceil(PAGE_EDGES)]
                },
                paged: 0,
                crossing: rustc_hash::FxHashMap::default(),
            },
            pool: Vec::new(),
            starts: vec![0],
            pool_ids: hashbrown::HashTable::new(),
            blocked: 0,
            fills: 0,
        }
    }

    /// Forgets every delta (keeping the flat table's allocation): the memo is a cache, and
    /// a caller that keeps it across queries may bound it so.
    pub fn clear(&mut self) {
        self.slot.flat.fill(UNKNOWN);
        self.slot.pages.fill(None);
        self.slot.paged = 0;
        self.slot.crossing = rustc_hash::FxHashMap::default();
        self.pool = Vec::new();
        self.starts = vec![0];
        self.pool_ids = hashbrown::HashTable::new();
        self.blocked = 0;
    }

    /// Number of edges found to touch a singularity so far.
    #[must_use]
    pub fn blocked_edges(&self) -> usize {
        self.blocked
    }

    /// Number of edges whose delta is known.
    #[must_use]
    pub fn known(&self) -> usize {
        self.slot.known()
    }

    /// Approximate bytes held (the slots, and the pool of deltas): allocated capacity.
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.slot.bytes()
            + self.pool.capacity() * std::mem::size_of::<EdgeCrossing>()
            + self.starts.capacity() * 8
            + self.pool_ids.capacity() * 5
    }

    /// Bytes in use (the entries stored, not the capacity around them), in constant time: a
    /// search reads it after each delta it computes, to count the memo's growth against its
    /// cap. Spare capacity is left out because it grows by doubling: counting it would
    /// charge a search for a reallocation's untouched half.
    #[must_use]
    pub fn used_bytes(&self) -> usize {
        self.slot.used_bytes()
            + self.pool.len() * std::mem::size_of::<EdgeCrossing>()
            + self.starts.len() * 8
            + self.pool_ids.len() * 5
    }

    /// How many times the memo has computed deltas (a vertex's edges at once): a change
    /// tells a search that [`EdgeKeys::used_bytes`] may have grown, for one read.
    #[must_use]
    pub fn fills(&self) -> u64 {
        self.fills
    }

    /// Bytes [`EdgeKeys::clear`] gives back: all but the flat table of a small graph's
    /// slots.
    #[must_use]
    pub fn cache_bytes(&self) -> usize {
        self.bytes() - self.slot.flat.len() * 4
    }

    /// The slots of a small graph's edges, by edge id ([`ZERO_SLOT`] for a zero delta);
    /// empty for a graph with more than [`DENSE_EDGES`] edges (paged slots).
    #[inline]
    pub(crate) fn flat_slots(&self) -> &[u32] {
        &self.slot.flat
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
        self.fills += 1;
        // All of u's edges at once: one box query decides them when no cone is near (most
        // of a map's vertices), and the search relaxes them all next anyway.
        let (lo, hi) = g.neighbourhood_box(u);
        if !keys.may_cross_in(&lo, &hi) {
            // Every edge of u crosses nothing (on an implicit lattice also the move slots of
            // moves u does not have, which are never asked for). Not the reverse edges:
            // those sit with the other vertices (a cache miss each), whose own box query
            // decides them as cheaply when they are left.
            let run = g.edges(u);
            self.slot.zero_unknown_run(run.start, run.len());
            if !run.contains(&e) {
                // (e leaves u, so this is not expected.)
                self.slot.zero_if_unknown(e);
            }
            return;
        }
        for (f, _, _) in g.out_edges(u).chain(std::iter::once((e, 0, 0.0))) {
            if self.slot.get(f) != UNKNOWN {
                continue;
            }
            let (s, r) = self.compute(g, keys, u, f);
            self.slot.set(f, s);
            if let Some(rev) = g.reverse(f) {
                self.slot.set(rev, r);
            }
        }
    }

    #[inline]
    fn view(&self, e: usize) -> Delta<'_> {
        match self.slot.get(e) {
            ZERO => Delta::Zero,
            BLOCKED => Delta::Blocked,
            s => Delta::Crossings(self.pool_entries(s), s),
        }
    }

    /// The entries of pool slot `slot` (as [`Delta::Crossings`] gives it).
    fn pool_entries(&self, slot: u32) -> &[EdgeCrossing] {
        let i = slot.wrapping_sub(FIRST) as usize;
        match (self.starts.get(i), self.starts.get(i + 1)) {
            (Some(&a), Some(&b)) => &self.pool[a..b],
            _ => &[],
        }
    }

    pub(crate) fn intern(&mut self, c: &[EdgeCrossing]) -> u32 {
        let Self {
            pool,
            starts,
            pool_ids,
            ..
        } = self;
        let h = hash_of(c);
        let entries = |id: u32| &pool[starts[id as usize]..starts[id as usize + 1]];
        if let Some(&id) = pool_ids.find(h, |&id| entries(id) == c) {
            return id + FIRST;
        }
        let id = u32::try_from(starts.len() - 1).unwrap_or(u32::MAX - FIRST);
        pool.extend_from_slice(c);
        starts.push(pool.len());
        let (pool, starts) = (&*pool, &*starts);
        pool_ids.insert_unique(h, id, |&id| {
            hash_of(&pool[starts[id as usize]..starts[id as usize + 1]])
        });
        id + FIRST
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
            Ok(c) => (self.intern(&compact(&c, 1)), self.intern(&compact(&c, -1))),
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
                Ok(c) => self.intern(&compact(&c, 1)),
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

/// The key space reads the deltas' entries from the memo's pool, where they are stored once.
impl crate::key_space::DeltaEntries for EdgeKeys {
    fn entries(&self, slot: u32) -> &[EdgeCrossing] {
        self.pool_entries(slot)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paged memo of large graphs (two bits an edge, crossing edges' slots in a hash
    /// table) returns what was stored, against a plain map: every code, pool slots far above
    /// the 2-bit range, overwrites, untouched edges, edges beyond the table and page edges.
    #[test]
    fn paged_slots_return_what_was_stored() {
        // A whole number of pages, so that the edges beyond the table are beyond every page.
        let edges = 11 * PAGE_EDGES;
        let mut slots = Slots {
            flat: Vec::new(),
            pages: vec![None; edges.div_ceil(PAGE_EDGES)],
            paged: 0,
            crossing: rustc_hash::FxHashMap::default(),
        };
        let mut oracle = std::collections::HashMap::new();
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        for _ in 0..20_000 {
            let r = next();
            // Clustered in three pages, plus page edges and a few beyond the table.
            let e = match r % 4 {
                0 => (r >> 8) as usize % PAGE_EDGES + 3 * PAGE_EDGES,
                1 => (r >> 8) as usize % 64 + 7 * PAGE_EDGES - 32,
                2 => edges - 1 - (r >> 8) as usize % 40,
                _ => edges + (r >> 8) as usize % 5,
            };
            let s = match (r >> 40) % 4 {
                0 => ZERO,
                1 => BLOCKED,
                2 => FIRST,
                _ => FIRST + u32::try_from((r >> 44) % 100_000).unwrap(),
            };
            if (r >> 60) % 3 == 0 {
                // The fill of a vertex far from every singularity: known slots stay.
                slots.zero_if_unknown(e);
                oracle.entry(e).or_insert(ZERO);
            } else if (r >> 60) % 3 == 1 && (r >> 58) % 2 == 0 {
                // A vertex's run of edges (26 in 3-D), across words and pages.
                let n = usize::try_from((r >> 32) % 70).unwrap();
                let first = e.saturating_sub(n / 2).min(edges - n);
                slots.zero_unknown_run(first, n);
                for f in first..first + n {
                    oracle.entry(f).or_insert(ZERO);
                }
            } else {
                slots.set(e, s);
                oracle.insert(e, s);
            }
        }
        for e in 0..edges + 5 {
            assert_eq!(
                slots.get(e),
                oracle.get(&e).copied().unwrap_or(UNKNOWN),
                "edge {e}"
            );
        }
        // Only the touched pages are allocated (3; 6 and 7 either side of 7 · 4096; the
        // last; and those the runs reach into), and every stored edge of the table counts
        // as known.
        let touched: std::collections::HashSet<usize> = oracle
            .keys()
            .filter(|&&e| e < edges)
            .map(|&e| e / PAGE_EDGES)
            .collect();
        assert!(touched.len() >= 4);
        assert_eq!(slots.pages.iter().flatten().count(), touched.len());
        assert_eq!(
            slots.paged,
            touched.len(),
            "the page count kept as pages are made"
        );
        let inside = oracle.keys().filter(|&&e| e < edges).count();
        assert_eq!(slots.known(), inside);
    }
}
