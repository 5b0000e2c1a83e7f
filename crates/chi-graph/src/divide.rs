//! Division of 32-bit numbers by a divisor fixed in advance, by one multiplication
//! ([`Divisor`]): the implicit lattice turns a vertex number into its coordinates on every
//! move and every heuristic call, and a hardware division there costs tens of cycles.
//!
//! For d ≥ 2 and M = ⌊(2⁶⁴ − 1) / d⌋ + 1, ⌊n / d⌋ = ⌊M·n / 2⁶⁴⌋ for every n < 2³²
//! (Lemire, Kaser and Kurz, "Faster remainder by direct computation", 2019); d = 1 is
//! the identity.

/// A divisor below 2³² with its multiplier.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Divisor {
    d: u64,
    /// ⌊(2⁶⁴ − 1) / d⌋ + 1, or 0 for d = 1.
    m: u64,
}

impl Divisor {
    /// Dividing by `d` (1 ≤ d < 2³²).
    ///
    /// # Panics
    /// If d is 0 or 2³² or more.
    pub(crate) fn new(d: usize) -> Self {
        let d = u64::try_from(d).expect("a divisor below 2⁶⁴");
        assert!((1..1 << 32).contains(&d), "divisor {d} out of range");
        Self {
            d,
            m: if d == 1 { 0 } else { u64::MAX / d + 1 },
        }
    }

    /// (⌊n / d⌋, n mod d) for n < 2³².
    #[inline]
    #[expect(
        clippy::cast_possible_truncation,
        reason = "the high half of a product of a u64 and a u32-range value fits a u64"
    )]
    pub(crate) fn div_rem(self, n: usize) -> (usize, usize) {
        debug_assert!(n < 1 << 32, "numerator {n} beyond 32 bits");
        let n = n as u64;
        let q = if self.m == 0 {
            n
        } else {
            ((u128::from(self.m) * u128::from(n)) >> 64) as u64
        };
        (q as usize, (n - q * self.d) as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against the hardware's `/` and `%`: divisors from 1 to 2³² − 1 (small ones, powers
    /// of two and their neighbours, lattice sides, the largest), numerators at the ends of
    /// the range and around multiples of the divisor.
    #[test]
    fn div_rem_equals_hardware_division() {
        let mut divisors: Vec<usize> = (1..=300).collect();
        for b in 1..32 {
            divisors.extend([(1 << b) - 1, 1 << b, (1 << b) + 1]);
        }
        divisors.extend([
            389,
            313,
            511,
            2100,
            2050,
            65_537,
            999_983,
            u32::MAX as usize,
        ]);
        for &d in &divisors {
            let div = Divisor::new(d);
            let mut ns = vec![0, 1, 2, u32::MAX as usize, u32::MAX as usize - 1];
            for k in [1usize, 2, 3, 1000, 123_457] {
                if let Some(m) = k.checked_mul(d).filter(|&m| m < 1 << 32) {
                    ns.extend([m - 1, m, m + 1]);
                }
            }
            let mut x: u64 = 0x9e37_79b9_7f4a_7c15 ^ d as u64;
            for _ in 0..200 {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                ns.push((x >> 32) as usize);
            }
            for n in ns.into_iter().filter(|&n| n < 1 << 32) {
                assert_eq!(div.div_rem(n), (n / d, n % d), "{n} / {d}");
            }
        }
    }
}
