//! Display lists (GL 2.1 §5.4): the commands a list records, and their replay through the same
//! [`Context`] methods that executed them directly.
//!
//! Commands that GL executes immediately even while compiling (glGenLists, glDeleteLists,
//! glIsList, gl*Pointer, glEnableClientState, glReadPixels, glPixelStore, glFlush, glFinish,
//! glGet*, glIsEnabled, glGenBuffers, glBindBuffer, glBufferData, glDeleteBuffers) have no
//! variant here. glDrawArrays and glDrawElements are compiled as the glBegin, vertex and glEnd
//! commands they stand for, with the array data read at compile time, as GL specifies.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use illum_core::{Mat4, Vec3, Vec4};
use illum_raster::fragment::{BlendEquation, BlendFactor, LogicOp, StencilOp};
use illum_raster::pipeline::DepthFunc;

use crate::context::{ClearBuffers, Context};
use crate::enums::{
    Capability, ColorMaterialMode, Face, FrontFace, HintMode, HintTarget, LightModelParam, LightParam, MaterialParam,
    MatrixMode, PolygonMode, Primitive, ShadeModel,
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
    DrawBuffer(u32),
    ReadBuffer(u32),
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
    ClearStencil(i32),
    ClearIndex(f32),
    ClearAccum([f32; 4]),
    Scissor(i32, i32, i32, i32),
    AlphaFunc(DepthFunc, f32),
    StencilFunc(DepthFunc, i32, u32),
    StencilOp(StencilOp, StencilOp, StencilOp),
    StencilMask(u32),
    BlendFuncSeparate([BlendFactor; 4]),
    BlendEquationSeparate(BlendEquation, BlendEquation),
    BlendColor([f32; 4]),
    LogicOp(LogicOp),
    ColorMask([bool; 4]),
    IndexMask(u32),
    SampleCoverage(f32, bool),
    /// glFog's name and its values (one, or four for GL_FOG_COLOR).
    Fog(u32, [f32; 4]),
    FogCoord(f32),
    SecondaryColor([f32; 3]),
    Hint(HintTarget, HintMode),
    /// A glBegin … glEnd holding only vertices, normals and colours, replayed in one piece.
    Run(VertexRun),
    /// A texturing command (crate::context::texture).
    Texture(crate::context::TexCommand),
}

/// A primitive's vertices as a display list keeps them: each vertex with the normal and colour
/// last given before it within the glBegin … glEnd, if any (`None`: the current one at replay).
/// Vertices that repeat bit for bit (the shared corners of separate triangles) are kept once:
/// vertex `i` of the primitive is `distinct[indices[i]]`, so that a replay transforms and
/// lights each of them once (their results are the same, as they depend on nothing else).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct VertexRun {
    pub(crate) mode: Primitive,
    pub(crate) distinct: Vec<RunVertex>,
    pub(crate) indices: Vec<u32>,
    /// The normal and colour current after the run, where it sets them.
    pub(crate) last_normal: Option<Vec3>,
    pub(crate) last_color: Option<[f32; 4]>,
}

/// One vertex of a [`VertexRun`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RunVertex {
    pub(crate) obj: Vec4,
    pub(crate) normal: Option<Vec3>,
    pub(crate) color: Option<[f32; 4]>,
}

