//! Class keys interned to dense ids, stored sparsely: a key is the sorted list of its
//! non-zero entries, so its size is the number of components the path crossed the spanning
//! chains of a different number of times, not the number of components (a map with 16 000
//! holes has 16 000 components; a path's key has a few dozen non-zero entries). The
//! "key + edge delta → key" transitions are memoised per (key, delta) pair.

use chi_core::prelude::Crossing;
use rustc_hash::FxHashMap;

/// A key's non-zero entries: (component, count), ascending by component.
pub(crate) type SparseKey = Box<[(u32, i32)]>;

/// The keys seen by one enumeration.
#[derive(Debug, Default)]
pub(crate) struct KeySpace {
    /// Per key id, its entries.
    table: Vec<SparseKey>,
    /// Key → id.
    ids: FxHashMap<SparseKey, u32>,
    /// (key id, delta slot of the edge memo) → the key reached, for the first
    /// [`DENSE_KEYS`] keys and [`DENSE_SLOTS`] slots: a flat table (index key · DENSE_SLOTS
    /// + slot, `u32::MAX` unknown), one read on the search's crossing edges.
    near: Vec<u32>,
    /// The other transitions.
    transitions: FxHashMap<(u32, u32), u32>,
    /// Entries stored over all keys (for the byte count).
    entries: usize,
}

/// Keys and delta slots whose transitions live in the flat table (the common case: a few
/// keys, a few distinct edge deltas).
const DENSE_KEYS: u32 = 1 << 16;
/// See [`DENSE_KEYS`].
const DENSE_SLOTS: u32 = 32;

/// Bytes one key takes besides its entries: its box in the table and in the map, the map's
/// slot.
const BYTES_PER_KEY: usize = 2 * 16 + 8;

/// Bytes one memoised transition takes (its map slot).
const BYTES_PER_TRANSITION: usize = 16;

impl KeySpace {
    /// A space holding only the zero key, id 0.
    pub(crate) fn new() -> Self {
        let mut s = Self::default();
        s.intern(Box::new([]));
        s
    }

    /// Number of keys.
    pub(crate) fn len(&self) -> usize {
        self.table.len()
    }

    /// Approximate bytes held.
    pub(crate) fn bytes(&self) -> usize {
        self.table.len() * BYTES_PER_KEY
            + self.entries * 2 * std::mem::size_of::<(u32, i32)>()
            + self.transitions.len() * BYTES_PER_TRANSITION
            + self.near.len() * 4
    }

    fn intern(&mut self, k: SparseKey) -> u32 {
        if let Some(&id) = self.ids.get(&k) {
            return id;
        }
        let id = u32::try_from(self.table.len()).unwrap_or(u32::MAX);
        self.entries += k.len();
        self.table.push(k.clone());
        self.ids.insert(k, id);
        id
    }

    /// The key reached from `key` over an edge whose delta is pool entry `slot` of the edge
    /// memo, with crossings `crossings`.
    #[inline]
    pub(crate) fn next(&mut self, key: u32, slot: u32, crossings: &[Crossing]) -> u32 {
        let known = if key < DENSE_KEYS && slot < DENSE_SLOTS {
            self.near
                .get((key * DENSE_SLOTS + slot) as usize)
                .copied()
                .filter(|&k| k != u32::MAX)
        } else {
            self.transitions.get(&(key, slot)).copied()
        };
        match known {
            Some(k) => k,
            None => self.add_transition(key, slot, crossings),
        }
    }

    #[cold]
    #[inline(never)]
    fn add_transition(&mut self, key: u32, slot: u32, crossings: &[Crossing]) -> u32 {
        let k = add(&self.table[key as usize], crossings);
        let id = self.intern(k);
        if key < DENSE_KEYS && slot < DENSE_SLOTS {
            let i = (key * DENSE_SLOTS + slot) as usize;
            if self.near.len() <= i {
                self.near
                    .resize((key as usize + 1) * DENSE_SLOTS as usize, u32::MAX);
            }
            self.near[i] = id;
        } else {
            self.transitions.insert((key, slot), id);
        }
        id
    }

    /// The key with id `key` as a dense vector of `m` entries.
    pub(crate) fn dense(&self, key: u32, m: usize) -> Vec<i64> {
        let mut out = vec![0i64; m];
        for &(c, n) in &self.table[key as usize] {
            out[c as usize] = i64::from(n);
        }
        out
    }
}

/// `key` plus the crossings (summed per component), as a sparse key: zero entries dropped.
fn add(key: &[(u32, i32)], crossings: &[Crossing]) -> SparseKey {
    let mut delta: Vec<(u32, i32)> = crossings
        .iter()
        .map(|c| (u32::try_from(c.component).unwrap_or(u32::MAX), c.delta))
        .collect();
    delta.sort_unstable_by_key(|&(c, _)| c);
    let mut out: Vec<(u32, i32)> = Vec::with_capacity(key.len() + delta.len());
    let (mut i, mut j) = (0, 0);
    while i < key.len() || j < delta.len() {
        let next = match (key.get(i), delta.get(j)) {
            (Some(&a), Some(&b)) if a.0 < b.0 => {
                i += 1;
                a
            }
            (Some(&a), Some(&b)) if b.0 < a.0 => {
                j += 1;
                b
            }
            (Some(&a), Some(&b)) => {
                i += 1;
                j += 1;
                (a.0, a.1 + b.1)
            }
            (Some(&a), None) => {
                i += 1;
                a
            }
            (None, Some(&b)) => {
                j += 1;
                b
            }
            (None, None) => unreachable!("the loop runs while either list has entries"),
        };
        match out.last_mut() {
            Some(last) if last.0 == next.0 => last.1 += next.1,
            _ => out.push(next),
        }
    }
    out.retain(|&(_, n)| n != 0);
    out.into_boxed_slice()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(component: usize, delta: i32) -> Crossing {
        Crossing { component, delta }
    }

    /// Sparse addition against dense vectors, and equal keys interned once whatever the
    /// order of the crossings that built them.
    #[test]
    fn sparse_keys_add_like_dense_ones_and_intern_once() {
        let mut s = KeySpace::new();
        let a = s.next(0, 7, &[c(5, 1), c(2, -1)]);
        let b = s.next(a, 3, &[c(5, -1)]);
        assert_eq!(s.dense(b, 8), vec![0, 0, -1, 0, 0, 0, 0, 0]);
        // The same key by another route: component 2 first, then nothing on 5.
        let x = s.next(0, 9, &[c(2, -1)]);
        assert_eq!(x, b);
        // Back to zero: the zero key, id 0.
        let z = s.next(b, 4, &[c(2, 1)]);
        assert_eq!(z, 0);
        assert_eq!(s.next(0, 7, &[]), a, "the transition is memoised");
        assert_eq!(
            add(&[(1, 2), (4, -1)], &[c(4, 1), c(1, 1), c(1, -3)]).as_ref(),
            &[]
        );
    }
}
