//! Vertex arrays and buffer objects (GL 1.5 §2.8-2.9): the client arrays, glArrayElement,
//! glDrawArrays, glDrawElements and the ARB_vertex_buffer_object calls.

use super::*;

impl Context {
    /// glEnableClientState / glDisableClientState.
    pub fn client_state(&mut self, array: ClientArray, enabled: bool) {
        if self.inside_begin() {
            return;
        }
        match array {
            ClientArray::Vertex => self.arrays.vertex.enabled = enabled,
            ClientArray::Normal => self.arrays.normal.enabled = enabled,
            ClientArray::Color => self.arrays.color.enabled = enabled,
            ClientArray::TextureCoord => self.tex.units[self.tex.client_active].array.enabled = enabled,
            ClientArray::Index => self.arrays.index = enabled,
            ClientArray::EdgeFlag => self.arrays.edge_flag = enabled,
            ClientArray::SecondaryColor => self.arrays.secondary.enabled = enabled,
            ClientArray::FogCoord => self.arrays.fog.enabled = enabled,
        }
    }

    pub(super) fn set_pointer(
        &mut self,
        which: ClientArray,
        size: usize,
        ty: DataType,
        stride: i32,
        pointer: usize,
    ) -> GlResult {
        if stride < 0 {
            return Err(GlError::InvalidValue);
        }
        let spec = ArraySpec { size, ty, stride: stride as usize, pointer, buffer: self.array_buffer, enabled: false };
        let target = match which {
            ClientArray::Vertex => &mut self.arrays.vertex,
            ClientArray::Normal => &mut self.arrays.normal,
            ClientArray::SecondaryColor => &mut self.arrays.secondary,
            ClientArray::FogCoord => &mut self.arrays.fog,
            _ => &mut self.arrays.color,
        };
        *target = ArraySpec { enabled: target.enabled, ..spec };
        Ok(())
    }

    /// glVertexPointer: `pointer` is an offset into the bound GL_ARRAY_BUFFER, or a client
    /// address when none is bound. Size 2, 3 or 4; types short, int, float, double.
    pub fn vertex_pointer(&mut self, size: i32, ty: DataType, stride: i32, pointer: usize) {
        if self.inside_begin() {
            return;
        }
        let r = if !(2..=4).contains(&size) {
            Err(GlError::InvalidValue)
        } else if matches!(
            ty,
            DataType::Byte | DataType::UnsignedByte | DataType::UnsignedShort | DataType::UnsignedInt
        ) {
            Err(GlError::InvalidEnum)
        } else {
            self.set_pointer(ClientArray::Vertex, size as usize, ty, stride, pointer)
        };
        self.check(r);
    }

    /// glNormalPointer: types byte, short, int, float, double.
    pub fn normal_pointer(&mut self, ty: DataType, stride: i32, pointer: usize) {
        if self.inside_begin() {
            return;
        }
        let r = if matches!(ty, DataType::UnsignedByte | DataType::UnsignedShort | DataType::UnsignedInt) {
            Err(GlError::InvalidEnum)
        } else {
            self.set_pointer(ClientArray::Normal, 3, ty, stride, pointer)
        };
        self.check(r);
    }

    /// glColorPointer: size 3 or 4, any component type.
    pub fn color_pointer(&mut self, size: i32, ty: DataType, stride: i32, pointer: usize) {
        if self.inside_begin() {
            return;
        }
        let r = if !(3..=4).contains(&size) {
            Err(GlError::InvalidValue)
        } else {
            self.set_pointer(ClientArray::Color, size as usize, ty, stride, pointer)
        };
        self.check(r);
    }

    /// glSecondaryColorPointer (GL 1.4): size 3, any component type.
    pub fn secondary_color_pointer(&mut self, size: i32, ty: DataType, stride: i32, pointer: usize) {
        if self.inside_begin() {
            return;
        }
        let r = if size != 3 {
            Err(GlError::InvalidValue)
        } else {
            self.set_pointer(ClientArray::SecondaryColor, 3, ty, stride, pointer)
        };
        self.check(r);
    }

    /// glFogCoordPointer (GL 1.4): types float and double.
    pub fn fog_coord_pointer(&mut self, ty: DataType, stride: i32, pointer: usize) {
        if self.inside_begin() {
            return;
        }
        let r = if !matches!(ty, DataType::Float | DataType::Double) {
            Err(GlError::InvalidEnum)
        } else {
            self.set_pointer(ClientArray::FogCoord, 1, ty, stride, pointer)
        };
        self.check(r);
    }

