//! 8-bit RGB PNG encoding and decoding of linear float images.

use std::io::{BufRead, Seek, Write};

use illum_core::color::{linear_to_srgb, srgb_to_linear, to_unorm8};
use illum_core::{Color, Image};

/// How a float value in [0, 1] becomes an 8-bit code value.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Transfer {
    /// The value as it is, clamped and rounded to nearest, `⌊x·255 + 0.5⌋`: what a GL UNORM8
    /// framebuffer stores (GL 2.1 §2.14.9), so images compare with Mesa's byte for byte. The
    /// local methods' colours are meant to be seen this way, as in the lecture's GL programs.
    #[default]
    Identity,
    /// The sRGB transfer function (IEC 61966-2-1) first, then the same rounding: for radiometric
    /// images (ray tracing, radiosity, path tracing) whose values are linear light. The file gets
    /// an `sRGB` chunk.
    Srgb,
}

impl Transfer {
    /// The 8-bit code of one component.
    #[must_use]
    pub fn encode(self, x: f32) -> u8 {
        match self {
            Transfer::Identity => to_unorm8(x),
            Transfer::Srgb => to_unorm8(linear_to_srgb(if x.is_nan() { 0.0 } else { x })),
        }
    }

    /// The value an 8-bit code stands for (the inverse of [`Transfer::encode`] up to rounding).
    #[must_use]
    pub fn decode(self, code: u8) -> f32 {
        let x = f32::from(code) / 255.0;
        match self {
            Transfer::Identity => x,
            Transfer::Srgb => srgb_to_linear(x),
        }
    }
}

/// The image's pixels as packed 8-bit RGB, row 0 first.
#[must_use]
pub fn to_rgb8(image: &Image, transfer: Transfer) -> Vec<u8> {
    image.pixels.iter().flat_map(|c| c.to_array().map(|x| transfer.encode(x))).collect()
}

/// Encodes `image` as an 8-bit RGB PNG into `w`.
///
/// # Errors
/// The encoder's error, for an empty image or when `w` fails.
pub fn encode_png(image: &Image, transfer: Transfer, w: impl Write) -> Result<(), png::EncodingError> {
    let mut encoder = png::Encoder::new(w, image.width, image.height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    if transfer == Transfer::Srgb {
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    }
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&to_rgb8(image, transfer))?;
    writer.finish()
}

/// The largest PNG [`decode_png`] decodes, in pixels (width × height): 64 M pixels, as many as
/// the largest image illum renders (illum_scene::MAX_IMAGE_PIXELS). Checked before the pixels
/// are allocated, so that a few bytes of header cannot ask for gigabytes.
pub const MAX_DECODE_PIXELS: u64 = 1 << 26;

