//! EGL 1.5 for desktop OpenGL (libEGL.so.1 is another name of this library): displays of the
//! X11, surfaceless (EGL_MESA_platform_surfaceless) and device (EGL_EXT_platform_device)
//! platforms, configs, pbuffer and X11 window surfaces, OpenGL contexts up to 1.5, fence syncs,
//! eglGetProcAddress, and EGL's errors through eglGetError.
//!
//! OpenGL ES and OpenVG are not offered (eglBindAPI gives EGL_BAD_PARAMETER; the initial API is
//! EGL_NONE, as EGL 1.5 §3.7 says when ES is not supported), nor pixmap surfaces (no config has
//! EGL_PIXMAP_BIT), binding to textures, EGLImages or contexts without a surface. Every config
//! is double-buffered: window surfaces render into a back buffer shown by eglSwapBuffers;
//! pbuffers have one buffer, the back (EGL 1.5 §3.5.2), and eglSwapBuffers leaves them alone.

use std::cell::Cell;
use std::collections::HashMap;
use std::ffi::{CStr, c_char, c_int, c_uchar, c_ulong, c_void};
use std::ptr;
use std::sync::{Mutex, MutexGuard, OnceLock};

use x11_dl::xlib::Display;

use super::glx::{own_function, pbuffer_size};
use super::guard;
use super::x11::{self, Presenter};
use crate::context::buffers::{ALPHA_BITS, COLOR_BITS, DEPTH_BITS, STENCIL_BITS};
use crate::current::{self, ContextId, SurfaceId, WinsysError};
use crate::{Context, MAX_VIEWPORT_DIM};

type EglBoolean = u32;
type EglInt = i32;
type EglEnum = u32;
type EglAttrib = isize;
type Handle = *mut c_void;

const EGL_FALSE: EglBoolean = 0;
const EGL_TRUE: EglBoolean = 1;

// Errors (EGL 1.5 Table 3.1).
const EGL_SUCCESS: EglInt = 0x3000;
const EGL_NOT_INITIALIZED: EglInt = 0x3001;
const EGL_BAD_ACCESS: EglInt = 0x3002;
const EGL_BAD_ALLOC: EglInt = 0x3003;
const EGL_BAD_ATTRIBUTE: EglInt = 0x3004;
const EGL_BAD_CONFIG: EglInt = 0x3005;
const EGL_BAD_CONTEXT: EglInt = 0x3006;
const EGL_BAD_DISPLAY: EglInt = 0x3008;
const EGL_BAD_MATCH: EglInt = 0x3009;
const EGL_BAD_NATIVE_WINDOW: EglInt = 0x300B;
const EGL_BAD_PARAMETER: EglInt = 0x300C;
const EGL_BAD_SURFACE: EglInt = 0x300D;

// Config attributes.
const EGL_BUFFER_SIZE: EglInt = 0x3020;
const EGL_ALPHA_SIZE: EglInt = 0x3021;
const EGL_BLUE_SIZE: EglInt = 0x3022;
const EGL_GREEN_SIZE: EglInt = 0x3023;
const EGL_RED_SIZE: EglInt = 0x3024;
const EGL_DEPTH_SIZE: EglInt = 0x3025;
const EGL_STENCIL_SIZE: EglInt = 0x3026;
const EGL_CONFIG_CAVEAT: EglInt = 0x3027;
const EGL_CONFIG_ID: EglInt = 0x3028;
const EGL_LEVEL: EglInt = 0x3029;
const EGL_MAX_PBUFFER_HEIGHT: EglInt = 0x302A;
const EGL_MAX_PBUFFER_PIXELS: EglInt = 0x302B;
const EGL_MAX_PBUFFER_WIDTH: EglInt = 0x302C;
const EGL_NATIVE_RENDERABLE: EglInt = 0x302D;
const EGL_NATIVE_VISUAL_ID: EglInt = 0x302E;
const EGL_NATIVE_VISUAL_TYPE: EglInt = 0x302F;
const EGL_SAMPLES: EglInt = 0x3031;
const EGL_SAMPLE_BUFFERS: EglInt = 0x3032;
const EGL_SURFACE_TYPE: EglInt = 0x3033;
const EGL_TRANSPARENT_TYPE: EglInt = 0x3034;
const EGL_TRANSPARENT_BLUE_VALUE: EglInt = 0x3035;
const EGL_TRANSPARENT_RED_VALUE: EglInt = 0x3037;
const EGL_NONE: EglInt = 0x3038;
const EGL_BIND_TO_TEXTURE_RGB: EglInt = 0x3039;
const EGL_BIND_TO_TEXTURE_RGBA: EglInt = 0x303A;
const EGL_MIN_SWAP_INTERVAL: EglInt = 0x303B;
const EGL_MAX_SWAP_INTERVAL: EglInt = 0x303C;
const EGL_LUMINANCE_SIZE: EglInt = 0x303D;
const EGL_ALPHA_MASK_SIZE: EglInt = 0x303E;
const EGL_COLOR_BUFFER_TYPE: EglInt = 0x303F;
const EGL_RENDERABLE_TYPE: EglInt = 0x3040;
const EGL_MATCH_NATIVE_PIXMAP: EglInt = 0x3041;
const EGL_CONFORMANT: EglInt = 0x3042;
const EGL_RGB_BUFFER: EglInt = 0x308E;
const EGL_DONT_CARE: EglInt = -1;
const EGL_PBUFFER_BIT: EglInt = 0x0001;
const EGL_WINDOW_BIT: EglInt = 0x0004;
const EGL_OPENGL_ES_BIT: EglInt = 0x0001;
const EGL_OPENGL_BIT: EglInt = 0x0008;

// Strings and queries.
const EGL_VENDOR: EglInt = 0x3053;
const EGL_VERSION: EglInt = 0x3054;
const EGL_EXTENSIONS: EglInt = 0x3055;
const EGL_CLIENT_APIS: EglInt = 0x308D;
const EGL_HEIGHT: EglInt = 0x3056;
const EGL_WIDTH: EglInt = 0x3057;
const EGL_LARGEST_PBUFFER: EglInt = 0x3058;
const EGL_DRAW: EglInt = 0x3059;
const EGL_READ: EglInt = 0x305A;
const EGL_TEXTURE_FORMAT: EglInt = 0x3080;
const EGL_TEXTURE_TARGET: EglInt = 0x3081;
const EGL_MIPMAP_TEXTURE: EglInt = 0x3082;
const EGL_NO_TEXTURE: EglInt = 0x305C;
const EGL_RENDER_BUFFER: EglInt = 0x3086;
const EGL_BACK_BUFFER: EglInt = 0x3084;
const EGL_SWAP_BEHAVIOR: EglInt = 0x3093;
const EGL_BUFFER_PRESERVED: EglInt = 0x3094;
const EGL_GL_COLORSPACE: EglInt = 0x309D;
const EGL_GL_COLORSPACE_LINEAR: EglInt = 0x308A;
const EGL_CONTEXT_CLIENT_TYPE: EglInt = 0x3097;
const EGL_CONTEXT_CLIENT_VERSION: EglInt = 0x3098;
const EGL_CONTEXT_MINOR_VERSION: EglInt = 0x30FB;
const EGL_CONTEXT_OPENGL_PROFILE_MASK: EglInt = 0x30FD;
const EGL_CONTEXT_OPENGL_DEBUG: EglInt = 0x31B0;
const EGL_CONTEXT_OPENGL_FORWARD_COMPATIBLE: EglInt = 0x31B1;
const EGL_CONTEXT_OPENGL_ROBUST_ACCESS: EglInt = 0x31B2;
const EGL_CONTEXT_OPENGL_RESET_NOTIFICATION_STRATEGY: EglInt = 0x31BD;
const EGL_NO_RESET_NOTIFICATION: EglInt = 0x31BE;
const EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT: EglInt = 1;
const EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT: EglInt = 2;

