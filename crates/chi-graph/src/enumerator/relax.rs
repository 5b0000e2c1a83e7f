//! The hot loop of the search, relaxing the edges out of one state, and the state store it
//! writes to (dense rows or the sparse table) with the caps on it.

use chi_core::prelude::ClassKeys;

use super::{BYTES_PER_STATE, StopReason};
use crate::edge_keys::{Delta, EdgeKeys, ZERO_SLOT};
use crate::graph::BaseGraph;
use crate::heuristic::CostToGo;
use crate::key_space::KeySpace;
use crate::open_list::OpenList;
use crate::query::{Query, StateStorage};
use crate::state_store::{DENSE_BUDGET, DenseRows, NONE, Probe, SparseStates, State, StateStore};

/// Bytes an open-list entry takes (priority and state id).
pub(super) const BYTES_PER_OPEN: usize = 12;

/// An upper bound on the bytes of a state in the sparse table beyond [`BYTES_PER_STATE`]
/// and its open-list entry: its cost (8) and its index slot (5 bytes) at the lowest load the
/// table reaches (just after doubling: 7/16), for the state cap.
pub(super) const SPARSE_STATE_BOUND: usize = 8 + 12;

/// Where the states' slots and costs live (see the `state_store` module).
#[derive(Debug)]
pub(super) enum Store {
    Dense(DenseRows),
    Sparse(SparseStates),
}

impl Default for Store {
    fn default() -> Self {
        Self::Dense(DenseRows::default())
    }
}

impl Store {
    pub(super) fn bytes(&self) -> usize {
        match self {
            Self::Dense(d) => d.bytes(),
            Self::Sparse(s) => s.bytes(),
        }
    }
}

/// Why a relaxation stopped early.
pub(super) enum Relax {
    /// The dense rows cannot take another key: move to the sparse table and relax again.
    RowsFull,
    /// A cap was reached.
    Stop(StopReason),
}

/// A [`StateStore`] that may need room for each new key.
pub(super) trait StoreRows: StateStore {
    /// Whether key id `key` has room.
    fn has_key(&self, key: u32) -> bool;
    /// Makes room for `keys` keys within `query`'s budget for rows; false if they do not fit.
    fn add_key(&mut self, keys: usize, query: &Query) -> bool;
    /// Whether one more row page fits `query`'s budget for rows.
    fn page_fits(&self, query: &Query) -> bool;
    /// Bytes held besides the per-state ones.
    fn fixed_bytes(&self) -> usize;
    /// Bytes per state besides its record and open-list entry (for the state cap).
    fn per_state(&self) -> usize;
}

impl StoreRows for DenseRows {
    #[inline]
    fn has_key(&self, key: u32) -> bool {
        self.has_row(key)
    }
    fn add_key(&mut self, keys: usize, query: &Query) -> bool {
        let budget = self.budget.unwrap_or_else(|| dense_budget(query));
        self.grow(keys, budget)
    }
    #[inline]
    fn page_fits(&self, query: &Query) -> bool {
        DenseRows::page_fits(self, self.budget.unwrap_or_else(|| dense_budget(query)))
    }
    fn fixed_bytes(&self) -> usize {
        self.bytes()
    }
    fn per_state(&self) -> usize {
        0
    }
}

impl StoreRows for SparseStates {
    #[inline]
    fn has_key(&self, _key: u32) -> bool {
        true
    }
    fn add_key(&mut self, _keys: usize, _query: &Query) -> bool {
        true
    }
    fn page_fits(&self, _query: &Query) -> bool {
        true
    }
    fn fixed_bytes(&self) -> usize {
        // The marks, as `ClassEnumerator::limit` counts them.
        self.marks_bytes()
    }
    fn per_state(&self) -> usize {
        SPARSE_STATE_BOUND
    }
}

/// The bytes counted against `max_bytes` beside the states, store and keys: what the edge
/// memo has grown by during one search (the deltas of the edges it met: on the 512² random
/// map, 16 694 one-cell holes, as many bytes as the states, since an edge crosses tens of
/// holes' rays), and what the caller holds of the search's results (returned
/// paths). The memo learns a vertex's deltas all at once, and their size only once
/// computed, so the largest such step so far is kept in reserve: the search stops while the
/// next one would still fit if it is no larger. The heuristic's bytes count too (a lazy
/// one's as they grow, noted after each expansion).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct OtherBytes {
    start: usize,
    seen: usize,
    largest_step: usize,
    /// Keys in the search's key space, and the memo's fills, when last noted.
    keys: usize,
    fills: u64,
    /// Bytes the caller holds ([`ClassEnumerator::hold_outside`](super::ClassEnumerator::hold_outside)).
    pub(super) outside: usize,
    /// Bytes the heuristic holds, as last noted.
    pub(super) heuristic: usize,
}

