//! Where the enumerator keeps each (vertex, key) state's id and best cost.
//!
//! * [`DenseRows`]: each key id owns a row of state slots and costs over all vertices, cut
//!   into pages (the whole row on graphs of up to 64 Ki vertices, 64 vertices a page above,
//!   found through blocks of page numbers) that take memory only once a state falls in
//!   them, so the common relaxation (a neighbour already closed or as cheap) is a few array
//!   reads next to the neighbours' entries. Fast, and small while the search's states fill
//!   the pages they touch.
//! * [`SparseStates`]: a hash table from (key, vertex) to state id, costs per state: memory
//!   grows with the states the search creates, whatever the number of keys or vertices (a
//!   512² map whose paths see a thousand keys). Once it holds many states under few keys it
//!   keeps two mark bits per (key, vertex) in pages ([`Marks`]), which answer the probes of
//!   absent and closed states without a hash lookup.
//!
//! The enumerator starts dense when whole rows of the keys it expects fit [`DENSE_BUDGET`],
//! and moves its states to the sparse table the first time the rows would outgrow their
//! budget ([`SparseStates::from_dense`]). A sparse search moves back to rows once the pages
//! its states touch are few enough ([`DenseRows::from_sparse`]); results do not depend on
//! which one holds them.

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

/// A page of marks holds 2^`PAGE_BITS` consecutive vertices (4 Ki: 1 KiB of marks), or the
/// whole graph when it has fewer.
pub(crate) const PAGE_BITS: u32 = 12;

/// A row page holds 2^`ROW_PAGE_BITS` consecutive vertices (64: 768 bytes of slots and
/// costs; along x on a grid, so that a search's neighbourhood fills the pages it touches).
pub(crate) const ROW_PAGE_BITS: u32 = 6;

/// Graphs of up to this many vertices (64 Ki) have one row page per key: the page table
/// then costs one read that stays in L1.
pub(crate) const ONE_PAGE_VERTICES: usize = 1 << 16;

/// Paged rows find their pages through two levels: per key, a table of blocks of
/// 2^`BLOCK_PAGES_BITS` row pages (256 pages, 16 Ki vertices: 1 KiB of page numbers),
/// each made where states fall. One level — a page number per 64 vertices of every key's
/// row — took 3.9 MB a key on a 62 M-cell map, which kept searches of tens of keys there
/// in the hash table.
const BLOCK_PAGES_BITS: u32 = 8;

/// Bytes of one block of page numbers.
const BLOCK_BYTES: usize = 4 << BLOCK_PAGES_BITS;

/// The bits a vertex id of a graph of `nv` vertices takes: a page of 2^that holds them all.
fn vertex_bits(nv: usize) -> u32 {
    nv.max(1).next_power_of_two().trailing_zeros()
}

/// The distinct (key, page) pairs of `states` for pages of 2^`bits` vertices. Counted by
/// sorting one 8-byte id a state, for the count's duration: a bitset over every key's pages
/// takes keys × pages bits, which on a map with many holes is the keys × vertices shape the
/// sparse table exists to avoid (the 512² random map without the tie-break: 564 k keys ×
/// 4 096 row pages a key, a 289 MB bitset for a search capped at 64 MB, peak RSS 277 MB).
fn pages_touched(states: &[State], bits: u32) -> usize {
    touched(states, bits).len()
}

