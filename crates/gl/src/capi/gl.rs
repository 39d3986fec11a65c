//! The GL entry points: glVertex and friends, matrices, lighting, raster state, display lists,
//! vertex arrays, buffer objects, queries and read-back; and the no-ops of features that are
//! not implemented.

use std::ffi::{CString, c_void};
use std::sync::OnceLock;

use super::{RawMemory, invalid_enum, read, read_n, typed, write};
use crate::arrays::{norm_signed, norm_unsigned};
use crate::consts::*;
use crate::enums::*;
use crate::glut::with_current;
use crate::{ClearBuffers, GlError, LightId};

/// A colour or normal component of a C type, converted as GL 2.1 Table 2.9 says (integers
/// normalised to [0, 1] or [−1, 1]).
trait Component: Copy {
    fn norm(self) -> f32;
    fn plain(self) -> f32;
}

macro_rules! component {
    ($t:ty, unsigned $bits:literal) => {
        impl Component for $t {
            fn norm(self) -> f32 {
                norm_unsigned(f64::from(self), $bits, true)
            }
            fn plain(self) -> f32 {
                self as f32
            }
        }
    };
    ($t:ty, signed $bits:literal) => {
        impl Component for $t {
            fn norm(self) -> f32 {
                norm_signed(f64::from(self), $bits, true)
            }
            fn plain(self) -> f32 {
                self as f32
            }
        }
    };
    ($t:ty, float) => {
        impl Component for $t {
            fn norm(self) -> f32 {
                self as f32
            }
            fn plain(self) -> f32 {
                self as f32
            }
        }
    };
}
component!(u8, unsigned 8);
component!(i8, signed 8);
component!(u16, unsigned 16);
component!(i16, signed 16);
component!(u32, unsigned 32);
component!(i32, signed 32);
component!(f32, float);
component!(f64, float);

fn vertex<T: Component>(v: &[T]) {
    let at = |i: usize, d: f32| v.get(i).map_or(d, |c| c.plain());
    with_current(|c| c.vertex(at(0, 0.0), at(1, 0.0), at(2, 0.0), at(3, 1.0)));
}

fn color<T: Component>(v: &[T]) {
    let at = |i: usize| v.get(i).map_or(1.0, |c| c.norm());
    with_current(|c| c.color(at(0), at(1), at(2), at(3)));
}

fn normal<T: Component>(v: [T; 3]) {
    with_current(|c| c.normal(v[0].norm(), v[1].norm(), v[2].norm()));
}

macro_rules! vertex_fns {
    ($($n:literal: $f:ident, $fv:ident, $t:ty, ($($a:ident),*);)*) => {
        entry! { $(
            #[doc = concat!("`", stringify!($f), "`: a vertex.")]
            fn $f($($a: $t),*) { vertex::<$t>(&[$($a),*]) }
        )* }
        entry_ptr! { $(
            #[doc = concat!("`", stringify!($fv), "`: a vertex from an array.")]
            fn $fv(v: *const $t) {
                // SAFETY: the caller passes NULL or an array of the command's component count.
                if let Some(a) = unsafe { read::<$t, $n>(v) } {
                    vertex::<$t>(&a);
                }
            }
        )* }
    };
}

vertex_fns! {
    2: glVertex2s, glVertex2sv, i16, (x, y);
    2: glVertex2i, glVertex2iv, i32, (x, y);
    2: glVertex2f, glVertex2fv, f32, (x, y);
    2: glVertex2d, glVertex2dv, f64, (x, y);
    3: glVertex3s, glVertex3sv, i16, (x, y, z);
    3: glVertex3i, glVertex3iv, i32, (x, y, z);
    3: glVertex3f, glVertex3fv, f32, (x, y, z);
    3: glVertex3d, glVertex3dv, f64, (x, y, z);
    4: glVertex4s, glVertex4sv, i16, (x, y, z, w);
    4: glVertex4i, glVertex4iv, i32, (x, y, z, w);
    4: glVertex4f, glVertex4fv, f32, (x, y, z, w);
    4: glVertex4d, glVertex4dv, f64, (x, y, z, w);
}

macro_rules! color_fns {
    ($($n:literal: $f:ident, $fv:ident, $t:ty, ($($a:ident),*);)*) => {
        entry! { $(
            #[doc = concat!("`", stringify!($f), "`: the current colour.")]
            fn $f($($a: $t),*) { color::<$t>(&[$($a),*]) }
        )* }
        entry_ptr! { $(
            #[doc = concat!("`", stringify!($fv), "`: the current colour from an array.")]
            fn $fv(v: *const $t) {
                // SAFETY: the caller passes NULL or an array of the command's component count.
                if let Some(a) = unsafe { read::<$t, $n>(v) } {
                    color::<$t>(&a);
                }
            }
        )* }
    };
}

