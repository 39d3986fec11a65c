//! Linear RGB colour: light intensities (L_a, L_d, L_s) and reflection coefficients (k_a, k_d, k_s).

use std::ops::{Add, AddAssign, Mul, MulAssign};

/// A linear RGB triple (lecture 6.1: three-colour theory).
///
/// Used both for light intensities and for reflectances; `*` between two colours is the
/// component-wise product (`k_d * L_d`), as in the lecture and in GL.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Color {
    /// Red.
    pub r: f32,
    /// Green.
    pub g: f32,
    /// Blue.
    pub b: f32,
}

impl Color {
    /// Black, (0, 0, 0).
    pub const BLACK: Color = Color::new(0.0, 0.0, 0.0);
    /// White, (1, 1, 1).
    pub const WHITE: Color = Color::new(1.0, 1.0, 1.0);

    /// A colour from its three components.
    #[must_use]
    pub const fn new(r: f32, g: f32, b: f32) -> Color {
        Color { r, g, b }
    }

    /// A grey with all three components equal to `v`.
    #[must_use]
    pub const fn splat(v: f32) -> Color {
        Color { r: v, g: v, b: v }
    }

    /// From an `[r, g, b]` array.
    #[must_use]
    pub const fn from_array(c: [f32; 3]) -> Color {
        Color::new(c[0], c[1], c[2])
    }

    /// As an `[r, g, b]` array.
    #[must_use]
    pub const fn to_array(self) -> [f32; 3] {
        [self.r, self.g, self.b]
    }

    /// Each component clamped to [0, 1] (GL 2.1 §2.14.6).
    #[must_use]
    pub fn clamp01(self) -> Color {
        Color::new(self.r.clamp(0.0, 1.0), self.g.clamp(0.0, 1.0), self.b.clamp(0.0, 1.0))
    }

    /// The largest component.
    #[must_use]
    pub fn max_component(self) -> f32 {
        self.r.max(self.g).max(self.b)
    }

    /// Mean of the three components.
    #[must_use]
    pub fn mean(self) -> f32 {
        (self.r + self.g + self.b) / 3.0
    }

    /// True when every component is finite.
    #[must_use]
    pub fn is_finite(self) -> bool {
        self.r.is_finite() && self.g.is_finite() && self.b.is_finite()
    }

    /// Linear interpolation `self + t (other − self)`.
    #[must_use]
    pub fn lerp(self, other: Color, t: f32) -> Color {
        self + (other + self * -1.0) * t
    }
}

impl Add for Color {
    type Output = Color;
    fn add(self, o: Color) -> Color {
        Color::new(self.r + o.r, self.g + o.g, self.b + o.b)
    }
}

impl AddAssign for Color {
    fn add_assign(&mut self, o: Color) {
        *self = *self + o;
    }
}

impl Mul for Color {
    type Output = Color;
    fn mul(self, o: Color) -> Color {
        Color::new(self.r * o.r, self.g * o.g, self.b * o.b)
    }
}

impl Mul<f32> for Color {
    type Output = Color;
    fn mul(self, s: f32) -> Color {
        Color::new(self.r * s, self.g * s, self.b * s)
    }
}

impl Mul<Color> for f32 {
    type Output = Color;
    fn mul(self, c: Color) -> Color {
        c * self
    }
}

impl MulAssign<f32> for Color {
    fn mul_assign(&mut self, s: f32) {
        *self = *self * s;
    }
}

impl std::iter::Sum for Color {
    fn sum<I: Iterator<Item = Color>>(iter: I) -> Color {
        iter.fold(Color::BLACK, |a, b| a + b)
    }
}

/// sRGB transfer function (IEC 61966-2-1) of one linear component in [0, 1].
#[must_use]
pub fn linear_to_srgb(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    if x <= 0.003_130_8 { 12.92 * x } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 }
}

/// Inverse sRGB transfer function of one encoded component in [0, 1].
#[must_use]
pub fn srgb_to_linear(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    if x <= 0.040_45 { x / 12.92 } else { ((x + 0.055) / 1.055).powf(2.4) }
}

/// Quantise a value in [0, 1] to 8 bits with round-to-nearest, as GL does for UNORM8
/// framebuffers (GL 2.1 §2.14.9: c·(2^8 − 1) rounded).
#[must_use]
#[inline]
pub fn to_unorm8(x: f32) -> u8 {
    // Written so that NaN maps to 0 rather than relying on cast saturation alone.
    let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
    (x * 255.0 + 0.5) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn product_is_component_wise() {
        let k_d = Color::new(0.5, 0.25, 1.0);
        let l_d = Color::new(1.0, 2.0, 0.5);
        assert_eq!(k_d * l_d, Color::new(0.5, 0.5, 0.5));
    }

    #[test]
    fn srgb_round_trips_and_hits_known_points() {
        assert_eq!(linear_to_srgb(0.0), 0.0);
        assert!((linear_to_srgb(1.0) - 1.0).abs() < 1e-6);
        // 0.5 linear encodes to 0.735357 (closed form 1.055·0.5^(1/2.4) − 0.055).
        assert!((linear_to_srgb(0.5) - 0.735_357).abs() < 1e-5);
        for i in 0..=100 {
            let x = i as f32 / 100.0;
            assert!((srgb_to_linear(linear_to_srgb(x)) - x).abs() < 1e-5);
        }
    }

    #[test]
    fn unorm8_rounds_to_nearest_and_maps_nan_to_zero() {
        assert_eq!(to_unorm8(0.0), 0);
        assert_eq!(to_unorm8(1.0), 255);
        assert_eq!(to_unorm8(0.5), 128); // 127.5 rounds up
        assert_eq!(to_unorm8(0.499 / 255.0), 0);
        assert_eq!(to_unorm8(f32::NAN), 0);
        assert_eq!(to_unorm8(7.0), 255);
        assert_eq!(to_unorm8(-1.0), 0);
    }
}
