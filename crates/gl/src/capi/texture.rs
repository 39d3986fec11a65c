//! The texturing entry points (GL 1.1-1.5 §3.8, §2.7, §2.10.4): texture objects, images,
//! parameters, environments, coordinate generation, multitexture and texture coordinates, with
//! the ARB and EXT names of the extensions they came from (ARB_multitexture, EXT_texture3D,
//! EXT_texture_object, ARB_texture_compression), which older programs call.
//!
//! Image data is read from the application's memory for exactly the bytes the unpack state
//! says the image occupies; images are written back (glGetTexImage) into exactly the bytes the
//! pack state says.

use std::ffi::c_void;

use super::{read, read_n, with_current, write};
use crate::consts::*;
use crate::enums::DataType;

/// The bytes of an image at `data` as the unpack state lays it out: `None` for NULL, an empty
/// slice where the format or type is invalid (the command then records their error first).
///
/// # Safety
/// `data` is NULL or points to the image GL's unpack rules describe.
unsafe fn image_bytes<'a>(data: *const c_void, format: u32, ty: u32, size: [i32; 3]) -> Option<&'a [u8]> {
    if data.is_null() {
        return None;
    }
    let n = size.map(|v| v.max(0) as usize);
    let len = with_current(|c| c.unpack_len(format, ty, n)).unwrap_or(0);
    // SAFETY: by GL's contract the application's image occupies `len` readable bytes at
    // `data`: exactly the extent the unpack state gives for these dimensions, format and type.
    Some(unsafe { std::slice::from_raw_parts(data.cast::<u8>(), len) })
}

/// glTexImage*.
#[allow(clippy::too_many_arguments)]
fn tex_image(
    target: u32,
    dims: usize,
    level: i32,
    internal: i32,
    size: [i32; 3],
    border: i32,
    format: u32,
    ty: u32,
    data: *const c_void,
) {
    // SAFETY: the caller passes NULL or the image (glTexImage's contract).
    let bytes = unsafe { image_bytes(data, format, ty, size) };
    with_current(|c| c.tex_image(target, dims, level, internal, size, border, format, ty, bytes));
}

/// glTexSubImage*.
#[allow(clippy::too_many_arguments)]
fn tex_sub_image(
    target: u32,
    dims: usize,
    level: i32,
    offset: [i32; 3],
    size: [i32; 3],
    format: u32,
    ty: u32,
    data: *const c_void,
) {
    // SAFETY: the caller passes NULL or the image (glTexSubImage's contract).
    let bytes = unsafe { image_bytes(data, format, ty, size) }.unwrap_or(&[]);
    with_current(|c| c.tex_sub_image(target, dims, level, offset, size, format, ty, bytes));
}

/// The values of a vector parameter read as floats (`n` of them).
///
/// # Safety
/// `p` is NULL or points to `n` values.
unsafe fn floats<T: Copy + Into<f64>>(p: *const T, n: usize) -> Vec<f32> {
    // SAFETY: passed on from the caller.
    unsafe { read_n(p, n) }.into_iter().map(|v| v.into() as f32).collect()
}

/// How many values a texture, environment or generation parameter has.
fn count(pname: u32) -> usize {
    match pname {
        GL_TEXTURE_BORDER_COLOR | GL_TEXTURE_ENV_COLOR | GL_OBJECT_PLANE | GL_EYE_PLANE => 4,
        _ => 1,
    }
}

/// Writes a state value as glGet*v of the given type would.
///
/// # Safety
/// `out` is NULL or has room for the value's components.
unsafe fn put_f(out: *mut f32, v: Option<crate::StateValue>) {
    if let Some(v) = v {
        let f: Vec<f32> = v.values.iter().map(|&x| x as f32).collect();
        // SAFETY: passed on from the caller.
        unsafe { write(out, &f) };
    }
}

