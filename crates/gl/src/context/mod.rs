//! The GL state machine: [`Context`] holds OpenGL 1.x fixed-function state and turns commands
//! into vertices, lit colours and triangles for `illum_raster`.
//!
//! Every method behaves as its GL command does (OpenGL 2.1 specification): a bad argument
//! records a [`GlError`] for [`Context::get_error`] and changes nothing; nothing panics. While
//! a display list is being compiled, the commands that GL compiles are recorded (and executed
//! too in GL_COMPILE_AND_EXECUTE mode).
//!
//! The commands are grouped as the GL 1.5 specification orders them, one file a chapter or
//! section, each adding its part of `impl Context`: [`vertex`] (vertices, matrices, the draw),
//! [`lighting`], [`rasterization`], [`fragment`] (per-fragment operations and the framebuffer),
//! [`texture`] (texture objects, images, environments, coordinate generation, multitexture),
//! [`pixels`], [`lists`] (display lists, feedback, flush), [`arrays`] (vertex arrays and buffer
//! objects) and [`queries`] (enables, the attribute stack, glGet). This file holds the state
//! itself and what every command shares (errors, list capture).

mod arrays;
pub(crate) mod buffers;
mod fragment;
mod lighting;
mod lists;
mod pixels;
mod queries;
mod rasterization;
pub(crate) mod shared;
mod texture;
mod vertex;

pub(crate) use texture::TexCommand;
pub use texture::int_params;

use std::collections::HashSet;
use std::sync::Arc;

use illum_core::{Image, Mat4, Vec3, Vec4, transforms};
use illum_lighting::{LightingModel, Material, Viewer, prepare_lights};
use illum_raster::fragment::to_unorm8;
use illum_raster::pipeline::{Cull, DepthFunc, DrawState, Scissor, Viewport};
use illum_raster::{Buffers as FbBuffers, Rgba8Framebuffer};

use crate::arrays::{ArraySpec, ArraysSource, Buffers, ClientMemory, NoClientMemory};
use crate::assembly::{self, Kind};
use crate::consts::*;
use crate::enums::*;
use crate::error::{GlError, GlResult};
use crate::lighting::{LightId, LightState, MAX_LIGHTS, MaterialState};
use crate::lists::{Command, VertexRun};
use crate::matrix::{self, MatrixStack};
use crate::render::{self, FragmentStage, Layout, Lighting, Pending, VertexIn, VertexSource, VertexStage};

use crate::texturing::unpack::PixelStore;
use crate::texturing::{MAX_TEXTURE_UNITS, TexCoords, TextureState};
pub use fragment::FogParam;
use fragment::FragmentState;

/// GL_MAX_MODELVIEW_STACK_DEPTH and GL_MAX_PROJECTION_STACK_DEPTH (Mesa's values).
pub const MAX_MATRIX_STACK_DEPTH: usize = 32;
pub use crate::texturing::MAX_TEXTURE_STACK_DEPTH;
/// GL_MAX_LIST_NESTING: deeper glCallList calls are ignored.
pub const MAX_LIST_NESTING: usize = 64;
/// GL_MAX_VIEWPORT_DIMS, also the largest window.
pub const MAX_VIEWPORT_DIM: u32 = 16384;

/// Which buffers glClear clears.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ClearBuffers {
    /// GL_COLOR_BUFFER_BIT.
    pub color: bool,
    /// GL_DEPTH_BUFFER_BIT.
    pub depth: bool,
    /// GL_STENCIL_BUFFER_BIT (nothing to clear without a stencil buffer).
    pub stencil: bool,
}

impl ClearBuffers {
    /// The buffers of a glClear mask; GL_ACCUM_BUFFER_BIT is accepted (there is no
    /// accumulation buffer, GL_ACCUM_RED_BITS 0). `None` for other bits (GL_INVALID_VALUE).
    #[must_use]
    pub fn from_gl(mask: u32) -> Option<ClearBuffers> {
        let known = GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT | GL_ACCUM_BUFFER_BIT;
        (mask & !known == 0).then_some(ClearBuffers {
            color: mask & GL_COLOR_BUFFER_BIT != 0,
            depth: mask & GL_DEPTH_BUFFER_BIT != 0,
            stencil: mask & GL_STENCIL_BUFFER_BIT != 0,
        })
    }
}

/// The buffers a context's window has besides 8-bit red, green, blue and a depth buffer (GL's
/// visual, as glutInitDisplayMode or glXChooseVisual pick it).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Visual {
    /// Front and back buffers (GL_DOUBLEBUFFER).
    pub double: bool,
    /// 8 alpha bits (GL_ALPHA_BITS 8; otherwise 0, and alpha reads as 1).
    pub alpha: bool,
    /// An 8-bit stencil buffer (GL_STENCIL_BITS 8; otherwise 0).
    pub stencil: bool,
}

/// How glGet converts a state value to the type asked for (GL 2.1 §6.1.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValueKind {
    /// A flag: 0 or 1.
    Boolean,
    /// An integer or a count.
    Integer,
    /// An enumerant.
    Enum,
    /// A plain float: converted to integers by rounding.
    Float,
    /// A colour or depth in [0, 1]: converted to integers by mapping 1 to the largest integer.
    Normalized,
}

/// A state value as glGet returns it.
#[derive(Clone, Debug, PartialEq)]
pub struct StateValue {
    /// How it converts.
    pub kind: ValueKind,
    /// The values.
    pub values: Vec<f64>,
}

