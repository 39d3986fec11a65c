//! Display lists (GL 2.1 §5.4): the commands a list records, and their replay through the same
//! [`Context`] methods that executed them directly.
//!
//! Commands that GL executes immediately even while compiling (glGenLists, glDeleteLists,
//! glIsList, gl*Pointer, glEnableClientState, glReadPixels, glPixelStore, glFlush, glFinish,
//! glGet*, glIsEnabled, glGenBuffers, glBindBuffer, glBufferData, glDeleteBuffers) have no
//! variant here. glDrawArrays and glDrawElements are compiled as the glBegin, vertex and glEnd
//! commands they stand for, with the array data read at compile time, as GL specifies.

use illum_core::{Mat4, Vec3, Vec4};
use illum_raster::pipeline::DepthFunc;

use crate::context::{ClearBuffers, Context};
use crate::enums::{
    Capability, ColorMaterialMode, Face, FrontFace, LightModelParam, LightParam, MaterialParam, MatrixMode,
    PolygonMode, Primitive, ShadeModel,
};
use crate::lighting::LightId;

/// One recorded command.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Command {
    MatrixMode(MatrixMode),
    LoadIdentity,
    LoadMatrix(Mat4),
    MultMatrix(Mat4),
    PushMatrix,
    PopMatrix,
    Translate(f32, f32, f32),
    Rotate(f32, f32, f32, f32),
    Scale(f32, f32, f32),
    Ortho([f64; 6]),
    Frustum([f64; 6]),
    Viewport(i32, i32, i32, i32),
    DepthRange(f64, f64),
    Begin(Primitive),
    End,
    Vertex(Vec4),
    Normal(Vec3),
    Color([f32; 4]),
    Light(LightId, LightParam, [f32; 4]),
    LightModel(LightModelParam, [f32; 4]),
    Material(Face, MaterialParam, [f32; 4]),
    ColorMaterial(Face, ColorMaterialMode),
    ShadeModel(ShadeModel),
    Enable(Capability),
    Disable(Capability),
    Clear(ClearBuffers),
    ClearColor([f32; 4]),
    ClearDepth(f64),
    DepthFunc(DepthFunc),
    DepthMask(bool),
    CullFace(Face),
    FrontFace(FrontFace),
    PolygonMode(Face, PolygonMode),
    LineWidth(f32),
    PointSize(f32),
    CallList(u32),
    ListBase(u32),
    PushAttrib(u32),
    PopAttrib,
}

impl Command {
    /// Runs the command on `ctx` as the direct call would.
    pub(crate) fn execute(&self, ctx: &mut Context) {
        match *self {
            Command::MatrixMode(m) => ctx.matrix_mode(m),
            Command::LoadIdentity => ctx.load_identity(),
            Command::LoadMatrix(m) => ctx.load_matrix(&m.to_cols_array()),
            Command::MultMatrix(m) => ctx.mult_matrix(&m.to_cols_array()),
            Command::PushMatrix => ctx.push_matrix(),
            Command::PopMatrix => ctx.pop_matrix(),
            Command::Translate(x, y, z) => ctx.translate(x, y, z),
            Command::Rotate(a, x, y, z) => ctx.rotate(a, x, y, z),
            Command::Scale(x, y, z) => ctx.scale(x, y, z),
            Command::Ortho([l, r, b, t, n, f]) => ctx.ortho(l, r, b, t, n, f),
            Command::Frustum([l, r, b, t, n, f]) => ctx.frustum(l, r, b, t, n, f),
            Command::Viewport(x, y, w, h) => ctx.viewport(x, y, w, h),
            Command::DepthRange(n, f) => ctx.depth_range(n, f),
            Command::Begin(p) => ctx.begin(p),
            Command::End => ctx.end(),
            Command::Vertex(v) => ctx.vertex(v.x, v.y, v.z, v.w),
            Command::Normal(n) => ctx.normal(n.x, n.y, n.z),
            Command::Color([r, g, b, a]) => ctx.color(r, g, b, a),
            Command::Light(l, p, v) => ctx.light(l, p, &v[..p.n_values()]),
            Command::LightModel(p, v) => ctx.light_model(p, &v),
            Command::Material(f, p, v) => ctx.material(f, p, &v[..p.n_values()]),
            Command::ColorMaterial(f, m) => ctx.color_material(f, m),
            Command::ShadeModel(m) => ctx.shade_model(m),
            Command::Enable(c) => ctx.enable(c),
            Command::Disable(c) => ctx.disable(c),
            Command::Clear(b) => ctx.clear(b),
            Command::ClearColor([r, g, b, a]) => ctx.clear_color(r, g, b, a),
            Command::ClearDepth(d) => ctx.clear_depth(d),
            Command::DepthFunc(f) => ctx.depth_func(f),
            Command::DepthMask(m) => ctx.depth_mask(m),
            Command::CullFace(f) => ctx.cull_face(f),
            Command::FrontFace(f) => ctx.front_face(f),
            Command::PolygonMode(f, m) => ctx.polygon_mode(f, m),
            Command::LineWidth(w) => ctx.line_width(w),
            Command::PointSize(s) => ctx.point_size(s),
            Command::CallList(l) => ctx.call_list(l),
            Command::ListBase(b) => ctx.list_base(b),
            Command::PushAttrib(m) => ctx.push_attrib(m),
            Command::PopAttrib => ctx.pop_attrib(),
        }
    }
}
