//! Mesa's off-screen API (libOSMesa.so.8 is another name of this library): contexts that render
//! into a buffer of the caller's, in its format and type, with no window system at all.
//!
//! The context draws into its own framebuffer, loaded from the caller's buffer at
//! OSMesaMakeCurrent and written back to it at glFlush, glFinish, OSMesaGetColorBuffer and when
//! another context is made current; so the buffer holds the frame whenever OSMesa's contract
//! says it does ("call glFinish before reading it"). Formats: OSMESA_RGBA, _BGRA, _ARGB, _RGB
//! and _BGR with GL_UNSIGNED_BYTE, GL_UNSIGNED_SHORT or GL_FLOAT, and OSMESA_RGB_565 with
//! GL_UNSIGNED_SHORT_5_6_5. Alpha reads as 1 while the framebuffer stores no alpha. A context
//! that asks for stencil or accumulation bits the framebuffer does not have is refused (NULL,
//! with a message), not given less than it asked for.

use std::cell::Cell;
use std::collections::HashMap;
use std::ffi::{c_char, c_int, c_uchar, c_uint, c_void};
use std::ptr;
use std::sync::{Mutex, MutexGuard, OnceLock};

use illum_core::Color;
use illum_core::color::to_unorm8;

use super::glx::{MAX_PBUFFER_PIXELS, own_function};
use super::guard;
use crate::MAX_VIEWPORT_DIM;
use crate::context::buffers::{DEPTH_BITS, STENCIL_BITS};
use crate::current::{self, ContextId, SurfaceAccess, SurfaceId};
use crate::error::GlError;
use crate::glut::with_current;

type GlBoolean = c_uchar;
type Handle = *mut c_void;

const OSMESA_RGBA: c_uint = 0x1908;
const OSMESA_BGRA: c_uint = 0x1;
const OSMESA_ARGB: c_uint = 0x2;
const OSMESA_RGB: c_uint = 0x1907;
const OSMESA_BGR: c_uint = 0x4;
const OSMESA_RGB_565: c_uint = 0x5;
const OSMESA_ROW_LENGTH: c_int = 0x10;
const OSMESA_Y_UP: c_int = 0x11;
const OSMESA_WIDTH: c_int = 0x20;
const OSMESA_HEIGHT: c_int = 0x21;
const OSMESA_FORMAT: c_int = 0x22;
const OSMESA_TYPE: c_int = 0x23;
const OSMESA_MAX_WIDTH: c_int = 0x24;
const OSMESA_MAX_HEIGHT: c_int = 0x25;
const OSMESA_DEPTH_BITS: c_int = 0x30;
const OSMESA_STENCIL_BITS: c_int = 0x31;
const OSMESA_ACCUM_BITS: c_int = 0x32;
const OSMESA_PROFILE: c_int = 0x33;
const OSMESA_CORE_PROFILE: c_int = 0x34;
const OSMESA_COMPAT_PROFILE: c_int = 0x35;
const OSMESA_CONTEXT_MAJOR_VERSION: c_int = 0x36;
const OSMESA_CONTEXT_MINOR_VERSION: c_int = 0x37;

const GL_UNSIGNED_BYTE: c_uint = 0x1401;
const GL_UNSIGNED_SHORT: c_uint = 0x1403;
const GL_FLOAT: c_uint = 0x1406;
const GL_UNSIGNED_SHORT_5_6_5: c_uint = 0x8363;

/// The caller's buffer a context renders into.
#[derive(Clone, Copy, Debug)]
struct Target {
    address: usize,
    ty: c_uint,
    width: u32,
    height: u32,
}

struct OsContext {
    format: c_uint,
    surface: Option<SurfaceId>,
    target: Option<Target>,
    row_length: u32,
    y_up: bool,
    /// OSMesaGetDepthBuffer's copy of the depth buffer, 32 bits a value.
    depth: Vec<u32>,
}

fn state() -> MutexGuard<'static, HashMap<ContextId, OsContext>> {
    static STATE: OnceLock<Mutex<HashMap<ContextId, OsContext>>> = OnceLock::new();
    STATE.get_or_init(|| Mutex::new(HashMap::new())).lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