/// # Safety
/// As [`put_f`].
unsafe fn put_i(out: *mut i32, v: Option<crate::StateValue>) {
    if let Some(v) = v {
        // SAFETY: passed on from the caller.
        unsafe { write(out, &v.to_i32()) };
    }
}

/// # Safety
/// As [`put_f`].
unsafe fn put_d(out: *mut f64, v: Option<crate::StateValue>) {
    if let Some(v) = v {
        // SAFETY: passed on from the caller.
        unsafe { write(out, &v.values) };
    }
}

entry! {
    /// glBindTexture.
    fn glBindTexture(target: u32, texture: u32) { with_current(|c| c.bind_texture(target, texture)) }
    /// glBindTextureEXT (EXT_texture_object).
    fn glBindTextureEXT(target: u32, texture: u32) { with_current(|c| c.bind_texture(target, texture)) }
    /// glIsTexture.
    fn glIsTexture(texture: u32) -> u8 { u8::from(with_current(|c| c.is_texture(texture))) }
    /// glIsTextureEXT.
    fn glIsTextureEXT(texture: u32) -> u8 { u8::from(with_current(|c| c.is_texture(texture))) }
    /// glActiveTexture (GL 1.3).
    fn glActiveTexture(texture: u32) { with_current(|c| c.active_texture(texture)) }
    /// glActiveTextureARB.
    fn glActiveTextureARB(texture: u32) { with_current(|c| c.active_texture(texture)) }
    /// glClientActiveTexture (GL 1.3).
    fn glClientActiveTexture(texture: u32) { with_current(|c| c.client_active_texture(texture)) }
    /// glClientActiveTextureARB.
    fn glClientActiveTextureARB(texture: u32) { with_current(|c| c.client_active_texture(texture)) }
    /// glTexParameterf.
    fn glTexParameterf(target: u32, pname: u32, param: f32) { with_current(|c| c.tex_parameter(target, pname, &[param])) }
    /// glTexParameteri.
    fn glTexParameteri(target: u32, pname: u32, param: i32) { with_current(|c| c.tex_parameter(target, pname, &crate::int_params(pname, &[param]))) }
    /// glTexEnvf.
    fn glTexEnvf(target: u32, pname: u32, param: f32) { with_current(|c| c.tex_env(target, pname, &[param])) }
    /// glTexEnvi.
    fn glTexEnvi(target: u32, pname: u32, param: i32) { with_current(|c| c.tex_env(target, pname, &[param as f32])) }
    /// glTexGenf.
    fn glTexGenf(coord: u32, pname: u32, param: f32) { with_current(|c| c.tex_gen_scalar(coord, pname, param)) }
    /// glTexGeni.
    fn glTexGeni(coord: u32, pname: u32, param: i32) { with_current(|c| c.tex_gen_scalar(coord, pname, param as f32)) }
    /// glTexGend.
    fn glTexGend(coord: u32, pname: u32, param: f64) { with_current(|c| c.tex_gen_scalar(coord, pname, param as f32)) }
    /// glCopyTexImage1D.
    fn glCopyTexImage1D(target: u32, level: i32, internal: u32, x: i32, y: i32, width: i32, border: i32) {
        with_current(|c| c.copy_tex_image(target, 1, level, internal, [x, y, width, 1], border))
    }
    /// glCopyTexImage2D.
    fn glCopyTexImage2D(target: u32, level: i32, internal: u32, x: i32, y: i32, width: i32, height: i32, border: i32) {
        with_current(|c| c.copy_tex_image(target, 2, level, internal, [x, y, width, height], border))
    }
    /// glCopyTexSubImage1D.
    fn glCopyTexSubImage1D(target: u32, level: i32, xoffset: i32, x: i32, y: i32, width: i32) {
        with_current(|c| c.copy_tex_sub_image(target, 1, level, [xoffset, 0, 0], [x, y, width, 1]))
    }
    /// glCopyTexSubImage2D.
    fn glCopyTexSubImage2D(target: u32, level: i32, xoffset: i32, yoffset: i32, x: i32, y: i32, width: i32, height: i32) {
        with_current(|c| c.copy_tex_sub_image(target, 2, level, [xoffset, yoffset, 0], [x, y, width, height]))
    }
    /// glCopyTexSubImage3D (GL 1.2).
    fn glCopyTexSubImage3D(target: u32, level: i32, xoffset: i32, yoffset: i32, zoffset: i32, x: i32, y: i32, width: i32, height: i32) {
        with_current(|c| c.copy_tex_sub_image(target, 3, level, [xoffset, yoffset, zoffset], [x, y, width, height]))
    }
    /// glCopyTexSubImage3DEXT.
    fn glCopyTexSubImage3DEXT(target: u32, level: i32, xoffset: i32, yoffset: i32, zoffset: i32, x: i32, y: i32, width: i32, height: i32) {
        with_current(|c| c.copy_tex_sub_image(target, 3, level, [xoffset, yoffset, zoffset], [x, y, width, height]))
    }
}

