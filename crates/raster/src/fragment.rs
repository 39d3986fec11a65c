//! The per-fragment operations of GL 1.5 §4.1 on an 8-bit RGBA framebuffer, in the
//! specification's order: pixel ownership, scissor, alpha test, stencil test, depth test,
//! blending, dithering, logic op, colour mask.
//!
//! The arithmetic is llvmpipe's (Mesa 22.3), measured pixel by pixel on every blend factor and
//! equation (crates/gl/tests/programs/b*.c and docs/conformance.md): the fragment's colour is
//! converted to 8 bits first ([`to_unorm8`]: c·255 in single precision, rounded to nearest,
//! ties to even), products of two 8-bit values are [`mul8`] (Blinn's a·b/255, which llvmpipe
//! uses), sums and differences saturate at 0 and 255, and the alpha test compares in 8 bits. At
//! 8 bits per channel llvmpipe does not dither, and neither does this module (GL leaves the
//! dither algorithm to the implementation, §4.1.9).
//!
//! [`process`] is the readable reference: one fragment, each operation as the specification
//! words it. The forward path of [`crate::pipeline`] runs the same operations on runs of pixels
//! and is tested against it bit for bit.

use crate::framebuffer::Rgba8Framebuffer;
use crate::pipeline::DepthFunc;

/// A colour component in [0, 1] as an 8-bit UNORM buffer stores it: c·255 in single precision,
/// rounded to the nearest integer with ties to even (llvmpipe's conversion; GL 2.1 §2.14.9 says
/// only "nearest"). Values outside [0, 1] are clamped first, and NaN gives 0.
#[inline]
#[must_use]
pub fn to_unorm8(c: f32) -> u8 {
    // Adding 2^23 rounds a value in [0, 2^23) to an integer, ties to even (without a call to
    // rintf on CPUs lacking SSE4.1's roundss), and the sum has ulp 1, so its low mantissa bits
    // are that integer: reading them, rather than converting a float to u8, vectorises. `max`
    // and `min` take the number over a NaN, so NaN becomes 0 whatever its payload.
    const SHIFT: f32 = 8_388_608.0;
    #[allow(clippy::manual_clamp)] // clamp keeps NaN, which this must not
    let c = c.max(0.0).min(1.0);
    ((c * 255.0 + SHIFT).to_bits() & 0xff) as u8
}

/// a·b/255 as llvmpipe computes it for 8-bit UNORM blending: t = a·b, t + (t >> 8), then
/// (t + 128) >> 8 (J. Blinn's rounding). It equals the correctly rounded quotient except for 24
/// of the 65,536 pairs, where the quotient is just above a half and this rounds down.
#[inline]
#[must_use]
pub fn mul8(a: u8, b: u8) -> u8 {
    let t = u32::from(a) * u32::from(b);
    let t = t + (t >> 8);
    ((t + 128) >> 8) as u8
}

/// A stencil operation (glStencilOp).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StencilOp {
    /// GL_KEEP.
    Keep,
    /// GL_ZERO.
    Zero,
    /// GL_REPLACE: the reference value.
    Replace,
    /// GL_INCR: plus one, clamped at the largest value.
    Incr,
    /// GL_DECR: minus one, clamped at 0.
    Decr,
    /// GL_INVERT: bitwise.
    Invert,
    /// GL_INCR_WRAP (GL 1.4): plus one, wrapping to 0.
    IncrWrap,
    /// GL_DECR_WRAP (GL 1.4): minus one, wrapping to the largest value.
    DecrWrap,
}

impl StencilOp {
    /// The new stencil value from the stored `s` and the (clamped) reference.
    #[inline]
    #[must_use]
    pub fn apply(self, s: u8, reference: u8) -> u8 {
        match self {
            StencilOp::Keep => s,
            StencilOp::Zero => 0,
            StencilOp::Replace => reference,
            StencilOp::Incr => s.saturating_add(1),
            StencilOp::Decr => s.saturating_sub(1),
            StencilOp::Invert => !s,
            StencilOp::IncrWrap => s.wrapping_add(1),
            StencilOp::DecrWrap => s.wrapping_sub(1),
        }
    }
}

