//! The entry points of the colour sum, fog and the per-fragment operations (GL 1.5 §3.9-3.10,
//! §4.1-4.2), glHint, and the client attribute stack.

use std::ffi::c_void;

use super::{invalid_enum, read, read_n, typed};
use crate::arrays::{norm_signed, norm_unsigned};
use crate::consts::*;
use crate::context::FogParam;
use crate::enums::*;
use crate::glut::with_current;

/// The values a glFog*v reads at `p`: four for GL_FOG_COLOR, one otherwise.
fn fog_count(pname: u32) -> usize {
    if pname == GL_FOG_COLOR { 4 } else { 1 }
}

fn blend_factors(f: [u32; 4]) -> Option<[illum_raster::fragment::BlendFactor; 4]> {
    let t = f.map(blend_factor_from_gl);
    if t.iter().any(Option::is_none) {
        invalid_enum();
        return None;
    }
    Some(t.map(|v| v.unwrap_or(illum_raster::fragment::BlendFactor::Zero)))
}

entry! {
    /// glScissor.
    fn glScissor(x: i32, y: i32, w: i32, h: i32) { with_current(|c| c.scissor(x, y, w, h)) }
    /// glAlphaFunc.
    fn glAlphaFunc(func: u32, reference: f32) {
        if let Some(f) = typed(func, depth_func_from_gl) {
            with_current(|c| c.alpha_func(f, reference));
        }
    }
    /// glStencilFunc.
    fn glStencilFunc(func: u32, reference: i32, mask: u32) {
        if let Some(f) = typed(func, depth_func_from_gl) {
            with_current(|c| c.stencil_func(f, reference, mask));
        }
    }
    /// glStencilOp.
    fn glStencilOp(fail: u32, zfail: u32, zpass: u32) {
        let ops = [fail, zfail, zpass].map(stencil_op_from_gl);
        match ops {
            [Some(a), Some(b), Some(c)] => with_current(|ctx| ctx.stencil_op(a, b, c)),
            _ => invalid_enum(),
        }
    }
    /// glStencilMask.
    fn glStencilMask(mask: u32) { with_current(|c| c.stencil_mask(mask)) }
    /// glClearStencil.
    fn glClearStencil(s: i32) { with_current(|c| c.clear_stencil(s)) }
    /// glClearIndex (colour-index mode: kept).
    fn glClearIndex(index: f32) { with_current(|c| c.clear_index(index)) }
    /// glClearAccum (no accumulation buffer: kept for glGet).
    fn glClearAccum(r: f32, g: f32, b: f32, a: f32) { with_current(|c| c.clear_accum(r, g, b, a)) }
    /// glIndexMask (colour-index mode: kept).
    fn glIndexMask(mask: u32) { with_current(|c| c.index_mask(mask)) }
    /// glBlendFunc.
    fn glBlendFunc(src: u32, dst: u32) {
        if let Some([s, d, _, _]) = blend_factors([src, dst, src, dst]) {
            with_current(|c| c.blend_func(s, d));
        }
    }
    /// glBlendFuncSeparate (GL 1.4).
    fn glBlendFuncSeparate(src_rgb: u32, dst_rgb: u32, src_alpha: u32, dst_alpha: u32) {
        if let Some([a, b, c, d]) = blend_factors([src_rgb, dst_rgb, src_alpha, dst_alpha]) {
            with_current(|ctx| ctx.blend_func_separate(a, b, c, d));
        }
    }
    /// glBlendFuncSeparateEXT (EXT_blend_func_separate).
    fn glBlendFuncSeparateEXT(src_rgb: u32, dst_rgb: u32, src_alpha: u32, dst_alpha: u32) {
        glBlendFuncSeparate(src_rgb, dst_rgb, src_alpha, dst_alpha)
    }
    /// glBlendEquation (GL 1.4).
    fn glBlendEquation(mode: u32) {
        if let Some(e) = typed(mode, blend_equation_from_gl) {
            with_current(|c| c.blend_equation(e));
        }
    }
    /// glBlendEquationEXT (EXT_blend_minmax).
    fn glBlendEquationEXT(mode: u32) { glBlendEquation(mode) }
    /// glBlendEquationSeparate (GL 2.0, EXT_blend_equation_separate).
    fn glBlendEquationSeparate(rgb: u32, alpha: u32) {
        match [rgb, alpha].map(blend_equation_from_gl) {
            [Some(a), Some(b)] => with_current(|c| c.blend_equation_separate(a, b)),
            _ => invalid_enum(),
        }
    }
    /// glBlendEquationSeparateEXT.
    fn glBlendEquationSeparateEXT(rgb: u32, alpha: u32) { glBlendEquationSeparate(rgb, alpha) }
    /// glBlendColor (GL 1.4).
    fn glBlendColor(r: f32, g: f32, b: f32, a: f32) { with_current(|c| c.blend_color(r, g, b, a)) }
    /// glBlendColorEXT (EXT_blend_color).
    fn glBlendColorEXT(r: f32, g: f32, b: f32, a: f32) { glBlendColor(r, g, b, a) }
    /// glLogicOp.
    fn glLogicOp(op: u32) {
        if let Some(o) = typed(op, logic_op_from_gl) {
            with_current(|c| c.logic_op(o));
        }
    }
    /// glColorMask.
    fn glColorMask(r: u8, g: u8, b: u8, a: u8) { with_current(|c| c.color_mask(r != 0, g != 0, b != 0, a != 0)) }
    /// glSampleCoverage (GL 1.3).
    fn glSampleCoverage(value: f32, invert: u8) { with_current(|c| c.sample_coverage(value, invert != 0)) }
    /// glSampleCoverageARB.
    fn glSampleCoverageARB(value: f32, invert: u8) { glSampleCoverage(value, invert) }
    /// glHint.
    fn glHint(target: u32, mode: u32) {
        match (HintTarget::from_gl(target), HintMode::from_gl(mode)) {
            (Some(t), Some(m)) => with_current(|c| c.hint(t, m)),
            _ => invalid_enum(),
        }
    }
    /// glFogf.
    fn glFogf(pname: u32, param: f32) { with_current(|c| c.fog(pname, FogParam::Float(&[param]))) }
    /// glFogi.
    fn glFogi(pname: u32, param: i32) { with_current(|c| c.fog(pname, FogParam::Int(&[param]))) }
    /// glFogCoordf (GL 1.4).
    fn glFogCoordf(c: f32) { with_current(|ctx| ctx.fog_coord(c)) }
    /// glFogCoordd (GL 1.4).
    fn glFogCoordd(c: f64) { with_current(|ctx| ctx.fog_coord(c as f32)) }
    /// glFogCoordfEXT.
    fn glFogCoordfEXT(c: f32) { glFogCoordf(c) }
    /// glFogCoorddEXT.
    fn glFogCoorddEXT(c: f64) { glFogCoordd(c) }
    /// glPushClientAttrib.
    fn glPushClientAttrib(mask: u32) { with_current(|c| c.push_client_attrib(mask)) }
    /// glPopClientAttrib.
    fn glPopClientAttrib() { with_current(|c| c.pop_client_attrib()) }
}

