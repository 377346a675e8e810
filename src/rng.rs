//! The simulation's one source of randomness: a seeded, named, portable generator.
//!
//! `Xoshiro256PlusPlus` from `rand` gives the same stream on every target (unlike `SmallRng`, which
//! differs between 32- and 64-bit). Uniform numbers are made here from raw bits, so no library's
//! float conversion can change a run: each `u64` yields two 32-bit uniforms in [0, 1).

use rand::rngs::Xoshiro256PlusPlus;
use rand::{Rng as _, SeedableRng};

/// The seeded generator of one run.
#[derive(Clone, Debug)]
pub struct SimRng(Xoshiro256PlusPlus);

const TWO_POW_M32: f64 = 1.0 / 4_294_967_296.0;

impl SimRng {
    /// A generator for `seed` (expanded by SplitMix64, as `SeedableRng::seed_from_u64` does).
    pub fn new(seed: u64) -> Self {
        SimRng(Xoshiro256PlusPlus::seed_from_u64(seed))
    }

    /// Two independent uniforms in [0, 1) from one 64-bit draw.
    #[inline]
    pub fn uniform_pair(&mut self) -> (f64, f64) {
        let u = self.0.next_u64();
        (
            (u >> 32) as f64 * TWO_POW_M32,
            (u & 0xffff_ffff) as f64 * TWO_POW_M32,
        )
    }

    /// One uniform in [0, 1) with 53 bits of precision.
    pub fn uniform(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
    }

    /// A uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_stream_and_in_range() {
        let (mut a, mut b) = (SimRng::new(7), SimRng::new(7));
        for _ in 0..1000 {
            let (x, y) = a.uniform_pair();
            assert_eq!((x, y), b.uniform_pair());
            assert!((0.0..1.0).contains(&x) && (0.0..1.0).contains(&y));
        }
        assert_ne!(SimRng::new(8).uniform(), SimRng::new(7).uniform());
    }
}