/// The stencil test and its operations (glStencilFunc, glStencilOp, glStencilMask; GL 1.5 has
/// one state for both faces).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Stencil {
    /// The comparison of `reference & value_mask` with `stored & value_mask`.
    pub func: DepthFunc,
    /// The reference value, clamped to the buffer's range [0, 255].
    pub reference: u8,
    /// glStencilFunc's mask.
    pub value_mask: u8,
    /// When the stencil test fails.
    pub fail: StencilOp,
    /// When the stencil test passes and the depth test fails.
    pub depth_fail: StencilOp,
    /// When both pass (or the stencil test passes and there is no depth test).
    pub depth_pass: StencilOp,
    /// glStencilMask: the bits the operations may change.
    pub write_mask: u8,
}

impl Stencil {
    /// Whether the stencil test passes for stored value `s`.
    #[inline]
    #[must_use]
    pub fn passes(&self, s: u8) -> bool {
        self.func.compare(self.reference & self.value_mask, s & self.value_mask)
    }

    /// The stored value after operation `op` on `s`, through the write mask.
    #[inline]
    #[must_use]
    pub fn update(&self, op: StencilOp, s: u8) -> u8 {
        (s & !self.write_mask) | (op.apply(s, self.reference) & self.write_mask)
    }
}

/// A blend factor (glBlendFunc, glBlendFuncSeparate; the constant-colour factors of GL 1.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BlendFactor {
    /// GL_ZERO.
    Zero,
    /// GL_ONE.
    One,
    /// GL_SRC_COLOR.
    SrcColor,
    /// GL_ONE_MINUS_SRC_COLOR.
    OneMinusSrcColor,
    /// GL_DST_COLOR.
    DstColor,
    /// GL_ONE_MINUS_DST_COLOR.
    OneMinusDstColor,
    /// GL_SRC_ALPHA.
    SrcAlpha,
    /// GL_ONE_MINUS_SRC_ALPHA.
    OneMinusSrcAlpha,
    /// GL_DST_ALPHA.
    DstAlpha,
    /// GL_ONE_MINUS_DST_ALPHA.
    OneMinusDstAlpha,
    /// GL_CONSTANT_COLOR.
    ConstantColor,
    /// GL_ONE_MINUS_CONSTANT_COLOR.
    OneMinusConstantColor,
    /// GL_CONSTANT_ALPHA.
    ConstantAlpha,
    /// GL_ONE_MINUS_CONSTANT_ALPHA.
    OneMinusConstantAlpha,
    /// GL_SRC_ALPHA_SATURATE: min(A_s, 1 − A_d) for red, green and blue, 1 for alpha.
    SrcAlphaSaturate,
}

impl BlendFactor {
    /// The factor for channel `ch` (0-2 colour, 3 alpha) from the source `s`, the destination
    /// `d` (alpha 255 where the framebuffer has none) and the constant colour `c`.
    #[inline]
    #[must_use]
    pub fn value(self, ch: usize, s: [u8; 4], d: [u8; 4], c: [u8; 4]) -> u8 {
        match self {
            BlendFactor::Zero => 0,
            BlendFactor::One => 255,
            BlendFactor::SrcColor => s[ch],
            BlendFactor::OneMinusSrcColor => 255 - s[ch],
            BlendFactor::DstColor => d[ch],
            BlendFactor::OneMinusDstColor => 255 - d[ch],
            BlendFactor::SrcAlpha => s[3],
            BlendFactor::OneMinusSrcAlpha => 255 - s[3],
            BlendFactor::DstAlpha => d[3],
            BlendFactor::OneMinusDstAlpha => 255 - d[3],
            BlendFactor::ConstantColor => c[ch],
            BlendFactor::OneMinusConstantColor => 255 - c[ch],
            BlendFactor::ConstantAlpha => c[3],
            BlendFactor::OneMinusConstantAlpha => 255 - c[3],
            BlendFactor::SrcAlphaSaturate => {
                if ch == 3 {
                    255
                } else {
                    s[3].min(255 - d[3])
                }
            }
        }
    }
}