impl StateValue {
    fn new(kind: ValueKind, values: impl IntoIterator<Item = f64>) -> StateValue {
        StateValue { kind, values: values.into_iter().collect() }
    }

    /// As glGetIntegerv returns it.
    #[must_use]
    pub fn to_i32(&self) -> Vec<i32> {
        self.values
            .iter()
            .map(|&v| match self.kind {
                ValueKind::Normalized => ((4_294_967_295.0 * v.clamp(-1.0, 1.0) - 1.0) / 2.0) as i32,
                ValueKind::Float => v.round() as i32,
                _ => v as i32,
            })
            .collect()
    }

    /// As glGetBooleanv returns it.
    #[must_use]
    pub fn to_bool(&self) -> Vec<bool> {
        self.values.iter().map(|&v| v != 0.0).collect()
    }
}

/// A display list being compiled.
#[derive(Debug)]
struct Compiling {
    name: u32,
    mode: ListMode,
    commands: Vec<Command>,
}

/// The vertex arrays.
#[derive(Clone, Copy, Debug)]
struct ClientArrays {
    vertex: ArraySpec,
    normal: ArraySpec,
    color: ArraySpec,
    secondary: ArraySpec,
    fog: ArraySpec,
    /// Enable flags of the arrays that are remembered only.
    index: bool,
    edge_flag: bool,
}

/// An OpenGL 1.x fixed-function rendering context with its own framebuffer.
///
/// ```
/// use illum_gl::{Capability, ClearBuffers, Context, LightId, LightParam, Primitive};
/// let mut gl = Context::new(16, 16);
/// gl.enable(Capability::Lighting);
/// gl.enable(Capability::Light0);
/// gl.light(LightId::LIGHT0, LightParam::Position, &[0.0, 0.0, 1.0, 0.0]);
/// gl.clear(ClearBuffers { color: true, depth: true, stencil: false });
/// gl.begin(Primitive::Quads);
/// gl.normal(0.0, 0.0, 1.0);
/// for (x, y) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
///     gl.vertex(x, y, 0.0, 1.0);
/// }
/// gl.end();
/// // GL's defaults: 0.2·0.2 ambient + 0.8·1 diffuse = 0.84 → 214 in the 8-bit colour buffer.
/// let image = gl.image();
/// assert_eq!(illum_core::color::to_unorm8(image.get(8, 8).r), 214);
/// assert_eq!(gl.get_error(), None);
/// ```
#[derive(Debug)]
pub struct Context {
    fb: Rgba8Framebuffer,
    error: Option<GlError>,
    double_buffered: bool,
    /// The drawable's other colour buffers and glDrawBuffer/glReadBuffer.
    colour: buffers::ColourBuffers,

    matrix_mode: MatrixMode,
    modelview: MatrixStack,
    projection: MatrixStack,
    viewport: Viewport,
    depth_range: (f64, f64),

    enabled: HashSet<Capability>,
    lights: [LightState; MAX_LIGHTS],
    model_ambient: [f32; 4],
    local_viewer: bool,
    two_side: bool,
    separate_specular: bool,
    materials: [MaterialState; 2],
    color_material_face: Face,
    color_material_mode: ColorMaterialMode,

    shade_model: ShadeModel,
    front_face: FrontFace,
    cull_face: Face,
    polygon_mode: [PolygonMode; 2],
    depth_func: DepthFunc,
    depth_mask: bool,
    clear_color: [f32; 4],
    clear_depth: f64,
    line_width: f32,
    point_size: f32,

    current_color: [f32; 4],
    current_normal: Vec3,
    current_secondary: [f32; 3],
    current_fog_coord: f32,
    /// Per-fragment operations, fog, masks, clear values and hints.
    frag: FragmentState,

    /// The primitive between glBegin and glEnd, its vertices and their material snapshots.
    begin: Option<Primitive>,
    vertices: Vec<VertexIn>,
    snapshots: Vec<[MaterialState; 2]>,

    /// Display lists and reserved list names, shared with the contexts made to share them.
    shared: shared::SharedObjects,
    compiling: Option<Compiling>,
    list_base: u32,
    list_depth: usize,

    arrays: ClientArrays,
    buffers: Buffers,
    array_buffer: u32,
    element_buffer: u32,
    /// glPixelStore's pack and unpack state.
    pack: PixelStore,
    unpack: PixelStore,
    /// Texture objects, units, environments, coordinate generation (crate::texturing).
    tex: TextureState,
    /// Between glBegin and glEnd with texturing on: each vertex's texture coordinates of every
    /// unit ([`MAX_TEXTURE_UNITS`] per vertex), beside `vertices`.
    vertex_tex: Vec<[f32; 4]>,
    /// Whether the open glBegin records `vertex_tex` (some unit has a texture target enabled).
    textured_begin: bool,

    pending: Pending,
    render_mode: RenderMode,
    feedback: Option<Feedback>,
    attrib_stack: Vec<Attribs>,
    client_attrib_stack: Vec<ClientAttribs>,
}

/// GL_MAX_ATTRIB_STACK_DEPTH.
pub const MAX_ATTRIB_STACK_DEPTH: usize = 16;
/// GL_MAX_CLIENT_ATTRIB_STACK_DEPTH.
pub const MAX_CLIENT_ATTRIB_STACK_DEPTH: usize = 16;