// APIs.
const EGL_OPENGL_ES_API: EglEnum = 0x30A0;
const EGL_OPENVG_API: EglEnum = 0x30A1;
const EGL_OPENGL_API: EglEnum = 0x30A2;
const EGL_NONE_API: EglEnum = 0x3038;

// Platforms.
const EGL_PLATFORM_X11_KHR: EglEnum = 0x31D5;
const EGL_PLATFORM_SURFACELESS_MESA: EglEnum = 0x31DD;
const EGL_PLATFORM_DEVICE_EXT: EglEnum = 0x313F;
const EGL_DEVICE_EXT: EglInt = 0x322C;
const EGL_PLATFORM_X11_SCREEN_KHR: EglAttrib = 0x31D6;

// Syncs.
const EGL_SYNC_FENCE: EglEnum = 0x30F9;
const EGL_SYNC_TYPE: EglInt = 0x30F7;
const EGL_SYNC_STATUS: EglInt = 0x30F1;
const EGL_SIGNALED: EglInt = 0x30F2;
const EGL_SYNC_CONDITION: EglInt = 0x30F8;
const EGL_SYNC_PRIOR_COMMANDS_COMPLETE: EglInt = 0x30F0;
const EGL_CONDITION_SATISFIED: EglInt = 0x30F6;

/// What EGL_EXTENSIONS lists for EGL_NO_DISPLAY (client extensions) and for a display.
const CLIENT_EXTENSIONS: &CStr = c"EGL_EXT_client_extensions EGL_EXT_platform_base EGL_KHR_platform_x11 EGL_EXT_platform_x11 EGL_MESA_platform_surfaceless EGL_EXT_platform_device EGL_EXT_device_base EGL_EXT_device_enumeration EGL_EXT_device_query";
const DISPLAY_EXTENSIONS: &CStr = c"EGL_KHR_create_context EGL_KHR_fence_sync";
const DEVICE_EXTENSIONS: &CStr = c"";

/// The one device: this library's software renderer.
static DEVICE: u8 = 0;