color_fns! {
    3: glColor3b, glColor3bv, i8, (r, g, b);
    3: glColor3ub, glColor3ubv, u8, (r, g, b);
    3: glColor3s, glColor3sv, i16, (r, g, b);
    3: glColor3us, glColor3usv, u16, (r, g, b);
    3: glColor3i, glColor3iv, i32, (r, g, b);
    3: glColor3ui, glColor3uiv, u32, (r, g, b);
    3: glColor3f, glColor3fv, f32, (r, g, b);
    3: glColor3d, glColor3dv, f64, (r, g, b);
    4: glColor4b, glColor4bv, i8, (r, g, b, a);
    4: glColor4ub, glColor4ubv, u8, (r, g, b, a);
    4: glColor4s, glColor4sv, i16, (r, g, b, a);
    4: glColor4us, glColor4usv, u16, (r, g, b, a);
    4: glColor4i, glColor4iv, i32, (r, g, b, a);
    4: glColor4ui, glColor4uiv, u32, (r, g, b, a);
    4: glColor4f, glColor4fv, f32, (r, g, b, a);
    4: glColor4d, glColor4dv, f64, (r, g, b, a);
}

macro_rules! normal_fns {
    ($($f:ident, $fv:ident, $t:ty;)*) => {
        entry! { $(
            #[doc = concat!("`", stringify!($f), "`: the current normal.")]
            fn $f(x: $t, y: $t, z: $t) { normal::<$t>([x, y, z]) }
        )* }
        entry_ptr! { $(
            #[doc = concat!("`", stringify!($fv), "`: the current normal from an array.")]
            fn $fv(v: *const $t) {
                // SAFETY: the caller passes NULL or an array of three components.
                if let Some(a) = unsafe { read::<$t, 3>(v) } {
                    normal::<$t>(a);
                }
            }
        )* }
    };
}

normal_fns! {
    glNormal3b, glNormal3bv, i8;
    glNormal3s, glNormal3sv, i16;
    glNormal3i, glNormal3iv, i32;
    glNormal3f, glNormal3fv, f32;
    glNormal3d, glNormal3dv, f64;
}

fn matrix_d(m: [f64; 16]) -> [f32; 16] {
    m.map(|v| v as f32)
}

fn transpose(m: [f32; 16]) -> [f32; 16] {
    std::array::from_fn(|i| m[(i % 4) * 4 + i / 4])
}

