//! Texturing state (OpenGL 1.5 §3.8, §2.10.4): texture objects and their images and
//! parameters, texture units with their enables, bindings, environments, coordinate generation,
//! matrix stacks and current coordinates; and the per-draw stages that turn it into texture
//! coordinates per vertex ([`texgen`]) and textured colours per fragment ([`stage`]).
//!
//! Images, filtering and the level of detail are `illum_texture`'s (the one sampler); this
//! module keeps what GL names and binds. The context's calls live in
//! `crate::context::texture`, the C entry points in `capi/texture.rs`.

pub(crate) mod env;
pub(crate) mod stage;
pub(crate) mod stage_forward;
pub(crate) mod texgen;
pub(crate) mod unpack;

use std::collections::HashMap;
use std::sync::Arc;

use illum_texture::{CompareFunc, DepthMode, Filter, Format, Image, MipFilter, Sampler, Target, Texture, Wrap};

use crate::arrays::ArraySpec;
use crate::consts::*;
use crate::matrix::MatrixStack;

pub(crate) use env::TexEnv;
pub(crate) use texgen::TexGen;

/// GL_MAX_TEXTURE_UNITS (ARB_multitexture): texture units with coordinates and environments.
pub const MAX_TEXTURE_UNITS: usize = 4;
/// GL_MAX_TEXTURE_SIZE: the largest 1D or 2D image (13 levels).
pub const MAX_TEXTURE_SIZE: u32 = 4096;
/// GL_MAX_3D_TEXTURE_SIZE (9 levels).
pub const MAX_3D_TEXTURE_SIZE: u32 = 256;
/// GL_MAX_CUBE_MAP_TEXTURE_SIZE.
pub const MAX_CUBE_MAP_TEXTURE_SIZE: u32 = 4096;
/// GL_MAX_TEXTURE_LOD_BIAS (GL 1.4): biases are clamped to ± this (Mesa's value).
pub const MAX_TEXTURE_LOD_BIAS: f32 = 16.0;
/// GL_MAX_TEXTURE_STACK_DEPTH: texture matrices per unit's stack.
pub const MAX_TEXTURE_STACK_DEPTH: usize = 10;

/// A texture binding point (glBindTexture's target) and the kind of a texture object.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TexTarget {
    /// GL_TEXTURE_1D.
    D1,
    /// GL_TEXTURE_2D.
    D2,
    /// GL_TEXTURE_3D (GL 1.2).
    D3,
    /// GL_TEXTURE_CUBE_MAP (GL 1.3).
    Cube,
}

impl TexTarget {
    /// In order of precedence from lowest: when several are enabled on a unit the last wins
    /// (GL 1.5 §3.8.15: cube map over 3D over 2D over 1D).
    pub const ALL: [TexTarget; 4] = [TexTarget::D1, TexTarget::D2, TexTarget::D3, TexTarget::Cube];

    /// The binding target of a GL enumerant.
    #[must_use]
    pub fn from_gl(v: u32) -> Option<TexTarget> {
        match v {
            GL_TEXTURE_1D => Some(TexTarget::D1),
            GL_TEXTURE_2D => Some(TexTarget::D2),
            GL_TEXTURE_3D => Some(TexTarget::D3),
            GL_TEXTURE_CUBE_MAP => Some(TexTarget::Cube),
            _ => None,
        }
    }

    /// The enumerant.
    #[must_use]
    pub fn to_gl(self) -> u32 {
        match self {
            TexTarget::D1 => GL_TEXTURE_1D,
            TexTarget::D2 => GL_TEXTURE_2D,
            TexTarget::D3 => GL_TEXTURE_3D,
            TexTarget::Cube => GL_TEXTURE_CUBE_MAP,
        }
    }

    pub(crate) fn index(self) -> usize {
        self as usize
    }