fn device_handle() -> Handle {
    (&raw const DEVICE).cast_mut().cast()
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Platform {
    X11,
    Surfaceless,
    Device,
}

struct EglDisplay {
    platform: Platform,
    /// The X display (X11 only), and whether this library opened it.
    xdpy: usize,
    opened: bool,
    screen: c_int,
    initialized: bool,
    configs: Vec<Config>,
}

#[derive(Clone, Copy, Debug)]
struct Config {
    id: EglInt,
    surface_type: EglInt,
    visual: c_ulong,
}

impl Config {
    fn attrib(&self, a: EglInt) -> Option<EglInt> {
        let colour = COLOR_BITS as EglInt;
        Some(match a {
            EGL_BUFFER_SIZE => 3 * colour + ALPHA_BITS as EglInt,
            EGL_RED_SIZE | EGL_GREEN_SIZE | EGL_BLUE_SIZE => colour,
            EGL_ALPHA_SIZE => ALPHA_BITS as EglInt,
            EGL_DEPTH_SIZE => DEPTH_BITS as EglInt,
            EGL_STENCIL_SIZE => STENCIL_BITS as EglInt,
            EGL_CONFIG_CAVEAT | EGL_TRANSPARENT_TYPE => EGL_NONE,
            EGL_CONFIG_ID => self.id,
            EGL_LEVEL | EGL_SAMPLES | EGL_SAMPLE_BUFFERS | EGL_LUMINANCE_SIZE | EGL_ALPHA_MASK_SIZE => 0,
            EGL_MAX_PBUFFER_WIDTH | EGL_MAX_PBUFFER_HEIGHT => MAX_VIEWPORT_DIM as EglInt,
            EGL_MAX_PBUFFER_PIXELS => super::glx::MAX_PBUFFER_PIXELS as EglInt,
            EGL_NATIVE_RENDERABLE => EglInt::from(self.visual != 0),
            EGL_NATIVE_VISUAL_ID => self.visual as EglInt,
            EGL_NATIVE_VISUAL_TYPE => {
                if self.visual != 0 {
                    4 // TrueColor
                } else {
                    EGL_NONE
                }
            }
            EGL_SURFACE_TYPE => self.surface_type,
            EGL_TRANSPARENT_BLUE_VALUE..=EGL_TRANSPARENT_RED_VALUE => 0,
            EGL_BIND_TO_TEXTURE_RGB | EGL_BIND_TO_TEXTURE_RGBA => 0,
            EGL_MIN_SWAP_INTERVAL | EGL_MAX_SWAP_INTERVAL => 0,
            EGL_COLOR_BUFFER_TYPE => EGL_RGB_BUFFER,
            EGL_RENDERABLE_TYPE | EGL_CONFORMANT => EGL_OPENGL_BIT,
            _ => return None,
        })
    }

    /// Whether a request of eglChooseConfig is met (EGL 1.5 Table 3.4); `None` for an unknown
    /// attribute.
    fn satisfies(&self, a: EglInt, v: EglInt) -> Option<bool> {
        if a == EGL_MATCH_NATIVE_PIXMAP {
            return Some(v == EGL_NONE);
        }
        let have = self.attrib(a)?;
        if v == EGL_DONT_CARE {
            return Some(true);
        }
        Some(match a {
            EGL_BUFFER_SIZE | EGL_RED_SIZE | EGL_GREEN_SIZE | EGL_BLUE_SIZE | EGL_ALPHA_SIZE | EGL_DEPTH_SIZE
            | EGL_STENCIL_SIZE | EGL_SAMPLES | EGL_SAMPLE_BUFFERS | EGL_LUMINANCE_SIZE | EGL_ALPHA_MASK_SIZE => {
                have >= v
            }
            EGL_SURFACE_TYPE | EGL_RENDERABLE_TYPE | EGL_CONFORMANT => have & v == v,
            EGL_MAX_PBUFFER_WIDTH | EGL_MAX_PBUFFER_HEIGHT | EGL_MAX_PBUFFER_PIXELS | EGL_NATIVE_VISUAL_ID => true,
            EGL_MIN_SWAP_INTERVAL | EGL_MAX_SWAP_INTERVAL => true,
            EGL_NATIVE_RENDERABLE | EGL_BIND_TO_TEXTURE_RGB | EGL_BIND_TO_TEXTURE_RGBA => (have != 0) == (v != 0),
            _ => have == v,
        })
    }
}

struct EglSurface {
    display: usize,
    surface: SurfaceId,
    config: EglInt,
    window: c_ulong,
    size: (u32, u32),
    largest: bool,
    presenter: Option<Presenter>,
}

struct EglContext {
    display: usize,
    config: EglInt,
    version: (EglInt, EglInt),
}

struct Sync {
    display: usize,
}

#[derive(Default)]
struct State {
    displays: Vec<EglDisplay>,
    surfaces: HashMap<usize, EglSurface>,
    contexts: HashMap<usize, EglContext>,
    syncs: HashMap<usize, Sync>,
    next: usize,
}

fn state() -> MutexGuard<'static, State> {
    static STATE: OnceLock<Mutex<State>> = OnceLock::new();
    STATE.get_or_init(|| Mutex::new(State::default())).lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

thread_local! {
    static ERROR: Cell<EglInt> = const { Cell::new(EGL_SUCCESS) };
    static API: Cell<EglEnum> = const { Cell::new(EGL_NONE_API) };
    /// The current display, draw surface and context handles of this thread.
    static CURRENT: Cell<(usize, usize, usize)> = const { Cell::new((0, 0, 0)) };
}

/// This thread's current display and drawables (zeros once the thread's storage is gone, at
/// exit, when atexit handlers may still call in).
fn cur() -> (usize, usize, usize) {
    CURRENT.try_with(Cell::get).unwrap_or_default()
}

fn set_cur(v: (usize, usize, usize)) {
    let _ = CURRENT.try_with(|c| c.set(v));
}

fn set_error(e: EglInt) {
    ERROR.with(|c| c.set(e));
}

/// Records `e` and returns `value` (a failed call).
fn fail<T>(e: EglInt, value: T) -> T {
    set_error(e);
    value
}

/// Records success and returns `value`.
fn ok<T>(value: T) -> T {
    set_error(EGL_SUCCESS);
    value
}

/// EGLDisplay handles are 1 + the display's index, with bit 12 set (never a valid pointer of
/// ours, never NULL).
const DISPLAY_TAG: usize = 1 << 12;

fn display_index(dpy: Handle) -> Option<usize> {
    let h = dpy as usize;
    (h & DISPLAY_TAG != 0).then(|| (h & !DISPLAY_TAG).wrapping_sub(1)).filter(|&i| i < state().displays.len())
}

/// The index of an initialised display, or the error to record.
fn initialized(dpy: Handle) -> Result<usize, EglInt> {
    let i = display_index(dpy).ok_or(EGL_BAD_DISPLAY)?;
    if state().displays[i].initialized { Ok(i) } else { Err(EGL_NOT_INITIALIZED) }
}

/// Finds or makes the display for (platform, native display).
fn get_display(platform: Platform, native: usize, screen: c_int) -> Handle {
    let mut s = state();
    if let Some(i) = s.displays.iter().position(|d| {
        d.platform == platform
            && (platform != Platform::X11 || (d.xdpy == native && !d.opened) || (native == 0 && d.opened))
    }) {
        return (DISPLAY_TAG | (i + 1)) as Handle;
    }
    let (mut xdpy, mut opened) = (native, false);
    if platform == Platform::X11 && native == 0 {
        let Some(x) = x11::x() else { return ptr::null_mut() };
        // SAFETY: XOpenDisplay(NULL) opens $DISPLAY or returns NULL.
        xdpy = unsafe { (x.xlib.XOpenDisplay)(ptr::null()) } as usize;
        if xdpy == 0 {
            return ptr::null_mut();
        }
        opened = true;
    }
    s.displays.push(EglDisplay { platform, xdpy, opened, screen, initialized: false, configs: Vec::new() });
    (DISPLAY_TAG | s.displays.len()) as Handle
}

/// The configs of a display, made at eglInitialize.
fn make_configs(d: &EglDisplay) -> Vec<Config> {
    match d.platform {
        Platform::X11 => {
            let Some(x) = x11::x() else { return Vec::new() };
            // SAFETY: the display is open (this library opened it, or the application keeps it
            // open while EGL uses it).
            let visuals = unsafe { x11::true_color_visuals(x, d.xdpy as *mut Display, d.screen) };
            // SAFETY: as above.
            let default = unsafe { x11::default_visual(x, d.xdpy as *mut Display, d.screen) };
            let visual = visuals.iter().find(|v| v.0 == default).or_else(|| visuals.iter().find(|v| v.1 == 24));
            let mut c = vec![];
            if let Some(&(visual, _)) = visual {
                c.push(Config { id: 1, surface_type: EGL_WINDOW_BIT | EGL_PBUFFER_BIT, visual });
            }
            c.push(Config { id: c.len() as EglInt + 1, surface_type: EGL_PBUFFER_BIT, visual: 0 });
            c
        }
        Platform::Surfaceless | Platform::Device => vec![Config { id: 1, surface_type: EGL_PBUFFER_BIT, visual: 0 }],
    }
}

fn config_handle(c: &Config) -> Handle {
    c.id as usize as Handle
}

fn config_of(display: usize, config: Handle) -> Option<Config> {
    state().displays[display].configs.iter().find(|c| c.id as usize == config as usize).copied()
}

fn winsys(e: WinsysError) -> EglInt {
    match e {
        WinsysError::BadContext => EGL_BAD_CONTEXT,
        WinsysError::BadAccess => EGL_BAD_ACCESS,
        WinsysError::BadDrawable => EGL_BAD_SURFACE,
        WinsysError::BadMatch => EGL_BAD_MATCH,
    }
}

/// An attribute list's element: EGLint or EGLAttrib.
trait Wide: Copy {
    fn wide(self) -> i64;
}

impl Wide for EglInt {
    fn wide(self) -> i64 {
        i64::from(self)
    }
}

impl Wide for EglAttrib {
    fn wide(self) -> i64 {
        self as i64
    }
}

/// `(attribute, value)` pairs of an EGL_NONE-terminated list.
unsafe fn pairs<T: Wide>(list: *const T) -> Vec<(EglInt, i64)> {
    let mut out = Vec::new();
    if list.is_null() {
        return out;
    }
    // SAFETY: the caller passes an EGL_NONE-terminated list of pairs; a list longer than any
    // real one is cut off rather than read forever.
    unsafe {
        for i in 0..256 {
            let a = (*list.add(2 * i)).wide();
            if a == i64::from(EGL_NONE) {
                break;
            }
            out.push((a as EglInt, (*list.add(2 * i + 1)).wide()));
        }
    }
    out
}

/// The revalidation hook for window surfaces (see crate::current).
fn revalidate(ctx: &mut Context, surface: SurfaceId) {
    let Some(x) = x11::x() else { return };
    let target = {
        let s = state();
        s.surfaces.values().find(|e| e.surface == surface && e.window != 0).map(|e| (e.display, e.window))
    };
    let Some((display, window)) = target else { return };
    let xdpy = state().displays[display].xdpy;
    // SAFETY: the display stays open while a surface of it is current.
    if let Some((w, h, _)) = unsafe { x11::geometry(x, xdpy as *mut Display, window) }
        && (w.max(1), h.max(1)) != (ctx.width(), ctx.height())
    {
        ctx.resize(w, h);
    }
}

fn new_handle(s: &mut State) -> usize {
    s.next += 1;
    // Bit 13 keeps surface, context and sync handles apart from display handles.
    (1 << 13) | s.next
}

unsafe fn create_window_surface(dpy: Handle, config: Handle, window: c_ulong, attribs: Vec<(EglInt, i64)>) -> Handle {
    let d = match initialized(dpy) {
        Ok(d) => d,
        Err(e) => return fail(e, ptr::null_mut()),
    };
    let Some(c) = config_of(d, config) else { return fail(EGL_BAD_CONFIG, ptr::null_mut()) };
    if c.surface_type & EGL_WINDOW_BIT == 0 {
        return fail(EGL_BAD_MATCH, ptr::null_mut());
    }
    for (a, v) in attribs {
        match a {
            EGL_RENDER_BUFFER if v == i64::from(EGL_BACK_BUFFER) => {}
            EGL_GL_COLORSPACE if v == i64::from(EGL_GL_COLORSPACE_LINEAR) => {}
            EGL_RENDER_BUFFER | EGL_GL_COLORSPACE => return fail(EGL_BAD_MATCH, ptr::null_mut()),
            _ => return fail(EGL_BAD_ATTRIBUTE, ptr::null_mut()),
        }
    }
    let Some(x) = x11::x() else { return fail(EGL_BAD_NATIVE_WINDOW, ptr::null_mut()) };
    let xdpy = state().displays[d].xdpy as *mut Display;
    // SAFETY: the display is open (see `make_configs`).
    let Some((_, depth)) = (unsafe { x11::window_visual(x, xdpy, window) }) else {
        return fail(EGL_BAD_NATIVE_WINDOW, ptr::null_mut());
    };
    if depth != 24 && depth != 32 {
        return fail(EGL_BAD_MATCH, ptr::null_mut());
    }
    let mut s = state();
    if s.surfaces.values().any(|e| e.display == d && e.window == window) {
        return fail(EGL_BAD_ALLOC, ptr::null_mut()); // EGL 1.5 §3.5.1: one surface per window.
    }
    drop(s);
    // SAFETY: as above.
    let (w, h, _) = unsafe { x11::geometry(x, xdpy, window) }.unwrap_or((1, 1, 24));
    let surface = current::create_surface(w, h, true);
    s = state();
    let h_ = new_handle(&mut s);
    s.surfaces.insert(
        h_,
        EglSurface { display: d, surface, config: c.id, window, size: (w, h), largest: false, presenter: None },
    );
    ok(h_ as Handle)
}

macro_rules! egl {
    ($($(#[$m:meta])* fn $name:ident($($a:ident: $t:ty),* $(,)?) -> $r:ty $body:block)*) => {
        $(
            $(#[$m])*
            ///
            /// # Safety
            /// Pointer arguments are NULL or as EGL 1.5 documents them.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name($($a: $t),*) -> $r {
                guard(move || $body)
            }
        )*
    };
}

egl! {
    /// eglGetError: the last error of this thread, then EGL_SUCCESS.
    fn eglGetError() -> EglInt { ERROR.with(|c| c.replace(EGL_SUCCESS)) }
    /// eglGetDisplay: X11 for an Xlib display; for EGL_DEFAULT_DISPLAY, X11 when $DISPLAY
    /// opens, surfaceless otherwise.
    fn eglGetDisplay(native: *mut c_void) -> Handle {
        if !native.is_null() {
            return ok(get_display(Platform::X11, native as usize, 0));
        }
        let x = std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty()) && x11::x().is_some();
        let d = if x { get_display(Platform::X11, 0, 0) } else { ptr::null_mut() };
        ok(if d.is_null() { get_display(Platform::Surfaceless, 0, 0) } else { d })
    }
    /// eglGetPlatformDisplay: X11 (an Xlib display or NULL for $DISPLAY, with
    /// EGL_PLATFORM_X11_SCREEN_KHR), surfaceless, and the device of eglQueryDevicesEXT.
    fn eglGetPlatformDisplay(platform: EglEnum, native: *mut c_void, attribs: *const EglAttrib) -> Handle {
        unsafe { platform_display(platform, native, pairs(attribs)) }
    }
    /// eglGetPlatformDisplayEXT.
    fn eglGetPlatformDisplayEXT(platform: EglEnum, native: *mut c_void, attribs: *const EglInt) -> Handle {
        unsafe { platform_display(platform, native, pairs(attribs)) }
    }
    /// eglInitialize: EGL 1.5.
    fn eglInitialize(dpy: Handle, major: *mut EglInt, minor: *mut EglInt) -> EglBoolean {
        let Some(i) = display_index(dpy) else { return fail(EGL_BAD_DISPLAY, EGL_FALSE) };
        let mut s = state();
        if !s.displays[i].initialized {
            let configs = make_configs(&s.displays[i]);
            let d = &mut s.displays[i];
            d.configs = configs;
            d.initialized = true;
        }
        unsafe {
            if !major.is_null() {
                *major = 1;
            }
            if !minor.is_null() {
                *minor = 5;
            }
        }
        ok(EGL_TRUE)
    }
    /// eglTerminate: the display's surfaces and contexts go (those current stay until released).
    fn eglTerminate(dpy: Handle) -> EglBoolean {
        let Some(i) = display_index(dpy) else { return fail(EGL_BAD_DISPLAY, EGL_FALSE) };
        let mut s = state();
        s.displays[i].initialized = false;
        let surfaces: Vec<usize> = s.surfaces.iter().filter(|(_, e)| e.display == i).map(|(&h, _)| h).collect();
        for h in surfaces {
            if let Some(e) = s.surfaces.remove(&h) {
                let _ = current::destroy_surface(e.surface);
            }
        }
        let contexts: Vec<usize> = s.contexts.iter().filter(|(_, e)| e.display == i).map(|(&h, _)| h).collect();
        for h in contexts {
            s.contexts.remove(&h);
            let _ = current::destroy_context(h as ContextId);
        }
        s.syncs.retain(|_, y| y.display != i);
        ok(EGL_TRUE)
    }
    /// eglQueryString: vendor, version, client APIs (OpenGL) and extensions; for EGL_NO_DISPLAY
    /// the client extensions.
    fn eglQueryString(dpy: Handle, name: EglInt) -> *const c_char {
        if dpy.is_null() {
            return if name == EGL_EXTENSIONS { ok(CLIENT_EXTENSIONS.as_ptr()) } else { fail(EGL_BAD_DISPLAY, ptr::null()) };
        }
        if let Err(e) = initialized(dpy) {
            return fail(e, ptr::null());
        }
        match name {
            EGL_VENDOR => ok(c"illum".as_ptr()),
            EGL_VERSION => ok(c"1.5 illum".as_ptr()),
            EGL_CLIENT_APIS => ok(c"OpenGL".as_ptr()),
            EGL_EXTENSIONS => ok(DISPLAY_EXTENSIONS.as_ptr()),
            _ => fail(EGL_BAD_PARAMETER, ptr::null()),
        }
    }
    /// eglGetConfigs.
    fn eglGetConfigs(dpy: Handle, configs: *mut Handle, size: EglInt, n: *mut EglInt) -> EglBoolean {
        let d = match initialized(dpy) {
            Ok(d) => d,
            Err(e) => return fail(e, EGL_FALSE),
        };
        if n.is_null() {
            return fail(EGL_BAD_PARAMETER, EGL_FALSE);
        }
        let all: Vec<Handle> = state().displays[d].configs.iter().map(config_handle).collect();
        unsafe { write_configs(&all, configs, size, n) };
        ok(EGL_TRUE)
    }
    /// eglChooseConfig (EGL 1.5 §3.4.1; EGL_RENDERABLE_TYPE defaults to EGL_OPENGL_ES_BIT, which
    /// no config has: ask for EGL_OPENGL_BIT).
    fn eglChooseConfig(dpy: Handle, attribs: *const EglInt, configs: *mut Handle, size: EglInt, n: *mut EglInt) -> EglBoolean {
        let d = match initialized(dpy) {
            Ok(d) => d,
            Err(e) => return fail(e, EGL_FALSE),
        };
        if n.is_null() {
            return fail(EGL_BAD_PARAMETER, EGL_FALSE);
        }
        let mut requests: Vec<(EglInt, EglInt)> = unsafe { pairs(attribs) }.into_iter().map(|(a, v)| (a, v as EglInt)).collect();
        for (a, v) in [(EGL_SURFACE_TYPE, EGL_WINDOW_BIT), (EGL_RENDERABLE_TYPE, EGL_OPENGL_ES_BIT), (EGL_COLOR_BUFFER_TYPE, EGL_RGB_BUFFER)] {
            if !requests.iter().any(|&(b, _)| b == a) {
                requests.push((a, v));
            }
        }
        if let Some(&(_, id)) = requests.iter().find(|&&(a, v)| a == EGL_CONFIG_ID && v != EGL_DONT_CARE) {
            requests = vec![(EGL_CONFIG_ID, id)];
        }
        let all = state().displays[d].configs.clone();
        let mut chosen = Vec::new();
        for c in &all {
            let mut yes = true;
            for &(a, v) in &requests {
                match c.satisfies(a, v) {
                    Some(m) => yes &= m,
                    None => return fail(EGL_BAD_ATTRIBUTE, EGL_FALSE),
                }
            }
            if yes {
                chosen.push(config_handle(c));
            }
        }
        unsafe { write_configs(&chosen, configs, size, n) };
        ok(EGL_TRUE)
    }
    /// eglGetConfigAttrib.
    fn eglGetConfigAttrib(dpy: Handle, config: Handle, attribute: EglInt, value: *mut EglInt) -> EglBoolean {
        let d = match initialized(dpy) {
            Ok(d) => d,
            Err(e) => return fail(e, EGL_FALSE),
        };
        let Some(c) = config_of(d, config) else { return fail(EGL_BAD_CONFIG, EGL_FALSE) };
        match c.attrib(attribute) {
            Some(v) => {
                if !value.is_null() {
                    unsafe { *value = v };
                }
                ok(EGL_TRUE)
            }
            None => fail(EGL_BAD_ATTRIBUTE, EGL_FALSE),
        }
    }
    /// eglBindAPI: EGL_OPENGL_API only.
    fn eglBindAPI(api: EglEnum) -> EglBoolean {
        match api {
            EGL_OPENGL_API => {
                API.with(|a| a.set(api));
                ok(EGL_TRUE)
            }
            EGL_OPENGL_ES_API | EGL_OPENVG_API => fail(EGL_BAD_PARAMETER, EGL_FALSE),
            _ => fail(EGL_BAD_PARAMETER, EGL_FALSE),
        }
    }
    /// eglQueryAPI.
    fn eglQueryAPI() -> EglEnum { ok(API.with(Cell::get)) }
    /// eglCreateContext: OpenGL 1.0 … 1.5, any profile (profiles apply from 3.2).
    fn eglCreateContext(dpy: Handle, config: Handle, share: Handle, attribs: *const EglInt) -> Handle {
        let d = match initialized(dpy) {
            Ok(d) => d,
            Err(e) => return fail(e, ptr::null_mut()),
        };
        if API.with(Cell::get) != EGL_OPENGL_API {
            return fail(EGL_BAD_MATCH, ptr::null_mut());
        }
        let Some(c) = config_of(d, config) else { return fail(EGL_BAD_CONFIG, ptr::null_mut()) };
        let (mut major, mut minor, mut profile) = (1, 0, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT);
        let (mut forward, mut robust) = (false, false);
        for (a, v) in unsafe { pairs(attribs) } {
            let v = v as EglInt;
            match a {
                EGL_CONTEXT_CLIENT_VERSION => major = v,
                EGL_CONTEXT_MINOR_VERSION => minor = v,
                EGL_CONTEXT_OPENGL_PROFILE_MASK => profile = v,
                EGL_CONTEXT_OPENGL_DEBUG => {}
                EGL_CONTEXT_OPENGL_FORWARD_COMPATIBLE => forward = v != 0,
                EGL_CONTEXT_OPENGL_ROBUST_ACCESS => robust = v != 0,
                EGL_CONTEXT_OPENGL_RESET_NOTIFICATION_STRATEGY if v == EGL_NO_RESET_NOTIFICATION => {}
                _ => return fail(EGL_BAD_ATTRIBUTE, ptr::null_mut()),
            }
        }
        let profiles = EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT | EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT;
        if (major, minor) >= (3, 2) && (profile & !profiles != 0 || profile == 0) {
            return fail(EGL_BAD_MATCH, ptr::null_mut());
        }
        // GL 1.5 is what this library implements; robust access is not offered.
        if major < 1 || (major, minor) > (1, 5) || minor < 0 || forward || robust {
            return fail(EGL_BAD_MATCH, ptr::null_mut());
        }
        let share_id = if share.is_null() {
            None
        } else {
            match state().contexts.get(&(share as usize)) {
                Some(e) if e.display == d => Some(share as usize as ContextId),
                _ => return fail(EGL_BAD_CONTEXT, ptr::null_mut()),
            }
        };
        match current::create_context(true, share_id) {
            Ok(id) => {
                state().contexts.insert(id as usize, EglContext { display: d, config: c.id, version: (major, minor) });
                ok(id as usize as Handle)
            }
            Err(e) => fail(winsys(e), ptr::null_mut()),
        }
    }
    /// eglDestroyContext.
    fn eglDestroyContext(dpy: Handle, ctx: Handle) -> EglBoolean {
        let d = match initialized(dpy) {
            Ok(d) => d,
            Err(e) => return fail(e, EGL_FALSE),
        };
        let known = state().contexts.get(&(ctx as usize)).is_some_and(|e| e.display == d);
        if !known {
            return fail(EGL_BAD_CONTEXT, EGL_FALSE);
        }
        state().contexts.remove(&(ctx as usize));
        match current::destroy_context(ctx as usize as ContextId) {
            Ok(()) => ok(EGL_TRUE),
            Err(e) => fail(winsys(e), EGL_FALSE),
        }
    }
    /// eglCreatePbufferSurface: at most 16384 a side and 8192² pixels (EGL_BAD_ALLOC beyond,
    /// unless EGL_LARGEST_PBUFFER).
    fn eglCreatePbufferSurface(dpy: Handle, config: Handle, attribs: *const EglInt) -> Handle {
        let d = match initialized(dpy) {
            Ok(d) => d,
            Err(e) => return fail(e, ptr::null_mut()),
        };
        let Some(c) = config_of(d, config) else { return fail(EGL_BAD_CONFIG, ptr::null_mut()) };
        if c.surface_type & EGL_PBUFFER_BIT == 0 {
            return fail(EGL_BAD_MATCH, ptr::null_mut());
        }
        let (mut w, mut h, mut largest) = (0i64, 0i64, false);
        for (a, v) in unsafe { pairs(attribs) } {
            match a {
                EGL_WIDTH => w = v,
                EGL_HEIGHT => h = v,
                EGL_LARGEST_PBUFFER => largest = v != 0,
                EGL_TEXTURE_FORMAT | EGL_TEXTURE_TARGET if v == i64::from(EGL_NO_TEXTURE) => {}
                EGL_MIPMAP_TEXTURE if v == 0 => {}
                EGL_GL_COLORSPACE if v == i64::from(EGL_GL_COLORSPACE_LINEAR) => {}
                EGL_TEXTURE_FORMAT | EGL_TEXTURE_TARGET | EGL_MIPMAP_TEXTURE | EGL_GL_COLORSPACE => {
                    return fail(EGL_BAD_MATCH, ptr::null_mut());
                }
                _ => return fail(EGL_BAD_ATTRIBUTE, ptr::null_mut()),
            }
        }
        if w < 0 || h < 0 {
            return fail(EGL_BAD_PARAMETER, ptr::null_mut());
        }
        let Some((w, h)) = pbuffer_size(w, h, largest) else { return fail(EGL_BAD_ALLOC, ptr::null_mut()) };
        let surface = current::create_surface(w, h, true);
        let mut s = state();
        let handle = new_handle(&mut s);
        s.surfaces.insert(handle, EglSurface { display: d, surface, config: c.id, window: 0, size: (w, h), largest, presenter: None });
        ok(handle as Handle)
    }
    /// eglCreateWindowSurface: an X11 window (EGLNativeWindowType is its XID).
    fn eglCreateWindowSurface(dpy: Handle, config: Handle, window: c_ulong, attribs: *const EglInt) -> Handle {
        unsafe { create_window_surface(dpy, config, window, pairs(attribs)) }
    }
    /// eglCreatePlatformWindowSurface: `window` points to the X11 window's XID.
    fn eglCreatePlatformWindowSurface(dpy: Handle, config: Handle, window: *mut c_void, attribs: *const EglAttrib) -> Handle {
        if window.is_null() {
            return fail(EGL_BAD_NATIVE_WINDOW, ptr::null_mut());
        }
        unsafe { create_window_surface(dpy, config, *window.cast::<c_ulong>(), pairs(attribs)) }
    }
    /// eglCreatePlatformWindowSurfaceEXT.
    fn eglCreatePlatformWindowSurfaceEXT(dpy: Handle, config: Handle, window: *mut c_void, attribs: *const EglInt) -> Handle {
        if window.is_null() {
            return fail(EGL_BAD_NATIVE_WINDOW, ptr::null_mut());
        }
        unsafe { create_window_surface(dpy, config, *window.cast::<c_ulong>(), pairs(attribs)) }
    }
    /// eglCreatePixmapSurface: no config renders to pixmaps.
    fn eglCreatePixmapSurface(dpy: Handle, config: Handle, _pixmap: c_ulong, _attribs: *const EglInt) -> Handle {
        pixmap_surface(dpy, config)
    }
    /// eglCreatePlatformPixmapSurface: no config renders to pixmaps.
    fn eglCreatePlatformPixmapSurface(dpy: Handle, config: Handle, _pixmap: *mut c_void, _attribs: *const EglAttrib) -> Handle {
        pixmap_surface(dpy, config)
    }
    /// eglCreatePbufferFromClientBuffer: no client buffer types.
    fn eglCreatePbufferFromClientBuffer(dpy: Handle, _ty: EglEnum, _buffer: *mut c_void, _config: Handle, _attribs: *const EglInt) -> Handle {
        match initialized(dpy) {
            Ok(_) => fail(EGL_BAD_PARAMETER, ptr::null_mut()),
            Err(e) => fail(e, ptr::null_mut()),
        }
    }
    /// eglDestroySurface (at once, or when it is no longer current).
    fn eglDestroySurface(dpy: Handle, surface: Handle) -> EglBoolean {
        let d = match initialized(dpy) {
            Ok(d) => d,
            Err(e) => return fail(e, EGL_FALSE),
        };
        let mut s = state();
        match s.surfaces.get(&(surface as usize)) {
            Some(e) if e.display == d => {}
            _ => return fail(EGL_BAD_SURFACE, EGL_FALSE),
        }
        let e = s.surfaces.remove(&(surface as usize)).expect("just found");
        drop(s);
        let _ = current::destroy_surface(e.surface);
        if let (Some(p), Some(x)) = (e.presenter, x11::x()) {
            // SAFETY: the X display is open while the EGL display is.
            unsafe { p.release(x) };
        }
        ok(EGL_TRUE)
    }
    /// eglQuerySurface.
    fn eglQuerySurface(dpy: Handle, surface: Handle, attribute: EglInt, value: *mut EglInt) -> EglBoolean {
        let d = match initialized(dpy) {
            Ok(d) => d,
            Err(e) => return fail(e, EGL_FALSE),
        };
        let info = state().surfaces.get(&(surface as usize)).filter(|e| e.display == d).map(|e| (e.surface, e.config, e.window, e.size, e.largest));
        let Some((sid, config, window, size, largest)) = info else { return fail(EGL_BAD_SURFACE, EGL_FALSE) };
        let (w, h) = if window != 0 { current::surface_size(sid).unwrap_or(size) } else { size };
        let v = match attribute {
            EGL_WIDTH => w as EglInt,
            EGL_HEIGHT => h as EglInt,
            EGL_CONFIG_ID => config,
            EGL_LARGEST_PBUFFER => EglInt::from(largest),
            EGL_RENDER_BUFFER => EGL_BACK_BUFFER,
            EGL_SWAP_BEHAVIOR => EGL_BUFFER_PRESERVED,
            EGL_TEXTURE_FORMAT | EGL_TEXTURE_TARGET => EGL_NO_TEXTURE,
            EGL_MIPMAP_TEXTURE => 0,
            EGL_GL_COLORSPACE => EGL_GL_COLORSPACE_LINEAR,
            0x3090..=0x3092 => -1, // EGL_HORIZONTAL/VERTICAL_RESOLUTION, EGL_PIXEL_ASPECT_RATIO: unknown
            0x3099 | 0x309A => 0x309B, // EGL_MULTISAMPLE_RESOLVE, EGL_VG_*: defaults
            _ => return fail(EGL_BAD_ATTRIBUTE, EGL_FALSE),
        };
        if !value.is_null() {
            unsafe { *value = v };
        }
        ok(EGL_TRUE)
    }
    /// eglSurfaceAttrib: EGL_SWAP_BEHAVIOR EGL_BUFFER_PRESERVED only (what swaps do here).
    fn eglSurfaceAttrib(dpy: Handle, surface: Handle, attribute: EglInt, value: EglInt) -> EglBoolean {
        let d = match initialized(dpy) {
            Ok(d) => d,
            Err(e) => return fail(e, EGL_FALSE),
        };
        if state().surfaces.get(&(surface as usize)).is_none_or(|e| e.display != d) {
            return fail(EGL_BAD_SURFACE, EGL_FALSE);
        }
        match (attribute, value) {
            (EGL_SWAP_BEHAVIOR, EGL_BUFFER_PRESERVED) => ok(EGL_TRUE),
            (EGL_SWAP_BEHAVIOR, _) => fail(EGL_BAD_MATCH, EGL_FALSE),
            _ => fail(EGL_BAD_ATTRIBUTE, EGL_FALSE),
        }
    }
    /// eglMakeCurrent: the read surface must be the draw surface; a context needs a surface.
    fn eglMakeCurrent(dpy: Handle, draw: Handle, read: Handle, ctx: Handle) -> EglBoolean {
        if ctx.is_null() && draw.is_null() && read.is_null() {
            if !dpy.is_null() && display_index(dpy).is_none() {
                return fail(EGL_BAD_DISPLAY, EGL_FALSE);
            }
            let _ = current::make_context_current(None, None, None);
            set_cur((0, 0, 0));
            return ok(EGL_TRUE);
        }
        let d = match initialized(dpy) {
            Ok(d) => d,
            Err(e) => return fail(e, EGL_FALSE),
        };
        let s = state();
        if s.contexts.get(&(ctx as usize)).is_none_or(|e| e.display != d) {
            return fail(EGL_BAD_CONTEXT, EGL_FALSE);
        }
        if draw.is_null() || read.is_null() {
            // Contexts without a surface (EGL_KHR_surfaceless_context) are not offered.
            return fail(EGL_BAD_MATCH, EGL_FALSE);
        }
        let Some(surface) = s.surfaces.get(&(draw as usize)).filter(|e| e.display == d).map(|e| e.surface) else {
            return fail(EGL_BAD_SURFACE, EGL_FALSE);
        };
        if s.surfaces.get(&(read as usize)).is_none_or(|e| e.display != d) {
            return fail(EGL_BAD_SURFACE, EGL_FALSE);
        }
        if read != draw {
            eprintln!("illum-gl: an EGL read surface other than the draw surface is not implemented (EGL_BAD_MATCH)");
            return fail(EGL_BAD_MATCH, EGL_FALSE);
        }
        drop(s);
        match current::make_context_current(Some(ctx as usize as ContextId), Some(surface), Some(revalidate)) {
            Ok(()) => {
                set_cur((dpy as usize, draw as usize, ctx as usize));
                ok(EGL_TRUE)
            }
            Err(e) => fail(winsys(e), EGL_FALSE),
        }
    }
    /// eglGetCurrentContext.
    fn eglGetCurrentContext() -> Handle { ok(cur().2 as Handle) }
    /// eglGetCurrentSurface.
    fn eglGetCurrentSurface(which: EglInt) -> Handle {
        match which {
            EGL_DRAW | EGL_READ => ok(cur().1 as Handle),
            _ => fail(EGL_BAD_PARAMETER, ptr::null_mut()),
        }
    }
    /// eglGetCurrentDisplay.
    fn eglGetCurrentDisplay() -> Handle { ok(cur().0 as Handle) }
    /// eglQueryContext.
    fn eglQueryContext(dpy: Handle, ctx: Handle, attribute: EglInt, value: *mut EglInt) -> EglBoolean {
        let d = match initialized(dpy) {
            Ok(d) => d,
            Err(e) => return fail(e, EGL_FALSE),
        };
        let info = state().contexts.get(&(ctx as usize)).filter(|e| e.display == d).map(|e| (e.config, e.version));
        let Some((config, version)) = info else { return fail(EGL_BAD_CONTEXT, EGL_FALSE) };
        let v = match attribute {
            EGL_CONFIG_ID => config,
            EGL_CONTEXT_CLIENT_TYPE => EGL_OPENGL_API as EglInt,
            EGL_CONTEXT_CLIENT_VERSION => version.0,
            EGL_RENDER_BUFFER => EGL_BACK_BUFFER,
            _ => return fail(EGL_BAD_ATTRIBUTE, EGL_FALSE),
        };
        if !value.is_null() {
            unsafe { *value = v };
        }
        ok(EGL_TRUE)
    }
    /// eglSwapBuffers: a window surface's back buffer is shown; a pbuffer is left alone.
    fn eglSwapBuffers(dpy: Handle, surface: Handle) -> EglBoolean {
        let d = match initialized(dpy) {
            Ok(d) => d,
            Err(e) => return fail(e, EGL_FALSE),
        };
        let (cur_dpy, cur_draw, _) = cur();
        let info = {
            let mut s = state();
            s.surfaces.get_mut(&(surface as usize)).filter(|e| e.display == d).map(|e| (e.surface, e.window, e.presenter.take()))
        };
        let Some((sid, window, presenter)) = info else { return fail(EGL_BAD_SURFACE, EGL_FALSE) };
        if cur_dpy != dpy as usize || cur_draw != surface as usize {
            if let Some(p) = presenter
                && let Some(e) = state().surfaces.get_mut(&(surface as usize))
            {
                e.presenter = Some(p);
            }
            return fail(EGL_BAD_SURFACE, EGL_FALSE);
        }
        if window == 0 {
            crate::glut::with_current(Context::flush);
            return ok(EGL_TRUE);
        }
        let Some(x) = x11::x() else { return fail(EGL_BAD_NATIVE_WINDOW, EGL_FALSE) };
        let xdpy = state().displays[d].xdpy as *mut Display;
        let mut presenter = presenter.or_else(|| {
            // SAFETY: the display is open; the window exists (checked when the surface was made).
            unsafe { x11::geometry(x, xdpy, window) }.map(|(_, _, depth)| unsafe { Presenter::new(x, xdpy, window, depth) })
        });
        current::with_surface(sid, |mut access| {
            access.swap();
            if let Some(p) = presenter.as_mut() {
                // SAFETY: as above.
                access.with_front(|fb| unsafe { p.present(x, fb) });
            }
        });
        current::mark_stale();
        if let Some(e) = state().surfaces.get_mut(&(surface as usize)) {
            e.presenter = presenter;
        }
        ok(EGL_TRUE)
    }
    /// eglSwapInterval: swaps never wait for the display (EGL_MAX_SWAP_INTERVAL is 0; larger
    /// values are clamped to it, as EGL 1.5 §3.10.3 says).
    fn eglSwapInterval(dpy: Handle, _interval: EglInt) -> EglBoolean {
        match initialized(dpy) {
            Ok(_) if cur().2 == 0 => fail(EGL_BAD_CONTEXT, EGL_FALSE),
            Ok(_) => ok(EGL_TRUE),
            Err(e) => fail(e, EGL_FALSE),
        }
    }
    /// eglCopyBuffers: no config renders to pixmaps, so no pixmap can be a target.
    fn eglCopyBuffers(dpy: Handle, _surface: Handle, _pixmap: c_ulong) -> EglBoolean {
        match initialized(dpy) {
            Ok(_) => fail(EGL_BAD_NATIVE_PIXMAP, EGL_FALSE),
            Err(e) => fail(e, EGL_FALSE),
        }
    }
    /// eglBindTexImage: no config binds to textures.
    fn eglBindTexImage(dpy: Handle, _surface: Handle, _buffer: EglInt) -> EglBoolean {
        match initialized(dpy) {
            Ok(_) => fail(EGL_BAD_MATCH, EGL_FALSE),
            Err(e) => fail(e, EGL_FALSE),
        }
    }
    /// eglReleaseTexImage: likewise.
    fn eglReleaseTexImage(dpy: Handle, _surface: Handle, _buffer: EglInt) -> EglBoolean {
        match initialized(dpy) {
            Ok(_) => fail(EGL_BAD_MATCH, EGL_FALSE),
            Err(e) => fail(e, EGL_FALSE),
        }
    }
    /// eglWaitClient: everything drawn is finished.
    fn eglWaitClient() -> EglBoolean {
        crate::glut::with_current(Context::finish);
        ok(EGL_TRUE)
    }
    /// eglWaitGL.
    fn eglWaitGL() -> EglBoolean {
        crate::glut::with_current(Context::finish);
        ok(EGL_TRUE)
    }
    /// eglWaitNative: X drawing needs no wait here.
    fn eglWaitNative(_engine: EglInt) -> EglBoolean { ok(EGL_TRUE) }
    /// eglReleaseThread: releases this thread's context.
    fn eglReleaseThread() -> EglBoolean {
        let _ = current::make_context_current(None, None, None);
        set_cur((0, 0, 0));
        API.with(|a| a.set(EGL_NONE_API));
        ok(EGL_TRUE)
    }
    /// eglGetProcAddress: every GL and EGL function this library exports; NULL otherwise.
    fn eglGetProcAddress(name: *const c_char) -> *const c_void {
        unsafe { own_function(name.cast::<c_uchar>(), &["gl", "egl"]) }
    }
    /// eglCreateSync: fence syncs, signalled at once (commands complete before a GL call
    /// returns, apart from batching that glFinish ends, which this does).
    fn eglCreateSync(dpy: Handle, ty: EglEnum, attribs: *const EglAttrib) -> Handle {
        unsafe { create_sync(dpy, ty, pairs(attribs)) }
    }
    /// eglCreateSyncKHR.
    fn eglCreateSyncKHR(dpy: Handle, ty: EglEnum, attribs: *const EglInt) -> Handle {
        unsafe { create_sync(dpy, ty, pairs(attribs)) }
    }
    /// eglDestroySync.
    fn eglDestroySync(dpy: Handle, sync: Handle) -> EglBoolean { destroy_sync(dpy, sync) }
    /// eglDestroySyncKHR.
    fn eglDestroySyncKHR(dpy: Handle, sync: Handle) -> EglBoolean { destroy_sync(dpy, sync) }
    /// eglClientWaitSync: the fence is already signalled.
    fn eglClientWaitSync(dpy: Handle, sync: Handle, _flags: EglInt, _timeout: u64) -> EglInt {
        if check_sync(dpy, sync) { ok(EGL_CONDITION_SATISFIED) } else { EGL_FALSE as EglInt }
    }
    /// eglClientWaitSyncKHR.
    fn eglClientWaitSyncKHR(dpy: Handle, sync: Handle, _flags: EglInt, _timeout: u64) -> EglInt {
        if check_sync(dpy, sync) { ok(EGL_CONDITION_SATISFIED) } else { EGL_FALSE as EglInt }
    }
    /// eglWaitSync: nothing to wait for.
    fn eglWaitSync(dpy: Handle, sync: Handle, flags: EglInt) -> EglBoolean {
        if !check_sync(dpy, sync) {
            return EGL_FALSE;
        }
        if flags != 0 { fail(EGL_BAD_PARAMETER, EGL_FALSE) } else { ok(EGL_TRUE) }
    }
    /// eglGetSyncAttrib.
    fn eglGetSyncAttrib(dpy: Handle, sync: Handle, attribute: EglInt, value: *mut EglAttrib) -> EglBoolean {
        match sync_attrib(dpy, sync, attribute) {
            Some(v) => {
                if !value.is_null() {
                    unsafe { *value = v as EglAttrib };
                }
                ok(EGL_TRUE)
            }
            None => EGL_FALSE,
        }
    }
    /// eglGetSyncAttribKHR.
    fn eglGetSyncAttribKHR(dpy: Handle, sync: Handle, attribute: EglInt, value: *mut EglInt) -> EglBoolean {
        match sync_attrib(dpy, sync, attribute) {
            Some(v) => {
                if !value.is_null() {
                    unsafe { *value = v };
                }
                ok(EGL_TRUE)
            }
            None => EGL_FALSE,
        }
    }
    /// eglCreateImage: no image sources are offered.
    fn eglCreateImage(dpy: Handle, _ctx: Handle, _target: EglEnum, _buffer: *mut c_void, _attribs: *const EglAttrib) -> Handle {
        match initialized(dpy) {
            Ok(_) => fail(EGL_BAD_PARAMETER, ptr::null_mut()),
            Err(e) => fail(e, ptr::null_mut()),
        }
    }
    /// eglDestroyImage: there are no images.
    fn eglDestroyImage(dpy: Handle, _image: Handle) -> EglBoolean {
        match initialized(dpy) {
            Ok(_) => fail(EGL_BAD_PARAMETER, EGL_FALSE),
            Err(e) => fail(e, EGL_FALSE),
        }
    }
    /// eglQueryDevicesEXT: the one software device.
    fn eglQueryDevicesEXT(max: EglInt, devices: *mut Handle, n: *mut EglInt) -> EglBoolean {
        if n.is_null() || (max <= 0 && !devices.is_null()) {
            return fail(EGL_BAD_PARAMETER, EGL_FALSE);
        }
        unsafe {
            if !devices.is_null() {
                *devices = device_handle();
            }
            *n = 1;
        }
        ok(EGL_TRUE)
    }
    /// eglQueryDeviceStringEXT: EGL_EXTENSIONS (none).
    fn eglQueryDeviceStringEXT(device: Handle, name: EglInt) -> *const c_char {
        if device != device_handle() {
            return fail(0x322B, ptr::null()); // EGL_BAD_DEVICE_EXT
        }
        if name == EGL_EXTENSIONS { ok(DEVICE_EXTENSIONS.as_ptr()) } else { fail(EGL_BAD_PARAMETER, ptr::null()) }
    }
    /// eglQueryDeviceAttribEXT: no attributes.
    fn eglQueryDeviceAttribEXT(device: Handle, _attribute: EglInt, _value: *mut EglAttrib) -> EglBoolean {
        if device != device_handle() {
            return fail(0x322B, EGL_FALSE);
        }
        fail(EGL_BAD_ATTRIBUTE, EGL_FALSE)
    }
    /// eglQueryDisplayAttribEXT: EGL_DEVICE_EXT.
    fn eglQueryDisplayAttribEXT(dpy: Handle, attribute: EglInt, value: *mut EglAttrib) -> EglBoolean {
        if let Err(e) = initialized(dpy) {
            return fail(e, EGL_FALSE);
        }
        if attribute != EGL_DEVICE_EXT {
            return fail(EGL_BAD_ATTRIBUTE, EGL_FALSE);
        }
        if !value.is_null() {
            unsafe { *value = device_handle() as EglAttrib };
        }
        ok(EGL_TRUE)
    }
}

const EGL_BAD_NATIVE_PIXMAP: EglInt = 0x300A;

fn pixmap_surface(dpy: Handle, config: Handle) -> Handle {
    let d = match initialized(dpy) {
        Ok(d) => d,
        Err(e) => return fail(e, ptr::null_mut()),
    };
    if config_of(d, config).is_none() {
        return fail(EGL_BAD_CONFIG, ptr::null_mut());
    }
    fail(EGL_BAD_MATCH, ptr::null_mut())
}

unsafe fn platform_display(platform: EglEnum, native: *mut c_void, attribs: Vec<(EglInt, i64)>) -> Handle {
    match platform {
        EGL_PLATFORM_X11_KHR => {
            let mut screen = 0;
            for (a, v) in attribs {
                if a as EglAttrib == EGL_PLATFORM_X11_SCREEN_KHR {
                    screen = v as c_int;
                } else {
                    return fail(EGL_BAD_ATTRIBUTE, ptr::null_mut());
                }
            }
            if x11::x().is_none() {
                return fail(EGL_BAD_PARAMETER, ptr::null_mut());
            }
            let d = get_display(Platform::X11, native as usize, screen);
            if d.is_null() { fail(EGL_BAD_PARAMETER, ptr::null_mut()) } else { ok(d) }
        }
        EGL_PLATFORM_SURFACELESS_MESA => {
            if !native.is_null() {
                return fail(EGL_BAD_PARAMETER, ptr::null_mut());
            }
            if !attribs.is_empty() {
                return fail(EGL_BAD_ATTRIBUTE, ptr::null_mut());
            }
            ok(get_display(Platform::Surfaceless, 0, 0))
        }
        EGL_PLATFORM_DEVICE_EXT => {
            if native != device_handle() {
                return fail(EGL_BAD_PARAMETER, ptr::null_mut());
            }
            if !attribs.is_empty() {
                return fail(EGL_BAD_ATTRIBUTE, ptr::null_mut());
            }
            ok(get_display(Platform::Device, 0, 0))
        }
        _ => fail(EGL_BAD_PARAMETER, ptr::null_mut()),
    }
}

unsafe fn write_configs(all: &[Handle], configs: *mut Handle, size: EglInt, n: *mut EglInt) {
    // SAFETY: the caller passes room for `size` configs (or NULL) and a count.
    unsafe {
        if configs.is_null() {
            *n = all.len() as EglInt;
            return;
        }
        let k = all.len().min(size.max(0) as usize);
        for (i, c) in all.iter().take(k).enumerate() {
            *configs.add(i) = *c;
        }
        *n = k as EglInt;
    }
}

unsafe fn create_sync(dpy: Handle, ty: EglEnum, attribs: Vec<(EglInt, i64)>) -> Handle {
    let d = match initialized(dpy) {
        Ok(d) => d,
        Err(e) => return fail(e, ptr::null_mut()),
    };
    if ty != EGL_SYNC_FENCE || !attribs.is_empty() {
        return fail(if ty != EGL_SYNC_FENCE { EGL_BAD_PARAMETER } else { EGL_BAD_ATTRIBUTE }, ptr::null_mut());
    }
    if cur().0 != dpy as usize {
        return fail(EGL_BAD_MATCH, ptr::null_mut());
    }
    crate::glut::with_current(Context::finish);
    let mut s = state();
    let h = new_handle(&mut s);
    s.syncs.insert(h, Sync { display: d });
    ok(h as Handle)
}

fn check_sync(dpy: Handle, sync: Handle) -> bool {
    let d = match initialized(dpy) {
        Ok(d) => d,
        Err(e) => return fail(e, false),
    };
    if state().syncs.get(&(sync as usize)).is_some_and(|y| y.display == d) {
        true
    } else {
        fail(EGL_BAD_PARAMETER, false)
    }
}

fn destroy_sync(dpy: Handle, sync: Handle) -> EglBoolean {
    if !check_sync(dpy, sync) {
        return EGL_FALSE;
    }
    state().syncs.remove(&(sync as usize));
    ok(EGL_TRUE)
}

fn sync_attrib(dpy: Handle, sync: Handle, attribute: EglInt) -> Option<EglInt> {
    if !check_sync(dpy, sync) {
        return None;
    }
    match attribute {
        EGL_SYNC_TYPE => Some(EGL_SYNC_FENCE as EglInt),
        EGL_SYNC_STATUS => Some(EGL_SIGNALED),
        EGL_SYNC_CONDITION => Some(EGL_SYNC_PRIOR_COMMANDS_COMPLETE),
        _ => fail(EGL_BAD_ATTRIBUTE, None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn configs_match_egl_requests() {
        let c = Config { id: 1, surface_type: EGL_PBUFFER_BIT, visual: 0 };
        assert_eq!(c.satisfies(EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT), Some(true));
        assert_eq!(c.satisfies(EGL_RENDERABLE_TYPE, EGL_OPENGL_ES_BIT), Some(false), "no OpenGL ES");
        assert_eq!(c.satisfies(EGL_SURFACE_TYPE, EGL_WINDOW_BIT), Some(false));
        assert_eq!(c.satisfies(EGL_DEPTH_SIZE, 24), Some(true));
        assert_eq!(c.satisfies(0x1234, 1), None);
        assert_eq!(c.attrib(EGL_NATIVE_VISUAL_TYPE), Some(EGL_NONE));
    }
}
