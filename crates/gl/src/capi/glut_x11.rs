//! GLUT on an X display (see [`crate::glut`] for when): the window, its event loop and its
//! popup menus, through Xlib (x11-dl) on a connection of GLUT's own.
//!
//! Events become GLUT's callbacks as freeglut makes them: a key with a character is
//! keyboard(char), others special(GLUT_KEY_*); buttons 1-3 are GLUT's left, middle and right
//! (a button with a menu attached opens the menu instead), the wheel's buttons 4 and 5 go to the
//! mouse-wheel callback or, without one, to the mouse callback as buttons 3 and 4; motion with a
//! button held is motion, without passive motion; crossing the window's border is entry, being
//! covered or uncovered visibility and window status; a resize is reshape before the next
//! display; the window manager's close exits after the close callback. A menu is an
//! override-redirect window listing its entries in the X server's "fixed" font, opened at the
//! pointer while its button is held; releasing over an entry calls the menu's callback with the
//! entry's value, over a submenu's entry nothing (hovering opens the submenu beside it).

use std::cell::RefCell;
use std::ffi::{CString, c_char, c_int, c_uint, c_ulong};
use std::ptr;

use x11_dl::keysym;
use x11_dl::xlib::{self, Display};

use super::x11::{self, Presenter, X};
use crate::glut::{self, MenuItem, Request, Screen};

/// GLUT's special keys (GL/freeglut_std.h, freeglut_ext.h).
fn special_key(sym: c_ulong) -> Option<c_int> {
    let k = sym as c_uint;
    Some(match k {
        keysym::XK_F1..=keysym::XK_F12 => (k - keysym::XK_F1 + 1) as c_int,
        keysym::XK_Left | keysym::XK_KP_Left => 100,
        keysym::XK_Up | keysym::XK_KP_Up => 101,
        keysym::XK_Right | keysym::XK_KP_Right => 102,
        keysym::XK_Down | keysym::XK_KP_Down => 103,
        keysym::XK_Page_Up | keysym::XK_KP_Page_Up => 104,
        keysym::XK_Page_Down | keysym::XK_KP_Page_Down => 105,
        keysym::XK_Home | keysym::XK_KP_Home => 106,
        keysym::XK_End | keysym::XK_KP_End => 107,
        keysym::XK_Insert | keysym::XK_KP_Insert => 108,
        keysym::XK_Num_Lock => 0x006D,
        keysym::XK_KP_Begin => 0x006E,
        keysym::XK_KP_Delete => 0x006F,
        keysym::XK_Shift_L => 0x0070,
        keysym::XK_Shift_R => 0x0071,
        keysym::XK_Control_L => 0x0072,
        keysym::XK_Control_R => 0x0073,
        keysym::XK_Alt_L => 0x0074,
        keysym::XK_Alt_R => 0x0075,
        _ => return None,
    })
}

/// GLUT_ACTIVE_SHIFT, _CTRL, _ALT from an X event's state.
fn modifiers(state: c_uint) -> c_int {
    let mut m = 0;
    if state & xlib::ShiftMask != 0 {
        m |= 1;
    }
    if state & xlib::ControlMask != 0 {
        m |= 2;
    }
    if state & xlib::Mod1Mask != 0 {
        m |= 4;
    }
    m
}

/// An open popup menu.
struct Popup {
    window: c_ulong,
    menu: c_int,
    x: c_int,
    y: c_int,
    width: c_int,
    items: Vec<MenuItem>,
    highlighted: Option<usize>,
}

/// The window and what the event loop keeps.
struct Win {
    dpy: *mut Display,
    window: c_ulong,
    depth: u32,
    wm_delete: c_ulong,
    presenter: Option<Presenter>,
    size: (i32, i32),
    buttons: u32,
    font: *mut xlib::XFontStruct,
    popups: Vec<Popup>,
    popup_gc: xlib::GC,
}

thread_local! {
    static WIN: RefCell<Option<Win>> = const { RefCell::new(None) };
}

/// Runs `f` on the window; `None` when there is none (or it is in use by the caller).
fn with_win<R>(f: impl FnOnce(&X, &mut Win) -> R) -> Option<R> {
    let x = x11::x()?;
    WIN.try_with(|w| w.try_borrow_mut().ok().and_then(|mut w| w.as_mut().map(|w| f(x, w)))).ok().flatten()
}

