//! Where the enumerator keeps each (vertex, key) state's id and best cost.
//!
//! * [`DenseRows`]: each key id owns a row of state slots and costs over all vertices, so the
//!   common relaxation (a neighbour already closed or as cheap) is one array read next to the
//!   neighbours' entries. Fast, and right while keys × vertices is small (16³ to 64³ with
//!   tens of keys).
//! * [`SparseStates`]: a hash table from (key, vertex) to state id, costs per state: memory
//!   grows with the states the search creates, whatever the number of keys or vertices (a
//!   512² map whose paths see a thousand keys; a 62-million-cell voxel map).
//!
//! The enumerator starts dense when one row fits [`DENSE_BUDGET`] and moves its states to the
//! sparse table the first time the rows would outgrow it ([`SparseStates::from_dense`]). A
//! sparse search that comes to cover a large part of the graph moves back to rows once they
//! take no more than four times the table's bytes ([`DenseRows::from_sparse`]); results do not
//! depend on which one holds them.

use hashbrown::HashTable;

/// One search state (vertex, class key) and the state it was reached from.
#[derive(Debug, Clone, Copy)]
pub(crate) struct State {
    pub(crate) parent: u32,
    pub(crate) vertex: u32,
    pub(crate) key: u32,
}

/// The cost recorded for a closed (expanded) state: no relaxation can beat it.
pub(crate) const CLOSED: f64 = f64::NEG_INFINITY;

/// No state.
pub(crate) const NONE: u32 = u32::MAX;

/// The most bytes the dense rows may take (also at most a quarter of the query's byte cap):
/// 32 MiB, a few keys' rows on a 512² map, tens of them on 16³–32³ lattices.
pub const DENSE_BUDGET: usize = 32 << 20;

/// Bytes per vertex of one key's dense row (state slot and best cost).
pub(crate) const BYTES_PER_ROW_VERTEX: usize = 12;

/// Bytes one state takes in the sparse table besides its slot in the index: its cost.
pub(crate) const BYTES_PER_SPARSE_STATE: usize = 8;

/// Bytes one slot of the sparse index takes: a 4-byte state id and a control byte. The
/// (key, vertex) it stands for is read from the state's record, not stored again.
pub(crate) const BYTES_PER_INDEX_SLOT: usize = 5;

/// Where a (key, vertex) pair was found: read its cost first (the common relaxation stops
/// there), its state id only when needed.
pub(crate) trait Probe: Copy {
    /// The best cost: ∞ if there is no state, [`CLOSED`] once expanded.
    fn cost(self) -> f64;
}

/// The operations the relaxation loop needs, for both stores.
pub(crate) trait StateStore {
    /// A located (key, vertex) pair.
    type At: Probe;
    /// A key, located once for all the vertices the loop probes under it.
    type Row: Copy;
    /// Locates key `key`.
    fn row(&self, key: u32) -> Self::Row;
    /// Locates (key, v) in the row of its key; `states` are the search's state records.
    fn probe_row(&self, row: Self::Row, v: usize, states: &[State]) -> Self::At;
    /// Locates (key, v).
    #[inline]
    fn probe(&self, key: u32, v: usize, states: &[State]) -> Self::At {
        self.probe_row(self.row(key), v, states)
    }
    /// The state id at a probe (`NONE` if there is none).
    fn slot(&self, at: Self::At) -> u32;
    /// The state of (key, v) and its best cost: (`NONE`, ∞) if there is none, cost
    /// [`CLOSED`] once expanded.
    fn get(&self, key: u32, v: usize, states: &[State]) -> (u32, f64) {
        let at = self.probe(key, v, states);
        (self.slot(at), at.cost())
    }
    /// Records a new state `s` for (key, v) at cost g; `states` holds its record already.
    fn insert(&mut self, key: u32, v: usize, s: u32, g: f64, states: &[State]);
    /// Lowers the cost of state `s` = (key, v).
    fn improve(&mut self, key: u32, v: usize, s: u32, g: f64);
    /// Records a new state `s` at probe `at` (of (key, v)) at cost g; `states` holds its
    /// record already.
    fn insert_at(&mut self, at: Self::At, key: u32, v: usize, s: u32, g: f64, states: &[State]);
    /// Lowers the cost of state `s` at probe `at`.
    fn improve_at(&mut self, at: Self::At, s: u32, g: f64);
}