/// The distinct (key, page) ids of `states` for pages of 2^`bits` vertices (key · 2³² +
/// page), sorted.
fn touched(states: &[State], bits: u32) -> Vec<u64> {
    let mut ids: Vec<u64> = states
        .iter()
        .map(|st| (u64::from(st.key) << 32) | u64::from(st.vertex >> bits))
        .collect();
    ids.sort_unstable();
    ids.dedup();
    ids
}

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
    /// The best costs of `row`'s key by vertex, when they lie in one slice (∞ where there is
    /// no state, [`CLOSED`] once expanded): whole dense rows.
    #[inline]
    fn row_costs(&self, _row: Self::Row) -> Option<&[f64]> {
        None
    }
    /// The state id at a probe (`NONE` if there is none).
    fn slot(&self, at: Self::At) -> u32;
    /// The state of (key, v) and its best cost: (`NONE`, ∞) if there is none, cost
    /// [`CLOSED`] once expanded.
    fn get(&self, key: u32, v: usize, states: &[State]) -> (u32, f64) {
        let at = self.probe(key, v, states);
        (self.slot(at), at.cost())
    }
    /// Whether recording a state at probe `at` takes new memory beyond the state itself (a
    /// row page).
    fn needs_page(&self, at: Self::At) -> bool;
    /// Records a new state `s` for (key, v) at cost g; `states` holds its record already.
    fn insert(&mut self, key: u32, v: usize, s: u32, g: f64, states: &[State]);
    /// Records a new state `s` at probe `at` (of (key, v)) at cost g; `states` holds its
    /// record already.
    fn insert_at(&mut self, at: Self::At, key: u32, v: usize, s: u32, g: f64, states: &[State]);
    /// Lowers the cost of state `s` at probe `at`.
    fn improve_at(&mut self, at: Self::At, s: u32, g: f64);
}

/// Dense rows, in pages: each key's row over all vertices is cut into pages of
/// 2^[`ROW_PAGE_BITS`] consecutive vertex ids, and a page takes memory only once a state of
/// that key falls in it. A probe is three array reads (the key's table of blocks, the
/// block's page numbers, then the page), and memory grows with the (key, page) pairs the
/// search touches, not with keys × vertices: a search on a 7.8 M-cell voxel map whose
/// classes wind around 20 keys holds the pages around its paths only. Whole rows (one page
/// a key) are one read.
#[derive(Debug, Default)]
pub(crate) struct DenseRows {
    /// Whole rows: per key, its page's number in `slots` and `costs`, or `NONE`. Paged
    /// rows: per key, per block of its row, the block's number in `blocks`, or `NONE`.
    table: Vec<u32>,
    /// Paged rows: per block, the number of each of its pages, or `NONE`.
    blocks: Vec<u32>,
    pub(crate) slots: Vec<u32>,
    pub(crate) costs: Vec<f64>,
    nv: usize,
    /// A vertex's page in its key's row is v >> `bits`.
    bits: u32,
    /// Vertices per page: 2^`bits`, or `nv` when a key's row is one page.
    page_len: usize,
    /// Entries of `table` per key: 1 (whole rows) or the blocks of a row.
    ppk: usize,
    /// Whether a key's row is one page (whole rows).
    whole: bool,
    /// The bytes these rows may grow to, when set by [`DenseRows::from_sparse`] (the
    /// query's budget otherwise).
    pub(crate) budget: Option<usize>,
}

/// The probe of a vertex whose page is not there.
const NO_PAGE: usize = usize::MAX;

impl DenseRows {
    /// Empties the rows (keeping their capacity) for a graph of `nv` vertices, in whole rows
    /// (one page a key) when `whole` or when the graph has at most [`ONE_PAGE_VERTICES`],
    /// else in pages of 2^[`ROW_PAGE_BITS`] vertices. Whole rows spare the probe a
    /// dependent read of the page table (it is one entry a key).
    pub(crate) fn reset(&mut self, nv: usize, whole: bool) {
        self.table.clear();
        self.blocks.clear();
        self.slots.clear();
        self.costs.clear();
        self.nv = nv;
        let all = vertex_bits(nv);
        self.whole = whole || nv <= ONE_PAGE_VERTICES;
        (self.bits, self.page_len) = if self.whole {
            (all, nv.max(1))
        } else {
            (ROW_PAGE_BITS, 1 << ROW_PAGE_BITS)
        };
        self.ppk = if self.whole {
            1
        } else {
            nv.div_ceil(1 << (self.bits + BLOCK_PAGES_BITS)).max(1)
        };
        self.budget = None;
    }

