//! OpenEXR encoding: linear f32 RGB, the format for values outside [0, 1] (radiometric images
//! before tone mapping).

use std::io::{Seek, Write};

use exr::prelude::{
    Blocks, Compression, Encoding, Image as ExrImage, LineOrder, SpecificChannels, Vec2, WritableImage,
};
use illum_core::Image;

/// How illum writes EXR: run-length compression (lossless, fast) of scan-line blocks, written
/// in increasing order. The exr crate's default is 64 × 64 tiles in *unspecified* order, which
/// its parallel compressor fills in whatever order its threads finish: the same pixels then gave
/// different files from run to run (issue 28). Blocks compress in parallel still; a fixed order
/// only makes the writer hold finished blocks until their turn.
const ENCODING: Encoding =
    Encoding { compression: Compression::RLE, blocks: Blocks::ScanLines, line_order: LineOrder::Increasing };

/// Encodes `image` as a scan-line OpenEXR file of three f32 channels R, G, B, values unchanged
/// (no clamping, no transfer function; y grows downwards as in [`Image`]), lines in increasing
/// order, so that the same pixels always give the same bytes.
///
/// # Errors
/// The encoder's error, for an empty image or when `w` fails.
pub fn encode_exr(image: &Image, w: impl Write + Seek) -> Result<(), exr::error::Error> {
    let width = image.width as usize;
    let channels = SpecificChannels::rgb(|Vec2(x, y): Vec2<usize>| {
        let c = image.pixels[y * width + x];
        (c.r, c.g, c.b)
    });
    ExrImage::from_encoded_channels((width, image.height as usize), ENCODING, channels).write().to_buffered(w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use exr::prelude::{ReadChannels, ReadLayers};
    use illum_core::Color;
    use std::io::Cursor;

    #[test]
    fn exr_keeps_values_outside_the_unit_interval_exactly() {
        let mut image = Image::new(3, 2, Color::BLACK);
        image.set(0, 0, Color::new(12.5, -0.25, 1e-7));
        image.set(2, 1, Color::new(0.1, 0.2, 0.3));
        let mut bytes = Cursor::new(Vec::new());
        encode_exr(&image, &mut bytes).unwrap();
        bytes.set_position(0);
        let read = exr::prelude::read()
            .no_deep_data()
            .largest_resolution_level()
            .rgb_channels(
                |size, _| Image::new(size.width() as u32, size.height() as u32, Color::BLACK),
                |img: &mut Image, Vec2(x, y), (r, g, b): (f32, f32, f32)| {
                    img.set(x as u32, y as u32, Color::new(r, g, b))
                },
            )
            .first_valid_layer()
            .all_attributes()
            .from_buffered(bytes)
            .unwrap();
        assert_eq!(read.layer_data.channel_data.pixels, image);
    }

    #[test]
    fn issue_28_exr_bytes_are_the_same_on_every_run() {
        // Larger than one 64 × 64 tile of the crate's default and than one block of lines, with
        // pixels that compress differently from line to line.
        let (w, h) = (300, 170);
        let mut image = Image::new(w, h, Color::BLACK);
        for y in 0..h {
            for x in 0..w {
                let v = ((x * 7 + y * 13) % 17) as f32 / 16.0;
                image.set(
                    x,
                    y,
                    if (x / 9 + y / 5) % 3 == 0 { Color::splat(0.25) } else { Color::new(v, 1.0 - v, v * v) },
                );
            }
        }
        // The encoder compresses blocks on a pool of its own, one thread per core: the order in
        // which they finish varies from run to run, the file must not.
        let encode = || {
            let mut bytes = Cursor::new(Vec::new());
            encode_exr(&image, &mut bytes).unwrap();
            bytes.into_inner()
        };
        let first = encode();
        for run in 0..20 {
            assert!(encode() == first, "run {run} gave other bytes");
        }
        let meta = exr::meta::MetaData::read_from_buffered(Cursor::new(&first), false).unwrap();
        assert_eq!(meta.headers[0].line_order, LineOrder::Increasing);
        assert_eq!(meta.headers[0].blocks, exr::meta::BlockDescription::ScanLines);
    }

    #[test]
    fn an_empty_image_is_an_encoder_error() {
        assert!(encode_exr(&Image::new(0, 0, Color::BLACK), Cursor::new(Vec::new())).is_err());
    }
}
