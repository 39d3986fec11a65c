//! Texture images from and to application memory (OpenGL 1.5 §3.6.1, §3.6.4, §3.8.1, §6.1.4):
//! the pixel-store state, the formats and types of image data (packed types of GL 1.2 included),
//! and the internal formats textures store them in.
//!
//! Unpacking reads groups of components from memory laid out by GL_UNPACK_ROW_LENGTH,
//! _SKIP_PIXELS, _SKIP_ROWS, _SKIP_IMAGES, _IMAGE_HEIGHT, _ALIGNMENT and _SWAP_BYTES, converts
//! each component to a float by Table 2.9 (c / (2^b − 1) for unsigned, (2c + 1) / (2^b − 1) for
//! signed types), makes RGBA of it (a luminance copied to R, G and B; missing colour components
//! 0, missing alpha 1) and clamps to [0, 1]. Pixel transfer (scale, bias, maps) is the pixel
//! path's and has its default, identity values here. Colour-index and stencil data and
//! GL_BITMAP are refused (see [`Refused`]).

use illum_texture::Format;

use crate::consts::*;
use crate::error::GlError;

/// The unpack or pack half of glPixelStore (GL 1.5 Table 3.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct PixelStore {
    pub(crate) swap_bytes: bool,
    pub(crate) lsb_first: bool,
    pub(crate) row_length: usize,
    pub(crate) skip_rows: usize,
    pub(crate) skip_pixels: usize,
    pub(crate) alignment: usize,
    pub(crate) image_height: usize,
    pub(crate) skip_images: usize,
}

impl Default for PixelStore {
    fn default() -> PixelStore {
        PixelStore {
            swap_bytes: false,
            lsb_first: false,
            row_length: 0,
            skip_rows: 0,
            skip_pixels: 0,
            alignment: 4,
            image_height: 0,
            skip_images: 0,
        }
    }
}

/// What image data a format and type describe.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct PixelFormat {
    /// Which of R, G, B, A (indices 0..4) each element of a group holds, in memory order; for
    /// luminance, index 0 copied to R, G and B (flagged by `luminance`); for depth, index 0.
    components: [usize; 4],
    n: usize,
    luminance: bool,
    pub(crate) depth: bool,
    ty: ComponentType,
}

/// How one element (or one packed group) is stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum ComponentType {
    UnsignedByte,
    Byte,
    UnsignedShort,
    Short,
    UnsignedInt,
    Int,
    Float,
    /// A packed type: its size in bytes and each component's (shift, bits) in memory order.
    Packed(usize, [(u32, u32); 4]),
}

impl ComponentType {
    fn size(self) -> usize {
        match self {
            ComponentType::UnsignedByte | ComponentType::Byte => 1,
            ComponentType::UnsignedShort | ComponentType::Short => 2,
            ComponentType::UnsignedInt | ComponentType::Int | ComponentType::Float => 4,
            ComponentType::Packed(s, _) => s,
        }
    }
}

/// A format or type that is valid GL but not built here: colour-index and stencil image data,
/// and GL_BITMAP (their conversion needs the pixel maps of the pixel path). Reported as
/// GL_INVALID_ENUM with a message on stderr, never taken silently.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Refused(pub(crate) &'static str);

/// The packed type `ty` with components of `bits` from the most significant (`rev` false) or
/// least significant (`rev` true) end.
fn packed(size: usize, bits: [u32; 4], n: usize, rev: bool) -> ComponentType {
    let total = size as u32 * 8;
    let mut out = [(0u32, 0u32); 4];
    let mut used = 0;
    for (i, &b) in bits.iter().enumerate().take(n) {
        out[i] = if rev { (used, b) } else { (total - used - b, b) };
        used += b;
    }
    ComponentType::Packed(size, out)
}

