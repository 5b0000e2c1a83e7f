//! A lattice's cells numbered tile by tile ([`Tiles`]), so that a store paged by that number
//! holds the region a search reaches rather than every row it crosses.
//!
//! In the flat order (axis 0 fastest) a run of 4 096 cells is a few rows: in 2-D a search
//! along a diagonal touches every run, and in 3-D a compact region touches a run per row it
//! covers. Numbered by tiles of 4 096 cells (64² in 2-D, 16³ in 3-D), a run is a tile.

/// Bits of a tile's cell count: tiles of 4 096 cells, one page of the lazy heuristic.
const TILE_BITS: u32 = 12;

/// The tiling of a lattice of `cells` cells: per axis a tile side of 2^bits[k] cells (the
/// sides as equal as the lattice allows, 2^12 cells a tile in all where it is large enough).
#[derive(Debug, Clone)]
pub(crate) struct Tiles<const D: usize> {
    /// Per axis: the tile side's bits.
    bits: [u32; D],
    /// Per axis: where its bits sit within a tile's cell number.
    shift: [u32; D],
    /// Per axis: the tile number's stride (tiles per axis multiplied up, axis 0 fastest).
    stride: [usize; D],
    /// Bits of a tile's cell count (the sum of `bits`).
    tile_bits: u32,
    /// Tiles in all.
    count: usize,
}

impl<const D: usize> Tiles<D> {
    /// Tiles for a lattice of `cells` cells per axis: one bit at a time to the axis of
    /// fewest bits whose side is still below its cell count, up to 2^12 cells a tile.
    pub(crate) fn new(cells: [usize; D]) -> Self {
        let mut bits = [0u32; D];
        for _ in 0..TILE_BITS {
            let grow = (0..D)
                .filter(|&k| (1usize << bits[k]) < cells[k])
                .min_by_key(|&k| bits[k]);
            let Some(k) = grow else { break };
            bits[k] += 1;
        }
        let mut shift = [0u32; D];
        let mut stride = [0usize; D];
        let (mut at, mut count) = (0, 1usize);
        for k in 0..D {
            shift[k] = at;
            at += bits[k];
            stride[k] = count;
            count *= cells[k].div_ceil(1 << bits[k]);
        }
        Self {
            bits,
            shift,
            stride,
            tile_bits: at,
            count,
        }
    }

    /// The number of cell `c` (per-axis coordinates): its tile's number times the tile's
    /// cell count, plus its place within the tile. Distinct per cell, below [`Tiles::len`].
    pub(crate) fn index(&self, c: &[usize; D]) -> usize {
        let (mut tile, mut within) = (0, 0);
        for (k, &ck) in c.iter().enumerate() {
            tile += (ck >> self.bits[k]) * self.stride[k];
            within |= (ck & ((1 << self.bits[k]) - 1)) << self.shift[k];
        }
        tile << self.tile_bits | within
    }

    /// One past the largest number [`Tiles::index`] gives: the tiles' cells, padding of
    /// the last tile along each axis included.
    pub(crate) fn len(&self) -> usize {
        self.count << self.tile_bits
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every cell of a lattice gets its own number below `len`, on lattices of sides that
    /// are not multiples of the tiles', thin ones, and one smaller than a tile.
    #[test]
    fn cells_get_distinct_numbers_below_the_length() {
        fn check<const D: usize>(cells: [usize; D]) {
            let t = Tiles::new(cells);
            let n: usize = cells.iter().product();
            let mut seen = vec![false; t.len()];
            for mut v in 0..n {
                let c: [usize; D] = std::array::from_fn(|k| {
                    let i = v % cells[k];
                    v /= cells[k];
                    i
                });
                let i = t.index(&c);
                assert!(i < t.len(), "{cells:?}: {c:?} → {i} ≥ {}", t.len());
                assert!(!seen[i], "{cells:?}: {c:?} → {i} twice");
                seen[i] = true;
            }
            // Padding stays below 2^D times the cells.
            assert!(t.len() <= n << D, "{cells:?}: {} for {n}", t.len());
        }
        check([389, 313, 51]);
        check([70, 3, 40]);
        check([5000, 2]);
        check([130, 129]);
        check([7, 9]);
        check([1, 1, 1]);
        check([300]);
        check([9, 17, 5, 6]);
    }

    /// A 16³ block aligned to the tiles of a big 3-D lattice is one run of 4 096 numbers,
    /// and a 64² block of a big 2-D lattice likewise: the pages a compact region needs.
    #[test]
    fn an_aligned_block_is_one_tile() {
        let t = Tiles::new([389, 313, 511]);
        let mut n: Vec<usize> = (0..4096)
            .map(|i| t.index(&[32 + i % 16, 48 + (i / 16) % 16, 16 + i / 256]))
            .collect();
        n.sort_unstable();
        assert_eq!(n[4095] - n[0], 4095);
        assert_eq!(n[0] % 4096, 0);
        let t = Tiles::new([2100, 2050]);
        let mut n: Vec<usize> = (0..4096)
            .map(|i| t.index(&[128 + i % 64, 64 + i / 64]))
            .collect();
        n.sort_unstable();
        assert_eq!(n[4095] - n[0], 4095);
    }
}
