//! A small seeded random number generator for property tests and sampled scenes: SplitMix64.

use illum_core::{Color, Vec3};

/// SplitMix64 (Steele, Lea & Flood 2014, "Fast splittable pseudorandom number generators"; the
/// constants are those of Vigna's reference `splitmix64.c`): a 64-bit counter advanced by the
/// golden-ratio increment and passed through a bijective mixing function.
///
/// Statistically good enough for tests, trivially seedable, and the same sequence on every
/// platform: a failing case is reproduced by its seed alone.
#[derive(Clone, Debug)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator starting from `seed`.
    #[must_use]
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1): the top 24 bits, so every value is exactly representable.
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }

    /// Uniform in [0, 1) from the top 53 bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [`lo`, `hi`).
    pub fn range_f32(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next_f32()
    }

    /// Uniform integer in [0, `n`) for `n` > 0, without modulo bias (Lemire 2019, "Fast random
    /// integer generation in an interval": multiply, reject the short slice).
    pub fn below(&mut self, n: u64) -> u64 {
        debug_assert!(n > 0, "below(0) has no value to return");
        let threshold = n.wrapping_neg() % n;
        loop {
            let m = u128::from(self.next_u64()) * u128::from(n);
            if (m as u64) >= threshold {
                return (m >> 64) as u64;
            }
        }
    }

    /// A uniformly distributed unit vector (rejection from the cube, then normalised).
    pub fn unit_vec3(&mut self) -> Vec3 {
        loop {
            let p = Vec3::new(self.range_f32(-1.0, 1.0), self.range_f32(-1.0, 1.0), self.range_f32(-1.0, 1.0));
            let len2 = p.length_squared();
            if (1e-4..=1.0).contains(&len2) {
                return p / len2.sqrt();
            }
        }
    }

    /// A colour with each component uniform in [0, 1).
    pub fn color(&mut self) -> Color {
        Color::new(self.next_f32(), self.next_f32(), self.next_f32())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_reference_sequence_for_seed_zero() {
        // The first outputs of splitmix64.c seeded with 0.
        let mut rng = SplitMix64::new(0);
        assert_eq!(rng.next_u64(), 0xe220_a839_7b1d_cdaf);
        assert_eq!(rng.next_u64(), 0x6e78_9e6a_a1b9_65f4);
        assert_eq!(rng.next_u64(), 0x06c4_5d18_8009_454f);
    }

    #[test]
    fn floats_stay_in_range_and_average_one_half() {
        let mut rng = SplitMix64::new(42);
        let n = 10_000;
        let mut sum = 0.0;
        for _ in 0..n {
            let x = rng.next_f32();
            assert!((0.0..1.0).contains(&x));
            let y = rng.next_f64();
            assert!((0.0..1.0).contains(&y));
            sum += f64::from(x);
        }
        // The mean of n uniforms has standard deviation 1/√(12n) ≈ 0.0029; allow about 5σ.
        assert!((sum / f64::from(n) - 0.5).abs() < 0.015);
        assert!((-3.0..2.0).contains(&rng.range_f32(-3.0, 2.0)));
    }

    #[test]
    fn below_covers_every_value_and_nothing_else() {
        let mut rng = SplitMix64::new(7);
        let mut seen = [0u32; 6];
        for _ in 0..6_000 {
            seen[rng.below(6) as usize] += 1;
        }
        assert!(seen.iter().all(|&c| (800..1200).contains(&c)), "{seen:?}");
        assert_eq!(rng.below(1), 0);
    }

    #[test]
    fn unit_vectors_have_length_one_and_no_preferred_direction() {
        let mut rng = SplitMix64::new(3);
        let mut sum = Vec3::ZERO;
        for _ in 0..2_000 {
            let v = rng.unit_vec3();
            assert!((v.length() - 1.0).abs() < 1e-5);
            sum += v;
        }
        // Each component of the mean has standard deviation 1/√(3n) ≈ 0.013.
        assert!((sum / 2_000.0).length() < 0.08, "{sum}");
    }

    #[test]
    fn the_same_seed_gives_the_same_sequence() {
        let (mut a, mut b) = (SplitMix64::new(99), SplitMix64::new(99));
        assert!((0..100).all(|_| a.next_u64() == b.next_u64()));
        assert_ne!(SplitMix64::new(1).next_u64(), SplitMix64::new(2).next_u64());
        let c = SplitMix64::new(5).color();
        assert!(c.to_array().iter().all(|x| (0.0..1.0).contains(x)));
    }
}