    /// Entries of the table per key.
    #[inline]
    fn pages_per_key(&self) -> usize {
        self.ppk
    }

    /// The bytes rows of `keys` keys take when they hold the (key, page) pairs and
    /// (key, block) pairs `(pages, blocks)` (the tables included).
    pub(crate) fn bytes_with(&self, keys: usize, (pages, blocks): (usize, usize)) -> usize {
        let blocks = if self.whole { 0 } else { blocks };
        keys.saturating_mul(self.pages_per_key())
            .saturating_mul(4)
            .saturating_add(pages.saturating_mul(BYTES_PER_ROW_VERTEX * self.page_len))
            .saturating_add(blocks.saturating_mul(BLOCK_BYTES))
    }

    /// The distinct (key, page) and (key, block) pairs of `states`: what rows holding them
    /// would take ([`DenseRows::bytes_with`]).
    pub(crate) fn pages_of(&self, states: &[State]) -> (usize, usize) {
        let ids = touched(states, self.bits);
        // Sorted by key, then page: a block's pages are consecutive.
        let blocks = ids
            .chunk_by(|a, b| a >> BLOCK_PAGES_BITS == b >> BLOCK_PAGES_BITS)
            .count();
        (ids.len(), blocks)
    }

    /// The (pages, blocks) the rows hold.
    fn held(&self) -> (usize, usize) {
        (
            self.slots.len() / self.page_len,
            self.blocks.len() >> BLOCK_PAGES_BITS,
        )
    }

    /// The states of the sparse table moved to rows for `keys` keys over `nv` vertices (in
    /// whole rows if `whole`, see [`DenseRows::reset`]), which may then grow to `budget`
    /// bytes.
    pub(crate) fn from_sparse(
        sparse: &SparseStates,
        states: &[State],
        keys: usize,
        (nv, whole): (usize, bool),
        budget: usize,
    ) -> Self {
        let mut rows = Self::default();
        rows.reset(nv, whole);
        rows.budget = Some(budget);
        rows.grow(keys, usize::MAX);
        for (id, st) in states.iter().enumerate() {
            let id = u32::try_from(id).unwrap_or(NONE);
            rows.insert(
                st.key,
                st.vertex as usize,
                id,
                sparse.costs[id as usize],
                states,
            );
        }
        rows
    }

    /// Whether whole rows (every page) for `keys` keys would fit `budget` bytes.
    pub(crate) fn fits(&self, keys: usize, budget: usize) -> bool {
        Self::whole_bytes(self.nv, keys) <= budget
    }

    /// The bytes whole rows of `keys` keys over `nv` vertices take (one page and one page
    /// table entry a key).
    pub(crate) fn whole_bytes(nv: usize, keys: usize) -> usize {
        keys.saturating_mul(nv)
            .saturating_mul(BYTES_PER_ROW_VERTEX)
            .saturating_add(keys.saturating_mul(4))
    }

    /// Page tables for `keys` keys, if they fit `budget` bytes beside the pages held.
    pub(crate) fn grow(&mut self, keys: usize, budget: usize) -> bool {
        let n = keys.saturating_mul(self.pages_per_key());
        if self.table.len() >= n {
            return true;
        }
        if self.bytes_with(keys, self.held()) > budget {
            return false;
        }
        self.table.resize(n, NONE);
        true
    }

    /// Whether one more page (and the block of page numbers it may need) fits `budget`
    /// bytes.
    pub(crate) fn page_fits(&self, budget: usize) -> bool {
        let block = if self.whole { 0 } else { BLOCK_BYTES };
        self.bytes() + BYTES_PER_ROW_VERTEX * self.page_len + block <= budget
    }

    /// Bytes held by the rows in use (pages and tables).
    pub(crate) fn bytes(&self) -> usize {
        self.slots.len() * BYTES_PER_ROW_VERTEX + (self.table.len() + self.blocks.len()) * 4
    }