/// A blend equation (glBlendEquation, GL 1.4's imaging subset in core).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BlendEquation {
    /// GL_FUNC_ADD: s·S + d·D.
    Add,
    /// GL_FUNC_SUBTRACT: s·S − d·D.
    Subtract,
    /// GL_FUNC_REVERSE_SUBTRACT: d·D − s·S.
    ReverseSubtract,
    /// GL_MIN: min(s, d), factors unused.
    Min,
    /// GL_MAX: max(s, d), factors unused.
    Max,
}

impl BlendEquation {
    /// One channel: source `s` with factor `fs`, destination `d` with factor `fd`.
    #[inline]
    #[must_use]
    pub fn apply(self, s: u8, fs: u8, d: u8, fd: u8) -> u8 {
        match self {
            BlendEquation::Add => mul8(s, fs).saturating_add(mul8(d, fd)),
            BlendEquation::Subtract => mul8(s, fs).saturating_sub(mul8(d, fd)),
            BlendEquation::ReverseSubtract => mul8(d, fd).saturating_sub(mul8(s, fs)),
            BlendEquation::Min => s.min(d),
            BlendEquation::Max => s.max(d),
        }
    }
}

/// Blending (GL 1.5 §4.1.8), with separate colour and alpha functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Blend {
    /// Source factor for red, green, blue.
    pub src_rgb: BlendFactor,
    /// Destination factor for red, green, blue.
    pub dst_rgb: BlendFactor,
    /// Source factor for alpha.
    pub src_alpha: BlendFactor,
    /// Destination factor for alpha.
    pub dst_alpha: BlendFactor,
    /// Equation for red, green, blue.
    pub eq_rgb: BlendEquation,
    /// Equation for alpha.
    pub eq_alpha: BlendEquation,
    /// glBlendColor in 8 bits.
    pub color: [u8; 4],
}

impl Blend {
    /// The blended colour of source `s` over destination `d` (alpha 255 without an alpha
    /// buffer).
    #[inline]
    #[must_use]
    pub fn apply(&self, s: [u8; 4], d: [u8; 4]) -> [u8; 4] {
        std::array::from_fn(|ch| {
            let (fs, fd, eq) = if ch < 3 {
                (self.src_rgb, self.dst_rgb, self.eq_rgb)
            } else {
                (self.src_alpha, self.dst_alpha, self.eq_alpha)
            };
            eq.apply(s[ch], fs.value(ch, s, d, self.color), d[ch], fd.value(ch, s, d, self.color))
        })
    }
}

/// A logic operation (glLogicOp) on the source `s` and destination `d` bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LogicOp {
    /// GL_CLEAR: 0.
    Clear,
    /// GL_AND: s ∧ d.
    And,
    /// GL_AND_REVERSE: s ∧ ¬d.
    AndReverse,
    /// GL_COPY: s.
    Copy,
    /// GL_AND_INVERTED: ¬s ∧ d.
    AndInverted,
    /// GL_NOOP: d.
    Noop,
    /// GL_XOR: s xor d.
    Xor,
    /// GL_OR: s ∨ d.
    Or,
    /// GL_NOR: ¬(s ∨ d).
    Nor,
    /// GL_EQUIV: ¬(s xor d).
    Equiv,
    /// GL_INVERT: ¬d.
    Invert,
    /// GL_OR_REVERSE: s ∨ ¬d.
    OrReverse,
    /// GL_COPY_INVERTED: ¬s.
    CopyInverted,
    /// GL_OR_INVERTED: ¬s ∨ d.
    OrInverted,
    /// GL_NAND: ¬(s ∧ d).
    Nand,
    /// GL_SET: all ones.
    Set,
}