/// A fast hash for vertex keys (which no adversary chooses): eight bytes at a time, multiplied
/// and rotated (as FxHash does).
#[derive(Default)]
struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn write(&mut self, bytes: &[u8]) {
        for c in bytes.chunks(8) {
            let mut w = [0u8; 8];
            w[..c.len()].copy_from_slice(c);
            self.0 = (self.0.rotate_left(5) ^ u64::from_le_bytes(w)).wrapping_mul(0x517c_c1b7_2722_0a95);
        }
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

impl RunVertex {
    /// The vertex's bits (position, normal, colour, and which of the last two it gives).
    fn key(&self) -> [u32; 12] {
        let o = self.obj.to_array().map(f32::to_bits);
        let n = self.normal.map_or([0; 3], |n| n.to_array().map(f32::to_bits));
        let c = self.color.map_or([0; 4], |c| c.map(f32::to_bits));
        let given = u32::from(self.normal.is_some()) | u32::from(self.color.is_some()) << 1;
        [o[0], o[1], o[2], o[3], n[0], n[1], n[2], c[0], c[1], c[2], c[3], given]
    }
}

impl VertexRun {
    /// Vertex `i` of the primitive.
    pub(crate) fn vertex(&self, i: usize) -> &RunVertex {
        &self.distinct[self.indices[i] as usize]
    }
}

/// Replaces each glBegin … glEnd of a compiled list that holds only glVertex, glNormal and
/// glColor by one [`Command::Run`], which replays without going through each command.
pub(crate) fn fuse(commands: Vec<Command>) -> Vec<Command> {
    let mut out = Vec::with_capacity(commands.len());
    let mut i = 0;
    while i < commands.len() {
        if let Command::Begin(mode) = commands[i] {
            let mut run =
                VertexRun { mode, distinct: Vec::new(), indices: Vec::new(), last_normal: None, last_color: None };
            let mut seen: HashMap<[u32; 12], u32, BuildHasherDefault<KeyHasher>> = HashMap::default();
            let mut j = i + 1;
            let closed = loop {
                match commands.get(j) {
                    Some(Command::Normal(n)) => run.last_normal = Some(*n),
                    Some(Command::Color(c)) => run.last_color = Some(*c),
                    Some(Command::Vertex(v)) => {
                        let vertex = RunVertex { obj: *v, normal: run.last_normal, color: run.last_color };
                        let next = run.distinct.len() as u32;
                        let index = *seen.entry(vertex.key()).or_insert(next);
                        if index == next {
                            run.distinct.push(vertex);
                        }
                        run.indices.push(index);
                    }
                    Some(Command::End) => break true,
                    _ => break false,
                }
                j += 1;
            };
            if closed {
                out.push(Command::Run(run));
                i = j + 1;
                continue;
            }
        }
        out.push(commands[i].clone());
        i += 1;
    }
    out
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
            Command::DrawBuffer(m) => ctx.draw_buffer(m),
            Command::ReadBuffer(m) => ctx.read_buffer(m),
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
            Command::ClearStencil(v) => ctx.clear_stencil(v),
            Command::ClearIndex(v) => ctx.clear_index(v),
            Command::ClearAccum([r, g, b, a]) => ctx.clear_accum(r, g, b, a),
            Command::Scissor(x, y, w, h) => ctx.scissor(x, y, w, h),
            Command::AlphaFunc(f, r) => ctx.alpha_func(f, r),
            Command::StencilFunc(f, r, m) => ctx.stencil_func(f, r, m),
            Command::StencilOp(a, b, c) => ctx.stencil_op(a, b, c),
            Command::StencilMask(m) => ctx.stencil_mask(m),
            Command::BlendFuncSeparate([a, b, c, d]) => ctx.blend_func_separate(a, b, c, d),
            Command::BlendEquationSeparate(a, b) => ctx.blend_equation_separate(a, b),
            Command::BlendColor([r, g, b, a]) => ctx.blend_color(r, g, b, a),
            Command::LogicOp(op) => ctx.logic_op(op),
            Command::ColorMask([r, g, b, a]) => ctx.color_mask(r, g, b, a),
            Command::IndexMask(m) => ctx.index_mask(m),
            Command::SampleCoverage(v, i) => ctx.sample_coverage(v, i),
            Command::Fog(pname, v) => {
                let n = if pname == crate::consts::GL_FOG_COLOR { 4 } else { 1 };
                ctx.fog(pname, crate::context::FogParam::Float(&v[..n]));
            }
            Command::FogCoord(c) => ctx.fog_coord(c),
            Command::SecondaryColor([r, g, b]) => ctx.secondary_color(r, g, b),
            Command::Hint(t, m) => ctx.hint(t, m),
            Command::Run(ref run) => ctx.replay_run(run),
            Command::Texture(ref t) => t.execute(ctx),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_plain_vertex_runs_are_fused() {
        let v = |x: f32| Command::Vertex(Vec4::new(x, 0.0, 0.0, 1.0));
        let commands = vec![
            Command::Begin(Primitive::Triangles),
            v(0.0),
            Command::Normal(Vec3::X),
            v(1.0),
            Command::Color([1.0, 0.0, 0.0, 1.0]),
            v(2.0),
            Command::End,
            Command::Begin(Primitive::Points),
            Command::Material(Face::Front, MaterialParam::Shininess, [5.0, 0.0, 0.0, 0.0]),
            v(3.0),
            Command::End,
        ];
        let fused = fuse(commands);
        assert_eq!(fused.len(), 5, "the second primitive holds a glMaterial and stays as it is");
        let Command::Run(run) = &fused[0] else { panic!("a run: {:?}", fused[0]) };
        assert_eq!(run.indices.len(), 3);
        assert_eq!(run.vertex(0).normal, None);
        assert_eq!(run.vertex(1).normal, Some(Vec3::X));
        assert_eq!(run.vertex(2).color, Some([1.0, 0.0, 0.0, 1.0]));
        assert_eq!((run.last_normal, run.last_color), (Some(Vec3::X), Some([1.0, 0.0, 0.0, 1.0])));
    }
}