    /// Bytes of capacity held.
    pub(crate) fn capacity_bytes(&self) -> usize {
        self.slots.capacity() * 4
            + self.costs.capacity() * 8
            + (self.table.capacity() + self.blocks.capacity()) * 4
    }

    /// Where key `key`'s entries start in `table`.
    #[inline]
    fn table_start(&self, key: u32) -> usize {
        key as usize * self.pages_per_key()
    }

    /// Whether key `key` has its row.
    #[inline]
    pub(crate) fn has_row(&self, key: u32) -> bool {
        (key as usize + 1) * self.pages_per_key() <= self.table.len()
    }

    /// Where in `blocks` the page number of (row, v) of paged rows is, allocating its
    /// block.
    fn block_entry_or_block(&mut self, row: usize, v: usize) -> usize {
        let t = row + (v >> (self.bits + BLOCK_PAGES_BITS));
        let mut b = self.table[t];
        if b == NONE {
            b = u32::try_from(self.blocks.len() >> BLOCK_PAGES_BITS).unwrap_or(NONE);
            self.table[t] = b;
            self.blocks
                .resize(self.blocks.len() + (1 << BLOCK_PAGES_BITS), NONE);
        }
        ((b as usize) << BLOCK_PAGES_BITS) + ((v >> self.bits) & ((1 << BLOCK_PAGES_BITS) - 1))
    }

    /// The index of (row, v) in the pages, allocating its page (and block).
    fn index_or_page(&mut self, row: usize, v: usize) -> usize {
        let at = if self.whole {
            row
        } else {
            self.block_entry_or_block(row, v)
        };
        let entries = if self.whole {
            &mut self.table
        } else {
            &mut self.blocks
        };
        let mut p = entries[at];
        if p == NONE {
            p = u32::try_from(self.slots.len() / self.page_len).unwrap_or(NONE);
            entries[at] = p;
            let len = self.slots.len() + self.page_len;
            self.slots.resize(len, NONE);
            self.costs.resize(len, f64::INFINITY);
        }
        p as usize * self.page_len + (v & ((1 << self.bits) - 1))
    }
}

/// A dense probe: the index in the pages ([`NO_PAGE`] if the page is not there) and the
/// cost read there.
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

/// A key located in the rows: the start of its entries in the table and, in whole rows, of
/// its one page ([`NO_PAGE`] if it has none yet, or the rows are paged).
#[derive(Clone, Copy)]
pub(crate) struct DenseRow {
    table: usize,
    page: usize,
}

impl StateStore for DenseRows {
    type At = DenseAt;
    type Row = DenseRow;
    #[inline]
    fn row(&self, key: u32) -> DenseRow {
        let table = self.table_start(key);
        let page = match self.table.get(table) {
            Some(&p) if self.whole && p != NONE => p as usize * self.page_len,
            _ => NO_PAGE,
        };
        DenseRow { table, page }
    }
    #[inline]
    fn probe_row(&self, row: DenseRow, v: usize, _states: &[State]) -> DenseAt {
        // Whole rows (the common case on small lattices): one read. A row located before
        // its page was made reads through the table below and finds it.
        if row.page != NO_PAGE {
            let i = row.page + v;
            return DenseAt(i, self.costs[i]);
        }
        let p = if self.whole {
            self.table[row.table]
        } else {
            let b = self.table[row.table + (v >> (self.bits + BLOCK_PAGES_BITS))];
            if b == NONE {
                return DenseAt(NO_PAGE, f64::INFINITY);
            }
            let in_block = (v >> self.bits) & ((1 << BLOCK_PAGES_BITS) - 1);
            self.blocks[((b as usize) << BLOCK_PAGES_BITS) + in_block]
        };
        if p == NONE {
            return DenseAt(NO_PAGE, f64::INFINITY);
        }
        let i = p as usize * self.page_len + (v & ((1 << self.bits) - 1));
        DenseAt(i, self.costs[i])
    }
    #[inline]
    fn row_costs(&self, row: DenseRow) -> Option<&[f64]> {
        if row.page == NO_PAGE {
            return None;
        }
        self.costs.get(row.page..row.page + self.page_len)
    }
    /// A cost of ∞ is a slot with no state (slots and costs are written together, and a
    /// state's cost is finite or [`CLOSED`]), so a new state costs no read of the slots: on
    /// a big map that read missed the cache (14 % of the search loop's samples on a 7.7 M-cell
    /// voxel map, k = 10).
    #[inline]
    fn slot(&self, at: DenseAt) -> u32 {
        if at.0 == NO_PAGE || at.1 == f64::INFINITY {
            NONE
        } else {
            self.slots[at.0]
        }
    }
    #[inline]
    fn needs_page(&self, at: DenseAt) -> bool {
        at.0 == NO_PAGE
    }
    #[inline]
    fn insert(&mut self, key: u32, v: usize, s: u32, g: f64, _states: &[State]) {
        let i = self.index_or_page(self.table_start(key), v);
        self.slots[i] = s;
        self.costs[i] = g;
    }
    #[inline]
    fn insert_at(&mut self, at: DenseAt, key: u32, v: usize, s: u32, g: f64, states: &[State]) {
        if at.0 == NO_PAGE {
            self.insert(key, v, s, g, states);
        } else {
            self.slots[at.0] = s;
            self.costs[at.0] = g;
        }
    }
    #[inline]
    fn improve_at(&mut self, at: DenseAt, _s: u32, g: f64) {
        self.costs[at.0] = g;
    }
}

