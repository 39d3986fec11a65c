//! Reading pixels (GL 1.5 §4.3): pixel storage and glReadPixels, and the colour buffer as an
//! image.

use super::*;

impl Context {
    /// The colour buffer as an image (top row first), after drawing everything pending.
    pub fn image(&mut self) -> Image {
        self.pending.flush(&mut self.fb);
        self.fb.to_image()
    }

    /// glPixelStorei for GL_PACK_ALIGNMENT and GL_UNPACK_ALIGNMENT (1, 2, 4 or 8; other values
    /// GL_INVALID_VALUE, other names GL_INVALID_ENUM).
    pub fn pixel_store(&mut self, pname: u32, value: i32) {
        if self.inside_begin() {
            return;
        }
        if ![1, 2, 4, 8].contains(&value) {
            return self.record_error(GlError::InvalidValue);
        }
        match pname {
            GL_PACK_ALIGNMENT => self.pack_alignment = value as usize,
            GL_UNPACK_ALIGNMENT => self.unpack_alignment = value as usize,
            _ => self.record_error(GlError::InvalidEnum),
        }
    }

    /// The bytes glReadPixels writes for a `width × height` rectangle, rows padded to
    /// GL_PACK_ALIGNMENT; `None` for a negative size or a type that does not go with the format.
    #[must_use]
    pub fn read_pixels_len(&self, width: i32, height: i32, format: PixelFormat, ty: DataType) -> Option<usize> {
        if width < 0 || height < 0 || ty == DataType::Double {
            return None;
        }
        let row = width as usize * components(format) * ty.size();
        let a = self.pack_alignment;
        Some(row.div_ceil(a) * a * height as usize)
    }

    /// glReadPixels: the framebuffer's values (8 bits per channel) in the rectangle with
    /// lower-left corner (x, y), bottom row first. Pixels outside the window read as 0. Without
    /// an alpha buffer alpha reads as 1; GL_STENCIL_INDEX reads the stencil buffer
    /// (GL_INVALID_OPERATION without one), as an unsigned integer value (unnormalised).
    pub fn read_pixels(
        &mut self,
        x: i32,
        y: i32,
        width: i32,
        height: i32,
        format: PixelFormat,
        ty: DataType,
    ) -> Vec<u8> {
        if self.inside_begin() {
            return Vec::new();
        }
        let Some(len) = self.read_pixels_len(width, height, format, ty) else {
            self.record_error(if width < 0 || height < 0 { GlError::InvalidValue } else { GlError::InvalidEnum });
            return Vec::new();
        };
        if format == PixelFormat::StencilIndex && self.fb.stencil.is_empty() {
            self.record_error(GlError::InvalidOperation);
            return Vec::new();
        }
        self.pending.flush(&mut self.fb);
        let mut out = vec![0u8; len];
        let (fb_width, fb_height) = (self.fb.width, self.fb.height);
        let (colour, depth, stencil) = self.read_planes();
        let n_comp = components(format);
        let row_bytes = if height > 0 { len / height as usize } else { 0 };
        for j in 0..height.max(0) {
            for i in 0..width.max(0) {
                let (px, py) = (x + i, y + j);
                if px < 0 || py < 0 || px >= fb_width as i32 || py >= fb_height as i32 {
                    continue;
                }
                let idx = py as usize * fb_width as usize + px as usize;
                let at = j as usize * row_bytes + i as usize * n_comp * ty.size();
                if format == PixelFormat::StencilIndex {
                    encode_index(ty, stencil[idx], &mut out[at..at + ty.size()]);
                    continue;
                }
                let [r, g, b, a] = colour[idx].map(|v| f32::from(v) / 255.0);
                let values: [f32; 4] = match format {
                    PixelFormat::Red => [r, 0.0, 0.0, 0.0],
                    PixelFormat::Green => [g, 0.0, 0.0, 0.0],
                    PixelFormat::Blue => [b, 0.0, 0.0, 0.0],
                    PixelFormat::Alpha => [a, 0.0, 0.0, 0.0],
                    PixelFormat::Rgb => [r, g, b, 0.0],
                    PixelFormat::Rgba => [r, g, b, a],
                    PixelFormat::Bgr => [b, g, r, 0.0],
                    PixelFormat::Bgra => [b, g, r, a],
                    PixelFormat::Luminance => [(r + g + b).min(1.0), 0.0, 0.0, 0.0],
                    PixelFormat::LuminanceAlpha => [(r + g + b).min(1.0), a, 0.0, 0.0],
                    PixelFormat::DepthComponent => [depth[idx], 0.0, 0.0, 0.0],
                    PixelFormat::StencilIndex => unreachable!("read above"),
                };
                for (c, v) in values.iter().take(n_comp).enumerate() {
                    encode(ty, *v, &mut out[at + c * ty.size()..at + (c + 1) * ty.size()]);
                }
            }
        }
        out
    }
}

/// Components per pixel of a format.
fn components(format: PixelFormat) -> usize {
    match format {
        PixelFormat::Rgb | PixelFormat::Bgr => 3,
        PixelFormat::Rgba | PixelFormat::Bgra => 4,
        PixelFormat::LuminanceAlpha => 2,
        _ => 1,
    }
}

/// Writes the stencil index `s` as one component of type `ty`: an integer, unscaled (GL 1.5
/// §4.3.2: indices are not normalised); as a float for the float types.
fn encode_index(ty: DataType, s: u8, out: &mut [u8]) {
    match ty {
        DataType::UnsignedByte | DataType::Byte => out[0] = s,
        DataType::UnsignedShort | DataType::Short => out.copy_from_slice(&u16::from(s).to_ne_bytes()),
        DataType::UnsignedInt | DataType::Int => out.copy_from_slice(&u32::from(s).to_ne_bytes()),
        DataType::Float => out.copy_from_slice(&f32::from(s).to_ne_bytes()),
        DataType::Double => out.copy_from_slice(&f64::from(s).to_ne_bytes()),
    }
}

/// Writes `v` in [0, 1] as one component of type `ty` (GL 2.1 §4.3.2 conversions).
fn encode(ty: DataType, v: f32, out: &mut [u8]) {
    let v = f64::from(v.clamp(0.0, 1.0));
    match ty {
        DataType::UnsignedByte => out[0] = (v * 255.0).round() as u8,
        DataType::Byte => out[0] = ((v * 255.0 - 1.0) / 2.0).round() as i8 as u8,
        DataType::UnsignedShort => out.copy_from_slice(&((v * 65535.0).round() as u16).to_ne_bytes()),
        DataType::Short => out.copy_from_slice(&(((v * 65535.0 - 1.0) / 2.0).round() as i16).to_ne_bytes()),
        DataType::UnsignedInt => out.copy_from_slice(&((v * 4_294_967_295.0).round() as u32).to_ne_bytes()),
        DataType::Int => out.copy_from_slice(&(((v * 4_294_967_295.0 - 1.0) / 2.0).round() as i32).to_ne_bytes()),
        DataType::Float => out.copy_from_slice(&(v as f32).to_ne_bytes()),
        DataType::Double => out.copy_from_slice(&v.to_ne_bytes()),
    }
}
