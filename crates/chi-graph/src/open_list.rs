//! The open list of the enumerator: a 4-ary min-heap of states with decrease-key.
//!
//! The heap keeps each state's position, so a state
//! whose cost improves moves up in place instead of leaving a stale copy behind. On the 16³
//! linked-tori scene (k = 10) a lazy heap pops 22.6 k entries for 9.2 k expansions — every
//! improvement leaves a copy — while this one pops exactly the expansions from a heap a
//! third the size. Four children per node halve the depth of a binary heap; the hole moves
//! down with one write per level.

/// A state not in the heap.
const ABSENT: u32 = u32::MAX;

/// Children per node.
const ARITY: usize = 4;

/// A 4-ary min-heap of (priority, state) with one position per state. Priorities are
/// `u64` (the enumerator's f as IEEE bits, which order like the values for f ≥ 0); the
/// priorities live apart from the states so that the four children of a node share half a
/// cache line and one compare each.
#[derive(Debug, Default, Clone)]
pub(crate) struct OpenList {
    prio: Vec<u64>,
    state: Vec<u32>,
    /// Per state id: its index in the heap, or [`ABSENT`].
    pos: Vec<u32>,
}

#[expect(
    clippy::cast_possible_truncation,
    reason = "heap indices are below u32::MAX: one entry per state, state ids are u32"
)]
impl OpenList {
    /// Number of entries.
    pub(crate) fn len(&self) -> usize {
        self.prio.len()
    }

    /// Bytes of capacity held.
    pub(crate) fn capacity_bytes(&self) -> usize {
        self.prio.capacity() * 8 + self.state.capacity() * 4 + self.pos.capacity() * 4
    }

    /// The states in the heap, in heap order.
    pub(crate) fn states(&self) -> &[u32] {
        &self.state
    }

    /// Empties the heap, keeping its allocations.
    pub(crate) fn clear(&mut self) {
        self.prio.clear();
        self.state.clear();
        self.pos.clear();
    }

    /// Inserts state `s` with priority `p`, or moves it to priority `p` if it is already in
    /// the heap. A state's priority usually decreases (the enumerator pushes improvements);
    /// it may rise by a tie-break's worth (a cheaper g of equal f ranks as less deep), and
    /// then the entry moves down.
    #[inline]
    pub(crate) fn push_or_decrease(&mut self, p: u64, s: u32) {
        let si = s as usize;
        if si >= self.pos.len() {
            self.pos.resize(si + 1, ABSENT);
        }
        let i = match self.pos[si] {
            ABSENT => {
                self.prio.push(p);
                self.state.push(s);
                self.prio.len() - 1
            }
            i if p > self.prio[i as usize] => {
                self.sift_down_from(i as usize, p, s);
                return;
            }
            i => i as usize,
        };
        self.sift_up(i, p, s);
    }

    /// Removes the state of least priority and returns it.
    #[inline]
    pub(crate) fn pop(&mut self) -> Option<u32> {
        let (lp, ls) = (self.prio.pop()?, self.state.pop()?);
        let top = if self.prio.is_empty() {
            ls
        } else {
            let top = self.state[0];
            self.sift_down(lp, ls);
            top
        };
        self.pos[top as usize] = ABSENT;
        Some(top)
    }

    /// Moves (p, s) from index `i` towards the root to its place.
    #[inline]
    fn sift_up(&mut self, mut i: usize, p: u64, s: u32) {
        while i > 0 {
            let parent = (i - 1) / ARITY;
            let pp = self.prio[parent];
            if pp <= p {
                break;
            }
            self.place(i, pp, self.state[parent]);
            i = parent;
        }
        self.place(i, p, s);
    }

    /// Writes (p, s) at heap index `i` and records the position.
    #[inline]
    fn place(&mut self, i: usize, p: u64, s: u32) {
        self.prio[i] = p;
        self.state[i] = s;
        self.pos[s as usize] = i as u32;
    }

    /// Fills the hole at the root with (p, s), moving the least child up level by level.
    #[inline]
    fn sift_down(&mut self, p: u64, s: u32) {
        self.sift_down_from(0, p, s);
    }

    /// Fills the hole at index `i` with (p, s), moving the least child up level by level.
    #[inline]
    fn sift_down_from(&mut self, mut i: usize, p: u64, s: u32) {
        let n = self.prio.len();
        loop {
            let first = i * ARITY + 1;
            if first >= n {
                break;
            }
            let (best, b) = if let Some(c) = self.prio.get(first..first + ARITY) {
                // A full node: the least of four as a tournament of two pairs (two compares
                // deep, not three), selected without a branch, since which child is least is
                // unpredictable. Ties go to the first child, as in the partial node below.
                let (l, il) = if c[1] < c[0] { (c[1], 1) } else { (c[0], 0) };
                let (r, ir) = if c[3] < c[2] { (c[3], 3) } else { (c[2], 2) };
                if r < l {
                    (first + ir, r)
                } else {
                    (first + il, l)
                }
            } else {
                let mut best = first;
                let mut b = self.prio[first];
                for (j, &c) in self.prio[first + 1..n].iter().enumerate() {
                    let less = c < b;
                    b = if less { c } else { b };
                    best = if less { first + 1 + j } else { best };
                }
                (best, b)
            };
            if p <= b {
                break;
            }
            self.place(i, b, self.state[best]);
            i = best;
        }
        self.place(i, p, s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::collections::BTreeMap;

    proptest! {
        /// Against a reference: pops come in order of each state's latest priority.
        #[test]
        fn pops_in_order_of_the_latest_priorities(
            ops in proptest::collection::vec((0u32..40, 0u64..1000, 0u8..4), 1..400)
        ) {
            let mut heap = OpenList::default();
            let mut model: BTreeMap<u32, u64> = BTreeMap::new();
            for (s, p, kind) in ops {
                if kind == 0 {
                    let got = heap.pop();
                    let least = model.values().min().copied();
                    match (got, least) {
                        (None, None) => {}
                        (Some(s), Some(p)) => {
                            // Any state of least priority may come first.
                            prop_assert_eq!(model.remove(&s), Some(p));
                        }
                        (got, least) => prop_assert!(false, "popped {got:?}, least {least:?}"),
                    }
                } else {
                    // Mostly improvements, as in the enumerator; sometimes a rise.
                    let p = if kind == 3 { p } else { model.get(&s).map_or(p, |&old| p.min(old)) };
                    heap.push_or_decrease(p, s);
                    model.insert(s, p);
                }
                prop_assert_eq!(heap.len(), model.len());
            }
        }
    }
}