    /// The sampler's target.
    pub(crate) fn sampler_target(self) -> Target {
        match self {
            TexTarget::D1 => Target::D1,
            TexTarget::D2 => Target::D2,
            TexTarget::D3 => Target::D3,
            TexTarget::Cube => Target::Cube,
        }
    }

    /// Axes of one image.
    pub(crate) fn dims(self) -> usize {
        self.sampler_target().dims()
    }

    /// The largest width (and height, depth) of a level-0 image.
    pub(crate) fn max_size(self) -> u32 {
        match self {
            TexTarget::D1 | TexTarget::D2 => MAX_TEXTURE_SIZE,
            TexTarget::D3 => MAX_3D_TEXTURE_SIZE,
            TexTarget::Cube => MAX_CUBE_MAP_TEXTURE_SIZE,
        }
    }

    /// Levels a full pyramid of the largest image has.
    pub(crate) fn max_levels(self) -> usize {
        (32 - self.max_size().leading_zeros()) as usize
    }
}

/// Where glTexImage* puts an image: a target's level (a cube face's), or a proxy.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageTarget {
    /// The image of a texture target (face 0).
    Texture(TexTarget),
    /// One face of the bound cube map: 0..6 in GL's order (+X, −X, +Y, −Y, +Z, −Z).
    CubeFace(usize),
    /// A proxy target: the request is checked and recorded in the proxy state only.
    Proxy(TexTarget),
}

impl ImageTarget {
    /// The image target of an enumerant, for glTexImage`dims`D.
    #[must_use]
    pub fn from_gl(v: u32, dims: usize) -> Option<ImageTarget> {
        let t = match v {
            GL_TEXTURE_1D => ImageTarget::Texture(TexTarget::D1),
            GL_TEXTURE_2D => ImageTarget::Texture(TexTarget::D2),
            GL_TEXTURE_3D => ImageTarget::Texture(TexTarget::D3),
            GL_PROXY_TEXTURE_1D => ImageTarget::Proxy(TexTarget::D1),
            GL_PROXY_TEXTURE_2D => ImageTarget::Proxy(TexTarget::D2),
            GL_PROXY_TEXTURE_3D => ImageTarget::Proxy(TexTarget::D3),
            GL_PROXY_TEXTURE_CUBE_MAP => ImageTarget::Proxy(TexTarget::Cube),
            v if (GL_TEXTURE_CUBE_MAP_POSITIVE_X..=GL_TEXTURE_CUBE_MAP_NEGATIVE_Z).contains(&v) => {
                ImageTarget::CubeFace((v - GL_TEXTURE_CUBE_MAP_POSITIVE_X) as usize)
            }
            _ => return None,
        };
        (t.tex_target().dims() == dims).then_some(t)
    }

    /// The enumerant.
    #[must_use]
    pub fn to_gl(self) -> u32 {
        match self {
            ImageTarget::Texture(t) => t.to_gl(),
            ImageTarget::CubeFace(f) => GL_TEXTURE_CUBE_MAP_POSITIVE_X + f as u32,
            ImageTarget::Proxy(TexTarget::D1) => GL_PROXY_TEXTURE_1D,
            ImageTarget::Proxy(TexTarget::D2) => GL_PROXY_TEXTURE_2D,
            ImageTarget::Proxy(TexTarget::D3) => GL_PROXY_TEXTURE_3D,
            ImageTarget::Proxy(TexTarget::Cube) => GL_PROXY_TEXTURE_CUBE_MAP,
        }
    }

    /// The kind of texture the image belongs to.
    #[must_use]
    pub fn tex_target(self) -> TexTarget {
        match self {
            ImageTarget::Texture(t) | ImageTarget::Proxy(t) => t,
            ImageTarget::CubeFace(_) => TexTarget::Cube,
        }
    }

    /// The face the image is (0 but for cube faces).
    pub(crate) fn face(self) -> usize {
        match self {
            ImageTarget::CubeFace(f) => f,
            _ => 0,
        }
    }
}

