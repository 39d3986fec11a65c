//! The libglvnd vendor interfaces, so that a system's libGL/libGLX/libOpenGL and libEGL (glvnd's
//! dispatchers, Debian's default) can hand a program to illum without replacing Mesa: the
//! library is also `libGLX_illum.so.0` (picked with `__GLX_VENDOR_LIBRARY_NAME=illum`) and
//! `libEGL_illum.so.0` (named by an EGL vendor JSON file, picked with
//! `__EGL_VENDOR_LIBRARY_FILENAMES`); scripts/install-illum-gl.sh lays both out.
//!
//! The entry points are the ones the rest of the library exports: glvnd's dispatchers find
//! them through `getProcAddress`, which answers every GL, GLX and EGL function of the library
//! (glvnd then routes GL calls to illum while an illum context is current). GLX extension
//! functions that glvnd dispatches by their arguments (glXCreateContextAttribsARB) get dispatch
//! functions here that call illum's and record the new context's vendor, as glvnd asks; they
//! assume that illum is the vendor of the config they are given, which holds whenever illum is
//! the screen's vendor (the only configuration `__GLX_VENDOR_LIBRARY_NAME` makes).

use std::ffi::{CStr, c_char, c_int, c_uchar, c_void};
use std::ptr;
use std::sync::atomic::{AtomicPtr, Ordering};

use x11_dl::xlib::Display;

use super::glx::own_function;

/// GLX_VENDOR_ABI_MAJOR_VERSION (glvnd/libglxabi.h).
const GLX_ABI_MAJOR: u32 = 1;
/// EGL_VENDOR_ABI_MAJOR_VERSION (glvnd/libeglabi.h).
const EGL_ABI_MAJOR: u32 = 0;

type Fn = Option<unsafe extern "C" fn()>;

/// `__GLXapiExports` (glvnd/libglxabi.h): the functions libGLX gives its vendors, in order.
#[repr(C)]
pub(crate) struct GlxExports {
    get_dyn_dispatch: Fn,
    get_current_dyn_dispatch: Fn,
    fetch_dispatch_entry: Fn,
    get_current_context: Fn,
    add_vendor_context_mapping: Option<unsafe extern "C" fn(*mut Display, *mut c_void, *mut c_void) -> c_int>,
    remove_vendor_context_mapping: Fn,
    vendor_from_context: Fn,
    add_vendor_fbconfig_mapping: Fn,
    remove_vendor_fbconfig_mapping: Fn,
    vendor_from_fbconfig: Fn,
    add_vendor_drawable_mapping: Fn,
    remove_vendor_drawable_mapping: Fn,
    vendor_from_drawable: Fn,
}

/// `__GLXapiImports`: what a vendor fills in.
#[repr(C)]
pub(crate) struct GlxImports {
    is_screen_supported: Option<unsafe extern "C" fn(*mut Display, c_int) -> c_int>,
    get_proc_address: Option<unsafe extern "C" fn(*const c_uchar) -> *const c_void>,
    get_dispatch_address: Option<unsafe extern "C" fn(*const c_uchar) -> *const c_void>,
    set_dispatch_index: Option<unsafe extern "C" fn(*const c_uchar, c_int)>,
    notify_error: Option<unsafe extern "C" fn(*mut Display, c_uchar, u64, c_uchar, c_int) -> c_int>,
    is_patch_supported: Fn,
    initiate_patch: Fn,
    release_patch: Fn,
    patch_thread_attach: Fn,
}

/// `__EGLapiImports`.
#[repr(C)]
pub(crate) struct EglImports {
    get_platform_display: Option<unsafe extern "C" fn(u32, *mut c_void, *const isize) -> *mut c_void>,
    get_supports_api: Option<unsafe extern "C" fn(u32) -> u32>,
    get_vendor_string: Option<unsafe extern "C" fn(c_int) -> *const c_char>,
    get_proc_address: Option<unsafe extern "C" fn(*const c_char) -> *const c_void>,
    get_dispatch_address: Option<unsafe extern "C" fn(*const c_char) -> *const c_void>,
    set_dispatch_index: Option<unsafe extern "C" fn(*const c_char, c_int)>,
    is_patch_supported: Fn,
    initiate_patch: Fn,
    release_patch: Fn,
    patch_thread_attach: Fn,
    find_native_display_platform: Option<unsafe extern "C" fn(*mut c_void) -> u32>,
}

static GLX_EXPORTS: AtomicPtr<GlxExports> = AtomicPtr::new(ptr::null_mut());
static GLX_VENDOR: AtomicPtr<c_void> = AtomicPtr::new(ptr::null_mut());

unsafe extern "C" fn is_screen_supported(_dpy: *mut Display, _screen: c_int) -> c_int {
    1
}

unsafe extern "C" fn glx_proc_address(name: *const c_uchar) -> *const c_void {
    // SAFETY: libGLX passes a NUL-terminated name.
    super::guard(|| unsafe { own_function(name, &["gl"]) })
}