entry_ptr! {
    /// glGenTextures.
    fn glGenTextures(n: i32, textures: *mut u32) {
        let names = with_current(|c| c.gen_textures(n));
        // SAFETY: the caller passes NULL or room for `n` names.
        unsafe { write(textures, &names) };
    }
    /// glGenTexturesEXT.
    fn glGenTexturesEXT(n: i32, textures: *mut u32) {
        // SAFETY: passed on.
        unsafe { glGenTextures(n, textures) }
    }
    /// glDeleteTextures.
    fn glDeleteTextures(n: i32, textures: *const u32) {
        if n < 0 {
            return with_current(|c| c.record_error(crate::GlError::InvalidValue));
        }
        // SAFETY: the caller passes NULL or `n` names.
        let names = unsafe { read_n(textures, n as usize) };
        with_current(|c| c.delete_textures(&names));
    }
    /// glDeleteTexturesEXT.
    fn glDeleteTexturesEXT(n: i32, textures: *const u32) {
        // SAFETY: passed on.
        unsafe { glDeleteTextures(n, textures) }
    }
    /// glAreTexturesResident: every texture is resident, so `residences` is not written.
    fn glAreTexturesResident(n: i32, textures: *const u32, residences: *mut u8) -> u8 {
        let _ = residences;
        if n < 0 {
            with_current(|c| c.record_error(crate::GlError::InvalidValue));
            return 0;
        }
        // SAFETY: the caller passes NULL or `n` names.
        let names = unsafe { read_n(textures, n as usize) };
        u8::from(with_current(|c| c.are_textures_resident(&names)))
    }
    /// glAreTexturesResidentEXT.
    fn glAreTexturesResidentEXT(n: i32, textures: *const u32, residences: *mut u8) -> u8 {
        // SAFETY: passed on.
        unsafe { glAreTexturesResident(n, textures, residences) }
    }
    /// glPrioritizeTextures.
    fn glPrioritizeTextures(n: i32, textures: *const u32, priorities: *const f32) {
        if n < 0 {
            return with_current(|c| c.record_error(crate::GlError::InvalidValue));
        }
        // SAFETY: the caller passes NULL or `n` names and priorities.
        let (names, p) = unsafe { (read_n(textures, n as usize), read_n(priorities, n as usize)) };
        with_current(|c| c.prioritize_textures(&names, &p));
    }
    /// glPrioritizeTexturesEXT.
    fn glPrioritizeTexturesEXT(n: i32, textures: *const u32, priorities: *const f32) {
        // SAFETY: passed on.
        unsafe { glPrioritizeTextures(n, textures, priorities) }
    }
    /// glTexImage1D.
    fn glTexImage1D(target: u32, level: i32, internal: i32, width: i32, border: i32, format: u32, ty: u32, data: *const c_void) {
        tex_image(target, 1, level, internal, [width, 1, 1], border, format, ty, data)
    }
    /// glTexImage2D.
    fn glTexImage2D(target: u32, level: i32, internal: i32, width: i32, height: i32, border: i32, format: u32, ty: u32, data: *const c_void) {
        tex_image(target, 2, level, internal, [width, height, 1], border, format, ty, data)
    }
    /// glTexImage3D (GL 1.2).
    fn glTexImage3D(target: u32, level: i32, internal: i32, width: i32, height: i32, depth: i32, border: i32, format: u32, ty: u32, data: *const c_void) {
        tex_image(target, 3, level, internal, [width, height, depth], border, format, ty, data)
    }
    /// glTexImage3DEXT.
    fn glTexImage3DEXT(target: u32, level: i32, internal: u32, width: i32, height: i32, depth: i32, border: i32, format: u32, ty: u32, data: *const c_void) {
        tex_image(target, 3, level, internal as i32, [width, height, depth], border, format, ty, data)
    }
    /// glTexSubImage1D.
    fn glTexSubImage1D(target: u32, level: i32, xoffset: i32, width: i32, format: u32, ty: u32, data: *const c_void) {
        tex_sub_image(target, 1, level, [xoffset, 0, 0], [width, 1, 1], format, ty, data)
    }
    /// glTexSubImage2D.
    fn glTexSubImage2D(target: u32, level: i32, xoffset: i32, yoffset: i32, width: i32, height: i32, format: u32, ty: u32, data: *const c_void) {
        tex_sub_image(target, 2, level, [xoffset, yoffset, 0], [width, height, 1], format, ty, data)
    }
    /// glTexSubImage3D (GL 1.2).
    fn glTexSubImage3D(target: u32, level: i32, xoffset: i32, yoffset: i32, zoffset: i32, width: i32, height: i32, depth: i32, format: u32, ty: u32, data: *const c_void) {
        tex_sub_image(target, 3, level, [xoffset, yoffset, zoffset], [width, height, depth], format, ty, data)
    }
    /// glTexSubImage3DEXT.
    fn glTexSubImage3DEXT(target: u32, level: i32, xoffset: i32, yoffset: i32, zoffset: i32, width: i32, height: i32, depth: i32, format: u32, ty: u32, data: *const c_void) {
        tex_sub_image(target, 3, level, [xoffset, yoffset, zoffset], [width, height, depth], format, ty, data)
    }
    /// glGetTexImage: the image packed by the pack state into `pixels`.
    fn glGetTexImage(target: u32, level: i32, format: u32, ty: u32, pixels: *mut c_void) {
        if pixels.is_null() {
            return;
        }
        with_current(|c| {
            let Some(len) = c.get_tex_image_len(target, level, format, ty) else { return };
            // SAFETY: by GL's contract `pixels` has room for the image as the pack state lays
            // it out, which is `len` bytes.
            let out = unsafe { std::slice::from_raw_parts_mut(pixels.cast::<u8>(), len) };
            c.get_tex_image(target, level, format, ty, out);
        });
    }
    /// glTexParameterfv.
    fn glTexParameterfv(target: u32, pname: u32, params: *const f32) {
        // SAFETY: the caller passes NULL or the parameter's values.
        let v = unsafe { read_n(params, count(pname)) };
        with_current(|c| c.tex_parameter(target, pname, &v));
    }
    /// glTexParameteriv.
    fn glTexParameteriv(target: u32, pname: u32, params: *const i32) {
        // SAFETY: the caller passes NULL or the parameter's values.
        let v = unsafe { read_n(params, count(pname)) };
        with_current(|c| c.tex_parameter(target, pname, &crate::int_params(pname, &v)));
    }
    /// glGetTexParameterfv.
    fn glGetTexParameterfv(target: u32, pname: u32, params: *mut f32) {
        let v = with_current(|c| c.get_tex_parameter(target, pname).ok());
        // SAFETY: the caller passes NULL or room for the parameter's values.
        unsafe { put_f(params, v) };
    }
    /// glGetTexParameteriv.
    fn glGetTexParameteriv(target: u32, pname: u32, params: *mut i32) {
        let v = with_current(|c| c.get_tex_parameter(target, pname).ok());
        // SAFETY: the caller passes NULL or room for the parameter's values.
        unsafe { put_i(params, v) };
    }
    /// glGetTexLevelParameterfv.
    fn glGetTexLevelParameterfv(target: u32, level: i32, pname: u32, params: *mut f32) {
        let v = with_current(|c| c.get_tex_level_parameter(target, level, pname).ok());
        // SAFETY: the caller passes NULL or room for one value.
        unsafe { put_f(params, v) };
    }
    /// glGetTexLevelParameteriv.
    fn glGetTexLevelParameteriv(target: u32, level: i32, pname: u32, params: *mut i32) {
        let v = with_current(|c| c.get_tex_level_parameter(target, level, pname).ok());
        // SAFETY: the caller passes NULL or room for one value.
        unsafe { put_i(params, v) };
    }
    /// glTexEnvfv.
    fn glTexEnvfv(target: u32, pname: u32, params: *const f32) {
        // SAFETY: the caller passes NULL or the parameter's values.
        let v = unsafe { read_n(params, count(pname)) };
        with_current(|c| c.tex_env(target, pname, &v));
    }
    /// glTexEnviv.
    fn glTexEnviv(target: u32, pname: u32, params: *const i32) {
        // SAFETY: the caller passes NULL or the parameter's values.
        let v = unsafe { read_n(params, count(pname)) };
        with_current(|c| c.tex_env(target, pname, &crate::int_params(pname, &v)));
    }
    /// glGetTexEnvfv.
    fn glGetTexEnvfv(target: u32, pname: u32, params: *mut f32) {
        let v = with_current(|c| c.get_tex_env(target, pname).ok());
        // SAFETY: the caller passes NULL or room for the parameter's values.
        unsafe { put_f(params, v) };
    }
    /// glGetTexEnviv.
    fn glGetTexEnviv(target: u32, pname: u32, params: *mut i32) {
        let v = with_current(|c| c.get_tex_env(target, pname).ok());
        // SAFETY: the caller passes NULL or room for the parameter's values.
        unsafe { put_i(params, v) };
    }
    /// glTexGenfv.
    fn glTexGenfv(coord: u32, pname: u32, params: *const f32) {
        // SAFETY: the caller passes NULL or the parameter's values.
        let v = unsafe { floats(params, count(pname)) };
        with_current(|c| c.tex_gen(coord, pname, &v));
    }
    /// glTexGeniv.
    fn glTexGeniv(coord: u32, pname: u32, params: *const i32) {
        // SAFETY: the caller passes NULL or the parameter's values.
        let v = unsafe { floats(params, count(pname)) };
        with_current(|c| c.tex_gen(coord, pname, &v));
    }
    /// glTexGendv.
    fn glTexGendv(coord: u32, pname: u32, params: *const f64) {
        // SAFETY: the caller passes NULL or the parameter's values.
        let v = unsafe { floats(params, count(pname)) };
        with_current(|c| c.tex_gen(coord, pname, &v));
    }
    /// glGetTexGenfv.
    fn glGetTexGenfv(coord: u32, pname: u32, params: *mut f32) {
        let v = with_current(|c| c.get_tex_gen(coord, pname).ok());
        // SAFETY: the caller passes NULL or room for the parameter's values.
        unsafe { put_f(params, v) };
    }
    /// glGetTexGeniv.
    fn glGetTexGeniv(coord: u32, pname: u32, params: *mut i32) {
        let v = with_current(|c| c.get_tex_gen(coord, pname).ok());
        // SAFETY: the caller passes NULL or room for the parameter's values.
        unsafe { put_i(params, v) };
    }
    /// glGetTexGendv.
    fn glGetTexGendv(coord: u32, pname: u32, params: *mut f64) {
        let v = with_current(|c| c.get_tex_gen(coord, pname).ok());
        // SAFETY: the caller passes NULL or room for the parameter's values.
        unsafe { put_d(params, v) };
    }
    /// glTexCoordPointer for the client-active unit (GL_INVALID_ENUM for other types).
    fn glTexCoordPointer(size: i32, ty: u32, stride: i32, pointer: *const c_void) {
        match DataType::from_gl(ty) {
            Some(t) => with_current(|c| c.tex_coord_pointer(size, t, stride, pointer as usize)),
            None => super::invalid_enum(),
        }
    }
    /// glCompressedTexImage1D: no compressed format is supported (GL_INVALID_ENUM).
    fn glCompressedTexImage1D(_t: u32, _l: i32, _i: u32, _w: i32, _b: i32, _s: i32, _d: *const c_void) { with_current(|c| c.compressed_tex_image()) }
    /// glCompressedTexImage2D (GL_INVALID_ENUM).
    fn glCompressedTexImage2D(_t: u32, _l: i32, _i: u32, _w: i32, _h: i32, _b: i32, _s: i32, _d: *const c_void) { with_current(|c| c.compressed_tex_image()) }
    /// glCompressedTexImage3D (GL_INVALID_ENUM).
    fn glCompressedTexImage3D(_t: u32, _l: i32, _i: u32, _w: i32, _h: i32, _d: i32, _b: i32, _s: i32, _p: *const c_void) { with_current(|c| c.compressed_tex_image()) }
    /// glCompressedTexSubImage1D (GL_INVALID_ENUM).
    fn glCompressedTexSubImage1D(_t: u32, _l: i32, _x: i32, _w: i32, _f: u32, _s: i32, _d: *const c_void) { with_current(|c| c.compressed_tex_image()) }
    /// glCompressedTexSubImage2D (GL_INVALID_ENUM).
    fn glCompressedTexSubImage2D(_t: u32, _l: i32, _x: i32, _y: i32, _w: i32, _h: i32, _f: u32, _s: i32, _d: *const c_void) { with_current(|c| c.compressed_tex_image()) }
    /// glCompressedTexSubImage3D (GL_INVALID_ENUM).
    fn glCompressedTexSubImage3D(_t: u32, _l: i32, _x: i32, _y: i32, _z: i32, _w: i32, _h: i32, _d: i32, _f: u32, _s: i32, _p: *const c_void) { with_current(|c| c.compressed_tex_image()) }
    /// glGetCompressedTexImage: no image is compressed (GL_INVALID_OPERATION).
    fn glGetCompressedTexImage(_t: u32, _l: i32, _p: *mut c_void) { with_current(|c| c.get_compressed_tex_image()) }
}

