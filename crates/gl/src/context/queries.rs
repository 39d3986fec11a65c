//! State and state requests (GL 1.5 §6): glEnable/glDisable, glPushAttrib/glPopAttrib,
//! glGetString and glGet*.

use super::*;

impl Context {
    /// glEnable. Enabling GL_COLOR_MATERIAL makes the tracked material parameters take the
    /// current colour at once (GL 2.1 §2.14.3: they "always track the current color").
    ///
    /// A capability whose feature is not built ([`not_built`]) is refused with
    /// GL_INVALID_ENUM, as an enumerant the implementation does not know, and a line on stderr
    /// (once per capability and process) says so: nothing is drawn as if it were on.
    pub fn enable(&mut self, cap: Capability) {
        if self.state_command(|| Command::Enable(cap)) {
            if self.set_texture_enable(cap, true) {
                return;
            }
            if let Some(what) = not_built(cap) {
                crate::unimplemented::refuse(what, &format!("glEnable({cap:?})"), "GL_INVALID_ENUM");
                return self.record_error(GlError::InvalidEnum);
            }
            let newly = self.enabled.insert(cap);
            if newly && cap == Capability::ColorMaterial {
                self.track_color();
            }
        }
    }

    /// glDisable.
    pub fn disable(&mut self, cap: Capability) {
        if self.state_command(|| Command::Disable(cap)) {
            if self.set_texture_enable(cap, false) {
                return;
            }
            if not_built(cap).is_some() {
                // Never on: nothing to do, and not an error (disabling what is off).
                return;
            }
            self.enabled.remove(&cap);
        }
    }

    /// glIsEnabled.
    pub fn is_enabled(&mut self, cap: Capability) -> bool {
        if self.inside_begin() {
            return false;
        }
        self.texture_enable(cap).unwrap_or_else(|| self.enabled.contains(&cap))
    }

    /// glPushAttrib: saves the attribute groups of `mask` ([`attrib`]); GL_STACK_OVERFLOW beyond
    /// GL_MAX_ATTRIB_STACK_DEPTH.
    pub fn push_attrib(&mut self, mask: u32) {
        if !self.state_command(|| Command::PushAttrib(mask)) {
            return;
        }
        if self.attrib_stack.len() >= MAX_ATTRIB_STACK_DEPTH {
            return self.record_error(GlError::StackOverflow);
        }
        self.attrib_stack.push(Attribs {
            mask,
            enabled: self.enabled.clone(),
            current_color: self.current_color,
            current_normal: self.current_normal,
            point_size: self.point_size,
            line_width: self.line_width,
            cull_face: self.cull_face,
            front_face: self.front_face,
            polygon_mode: self.polygon_mode,
            lights: self.lights,
            model_ambient: self.model_ambient,
            local_viewer: self.local_viewer,
            two_side: self.two_side,
            separate_specular: self.separate_specular,
            materials: self.materials,
            color_material_face: self.color_material_face,
            color_material_mode: self.color_material_mode,
            shade_model: self.shade_model,
            depth_func: self.depth_func,
            depth_mask: self.depth_mask,
            clear_depth: self.clear_depth,
            viewport: self.viewport,
            depth_range: self.depth_range,
            matrix_mode: self.matrix_mode,
            clear_color: self.clear_color,
            list_base: self.list_base,
            current_secondary: self.current_secondary,
            current_fog_coord: self.current_fog_coord,
            frag: self.frag,
            texture: self.tex.save(),
        });
    }