thread_local! {
    static CURRENT: Cell<ContextId> = const { Cell::new(0) };
}

fn cur() -> ContextId {
    CURRENT.try_with(Cell::get).unwrap_or(0)
}

/// Bytes per pixel of a format and type; `None` for a combination OSMesa does not take.
fn pixel_size(format: c_uint, ty: c_uint) -> Option<usize> {
    let n = match format {
        OSMESA_RGBA | OSMESA_BGRA | OSMESA_ARGB => 4,
        OSMESA_RGB | OSMESA_BGR => 3,
        OSMESA_RGB_565 => return (ty == GL_UNSIGNED_SHORT_5_6_5).then_some(2),
        _ => return None,
    };
    match ty {
        GL_UNSIGNED_BYTE => Some(n),
        GL_UNSIGNED_SHORT => Some(2 * n),
        GL_FLOAT => Some(4 * n),
        _ => None,
    }
}

/// Where the channels r, g, b, a sit among a pixel's components.
fn layout(format: c_uint) -> [Option<usize>; 4] {
    match format {
        OSMESA_RGBA => [Some(0), Some(1), Some(2), Some(3)],
        OSMESA_BGRA => [Some(2), Some(1), Some(0), Some(3)],
        OSMESA_ARGB => [Some(1), Some(2), Some(3), Some(0)],
        OSMESA_RGB => [Some(0), Some(1), Some(2), None],
        _ => [Some(2), Some(1), Some(0), None], // OSMESA_BGR
    }
}

/// One pixel of the caller's buffer from a colour, as the colour buffer stores it (8 bits a
/// channel, alpha 1).
fn encode(format: c_uint, ty: c_uint, c: Color, out: &mut [u8]) {
    let q = [c.r, c.g, c.b].map(to_unorm8);
    if format == OSMESA_RGB_565 {
        let v = (u16::from(q[0]) >> 3) << 11 | (u16::from(q[1]) >> 2) << 5 | u16::from(q[2]) >> 3;
        out.copy_from_slice(&v.to_ne_bytes());
        return;
    }
    let values = [q[0], q[1], q[2], 255];
    for (channel, slot) in layout(format).into_iter().enumerate() {
        let Some(i) = slot else { continue };
        let v = values[channel];
        match ty {
            GL_UNSIGNED_BYTE => out[i] = v,
            GL_UNSIGNED_SHORT => out[2 * i..2 * i + 2].copy_from_slice(&(u16::from(v) * 257).to_ne_bytes()),
            _ => out[4 * i..4 * i + 4].copy_from_slice(&(f32::from(v) / 255.0).to_ne_bytes()),
        }
    }
}

/// A colour from one pixel of the caller's buffer.
fn decode(format: c_uint, ty: c_uint, p: &[u8]) -> Color {
    if format == OSMESA_RGB_565 {
        let v = u16::from_ne_bytes([p[0], p[1]]);
        let (r, g, b) = (v >> 11, (v >> 5) & 63, v & 31);
        return Color::new(f32::from(r) / 31.0, f32::from(g) / 63.0, f32::from(b) / 31.0);
    }
    let l = layout(format);
    let at = |i: Option<usize>| {
        let i = i.unwrap_or(0);
        match ty {
            GL_UNSIGNED_BYTE => f32::from(p[i]) / 255.0,
            GL_UNSIGNED_SHORT => f32::from(u16::from_ne_bytes([p[2 * i], p[2 * i + 1]])) / 65535.0,
            _ => f32::from_ne_bytes([p[4 * i], p[4 * i + 1], p[4 * i + 2], p[4 * i + 3]]).clamp(0.0, 1.0),
        }
    };
    Color::new(at(l[0]), at(l[1]), at(l[2]))
}

/// The byte offset of pixel (x, y) (y from the bottom of the image) in the caller's buffer.
fn offset(c: &OsContext, t: &Target, size: usize, x: u32, y: u32) -> usize {
    let row = if c.y_up { y } else { t.height - 1 - y };
    (row as usize * c.row_length.max(t.width) as usize + x as usize) * size
}

