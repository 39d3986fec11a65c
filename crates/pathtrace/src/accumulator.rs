//! The float accumulator of a path-traced image: per-pixel sums of samples in fixed point, so
//! that accumulators of tiles and of sample ranges merge into exactly the image one run gives.

use illum_core::{Color, Image};

/// One unit of the fixed-point sums is 2⁻²⁴ of radiance.
const SCALE: f64 = (1u64 << 24) as f64;
/// Samples are clamped to [0, 2²⁰] before they are summed: 2⁴⁴ units each, so that a pixel
/// holds 2²⁰ samples at the clamp (and any number of ordinary ones) before its sum saturates.
pub const MAX_SAMPLE_VALUE: f32 = (1u32 << 20) as f32;

/// A rectangle of pixels, x0 ≤ x < x1, y0 ≤ y < y1 (row 0 at the top).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Region {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// One past the last column.
    pub x1: u32,
    /// One past the last row.
    pub y1: u32,
}

impl Region {
    /// The whole `width × height` image.
    #[must_use]
    pub fn full(width: u32, height: u32) -> Region {
        Region { x0: 0, y0: 0, x1: width, y1: height }
    }

    /// Tile `i` of `n` (0-based): the band of rows ⌊i·h/n⌋ ≤ y < ⌊(i + 1)·h/n⌋, so that the n
    /// tiles cover the image exactly once. `None` unless i < n.
    #[must_use]
    pub fn tile(width: u32, height: u32, i: u32, n: u32) -> Option<Region> {
        if i >= n {
            return None;
        }
        let row = |k: u32| (u64::from(k) * u64::from(height) / u64::from(n)) as u32;
        Some(Region { x0: 0, y0: row(i), x1: width, y1: row(i + 1) })
    }

    /// The region clipped to a `width × height` image.
    #[must_use]
    pub fn clipped(self, width: u32, height: u32) -> Region {
        let x1 = self.x1.min(width);
        let y1 = self.y1.min(height);
        Region { x0: self.x0.min(x1), y0: self.y0.min(y1), x1, y1 }
    }

    /// Number of pixels.
    #[must_use]
    pub fn n_pixels(&self) -> u64 {
        u64::from(self.x1.saturating_sub(self.x0)) * u64::from(self.y1.saturating_sub(self.y0))
    }
}

/// The first eight bytes of an encoded [`Accumulator`] (format version 1).
pub const MAGIC: [u8; 8] = *b"illumac1";

/// An encoded accumulator that cannot be read back.
#[derive(Debug, thiserror::Error)]
pub enum DecodeError {
    /// Reading failed.
    #[error("cannot read the accumulator")]
    Io(#[from] std::io::Error),
    /// The data does not start with [`MAGIC`].
    #[error("not an illum accumulator (no `illumac1` header)")]
    NotAnAccumulator,
    /// The size in the header is zero or over illum's image limits.
    #[error("accumulator size {width}x{height} is out of range")]
    Size {
        /// Width in the header.
        width: u32,
        /// Height in the header.
        height: u32,
    },
}

/// Two accumulators of different sizes cannot be merged.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("cannot merge a {}x{} accumulator into a {}x{} one", .other.0, .other.1, .this.0, .this.1)]
pub struct MergeError {
    /// Size of the accumulator merged into.
    pub this: (u32, u32),
    /// Size of the one merged.
    pub other: (u32, u32),
}

/// Per-pixel sums of radiance samples and their counts, for a whole image.
///
/// Each sample is clamped to [0, [`MAX_SAMPLE_VALUE`]] (a NaN or negative value counts as 0)
/// and rounded to a multiple of 2⁻²⁴ before it is added to a u64 sum. Integer addition is
/// associative, so summing the samples of a pixel in any grouping (tiles rendered apart,
/// sample ranges rendered on different machines, then [`Accumulator::merge`]d) gives the same
/// bits as one run. The rounding error, 2⁻²⁵ a sample at most, is far below the noise of any
/// practical sample count; the clamp cuts only fireflies a million times brighter than white.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Accumulator {
    width: u32,
    height: u32,
    sums: Vec<[u64; 3]>,
    counts: Vec<u32>,
}