/// Registers the on-screen window system with GLUT (once).
pub(crate) fn register() {
    glut::register_screen(Screen { create, present, main_loop, main_loop_event, request, screen_size });
}

fn create(title: &str, pos: (i32, i32), size: (i32, i32)) -> Result<(), String> {
    let x = x11::x().ok_or("libX11.so.6 cannot be loaded")?;
    let name = std::env::var("DISPLAY").unwrap_or_default();
    // SAFETY: XOpenDisplay(NULL) opens $DISPLAY or returns NULL; every later call passes this
    // display, which stays open for the life of the process (GLUT has no way to close it).
    unsafe {
        let dpy = (x.xlib.XOpenDisplay)(ptr::null());
        if dpy.is_null() {
            return Err(format!("cannot open the X display {name:?}"));
        }
        let screen = (x.xlib.XDefaultScreen)(dpy);
        let root = (x.xlib.XRootWindow)(dpy, screen);
        let mut vi: xlib::XVisualInfo = std::mem::zeroed();
        if (x.xlib.XMatchVisualInfo)(dpy, screen, 24, xlib::TrueColor, &mut vi) == 0 {
            return Err(format!("the X display {name:?} has no 24-bit TrueColor visual"));
        }
        let mut swa: xlib::XSetWindowAttributes = std::mem::zeroed();
        swa.colormap = (x.xlib.XCreateColormap)(dpy, root, vi.visual, xlib::AllocNone);
        swa.background_pixel = 0;
        swa.border_pixel = 0;
        swa.event_mask = xlib::KeyPressMask
            | xlib::KeyReleaseMask
            | xlib::ButtonPressMask
            | xlib::ButtonReleaseMask
            | xlib::PointerMotionMask
            | xlib::EnterWindowMask
            | xlib::LeaveWindowMask
            | xlib::ExposureMask
            | xlib::StructureNotifyMask
            | xlib::VisibilityChangeMask;
        let (px, py) = (pos.0.max(0), pos.1.max(0));
        let window = (x.xlib.XCreateWindow)(
            dpy,
            root,
            px,
            py,
            size.0 as c_uint,
            size.1 as c_uint,
            0,
            vi.depth,
            xlib::InputOutput as c_uint,
            vi.visual,
            xlib::CWColormap | xlib::CWBackPixel | xlib::CWBorderPixel | xlib::CWEventMask,
            &mut swa,
        );
        let mut hints: xlib::XSizeHints = std::mem::zeroed();
        hints.flags = xlib::PSize | if pos.0 >= 0 && pos.1 >= 0 { xlib::USPosition } else { 0 };
        (hints.x, hints.y, hints.width, hints.height) = (px, py, size.0, size.1);
        (x.xlib.XSetWMNormalHints)(dpy, window, &mut hints);
        let title = CString::new(title.replace('\0', " ")).unwrap_or_default();
        (x.xlib.XStoreName)(dpy, window, title.as_ptr());
        let mut wm_delete = (x.xlib.XInternAtom)(dpy, c"WM_DELETE_WINDOW".as_ptr(), 0);
        (x.xlib.XSetWMProtocols)(dpy, window, &mut wm_delete, 1);
        (x.xlib.XMapWindow)(dpy, window);
        (x.xlib.XFlush)(dpy);
        let font = (x.xlib.XLoadQueryFont)(dpy, c"fixed".as_ptr());
        let popup_gc = (x.xlib.XCreateGC)(dpy, root, 0, ptr::null_mut());
        if !font.is_null() {
            (x.xlib.XSetFont)(dpy, popup_gc, (*font).fid);
        }
        let win = Win {
            dpy,
            window,
            depth: vi.depth as u32,
            wm_delete,
            presenter: None,
            size,
            buttons: 0,
            font,
            popups: Vec::new(),
            popup_gc,
        };
        WIN.with(|w| *w.borrow_mut() = Some(win));
    }
    Ok(())
}

