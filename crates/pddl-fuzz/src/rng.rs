//! SplitMix64: a few lines, deterministic on every platform, and good
//! enough to pick mutations; nothing here needs statistical quality or
//! security, so the `rand` dependency would buy nothing.

/// A SplitMix64 stream.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// The stream of a seed.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// The stream of mutant `index` of the campaign `seed`. Each mutant
    /// has its own stream so that it can be reproduced alone and does not
    /// depend on how many jobs ran the campaign. Both are scrambled before
    /// combining: SplitMix states that differ by a multiple of its
    /// increment would give overlapping streams.
    pub fn for_mutant(seed: u64, index: u64) -> Rng {
        Rng(mix(seed) ^ mix(index ^ 0x5851_f42d_4c95_7f2d))
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        mix(self.0)
    }

    /// A number in `0..n`; `n` must be positive. The modulo bias is far
    /// below anything a fuzzer could notice.
    pub fn below(&mut self, n: usize) -> usize {
        assert!(n > 0, "Rng::below(0)");
        (self.next_u64() % n as u64) as usize
    }

    /// True with probability `num / den`.
    pub fn chance(&mut self, num: u64, den: u64) -> bool {
        self.next_u64() % den < num
    }

    /// One element of a non-empty slice.
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_deterministic_and_distinct() {
        let a: Vec<u64> = (0..4).map(|_| Rng::new(7).next_u64()).collect();
        assert!(a.windows(2).all(|it| it[0] == it[1]));
        let mut m0 = Rng::for_mutant(1, 0);
        let mut m1 = Rng::for_mutant(1, 1);
        let s0: Vec<u64> = (0..8).map(|_| m0.next_u64()).collect();
        let s1: Vec<u64> = (0..8).map(|_| m1.next_u64()).collect();
        assert!(s0.iter().all(|it| !s1.contains(it)));
    }

    #[test]
    fn below_stays_in_range() {
        let mut rng = Rng::new(3);
        assert!((0..1000).all(|_| rng.below(7) < 7));
    }
}
