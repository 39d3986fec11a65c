//! One texture image (a mipmap level or a cube face's level): its size, its border and its
//! texels in a [`Format`].
//!
//! Texel (i, j, k) of an image with border b exists for −b ≤ i < w + b (and likewise j, k on
//! the axes the image has); i < 0 or i ≥ w address the border (GL 1.5 §3.8.1).

use crate::format::{BaseFormat, Format, Storage, float_to_unorm, quantize8};

/// The most texels one image may hold (2^28: a 16384 × 16384 image). Checked before anything
/// is allocated.
pub const MAX_TEXELS: u64 = 1 << 28;

/// Why an image cannot be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ImageError {
    /// A width, height or depth of 0 with a non-zero other size, or a border other than 0 or 1.
    #[error("invalid image size {width}x{height}x{depth} with border {border}")]
    InvalidSize {
        /// Width without the border.
        width: u32,
        /// Height without the border.
        height: u32,
        /// Depth without the border.
        depth: u32,
        /// Border width.
        border: u32,
    },
    /// More than [`MAX_TEXELS`] texels.
    #[error("image of {texels} texels is larger than the limit of {MAX_TEXELS}")]
    TooLarge {
        /// The texels asked for, border included.
        texels: u64,
    },
}

/// The texels of an image, border included, in row-major order (i fastest, then j, then k).
#[derive(Clone, Debug, PartialEq)]
pub enum Texels {
    /// [`Storage::Unorm8`]: RGBA expanded by the base format, each component widened to 8 bits.
    Unorm8(Vec<[u8; 4]>),
    /// [`Storage::Unorm16`]: RGBA expanded by the base format, each component the stored
    /// integer of its bits (see [`Format::rgba_bits`]).
    Unorm16(Vec<[u16; 4]>),
    /// [`Storage::Depth`]: depth in [0, 1], quantized to the format's bits.
    Depth(Vec<f32>),
}

/// One texture image.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    format: Format,
    /// 1, 2 or 3: the axes the image has (the border applies on those only).
    dims: u8,
    width: u32,
    height: u32,
    depth: u32,
    border: u32,
    texels: Texels,
}

impl Image {
    /// An image of `dims` axes (1, 2 or 3), `width × height × depth` texels inside a border of
    /// `border` (0 or 1) texels, every texel (0, 0, 0, 0) expanded by the base format. A size
    /// of 0 on any axis makes an empty image (GL allows it; it makes a texture incomplete).
    /// For `dims` < 3 the unused sizes must be 1.
    ///
    /// # Errors
    /// [`ImageError`] for a bad border or unused size, or more than [`MAX_TEXELS`] texels.
    pub fn new(
        format: Format,
        dims: u8,
        width: u32,
        height: u32,
        depth: u32,
        border: u32,
    ) -> Result<Image, ImageError> {
        let bad = || ImageError::InvalidSize { width, height, depth, border };
        if border > 1 || !(1..=3).contains(&dims) || (dims < 2 && height != 1) || (dims < 3 && depth != 1) {
            return Err(bad());
        }
        let stored =
            |n: u32, axis: u8| if axis <= dims && n > 0 { u64::from(n) + 2 * u64::from(border) } else { u64::from(n) };
        let texels = stored(width, 1) * stored(height, 2) * stored(depth, 3);
        if texels > MAX_TEXELS {
            return Err(ImageError::TooLarge { texels });
        }
        let n = texels as usize;
        let zero = format.base().expand([0.0; 4]);
        let texels = match format.storage() {
            Storage::Unorm8 => Texels::Unorm8(vec![encode8(format, zero); n]),
            Storage::Unorm16 => Texels::Unorm16(vec![encode16(format, zero); n]),
            Storage::Depth => Texels::Depth(vec![0.0; n]),
        };
        Ok(Image { format, dims, width, height, depth, border, texels })
    }

    /// The format.
    #[must_use]
    pub fn format(&self) -> Format {
        self.format
    }

    /// Width without the border.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height without the border (1 for 1D images).
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Depth without the border (1 for 1D and 2D images).
    #[must_use]
    pub fn depth(&self) -> u32 {
        self.depth
    }