/// The sparse table: (key, vertex) → state id, and each state's best cost. The index holds
/// state ids only, hashed by their (key, vertex) read from the state records. Once a search
/// holds many states under few keys it also keeps [`Marks`], which answer the common probes
/// (no state yet, or closed) without the hash lookup's two cache misses.
#[derive(Debug, Default)]
pub(crate) struct SparseStates {
    index: HashTable<u32>,
    /// Per state id, its best cost ([`CLOSED`] once expanded).
    pub(crate) costs: Vec<f64>,
    marks: Option<Marks>,
}

/// Two bits per (key, vertex) — a state exists; it is closed — in pages of 2^[`PAGE_BITS`]
/// vertices (1 KiB) allocated where states fall, found through a page table per key.
#[derive(Debug)]
pub(crate) struct Marks {
    table: Vec<u32>,
    words: Vec<u64>,
    /// Pages per key.
    ppk: usize,
    bits: u32,
}

/// The mark of a (key, vertex) with a state.
const MARK_STATE: u64 = 1;
/// The mark of a (key, vertex) whose state is closed.
const MARK_CLOSED: u64 = 2;

impl Marks {
    /// Empty marks for a graph of `nv` vertices.
    fn new(nv: usize) -> Self {
        let bits = vertex_bits(nv).min(PAGE_BITS);
        Self {
            table: Vec::new(),
            words: Vec::new(),
            ppk: nv.div_ceil(1 << bits).max(1),
            bits,
        }
    }

    /// The bytes marks of the states `states` under `keys` keys would take on a graph of
    /// `nv` vertices.
    pub(crate) fn bytes_for(nv: usize, keys: usize, states: &[State]) -> usize {
        Self::bytes_with(nv, keys, pages_touched(states, Self::new(nv).bits))
    }

    /// The bytes marks would take on a graph of `nv` vertices with `pages` pages of marks
    /// under `keys` keys (at least one a key: [`Marks::bytes_for`] is never less than
    /// `bytes_with(nv, keys, keys)`).
    pub(crate) fn bytes_with(nv: usize, keys: usize, pages: usize) -> usize {
        let m = Self::new(nv);
        keys.saturating_mul(m.ppk).saturating_mul(4) + pages.saturating_mul((2 << m.bits) / 8)
    }

    fn bytes(&self) -> usize {
        self.table.capacity() * 4 + self.words.capacity() * 8
    }

