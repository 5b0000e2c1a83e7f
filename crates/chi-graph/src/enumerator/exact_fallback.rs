//! The switch from the octile distance to exact values in mid-search, under
//! [`Heuristic::Auto`]: where the octile distance has led [`EXACT_FALLBACK_AT`] expansions
//! or more without meeting the goal in any class, while the search has met
//! [`FALLBACK_KEYS`] class keys, it takes the lazy exact cost-to-go
//! ([`crate::heuristic::LazyExact`]) and re-queues its open states under it.
//!
//! Why: between walls the octile distance underestimates by the detours, and the augmented
//! search widens over every class of the region it leaves unpruned. On 2 100² maps of rooms
//! (68 to 1 113 holes, 2026-12-24) k = 1 found no path within 10 M expansions (15–18 s) on
//! most problems, while the lazy exact search found k = 10 in 0.4–1.3 s; on an 800 × 800 × 8
//! one-storey building (115 holes) no path in 10 M expansions (48 s), and with the switch
//! A*'s cost after 67 k and 263 k expansions (2.8 s and 5.1 s). Where the octile distance
//! serves it meets the goal first, or widens over few keys (the Warframe maps), and is kept.
//!
//! Why it stays exact: both heuristics are consistent, so a state closed under the first
//! has its least cost, and the open states re-queued under the second are popped in the
//! order A* would pop them. The exact values are at least the octile ones, so no f popped
//! after the switch is below one popped before it: goal states still come out in
//! nondecreasing cost.

use crate::graph::BaseGraph;
use crate::heuristic::{CostToGo, Heuristic};
use crate::state_store::{Probe, StateStore};

use super::{ClassEnumerator, Store};

/// Expansions after which a search that [`Heuristic::Auto`] gave the octile distance first
/// looks whether to take the lazy exact values (2¹⁶, when it also asks whether the goal can
/// be reached at all); it looks again at twice as many while it has not met the goal.
pub(super) const EXACT_FALLBACK_AT: usize = 1 << 16;

/// Class keys met without a goal state from which the search takes exact values: the sign
/// that it is widening over classes. A search that stays in few keys costs what a plain A*
/// costs, and there the octile distance is kept: on the 62 M-cell Warframe map DA1 (131
/// holes) most searches of 65 k to 600 k expansions meet one key, and exact values taken at
/// 2¹⁶ expansions made its first 400 problems 1.7 × slower in all (34 s → 58 s) where 8 keys
/// made 3 of them switch (34 s → 38 s); on the 2 100² rooms map of 68 holes the search had
/// met 2–3 keys at 2¹⁶ expansions, 6–9 at 2¹⁸. Measured again with the radix-heap backward
/// search (227 of DA1's problems of 2¹⁶ expansions or more): 8 keys 55.7 s in all, 4 keys
/// 59.7 s, any key 68.9 s, 8 keys or 2¹⁸ expansions 67.1 s.
const FALLBACK_KEYS: usize = 8;

impl<const D: usize, G: BaseGraph<D>> ClassEnumerator<'_, D, G> {
    /// Whether the search should take exact values now, looked at when the expansions reach
    /// `next_fallback_check` (which this moves on: doubled while the answer may change,
    /// `usize::MAX` once it cannot).
    pub(super) fn wants_exact_values(&mut self) -> bool {
        if self.stats.goal_states > 0
            || self.query.heuristic != Heuristic::Auto
            || !matches!(self.h, CostToGo::Octile { .. })
        {
            self.next_fallback_check = usize::MAX;
            return false;
        }
        if self.space.len() >= FALLBACK_KEYS {
            self.next_fallback_check = usize::MAX;
            return true;
        }
        self.next_fallback_check = self.next_fallback_check.saturating_mul(2);
        false
    }

    /// Replaces the octile distance by the lazy exact cost-to-go and re-queues every open
    /// state under it (dropping those from which the goal cannot be reached, or not within
    /// `max_cost`, as a relaxation would not have queued them).
    pub(super) fn take_exact_values(&mut self) {
        self.h = CostToGo::for_query(self.graph, self.start_vertex, self.goal, Heuristic::Lazy);
        let open: Vec<u32> = self.heap.states().to_vec();
        self.heap.clear();
        let limit = self.query.limits.max_cost.min(f64::MAX);
        for s in open {
            let st = self.states[s as usize];
            let g = match &self.store {
                Store::Dense(rows) => rows.probe(st.key, st.vertex as usize, &self.states).cost(),
                Store::Sparse(sp) => sp.costs[s as usize],
            };
            let h = self.h.at(self.graph, st.vertex as usize);
            if g + h > limit {
                self.pruned_by_cost |= h.is_finite();
                continue;
            }
            self.push(s, g, h);
        }
        self.other.heuristic = self.h.bytes();
        self.state_limit = self.limit();
    }
}
