//! Reading pixels (GL 1.5 §4.3): pixel storage and glReadPixels, and the colour buffer as an
//! image.

use super::*;

impl Context {
    /// The colour buffer as an image (top row first), after drawing everything pending.
    pub fn image(&mut self) -> Image {
        self.pending.flush(&mut self.fb);
        self.fb.to_image()
    }

    /// The bytes glReadPixels writes for a `width × height` rectangle, laid out by the pack
    /// state (GL 1.5 §4.3.2, Table 3.1); `None` for a negative size or a type that does not go
    /// with the format.
    #[must_use]
    pub fn read_pixels_len(&self, width: i32, height: i32, format: PixelFormat, ty: DataType) -> Option<usize> {
        if width < 0 || height < 0 {
            return None;
        }
        let f = if format == PixelFormat::StencilIndex {
            crate::texturing::unpack::index_format(ty.to_gl()).ok()?
        } else {
            crate::texturing::unpack::pixel_format(format.to_gl(), ty.to_gl()).ok()?
        };
        crate::texturing::unpack::layout(&self.pack, &f, width as usize, height as usize, 1).map(|l| l.extent)
    }

    /// glReadPixels: the framebuffer's values (as an 8-bit-per-channel buffer stores them) in
    /// the rectangle with lower-left corner (x, y), bottom row first, packed by the pack state
    /// into a buffer of [`Context::read_pixels_len`] bytes, zero where no pixel goes. Pixels
    /// outside the window read as 0. Without an alpha buffer alpha reads as 1; luminance is
    /// R + G + B, clamped (§4.3.2); GL_STENCIL_INDEX reads the stencil buffer
    /// (GL_INVALID_OPERATION without one) as unsigned integers, not normalised.
    pub fn read_pixels(
        &mut self,
        x: i32,
        y: i32,
        width: i32,
        height: i32,
        format: PixelFormat,
        ty: DataType,
    ) -> Vec<u8> {
        let mut out = vec![0u8; self.read_pixels_len(width, height, format, ty).unwrap_or(0)];
        if !self.read_pixels_into(x, y, width, height, format, ty, &mut out) {
            out.clear();
        }
        out
    }

    /// [`Context::read_pixels`] into `out`, which holds at least
    /// [`Context::read_pixels_len`] bytes: only the bytes of the pixels are written, so what
    /// lies between rows or before the skipped rows and pixels stays (as GL's client memory).
    /// Whether it read (false: an error was recorded, or inside glBegin/glEnd).
    #[allow(clippy::too_many_arguments)]
    pub fn read_pixels_into(
        &mut self,
        x: i32,
        y: i32,
        width: i32,
        height: i32,
        format: PixelFormat,
        ty: DataType,
        out: &mut [u8],
    ) -> bool {
        if self.inside_begin() {
            return false;
        }
        let Some(len) = self.read_pixels_len(width, height, format, ty) else {
            self.record_error(if width < 0 || height < 0 { GlError::InvalidValue } else { GlError::InvalidEnum });
            return false;
        };
        if format == PixelFormat::StencilIndex && self.fb.stencil.is_empty() {
            self.record_error(GlError::InvalidOperation);
            return false;
        }
        if out.len() < len {
            self.record_error(GlError::InvalidOperation);
            return false;
        }
        let (w, h) = (width as usize, height as usize);
        let (fb_width, fb_height) = (self.fb.width, self.fb.height);
        let inside = move |i: i32, j: i32| {
            let (px, py) = (x + i, y + j);
            (px >= 0 && py >= 0 && px < fb_width as i32 && py < fb_height as i32)
                .then(|| py as usize * fb_width as usize + px as usize)
        };
        let (colour, depth, stencil) = self.read_planes();
        if format == PixelFormat::StencilIndex {
            let mut values = Vec::with_capacity(w * h);
            for j in 0..height {
                values.extend((0..width).map(|i| inside(i, j).map_or(0, |k| u32::from(stencil[k]))));
            }
            let f = crate::texturing::unpack::index_format(ty.to_gl())
                .unwrap_or_else(|_| unreachable!("read_pixels_len accepted the type"));
            crate::texturing::unpack::pack_indices(&self.pack, &f, (w, h), &values, out);
            return true;
        }
        let mut texels = Vec::with_capacity(w * h);
        let luminance = matches!(format, PixelFormat::Luminance | PixelFormat::LuminanceAlpha);
        for j in 0..height {
            for i in 0..width {
                let Some(idx) = inside(i, j) else {
                    texels.push([0.0; 4]);
                    continue;
                };
                let [r, g, b, a] = colour[idx].map(|v| f32::from(v) / 255.0);
                texels.push(if format == PixelFormat::DepthComponent {
                    [depth[idx], 0.0, 0.0, 1.0]
                } else if luminance {
                    [(r + g + b).min(1.0), 0.0, 0.0, a]
                } else {
                    [r, g, b, a]
                });
            }
        }
        let f = crate::texturing::unpack::pixel_format(format.to_gl(), ty.to_gl())
            .unwrap_or_else(|_| unreachable!("read_pixels_len accepted the format and type"));
        crate::texturing::unpack::pack(&self.pack, &f, (w, h, 1), &texels, out);
        true
    }
}
