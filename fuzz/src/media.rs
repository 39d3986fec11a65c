//! Fuzz entry point for illum-imageio's PNG decoder (used to read golden images back).

use std::io::Cursor;

use illum_imageio::{Transfer, decode_png};

/// Decodes a PNG; a decoded image must hold one pixel per width × height.
pub fn png(data: &[u8]) {
    if let Ok(image) = decode_png(Cursor::new(data), Transfer::Identity) {
        assert_eq!(image.pixels.len() as u64, u64::from(image.width) * u64::from(image.height));
    }
}
