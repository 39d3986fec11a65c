//! Differences between two images in 8-bit steps: RMSE, largest difference, and the share of
//! pixels within k/255, for golden tests and for the GL conformance tests against Mesa.

use illum_core::Image;
use illum_core::color::to_unorm8;

/// The two images do not have the same size.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("images differ in size: {}x{} and {}x{}", .a.0, .a.1, .b.0, .b.1)]
pub struct SizeMismatch {
    /// Width and height of the first image.
    pub a: (u32, u32),
    /// Width and height of the second image.
    pub b: (u32, u32),
}

/// How two images of one size differ, after both are quantised to 8 bits as a GL UNORM8
/// framebuffer would store them (`to_unorm8`: clamp, ×255, round to nearest).
///
/// Comparing quantised values makes a float image and its PNG equal, and a difference of 1 is
/// one code value, the unit in which Mesa's outputs are compared (FACTS.md: llvmpipe and softpipe
/// agree "within 1" with RMSE ≤ 0.7).
#[derive(Clone, Debug, PartialEq)]
pub struct DiffStats {
    /// `histogram[k]`: pixels whose largest channel difference is k steps.
    histogram: Box<[u64; 256]>,
    /// Σ over pixels and channels of the squared difference, in steps².
    sum_sq: u64,
}

impl DiffStats {
    /// Compares `a` and `b` pixel by pixel.
    ///
    /// # Errors
    /// [`SizeMismatch`] when the sizes differ.
    pub fn between(a: &Image, b: &Image) -> Result<DiffStats, SizeMismatch> {
        if (a.width, a.height) != (b.width, b.height) {
            return Err(SizeMismatch { a: (a.width, a.height), b: (b.width, b.height) });
        }
        let mut histogram = Box::new([0u64; 256]);
        let mut sum_sq = 0u64;
        for (pa, pb) in a.pixels.iter().zip(&b.pixels) {
            let mut largest = 0u8;
            for (x, y) in pa.to_array().into_iter().zip(pb.to_array()) {
                let d = to_unorm8(x).abs_diff(to_unorm8(y));
                largest = largest.max(d);
                sum_sq += u64::from(d) * u64::from(d);
            }
            histogram[usize::from(largest)] += 1;
        }
        Ok(DiffStats { histogram, sum_sq })
    }

    /// Number of pixels compared.
    #[must_use]
    pub fn n_pixels(&self) -> u64 {
        self.histogram.iter().sum()
    }

    /// Root mean square difference over all pixels and channels, in 8-bit steps.
    #[must_use]
    pub fn rmse(&self) -> f64 {
        let n = self.n_pixels() * 3;
        if n == 0 { 0.0 } else { (self.sum_sq as f64 / n as f64).sqrt() }
    }

    /// The largest difference in any channel of any pixel, in 8-bit steps.
    #[must_use]
    pub fn max_diff(&self) -> u8 {
        self.histogram.iter().rposition(|&c| c > 0).map_or(0, |k| k as u8)
    }

    /// Number of pixels with some channel differing by more than `k` steps.
    #[must_use]
    pub fn n_over(&self, k: u8) -> u64 {
        self.histogram[usize::from(k) + 1..].iter().sum()
    }

    /// Share (0 to 1) of pixels whose every channel is within `k` steps; 1 for empty images.
    #[must_use]
    pub fn share_within(&self, k: u8) -> f64 {
        let n = self.n_pixels();
        if n == 0 { 1.0 } else { 1.0 - self.n_over(k) as f64 / n as f64 }
    }

    /// True when the quantised images are equal.
    #[must_use]
    pub fn is_identical(&self) -> bool {
        self.max_diff() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use illum_core::Color;

    #[test]
    fn hand_computed_statistics_of_a_four_pixel_image() {
        let a = Image::new(2, 2, Color::BLACK);
        let mut b = a.clone();
        b.set(0, 0, Color::new(1.0 / 255.0, 0.0, 0.0)); // one channel 1 step
        b.set(1, 0, Color::new(3.0 / 255.0, 4.0 / 255.0, 0.0)); // 3 and 4 steps
        let s = DiffStats::between(&a, &b).unwrap();
        assert_eq!(s.n_pixels(), 4);
        assert_eq!(s.max_diff(), 4);
        // (1 + 9 + 16) / 12 channels.
        assert!((s.rmse() - (26.0f64 / 12.0).sqrt()).abs() < 1e-12);
        assert_eq!(s.n_over(0), 2);
        assert_eq!(s.n_over(3), 1);
        assert_eq!(s.n_over(4), 0);
        assert_eq!(s.share_within(1), 0.75);
        assert!(!s.is_identical());
    }

    #[test]
    fn quantisation_hides_sub_step_differences_and_clamps() {
        let a = Image::new(1, 1, Color::new(0.5, 2.0, -1.0));
        let b = Image::new(1, 1, Color::new(0.5 + 0.4 / 255.0, 1.0, 0.0));
        assert!(DiffStats::between(&a, &b).unwrap().is_identical());
    }

    #[test]
    fn different_sizes_are_an_error() {
        let err = DiffStats::between(&Image::new(2, 3, Color::BLACK), &Image::new(3, 2, Color::BLACK)).unwrap_err();
        assert_eq!(err.to_string(), "images differ in size: 2x3 and 3x2");
        let empty = DiffStats::between(&Image::new(0, 0, Color::BLACK), &Image::new(0, 0, Color::WHITE)).unwrap();
        assert_eq!((empty.rmse(), empty.share_within(0), empty.max_diff()), (0.0, 1.0, 0));
    }
}
