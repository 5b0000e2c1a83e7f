//! Class keys interned to dense ids in constant space each, compared exactly.
//!
//! A key is an integer vector with one entry per singularity component; on a map with 16 000
//! holes a path's key has hundreds of non-zero entries, and a search meets thousands of keys.
//! Storing each key's entries would make the bytes per search state grow with the number of
//! components. Here a key is stored as where it was first reached from: its parent key and the
//! edge delta added (a pool slot of the edge memo), plus a 64-bit *fingerprint*, a linear
//! function of the key,
//!
//! fp(K) = Σ_c K_c · r_c  (mod 2⁶⁴),  r_c pseudo-random per component,
//!
//! so fp(parent + δ) = fp(parent) + fp(δ): one addition per new key, whatever the key's
//! length. Keys are looked up by fingerprint, and a fingerprint match is *verified* exactly
//! (the two keys' entries compared, walking both origin chains to their common ancestor),
//! so distinct keys are never merged even if fingerprints collide: a collision only costs a
//! second key with the same fingerprint (and a walk when it is looked up). Recent transitions
//! "key + slot → key" are cached, so the common relaxation reads one table entry.
//!
//! Bytes per key: its fingerprint (8), origin (8), a slot in the fingerprint table (5 to 12
//! with the table's load); plus bounded transition tables. A key's origin names its delta by
//! its edge-memo slot: the delta's entries stay in the memo, which holds them once for every
//! search ([`DeltaEntries`]). See [`KeySpace::bytes`].

use crate::edge_keys::EdgeCrossing;
use hashbrown::HashTable;
use rustc_hash::FxHashMap;

/// Where the entries of the deltas a key space is fed live, by slot: the edge memo's pool
/// ([`crate::edge_keys::EdgeKeys`]). A slot's entries must not change while a key space
/// that met it is in use (the memo only grows during a search).
pub(crate) trait DeltaEntries {
    /// The crossings of delta slot `slot` (any order; a component may repeat).
    fn entries(&self, slot: u32) -> &[EdgeCrossing];
}

/// No key (the zero key's parent).
const NONE: u32 = u32::MAX;

/// The keys seen by one enumeration.
#[derive(Debug)]
pub(crate) struct KeySpace {
    /// Per key id, its fingerprint (masked by `mask`).
    prints: Vec<u64>,
    /// Per key id: the key it was first reached from and the edge-memo slot of the delta
    /// added ([`DeltaEntries`]); (`NONE`, `NONE`) for the zero key, id 0.
    origin: Vec<(u32, u32)>,
    /// Key ids, hashed by fingerprint.
    ids: HashTable<u32>,
    /// (key id, delta slot of the edge memo) → the key reached, for the first
    /// [`DENSE_KEYS`] keys and [`DENSE_SLOTS`] slots: a flat table (index key · DENSE_SLOTS
    /// + slot, `u32::MAX` unknown), one read on the search's crossing edges.
    near: Vec<u32>,
    /// The other transitions, cached direct-mapped ([`Transition`] entries, the slot chosen
    /// by hashing (key, slot)): a bounded cache, not a memo, since on a map with thousands
    /// of holes nearly every (key, slot) pair is met once and a memo of them all would be the
    /// largest thing the search holds. A miss costs a fingerprint lookup.
    cache: Vec<Transition>,
    /// The fingerprint bits kept: all 64, fewer in tests that force collisions.
    mask: u64,
    /// Scratch for [`KeySpace::equal_to_sum`]: component → summed count.
    scratch: FxHashMap<u32, i64>,
}

/// Keys and delta slots whose transitions live in the flat table (the common case: a few
/// keys, a few distinct edge deltas). 1 024 keys × 32 slots × 4 bytes = 128 KiB at most.
const DENSE_KEYS: u32 = 1 << 10;
/// See [`DENSE_KEYS`].
const DENSE_SLOTS: u32 = 32;

/// Bytes one key takes: fingerprint, origin, and its slot in the fingerprint table (4-byte
/// id and a control byte, at the table's lowest load of 7/16).
const BYTES_PER_KEY: usize = 8 + 8 + 12;

/// One cached transition: key + slot → to.
#[derive(Debug, Clone, Copy)]
struct Transition {
    key: u32,
    slot: u32,
    to: u32,
}

/// An empty cache entry.
const EMPTY: Transition = Transition {
    key: NONE,
    slot: NONE,
    to: NONE,
};

