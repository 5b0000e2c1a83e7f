//! A monotone min-queue of (priority, vertex) for the lazy heuristic's backward search on big
//! graphs: a radix heap.
//!
//! A search whose heuristic is consistent never queues a priority below the last one it
//! took, and a radix heap uses that: an entry sits in the bucket of the highest bit in which
//! its priority differs from the last one taken, so a push is an append, and a pop that
//! finds the lowest bucket empty spreads the next non-empty bucket over the lower ones once.
//! Each entry moves at most 64 times, in sequential passes over vectors, where a binary
//! heap of millions of entries misses the cache at each of its ~20 levels per pop: on
//! DA1's (62 M cells) problem of line 9395 the backward search took 4.6–5.0 s with
//! `BinaryHeap` and 1.2–1.4 s with a radix heap, as a process.
//!
//! The radix-heap crate (0.4) holds the same structure, but cannot say how many bytes its
//! buckets hold, which `max_bytes` counts; this one is small enough to keep.

/// Buckets: one for priorities equal to the last taken, one per highest differing bit.
const BUCKETS: usize = 65;

/// A min-queue of `(priority, vertex)` whose pushes are at or above the last priority popped
/// (a push below it is queued at it: the search's sums may round an ulp under).
#[derive(Debug, Clone)]
pub(super) struct RadixQueue {
    /// The priority of the last pop (0 before the first).
    last: u64,
    /// Bucket `b > 0` holds entries whose priority's highest bit differing from `last` is
    /// bit `b − 1`; bucket 0 those equal to `last`.
    buckets: Box<[Vec<(u64, u32)>; BUCKETS]>,
}

impl Default for RadixQueue {
    fn default() -> Self {
        Self {
            last: 0,
            buckets: Box::new(std::array::from_fn(|_| Vec::new())),
        }
    }
}

/// The bucket of a priority whose bits differ from the last pop's in `diff`.
fn bucket(diff: u64) -> usize {
    (u64::BITS - diff.leading_zeros()) as usize
}

impl RadixQueue {
    /// Queues `vertex` at `priority` (raised to the last pop's if below it).
    pub(super) fn push(&mut self, priority: u64, vertex: u32) {
        let p = priority.max(self.last);
        self.buckets[bucket(p ^ self.last)].push((p, vertex));
    }

    /// Takes an entry of least priority, `None` if none is queued.
    pub(super) fn pop(&mut self) -> Option<(u64, u32)> {
        if self.buckets[0].is_empty() {
            let b = self.buckets.iter().position(|v| !v.is_empty())?;
            let spread = std::mem::take(&mut self.buckets[b]);
            self.last = spread.iter().map(|e| e.0).min()?;
            // Entries of bucket b agree with the new least above bit b − 1, so each lands in
            // a lower bucket.
            for &(p, v) in &spread {
                self.buckets[bucket(p ^ self.last)].push((p, v));
            }
            // Its allocation goes: the high buckets fill once, early, and kept they would
            // hold about as much again as the queue.
        }
        self.buckets[0].pop()
    }

    /// Bytes of capacity the buckets hold.
    pub(super) fn capacity_bytes(&self) -> usize {
        self.buckets
            .iter()
            .map(|v| v.capacity() * std::mem::size_of::<(u64, u32)>())
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;

    proptest! {
        /// Against `std`'s binary heap: under monotone pushes (each at or above the last
        /// pop), the pops come out with the same priorities, in the same order, and the same
        /// multiset of vertices per priority.
        #[test]
        fn pops_in_the_order_of_a_binary_heap(
            ops in proptest::collection::vec((0u64..1 << 40, 0u32..1000, 0u8..3), 1..500)
        ) {
            let mut radix = RadixQueue::default();
            let mut heap = BinaryHeap::new();
            let mut last = 0;
            let (mut got, mut want) = (Vec::new(), Vec::new());
            for (step, vertex, op) in ops {
                if op == 0 {
                    let a = radix.pop();
                    let b = heap.pop().map(|Reverse(e)| e);
                    prop_assert_eq!(a.map(|e| e.0), b.map(|e: (u64, u32)| e.0));
                    if let (Some(a), Some(b)) = (a, b) {
                        last = a.0;
                        got.push(a);
                        want.push(b);
                    }
                } else {
                    // At or above the last pop, by a step of any size (bits differing
                    // anywhere in 40).
                    let p = last + step % (1 << (step % 41));
                    radix.push(p, vertex);
                    heap.push(Reverse((p, vertex)));
                }
            }
            while let Some(b) = heap.pop() {
                got.push(radix.pop().expect("as many entries as the heap"));
                want.push(b.0);
            }
            prop_assert_eq!(radix.pop(), None);
            // Equal priorities may come out in either order.
            got.sort_unstable();
            want.sort_unstable();
            prop_assert_eq!(got, want);
        }
    }

    /// A push below the last pop (a sum rounded an ulp under) is queued at the last pop's
    /// priority, so it comes out next rather than breaking the buckets.
    #[test]
    fn a_push_below_the_last_pop_comes_out_at_it() {
        let mut q = RadixQueue::default();
        q.push(100, 1);
        q.push(200, 2);
        assert_eq!(q.pop(), Some((100, 1)));
        q.push(99, 3);
        assert_eq!(q.pop(), Some((100, 3)));
        assert_eq!(q.pop(), Some((200, 2)));
        assert_eq!(q.pop(), None);
        assert!(q.capacity_bytes() >= 16);
    }
}