/// Declares glTexCoord{n}{t}, glTexCoord{n}{t}v, glMultiTexCoord{n}{t}(ARB)(v) for one
/// component type: n = 1..4 components, the rest (t = 0, r = 0, q = 1) filled in.
macro_rules! tex_coords {
    ($t:ty, $tc1:ident $tc2:ident $tc3:ident $tc4:ident,
     $tv1:ident $tv2:ident $tv3:ident $tv4:ident,
     $m1:ident $m2:ident $m3:ident $m4:ident,
     $mv1:ident $mv2:ident $mv3:ident $mv4:ident,
     $a1:ident $a2:ident $a3:ident $a4:ident,
     $av1:ident $av2:ident $av3:ident $av4:ident) => {
        entry! {
            /// glTexCoord1.
            fn $tc1(s: $t) { with_current(|c| c.tex_coord(s as f32, 0.0, 0.0, 1.0)) }
            /// glTexCoord2.
            fn $tc2(s: $t, t: $t) { with_current(|c| c.tex_coord(s as f32, t as f32, 0.0, 1.0)) }
            /// glTexCoord3.
            fn $tc3(s: $t, t: $t, r: $t) { with_current(|c| c.tex_coord(s as f32, t as f32, r as f32, 1.0)) }
            /// glTexCoord4.
            fn $tc4(s: $t, t: $t, r: $t, q: $t) { with_current(|c| c.tex_coord(s as f32, t as f32, r as f32, q as f32)) }
            /// glMultiTexCoord1.
            fn $m1(u: u32, s: $t) { with_current(|c| c.multi_tex_coord(u, s as f32, 0.0, 0.0, 1.0)) }
            /// glMultiTexCoord2.
            fn $m2(u: u32, s: $t, t: $t) { with_current(|c| c.multi_tex_coord(u, s as f32, t as f32, 0.0, 1.0)) }
            /// glMultiTexCoord3.
            fn $m3(u: u32, s: $t, t: $t, r: $t) { with_current(|c| c.multi_tex_coord(u, s as f32, t as f32, r as f32, 1.0)) }
            /// glMultiTexCoord4.
            fn $m4(u: u32, s: $t, t: $t, r: $t, q: $t) { with_current(|c| c.multi_tex_coord(u, s as f32, t as f32, r as f32, q as f32)) }
            /// glMultiTexCoord1ARB.
            fn $a1(u: u32, s: $t) { $m1(u, s) }
            /// glMultiTexCoord2ARB.
            fn $a2(u: u32, s: $t, t: $t) { $m2(u, s, t) }
            /// glMultiTexCoord3ARB.
            fn $a3(u: u32, s: $t, t: $t, r: $t) { $m3(u, s, t, r) }
            /// glMultiTexCoord4ARB.
            fn $a4(u: u32, s: $t, t: $t, r: $t, q: $t) { $m4(u, s, t, r, q) }
        }
        entry_ptr! {
            /// glTexCoord1v.
            fn $tv1(v: *const $t) {
                // SAFETY: the caller passes NULL or 1 value.
                if let Some([s]) = unsafe { read::<$t, 1>(v) } { $tc1(s) }
            }
            /// glTexCoord2v.
            fn $tv2(v: *const $t) {
                // SAFETY: the caller passes NULL or 2 values.
                if let Some([s, t]) = unsafe { read::<$t, 2>(v) } { $tc2(s, t) }
            }
            /// glTexCoord3v.
            fn $tv3(v: *const $t) {
                // SAFETY: the caller passes NULL or 3 values.
                if let Some([s, t, r]) = unsafe { read::<$t, 3>(v) } { $tc3(s, t, r) }
            }
            /// glTexCoord4v.
            fn $tv4(v: *const $t) {
                // SAFETY: the caller passes NULL or 4 values.
                if let Some([s, t, r, q]) = unsafe { read::<$t, 4>(v) } { $tc4(s, t, r, q) }
            }
            /// glMultiTexCoord1v.
            fn $mv1(u: u32, v: *const $t) {
                // SAFETY: the caller passes NULL or 1 value.
                if let Some([s]) = unsafe { read::<$t, 1>(v) } { $m1(u, s) }
            }
            /// glMultiTexCoord2v.
            fn $mv2(u: u32, v: *const $t) {
                // SAFETY: the caller passes NULL or 2 values.
                if let Some([s, t]) = unsafe { read::<$t, 2>(v) } { $m2(u, s, t) }
            }
            /// glMultiTexCoord3v.
            fn $mv3(u: u32, v: *const $t) {
                // SAFETY: the caller passes NULL or 3 values.
                if let Some([s, t, r]) = unsafe { read::<$t, 3>(v) } { $m3(u, s, t, r) }
            }
            /// glMultiTexCoord4v.
            fn $mv4(u: u32, v: *const $t) {
                // SAFETY: the caller passes NULL or 4 values.
                if let Some([s, t, r, q]) = unsafe { read::<$t, 4>(v) } { $m4(u, s, t, r, q) }
            }
            /// glMultiTexCoord1vARB.
            fn $av1(u: u32, v: *const $t) {
                // SAFETY: passed on.
                unsafe { $mv1(u, v) }
            }
            /// glMultiTexCoord2vARB.
            fn $av2(u: u32, v: *const $t) {
                // SAFETY: passed on.
                unsafe { $mv2(u, v) }
            }
            /// glMultiTexCoord3vARB.
            fn $av3(u: u32, v: *const $t) {
                // SAFETY: passed on.
                unsafe { $mv3(u, v) }
            }
            /// glMultiTexCoord4vARB.
            fn $av4(u: u32, v: *const $t) {
                // SAFETY: passed on.
                unsafe { $mv4(u, v) }
            }
        }
    };
}