impl OtherBytes {
    /// Counting from the bytes `memo` holds now, with nothing held outside.
    pub(super) fn new(memo: &EdgeKeys) -> Self {
        let b = memo.used_bytes();
        Self {
            start: b,
            seen: b,
            largest_step: 0,
            keys: 0,
            fills: memo.fills(),
            outside: 0,
            heuristic: 0,
        }
    }

    /// Bytes the memo has gained since the search began (as last seen).
    pub(super) fn bytes(self) -> usize {
        self.seen.saturating_sub(self.start)
    }

    /// The bytes counted against the cap: those gained, the reserve for the next step,
    /// those held outside and the heuristic's.
    pub(super) fn counted(self) -> usize {
        self.bytes() + self.largest_step + self.outside + self.heuristic
    }

    /// Whether the memo has computed deltas, or `space` gained keys, since last noted.
    #[inline]
    fn changed(&self, memo: &EdgeKeys, space: &KeySpace) -> bool {
        memo.fills() != self.fills || space.len() != self.keys
    }

    /// Notes the memo's bytes and the keys now.
    #[cold]
    fn note(&mut self, memo: &EdgeKeys, space: &KeySpace) {
        let b = memo.used_bytes();
        self.fills = memo.fills();
        self.keys = space.len();
        self.largest_step = self.largest_step.max(b.saturating_sub(self.seen));
        self.seen = b;
    }
}

/// The state limit once `store` holds room for every key of `space`, beside `other` bytes
/// counted elsewhere ([`OtherBytes::counted`]).
fn state_limit_for<S: StoreRows>(
    store: &S,
    space: &KeySpace,
    other: usize,
    query: &Query,
) -> usize {
    state_limit(
        store.fixed_bytes() + space.bytes() + other,
        store.per_state(),
        query,
    )
}

/// The state limit after `store`, `space` or `other` grew, or the memory cap if the
/// `states` stored already pass it.
fn recount<S: StoreRows>(
    store: &S,
    space: &KeySpace,
    other: OtherBytes,
    query: &Query,
    states: usize,
) -> Result<usize, Relax> {
    let limit = state_limit_for(store, space, other.counted(), query);
    if states > limit {
        return Err(Relax::Stop(StopReason::MemoryCap));
    }
    Ok(limit)
}

/// Under [`StateStorage::Auto`] the search starts with dense rows only if the rows of
/// `ROWS_PER_COMPONENT` · components + 1 keys fit the rows' budget: the keys a search meets
/// grow with the components its paths wind around (12 keys for the two linked tori, 78 for
/// a city map's 18 holes, 1 092 for a random map's 16 541), and rows that will not all fit
/// would be faulted in only to be moved to the sparse table.
pub(super) const ROWS_PER_COMPONENT: usize = 4;

/// The dense rows may take at most this many bytes under `query`.
pub(super) fn dense_budget(query: &Query) -> usize {
    match query.storage {
        StateStorage::Auto => DENSE_BUDGET.min(query.limits.max_bytes / 4),
        StateStorage::Dense => query.limits.max_bytes / 4,
        StateStorage::Sparse => 0,
    }
}

/// How many states fit beside `fixed` bytes (dense rows, keys) within the query's caps, each
/// state costing `per_state` bytes besides its record and open-list entry.
pub(super) fn state_limit(fixed: usize, per_state: usize, query: &Query) -> usize {
    let left = query.limits.max_bytes.saturating_sub(fixed);
    query
        .limits
        .max_states
        .min(left / (BYTES_PER_STATE + BYTES_PER_OPEN + per_state))
}

/// Mantissa bits of f that [`priority`] gives to the tie-break: f is ordered to a relative
/// 2⁻³² (2.3e-10), and within that by larger g.
const TIE_BITS: u32 = 20;

/// A state's priority in the open list: f's IEEE bits (which order like the values for f ≥ 0:
/// g ≥ 0, h ≥ 0, ε ≥ 1) with the last [`TIE_BITS`] mantissa bits replaced by the top bits of
/// g's complement, so that the heap compares plain integers and, among states whose f agree
/// to 2⁻³² relative, expands the deepest first. With an exact heuristic every state on an
/// optimal path has the same f up to rounding, and a grid has vastly many optimal paths
/// through different classes (a 512² map with 16 000 one-cell holes): breaking those ties
/// towards depth walks one of them to the goal instead of widening over all of them.
#[inline]
pub(super) fn priority(f: f64, g: f64) -> u64 {
    let mask = (1u64 << TIE_BITS) - 1;
    let deeper = (u64::MAX - g.to_bits()) >> (64 - TIE_BITS);
    (f.to_bits() & !mask) | deeper
}