/// The image data of `format` and `ty` (GL 1.5 Tables 3.5-3.8), or the error: GL_INVALID_ENUM
/// for enumerants that are no format or type, GL_INVALID_OPERATION for a packed type with a
/// format of the wrong number of components.
pub(crate) fn pixel_format(format: u32, ty: u32) -> Result<PixelFormat, Result<GlError, Refused>> {
    let (components, n, luminance, depth) = match format {
        GL_RED => ([0, 0, 0, 0], 1, false, false),
        GL_GREEN => ([1, 0, 0, 0], 1, false, false),
        GL_BLUE => ([2, 0, 0, 0], 1, false, false),
        GL_ALPHA => ([3, 0, 0, 0], 1, false, false),
        GL_RGB => ([0, 1, 2, 0], 3, false, false),
        GL_BGR => ([2, 1, 0, 0], 3, false, false),
        GL_RGBA => ([0, 1, 2, 3], 4, false, false),
        GL_BGRA => ([2, 1, 0, 3], 4, false, false),
        GL_LUMINANCE => ([0, 0, 0, 0], 1, true, false),
        GL_LUMINANCE_ALPHA => ([0, 3, 0, 0], 2, true, false),
        GL_DEPTH_COMPONENT => ([0, 0, 0, 0], 1, false, true),
        GL_COLOR_INDEX | GL_STENCIL_INDEX => {
            return Err(Err(Refused("colour-index and stencil texture image data (they need glPixelMap)")));
        }
        _ => return Err(Ok(GlError::InvalidEnum)),
    };
    let wrong = Err(Ok(GlError::InvalidOperation));
    let ty = match ty {
        GL_UNSIGNED_BYTE => ComponentType::UnsignedByte,
        GL_BYTE => ComponentType::Byte,
        GL_UNSIGNED_SHORT => ComponentType::UnsignedShort,
        GL_SHORT => ComponentType::Short,
        GL_UNSIGNED_INT => ComponentType::UnsignedInt,
        GL_INT => ComponentType::Int,
        GL_FLOAT => ComponentType::Float,
        GL_BITMAP => return Err(Err(Refused("GL_BITMAP texture image data"))),
        GL_UNSIGNED_BYTE_3_3_2 | GL_UNSIGNED_BYTE_2_3_3_REV | GL_UNSIGNED_SHORT_5_6_5 | GL_UNSIGNED_SHORT_5_6_5_REV
            if format != GL_RGB =>
        {
            return wrong;
        }
        GL_UNSIGNED_SHORT_4_4_4_4
        | GL_UNSIGNED_SHORT_4_4_4_4_REV
        | GL_UNSIGNED_SHORT_5_5_5_1
        | GL_UNSIGNED_SHORT_1_5_5_5_REV
        | GL_UNSIGNED_INT_8_8_8_8
        | GL_UNSIGNED_INT_8_8_8_8_REV
        | GL_UNSIGNED_INT_10_10_10_2
        | GL_UNSIGNED_INT_2_10_10_10_REV
            if format != GL_RGBA && format != GL_BGRA =>
        {
            return wrong;
        }
        GL_UNSIGNED_BYTE_3_3_2 => packed(1, [3, 3, 2, 0], 3, false),
        GL_UNSIGNED_BYTE_2_3_3_REV => packed(1, [3, 3, 2, 0], 3, true),
        GL_UNSIGNED_SHORT_5_6_5 => packed(2, [5, 6, 5, 0], 3, false),
        GL_UNSIGNED_SHORT_5_6_5_REV => packed(2, [5, 6, 5, 0], 3, true),
        GL_UNSIGNED_SHORT_4_4_4_4 => packed(2, [4; 4], 4, false),
        GL_UNSIGNED_SHORT_4_4_4_4_REV => packed(2, [4; 4], 4, true),
        GL_UNSIGNED_SHORT_5_5_5_1 => packed(2, [5, 5, 5, 1], 4, false),
        GL_UNSIGNED_SHORT_1_5_5_5_REV => packed(2, [5, 5, 5, 1], 4, true),
        GL_UNSIGNED_INT_8_8_8_8 => packed(4, [8; 4], 4, false),
        GL_UNSIGNED_INT_8_8_8_8_REV => packed(4, [8; 4], 4, true),
        GL_UNSIGNED_INT_10_10_10_2 => packed(4, [10, 10, 10, 2], 4, false),
        GL_UNSIGNED_INT_2_10_10_10_REV => packed(4, [10, 10, 10, 2], 4, true),
        _ => return Err(Ok(GlError::InvalidEnum)),
    };
    Ok(PixelFormat { components, n, luminance, depth, ty })
}

impl PixelFormat {
    /// Bytes of one group (one pixel).
    pub(crate) fn group_bytes(&self) -> usize {
        match self.ty {
            ComponentType::Packed(s, _) => s,
            t => t.size() * self.n,
        }
    }

