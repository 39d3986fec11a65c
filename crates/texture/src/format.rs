//! Texel formats: what a texture stores per texel, at which precision, and how a colour becomes
//! a stored texel and back (OpenGL 1.5 §3.8.1, Tables 3.15-3.16 and 3.23).
//!
//! The formats are the ones Mesa's state tracker stores GL 1.x internal formats in on llvmpipe
//! (src/mesa/state_tracker/st_format.c's table, Mesa 22.3): GL_RGB5 becomes five bits a channel,
//! GL_RGBA2 four, GL_LUMINANCE4 eight, and so on, so that a texture quantizes as Mesa's does.
//! Every texel is kept expanded to RGBA by its base format (Table 3.23: luminance L becomes
//! (L, L, L, 1), intensity I becomes (I, I, I, I), alpha A becomes (0, 0, 0, A)); the texture
//! environment reads the base format beside it.

/// The base internal format of a texture (GL 1.5 Table 3.15): which components it has.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BaseFormat {
    /// GL_ALPHA: A only.
    Alpha,
    /// GL_LUMINANCE: L only.
    Luminance,
    /// GL_LUMINANCE_ALPHA: L and A.
    LuminanceAlpha,
    /// GL_INTENSITY: I, used as R, G, B and A.
    Intensity,
    /// GL_RGB.
    Rgb,
    /// GL_RGBA.
    Rgba,
    /// GL_DEPTH_COMPONENT (GL 1.4, ARB_depth_texture).
    Depth,
}

impl BaseFormat {
    /// Whether texels of this base format have an alpha of their own (otherwise alpha is 1,
    /// and texture environments take the fragment's alpha where Table 3.22 says so).
    #[must_use]
    pub fn has_alpha(self) -> bool {
        matches!(self, BaseFormat::Alpha | BaseFormat::LuminanceAlpha | BaseFormat::Intensity | BaseFormat::Rgba)
    }

    /// Whether texels of this base format have colour components (all but GL_ALPHA).
    #[must_use]
    pub fn has_color(self) -> bool {
        !matches!(self, BaseFormat::Alpha)
    }

    /// An RGBA colour reduced to this base format's components and expanded again as Table 3.23
    /// does: R is taken as luminance or intensity (Table 3.15 selects R, not a weighted sum).
    #[must_use]
    pub fn expand(self, c: [f32; 4]) -> [f32; 4] {
        let [r, g, b, a] = c;
        match self {
            BaseFormat::Alpha => [0.0, 0.0, 0.0, a],
            BaseFormat::Luminance | BaseFormat::Depth => [r, r, r, 1.0],
            BaseFormat::LuminanceAlpha => [r, r, r, a],
            BaseFormat::Intensity => [r, r, r, r],
            BaseFormat::Rgb => [r, g, b, 1.0],
            BaseFormat::Rgba => [r, g, b, a],
        }
    }
}

/// How a format keeps its texels in memory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Storage {
    /// Four 8-bit unsigned normalized components (formats of at most 8 bits a channel, quantized
    /// to their own bits first): what llvmpipe filters in 8.8 fixed point.
    Unorm8,
    /// Four 16-bit integers holding components of up to 16 bits (10-bit and 16-bit formats):
    /// filtered in floating point.
    Unorm16,
    /// One depth value in [0, 1], quantized to the format's bits.
    Depth,
}

/// A stored texel format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(missing_docs)] // each variant is the format its name spells
pub enum Format {
    Rgba8,
    Rgb8,
    Alpha8,
    Luminance8,
    LuminanceAlpha8,
    Intensity8,
    /// Four bits a channel (GL_RGBA4 and GL_RGBA2).
    Rgba4,
    /// Four bits a channel without alpha (GL_RGB4).
    Rgb4,
    /// Five bits a channel (GL_RGB5).
    Rgb5,
    Rgb5A1,
    Rgb565,
    R3G3B2,
    LuminanceAlpha4,
    Rgb10,
    Rgb10A2,
    Rgb16,
    Rgba16,
    Alpha16,
    Luminance16,
    LuminanceAlpha16,
    Intensity16,
    Depth16,
    Depth24,
    Depth32,
}