    /// glPushClientAttrib: saves the client state groups of `mask` (GL_CLIENT_VERTEX_ARRAY_BIT,
    /// GL_CLIENT_PIXEL_STORE_BIT; other bits have nothing to save); GL_STACK_OVERFLOW beyond
    /// GL_MAX_CLIENT_ATTRIB_STACK_DEPTH. Client state: executed at once, never compiled into a
    /// display list (GL 1.5 §5.4).
    pub fn push_client_attrib(&mut self, mask: u32) {
        if self.inside_begin() {
            return;
        }
        if self.client_attrib_stack.len() >= MAX_CLIENT_ATTRIB_STACK_DEPTH {
            return self.record_error(GlError::StackOverflow);
        }
        let arrays = (mask & GL_CLIENT_VERTEX_ARRAY_BIT != 0).then(|| SavedArrays {
            arrays: self.arrays,
            array_buffer: self.array_buffer,
            element_buffer: self.element_buffer,
            texcoord: std::array::from_fn(|u| self.tex.units[u].array),
            client_active: self.tex.client_active,
        });
        let pixel_store = (mask & GL_CLIENT_PIXEL_STORE_BIT != 0).then_some((self.pack, self.unpack));
        self.client_attrib_stack.push(ClientAttribs { arrays, pixel_store });
    }

    /// glPopClientAttrib: restores what the matching glPushClientAttrib saved;
    /// GL_STACK_UNDERFLOW on an empty stack. A buffer deleted meanwhile is not bound again (as
    /// glDeleteBuffers unbinds it, GL 1.5 §2.9).
    pub fn pop_client_attrib(&mut self) {
        if self.inside_begin() {
            return;
        }
        let Some(saved) = self.client_attrib_stack.pop() else {
            return self.record_error(GlError::StackUnderflow);
        };
        if let Some(mut saved) = saved.arrays {
            let live = |b: u32| if b != 0 && !self.buffers.exists(b) { 0 } else { b };
            let a = &mut saved.arrays;
            for spec in [&mut a.vertex, &mut a.normal, &mut a.color].into_iter().chain(&mut saved.texcoord) {
                spec.buffer = live(spec.buffer);
            }
            self.array_buffer = live(saved.array_buffer);
            self.element_buffer = live(saved.element_buffer);
            self.arrays = saved.arrays;
            for (unit, spec) in self.tex.units.iter_mut().zip(saved.texcoord) {
                unit.array = spec;
            }
            self.tex.client_active = saved.client_active;
        }
        if let Some((pack, unpack)) = saved.pixel_store {
            self.pack = pack;
            self.unpack = unpack;
        }
    }

