//! Texture environments (OpenGL 1.5 §3.8.13, Tables 3.21-3.25): how a unit's texture colour
//! combines with the incoming fragment colour.
//!
//! The five classic functions are GL's Tables 3.22 and 3.23, each written as the
//! GL_COMBINE setting it equals for the texture's base format (as Mesa resolves them,
//! `calculate_derived_texenv`): REPLACE is REPLACE(Cs), MODULATE is MODULATE(Cs, Cp), DECAL
//! is INTERPOLATE(Cs, Cp, As), BLEND is INTERPOLATE(Cc, Cp, Cs), ADD is ADD(Cs, Cp), with the
//! alpha taken from the fragment where a base format has no alpha (or colour). One evaluator
//! then computes Table 3.24 (RGB) and 3.25 (alpha) with the sources and operands of Table 3.21,
//! RGB_SCALE and ALPHA_SCALE and the clamp to [0, 1], in single precision in Mesa's order of
//! operations.

use illum_raster::pipeline::BLOCK;
use illum_texture::BaseFormat;

use crate::consts::*;

/// GL_TEXTURE_ENV_MODE.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum EnvMode {
    /// GL_MODULATE (GL's default).
    #[default]
    Modulate,
    /// GL_DECAL.
    Decal,
    /// GL_BLEND: the environment colour blended by the texture.
    Blend,
    /// GL_REPLACE.
    Replace,
    /// GL_ADD (GL 1.3).
    Add,
    /// GL_COMBINE (GL 1.3): the combiner state decides.
    Combine,
}

impl EnvMode {
    /// The mode of an enumerant.
    #[must_use]
    pub fn from_gl(v: u32) -> Option<EnvMode> {
        Some(match v {
            GL_MODULATE => EnvMode::Modulate,
            GL_DECAL => EnvMode::Decal,
            GL_BLEND => EnvMode::Blend,
            GL_REPLACE => EnvMode::Replace,
            GL_ADD => EnvMode::Add,
            GL_COMBINE => EnvMode::Combine,
            _ => return None,
        })
    }

    /// The enumerant.
    #[must_use]
    pub fn to_gl(self) -> u32 {
        match self {
            EnvMode::Modulate => GL_MODULATE,
            EnvMode::Decal => GL_DECAL,
            EnvMode::Blend => GL_BLEND,
            EnvMode::Replace => GL_REPLACE,
            EnvMode::Add => GL_ADD,
            EnvMode::Combine => GL_COMBINE,
        }
    }
}

/// A combiner function (GL_COMBINE_RGB, GL_COMBINE_ALPHA; Table 3.24).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CombineFn {
    /// Arg0.
    Replace,
    /// Arg0 · Arg1.
    Modulate,
    /// Arg0 + Arg1.
    Add,
    /// Arg0 + Arg1 − ½.
    AddSigned,
    /// Arg0 · Arg2 + Arg1 · (1 − Arg2).
    Interpolate,
    /// Arg0 − Arg1.
    Subtract,
    /// 4 ((r0 − ½)(r1 − ½) + (g0 − ½)(g1 − ½) + (b0 − ½)(b1 − ½)) in R, G and B (RGB only).
    Dot3Rgb,
    /// The same in R, G, B and A (RGB only; the alpha combiner is then unused).
    Dot3Rgba,
}

impl CombineFn {
    /// The function of an enumerant; the DOT3 functions only for RGB.
    #[must_use]
    pub fn from_gl(v: u32, rgb: bool) -> Option<CombineFn> {
        Some(match v {
            GL_REPLACE => CombineFn::Replace,
            GL_MODULATE => CombineFn::Modulate,
            GL_ADD => CombineFn::Add,
            GL_ADD_SIGNED => CombineFn::AddSigned,
            GL_INTERPOLATE => CombineFn::Interpolate,
            GL_SUBTRACT => CombineFn::Subtract,
            GL_DOT3_RGB if rgb => CombineFn::Dot3Rgb,
            GL_DOT3_RGBA if rgb => CombineFn::Dot3Rgba,
            _ => return None,
        })
    }

