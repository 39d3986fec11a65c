//! The GLU entry points: the viewing matrices (gluPerspective, gluLookAt, gluOrtho2D) and
//! error strings.

use std::ffi::{CStr, c_void};

use crate::glut::with_current;

/// Declares safe entry points.
macro_rules! entry {
    ($($(#[$m:meta])* fn $name:ident($($a:ident: $t:ty),* $(,)?) $(-> $r:ty)? $body:block)*) => {
        $(
            $(#[$m])*
            #[unsafe(no_mangle)]
            pub extern "C" fn $name($($a: $t),*) $(-> $r)? {
                super::guard(move || $body)
            }
        )*
    };
}

/// The text gluErrorString gives for a GL or GLU error code.
fn error_text(code: u32) -> &'static CStr {
    match code {
        0 => c"no error",
        0x0500 => c"invalid enumerant",
        0x0501 => c"invalid value",
        0x0502 => c"invalid operation",
        0x0503 => c"stack overflow",
        0x0504 => c"stack underflow",
        0x0505 => c"out of memory",
        _ => c"unknown error",
    }
}

entry! {
    /// gluPerspective.
    fn gluPerspective(fovy: f64, aspect: f64, z_near: f64, z_far: f64) {
        with_current(|c| c.glu_perspective(fovy, aspect, z_near, z_far))
    }
    /// gluLookAt.
    fn gluLookAt(ex: f64, ey: f64, ez: f64, cx: f64, cy: f64, cz: f64, ux: f64, uy: f64, uz: f64) {
        with_current(|c| c.glu_look_at([ex, ey, ez], [cx, cy, cz], [ux, uy, uz]))
    }
    /// gluOrtho2D.
    fn gluOrtho2D(l: f64, r: f64, b: f64, t: f64) { with_current(|c| c.glu_ortho_2d(l, r, b, t)) }
    /// gluErrorString: a static string for GL's error codes.
    fn gluErrorString(code: u32) -> *const u8 { error_text(code).as_ptr().cast() }
    /// gluGetString: GLU_VERSION (100800) and GLU_EXTENSIONS (100801).
    fn gluGetString(name: u32) -> *const u8 {
        match name {
            100_800 => c"1.3".as_ptr().cast(),
            100_801 => c"".as_ptr().cast(),
            _ => std::ptr::null(),
        }
    }
    /// gluBuild2DMipmaps: not implemented; says so and returns GLU_INVALID_OPERATION, so that
    /// a program that checks sees the failure (glTexImage2D and GL_GENERATE_MIPMAP work).
    fn gluBuild2DMipmaps(_t: u32, _i: i32, _w: i32, _h: i32, _f: u32, _ty: u32, _data: *const c_void) -> i32 {
        crate::unimplemented::refuse("gluBuild2DMipmaps", "gluBuild2DMipmaps", "GLU_INVALID_OPERATION");
        GLU_INVALID_OPERATION
    }
}

/// GLU's error for a call it cannot carry out.
const GLU_INVALID_OPERATION: i32 = 100_904;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_strings_name_gl_errors() {
        assert_eq!(error_text(0x0501), c"invalid value");
        assert_eq!(error_text(7), c"unknown error");
    }
}