entry! {
    /// glBegin.
    fn glBegin(mode: u32) {
        if let Some(p) = typed(mode, Primitive::from_gl) {
            with_current(|c| c.begin(p));
        }
    }
    /// glEnd.
    fn glEnd() { with_current(|c| c.end()) }
    /// glMatrixMode.
    fn glMatrixMode(mode: u32) {
        if let Some(m) = typed(mode, MatrixMode::from_gl) {
            with_current(|c| c.matrix_mode(m));
        }
    }
    /// glLoadIdentity.
    fn glLoadIdentity() { with_current(|c| c.load_identity()) }
    /// glPushMatrix.
    fn glPushMatrix() { with_current(|c| c.push_matrix()) }
    /// glPopMatrix.
    fn glPopMatrix() { with_current(|c| c.pop_matrix()) }
    /// glTranslatef.
    fn glTranslatef(x: f32, y: f32, z: f32) { with_current(|c| c.translate(x, y, z)) }
    /// glTranslated (converted to single precision, as GL keeps matrices).
    fn glTranslated(x: f64, y: f64, z: f64) { with_current(|c| c.translate(x as f32, y as f32, z as f32)) }
    /// glRotatef.
    fn glRotatef(a: f32, x: f32, y: f32, z: f32) { with_current(|c| c.rotate(a, x, y, z)) }
    /// glRotated.
    fn glRotated(a: f64, x: f64, y: f64, z: f64) {
        with_current(|c| c.rotate(a as f32, x as f32, y as f32, z as f32))
    }
    /// glScalef.
    fn glScalef(x: f32, y: f32, z: f32) { with_current(|c| c.scale(x, y, z)) }
    /// glScaled.
    fn glScaled(x: f64, y: f64, z: f64) { with_current(|c| c.scale(x as f32, y as f32, z as f32)) }
    /// glOrtho.
    fn glOrtho(l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) { with_current(|c| c.ortho(l, r, b, t, n, f)) }
    /// glFrustum.
    fn glFrustum(l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) { with_current(|c| c.frustum(l, r, b, t, n, f)) }
    /// glViewport: also makes the window system check the window's size first (as Mesa's
    /// drivers do), since programs call it when their window was resized.
    fn glViewport(x: i32, y: i32, w: i32, h: i32) {
        crate::current::mark_stale();
        with_current(|c| c.viewport(x, y, w, h))
    }
    /// glDepthRange.
    fn glDepthRange(n: f64, f: f64) { with_current(|c| c.depth_range(n, f)) }
    /// glShadeModel.
    fn glShadeModel(mode: u32) {
        if let Some(m) = typed(mode, ShadeModel::from_gl) {
            with_current(|c| c.shade_model(m));
        }
    }
    /// glColorMaterial.
    fn glColorMaterial(face: u32, mode: u32) {
        if let (Some(f), Some(m)) = (typed(face, Face::from_gl), typed(mode, ColorMaterialMode::from_gl)) {
            with_current(|c| c.color_material(f, m));
        }
    }
    /// glEnable.
    fn glEnable(cap: u32) {
        if let Some(k) = typed(cap, Capability::from_gl) {
            with_current(|c| c.enable(k));
        }
    }
    /// glDisable.
    fn glDisable(cap: u32) {
        if let Some(k) = typed(cap, Capability::from_gl) {
            with_current(|c| c.disable(k));
        }
    }
    /// glIsEnabled: also answers for the client arrays.
    fn glIsEnabled(cap: u32) -> u8 {
        if let Some(k) = Capability::from_gl(cap) {
            return u8::from(with_current(|c| c.is_enabled(k)));
        }
        if ClientArray::from_gl(cap).is_some() {
            return with_current(|c| c.get(cap).map(|v| u8::from(v.values[0] != 0.0)).unwrap_or(0));
        }
        invalid_enum();
        0
    }
    /// glEnableClientState.
    fn glEnableClientState(array: u32) {
        if let Some(a) = typed(array, ClientArray::from_gl) {
            with_current(|c| c.client_state(a, true));
        }
    }
    /// glDisableClientState.
    fn glDisableClientState(array: u32) {
        if let Some(a) = typed(array, ClientArray::from_gl) {
            with_current(|c| c.client_state(a, false));
        }
    }
    /// glClear; GL_INVALID_VALUE for unknown bits.
    fn glClear(mask: u32) {
        match ClearBuffers::from_gl(mask) {
            Some(b) => with_current(|c| c.clear(b)),
            None => with_current(|c| c.record_error(GlError::InvalidValue)),
        }
    }
    /// glClearColor.
    fn glClearColor(r: f32, g: f32, b: f32, a: f32) { with_current(|c| c.clear_color(r, g, b, a)) }
    /// glClearDepth.
    fn glClearDepth(d: f64) { with_current(|c| c.clear_depth(d)) }
    /// glClearDepthf (GL 4.1, often used).
    fn glClearDepthf(d: f32) { with_current(|c| c.clear_depth(f64::from(d))) }
    /// glDepthFunc.
    fn glDepthFunc(func: u32) {
        if let Some(f) = typed(func, depth_func_from_gl) {
            with_current(|c| c.depth_func(f));
        }
    }
    /// glDepthMask.
    fn glDepthMask(flag: u8) { with_current(|c| c.depth_mask(flag != 0)) }
    /// glCullFace.
    fn glCullFace(face: u32) {
        if let Some(f) = typed(face, Face::from_gl) {
            with_current(|c| c.cull_face(f));
        }
    }
    /// glFrontFace.
    fn glFrontFace(mode: u32) {
        if let Some(f) = typed(mode, FrontFace::from_gl) {
            with_current(|c| c.front_face(f));
        }
    }
    /// glPolygonMode.
    fn glPolygonMode(face: u32, mode: u32) {
        if let (Some(f), Some(m)) = (typed(face, Face::from_gl), typed(mode, PolygonMode::from_gl)) {
            with_current(|c| c.polygon_mode(f, m));
        }
    }
    /// glLineWidth (lines are drawn 1 pixel wide).
    fn glLineWidth(w: f32) { with_current(|c| c.line_width(w)) }
    /// glPointSize (points are drawn 1 pixel large).
    fn glPointSize(s: f32) { with_current(|c| c.point_size(s)) }
    /// glFlush: also completes a single-buffered GLUT frame.
    fn glFlush() {
        with_current(|c| c.flush());
        super::flushed();
    }
    /// glFinish: also completes a single-buffered GLUT frame.
    fn glFinish() {
        with_current(|c| c.finish());
        super::flushed();
    }
    /// glGetError.
    fn glGetError() -> u32 { with_current(|c| c.get_error().map_or(GL_NO_ERROR, GlError::code)) }
    /// glGenLists.
    fn glGenLists(range: i32) -> u32 { with_current(|c| c.gen_lists(range)) }
    /// glNewList.
    fn glNewList(list: u32, mode: u32) {
        if let Some(m) = typed(mode, ListMode::from_gl) {
            with_current(|c| c.new_list(list, m));
        }
    }
    /// glEndList.
    fn glEndList() { with_current(|c| c.end_list()) }
    /// glCallList.
    fn glCallList(list: u32) { with_current(|c| c.call_list(list)) }
    /// glListBase.
    fn glListBase(base: u32) { with_current(|c| c.list_base(base)) }
    /// glDeleteLists.
    fn glDeleteLists(list: u32, range: i32) { with_current(|c| c.delete_lists(list, range)) }
    /// glIsList.
    fn glIsList(list: u32) -> u8 { u8::from(with_current(|c| c.is_list(list))) }
    /// glPixelStorei: every pack and unpack parameter.
    fn glPixelStorei(pname: u32, param: i32) { pixel_store(pname, param) }
    /// glPixelStoref.
    fn glPixelStoref(pname: u32, param: f32) { pixel_store(pname, param as i32) }
    /// glBindBuffer.
    fn glBindBuffer(target: u32, buffer: u32) {
        if let Some(t) = typed(target, BufferTarget::from_gl) {
            with_current(|c| c.bind_buffer(t, buffer));
        }
    }
    /// glIsBuffer.
    fn glIsBuffer(buffer: u32) -> u8 { u8::from(with_current(|c| c.is_buffer(buffer))) }
    /// glRectf: a polygon (x1, y1), (x2, y1), (x2, y2), (x1, y2) at z = 0.
    fn glRectf(x1: f32, y1: f32, x2: f32, y2: f32) { rect(x1, y1, x2, y2) }
    /// glRectd.
    fn glRectd(x1: f64, y1: f64, x2: f64, y2: f64) { rect(x1 as f32, y1 as f32, x2 as f32, y2 as f32) }
    /// glRecti.
    fn glRecti(x1: i32, y1: i32, x2: i32, y2: i32) { rect(x1 as f32, y1 as f32, x2 as f32, y2 as f32) }
    /// glRects.
    fn glRects(x1: i16, y1: i16, x2: i16, y2: i16) { rect(x1.into(), y1.into(), x2.into(), y2.into()) }
}