    /// The border width (0 or 1).
    #[must_use]
    pub fn border(&self) -> u32 {
        self.border
    }

    /// The axes the image has: 1, 2 or 3.
    #[must_use]
    pub fn dims(&self) -> u8 {
        self.dims
    }

    /// Whether the image holds no texels.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.width == 0 || self.height == 0 || self.depth == 0
    }

    /// The stored texels.
    #[must_use]
    pub fn texels(&self) -> &Texels {
        &self.texels
    }

    fn stored(&self, axis: u8) -> u32 {
        let n = [self.width, self.height, self.depth][usize::from(axis - 1)];
        if axis <= self.dims { n + 2 * self.border } else { n }
    }

    /// The storage index of texel (i, j, k), or `None` outside the image and its border.
    #[inline]
    #[must_use]
    pub fn index(&self, i: i32, j: i32, k: i32) -> Option<usize> {
        let b = self.border as i32;
        let off = |v: i32, axis: u8| if axis <= self.dims { v + b } else { v };
        let (x, y, z) = (off(i, 1), off(j, 2), off(k, 3));
        let (sw, sh, sd) = (self.stored(1) as i32, self.stored(2) as i32, self.stored(3) as i32);
        if x < 0 || y < 0 || z < 0 || x >= sw || y >= sh || z >= sd {
            return None;
        }
        Some((z as usize * sh as usize + y as usize) * sw as usize + x as usize)
    }

    /// Stores an RGBA colour at texel (i, j, k), reduced to the base format's components and
    /// quantized to the format's bits; outside the image it does nothing.
    pub fn set(&mut self, i: i32, j: i32, k: i32, rgba: [f32; 4]) {
        let Some(at) = self.index(i, j, k) else { return };
        let c = self.format.base().expand(rgba);
        match &mut self.texels {
            Texels::Unorm8(t) => t[at] = encode8(self.format, c),
            Texels::Unorm16(t) => t[at] = encode16(self.format, c),
            Texels::Depth(t) => t[at] = encode_depth(self.format, rgba[0]),
        }
    }

    /// Stores a depth value at texel (i, j, k) of a depth image (others: as a luminance).
    pub fn set_depth(&mut self, i: i32, j: i32, k: i32, depth: f32) {
        self.set(i, j, k, [depth, depth, depth, 1.0]);
    }

    /// Texel (i, j, k) as an RGBA colour in [0, 1] (a depth texel as (d, d, d, 1)); `None`
    /// outside the image and its border.
    #[must_use]
    pub fn get(&self, i: i32, j: i32, k: i32) -> Option<[f32; 4]> {
        self.index(i, j, k).map(|at| self.texel_f32(at))
    }

    /// The texel at storage index `at` as 8-bit components (only for [`Storage::Unorm8`]).
    #[inline]
    #[must_use]
    pub fn texel8(&self, at: usize) -> [u8; 4] {
        match &self.texels {
            Texels::Unorm8(t) => t[at],
            _ => self.texel_f32(at).map(|c| float_to_unorm(c, 255) as u8),
        }
    }

    /// The texel at storage index `at` as floats: 8-bit components as llvmpipe converts them,
    /// q · (1/255) in single precision; wider ones q / (2^bits − 1).
    #[inline]
    #[must_use]
    pub fn texel_f32(&self, at: usize) -> [f32; 4] {
        match &self.texels {
            Texels::Unorm8(t) => t[at].map(unorm8_to_f32),
            Texels::Unorm16(t) => {
                let bits = self.format.rgba_bits();
                std::array::from_fn(|c| match bits[c] {
                    0 => absent(c),
                    b => f32::from(t[at][c]) / ((1u32 << b) - 1) as f32,
                })
            }
            Texels::Depth(t) => [t[at], t[at], t[at], 1.0],
        }
    }

    /// The depth at storage index `at` of a depth image (the red component otherwise).
    #[inline]
    #[must_use]
    pub fn depth_at(&self, at: usize) -> f32 {
        match &self.texels {
            Texels::Depth(t) => t[at],
            _ => self.texel_f32(at)[0],
        }
    }
}

