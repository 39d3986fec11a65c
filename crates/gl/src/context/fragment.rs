//! The colour sum, fog and the per-fragment operations (GL 1.5 §3.9-3.10, §4.1-4.2): the
//! scissor, alpha, stencil and depth tests, blending, the logic op, the write masks, glClear
//! with its clear values, glFog and the fog coordinate, glHint, and the state they keep.
//!
//! The operations themselves are `illum_raster::fragment`'s; this file keeps their state as
//! GL's commands set it, and [`Context::fragment_ops`] hands it to the rasterizer.

use illum_raster::fragment::{
    Blend, BlendEquation, BlendFactor, Fog, FogMode, FragmentOps, LogicOp, Stencil, StencilOp,
};

use super::*;

/// The state of GL 1.5 §3.10 (fog), §4.1 (per-fragment operations after the depth test's),
/// §4.2 (masks and clear values but the depth ones) and §5.6 (hints), with GL's initial values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct FragmentState {
    /// glScissor: x, y, width, height.
    pub(super) scissor: (i32, i32, i32, i32),
    pub(super) alpha_func: DepthFunc,
    pub(super) alpha_ref: f32,
    pub(super) stencil_func: DepthFunc,
    /// As given; clamped to the stencil buffer's range where it is used (§4.1.5).
    pub(super) stencil_ref: i32,
    pub(super) stencil_value_mask: u32,
    pub(super) stencil_fail: StencilOp,
    pub(super) stencil_depth_fail: StencilOp,
    pub(super) stencil_depth_pass: StencilOp,
    pub(super) stencil_write_mask: u32,
    pub(super) clear_stencil: i32,
    pub(super) blend_src_rgb: BlendFactor,
    pub(super) blend_dst_rgb: BlendFactor,
    pub(super) blend_src_alpha: BlendFactor,
    pub(super) blend_dst_alpha: BlendFactor,
    pub(super) blend_eq_rgb: BlendEquation,
    pub(super) blend_eq_alpha: BlendEquation,
    /// glBlendColor, clamped to [0, 1] (GL 1.5).
    pub(super) blend_color: [f32; 4],
    pub(super) logic_op: LogicOp,
    pub(super) color_mask: [bool; 4],
    /// glIndexMask (colour-index mode; kept for glGet).
    pub(super) index_mask: u32,
    /// glClearIndex (colour-index mode; kept for glGet).
    pub(super) clear_index: f32,
    /// glClearAccum, clamped to [−1, 1] (there is no accumulation buffer to clear).
    pub(super) clear_accum: [f32; 4],
    pub(super) fog_mode: FogMode,
    pub(super) fog_density: f32,
    pub(super) fog_start: f32,
    pub(super) fog_end: f32,
    /// GL_FOG_COLOR, clamped to [0, 1].
    pub(super) fog_color: [f32; 4],
    pub(super) fog_index: f32,
    pub(super) fog_coord_src: FogCoordSource,
    /// glHint's modes, by [`HintTarget::index`].
    pub(super) hints: [HintMode; 7],
    /// glSampleCoverage: value and invert (no multisample buffer: kept for glGet).
    pub(super) sample_coverage: (f32, bool),
}