    /// glArrayElement reading client memory through `mem`: each enabled array's element `i`
    /// as the glColor, glSecondaryColor, glFogCoord, glNormal and (last) glVertex it stands
    /// for.
    pub fn array_element_from(&mut self, i: i32, mem: &dyn ClientMemory) {
        if i < 0 {
            return self.record_error(GlError::InvalidValue);
        }
        let a = self.arrays;
        let one = |spec: &ArraySpec, normalized: bool| -> GlResult<Option<[f32; 4]>> {
            if !spec.enabled {
                return Ok(None);
            }
            Ok(spec.gather(i as usize, 1, normalized, &self.buffers, mem)?.first().copied())
        };
        let gathered = (|| {
            Ok((
                one(&a.vertex, false)?,
                one(&a.normal, true)?,
                one(&a.color, true)?,
                one(&a.secondary, true)?,
                one(&a.fog, false)?,
            ))
        })();
        let Some((p, n, c, sc, fc)) = self.check(gathered) else { return };
        for unit in 0..MAX_TEXTURE_UNITS {
            let spec = self.tex.units[unit].array;
            if !spec.enabled {
                continue;
            }
            let read = spec.gather(i as usize, 1, false, &self.buffers, mem);
            let Some(t) = self.check(read) else { return };
            let t = complete_texcoord(t[0], spec.size);
            self.multi_tex_coord(GL_TEXTURE0 + unit as u32, t[0], t[1], t[2], t[3]);
        }
        if let Some(s) = sc {
            self.secondary_color(s[0], s[1], s[2]);
        }
        if let Some(f) = fc {
            self.fog_coord(f[0]);
        }
        if let Some(c) = c {
            let a = if self.arrays.color.size == 4 { c[3] } else { 1.0 };
            self.color(c[0], c[1], c[2], a);
        }
        if let Some(n) = n {
            self.normal(n[0], n[1], n[2]);
        }
        if let Some(p) = p {
            let w = if self.arrays.vertex.size == 4 { p[3] } else { 1.0 };
            let z = if self.arrays.vertex.size >= 3 { p[2] } else { 0.0 };
            self.vertex(p[0], p[1], z, w);
        }
    }

    /// glDrawArrays reading buffer objects only.
    pub fn draw_arrays(&mut self, mode: Primitive, first: i32, count: i32) {
        self.draw_arrays_from(mode, first, count, &NoClientMemory);
    }

    /// glDrawArrays reading client-side arrays through `mem`. GL_INVALID_VALUE for a negative
    /// `first` or `count`; GL_INVALID_OPERATION between glBegin and glEnd.
    pub fn draw_arrays_from(&mut self, mode: Primitive, first: i32, count: i32, mem: &dyn ClientMemory) {
        if first < 0 || count < 0 {
            return self.record_error(GlError::InvalidValue);
        }
        self.draw_elements_of(mode, first as usize, count as usize, None, mem);
    }

    /// glDrawElements reading buffer objects only.
    pub fn draw_elements(&mut self, mode: Primitive, count: i32, ty: DataType, indices: usize) {
        self.draw_elements_from(mode, count, ty, indices, &NoClientMemory);
    }

    /// glDrawElements: `indices` is an offset into the bound GL_ELEMENT_ARRAY_BUFFER or a client
    /// address. Index types unsigned byte, short or int (GL_INVALID_ENUM otherwise).
    pub fn draw_elements_from(
        &mut self,
        mode: Primitive,
        count: i32,
        ty: DataType,
        indices: usize,
        mem: &dyn ClientMemory,
    ) {
        if count < 0 {
            return self.record_error(GlError::InvalidValue);
        }
        if !matches!(ty, DataType::UnsignedByte | DataType::UnsignedShort | DataType::UnsignedInt) {
            return self.record_error(GlError::InvalidEnum);
        }
        let spec = ArraySpec { enabled: true, size: 1, ty, stride: 0, pointer: indices, buffer: self.element_buffer };
        let read = spec.gather(0, count as usize, false, &self.buffers, mem);
        let Some(raw) = self.check(read) else { return };
        let idx: Vec<u32> = raw.iter().map(|v| v[0] as u32).collect();
        let max = idx.iter().copied().max().map_or(0, |m| m as usize + 1);
        self.draw_elements_of(mode, 0, max, Some(&idx), mem);
    }

