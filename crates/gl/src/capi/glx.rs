//! GLX 1.4 (with GLX_ARB_create_context, _profile, GLX_ARB_get_proc_address and
//! GLX_EXT_visual_info): visuals and FBConfigs, contexts, windows, pixmaps and pbuffers, and
//! frames put into X drawables at glXSwapBuffers (and at glFlush of a front buffer).
//!
//! Rendering happens in this process (a "direct" context in GLX's words); the X server only
//! receives finished images (see [`super::x11`]), so the server needs no GLX of its own. Every
//! TrueColor visual of depth 24 or 32 with 8-bit channels gives two FBConfigs, single- and
//! double-buffered, with the bits [`crate::context::buffers`] stores (RGB 8, alpha and stencil
//! as the framebuffer has them, depth 24, no accumulation, no multisampling). A visual used
//! through glXChooseVisual is single- or double-buffered as the request asked (GLX 1.4 §3.2.2
//! lets the visual decide; the same X visual serves both here).
//!
//! Errors are the specification's: X errors (BadMatch, BadAccess, BadValue, BadAlloc) and GLX
//! errors (GLXBadContext, GLXBadDrawable, GLXBadFBConfig, GLXBadPbuffer …) go to the
//! application's X error handler with the GLX extension's codes, and the call returns
//! False/NULL. Pbuffer XIDs are numbers with bit 30 set, which no X server hands out (XIDs have
//! 29 bits), so they never collide with windows and pixmaps.

use std::cell::Cell;
use std::collections::{HashMap, HashSet};
use std::ffi::{CStr, c_char, c_int, c_uchar, c_uint, c_ulong, c_void};
use std::ptr;
use std::sync::{Mutex, MutexGuard, OnceLock};

use x11_dl::xlib::{Display, XVisualInfo};

use super::guard;
use super::x11::{self, BAD_ALLOC, BAD_MATCH, BAD_VALUE, Presenter, X};
use crate::context::buffers::{ALPHA_BITS, COLOR_BITS, DEPTH_BITS, STENCIL_BITS};
use crate::current::{self, ContextId, SurfaceId, WinsysError};
use crate::{Context, MAX_VIEWPORT_DIM};

type Bool = c_int;
type Xid = c_ulong;
/// GLXContext: a context's registry number as a pointer.
type GlxContext = *mut c_void;
/// GLXFBConfig: the address of one of the leaked [`FbConfig`] records.
type GlxFbConfig = *const FbConfig;

const TRUE: Bool = 1;
const FALSE: Bool = 0;

/// The GLX errors, as offsets from the extension's first error code (GLX 1.4 §3.1, and
/// GLX_ARB_create_context_profile for GLXBadProfileARB).
#[derive(Clone, Copy, Debug)]
#[allow(clippy::enum_variant_names)] // GLX's own names: GLXBadContext, ...
enum GlxErr {
    BadContext = 0,
    BadDrawable = 2,
    BadPixmap = 3,
    BadFbConfig = 9,
    BadPbuffer = 10,
    BadWindow = 12,
    BadProfileArb = 13,
}

/// The request (minor opcode) an error is reported against.
mod req {
    pub(super) const CREATE_CONTEXT: u8 = 3;
    pub(super) const DESTROY_CONTEXT: u8 = 4;
    pub(super) const MAKE_CURRENT: u8 = 5;
    pub(super) const SWAP_BUFFERS: u8 = 11;
    pub(super) const CREATE_GLX_PIXMAP: u8 = 13;
    pub(super) const DESTROY_GLX_PIXMAP: u8 = 15;
    pub(super) const MAKE_CONTEXT_CURRENT: u8 = 26;
    pub(super) const CREATE_PBUFFER: u8 = 27;
    pub(super) const DESTROY_PBUFFER: u8 = 28;
    pub(super) const GET_DRAWABLE_ATTRIBUTES: u8 = 29;
    pub(super) const CREATE_WINDOW: u8 = 31;
    pub(super) const DESTROY_WINDOW: u8 = 32;
    pub(super) const CREATE_CONTEXT_ATTRIBS_ARB: u8 = 34;
}

/// An error to report: a core X error code or a GLX one.
#[derive(Clone, Copy, Debug)]
enum Failure {
    Core(u8),
    Glx(GlxErr),
}

/// Reports `f` on `dpy` (see the module docs).
unsafe fn report(x: &X, dpy: *mut Display, f: Failure, minor: u8, resource: Xid) {
    // SAFETY: the caller passes an open display.
    unsafe {
        let (major, first_error) = x11::glx_codes(x, dpy);
        let code = match f {
            Failure::Core(c) => c,
            Failure::Glx(g) => first_error.wrapping_add(g as u8),
        };
        x11::send_error(x, dpy, code, major, minor, resource);
    }
}

fn failure(e: WinsysError) -> Failure {
    match e {
        WinsysError::BadContext => Failure::Glx(GlxErr::BadContext),
        WinsysError::BadAccess => Failure::Core(x11::BAD_ACCESS),
        WinsysError::BadDrawable => Failure::Glx(GlxErr::BadDrawable),
        WinsysError::BadMatch => Failure::Core(BAD_MATCH),
    }
}

// GLX attribute names and values (GL/glx.h, GL/glxext.h).
const GLX_USE_GL: c_int = 1;
const GLX_BUFFER_SIZE: c_int = 2;
const GLX_LEVEL: c_int = 3;
const GLX_RGBA: c_int = 4;
const GLX_DOUBLEBUFFER: c_int = 5;
const GLX_STEREO: c_int = 6;
const GLX_AUX_BUFFERS: c_int = 7;
const GLX_RED_SIZE: c_int = 8;
const GLX_GREEN_SIZE: c_int = 9;
const GLX_BLUE_SIZE: c_int = 10;
const GLX_ALPHA_SIZE: c_int = 11;
const GLX_DEPTH_SIZE: c_int = 12;
const GLX_STENCIL_SIZE: c_int = 13;
const GLX_ACCUM_RED_SIZE: c_int = 14;
const GLX_ACCUM_ALPHA_SIZE: c_int = 17;
const GLX_BAD_ATTRIBUTE: c_int = 2;
const GLX_BAD_VISUAL: c_int = 4;
const GLX_CONFIG_CAVEAT: c_int = 0x20;
const GLX_DONT_CARE: c_int = -1;
const GLX_X_VISUAL_TYPE: c_int = 0x22;
const GLX_TRANSPARENT_TYPE: c_int = 0x23;
const GLX_TRANSPARENT_INDEX_VALUE: c_int = 0x24;
const GLX_TRANSPARENT_ALPHA_VALUE: c_int = 0x28;
const GLX_WINDOW_BIT: c_int = 1;
const GLX_PIXMAP_BIT: c_int = 2;
const GLX_PBUFFER_BIT: c_int = 4;
const GLX_NONE: c_int = 0x8000;
const GLX_TRUE_COLOR: c_int = 0x8002;
const GLX_VISUAL_ID: c_int = 0x800B;
const GLX_SCREEN: c_int = 0x800C;
const GLX_DRAWABLE_TYPE: c_int = 0x8010;
const GLX_RENDER_TYPE: c_int = 0x8011;
const GLX_X_RENDERABLE: c_int = 0x8012;
const GLX_FBCONFIG_ID: c_int = 0x8013;
const GLX_RGBA_TYPE: c_int = 0x8014;
const GLX_MAX_PBUFFER_WIDTH: c_int = 0x8016;
const GLX_MAX_PBUFFER_HEIGHT: c_int = 0x8017;
const GLX_MAX_PBUFFER_PIXELS: c_int = 0x8018;
const GLX_PRESERVED_CONTENTS: c_int = 0x801B;
const GLX_LARGEST_PBUFFER: c_int = 0x801C;
const GLX_WIDTH: c_int = 0x801D;
const GLX_HEIGHT: c_int = 0x801E;
const GLX_EVENT_MASK: c_int = 0x801F;
const GLX_PBUFFER_HEIGHT: c_int = 0x8040;
const GLX_PBUFFER_WIDTH: c_int = 0x8041;
const GLX_RGBA_BIT: c_int = 1;
const GLX_SAMPLE_BUFFERS: c_int = 100_000;
const GLX_SAMPLES: c_int = 100_001;
const GLX_CONTEXT_MAJOR_VERSION_ARB: c_int = 0x2091;
const GLX_CONTEXT_MINOR_VERSION_ARB: c_int = 0x2092;
const GLX_CONTEXT_FLAGS_ARB: c_int = 0x2094;
const GLX_CONTEXT_PROFILE_MASK_ARB: c_int = 0x9126;
const GLX_CONTEXT_DEBUG_BIT_ARB: c_int = 1;
const GLX_CONTEXT_FORWARD_COMPATIBLE_BIT_ARB: c_int = 2;
const GLX_CONTEXT_CORE_PROFILE_BIT_ARB: c_int = 1;
const GLX_CONTEXT_COMPATIBILITY_PROFILE_BIT_ARB: c_int = 2;

