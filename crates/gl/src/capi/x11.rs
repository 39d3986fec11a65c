//! Xlib for the window systems: loaded at run time (x11-dl), so that the library loads on a
//! machine without libX11 (OSMesa, EGL without X); frames put into X drawables (MIT-SHM where
//! the server has it and shares memory with us, otherwise XPutImage); X errors trapped around
//! requests that may fail, and GLX errors delivered to the application's error handler.
//!
//! Every call here uses the application's own `Display` (GLX's contract, and what Mesa's
//! software drivers do), from the thread that made the GLX call, so requests stay in the order
//! the application issued them.

use std::ffi::{c_char, c_int, c_ulong};
use std::ptr;
use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::{Mutex, OnceLock};

use illum_core::color::to_unorm8;
use illum_raster::Framebuffer;
use x11_dl::xlib::{self, Display, Xlib};
use x11_dl::xshm::Xext;

/// The loaded libraries.
pub(crate) struct X {
    pub(crate) xlib: Xlib,
    pub(crate) xext: Option<Xext>,
}

/// Xlib, loaded once; `None` where libX11 cannot be loaded.
pub(crate) fn x() -> Option<&'static X> {
    static X11: OnceLock<Option<X>> = OnceLock::new();
    X11.get_or_init(|| {
        let xlib = Xlib::open().ok()?;
        Some(X { xlib, xext: Xext::open().ok() })
    })
    .as_ref()
}

/// X error codes (X11 protocol §"Errors").
pub(crate) const BAD_VALUE: u8 = 2;
pub(crate) const BAD_MATCH: u8 = 8;
pub(crate) const BAD_ACCESS: u8 = 10;
pub(crate) const BAD_ALLOC: u8 = 11;

/// The error code a trapped request got (0: none).
static TRAPPED: AtomicU8 = AtomicU8::new(0);
/// One trap at a time: error handlers are process-wide in Xlib.
static TRAP: Mutex<()> = Mutex::new(());

unsafe extern "C" fn trap_handler(_dpy: *mut Display, ev: *mut xlib::XErrorEvent) -> c_int {
    // SAFETY: Xlib passes a valid event to its error handler.
    let code = unsafe { (*ev).error_code };
    TRAPPED.store(code.max(1), Ordering::SeqCst);
    0
}

/// Runs `f` (requests on `dpy`) with X errors trapped: the result and the first error code
/// (0 when none), after a round trip that makes the server answer every request.
///
/// # Safety
/// `dpy` is an open display.
pub(crate) unsafe fn trapped<R>(x: &X, dpy: *mut Display, f: impl FnOnce() -> R) -> (R, u8) {
    let _one = TRAP.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    // SAFETY: `dpy` is open; the handler only stores the code.
    unsafe {
        (x.xlib.XSync)(dpy, 0);
        TRAPPED.store(0, Ordering::SeqCst);
        let old = (x.xlib.XSetErrorHandler)(Some(trap_handler));
        let r = f();
        (x.xlib.XSync)(dpy, 0);
        (x.xlib.XSetErrorHandler)(old);
        (r, TRAPPED.load(Ordering::SeqCst))
    }
}

unsafe extern "C" fn probe_handler(_dpy: *mut Display, _ev: *mut xlib::XErrorEvent) -> c_int {
    0
}

/// Delivers an X error to the application's error handler as if the server had sent it (what
/// GLX errors are: Xlib's default handler prints it and exits, as with Mesa).
///
/// # Safety
/// `dpy` is an open display.
pub(crate) unsafe fn send_error(x: &X, dpy: *mut Display, code: u8, major: u8, minor: u8, resource: c_ulong) {
    // SAFETY: `dpy` is open; XSetErrorHandler swaps two function pointers and the handler gets
    // an event that lives for the call.
    unsafe {
        let handler = {
            let _one = TRAP.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
            let old = (x.xlib.XSetErrorHandler)(Some(probe_handler));
            (x.xlib.XSetErrorHandler)(old);
            old
        };
        let mut ev = xlib::XErrorEvent {
            type_: 0,
            display: dpy,
            resourceid: resource,
            serial: (x.xlib.XNextRequest)(dpy).saturating_sub(1),
            error_code: code,
            request_code: major,
            minor_code: minor,
        };
        if let Some(h) = handler {
            h(dpy, &mut ev);
        }
    }
}

