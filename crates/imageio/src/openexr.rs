//! OpenEXR encoding: linear f32 RGB, the format for values outside [0, 1] (radiometric images
//! before tone mapping).

use std::io::{Seek, Write};

use exr::prelude::{Image as ExrImage, SpecificChannels, Vec2, WritableImage};
use illum_core::Image;

/// Encodes `image` as a scan-line OpenEXR file of three f32 channels R, G, B, values unchanged
/// (no clamping, no transfer function; y grows downwards as in [`Image`]).
///
/// # Errors
/// The encoder's error, for an empty image or when `w` fails.
pub fn encode_exr(image: &Image, w: impl Write + Seek) -> Result<(), exr::error::Error> {
    let width = image.width as usize;
    let channels = SpecificChannels::rgb(|Vec2(x, y): Vec2<usize>| {
        let c = image.pixels[y * width + x];
        (c.r, c.g, c.b)
    });
    ExrImage::from_channels((width, image.height as usize), channels).write().to_buffered(w)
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
    fn an_empty_image_is_an_encoder_error() {
        assert!(encode_exr(&Image::new(0, 0, Color::BLACK), Cursor::new(Vec::new())).is_err());
    }
}