impl FragmentState {
    /// GL's initial state for a `width × height` window (the scissor box covers it).
    pub(super) fn new(width: u32, height: u32) -> FragmentState {
        FragmentState {
            scissor: (0, 0, width as i32, height as i32),
            alpha_func: DepthFunc::Always,
            alpha_ref: 0.0,
            stencil_func: DepthFunc::Always,
            stencil_ref: 0,
            // "All 1s" of the 8-bit stencil buffer: what Mesa reports (a mask a program sets is
            // kept whole, as Mesa keeps it).
            stencil_value_mask: 0xFF,
            stencil_fail: StencilOp::Keep,
            stencil_depth_fail: StencilOp::Keep,
            stencil_depth_pass: StencilOp::Keep,
            stencil_write_mask: 0xFF,
            clear_stencil: 0,
            blend_src_rgb: BlendFactor::One,
            blend_dst_rgb: BlendFactor::Zero,
            blend_src_alpha: BlendFactor::One,
            blend_dst_alpha: BlendFactor::Zero,
            blend_eq_rgb: BlendEquation::Add,
            blend_eq_alpha: BlendEquation::Add,
            blend_color: [0.0; 4],
            logic_op: LogicOp::Copy,
            color_mask: [true; 4],
            index_mask: u32::MAX,
            clear_index: 0.0,
            clear_accum: [0.0; 4],
            fog_mode: FogMode::Exp,
            fog_density: 1.0,
            fog_start: 0.0,
            fog_end: 1.0,
            fog_color: [0.0; 4],
            fog_index: 0.0,
            fog_coord_src: FogCoordSource::FragmentDepth,
            hints: [HintMode::DontCare; 7],
            sample_coverage: (1.0, false),
        }
    }
}