tex_coords!(f32, glTexCoord1f glTexCoord2f glTexCoord3f glTexCoord4f,
    glTexCoord1fv glTexCoord2fv glTexCoord3fv glTexCoord4fv,
    glMultiTexCoord1f glMultiTexCoord2f glMultiTexCoord3f glMultiTexCoord4f,
    glMultiTexCoord1fv glMultiTexCoord2fv glMultiTexCoord3fv glMultiTexCoord4fv,
    glMultiTexCoord1fARB glMultiTexCoord2fARB glMultiTexCoord3fARB glMultiTexCoord4fARB,
    glMultiTexCoord1fvARB glMultiTexCoord2fvARB glMultiTexCoord3fvARB glMultiTexCoord4fvARB);
tex_coords!(f64, glTexCoord1d glTexCoord2d glTexCoord3d glTexCoord4d,
    glTexCoord1dv glTexCoord2dv glTexCoord3dv glTexCoord4dv,
    glMultiTexCoord1d glMultiTexCoord2d glMultiTexCoord3d glMultiTexCoord4d,
    glMultiTexCoord1dv glMultiTexCoord2dv glMultiTexCoord3dv glMultiTexCoord4dv,
    glMultiTexCoord1dARB glMultiTexCoord2dARB glMultiTexCoord3dARB glMultiTexCoord4dARB,
    glMultiTexCoord1dvARB glMultiTexCoord2dvARB glMultiTexCoord3dvARB glMultiTexCoord4dvARB);
