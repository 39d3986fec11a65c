//! A linear RGB float image: what every backend returns and what `cli` encodes.

use crate::Color;

/// A `width × height` image of linear RGB, row-major, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` pixels, row-major from the top-left.
    pub pixels: Vec<Color>,
}

impl Image {
    /// An image filled with one colour.
    #[must_use]
    pub fn new(width: u32, height: u32, fill: Color) -> Image {
        Image { width, height, pixels: vec![fill; width as usize * height as usize] }
    }

    /// The pixel at column `x`, row `y` (row 0 at the top).
    #[must_use]
    pub fn get(&self, x: u32, y: u32) -> Color {
        self.pixels[(y * self.width + x) as usize]
    }

    /// Sets the pixel at column `x`, row `y`.
    pub fn set(&mut self, x: u32, y: u32, c: Color) {
        let w = self.width;
        self.pixels[(y * w + x) as usize] = c;
    }

    /// Copies `src` into this image with its top-left corner at (`x0`, `y0`), clipped.
    pub fn blit(&mut self, src: &Image, x0: u32, y0: u32) {
        for y in 0..src.height {
            let ty = y0 + y;
            if ty >= self.height {
                break;
            }
            for x in 0..src.width {
                let tx = x0 + x;
                if tx >= self.width {
                    break;
                }
                self.set(tx, ty, src.get(x, y));
            }
        }
    }

    /// True when no pixel holds a NaN or an infinity.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.pixels.iter().all(|c| c.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blit_clips_at_the_border() {
        let mut dst = Image::new(4, 3, Color::BLACK);
        let src = Image::new(3, 3, Color::WHITE);
        dst.blit(&src, 2, 1);
        assert_eq!(dst.get(1, 1), Color::BLACK);
        assert_eq!(dst.get(2, 1), Color::WHITE);
        assert_eq!(dst.get(3, 2), Color::WHITE);
        assert_eq!(dst.get(3, 0), Color::BLACK);
    }
}
