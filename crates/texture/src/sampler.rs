//! Sampler state: how a texture is filtered and wrapped (OpenGL 1.5 §3.8.4-3.8.9, Table 3.18;
//! GL_TEXTURE_COMPARE_MODE of §3.8.14 for depth textures).

/// A texture filter on one mipmap level.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Filter {
    /// GL_NEAREST: the texel whose square contains the coordinate.
    Nearest,
    /// GL_LINEAR: the 2^n texels around it, weighted by distance (n = the texture's axes).
    Linear,
}

/// How mipmap levels are chosen and combined (the MIPMAP half of a minification filter).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MipFilter {
    /// No mipmapping: the base level only (GL_NEAREST and GL_LINEAR).
    None,
    /// The level nearest to λ (…_MIPMAP_NEAREST).
    Nearest,
    /// The two levels around λ, blended by its fraction (…_MIPMAP_LINEAR).
    Linear,
}

/// A texture wrap mode (GL_TEXTURE_WRAP_S/T/R).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Wrap {
    /// GL_REPEAT: the integer part is ignored.
    Repeat,
    /// GL_CLAMP: the coordinate is clamped to [0, 1]; linear filtering then blends the edge
    /// texels with the border.
    Clamp,
    /// GL_CLAMP_TO_EDGE (GL 1.2): never samples the border.
    ClampToEdge,
    /// GL_CLAMP_TO_BORDER (GL 1.3): outside [0, 1] the border colour (or border texels).
    ClampToBorder,
    /// GL_MIRRORED_REPEAT (GL 1.4): every other repetition mirrored.
    MirroredRepeat,
}

impl Wrap {
    /// Whether llvmpipe filters this mode in 8.8 fixed point for 8-bit formats (REPEAT and
    /// CLAMP_TO_EDGE: `lp_is_simple_wrap_mode`); the others are filtered in floating point.
    #[must_use]
    pub fn is_simple(self) -> bool {
        matches!(self, Wrap::Repeat | Wrap::ClampToEdge)
    }
}

/// The comparison of GL_COMPARE_R_TO_TEXTURE (GL 1.4 ARB_shadow, all eight of GL 1.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(missing_docs)] // the GL comparison each name spells: r FUNC texel
pub enum CompareFunc {
    Never,
    Less,
    Equal,
    LessEqual,
    Greater,
    NotEqual,
    GreaterEqual,
    Always,
}

impl CompareFunc {
    /// `r FUNC d`, with GL's ordered comparisons (false for NaN except NOT_EQUAL).
    #[must_use]
    pub fn passes(self, r: f32, d: f32) -> bool {
        match self {
            CompareFunc::Never => false,
            CompareFunc::Less => r < d,
            CompareFunc::Equal => r == d,
            CompareFunc::LessEqual => r <= d,
            CompareFunc::Greater => r > d,
            CompareFunc::NotEqual => r != d,
            CompareFunc::GreaterEqual => r >= d,
            CompareFunc::Always => true,
        }
    }
}

/// How a depth texel becomes a colour (GL_DEPTH_TEXTURE_MODE, GL 1.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DepthMode {
    /// (d, d, d, 1), GL's default.
    Luminance,
    /// (d, d, d, d).
    Intensity,
    /// (0, 0, 0, d).
    Alpha,
}

/// Everything that says how a texture is sampled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampler {
    /// The minification filter's filter on a level (GL_TEXTURE_MIN_FILTER).
    pub min_filter: Filter,
    /// The minification filter's mipmap part.
    pub mip_filter: MipFilter,
    /// GL_TEXTURE_MAG_FILTER.
    pub mag_filter: Filter,
    /// GL_TEXTURE_WRAP_S, _T and _R.
    pub wrap: [Wrap; 3],
    /// GL_TEXTURE_BORDER_COLOR, clamped to [0, 1].
    pub border_color: [f32; 4],
    /// GL_TEXTURE_MIN_LOD.
    pub min_lod: f32,
    /// GL_TEXTURE_MAX_LOD.
    pub max_lod: f32,
    /// The LOD bias: the texture object's plus the texture unit's GL_TEXTURE_LOD_BIAS (GL 1.4).
    pub lod_bias: f32,
    /// GL_TEXTURE_COMPARE_MODE GL_COMPARE_R_TO_TEXTURE with this function, for depth textures.
    pub compare: Option<CompareFunc>,
    /// GL_DEPTH_TEXTURE_MODE.
    pub depth_mode: DepthMode,
}

impl Default for Sampler {
    /// GL's initial state (Table 6.19): NEAREST_MIPMAP_LINEAR, LINEAR, REPEAT, black border,
    /// λ in [−1000, 1000], no bias, no comparison.
    fn default() -> Sampler {
        Sampler {
            min_filter: Filter::Nearest,
            mip_filter: MipFilter::Linear,
            mag_filter: Filter::Linear,
            wrap: [Wrap::Repeat; 3],
            border_color: [0.0; 4],
            min_lod: -1000.0,
            max_lod: 1000.0,
            lod_bias: 0.0,
            compare: None,
            depth_mode: DepthMode::Luminance,
        }
    }
}

impl Sampler {
    /// A sampler with the given filters and wrap mode on every axis, GL's defaults otherwise.
    #[must_use]
    pub fn new(min_filter: Filter, mip_filter: MipFilter, mag_filter: Filter, wrap: Wrap) -> Sampler {
        Sampler { min_filter, mip_filter, mag_filter, wrap: [wrap; 3], ..Sampler::default() }
    }

    /// Whether sampling needs a level of detail at all: to choose levels, or to choose between
    /// the minification and magnification filters.
    #[must_use]
    pub fn needs_lod(&self) -> bool {
        self.mip_filter != MipFilter::None || self.min_filter != self.mag_filter
    }
}