/// GL's six minification filters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MinFilter {
    /// GL_NEAREST.
    Nearest,
    /// GL_LINEAR.
    Linear,
    /// GL_NEAREST_MIPMAP_NEAREST.
    NearestMipmapNearest,
    /// GL_LINEAR_MIPMAP_NEAREST.
    LinearMipmapNearest,
    /// GL_NEAREST_MIPMAP_LINEAR (GL's default).
    NearestMipmapLinear,
    /// GL_LINEAR_MIPMAP_LINEAR.
    LinearMipmapLinear,
}

impl MinFilter {
    /// The filter of an enumerant.
    #[must_use]
    pub fn from_gl(v: u32) -> Option<MinFilter> {
        Some(match v {
            GL_NEAREST => MinFilter::Nearest,
            GL_LINEAR => MinFilter::Linear,
            GL_NEAREST_MIPMAP_NEAREST => MinFilter::NearestMipmapNearest,
            GL_LINEAR_MIPMAP_NEAREST => MinFilter::LinearMipmapNearest,
            GL_NEAREST_MIPMAP_LINEAR => MinFilter::NearestMipmapLinear,
            GL_LINEAR_MIPMAP_LINEAR => MinFilter::LinearMipmapLinear,
            _ => return None,
        })
    }

    /// The enumerant.
    #[must_use]
    pub fn to_gl(self) -> u32 {
        match self {
            MinFilter::Nearest => GL_NEAREST,
            MinFilter::Linear => GL_LINEAR,
            MinFilter::NearestMipmapNearest => GL_NEAREST_MIPMAP_NEAREST,
            MinFilter::LinearMipmapNearest => GL_LINEAR_MIPMAP_NEAREST,
            MinFilter::NearestMipmapLinear => GL_NEAREST_MIPMAP_LINEAR,
            MinFilter::LinearMipmapLinear => GL_LINEAR_MIPMAP_LINEAR,
        }
    }

    /// The filter on a level and the mipmap part.
    #[must_use]
    pub fn split(self) -> (Filter, MipFilter) {
        match self {
            MinFilter::Nearest => (Filter::Nearest, MipFilter::None),
            MinFilter::Linear => (Filter::Linear, MipFilter::None),
            MinFilter::NearestMipmapNearest => (Filter::Nearest, MipFilter::Nearest),
            MinFilter::LinearMipmapNearest => (Filter::Linear, MipFilter::Nearest),
            MinFilter::NearestMipmapLinear => (Filter::Nearest, MipFilter::Linear),
            MinFilter::LinearMipmapLinear => (Filter::Linear, MipFilter::Linear),
        }
    }
}

/// The enumerant of a level filter (GL_NEAREST, GL_LINEAR).
pub(crate) fn filter_to_gl(f: Filter) -> u32 {
    match f {
        Filter::Nearest => GL_NEAREST,
        Filter::Linear => GL_LINEAR,
    }
}

/// A wrap mode of an enumerant.
pub(crate) fn wrap_from_gl(v: u32) -> Option<Wrap> {
    Some(match v {
        GL_REPEAT => Wrap::Repeat,
        GL_CLAMP => Wrap::Clamp,
        GL_CLAMP_TO_EDGE => Wrap::ClampToEdge,
        GL_CLAMP_TO_BORDER => Wrap::ClampToBorder,
        GL_MIRRORED_REPEAT => Wrap::MirroredRepeat,
        _ => return None,
    })
}

pub(crate) fn wrap_to_gl(w: Wrap) -> u32 {
    match w {
        Wrap::Repeat => GL_REPEAT,
        Wrap::Clamp => GL_CLAMP,
        Wrap::ClampToEdge => GL_CLAMP_TO_EDGE,
        Wrap::ClampToBorder => GL_CLAMP_TO_BORDER,
        Wrap::MirroredRepeat => GL_MIRRORED_REPEAT,
    }
}

