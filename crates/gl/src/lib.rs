//! illum-gl: OpenGL 1.x fixed-function lighting (lecture 6.7–6.9) as a Rust state machine over
//! illum's rasterizer, and the same as a drop-in C ABI that unmodified GL/GLU/GLUT programs
//! link instead of Mesa.
//!
//! **Design.** [`Context`] keeps GL's state (matrices, lights, materials, raster state, display
//! lists, vertex arrays, buffer objects) and translates commands; it does no shading math.
//! A vertex is transformed to eye and clip space, lit per vertex by
//! `illum_lighting::illuminate_parts_prepared` with GL's eye-space conventions (light positions
//! and spot directions transformed by the modelview current at glLight time, the infinite
//! viewer along +z, a local viewer at the eye), clamped, and handed as varyings to
//! `illum_raster::pipeline::draw_triangles`, which rasterizes with GL's rules; flat shading
//! takes the provoking vertex's colour (GL 2.1 Table 2.12). Large draws are lit in parallel
//! chunks, and a vertex repeated within a chunk (the shared corners of non-indexed triangles)
//! is lit once. docs/conformance.md measures the result against Mesa. Errors are recorded
//! GL-style for [`Context::get_error`]; no command panics. The GLUT subset ([`glut`]) renders
//! off-screen: `glutMainLoop` calls reshape, then display, and writes the frame to a PNG.
//!
//! **Shared libraries.** With the `capi` feature (on by default) the crate's cdylib,
//! `libillum_gl.so`, exports the C entry points of GL 1.x (plus the buffer objects of 1.5),
//! GLU and GLUT with their C names. It has the SONAME `libGL.so.1`, and `illum gl-libdir`
//! (crates/cli/src/gl_tools.rs) makes a folder of symbolic links to that one file named
//! `libGL.so.1`, `libGLU.so.1`, `libglut.so.3`, `libglut.so.3.12` (Debian's freeglut),
//! `libOpenGL.so.0` and the unversioned `libGL.so`, `libGLU.so`, `libglut.so`. One file rather than three libraries: the dynamic
//! loader maps a file once whatever name it is opened by, so GL, GLU and GLUT share one state.
//! A program built against the system headers links with
//! `cc prog.c -L DIR -Wl,-rpath,DIR -lglut -lGLU -lGL -lm`; a binary already linked against
//! Mesa runs on illum with `LD_LIBRARY_PATH=DIR`. `unsafe` code lives only in the C ABI module,
//! and every exported function catches panics so that none crosses the C boundary.
//!
//! ```
//! use illum_gl::{Capability, ClearBuffers, Context, Face, LightId, LightParam, MaterialParam, Primitive, ShadeModel};
//! let mut gl = Context::new(32, 32);
//! gl.enable(Capability::Lighting);
//! gl.enable(Capability::Light0);
//! gl.enable(Capability::DepthTest);
//! gl.shade_model(ShadeModel::Flat);
//! gl.material(Face::Front, MaterialParam::Diffuse, &[1.0, 0.0, 0.0, 1.0]);
//! gl.clear(ClearBuffers { color: true, depth: true, stencil: false });
//! gl.begin(Primitive::Triangles);
//! gl.normal(0.0, 0.0, 1.0);
//! gl.vertex(-1.0, -1.0, 0.0, 1.0);
//! gl.vertex(1.0, -1.0, 0.0, 1.0);
//! gl.vertex(0.0, 1.0, 0.0, 1.0);
//! gl.end();
//! let image = gl.image();
//! // Red diffuse under the white default light 0, plus 0.2 · 0.2 ambient: (1.04, 0.04, 0.04)
//! // clamped, stored in 8 bits as (255, 10, 10).
//! let c = image.get(16, 20);
//! assert_eq!([c.r, c.g, c.b].map(illum_core::color::to_unorm8), [255, 10, 10]);
//! // A shininess outside [0, 128] is refused, GL-style.
//! gl.material(Face::Front, MaterialParam::Shininess, &[129.0]);
//! assert_eq!(gl.get_error(), Some(illum_gl::GlError::InvalidValue));
//! ```

pub mod arrays;
mod assembly;
#[cfg(feature = "capi")]
mod capi;
pub mod consts;
mod consts_texture;
mod context;
pub mod current;
pub mod enums;
mod error;
pub mod glut;
mod lighting;
mod lists;
pub mod matrix;
mod render;
pub mod shapes;
pub mod texturing;
pub mod unimplemented;

pub use arrays::{ClientMemory, NoClientMemory};
pub use context::buffers::{ALPHA_BITS, COLOR_BITS, DEPTH_BITS, STENCIL_BITS, SurfaceBuffers};
pub use context::shared::SharedObjects;
pub use context::{
    ClearBuffers, Context, FogParam, MAX_ATTRIB_STACK_DEPTH, MAX_CLIENT_ATTRIB_STACK_DEPTH, MAX_LIST_NESTING,
    MAX_MATRIX_STACK_DEPTH, MAX_TEXTURE_STACK_DEPTH, MAX_VIEWPORT_DIM, StateValue, ValueKind, Visual, attrib,
    int_params,
};
pub use enums::{
    BufferTarget, Capability, ClientArray, ColorMaterialMode, DataType, Face, FogCoordSource, FrontFace, HintMode,
    HintTarget, LightModelParam, LightParam, ListMode, MaterialParam, MatrixMode, PixelFormat, PolygonMode, Primitive,
    ShadeModel, StringName,
};
pub use error::GlError;
pub use illum_raster::fragment::{BlendEquation, BlendFactor, LogicOp, StencilOp};
pub use illum_raster::pipeline::DepthFunc;
pub use lighting::{LightId, MAX_EXPONENT, MAX_LIGHTS};
