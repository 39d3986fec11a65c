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

/// Which buffers an [`Rgba8Framebuffer`] has besides its red, green and blue bits and its depth
/// buffer (GL's visual).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Buffers {
    /// 8 alpha bits (GL_ALPHA_BITS 8); without, alpha is stored as 1.
    pub alpha: bool,
    /// An 8-bit stencil buffer (GL_STENCIL_BITS 8).
    pub stencil: bool,
}

/// A GL window's framebuffer: 8-bit RGBA colour (alpha 255 throughout when there is no alpha
/// buffer), window-space depth in [0, 1] as `f32` (at least 24 bits of precision everywhere in
/// that range) and an optional 8-bit stencil buffer, all stored bottom row first.
#[derive(Clone, Debug)]
pub struct Rgba8Framebuffer {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Colours, row-major from the bottom-left.
    pub color: Vec<[u8; 4]>,
    /// Window-space depth, row-major from the bottom-left.
    pub depth: Vec<f32>,
    /// Stencil values, row-major from the bottom-left; empty without a stencil buffer.
    pub stencil: Vec<u8>,
    /// Whether alpha is kept (see [`Buffers::alpha`]).
    pub alpha: bool,
}

impl Rgba8Framebuffer {
    /// A framebuffer cleared to black (alpha 0 where alpha is kept, as GL's initial clear
    /// colour gives), depth 1 and stencil 0.
    #[must_use]
    pub fn new(width: u32, height: u32, buffers: Buffers) -> Rgba8Framebuffer {
        let n = width as usize * height as usize;
        let black = [0, 0, 0, if buffers.alpha { 0 } else { 255 }];
        Rgba8Framebuffer {
            width,
            height,
            color: vec![black; n],
            depth: vec![1.0; n],
            stencil: if buffers.stencil { vec![0; n] } else { Vec::new() },
            alpha: buffers.alpha,
        }
    }

    /// The buffers it has.
    #[must_use]
    pub fn buffers(&self) -> Buffers {
        Buffers { alpha: self.alpha, stencil: !self.stencil.is_empty() }
    }

    /// Runs `f` on each row's slice `x0..=x1` of rows `y0..=y1` of `buffer` (a rectangle
    /// already inside the framebuffer).
    fn for_rows<T>(width: u32, buffer: &mut [T], (x0, y0, x1, y1): (u32, u32, u32, u32), mut f: impl FnMut(&mut [T])) {
        let w = width as usize;
        for y in y0 as usize..=y1 as usize {
            f(&mut buffer[y * w + x0 as usize..=y * w + x1 as usize]);
        }
    }

    /// glClear(GL_COLOR_BUFFER_BIT) of the inclusive rectangle `rect` (the window or the
    /// scissor box) with `c` through the colour mask `mask`.
    pub fn clear_color(&mut self, c: [u8; 4], mask: [bool; 4], rect: (u32, u32, u32, u32)) {
        let c = [c[0], c[1], c[2], if self.alpha { c[3] } else { 255 }];
        if mask == [true; 4] {
            Self::for_rows(self.width, &mut self.color, rect, |row| row.fill(c));
        } else {
            Self::for_rows(self.width, &mut self.color, rect, |row| {
                for p in row {
                    *p = std::array::from_fn(|ch| if mask[ch] { c[ch] } else { p[ch] });
                }
            });
        }
    }

    /// glClear(GL_DEPTH_BUFFER_BIT) of `rect` with `d`.
    pub fn clear_depth(&mut self, d: f32, rect: (u32, u32, u32, u32)) {
        Self::for_rows(self.width, &mut self.depth, rect, |row| row.fill(d));
    }

    /// glClear(GL_STENCIL_BUFFER_BIT) of `rect` with `s` through the write mask `mask`; nothing
    /// without a stencil buffer.
    pub fn clear_stencil(&mut self, s: u8, mask: u8, rect: (u32, u32, u32, u32)) {
        if self.stencil.is_empty() {
            return;
        }
        Self::for_rows(self.width, &mut self.stencil, rect, |row| {
            for v in row {
                *v = (*v & !mask) | (s & mask);
            }
        });
    }

    /// The whole window as an inclusive rectangle.
    #[must_use]
    pub fn rect(&self) -> (u32, u32, u32, u32) {
        (0, 0, self.width - 1, self.height - 1)
    }

    /// The colour at window position (x, y), y from the bottom.
    #[must_use]
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        self.color[(y * self.width + x) as usize]
    }

    /// The colour buffer's red, green and blue as an image (k/255 per channel), top row first.
    #[must_use]
    pub fn to_image(&self) -> Image {
        let (w, h) = (self.width as usize, self.height as usize);
        let mut pixels = Vec::with_capacity(w * h);
        let c = |v: u8| f32::from(v) / 255.0;
        for row in (0..h).rev() {
            pixels.extend(self.color[row * w..(row + 1) * w].iter().map(|p| Color::new(c(p[0]), c(p[1]), c(p[2]))));
        }
        Image { width: self.width, height: self.height, pixels }
    }
}