    /// The two mark bits of (key, v): 0 if no state was recorded.
    #[inline]
    fn get(&self, key: u32, v: usize) -> u64 {
        let t = key as usize * self.ppk + (v >> self.bits);
        match self.table.get(t) {
            Some(&p) if p != NONE => {
                let i = 2 * (((p as usize) << self.bits) | (v & ((1 << self.bits) - 1)));
                (self.words[i / 64] >> (i % 64)) & 3
            }
            _ => 0,
        }
    }

    /// Adds `mark` to (key, v).
    fn set(&mut self, key: u32, v: usize, mark: u64) {
        let t = key as usize * self.ppk + (v >> self.bits);
        if self.table.len() <= t {
            self.table.resize((key as usize + 1) * self.ppk, NONE);
        }
        if self.table[t] == NONE {
            let words_per_page = (2usize << self.bits).div_ceil(64);
            self.table[t] = u32::try_from(self.words.len() / words_per_page).unwrap_or(NONE);
            self.words.resize(self.words.len() + words_per_page, 0);
        }
        let p = self.table[t] as usize;
        let i = 2 * ((p << self.bits) | (v & ((1 << self.bits) - 1)));
        self.words[i / 64] |= mark << (i % 64);
    }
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
            marks: None,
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

    /// Bytes held: the index at its capacity, the costs and the marks.
    pub(crate) fn bytes(&self) -> usize {
        self.index.capacity() * BYTES_PER_INDEX_SLOT
            + self.costs.capacity() * BYTES_PER_SPARSE_STATE
            + self.marks.as_ref().map_or(0, Marks::bytes)
    }

    /// Bytes of the marks.
    pub(crate) fn marks_bytes(&self) -> usize {
        self.marks.as_ref().map_or(0, Marks::bytes)
    }

    /// Whether the table keeps marks.
    pub(crate) fn has_marks(&self) -> bool {
        self.marks.is_some()
    }

    /// Starts keeping marks (for a graph of `nv` vertices), from the states held.
    pub(crate) fn start_marks(&mut self, nv: usize, states: &[State]) {
        let mut m = Marks::new(nv);
        for (st, &g) in states.iter().zip(&self.costs) {
            let closed = if g == CLOSED { MARK_CLOSED } else { 0 };
            m.set(st.key, st.vertex as usize, MARK_STATE | closed);
        }
        self.marks = Some(m);
    }

    /// Marks state `s` expanded.
    #[inline]
    pub(crate) fn close(&mut self, s: u32, states: &[State]) {
        self.costs[s as usize] = CLOSED;
        if let Some(m) = &mut self.marks {
            let st = &states[s as usize];
            m.set(st.key, st.vertex as usize, MARK_CLOSED);
        }
    }