tex_coords!(i32, glTexCoord1i glTexCoord2i glTexCoord3i glTexCoord4i,
    glTexCoord1iv glTexCoord2iv glTexCoord3iv glTexCoord4iv,
    glMultiTexCoord1i glMultiTexCoord2i glMultiTexCoord3i glMultiTexCoord4i,
    glMultiTexCoord1iv glMultiTexCoord2iv glMultiTexCoord3iv glMultiTexCoord4iv,
    glMultiTexCoord1iARB glMultiTexCoord2iARB glMultiTexCoord3iARB glMultiTexCoord4iARB,
    glMultiTexCoord1ivARB glMultiTexCoord2ivARB glMultiTexCoord3ivARB glMultiTexCoord4ivARB);
tex_coords!(i16, glTexCoord1s glTexCoord2s glTexCoord3s glTexCoord4s,
    glTexCoord1sv glTexCoord2sv glTexCoord3sv glTexCoord4sv,
    glMultiTexCoord1s glMultiTexCoord2s glMultiTexCoord3s glMultiTexCoord4s,
    glMultiTexCoord1sv glMultiTexCoord2sv glMultiTexCoord3sv glMultiTexCoord4sv,
    glMultiTexCoord1sARB glMultiTexCoord2sARB glMultiTexCoord3sARB glMultiTexCoord4sARB,
    glMultiTexCoord1svARB glMultiTexCoord2svARB glMultiTexCoord3svARB glMultiTexCoord4svARB);