    /// The enumerant.
    #[must_use]
    pub fn to_gl(self) -> u32 {
        match self {
            CombineFn::Replace => GL_REPLACE,
            CombineFn::Modulate => GL_MODULATE,
            CombineFn::Add => GL_ADD,
            CombineFn::AddSigned => GL_ADD_SIGNED,
            CombineFn::Interpolate => GL_INTERPOLATE,
            CombineFn::Subtract => GL_SUBTRACT,
            CombineFn::Dot3Rgb => GL_DOT3_RGB,
            CombineFn::Dot3Rgba => GL_DOT3_RGBA,
        }
    }
}

/// A combiner argument's source (GL_SOURCEn_RGB / _ALPHA; Table 3.21, with GL 1.4's
/// crossbar GL_TEXTUREn).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// GL_TEXTURE: this unit's texture.
    Texture,
    /// GL_TEXTUREn: unit n's texture (ARB_texture_env_crossbar, GL 1.4).
    TextureUnit(usize),
    /// GL_CONSTANT: GL_TEXTURE_ENV_COLOR.
    Constant,
    /// GL_PRIMARY_COLOR: the fragment's colour before texturing.
    PrimaryColor,
    /// GL_PREVIOUS: the previous unit's result (the primary colour at unit 0).
    Previous,
}

impl Source {
    /// The source of an enumerant, for `units` texture units.
    #[must_use]
    pub fn from_gl(v: u32, units: usize) -> Option<Source> {
        Some(match v {
            GL_TEXTURE => Source::Texture,
            GL_CONSTANT => Source::Constant,
            GL_PRIMARY_COLOR => Source::PrimaryColor,
            GL_PREVIOUS => Source::Previous,
            v if v >= GL_TEXTURE0 && ((v - GL_TEXTURE0) as usize) < units => {
                Source::TextureUnit((v - GL_TEXTURE0) as usize)
            }
            _ => return None,
        })
    }

    /// The enumerant.
    #[must_use]
    pub fn to_gl(self) -> u32 {
        match self {
            Source::Texture => GL_TEXTURE,
            Source::TextureUnit(n) => GL_TEXTURE0 + n as u32,
            Source::Constant => GL_CONSTANT,
            Source::PrimaryColor => GL_PRIMARY_COLOR,
            Source::Previous => GL_PREVIOUS,
        }
    }
}

/// A combiner argument's operand (GL_OPERANDn_RGB / _ALPHA).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Operand {
    /// GL_SRC_COLOR: C (RGB only).
    SrcColor,
    /// GL_ONE_MINUS_SRC_COLOR: 1 − C (RGB only).
    OneMinusSrcColor,
    /// GL_SRC_ALPHA: A.
    SrcAlpha,
    /// GL_ONE_MINUS_SRC_ALPHA: 1 − A.
    OneMinusSrcAlpha,
}

impl Operand {
    /// The operand of an enumerant; the colour operands only for RGB.
    #[must_use]
    pub fn from_gl(v: u32, rgb: bool) -> Option<Operand> {
        Some(match v {
            GL_SRC_COLOR if rgb => Operand::SrcColor,
            GL_ONE_MINUS_SRC_COLOR if rgb => Operand::OneMinusSrcColor,
            GL_SRC_ALPHA => Operand::SrcAlpha,
            GL_ONE_MINUS_SRC_ALPHA => Operand::OneMinusSrcAlpha,
            _ => return None,
        })
    }

    /// The enumerant.
    #[must_use]
    pub fn to_gl(self) -> u32 {
        match self {
            Operand::SrcColor => GL_SRC_COLOR,
            Operand::OneMinusSrcColor => GL_ONE_MINUS_SRC_COLOR,
            Operand::SrcAlpha => GL_SRC_ALPHA,
            Operand::OneMinusSrcAlpha => GL_ONE_MINUS_SRC_ALPHA,
        }
    }
}