/// Writes the current OSMesa context's frame into its buffer.
fn write_back(id: ContextId) {
    let info = state().get(&id).and_then(|c| {
        let t = c.target?;
        Some((c.format, t, c.row_length, c.y_up, c.surface?))
    });
    let Some((format, t, row_length, y_up, surface)) = info else { return };
    let Some(size) = pixel_size(format, t.ty) else { return };
    let ctx = OsContext { format, surface: None, target: None, row_length, y_up, depth: Vec::new() };
    current::with_surface(surface, |mut access| {
        access.with_front(|fb| {
            for y in 0..t.height.min(fb.height) {
                for x in 0..t.width.min(fb.width) {
                    let o = offset(&ctx, &t, size, x, y);
                    // SAFETY: OSMesaMakeCurrent's contract: the buffer holds `height` rows of
                    // `row_length` (at least `width`) pixels of the format and type, and stays
                    // valid while it is the context's buffer.
                    let px = unsafe { std::slice::from_raw_parts_mut((t.address + o) as *mut u8, size) };
                    encode(format, t.ty, fb.color[(y * fb.width + x) as usize], px);
                }
            }
        });
    });
}

/// After glFlush and glFinish: the frame goes into the caller's buffer.
pub(crate) fn flushed() {
    let id = cur();
    if id != 0 {
        write_back(id);
    }
}

fn create(
    format: c_uint,
    depth: c_int,
    stencil: c_int,
    accum: c_int,
    version: (c_int, c_int),
    share: Handle,
) -> Handle {
    if pixel_size(format, if format == OSMESA_RGB_565 { GL_UNSIGNED_SHORT_5_6_5 } else { GL_UNSIGNED_BYTE }).is_none() {
        eprintln!("illum-gl: OSMesaCreateContext: format 0x{format:X} is not offered");
        return ptr::null_mut();
    }
    if depth > DEPTH_BITS as c_int || stencil > STENCIL_BITS as c_int || accum > 0 {
        eprintln!(
            "illum-gl: OSMesaCreateContext: asked for {depth} depth, {stencil} stencil and {accum} accumulation bits; \
             the framebuffer has {DEPTH_BITS}, {STENCIL_BITS} and 0"
        );
        return ptr::null_mut();
    }
    if version > (1, 5) || version.0 < 1 {
        eprintln!("illum-gl: OSMesaCreateContext: OpenGL {}.{} is not offered (1.0 to 1.5 are)", version.0, version.1);
        return ptr::null_mut();
    }
    let share = (!share.is_null()).then_some(share as usize as ContextId);
    if share.is_some_and(|s| !state().contains_key(&s)) {
        return ptr::null_mut();
    }
    match current::create_context(false, share) {
        Ok(id) => {
            state().insert(
                id,
                OsContext { format, surface: None, target: None, row_length: 0, y_up: true, depth: Vec::new() },
            );
            id as usize as Handle
        }
        Err(_) => ptr::null_mut(),
    }
}