/// Shows the current context's front buffer in the window.
fn present() {
    let Some((x, dpy, window, depth, presenter)) =
        with_win(|x, w| (x as *const X, w.dpy, w.window, w.depth, w.presenter.take()))
    else {
        return;
    };
    // SAFETY: `x` is the 'static Xlib; the display is open and the window exists.
    let x = unsafe { &*x };
    let mut presenter = presenter.unwrap_or_else(|| unsafe { Presenter::new(x, dpy, window, depth) });
    // SAFETY: as above.
    crate::glut::with_current(|c| c.with_front(|fb| unsafe { presenter.present(x, fb) }));
    with_win(|_, w| w.presenter = Some(presenter));
}

fn screen_size() -> (i32, i32) {
    // SAFETY: the display is open.
    with_win(|x, w| unsafe {
        let s = (x.xlib.XDefaultScreen)(w.dpy);
        ((x.xlib.XDisplayWidth)(w.dpy, s), (x.xlib.XDisplayHeight)(w.dpy, s))
    })
    .unwrap_or((0, 0))
}

fn request(r: Request) {
    let destroy = r == Request::Destroy;
    // SAFETY: the display is open and the window exists.
    with_win(|x, w| unsafe {
        match r {
            Request::Title(t) => {
                let t = CString::new(t.replace('\0', " ")).unwrap_or_default();
                (x.xlib.XStoreName)(w.dpy, w.window, t.as_ptr());
            }
            Request::Resize(width, height) => {
                (x.xlib.XResizeWindow)(w.dpy, w.window, width as c_uint, height as c_uint);
            }
            Request::Move(px, py) => {
                (x.xlib.XMoveWindow)(w.dpy, w.window, px, py);
            }
            Request::FullScreen => {
                let s = (x.xlib.XDefaultScreen)(w.dpy);
                let (sw, sh) = ((x.xlib.XDisplayWidth)(w.dpy, s), (x.xlib.XDisplayHeight)(w.dpy, s));
                (x.xlib.XMoveResizeWindow)(w.dpy, w.window, 0, 0, sw as c_uint, sh as c_uint);
            }
            Request::Show => {
                (x.xlib.XMapWindow)(w.dpy, w.window);
            }
            Request::Hide => {
                (x.xlib.XUnmapWindow)(w.dpy, w.window);
            }
            Request::Iconify => {
                (x.xlib.XIconifyWindow)(w.dpy, w.window, (x.xlib.XDefaultScreen)(w.dpy));
            }
            Request::Warp(px, py) => {
                (x.xlib.XWarpPointer)(w.dpy, 0, w.window, 0, 0, 0, 0, px, py);
            }
            Request::Destroy => {
                (x.xlib.XDestroyWindow)(w.dpy, w.window);
            }
        }
        (x.xlib.XFlush)(w.dpy);
    });
    if destroy {
        // The last window is gone: freeglut's GLUT_ACTION_EXIT.
        std::process::exit(0);
    }
}

/// One round: every queued event, then a display if one was posted, due timers, and the idle
/// callback; with `wait`, sleeps until an event or the next timer when there is nothing to do.
fn round(wait: bool) {
    loop {
        let event = with_win(|x, w| {
            // SAFETY: the display is open; XNextEvent fills the event.
            unsafe {
                if (x.xlib.XPending)(w.dpy) == 0 {
                    return None;
                }
                let mut ev: xlib::XEvent = std::mem::zeroed();
                (x.xlib.XNextEvent)(w.dpy, &mut ev);
                Some(ev)
            }
        })
        .flatten();
        match event {
            Some(ev) => dispatch(ev),
            None => break,
        }
    }
    let displayed = glut::display_if_posted();
    let fired = glut::fire_timers();
    if let Some(idle) = glut::idle() {
        idle();
        return;
    }
    if !wait || displayed || fired {
        return;
    }
    let timeout = glut::next_timer_ms().map_or(-1, |ms| ms.ceil().min(f64::from(i32::MAX)) as c_int);
    let Some(fd) = with_win(|x, w| {
        // SAFETY: the display is open.
        unsafe {
            (x.xlib.XFlush)(w.dpy);
            (x.xlib.XConnectionNumber)(w.dpy)
        }
    }) else {
        return;
    };
    let mut pfd = libc::pollfd { fd, events: libc::POLLIN, revents: 0 };
    // SAFETY: one pollfd, for the X connection's socket.
    unsafe { libc::poll(&mut pfd, 1, timeout) };
}