/// The GL_COMBINE state (its defaults, GL 1.5 Table 6.20: MODULATE, sources TEXTURE,
/// PREVIOUS, CONSTANT, operands SRC_COLOR, SRC_COLOR, SRC_ALPHA and SRC_ALPHA for alpha,
/// scales 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Combine {
    /// GL_COMBINE_RGB.
    pub rgb: CombineFn,
    /// GL_COMBINE_ALPHA.
    pub alpha: CombineFn,
    /// GL_SOURCE0_RGB … GL_SOURCE2_RGB.
    pub source_rgb: [Source; 3],
    /// GL_SOURCE0_ALPHA … GL_SOURCE2_ALPHA.
    pub source_alpha: [Source; 3],
    /// GL_OPERAND0_RGB … GL_OPERAND2_RGB.
    pub operand_rgb: [Operand; 3],
    /// GL_OPERAND0_ALPHA … GL_OPERAND2_ALPHA.
    pub operand_alpha: [Operand; 3],
    /// GL_RGB_SCALE: 1, 2 or 4.
    pub rgb_scale: f32,
    /// GL_ALPHA_SCALE: 1, 2 or 4.
    pub alpha_scale: f32,
}

impl Default for Combine {
    fn default() -> Combine {
        Combine {
            rgb: CombineFn::Modulate,
            alpha: CombineFn::Modulate,
            source_rgb: [Source::Texture, Source::Previous, Source::Constant],
            source_alpha: [Source::Texture, Source::Previous, Source::Constant],
            operand_rgb: [Operand::SrcColor, Operand::SrcColor, Operand::SrcAlpha],
            operand_alpha: [Operand::SrcAlpha; 3],
            rgb_scale: 1.0,
            alpha_scale: 1.0,
        }
    }
}

/// A texture unit's environment (glTexEnv, GL_TEXTURE_ENV; GL_TEXTURE_FILTER_CONTROL's
/// GL_TEXTURE_LOD_BIAS).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TexEnv {
    /// GL_TEXTURE_ENV_MODE.
    pub mode: EnvMode,
    /// GL_TEXTURE_ENV_COLOR.
    pub color: [f32; 4],
    /// The GL_COMBINE state.
    pub combine: Combine,
    /// The unit's GL_TEXTURE_LOD_BIAS (GL 1.4).
    pub lod_bias: f32,
}

impl TexEnv {
    /// The combiner this environment is, for a texture of base format `base` (Mesa's
    /// `calculate_derived_texenv`, which is GL's Tables 3.22 and 3.23).
    #[must_use]
    pub fn resolve(&self, base: BaseFormat) -> Combine {
        if self.mode == EnvMode::Combine {
            return self.combine;
        }
        let mut c = Combine::default();
        match base {
            BaseFormat::Alpha => c.source_rgb[0] = Source::Previous,
            BaseFormat::Luminance | BaseFormat::Rgb | BaseFormat::Depth => c.source_alpha[0] = Source::Previous,
            BaseFormat::LuminanceAlpha | BaseFormat::Intensity | BaseFormat::Rgba => {}
        }
        let (mut rgb, mut alpha);
        match self.mode {
            EnvMode::Replace | EnvMode::Modulate => {
                let f = if self.mode == EnvMode::Replace { CombineFn::Replace } else { CombineFn::Modulate };
                rgb = if base == BaseFormat::Alpha { CombineFn::Replace } else { f };
                alpha = f;
            }
            EnvMode::Decal => {
                rgb = CombineFn::Interpolate;
                alpha = CombineFn::Replace;
                c.source_alpha[0] = Source::Previous;
                match base {
                    BaseFormat::Alpha | BaseFormat::Luminance | BaseFormat::LuminanceAlpha | BaseFormat::Intensity => {
                        c.source_rgb[0] = Source::Previous;
                    }
                    BaseFormat::Rgb | BaseFormat::Depth => rgb = CombineFn::Replace,
                    BaseFormat::Rgba => c.source_rgb[2] = Source::Texture,
                }
            }
            EnvMode::Blend => {
                rgb = CombineFn::Interpolate;
                alpha = CombineFn::Modulate;
                match base {
                    BaseFormat::Alpha => rgb = CombineFn::Replace,
                    _ => {
                        if base == BaseFormat::Intensity {
                            alpha = CombineFn::Interpolate;
                            c.source_alpha[0] = Source::Constant;
                            c.operand_alpha[2] = Operand::SrcAlpha;
                        }
                        c.source_rgb[2] = Source::Texture;
                        c.source_alpha[2] = Source::Texture;
                        c.source_rgb[0] = Source::Constant;
                        c.operand_rgb[2] = Operand::SrcColor;
                    }
                }
            }
            EnvMode::Add => {
                rgb = if base == BaseFormat::Alpha { CombineFn::Replace } else { CombineFn::Add };
                alpha = if base == BaseFormat::Intensity { CombineFn::Add } else { CombineFn::Modulate };
            }
            EnvMode::Combine => unreachable!("returned above"),
        }
        c.rgb = if c.source_rgb[0] != Source::Previous { rgb } else { CombineFn::Replace };
        c.alpha = if c.source_alpha[0] != Source::Previous { alpha } else { CombineFn::Replace };
        c
    }
}