/// What glPushClientAttrib saved: the client state groups of its mask (GL 1.5 §6.1.14, Table 6.7
/// and the vertex array tables).
#[derive(Clone, Debug)]
struct ClientAttribs {
    /// GL_CLIENT_VERTEX_ARRAY_BIT: the arrays, their enables and the buffer bindings.
    arrays: Option<SavedArrays>,
    /// GL_CLIENT_PIXEL_STORE_BIT: the pack and unpack state.
    pixel_store: Option<(PixelStore, PixelStore)>,
}

/// What GL_CLIENT_VERTEX_ARRAY_BIT saves.
#[derive(Clone, Debug)]
struct SavedArrays {
    arrays: ClientArrays,
    array_buffer: u32,
    element_buffer: u32,
    /// Every unit's texture coordinate array, and glClientActiveTexture's unit.
    texcoord: [crate::arrays::ArraySpec; MAX_TEXTURE_UNITS],
    client_active: usize,
}

/// The attribute groups of glPushAttrib (GL 2.1 Table 6.3 and following) that this context
/// keeps. Other bits of a mask are accepted and have nothing to save.
pub mod attrib {
    /// GL_CURRENT_BIT: current colour and normal.
    pub const CURRENT: u32 = 0x0000_0001;
    /// GL_POINT_BIT: point size.
    pub const POINT: u32 = 0x0000_0002;
    /// GL_LINE_BIT: line width.
    pub const LINE: u32 = 0x0000_0004;
    /// GL_POLYGON_BIT: culling, front face, polygon mode.
    pub const POLYGON: u32 = 0x0000_0008;
    /// GL_LIGHTING_BIT: lights, light model, materials, colour material, shade model.
    pub const LIGHTING: u32 = 0x0000_0040;
    /// GL_DEPTH_BUFFER_BIT: depth test, function, clear value and mask.
    pub const DEPTH_BUFFER: u32 = 0x0000_0100;
    /// GL_VIEWPORT_BIT: viewport and depth range.
    pub const VIEWPORT: u32 = 0x0000_0800;
    /// GL_TRANSFORM_BIT: matrix mode, GL_NORMALIZE, GL_RESCALE_NORMAL.
    pub const TRANSFORM: u32 = 0x0000_1000;
    /// GL_ENABLE_BIT: every capability.
    pub const ENABLE: u32 = 0x0000_2000;
    /// GL_COLOR_BUFFER_BIT: the alpha test, blending, dithering, the logic op, the colour and
    /// index write masks and clear values (and their enables).
    pub const COLOR_BUFFER: u32 = 0x0000_4000;
    /// GL_LIST_BIT: list base.
    pub const LIST: u32 = 0x0002_0000;
    /// GL_FOG_BIT: fog's parameters (and GL_FOG).
    pub const FOG: u32 = 0x0000_0080;
    /// GL_ACCUM_BUFFER_BIT: the accumulation clear value.
    pub const ACCUM_BUFFER: u32 = 0x0000_0200;
    /// GL_STENCIL_BUFFER_BIT: the stencil test's function, operations, masks and clear value
    /// (and GL_STENCIL_TEST).
    pub const STENCIL_BUFFER: u32 = 0x0000_0400;
    /// GL_HINT_BIT: every hint.
    pub const HINT: u32 = 0x0000_8000;
    /// GL_SCISSOR_BIT: the scissor box (and GL_SCISSOR_TEST).
    pub const SCISSOR: u32 = 0x0008_0000;
    /// GL_MULTISAMPLE_BIT: the sample coverage value and invert (and the multisample enables).
    pub const MULTISAMPLE: u32 = 0x2000_0000;
    /// GL_TEXTURE_BIT: every unit's environment, coordinate generation, enables and bindings,
    /// the bound textures' parameters, and the active unit.
    pub const TEXTURE: u32 = 0x0004_0000;
}

/// What glPushAttrib saved.
#[derive(Clone, Debug)]
struct Attribs {
    mask: u32,
    enabled: HashSet<Capability>,
    current_color: [f32; 4],
    current_normal: Vec3,
    point_size: f32,
    line_width: f32,
    cull_face: Face,
    front_face: FrontFace,
    polygon_mode: [PolygonMode; 2],
    lights: [LightState; MAX_LIGHTS],
    model_ambient: [f32; 4],
    local_viewer: bool,
    two_side: bool,
    separate_specular: bool,
    materials: [MaterialState; 2],
    color_material_face: Face,
    color_material_mode: ColorMaterialMode,
    shade_model: ShadeModel,
    depth_func: DepthFunc,
    depth_mask: bool,
    clear_depth: f64,
    viewport: Viewport,
    depth_range: (f64, f64),
    matrix_mode: MatrixMode,
    clear_color: [f32; 4],
    list_base: u32,
    current_secondary: [f32; 3],
    current_fog_coord: f32,
    frag: FragmentState,
    texture: crate::texturing::SavedTexture,
}