pub(crate) fn compare_from_gl(v: u32) -> Option<CompareFunc> {
    Some(match v {
        GL_NEVER => CompareFunc::Never,
        GL_LESS => CompareFunc::Less,
        GL_EQUAL => CompareFunc::Equal,
        GL_LEQUAL => CompareFunc::LessEqual,
        GL_GREATER => CompareFunc::Greater,
        GL_NOTEQUAL => CompareFunc::NotEqual,
        GL_GEQUAL => CompareFunc::GreaterEqual,
        GL_ALWAYS => CompareFunc::Always,
        _ => return None,
    })
}

pub(crate) fn compare_to_gl(f: CompareFunc) -> u32 {
    match f {
        CompareFunc::Never => GL_NEVER,
        CompareFunc::Less => GL_LESS,
        CompareFunc::Equal => GL_EQUAL,
        CompareFunc::LessEqual => GL_LEQUAL,
        CompareFunc::Greater => GL_GREATER,
        CompareFunc::NotEqual => GL_NOTEQUAL,
        CompareFunc::GreaterEqual => GL_GEQUAL,
        CompareFunc::Always => GL_ALWAYS,
    }
}

pub(crate) fn depth_mode_from_gl(v: u32) -> Option<DepthMode> {
    Some(match v {
        GL_LUMINANCE => DepthMode::Luminance,
        GL_INTENSITY => DepthMode::Intensity,
        GL_ALPHA => DepthMode::Alpha,
        _ => return None,
    })
}

pub(crate) fn depth_mode_to_gl(m: DepthMode) -> u32 {
    match m {
        DepthMode::Luminance => GL_LUMINANCE,
        DepthMode::Intensity => GL_INTENSITY,
        DepthMode::Alpha => GL_ALPHA,
    }
}

/// A texture object's parameters (glTexParameter, GL 1.5 Table 3.18 and §3.8.14).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TexParams {
    pub(crate) min_filter: MinFilter,
    pub(crate) mag_filter: Filter,
    pub(crate) wrap: [Wrap; 3],
    pub(crate) border_color: [f32; 4],
    pub(crate) min_lod: f32,
    pub(crate) max_lod: f32,
    pub(crate) base_level: i32,
    pub(crate) max_level: i32,
    pub(crate) lod_bias: f32,
    pub(crate) priority: f32,
    pub(crate) generate_mipmap: bool,
    pub(crate) depth_mode: DepthMode,
    pub(crate) compare: bool,
    pub(crate) compare_func: CompareFunc,
}

impl Default for TexParams {
    fn default() -> TexParams {
        TexParams {
            min_filter: MinFilter::NearestMipmapLinear,
            mag_filter: Filter::Linear,
            wrap: [Wrap::Repeat; 3],
            border_color: [0.0; 4],
            min_lod: -1000.0,
            max_lod: 1000.0,
            base_level: 0,
            max_level: 1000,
            lod_bias: 0.0,
            priority: 1.0,
            generate_mipmap: false,
            depth_mode: DepthMode::Luminance,
            compare: false,
            compare_func: CompareFunc::LessEqual,
        }
    }
}

/// One image of a texture object and the internal format it was specified with (what
/// GL_TEXTURE_INTERNAL_FORMAT reports).
#[derive(Clone, Debug)]
pub(crate) struct Level {
    pub(crate) image: Arc<Image>,
    pub(crate) internal_format: u32,
}

/// A texture object (GL 1.5 §3.8.12): a kind, its images per face and level, its parameters.
#[derive(Clone, Debug, Default)]
pub(crate) struct TextureObject {
    /// Set when the name is first bound; `None` for a name glGenTextures made but nobody bound.
    pub(crate) target: Option<TexTarget>,
    /// `faces[face][level]`.
    pub(crate) faces: Vec<Vec<Option<Level>>>,
    pub(crate) params: TexParams,
    /// The complete texture as the sampler sees it under the sampler state it was made with
    /// (`None` inside: incomplete), made at the first draw after a change.
    pub(crate) complete: Option<(Sampler, Option<Arc<Texture>>)>,
}