    /// Elements per group as the row-length arithmetic counts them (1 for packed types).
    fn elements(&self) -> usize {
        if matches!(self.ty, ComponentType::Packed(..)) { 1 } else { self.n }
    }
}

/// Where the rows and images of a `w × h × d` image lie in memory under `store` (GL 1.5
/// §3.6.4, "Unpacking"): the byte offset of the first group, of a row, of an image.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Layout {
    first: usize,
    row: usize,
    image: usize,
    group: usize,
    /// Bytes from the start of memory through the last byte of the image.
    pub(crate) extent: usize,
}

/// The memory layout of an image, or `None` if it does not fit in the address space.
pub(crate) fn layout(store: &PixelStore, f: &PixelFormat, w: usize, h: usize, d: usize) -> Option<Layout> {
    let s = f.ty.size();
    let n = f.elements();
    let a = store.alignment.max(1);
    let l = if store.row_length > 0 { store.row_length } else { w };
    // Elements per row: k = n·l, rounded up to the alignment when elements are smaller.
    let k_bytes = if s >= a {
        n.checked_mul(l)?.checked_mul(s)?
    } else {
        s.checked_mul(n)?.checked_mul(l)?.div_ceil(a).checked_mul(a)?
    };
    let rows = if store.image_height > 0 { store.image_height } else { h };
    let image = k_bytes.checked_mul(rows)?;
    let group = f.group_bytes();
    let first = store
        .skip_pixels
        .checked_mul(group)?
        .checked_add(store.skip_rows.checked_mul(k_bytes)?)?
        .checked_add(store.skip_images.checked_mul(image)?)?;
    let extent = if w == 0 || h == 0 || d == 0 {
        0
    } else {
        first
            .checked_add((d - 1).checked_mul(image)?)?
            .checked_add((h - 1).checked_mul(k_bytes)?)?
            .checked_add(w.checked_mul(group)?)?
    };
    Some(Layout { first, row: k_bytes, image, group, extent })
}

/// Reads the group at `at` as RGBA floats in [0, 1] (depth in R).
fn read_group(f: &PixelFormat, swap: bool, bytes: &[u8]) -> [f32; 4] {
    let word = |b: &[u8]| -> u64 {
        let mut v = 0u64;
        if swap {
            for &x in b {
                v = v << 8 | u64::from(x);
            }
        } else {
            for &x in b.iter().rev() {
                v = v << 8 | u64::from(x);
            }
        }
        v
    };
    let mut vals = [0f32; 4];
    match f.ty {
        ComponentType::Packed(size, fields) => {
            let v = word(&bytes[..size]);
            for (i, &(shift, bits)) in fields.iter().enumerate().take(f.n) {
                let max = (1u64 << bits) - 1;
                vals[i] = ((v >> shift) & max) as f32 / max as f32;
            }
        }
        t => {
            let s = t.size();
            for (i, v) in vals.iter_mut().enumerate().take(f.n) {
                let raw = word(&bytes[i * s..(i + 1) * s]);
                *v = match t {
                    ComponentType::UnsignedByte => raw as f32 / 255.0,
                    ComponentType::Byte => (2.0 * f64::from(raw as u8 as i8) + 1.0) as f32 / 255.0,
                    ComponentType::UnsignedShort => raw as f32 / 65535.0,
                    ComponentType::Short => ((2.0 * f64::from(raw as u16 as i16) + 1.0) / 65535.0) as f32,
                    ComponentType::UnsignedInt => (raw as f64 / 4_294_967_295.0) as f32,
                    ComponentType::Int => ((2.0 * f64::from(raw as u32 as i32) + 1.0) / 4_294_967_295.0) as f32,
                    ComponentType::Float => f32::from_bits(raw as u32),
                    ComponentType::Packed(..) => unreachable!("handled above"),
                };
            }
        }
    }
    let mut rgba = [0.0, 0.0, 0.0, 1.0];
    if f.luminance {
        rgba[0] = vals[0];
        rgba[1] = vals[0];
        rgba[2] = vals[0];
        if f.n == 2 {
            rgba[3] = vals[1];
        }
    } else {
        for i in 0..f.n {
            rgba[f.components[i]] = vals[i];
        }
    }
    rgba.map(|c| if c.is_nan() { 0.0 } else { c.clamp(0.0, 1.0) })
}