/// An 8-bit unorm component as llvmpipe's sampler converts it to float: q · (1/255).
#[inline]
#[must_use]
pub fn unorm8_to_f32(q: u8) -> f32 {
    const SCALE: f32 = (1.0f64 / 255.0) as f32;
    f32::from(q) * SCALE
}

/// The value of a component a format does not have: 1 for alpha, 0 for colour.
fn absent(c: usize) -> f32 {
    if c == 3 { 1.0 } else { 0.0 }
}

fn encode8(format: Format, c: [f32; 4]) -> [u8; 4] {
    let bits = format.rgba_bits();
    std::array::from_fn(|i| quantize8(c[i], bits[i], if i == 3 { 255 } else { 0 }))
}

fn encode16(format: Format, c: [f32; 4]) -> [u16; 4] {
    let bits = format.rgba_bits();
    std::array::from_fn(|i| match bits[i] {
        0 => 0,
        b => float_to_unorm(c[i], (1 << b) - 1) as u16,
    })
}

fn encode_depth(format: Format, d: f32) -> f32 {
    let d = if d.is_nan() { 0.0 } else { d.clamp(0.0, 1.0) };
    match format.bits()[0] {
        32 => d,
        b => {
            let max = (1u32 << b) - 1;
            (f64::from(float_to_unorm(d, max)) / f64::from(max)) as f32
        }
    }
}

/// Whether an image of this base format is a depth image.
#[must_use]
pub fn is_depth(base: BaseFormat) -> bool {
    base == BaseFormat::Depth
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn borders_add_one_texel_on_each_side_of_each_axis_the_image_has() {
        let mut im = Image::new(Format::Rgba8, 2, 4, 2, 1, 1).expect("valid");
        assert_eq!(im.index(-1, -1, 0), Some(0));
        assert_eq!(im.index(4, 2, 0), Some(3 * 6 + 5));
        assert_eq!(im.index(5, 0, 0), None);
        assert_eq!(im.index(0, 0, 1), None, "no border on the axis a 2D image lacks");
        im.set(-1, 2, 0, [1.0, 0.5, 0.0, 1.0]);
        assert_eq!(im.get(-1, 2, 0), Some([1.0, 128.0 / 255.0, 0.0, 1.0]));
        assert_eq!(im.get(0, 0, 0), Some([0.0; 4]));
    }

    #[test]
    fn formats_without_alpha_read_alpha_one_and_luminance_reads_red() {
        let mut l = Image::new(Format::Luminance8, 1, 2, 1, 1, 0).expect("valid");
        l.set(1, 0, 0, [0.2, 0.9, 0.9, 0.0]);
        let g = unorm8_to_f32(51);
        assert_eq!(l.get(1, 0, 0), Some([g, g, g, 1.0]));
        let mut w = Image::new(Format::Rgb10, 2, 1, 1, 1, 0).expect("valid");
        w.set(0, 0, 0, [1.0, 0.5, 0.0, 0.0]);
        assert_eq!(w.get(0, 0, 0), Some([1.0, 512.0 / 1023.0, 0.0, 1.0]));
        let mut d = Image::new(Format::Depth16, 2, 1, 1, 1, 0).expect("valid");
        d.set_depth(0, 0, 0, 0.5);
        assert_eq!(d.depth_at(0), (32768.0f64 / 65535.0) as f32);
    }

    #[test]
    fn sizes_are_checked_before_allocating() {
        assert!(matches!(Image::new(Format::Rgba8, 2, 4, 4, 1, 2), Err(ImageError::InvalidSize { .. })));
        assert!(matches!(Image::new(Format::Rgba8, 1, 4, 4, 1, 0), Err(ImageError::InvalidSize { .. })));
        assert!(matches!(Image::new(Format::Rgba8, 3, 65536, 65536, 65536, 0), Err(ImageError::TooLarge { .. })));
        let empty = Image::new(Format::Rgba8, 2, 0, 0, 1, 0).expect("an empty image is allowed");
        assert!(empty.is_empty());
    }
}