impl Accumulator {
    /// An empty accumulator for a `width × height` image.
    #[must_use]
    pub fn new(width: u32, height: u32) -> Accumulator {
        let n = width as usize * height as usize;
        Accumulator { width, height, sums: vec![[0; 3]; n], counts: vec![0; n] }
    }

    /// Width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The fixed-point value of one sample component.
    #[must_use]
    pub fn quantize(x: f32) -> u64 {
        let x = if x > 0.0 { x.min(MAX_SAMPLE_VALUE) } else { 0.0 };
        (f64::from(x) * SCALE).round() as u64
    }

    /// Adds one sample to pixel (`x`, `y`).
    pub fn add(&mut self, x: u32, y: u32, sample: Color) {
        let i = self.index(x, y);
        self.add_fixed(
            i,
            [Accumulator::quantize(sample.r), Accumulator::quantize(sample.g), Accumulator::quantize(sample.b)],
            1,
        );
    }

    /// Adds pre-quantised sums of `count` samples to pixel index `i` (row-major).
    pub(crate) fn add_fixed(&mut self, i: usize, sum: [u64; 3], count: u32) {
        for (s, v) in self.sums[i].iter_mut().zip(sum) {
            *s = s.saturating_add(v);
        }
        self.counts[i] = self.counts[i].saturating_add(count);
    }

    fn index(&self, x: u32, y: u32) -> usize {
        y as usize * self.width as usize + x as usize
    }

    /// Samples accumulated at pixel (`x`, `y`).
    #[must_use]
    pub fn samples(&self, x: u32, y: u32) -> u32 {
        self.counts[self.index(x, y)]
    }

    /// The raw sums of pixel (`x`, `y`) in units of 2⁻²⁴.
    #[must_use]
    pub fn sums(&self, x: u32, y: u32) -> [u64; 3] {
        self.sums[self.index(x, y)]
    }

    /// Samples accumulated per pixel, row by row.
    #[must_use]
    pub fn counts(&self) -> &[u32] {
        &self.counts
    }

    /// The pixels of `region` as an accumulator of the region's size, or `None` when the region
    /// is empty or not inside this one.
    #[must_use]
    pub fn crop(&self, region: Region) -> Option<Accumulator> {
        if region.n_pixels() == 0 || region.x1 > self.width || region.y1 > self.height {
            return None;
        }
        let mut out = Accumulator::new(region.x1 - region.x0, region.y1 - region.y0);
        let mut i = 0;
        for y in region.y0..region.y1 {
            for x in region.x0..region.x1 {
                let j = self.index(x, y);
                out.sums[i] = self.sums[j];
                out.counts[i] = self.counts[j];
                i += 1;
            }
        }
        Some(out)
    }

    /// Adds `part` (the accumulator of a region, e.g. from [`Accumulator::crop`]) into this one
    /// with its top left pixel at (`x0`, `y0`).
    ///
    /// # Errors
    ///
    /// [`MergeError`] when the part does not fit inside this accumulator there.
    pub fn merge_at(&mut self, x0: u32, y0: u32, part: &Accumulator) -> Result<(), MergeError> {
        let fits = u64::from(x0) + u64::from(part.width) <= u64::from(self.width)
            && u64::from(y0) + u64::from(part.height) <= u64::from(self.height);
        if !fits {
            return Err(MergeError { this: (self.width, self.height), other: (part.width, part.height) });
        }
        for y in 0..part.height {
            for x in 0..part.width {
                let i = part.index(x, y);
                let j = self.index(x0 + x, y0 + y);
                self.add_fixed(j, part.sums[i], part.counts[i]);
            }
        }
        Ok(())
    }

    /// Adds `other`'s sums and counts to this one's, pixel by pixel.
    ///
    /// # Errors
    ///
    /// [`MergeError`] when the two are not of one size.
    pub fn merge(&mut self, other: &Accumulator) -> Result<(), MergeError> {
        if (self.width, self.height) != (other.width, other.height) {
            return Err(MergeError { this: (self.width, self.height), other: (other.width, other.height) });
        }
        for i in 0..self.sums.len() {
            self.add_fixed(i, other.sums[i], other.counts[i]);
        }
        Ok(())
    }