impl LogicOp {
    /// The operation on one 8-bit value (GL 1.5 Table 4.2).
    #[inline]
    #[must_use]
    pub fn apply(self, s: u8, d: u8) -> u8 {
        match self {
            LogicOp::Clear => 0,
            LogicOp::And => s & d,
            LogicOp::AndReverse => s & !d,
            LogicOp::Copy => s,
            LogicOp::AndInverted => !s & d,
            LogicOp::Noop => d,
            LogicOp::Xor => s ^ d,
            LogicOp::Or => s | d,
            LogicOp::Nor => !(s | d),
            LogicOp::Equiv => !(s ^ d),
            LogicOp::Invert => !d,
            LogicOp::OrReverse => s | !d,
            LogicOp::CopyInverted => !s,
            LogicOp::OrInverted => !s | d,
            LogicOp::Nand => !(s & d),
            LogicOp::Set => 0xff,
        }
    }
}

/// The per-fragment state after the depth test's (which [`crate::pipeline::DrawState`] holds):
/// what a fragment meets between the scissor and the colour buffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FragmentOps {
    /// The alpha test (glAlphaFunc) with its reference value in 8 bits, or `None` when off.
    pub alpha_test: Option<(DepthFunc, u8)>,
    /// The stencil test, or `None` when off (or when the framebuffer has no stencil buffer:
    /// GL 1.5 §4.1.5 says the test then always passes and nothing is written).
    pub stencil: Option<Stencil>,
    /// Blending, or `None` when off.
    pub blend: Option<Blend>,
    /// The logic op, or `None` when off; when on, blending is not applied (§4.1.10).
    pub logic_op: Option<LogicOp>,
    /// glColorMask: red, green, blue, alpha.
    pub color_mask: [bool; 4],
}

impl Default for FragmentOps {
    fn default() -> FragmentOps {
        FragmentOps { alpha_test: None, stencil: None, blend: None, logic_op: None, color_mask: [true; 4] }
    }
}

impl FragmentOps {
    /// Whether these operations leave every fragment's colour as the shader gave it, so that
    /// the deferred path (shade the last visible fragment only) draws the same pixels: nothing
    /// is tested or combined with the framebuffer, and every channel that is stored is written.
    /// `alpha_buffer`: the framebuffer keeps alpha (then alpha must be computed and written,
    /// which the deferred path does not do).
    #[must_use]
    pub fn is_plain(&self, alpha_buffer: bool) -> bool {
        let mask = self.color_mask == [true; 4] || (!alpha_buffer && self.color_mask[..3] == [true; 3]);
        self.alpha_test.is_none()
            && self.stencil.is_none()
            && self.blend.is_none()
            && self.logic_op.is_none()
            && mask
            && !alpha_buffer
    }

    /// The colour written for source `s` over the stored `d`: blending or the logic op, then
    /// the colour mask. `d` and the result carry alpha 255 when `alpha_buffer` is false.
    #[inline]
    #[must_use]
    pub fn combine(&self, s: [u8; 4], d: [u8; 4], alpha_buffer: bool) -> [u8; 4] {
        let c = if let Some(op) = self.logic_op {
            std::array::from_fn(|ch| op.apply(s[ch], d[ch]))
        } else if let Some(b) = &self.blend {
            b.apply(s, d)
        } else {
            s
        };
        let mut out: [u8; 4] = std::array::from_fn(|ch| if self.color_mask[ch] { c[ch] } else { d[ch] });
        if !alpha_buffer {
            out[3] = 255;
        }
        out
    }
}

/// A fog equation (glFog's GL_FOG_MODE).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FogMode {
    /// GL_LINEAR.
    Linear,
    /// GL_EXP.
    Exp,
    /// GL_EXP2.
    Exp2,
}

/// Fog (GL 1.5 §3.10): the fragment's colour blended towards the fog colour by a factor f of
/// the fog coordinate c, f = (e − c)/(e − s) (GL_LINEAR), exp(−d·c) (GL_EXP) or
/// exp(−(d·c)²) (GL_EXP2), clamped to [0, 1]: C = f·C_r + (1 − f)·C_f. Alpha is left alone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fog {
    /// The equation.
    pub mode: FogMode,
    /// GL_FOG_DENSITY, d.
    pub density: f32,
    /// GL_FOG_START, s.
    pub start: f32,
    /// GL_FOG_END, e.
    pub end: f32,
    /// GL_FOG_COLOR's red, green and blue, C_f (clamped to [0, 1]).
    pub color: [f32; 3],
}