/// The capabilities each attribute group saves besides GL_ENABLE_BIT.
fn group_capabilities(group: u32) -> &'static [Capability] {
    use Capability as C;
    match group {
        attrib::POLYGON => &[
            C::CullFace,
            C::PolygonSmooth,
            C::PolygonStipple,
            C::PolygonOffsetFill,
            C::PolygonOffsetLine,
            C::PolygonOffsetPoint,
        ],
        attrib::LIGHTING => &[
            C::Lighting,
            C::ColorMaterial,
            C::Light0,
            C::Light1,
            C::Light2,
            C::Light3,
            C::Light4,
            C::Light5,
            C::Light6,
            C::Light7,
        ],
        attrib::DEPTH_BUFFER => &[C::DepthTest],
        attrib::TRANSFORM => &[C::Normalize, C::RescaleNormal],
        attrib::COLOR_BUFFER => &[C::Blend, C::Dither, C::ColorLogicOp, C::IndexLogicOp, C::AlphaTest],
        attrib::STENCIL_BUFFER => &[C::StencilTest],
        attrib::FOG => &[C::Fog],
        attrib::SCISSOR => &[C::ScissorTest],
        attrib::MULTISAMPLE => &[C::Multisample, C::SampleAlphaToCoverage, C::SampleAlphaToOne, C::SampleCoverage],
        attrib::POINT => &[C::PointSmooth],
        attrib::LINE => &[C::LineSmooth, C::LineStipple],
        _ => &[],
    }
}

/// The feedback buffer (glFeedbackBuffer) and what feedback mode has written to it.
#[derive(Debug)]
struct Feedback {
    ty: FeedbackType,
    capacity: usize,
    address: usize,
    values: Vec<f32>,
    overflow: bool,
}

impl Feedback {
    fn push(&mut self, v: &[f32]) {
        if self.values.len() + v.len() > self.capacity {
            self.overflow = true;
            let room = self.capacity - self.values.len();
            self.values.extend_from_slice(&v[..room]);
        } else {
            self.values.extend_from_slice(v);
        }
    }
}

impl Context {
    /// A context with GL's initial state and a `width × height` framebuffer (black, depth 1),
    /// the viewport covering it, as when a context is first made current on a window.
    #[must_use]
    pub fn new(width: u32, height: u32) -> Context {
        Context::with_visual(width, height, Visual::default())
    }

    /// [`Context::new`] for a window with the buffers of `visual`.
    #[must_use]
    pub fn with_visual(width: u32, height: u32, visual: Visual) -> Context {
        let (width, height) = (width.clamp(1, MAX_VIEWPORT_DIM), height.clamp(1, MAX_VIEWPORT_DIM));
        let mut enabled = HashSet::new();
        enabled.insert(Capability::Dither);
        enabled.insert(Capability::Multisample);
        Context {
            fb: Rgba8Framebuffer::new(width, height, FbBuffers { alpha: visual.alpha, stencil: visual.stencil }),
            error: None,
            double_buffered: visual.double,
            colour: buffers::ColourBuffers::new(visual.double),
            matrix_mode: MatrixMode::Modelview,
            modelview: MatrixStack::new(MAX_MATRIX_STACK_DEPTH),
            projection: MatrixStack::new(MAX_MATRIX_STACK_DEPTH),
            viewport: Viewport { x: 0, y: 0, width, height },
            depth_range: (0.0, 1.0),
            enabled,
            lights: std::array::from_fn(LightState::default_for),
            model_ambient: [0.2, 0.2, 0.2, 1.0],
            local_viewer: false,
            two_side: false,
            separate_specular: false,
            materials: [MaterialState::default(); 2],
            color_material_face: Face::FrontAndBack,
            color_material_mode: ColorMaterialMode::AmbientAndDiffuse,
            shade_model: ShadeModel::Smooth,
            front_face: FrontFace::Ccw,
            cull_face: Face::Back,
            polygon_mode: [PolygonMode::Fill; 2],
            depth_func: DepthFunc::Less,
            depth_mask: true,
            clear_color: [0.0; 4],
            clear_depth: 1.0,
            line_width: 1.0,
            point_size: 1.0,
            current_color: [1.0; 4],
            current_normal: Vec3::Z,
            current_secondary: [0.0; 3],
            current_fog_coord: 0.0,
            frag: FragmentState::new(width, height),
            begin: None,
            vertices: Vec::new(),
            snapshots: Vec::new(),
            shared: shared::SharedObjects::default(),
            compiling: None,
            list_base: 0,
            list_depth: 0,
            arrays: ClientArrays {
                vertex: ArraySpec::new(4),
                normal: ArraySpec::new(3),
                color: ArraySpec::new(4),
                secondary: ArraySpec::new(3),
                fog: ArraySpec::new(1),
                index: false,
                edge_flag: false,
            },
            buffers: Buffers::default(),
            array_buffer: 0,
            element_buffer: 0,
            pack: PixelStore::default(),
            unpack: PixelStore::default(),
            tex: TextureState::default(),
            vertex_tex: Vec::new(),
            textured_begin: false,
            pending: Pending::default(),
            render_mode: RenderMode::Render,
            feedback: None,
            attrib_stack: Vec::new(),
            client_attrib_stack: Vec::new(),
        }
    }