/// glXCreateContextAttribsARB as glvnd dispatches it: illum's, then the context's vendor
/// recorded with libGLX.
unsafe extern "C" fn dispatch_create_context_attribs(
    dpy: *mut Display,
    config: *const c_void,
    share: *mut c_void,
    direct: c_int,
    attribs: *const c_int,
) -> *mut c_void {
    super::guard(|| {
        // SAFETY: the arguments are the application's, passed on as glvnd received them.
        let ctx = unsafe { super::glx::glXCreateContextAttribsARB(dpy, config.cast(), share, direct, attribs) };
        let exports = GLX_EXPORTS.load(Ordering::Acquire);
        if !ctx.is_null() && !exports.is_null() {
            // SAFETY: libGLX's export table stays valid while the vendor is loaded.
            if let Some(add) = unsafe { (*exports).add_vendor_context_mapping } {
                // SAFETY: as above; the vendor pointer is the one __glx_Main received.
                unsafe { add(dpy, ctx, GLX_VENDOR.load(Ordering::Acquire)) };
            }
        }
        ctx
    })
}

unsafe extern "C" fn glx_dispatch_address(name: *const c_uchar) -> *const c_void {
    if name.is_null() {
        return ptr::null();
    }
    // SAFETY: a NUL-terminated name.
    match unsafe { CStr::from_ptr(name.cast()) }.to_bytes() {
        b"glXCreateContextAttribsARB" => dispatch_create_context_attribs as *const c_void,
        _ => ptr::null(),
    }
}

unsafe extern "C" fn glx_set_dispatch_index(_name: *const c_uchar, _index: c_int) {}

unsafe extern "C" fn notify_error(
    _dpy: *mut Display,
    _error: c_uchar,
    _res: u64,
    _opcode: c_uchar,
    _core: c_int,
) -> c_int {
    // libGLX reports the error through the application's X error handler.
    1
}

/// `__glx_Main`: the GLX vendor handshake of libglvnd's libGLX.
///
/// # Safety
/// Called by libGLX with its export table, the vendor's handle and the import table to fill.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn __glx_Main(
    version: u32,
    exports: *const GlxExports,
    vendor: *mut c_void,
    imports: *mut GlxImports,
) -> c_int {
    super::guard(|| {
        if version >> 16 != GLX_ABI_MAJOR || imports.is_null() {
            return 0;
        }
        GLX_EXPORTS.store(exports.cast_mut(), Ordering::Release);
        GLX_VENDOR.store(vendor, Ordering::Release);
        // SAFETY: libGLX passes an import table to fill; the optional patch entries stay NULL.
        unsafe {
            (*imports).is_screen_supported = Some(is_screen_supported);
            (*imports).get_proc_address = Some(glx_proc_address);
            (*imports).get_dispatch_address = Some(glx_dispatch_address);
            (*imports).set_dispatch_index = Some(glx_set_dispatch_index);
            (*imports).notify_error = Some(notify_error);
        }
        1
    })
}

unsafe extern "C" fn egl_platform_display(platform: u32, native: *mut c_void, attribs: *const isize) -> *mut c_void {
    // SAFETY: the arguments are the application's, as libEGL received them.
    unsafe {
        if platform == 0x3038 {
            // EGL_NONE: eglGetDisplay's native display.
            super::egl::eglGetDisplay(native)
        } else {
            super::egl::eglGetPlatformDisplay(platform, native, attribs)
        }
    }
}

unsafe extern "C" fn egl_supports_api(api: u32) -> u32 {
    u32::from(api == 0x30A2) // EGL_OPENGL_API
}

unsafe extern "C" fn egl_vendor_string(name: c_int) -> *const c_char {
    match name {
        // __EGL_VENDOR_STRING_PLATFORM_EXTENSIONS
        0 => {
            c"EGL_KHR_platform_x11 EGL_EXT_platform_x11 EGL_MESA_platform_surfaceless EGL_EXT_platform_device".as_ptr()
        }
        _ => ptr::null(),
    }
}

unsafe extern "C" fn egl_proc_address(name: *const c_char) -> *const c_void {
    // SAFETY: libEGL passes a NUL-terminated name.
    super::guard(|| unsafe { own_function(name.cast(), &["gl", "egl"]) })
}

unsafe extern "C" fn egl_dispatch_address(_name: *const c_char) -> *const c_void {
    ptr::null()
}

unsafe extern "C" fn egl_set_dispatch_index(_name: *const c_char, _index: c_int) {}

/// `__egl_Main`: the EGL vendor handshake of libglvnd's libEGL.
///
/// # Safety
/// Called by libEGL with its export table, the vendor's handle and the import table to fill.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn __egl_Main(
    version: u32,
    _exports: *const c_void,
    _vendor: *mut c_void,
    imports: *mut EglImports,
) -> u32 {
    super::guard(|| {
        if version >> 16 != EGL_ABI_MAJOR || imports.is_null() {
            return 0;
        }
        // SAFETY: libEGL passes an import table to fill; the optional entries stay NULL.
        unsafe {
            (*imports).get_platform_display = Some(egl_platform_display);
            (*imports).get_supports_api = Some(egl_supports_api);
            (*imports).get_vendor_string = Some(egl_vendor_string);
            (*imports).get_proc_address = Some(egl_proc_address);
            (*imports).get_dispatch_address = Some(egl_dispatch_address);
            (*imports).set_dispatch_index = Some(egl_set_dispatch_index);
        }
        1
    })
}