    /// The state of (key, v) by the index alone.
    #[inline]
    fn find(&self, key: u32, v: usize, states: &[State]) -> SparseAt {
        let found = self.index.find(hash(key, v), |&s| {
            let st = &states[s as usize];
            st.key == key && st.vertex as usize == v
        });
        match found {
            Some(&s) => SparseAt(s, self.costs[s as usize]),
            None => SparseAt(NONE, f64::INFINITY),
        }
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
        match &self.marks {
            // A closed state's id is never asked for by the relaxation (no cost beats it);
            // `get` looks it up.
            Some(m) => match m.get(key, v) {
                0 => SparseAt(NONE, f64::INFINITY),
                m if m & MARK_CLOSED != 0 => SparseAt(NONE, CLOSED),
                _ => self.find(key, v, states),
            },
            None => self.find(key, v, states),
        }
    }
    #[inline]
    fn get(&self, key: u32, v: usize, states: &[State]) -> (u32, f64) {
        let at = self.find(key, v, states);
        (at.0, at.1)
    }
    #[inline]
    fn slot(&self, at: SparseAt) -> u32 {
        at.0
    }
    #[inline]
    fn needs_page(&self, _at: SparseAt) -> bool {
        false
    }
    #[inline]
    fn insert(&mut self, key: u32, v: usize, s: u32, g: f64, states: &[State]) {
        self.index
            .insert_unique(hash(key, v), s, |&i| hash_state(states, i));
        debug_assert_eq!(s as usize, self.costs.len(), "state ids are dense");
        self.costs.push(g);
        if let Some(m) = &mut self.marks {
            m.set(key, v, MARK_STATE);
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    /// A xorshift stream for the random operations.
    fn stream(mut x: u64) -> impl FnMut() -> u64 {
        move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        }
    }

    /// Random inserts, improvements and closes on both stores, with the marks started
    /// part-way, against a plain map: every probe (of a present, closed or absent pair)
    /// gives the map's cost, and the slot wherever the relaxation reads one.
    fn stores_agree_with_a_map(nv: usize, keys: u32, ops: usize, seed: u64) {
        let mut next = stream(seed);
        let mut rows = DenseRows::default();
        rows.reset(nv, false);
        assert!(rows.grow(keys as usize, usize::MAX));
        let mut sparse = SparseStates::default();
        let mut states: Vec<State> = Vec::new();
        let mut oracle: HashMap<(u32, usize), (u32, f64)> = HashMap::new();
        #[expect(clippy::cast_possible_truncation, reason = "small test values")]
        for op in 0..ops {
            if op == ops / 3 {
                sparse.start_marks(nv, &states);
            }
            let r = next();
            // Clustered vertices (a few pages), and some anywhere.
            let v = if r.is_multiple_of(3) {
                (r >> 8) as usize % nv
            } else {
                ((r >> 8) as usize % 200 + (nv / 2)) % nv
            };
            let key = ((r >> 40) % u64::from(keys)) as u32;
            let g = ((r >> 20) % 1000) as f64;
            match oracle.get(&(key, v)).copied() {
                None => {
                    let s = states.len() as u32;
                    states.push(State {
                        parent: NONE,
                        vertex: v as u32,
                        key,
                    });
                    let at = rows.probe(key, v, &states);
                    assert_eq!(at.cost().to_bits(), f64::INFINITY.to_bits());
                    rows.insert_at(at, key, v, s, g, &states);
                    sparse.insert(key, v, s, g, &states);
                    oracle.insert((key, v), (s, g));
                }
                Some((s, c)) if c != CLOSED && r.is_multiple_of(2) => {
                    let at = rows.probe(key, v, &states);
                    rows.improve_at(at, s, CLOSED);
                    sparse.close(s, &states);
                    oracle.insert((key, v), (s, CLOSED));
                }
                Some((s, c)) if c != CLOSED => {
                    let at = rows.probe(key, v, &states);
                    rows.improve_at(at, s, g);
                    let at = sparse.probe(key, v, &states);
                    sparse.improve_at(at, s, g);
                    oracle.insert((key, v), (s, g));
                }
                Some(_) => {}
            }
        }
        assert!(sparse.has_marks());
        for key in 0..keys {
            for v in (0..nv).step_by(7).chain(nv / 2..(nv / 2 + 200).min(nv)) {
                let (s, c) = oracle
                    .get(&(key, v))
                    .copied()
                    .unwrap_or((NONE, f64::INFINITY));
                let (d, sp) = (rows.probe(key, v, &states), sparse.probe(key, v, &states));
                let bits = (d.cost().to_bits(), sp.cost().to_bits());
                assert_eq!(bits, (c.to_bits(), c.to_bits()), "key {key} v {v}");
                if c != CLOSED {
                    assert_eq!((rows.slot(d), sparse.slot(sp)), (s, s), "key {key} v {v}");
                }
                for (slot, cost) in [rows.get(key, v, &states), sparse.get(key, v, &states)] {
                    assert_eq!((slot, cost.to_bits()), (s, c.to_bits()), "key {key} v {v}");
                }
            }
        }
    }

    /// Small graphs (one page a key, of exactly `nv` vertices) and large ones (pages of 64
    /// vertices, allocated where states fall).
    #[test]
    fn paged_rows_and_marked_table_return_what_was_stored() {
        stores_agree_with_a_map(3_600, 4, 20_000, 0x9e37_79b9_7f4a_7c15);
        stores_agree_with_a_map(ONE_PAGE_VERTICES + 1_000, 3, 20_000, 0x2545_f491_4f6c_dd1d);
        stores_agree_with_a_map(1 << 20, 5, 30_000, 0x1234_5678_9abc_def1);
    }

    /// Pages are allocated only where states fall: rows for 5 keys of a 1 Mi-vertex graph
    /// holding states in one cluster take a few pages, not 5 × 12 MiB.
    #[test]
    fn paged_rows_take_memory_where_states_are() {
        let nv = 1 << 20;
        let mut rows = DenseRows::default();
        rows.reset(nv, false);
        assert!(rows.grow(5, usize::MAX));
        let mut states = Vec::new();
        #[expect(clippy::cast_possible_truncation, reason = "small test values")]
        for k in 0..5u32 {
            for v in 1000..1300 {
                states.push(State {
                    parent: NONE,
                    vertex: v as u32,
                    key: k,
                });
                let s = states.len() as u32 - 1;
                rows.insert(k, v, s, 1.0, &states);
            }
        }
        // 300 vertices from 1000 span pages 15..=20 (64 vertices each): 6 per key, all in
        // each key's first block (16 Ki vertices).
        assert_eq!(rows.pages_of(&states), (30, 5));
        let tables = 5 * (nv / (1 << 14)) * 4;
        let blocks = 5 * 256 * 4;
        assert_eq!(
            rows.bytes(),
            tables + blocks + 30 * 64 * BYTES_PER_ROW_VERTEX
        );
        // The same pages a key apart by more than a block are pages of other blocks.
        let far: Vec<State> = states
            .iter()
            .map(|st| State {
                vertex: st.vertex + (st.key << 14),
                ..*st
            })
            .collect();
        assert_eq!(rows.pages_of(&far), (30, 5));
        let spread: Vec<State> = states
            .iter()
            .enumerate()
            .map(|(i, st)| State {
                vertex: st.vertex + (u32::from(i % 2 == 1) << 14),
                ..*st
            })
            .collect();
        assert_eq!(rows.pages_of(&spread), (60, 10));
    }

    /// Regression: the (key, page) pairs of the states were counted in a bitset of keys ×
    /// pages bits, allocated whole: on the 512² random map without the tie-break a search
    /// capped at 64 MB reached 564 k keys, and the count for its check of dense rows took a
    /// 289 MB bitset (peak RSS 277 MB, 86 MB since). The count now sorts the states' ids:
    /// it equals a hash set's, and states under key ids in the billions (whose bitset would
    /// not fit any memory) are counted like any others.
    #[test]
    fn pages_are_counted_without_a_bitset_over_every_key() {
        let mut next = stream(0x2026_1224);
        let st = |key: u32, vertex: u32| State {
            parent: NONE,
            vertex,
            key,
        };
        let states: Vec<State> = (0..5000)
            .map(|_| {
                let r = next();
                let low = |x: u64, n: u64| u32::try_from(x % n).unwrap();
                st(low(r, 300), low(r >> 20, 100_000))
            })
            .collect();
        for bits in [0, 6, 12] {
            let set: std::collections::HashSet<(u32, u32)> =
                states.iter().map(|s| (s.key, s.vertex >> bits)).collect();
            assert_eq!(pages_touched(&states, bits), set.len(), "bits {bits}");
        }
        let far = [
            st(u32::MAX - 1, u32::MAX - 1),
            st(u32::MAX - 1, 7),
            st(3_000_000_000, 7),
        ];
        assert_eq!(pages_touched(&far, 6), 3);
        let marks = Marks::bytes_for(1 << 20, 2, &far[..2]);
        assert_eq!(marks, Marks::bytes_with(1 << 20, 2, 2));
    }
}