    /// The framebuffer's width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.fb.width
    }

    /// The framebuffer's height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.fb.height
    }

    /// Gives the framebuffer a new size (a window resize): its contents are cleared to black and
    /// depth 1; the viewport is left as it is, as GL leaves it to the reshape callback.
    pub fn resize(&mut self, width: u32, height: u32) {
        self.pending.flush(&mut self.fb);
        let (width, height) = (width.clamp(1, MAX_VIEWPORT_DIM), height.clamp(1, MAX_VIEWPORT_DIM));
        self.fb = Rgba8Framebuffer::new(width, height, self.fb.buffers());
        self.colour.resized();
    }

    /// The colour buffer after drawing everything pending: 8-bit RGBA, bottom row first (alpha
    /// 255 throughout without an alpha buffer), with its width and height.
    pub fn color_rgba8(&mut self) -> (&[[u8; 4]], u32, u32) {
        self.pending.flush(&mut self.fb);
        (&self.fb.color, self.fb.width, self.fb.height)
    }

    /// The buffers the window has.
    #[must_use]
    pub fn visual(&self) -> Visual {
        Visual { double: self.double_buffered, alpha: self.fb.alpha, stencil: !self.fb.stencil.is_empty() }
    }

    /// Makes the context's drawables double-buffered or not (what GL_DOUBLEBUFFER reports; the
    /// draw and read buffers start as GL_BACK or GL_FRONT accordingly).
    pub fn set_double_buffered(&mut self, double: bool) {
        self.pending.flush(&mut self.fb);
        self.double_buffered = double;
        self.colour = buffers::ColourBuffers::new(double);
    }

    /// glGetError: the first error recorded since the last call, and clears it.
    pub fn get_error(&mut self) -> Option<GlError> {
        self.error.take()
    }

    /// Records `e` for glGetError unless an earlier error is still unread (GL 2.1 §2.5).
    pub fn record_error(&mut self, e: GlError) {
        if self.error.is_none() {
            self.error = Some(e);
        }
    }

    fn check<T>(&mut self, r: GlResult<T>) -> Option<T> {
        r.map_err(|e| self.record_error(e)).ok()
    }

    /// Records `make()` into the list being compiled; true if the command must not run now
    /// (GL_COMPILE). Commands replayed from a list are never recorded again.
    #[inline]
    fn capture(&mut self, make: impl FnOnce() -> Command) -> bool {
        if self.list_depth > 0 {
            return false;
        }
        match &mut self.compiling {
            Some(c) => {
                c.commands.push(make());
                c.mode == ListMode::Compile
            }
            None => false,
        }
    }

    /// True (and GL_INVALID_OPERATION recorded) between glBegin and glEnd, where most commands
    /// are not allowed.
    fn inside_begin(&mut self) -> bool {
        if self.begin.is_some() {
            self.record_error(GlError::InvalidOperation);
            return true;
        }
        false
    }

    /// Records `cmd` or, when it must run now, checks that no glBegin is open.
    fn state_command(&mut self, make: impl FnOnce() -> Command) -> bool {
        if self.capture(make) {
            return false;
        }
        !self.inside_begin()
    }
}

/// The capabilities GL_LIGHT0 … GL_LIGHT7 in order.
const LIGHTS: [Capability; MAX_LIGHTS] = [
    Capability::Light0,
    Capability::Light1,
    Capability::Light2,
    Capability::Light3,
    Capability::Light4,
    Capability::Light5,
    Capability::Light6,
    Capability::Light7,
];

#[cfg(test)]
mod tests {
    use super::*;
    use illum_core::color::to_unorm8;

    fn rgb8(image: &Image, x: u32, y: u32) -> [u8; 3] {
        image.get(x, y).to_array().map(to_unorm8)
    }