impl Fog {
    /// The fog factor f at fog coordinate `c`, in Mesa's formulation of the same equations
    /// (its fixed-function fragment program): linear as one multiply-add
    /// c·(−1/(e − s)) + e/(e − s) (with the scale 1 and bias −e when e = s, where the
    /// quotient has no value), the exponentials as powers of 2 (exp(−x) = 2^(−x/ln 2)).
    #[must_use]
    pub fn factor(&self, c: f32) -> f32 {
        let f = match self.mode {
            FogMode::Linear => {
                let scale = if self.end == self.start { 1.0 } else { -1.0 / (self.end - self.start) };
                let bias = self.end * -scale;
                c * scale + bias
            }
            FogMode::Exp => (-(c * (self.density * std::f32::consts::LOG2_E))).exp2(),
            FogMode::Exp2 => {
                // 1/√(ln 2): exp(−(d·c)²) = 2^(−(d·c/√(ln 2))²).
                const INV_SQRT_LN2: f32 = 1.201_122_4;
                let t = c * (self.density * INV_SQRT_LN2);
                (-(t * t)).exp2()
            }
        };
        // A NaN coordinate (GL leaves it undefined) gives the fog colour.
        if f.is_nan() { 0.0 } else { f.clamp(0.0, 1.0) }
    }

    /// The fogged colour of `rgb` at fog coordinate `c`: C_f + f·(C_r − C_f).
    #[must_use]
    pub fn apply(&self, rgb: [f32; 3], c: f32) -> [f32; 3] {
        let f = self.factor(c);
        std::array::from_fn(|ch| self.color[ch] + f * (rgb[ch] - self.color[ch]))
    }
}

/// What [`process`] did with a fragment (for tests and counters).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Outside the framebuffer or the scissor rectangle.
    Owned,
    /// Failed the alpha test.
    Alpha,
    /// Failed the stencil test.
    Stencil,
    /// Failed the depth test.
    Depth,
    /// Reached the colour buffer.
    Written,
}

/// The fixed-function state [`process`] reads: the depth test's part and the rest.
#[derive(Clone, Copy, Debug)]
pub struct FragmentState<'a> {
    /// Inclusive pixel bounds (x0, y0, x1, y1) that own fragments: the framebuffer within the
    /// viewport's clip and the scissor rectangle.
    pub bounds: (i32, i32, i32, i32),
    /// The depth test, or `None` when disabled.
    pub depth_test: Option<DepthFunc>,
    /// glDepthMask.
    pub depth_write: bool,
    /// The other operations.
    pub ops: &'a FragmentOps,
}