/// The `w × h × d` groups of an image in `data` as RGBA floats, row by row from the first.
///
/// # Errors
/// GL_INVALID_OPERATION when `data` is shorter than the layout needs.
pub(crate) fn unpack(
    store: &PixelStore,
    f: &PixelFormat,
    (w, h, d): (usize, usize, usize),
    data: &[u8],
) -> Result<Vec<[f32; 4]>, GlError> {
    let lay = layout(store, f, w, h, d).ok_or(GlError::InvalidValue)?;
    if data.len() < lay.extent {
        return Err(GlError::InvalidOperation);
    }
    let mut out = Vec::with_capacity(w * h * d);
    for k in 0..d {
        for j in 0..h {
            let row = lay.first + k * lay.image + j * lay.row;
            for i in 0..w {
                let at = row + i * lay.group;
                out.push(read_group(f, store.swap_bytes, &data[at..at + lay.group]));
            }
        }
    }
    Ok(out)
}

/// Writes RGBA floats (already reduced to what the format returns) as groups of `f` into
/// `out` laid out by `store` (the pack state; glGetTexImage).
pub(crate) fn pack(
    store: &PixelStore,
    f: &PixelFormat,
    (w, h, d): (usize, usize, usize),
    texels: &[[f32; 4]],
    out: &mut [u8],
) {
    let Some(lay) = layout(store, f, w, h, d) else { return };
    if out.len() < lay.extent {
        return;
    }
    let put = |bytes: &mut [u8], v: u64| {
        let n = bytes.len();
        for (i, b) in bytes.iter_mut().enumerate() {
            let shift = if store.swap_bytes { 8 * (n - 1 - i) } else { 8 * i };
            *b = (v >> shift) as u8;
        }
    };
    let unorm = |c: f32, max: f64| (f64::from(c.clamp(0.0, 1.0)) * max).round() as u64;
    let snorm = |c: f32, max: f64| ((f64::from(c.clamp(-1.0, 1.0)) * max - 1.0) / 2.0).round() as i64 as u64;
    for k in 0..d {
        for j in 0..h {
            for i in 0..w {
                let c = texels[(k * h + j) * w + i];
                let vals: [f32; 4] = if f.luminance {
                    [c[0], c[3], 0.0, 0.0]
                } else {
                    std::array::from_fn(|e| if e < f.n { c[f.components[e]] } else { 0.0 })
                };
                let at = lay.first + k * lay.image + j * lay.row + i * lay.group;
                let group = &mut out[at..at + lay.group];
                match f.ty {
                    ComponentType::Packed(size, fields) => {
                        let mut v = 0u64;
                        for (e, &(shift, bits)) in fields.iter().enumerate().take(f.n) {
                            v |= unorm(vals[e], ((1u64 << bits) - 1) as f64) << shift;
                        }
                        put(&mut group[..size], v);
                    }
                    t => {
                        let s = t.size();
                        for (e, &c) in vals.iter().enumerate().take(f.n) {
                            let v = match t {
                                ComponentType::UnsignedByte => unorm(c, 255.0),
                                ComponentType::Byte => snorm(c, 255.0) & 0xff,
                                ComponentType::UnsignedShort => unorm(c, 65535.0),
                                ComponentType::Short => snorm(c, 65535.0) & 0xffff,
                                ComponentType::UnsignedInt => unorm(c, 4_294_967_295.0),
                                ComponentType::Int => snorm(c, 4_294_967_295.0) & 0xffff_ffff,
                                ComponentType::Float => u64::from(c.to_bits()),
                                ComponentType::Packed(..) => unreachable!("handled above"),
                            };
                            put(&mut group[e * s..(e + 1) * s], v);
                        }
                    }
                }
            }
        }
    }
}

/// The data of stencil indices of type `ty` read back (glReadPixels with GL_STENCIL_INDEX): one
/// component a group, as integers, not normalised (GL 1.5 §4.3.2).
pub(crate) fn index_format(ty: u32) -> Result<PixelFormat, Result<GlError, Refused>> {
    let mut f = pixel_format(GL_LUMINANCE, ty)?;
    f.luminance = false;
    Ok(f)
}

