//! The GL state machine: [`Context`] holds OpenGL 1.x fixed-function state and turns commands
//! into vertices, lit colours and triangles for `illum_raster`.
//!
//! Every method behaves as its GL command does (OpenGL 2.1 specification): a bad argument
//! records a [`GlError`] for [`Context::get_error`] and changes nothing; nothing panics. While
//! a display list is being compiled, the commands that GL compiles are recorded (and executed
//! too in GL_COMPILE_AND_EXECUTE mode).

use std::collections::{BTreeMap, HashSet};
use std::sync::Arc;

use illum_core::color::to_unorm8;
use illum_core::{Color, Image, Mat4, Vec3, Vec4, transforms};
use illum_lighting::{LightingModel, Material, Viewer, prepare_lights};
use illum_raster::Framebuffer;
use illum_raster::pipeline::{Cull, DepthFunc, DrawState, Viewport};

use crate::arrays::{ArraySpec, ArraysSource, Buffers, ClientMemory, NoClientMemory};
use crate::assembly::{self, Kind};
use crate::consts::*;
use crate::enums::*;
use crate::error::{GlError, GlResult};
use crate::lighting::{LightId, LightState, MAX_LIGHTS, MaterialState};
use crate::lists::{Command, VertexRun};
use crate::matrix::{self, MatrixStack};
use crate::render::{self, Layout, Lighting, Pending, VertexIn, VertexSource, VertexStage};

/// GL_MAX_MODELVIEW_STACK_DEPTH and GL_MAX_PROJECTION_STACK_DEPTH (Mesa's values).
pub const MAX_MATRIX_STACK_DEPTH: usize = 32;
/// GL_MAX_TEXTURE_STACK_DEPTH.
pub const MAX_TEXTURE_STACK_DEPTH: usize = 10;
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
}

impl ClearBuffers {
    /// The buffers of a glClear mask; GL_STENCIL_BUFFER_BIT and GL_ACCUM_BUFFER_BIT are accepted
    /// (there are no such buffers). `None` for other bits (GL_INVALID_VALUE).
    #[must_use]
    pub fn from_gl(mask: u32) -> Option<ClearBuffers> {
        let known = GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT | GL_ACCUM_BUFFER_BIT;
        (mask & !known == 0)
            .then_some(ClearBuffers { color: mask & GL_COLOR_BUFFER_BIT != 0, depth: mask & GL_DEPTH_BUFFER_BIT != 0 })
    }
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
    /// Enable flags of the arrays that are remembered only.
    texcoord: bool,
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
/// gl.clear(ClearBuffers { color: true, depth: true });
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
    fb: Framebuffer,
    error: Option<GlError>,
    double_buffered: bool,

    matrix_mode: MatrixMode,
    modelview: MatrixStack,
    projection: MatrixStack,
    texture: MatrixStack,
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

    /// The primitive between glBegin and glEnd, its vertices and their material snapshots.
    begin: Option<Primitive>,
    vertices: Vec<VertexIn>,
    snapshots: Vec<[MaterialState; 2]>,

    lists: BTreeMap<u32, Arc<[Command]>>,
    /// Names glGenLists reserved, as disjoint inclusive ranges `first -> last`: each name is an
    /// empty list until glNewList defines it (then it is in `lists` too). Ranges, not one entry
    /// per name, so that glGenLists(INT_MAX) costs nothing (a fuzz finding).
    reserved: BTreeMap<u32, u32>,
    compiling: Option<Compiling>,
    list_base: u32,
    list_depth: usize,

    arrays: ClientArrays,
    buffers: Buffers,
    array_buffer: u32,
    element_buffer: u32,
    pack_alignment: usize,
    unpack_alignment: usize,

    pending: Pending,
    render_mode: RenderMode,
    feedback: Option<Feedback>,
    attrib_stack: Vec<Attribs>,
}