/// What a combiner's sources read at one fragment.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Inputs<'a> {
    /// Every unit's texture colour (0 for units that do not texture).
    pub(crate) textures: &'a [[f32; 4]],
    /// This unit.
    pub(crate) unit: usize,
    /// GL_TEXTURE_ENV_COLOR, clamped.
    pub(crate) constant: [f32; 4],
    pub(crate) primary: [f32; 4],
    pub(crate) previous: [f32; 4],
}

impl Inputs<'_> {
    fn source(&self, s: Source) -> [f32; 4] {
        match s {
            Source::Texture => self.textures[self.unit],
            Source::TextureUnit(n) => self.textures.get(n).copied().unwrap_or([0.0; 4]),
            Source::Constant => self.constant,
            Source::PrimaryColor => self.primary,
            Source::Previous => self.previous,
        }
    }
}

/// An argument: the source with its operand applied, as four components (an alpha operand
/// gives its value in all four).
fn argument(inputs: &Inputs<'_>, s: Source, op: Operand) -> [f32; 4] {
    let c = inputs.source(s);
    match op {
        Operand::SrcColor => c,
        Operand::OneMinusSrcColor => c.map(|x| 1.0 - x),
        Operand::SrcAlpha => [c[3]; 4],
        Operand::OneMinusSrcAlpha => [1.0 - c[3]; 4],
    }
}

/// Table 3.24 on four components (the RGB combiner uses three, the alpha combiner one).
#[inline(always)]
fn combine(f: CombineFn, a: [[f32; 4]; 3]) -> [f32; 4] {
    let [a0, a1, a2] = a;
    match f {
        CombineFn::Replace => a0,
        CombineFn::Modulate => std::array::from_fn(|i| a0[i] * a1[i]),
        CombineFn::Add => std::array::from_fn(|i| a0[i] + a1[i]),
        CombineFn::AddSigned => std::array::from_fn(|i| a0[i] + a1[i] + -0.5),
        CombineFn::Interpolate => std::array::from_fn(|i| a0[i] * a2[i] + a1[i] * (1.0 - a2[i])),
        CombineFn::Subtract => std::array::from_fn(|i| a0[i] - a1[i]),
        CombineFn::Dot3Rgb | CombineFn::Dot3Rgba => {
            // 4 Σ (x0 − ½)(x1 − ½) as (2 x0 − 1)·(2 x1 − 1), Mesa's form.
            let d0: [f32; 4] = std::array::from_fn(|i| a0[i] * 2.0 + -1.0);
            let d1: [f32; 4] = std::array::from_fn(|i| a1[i] * 2.0 + -1.0);
            [d0[0] * d1[0] + d0[1] * d1[1] + d0[2] * d1[2]; 4]
        }
    }
}

/// The arguments of `f` (one, two or three) from the sources and operands.
fn arguments(inputs: &Inputs<'_>, f: CombineFn, sources: &[Source; 3], operands: &[Operand; 3]) -> [[f32; 4]; 3] {
    let n = match f {
        CombineFn::Replace => 1,
        CombineFn::Interpolate => 3,
        _ => 2,
    };
    std::array::from_fn(|k| if k < n { argument(inputs, sources[k], operands[k]) } else { [0.0; 4] })
}