macro_rules! osmesa {
    ($($(#[$m:meta])* fn $name:ident($($a:ident: $t:ty),* $(,)?) -> $r:ty $body:block)*) => {
        $(
            $(#[$m])*
            ///
            /// # Safety
            /// Pointer arguments are NULL or as GL/osmesa.h documents them.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name($($a: $t),*) -> $r {
                guard(move || $body)
            }
        )*
    };
}

osmesa! {
    /// OSMesaCreateContext: a context for `format` with a 24-bit depth buffer.
    fn OSMesaCreateContext(format: c_uint, sharelist: Handle) -> Handle {
        create(format, DEPTH_BITS as c_int, 0, 0, (1, 0), sharelist)
    }
    /// OSMesaCreateContextExt.
    fn OSMesaCreateContextExt(format: c_uint, depth: c_int, stencil: c_int, accum: c_int, sharelist: Handle) -> Handle {
        create(format, depth, stencil, accum, (1, 0), sharelist)
    }
    /// OSMesaCreateContextAttribs: OSMESA_FORMAT, _DEPTH_BITS, _STENCIL_BITS, _ACCUM_BITS,
    /// _PROFILE and _CONTEXT_MAJOR/MINOR_VERSION (1.0 to 1.5).
    fn OSMesaCreateContextAttribs(attribs: *const c_int, sharelist: Handle) -> Handle {
        let (mut format, mut depth, mut stencil, mut accum, mut version) = (OSMESA_RGBA, DEPTH_BITS as c_int, 0, 0, (1, 0));
        if !attribs.is_null() {
            for i in 0..64 {
                let (a, v) = unsafe { (*attribs.add(2 * i), *attribs.add(2 * i + 1)) };
                match a {
                    0 => break,
                    OSMESA_FORMAT => format = v as c_uint,
                    OSMESA_DEPTH_BITS => depth = v,
                    OSMESA_STENCIL_BITS => stencil = v,
                    OSMESA_ACCUM_BITS => accum = v,
                    OSMESA_PROFILE if v == OSMESA_CORE_PROFILE || v == OSMESA_COMPAT_PROFILE => {}
                    OSMESA_CONTEXT_MAJOR_VERSION => version.0 = v,
                    OSMESA_CONTEXT_MINOR_VERSION => version.1 = v,
                    _ => {
                        eprintln!("illum-gl: OSMesaCreateContextAttribs: attribute 0x{a:X} = {v} is not offered");
                        return ptr::null_mut();
                    }
                }
            }
        }
        create(format, depth, stencil, accum, version, sharelist)
    }
    /// OSMesaDestroyContext.
    fn OSMesaDestroyContext(ctx: Handle) -> () {
        let id = ctx as usize as ContextId;
        if id == cur() {
            write_back(id);
            let _ = current::make_context_current(None, None, None);
            let _ = CURRENT.try_with(|c| c.set(0));
        }
        if let Some(c) = state().remove(&id) {
            let _ = current::destroy_context(id);
            if let Some(s) = c.surface {
                let _ = current::destroy_surface(s);
            }
        }
    }
    /// OSMesaMakeCurrent: renders into `buffer` (`height` rows of `width` pixels of the context's
    /// format and `ty`, bottom row first unless OSMESA_Y_UP is set to 0). GL_FALSE for a bad
    /// context, type or size (at most GL_MAX_VIEWPORT_DIMS a side and 8192² pixels).
    fn OSMesaMakeCurrent(ctx: Handle, buffer: *mut c_void, ty: c_uint, width: c_int, height: c_int) -> GlBoolean {
        let previous = cur();
        if ctx.is_null() {
            if previous != 0 {
                write_back(previous);
            }
            let _ = current::make_context_current(None, None, None);
            let _ = CURRENT.try_with(|c| c.set(0));
            return 1;
        }
        let id = ctx as usize as ContextId;
        let Some(format) = state().get(&id).map(|c| c.format) else { return 0 };
        let Some(size) = pixel_size(format, ty) else { return 0 };
        let max = MAX_VIEWPORT_DIM as c_int;
        if buffer.is_null() || width < 1 || height < 1 || width > max || height > max
            || (width as u64) * (height as u64) > MAX_PBUFFER_PIXELS
        {
            return 0;
        }
        if previous != 0 {
            write_back(previous);
        }
        let (w, h) = (width as u32, height as u32);
        let (old, row_length, y_up) = {
            let s = state();
            let c = s.get(&id).expect("looked up above");
            (c.surface, c.row_length, c.y_up)
        };
        if id == previous {
            let _ = current::make_context_current(None, None, None);
        }
        let surface = match old.filter(|&s| current::surface_size(s) == Some((w, h))) {
            Some(s) => s,
            None => {
                if let Some(s) = old {
                    let _ = current::destroy_surface(s);
                }
                current::create_surface(w, h, false)
            }
        };
        let target = Target { address: buffer as usize, ty, width: w, height: h };
        // The buffer's contents are the colour buffer's, as when Mesa draws into it directly.
        let reader = OsContext { format, surface: None, target: None, row_length, y_up, depth: Vec::new() };
        current::with_surface(surface, |access| {
            if let SurfaceAccess::Buffers(b) = access {
                let fb = b.shown_mut();
                for y in 0..h {
                    for x in 0..w {
                        let o = offset(&reader, &target, size, x, y);
                        // SAFETY: the buffer's extent is the caller's contract (see write_back).
                        let px = unsafe { std::slice::from_raw_parts((target.address + o) as *const u8, size) };
                        fb.color[(y * w + x) as usize] = decode(format, ty, px);
                    }
                }
            }
        });
        if let Some(c) = state().get_mut(&id) {
            c.surface = Some(surface);
            c.target = Some(target);
        }
        match current::make_context_current(Some(id), Some(surface), None) {
            Ok(()) => {
                let _ = CURRENT.try_with(|c| c.set(id));
                1
            }
            Err(_) => 0,
        }
    }
    /// OSMesaGetCurrentContext.
    fn OSMesaGetCurrentContext() -> Handle { cur() as usize as Handle }
    /// OSMesaPixelStore: OSMESA_ROW_LENGTH (pixels, 0 for the width) and OSMESA_Y_UP.
    fn OSMesaPixelStore(pname: c_int, value: c_int) -> () {
        let id = cur();
        let mut s = state();
        let Some(c) = s.get_mut(&id) else { return };
        match pname {
            OSMESA_ROW_LENGTH if value >= 0 => c.row_length = value as u32,
            OSMESA_Y_UP => c.y_up = value != 0,
            OSMESA_ROW_LENGTH => {
                drop(s);
                with_current(|g| g.record_error(GlError::InvalidValue));
            }
            _ => {
                drop(s);
                with_current(|g| g.record_error(GlError::InvalidEnum));
            }
        }
    }
    /// OSMesaGetIntegerv.
    fn OSMesaGetIntegerv(pname: c_int, value: *mut c_int) -> () {
        let id = cur();
        let info = state().get(&id).map(|c| (c.format, c.target, c.row_length, c.y_up));
        let v = match (pname, info) {
            (OSMESA_MAX_WIDTH | OSMESA_MAX_HEIGHT, _) => Some(MAX_VIEWPORT_DIM as c_int),
            (OSMESA_WIDTH, Some((_, t, _, _))) => Some(t.map_or(0, |t| t.width as c_int)),
            (OSMESA_HEIGHT, Some((_, t, _, _))) => Some(t.map_or(0, |t| t.height as c_int)),
            (OSMESA_FORMAT, Some((f, _, _, _))) => Some(f as c_int),
            (OSMESA_TYPE, Some((_, t, _, _))) => Some(t.map_or(0, |t| t.ty as c_int)),
            (OSMESA_ROW_LENGTH, Some((_, _, r, _))) => Some(r as c_int),
            (OSMESA_Y_UP, Some((_, _, _, y))) => Some(c_int::from(y)),
            (OSMESA_WIDTH | OSMESA_HEIGHT | OSMESA_FORMAT | OSMESA_TYPE | OSMESA_ROW_LENGTH | OSMESA_Y_UP, None) => None,
            _ => {
                with_current(|g| g.record_error(GlError::InvalidEnum));
                None
            }
        };
        if let (Some(v), false) = (v, value.is_null()) {
            unsafe { *value = v };
        }
    }
    /// OSMesaGetColorBuffer: the caller's buffer, holding the frame drawn so far.
    fn OSMesaGetColorBuffer(ctx: Handle, width: *mut c_int, height: *mut c_int, format: *mut c_int, buffer: *mut *mut c_void) -> GlBoolean {
        let id = ctx as usize as ContextId;
        if id == cur() {
            write_back(id);
        }
        let info = state().get(&id).and_then(|c| c.target.map(|t| (c.format, t)));
        let Some((f, t)) = info else { return 0 };
        unsafe {
            for (p, v) in [(width, t.width as c_int), (height, t.height as c_int), (format, f as c_int)] {
                if !p.is_null() {
                    *p = v;
                }
            }
            if !buffer.is_null() {
                *buffer = t.address as *mut c_void;
            }
        }
        1
    }
    /// OSMesaGetDepthBuffer: the depth buffer, 4 bytes a value (depth × (2³² − 1)), bottom row
    /// first; valid until the next call.
    fn OSMesaGetDepthBuffer(ctx: Handle, width: *mut c_int, height: *mut c_int, bytes: *mut c_int, buffer: *mut *mut c_void) -> GlBoolean {
        let id = ctx as usize as ContextId;
        if id != cur() {
            return 0;
        }
        let depth: Option<(u32, u32, Vec<u32>)> = with_current(|g| {
            let (w, h) = (g.width(), g.height());
            let (_, d) = g.read_planes();
            Some((w, h, d.iter().map(|&z| (f64::from(z.clamp(0.0, 1.0)) * 4_294_967_295.0).round() as u32).collect()))
        });
        let Some((w, h, values)) = depth else { return 0 };
        let mut s = state();
        let Some(c) = s.get_mut(&id) else { return 0 };
        c.depth = values;
        unsafe {
            for (p, v) in [(width, w as c_int), (height, h as c_int), (bytes, 4)] {
                if !p.is_null() {
                    *p = v;
                }
            }
            if !buffer.is_null() {
                *buffer = c.depth.as_mut_ptr().cast();
            }
        }
        1
    }
    /// OSMesaGetProcAddress: every GL and OSMesa function this library exports; NULL otherwise.
    fn OSMesaGetProcAddress(name: *const c_char) -> *const c_void {
        unsafe { own_function(name.cast::<c_uchar>(), &["gl", "OSMesa"]) }
    }
    /// OSMesaColorClamp: colours are always clamped (GL 1.x has no unclamped colour buffers);
    /// turning clamping off is refused with a message.
    fn OSMesaColorClamp(enable: GlBoolean) -> () {
        if enable == 0 {
            eprintln!("illum-gl: OSMesaColorClamp(GL_FALSE): unclamped colours are not implemented; colours stay clamped");
        }
    }
    /// OSMesaPostprocess: no filters are offered.
    fn OSMesaPostprocess(_ctx: Handle, _filter: *const c_char, enable: c_uint) -> () {
        if enable != 0 {
            eprintln!("illum-gl: OSMesaPostprocess: post-processing filters are not implemented");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixels_round_trip_through_every_format() {
        let c = Color::new(1.0, 128.0 / 255.0, 0.0);
        for (format, ty) in [
            (OSMESA_RGBA, GL_UNSIGNED_BYTE),
            (OSMESA_BGRA, GL_UNSIGNED_BYTE),
            (OSMESA_ARGB, GL_UNSIGNED_SHORT),
            (OSMESA_RGB, GL_FLOAT),
            (OSMESA_BGR, GL_UNSIGNED_BYTE),
        ] {
            let n = pixel_size(format, ty).expect("offered");
            let mut px = vec![0u8; n];
            encode(format, ty, c, &mut px);
            assert_eq!(decode(format, ty, &px), c, "0x{format:X} 0x{ty:X}");
        }
        let mut px = [0u8; 4];
        encode(OSMESA_BGRA, GL_UNSIGNED_BYTE, c, &mut px);
        assert_eq!(px, [0, 128, 255, 255]);
        encode(OSMESA_ARGB, GL_UNSIGNED_BYTE, c, &mut px);
        assert_eq!(px, [255, 255, 128, 0]);
        let mut px = [0u8; 2];
        encode(OSMESA_RGB_565, GL_UNSIGNED_SHORT_5_6_5, Color::new(1.0, 0.0, 1.0), &mut px);
        assert_eq!(u16::from_ne_bytes(px), 0xF81F);
        assert_eq!(pixel_size(OSMESA_RGB_565, GL_UNSIGNED_BYTE), None);
        assert_eq!(pixel_size(0x1234, GL_UNSIGNED_BYTE), None);
    }
}