/// The largest pbuffer: GL_MAX_VIEWPORT_DIMS a side, and the CLI's limit of 8192² pixels.
pub(crate) const MAX_PBUFFER_PIXELS: u64 = 8192 * 8192;

/// What GLX_EXTENSIONS lists: only what is implemented.
const EXTENSIONS: &CStr =
    c"GLX_ARB_create_context GLX_ARB_create_context_profile GLX_ARB_get_proc_address GLX_EXT_visual_info";
const VENDOR: &CStr = c"illum";
const VERSION: &CStr = c"1.4";

/// An FBConfig.
#[derive(Debug)]
pub(crate) struct FbConfig {
    id: c_int,
    screen: c_int,
    visual: c_ulong,
    depth: c_int,
    double: bool,
}

impl FbConfig {
    /// The value of attribute `a`, `None` for an attribute GLX does not define.
    fn attrib(&self, a: c_int) -> Option<c_int> {
        let colour = COLOR_BITS as c_int;
        Some(match a {
            GLX_USE_GL | GLX_RGBA | GLX_X_RENDERABLE => 1,
            GLX_BUFFER_SIZE => 3 * colour + ALPHA_BITS as c_int,
            GLX_LEVEL | GLX_STEREO | GLX_AUX_BUFFERS => 0,
            GLX_DOUBLEBUFFER => c_int::from(self.double),
            GLX_RED_SIZE | GLX_GREEN_SIZE | GLX_BLUE_SIZE => colour,
            GLX_ALPHA_SIZE => ALPHA_BITS as c_int,
            GLX_DEPTH_SIZE => DEPTH_BITS as c_int,
            GLX_STENCIL_SIZE => STENCIL_BITS as c_int,
            GLX_ACCUM_RED_SIZE..=GLX_ACCUM_ALPHA_SIZE => 0,
            GLX_CONFIG_CAVEAT | GLX_TRANSPARENT_TYPE => GLX_NONE,
            GLX_X_VISUAL_TYPE => GLX_TRUE_COLOR,
            GLX_TRANSPARENT_INDEX_VALUE..=GLX_TRANSPARENT_ALPHA_VALUE => 0,
            GLX_VISUAL_ID => self.visual as c_int,
            GLX_SCREEN => self.screen,
            GLX_DRAWABLE_TYPE => GLX_WINDOW_BIT | GLX_PIXMAP_BIT | GLX_PBUFFER_BIT,
            GLX_RENDER_TYPE => GLX_RGBA_BIT,
            GLX_FBCONFIG_ID => self.id,
            GLX_MAX_PBUFFER_WIDTH | GLX_MAX_PBUFFER_HEIGHT => MAX_VIEWPORT_DIM as c_int,
            GLX_MAX_PBUFFER_PIXELS => MAX_PBUFFER_PIXELS as c_int,
            GLX_SAMPLE_BUFFERS | GLX_SAMPLES => 0,
            _ => return None,
        })
    }

    /// Whether the config satisfies a glXChooseFBConfig request `(attribute, value)` (GLX 1.4
    /// Table 3.4: sizes are minimums, masks must be covered, the rest must be equal); `None`
    /// for an attribute glXChooseFBConfig does not take.
    fn satisfies(&self, a: c_int, v: c_int) -> Option<bool> {
        if v == GLX_DONT_CARE && !matches!(a, GLX_LEVEL) {
            return Some(true);
        }
        let have = self.attrib(a)?;
        Some(match a {
            GLX_BUFFER_SIZE
            | GLX_AUX_BUFFERS
            | GLX_RED_SIZE
            | GLX_GREEN_SIZE
            | GLX_BLUE_SIZE
            | GLX_ALPHA_SIZE
            | GLX_DEPTH_SIZE
            | GLX_STENCIL_SIZE
            | GLX_ACCUM_RED_SIZE..=GLX_ACCUM_ALPHA_SIZE
            | GLX_SAMPLE_BUFFERS
            | GLX_SAMPLES => have >= v,
            GLX_DRAWABLE_TYPE | GLX_RENDER_TYPE => have & v == v,
            GLX_MAX_PBUFFER_WIDTH | GLX_MAX_PBUFFER_HEIGHT | GLX_MAX_PBUFFER_PIXELS | GLX_VISUAL_ID | GLX_SCREEN => {
                true
            }
            GLX_X_RENDERABLE | GLX_DOUBLEBUFFER | GLX_STEREO => (have != 0) == (v != 0),
            _ => have == v,
        })
    }
}

/// A drawable GLX knows.
struct Drawable {
    surface: SurfaceId,
    kind: Kind,
    dpy: usize,
    config: Option<c_int>,
    /// What glXCreatePbuffer was asked for (0 × 0 is a valid pbuffer).
    size: (u32, u32),
    largest: bool,
    preserved: bool,
    event_mask: c_ulong,
    /// Taken out while a frame is put (see `present`).
    presenter: Option<Presenter>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// An X window, with the X window's id.
    Window(Xid),
    /// A GLX pixmap over an X pixmap.
    Pixmap(Xid),
    Pbuffer,
}

/// GLX's side of a context.
struct ContextInfo {
    dpy: usize,
    screen: c_int,
    config: c_int,
}

#[derive(Default)]
struct State {
    /// Configs by (display, screen), leaked so that their addresses are the handles.
    configs: HashMap<(usize, c_int), Vec<&'static FbConfig>>,
    config_addrs: HashSet<usize>,
    next_config: c_int,
    /// What glXChooseVisual was asked for each visual: double-buffered or not.
    visual_double: HashMap<(usize, c_ulong), bool>,
    drawables: HashMap<(usize, Xid), Drawable>,
    by_surface: HashMap<SurfaceId, (usize, Xid)>,
    contexts: HashMap<ContextId, ContextInfo>,
    next_private_xid: Xid,
}

fn state() -> MutexGuard<'static, State> {
    static STATE: OnceLock<Mutex<State>> = OnceLock::new();
    STATE.get_or_init(|| Mutex::new(State::default())).lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

thread_local! {
    /// The display and drawables of this thread's current GLX context.
    static CURRENT: Cell<(usize, Xid, Xid)> = const { Cell::new((0, 0, 0)) };
}

/// This thread's current display and drawables (zeros once the thread's storage is gone, at
/// exit, when atexit handlers may still call in).
fn cur() -> (usize, Xid, Xid) {
    CURRENT.try_with(Cell::get).unwrap_or_default()
}

fn set_cur(v: (usize, Xid, Xid)) {
    let _ = CURRENT.try_with(|c| c.set(v));
}