/// A command whose feature is not built: GL_INVALID_OPERATION, and a line on stderr (once).
fn not_built(feature: &'static str, call: &str) {
    crate::unimplemented::refuse(feature, call, "GL_INVALID_OPERATION");
    with_current(|c| c.record_error(GlError::InvalidOperation));
}

fn rect(x1: f32, y1: f32, x2: f32, y2: f32) {
    with_current(|c| {
        c.begin(Primitive::Polygon);
        c.vertex(x1, y1, 0.0, 1.0);
        c.vertex(x2, y1, 0.0, 1.0);
        c.vertex(x2, y2, 0.0, 1.0);
        c.vertex(x1, y2, 0.0, 1.0);
        c.end();
    });
}

fn pixel_store(pname: u32, param: i32) {
    with_current(|c| c.pixel_store(pname, param))
}

/// The values of a light or material parameter of integer type: colours normalised, the rest
/// converted as they are (GL 2.1 §2.14.2).
fn int_params(p: *const i32, n: usize, colour: bool) -> Vec<f32> {
    // SAFETY: only called from entry points whose caller passes NULL or `n` integers.
    let v = unsafe { read_n(p, n) };
    v.into_iter().map(|i| if colour { norm_signed(f64::from(i), 32, true) } else { i as f32 }).collect()
}

fn light_values(light: u32, pname: u32, values: impl FnOnce(LightParam) -> Vec<f32>) {
    let (Some(l), Some(p)) = (typed(light, LightId::from_gl), typed(pname, LightParam::from_gl)) else { return };
    let v = values(p);
    if !v.is_empty() {
        with_current(|c| c.light(l, p, &v));
    }
}

fn material_values(face: u32, pname: u32, values: impl FnOnce(MaterialParam) -> Vec<f32>) {
    let (Some(f), Some(p)) = (typed(face, Face::from_gl), typed(pname, MaterialParam::from_gl)) else { return };
    let v = values(p);
    if !v.is_empty() {
        with_current(|c| c.material(f, p, &v));
    }
}

fn light_model_values(pname: u32, values: impl FnOnce(LightModelParam) -> Vec<f32>) {
    let Some(p) = typed(pname, LightModelParam::from_gl) else { return };
    let v = values(p);
    if !v.is_empty() {
        with_current(|c| c.light_model(p, &v));
    }
}

fn is_color_param(p: LightParam) -> bool {
    matches!(p, LightParam::Ambient | LightParam::Diffuse | LightParam::Specular)
}

entry! {
    /// glLightf: scalar parameters only (GL_INVALID_ENUM for vector ones).
    fn glLightf(light: u32, pname: u32, param: f32) {
        light_values(light, pname, |p| if p.n_values() == 1 { vec![param] } else { invalid_enum(); Vec::new() })
    }
    /// glLighti.
    fn glLighti(light: u32, pname: u32, param: i32) {
        light_values(light, pname, |p| if p.n_values() == 1 { vec![param as f32] } else { invalid_enum(); Vec::new() })
    }
    /// glLightModelf.
    fn glLightModelf(pname: u32, param: f32) {
        light_model_values(pname, |p| if p == LightModelParam::Ambient { invalid_enum(); Vec::new() } else { vec![param] })
    }
    /// glLightModeli.
    fn glLightModeli(pname: u32, param: i32) {
        light_model_values(pname, |p| if p == LightModelParam::Ambient { invalid_enum(); Vec::new() } else { vec![param as f32] })
    }
    /// glMaterialf: GL_SHININESS only.
    fn glMaterialf(face: u32, pname: u32, param: f32) {
        material_values(face, pname, |p| if p == MaterialParam::Shininess { vec![param] } else { invalid_enum(); Vec::new() })
    }
    /// glMateriali.
    fn glMateriali(face: u32, pname: u32, param: i32) {
        material_values(face, pname, |p| if p == MaterialParam::Shininess { vec![param as f32] } else { invalid_enum(); Vec::new() })
    }
}