/// A glFog parameter's values, as the float and integer forms give them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FogParam<'a> {
    /// glFogf / glFogfv: floats.
    Float(&'a [f32]),
    /// glFogi / glFogiv: integers (a colour's map [−2³¹, 2³¹ − 1] onto [−1, 1]).
    Int(&'a [i32]),
}

impl Context {
    /// The stencil buffer's largest value (0 without a stencil buffer).
    fn stencil_max(&self) -> u32 {
        if self.fb.stencil.is_empty() { 0 } else { 0xff }
    }

    /// glStencilFunc's reference value clamped to the stencil buffer's range (§4.1.5).
    pub(super) fn stencil_ref_clamped(&self) -> u8 {
        self.frag.stencil_ref.clamp(0, self.stencil_max() as i32) as u8
    }

    /// The per-fragment operations as the rasterizer takes them. Operations that cannot change
    /// a fragment are left out (blending as (GL_ONE, GL_ZERO, GL_FUNC_ADD), whose 8-bit result
    /// is the source; the logic op GL_COPY; the alpha test GL_ALWAYS; a stencil test that always
    /// passes and keeps every value), so that such draws keep the deferred path.
    pub(super) fn fragment_ops(&self) -> FragmentOps {
        let on = |c: Capability| self.enabled.contains(&c);
        let f = &self.frag;
        let alpha_test = (on(Capability::AlphaTest) && f.alpha_func != DepthFunc::Always)
            .then(|| (f.alpha_func, to_unorm8(f.alpha_ref)));
        let stencil = Stencil {
            func: f.stencil_func,
            reference: self.stencil_ref_clamped(),
            value_mask: f.stencil_value_mask as u8,
            fail: f.stencil_fail,
            depth_fail: f.stencil_depth_fail,
            depth_pass: f.stencil_depth_pass,
            write_mask: f.stencil_write_mask as u8,
        };
        let keeps = |op: StencilOp| op == StencilOp::Keep || stencil.write_mask == 0;
        let inert = stencil.func == DepthFunc::Always && keeps(stencil.depth_fail) && keeps(stencil.depth_pass);
        let stencil = (on(Capability::StencilTest) && !self.fb.stencil.is_empty() && !inert).then_some(stencil);
        let blend = Blend {
            src_rgb: f.blend_src_rgb,
            dst_rgb: f.blend_dst_rgb,
            src_alpha: f.blend_src_alpha,
            dst_alpha: f.blend_dst_alpha,
            eq_rgb: f.blend_eq_rgb,
            eq_alpha: f.blend_eq_alpha,
            color: f.blend_color.map(to_unorm8),
        };
        let replace = [blend.src_rgb, blend.src_alpha] == [BlendFactor::One; 2]
            && [blend.dst_rgb, blend.dst_alpha] == [BlendFactor::Zero; 2]
            && [blend.eq_rgb, blend.eq_alpha] == [BlendEquation::Add; 2];
        let blend = (on(Capability::Blend) && !replace).then_some(blend);
        let logic_op = (on(Capability::ColorLogicOp) && f.logic_op != LogicOp::Copy).then_some(f.logic_op);
        FragmentOps { alpha_test, stencil, blend, logic_op, color_mask: f.color_mask }
    }

    /// Fog as the fragment stage applies it, or `None` when GL_FOG is off.
    pub(super) fn fog_stage(&self) -> Option<Fog> {
        let f = &self.frag;
        self.enabled.contains(&Capability::Fog).then(|| Fog {
            mode: f.fog_mode,
            density: f.fog_density,
            start: f.fog_start,
            end: f.fog_end,
            color: [f.fog_color[0], f.fog_color[1], f.fog_color[2]],
        })
    }

    /// glClear: sets the chosen buffers within the scissor box when the scissor test is on (the
    /// whole window otherwise; the viewport does not limit it), through the colour, depth and
    /// stencil write masks (GL 1.5 §4.2.3).
    pub fn clear(&mut self, buffers: ClearBuffers) {
        if !self.state_command(|| Command::Clear(buffers)) {
            return;
        }
        self.pending.flush(&mut self.fb);
        let rect = if self.enabled.contains(&Capability::ScissorTest) {
            let (x, y, w, h) = self.frag.scissor;
            let s = Viewport { x, y, width: w as u32, height: h as u32 };
            match s.pixel_bounds(self.fb.width, self.fb.height) {
                Some((x0, y0, x1, y1)) => (x0 as u32, y0 as u32, x1 as u32, y1 as u32),
                None => return,
            }
        } else {
            self.fb.rect()
        };
        if buffers.color && self.frag.color_mask.iter().any(|&m| m) {
            let c = self.clear_color.map(to_unorm8);
            self.fb.clear_color(c, self.frag.color_mask, rect);
        }
        if buffers.depth && self.depth_mask {
            self.fb.clear_depth(self.clear_depth as f32, rect);
        }
        if buffers.stencil {
            let s = self.frag.clear_stencil & self.stencil_max() as i32;
            self.fb.clear_stencil(s as u8, self.frag.stencil_write_mask as u8, rect);
        }
    }

    /// glClearColor; components clamped to [0, 1].
    pub fn clear_color(&mut self, r: f32, g: f32, b: f32, a: f32) {
        if self.state_command(|| Command::ClearColor([r, g, b, a])) {
            self.clear_color = [r, g, b, a].map(|c| c.clamp(0.0, 1.0));
        }
    }

    /// glClearDepth; clamped to [0, 1].
    pub fn clear_depth(&mut self, depth: f64) {
        if self.state_command(|| Command::ClearDepth(depth)) {
            self.clear_depth = depth.clamp(0.0, 1.0);
        }
    }

    /// glClearStencil: the value glClear writes (its low bits, as many as the buffer has).
    pub fn clear_stencil(&mut self, s: i32) {
        if self.state_command(|| Command::ClearStencil(s)) {
            self.frag.clear_stencil = s;
        }
    }

    /// glClearIndex (colour-index mode: kept for glGet, nothing to clear in RGBA mode).
    pub fn clear_index(&mut self, c: f32) {
        if self.state_command(|| Command::ClearIndex(c)) {
            self.frag.clear_index = c;
        }
    }

    /// glClearAccum; components clamped to [−1, 1] (kept for glGet: there is no accumulation
    /// buffer, GL_ACCUM_RED_BITS 0, so glClear of it does nothing, as GL says).
    pub fn clear_accum(&mut self, r: f32, g: f32, b: f32, a: f32) {
        if self.state_command(|| Command::ClearAccum([r, g, b, a])) {
            self.frag.clear_accum = [r, g, b, a].map(|c| c.clamp(-1.0, 1.0));
        }
    }

    /// glDepthFunc.
    pub fn depth_func(&mut self, func: DepthFunc) {
        if self.state_command(|| Command::DepthFunc(func)) {
            self.depth_func = func;
        }
    }

    /// glDepthMask.
    pub fn depth_mask(&mut self, write: bool) {
        if self.state_command(|| Command::DepthMask(write)) {
            self.depth_mask = write;
        }
    }

    /// glScissor; GL_INVALID_VALUE for a negative width or height.
    pub fn scissor(&mut self, x: i32, y: i32, width: i32, height: i32) {
        if !self.state_command(|| Command::Scissor(x, y, width, height)) {
            return;
        }
        if width < 0 || height < 0 {
            return self.record_error(GlError::InvalidValue);
        }
        self.frag.scissor = (x, y, width, height);
    }

    /// glAlphaFunc; the reference value is clamped to [0, 1].
    pub fn alpha_func(&mut self, func: DepthFunc, reference: f32) {
        if self.state_command(|| Command::AlphaFunc(func, reference)) {
            self.frag.alpha_func = func;
            self.frag.alpha_ref = if reference.is_nan() { 0.0 } else { reference.clamp(0.0, 1.0) };
        }
    }

    /// glStencilFunc.
    pub fn stencil_func(&mut self, func: DepthFunc, reference: i32, mask: u32) {
        if self.state_command(|| Command::StencilFunc(func, reference, mask)) {
            self.frag.stencil_func = func;
            self.frag.stencil_ref = reference;
            self.frag.stencil_value_mask = mask;
        }
    }

    /// glStencilOp: what the stencil test's failure, the depth test's failure and both tests'
    /// passing do to the stored value.
    pub fn stencil_op(&mut self, fail: StencilOp, depth_fail: StencilOp, depth_pass: StencilOp) {
        if self.state_command(|| Command::StencilOp(fail, depth_fail, depth_pass)) {
            self.frag.stencil_fail = fail;
            self.frag.stencil_depth_fail = depth_fail;
            self.frag.stencil_depth_pass = depth_pass;
        }
    }

    /// glStencilMask: the stencil bits that may be written.
    pub fn stencil_mask(&mut self, mask: u32) {
        if self.state_command(|| Command::StencilMask(mask)) {
            self.frag.stencil_write_mask = mask;
        }
    }

    /// glBlendFunc: the same factors for colour and alpha.
    pub fn blend_func(&mut self, src: BlendFactor, dst: BlendFactor) {
        self.blend_func_separate(src, dst, src, dst);
    }

    /// glBlendFuncSeparate (GL 1.4).
    pub fn blend_func_separate(
        &mut self,
        src_rgb: BlendFactor,
        dst_rgb: BlendFactor,
        src_alpha: BlendFactor,
        dst_alpha: BlendFactor,
    ) {
        if self.state_command(|| Command::BlendFuncSeparate([src_rgb, dst_rgb, src_alpha, dst_alpha])) {
            let f = &mut self.frag;
            (f.blend_src_rgb, f.blend_dst_rgb, f.blend_src_alpha, f.blend_dst_alpha) =
                (src_rgb, dst_rgb, src_alpha, dst_alpha);
        }
    }

    /// glBlendEquation (GL 1.4; ARB_imaging's before): the same equation for colour and alpha.
    pub fn blend_equation(&mut self, eq: BlendEquation) {
        self.blend_equation_separate(eq, eq);
    }

    /// glBlendEquationSeparate (GL 2.0, EXT_blend_equation_separate).
    pub fn blend_equation_separate(&mut self, rgb: BlendEquation, alpha: BlendEquation) {
        if self.state_command(|| Command::BlendEquationSeparate(rgb, alpha)) {
            self.frag.blend_eq_rgb = rgb;
            self.frag.blend_eq_alpha = alpha;
        }
    }

    /// glBlendColor (GL 1.4); components clamped to [0, 1].
    pub fn blend_color(&mut self, r: f32, g: f32, b: f32, a: f32) {
        if self.state_command(|| Command::BlendColor([r, g, b, a])) {
            self.frag.blend_color = [r, g, b, a].map(|c| if c.is_nan() { 0.0 } else { c.clamp(0.0, 1.0) });
        }
    }

    /// glLogicOp.
    pub fn logic_op(&mut self, op: LogicOp) {
        if self.state_command(|| Command::LogicOp(op)) {
            self.frag.logic_op = op;
        }
    }

    /// glColorMask: the channels that may be written.
    pub fn color_mask(&mut self, r: bool, g: bool, b: bool, a: bool) {
        if self.state_command(|| Command::ColorMask([r, g, b, a])) {
            self.frag.color_mask = [r, g, b, a];
        }
    }

    /// glIndexMask (colour-index mode: kept for glGet).
    pub fn index_mask(&mut self, mask: u32) {
        if self.state_command(|| Command::IndexMask(mask)) {
            self.frag.index_mask = mask;
        }
    }

    /// glSampleCoverage (GL 1.3); the value clamped to [0, 1]. With no multisample buffer
    /// (GL_SAMPLE_BUFFERS 0) it has no effect on drawing, as §4.1.3 says.
    pub fn sample_coverage(&mut self, value: f32, invert: bool) {
        if self.state_command(|| Command::SampleCoverage(value, invert)) {
            self.frag.sample_coverage = (if value.is_nan() { 0.0 } else { value.clamp(0.0, 1.0) }, invert);
        }
    }

    /// glFog*: GL_FOG_MODE, GL_FOG_DENSITY (≥ 0), GL_FOG_START, GL_FOG_END, GL_FOG_INDEX,
    /// GL_FOG_COORD_SRC and (vector forms only) GL_FOG_COLOR. GL_INVALID_ENUM for another name
    /// or value, GL_INVALID_VALUE for a negative density.
    pub fn fog(&mut self, pname: u32, param: FogParam<'_>) {
        let values: Vec<f32> = match param {
            FogParam::Float(v) => v.to_vec(),
            FogParam::Int(v) if pname == GL_FOG_COLOR => {
                v.iter().map(|&i| crate::arrays::norm_signed(f64::from(i), 32, true)).collect()
            }
            FogParam::Int(v) => v.iter().map(|&i| i as f32).collect(),
        };
        let n = if pname == GL_FOG_COLOR { 4 } else { 1 };
        if values.len() < n {
            // glFogf with GL_FOG_COLOR (a vector parameter), or too few values.
            if !self.inside_begin() {
                self.record_error(GlError::InvalidEnum);
            }
            return;
        }
        let mut v = [0f32; 4];
        v[..n].copy_from_slice(&values[..n]);
        if !self.state_command(|| Command::Fog(pname, v)) {
            return;
        }
        let f = &mut self.frag;
        let enum_value = || if v[0].fract() == 0.0 && v[0] >= 0.0 { Some(v[0] as u32) } else { None };
        match pname {
            GL_FOG_MODE => match enum_value().and_then(fog_mode_from_gl) {
                Some(m) => f.fog_mode = m,
                None => self.record_error(GlError::InvalidEnum),
            },
            GL_FOG_DENSITY => {
                if v[0] < 0.0 || v[0].is_nan() {
                    return self.record_error(GlError::InvalidValue);
                }
                f.fog_density = v[0];
            }
            GL_FOG_START => f.fog_start = v[0],
            GL_FOG_END => f.fog_end = v[0],
            GL_FOG_INDEX => f.fog_index = v[0],
            GL_FOG_COLOR => f.fog_color = v.map(|c| if c.is_nan() { 0.0 } else { c.clamp(0.0, 1.0) }),
            GL_FOG_COORD_SRC => match enum_value().and_then(FogCoordSource::from_gl) {
                Some(s) => f.fog_coord_src = s,
                None => self.record_error(GlError::InvalidEnum),
            },
            _ => self.record_error(GlError::InvalidEnum),
        }
    }

    /// glFogCoord (GL 1.4): the current fog coordinate, which the next vertices take.
    #[inline]
    pub fn fog_coord(&mut self, c: f32) {
        if !self.capture(|| Command::FogCoord(c)) {
            self.current_fog_coord = c;
        }
    }

    /// glSecondaryColor3 (GL 1.4): the current secondary colour, which the next vertices take
    /// (and the colour sum adds, with GL_COLOR_SUM on and lighting off).
    #[inline]
    pub fn secondary_color(&mut self, r: f32, g: f32, b: f32) {
        if !self.capture(|| Command::SecondaryColor([r, g, b])) {
            self.current_secondary = [r, g, b];
        }
    }

    /// glHint. GL_FOG_HINT is honoured as Mesa's llvmpipe honours it: fog is computed per
    /// fragment from the interpolated fog coordinate whatever the hint (which GL allows); the
    /// other hints change nothing here either.
    pub fn hint(&mut self, target: HintTarget, mode: HintMode) {
        if self.state_command(|| Command::Hint(target, mode)) {
            self.frag.hints[target.index()] = mode;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad(gl: &mut Context, rgba: [f32; 4], z: f32) {
        gl.begin(Primitive::Quads);
        gl.color(rgba[0], rgba[1], rgba[2], rgba[3]);
        for (x, y) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            gl.vertex(x, y, z, 1.0);
        }
        gl.end();
    }

    fn rgba(gl: &mut Context, x: i32, y: i32) -> [u8; 4] {
        let p = gl.read_pixels(x, y, 1, 1, PixelFormat::Rgba, DataType::UnsignedByte);
        [p[0], p[1], p[2], p[3]]
    }

    #[test]
    fn blending_reads_the_stored_destination() {
        let mut gl = Context::with_visual(4, 4, Visual { alpha: true, ..Visual::default() });
        quad(&mut gl, [0.2, 0.4, 0.6, 1.0], 0.0);
        gl.enable(Capability::Blend);
        gl.blend_func(BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha);
        quad(&mut gl, [1.0, 0.0, 0.0, 0.5], 0.0);
        // Destination 51, 102, 153, 255; source 255, 0, 0, 128 (0.5·255 = 127.5 → 128).
        let expect: [u8; 4] = std::array::from_fn(|ch| {
            let (s, d) = ([255u8, 0, 0, 128][ch], [51u8, 102, 153, 255][ch]);
            illum_raster::fragment::mul8(s, 128).saturating_add(illum_raster::fragment::mul8(d, 127))
        });
        assert_eq!(rgba(&mut gl, 1, 1), expect);
        assert_eq!(gl.get_error(), None);
    }

    #[test]
    fn the_scissor_limits_drawing_and_clearing_and_a_negative_size_is_an_error() {
        let mut gl = Context::new(8, 8);
        gl.scissor(2, 2, 3, -1);
        assert_eq!(gl.get_error(), Some(GlError::InvalidValue));
        assert_eq!(gl.get(GL_SCISSOR_BOX).expect("valid").to_i32(), [0, 0, 8, 8], "unchanged");
        gl.scissor(2, 2, 3, 4);
        gl.enable(Capability::ScissorTest);
        gl.clear_color(1.0, 1.0, 1.0, 1.0);
        gl.clear(ClearBuffers { color: true, ..ClearBuffers::default() });
        quad(&mut gl, [1.0, 0.0, 0.0, 1.0], 0.0);
        assert_eq!(rgba(&mut gl, 2, 2), [255, 0, 0, 255]);
        assert_eq!(rgba(&mut gl, 4, 5), [255, 0, 0, 255]);
        assert_eq!(rgba(&mut gl, 5, 2), [0, 0, 0, 255], "outside: neither cleared nor drawn");
        assert_eq!(rgba(&mut gl, 2, 6), [0, 0, 0, 255]);
    }

    #[test]
    fn stencil_counts_and_masks_what_is_drawn() {
        let mut gl = Context::with_visual(4, 4, Visual { stencil: true, ..Visual::default() });
        assert_eq!(gl.get(GL_STENCIL_BITS).expect("valid").to_i32(), [8]);
        gl.clear_stencil(0x1ff); // only the low 8 bits are kept
        gl.clear(ClearBuffers { stencil: true, ..ClearBuffers::default() });
        let s = gl.read_pixels(0, 0, 1, 1, PixelFormat::StencilIndex, DataType::UnsignedByte);
        assert_eq!(s[0], 0xff, "(a row padded to the pack alignment)");
        gl.clear_stencil(0);
        gl.clear(ClearBuffers { stencil: true, ..ClearBuffers::default() });
        gl.enable(Capability::StencilTest);
        gl.stencil_func(DepthFunc::Always, 0, 0xff);
        gl.stencil_op(StencilOp::Keep, StencilOp::Keep, StencilOp::Incr);
        quad(&mut gl, [1.0, 1.0, 1.0, 1.0], 0.0);
        quad(&mut gl, [1.0, 1.0, 1.0, 1.0], 0.0);
        let s = gl.read_pixels(1, 1, 1, 1, PixelFormat::StencilIndex, DataType::UnsignedByte);
        assert_eq!(s[0], 2);
        // Draw only where the stencil is 2: a green quad passes, then nothing where it is not 3.
        gl.stencil_func(DepthFunc::Equal, 2, 0xff);
        gl.stencil_op(StencilOp::Keep, StencilOp::Keep, StencilOp::Keep);
        gl.depth_func(DepthFunc::Always);
        quad(&mut gl, [0.0, 1.0, 0.0, 1.0], 0.0);
        assert_eq!(rgba(&mut gl, 1, 1), [0, 255, 0, 255]);
        gl.stencil_func(DepthFunc::Equal, 3, 0xff);
        quad(&mut gl, [1.0, 0.0, 0.0, 1.0], 0.0);
        assert_eq!(rgba(&mut gl, 1, 1), [0, 255, 0, 255]);
        assert_eq!(gl.get(GL_STENCIL_REF).expect("valid").to_i32(), [3]);
        gl.stencil_func(DepthFunc::Equal, 1000, 0xff);
        assert_eq!(gl.get(GL_STENCIL_REF).expect("valid").to_i32(), [255], "clamped to the buffer");
    }

    #[test]
    fn without_a_stencil_buffer_the_test_passes_and_nothing_is_stored() {
        let mut gl = Context::new(4, 4);
        assert_eq!(gl.get(GL_STENCIL_BITS).expect("valid").to_i32(), [0]);
        gl.enable(Capability::StencilTest);
        gl.stencil_func(DepthFunc::Never, 0, 0xff);
        quad(&mut gl, [0.0, 0.0, 1.0, 1.0], 0.0);
        assert_eq!(rgba(&mut gl, 1, 1), [0, 0, 255, 255]);
        assert_eq!(gl.get(GL_STENCIL_REF).expect("valid").to_i32(), [0]);
    }

    #[test]
    fn the_alpha_test_compares_in_eight_bits() {
        let mut gl = Context::new(4, 4);
        gl.enable(Capability::AlphaTest);
        // 0.5 → 128 in 8 bits; the reference 0.501 → 128 too, so GL_GEQUAL passes.
        gl.alpha_func(DepthFunc::GreaterEqual, 0.501);
        quad(&mut gl, [1.0, 0.0, 0.0, 0.5], 0.0);
        assert_eq!(rgba(&mut gl, 1, 1), [255, 0, 0, 255]);
        gl.alpha_func(DepthFunc::Greater, 0.501);
        quad(&mut gl, [0.0, 1.0, 0.0, 0.5], 0.0);
        assert_eq!(rgba(&mut gl, 1, 1), [255, 0, 0, 255], "128 > 128 fails");
        gl.alpha_func(DepthFunc::Less, 7.0);
        assert_eq!(gl.get(GL_ALPHA_TEST_REF).expect("valid").values, [1.0], "clamped");
    }

    #[test]
    fn colour_masks_and_logic_ops_act_per_channel() {
        let mut gl = Context::new(4, 4);
        quad(&mut gl, [0.0, 1.0, 0.0, 1.0], 0.0);
        gl.color_mask(true, false, true, true);
        gl.clear_color(1.0, 0.0, 1.0, 1.0);
        gl.clear(ClearBuffers { color: true, ..ClearBuffers::default() });
        assert_eq!(rgba(&mut gl, 0, 0), [255, 255, 255, 255], "green kept");
        gl.color_mask(true, true, true, true);
        gl.enable(Capability::ColorLogicOp);
        gl.logic_op(LogicOp::Xor);
        quad(&mut gl, [1.0, 1.0, 0.0, 1.0], 0.0);
        assert_eq!(rgba(&mut gl, 0, 0), [0, 0, 255, 255]);
        gl.enable(Capability::Blend);
        gl.blend_func(BlendFactor::One, BlendFactor::One);
        quad(&mut gl, [0.0, 0.0, 1.0, 1.0], 0.0);
        assert_eq!(rgba(&mut gl, 0, 0), [0, 0, 0, 255], "the logic op, not blending");
    }

    #[test]
    fn fog_blends_towards_the_fog_colour_by_eye_distance() {
        let mut gl = Context::new(4, 4);
        gl.enable(Capability::Fog);
        gl.fog(GL_FOG_MODE, FogParam::Int(&[GL_LINEAR as i32]));
        gl.fog(GL_FOG_START, FogParam::Float(&[0.0]));
        gl.fog(GL_FOG_END, FogParam::Float(&[2.0]));
        gl.fog(GL_FOG_COLOR, FogParam::Float(&[0.0, 0.0, 1.0, 1.0]));
        // Eye z = −0.5 everywhere (an orthographic view): f = (2 − 0.5)/2 = 0.75.
        quad(&mut gl, [1.0, 0.0, 0.0, 1.0], -0.5);
        assert_eq!(rgba(&mut gl, 1, 1), [191, 0, 64, 255]);
        // From glFogCoord instead: c = 1.5, f = 0.25.
        gl.fog(GL_FOG_COORD_SRC, FogParam::Int(&[GL_FOG_COORD as i32]));
        gl.fog_coord(1.5);
        quad(&mut gl, [1.0, 0.0, 0.0, 1.0], -0.5);
        assert_eq!(rgba(&mut gl, 1, 1), [64, 0, 191, 255]);
        gl.fog(GL_FOG_DENSITY, FogParam::Float(&[-1.0]));
        assert_eq!(gl.get_error(), Some(GlError::InvalidValue));
        gl.fog(GL_FOG_COLOR, FogParam::Float(&[0.5]));
        assert_eq!(gl.get_error(), Some(GlError::InvalidEnum), "glFogf with a vector parameter");
        gl.fog(GL_FOG_MODE, FogParam::Int(&[GL_FOG_COORD as i32]));
        assert_eq!(gl.get_error(), Some(GlError::InvalidEnum));
        assert_eq!(gl.get(GL_FOG_MODE).expect("valid").values, [f64::from(GL_LINEAR)]);
    }

    #[test]
    fn hints_are_kept_and_checked() {
        let mut gl = Context::new(4, 4);
        assert_eq!(gl.get(GL_FOG_HINT).expect("valid").values, [f64::from(GL_DONT_CARE)]);
        gl.hint(HintTarget::Fog, HintMode::Nicest);
        assert_eq!(gl.get(GL_FOG_HINT).expect("valid").values, [f64::from(GL_NICEST)]);
        gl.push_attrib(GL_HINT_BIT);
        gl.hint(HintTarget::Fog, HintMode::Fastest);
        gl.pop_attrib();
        assert_eq!(gl.get(GL_FOG_HINT).expect("valid").values, [f64::from(GL_NICEST)]);
    }
}