    /// Draws the array elements `indices` (all in `first .. first + span`), or with `None` the
    /// elements `first .. first + span` in order.
    pub(super) fn draw_elements_of(
        &mut self,
        mode: Primitive,
        first: usize,
        span: usize,
        indices: Option<&[u32]>,
        mem: &dyn ClientMemory,
    ) {
        if self.inside_begin() {
            return;
        }
        if !self.arrays.vertex.enabled || span == 0 || indices.is_some_and(<[u32]>::is_empty) {
            return;
        }
        if self.compiling.is_some() && self.list_depth == 0 {
            // Every element must be readable, checked once for the whole range: element by
            // element, glDrawArrays(…, INT_MAX) over a small array took minutes to fail 2³¹
            // times (a fuzz finding).
            let a = self.arrays;
            let readable = (|| {
                a.vertex.view(first, span, false, &self.buffers, mem)?;
                if a.normal.enabled {
                    a.normal.view(first, span, true, &self.buffers, mem)?;
                }
                if a.color.enabled {
                    a.color.view(first, span, true, &self.buffers, mem)?;
                }
                if a.secondary.enabled {
                    a.secondary.view(first, span, true, &self.buffers, mem)?;
                }
                if a.fog.enabled {
                    a.fog.view(first, span, false, &self.buffers, mem)?;
                }
                for u in self.tex.units.iter().filter(|u| u.array.enabled) {
                    u.array.view(first, span, false, &self.buffers, mem)?;
                }
                Ok(())
            })();
            if self.check(readable).is_none() {
                return;
            }
            // Compiled as the commands it stands for, reading the arrays now (GL 2.1 §5.4).
            self.begin(mode);
            match indices {
                Some(idx) => idx.iter().for_each(|&i| self.array_element_from(i as i32, mem)),
                None => (first..first + span).for_each(|i| self.array_element_from(i as i32, mem)),
            }
            self.end();
            return;
        }
        // The views below borrow the buffer objects while the draw needs the rest of `self`;
        // the buffers are set aside for the draw (nothing in it touches them).
        let buffers = std::mem::take(&mut self.buffers);
        let a = self.arrays;
        let views = (|| {
            let positions = a.vertex.view(first, span, false, &buffers, mem)?;
            let normals = a.normal.enabled.then(|| a.normal.view(first, span, true, &buffers, mem)).transpose()?;
            let colors = a.color.enabled.then(|| a.color.view(first, span, true, &buffers, mem)).transpose()?;
            let secondary =
                a.secondary.enabled.then(|| a.secondary.view(first, span, true, &buffers, mem)).transpose()?;
            let fog = a.fog.enabled.then(|| a.fog.view(first, span, false, &buffers, mem)).transpose()?;
            Ok((positions, normals, colors, secondary, fog))
        })();
        if let Some((positions, normals, colors, secondary, fog)) = self.check(views) {
            let relative: Option<Vec<u32>> = indices.map(|idx| idx.iter().map(|&i| i - first as u32).collect());
            let source = ArraysSource {
                positions,
                position_size: a.vertex.size,
                normals,
                colors,
                color_size: a.color.size,
                indices: relative.as_deref(),
                count: span,
                normal: self.current_normal,
                color: self.current_color,
                secondaries: secondary,
                fog_coords: fog,
                secondary: self.current_secondary,
                fog: self.current_fog_coord,
            };
            let snapshots = [self.materials];
            let table = self.texcoord_table(first, span, relative.as_deref(), &buffers, mem);
            match table {
                Ok(table) => {
                    let coords = table.as_deref().map_or(TexCoords::Current, TexCoords::PerVertex);
                    self.draw_source(mode, &source, &snapshots, coords);
                }
                Err(e) => self.record_error(e),
            }
        }
        self.buffers = buffers;
    }

    /// glGenBuffers: `n` new buffer object names.
    pub fn gen_buffers(&mut self, n: i32) -> Vec<u32> {
        if n < 0 {
            self.record_error(GlError::InvalidValue);
            return Vec::new();
        }
        (0..n).map(|_| self.buffers.generate()).collect()
    }

    /// glBindBuffer; name 0 unbinds.
    pub fn bind_buffer(&mut self, target: BufferTarget, name: u32) {
        if self.inside_begin() {
            return;
        }
        if name != 0 {
            self.buffers.touch(name);
        }
        match target {
            BufferTarget::Array => self.array_buffer = name,
            BufferTarget::ElementArray => self.element_buffer = name,
        }
    }

