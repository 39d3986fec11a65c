//! The framebuffer: colour and depth, stored bottom row first as GL's window coordinates are.

use illum_core::{Color, Image};

/// Colour and depth buffers of `width × height` pixels. Row 0 is the *bottom* row (GL window
/// coordinates, y up); [`Framebuffer::to_image`] flips it into an [`Image`] (row 0 at the top).
#[derive(Clone, Debug)]
pub struct Framebuffer {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Colours, row-major from the bottom-left.
    pub color: Vec<Color>,
    /// Window-space depth in [0, 1], row-major from the bottom-left.
    pub depth: Vec<f32>,
}

impl Framebuffer {
    /// A framebuffer cleared to `clear` with depth 1.
    #[must_use]
    pub fn new(width: u32, height: u32, clear: Color) -> Framebuffer {
        let n = width as usize * height as usize;
        Framebuffer { width, height, color: vec![clear; n], depth: vec![1.0; n] }
    }

    /// Sets every colour to `c` (glClear(GL_COLOR_BUFFER_BIT)).
    pub fn clear_color(&mut self, c: Color) {
        self.color.fill(c);
    }

    /// Sets every depth to `d` (glClear(GL_DEPTH_BUFFER_BIT)).
    pub fn clear_depth(&mut self, d: f32) {
        self.depth.fill(d);
    }

    /// The colour at window position (x, y), y from the bottom.
    #[must_use]
    pub fn pixel(&self, x: u32, y: u32) -> Color {
        self.color[(y * self.width + x) as usize]
    }

    /// The colour buffer as an image, top row first.
    #[must_use]
    pub fn to_image(&self) -> Image {
        let (w, h) = (self.width as usize, self.height as usize);
        let mut pixels = Vec::with_capacity(w * h);
        for row in (0..h).rev() {
            pixels.extend_from_slice(&self.color[row * w..(row + 1) * w]);
        }
        Image { width: self.width, height: self.height, pixels }
    }
}