/// A drawable's size and depth; `None` (without an error reaching the application) when it is
/// not a drawable of this display.
///
/// # Safety
/// `dpy` is an open display.
pub(crate) unsafe fn geometry(x: &X, dpy: *mut Display, drawable: c_ulong) -> Option<(u32, u32, u32)> {
    let (mut root, mut px, mut py, mut w, mut h, mut border, mut depth) = (0, 0, 0, 0, 0, 0, 0);
    // SAFETY: `dpy` is open and every out-pointer is a local.
    let (ok, err) = unsafe {
        trapped(x, dpy, || {
            (x.xlib.XGetGeometry)(dpy, drawable, &mut root, &mut px, &mut py, &mut w, &mut h, &mut border, &mut depth)
        })
    };
    (ok != 0 && err == 0).then_some((w, h, depth))
}

/// The visual of a window (`None` for no window of this display, without an error reaching the
/// application).
///
/// # Safety
/// `dpy` is an open display.
pub(crate) unsafe fn window_visual(x: &X, dpy: *mut Display, window: c_ulong) -> Option<(c_ulong, c_int)> {
    // SAFETY: XWindowAttributes is plain data, filled by the call.
    let mut attrs: xlib::XWindowAttributes = unsafe { std::mem::zeroed() };
    // SAFETY: `dpy` is open and `attrs` is a local.
    let (ok, err) = unsafe { trapped(x, dpy, || (x.xlib.XGetWindowAttributes)(dpy, window, &mut attrs)) };
    if ok == 0 || err != 0 || attrs.visual.is_null() {
        return None;
    }
    // SAFETY: the visual pointer Xlib returned is valid for the display's lifetime.
    Some((unsafe { (x.xlib.XVisualIDFromVisual)(attrs.visual) }, attrs.depth))
}

/// The TrueColor visuals of a screen with 8-bit red, green and blue: (visual id, depth).
///
/// # Safety
/// `dpy` is an open display.
pub(crate) unsafe fn true_color_visuals(x: &X, dpy: *mut Display, screen: c_int) -> Vec<(c_ulong, c_int)> {
    // SAFETY: XVisualInfo is plain data; the template's screen and class are read.
    let mut template: xlib::XVisualInfo = unsafe { std::mem::zeroed() };
    template.screen = screen;
    template.class = xlib::TrueColor;
    let mut n = 0;
    // SAFETY: `dpy` is open; the array Xlib returns has `n` entries and is freed below.
    unsafe {
        let list = (x.xlib.XGetVisualInfo)(dpy, xlib::VisualScreenMask | xlib::VisualClassMask, &mut template, &mut n);
        if list.is_null() {
            return Vec::new();
        }
        let v: Vec<(c_ulong, c_int)> = std::slice::from_raw_parts(list, n.max(0) as usize)
            .iter()
            .filter(|v| {
                (v.depth == 24 || v.depth == 32)
                    && v.red_mask == 0xFF_0000
                    && v.green_mask == 0xFF00
                    && v.blue_mask == 0xFF
            })
            .map(|v| (v.visualid, v.depth))
            .collect();
        (x.xlib.XFree)(list.cast());
        v
    }
}

/// A freshly allocated XVisualInfo for a visual id (the caller frees it with XFree); NULL if
/// there is none.
///
/// # Safety
/// `dpy` is an open display.
pub(crate) unsafe fn visual_info(x: &X, dpy: *mut Display, screen: c_int, id: c_ulong) -> *mut xlib::XVisualInfo {
    // SAFETY: as in `true_color_visuals`.
    unsafe {
        let mut template: xlib::XVisualInfo = std::mem::zeroed();
        template.screen = screen;
        template.visualid = id;
        let mut n = 0;
        (x.xlib.XGetVisualInfo)(dpy, xlib::VisualScreenMask | xlib::VisualIDMask, &mut template, &mut n)
    }
}

/// A shared-memory segment attached to the server, holding one image.
struct Shm {
    /// Boxed: the image keeps its address (XShmCreateImage stores it in `obdata`).
    info: Box<x11_dl::xshm::XShmSegmentInfo>,
    image: *mut xlib::XImage,
}

/// What putting frames into one drawable needs: its graphics context and an image buffer.
pub(crate) struct Presenter {
    dpy: usize,
    drawable: c_ulong,
    gc: xlib::GC,
    depth: u32,
    shm: Option<Shm>,
    /// MIT-SHM failed once for this drawable (a remote server): plain puts from now on.
    no_shm: bool,
    pixels: Vec<u32>,
}