fn main_loop() {
    loop {
        round(true);
        if glut::take_leave() {
            return;
        }
    }
}

fn main_loop_event() {
    round(false);
}

/// The key event's character (if it has one) and keysym.
fn lookup(x: &X, ev: &mut xlib::XKeyEvent) -> (Option<u8>, c_ulong) {
    let mut buf = [0 as c_char; 8];
    let mut sym: c_ulong = 0;
    // SAFETY: the event is a key event; the buffer has 8 bytes.
    let n = unsafe { (x.xlib.XLookupString)(ev, buf.as_mut_ptr(), 8, &mut sym, ptr::null_mut()) };
    ((n == 1).then_some(buf[0] as u8), sym)
}

fn dispatch(mut ev: xlib::XEvent) {
    let Some(x) = x11::x() else { return };
    let input = glut::input();
    // SAFETY: the union's member read is the one the event's type names.
    unsafe {
        match ev.type_ {
            xlib::KeyPress | xlib::KeyRelease => {
                let press = ev.type_ == xlib::KeyPress;
                let (ch, sym) = lookup(x, &mut ev.key);
                let (px, py) = (ev.key.x, ev.key.y);
                glut::set_modifiers(modifiers(ev.key.state));
                match (ch, special_key(sym)) {
                    (Some(c), _) => {
                        if let Some(f) = if press { input.keyboard } else { input.keyboard_up } {
                            f(c, px, py);
                        }
                    }
                    (None, Some(k)) => {
                        if let Some(f) = if press { input.special } else { input.special_up } {
                            f(k, px, py);
                        }
                    }
                    (None, None) => {}
                }
                glut::set_modifiers(0);
            }
            xlib::ButtonPress | xlib::ButtonRelease => {
                let press = ev.type_ == xlib::ButtonPress;
                let b = ev.button.button as c_int;
                let (px, py) = (ev.button.x, ev.button.y);
                if !press && with_win(|_, w| !w.popups.is_empty()).unwrap_or(false) {
                    return release_menu(ev.button.x_root, ev.button.y_root);
                }
                if press
                    && (1..=3).contains(&b)
                    && let Some(menu) = glut::menu_for_button(b - 1)
                {
                    return open_menu(menu, ev.button.x_root, ev.button.y_root, px, py);
                }
                with_win(|_, w| {
                    let bit = 1 << b;
                    if press { w.buttons |= bit } else { w.buttons &= !bit }
                });
                glut::set_modifiers(modifiers(ev.button.state));
                let state = if press { 0 } else { 1 }; // GLUT_DOWN, GLUT_UP
                match b {
                    4 | 5 if input.wheel.is_some() => {
                        if press && let Some(f) = input.wheel {
                            f(0, if b == 4 { 1 } else { -1 }, px, py);
                        }
                    }
                    _ => {
                        if let Some(f) = input.mouse {
                            f(b - 1, state, px, py);
                        }
                    }
                }
                glut::set_modifiers(0);
            }
            xlib::MotionNotify => {
                if with_win(|_, w| !w.popups.is_empty()).unwrap_or(false) {
                    return hover_menu(ev.motion.x_root, ev.motion.y_root);
                }
                let held = with_win(|_, w| w.buttons != 0).unwrap_or(false);
                let f = if held { input.motion } else { input.passive };
                if let Some(f) = f {
                    f(ev.motion.x, ev.motion.y);
                }
            }
            xlib::EnterNotify | xlib::LeaveNotify => {
                if let Some(f) = input.entry {
                    f(c_int::from(ev.type_ == xlib::EnterNotify)); // GLUT_ENTERED 1, GLUT_LEFT 0
                }
            }
            xlib::VisibilityNotify => {
                let covered = ev.visibility.state == xlib::VisibilityFullyObscured;
                if let Some(f) = input.visibility {
                    f(c_int::from(!covered)); // GLUT_VISIBLE 1, GLUT_NOT_VISIBLE 0
                }
                if let Some(f) = input.status {
                    // GLUT_FULLY_RETAINED 1, GLUT_PARTIALLY_RETAINED 2, GLUT_FULLY_COVERED 3.
                    f(match ev.visibility.state {
                        xlib::VisibilityUnobscured => 1,
                        xlib::VisibilityPartiallyObscured => 2,
                        _ => 3,
                    });
                }
            }
            xlib::UnmapNotify => {
                if let Some(f) = input.visibility {
                    f(0);
                }
                if let Some(f) = input.status {
                    f(0); // GLUT_HIDDEN
                }
            }
            xlib::ConfigureNotify => {
                let (w, h) = (ev.configure.width, ev.configure.height);
                let main = with_win(|_, win| win.window == ev.configure.window).unwrap_or(false);
                if main && with_win(|_, win| std::mem::replace(&mut win.size, (w, h)) != (w, h)).unwrap_or(false) {
                    glut::window_resized(w, h);
                }
            }
            xlib::Expose => {
                let is_main = with_win(|_, w| w.window == ev.expose.window).unwrap_or(false);
                if ev.expose.count == 0 {
                    if is_main {
                        glut::post_redisplay();
                    } else {
                        draw_popups();
                    }
                }
            }
            xlib::ClientMessage => {
                let delete = with_win(|_, w| ev.client_message.data.get_long(0) as c_ulong == w.wm_delete);
                if delete == Some(true) {
                    if let Some(f) = input.close {
                        f();
                    }
                    std::process::exit(0);
                }
            }
            _ => {}
        }
    }
}