    fn quad(gl: &mut Context, colors: [[f32; 3]; 4]) {
        gl.begin(Primitive::Quads);
        for (c, (x, y)) in colors.iter().zip([(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]) {
            gl.color(c[0], c[1], c[2], 1.0);
            gl.vertex(x, y, 0.0, 1.0);
        }
        gl.end();
    }

    #[test]
    fn errors_are_recorded_once_and_cleared_by_get_error() {
        let mut gl = Context::new(4, 4);
        gl.end();
        assert_eq!(gl.get_error(), Some(GlError::InvalidOperation));
        assert_eq!(gl.get_error(), None);
        gl.begin(Primitive::Triangles);
        gl.begin(Primitive::Triangles);
        gl.frustum(-1.0, 1.0, -1.0, 1.0, 0.0, 1.0); // also an error, but the first one stays
        gl.end();
        assert_eq!(gl.get_error(), Some(GlError::InvalidOperation));
        gl.frustum(-1.0, 1.0, -1.0, 1.0, 0.0, 1.0);
        assert_eq!(gl.get_error(), Some(GlError::InvalidValue));
        assert_eq!(gl.get(GL_PROJECTION_MATRIX).expect("valid").values[0], 1.0, "nothing was multiplied");
        gl.viewport(0, 0, -1, 4);
        assert_eq!(gl.get_error(), Some(GlError::InvalidValue));
        assert_eq!(gl.get(0xFFFF), Err(GlError::InvalidEnum));
        assert_eq!(gl.get_error(), Some(GlError::InvalidEnum));
        gl.pop_matrix();
        assert_eq!(gl.get_error(), Some(GlError::StackUnderflow));
    }

    #[test]
    fn a_light_position_is_taken_through_the_modelview_of_the_call() {
        let mut gl = Context::new(4, 4);
        gl.translate(0.0, 0.0, -5.0);
        gl.light(LightId::LIGHT1, LightParam::Position, &[1.0, 2.0, 3.0, 1.0]);
        gl.load_identity();
        assert_eq!(gl.get_light(LightId::LIGHT1, LightParam::Position), [1.0, 2.0, -2.0, 1.0]);
        gl.rotate(90.0, 0.0, 0.0, 1.0);
        gl.light(LightId::LIGHT1, LightParam::SpotDirection, &[1.0, 0.0, 0.0]);
        let d = gl.get_light(LightId::LIGHT1, LightParam::SpotDirection);
        assert!(d[0].abs() < 1e-6 && (d[1] - 1.0).abs() < 1e-6 && d[2] == 0.0);
        gl.light(LightId::LIGHT1, LightParam::SpotCutoff, &[91.0]);
        assert_eq!(gl.get_error(), Some(GlError::InvalidValue));
        assert_eq!(gl.get_light(LightId::LIGHT1, LightParam::SpotCutoff), [180.0]);
    }

    #[test]
    fn flat_quads_take_the_last_vertex_and_smooth_quads_split_at_v0_v2() {
        let mut gl = Context::new(16, 16);
        gl.shade_model(ShadeModel::Flat);
        quad(&mut gl, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 1.0, 0.0]]);
        let image = gl.image();
        assert_eq!(rgb8(&image, 2, 2), [255, 255, 0]);
        assert_eq!(rgb8(&image, 13, 13), [255, 255, 0]);
        // Smooth: with the diagonal v0–v2, the corner at v1 (bottom right) is pure v1 near it and
        // the far corner's colour (v3) does not reach it.
        gl.shade_model(ShadeModel::Smooth);
        quad(&mut gl, [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]);
        let image = gl.image();
        let near_v1 = rgb8(&image, 14, 14); // image rows run top down: the bottom right corner
        assert_eq!(near_v1[0], 0, "v3's red does not cross the v0–v2 diagonal");
        assert!(near_v1[1] > 150);
    }

    #[test]
    fn polygons_provoke_with_their_first_vertex() {
        let mut gl = Context::new(8, 8);
        gl.shade_model(ShadeModel::Flat);
        gl.begin(Primitive::Polygon);
        for (c, (x, y)) in [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 1.0, 1.0]].iter().zip([
            (-1.0, -1.0),
            (1.0, -1.0),
            (1.0, 1.0),
            (-1.0, 1.0),
        ]) {
            gl.color(c[0], c[1], c[2], 1.0);
            gl.vertex(x, y, 0.0, 1.0);
        }
        gl.end();
        assert_eq!(rgb8(&gl.image(), 4, 4), [0, 255, 0]);
    }

    #[test]
    fn huge_list_ranges_are_reserved_and_freed_at_once() {
        // glGenLists(INT_MAX) used to create 2^31 empty lists one by one (a fuzz finding).
        let mut gl = Context::new(8, 8);
        let a = gl.gen_lists(3);
        assert_eq!(a, 1);
        let big = gl.gen_lists(i32::MAX);
        assert_eq!(big, 4, "the next free names");
        assert!(gl.is_list(big) && gl.is_list(big + (i32::MAX as u32 - 1)) && !gl.is_list(big + i32::MAX as u32));
        assert_eq!(gl.gen_lists(i32::MAX), 0, "no room for a second such range");
        assert_eq!(gl.get_error(), None, "running out of names is not an error");
        // Delete the middle of the big range: names either side stay reserved.
        gl.delete_lists(10, 5);
        assert!(gl.is_list(9) && !gl.is_list(10) && !gl.is_list(14) && gl.is_list(15));
        assert_eq!(gl.gen_lists(5), 10, "the hole is found again");
        assert_eq!(gl.gen_lists(1), big + i32::MAX as u32, "then the names after the big range");
        gl.delete_lists(1, i32::MAX);
        assert!(!gl.is_list(1) && !gl.is_list(i32::MAX as u32) && gl.is_list(i32::MAX as u32 + 1));
        // A reserved name is an empty list until defined, and a defined one is deleted with it.
        gl.new_list(3, ListMode::Compile);
        gl.translate(1.0, 0.0, 0.0);
        gl.end_list();
        assert!(gl.is_list(3));
        gl.call_list(4);
        gl.call_list(3);
        assert_eq!(gl.get(GL_MODELVIEW_MATRIX).expect("valid").values[12], 1.0);
        gl.delete_lists(3, 1);
        assert!(!gl.is_list(3));
        assert_eq!(gl.gen_lists(2), 1, "names 1 and 2 are free again");
        gl.delete_lists(0, 0);
        assert_eq!(gl.get_error(), None);
    }

    #[test]
    fn display_lists_record_replay_and_nest() {
        let mut gl = Context::new(8, 8);
        let base = gl.gen_lists(2);
        assert_eq!(gl.gen_lists(1), base + 2, "names are consecutive and reserved");
        gl.new_list(base, ListMode::Compile);
        gl.translate(0.5, 0.0, 0.0);
        gl.end_list();
        assert_eq!(gl.get(GL_MODELVIEW_MATRIX).expect("valid").values[12], 0.0, "compiled, not run");
        gl.new_list(base + 1, ListMode::CompileAndExecute);
        gl.call_list(base);
        gl.call_list(base);
        gl.end_list();
        assert_eq!(gl.get(GL_MODELVIEW_MATRIX).expect("valid").values[12], 1.0);
        gl.load_identity();
        gl.call_list(base + 1);
        assert_eq!(gl.get(GL_MODELVIEW_MATRIX).expect("valid").values[12], 1.0);
        gl.new_list(base, ListMode::Compile);
        gl.new_list(base, ListMode::Compile);
        assert_eq!(gl.get_error(), Some(GlError::InvalidOperation));
        gl.end_list();
        gl.delete_lists(base, 2);
        assert!(!gl.is_list(base) && !gl.is_list(base + 1));
        gl.call_list(base); // undefined: nothing happens
        assert_eq!(gl.get_error(), None);
    }

    #[test]
    fn feedback_reports_window_positions_and_the_diffuse_alpha() {
        let mut gl = Context::new(10, 10);
        gl.enable(Capability::Lighting);
        gl.enable(Capability::Light0);
        gl.material(Face::Front, MaterialParam::Diffuse, &[0.5, 0.5, 0.5, 0.25]);
        gl.feedback_buffer(64, FeedbackType::ThreeDColor, 0);
        gl.render_mode(RenderMode::Feedback);
        gl.begin(Primitive::Triangles);
        gl.normal(0.0, 0.0, 1.0);
        gl.vertex(-1.0, -1.0, 0.0, 1.0);
        gl.vertex(1.0, -1.0, 0.0, 1.0);
        gl.vertex(0.0, 1.0, 0.0, 1.0);
        gl.end();
        let (_, values) = gl.feedback_output().expect("in feedback mode");
        let values = values.to_vec();
        assert_eq!(gl.render_mode(RenderMode::Render), 2 + 3 * 7);
        assert_eq!(values[..2], [GL_POLYGON_TOKEN as f32, 3.0]);
        assert_eq!(values[2..5], [0.0, 0.0, 0.5]);
        assert_eq!(values[8], 0.25, "alpha is the diffuse alpha");
        assert_eq!(rgb8(&gl.image(), 5, 5), [0, 0, 0], "nothing was drawn");
        gl.render_mode(RenderMode::Feedback);
        gl.feedback_buffer(4, FeedbackType::ThreeD, 0);
        assert_eq!(gl.get_error(), Some(GlError::InvalidOperation));
    }

    #[test]
    fn push_and_pop_attrib_restore_the_chosen_groups() {
        let mut gl = Context::new(4, 4);
        gl.push_attrib(attrib::LIGHTING | attrib::ENABLE);
        gl.enable(Capability::Lighting);
        gl.enable(Capability::DepthTest);
        gl.shade_model(ShadeModel::Flat);
        gl.light(LightId::LIGHT0, LightParam::Diffuse, &[0.5, 0.0, 0.0, 1.0]);
        gl.clear_color(1.0, 0.0, 0.0, 1.0);
        gl.pop_attrib();
        assert!(!gl.is_enabled(Capability::Lighting) && !gl.is_enabled(Capability::DepthTest));
        assert_eq!(gl.get(GL_SHADE_MODEL).expect("valid").values, [f64::from(GL_SMOOTH)]);
        assert_eq!(gl.get_light(LightId::LIGHT0, LightParam::Diffuse), [1.0; 4]);
        assert_eq!(gl.get(GL_COLOR_CLEAR_VALUE).expect("valid").values[0], 1.0, "not in the groups pushed");
        gl.pop_attrib();
        assert_eq!(gl.get_error(), Some(GlError::StackUnderflow));
    }

    #[test]
    fn colour_material_takes_the_current_colour_when_enabled() {
        // GL 2.1 §2.14.3: while enabled, the tracked parameters always follow the current colour,
        // so enabling it copies the colour even with no glColor after the glEnable.
        let mut gl = Context::new(4, 4);
        gl.color(0.1, 0.2, 0.3, 0.4);
        gl.material(Face::FrontAndBack, MaterialParam::Diffuse, &[0.9, 0.9, 0.9, 1.0]);
        gl.enable(Capability::ColorMaterial);
        assert_eq!(gl.get_material(Face::Front, MaterialParam::Diffuse), [0.1, 0.2, 0.3, 0.4]);
        gl.material(Face::Front, MaterialParam::Diffuse, &[0.7, 0.7, 0.7, 1.0]);
        assert_eq!(
            gl.get_material(Face::Front, MaterialParam::Diffuse),
            [0.1, 0.2, 0.3, 0.4],
            "tracked: glMaterial has no lasting effect"
        );
        gl.disable(Capability::ColorMaterial);
        gl.color(1.0, 1.0, 1.0, 1.0);
        assert_eq!(gl.get_material(Face::Back, MaterialParam::Ambient), [0.1, 0.2, 0.3, 0.4], "keeps the last colour");
    }

    #[test]
    fn two_sided_lighting_lights_back_faces_with_the_back_material() {
        let mut gl = Context::new(8, 8);
        gl.enable(Capability::Lighting);
        gl.enable(Capability::Light0);
        gl.light_model(LightModelParam::TwoSide, &[1.0]);
        gl.material(Face::Back, MaterialParam::Diffuse, &[0.0, 1.0, 0.0, 1.0]);
        gl.material(Face::Back, MaterialParam::Ambient, &[0.0, 0.0, 0.0, 1.0]);
        // Clockwise in the window: a back face; its normal points away, −n towards the light.
        gl.begin(Primitive::Triangles);
        gl.normal(0.0, 0.0, -1.0);
        gl.vertex(-1.0, -1.0, 0.0, 1.0);
        gl.vertex(-1.0, 1.0, 0.0, 1.0);
        gl.vertex(1.0, -1.0, 0.0, 1.0);
        gl.end();
        assert_eq!(rgb8(&gl.image(), 2, 5), [0, 255, 0]);
    }

    #[test]
    fn arrays_from_buffer_objects_draw_like_immediate_mode() {
        let triangle = |gl: &mut Context| {
            gl.begin(Primitive::Triangles);
            for (x, y) in [(-1.0f32, -1.0f32), (1.0, -1.0), (0.0, 1.0)] {
                gl.vertex(x, y, 0.0, 1.0);
            }
            gl.end();
        };
        let mut immediate = Context::new(8, 8);
        triangle(&mut immediate);
        let mut arrays = Context::new(8, 8);
        let name = arrays.gen_buffers(1)[0];
        arrays.bind_buffer(BufferTarget::Array, name);
        let data: Vec<u8> = [-1.0f32, -1.0, 1.0, -1.0, 0.0, 1.0].iter().flat_map(|v| v.to_ne_bytes()).collect();
        arrays.buffer_data(BufferTarget::Array, data.len() as isize, Some(&data));
        arrays.vertex_pointer(2, DataType::Float, 0, 0);
        arrays.client_state(ClientArray::Vertex, true);
        arrays.draw_arrays(Primitive::Triangles, 0, 3);
        assert_eq!(arrays.get_error(), None);
        assert_eq!(arrays.image(), immediate.image());
        arrays.draw_arrays(Primitive::Triangles, 0, 4);
        assert_eq!(arrays.get_error(), Some(GlError::InvalidOperation), "past the end of the buffer");
        arrays.bind_buffer(BufferTarget::Array, 0);
        arrays.vertex_pointer(2, DataType::Float, 0, 64);
        arrays.draw_arrays(Primitive::Triangles, 0, 3);
        assert_eq!(arrays.get_error(), Some(GlError::InvalidOperation), "no client memory in the Rust API");
        // Compiled into a list: a range past the end is refused at once, not element by element
        // (glDrawArrays(…, INT_MAX) took minutes, a fuzz finding), and the list draws nothing.
        arrays.bind_buffer(BufferTarget::Array, name);
        arrays.vertex_pointer(2, DataType::Float, 0, 0);
        let list = arrays.gen_lists(1);
        arrays.new_list(list, ListMode::Compile);
        arrays.draw_arrays(Primitive::Triangles, 0, i32::MAX);
        assert_eq!(arrays.get_error(), Some(GlError::InvalidOperation));
        arrays.draw_arrays(Primitive::Triangles, 0, 3);
        arrays.end_list();
        assert_eq!(arrays.get_error(), None);
        arrays.clear(ClearBuffers { color: true, depth: true, stencil: false });
        arrays.call_list(list);
        assert_eq!(arrays.image(), immediate.image(), "the valid draw was compiled, the bad one not");
    }

    #[test]
    fn read_pixels_packs_rows_to_the_alignment() {
        let mut gl = Context::new(3, 2);
        gl.clear_color(1.0, 0.5, 0.0, 1.0);
        gl.clear(ClearBuffers { color: true, ..ClearBuffers::default() });
        let rgb = gl.read_pixels(0, 0, 3, 2, PixelFormat::Rgb, DataType::UnsignedByte);
        assert_eq!(rgb.len(), 12 + 9, "9 bytes a row padded to 12; nothing after the last row's pixels");
        assert_eq!(rgb[..3], [255, 128, 0]);
        gl.pixel_store(GL_PACK_ALIGNMENT, 1);
        let rgba = gl.read_pixels(2, 1, 2, 1, PixelFormat::Rgba, DataType::UnsignedByte);
        assert_eq!(rgba, [255, 128, 0, 255, 0, 0, 0, 0], "outside the window reads as 0");
        gl.pixel_store(GL_PACK_ALIGNMENT, 3);
        assert_eq!(gl.get_error(), Some(GlError::InvalidValue));
    }

    #[test]
    fn read_pixels_into_writes_only_the_pixels_of_the_pack_layout() {
        let mut gl = Context::new(2, 2);
        gl.clear_color(1.0, 0.0, 0.0, 1.0);
        gl.clear(ClearBuffers { color: true, depth: false, stencil: false });
        gl.pixel_store(GL_PACK_ALIGNMENT, 1);
        gl.pixel_store(GL_PACK_ROW_LENGTH, 3);
        gl.pixel_store(GL_PACK_SKIP_PIXELS, 1);
        let len = gl.read_pixels_len(2, 2, PixelFormat::Rgb, DataType::UnsignedByte).expect("valid");
        assert_eq!(len, 9 + 9, "a row of 3 pixels, then the last row's 1 skipped and 2 read");
        let mut out = vec![7u8; len];
        assert!(gl.read_pixels_into(0, 0, 2, 2, PixelFormat::Rgb, DataType::UnsignedByte, &mut out));
        assert_eq!(out[..9], [7, 7, 7, 255, 0, 0, 255, 0, 0], "the skipped pixel is left alone");
        assert_eq!(out[9..12], [7, 7, 7]);
        assert!(!gl.read_pixels_into(0, 0, 2, 2, PixelFormat::Rgb, DataType::UnsignedByte, &mut out[..4]));
        assert_eq!(gl.get_error(), Some(GlError::InvalidOperation), "too small a buffer");
    }

    #[test]
    fn get_converts_colours_to_integers_by_scaling() {
        let mut gl = Context::new(4, 4);
        gl.clear_color(1.0, 0.0, 0.5, 1.0);
        let v = gl.get(GL_COLOR_CLEAR_VALUE).expect("valid");
        assert_eq!(v.to_i32()[..2], [i32::MAX, 0]);
        assert_eq!(gl.get(GL_VIEWPORT).expect("valid").to_i32(), [0, 0, 4, 4]);
        assert_eq!(gl.get(GL_LIGHTING).expect("valid").to_bool(), [false]);
    }
}