    pub(super) fn bound(&self, target: BufferTarget) -> u32 {
        match target {
            BufferTarget::Array => self.array_buffer,
            BufferTarget::ElementArray => self.element_buffer,
        }
    }

    /// glBufferData: replaces the bound buffer's contents (`None`: `size` zero bytes).
    /// GL_INVALID_OPERATION with no buffer bound, GL_INVALID_VALUE for a negative size.
    pub fn buffer_data(&mut self, target: BufferTarget, size: isize, data: Option<&[u8]>) {
        if self.inside_begin() {
            return;
        }
        if size < 0 {
            return self.record_error(GlError::InvalidValue);
        }
        let name = self.bound(target);
        let Some(buf) = self.buffers.data_mut(name).filter(|_| name != 0) else {
            return self.record_error(GlError::InvalidOperation);
        };
        let size = size as usize;
        let mut bytes = Vec::new();
        if bytes.try_reserve_exact(size).is_err() {
            return self.record_error(GlError::OutOfMemory);
        }
        if let Some(d) = data {
            bytes.extend_from_slice(&d[..size.min(d.len())]);
        }
        bytes.resize(size, 0);
        *buf = bytes;
    }

    /// glBufferSubData; GL_INVALID_VALUE when the range lies outside the buffer.
    pub fn buffer_sub_data(&mut self, target: BufferTarget, offset: isize, data: &[u8]) {
        if self.inside_begin() {
            return;
        }
        let name = self.bound(target);
        let Some(buf) = self.buffers.data_mut(name).filter(|_| name != 0) else {
            return self.record_error(GlError::InvalidOperation);
        };
        let Some(range) = usize::try_from(offset).ok().and_then(|o| Some(o..o.checked_add(data.len())?)) else {
            return self.record_error(GlError::InvalidValue);
        };
        match buf.get_mut(range) {
            Some(dst) => dst.copy_from_slice(data),
            None => self.record_error(GlError::InvalidValue),
        }
    }

    /// glDeleteBuffers; bindings of deleted buffers revert to 0.
    pub fn delete_buffers(&mut self, names: &[u32]) {
        for &name in names.iter().filter(|&&n| n != 0) {
            self.buffers.delete(name);
            for b in [&mut self.array_buffer, &mut self.element_buffer] {
                if *b == name {
                    *b = 0;
                }
            }
        }
    }

    /// glIsBuffer.
    #[must_use]
    pub fn is_buffer(&self, name: u32) -> bool {
        name != 0 && self.buffers.exists(name)
    }
}

/// An array's texture coordinates of `size` components as (s, t, r, q): r 0 and q 1 unless
/// given.
fn complete_texcoord(v: [f32; 4], size: usize) -> [f32; 4] {
    [v[0], if size >= 2 { v[1] } else { 0.0 }, if size >= 3 { v[2] } else { 0.0 }, if size >= 4 { v[3] } else { 1.0 }]
}

impl Context {
    /// The texture coordinates of a draw's vertices from the enabled texture coordinate arrays
    /// (the current coordinates for units without one), [`MAX_TEXTURE_UNITS`] per vertex in
    /// the draw's order; `None` when no unit textures or no array is enabled.
    fn texcoord_table(
        &self,
        first: usize,
        span: usize,
        indices: Option<&[u32]>,
        buffers: &crate::arrays::Buffers,
        mem: &dyn ClientMemory,
    ) -> GlResult<Option<Vec<[f32; 4]>>> {
        if !self.tex.any_enabled() || self.tex.units.iter().all(|u| !u.array.enabled) {
            return Ok(None);
        }
        let n = indices.map_or(span, <[u32]>::len);
        let mut table = Vec::with_capacity(n * MAX_TEXTURE_UNITS);
        let views: Vec<Option<(crate::arrays::View<'_>, usize)>> = self
            .tex
            .units
            .iter()
            .map(|u| {
                u.array
                    .enabled
                    .then(|| u.array.view(first, span, false, buffers, mem).map(|v| (v, u.array.size)))
                    .transpose()
            })
            .collect::<GlResult<_>>()?;
        for k in 0..n {
            let e = indices.map_or(k, |ix| ix[k] as usize);
            for (u, view) in views.iter().enumerate() {
                table.push(match view {
                    Some((v, size)) => complete_texcoord(v.get(e), *size),
                    None => self.tex.units[u].current,
                });
            }
        }
        Ok(Some(table))
    }
}