/// The height of one menu line.
fn line_height(w: &Win) -> c_int {
    // SAFETY: a loaded font's metrics.
    if w.font.is_null() { 14 } else { unsafe { (*w.font).ascent + (*w.font).descent + 4 } }
}

/// Opens `menu` as a popup at (x, y) on the root window, above the others.
fn open_popup(menu: c_int, rx: c_int, ry: c_int) {
    let Some(m) = glut::menu(menu) else { return };
    // SAFETY: the display is open; the popup is a child of the root window.
    with_win(|x, w| unsafe {
        let label = |i: &MenuItem| match i {
            MenuItem::Entry(l, _) => l.clone(),
            MenuItem::Sub(l, _) => format!("{l}  >"),
        };
        let widest = m
            .items
            .iter()
            .map(|i| {
                let l = label(i);
                if w.font.is_null() {
                    6 * l.len() as c_int
                } else {
                    (x.xlib.XTextWidth)(w.font, l.as_ptr().cast(), l.len() as c_int)
                }
            })
            .max()
            .unwrap_or(40);
        let width = widest + 16;
        let height = (line_height(w) * m.items.len() as c_int).max(4);
        let screen = (x.xlib.XDefaultScreen)(w.dpy);
        let root = (x.xlib.XRootWindow)(w.dpy, screen);
        let mut swa: xlib::XSetWindowAttributes = std::mem::zeroed();
        swa.override_redirect = 1;
        swa.background_pixel = 0xC0C0C0;
        swa.border_pixel = 0;
        swa.event_mask = xlib::ExposureMask;
        let window = (x.xlib.XCreateWindow)(
            w.dpy,
            root,
            rx,
            ry,
            width as c_uint,
            height as c_uint,
            1,
            xlib::CopyFromParent,
            xlib::InputOutput as c_uint,
            ptr::null_mut(),
            xlib::CWOverrideRedirect | xlib::CWBackPixel | xlib::CWBorderPixel | xlib::CWEventMask,
            &mut swa,
        );
        (x.xlib.XMapRaised)(w.dpy, window);
        w.popups.push(Popup { window, menu, x: rx, y: ry, width, items: m.items, highlighted: None });
    });
    draw_popups();
}

fn open_menu(menu: c_int, rx: c_int, ry: c_int, wx: c_int, wy: c_int) {
    if let Some(f) = glut::input().menu_status {
        f(1, wx, wy); // GLUT_MENU_IN_USE
    }
    // SAFETY: the display is open; the grab sends the pointer's events to the main window.
    with_win(|x, w| unsafe {
        let mask = (xlib::ButtonPressMask | xlib::ButtonReleaseMask | xlib::PointerMotionMask) as c_uint;
        (x.xlib.XGrabPointer)(
            w.dpy,
            w.window,
            0,
            mask,
            xlib::GrabModeAsync,
            xlib::GrabModeAsync,
            0,
            0,
            xlib::CurrentTime,
        );
    });
    open_popup(menu, rx, ry);
}