/// Dense rows: index key · V + v.
#[derive(Debug, Default)]
pub(crate) struct DenseRows {
    pub(crate) slots: Vec<u32>,
    pub(crate) costs: Vec<f64>,
    pub(crate) nv: usize,
    /// The bytes these rows may grow to, when set by [`DenseRows::from_sparse`] (the
    /// query's budget otherwise).
    pub(crate) budget: Option<usize>,
}

impl DenseRows {
    /// The states of the sparse table moved to rows for `keys` keys over `nv` vertices,
    /// which may then grow to `budget` bytes.
    pub(crate) fn from_sparse(
        sparse: &SparseStates,
        states: &[State],
        keys: usize,
        nv: usize,
        budget: usize,
    ) -> Self {
        let n = keys * nv;
        let mut rows = Self {
            slots: vec![NONE; n],
            costs: vec![f64::INFINITY; n],
            nv,
            budget: Some(budget),
        };
        for (id, st) in states.iter().enumerate() {
            let i = st.key as usize * nv + st.vertex as usize;
            rows.slots[i] = u32::try_from(id).unwrap_or(NONE);
            rows.costs[i] = sparse.costs[id];
        }
        rows
    }

    /// Whether rows for `keys` keys fit `budget` bytes.
    pub(crate) fn fits(&self, keys: usize, budget: usize) -> bool {
        keys.saturating_mul(self.nv)
            .saturating_mul(BYTES_PER_ROW_VERTEX)
            <= budget
    }

    /// Rows for `keys` keys, if they fit `budget` bytes.
    pub(crate) fn grow(&mut self, keys: usize, budget: usize) -> bool {
        if !self.fits(keys, budget) {
            return false;
        }
        let n = keys * self.nv;
        if self.slots.len() < n {
            self.slots.resize(n, NONE);
            self.costs.resize(n, f64::INFINITY);
        }
        true
    }

    /// Bytes held by the rows in use.
    pub(crate) fn bytes(&self) -> usize {
        self.slots.len() * BYTES_PER_ROW_VERTEX
    }

    /// Whether key `key` has its row.
    #[inline]
    pub(crate) fn has_row(&self, key: u32) -> bool {
        (key as usize + 1) * self.nv <= self.slots.len()
    }
}

/// A dense probe: the row index and the cost read there.
#[derive(Clone, Copy)]
pub(crate) struct DenseAt(usize, f64);

impl Probe for DenseAt {
    #[inline]
    fn cost(self) -> f64 {
        self.1
    }
}

/// A sparse probe: the state and its cost, from one hash lookup.
#[derive(Clone, Copy)]
pub(crate) struct SparseAt(u32, f64);

impl Probe for SparseAt {
    #[inline]
    fn cost(self) -> f64 {
        self.1
    }
}

impl StateStore for DenseRows {
    type At = DenseAt;
    type Row = usize;
    #[inline]
    fn row(&self, key: u32) -> usize {
        key as usize * self.nv
    }
    #[inline]
    fn probe_row(&self, row: usize, v: usize, _states: &[State]) -> DenseAt {
        let i = row + v;
        DenseAt(i, self.costs[i])
    }
    #[inline]
    fn slot(&self, at: DenseAt) -> u32 {
        self.slots[at.0]
    }
    #[inline]
    fn insert(&mut self, key: u32, v: usize, s: u32, g: f64, _states: &[State]) {
        let i = key as usize * self.nv + v;
        self.slots[i] = s;
        self.costs[i] = g;
    }
    #[inline]
    fn improve(&mut self, key: u32, v: usize, _s: u32, g: f64) {
        self.costs[key as usize * self.nv + v] = g;
    }
    #[inline]
    fn insert_at(&mut self, at: DenseAt, _key: u32, _v: usize, s: u32, g: f64, _states: &[State]) {
        self.slots[at.0] = s;
        self.costs[at.0] = g;
    }
    #[inline]
    fn improve_at(&mut self, at: DenseAt, _s: u32, g: f64) {
        self.costs[at.0] = g;
    }
}