entry_ptr! {
    /// glFogfv.
    fn glFogfv(pname: u32, params: *const f32) {
        // SAFETY: the caller passes NULL or the parameter's values.
        let v = unsafe { read_n(params, fog_count(pname)) };
        if !v.is_empty() {
            with_current(|c| c.fog(pname, FogParam::Float(&v)));
        }
    }
    /// glFogiv.
    fn glFogiv(pname: u32, params: *const i32) {
        // SAFETY: the caller passes NULL or the parameter's values.
        let v = unsafe { read_n(params, fog_count(pname)) };
        if !v.is_empty() {
            with_current(|c| c.fog(pname, FogParam::Int(&v)));
        }
    }
    /// glFogCoordfv (GL 1.4).
    fn glFogCoordfv(c: *const f32) {
        // SAFETY: the caller passes NULL or one float.
        if let Some([v]) = unsafe { read::<f32, 1>(c) } {
            with_current(|ctx| ctx.fog_coord(v));
        }
    }
    /// glFogCoorddv (GL 1.4).
    fn glFogCoorddv(c: *const f64) {
        // SAFETY: the caller passes NULL or one double.
        if let Some([v]) = unsafe { read::<f64, 1>(c) } {
            with_current(|ctx| ctx.fog_coord(v as f32));
        }
    }
    /// glFogCoordfvEXT.
    fn glFogCoordfvEXT(c: *const f32) {
        // SAFETY: as glFogCoordfv's.
        unsafe { glFogCoordfv(c) }
    }
    /// glFogCoorddvEXT.
    fn glFogCoorddvEXT(c: *const f64) {
        // SAFETY: as glFogCoorddv's.
        unsafe { glFogCoorddv(c) }
    }
    /// glFogCoordPointer (GL 1.4).
    fn glFogCoordPointer(ty: u32, stride: i32, pointer: *const c_void) {
        if let Some(t) = typed(ty, DataType::from_gl) {
            with_current(|c| c.fog_coord_pointer(t, stride, pointer as usize));
        }
    }
    /// glFogCoordPointerEXT.
    fn glFogCoordPointerEXT(ty: u32, stride: i32, pointer: *const c_void) {
        // SAFETY: as glFogCoordPointer's (the pointer is not read here).
        unsafe { glFogCoordPointer(ty, stride, pointer) }
    }
    /// glSecondaryColorPointer (GL 1.4).
    fn glSecondaryColorPointer(size: i32, ty: u32, stride: i32, pointer: *const c_void) {
        if let Some(t) = typed(ty, DataType::from_gl) {
            with_current(|c| c.secondary_color_pointer(size, t, stride, pointer as usize));
        }
    }
    /// glSecondaryColorPointerEXT.
    fn glSecondaryColorPointerEXT(size: i32, ty: u32, stride: i32, pointer: *const c_void) {
        // SAFETY: as glSecondaryColorPointer's (the pointer is not read here).
        unsafe { glSecondaryColorPointer(size, ty, stride, pointer) }
    }
}