entry_ptr! {
    /// glLightfv.
    fn glLightfv(light: u32, pname: u32, params: *const f32) {
        // SAFETY: the caller passes NULL or as many floats as the parameter takes.
        light_values(light, pname, |p| unsafe { read_n(params, p.n_values()) })
    }
    /// glLightiv: colours normalised from integers.
    fn glLightiv(light: u32, pname: u32, params: *const i32) {
        light_values(light, pname, |p| int_params(params, p.n_values(), is_color_param(p)))
    }
    /// glLightModelfv.
    fn glLightModelfv(pname: u32, params: *const f32) {
        // SAFETY: the caller passes NULL or as many floats as the parameter takes.
        light_model_values(pname, |p| unsafe { read_n(params, if p == LightModelParam::Ambient { 4 } else { 1 }) })
    }
    /// glLightModeliv.
    fn glLightModeliv(pname: u32, params: *const i32) {
        light_model_values(pname, |p| {
            let ambient = p == LightModelParam::Ambient;
            int_params(params, if ambient { 4 } else { 1 }, ambient)
        })
    }
    /// glMaterialfv.
    fn glMaterialfv(face: u32, pname: u32, params: *const f32) {
        // SAFETY: the caller passes NULL or as many floats as the parameter takes.
        material_values(face, pname, |p| unsafe { read_n(params, p.n_values()) })
    }
    /// glMaterialiv.
    fn glMaterialiv(face: u32, pname: u32, params: *const i32) {
        material_values(face, pname, |p| int_params(params, p.n_values(), p != MaterialParam::Shininess && p != MaterialParam::ColorIndexes))
    }
    /// glGetLightfv.
    fn glGetLightfv(light: u32, pname: u32, params: *mut f32) {
        if let (Some(l), Some(p)) = (typed(light, LightId::from_gl), typed(pname, LightParam::from_gl)) {
            let v = with_current(|c| c.get_light(l, p));
            // SAFETY: the caller passes NULL or room for the parameter's values.
            unsafe { write(params, &v) };
        }
    }
    /// glGetLightiv.
    fn glGetLightiv(light: u32, pname: u32, params: *mut i32) {
        if let (Some(l), Some(p)) = (typed(light, LightId::from_gl), typed(pname, LightParam::from_gl)) {
            let v = with_current(|c| c.get_light(l, p));
            let ints: Vec<i32> = v.iter().map(|&x| if is_color_param(p) { ((4_294_967_295.0 * f64::from(x) - 1.0) / 2.0) as i32 } else { x.round() as i32 }).collect();
            // SAFETY: the caller passes NULL or room for the parameter's values.
            unsafe { write(params, &ints) };
        }
    }
    /// glGetMaterialfv.
    fn glGetMaterialfv(face: u32, pname: u32, params: *mut f32) {
        if let (Some(f), Some(p)) = (typed(face, Face::from_gl), typed(pname, MaterialParam::from_gl)) {
            let v = with_current(|c| c.get_material(f, p));
            // SAFETY: the caller passes NULL or room for the parameter's values.
            unsafe { write(params, &v) };
        }
    }
    /// glGetMaterialiv.
    fn glGetMaterialiv(face: u32, pname: u32, params: *mut i32) {
        if let (Some(f), Some(p)) = (typed(face, Face::from_gl), typed(pname, MaterialParam::from_gl)) {
            let v = with_current(|c| c.get_material(f, p));
            let colour = p != MaterialParam::Shininess && p != MaterialParam::ColorIndexes;
            let ints: Vec<i32> = v.iter().map(|&x| if colour { ((4_294_967_295.0 * f64::from(x) - 1.0) / 2.0) as i32 } else { x.round() as i32 }).collect();
            // SAFETY: the caller passes NULL or room for the parameter's values.
            unsafe { write(params, &ints) };
        }
    }
    /// glLoadMatrixf.
    fn glLoadMatrixf(m: *const f32) {
        // SAFETY: the caller passes NULL or 16 floats.
        if let Some(m) = unsafe { read::<f32, 16>(m) } {
            with_current(|c| c.load_matrix(&m));
        }
    }
    /// glLoadMatrixd.
    fn glLoadMatrixd(m: *const f64) {
        // SAFETY: the caller passes NULL or 16 doubles.
        if let Some(m) = unsafe { read::<f64, 16>(m) } {
            with_current(|c| c.load_matrix(&matrix_d(m)));
        }
    }
    /// glMultMatrixf.
    fn glMultMatrixf(m: *const f32) {
        // SAFETY: the caller passes NULL or 16 floats.
        if let Some(m) = unsafe { read::<f32, 16>(m) } {
            with_current(|c| c.mult_matrix(&m));
        }
    }
    /// glMultMatrixd.
    fn glMultMatrixd(m: *const f64) {
        // SAFETY: the caller passes NULL or 16 doubles.
        if let Some(m) = unsafe { read::<f64, 16>(m) } {
            with_current(|c| c.mult_matrix(&matrix_d(m)));
        }
    }
    /// glLoadTransposeMatrixf (GL 1.3).
    fn glLoadTransposeMatrixf(m: *const f32) {
        // SAFETY: the caller passes NULL or 16 floats.
        if let Some(m) = unsafe { read::<f32, 16>(m) } {
            with_current(|c| c.load_matrix(&transpose(m)));
        }
    }
    /// glLoadTransposeMatrixd (GL 1.3).
    fn glLoadTransposeMatrixd(m: *const f64) {
        // SAFETY: the caller passes NULL or 16 doubles.
        if let Some(m) = unsafe { read::<f64, 16>(m) } {
            with_current(|c| c.load_matrix(&transpose(matrix_d(m))));
        }
    }
    /// glMultTransposeMatrixf (GL 1.3).
    fn glMultTransposeMatrixf(m: *const f32) {
        // SAFETY: the caller passes NULL or 16 floats.
        if let Some(m) = unsafe { read::<f32, 16>(m) } {
            with_current(|c| c.mult_matrix(&transpose(m)));
        }
    }
    /// glMultTransposeMatrixd (GL 1.3).
    fn glMultTransposeMatrixd(m: *const f64) {
        // SAFETY: the caller passes NULL or 16 doubles.
        if let Some(m) = unsafe { read::<f64, 16>(m) } {
            with_current(|c| c.mult_matrix(&transpose(matrix_d(m))));
        }
    }
    /// glCallLists: `n` names of `ty` at `lists`, each offset by glListBase.
    fn glCallLists(n: i32, ty: u32, lists: *const c_void) {
        if n < 0 {
            return with_current(|c| c.record_error(GlError::InvalidValue));
        }
        let n = n as usize;
        let p = lists.cast::<u8>();
        // SAFETY: the caller passes NULL or `n` names of type `ty` (2, 3 or 4 bytes each for the
        // GL_2_BYTES, GL_3_BYTES and GL_4_BYTES forms).
        let names: Vec<u32> = unsafe {
            match ty {
                GL_BYTE => read_n(p.cast::<i8>(), n).into_iter().map(|v| v as u32).collect(),
                GL_UNSIGNED_BYTE => read_n(p, n).into_iter().map(u32::from).collect(),
                GL_SHORT => read_n(p.cast::<i16>(), n).into_iter().map(|v| v as u32).collect(),
                GL_UNSIGNED_SHORT => read_n(p.cast::<u16>(), n).into_iter().map(u32::from).collect(),
                GL_INT => read_n(p.cast::<i32>(), n).into_iter().map(|v| v as u32).collect(),
                GL_UNSIGNED_INT => read_n(p.cast::<u32>(), n),
                GL_FLOAT => read_n(p.cast::<f32>(), n).into_iter().map(|v| v as u32).collect(),
                0x1407..=0x1409 => {
                    // GL_2_BYTES, GL_3_BYTES, GL_4_BYTES: big-endian byte groups.
                    let k = (ty - 0x1405) as usize;
                    read_n(p, n * k).chunks(k).map(|c| c.iter().fold(0u32, |a, &b| a << 8 | u32::from(b))).collect()
                }
                _ => {
                    invalid_enum();
                    return;
                }
            }
        };
        with_current(|c| c.call_lists(&names));
    }
    /// glGetBooleanv.
    fn glGetBooleanv(pname: u32, params: *mut u8) {
        if let Ok(v) = with_current(|c| c.get(pname).ok()).ok_or(()) {
            let b: Vec<u8> = v.to_bool().into_iter().map(u8::from).collect();
            // SAFETY: the caller passes NULL or room for the query's values.
            unsafe { write(params, &b) };
        }
    }
    /// glGetIntegerv.
    fn glGetIntegerv(pname: u32, params: *mut i32) {
        if let Ok(v) = with_current(|c| c.get(pname).ok()).ok_or(()) {
            // SAFETY: the caller passes NULL or room for the query's values.
            unsafe { write(params, &v.to_i32()) };
        }
    }
    /// glGetFloatv.
    fn glGetFloatv(pname: u32, params: *mut f32) {
        if let Ok(v) = with_current(|c| c.get(pname).ok()).ok_or(()) {
            let f: Vec<f32> = v.values.iter().map(|&x| x as f32).collect();
            // SAFETY: the caller passes NULL or room for the query's values.
            unsafe { write(params, &f) };
        }
    }
    /// glGetDoublev.
    fn glGetDoublev(pname: u32, params: *mut f64) {
        if let Ok(v) = with_current(|c| c.get(pname).ok()).ok_or(()) {
            // SAFETY: the caller passes NULL or room for the query's values.
            unsafe { write(params, &v.values) };
        }
    }
    /// glGetString: static NUL-terminated strings; NULL for an unknown name.
    fn glGetString(name: u32) -> *const u8 {
        let Some(n) = typed(name, StringName::from_gl) else { return std::ptr::null() };
        static STRINGS: OnceLock<[CString; 4]> = OnceLock::new();
        let strings = STRINGS.get_or_init(|| {
            [StringName::Vendor, StringName::Renderer, StringName::Version, StringName::Extensions]
                .map(|s| CString::new(crate::Context::get_string(s)).unwrap_or_default())
        });
        let i = match n {
            StringName::Vendor => 0,
            StringName::Renderer => 1,
            StringName::Version => 2,
            StringName::Extensions => 3,
        };
        strings[i].as_ptr().cast()
    }
    /// glReadPixels.
    fn glReadPixels(x: i32, y: i32, w: i32, h: i32, format: u32, ty: u32, pixels: *mut c_void) {
        let (Some(f), Some(t)) = (typed(format, PixelFormat::from_gl), typed(ty, DataType::from_gl)) else { return };
        if pixels.is_null() {
            return;
        }
        with_current(|c| {
            let len = c.read_pixels_len(w, h, f, t).unwrap_or(0);
            // SAFETY: `pixels` is non-null and by GL's contract has room for a w × h rectangle
            // of `format`/`ty` as the pack state lays it out, which is `len` bytes.
            let out = unsafe { std::slice::from_raw_parts_mut(pixels.cast::<u8>(), len) };
            c.read_pixels_into(x, y, w, h, f, t, out);
        });
    }
    /// glVertexPointer.
    fn glVertexPointer(size: i32, ty: u32, stride: i32, pointer: *const c_void) {
        if let Some(t) = typed(ty, DataType::from_gl) {
            with_current(|c| c.vertex_pointer(size, t, stride, pointer as usize));
        }
    }
    /// glNormalPointer.
    fn glNormalPointer(ty: u32, stride: i32, pointer: *const c_void) {
        if let Some(t) = typed(ty, DataType::from_gl) {
            with_current(|c| c.normal_pointer(t, stride, pointer as usize));
        }
    }
    /// glColorPointer.
    fn glColorPointer(size: i32, ty: u32, stride: i32, pointer: *const c_void) {
        if let Some(t) = typed(ty, DataType::from_gl) {
            with_current(|c| c.color_pointer(size, t, stride, pointer as usize));
        }
    }
    /// glDrawArrays from client memory or buffer objects.
    fn glDrawArrays(mode: u32, first: i32, count: i32) {
        if let Some(m) = typed(mode, Primitive::from_gl) {
            with_current(|c| c.draw_arrays_from(m, first, count, &RawMemory));
        }
    }
    /// glDrawElements.
    fn glDrawElements(mode: u32, count: i32, ty: u32, indices: *const c_void) {
        if let (Some(m), Some(t)) = (typed(mode, Primitive::from_gl), typed(ty, DataType::from_gl)) {
            with_current(|c| c.draw_elements_from(m, count, t, indices as usize, &RawMemory));
        }
    }
    /// glDrawRangeElements (GL 1.2): the range is a hint.
    fn glDrawRangeElements(mode: u32, _start: u32, _end: u32, count: i32, ty: u32, indices: *const c_void) {
        if let (Some(m), Some(t)) = (typed(mode, Primitive::from_gl), typed(ty, DataType::from_gl)) {
            with_current(|c| c.draw_elements_from(m, count, t, indices as usize, &RawMemory));
        }
    }
    /// glArrayElement.
    fn glArrayElement(i: i32) { with_current(|c| c.array_element_from(i, &RawMemory)) }
    /// glGenBuffers.
    fn glGenBuffers(n: i32, buffers: *mut u32) {
        let names = with_current(|c| c.gen_buffers(n));
        // SAFETY: the caller passes NULL or room for `n` names.
        unsafe { write(buffers, &names) };
    }
    /// glDeleteBuffers.
    fn glDeleteBuffers(n: i32, buffers: *const u32) {
        if n < 0 {
            return with_current(|c| c.record_error(GlError::InvalidValue));
        }
        // SAFETY: the caller passes NULL or `n` names.
        let names = unsafe { read_n(buffers, n as usize) };
        with_current(|c| c.delete_buffers(&names));
    }
    /// glBufferData.
    /// `usage` is a hint illum has no use for, but it must be one of GL's nine
    /// (GL_{STREAM,STATIC,DYNAMIC}_{DRAW,READ,COPY}): another is GL_INVALID_ENUM.
    fn glBufferData(target: u32, size: isize, data: *const c_void, usage: u32) {
        let Some(t) = typed(target, BufferTarget::from_gl) else { return };
        if size < 0 {
            return with_current(|c| c.record_error(GlError::InvalidValue));
        }
        if !matches!(usage, 0x88E0..=0x88E2 | 0x88E4..=0x88E6 | 0x88E8..=0x88EA) {
            return invalid_enum();
        }
        let bytes = (!data.is_null() && size > 0).then(|| {
            // SAFETY: the caller passes NULL or `size` readable bytes.
            unsafe { std::slice::from_raw_parts(data.cast::<u8>(), size as usize) }
        });
        with_current(|c| c.buffer_data(t, size, bytes));
    }
    /// glBufferSubData.
    fn glBufferSubData(target: u32, offset: isize, size: isize, data: *const c_void) {
        let Some(t) = typed(target, BufferTarget::from_gl) else { return };
        if data.is_null() || size < 0 {
            return with_current(|c| c.record_error(GlError::InvalidValue));
        }
        // SAFETY: `data` is non-null and the caller passes `size` readable bytes there.
        let bytes = unsafe { std::slice::from_raw_parts(data.cast::<u8>(), size as usize) };
        with_current(|c| c.buffer_sub_data(t, offset, bytes));
    }
    /// glPolygonStipple (no-op).
    fn glPolygonStipple(_mask: *const u8) { crate::unimplemented::warn("line and polygon stipple", "glPolygonStipple") }
    /// glBitmap: not implemented; records GL_INVALID_OPERATION and says so once on stderr.
    fn glBitmap(_w: i32, _h: i32, _xo: f32, _yo: f32, _xm: f32, _ym: f32, _b: *const u8) {
        not_built("bitmaps and pixel drawing", "glBitmap")
    }
    /// glDrawPixels: not implemented; records GL_INVALID_OPERATION and says so once on stderr.
    fn glDrawPixels(_w: i32, _h: i32, _f: u32, _ty: u32, _p: *const c_void) {
        not_built("bitmaps and pixel drawing", "glDrawPixels")
    }
    /// glEdgeFlagv (no-op: every edge is drawn).
    fn glEdgeFlagv(_flag: *const u8) {}
    /// glFeedbackBuffer: the values are copied to `buffer` when feedback mode ends.
    fn glFeedbackBuffer(size: i32, ty: u32, buffer: *mut f32) {
        if let Some(t) = typed(ty, FeedbackType::from_gl) {
            with_current(|c| c.feedback_buffer(size, t, buffer as usize));
        }
    }
}

