//! Seeds of a study (docs/studies.md §1) and the generator of its random draws.
//!
//! SplitMix64's step, all arithmetic wrapping on 64 bits:
//!
//! ```text
//! mix(x): z = x + 0x9E3779B97F4A7C15
//!         z = (z ^ (z >> 30)) · 0xBF58476D1CE4E5B9
//!         z = (z ^ (z >> 27)) · 0x94D049BB133111EB
//!         return z ^ (z >> 31)
//! ```
//!
//! Replicate `r` of a study with master seed `seed` has the seed `s_r = mix(seed + r)`
//! ([`replicate_seed`]), whatever the cell: every controller and grid value of replicate `r`
//! meets the same draws (common random numbers).
//!
//! The draws of replicate `r` come from [`SplitMix64`] started at `s_r`: the `i`-th 64-bit
//! output (`i = 0, 1, …`) is `mix(s_r + i·0x9E3779B97F4A7C15)` — SplitMix64 exactly as its
//! authors define it, with state `s_r`. A uniform number in `[0, 1)` is the top 53 bits of one
//! output, `(u >> 11)·2⁻⁵³` ([`SplitMix64::next_f64`]). The `[random]` keys draw in file
//! order, each taking a fixed number of outputs (see [`crate::distribution`]), so a key's draw
//! depends only on `s_r` and the keys before it.

/// SplitMix64's increment, `⌊2⁶⁴/φ⌋` (odd).
pub const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's step `mix(x)` (see the module docs).
pub const fn mix(x: u64) -> u64 {
    let mut z = x.wrapping_add(GOLDEN_GAMMA);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of replicate `r`: `s_r = mix(seed + r)` (wrapping).
pub const fn replicate_seed(seed: u64, replicate: u64) -> u64 {
    mix(seed.wrapping_add(replicate))
}

/// The SplitMix64 generator: output `i` is `mix(state₀ + i·GOLDEN_GAMMA)`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator whose first output is `mix(seed)`.
    pub const fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next 64-bit output.
    pub fn next_u64(&mut self) -> u64 {
        let out = mix(self.state);
        self.state = self.state.wrapping_add(GOLDEN_GAMMA);
        out
    }

    /// A uniform number in `[0, 1)`: the top 53 bits of the next output times `2⁻⁵³`.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_sequence_of_seed_zero() {
        // SplitMix64 seeded with 0 (Vigna's splitmix64.c): the published first outputs
        let mut g = SplitMix64::new(0);
        assert_eq!(g.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(g.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(g.next_u64(), 0x06C4_5D18_8009_454F);
        assert_eq!(mix(0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(replicate_seed(0, 0), mix(0));
    }

    #[test]
    fn wraps() {
        assert_eq!(replicate_seed(u64::MAX, 1), mix(0));
        let mut g = SplitMix64::new(u64::MAX);
        assert_eq!(g.next_u64(), mix(u64::MAX));
        assert_eq!(g.next_u64(), mix(u64::MAX.wrapping_add(GOLDEN_GAMMA)));
    }

    #[test]
    fn unit_interval() {
        let mut g = SplitMix64::new(42);
        for _ in 0..1000 {
            let u = g.next_f64();
            assert!((0.0..1.0).contains(&u));
        }
    }
}