    /// Writes the accumulator exactly: [`MAGIC`], width and height (u32), then per pixel, row
    /// by row, the three sums (u64) and the count (u32), all little-endian. 28 bytes a pixel;
    /// a front end writes it to a file (atomically) to merge later.
    ///
    /// # Errors
    ///
    /// What `w` returns.
    pub fn encode(&self, mut w: impl std::io::Write) -> std::io::Result<()> {
        let mut buf = Vec::with_capacity(16 + self.counts.len() * 28);
        buf.extend_from_slice(&MAGIC);
        buf.extend_from_slice(&self.width.to_le_bytes());
        buf.extend_from_slice(&self.height.to_le_bytes());
        for (s, n) in self.sums.iter().zip(&self.counts) {
            for v in s {
                buf.extend_from_slice(&v.to_le_bytes());
            }
            buf.extend_from_slice(&n.to_le_bytes());
        }
        w.write_all(&buf)
    }

    /// Reads what [`Accumulator::encode`] wrote.
    ///
    /// # Errors
    ///
    /// [`DecodeError`] for a read error, a missing header, a size out of range
    /// (`illum_scene::MAX_IMAGE_SIDE`, `MAX_IMAGE_PIXELS`) or data that ends early.
    pub fn decode(mut r: impl std::io::Read) -> Result<Accumulator, DecodeError> {
        let mut head = [0u8; 16];
        r.read_exact(&mut head)?;
        if head[..8] != MAGIC {
            return Err(DecodeError::NotAnAccumulator);
        }
        let word = |i: usize| u32::from_le_bytes([head[i], head[i + 1], head[i + 2], head[i + 3]]);
        let (width, height) = (word(8), word(12));
        let side = 1..=illum_scene::MAX_IMAGE_SIDE;
        if !side.contains(&width)
            || !side.contains(&height)
            || u64::from(width) * u64::from(height) > illum_scene::MAX_IMAGE_PIXELS
        {
            return Err(DecodeError::Size { width, height });
        }
        // The pixels are collected as they are read, not allocated from the header first: a
        // short input that claims a large image fails when it ends, having taken only what it
        // held (issue 28).
        let n = width as usize * height as usize;
        let (mut sums, mut counts) = (Vec::new(), Vec::new());
        let mut pixel = [0u8; 28];
        for _ in 0..n {
            r.read_exact(&mut pixel)?;
            let u64_at = |k: usize| u64::from_le_bytes(pixel[k..k + 8].try_into().expect("8 bytes"));
            sums.push([u64_at(0), u64_at(8), u64_at(16)]);
            counts.push(u32::from_le_bytes(pixel[24..28].try_into().expect("4 bytes")));
        }
        Ok(Accumulator { width, height, sums, counts })
    }