entry! {
    /// glPolygonOffset (accepted; no offset is applied).
    fn glPolygonOffset(_factor: f32, _units: f32) { crate::unimplemented::warn("polygon offset", "glPolygonOffset") }
    /// glLineStipple (accepted; lines are solid).
    fn glLineStipple(_factor: i32, _pattern: u16) { crate::unimplemented::warn("line and polygon stipple", "glLineStipple") }
    /// glDrawBuffer.
    fn glDrawBuffer(mode: u32) { with_current(|c| c.draw_buffer(mode)) }
    /// glReadBuffer.
    fn glReadBuffer(mode: u32) { with_current(|c| c.read_buffer(mode)) }
    /// glEdgeFlag (accepted; every edge is drawn).
    fn glEdgeFlag(flag: u8) {
        if flag == 0 {
            crate::unimplemented::warn("edge flags", "glEdgeFlag(GL_FALSE)")
        }
    }
    /// glRasterPos2f (accepted; bitmaps and pixel drawing are not implemented).
    fn glRasterPos2f(_x: f32, _y: f32) { crate::unimplemented::warn("bitmaps and pixel drawing", "glRasterPos2f") }
    /// glRasterPos2i (accepted).
    fn glRasterPos2i(_x: i32, _y: i32) { crate::unimplemented::warn("bitmaps and pixel drawing", "glRasterPos2i") }
    /// glRasterPos3f (accepted).
    fn glRasterPos3f(_x: f32, _y: f32, _z: f32) { crate::unimplemented::warn("bitmaps and pixel drawing", "glRasterPos3f") }
    /// glPixelZoom (accepted).
    fn glPixelZoom(_x: f32, _y: f32) { crate::unimplemented::warn("bitmaps and pixel drawing", "glPixelZoom") }
    /// glPushAttrib.
    fn glPushAttrib(mask: u32) { with_current(|c| c.push_attrib(mask)) }
    /// glPopAttrib.
    fn glPopAttrib() { with_current(|c| c.pop_attrib()) }
    /// glIndexi (accepted; RGBA mode only).
    fn glIndexi(_c: i32) {}
    /// glPassThrough.
    fn glPassThrough(token: f32) { with_current(|c| c.pass_through(token)) }
    /// glRenderMode: leaving feedback mode copies the values into the feedback buffer.
    fn glRenderMode(mode: u32) -> i32 {
        let Some(m) = typed(mode, RenderMode::from_gl) else { return 0 };
        let (n, out) = with_current(|c| {
            let out = c.feedback_output().map(|(a, v)| (a, v.to_vec()));
            (c.render_mode(m), out)
        });
        if let Some((address, values)) = out {
            // SAFETY: `address` is the buffer glFeedbackBuffer was given, which GL's contract
            // keeps valid until feedback mode ends, with room for its `size` values; `values`
            // holds at most that many.
            unsafe { write(address as *mut f32, &values) };
        }
        n
    }
}