    /// glPopAttrib: restores the groups saved by the matching glPushAttrib; GL_STACK_UNDERFLOW
    /// on an empty stack.
    pub fn pop_attrib(&mut self) {
        if !self.state_command(|| Command::PopAttrib) {
            return;
        }
        let Some(a) = self.attrib_stack.pop() else {
            return self.record_error(GlError::StackUnderflow);
        };
        let has = |g: u32| a.mask & g != 0;
        if has(attrib::CURRENT) {
            self.current_color = a.current_color;
            self.current_normal = a.current_normal;
            self.current_secondary = a.current_secondary;
            self.current_fog_coord = a.current_fog_coord;
        }
        if has(attrib::POINT) {
            self.point_size = a.point_size;
        }
        if has(attrib::LINE) {
            self.line_width = a.line_width;
        }
        if has(attrib::POLYGON) {
            self.cull_face = a.cull_face;
            self.front_face = a.front_face;
            self.polygon_mode = a.polygon_mode;
        }
        if has(attrib::LIGHTING) {
            self.lights = a.lights;
            self.model_ambient = a.model_ambient;
            self.local_viewer = a.local_viewer;
            self.two_side = a.two_side;
            self.separate_specular = a.separate_specular;
            self.materials = a.materials;
            self.color_material_face = a.color_material_face;
            self.color_material_mode = a.color_material_mode;
            self.shade_model = a.shade_model;
        }
        if has(attrib::DEPTH_BUFFER) {
            self.depth_func = a.depth_func;
            self.depth_mask = a.depth_mask;
            self.clear_depth = a.clear_depth;
        }
        let (f, saved) = (&mut self.frag, &a.frag);
        if has(attrib::COLOR_BUFFER) {
            (f.alpha_func, f.alpha_ref) = (saved.alpha_func, saved.alpha_ref);
            (f.blend_src_rgb, f.blend_dst_rgb) = (saved.blend_src_rgb, saved.blend_dst_rgb);
            (f.blend_src_alpha, f.blend_dst_alpha) = (saved.blend_src_alpha, saved.blend_dst_alpha);
            (f.blend_eq_rgb, f.blend_eq_alpha) = (saved.blend_eq_rgb, saved.blend_eq_alpha);
            f.blend_color = saved.blend_color;
            f.logic_op = saved.logic_op;
            (f.color_mask, f.index_mask) = (saved.color_mask, saved.index_mask);
            f.clear_index = saved.clear_index;
        }
        if has(attrib::STENCIL_BUFFER) {
            (f.stencil_func, f.stencil_ref, f.stencil_value_mask) =
                (saved.stencil_func, saved.stencil_ref, saved.stencil_value_mask);
            (f.stencil_fail, f.stencil_depth_fail, f.stencil_depth_pass) =
                (saved.stencil_fail, saved.stencil_depth_fail, saved.stencil_depth_pass);
            (f.stencil_write_mask, f.clear_stencil) = (saved.stencil_write_mask, saved.clear_stencil);
        }
        if has(attrib::FOG) {
            (f.fog_mode, f.fog_density, f.fog_start, f.fog_end) =
                (saved.fog_mode, saved.fog_density, saved.fog_start, saved.fog_end);
            (f.fog_color, f.fog_index, f.fog_coord_src) = (saved.fog_color, saved.fog_index, saved.fog_coord_src);
        }
        if has(attrib::SCISSOR) {
            f.scissor = saved.scissor;
        }
        if has(attrib::HINT) {
            f.hints = saved.hints;
        }
        if has(attrib::ACCUM_BUFFER) {
            f.clear_accum = saved.clear_accum;
        }
        if has(attrib::MULTISAMPLE) {
            f.sample_coverage = saved.sample_coverage;
        }
        if has(attrib::VIEWPORT) {
            self.viewport = a.viewport;
            self.depth_range = a.depth_range;
        }
        if has(attrib::TRANSFORM) {
            self.matrix_mode = a.matrix_mode;
        }
        if has(attrib::COLOR_BUFFER) {
            self.clear_color = a.clear_color;
        }
        if has(attrib::LIST) {
            self.list_base = a.list_base;
        }
        if has(attrib::ENABLE) {
            self.enabled = a.enabled.clone();
        }
        if has(attrib::TEXTURE) || has(attrib::ENABLE) || has(attrib::CURRENT) {
            self.pending.flush(&mut self.fb);
            self.tex.restore(&a.texture, has(attrib::TEXTURE), has(attrib::ENABLE), has(attrib::CURRENT));
        }
        let groups = [
            attrib::POLYGON,
            attrib::LIGHTING,
            attrib::DEPTH_BUFFER,
            attrib::TRANSFORM,
            attrib::COLOR_BUFFER,
            attrib::POINT,
            attrib::LINE,
            attrib::STENCIL_BUFFER,
            attrib::FOG,
            attrib::SCISSOR,
            attrib::MULTISAMPLE,
        ];
        for cap in groups.into_iter().filter(|&g| has(g)).flat_map(group_capabilities) {
            if a.enabled.contains(cap) {
                self.enabled.insert(*cap);
            } else {
                self.enabled.remove(cap);
            }
        }
    }