impl Format {
    /// The base internal format.
    #[must_use]
    pub fn base(self) -> BaseFormat {
        use Format as F;
        match self {
            F::Rgba8 | F::Rgba4 | F::Rgb5A1 | F::Rgb10A2 | F::Rgba16 => BaseFormat::Rgba,
            F::Rgb8 | F::Rgb4 | F::Rgb5 | F::Rgb565 | F::R3G3B2 | F::Rgb10 | F::Rgb16 => BaseFormat::Rgb,
            F::Alpha8 | F::Alpha16 => BaseFormat::Alpha,
            F::Luminance8 | F::Luminance16 => BaseFormat::Luminance,
            F::LuminanceAlpha8 | F::LuminanceAlpha4 | F::LuminanceAlpha16 => BaseFormat::LuminanceAlpha,
            F::Intensity8 | F::Intensity16 => BaseFormat::Intensity,
            F::Depth16 | F::Depth24 | F::Depth32 => BaseFormat::Depth,
        }
    }

    /// Bits of the stored red, green, blue and alpha components (for luminance and intensity
    /// formats the first entry is the luminance or intensity, for depth formats the depth),
    /// as glGetTexLevelParameter reports them.
    #[must_use]
    pub fn bits(self) -> [u8; 4] {
        use Format as F;
        match self {
            F::Rgba8 => [8, 8, 8, 8],
            F::Rgb8 => [8, 8, 8, 0],
            F::Alpha8 => [0, 0, 0, 8],
            F::Luminance8 | F::Intensity8 => [8, 0, 0, 0],
            F::LuminanceAlpha8 => [8, 0, 0, 8],
            F::Rgba4 => [4, 4, 4, 4],
            F::Rgb4 => [4, 4, 4, 0],
            F::Rgb5 => [5, 5, 5, 0],
            F::Rgb5A1 => [5, 5, 5, 1],
            F::Rgb565 => [5, 6, 5, 0],
            F::R3G3B2 => [3, 3, 2, 0],
            F::LuminanceAlpha4 => [4, 0, 0, 4],
            F::Rgb10 => [10, 10, 10, 0],
            F::Rgb10A2 => [10, 10, 10, 2],
            F::Rgb16 => [16, 16, 16, 0],
            F::Rgba16 => [16, 16, 16, 16],
            F::Alpha16 => [0, 0, 0, 16],
            F::Luminance16 | F::Intensity16 => [16, 0, 0, 0],
            F::LuminanceAlpha16 => [16, 0, 0, 16],
            F::Depth16 => [16, 0, 0, 0],
            F::Depth24 => [24, 0, 0, 0],
            F::Depth32 => [32, 0, 0, 0],
        }
    }

    /// How the texels are kept.
    #[must_use]
    pub fn storage(self) -> Storage {
        use Format as F;
        match self {
            F::Rgb10 | F::Rgb10A2 | F::Rgb16 | F::Rgba16 | F::Alpha16 | F::Luminance16 | F::LuminanceAlpha16 => {
                Storage::Unorm16
            }
            F::Intensity16 => Storage::Unorm16,
            F::Depth16 | F::Depth24 | F::Depth32 => Storage::Depth,
            _ => Storage::Unorm8,
        }
    }

    /// Bits of each expanded RGBA component: the stored bits distributed over R, G, B and A by
    /// the base format (Table 3.23), 0 for a component the format does not have.
    #[must_use]
    pub fn rgba_bits(self) -> [u8; 4] {
        let [r, g, b, a] = self.bits();
        match self.base() {
            BaseFormat::Alpha => [0, 0, 0, a],
            BaseFormat::Luminance | BaseFormat::Depth => [r, r, r, 0],
            BaseFormat::LuminanceAlpha => [r, r, r, a],
            BaseFormat::Intensity => [r, r, r, r],
            BaseFormat::Rgb | BaseFormat::Rgba => [r, g, b, a],
        }
    }