// SAFETY: a Presenter's pointers (GC, XImage, segment) belong to the display it names and are
// only used by calls that pass that display; the application serialises its use of the display
// as Xlib requires, and the window systems keep each presenter under a lock.
unsafe impl Send for Presenter {}

impl Presenter {
    /// A presenter for `drawable` of depth `depth` on `dpy`.
    ///
    /// # Safety
    /// `dpy` is an open display and `drawable` one of its drawables.
    pub(crate) unsafe fn new(x: &X, dpy: *mut Display, drawable: c_ulong, depth: u32) -> Presenter {
        // SAFETY: by this function's contract.
        let gc = unsafe { (x.xlib.XCreateGC)(dpy, drawable, 0, ptr::null_mut()) };
        Presenter { dpy: dpy as usize, drawable, gc, depth, shm: None, no_shm: false, pixels: Vec::new() }
    }

    /// Puts `fb`'s colours into the drawable (row 0 of `fb` at the bottom), then waits until the
    /// server has them. Pixels are 32-bit 0x00RRGGBB, the layout of the 8-bit TrueColor
    /// visuals this library accepts.
    ///
    /// # Safety
    /// The display is still open and the drawable not destroyed.
    pub(crate) unsafe fn present(&mut self, x: &X, fb: &Framebuffer) {
        let dpy = self.dpy as *mut Display;
        let (w, h) = (fb.width, fb.height);
        // SAFETY: `dpy` is open by this function's contract; images and segments are this
        // presenter's, sized w × h 32-bit pixels before they are written.
        unsafe {
            if !self.no_shm
                && self.shm.as_ref().is_none_or(|s| (*s.image).width != w as c_int || (*s.image).height != h as c_int)
            {
                self.drop_shm(x);
                self.shm = self.make_shm(x, w, h);
                self.no_shm = self.shm.is_none();
            }
            let out: &mut [u32] = match &self.shm {
                Some(s) => std::slice::from_raw_parts_mut((*s.image).data.cast::<u32>(), (w * h) as usize),
                None => {
                    self.pixels.resize((w * h) as usize, 0);
                    &mut self.pixels
                }
            };
            convert(fb, out);
            match &self.shm {
                Some(s) => {
                    if let Some(xext) = x.xext.as_ref() {
                        (xext.XShmPutImage)(dpy, self.drawable, self.gc, s.image, 0, 0, 0, 0, w, h, 0);
                    }
                }
                None => {
                    let visual = (x.xlib.XDefaultVisual)(dpy, (x.xlib.XDefaultScreen)(dpy));
                    let image = (x.xlib.XCreateImage)(
                        dpy,
                        visual,
                        self.depth,
                        xlib::ZPixmap,
                        0,
                        self.pixels.as_mut_ptr().cast::<c_char>(),
                        w,
                        h,
                        32,
                        (w * 4) as c_int,
                    );
                    if !image.is_null() {
                        (*image).byte_order = xlib::LSBFirst;
                        (*image).bits_per_pixel = 32;
                        (x.xlib.XPutImage)(dpy, self.drawable, self.gc, image, 0, 0, 0, 0, w, h);
                        // The pixels are ours: detach them so that XDestroyImage frees only the
                        // structure.
                        (*image).data = ptr::null_mut();
                        if let Some(destroy) = (*image).funcs.destroy_image {
                            destroy(image);
                        }
                    }
                }
            }
            // The segment is written again at the next frame: the server must be done with it.
            (x.xlib.XSync)(dpy, 0);
        }
    }