/// The sparse table: (key, vertex) → state id, and each state's best cost. The index holds
/// state ids only, hashed by their (key, vertex) read from the state records.
#[derive(Debug, Default)]
pub(crate) struct SparseStates {
    index: HashTable<u32>,
    /// Per state id, its best cost ([`CLOSED`] once expanded).
    pub(crate) costs: Vec<f64>,
}

/// The index hash of (key, vertex): a folded 128-bit multiply, so that both halves reach
/// the low bits (the bucket) and the high bits (the control byte).
#[inline]
fn hash(key: u32, v: usize) -> u64 {
    let x = (u64::from(key) << 32) | v as u64;
    let m = u128::from(x ^ 0x243F_6A88_85A3_08D3) * 0x9E37_79B9_7F4A_7C15;
    #[expect(
        clippy::cast_possible_truncation,
        reason = "the product's halves folded into 64 bits"
    )]
    let h = (m as u64) ^ ((m >> 64) as u64);
    h
}

/// The index hash of the state with id `s`.
#[inline]
fn hash_state(states: &[State], s: u32) -> u64 {
    let st = &states[s as usize];
    hash(st.key, st.vertex as usize)
}

impl SparseStates {
    /// The states of the dense rows, moved.
    pub(crate) fn from_dense(rows: &DenseRows, states: &[State]) -> Self {
        let mut s = Self {
            index: HashTable::with_capacity(states.len()),
            costs: Vec::with_capacity(states.len()),
        };
        for (id, st) in states.iter().enumerate() {
            let (key, v) = (st.key, st.vertex as usize);
            let (_, g) = rows.get(key, v, states);
            s.costs.push(g);
            let id = u32::try_from(id).unwrap_or(NONE);
            s.index
                .insert_unique(hash(key, v), id, |&i| hash_state(states, i));
        }
        s
    }

    /// Bytes held: the index at its capacity and the costs.
    pub(crate) fn bytes(&self) -> usize {
        self.index.capacity() * BYTES_PER_INDEX_SLOT
            + self.costs.capacity() * BYTES_PER_SPARSE_STATE
    }

    /// Marks state `s` expanded.
    #[inline]
    pub(crate) fn close(&mut self, s: u32) {
        self.costs[s as usize] = CLOSED;
    }
}

impl StateStore for SparseStates {
    type At = SparseAt;
    type Row = u32;
    #[inline]
    fn row(&self, key: u32) -> u32 {
        key
    }
    #[inline]
    fn probe_row(&self, key: u32, v: usize, states: &[State]) -> SparseAt {
        let found = self.index.find(hash(key, v), |&s| {
            let st = &states[s as usize];
            st.key == key && st.vertex as usize == v
        });
        match found {
            Some(&s) => SparseAt(s, self.costs[s as usize]),
            None => SparseAt(NONE, f64::INFINITY),
        }
    }
    #[inline]
    fn slot(&self, at: SparseAt) -> u32 {
        at.0
    }
    #[inline]
    fn insert(&mut self, key: u32, v: usize, s: u32, g: f64, states: &[State]) {
        self.index
            .insert_unique(hash(key, v), s, |&i| hash_state(states, i));
        debug_assert_eq!(s as usize, self.costs.len(), "state ids are dense");
        self.costs.push(g);
    }
    #[inline]
    fn improve(&mut self, _key: u32, _v: usize, s: u32, g: f64) {
        self.costs[s as usize] = g;
    }
    #[inline]
    fn insert_at(&mut self, _at: SparseAt, key: u32, v: usize, s: u32, g: f64, states: &[State]) {
        self.insert(key, v, s, g, states);
    }
    #[inline]
    fn improve_at(&mut self, _at: SparseAt, s: u32, g: f64) {
        self.costs[s as usize] = g;
    }
}