/// The enumerator's fields a relaxation uses, borrowed apart from its state store.
pub(super) struct Relaxation<'r, 'a, const D: usize, G: BaseGraph<D>> {
    pub(super) graph: &'a G,
    pub(super) keys: &'r ClassKeys<D>,
    pub(super) memo: &'r mut EdgeKeys,
    pub(super) query: &'r Query,
    pub(super) h: &'r CostToGo,
    pub(super) space: &'r mut KeySpace,
    pub(super) states: &'r mut Vec<State>,
    pub(super) heap: &'r mut OpenList,
    pub(super) pruned_by_cost: &'r mut bool,
    pub(super) state_limit: &'r mut usize,
    pub(super) other: &'r mut OtherBytes,
    pub(super) unsettled: &'r mut Vec<(usize, usize, f64)>,
}

impl<const D: usize, G: BaseGraph<D>> Relaxation<'_, '_, D, G> {
    /// Relaxes the edges out of state `s` = (v, key) at cost g in `store`: the hot loop.
    #[expect(
        clippy::too_many_lines,
        reason = "the relaxation of the unsettled edges in one piece: with its rare paths \
                  in functions of their own it spilled its values (callgrind: 17.4 M \
                  instructions a 16³ query became 18.1 M)"
    )]
    #[inline]
    pub(super) fn relax<S: StoreRows>(
        self,
        store: &mut S,
        s: u32,
        v: usize,
        key: u32,
        g: f64,
    ) -> Result<(), Relax> {
        let Self {
            graph,
            keys,
            memo,
            query,
            h,
            space,
            states,
            heap,
            pruned_by_cost,
            state_limit,
            other,
            unsettled,
        } = self;
        let graph: &G = graph;
        let query: &Query = query;
        // The table as a plain slice, so that the loop keeps it in registers.
        let (table, goal): (Option<&[f64]>, usize) = match h {
            CostToGo::Table(t) => (Some(&t[..]), 0),
            CostToGo::Octile { goal } => (None, *goal),
            CostToGo::Lazy(_) => (None, 0),
        };
        // The lazy heuristic is locked once per expansion, not per edge.
        let mut lazy = match h {
            CostToGo::Lazy(l) => Some(crate::heuristic::lock(l)),
            _ => None,
        };
        let mut h_at = |w: usize| match (table, lazy.as_mut()) {
            (Some(t), _) => t[w],
            (None, Some(l)) => l.at(graph, w),
            (None, None) => graph.octile(w, goal),
        };
        let eps = query.epsilon;
        let limit = query.limits.max_cost.min(f64::MAX);
        let row = store.row(key);
        // The common case (a zero-delta edge to a neighbour already closed or as cheap)
        // filtered out first, in a loop of its own over plain slices whose few values stay in
        // registers: in the loop below, beside the calls of the rarer cases, they were
        // spilled to the stack (37 instructions an edge, 14 here; a 16³ warm query took
        // 17.8 M instructions, 14.9 M with the filter, callgrind). Where the memo's slots
        // are paged (graphs beyond `DENSE_EDGES` edges) or the key's row is not one slice,
        // every edge goes to the loop below. The loop below lowers costs only, so an edge
        // settled before it stays settled.
        unsettled.clear();
        let edge_ids = graph.edges(v);
        match (
            memo.flat_slots().get(edge_ids.clone()),
            store.row_costs(row),
        ) {
            (Some(slots), Some(costs)) => {
                let arrays = graph.out_arrays(v).filter(|(heads, weights)| {
                    heads.len() == slots.len() && weights.len() == slots.len()
                });
                if let Some((heads, weights)) = arrays {
                    let arrays = (slots, heads, weights);
                    keep_unsettled_arrays(edge_ids.start, arrays, costs, g, unsettled);
                } else {
                    keep_unsettled(graph, v, edge_ids.start, slots, costs, g, unsettled);
                }
            }
            _ => unsettled.extend(graph.out_edges(v)),
        }
        for &(e, w, we) in unsettled.iter() {
            let ng = g + we;
            // The common case first (where the filter above could not run, every edge comes
            // here): a zero-delta edge to a neighbour already closed or as cheap costs two
            // loads. The cost limit and h come after, since no push follows such an edge
            // either way.
            let (nkey, nrow) = if memo.is_zero(e) {
                (key, row)
            } else {
                // Before the delta, which may have to be computed: skip edges that cannot
                // help (over the limit, or the goal unreachable from w).
                let hw = h_at(w);
                if ng + hw > limit {
                    *pruned_by_cost |= hw.is_finite();
                    continue;
                }
                let next = match memo.get(graph, keys, v, e) {
                    Delta::Zero => Some(key),
                    Delta::Blocked => None,
                    Delta::Crossings(_, slot) => Some(space.next(key, slot, &*memo)),
                };
                // A delta computed just now, or a new key, takes memory the cap counts (the
                // dense rows count new keys below, as they make room for them).
                if other.changed(memo, space) {
                    other.note(memo, space);
                    *state_limit = recount(store, space, *other, query, states.len())?;
                }
                match next {
                    None => continue,
                    Some(nkey) if nkey == key => (key, row),
                    Some(nkey) => {
                        if !store.has_key(nkey) {
                            // A new key: its row, if it fits.
                            if !store.add_key(space.len(), query) {
                                return Err(Relax::RowsFull);
                            }
                            *state_limit = recount(store, space, *other, query, states.len())?;
                        }
                        (nkey, store.row(nkey))
                    }
                }
            };
            let at = store.probe_row(nrow, w, states);
            if ng >= at.cost() {
                continue; // closed (−∞) or already as cheap
            }
            let hw = h_at(w);
            // Over the cost limit, or the goal is unreachable from w (h = ∞ > `limit` even
            // without a cost limit).
            if ng + hw > limit {
                *pruned_by_cost |= hw.is_finite();
                continue;
            }
            let slot = store.slot(at);
            let new_page = store.needs_page(at);
            if new_page && !store.page_fits(query) {
                // The rows cannot take another page: move to the sparse table.
                return Err(Relax::RowsFull);
            }
            let t = if slot == NONE {
                if states.len() >= *state_limit {
                    return Err(Relax::Stop(StopReason::MemoryCap));
                }
                let t = u32::try_from(states.len()).unwrap_or(NONE);
                #[expect(
                    clippy::cast_possible_truncation,
                    reason = "vertex ids are below u32::MAX by construction"
                )]
                states.push(State {
                    parent: s,
                    vertex: w as u32,
                    key: nkey,
                });
                store.insert_at(at, nkey, w, t, ng, states);
                if new_page {
                    *state_limit = state_limit_for(store, space, other.counted(), query);
                }
                t
            } else {
                states[slot as usize].parent = s;
                store.improve_at(at, slot, ng);
                slot
            };
            heap.push_or_decrease(priority(ng + eps * hw, ng), t);
        }
        // What the lazy heuristic's backward search made while this expansion asked it.
        if let Some(l) = &lazy {
            let b = l.bytes();
            if b != other.heuristic {
                other.heuristic = b;
                *state_limit = recount(store, space, *other, query, states.len())?;
            }
        }
        Ok(())
    }
}