/// A secondary colour component of a C type, normalised as GL 2.1 Table 2.9 says.
trait Component: Copy {
    fn norm(self) -> f32;
}

macro_rules! component {
    ($t:ty, unsigned $bits:literal) => {
        impl Component for $t {
            fn norm(self) -> f32 {
                norm_unsigned(f64::from(self), $bits, true)
            }
        }
    };
    ($t:ty, signed $bits:literal) => {
        impl Component for $t {
            fn norm(self) -> f32 {
                norm_signed(f64::from(self), $bits, true)
            }
        }
    };
    ($t:ty, float) => {
        impl Component for $t {
            fn norm(self) -> f32 {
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

fn secondary<T: Component>(v: [T; 3]) {
    with_current(|c| c.secondary_color(v[0].norm(), v[1].norm(), v[2].norm()));
}

macro_rules! secondary_fns {
    ($($f:ident, $fv:ident, $fe:ident, $fve:ident, $t:ty;)*) => {
        entry! { $(
            #[doc = concat!("`", stringify!($f), "` (GL 1.4): the current secondary colour.")]
            fn $f(r: $t, g: $t, b: $t) { secondary::<$t>([r, g, b]) }
            #[doc = concat!("`", stringify!($fe), "`: as `", stringify!($f), "`.")]
            fn $fe(r: $t, g: $t, b: $t) { secondary::<$t>([r, g, b]) }
        )* }
        entry_ptr! { $(
            #[doc = concat!("`", stringify!($fv), "` (GL 1.4): the current secondary colour from an array.")]
            fn $fv(v: *const $t) {
                // SAFETY: the caller passes NULL or three components.
                if let Some(a) = unsafe { read::<$t, 3>(v) } {
                    secondary::<$t>(a);
                }
            }
            #[doc = concat!("`", stringify!($fve), "`: as `", stringify!($fv), "`.")]
            fn $fve(v: *const $t) {
                // SAFETY: the caller passes NULL or three components.
                if let Some(a) = unsafe { read::<$t, 3>(v) } {
                    secondary::<$t>(a);
                }
            }
        )* }
    };
}

secondary_fns! {
    glSecondaryColor3b, glSecondaryColor3bv, glSecondaryColor3bEXT, glSecondaryColor3bvEXT, i8;
    glSecondaryColor3ub, glSecondaryColor3ubv, glSecondaryColor3ubEXT, glSecondaryColor3ubvEXT, u8;
    glSecondaryColor3s, glSecondaryColor3sv, glSecondaryColor3sEXT, glSecondaryColor3svEXT, i16;
    glSecondaryColor3us, glSecondaryColor3usv, glSecondaryColor3usEXT, glSecondaryColor3usvEXT, u16;
    glSecondaryColor3i, glSecondaryColor3iv, glSecondaryColor3iEXT, glSecondaryColor3ivEXT, i32;
    glSecondaryColor3ui, glSecondaryColor3uiv, glSecondaryColor3uiEXT, glSecondaryColor3uivEXT, u32;
    glSecondaryColor3f, glSecondaryColor3fv, glSecondaryColor3fEXT, glSecondaryColor3fvEXT, f32;
    glSecondaryColor3d, glSecondaryColor3dv, glSecondaryColor3dEXT, glSecondaryColor3dvEXT, f64;
}