/// One unit's environment at one fragment: the RGBA it passes on.
pub(crate) fn apply(c: &Combine, inputs: &Inputs<'_>) -> [f32; 4] {
    let clamp = |x: f32| x.clamp(0.0, 1.0);
    let rgb = combine(c.rgb, arguments(inputs, c.rgb, &c.source_rgb, &c.operand_rgb));
    let dot3_rgba = c.rgb == CombineFn::Dot3Rgba;
    let mut out = if dot3_rgba {
        rgb
    } else {
        let alpha = combine(c.alpha, arguments(inputs, c.alpha, &c.source_alpha, &c.operand_alpha));
        [rgb[0], rgb[1], rgb[2], alpha[3]]
    };
    // RGB_SCALE and ALPHA_SCALE, then the clamp to [0, 1] (§3.8.13; Mesa clamps only the
    // functions that can leave [0, 1], which gives the same values).
    let scale = [c.rgb_scale, c.rgb_scale, c.rgb_scale, c.alpha_scale];
    for (x, s) in out.iter_mut().zip(scale) {
        *x = clamp(if s != 1.0 { *x * s } else { *x });
    }
    out
}

/// What a combiner's sources read at each fragment of a run ([`apply_run`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct RunInputs<'a> {
    /// Every unit's texture colour at each pixel (0 for units that do not texture).
    pub(crate) textures: &'a [[[f32; 4]; BLOCK]],
    /// This unit.
    pub(crate) unit: usize,
    /// GL_TEXTURE_ENV_COLOR, clamped.
    pub(crate) constant: [f32; 4],
    /// The primary colour at each pixel.
    pub(crate) primary: &'a [[f32; 4]],
}

/// [`argument`] at each pixel of a run: `out[j]` from the source at pixel `j`, the unit before
/// giving `previous`.
#[inline(always)]
fn argument_run(inputs: &RunInputs<'_>, previous: &[[f32; 4]], s: Source, op: Operand, out: &mut [[f32; 4]]) {
    let n = out.len();
    match s {
        Source::Texture => out.copy_from_slice(&inputs.textures[inputs.unit][..n]),
        Source::TextureUnit(u) => match inputs.textures.get(u) {
            Some(t) => out.copy_from_slice(&t[..n]),
            None => out.fill([0.0; 4]),
        },
        Source::Constant => out.fill(inputs.constant),
        Source::PrimaryColor => out.copy_from_slice(&inputs.primary[..n]),
        Source::Previous => out.copy_from_slice(previous),
    }
    match op {
        Operand::SrcColor => {}
        Operand::OneMinusSrcColor => out.iter_mut().for_each(|c| *c = c.map(|x| 1.0 - x)),
        Operand::SrcAlpha => out.iter_mut().for_each(|c| *c = [c[3]; 4]),
        Operand::OneMinusSrcAlpha => out.iter_mut().for_each(|c| *c = [1.0 - c[3]; 4]),
    }
}

/// [`combine`] at each pixel of a run of `f`'s arguments, with the choice of `f` made once.
#[inline(always)]
fn combine_run(
    f: CombineFn,
    sources: &[Source; 3],
    operands: &[Operand; 3],
    inputs: &RunInputs<'_>,
    previous: &[[f32; 4]],
    out: &mut [[f32; 4]],
) {
    let n = previous.len();
    let mut args = [[[0f32; 4]; BLOCK]; 3];
    let count = match f {
        CombineFn::Replace => 1,
        CombineFn::Interpolate => 3,
        _ => 2,
    };
    for (k, a) in args.iter_mut().enumerate().take(count) {
        argument_run(inputs, previous, sources[k], operands[k], &mut a[..n]);
    }
    let [a0, a1, a2] = &args;
    let mut each = |f: CombineFn| {
        for (j, o) in out.iter_mut().enumerate().take(n) {
            *o = combine(f, [a0[j], a1[j], a2[j]]);
        }
    };
    match f {
        CombineFn::Replace => each(CombineFn::Replace),
        CombineFn::Modulate => each(CombineFn::Modulate),
        CombineFn::Add => each(CombineFn::Add),
        CombineFn::AddSigned => each(CombineFn::AddSigned),
        CombineFn::Interpolate => each(CombineFn::Interpolate),
        CombineFn::Subtract => each(CombineFn::Subtract),
        CombineFn::Dot3Rgb => each(CombineFn::Dot3Rgb),
        CombineFn::Dot3Rgba => each(CombineFn::Dot3Rgba),
    }
}