/// Appends to `out` the edges out of v (a state at cost g) that may improve a state: all
/// but the zero-delta edges (`slots`, the memo's slots of the edges `first..`) to a
/// neighbour closed or as cheap (`costs`, the key's row), which are most edges of a search.
#[inline(never)]
fn keep_unsettled<const D: usize, G: BaseGraph<D>>(
    graph: &G,
    v: usize,
    first: usize,
    slots: &[u32],
    costs: &[f64],
    g: f64,
    out: &mut Vec<(usize, usize, f64)>,
) {
    graph.for_each_out_edge(v, |e, w, we| {
        // An edge or head out of range (not expected) reads as unsettled: the caller decides.
        let zero = slots.get(e.wrapping_sub(first)) == Some(&ZERO_SLOT);
        if !zero || !costs.get(w).is_some_and(|&c| g + we >= c) {
            out.push((e, w, we));
        }
    });
}

/// [`keep_unsettled`] over a graph's arrays: the memo's slots, heads and weights of the
/// edges `first..` (the edges of [`BaseGraph::out_arrays`]).
#[inline(never)]
fn keep_unsettled_arrays(
    first: usize,
    (slots, heads, weights): (&[u32], &[u32], &[f64]),
    costs: &[f64],
    g: f64,
    out: &mut Vec<(usize, usize, f64)>,
) {
    for (i, ((&slot, &w), &we)) in slots.iter().zip(heads).zip(weights).enumerate() {
        let w = w as usize;
        if slot != ZERO_SLOT || !costs.get(w).is_some_and(|&c| g + we >= c) {
            out.push((first + i, w, we));
        }
    }
}