    /// glGetString's text. GL_EXTENSIONS names only extensions whose every part works here:
    /// those of GL 1.2-1.5's core that programs still test for by name.
    #[must_use]
    pub fn get_string(name: StringName) -> &'static str {
        match name {
            StringName::Vendor => "illum",
            StringName::Renderer => "illum-gl (software, fixed function)",
            StringName::Version => concat!("1.5 illum-gl ", env!("CARGO_PKG_VERSION")),
            StringName::Extensions => EXTENSIONS,
        }
    }

    /// glGet*v: the state named `pname`; GL_INVALID_ENUM for a name not listed here.
    ///
    /// Covers the matrices and stack depths, viewport and depth range, current colour and
    /// normal, the lighting-model, colour-material, shading, culling, depth, clear, polygon-mode,
    /// line and point state, display-list and buffer bindings, vertex-array descriptions, the
    /// framebuffer's bit depths and limits, and every capability of [`Capability`] and
    /// [`ClientArray`] as a flag.
    pub fn get(&mut self, pname: u32) -> Result<StateValue, GlError> {
        use ValueKind as K;
        if self.begin.is_some() {
            self.record_error(GlError::InvalidOperation);
            return Err(GlError::InvalidOperation);
        }
        if let Some(cap) = Capability::from_gl(pname) {
            let on = self.texture_enable(cap).unwrap_or_else(|| self.enabled.contains(&cap));
            return Ok(StateValue::new(K::Boolean, [f64::from(u8::from(on))]));
        }
        if let Some(v) = self.get_texture_state(pname) {
            return Ok(v);
        }
        let b = |v: bool| f64::from(u8::from(v));
        let ints = |v: &[i64]| StateValue::new(K::Integer, v.iter().map(|&x| x as f64));
        let enums = |v: &[u32]| StateValue::new(K::Enum, v.iter().map(|&x| f64::from(x)));
        let floats = |v: &[f32]| StateValue::new(K::Float, v.iter().map(|&x| f64::from(x)));
        let norm = |v: &[f32]| StateValue::new(K::Normalized, v.iter().map(|&x| f64::from(x)));
        let a = &self.arrays;
        let f = &self.frag;
        let v = match pname {
            GL_VIEWPORT => {
                let vp = self.viewport;
                ints(&[vp.x.into(), vp.y.into(), vp.width.into(), vp.height.into()])
            }
            GL_DEPTH_RANGE => StateValue::new(K::Normalized, [self.depth_range.0, self.depth_range.1]),
            GL_MODELVIEW_MATRIX => floats(&self.modelview.top().to_cols_array()),
            GL_PROJECTION_MATRIX => floats(&self.projection.top().to_cols_array()),
            GL_MATRIX_MODE => enums(&[self.matrix_mode.to_gl()]),
            GL_MODELVIEW_STACK_DEPTH => ints(&[self.modelview.depth() as i64]),
            GL_PROJECTION_STACK_DEPTH => ints(&[self.projection.depth() as i64]),
            GL_MAX_MODELVIEW_STACK_DEPTH => ints(&[self.modelview.max_depth() as i64]),
            GL_MAX_PROJECTION_STACK_DEPTH => ints(&[self.projection.max_depth() as i64]),
            GL_MAX_LIGHTS => ints(&[MAX_LIGHTS as i64]),
            GL_MAX_LIST_NESTING => ints(&[MAX_LIST_NESTING as i64]),
            GL_MAX_VIEWPORT_DIMS => ints(&[MAX_VIEWPORT_DIM.into(), MAX_VIEWPORT_DIM.into()]),
            GL_CURRENT_COLOR => norm(&self.current_color),
            GL_CURRENT_NORMAL => floats(&self.current_normal.to_array()),
            GL_SHADE_MODEL => enums(&[self.shade_model.to_gl()]),
            GL_FRONT_FACE => enums(&[self.front_face.to_gl()]),
            GL_CULL_FACE_MODE => enums(&[self.cull_face.to_gl()]),
            GL_DEPTH_FUNC => enums(&[depth_func_to_gl(self.depth_func)]),
            GL_DEPTH_WRITEMASK => StateValue::new(K::Boolean, [b(self.depth_mask)]),
            GL_DEPTH_CLEAR_VALUE => StateValue::new(K::Normalized, [self.clear_depth]),
            GL_COLOR_CLEAR_VALUE => norm(&self.clear_color),
            GL_LIGHT_MODEL_AMBIENT => norm(&self.model_ambient),
            GL_LIGHT_MODEL_LOCAL_VIEWER => StateValue::new(K::Boolean, [b(self.local_viewer)]),
            GL_LIGHT_MODEL_TWO_SIDE => StateValue::new(K::Boolean, [b(self.two_side)]),
            GL_LIGHT_MODEL_COLOR_CONTROL => {
                enums(&[if self.separate_specular { GL_SEPARATE_SPECULAR_COLOR } else { GL_SINGLE_COLOR }])
            }
            GL_COLOR_MATERIAL_FACE => enums(&[self.color_material_face.to_gl()]),
            GL_COLOR_MATERIAL_PARAMETER => enums(&[self.color_material_mode.to_gl()]),
            GL_POLYGON_MODE => enums(&[self.polygon_mode[0].to_gl(), self.polygon_mode[1].to_gl()]),
            GL_LINE_WIDTH => floats(&[self.line_width]),
            GL_POINT_SIZE => floats(&[self.point_size]),
            GL_LIST_INDEX => ints(&[self.compiling.as_ref().map_or(0, |c| i64::from(c.name))]),
            GL_LIST_MODE => enums(&[self.compiling.as_ref().map_or(0, |c| c.mode.to_gl())]),
            GL_LIST_BASE => ints(&[self.list_base.into()]),
            GL_ATTRIB_STACK_DEPTH => ints(&[self.attrib_stack.len() as i64]),
            GL_MAX_ATTRIB_STACK_DEPTH => ints(&[MAX_ATTRIB_STACK_DEPTH as i64]),
            GL_CLIENT_ATTRIB_STACK_DEPTH => ints(&[self.client_attrib_stack.len() as i64]),
            GL_MAX_CLIENT_ATTRIB_STACK_DEPTH => ints(&[MAX_CLIENT_ATTRIB_STACK_DEPTH as i64]),
            GL_RENDER_MODE => enums(&[self.render_mode.to_gl()]),
            GL_FEEDBACK_BUFFER_SIZE => ints(&[self.feedback.as_ref().map_or(0, |f| f.capacity as i64)]),
            GL_RED_BITS | GL_GREEN_BITS | GL_BLUE_BITS => ints(&[i64::from(buffers::COLOR_BITS)]),
            GL_ALPHA_BITS => ints(&[if self.fb.alpha { i64::from(buffers::ALPHA_BITS) } else { 0 }]),
            GL_STENCIL_BITS => ints(&[if self.fb.stencil.is_empty() { 0 } else { i64::from(buffers::STENCIL_BITS) }]),
            GL_DEPTH_BITS => ints(&[24]),
            GL_ACCUM_RED_BITS | GL_ACCUM_GREEN_BITS | GL_ACCUM_BLUE_BITS | GL_ACCUM_ALPHA_BITS => ints(&[0]),
            GL_INDEX_BITS | GL_AUX_BUFFERS | GL_SAMPLE_BUFFERS | GL_SAMPLES => ints(&[0]),
            GL_SUBPIXEL_BITS => ints(&[i64::from(illum_raster::pipeline::SUBPIXEL_BITS)]),
            GL_RGBA_MODE => StateValue::new(K::Boolean, [1.0]),
            GL_INDEX_MODE | GL_STEREO => StateValue::new(K::Boolean, [0.0]),
            GL_CURRENT_SECONDARY_COLOR => {
                let [r, g, b] = self.current_secondary;
                norm(&[r, g, b, 1.0])
            }
            GL_CURRENT_FOG_COORD => floats(&[self.current_fog_coord]),
            GL_SCISSOR_BOX => {
                let (x, y, w, h) = f.scissor;
                ints(&[x.into(), y.into(), w.into(), h.into()])
            }
            GL_ALPHA_TEST_FUNC => enums(&[depth_func_to_gl(f.alpha_func)]),
            GL_ALPHA_TEST_REF => norm(&[f.alpha_ref]),
            GL_STENCIL_FUNC => enums(&[depth_func_to_gl(f.stencil_func)]),
            GL_STENCIL_REF => ints(&[self.stencil_ref_clamped().into()]),
            // Masks as GLint, as Mesa returns them (the initial all-ones mask reads as −1).
            GL_STENCIL_VALUE_MASK => ints(&[i64::from(f.stencil_value_mask as i32)]),
            GL_STENCIL_WRITEMASK => ints(&[i64::from(f.stencil_write_mask as i32)]),
            GL_STENCIL_FAIL => enums(&[stencil_op_to_gl(f.stencil_fail)]),
            GL_STENCIL_PASS_DEPTH_FAIL => enums(&[stencil_op_to_gl(f.stencil_depth_fail)]),
            GL_STENCIL_PASS_DEPTH_PASS => enums(&[stencil_op_to_gl(f.stencil_depth_pass)]),
            GL_STENCIL_CLEAR_VALUE => ints(&[f.clear_stencil.into()]),
            GL_BLEND_SRC | GL_BLEND_SRC_RGB => enums(&[blend_factor_to_gl(f.blend_src_rgb)]),
            GL_BLEND_DST | GL_BLEND_DST_RGB => enums(&[blend_factor_to_gl(f.blend_dst_rgb)]),
            GL_BLEND_SRC_ALPHA => enums(&[blend_factor_to_gl(f.blend_src_alpha)]),
            GL_BLEND_DST_ALPHA => enums(&[blend_factor_to_gl(f.blend_dst_alpha)]),
            GL_BLEND_EQUATION => enums(&[blend_equation_to_gl(f.blend_eq_rgb)]),
            GL_BLEND_EQUATION_ALPHA => enums(&[blend_equation_to_gl(f.blend_eq_alpha)]),
            GL_BLEND_COLOR => norm(&f.blend_color),
            GL_LOGIC_OP_MODE => enums(&[logic_op_to_gl(f.logic_op)]),
            GL_COLOR_WRITEMASK => StateValue::new(K::Boolean, f.color_mask.map(b)),
            GL_INDEX_WRITEMASK => ints(&[i64::from(f.index_mask as i32)]),
            GL_INDEX_CLEAR_VALUE => floats(&[f.clear_index]),
            GL_ACCUM_CLEAR_VALUE => norm(&f.clear_accum),
            GL_FOG_MODE => enums(&[fog_mode_to_gl(f.fog_mode)]),
            GL_FOG_DENSITY => floats(&[f.fog_density]),
            GL_FOG_START => floats(&[f.fog_start]),
            GL_FOG_END => floats(&[f.fog_end]),
            GL_FOG_INDEX => floats(&[f.fog_index]),
            GL_FOG_COLOR => norm(&f.fog_color),
            GL_FOG_COORD_SRC => enums(&[f.fog_coord_src.to_gl()]),
            GL_SAMPLE_COVERAGE_VALUE => floats(&[f.sample_coverage.0]),
            GL_SAMPLE_COVERAGE_INVERT => StateValue::new(K::Boolean, [b(f.sample_coverage.1)]),
            hint if HintTarget::from_gl(hint).is_some() => {
                let t = HintTarget::from_gl(hint).unwrap_or(HintTarget::Fog);
                enums(&[f.hints[t.index()].to_gl()])
            }
            GL_DOUBLEBUFFER => StateValue::new(K::Boolean, [b(self.double_buffered)]),
            0x0C01 => enums(&[self.colour.draw]), // GL_DRAW_BUFFER
            0x0C02 => enums(&[self.colour.read]), // GL_READ_BUFFER
            GL_ARRAY_BUFFER_BINDING => ints(&[self.array_buffer.into()]),
            GL_ELEMENT_ARRAY_BUFFER_BINDING => ints(&[self.element_buffer.into()]),
            GL_VERTEX_ARRAY => StateValue::new(K::Boolean, [b(a.vertex.enabled)]),
            GL_NORMAL_ARRAY => StateValue::new(K::Boolean, [b(a.normal.enabled)]),
            GL_COLOR_ARRAY => StateValue::new(K::Boolean, [b(a.color.enabled)]),
            GL_INDEX_ARRAY => StateValue::new(K::Boolean, [b(a.index)]),
            GL_EDGE_FLAG_ARRAY => StateValue::new(K::Boolean, [b(a.edge_flag)]),
            GL_VERTEX_ARRAY_SIZE => ints(&[a.vertex.size as i64]),
            GL_VERTEX_ARRAY_TYPE => enums(&[a.vertex.ty.to_gl()]),
            GL_VERTEX_ARRAY_STRIDE => ints(&[a.vertex.stride as i64]),
            GL_NORMAL_ARRAY_TYPE => enums(&[a.normal.ty.to_gl()]),
            GL_NORMAL_ARRAY_STRIDE => ints(&[a.normal.stride as i64]),
            GL_COLOR_ARRAY_SIZE => ints(&[a.color.size as i64]),
            GL_COLOR_ARRAY_TYPE => enums(&[a.color.ty.to_gl()]),
            GL_COLOR_ARRAY_STRIDE => ints(&[a.color.stride as i64]),
            _ => {
                self.record_error(GlError::InvalidEnum);
                return Err(GlError::InvalidEnum);
            }
        };
        Ok(v)
    }
}