/// The configs of a screen, made at the first request.
unsafe fn configs(x: &X, dpy: *mut Display, screen: c_int) -> Vec<&'static FbConfig> {
    let key = (dpy as usize, screen);
    if let Some(c) = state().configs.get(&key) {
        return c.clone();
    }
    // SAFETY: the caller passes an open display.
    let visuals = unsafe { x11::true_color_visuals(x, dpy, screen) };
    let mut s = state();
    let mut list = Vec::new();
    // One visual of each depth (a server with GLX of its own lists the same visual many times
    // over, once per config of its own): depth 24 first, the default visual if it is one.
    // SAFETY: as above.
    let default = unsafe { x11::default_visual(x, dpy, screen) };
    let mut visuals = visuals;
    visuals.sort_by_key(|&(id, depth)| (depth != 24, id != default, id));
    visuals.dedup_by_key(|v| v.1);
    for (visual, depth) in visuals {
        for double in [false, true] {
            s.next_config += 1;
            let c: &'static FbConfig =
                Box::leak(Box::new(FbConfig { id: s.next_config, screen, visual, depth, double }));
            s.config_addrs.insert(c as *const FbConfig as usize);
            list.push(c);
        }
    }
    s.configs.insert(key, list.clone());
    list
}

/// The config a handle names, if it is one of ours.
fn config_of(handle: GlxFbConfig) -> Option<&'static FbConfig> {
    let known = state().config_addrs.contains(&(handle as usize));
    // SAFETY: the address is one of the leaked, never freed FbConfig records.
    known.then(|| unsafe { &*handle })
}

/// `(attribute, value)` pairs of a None-terminated list; `None` for NULL.
unsafe fn pairs(list: *const c_int) -> Vec<(c_int, c_int)> {
    let mut out = Vec::new();
    if list.is_null() {
        return out;
    }
    // SAFETY: the caller passes a None-terminated list of pairs; the scan stops at None, and a
    // list longer than any real one is cut off rather than read forever.
    unsafe {
        let mut i = 0;
        while i < 2 * 256 {
            let a = *list.add(i);
            if a == 0 {
                break;
            }
            out.push((a, *list.add(i + 1)));
            i += 2;
        }
    }
    out
}

/// Copies `items` into memory the caller frees with XFree (which is free(3)).
unsafe fn malloc_array<T: Copy>(items: &[T]) -> *mut T {
    if items.is_empty() {
        return ptr::null_mut();
    }
    // SAFETY: malloc returns room for the items or NULL; the copy stays within it.
    unsafe {
        let p = libc::malloc(std::mem::size_of_val(items)).cast::<T>();
        if !p.is_null() {
            ptr::copy_nonoverlapping(items.as_ptr(), p, items.len());
        }
        p
    }
}