impl TextureObject {
    pub(crate) fn new(target: Option<TexTarget>) -> TextureObject {
        let faces = target.map_or(1, |t| t.sampler_target().faces());
        TextureObject { target, faces: vec![Vec::new(); faces], params: TexParams::default(), complete: None }
    }

    /// The image at `level` of `face`.
    pub(crate) fn level(&self, face: usize, level: usize) -> Option<&Level> {
        self.faces.get(face)?.get(level)?.as_ref()
    }

    /// Sets the image at `level` of `face` (`None` removes it).
    pub(crate) fn set_level(&mut self, face: usize, level: usize, l: Option<Level>) {
        let face_levels = &mut self.faces[face];
        if face_levels.len() <= level {
            face_levels.resize(level + 1, None);
        }
        face_levels[level] = l;
        self.complete = None;
    }

    /// The sampler state of the parameters, plus the unit's LOD bias; Mesa's quantization of
    /// the object's bias to 1/256 (`util_quantize_lod_bias`) and the clamp of the sum to
    /// ±GL_MAX_TEXTURE_LOD_BIAS (GL 1.5 §3.8.8).
    pub(crate) fn sampler(&self, unit_bias: f32) -> Sampler {
        let p = &self.params;
        let (min_filter, mip_filter) = p.min_filter.split();
        let quantize = |b: f32| (b.clamp(-16.0, 16.0) * 256.0).round() / 256.0;
        let bias = (quantize(p.lod_bias) + quantize(unit_bias)).clamp(-MAX_TEXTURE_LOD_BIAS, MAX_TEXTURE_LOD_BIAS);
        Sampler {
            min_filter,
            mip_filter,
            mag_filter: p.mag_filter,
            wrap: p.wrap,
            border_color: p.border_color,
            min_lod: p.min_lod,
            max_lod: p.max_lod,
            lod_bias: bias,
            compare: p.compare.then_some(p.compare_func),
            depth_mode: p.depth_mode,
        }
    }

    /// The complete texture of this object under `sampler`, or `None` when it is incomplete
    /// (GL 1.5 §3.8.10: then texturing is as if disabled on the unit).
    pub(crate) fn complete(&self, sampler: Sampler) -> Option<Texture> {
        let target = self.target?;
        let base = usize::try_from(self.params.base_level).ok()?;
        let base_image = self.level(0, base)?;
        let mipmapped = sampler.mip_filter != MipFilter::None;
        let dims = target.dims();
        let size = [base_image.image.width(), base_image.image.height(), base_image.image.depth()];
        let p = illum_texture::level_count(size, dims) - 1;
        let max = usize::try_from(self.params.max_level).ok()?;
        let q = if mipmapped { (base + p).min(max) } else { base };
        if q < base {
            return None;
        }
        let faces: Option<Vec<Vec<Arc<Image>>>> = (0..target.sampler_target().faces())
            .map(|f| (base..=q).map(|l| self.level(f, l).map(|x| Arc::clone(&x.image))).collect())
            .collect();
        Texture::new(target.sampler_target(), faces?, sampler).ok()
    }
}

/// Everything a texture unit has (GL 1.5 §3.8.16: the per-unit state of Tables 6.16-6.22).
#[derive(Clone, Debug)]
pub(crate) struct Unit {
    /// GL_TEXTURE_1D, _2D, _3D, _CUBE_MAP enabled, by [`TexTarget::index`].
    pub(crate) enabled: [bool; 4],
    /// The texture objects bound, by [`TexTarget::index`] (0: the default texture).
    pub(crate) bound: [u32; 4],
    pub(crate) env: TexEnv,
    /// Coordinate generation of s, t, r, q.
    pub(crate) texgen: [TexGen; 4],
    pub(crate) matrix: MatrixStack,
    /// The current texture coordinates (glMultiTexCoord, and glTexCoord for unit 0).
    pub(crate) current: [f32; 4],
    /// The texture coordinate array (glClientActiveTexture selects which unit's).
    pub(crate) array: ArraySpec,
}