/// Decodes a PNG of any colour type and bit depth into an image, reading its 8-bit codes (16-bit
/// files are reduced to 8 bits, palettes expanded, alpha ignored) through `transfer`.
///
/// # Errors
/// The decoder's error for a broken or truncated file; `LimitsExceeded` for one of more than
/// [`MAX_DECODE_PIXELS`] pixels.
pub fn decode_png(r: impl BufRead + Seek, transfer: Transfer) -> Result<Image, png::DecodingError> {
    let mut decoder = png::Decoder::new(r);
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info()?;
    let (width, height) = (reader.info().width, reader.info().height);
    if u64::from(width) * u64::from(height) > MAX_DECODE_PIXELS {
        return Err(png::DecodingError::LimitsExceeded);
    }
    let size = reader.output_buffer_size().ok_or(png::DecodingError::LimitsExceeded)?;
    let mut buf = vec![0; size];
    let info = reader.next_frame(&mut buf)?;
    let channels = info.color_type.samples();
    let pixels = buf[..info.buffer_size()]
        .chunks_exact(info.line_size)
        .flat_map(|line| line.chunks_exact(channels).take(info.width as usize))
        .map(|px| {
            let d = |i: usize| transfer.decode(px[i]);
            match info.color_type {
                png::ColorType::Grayscale | png::ColorType::GrayscaleAlpha => Color::splat(d(0)),
                _ => Color::new(d(0), d(1), d(2)),
            }
        })
        .collect();
    Ok(Image { width: info.width, height: info.height, pixels })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Cursor;

    fn encoded(image: &Image, transfer: Transfer) -> Vec<u8> {
        let mut bytes = Vec::new();
        encode_png(image, transfer, &mut bytes).unwrap();
        bytes
    }

    #[test]
    fn identity_writes_values_as_gl_would_store_them() {
        let mut image = Image::new(3, 2, Color::BLACK);
        image.set(0, 0, Color::new(0.5, 1.0, 7.0)); // 127.5 rounds up; above 1 clamps
        image.set(2, 1, Color::new(-1.0, f32::NAN, 1.0 / 255.0));
        assert_eq!(&to_rgb8(&image, Transfer::Identity)[..3], [128, 255, 255]);
        assert_eq!(&to_rgb8(&image, Transfer::Identity)[15..], [0, 0, 1]);
    }

    #[test]
    fn srgb_encodes_half_as_188() {
        // linear_to_srgb(0.5) = 0.735357; ·255 = 187.52 → 188.
        assert_eq!(Transfer::Srgb.encode(0.5), 188);
        assert_eq!(Transfer::Srgb.encode(f32::NAN), 0);
        // 188/255 decodes to 0.50287: within half a code step (about 0.0029 here) of 0.5.
        assert!((Transfer::Srgb.decode(188) - 0.5).abs() < 3e-3);
    }

    #[test]
    fn png_round_trips_every_code_value_and_keeps_row_zero_at_the_top() {
        let (w, h) = (16, 17);
        let mut image = Image::new(w, h, Color::BLACK);
        for y in 0..h {
            for x in 0..w {
                let code = ((y * w + x) % 256) as f32;
                image.set(x, y, Color::new(code / 255.0, (255.0 - code) / 255.0, if y == 0 { 1.0 } else { 0.0 }));
            }
        }
        for transfer in [Transfer::Identity, Transfer::Srgb] {
            let back = decode_png(Cursor::new(encoded(&image, transfer)), transfer).unwrap();
            assert_eq!((back.width, back.height), (w, h));
            assert_eq!(to_rgb8(&back, transfer), to_rgb8(&image, transfer), "{transfer:?}");
        }
    }

    #[test]
    fn decodes_grayscale_and_rgba_and_sixteen_bit() {
        let mut gray = Vec::new();
        let mut e = png::Encoder::new(&mut gray, 2, 1);
        e.set_color(png::ColorType::Grayscale);
        e.set_depth(png::BitDepth::Sixteen);
        e.write_header().unwrap().write_image_data(&[0xff, 0xff, 0x80, 0x00]).unwrap();
        let image = decode_png(Cursor::new(gray), Transfer::Identity).unwrap();
        assert_eq!(image.pixels, [Color::WHITE, Color::splat(128.0 / 255.0)]);

        let mut rgba = Vec::new();
        let mut e = png::Encoder::new(&mut rgba, 1, 1);
        e.set_color(png::ColorType::Rgba);
        e.write_header().unwrap().write_image_data(&[255, 0, 51, 9]).unwrap();
        let image = decode_png(Cursor::new(rgba), Transfer::Identity).unwrap();
        assert_eq!(image.pixels, [Color::new(1.0, 0.0, 0.2)]);
    }

    #[test]
    fn an_empty_image_is_an_encoder_error() {
        assert!(encode_png(&Image::new(0, 4, Color::BLACK), Transfer::Identity, Vec::new()).is_err());
    }

    #[test]
    fn a_truncated_file_is_a_decoder_error() {
        let bytes = encoded(&Image::new(8, 8, Color::WHITE), Transfer::Identity);
        assert!(decode_png(Cursor::new(&bytes[..bytes.len() / 2]), Transfer::Identity).is_err());
    }

    #[test]
    fn issue_7_a_header_claiming_4_g_pixels_is_refused_before_allocating() {
        // Found by the png fuzz target (fuzz/corpus/png/issue-7-huge-height, its CRC made valid:
        // fuzzing builds of the png crate skip the check): 69 bytes whose IHDR says
        // 4 × 1,107,296,260 pixels made decode_png allocate 13 GB.
        let bytes = b"\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\0\x04\x42\0\0\x04\x08\x02\0\0\0\xd6\xf7\x22\xa8\
                      \0\0\0\x23IDAT\x78\x9c\x55\xc9\xc1\x09\xff\xff\xff\xff\xff\xff\xff\xfe\0\0\x08\xc0\x46\
                      \xdc\x46\xe5\x2a\x14\x04\x3f\x47\x82";
        assert_eq!(bytes.len(), 69);
        let err = decode_png(Cursor::new(&bytes[..]), Transfer::Identity).unwrap_err();
        assert!(matches!(err, png::DecodingError::LimitsExceeded), "{err:?}");
    }
}