/// The reference: fragment (x, y) with window depth `z` (in [0, 1]) and colour `color` (RGBA in
/// [0, 1]) through the per-fragment operations into `fb`, each as GL 1.5 §4.1 orders it.
pub fn process(fb: &mut Rgba8Framebuffer, st: &FragmentState<'_>, x: i32, y: i32, z: f32, color: [f32; 4]) -> Outcome {
    // §4.1.1-4.1.2: pixel ownership (the whole window) and the scissor test.
    let (x0, y0, x1, y1) = st.bounds;
    if x < x0 || x > x1 || y < y0 || y > y1 || x >= fb.width as i32 || y >= fb.height as i32 || x < 0 || y < 0 {
        return Outcome::Owned;
    }
    let idx = y as usize * fb.width as usize + x as usize;
    let src = color.map(to_unorm8);
    // §4.1.4: the alpha test, in the colour buffer's precision as llvmpipe does it.
    if let Some((func, reference)) = st.ops.alpha_test
        && !func.compare(src[3], reference)
    {
        return Outcome::Alpha;
    }
    // §4.1.5: the stencil test; only where there is a stencil buffer.
    let stencil = st.ops.stencil.filter(|_| !fb.stencil.is_empty());
    if let Some(s) = &stencil {
        let stored = fb.stencil[idx];
        if !s.passes(stored) {
            fb.stencil[idx] = s.update(s.fail, stored);
            return Outcome::Stencil;
        }
    }
    // §4.1.6: the depth test; disabled, it passes and writes nothing.
    if let Some(func) = st.depth_test {
        if !func.passes(z, fb.depth[idx]) {
            if let Some(s) = &stencil {
                fb.stencil[idx] = s.update(s.depth_fail, fb.stencil[idx]);
            }
            return Outcome::Depth;
        }
        if st.depth_write {
            fb.depth[idx] = z;
        }
    }
    if let Some(s) = &stencil {
        fb.stencil[idx] = s.update(s.depth_pass, fb.stencil[idx]);
    }
    // §4.1.8-4.1.10 and §4.2.2: blending (or the logic op), dithering (none at 8 bits), the
    // colour mask.
    fb.color[idx] = st.ops.combine(src, fb.color[idx], fb.alpha);
    Outcome::Written
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversion_rounds_to_nearest_with_ties_to_even() {
        // 0.3·255 = 76.5 in single precision: llvmpipe stores 76.
        assert_eq!(to_unorm8(0.3), 76);
        assert_eq!(to_unorm8(1.5 / 255.0), 2);
        assert_eq!(to_unorm8(2.5 / 255.0), 2);
        for i in 0..=255u8 {
            assert_eq!(to_unorm8(f32::from(i) / 255.0), i);
        }
        assert_eq!(to_unorm8(-1.0), 0);
        assert_eq!(to_unorm8(7.0), 255);
        assert_eq!(to_unorm8(f32::NAN), 0);
        assert_eq!(to_unorm8(f32::from_bits(0x7fc0_00ff)), 0, "a NaN's payload is not read");
        assert_eq!(to_unorm8(-f32::NAN), 0);
        assert_eq!((to_unorm8(f32::INFINITY), to_unorm8(f32::NEG_INFINITY), to_unorm8(-0.0)), (255, 0, 0));
        // Every float between two codes rounds as c·255 rounded to nearest, ties to even.
        for k in 0..=255 * 64 {
            let c = k as f32 / (255.0 * 64.0);
            assert_eq!(f32::from(to_unorm8(c)), (c * 255.0).round_ties_even(), "{c}");
        }
    }

    #[test]
    fn mul8_is_blinns_rounding_of_a_b_over_255() {
        let mut off = Vec::new();
        for a in 0..=255u8 {
            for b in 0..=255u8 {
                let exact = f64::from(a) * f64::from(b) / 255.0;
                let m = mul8(a, b);
                assert!((f64::from(m) - exact).abs() < 0.503, "{a}·{b}");
                if f64::from(m) != (exact + 0.5).floor() {
                    off.push((a, b));
                }
            }
        }
        assert_eq!(mul8(255, 255), 255);
        assert_eq!(mul8(0, 255), 0);
        // The pairs where it rounds a quotient just above ½ down (152·229/255 = 136.502 → 136).
        assert_eq!(off.len(), 24);
        assert!(off.contains(&(152, 229)) && off.contains(&(229, 152)));
    }

    #[test]
    fn stencil_operations_clamp_wrap_and_respect_the_write_mask() {
        assert_eq!(StencilOp::Incr.apply(255, 0), 255);
        assert_eq!(StencilOp::IncrWrap.apply(255, 0), 0);
        assert_eq!(StencilOp::Decr.apply(0, 0), 0);
        assert_eq!(StencilOp::DecrWrap.apply(0, 0), 255);
        assert_eq!(StencilOp::Invert.apply(0b1010_0000, 0), 0b0101_1111);
        assert_eq!(StencilOp::Replace.apply(9, 3), 3);
        let s = Stencil {
            func: DepthFunc::Less,
            reference: 0x0f,
            value_mask: 0x0c,
            fail: StencilOp::Keep,
            depth_fail: StencilOp::Keep,
            depth_pass: StencilOp::Replace,
            write_mask: 0xf0,
        };
        // (ref & mask) < (s & mask), the mask 0x0c: 0x0c < 0x0c fails whatever the other bits.
        assert!(!s.passes(0x0f) && !s.passes(0xff));
        assert!(Stencil { func: DepthFunc::Greater, ..s }.passes(0xf8), "0x0c > 0x08");
        assert_eq!(s.update(StencilOp::Replace, 0xa5), 0x05, "only the high nibble is written");
        assert_eq!(s.update(StencilOp::Invert, 0xa5), 0x55);
    }

    #[test]
    fn blending_follows_the_specifications_equations_in_8_bits() {
        let b = Blend {
            src_rgb: BlendFactor::SrcAlpha,
            dst_rgb: BlendFactor::OneMinusSrcAlpha,
            src_alpha: BlendFactor::One,
            dst_alpha: BlendFactor::Zero,
            eq_rgb: BlendEquation::Add,
            eq_alpha: BlendEquation::Add,
            color: [0; 4],
        };
        // 200·128/255 + 100·127/255 = 100.39 + 49.80: 100 + 50.
        assert_eq!(b.apply([200, 0, 255, 128], [100, 255, 0, 7]), [150, 127, 128, 128]);
        let sat = BlendFactor::SrcAlphaSaturate;
        assert_eq!(sat.value(0, [0, 0, 0, 200], [0, 0, 0, 100], [0; 4]), 155);
        assert_eq!(sat.value(3, [0, 0, 0, 200], [0, 0, 0, 100], [0; 4]), 255);
        assert_eq!(BlendEquation::Subtract.apply(10, 255, 20, 255), 0, "clamped at 0");
        assert_eq!(BlendEquation::ReverseSubtract.apply(10, 255, 20, 255), 10);
        assert_eq!(BlendEquation::Min.apply(10, 0, 20, 0), 10, "factors unused");
        assert_eq!(BlendEquation::Max.apply(10, 0, 20, 0), 20);
        assert_eq!(BlendEquation::Add.apply(200, 255, 200, 255), 255, "saturated");
    }

    #[test]
    fn fog_factors_follow_the_three_equations() {
        let fog = |mode| Fog { mode, density: 0.5, start: 1.0, end: 5.0, color: [0.2, 0.4, 0.6] };
        let close = |a: f32, b: f32| (a - b).abs() < 1e-6;
        assert!(close(fog(FogMode::Linear).factor(2.0), 0.75));
        assert_eq!(fog(FogMode::Linear).factor(0.0), 1.0, "clamped");
        assert_eq!(fog(FogMode::Linear).factor(9.0), 0.0, "clamped");
        assert!(close(fog(FogMode::Exp).factor(2.0), (-1.0f32).exp()));
        assert!(close(fog(FogMode::Exp2).factor(2.0), (-1.0f32).exp()));
        assert!(close(fog(FogMode::Exp2).factor(4.0), (-4.0f32).exp()));
        let same = Fog { start: 3.0, end: 3.0, ..fog(FogMode::Linear) };
        assert_eq!(same.factor(3.5), 0.5, "e = s: Mesa's scale 1, bias −e");
        assert_eq!(fog(FogMode::Exp).factor(f32::INFINITY), 0.0);
        let c = fog(FogMode::Linear).apply([1.0, 1.0, 1.0], 2.0);
        assert!(close(c[0], 0.2 + 0.75 * 0.8) && close(c[2], 0.6 + 0.75 * 0.4));
    }

    #[test]
    fn logic_ops_match_table_4_2() {
        let (s, d) = (0b1100u8, 0b1010u8);
        let expect = [
            (LogicOp::Clear, 0),
            (LogicOp::And, 0b1000),
            (LogicOp::AndReverse, 0b0100),
            (LogicOp::Copy, 0b1100),
            (LogicOp::AndInverted, 0b0010),
            (LogicOp::Noop, 0b1010),
            (LogicOp::Xor, 0b0110),
            (LogicOp::Or, 0b1110),
            (LogicOp::Nor, !0b1110u8),
            (LogicOp::Equiv, !0b0110u8),
            (LogicOp::Invert, !0b1010u8),
            (LogicOp::OrReverse, 0b1100 | !0b1010u8),
            (LogicOp::CopyInverted, !0b1100u8),
            (LogicOp::OrInverted, !0b1100u8 | 0b1010),
            (LogicOp::Nand, !0b1000u8),
            (LogicOp::Set, 0xff),
        ];
        for (op, v) in expect {
            assert_eq!(op.apply(s, d), v, "{op:?}");
        }
    }

    fn fb() -> Rgba8Framebuffer {
        Rgba8Framebuffer::new(4, 4, crate::framebuffer::Buffers { alpha: true, stencil: true })
    }

    #[test]
    fn the_operations_run_in_the_specifications_order() {
        let mut f = fb();
        f.stencil.fill(1);
        let ops = FragmentOps {
            alpha_test: Some((DepthFunc::Greater, 100)),
            stencil: Some(Stencil {
                func: DepthFunc::Equal,
                reference: 1,
                value_mask: 0xff,
                fail: StencilOp::Incr,
                depth_fail: StencilOp::Zero,
                depth_pass: StencilOp::Replace,
                write_mask: 0xff,
            }),
            ..FragmentOps::default()
        };
        let st =
            FragmentState { bounds: (0, 0, 2, 3), depth_test: Some(DepthFunc::Less), depth_write: true, ops: &ops };
        // Outside the scissor: nothing changes.
        assert_eq!(process(&mut f, &st, 3, 0, 0.5, [1.0; 4]), Outcome::Owned);
        // Failing the alpha test: discarded before the stencil test, which changes nothing.
        assert_eq!(process(&mut f, &st, 0, 0, 0.5, [1.0, 1.0, 1.0, 0.2]), Outcome::Alpha);
        assert_eq!(f.stencil[0], 1);
        // Passing: depth written, stencil replaced (by 1), colour stored.
        assert_eq!(process(&mut f, &st, 0, 0, 0.5, [1.0, 0.0, 0.0, 1.0]), Outcome::Written);
        assert_eq!((f.depth[0], f.stencil[0], f.color[0]), (0.5, 1, [255, 0, 0, 255]));
        // Behind: the depth test fails, the depth-fail op zeroes the stencil.
        assert_eq!(process(&mut f, &st, 0, 0, 0.7, [0.0, 1.0, 0.0, 1.0]), Outcome::Depth);
        assert_eq!((f.stencil[0], f.color[0]), (0, [255, 0, 0, 255]));
        // Now the stencil test fails (0 ≠ 1): incremented, nothing drawn.
        assert_eq!(process(&mut f, &st, 0, 0, 0.1, [0.0, 1.0, 0.0, 1.0]), Outcome::Stencil);
        assert_eq!((f.stencil[0], f.depth[0]), (1, 0.5));
    }

    #[test]
    fn without_an_alpha_buffer_alpha_is_stored_as_one_and_read_as_one() {
        let mut f = Rgba8Framebuffer::new(2, 2, crate::framebuffer::Buffers::default());
        let ops = FragmentOps {
            blend: Some(Blend {
                src_rgb: BlendFactor::OneMinusDstAlpha,
                dst_rgb: BlendFactor::DstAlpha,
                src_alpha: BlendFactor::One,
                dst_alpha: BlendFactor::Zero,
                eq_rgb: BlendEquation::Add,
                eq_alpha: BlendEquation::Add,
                color: [0; 4],
            }),
            ..FragmentOps::default()
        };
        f.color[0] = [10, 20, 30, 255];
        let st = FragmentState { bounds: (0, 0, 1, 1), depth_test: None, depth_write: true, ops: &ops };
        process(&mut f, &st, 0, 0, 0.5, [1.0, 1.0, 1.0, 0.25]);
        assert_eq!(f.color[0], [10, 20, 30, 255], "D = 1: the destination is kept");
        let mask = FragmentOps { color_mask: [false, true, true, true], ..FragmentOps::default() };
        let st = FragmentState { ops: &mask, ..st };
        process(&mut f, &st, 0, 0, 0.5, [1.0, 1.0, 1.0, 0.25]);
        assert_eq!(f.color[0], [10, 255, 255, 255]);
    }
}