/// The popup and entry under the root position (x, y).
fn hit(w: &Win, rx: c_int, ry: c_int) -> Option<(usize, usize)> {
    let h = line_height(w);
    w.popups.iter().enumerate().rev().find_map(|(p, popup)| {
        let (dx, dy) = (rx - popup.x, ry - popup.y);
        let n = popup.items.len() as c_int;
        (dx >= 0 && dx < popup.width && dy >= 0 && dy < h * n).then_some((p, (dy / h) as usize))
    })
}

fn hover_menu(rx: c_int, ry: c_int) {
    let open_sub = with_win(|x, w| {
        let (p, i) = hit(w, rx, ry)?;
        if w.popups[p].highlighted == Some(i) {
            return None;
        }
        // Leaving an entry closes the submenus opened from this popup.
        while w.popups.len() > p + 1 {
            let gone = w.popups.pop().expect("longer than p + 1");
            // SAFETY: the popup window is ours.
            unsafe { (x.xlib.XDestroyWindow)(w.dpy, gone.window) };
        }
        w.popups[p].highlighted = Some(i);
        let h = line_height(w);
        match &w.popups[p].items[i] {
            MenuItem::Sub(_, sub) => Some((*sub, w.popups[p].x + w.popups[p].width, w.popups[p].y + h * i as c_int)),
            MenuItem::Entry(..) => None,
        }
    })
    .flatten();
    if let Some((sub, sx, sy)) = open_sub {
        open_popup(sub, sx, sy);
    }
    draw_popups();
}

fn release_menu(rx: c_int, ry: c_int) {
    let chosen = with_win(|x, w| {
        let pick = hit(w, rx, ry).and_then(|(p, i)| match &w.popups[p].items[i] {
            MenuItem::Entry(_, v) => Some((w.popups[p].menu, *v)),
            MenuItem::Sub(..) => None,
        });
        // SAFETY: the popups are ours; the grab was taken by open_menu.
        unsafe {
            for p in w.popups.drain(..) {
                (x.xlib.XDestroyWindow)(w.dpy, p.window);
            }
            (x.xlib.XUngrabPointer)(w.dpy, xlib::CurrentTime);
            (x.xlib.XFlush)(w.dpy);
        }
        pick
    })
    .flatten();
    if let Some(f) = glut::input().menu_status {
        f(0, rx, ry); // GLUT_MENU_NOT_IN_USE
    }
    if let Some((menu, value)) = chosen {
        glut::choose(menu, value);
    }
}

fn draw_popups() {
    // SAFETY: the popups and their GC are ours; strings are passed with their lengths.
    with_win(|x, w| unsafe {
        let h = line_height(w);
        let ascent = if w.font.is_null() { 10 } else { (*w.font).ascent };
        for p in &w.popups {
            (x.xlib.XClearWindow)(w.dpy, p.window);
            for (i, item) in p.items.iter().enumerate() {
                let y = h * i as c_int;
                let lit = p.highlighted == Some(i);
                if lit {
                    (x.xlib.XSetForeground)(w.dpy, w.popup_gc, 0x000080);
                    (x.xlib.XFillRectangle)(w.dpy, p.window, w.popup_gc, 0, y, p.width as c_uint, h as c_uint);
                }
                (x.xlib.XSetForeground)(w.dpy, w.popup_gc, if lit { 0xFFFFFF } else { 0 });
                let label = match item {
                    MenuItem::Entry(l, _) => l.clone(),
                    MenuItem::Sub(l, _) => format!("{l}  >"),
                };
                (x.xlib.XDrawString)(
                    w.dpy,
                    p.window,
                    w.popup_gc,
                    8,
                    y + 2 + ascent,
                    label.as_ptr().cast(),
                    label.len() as c_int,
                );
            }
        }
        (x.xlib.XFlush)(w.dpy);
    });
}