    /// Bytes a texel occupies here (what the limits on texture memory count).
    #[must_use]
    pub fn bytes_per_texel(self) -> usize {
        match self.storage() {
            Storage::Unorm8 | Storage::Depth => 4,
            Storage::Unorm16 => 8,
        }
    }
}

/// Rounds `x · max` to the nearest integer in [0, max], ties to even (Mesa's
/// `_mesa_float_to_unorm`; NaN becomes 0).
#[must_use]
pub fn float_to_unorm(x: f32, max: u32) -> u32 {
    if x.is_nan() || x <= 0.0 {
        0
    } else if x >= 1.0 {
        max
    } else {
        (x * max as f32).round_ties_even() as u32
    }
}

/// An unsigned normalized integer of `bits` bits (at most 8) widened to 8 bits:
/// round(q · 255 / (2^bits − 1)).
#[must_use]
pub fn widen_to_8(q: u32, bits: u8) -> u8 {
    let max = (1u32 << bits) - 1;
    ((q * 255 + max / 2) / max) as u8
}

/// A colour component quantized to an 8-bit-or-narrower channel and widened to 8 bits as
/// llvmpipe fetches it; a component the format does not have (0 bits) is 255 (alpha) or 0.
#[must_use]
pub fn quantize8(x: f32, bits: u8, absent: u8) -> u8 {
    match bits {
        0 => absent,
        8 => float_to_unorm(x, 255) as u8,
        b => widen_to_8(float_to_unorm(x, (1 << b) - 1), b),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn luminance_and_intensity_take_red_and_alpha_formats_keep_only_alpha() {
        let c = [0.25, 0.5, 0.75, 0.125];
        assert_eq!(BaseFormat::Luminance.expand(c), [0.25, 0.25, 0.25, 1.0]);
        assert_eq!(BaseFormat::Intensity.expand(c), [0.25; 4]);
        assert_eq!(BaseFormat::Alpha.expand(c), [0.0, 0.0, 0.0, 0.125]);
        assert_eq!(BaseFormat::LuminanceAlpha.expand(c), [0.25, 0.25, 0.25, 0.125]);
        assert_eq!(BaseFormat::Rgb.expand(c), [0.25, 0.5, 0.75, 1.0]);
    }

    #[test]
    fn quantization_rounds_to_the_nearest_step_of_the_channel() {
        // 8 bits: ties to even, as Mesa's _mesa_float_to_unorm (0.5 · 255 = 127.5 → 128).
        assert_eq!(quantize8(0.5, 8, 0), 128);
        assert_eq!(quantize8(0.3, 8, 0), 76, "76.5 in single precision rounds to even");
        assert_eq!(quantize8(-1.0, 8, 0), 0);
        assert_eq!(quantize8(2.0, 8, 0), 255);
        assert_eq!(quantize8(f32::NAN, 8, 0), 0);
        // 4 bits: 0.5 · 15 = 7.5 → 8, widened to 8 · 17 = 136.
        assert_eq!(quantize8(0.5, 4, 0), 136);
        // 5 bits: q = 16 of 31 widens to round(16 · 255 / 31) = 132.
        assert_eq!(widen_to_8(16, 5), 132);
        assert_eq!(widen_to_8(31, 5), 255);
        assert_eq!(widen_to_8(1, 1), 255);
        // Absent components.
        assert_eq!(quantize8(0.5, 0, 255), 255);
        for q in 0..=255u32 {
            assert_eq!(quantize8(q as f32 / 255.0, 8, 0), q as u8);
        }
    }

    #[test]
    fn expanded_bits_follow_the_base_format() {
        assert_eq!(Format::Luminance8.rgba_bits(), [8, 8, 8, 0]);
        assert_eq!(Format::Intensity16.rgba_bits(), [16; 4]);
        assert_eq!(Format::Alpha8.rgba_bits(), [0, 0, 0, 8]);
        assert_eq!(Format::Rgb565.rgba_bits(), [5, 6, 5, 0]);
        assert_eq!(Format::Rgb10A2.storage(), Storage::Unorm16);
        assert_eq!(Format::R3G3B2.storage(), Storage::Unorm8);
    }
}