/// GL_EXTENSIONS (see [`Context::get_string`]).
pub const EXTENSIONS: &str = "GL_EXT_separate_specular_color GL_EXT_rescale_normal GL_ARB_vertex_buffer_object \
GL_EXT_blend_color GL_EXT_blend_minmax GL_EXT_blend_subtract GL_EXT_blend_func_separate \
GL_EXT_blend_equation_separate GL_EXT_blend_logic_op GL_NV_blend_square GL_EXT_stencil_wrap \
GL_EXT_fog_coord GL_EXT_secondary_color GL_ARB_multitexture GL_EXT_texture3D GL_ARB_texture_cube_map \
GL_EXT_texture_cube_map GL_ARB_texture_env_add GL_EXT_texture_env_add GL_ARB_texture_env_combine \
GL_EXT_texture_env_combine GL_ARB_texture_env_dot3 GL_ARB_texture_env_crossbar GL_ARB_texture_border_clamp \
GL_ARB_texture_mirrored_repeat GL_SGIS_texture_edge_clamp GL_SGIS_generate_mipmap GL_SGIS_texture_lod \
GL_EXT_texture_lod_bias GL_EXT_bgra GL_EXT_packed_pixels GL_ARB_depth_texture GL_ARB_shadow GL_EXT_shadow_funcs \
GL_ARB_texture_non_power_of_two GL_EXT_texture_object";

/// The capabilities of features that are not built, each with what it would do; glEnable
/// refuses them (GL_INVALID_ENUM and a line on stderr).
fn not_built(cap: Capability) -> Option<&'static str> {
    use Capability as C;
    Some(match cap {
        C::LineSmooth => "GL_LINE_SMOOTH (antialiased lines)",
        C::PointSmooth => "GL_POINT_SMOOTH (antialiased points)",
        C::PolygonSmooth => "GL_POLYGON_SMOOTH (antialiased polygons)",
        C::PolygonOffsetFill | C::PolygonOffsetLine | C::PolygonOffsetPoint => "polygon offset (glPolygonOffset)",
        C::LineStipple => "GL_LINE_STIPPLE (stippled lines)",
        C::PolygonStipple => "GL_POLYGON_STIPPLE (stippled polygons)",
        C::AutoNormal => "GL_AUTO_NORMAL (evaluators)",
        _ => return None,
    })
}