    /// The mean of each pixel's samples: the image. Pixels without samples are `empty`.
    #[must_use]
    pub fn to_image(&self, empty: Color) -> Image {
        let pixels = self
            .sums
            .iter()
            .zip(&self.counts)
            .map(|(s, &n)| {
                if n == 0 {
                    return empty;
                }
                let k = 1.0 / (SCALE * f64::from(n));
                Color::new((s[0] as f64 * k) as f32, (s[1] as f64 * k) as f32, (s[2] as f64 * k) as f32)
            })
            .collect();
        Image { width: self.width, height: self.height, pixels }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mean_of_the_samples_is_the_pixel() {
        let mut a = Accumulator::new(2, 1);
        a.add(0, 0, Color::new(1.0, 0.5, 0.25));
        a.add(0, 0, Color::new(0.0, 0.5, 0.75));
        assert_eq!(a.samples(0, 0), 2);
        let img = a.to_image(Color::splat(9.0));
        assert_eq!(img.get(0, 0), Color::new(0.5, 0.5, 0.5));
        assert_eq!(img.get(1, 0), Color::splat(9.0), "no samples");
    }

    #[test]
    fn merging_in_any_grouping_gives_the_same_bits() {
        let samples: Vec<Color> =
            (0..50).map(|i| Color::new(0.1 * i as f32, 1.0 / (i + 1) as f32, 1e-7 * i as f32)).collect();
        let mut whole = Accumulator::new(1, 1);
        samples.iter().for_each(|&s| whole.add(0, 0, s));
        let mut parts = Accumulator::new(1, 1);
        for chunk in samples.chunks(7).rev() {
            let mut part = Accumulator::new(1, 1);
            chunk.iter().for_each(|&s| part.add(0, 0, s));
            parts.merge(&part).expect("one size");
        }
        assert_eq!(parts, whole);
        assert_eq!(parts.to_image(Color::BLACK), whole.to_image(Color::BLACK));
    }

    #[test]
    fn bad_samples_count_as_zero_and_huge_ones_are_clamped() {
        let mut a = Accumulator::new(1, 1);
        a.add(0, 0, Color::new(f32::NAN, -3.0, f32::INFINITY));
        let c = a.to_image(Color::BLACK).get(0, 0);
        assert_eq!((c.r, c.g, c.b), (0.0, 0.0, MAX_SAMPLE_VALUE));
        let mut b = Accumulator::new(2, 2);
        assert_eq!(b.merge(&a), Err(MergeError { this: (2, 2), other: (1, 1) }));
        assert_eq!(
            MergeError { this: (2, 2), other: (1, 1) }.to_string(),
            "cannot merge a 1x1 accumulator into a 2x2 one"
        );
    }

    #[test]
    fn an_encoded_accumulator_reads_back_bit_for_bit() {
        let mut a = Accumulator::new(3, 2);
        a.add(0, 0, Color::new(1.5, 0.25, 1e-6));
        a.add(2, 1, Color::new(1e5, 3.0, 0.0));
        a.add(2, 1, Color::splat(0.1));
        let mut bytes = Vec::new();
        a.encode(&mut bytes).expect("into memory");
        assert_eq!(bytes.len(), 16 + 6 * 28);
        let b = Accumulator::decode(bytes.as_slice()).expect("reads back");
        assert_eq!(a, b);
        assert!(matches!(Accumulator::decode(&bytes[..40]), Err(DecodeError::Io(_))));
        assert!(matches!(Accumulator::decode(&b"illumac2........"[..]), Err(DecodeError::NotAnAccumulator)));
        let mut huge = bytes.clone();
        huge[8..12].copy_from_slice(&100_000u32.to_le_bytes());
        assert!(matches!(Accumulator::decode(huge.as_slice()), Err(DecodeError::Size { width: 100_000, height: 2 })));
    }

    #[test]
    fn a_cropped_region_merges_back_into_place() {
        let mut a = Accumulator::new(4, 3);
        for y in 0..3 {
            for x in 0..4 {
                a.add(x, y, Color::new(x as f32, y as f32, 0.5));
            }
        }
        let r = Region { x0: 1, y0: 1, x1: 3, y1: 3 };
        let part = a.crop(r).expect("inside");
        assert_eq!((part.width(), part.height()), (2, 2));
        assert_eq!(part.sums(1, 0), a.sums(2, 1));
        let mut b = Accumulator::new(4, 3);
        b.merge_at(1, 1, &part).expect("fits");
        assert_eq!(b.sums(2, 2), a.sums(2, 2));
        assert_eq!((b.samples(0, 0), b.samples(1, 1)), (0, 1));
        assert_eq!(b.counts().iter().sum::<u32>(), 4);
        assert!(a.crop(Region { x0: 0, y0: 0, x1: 5, y1: 1 }).is_none());
        assert!(a.crop(Region { x0: 2, y0: 0, x1: 2, y1: 1 }).is_none());
        assert!(b.merge_at(3, 0, &part).is_err());
    }

    #[test]
    fn tiles_cover_the_image_once() {
        let mut covered = vec![0u32; 7];
        for i in 0..3 {
            let t = Region::tile(5, 7, i, 3).expect("i < n");
            (t.y0..t.y1).for_each(|y| covered[y as usize] += 1);
            assert_eq!((t.x0, t.x1), (0, 5));
        }
        assert!(covered.iter().all(|&c| c == 1), "{covered:?}");
        assert_eq!(Region::tile(5, 7, 3, 3), None);
        assert_eq!(Region { x0: 2, y0: 9, x1: 50, y1: 12 }.clipped(10, 10), Region { x0: 2, y0: 9, x1: 10, y1: 10 });
        assert_eq!(Region { x0: 20, y0: 0, x1: 50, y1: 3 }.clipped(10, 10).n_pixels(), 0);
        assert_eq!(Region::full(4, 3).n_pixels(), 12);
    }
}