impl Unit {
    fn new() -> Unit {
        Unit {
            enabled: [false; 4],
            bound: [0; 4],
            env: TexEnv::default(),
            texgen: TexGen::defaults(),
            matrix: MatrixStack::new(MAX_TEXTURE_STACK_DEPTH),
            current: [0.0, 0.0, 0.0, 1.0],
            array: ArraySpec::new(4),
        }
    }

    /// The target texturing uses on this unit: the enabled one of highest precedence.
    pub(crate) fn active_target(&self) -> Option<TexTarget> {
        TexTarget::ALL.into_iter().rev().find(|t| self.enabled[t.index()])
    }
}

/// The context's texturing state.
#[derive(Clone, Debug)]
pub(crate) struct TextureState {
    /// glActiveTexture's unit.
    pub(crate) active: usize,
    /// glClientActiveTexture's unit.
    pub(crate) client_active: usize,
    pub(crate) units: Vec<Unit>,
    /// Named texture objects (glGenTextures reserves names as objects without a target).
    pub(crate) objects: HashMap<u32, TextureObject>,
    /// The default textures of each target (name 0).
    pub(crate) defaults: [TextureObject; 4],
    /// The proxy textures' state, per target.
    pub(crate) proxies: [Proxy; 4],
    /// Bumped by every change that can change a textured frame: batches drawn under other
    /// texturing state are flushed before new primitives join.
    pub(crate) epoch: u64,
}

impl Default for TextureState {
    fn default() -> TextureState {
        TextureState {
            active: 0,
            client_active: 0,
            units: (0..MAX_TEXTURE_UNITS).map(|_| Unit::new()).collect(),
            objects: HashMap::new(),
            defaults: TexTarget::ALL.map(|t| TextureObject::new(Some(t))),
            proxies: Default::default(),
            epoch: 0,
        }
    }
}

impl TextureState {
    /// The active unit.
    pub(crate) fn unit(&self) -> &Unit {
        &self.units[self.active]
    }

    /// The active unit, for a change.
    pub(crate) fn unit_mut(&mut self) -> &mut Unit {
        self.epoch += 1;
        &mut self.units[self.active]
    }

    /// The object bound to `target` on unit `unit`.
    pub(crate) fn bound(&self, unit: usize, target: TexTarget) -> &TextureObject {
        let name = self.units[unit].bound[target.index()];
        if name == 0 {
            &self.defaults[target.index()]
        } else {
            self.objects.get(&name).unwrap_or(&self.defaults[target.index()])
        }
    }

    /// The object bound to `target` on the active unit, for a change.
    pub(crate) fn bound_mut(&mut self, target: TexTarget) -> &mut TextureObject {
        self.epoch += 1;
        let name = self.units[self.active].bound[target.index()];
        if name != 0
            && let Some(obj) = self.objects.get_mut(&name)
        {
            return obj;
        }
        &mut self.defaults[target.index()]
    }

    /// Whether any unit textures (has an enabled target).
    pub(crate) fn any_enabled(&self) -> bool {
        self.units.iter().any(|u| u.active_target().is_some())
    }
}

/// What a proxy texture's level records (GL 1.5 §3.8.11): the image a glTexImage with a proxy
/// target asked for, when it could be made.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ProxyLevel {
    /// Width, height, depth without the border.
    pub(crate) size: [u32; 3],
    pub(crate) border: u32,
    pub(crate) format: Format,
    pub(crate) internal_format: u32,
}