/// The alpha combiner of a run into `out[j][3]`, for the functions that work component by
/// component (all but the DOT3s): the result's alpha depends only on the arguments' alphas, and
/// an argument's alpha is its source's alpha, or one minus it, under every operand, so the
/// combiner runs on planes of alphas, with [`combine`]'s arithmetic.
#[inline(always)]
fn alpha_run(c: &Combine, inputs: &RunInputs<'_>, previous: &[[f32; 4]], out: &mut [[f32; 4]]) {
    let n = out.len();
    let count = match c.alpha {
        CombineFn::Replace => 1,
        CombineFn::Interpolate => 3,
        _ => 2,
    };
    let mut args = [[0f32; BLOCK]; 3];
    for (k, a) in args.iter_mut().enumerate().take(count) {
        let a = &mut a[..n];
        match c.source_alpha[k] {
            Source::Texture => a.iter_mut().zip(&inputs.textures[inputs.unit]).for_each(|(x, t)| *x = t[3]),
            Source::TextureUnit(u) => match inputs.textures.get(u) {
                Some(t) => a.iter_mut().zip(t).for_each(|(x, t)| *x = t[3]),
                None => a.fill(0.0),
            },
            Source::Constant => a.fill(inputs.constant[3]),
            Source::PrimaryColor => a.iter_mut().zip(inputs.primary).for_each(|(x, p)| *x = p[3]),
            Source::Previous => a.iter_mut().zip(previous).for_each(|(x, p)| *x = p[3]),
        }
        if matches!(c.operand_alpha[k], Operand::OneMinusSrcColor | Operand::OneMinusSrcAlpha) {
            a.iter_mut().for_each(|x| *x = 1.0 - *x);
        }
    }
    let [a0, a1, a2] = &args;
    let mut each = |f: CombineFn| {
        for (j, o) in out.iter_mut().enumerate() {
            o[3] = combine(f, [[a0[j]; 4], [a1[j]; 4], [a2[j]; 4]])[3];
        }
    };
    match c.alpha {
        CombineFn::Replace => each(CombineFn::Replace),
        CombineFn::Modulate => each(CombineFn::Modulate),
        CombineFn::Add => each(CombineFn::Add),
        CombineFn::AddSigned => each(CombineFn::AddSigned),
        CombineFn::Interpolate => each(CombineFn::Interpolate),
        CombineFn::Subtract => each(CombineFn::Subtract),
        CombineFn::Dot3Rgb | CombineFn::Dot3Rgba => unreachable!("apply_run combines DOT3 alphas as colours"),
    }
}

