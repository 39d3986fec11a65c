//! Counter-based random numbers: the value of a sample's d-th random dimension is a hash of
//! (seed, pixel, sample, d), so that an image depends only on those, never on threads, tiles or
//! the order in which pixels are rendered.

/// SplitMix64's output function (Steele, Lea and Flood 2014; the constants of Vigna's
/// `splitmix64.c`): a bijection of 64-bit words that mixes every input bit into every output bit.
#[inline]
#[must_use]
pub fn mix64(z: u64) -> u64 {
    let z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    let z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The golden-ratio increment of SplitMix64: [`SampleRng`] draws `mix64(counter += GAMMA)`.
pub const GAMMA: u64 = 0x9e37_79b9_7f4a_7c15;

/// The random stream of one (seed, pixel, sample): dimension d is `mix64(key + (d + 1)·γ)`, a
/// SplitMix64 stream started from a key that hashes the three numbers.
///
/// Keys are nested hashes, `mix64(mix64(mix64(seed) ^ pixel) ^ sample)`, so that neighbouring
/// pixels or samples start unrelated streams. Drawing a dimension advances the counter; two
/// streams with the same triple give the same values in the same order.
#[derive(Clone, Debug)]
pub struct SampleRng {
    counter: u64,
}

impl SampleRng {
    /// The stream of sample `sample` of pixel `pixel` (`y · width + x` of the whole image) under
    /// `seed`.
    #[must_use]
    pub fn new(seed: u64, pixel: u64, sample: u64) -> SampleRng {
        SampleRng::of_pixel(SampleRng::pixel_key(seed, pixel), sample)
    }

    /// The part of the key shared by every sample of pixel `pixel` under `seed`, for code that
    /// starts many samples of a pixel: `of_pixel(pixel_key(seed, pixel), sample)` is
    /// `new(seed, pixel, sample)`.
    #[must_use]
    #[inline]
    pub fn pixel_key(seed: u64, pixel: u64) -> u64 {
        mix64(mix64(seed) ^ pixel)
    }

    /// The stream of sample `sample` of the pixel whose [`SampleRng::pixel_key`] is `key`.
    #[must_use]
    #[inline]
    pub fn of_pixel(key: u64, sample: u64) -> SampleRng {
        SampleRng { counter: mix64(key ^ sample) }
    }

    /// The counter: the stream continues with `mix64(counter + GAMMA)`, for code that draws
    /// from many streams at once (one per SIMD lane).
    #[must_use]
    pub fn counter(&self) -> u64 {
        self.counter
    }

    /// The next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.counter = self.counter.wrapping_add(GAMMA);
        mix64(self.counter)
    }

    /// Uniform in [0, 1): the top 24 bits, so that the value is exact in f32 and never 1.
    #[inline]
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
    }

    /// Two uniforms in [0, 1).
    #[inline]
    pub fn next_2d(&mut self) -> (f32, f32) {
        let bits = self.next_u64();
        let a = (bits >> 40) as f32 * (1.0 / (1u64 << 24) as f32);
        let b = ((bits >> 8) & 0xff_ffff) as f32 * (1.0 / (1u64 << 24) as f32);
        (a, b)
    }
}

/// Point `index` of the two-dimensional Sobol (0, 2)-sequence, each coordinate XOR-scrambled
/// by a word of `scramble`, in [0, 1)² (Kollig and Keller 2002, "Efficient Multidimensional
/// Sampling": the van der Corput radical inverse and Sobol's second dimension).
///
/// Every prefix of 2^k points puts exactly one point in each of the 2^k elementary intervals of
/// every shape (2^a × 2^b, a + b = k): the first samples of a pixel are stratified, whatever k;
/// the scramble, a hash of (seed, pixel), keeps pixels uncorrelated and preserves the property.
#[must_use]
pub fn sobol_2d(index: u32, scramble: u64) -> (f32, f32) {
    let x = index.reverse_bits() ^ (scramble as u32);
    let (mut y, mut v, mut i) = ((scramble >> 32) as u32, 1u32 << 31, index);
    while i != 0 {
        if i & 1 != 0 {
            y ^= v;
        }
        i >>= 1;
        v ^= v >> 1;
    }
    let unit = |b: u32| (b >> 8) as f32 * (1.0 / (1u32 << 24) as f32);
    (unit(x), unit(y))
}

/// The scramble of pixel `pixel` under `seed` for [`sobol_2d`].
#[must_use]
pub fn pixel_scramble(seed: u64, pixel: u64) -> u64 {
    mix64(mix64(seed ^ 0x5851_f42d_4c95_7f2d) ^ pixel)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mix64_matches_splitmix64_for_seed_zero() {
        // splitmix64.c seeded with 0 returns mix64(γ) first.
        assert_eq!(mix64(GAMMA), 0xe220_a839_7b1d_cdaf);
    }

    #[test]
    fn a_stream_depends_only_on_its_triple() {
        let draw = |s, p, k| {
            let mut r = SampleRng::new(s, p, k);
            (0..8).map(|_| r.next_u64()).collect::<Vec<_>>()
        };
        assert_eq!(draw(1, 2, 3), draw(1, 2, 3));
        assert_ne!(draw(1, 2, 3), draw(1, 3, 2));
        assert_ne!(draw(1, 2, 3), draw(2, 2, 3));
        assert_ne!(draw(0, 0, 1)[0], draw(0, 1, 0)[0]);
    }

    #[test]
    fn sobol_prefixes_are_stratified_in_every_elementary_interval() {
        for scramble in [0, 0x1234_5678_9abc_def0] {
            for k in [2u32, 4, 6] {
                let n = 1u32 << k;
                for a in 0..=k {
                    // 2^a columns by 2^(k−a) rows: each cell holds exactly one point.
                    let mut cells = vec![0u32; n as usize];
                    for i in 0..n {
                        let (x, y) = sobol_2d(i, scramble);
                        let cx = (x * (1u32 << a) as f32) as u32;
                        let cy = (y * (1u32 << (k - a)) as f32) as u32;
                        cells[(cy * (1 << a) + cx) as usize] += 1;
                    }
                    assert!(cells.iter().all(|&c| c == 1), "k = {k}, a = {a}: {cells:?}");
                }
            }
        }
        assert_eq!(sobol_2d(0, 0), (0.0, 0.0));
        assert_eq!(sobol_2d(1, 0), (0.5, 0.5));
        assert_ne!(pixel_scramble(0, 1), pixel_scramble(0, 2));
    }

    #[test]
    fn uniforms_are_in_range_and_average_one_half() {
        let (mut sum, n) = (0.0f64, 20_000);
        for pixel in 0..n {
            let mut r = SampleRng::new(7, pixel, 0);
            let x = r.next_f32();
            let (a, b) = r.next_2d();
            assert!((0.0..1.0).contains(&x) && (0.0..1.0).contains(&a) && (0.0..1.0).contains(&b));
            sum += f64::from(x + a + b);
        }
        // The mean of 3n uniforms has standard deviation 1/√(36n) ≈ 0.0012; allow 5σ.
        assert!((sum / (3.0 * n as f64) - 0.5).abs() < 0.006);
    }
}