/// The levels of one proxy target.
#[derive(Clone, Debug, Default)]
pub(crate) struct Proxy {
    levels: Vec<Option<ProxyLevel>>,
}

impl Proxy {
    pub(crate) fn set(&mut self, level: usize, l: Option<ProxyLevel>) {
        if self.levels.len() <= level {
            self.levels.resize(level + 1, None);
        }
        self.levels[level] = l;
    }

    pub(crate) fn get(&self, level: usize) -> Option<ProxyLevel> {
        self.levels.get(level).copied().flatten()
    }
}

/// What glPushAttrib saves of texturing: GL_TEXTURE_BIT's per-unit environments, coordinate
/// generation, enables and bindings with the bound objects' parameters, and the active unit;
/// GL_ENABLE_BIT's per-unit enables; GL_CURRENT_BIT's current texture coordinates.
#[derive(Clone, Debug)]
pub(crate) struct SavedTexture {
    active: usize,
    units: Vec<SavedUnit>,
}

#[derive(Clone, Debug)]
struct SavedUnit {
    env: TexEnv,
    texgen: [TexGen; 4],
    enabled: [bool; 4],
    bound: [u32; 4],
    params: [TexParams; 4],
    current: [f32; 4],
}

impl TextureState {
    /// Everything the attribute groups can restore.
    pub(crate) fn save(&self) -> SavedTexture {
        let units = (0..self.units.len())
            .map(|u| {
                let unit = &self.units[u];
                SavedUnit {
                    env: unit.env,
                    texgen: unit.texgen,
                    enabled: unit.enabled,
                    bound: unit.bound,
                    params: TexTarget::ALL.map(|t| self.bound(u, t).params),
                    current: unit.current,
                }
            })
            .collect();
        SavedTexture { active: self.active, units }
    }

    /// Restores the groups asked for: GL_TEXTURE_BIT (`texture`), GL_ENABLE_BIT (`enable`),
    /// GL_CURRENT_BIT (`current`).
    pub(crate) fn restore(&mut self, saved: &SavedTexture, texture: bool, enable: bool, current: bool) {
        self.epoch += 1;
        for (u, s) in saved.units.iter().enumerate() {
            if texture {
                self.units[u].env = s.env;
                for (g, sg) in self.units[u].texgen.iter_mut().zip(&s.texgen) {
                    *g = TexGen { enabled: g.enabled, ..*sg };
                }
                self.units[u].bound = s.bound;
                for t in TexTarget::ALL {
                    let name = s.bound[t.index()];
                    let obj = if name == 0 { Some(&mut self.defaults[t.index()]) } else { self.objects.get_mut(&name) };
                    if let Some(obj) = obj {
                        obj.params = s.params[t.index()];
                        obj.complete = None;
                    }
                }
            }
            if texture || enable {
                self.units[u].enabled = s.enabled;
                for (g, sg) in self.units[u].texgen.iter_mut().zip(&s.texgen) {
                    g.enabled = sg.enabled;
                }
            }
            if current {
                self.units[u].current = s.current;
            }
        }
        if texture {
            self.active = saved.active;
        }
    }
}

/// Where a draw's vertices take their texture coordinates from.
#[derive(Clone, Copy, Debug)]
pub(crate) enum TexCoords<'a> {
    /// Every vertex has the units' current coordinates.
    Current,
    /// Vertex i has `table[i * MAX_TEXTURE_UNITS + unit]` (from glBegin/glEnd or arrays).
    PerVertex(&'a [[f32; 4]]),
}

impl TexCoords<'_> {
    /// Vertex `i`'s coordinates of `unit`, `None` for the current ones.
    pub(crate) fn get(&self, i: usize, unit: usize) -> Option<[f32; 4]> {
        match self {
            TexCoords::Current => None,
            TexCoords::PerVertex(t) => t.get(i * MAX_TEXTURE_UNITS + unit).copied(),
        }
    }
}