    /// A shared-memory image of w × h, attached to the server; `None` when the server has no
    /// MIT-SHM or cannot attach (another machine).
    unsafe fn make_shm(&self, x: &X, w: u32, h: u32) -> Option<Shm> {
        let xext = x.xext.as_ref()?;
        let dpy = self.dpy as *mut Display;
        // SAFETY: `dpy` is open; the segment is created, mapped and attached here, and released
        // by `drop_shm` (or at once on failure).
        unsafe {
            if (xext.XShmQueryExtension)(dpy) == 0 {
                return None;
            }
            let mut info: Box<x11_dl::xshm::XShmSegmentInfo> = Box::new(std::mem::zeroed());
            let visual = (x.xlib.XDefaultVisual)(dpy, (x.xlib.XDefaultScreen)(dpy));
            let image =
                (xext.XShmCreateImage)(dpy, visual, self.depth, xlib::ZPixmap, ptr::null_mut(), &mut *info, w, h);
            if image.is_null() {
                return None;
            }
            let bytes = (*image).bytes_per_line as usize * h as usize;
            if (*image).bits_per_pixel != 32 || bytes != (w * h * 4) as usize {
                (*image).data = ptr::null_mut();
                if let Some(destroy) = (*image).funcs.destroy_image {
                    destroy(image);
                }
                return None;
            }
            let id = libc::shmget(libc::IPC_PRIVATE, bytes, libc::IPC_CREAT | 0o600);
            if id < 0 {
                (*image).data = ptr::null_mut();
                if let Some(destroy) = (*image).funcs.destroy_image {
                    destroy(image);
                }
                return None;
            }
            let addr = libc::shmat(id, ptr::null(), 0);
            info.shmid = id;
            info.shmaddr = addr.cast();
            info.readOnly = 0;
            (*image).data = addr.cast();
            let (ok, err) = trapped(x, dpy, || (xext.XShmAttach)(dpy, &mut *info));
            // Marked for removal now: it goes away when both sides have detached.
            libc::shmctl(id, libc::IPC_RMID, ptr::null_mut());
            if addr as isize == -1 || ok == 0 || err != 0 {
                if addr as isize != -1 {
                    libc::shmdt(addr);
                }
                (*image).data = ptr::null_mut();
                if let Some(destroy) = (*image).funcs.destroy_image {
                    destroy(image);
                }
                return None;
            }
            Some(Shm { info, image })
        }
    }

    unsafe fn drop_shm(&mut self, x: &X) {
        let Some(mut s) = self.shm.take() else { return };
        let dpy = self.dpy as *mut Display;
        // SAFETY: the segment and image were made by `make_shm` on this display.
        unsafe {
            if let Some(xext) = x.xext.as_ref() {
                (xext.XShmDetach)(dpy, &mut *s.info);
            }
            (x.xlib.XSync)(dpy, 0);
            libc::shmdt(s.info.shmaddr.cast());
            (*s.image).data = ptr::null_mut();
            if let Some(destroy) = (*s.image).funcs.destroy_image {
                destroy(s.image);
            }
        }
    }

    /// Frees the server's and our resources (the drawable is destroyed, or its display closes).
    ///
    /// # Safety
    /// The display is still open.
    pub(crate) unsafe fn release(mut self, x: &X) {
        // SAFETY: by this function's contract; the GC is this presenter's.
        unsafe {
            self.drop_shm(x);
            (x.xlib.XFreeGC)(self.dpy as *mut Display, self.gc);
        }
    }
}

/// The framebuffer as 0x00RRGGBB pixels, top row first (X's order), quantised as the colour
/// buffer stores them.
pub(crate) fn convert(fb: &Framebuffer, out: &mut [u32]) {
    let w = fb.width as usize;
    for (row_out, row_in) in out.chunks_exact_mut(w).zip(fb.color.chunks_exact(w).rev()) {
        for (o, c) in row_out.iter_mut().zip(row_in) {
            *o = u32::from(to_unorm8(c.r)) << 16 | u32::from(to_unorm8(c.g)) << 8 | u32::from(to_unorm8(c.b));
        }
    }
}

/// The id of a screen's default visual.
///
/// # Safety
/// `dpy` is an open display and `screen` one of its screens.
pub(crate) unsafe fn default_visual(x: &X, dpy: *mut Display, screen: c_int) -> c_ulong {
    // SAFETY: by this function's contract.
    unsafe { (x.xlib.XVisualIDFromVisual)((x.xlib.XDefaultVisual)(dpy, screen)) }
}

/// The number of screens of a display.
///
/// # Safety
/// `dpy` is an open display.
pub(crate) unsafe fn screen_count(x: &X, dpy: *mut Display) -> c_int {
    // SAFETY: by this function's contract.
    unsafe { (x.xlib.XScreenCount)(dpy) }
}

/// The GLX extension's major opcode and first error code on a display (the server's, or
/// illum's own numbers when the server has no GLX: 0 and 160).
///
/// # Safety
/// `dpy` is an open display.
pub(crate) unsafe fn glx_codes(x: &X, dpy: *mut Display) -> (u8, u8) {
    let (mut major, mut event, mut error) = (0, 0, 0);
    // SAFETY: by this function's contract; the name is NUL-terminated.
    let ok = unsafe { (x.xlib.XQueryExtension)(dpy, c"GLX".as_ptr(), &mut major, &mut event, &mut error) };
    if ok != 0 { (major as u8, error as u8) } else { (0, 160) }
}