/// GL_MAX_ATTRIB_STACK_DEPTH.
pub const MAX_ATTRIB_STACK_DEPTH: usize = 16;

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
    /// GL_COLOR_BUFFER_BIT: clear colour (and the enables of blending, dithering, logic op and
    /// the alpha test).
    pub const COLOR_BUFFER: u32 = 0x0000_4000;
    /// GL_LIST_BIT: list base.
    pub const LIST: u32 = 0x0002_0000;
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
        attrib::COLOR_BUFFER => &[C::Blend, C::Dither, C::ColorLogicOp, C::AlphaTest],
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
        let (width, height) = (width.clamp(1, MAX_VIEWPORT_DIM), height.clamp(1, MAX_VIEWPORT_DIM));
        let mut enabled = HashSet::new();
        enabled.insert(Capability::Dither);
        enabled.insert(Capability::Multisample);
        Context {
            fb: Framebuffer::new(width, height, Color::BLACK),
            error: None,
            double_buffered: false,
            matrix_mode: MatrixMode::Modelview,
            modelview: MatrixStack::new(MAX_MATRIX_STACK_DEPTH),
            projection: MatrixStack::new(MAX_MATRIX_STACK_DEPTH),
            texture: MatrixStack::new(MAX_TEXTURE_STACK_DEPTH),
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
            begin: None,
            vertices: Vec::new(),
            snapshots: Vec::new(),
            lists: BTreeMap::new(),
            reserved: BTreeMap::new(),
            compiling: None,
            list_base: 0,
            list_depth: 0,
            arrays: ClientArrays {
                vertex: ArraySpec::new(4),
                normal: ArraySpec::new(3),
                color: ArraySpec::new(4),
                texcoord: false,
                index: false,
                edge_flag: false,
            },
            buffers: Buffers::default(),
            array_buffer: 0,
            element_buffer: 0,
            pack_alignment: 4,
            unpack_alignment: 4,
            pending: Pending::default(),
            render_mode: RenderMode::Render,
            feedback: None,
            attrib_stack: Vec::new(),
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
        self.fb = Framebuffer::new(width, height, Color::BLACK);
    }

    /// Marks the framebuffer as double-buffered (what GL_DOUBLEBUFFER reports).
    pub fn set_double_buffered(&mut self, double: bool) {
        self.double_buffered = double;
    }

    // ------------------------------------------------------------------ errors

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

    // ------------------------------------------------------------------ matrices

    fn stack(&mut self) -> &mut MatrixStack {
        match self.matrix_mode {
            MatrixMode::Modelview => &mut self.modelview,
            MatrixMode::Projection => &mut self.projection,
            MatrixMode::Texture => &mut self.texture,
        }
    }

    fn multiply(&mut self, m: Mat4) {
        let s = self.stack();
        let top = s.top();
        s.set_top(top * m);
    }

    /// glMatrixMode.
    pub fn matrix_mode(&mut self, mode: MatrixMode) {
        if self.state_command(|| Command::MatrixMode(mode)) {
            self.matrix_mode = mode;
        }
    }

    /// glLoadIdentity.
    pub fn load_identity(&mut self) {
        if self.state_command(|| Command::LoadIdentity) {
            self.stack().set_top(Mat4::IDENTITY);
        }
    }

    /// glLoadMatrixf: 16 values in column-major order.
    pub fn load_matrix(&mut self, m: &[f32; 16]) {
        let m = Mat4::from_cols_array(m);
        if self.state_command(|| Command::LoadMatrix(m)) {
            self.stack().set_top(m);
        }
    }

    /// glMultMatrixf: the current matrix times `m` (column-major).
    pub fn mult_matrix(&mut self, m: &[f32; 16]) {
        let m = Mat4::from_cols_array(m);
        if self.state_command(|| Command::MultMatrix(m)) {
            self.multiply(m);
        }
    }

    /// glPushMatrix.
    pub fn push_matrix(&mut self) {
        if self.state_command(|| Command::PushMatrix) {
            let r = self.stack().push();
            self.check(r);
        }
    }

    /// glPopMatrix.
    pub fn pop_matrix(&mut self) {
        if self.state_command(|| Command::PopMatrix) {
            let r = self.stack().pop();
            self.check(r);
        }
    }

    /// glTranslatef.
    pub fn translate(&mut self, x: f32, y: f32, z: f32) {
        if self.state_command(|| Command::Translate(x, y, z)) {
            self.multiply(matrix::translation(x, y, z));
        }
    }

    /// glRotatef: `angle_deg` degrees about (x, y, z).
    pub fn rotate(&mut self, angle_deg: f32, x: f32, y: f32, z: f32) {
        if self.state_command(|| Command::Rotate(angle_deg, x, y, z)) {
            self.multiply(matrix::rotation(angle_deg, x, y, z));
        }
    }

    /// glScalef.
    pub fn scale(&mut self, x: f32, y: f32, z: f32) {
        if self.state_command(|| Command::Scale(x, y, z)) {
            self.multiply(matrix::scaling(x, y, z));
        }
    }

    /// glOrtho; GL_INVALID_VALUE when left = right, bottom = top or near = far.
    pub fn ortho(&mut self, l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) {
        if !self.state_command(|| Command::Ortho([l, r, b, t, n, f])) {
            return;
        }
        if l == r || b == t || n == f {
            return self.record_error(GlError::InvalidValue);
        }
        self.multiply(transforms::ortho(l as f32, r as f32, b as f32, t as f32, n as f32, f as f32));
    }

    /// glFrustum; GL_INVALID_VALUE when near or far is not positive, or left = right,
    /// bottom = top, near = far.
    pub fn frustum(&mut self, l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) {
        if !self.state_command(|| Command::Frustum([l, r, b, t, n, f])) {
            return;
        }
        if n <= 0.0 || f <= 0.0 || l == r || b == t || n == f {
            return self.record_error(GlError::InvalidValue);
        }
        self.multiply(transforms::frustum(l as f32, r as f32, b as f32, t as f32, n as f32, f as f32));
    }

    /// gluPerspective (GLU 1.3 §4.2): `fovy_deg` is the vertical field of view in degrees.
    pub fn glu_perspective(&mut self, fovy_deg: f64, aspect: f64, z_near: f64, z_far: f64) {
        if let Some(m) = matrix::glu_perspective(fovy_deg, aspect, z_near, z_far) {
            self.mult_matrix(&m.to_cols_array());
        }
    }

    /// gluLookAt: the rotation to the eye frame, then glTranslated(−eye).
    pub fn glu_look_at(&mut self, eye: [f64; 3], center: [f64; 3], up: [f64; 3]) {
        if let Some(m) = matrix::glu_look_at_rotation(eye, center, up) {
            self.mult_matrix(&m.to_cols_array());
            self.translate(-eye[0] as f32, -eye[1] as f32, -eye[2] as f32);
        }
    }

    /// gluOrtho2D: glOrtho with near −1 and far 1.
    pub fn glu_ortho_2d(&mut self, l: f64, r: f64, b: f64, t: f64) {
        self.ortho(l, r, b, t, -1.0, 1.0);
    }

    /// glViewport; GL_INVALID_VALUE for a negative size. Sizes are clamped to
    /// GL_MAX_VIEWPORT_DIMS.
    pub fn viewport(&mut self, x: i32, y: i32, width: i32, height: i32) {
        if !self.state_command(|| Command::Viewport(x, y, width, height)) {
            return;
        }
        if width < 0 || height < 0 {
            return self.record_error(GlError::InvalidValue);
        }
        let clamp = |v: i32| (v as u32).min(MAX_VIEWPORT_DIM);
        self.viewport = Viewport { x, y, width: clamp(width), height: clamp(height) };
    }

    /// glDepthRange; both values clamped to [0, 1].
    pub fn depth_range(&mut self, near: f64, far: f64) {
        if self.state_command(|| Command::DepthRange(near, far)) {
            self.depth_range = (near.clamp(0.0, 1.0), far.clamp(0.0, 1.0));
        }
    }

    // ------------------------------------------------------------------ vertices

    /// glBegin; GL_INVALID_OPERATION inside another glBegin.
    pub fn begin(&mut self, mode: Primitive) {
        if self.capture(|| Command::Begin(mode)) {
            return;
        }
        if self.inside_begin() {
            return;
        }
        self.begin = Some(mode);
        self.vertices.clear();
        self.snapshots.clear();
        self.snapshots.push(self.materials);
    }

    /// glEnd: draws the primitive; GL_INVALID_OPERATION without glBegin.
    pub fn end(&mut self) {
        if self.capture(|| Command::End) {
            return;
        }
        let Some(mode) = self.begin.take() else {
            return self.record_error(GlError::InvalidOperation);
        };
        let vertices = std::mem::take(&mut self.vertices);
        let snapshots = std::mem::take(&mut self.snapshots);
        self.draw_source(mode, &vertices[..], &snapshots);
        // Keep the allocations for the next primitive.
        self.vertices = vertices;
        self.snapshots = snapshots;
    }

    /// glVertex4f: a vertex with the current normal, colour and material. Outside glBegin/glEnd
    /// it does nothing (GL leaves that undefined).
    #[inline]
    pub fn vertex(&mut self, x: f32, y: f32, z: f32, w: f32) {
        let obj = Vec4::new(x, y, z, w);
        if self.capture(|| Command::Vertex(obj)) || self.begin.is_none() {
            return;
        }
        let material = (self.snapshots.len() - 1) as u32;
        self.vertices.push(VertexIn { obj, normal: self.current_normal, color: self.current_color, material });
    }

    /// glNormal3f: the current normal.
    #[inline]
    pub fn normal(&mut self, x: f32, y: f32, z: f32) {
        let n = Vec3::new(x, y, z);
        if !self.capture(|| Command::Normal(n)) {
            self.current_normal = n;
        }
    }

    /// glColor4f: the current colour; with GL_COLOR_MATERIAL on, the tracked material
    /// parameters take it too (GL 2.1 §2.14.3).
    #[inline]
    pub fn color(&mut self, r: f32, g: f32, b: f32, a: f32) {
        let c = [r, g, b, a];
        if self.capture(|| Command::Color(c)) {
            return;
        }
        self.current_color = c;
        if self.enabled.contains(&Capability::ColorMaterial) {
            self.track_color();
        }
    }

    /// Copies the current colour into the material parameters GL_COLOR_MATERIAL tracks.
    fn track_color(&mut self) {
        let param = match self.color_material_mode {
            ColorMaterialMode::Emission => MaterialParam::Emission,
            ColorMaterialMode::Ambient => MaterialParam::Ambient,
            ColorMaterialMode::Diffuse => MaterialParam::Diffuse,
            ColorMaterialMode::Specular => MaterialParam::Specular,
            ColorMaterialMode::AmbientAndDiffuse => MaterialParam::AmbientAndDiffuse,
        };
        let c = self.current_color;
        for (side, on) in self.color_material_face.sides().into_iter().enumerate() {
            if on {
                self.materials[side].set(param, &c);
            }
        }
    }

    // ------------------------------------------------------------------ lighting

    /// glLightfv: `values` holds [`LightParam::n_values`] numbers. A position is transformed by
    /// the current modelview matrix and a spot direction by its upper 3×3, now (GL 2.1
    /// §2.14.2). GL_INVALID_VALUE for out-of-range values (spot exponent outside [0, 128],
    /// cut-off outside [0, 90] and not 180, negative attenuation) or too few values.
    pub fn light(&mut self, light: LightId, param: LightParam, values: &[f32]) {
        if values.len() < param.n_values() {
            return self.record_error(GlError::InvalidValue);
        }
        let mut v = [0.0f32; 4];
        v[..param.n_values()].copy_from_slice(&values[..param.n_values()]);
        if !self.state_command(|| Command::Light(light, param, v)) {
            return;
        }
        let mv = self.modelview.top();
        let v = match param {
            LightParam::Position => (mv * Vec4::from_array(v)).to_array(),
            LightParam::SpotDirection => {
                let d = mv.transform_vector3(Vec3::new(v[0], v[1], v[2]));
                [d.x, d.y, d.z, 0.0]
            }
            _ => v,
        };
        let r = self.lights[light.index()].set(param, &v);
        self.check(r);
    }

    /// glGetLightfv: a light parameter, positions and directions in eye coordinates.
    #[must_use]
    pub fn get_light(&self, light: LightId, param: LightParam) -> Vec<f32> {
        self.lights[light.index()].get(param)
    }

    /// glLightModelfv. GL_LIGHT_MODEL_COLOR_CONTROL takes GL_SINGLE_COLOR or
    /// GL_SEPARATE_SPECULAR_COLOR as a number (GL_INVALID_ENUM otherwise).
    pub fn light_model(&mut self, param: LightModelParam, values: &[f32]) {
        let needed = if param == LightModelParam::Ambient { 4 } else { 1 };
        if values.len() < needed {
            return self.record_error(GlError::InvalidValue);
        }
        let mut v = [0.0f32; 4];
        v[..needed].copy_from_slice(&values[..needed]);
        if !self.state_command(|| Command::LightModel(param, v)) {
            return;
        }
        match param {
            LightModelParam::Ambient => self.model_ambient = v,
            LightModelParam::LocalViewer => self.local_viewer = v[0] != 0.0,
            LightModelParam::TwoSide => self.two_side = v[0] != 0.0,
            LightModelParam::ColorControl => match v[0] as u32 {
                GL_SINGLE_COLOR => self.separate_specular = false,
                GL_SEPARATE_SPECULAR_COLOR => self.separate_specular = true,
                _ => self.record_error(GlError::InvalidEnum),
            },
        }
    }

    /// glMaterialfv; allowed between glBegin and glEnd, where it applies to the vertices that
    /// follow. Parameters that GL_COLOR_MATERIAL tracks are left to the colour. GL_INVALID_VALUE
    /// for a shininess outside [0, 128].
    pub fn material(&mut self, face: Face, param: MaterialParam, values: &[f32]) {
        if values.len() < param.n_values() {
            return self.record_error(GlError::InvalidValue);
        }
        let mut v = [0.0f32; 4];
        v[..param.n_values()].copy_from_slice(&values[..param.n_values()]);
        if self.capture(|| Command::Material(face, param, v)) {
            return;
        }
        if let Err(e) = MaterialState::check(param, &v) {
            return self.record_error(e);
        }
        for (side, on) in face.sides().into_iter().enumerate() {
            if !on {
                continue;
            }
            let before = self.materials[side];
            self.materials[side].set(param, &v);
            if self.enabled.contains(&Capability::ColorMaterial) && self.color_material_face.sides()[side] {
                self.keep_tracked(side, before);
            }
        }
        if self.begin.is_some() {
            self.snapshots.push(self.materials);
        }
    }

    /// Restores the parameters of `side` that colour material tracks to their values `before`.
    fn keep_tracked(&mut self, side: usize, before: MaterialState) {
        let m = &mut self.materials[side];
        match self.color_material_mode {
            ColorMaterialMode::Emission => m.emission = before.emission,
            ColorMaterialMode::Ambient => m.ambient = before.ambient,
            ColorMaterialMode::Diffuse => m.diffuse = before.diffuse,
            ColorMaterialMode::Specular => m.specular = before.specular,
            ColorMaterialMode::AmbientAndDiffuse => {
                m.ambient = before.ambient;
                m.diffuse = before.diffuse;
            }
        }
    }

    /// glGetMaterialfv for the front or the back (GL_INVALID_ENUM for GL_FRONT_AND_BACK).
    pub fn get_material(&mut self, face: Face, param: MaterialParam) -> Vec<f32> {
        match face {
            Face::Front => self.materials[0].get(param),
            Face::Back => self.materials[1].get(param),
            Face::FrontAndBack => {
                self.record_error(GlError::InvalidEnum);
                Vec::new()
            }
        }
    }

    /// glColorMaterial. While GL_COLOR_MATERIAL is on, the newly tracked parameters take the
    /// current colour at once.
    pub fn color_material(&mut self, face: Face, mode: ColorMaterialMode) {
        if self.state_command(|| Command::ColorMaterial(face, mode)) {
            self.color_material_face = face;
            self.color_material_mode = mode;
            if self.enabled.contains(&Capability::ColorMaterial) {
                self.track_color();
            }
        }
    }

    /// glShadeModel.
    pub fn shade_model(&mut self, mode: ShadeModel) {
        if self.state_command(|| Command::ShadeModel(mode)) {
            self.shade_model = mode;
        }
    }

    // ------------------------------------------------------------------ capabilities

    /// glEnable. Enabling GL_COLOR_MATERIAL makes the tracked material parameters take the
    /// current colour at once (GL 2.1 §2.14.3: they "always track the current color").
    pub fn enable(&mut self, cap: Capability) {
        if self.state_command(|| Command::Enable(cap)) {
            let newly = self.enabled.insert(cap);
            if newly && cap == Capability::ColorMaterial {
                self.track_color();
            }
        }
    }

    /// glDisable.
    pub fn disable(&mut self, cap: Capability) {
        if self.state_command(|| Command::Disable(cap)) {
            self.enabled.remove(&cap);
        }
    }

    /// glIsEnabled.
    pub fn is_enabled(&mut self, cap: Capability) -> bool {
        if self.inside_begin() {
            return false;
        }
        self.enabled.contains(&cap)
    }

    // ------------------------------------------------------------------ raster state

    /// glClear: sets the chosen buffers of the whole window (the viewport does not limit it).
    pub fn clear(&mut self, buffers: ClearBuffers) {
        if !self.state_command(|| Command::Clear(buffers)) {
            return;
        }
        self.pending.flush(&mut self.fb);
        if buffers.color {
            let [r, g, b, _] = self.clear_color.map(render::unorm8);
            self.fb.clear_color(Color::new(r, g, b));
        }
        if buffers.depth {
            self.fb.clear_depth(self.clear_depth as f32);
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

    /// glCullFace.
    pub fn cull_face(&mut self, face: Face) {
        if self.state_command(|| Command::CullFace(face)) {
            self.cull_face = face;
        }
    }

    /// glFrontFace.
    pub fn front_face(&mut self, winding: FrontFace) {
        if self.state_command(|| Command::FrontFace(winding)) {
            self.front_face = winding;
        }
    }

    /// glPolygonMode.
    pub fn polygon_mode(&mut self, face: Face, mode: PolygonMode) {
        if self.state_command(|| Command::PolygonMode(face, mode)) {
            for (side, on) in face.sides().into_iter().enumerate() {
                if on {
                    self.polygon_mode[side] = mode;
                }
            }
        }
    }

    /// glLineWidth; GL_INVALID_VALUE unless positive. Lines are drawn 1 pixel wide whatever
    /// the width.
    pub fn line_width(&mut self, width: f32) {
        if !self.state_command(|| Command::LineWidth(width)) {
            return;
        }
        if width.is_nan() || width <= 0.0 {
            return self.record_error(GlError::InvalidValue);
        }
        self.line_width = width;
    }

    /// glPointSize; GL_INVALID_VALUE unless positive. Points are drawn 1 pixel large whatever
    /// the size.
    pub fn point_size(&mut self, size: f32) {
        if !self.state_command(|| Command::PointSize(size)) {
            return;
        }
        if size.is_nan() || size <= 0.0 {
            return self.record_error(GlError::InvalidValue);
        }
        self.point_size = size;
    }

    // ------------------------------------------------------------------ attribute stack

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
        });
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
        let groups = [
            attrib::POLYGON,
            attrib::LIGHTING,
            attrib::DEPTH_BUFFER,
            attrib::TRANSFORM,
            attrib::COLOR_BUFFER,
            attrib::POINT,
            attrib::LINE,
        ];
        for cap in groups.into_iter().filter(|&g| has(g)).flat_map(group_capabilities) {
            if a.enabled.contains(cap) {
                self.enabled.insert(*cap);
            } else {
                self.enabled.remove(cap);
            }
        }
    }

    // ------------------------------------------------------------------ display lists

    /// glGenLists: the first of `range` consecutive unused list names, 0 if there are none or
    /// `range` is 0; GL_INVALID_VALUE for a negative range.
    pub fn gen_lists(&mut self, range: i32) -> u32 {
        if self.inside_begin() {
            return 0;
        }
        if range < 0 {
            self.record_error(GlError::InvalidValue);
            return 0;
        }
        if range == 0 {
            return 0;
        }
        let range = range as u32;
        let mut first = 1u32;
        loop {
            let Some(last) = first.checked_add(range - 1) else { return 0 };
            if let Some((&used, _)) = self.lists.range(first..=last).next_back() {
                first = match used.checked_add(1) {
                    Some(next) => next,
                    None => return 0,
                };
                continue;
            }
            // The reserved range with the largest start <= last is the only one that can overlap.
            if let Some((_, &end)) = self.reserved.range(..=last).next_back()
                && end >= first
            {
                first = match end.checked_add(1) {
                    Some(next) => next,
                    None => return 0,
                };
                continue;
            }
            self.reserved.insert(first, last);
            return first;
        }
    }

    /// glNewList; GL_INVALID_VALUE for name 0, GL_INVALID_OPERATION while compiling.
    pub fn new_list(&mut self, name: u32, mode: ListMode) {
        if self.inside_begin() {
            return;
        }
        if name == 0 {
            return self.record_error(GlError::InvalidValue);
        }
        if self.compiling.is_some() || self.list_depth > 0 {
            return self.record_error(GlError::InvalidOperation);
        }
        self.compiling = Some(Compiling { name, mode, commands: Vec::new() });
    }

    /// glEndList; GL_INVALID_OPERATION without glNewList.
    pub fn end_list(&mut self) {
        if self.inside_begin() {
            return;
        }
        match self.compiling.take() {
            Some(c) => {
                self.lists.insert(c.name, Arc::from(crate::lists::fuse(c.commands)));
            }
            None => self.record_error(GlError::InvalidOperation),
        }
    }

    /// glCallList: runs the list's commands; an undefined list does nothing, and nesting deeper
    /// than GL_MAX_LIST_NESTING is ignored.
    pub fn call_list(&mut self, name: u32) {
        if self.capture(|| Command::CallList(name)) {
            return;
        }
        if self.list_depth >= MAX_LIST_NESTING {
            return;
        }
        let Some(commands) = self.lists.get(&name).cloned() else { return };
        self.list_depth += 1;
        for c in commands.iter() {
            c.execute(self);
        }
        self.list_depth -= 1;
    }

    /// Replays a fused glBegin … glEnd of a display list: the same vertices, normals and colours
    /// as its commands give, and the same current normal and colour afterwards.
    pub(crate) fn replay_run(&mut self, run: &VertexRun) {
        if self.begin.is_some() {
            // glBegin inside glBegin: replay command by command so that the errors and the open
            // primitive come out as they would.
            self.begin(run.mode);
            for v in &run.vertices {
                if let Some(n) = v.normal {
                    self.normal(n.x, n.y, n.z);
                }
                if let Some([r, g, b, a]) = v.color {
                    self.color(r, g, b, a);
                }
                self.vertex(v.obj.x, v.obj.y, v.obj.z, v.obj.w);
            }
            return self.end();
        }
        let (normal, color) = (self.current_normal, self.current_color);
        // The primitive's vertex buffer is idle outside glBegin/glEnd: reuse its allocation.
        let mut vertices = std::mem::take(&mut self.vertices);
        vertices.clear();
        vertices.extend(run.vertices.iter().map(|v| VertexIn {
            obj: v.obj,
            normal: v.normal.unwrap_or(normal),
            color: v.color.unwrap_or(color),
            material: 0,
        }));
        if let Some(n) = run.last_normal {
            self.current_normal = n;
        }
        if let Some(c) = run.last_color {
            self.current_color = c;
            if self.enabled.contains(&Capability::ColorMaterial) {
                self.track_color();
            }
        }
        let snapshots = [self.materials];
        self.draw_source(run.mode, &vertices[..], &snapshots);
        self.vertices = vertices;
    }

    /// glCallLists with the names already read: each offset by glListBase.
    pub fn call_lists(&mut self, names: &[u32]) {
        for &n in names {
            self.call_list(self.list_base.wrapping_add(n));
        }
    }

    /// glListBase.
    pub fn list_base(&mut self, base: u32) {
        if self.state_command(|| Command::ListBase(base)) {
            self.list_base = base;
        }
    }

    /// glDeleteLists; GL_INVALID_VALUE for a negative range.
    pub fn delete_lists(&mut self, first: u32, range: i32) {
        if self.inside_begin() {
            return;
        }
        if range < 0 {
            return self.record_error(GlError::InvalidValue);
        }
        if range == 0 {
            return;
        }
        let last = first.saturating_add(range as u32 - 1);
        let defined: Vec<u32> = self.lists.range(first..=last).map(|(&name, _)| name).collect();
        for name in defined {
            self.lists.remove(&name);
        }
        // Cut [first, last] out of the reserved ranges, keeping what lies either side.
        let overlapping: Vec<(u32, u32)> = self
            .reserved
            .range(..=last)
            .rev()
            .take_while(|&(_, &end)| end >= first)
            .map(|(&start, &end)| (start, end))
            .collect();
        for (start, end) in overlapping {
            self.reserved.remove(&start);
            if start < first {
                self.reserved.insert(start, first - 1);
            }
            if end > last {
                self.reserved.insert(last + 1, end);
            }
        }
    }

    /// glIsList: a list defined by glNewList, or a name glGenLists reserved (an empty list).
    pub fn is_list(&mut self, name: u32) -> bool {
        !self.inside_begin()
            && (self.lists.contains_key(&name)
                || self.reserved.range(..=name).next_back().is_some_and(|(_, &end)| end >= name))
    }

    // ------------------------------------------------------------------ vertex arrays

    /// glEnableClientState / glDisableClientState.
    pub fn client_state(&mut self, array: ClientArray, enabled: bool) {
        if self.inside_begin() {
            return;
        }
        match array {
            ClientArray::Vertex => self.arrays.vertex.enabled = enabled,
            ClientArray::Normal => self.arrays.normal.enabled = enabled,
            ClientArray::Color => self.arrays.color.enabled = enabled,
            ClientArray::TextureCoord => self.arrays.texcoord = enabled,
            ClientArray::Index => self.arrays.index = enabled,
            ClientArray::EdgeFlag => self.arrays.edge_flag = enabled,
        }
    }

    fn set_pointer(&mut self, which: ClientArray, size: usize, ty: DataType, stride: i32, pointer: usize) -> GlResult {
        if stride < 0 {
            return Err(GlError::InvalidValue);
        }
        let spec = ArraySpec { size, ty, stride: stride as usize, pointer, buffer: self.array_buffer, enabled: false };
        let target = match which {
            ClientArray::Vertex => &mut self.arrays.vertex,
            ClientArray::Normal => &mut self.arrays.normal,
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

    /// The enabled arrays' values of elements `first .. first + count`.
    #[allow(clippy::type_complexity)]
    fn gather(
        &self,
        first: usize,
        count: usize,
        mem: &dyn ClientMemory,
    ) -> GlResult<(Vec<[f32; 4]>, Option<Vec<[f32; 4]>>, Option<Vec<[f32; 4]>>)> {
        let a = &self.arrays;
        let positions = a.vertex.gather(first, count, false, &self.buffers, mem)?;
        let normals = a.normal.enabled.then(|| a.normal.gather(first, count, true, &self.buffers, mem)).transpose()?;
        let colors = a.color.enabled.then(|| a.color.gather(first, count, true, &self.buffers, mem)).transpose()?;
        Ok((positions, normals, colors))
    }

    /// glArrayElement reading client memory through `mem`.
    pub fn array_element_from(&mut self, i: i32, mem: &dyn ClientMemory) {
        if i < 0 {
            return self.record_error(GlError::InvalidValue);
        }
        let gathered = if self.arrays.vertex.enabled {
            self.gather(i as usize, 1, mem)
        } else {
            let a = &self.arrays;
            (|| {
                let normals = a.normal.enabled.then(|| a.normal.gather(i as usize, 1, true, &self.buffers, mem));
                let colors = a.color.enabled.then(|| a.color.gather(i as usize, 1, true, &self.buffers, mem));
                Ok((Vec::new(), normals.transpose()?, colors.transpose()?))
            })()
        };
        let Some((p, n, c)) = self.check(gathered) else { return };
        if let Some(c) = c {
            let c = c[0];
            let a = if self.arrays.color.size == 4 { c[3] } else { 1.0 };
            self.color(c[0], c[1], c[2], a);
        }
        if let Some(n) = n {
            self.normal(n[0][0], n[0][1], n[0][2]);
        }
        if let Some(p) = p.first() {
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
    fn draw_elements_of(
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
            Ok((positions, normals, colors))
        })();
        if let Some((positions, normals, colors)) = self.check(views) {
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
            };
            let snapshots = [self.materials];
            self.draw_source(mode, &source, &snapshots);
        }
        self.buffers = buffers;
    }

    // ------------------------------------------------------------------ buffer objects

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

    fn bound(&self, target: BufferTarget) -> u32 {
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

    // ------------------------------------------------------------------ drawing

    fn draw_state(&self) -> DrawState {
        let cull = if self.enabled.contains(&Capability::CullFace) {
            match self.cull_face {
                Face::Front => Cull::Front,
                Face::Back => Cull::Back,
                Face::FrontAndBack => Cull::FrontAndBack,
            }
        } else {
            Cull::None
        };
        DrawState {
            viewport: self.viewport,
            depth_range: (self.depth_range.0 as f32, self.depth_range.1 as f32),
            depth_test: self.enabled.contains(&Capability::DepthTest).then_some(self.depth_func),
            depth_write: self.depth_mask,
            cull,
            front_ccw: self.front_face == FrontFace::Ccw,
        }
    }

    /// Transforms, lights and rasterizes one primitive's vertices.
    fn draw_source<S: VertexSource + ?Sized>(&mut self, mode: Primitive, source: &S, snapshots: &[[MaterialState; 2]]) {
        let n = source.len();
        if n == 0 {
            return;
        }
        let lit = self.enabled.contains(&Capability::Lighting);
        let layout = Layout { separate: lit && self.separate_specular, two_sided: lit && self.two_side };
        let model = LightingModel {
            ambient: crate::lighting::rgb(self.model_ambient),
            local_viewer: self.local_viewer,
            two_sided: self.two_side,
            separate_specular: self.separate_specular,
            ..LightingModel::opengl()
        };
        // Eye space: the eye at the origin, the infinite viewer along +z (§2.14.1).
        let viewer = Viewer { position: Vec3::ZERO, direction: Vec3::Z };
        let lights: Vec<illum_lighting::Light> =
            (0..MAX_LIGHTS).filter(|&i| self.enabled.contains(&LIGHTS[i])).map(|i| self.lights[i].light()).collect();
        let lights = prepare_lights(&lights, &model, &viewer);
        let materials: Vec<[Material; 2]> = snapshots.iter().map(|s| s.map(|m| m.material())).collect();
        let modelview = self.modelview.top();
        let (normal_matrix, rescale) = matrix::normal_matrix(&modelview);
        let color_material = self
            .enabled
            .contains(&Capability::ColorMaterial)
            .then(|| (self.color_material_face.sides(), self.color_material_mode.tracking()));
        let stage = VertexStage {
            modelview,
            mvp: self.projection.top() * modelview,
            normal_matrix,
            rescale: self.enabled.contains(&Capability::RescaleNormal).then_some(rescale),
            normalize: self.enabled.contains(&Capability::Normalize),
            lighting: lit.then_some(Lighting { lights: &lights, model, viewer, materials: &materials, color_material }),
            layout,
        };
        let k = layout.floats();
        let fill = assembly::kind(mode) == Kind::Polygons && self.polygon_mode == [PolygonMode::Fill; 2];
        if self.render_mode == RenderMode::Render && fill {
            // The common case: lit vertices go straight into the pending batch.
            let flat = self.shade_model == ShadeModel::Flat;
            let state = self.draw_state();
            self.pending.prepare(&mut self.fb, state, layout, flat);
            let unique = stage.run_unique(source);
            let base = self.pending.add_vertices(&unique.clip, &unique.colors);
            let remap = |i: usize| base + unique.remap[i];
            let pending = &mut self.pending;
            assembly::for_each_polygon(mode, n, |polygon, provoking| {
                assembly::for_each_triangle_of(polygon, |t| {
                    pending.add_triangle_provoked(t.map(remap), remap(provoking))
                });
            });
            return;
        }
        let mut clip = vec![Vec4::ZERO; n];
        let mut colors = vec![0.0f32; n * k];
        stage.run(source, &mut clip, &mut colors);
        match self.render_mode {
            RenderMode::Render => self.rasterize(mode, layout, &clip, &colors),
            RenderMode::Feedback => {
                let mut scratch = Vec::new();
                let alphas: Vec<f32> = source.chunk(0..n, &mut scratch).iter().map(|v| stage.alpha(v)).collect();
                self.emit_feedback(mode, layout, &clip, &colors, &alphas);
            }
            RenderMode::Select => {}
        }
    }

    /// Reports primitives to the feedback buffer instead of drawing them (GL 2.1 §5.3): window
    /// coordinates and the lit (or current) colour of each vertex, after culling. Polygons are
    /// reported as the triangles they are drawn as; a primitive with a vertex outside the view
    /// volume is left out rather than clipped.
    fn emit_feedback(&mut self, mode: Primitive, layout: Layout, clip: &[Vec4], colors: &[f32], alphas: &[f32]) {
        let state = self.draw_state();
        let Some(fb) = self.feedback.as_mut() else { return };
        let k = layout.floats();
        let vp = state.viewport;
        let (near, far) = state.depth_range;
        let inside = |c: &Vec4| c.w > 0.0 && c.x.abs() <= c.w && c.y.abs() <= c.w && c.z.abs() <= c.w;
        let vertex = |fb: &mut Feedback, i: usize, front: bool| {
            let c = clip[i];
            let x = (c.x / c.w + 1.0) * 0.5 * vp.width as f32 + vp.x as f32;
            let y = (c.y / c.w + 1.0) * 0.5 * vp.height as f32 + vp.y as f32;
            let z = (c.z / c.w * (far - near) + (near + far)) * 0.5;
            let col = layout.color_sum(front, &colors[i * k..(i + 1) * k]);
            let rgba = [col.r, col.g, col.b, alphas[i]];
            match fb.ty {
                FeedbackType::TwoD => fb.push(&[x, y]),
                FeedbackType::ThreeD => fb.push(&[x, y, z]),
                FeedbackType::ThreeDColor => fb.push(&[x, y, z, rgba[0], rgba[1], rgba[2], rgba[3]]),
                FeedbackType::ThreeDColorTexture => {
                    fb.push(&[x, y, z, rgba[0], rgba[1], rgba[2], rgba[3], 0.0, 0.0, 0.0, 1.0]);
                }
                FeedbackType::FourDColorTexture => {
                    fb.push(&[x, y, z, c.w, rgba[0], rgba[1], rgba[2], rgba[3], 0.0, 0.0, 0.0, 1.0]);
                }
            }
        };
        let token = |t: u32| t as f32;
        match assembly::kind(mode) {
            Kind::Points => {
                for i in (0..clip.len()).filter(|&i| inside(&clip[i])) {
                    fb.push(&[token(GL_POINT_TOKEN)]);
                    vertex(fb, i, true);
                }
            }
            Kind::Lines => {
                let mut first = true;
                assembly::for_each_segment(mode, clip.len(), |[a, b], _| {
                    if inside(&clip[a]) && inside(&clip[b]) {
                        let reset = first || mode == Primitive::Lines;
                        fb.push(&[token(if reset { GL_LINE_RESET_TOKEN } else { GL_LINE_TOKEN })]);
                        vertex(fb, a, true);
                        vertex(fb, b, true);
                    }
                    first = false;
                });
            }
            Kind::Polygons => {
                assembly::for_each_polygon(mode, clip.len(), |polygon, _| {
                    assembly::for_each_triangle_of(polygon, |t| {
                        if !t.iter().all(|&i| inside(&clip[i])) {
                            return;
                        }
                        let corners = t.map(|i| clip[i]);
                        let front = (render::window_area(&state, &corners) > 0.0) == state.front_ccw;
                        let culled = match state.cull {
                            Cull::None => false,
                            Cull::Front => front,
                            Cull::Back => !front,
                            Cull::FrontAndBack => true,
                        };
                        if !culled {
                            fb.push(&[token(GL_POLYGON_TOKEN), 3.0]);
                            t.iter().for_each(|&i| vertex(fb, i, front));
                        }
                    });
                });
            }
        }
    }

    /// glFeedbackBuffer: where feedback mode writes (`address` is the caller's, handed back by
    /// [`Context::feedback_output`]) and how much. GL_INVALID_VALUE for a negative size,
    /// GL_INVALID_OPERATION in feedback mode.
    pub fn feedback_buffer(&mut self, size: i32, ty: FeedbackType, address: usize) {
        if self.inside_begin() {
            return;
        }
        if size < 0 {
            return self.record_error(GlError::InvalidValue);
        }
        if self.render_mode == RenderMode::Feedback {
            return self.record_error(GlError::InvalidOperation);
        }
        self.feedback = Some(Feedback { ty, capacity: size as usize, address, values: Vec::new(), overflow: false });
    }

    /// The feedback buffer's address and the values written to it in the current feedback
    /// session (`None` outside feedback mode).
    #[must_use]
    pub fn feedback_output(&self) -> Option<(usize, &[f32])> {
        match (&self.feedback, self.render_mode) {
            (Some(f), RenderMode::Feedback) => Some((f.address, &f.values)),
            _ => None,
        }
    }

    /// glPassThrough: a marker in the feedback buffer.
    pub fn pass_through(&mut self, token: f32) {
        if self.inside_begin() {
            return;
        }
        if let (Some(f), RenderMode::Feedback) = (self.feedback.as_mut(), self.render_mode) {
            f.push(&[GL_PASS_THROUGH_TOKEN as f32, token]);
        }
    }

    /// glRenderMode: switches mode and returns, for the mode left, the number of feedback values
    /// written (−1 if the buffer overflowed), 0 for GL_RENDER and GL_SELECT (no hits are
    /// recorded). GL_INVALID_OPERATION for feedback mode without a buffer.
    pub fn render_mode(&mut self, mode: RenderMode) -> i32 {
        if self.inside_begin() {
            return 0;
        }
        if mode == RenderMode::Feedback && self.feedback.is_none() {
            self.record_error(GlError::InvalidOperation);
            return 0;
        }
        self.pending.flush(&mut self.fb);
        let result = match (self.render_mode, self.feedback.as_ref()) {
            (RenderMode::Feedback, Some(f)) => {
                if f.overflow {
                    -1
                } else {
                    f.values.len() as i32
                }
            }
            _ => 0,
        };
        if mode == RenderMode::Feedback
            && let Some(f) = self.feedback.as_mut()
        {
            f.values.clear();
            f.overflow = false;
        }
        self.render_mode = mode;
        result
    }

    /// Assembles processed vertices into points, lines, or polygons under a polygon mode other
    /// than GL_FILL, and draws them (filled polygons go straight into the batch, see
    /// `draw_source`).
    fn rasterize(&mut self, mode: Primitive, layout: Layout, clip: &[Vec4], colors: &[f32]) {
        let n = clip.len();
        let k = layout.floats();
        let flat = self.shade_model == ShadeModel::Flat;
        let state = self.draw_state();
        let of = |i: usize| &colors[i * k..(i + 1) * k];
        match assembly::kind(mode) {
            Kind::Points => {
                self.pending.flush(&mut self.fb);
                for (i, &c) in clip.iter().enumerate() {
                    render::point(&mut self.fb, &state, c, layout.color(true, of(i)));
                }
            }
            Kind::Lines => {
                self.pending.flush(&mut self.fb);
                let fb = &mut self.fb;
                assembly::for_each_segment(mode, n, |[a, b], provoking| {
                    let flat_color = flat.then(|| layout.color(true, of(provoking)));
                    render::line(fb, &state, layout, (clip[a], of(a)), (clip[b], of(b)), flat_color);
                });
            }
            Kind::Polygons => self.rasterize_polygon_modes(mode, layout, flat, state, clip, colors),
        }
    }

    /// Polygons under glPolygonMode other than GL_FILL on both faces: each polygon's facing picks
    /// its mode; culled polygons are dropped; lines and points take the side's colours.
    fn rasterize_polygon_modes(
        &mut self,
        mode: Primitive,
        layout: Layout,
        flat: bool,
        state: DrawState,
        clip: &[Vec4],
        colors: &[f32],
    ) {
        let k = layout.floats();
        let of = |i: usize| &colors[i * k..(i + 1) * k];
        let mut polygons: Vec<(Vec<usize>, usize)> = Vec::new();
        assembly::for_each_polygon(mode, clip.len(), |p, v| polygons.push((p.to_vec(), v)));
        let line_state = DrawState { cull: Cull::None, ..state };
        // Where the vertices start in the pending batch, once they are there.
        let mut base: Option<u32> = None;
        for (polygon, provoking) in polygons {
            let corners: Vec<Vec4> = polygon.iter().map(|&i| clip[i]).collect();
            let front = (render::window_area(&state, &corners) > 0.0) == state.front_ccw;
            let culled = match state.cull {
                Cull::None => false,
                Cull::Front => front,
                Cull::Back => !front,
                Cull::FrontAndBack => true,
            };
            if culled {
                continue;
            }
            let side_color = |i: usize| layout.color(front, of(i));
            match self.polygon_mode[usize::from(!front)] {
                PolygonMode::Fill => {
                    self.pending.prepare(&mut self.fb, state, layout, flat);
                    let b = *base.get_or_insert_with(|| self.pending.add_vertices(clip, colors));
                    assembly::for_each_triangle_of(&polygon, |t| {
                        self.pending.add_triangle(t.map(|i| b + i as u32), of(provoking));
                    });
                }
                PolygonMode::Line => {
                    self.pending.flush(&mut self.fb);
                    base = None;
                    // The varyings of a back face's side, moved to the front slot for the line.
                    let side = |i: usize| -> Vec<f32> {
                        let v = of(i);
                        if layout.two_sided && !front { v[layout.side_floats()..].to_vec() } else { v.to_vec() }
                    };
                    let one_side = Layout { two_sided: false, ..layout };
                    for e in 0..polygon.len() {
                        let (a, b) = (polygon[e], polygon[(e + 1) % polygon.len()]);
                        let flat_color = flat.then(|| side_color(provoking));
                        let (va, vb) = (side(a), side(b));
                        render::line(&mut self.fb, &line_state, one_side, (clip[a], &va), (clip[b], &vb), flat_color);
                    }
                }
                PolygonMode::Point => {
                    self.pending.flush(&mut self.fb);
                    base = None;
                    for &i in &polygon {
                        let c = if flat { side_color(provoking) } else { side_color(i) };
                        render::point(&mut self.fb, &line_state, clip[i], c);
                    }
                }
            }
        }
    }

    // ------------------------------------------------------------------ frames and pixels

    /// glFlush: draws everything pending.
    pub fn flush(&mut self) {
        if !self.inside_begin() {
            self.pending.flush(&mut self.fb);
        }
    }

    /// glFinish: draws everything pending and returns when it is done.
    pub fn finish(&mut self) {
        self.flush();
    }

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

    /// glReadPixels: the framebuffer's values (as an 8-bit-per-channel buffer stores them) in
    /// the rectangle with lower-left corner (x, y), bottom row first. Pixels outside the window
    /// read as 0. There is no alpha buffer, so alpha reads as 1.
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
        self.pending.flush(&mut self.fb);
        let mut out = vec![0u8; len];
        let n_comp = components(format);
        let row_bytes = if height > 0 { len / height as usize } else { 0 };
        for j in 0..height.max(0) {
            for i in 0..width.max(0) {
                let (px, py) = (x + i, y + j);
                if px < 0 || py < 0 || px >= self.fb.width as i32 || py >= self.fb.height as i32 {
                    continue;
                }
                let idx = py as usize * self.fb.width as usize + px as usize;
                let c = self.fb.color[idx];
                let q = |v: f32| f32::from(to_unorm8(v)) / 255.0;
                let (r, g, b) = (q(c.r), q(c.g), q(c.b));
                let values: [f32; 4] = match format {
                    PixelFormat::Red => [r, 0.0, 0.0, 0.0],
                    PixelFormat::Green => [g, 0.0, 0.0, 0.0],
                    PixelFormat::Blue => [b, 0.0, 0.0, 0.0],
                    PixelFormat::Alpha => [1.0, 0.0, 0.0, 0.0],
                    PixelFormat::Rgb => [r, g, b, 0.0],
                    PixelFormat::Rgba => [r, g, b, 1.0],
                    PixelFormat::Bgr => [b, g, r, 0.0],
                    PixelFormat::Bgra => [b, g, r, 1.0],
                    PixelFormat::Luminance => [(r + g + b).min(1.0), 0.0, 0.0, 0.0],
                    PixelFormat::LuminanceAlpha => [(r + g + b).min(1.0), 1.0, 0.0, 0.0],
                    PixelFormat::DepthComponent => [self.fb.depth[idx], 0.0, 0.0, 0.0],
                };
                let at = j as usize * row_bytes + i as usize * n_comp * ty.size();
                for (c, v) in values.iter().take(n_comp).enumerate() {
                    encode(ty, *v, &mut out[at + c * ty.size()..at + (c + 1) * ty.size()]);
                }
            }
        }
        out
    }

    // ------------------------------------------------------------------ queries

    /// glGetString's text.
    #[must_use]
    pub fn get_string(name: StringName) -> &'static str {
        match name {
            StringName::Vendor => "illum",
            StringName::Renderer => "illum-gl (software, fixed function)",
            StringName::Version => concat!("1.5 illum-gl ", env!("CARGO_PKG_VERSION")),
            StringName::Extensions => {
                "GL_EXT_separate_specular_color GL_EXT_rescale_normal GL_ARB_vertex_buffer_object"
            }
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
            return Ok(StateValue::new(K::Boolean, [f64::from(u8::from(self.enabled.contains(&cap)))]));
        }
        let b = |v: bool| f64::from(u8::from(v));
        let ints = |v: &[i64]| StateValue::new(K::Integer, v.iter().map(|&x| x as f64));
        let enums = |v: &[u32]| StateValue::new(K::Enum, v.iter().map(|&x| f64::from(x)));
        let floats = |v: &[f32]| StateValue::new(K::Float, v.iter().map(|&x| f64::from(x)));
        let norm = |v: &[f32]| StateValue::new(K::Normalized, v.iter().map(|&x| f64::from(x)));
        let a = &self.arrays;
        let v = match pname {
            GL_VIEWPORT => {
                let vp = self.viewport;
                ints(&[vp.x.into(), vp.y.into(), vp.width.into(), vp.height.into()])
            }
            GL_DEPTH_RANGE => StateValue::new(K::Normalized, [self.depth_range.0, self.depth_range.1]),
            GL_MODELVIEW_MATRIX => floats(&self.modelview.top().to_cols_array()),
            GL_PROJECTION_MATRIX => floats(&self.projection.top().to_cols_array()),
            GL_TEXTURE_MATRIX => floats(&self.texture.top().to_cols_array()),
            GL_MATRIX_MODE => enums(&[self.matrix_mode.to_gl()]),
            GL_MODELVIEW_STACK_DEPTH => ints(&[self.modelview.depth() as i64]),
            GL_PROJECTION_STACK_DEPTH => ints(&[self.projection.depth() as i64]),
            GL_TEXTURE_STACK_DEPTH => ints(&[self.texture.depth() as i64]),
            GL_MAX_MODELVIEW_STACK_DEPTH => ints(&[self.modelview.max_depth() as i64]),
            GL_MAX_PROJECTION_STACK_DEPTH => ints(&[self.projection.max_depth() as i64]),
            GL_MAX_TEXTURE_STACK_DEPTH => ints(&[self.texture.max_depth() as i64]),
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
            GL_RENDER_MODE => enums(&[self.render_mode.to_gl()]),
            GL_FEEDBACK_BUFFER_SIZE => ints(&[self.feedback.as_ref().map_or(0, |f| f.capacity as i64)]),
            GL_RED_BITS | GL_GREEN_BITS | GL_BLUE_BITS => ints(&[8]),
            GL_ALPHA_BITS | GL_STENCIL_BITS => ints(&[0]),
            GL_DEPTH_BITS => ints(&[24]),
            GL_DOUBLEBUFFER => StateValue::new(K::Boolean, [b(self.double_buffered)]),
            GL_PACK_ALIGNMENT => ints(&[self.pack_alignment as i64]),
            GL_UNPACK_ALIGNMENT => ints(&[self.unpack_alignment as i64]),
            GL_ARRAY_BUFFER_BINDING => ints(&[self.array_buffer.into()]),
            GL_ELEMENT_ARRAY_BUFFER_BINDING => ints(&[self.element_buffer.into()]),
            GL_VERTEX_ARRAY => StateValue::new(K::Boolean, [b(a.vertex.enabled)]),
            GL_NORMAL_ARRAY => StateValue::new(K::Boolean, [b(a.normal.enabled)]),
            GL_COLOR_ARRAY => StateValue::new(K::Boolean, [b(a.color.enabled)]),
            GL_TEXTURE_COORD_ARRAY => StateValue::new(K::Boolean, [b(a.texcoord)]),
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

/// Components per pixel of a format.
fn components(format: PixelFormat) -> usize {
    match format {
        PixelFormat::Rgb | PixelFormat::Bgr => 3,
        PixelFormat::Rgba | PixelFormat::Bgra => 4,
        PixelFormat::LuminanceAlpha => 2,
        _ => 1,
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
        arrays.clear(ClearBuffers { color: true, depth: true });
        arrays.call_list(list);
        assert_eq!(arrays.image(), immediate.image(), "the valid draw was compiled, the bad one not");
    }

    #[test]
    fn read_pixels_packs_rows_to_the_alignment() {
        let mut gl = Context::new(3, 2);
        gl.clear_color(1.0, 0.5, 0.0, 1.0);
        gl.clear(ClearBuffers { color: true, depth: false });
        let rgb = gl.read_pixels(0, 0, 3, 2, PixelFormat::Rgb, DataType::UnsignedByte);
        assert_eq!(rgb.len(), 2 * 12, "9 bytes a row padded to 12");
        assert_eq!(rgb[..3], [255, 128, 0]);
        gl.pixel_store(GL_PACK_ALIGNMENT, 1);
        let rgba = gl.read_pixels(2, 1, 2, 1, PixelFormat::Rgba, DataType::UnsignedByte);
        assert_eq!(rgba, [255, 128, 0, 255, 0, 0, 0, 0], "outside the window reads as 0");
        gl.pixel_store(GL_PACK_ALIGNMENT, 3);
        assert_eq!(gl.get_error(), Some(GlError::InvalidValue));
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