/// [`apply`] at each pixel of a run: `colors[j]`, the colour from the unit before at pixel
/// `j`, becomes what the unit passes on, bit for bit, the sources, operands and functions
/// chosen once for the run rather than per fragment.
#[inline(always)]
pub(crate) fn apply_run(c: &Combine, inputs: &RunInputs<'_>, colors: &mut [[f32; 4]]) {
    let n = colors.len();
    let mut rgb = [[0f32; 4]; BLOCK];
    combine_run(c.rgb, &c.source_rgb, &c.operand_rgb, inputs, colors, &mut rgb[..n]);
    if c.rgb != CombineFn::Dot3Rgba {
        if matches!(c.alpha, CombineFn::Dot3Rgb | CombineFn::Dot3Rgba) {
            let mut alpha = [[0f32; 4]; BLOCK];
            combine_run(c.alpha, &c.source_alpha, &c.operand_alpha, inputs, colors, &mut alpha[..n]);
            for (o, a) in rgb.iter_mut().zip(&alpha).take(n) {
                o[3] = a[3];
            }
        } else {
            alpha_run(c, inputs, colors, &mut rgb[..n]);
        }
    }
    let scale = [c.rgb_scale, c.rgb_scale, c.rgb_scale, c.alpha_scale];
    for (out, x) in colors.iter_mut().zip(&rgb) {
        *out = std::array::from_fn(|ch| {
            let s = scale[ch];
            (if s != 1.0 { x[ch] * s } else { x[ch] }).clamp(0.0, 1.0)
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(env: &TexEnv, base: BaseFormat, tex: [f32; 4], frag: [f32; 4]) -> [f32; 4] {
        let textures = [tex];
        let inputs = Inputs { textures: &textures, unit: 0, constant: env.color, primary: frag, previous: frag };
        apply(&env.resolve(base), &inputs)
    }

    fn env(mode: EnvMode) -> TexEnv {
        TexEnv { mode, color: [0.2, 0.4, 0.6, 0.8], ..TexEnv::default() }
    }

    const T: [f32; 4] = [0.5, 0.25, 1.0, 0.5];
    const F: [f32; 4] = [0.8, 0.6, 0.4, 0.2];

    #[test]
    fn runs_combine_as_each_fragment_does_bit_for_bit() {
        // apply_run against apply at every pixel, over every function, source and operand of
        // each argument (in turn), and the scales, on random colours.
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut unit = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 40) as f32 / (1u64 << 24) as f32
        };
        let n = 37;
        let mut textures = [[[0f32; 4]; BLOCK]; 2];
        for t in &mut textures {
            for c in t.iter_mut().take(n) {
                *c = [unit(), unit(), unit(), unit()];
            }
        }
        let primary: Vec<[f32; 4]> = (0..n).map(|_| [unit(), unit(), unit(), unit()]).collect();
        let previous: Vec<[f32; 4]> = (0..n).map(|_| [unit(), unit(), unit(), unit()]).collect();
        let functions = [
            CombineFn::Replace,
            CombineFn::Modulate,
            CombineFn::Add,
            CombineFn::AddSigned,
            CombineFn::Interpolate,
            CombineFn::Subtract,
            CombineFn::Dot3Rgb,
            CombineFn::Dot3Rgba,
        ];
        let sources = [
            Source::Texture,
            Source::TextureUnit(0),
            Source::TextureUnit(3),
            Source::Constant,
            Source::PrimaryColor,
            Source::Previous,
        ];
        let operands = [Operand::SrcColor, Operand::OneMinusSrcColor, Operand::SrcAlpha, Operand::OneMinusSrcAlpha];
        let mut cases = 0;
        for (i, &f) in functions.iter().enumerate() {
            for arg in 0..3 {
                for &s in &sources {
                    for &op in &operands {
                        let mut c = Combine { rgb: f, alpha: functions[(i + 3) % 6], ..Combine::default() };
                        c.source_rgb = [Source::Texture, Source::Previous, Source::Constant];
                        c.source_rgb[arg] = s;
                        c.operand_rgb[arg] = op;
                        c.source_alpha[(arg + 1) % 3] = s;
                        c.operand_alpha[arg] = op;
                        c.rgb_scale = [1.0, 2.0, 4.0][arg];
                        c.alpha_scale = [4.0, 1.0, 2.0][arg];
                        let inputs = RunInputs {
                            textures: &textures,
                            unit: 1,
                            constant: [0.3, 0.6, 0.9, 0.45],
                            primary: &primary,
                        };
                        let mut got = previous.clone();
                        apply_run(&c, &inputs, &mut got);
                        for (j, g) in got.iter().enumerate() {
                            let tex: Vec<[f32; 4]> = textures.iter().map(|t| t[j]).collect();
                            let one = Inputs {
                                textures: &tex,
                                unit: 1,
                                constant: inputs.constant,
                                primary: primary[j],
                                previous: previous[j],
                            };
                            let want = apply(&c, &one);
                            assert_eq!(g.map(f32::to_bits), want.map(f32::to_bits), "{c:?}, pixel {j}");
                        }
                        cases += 1;
                    }
                }
            }
        }
        assert_eq!(cases, 8 * 3 * 6 * 4);
    }

    #[test]
    fn table_3_22_replace_modulate_decal() {
        // REPLACE: RGBA takes the texture; RGB keeps the fragment's alpha; ALPHA keeps its colour.
        assert_eq!(run(&env(EnvMode::Replace), BaseFormat::Rgba, T, F), T);
        assert_eq!(run(&env(EnvMode::Replace), BaseFormat::Rgb, T, F), [0.5, 0.25, 1.0, 0.2]);
        assert_eq!(run(&env(EnvMode::Replace), BaseFormat::Alpha, T, F), [0.8, 0.6, 0.4, 0.5]);
        // MODULATE: Cf Ct, Af At.
        assert_eq!(run(&env(EnvMode::Modulate), BaseFormat::Rgba, T, F), [0.4, 0.15, 0.4, 0.1]);
        assert_eq!(run(&env(EnvMode::Modulate), BaseFormat::Luminance, [0.5, 0.5, 0.5, 1.0], F), [0.4, 0.3, 0.2, 0.2]);
        // DECAL with RGBA: Cf (1 − At) + Ct At, Af.
        let d = run(&env(EnvMode::Decal), BaseFormat::Rgba, T, F);
        let want = [0.8 * 0.5 + 0.5 * 0.5, 0.6 * 0.5 + 0.25 * 0.5, 0.4 * 0.5 + 0.5, 0.2];
        for (a, b) in d.iter().zip(want) {
            assert!((a - b).abs() < 1e-6, "{d:?}");
        }
        assert_eq!(run(&env(EnvMode::Decal), BaseFormat::Rgb, T, F), [0.5, 0.25, 1.0, 0.2]);
    }

    #[test]
    fn table_3_23_blend_and_add() {
        // BLEND with RGB: Cf (1 − Ct) + Cc Ct, Af.
        let b = run(&env(EnvMode::Blend), BaseFormat::Rgb, [0.5, 0.0, 1.0, 1.0], F);
        let want = [0.8 * 0.5 + 0.2 * 0.5, 0.6, 0.6, 0.2];
        for (a, w) in b.iter().zip(want) {
            assert!((a - w).abs() < 1e-6, "{b:?}");
        }
        // BLEND with intensity: alpha too is blended with the constant's.
        let i = run(&env(EnvMode::Blend), BaseFormat::Intensity, [0.25; 4], F);
        assert!((i[3] - (0.2 * 0.75 + 0.8 * 0.25)).abs() < 1e-6);
        // ADD: Cf + Ct clamped, Af At (Af + At for intensity).
        assert_eq!(run(&env(EnvMode::Add), BaseFormat::Rgba, T, F), [1.0, 0.85, 1.0, 0.1]);
        let add_i = run(&env(EnvMode::Add), BaseFormat::Intensity, [0.5; 4], F);
        assert_eq!(add_i[3], 0.7);
    }

    #[test]
    fn combine_functions_operands_and_scales() {
        let mut e = env(EnvMode::Combine);
        e.combine.rgb = CombineFn::Subtract;
        e.combine.alpha = CombineFn::AddSigned;
        e.combine.source_alpha = [Source::Texture, Source::Previous, Source::Constant];
        let out = run(&e, BaseFormat::Rgba, T, F);
        assert_eq!(out[..3], [0.0, 0.0, 0.6], "clamped at 0");
        assert!((out[3] - 0.2).abs() < 1e-6, "0.5 + 0.2 − 0.5");
        e.combine.rgb = CombineFn::Modulate;
        e.combine.operand_rgb = [Operand::OneMinusSrcColor, Operand::SrcAlpha, Operand::SrcAlpha];
        e.combine.rgb_scale = 4.0;
        let out = run(&e, BaseFormat::Rgba, T, F);
        // (1 − Ct) · Af · 4 = (0.5, 0.75, 0) · 0.2 · 4.
        for (a, w) in out[..3].iter().zip([0.4, 0.6, 0.0]) {
            assert!((a - w).abs() < 1e-6, "{out:?}");
        }
        // DOT3_RGBA of a normal map texel straight up with a light straight up: 1 everywhere.
        e.combine = Combine { rgb: CombineFn::Dot3Rgba, ..Combine::default() };
        e.combine.source_rgb[1] = Source::PrimaryColor;
        let out = run(&e, BaseFormat::Rgb, [0.5, 0.5, 1.0, 1.0], [0.5, 0.5, 1.0, 0.3]);
        assert_eq!(out, [1.0; 4]);
        // INTERPOLATE with the crossbar.
        let textures = [[1.0, 0.0, 0.0, 1.0], [0.0, 0.0, 1.0, 1.0]];
        let c = Combine {
            rgb: CombineFn::Interpolate,
            source_rgb: [Source::TextureUnit(0), Source::TextureUnit(1), Source::Constant],
            ..Combine::default()
        };
        let inputs = Inputs { textures: &textures, unit: 1, constant: [0.25; 4], primary: F, previous: F };
        let out = apply(&c, &inputs);
        assert_eq!(out[..3], [0.25, 0.0, 0.75]);
    }
}