/// The GLX config a request of glXChooseVisual's list form picks (GLX 1.4 §3.2.2): `None` when
/// nothing matches or an attribute is unknown.
unsafe fn choose_visual_config(list: *const c_int, configs: &[&'static FbConfig]) -> Option<&'static FbConfig> {
    if list.is_null() {
        return None;
    }
    let (mut rgba, mut double) = (false, false);
    let mut mins: Vec<(c_int, c_int)> = Vec::new();
    // SAFETY: the list is None-terminated; booleans take no value, the rest one.
    unsafe {
        let mut i = 0;
        while i < 512 {
            let a = *list.add(i);
            i += 1;
            match a {
                0 => break,
                GLX_USE_GL => {}
                GLX_RGBA => rgba = true,
                GLX_DOUBLEBUFFER => double = true,
                GLX_STEREO => return None,
                GLX_BUFFER_SIZE..=GLX_ACCUM_ALPHA_SIZE
                | GLX_X_VISUAL_TYPE
                | GLX_TRANSPARENT_TYPE..=GLX_TRANSPARENT_ALPHA_VALUE
                | GLX_SAMPLE_BUFFERS
                | GLX_SAMPLES
                | GLX_CONFIG_CAVEAT => {
                    mins.push((a, *list.add(i)));
                    i += 1;
                }
                _ => return None,
            }
        }
    }
    if !rgba {
        // Colour-index visuals: none.
        return None;
    }
    configs.iter().copied().find(|c| {
        c.double == double
            && mins.iter().all(|&(a, v)| match a {
                GLX_LEVEL => v == 0,
                GLX_TRANSPARENT_INDEX_VALUE..=GLX_TRANSPARENT_ALPHA_VALUE => true,
                GLX_X_VISUAL_TYPE | GLX_TRANSPARENT_TYPE | GLX_CONFIG_CAVEAT => {
                    v == GLX_DONT_CARE || c.attrib(a) == Some(v)
                }
                _ => c.satisfies(a, v).unwrap_or(false),
            })
    })
}

/// Runs a GLX entry's body with Xlib loaded; `fallback` when it cannot be.
fn with_x<R>(fallback: R, body: impl FnOnce(&'static X) -> R) -> R {
    match x11::x() {
        Some(x) => body(x),
        None => {
            static WARNED: std::sync::Once = std::sync::Once::new();
            WARNED.call_once(|| eprintln!("illum-gl: GLX needs libX11.so.6, which cannot be loaded"));
            fallback
        }
    }
}

/// Addresses of this library that GLXContext handles point into: libglvnd wants every handle
/// to be an address of its vendor's (never an index), unique in the process. The bytes are
/// never read or written (zero-fill pages that stay unmapped in practice).
static HANDLE_SPACE: [u8; 1 << 20] = [0; 1 << 20];

fn handle_base() -> usize {
    HANDLE_SPACE.as_ptr() as usize
}

/// The handle of context `id`.
fn context_handle(id: ContextId) -> GlxContext {
    (handle_base() + (id as usize % HANDLE_SPACE.len())) as GlxContext
}

/// The context a handle names (0 for none of ours).
fn context_id(ctx: GlxContext) -> ContextId {
    let a = ctx as usize;
    let base = handle_base();
    if a < base || a >= base + HANDLE_SPACE.len() {
        return 0;
    }
    let offset = (a - base) as ContextId;
    state().contexts.keys().copied().find(|&id| id % HANDLE_SPACE.len() as ContextId == offset).unwrap_or(0)
}

/// Creates a context for `config` (GLX 1.4 §3.3.7); reports and returns NULL on failure.
unsafe fn create_context(x: &X, dpy: *mut Display, config: &FbConfig, share: GlxContext, minor: u8) -> GlxContext {
    let share = (!share.is_null()).then(|| context_id(share));
    if let Some(s) = share
        && (s == 0 || !state().contexts.contains_key(&s))
    {
        // SAFETY: the caller passes an open display.
        unsafe { report(x, dpy, Failure::Glx(GlxErr::BadContext), minor, s as Xid) };
        return ptr::null_mut();
    }
    match current::create_context(config.double, share) {
        Ok(id) => {
            state().contexts.insert(id, ContextInfo { dpy: dpy as usize, screen: config.screen, config: config.id });
            context_handle(id)
        }
        Err(e) => {
            // SAFETY: as above.
            unsafe { report(x, dpy, failure(e), minor, 0) };
            ptr::null_mut()
        }
    }
}

/// The revalidation hook (see crate::current): a window's buffers follow its size.
fn revalidate(ctx: &mut Context, surface: SurfaceId) {
    let Some(x) = x11::x() else { return };
    let target = {
        let s = state();
        s.by_surface.get(&surface).and_then(|key| s.drawables.get(key).map(|d| (d.dpy, d.kind)))
    };
    if let Some((dpy, Kind::Window(win))) = target {
        // SAFETY: the display was open when the drawable was made current and the application
        // keeps it open while the context is current (GLX's contract).
        if let Some((w, h, _)) = unsafe { x11::geometry(x, dpy as *mut Display, win) }
            && (w.max(1), h.max(1)) != (ctx.width(), ctx.height())
        {
            ctx.resize(w, h);
        }
    }
}

/// Finds, or for an X window not seen before registers, the drawable `xid` of `dpy` for a
/// context that is double-buffered or not.
unsafe fn find_drawable(x: &X, dpy: *mut Display, xid: Xid, double: bool) -> Result<SurfaceId, Failure> {
    if let Some(d) = state().drawables.get(&(dpy as usize, xid)) {
        if matches!(d.kind, Kind::Window(_)) {
            // Every visual has a single- and a double-buffered config, so a window takes the
            // buffering of the context made current on it (as on Mesa); its colours stay.
            current::rebuffer_surface(d.surface, double);
        }
        return Ok(d.surface);
    }
    if xid & PRIVATE_XID_BIT != 0 {
        // A pbuffer or GLX pixmap of another display.
        return Err(Failure::Glx(GlxErr::BadDrawable));
    }
    // SAFETY: the caller passes an open display.
    let Some((_, depth)) = (unsafe { x11::window_visual(x, dpy, xid) }) else {
        return Err(Failure::Glx(GlxErr::BadDrawable));
    };
    if depth != 24 && depth != 32 {
        return Err(Failure::Core(BAD_MATCH));
    }
    // SAFETY: as above.
    let (w, h, _) = unsafe { x11::geometry(x, dpy, xid) }.ok_or(Failure::Glx(GlxErr::BadDrawable))?;
    let surface = current::create_surface(w, h, double);
    let mut s = state();
    s.by_surface.insert(surface, (dpy as usize, xid));
    s.drawables.insert(
        (dpy as usize, xid),
        Drawable {
            surface,
            kind: Kind::Window(xid),
            dpy: dpy as usize,
            config: None,
            size: (w, h),
            largest: false,
            preserved: true,
            event_mask: 0,
            presenter: None,
        },
    );
    Ok(surface)
}

/// Bit 30 of illum's own XIDs (pbuffers, GLX pixmaps).
const PRIVATE_XID_BIT: Xid = 1 << 30;

fn private_xid(s: &mut State) -> Xid {
    s.next_private_xid += 1;
    PRIVATE_XID_BIT | s.next_private_xid
}

/// Puts drawable `(dpy, xid)`'s front buffer on screen (windows) or into its pixmap; with
/// `swap`, swaps its buffers first. Nothing for pbuffers, or a drawable in use on another
/// thread.
unsafe fn show(x: &X, dpy: *mut Display, xid: Xid, swap: bool) {
    let (surface, kind, presenter) = {
        let mut s = state();
        let Some(d) = s.drawables.get_mut(&(dpy as usize, xid)) else { return };
        (d.surface, d.kind, d.presenter.take())
    };
    let target = match kind {
        Kind::Window(w) | Kind::Pixmap(w) => Some(w),
        Kind::Pbuffer => None,
    };
    let mut presenter = match (presenter, target) {
        (Some(p), _) => Some(p),
        (None, Some(t)) => {
            // SAFETY: the caller passes an open display; `t` is the drawable's X resource.
            unsafe { x11::geometry(x, dpy, t) }.map(|(_, _, depth)| unsafe { Presenter::new(x, dpy, t, depth) })
        }
        (None, None) => None,
    };
    current::with_surface(surface, |mut access| {
        if swap {
            access.swap();
        }
        if let Some(p) = presenter.as_mut() {
            // SAFETY: the display is open and the drawable exists (it was just looked up).
            access.with_front(|fb| unsafe { p.present(x, fb) });
        }
    });
    let mut s = state();
    match s.drawables.get_mut(&(dpy as usize, xid)) {
        Some(d) => d.presenter = presenter,
        None => {
            if let Some(p) = presenter {
                drop(s);
                // SAFETY: the display is open.
                unsafe { p.release(x) };
            }
        }
    }
}

/// After glFlush or glFinish: a front buffer drawn into is shown (single-buffered windows,
/// pixmaps, or glDrawBuffer(GL_FRONT)).
pub(crate) fn flushed() {
    let (dpy, draw, _) = cur();
    if dpy == 0 || draw == 0 {
        return;
    }
    if crate::glut::with_current(|c| c.draws_front()) {
        with_x((), |x| {
            // SAFETY: the current display stays open while its context is current.
            unsafe { show(x, dpy as *mut Display, draw, false) }
        });
    }
}

/// Makes `ctx` current on `draw` (GLX 1.4 §3.3.7); reports and returns False on failure.
unsafe fn make_current(x: &X, dpy: *mut Display, draw: Xid, read: Xid, ctx: GlxContext, minor: u8) -> Bool {
    // An implicit glFlush of the context being released: a front buffer drawn is shown.
    flushed();
    if ctx.is_null() {
        if draw != 0 || read != 0 {
            // SAFETY: the caller passes an open display.
            unsafe { report(x, dpy, Failure::Core(BAD_MATCH), minor, draw) };
            return FALSE;
        }
        let _ = current::make_context_current(None, None, None);
        set_cur((0, 0, 0));
        return TRUE;
    }
    let id = context_id(ctx);
    let Some(double) = state().contexts.contains_key(&id).then(|| current::context_double(id)).flatten() else {
        // SAFETY: as above.
        unsafe { report(x, dpy, Failure::Glx(GlxErr::BadContext), minor, id as Xid) };
        return FALSE;
    };
    if draw == 0 || read == 0 {
        // SAFETY: as above.
        unsafe { report(x, dpy, Failure::Core(BAD_MATCH), minor, 0) };
        return FALSE;
    }
    if read != draw {
        eprintln!("illum-gl: a read drawable other than the draw drawable is not implemented (BadMatch)");
        // SAFETY: as above.
        unsafe { report(x, dpy, Failure::Core(BAD_MATCH), minor, read) };
        return FALSE;
    }
    // SAFETY: as above.
    let surface = match unsafe { find_drawable(x, dpy, draw, double) } {
        Ok(s) => s,
        Err(f) => {
            // SAFETY: as above.
            unsafe { report(x, dpy, f, minor, draw) };
            return FALSE;
        }
    };
    match current::make_context_current(Some(id), Some(surface), Some(revalidate)) {
        Ok(()) => {
            set_cur((dpy as usize, draw, read));
            TRUE
        }
        Err(e) => {
            // SAFETY: as above.
            unsafe { report(x, dpy, failure(e), minor, draw) };
            FALSE
        }
    }
}

/// Registers a pbuffer or GLX pixmap and returns its XID.
fn add_drawable(
    dpy: *mut Display,
    kind: Kind,
    config: &FbConfig,
    size: (u32, u32),
    largest: bool,
    preserved: bool,
) -> Xid {
    let surface = current::create_surface(size.0, size.1, config.double && kind == Kind::Pbuffer);
    let mut s = state();
    let xid = private_xid(&mut s);
    s.by_surface.insert(surface, (dpy as usize, xid));
    s.drawables.insert(
        (dpy as usize, xid),
        Drawable {
            surface,
            kind,
            dpy: dpy as usize,
            config: Some(config.id),
            size,
            largest,
            preserved,
            event_mask: 0,
            presenter: None,
        },
    );
    xid
}

/// Destroys a drawable of one kind; reports `err` for an XID that is not one.
unsafe fn destroy_drawable(x: &X, dpy: *mut Display, xid: Xid, is_kind: fn(Kind) -> bool, err: GlxErr, minor: u8) {
    let removed = {
        let mut s = state();
        match s.drawables.get(&(dpy as usize, xid)) {
            Some(d) if is_kind(d.kind) => {
                let d = s.drawables.remove(&(dpy as usize, xid)).expect("just found");
                s.by_surface.remove(&d.surface);
                Some(d)
            }
            _ => None,
        }
    };
    match removed {
        Some(d) => {
            let _ = current::destroy_surface(d.surface);
            if let Some(p) = d.presenter {
                // SAFETY: the caller passes an open display.
                unsafe { p.release(x) };
            }
        }
        // SAFETY: as above.
        None => unsafe { report(x, dpy, Failure::Glx(err), minor, xid) },
    }
}

/// Looks a name up among the library's own exported functions (for glXGetProcAddress, and
/// eglGetProcAddress and OSMesaGetProcAddress): GL and GLX functions only, NULL otherwise.
pub(crate) unsafe fn own_function(name: *const c_uchar, prefixes: &[&str]) -> *const c_void {
    if name.is_null() {
        return ptr::null();
    }
    // SAFETY: the caller passes a NUL-terminated name.
    let cname = unsafe { CStr::from_ptr(name.cast::<c_char>()) };
    let Ok(text) = cname.to_str() else { return ptr::null() };
    let excluded = text.starts_with("glu") || text.starts_with("glut");
    if excluded || !prefixes.iter().any(|p| text.starts_with(p)) {
        return ptr::null();
    }
    static SELF: OnceLock<usize> = OnceLock::new();
    let handle = *SELF.get_or_init(|| {
        // SAFETY: dladdr fills `info` for an address inside a loaded object; dlopen with
        // RTLD_NOLOAD returns a handle to that object (already loaded) without loading another.
        unsafe {
            let mut info: libc::Dl_info = std::mem::zeroed();
            let me = glXGetProcAddress as *const c_void;
            if libc::dladdr(me, &mut info) == 0 || info.dli_fname.is_null() {
                return 0;
            }
            libc::dlopen(info.dli_fname, libc::RTLD_LAZY | libc::RTLD_NOLOAD) as usize
        }
    });
    if handle == 0 {
        return ptr::null();
    }
    // SAFETY: `handle` is this library's; dlsym reads the NUL-terminated name. dlsym searches
    // the object and its dependencies: a symbol found elsewhere is not ours and is refused.
    unsafe {
        let f = libc::dlsym(handle as *mut c_void, cname.as_ptr());
        if f.is_null() {
            return ptr::null();
        }
        let mut a: libc::Dl_info = std::mem::zeroed();
        let mut b: libc::Dl_info = std::mem::zeroed();
        let me = glXGetProcAddress as *const c_void;
        if libc::dladdr(f, &mut a) == 0 || libc::dladdr(me, &mut b) == 0 || a.dli_fbase != b.dli_fbase {
            return ptr::null();
        }
        f.cast_const()
    }
}

/// Declares GLX entry points (pointer arguments are the caller's, as GLX documents them).
macro_rules! glx {
    ($($(#[$m:meta])* fn $name:ident($($a:ident: $t:ty),* $(,)?) -> $r:ty $body:block)*) => {
        $(
            $(#[$m])*
            ///
            /// # Safety
            /// `dpy` is an open Xlib display; the other pointers are NULL or as GLX documents.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name($($a: $t),*) -> $r {
                guard(move || $body)
            }
        )*
    };
}

glx! {
    /// glXQueryExtension: GLX is always there (rendering is done here).
    fn glXQueryExtension(dpy: *mut Display, error_base: *mut c_int, event_base: *mut c_int) -> Bool {
        with_x(FALSE, |x| unsafe {
            let (_, err) = x11::glx_codes(x, dpy);
            if !error_base.is_null() {
                *error_base = c_int::from(err);
            }
            if !event_base.is_null() {
                *event_base = 0;
            }
            TRUE
        })
    }
    /// glXQueryVersion: 1.4.
    fn glXQueryVersion(_dpy: *mut Display, major: *mut c_int, minor: *mut c_int) -> Bool {
        unsafe {
            if !major.is_null() {
                *major = 1;
            }
            if !minor.is_null() {
                *minor = 4;
            }
        }
        TRUE
    }
    /// glXQueryExtensionsString.
    fn glXQueryExtensionsString(_dpy: *mut Display, _screen: c_int) -> *const c_char {
        EXTENSIONS.as_ptr()
    }
    /// glXGetClientString: GLX_VENDOR, GLX_VERSION, GLX_EXTENSIONS.
    fn glXGetClientString(_dpy: *mut Display, name: c_int) -> *const c_char { string(name) }
    /// glXQueryServerString: the same strings (the "server" side is this library too).
    fn glXQueryServerString(_dpy: *mut Display, _screen: c_int, name: c_int) -> *const c_char { string(name) }
    /// glXChooseVisual.
    fn glXChooseVisual(dpy: *mut Display, screen: c_int, attribs: *mut c_int) -> *mut XVisualInfo {
        with_x(ptr::null_mut(), |x| unsafe {
            if screen < 0 || screen >= x11::screen_count(x, dpy) {
                return ptr::null_mut();
            }
            let list = configs(x, dpy, screen);
            let Some(c) = choose_visual_config(attribs, &list) else { return ptr::null_mut() };
            state().visual_double.insert((dpy as usize, c.visual), c.double);
            x11::visual_info(x, dpy, screen, c.visual)
        })
    }
    /// glXGetConfig: the attributes of a visual.
    fn glXGetConfig(dpy: *mut Display, vis: *mut XVisualInfo, attrib: c_int, value: *mut c_int) -> c_int {
        with_x(GLX_BAD_VISUAL, |x| unsafe {
            if vis.is_null() || value.is_null() {
                return GLX_BAD_VISUAL;
            }
            let (screen, id) = ((*vis).screen, (*vis).visualid);
            let double = state().visual_double.get(&(dpy as usize, id)).copied().unwrap_or(true);
            let list = configs(x, dpy, screen);
            match list.iter().find(|c| c.visual == id && c.double == double) {
                Some(c) => match c.attrib(attrib) {
                    Some(v) => {
                        *value = v;
                        0
                    }
                    None => GLX_BAD_ATTRIBUTE,
                },
                None if attrib == GLX_USE_GL => {
                    *value = 0;
                    0
                }
                None => GLX_BAD_VISUAL,
            }
        })
    }
    /// glXGetFBConfigs: every config of a screen, in memory freed with XFree.
    fn glXGetFBConfigs(dpy: *mut Display, screen: c_int, n: *mut c_int) -> *mut GlxFbConfig {
        with_x(ptr::null_mut(), |x| unsafe {
            let list: Vec<GlxFbConfig> = if screen >= 0 && screen < x11::screen_count(x, dpy) {
                configs(x, dpy, screen).iter().map(|c| *c as GlxFbConfig).collect()
            } else {
                Vec::new()
            };
            if !n.is_null() {
                *n = list.len() as c_int;
            }
            malloc_array(&list)
        })
    }
    /// glXChooseFBConfig: the configs that satisfy every attribute, single-buffered first;
    /// NULL for an attribute it does not take.
    fn glXChooseFBConfig(dpy: *mut Display, screen: c_int, attribs: *const c_int, n: *mut c_int) -> *mut GlxFbConfig {
        with_x(ptr::null_mut(), |x| unsafe {
            if !n.is_null() {
                *n = 0;
            }
            if screen < 0 || screen >= x11::screen_count(x, dpy) {
                return ptr::null_mut();
            }
            let mut requests = pairs(attribs);
            if std::env::var_os("ILLUM_GLX_TRACE").is_some() { eprintln!("glXChooseFBConfig {requests:x?}"); }
            // GLX 1.4 Table 3.4's defaults that differ from "don't care".
            for (a, v) in [(GLX_RENDER_TYPE, GLX_RGBA_BIT), (GLX_DRAWABLE_TYPE, GLX_WINDOW_BIT)] {
                if !requests.iter().any(|&(b, _)| b == a) {
                    requests.push((a, v));
                }
            }
            if let Some(&(_, id)) = requests.iter().find(|&&(a, v)| a == GLX_FBCONFIG_ID && v != GLX_DONT_CARE) {
                requests.retain(|&(a, _)| a == GLX_FBCONFIG_ID);
                requests[0].1 = id;
            }
            let all = configs(x, dpy, screen);
            let mut chosen = Vec::new();
            for c in all {
                let mut ok = true;
                for &(a, v) in &requests {
                    match c.satisfies(a, v) {
                        Some(true) => {}
                        Some(false) => ok = false,
                        None => return ptr::null_mut(),
                    }
                }
                if ok {
                    chosen.push(c as GlxFbConfig);
                }
            }
            // Sorted as Table 3.4 says: the same colour and depth bits everywhere, then single
            // buffering first.
            chosen.sort_by_key(|&c| ((*c).double, (*c).depth != 24, (*c).id));
            if !n.is_null() {
                *n = chosen.len() as c_int;
            }
            malloc_array(&chosen)
        })
    }
    /// glXGetFBConfigAttrib.
    fn glXGetFBConfigAttrib(dpy: *mut Display, config: GlxFbConfig, attrib: c_int, value: *mut c_int) -> c_int {
        let _ = dpy;
        match config_of(config) {
            None => 5, // GLX_BAD_CONTEXT is what Mesa answers for a bad config; no X error.
            Some(c) => match c.attrib(attrib) {
                Some(v) => {
                    if !value.is_null() {
                        unsafe { *value = v };
                    }
                    0
                }
                None => GLX_BAD_ATTRIBUTE,
            },
        }
    }
    /// glXGetVisualFromFBConfig: a new XVisualInfo (freed with XFree).
    fn glXGetVisualFromFBConfig(dpy: *mut Display, config: GlxFbConfig) -> *mut XVisualInfo {
        with_x(ptr::null_mut(), |x| unsafe {
            match config_of(config) {
                Some(c) => {
                    state().visual_double.entry((dpy as usize, c.visual)).or_insert(c.double);
                    x11::visual_info(x, dpy, c.screen, c.visual)
                }
                None => ptr::null_mut(),
            }
        })
    }
    /// glXCreateContext: a context for a visual (single- or double-buffered as glXChooseVisual
    /// chose it).
    fn glXCreateContext(dpy: *mut Display, vis: *mut XVisualInfo, share: GlxContext, _direct: Bool) -> GlxContext {
        with_x(ptr::null_mut(), |x| unsafe {
            if vis.is_null() {
                report(x, dpy, Failure::Core(BAD_VALUE), req::CREATE_CONTEXT, 0);
                return ptr::null_mut();
            }
            let (screen, id) = ((*vis).screen, (*vis).visualid);
            let double = state().visual_double.get(&(dpy as usize, id)).copied().unwrap_or(true);
            let list = configs(x, dpy, screen);
            match list.iter().find(|c| c.visual == id && c.double == double) {
                Some(c) => create_context(x, dpy, c, share, req::CREATE_CONTEXT),
                None => {
                    report(x, dpy, Failure::Core(BAD_VALUE), req::CREATE_CONTEXT, id);
                    ptr::null_mut()
                }
            }
        })
    }
    /// glXCreateNewContext: GLX_RGBA_TYPE only.
    fn glXCreateNewContext(dpy: *mut Display, config: GlxFbConfig, render_type: c_int, share: GlxContext, _direct: Bool) -> GlxContext {
        with_x(ptr::null_mut(), |x| unsafe {
            let Some(c) = config_of(config) else {
                report(x, dpy, Failure::Glx(GlxErr::BadFbConfig), req::CREATE_CONTEXT, 0);
                return ptr::null_mut();
            };
            if render_type != GLX_RGBA_TYPE {
                report(x, dpy, Failure::Core(BAD_VALUE), req::CREATE_CONTEXT, 0);
                return ptr::null_mut();
            }
            create_context(x, dpy, c, share, req::CREATE_CONTEXT)
        })
    }
    /// glXCreateContextAttribsARB: OpenGL up to 1.5, any profile (profiles apply from 3.2);
    /// a later version or forward compatibility is BadMatch, an unknown attribute BadValue.
    fn glXCreateContextAttribsARB(dpy: *mut Display, config: GlxFbConfig, share: GlxContext, _direct: Bool, attribs: *const c_int) -> GlxContext {
        with_x(ptr::null_mut(), |x| unsafe {
            let minor = req::CREATE_CONTEXT_ATTRIBS_ARB;
            let Some(c) = config_of(config) else {
                report(x, dpy, Failure::Glx(GlxErr::BadFbConfig), minor, 0);
                return ptr::null_mut();
            };
            let (mut major_v, mut minor_v, mut flags, mut profile) = (1, 0, 0, GLX_CONTEXT_CORE_PROFILE_BIT_ARB);
            for (a, v) in pairs(attribs) {
                match a {
                    GLX_CONTEXT_MAJOR_VERSION_ARB => major_v = v,
                    GLX_CONTEXT_MINOR_VERSION_ARB => minor_v = v,
                    GLX_CONTEXT_FLAGS_ARB => flags = v,
                    GLX_CONTEXT_PROFILE_MASK_ARB => profile = v,
                    GLX_RENDER_TYPE if v == GLX_RGBA_TYPE => {}
                    GLX_RENDER_TYPE => {
                        report(x, dpy, Failure::Core(BAD_VALUE), minor, 0);
                        return ptr::null_mut();
                    }
                    _ => {
                        report(x, dpy, Failure::Core(BAD_VALUE), minor, a as Xid);
                        return ptr::null_mut();
                    }
                }
            }
            let valid_version = match major_v {
                1 => (0..=5).contains(&minor_v),
                2 => (0..=1).contains(&minor_v),
                3 => (0..=3).contains(&minor_v),
                4 => (0..=6).contains(&minor_v),
                _ => false,
            };
            if !valid_version {
                report(x, dpy, Failure::Core(BAD_MATCH), minor, 0);
                return ptr::null_mut();
            }
            if flags & !(GLX_CONTEXT_DEBUG_BIT_ARB | GLX_CONTEXT_FORWARD_COMPATIBLE_BIT_ARB) != 0 {
                report(x, dpy, Failure::Core(BAD_VALUE), minor, 0);
                return ptr::null_mut();
            }
            let profiles = GLX_CONTEXT_CORE_PROFILE_BIT_ARB | GLX_CONTEXT_COMPATIBILITY_PROFILE_BIT_ARB;
            if (major_v, minor_v) >= (3, 2) && (profile & !profiles != 0 || profile.count_ones() != 1) {
                report(x, dpy, Failure::Glx(GlxErr::BadProfileArb), minor, 0);
                return ptr::null_mut();
            }
            // Versions past 1.5 (GL 1.5 is what this library implements), and forward-compatible
            // contexts (which drop GL 1.x), are not supported.
            if (major_v, minor_v) > (1, 5) || flags & GLX_CONTEXT_FORWARD_COMPATIBLE_BIT_ARB != 0 {
                report(x, dpy, Failure::Core(BAD_MATCH), minor, 0);
                return ptr::null_mut();
            }
            create_context(x, dpy, c, share, minor)
        })
    }
    /// glXDestroyContext: at once, or when it stops being current.
    fn glXDestroyContext(dpy: *mut Display, ctx: GlxContext) -> () {
        with_x((), |x| unsafe {
            let id = context_id(ctx);
            let known = state().contexts.remove(&id).is_some();
            if !known || current::destroy_context(id).is_err() {
                report(x, dpy, Failure::Glx(GlxErr::BadContext), req::DESTROY_CONTEXT, id as Xid);
            }
        })
    }
    /// glXCopyContext: the attribute groups of `mask` (glPushAttrib's bits) from `src` to
    /// `dst` (GLX 1.4 §3.3.7; BadAccess when `dst` is current).
    fn glXCopyContext(dpy: *mut Display, src: GlxContext, dst: GlxContext, mask: c_ulong) -> () {
        with_x((), |x| unsafe {
            let (s, d) = (context_id(src), context_id(dst));
            if let Err(e) = current::copy_context(s, d, mask as u32) {
                report(x, dpy, failure(e), 10, 0); // X_GLXCopyContext
            }
        })
    }
    /// glXIsDirect: every context renders in the application's process.
    fn glXIsDirect(dpy: *mut Display, ctx: GlxContext) -> Bool {
        with_x(FALSE, |x| unsafe {
            let id = context_id(ctx);
            if state().contexts.contains_key(&id) {
                TRUE
            } else {
                report(x, dpy, Failure::Glx(GlxErr::BadContext), 6, context_id(ctx) as Xid);
                FALSE
            }
        })
    }
    /// glXMakeCurrent.
    fn glXMakeCurrent(dpy: *mut Display, drawable: Xid, ctx: GlxContext) -> Bool {
        with_x(FALSE, |x| unsafe { make_current(x, dpy, drawable, drawable, ctx, req::MAKE_CURRENT) })
    }
    /// glXMakeContextCurrent: the read drawable must be the draw drawable.
    fn glXMakeContextCurrent(dpy: *mut Display, draw: Xid, read: Xid, ctx: GlxContext) -> Bool {
        with_x(FALSE, |x| unsafe { make_current(x, dpy, draw, read, ctx, req::MAKE_CONTEXT_CURRENT) })
    }
    /// glXGetCurrentContext.
    fn glXGetCurrentContext() -> GlxContext {
        match current::current().0 {
            Some(id) if cur().0 != 0 => context_handle(id),
            _ => ptr::null_mut(),
        }
    }
    /// glXGetCurrentDrawable.
    fn glXGetCurrentDrawable() -> Xid { cur().1 }
    /// glXGetCurrentReadDrawable.
    fn glXGetCurrentReadDrawable() -> Xid { cur().2 }
    /// glXGetCurrentDisplay.
    fn glXGetCurrentDisplay() -> *mut Display { cur().0 as *mut Display }
    /// glXSwapBuffers: the back buffer becomes the front and is put into the window.
    fn glXSwapBuffers(dpy: *mut Display, drawable: Xid) -> () {
        with_x((), |x| unsafe {
            let known = state().drawables.contains_key(&(dpy as usize, drawable));
            if !known {
                // A window never made current has nothing to show; anything else is an error.
                if x11::window_visual(x, dpy, drawable).is_none() {
                    report(x, dpy, Failure::Glx(GlxErr::BadDrawable), req::SWAP_BUFFERS, drawable);
                }
                return;
            }
            show(x, dpy, drawable, true);
            if cur().1 == drawable {
                current::mark_stale();
            }
        })
    }
    /// glXWaitGL: everything drawn is finished and shown.
    fn glXWaitGL() -> () {
        crate::glut::with_current(Context::finish);
        flushed();
    }
    /// glXWaitX: X drawing needs no wait here (frames are put by this library's own requests).
    fn glXWaitX() -> () {}
    /// glXCreateWindow: the window itself serves as the GLX window.
    fn glXCreateWindow(dpy: *mut Display, config: GlxFbConfig, win: Xid, attribs: *const c_int) -> Xid {
        with_x(0, |x| unsafe {
            let Some(c) = config_of(config) else {
                report(x, dpy, Failure::Glx(GlxErr::BadFbConfig), req::CREATE_WINDOW, 0);
                return 0;
            };
            if !pairs(attribs).is_empty() {
                report(x, dpy, Failure::Core(BAD_VALUE), req::CREATE_WINDOW, 0);
                return 0;
            }
            let Some((_, depth)) = x11::window_visual(x, dpy, win) else {
                report(x, dpy, Failure::Glx(GlxErr::BadWindow), req::CREATE_WINDOW, win);
                return 0;
            };
            if depth != c.depth {
                report(x, dpy, Failure::Core(BAD_MATCH), req::CREATE_WINDOW, win);
                return 0;
            }
            match find_drawable(x, dpy, win, c.double) {
                Ok(_) => {
                    if let Some(d) = state().drawables.get_mut(&(dpy as usize, win)) {
                        d.config = Some(c.id);
                    }
                    win
                }
                Err(f) => {
                    report(x, dpy, f, req::CREATE_WINDOW, win);
                    0
                }
            }
        })
    }
    /// glXDestroyWindow.
    fn glXDestroyWindow(dpy: *mut Display, win: Xid) -> () {
        with_x((), |x| unsafe {
            destroy_drawable(x, dpy, win, |k| matches!(k, Kind::Window(_)), GlxErr::BadWindow, req::DESTROY_WINDOW)
        })
    }
    /// glXCreatePixmap: rendering into an X pixmap, put there at glFlush and glFinish.
    fn glXCreatePixmap(dpy: *mut Display, config: GlxFbConfig, pixmap: Xid, attribs: *const c_int) -> Xid {
        with_x(0, |x| unsafe {
            let Some(c) = config_of(config) else {
                report(x, dpy, Failure::Glx(GlxErr::BadFbConfig), req::CREATE_GLX_PIXMAP, 0);
                return 0;
            };
            if !pairs(attribs).is_empty() {
                report(x, dpy, Failure::Core(BAD_VALUE), req::CREATE_GLX_PIXMAP, 0);
                return 0;
            }
            create_pixmap(x, dpy, c, pixmap)
        })
    }
    /// glXCreateGLXPixmap (GLX 1.2).
    fn glXCreateGLXPixmap(dpy: *mut Display, vis: *mut XVisualInfo, pixmap: Xid) -> Xid {
        with_x(0, |x| unsafe {
            if vis.is_null() {
                report(x, dpy, Failure::Core(BAD_VALUE), req::CREATE_GLX_PIXMAP, 0);
                return 0;
            }
            let list = configs(x, dpy, (*vis).screen);
            match list.iter().find(|c| c.visual == (*vis).visualid && !c.double) {
                Some(c) => create_pixmap(x, dpy, c, pixmap),
                None => {
                    report(x, dpy, Failure::Core(BAD_MATCH), req::CREATE_GLX_PIXMAP, pixmap);
                    0
                }
            }
        })
    }
    /// glXDestroyPixmap.
    fn glXDestroyPixmap(dpy: *mut Display, pixmap: Xid) -> () {
        with_x((), |x| unsafe {
            destroy_drawable(x, dpy, pixmap, |k| matches!(k, Kind::Pixmap(_)), GlxErr::BadPixmap, req::DESTROY_GLX_PIXMAP)
        })
    }
    /// glXDestroyGLXPixmap (GLX 1.2).
    fn glXDestroyGLXPixmap(dpy: *mut Display, pixmap: Xid) -> () {
        with_x((), |x| unsafe {
            destroy_drawable(x, dpy, pixmap, |k| matches!(k, Kind::Pixmap(_)), GlxErr::BadPixmap, req::DESTROY_GLX_PIXMAP)
        })
    }
    /// glXCreatePbuffer: at most GL_MAX_VIEWPORT_DIMS a side and 8192² pixels (BadAlloc
    /// beyond, unless GLX_LARGEST_PBUFFER asks for the largest that fits).
    fn glXCreatePbuffer(dpy: *mut Display, config: GlxFbConfig, attribs: *const c_int) -> Xid {
        with_x(0, |x| unsafe {
            let minor = req::CREATE_PBUFFER;
            let Some(c) = config_of(config) else {
                report(x, dpy, Failure::Glx(GlxErr::BadFbConfig), minor, 0);
                return 0;
            };
            let (mut w, mut h, mut largest, mut preserved) = (0i64, 0i64, false, true);
            for (a, v) in pairs(attribs) {
                match a {
                    GLX_PBUFFER_WIDTH => w = i64::from(v),
                    GLX_PBUFFER_HEIGHT => h = i64::from(v),
                    GLX_LARGEST_PBUFFER => largest = v != 0,
                    GLX_PRESERVED_CONTENTS => preserved = v != 0,
                    _ => {
                        report(x, dpy, Failure::Core(BAD_VALUE), minor, a as Xid);
                        return 0;
                    }
                }
            }
            if w < 0 || h < 0 {
                report(x, dpy, Failure::Core(BAD_VALUE), minor, 0);
                return 0;
            }
            match pbuffer_size(w, h, largest) {
                Some((w, h)) => add_drawable(dpy, Kind::Pbuffer, c, (w, h), largest, preserved),
                None => {
                    report(x, dpy, Failure::Core(BAD_ALLOC), minor, 0);
                    0
                }
            }
        })
    }
    /// glXDestroyPbuffer.
    fn glXDestroyPbuffer(dpy: *mut Display, pbuf: Xid) -> () {
        with_x((), |x| unsafe {
            destroy_drawable(x, dpy, pbuf, |k| k == Kind::Pbuffer, GlxErr::BadPbuffer, req::DESTROY_PBUFFER)
        })
    }
    /// glXQueryDrawable: width, height, config, pbuffer attributes, event mask.
    fn glXQueryDrawable(dpy: *mut Display, draw: Xid, attribute: c_int, value: *mut c_uint) -> () {
        with_x((), |x| unsafe {
            let info = state().drawables.get(&(dpy as usize, draw)).map(|d| {
                (d.surface, d.kind, d.config, d.size, d.largest, d.preserved, d.event_mask)
            });
            let Some((surface, kind, config, size, largest, preserved, mask)) = info else {
                report(x, dpy, Failure::Glx(GlxErr::BadDrawable), req::GET_DRAWABLE_ATTRIBUTES, draw);
                return;
            };
            let (w, h) = match kind {
                Kind::Pbuffer => size,
                _ => current::surface_size(surface).unwrap_or(size),
            };
            let v: Option<c_ulong> = match attribute {
                GLX_WIDTH => Some(w.into()),
                GLX_HEIGHT => Some(h.into()),
                GLX_PRESERVED_CONTENTS => Some(preserved.into()),
                GLX_LARGEST_PBUFFER => Some(largest.into()),
                GLX_FBCONFIG_ID => Some(config.unwrap_or(0) as c_ulong),
                GLX_EVENT_MASK => Some(mask),
                _ => None,
            };
            match v {
                Some(v) if !value.is_null() => *value = v as c_uint,
                Some(_) => {}
                None => report(x, dpy, Failure::Core(BAD_VALUE), req::GET_DRAWABLE_ATTRIBUTES, attribute as Xid),
            }
        })
    }
    /// glXQueryContext: GLX_FBCONFIG_ID, GLX_RENDER_TYPE, GLX_SCREEN.
    fn glXQueryContext(dpy: *mut Display, ctx: GlxContext, attribute: c_int, value: *mut c_int) -> c_int {
        let id = context_id(ctx);
        let info = state().contexts.get(&id).map(|c| (c.config, c.screen, c.dpy));
        let Some((config, screen, _)) = info else { return 5 }; // GLX_BAD_CONTEXT
        let _ = dpy;
        let v = match attribute {
            GLX_FBCONFIG_ID => config,
            GLX_RENDER_TYPE => GLX_RGBA_TYPE,
            GLX_SCREEN => screen,
            _ => return GLX_BAD_ATTRIBUTE,
        };
        if !value.is_null() {
            unsafe { *value = v };
        }
        0
    }
    /// glXSelectEvent: remembered for glXGetSelectedEvent (no GLX events are ever sent: pbuffers
    /// are never clobbered).
    fn glXSelectEvent(dpy: *mut Display, draw: Xid, mask: c_ulong) -> () {
        if let Some(d) = state().drawables.get_mut(&(dpy as usize, draw)) {
            d.event_mask = mask;
        }
    }
    /// glXGetSelectedEvent.
    fn glXGetSelectedEvent(dpy: *mut Display, draw: Xid, mask: *mut c_ulong) -> () {
        let m = state().drawables.get(&(dpy as usize, draw)).map_or(0, |d| d.event_mask);
        if !mask.is_null() {
            unsafe { *mask = m };
        }
    }
    /// glXGetFBConfigFromVisualSGIX is not offered; glXUseXFont is exported so that programs
    /// link, and says that it draws nothing.
    fn glXUseXFont(_font: Xid, _first: c_int, _count: c_int, _list_base: c_int) -> () {
        eprintln!("illum-gl: glXUseXFont is not implemented; its display lists stay empty");
    }
    /// glXGetProcAddress: every GL and GLX function this library exports; NULL otherwise.
    fn glXGetProcAddress(name: *const c_uchar) -> *const c_void {
        unsafe { own_function(name, &["gl"]) }
    }
    /// glXGetProcAddressARB: the same.
    fn glXGetProcAddressARB(name: *const c_uchar) -> *const c_void {
        unsafe { own_function(name, &["gl"]) }
    }
}

/// A GLX pixmap over `pixmap` (its depth must be the config's).
unsafe fn create_pixmap(x: &X, dpy: *mut Display, c: &FbConfig, pixmap: Xid) -> Xid {
    // SAFETY: the caller passes an open display.
    unsafe {
        match x11::geometry(x, dpy, pixmap) {
            Some((w, h, depth)) if depth as c_int == c.depth => {
                add_drawable(dpy, Kind::Pixmap(pixmap), c, (w, h), false, true)
            }
            Some(_) => {
                report(x, dpy, Failure::Core(BAD_MATCH), req::CREATE_GLX_PIXMAP, pixmap);
                0
            }
            None => {
                report(x, dpy, Failure::Glx(GlxErr::BadPixmap), req::CREATE_GLX_PIXMAP, pixmap);
                0
            }
        }
    }
}

/// The size of a pbuffer asked for: `None` when too large (and not GLX_LARGEST_PBUFFER).
pub(crate) fn pbuffer_size(w: i64, h: i64, largest: bool) -> Option<(u32, u32)> {
    let max = i64::from(MAX_VIEWPORT_DIM);
    let fits = |w: i64, h: i64| w <= max && h <= max && (w * h) as u64 <= MAX_PBUFFER_PIXELS;
    if fits(w, h) {
        return Some((w as u32, h as u32));
    }
    if !largest {
        return None;
    }
    let (mut w, mut h) = (w.min(max), h.min(max));
    while !fits(w, h) {
        // Shrink the longer side until the area fits.
        if w >= h {
            w = (MAX_PBUFFER_PIXELS as i64 / h.max(1)).min(w - 1)
        } else {
            h = (MAX_PBUFFER_PIXELS as i64 / w.max(1)).min(h - 1)
        }
    }
    Some((w as u32, h as u32))
}

fn string(name: c_int) -> *const c_char {
    match name {
        1 => VENDOR.as_ptr(),
        2 => VERSION.as_ptr(),
        3 => EXTENSIONS.as_ptr(),
        _ => ptr::null(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pbuffers_beyond_the_limits_are_refused_or_shrunk() {
        assert_eq!(pbuffer_size(64, 32, false), Some((64, 32)));
        assert_eq!(pbuffer_size(0, 0, false), Some((0, 0)));
        assert_eq!(pbuffer_size(16385, 1, false), None);
        assert_eq!(pbuffer_size(16384, 16384, false), None, "over 8192² pixels");
        let (w, h) = pbuffer_size(16384, 16384, true).expect("the largest");
        assert!(u64::from(w) * u64::from(h) <= MAX_PBUFFER_PIXELS && w <= 16384 && h <= 16384);
        assert_eq!(pbuffer_size(100_000, 10, true), Some((16384, 10)));
    }

    #[test]
    fn configs_answer_glx_attributes_and_requests() {
        let c = FbConfig { id: 7, screen: 0, visual: 0x21, depth: 24, double: true };
        assert_eq!(c.attrib(GLX_DOUBLEBUFFER), Some(1));
        assert_eq!(c.attrib(GLX_RED_SIZE), Some(8));
        assert_eq!(c.attrib(GLX_FBCONFIG_ID), Some(7));
        assert_eq!(c.attrib(0x1234), None);
        assert_eq!(c.satisfies(GLX_DEPTH_SIZE, 16), Some(true));
        assert_eq!(c.satisfies(GLX_DEPTH_SIZE, 32), Some(false));
        assert_eq!(c.satisfies(GLX_DRAWABLE_TYPE, GLX_WINDOW_BIT | GLX_PBUFFER_BIT), Some(true));
        assert_eq!(c.satisfies(GLX_DOUBLEBUFFER, 0), Some(false));
        assert_eq!(c.satisfies(GLX_DOUBLEBUFFER, GLX_DONT_CARE), Some(true));
        assert_eq!(c.satisfies(GLX_ALPHA_SIZE, 1), Some(ALPHA_BITS >= 1));
    }
}