/// The transition cache grows with the keys (one to two entries per key, by doubling), up
/// to this many entries (2²⁰ × 12 bytes = 12 MiB).
const MAX_CACHE: usize = 1 << 20;

/// The transition cache's first size.
const MIN_CACHE: usize = 1 << 8;

/// Component `c`'s pseudo-random weight r_c: two rounds of SplitMix64 (a bijection of the
/// 64-bit integers with good avalanche), so distinct components get unrelated weights.
fn weight(c: u32) -> u64 {
    fn mix(mut z: u64) -> u64 {
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    mix(mix(u64::from(c)) ^ 0xD1B5_4A32_D192_ED03)
}

/// The fingerprint of a delta's entries: linear, so a component that repeats adds up.
fn fingerprint(entries: &[EdgeCrossing]) -> u64 {
    entries.iter().fold(0u64, |acc, x| {
        // n as a 64-bit two's-complement integer: the sum is linear modulo 2⁶⁴.
        acc.wrapping_add(weight(x.component).wrapping_mul(i64::from(x.delta).cast_unsigned()))
    })
}

/// The cache entry of (key, slot) in a cache of `len` entries (a power of two).
#[inline]
fn cache_index(key: u32, slot: u32, len: usize) -> usize {
    let h = (u64::from(key) << 32 | u64::from(slot)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    (h >> 32) as usize & (len - 1)
}

/// The table hash of a fingerprint (already well mixed; the table reads its top bits for
/// control bytes and low bits for the bucket).
#[inline]
fn hash_of(fp: u64) -> u64 {
    fp
}

impl KeySpace {
    /// A space holding only the zero key, id 0.
    pub(crate) fn new() -> Self {
        Self::with_fingerprint_bits(64)
    }

    /// Like [`KeySpace::new`], keeping only the low `bits` bits of each fingerprint: with few
    /// bits distinct keys collide often, which tests use to check that collisions are
    /// resolved exactly.
    pub(crate) fn with_fingerprint_bits(bits: u32) -> Self {
        let mask = if bits >= 64 {
            u64::MAX
        } else {
            (1u64 << bits) - 1
        };
        let mut s = Self {
            prints: vec![0],
            origin: vec![(NONE, NONE)],
            ids: HashTable::new(),
            near: Vec::new(),
            cache: Vec::new(),
            mask,
            scratch: FxHashMap::default(),
        };
        s.ids.insert_unique(hash_of(0), 0, |_| hash_of(0));
        s
    }

    /// Number of keys.
    pub(crate) fn len(&self) -> usize {
        self.prints.len()
    }

    /// Approximate bytes held: per key its fingerprint, origin and table slot, and the
    /// transition tables (bounded). None of it depends on the number of components, nor on
    /// how many a delta crosses (its entries stay with their source, [`DeltaEntries`]).
    pub(crate) fn bytes(&self) -> usize {
        self.prints.len() * BYTES_PER_KEY
            + self.cache.len() * std::mem::size_of::<Transition>()
            + self.near.len() * 4
    }

    /// The key reached from `key` over an edge whose delta is entry `slot` of `src` (the
    /// edge memo).
    #[inline]
    pub(crate) fn next(&mut self, key: u32, slot: u32, src: &impl DeltaEntries) -> u32 {
        let known = if key < DENSE_KEYS && slot < DENSE_SLOTS {
            self.near
                .get((key * DENSE_SLOTS + slot) as usize)
                .copied()
                .filter(|&k| k != u32::MAX)
        } else if self.cache.is_empty() {
            None
        } else {
            let t = self.cache[cache_index(key, slot, self.cache.len())];
            (t.key == key && t.slot == slot).then_some(t.to)
        };
        match known {
            Some(k) => k,
            None => self.add_transition(key, slot, src),
        }
    }

    #[cold]
    #[inline(never)]
    fn add_transition(&mut self, key: u32, slot: u32, src: &impl DeltaEntries) -> u32 {
        let id = self.sum(key, slot, src);
        if key < DENSE_KEYS && slot < DENSE_SLOTS {
            let i = (key * DENSE_SLOTS + slot) as usize;
            if self.near.len() <= i {
                self.near
                    .resize((key as usize + 1) * DENSE_SLOTS as usize, u32::MAX);
            }
            self.near[i] = id;
        } else {
            let want = self
                .prints
                .len()
                .next_power_of_two()
                .clamp(MIN_CACHE, MAX_CACHE);
            if self.cache.len() < want {
                // Regrown empty: the cache only saves work, it never decides a key.
                self.cache.clear();
                self.cache.resize(want, EMPTY);
            }
            let i = cache_index(key, slot, self.cache.len());
            self.cache[i] = Transition { key, slot, to: id };
        }
        id
    }

    /// The id of key `key` + the delta of slot `slot` (its entries in `src`), interned.
    fn sum(&mut self, key: u32, slot: u32, src: &impl DeltaEntries) -> u32 {
        let entries = src.entries(slot);
        let dfp = fingerprint(entries);
        // A delta whose entries cancel (fingerprint 0, then checked exactly) leaves the key.
        if dfp == 0 && cancels(entries) {
            return key;
        }
        let fp = self.prints[key as usize].wrapping_add(dfp) & self.mask;
        let h = hash_of(fp);
        let candidates: Vec<u32> = self
            .ids
            .iter_hash(h)
            .copied()
            .filter(|&id| self.prints[id as usize] == fp)
            .collect();
        for id in candidates {
            if self.origin[id as usize] == (key, slot) || self.equal_to_sum(id, key, slot, src) {
                return id;
            }
        }
        let id = u32::try_from(self.prints.len()).unwrap_or(NONE);
        self.prints.push(fp);
        self.origin.push((key, slot));
        let prints = &self.prints;
        self.ids
            .insert_unique(h, id, |&i| hash_of(prints[i as usize]));
        id
    }

    /// Whether key `a` equals key `b` + the delta of slot `d`, exactly: the deltas on the
    /// origin chains of `a` and `b` up to their common ancestor, summed (+ for `a`'s side, −
    /// for `b`'s and for `d`), must cancel. Parents have smaller ids than their children, so
    /// walking up from the larger id meets the common ancestor.
    fn equal_to_sum(&mut self, a: u32, b: u32, d: u32, src: &impl DeltaEntries) -> bool {
        let Self {
            origin, scratch, ..
        } = self;
        scratch.clear();
        let mut add = |d: u32, sign: i64| {
            for x in src.entries(d) {
                *scratch.entry(x.component).or_insert(0) += sign * i64::from(x.delta);
            }
        };
        add(d, -1);
        let (mut a, mut b) = (a, b);
        while a != b {
            if a > b {
                let (p, da) = origin[a as usize];
                add(da, 1);
                a = p;
            } else {
                let (p, db) = origin[b as usize];
                add(db, -1);
                b = p;
            }
        }
        scratch.values().all(|&n| n == 0)
    }

    /// The key with id `key` as a dense vector of `m` entries (its origin chain summed, the
    /// deltas' entries read from `src`).
    pub(crate) fn dense(&self, key: u32, m: usize, src: &impl DeltaEntries) -> Vec<i64> {
        let mut out = vec![0i64; m];
        let mut k = key;
        while k != 0 && k != NONE {
            let (p, d) = self.origin[k as usize];
            for x in src.entries(d) {
                out[x.component as usize] += i64::from(x.delta);
            }
            k = p;
        }
        out
    }
}

/// Whether the entries sum to zero on every component (a delta that leaves the key).
fn cancels(entries: &[EdgeCrossing]) -> bool {
    let mut v: Vec<(u32, i64)> = entries
        .iter()
        .map(|c| (c.component, i64::from(c.delta)))
        .collect();
    v.sort_unstable_by_key(|&(c, _)| c);
    v.chunk_by(|a, b| a.0 == b.0)
        .all(|run| run.iter().map(|&(_, n)| n).sum::<i64>() == 0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    fn c(component: usize, delta: i32) -> EdgeCrossing {
        EdgeCrossing {
            component: u32::try_from(component).unwrap(),
            delta,
        }
    }

    /// Deltas by slot, as the edge memo's pool holds them.
    struct Slots(BTreeMap<u32, Vec<EdgeCrossing>>);

    impl DeltaEntries for Slots {
        fn entries(&self, slot: u32) -> &[EdgeCrossing] {
            self.0.get(&slot).map_or(&[], Vec::as_slice)
        }
    }

    fn slots(list: &[(u32, &[EdgeCrossing])]) -> Slots {
        Slots(list.iter().map(|(s, d)| (*s, d.to_vec())).collect())
    }

    /// Equal keys interned once whatever the order of the crossings that built them, and the
    /// dense form is the sum of the deltas along the way.
    #[test]
    fn keys_add_like_dense_vectors_and_intern_once() {
        let src = slots(&[
            (7, &[c(5, 1), c(2, -1)]),
            (3, &[c(5, -1)]),
            (9, &[c(2, -1)]),
            (4, &[c(2, 1)]),
            (40, &[c(1, 2), c(1, -2)]),
        ]);
        let mut s = KeySpace::new();
        let a = s.next(0, 7, &src);
        let b = s.next(a, 3, &src);
        assert_eq!(s.dense(b, 8, &src), vec![0, 0, -1, 0, 0, 0, 0, 0]);
        // The same key by another route: component 2 first, then nothing on 5.
        let x = s.next(0, 9, &src);
        assert_eq!(x, b);
        // Back to zero: the zero key, id 0.
        let z = s.next(b, 4, &src);
        assert_eq!(z, 0);
        // The transition is memoised: with the slot's entries gone it is still known.
        assert_eq!(s.next(0, 7, &slots(&[])), a);
        // A delta whose crossings cancel leaves the key as it is.
        assert_eq!(s.next(a, 40, &src), a);
        assert_eq!(s.len(), 3);
    }

    /// The key space's bytes do not grow with the number of components a delta crosses (its
    /// entries stay with their source, the edge memo): the same walk over deltas of 1 and of
    /// 5 000 entries takes the same bytes, and gives keys of those sizes.
    #[test]
    fn bytes_do_not_grow_with_the_entries_of_a_delta() {
        let walk = |width: usize| {
            let src = Slots(
                (0..50u32)
                    .map(|slot| {
                        let d = (0..width).map(|j| c(j * 50 + slot as usize, 1)).collect();
                        (slot, d)
                    })
                    .collect(),
            );
            let mut s = KeySpace::new();
            let mut key = 0;
            for slot in 0..50 {
                key = s.next(key, slot, &src);
            }
            let dense = s.dense(key, width * 50, &src);
            assert!(dense.iter().all(|&n| n == 1), "width {width}");
            (s.len(), s.bytes())
        };
        assert_eq!(walk(1), walk(5000));
    }

    /// Fingerprints are only a lookup aid: with 2-bit fingerprints nearly every pair of keys
    /// collides, and interning must still give equal ids exactly to equal keys. Random walks
    /// over random deltas are checked against keys kept in full (a `BTreeMap` per key, the
    /// obvious representation), both ways: same id ⇔ same entries.
    #[test]
    fn colliding_fingerprints_never_merge_distinct_keys() {
        let mut rng = 0x2545_F491_4F6C_DD1Du64;
        let mut next = move || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            rng
        };
        for bits in [1, 2, 4, 64] {
            let mut s = KeySpace::with_fingerprint_bits(bits);
            // 40 slots, each a fixed delta over 6 components.
            let slots: Vec<Vec<EdgeCrossing>> = (0..40)
                .map(|_| {
                    (0..=next() % 3)
                        .map(|_| c((next() % 6) as usize, (next() % 5) as i32 - 2))
                        .collect()
                })
                .collect();
            let src = Slots((0u32..).zip(slots.iter().cloned()).collect());
            let mut full: Vec<BTreeMap<usize, i64>> = vec![BTreeMap::new()];
            let mut by_id: BTreeMap<u32, BTreeMap<usize, i64>> = BTreeMap::new();
            by_id.insert(0, BTreeMap::new());
            let mut ids = vec![0u32];
            for _ in 0..4000 {
                let i = usize::try_from(next() % ids.len() as u64).unwrap();
                let slot = (next() % 40) as u32;
                let id = s.next(ids[i], slot, &src);
                let mut key = full[i].clone();
                for x in &slots[slot as usize] {
                    *key.entry(x.component as usize).or_insert(0) += i64::from(x.delta);
                }
                key.retain(|_, n| *n != 0);
                if let Some(k) = by_id.get(&id) {
                    assert_eq!(k, &key, "{bits} bits: id {id} names two keys");
                } else {
                    assert!(
                        !by_id.values().any(|k| k == &key),
                        "{bits} bits: one key under two ids"
                    );
                    by_id.insert(id, key.clone());
                }
                let dense = s.dense(id, 6, &src);
                for (comp, n) in dense.iter().enumerate() {
                    assert_eq!(*n, key.get(&comp).copied().unwrap_or(0));
                }
                full.push(key);
                ids.push(id);
            }
            assert_eq!(s.len(), by_id.len());
        }
    }
}