/// Writes indices as groups of `f` (from [`index_format`]) laid out by `store` into `out`; each
/// is stored as the integer it is (or that number as a float), in the type's low bits.
pub(crate) fn pack_indices(
    store: &PixelStore,
    f: &PixelFormat,
    (w, h): (usize, usize),
    values: &[u32],
    out: &mut [u8],
) {
    let Some(lay) = layout(store, f, w, h, 1) else { return };
    if out.len() < lay.extent {
        return;
    }
    for j in 0..h {
        for i in 0..w {
            let v = values[j * w + i];
            let at = lay.first + j * lay.row + i * lay.group;
            let bytes: u64 = match f.ty {
                ComponentType::Float => u64::from((v as f32).to_bits()),
                _ => u64::from(v),
            };
            let n = lay.group;
            for (k, b) in out[at..at + n].iter_mut().enumerate() {
                let shift = if store.swap_bytes { 8 * (n - 1 - k) } else { 8 * k };
                *b = (bytes >> shift) as u8;
            }
        }
    }
}

/// The stored format of a GL internal format (GL 1.5 Tables 3.15-3.17 and the generic
/// compressed formats of GL 1.3, which are stored uncompressed, as GL allows), as Mesa's state
/// tracker chooses it on llvmpipe; `None` for an enumerant that is no internal format.
pub(crate) fn format_of(internal_format: u32) -> Option<Format> {
    use Format as F;
    Some(match internal_format {
        1 | GL_LUMINANCE | GL_LUMINANCE4 | GL_LUMINANCE8 | GL_COMPRESSED_LUMINANCE => F::Luminance8,
        GL_LUMINANCE12 | GL_LUMINANCE16 => F::Luminance16,
        2 | GL_LUMINANCE_ALPHA | GL_LUMINANCE6_ALPHA2 | GL_LUMINANCE8_ALPHA8 | GL_COMPRESSED_LUMINANCE_ALPHA => {
            F::LuminanceAlpha8
        }
        GL_LUMINANCE4_ALPHA4 => F::LuminanceAlpha4,
        GL_LUMINANCE12_ALPHA4 | GL_LUMINANCE12_ALPHA12 | GL_LUMINANCE16_ALPHA16 => F::LuminanceAlpha16,
        GL_ALPHA | GL_ALPHA4 | GL_ALPHA8 | GL_COMPRESSED_ALPHA => F::Alpha8,
        GL_ALPHA12 | GL_ALPHA16 => F::Alpha16,
        GL_INTENSITY | GL_INTENSITY4 | GL_INTENSITY8 | GL_COMPRESSED_INTENSITY => F::Intensity8,
        GL_INTENSITY12 | GL_INTENSITY16 => F::Intensity16,
        3 | GL_RGB | GL_RGB8 | GL_COMPRESSED_RGB => F::Rgb8,
        GL_R3_G3_B2 => F::R3G3B2,
        GL_RGB4 => F::Rgb4,
        GL_RGB5 => F::Rgb5,
        GL_RGB10 => F::Rgb10,
        GL_RGB12 | GL_RGB16 => F::Rgb16,
        4 | GL_RGBA | GL_RGBA8 | GL_COMPRESSED_RGBA => F::Rgba8,
        GL_RGBA2 | GL_RGBA4 => F::Rgba4,
        GL_RGB5_A1 => F::Rgb5A1,
        GL_RGB10_A2 => F::Rgb10A2,
        GL_RGBA12 | GL_RGBA16 => F::Rgba16,
        GL_DEPTH_COMPONENT16 => F::Depth16,
        GL_DEPTH_COMPONENT | GL_DEPTH_COMPONENT24 => F::Depth24,
        GL_DEPTH_COMPONENT32 => F::Depth32,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rgba_u8() -> PixelFormat {
        pixel_format(GL_RGBA, GL_UNSIGNED_BYTE).expect("valid")
    }

    #[test]
    fn rows_are_padded_to_the_alignment_and_skips_offset_the_start() {
        let f = pixel_format(GL_RGB, GL_UNSIGNED_BYTE).expect("valid");
        let store = PixelStore::default();
        // 3 pixels of 3 bytes: 9 bytes a row, padded to 12.
        let lay = layout(&store, &f, 3, 2, 1).expect("fits");
        assert_eq!((lay.row, lay.extent), (12, 12 + 9));
        let skip = PixelStore { skip_pixels: 1, skip_rows: 1, row_length: 5, alignment: 1, ..store };
        let lay = layout(&skip, &f, 2, 2, 1).expect("fits");
        assert_eq!((lay.first, lay.row), (3 + 15, 15));
        let data: Vec<u8> = (0..60).collect();
        let px = unpack(&skip, &f, (2, 2, 1), &data).expect("long enough");
        assert_eq!(px[0][0], 18.0 / 255.0);
        assert_eq!(px[2][0], 33.0 / 255.0, "the next row, 15 bytes on");
        assert_eq!(unpack(&store, &f, (3, 2, 1), &data[..20]), Err(GlError::InvalidOperation));
        // 3D: image height and skipped images.
        let s3 = PixelStore { image_height: 4, skip_images: 1, alignment: 1, ..store };
        let lay = layout(&s3, &f, 2, 2, 2).expect("fits");
        assert_eq!((lay.image, lay.first), (4 * 6, 24));
    }

    #[test]
    fn packed_types_and_bgra_put_components_in_place() {
        let f = pixel_format(GL_RGB, GL_UNSIGNED_SHORT_5_6_5).expect("valid");
        let v: u16 = 31 << 11 | 32 << 5; // red full, green about half, blue 0
        let px = unpack(&PixelStore::default(), &f, (1, 1, 1), &v.to_ne_bytes()).expect("valid");
        assert_eq!(px[0], [1.0, 32.0 / 63.0, 0.0, 1.0]);
        let f = pixel_format(GL_BGRA, GL_UNSIGNED_INT_8_8_8_8_REV).expect("valid");
        let v: u32 = 0x80ff_0010; // A = 0x80, R = 0xff, G = 0, B = 0x10
        let px = unpack(&PixelStore::default(), &f, (1, 1, 1), &v.to_ne_bytes()).expect("valid");
        assert_eq!(px[0], [1.0, 0.0, 16.0 / 255.0, 128.0 / 255.0]);
        assert_eq!(pixel_format(GL_RGB, GL_UNSIGNED_SHORT_4_4_4_4), Err(Ok(GlError::InvalidOperation)));
        assert_eq!(pixel_format(GL_RGBA, 0x1234), Err(Ok(GlError::InvalidEnum)));
        assert!(matches!(pixel_format(GL_COLOR_INDEX, GL_UNSIGNED_BYTE), Err(Err(Refused(_)))));
    }

    #[test]
    fn swapped_bytes_signed_types_and_luminance() {
        let f = pixel_format(GL_LUMINANCE_ALPHA, GL_UNSIGNED_SHORT).expect("valid");
        let store = PixelStore { swap_bytes: true, ..PixelStore::default() };
        let px = unpack(&store, &f, (1, 1, 1), &[0xff, 0xff, 0x80, 0x00]).expect("valid");
        assert_eq!(px[0], [1.0, 1.0, 1.0, 32768.0 / 65535.0]);
        let f = pixel_format(GL_ALPHA, GL_BYTE).expect("valid");
        let px = unpack(&PixelStore::default(), &f, (2, 1, 1), &[127, 0x80]).expect("valid");
        assert_eq!(px[0], [0.0, 0.0, 0.0, 1.0], "(2·127 + 1)/255");
        assert_eq!(px[1][3], 0.0, "negative clamps to 0");
    }

    #[test]
    fn packing_inverts_unpacking() {
        let f = rgba_u8();
        let store = PixelStore { alignment: 8, ..PixelStore::default() };
        let data: Vec<u8> = (0..48).map(|i| (i * 5) as u8).collect();
        let texels = unpack(&store, &f, (3, 2, 1), &data).expect("valid");
        let mut out = vec![0u8; 48];
        pack(&store, &f, (3, 2, 1), &texels, &mut out);
        assert_eq!(out[..12], data[..12]);
        assert_eq!(out[16..28], data[16..28]);
    }

    #[test]
    fn internal_formats_map_to_mesas_precisions() {
        assert_eq!(format_of(GL_RGB5), Some(Format::Rgb5));
        assert_eq!(format_of(GL_RGBA2), Some(Format::Rgba4));
        assert_eq!(format_of(GL_LUMINANCE4), Some(Format::Luminance8));
        assert_eq!(format_of(3), Some(Format::Rgb8));
        assert_eq!(format_of(GL_BGRA), None, "a format, not an internal format");
        assert_eq!(format_of(5), None);
    }
}
