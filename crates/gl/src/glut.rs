//! GLUT: one window whose framebuffer is a [`Context`], callbacks, timers, menus and the main
//! loop, off-screen or on an X display.
//!
//! **On screen** (`DISPLAY` set and `ILLUM_OUTPUT` not): the window is a real X window
//! (capi/glut_x11.rs), frames are shown at glutSwapBuffers (or glFlush in a single-buffered
//! window), and the main loop dispatches the X events to the keyboard, special, mouse, motion,
//! passive-motion, entry, visibility and reshape callbacks, runs timers in real time and the
//! idle callback in between, and opens the menus attached to mouse buttons as freeglut does
//! (the menu callback gets the entry chosen on release). Closing the window exits, as
//! freeglut's default GLUT_ACTION_EXIT does.
//!
//! **Off screen** (otherwise):
//! The current context is per thread, as a GL context is current on one thread; GLUT makes the
//! window's context current on the thread that creates it. `glutMainLoop` calls the reshape
//! callback (or sets the viewport to the window), then display; a frame is complete at
//! `glutSwapBuffers` in a double-buffered window, or at the end of a display callback that
//! called glFlush or glFinish in a single-buffered one. When frame N (the environment variable
//! `ILLUM_FRAME`, default 1) is complete it is written to the PNG named by `ILLUM_OUTPUT`
//! (default: the window title with every character other than letters, digits, `.`, `_` and
//! `-` replaced by `_`, plus `.png`, in the current folder) and the process exits with status 0.
//! Between frames the loop fires timers and calls the idle callback; time is virtual (it starts
//! at 0 and advances 1000/60 ms per displayed frame, or jumps to the next timer when nothing
//! else is pending), so animations are reproducible. `ILLUM_SIZE=WxH` overrides the window size
//! the program asks for.

use std::cell::RefCell;
use std::ffi::c_int;
use std::path::PathBuf;

use illum_core::Image;
use illum_imageio::Transfer;

use crate::{Context, Visual};

/// A GLUT callback without arguments (display, idle).
pub type VoidCallback = extern "C" fn();
/// The reshape callback: width and height.
pub type ReshapeCallback = extern "C" fn(c_int, c_int);
/// A timer callback: the value given to glutTimerFunc.
pub type TimerCallback = extern "C" fn(c_int);

/// GLUT_DOUBLE.
pub const GLUT_DOUBLE: u32 = 0x0002;
/// glutInitDisplayMode's GLUT_ALPHA: an alpha buffer.
pub const GLUT_ALPHA: u32 = 0x0008;
/// glutInitDisplayMode's GLUT_STENCIL: a stencil buffer.
pub const GLUT_STENCIL: u32 = 0x0020;
/// GLUT_WINDOW_WIDTH.
pub const GLUT_WINDOW_WIDTH: u32 = 0x0066;
/// GLUT_WINDOW_HEIGHT.
pub const GLUT_WINDOW_HEIGHT: u32 = 0x0067;
/// GLUT_ELAPSED_TIME.
pub const GLUT_ELAPSED_TIME: u32 = 0x02BC;

/// The virtual time one displayed frame takes.
const FRAME_MS: f64 = 1000.0 / 60.0;
/// Idle calls without a redisplay after which the loop gives up waiting for a frame.
const MAX_IDLE_CALLS: u32 = 100_000;
/// GLUT's default window size.
const DEFAULT_SIZE: (i32, i32) = (300, 300);
/// The most pixels a window may have: the CLI's limit for an image (`--size`), 8192².
pub const MAX_WINDOW_PIXELS: u64 = 1 << 26;

/// A keyboard callback: the key's character and the pointer's position.
pub type KeyCallback = extern "C" fn(u8, c_int, c_int);
/// A special-key callback, a motion callback with the state (or button) first, and the like.
pub type SpecialCallback = extern "C" fn(c_int, c_int, c_int);
/// The mouse callback: button, state, x, y.
pub type MouseCallback = extern "C" fn(c_int, c_int, c_int, c_int);
/// Motion and passive motion: x, y.
pub type MotionCallback = extern "C" fn(c_int, c_int);
/// Entry, visibility, window status, menu choices: one value.
pub type StateCallback = extern "C" fn(c_int);

/// The input callbacks (only an on-screen window calls them).
#[derive(Clone, Copy, Default)]
pub struct Input {
    /// glutKeyboardFunc.
    pub keyboard: Option<KeyCallback>,
    /// glutKeyboardUpFunc.
    pub keyboard_up: Option<KeyCallback>,
    /// glutSpecialFunc.
    pub special: Option<SpecialCallback>,
    /// glutSpecialUpFunc.
    pub special_up: Option<SpecialCallback>,
    /// glutMouseFunc.
    pub mouse: Option<MouseCallback>,
    /// glutMouseWheelFunc.
    pub wheel: Option<MouseCallback>,
    /// glutMotionFunc.
    pub motion: Option<MotionCallback>,
    /// glutPassiveMotionFunc.
    pub passive: Option<MotionCallback>,
    /// glutEntryFunc.
    pub entry: Option<StateCallback>,
    /// glutVisibilityFunc.
    pub visibility: Option<StateCallback>,
    /// glutWindowStatusFunc.
    pub status: Option<StateCallback>,
    /// glutCloseFunc / glutWMCloseFunc.
    pub close: Option<VoidCallback>,
    /// glutMenuStatusFunc: status, x, y.
    pub menu_status: Option<SpecialCallback>,
}

/// One entry of a menu.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MenuItem {
    /// glutAddMenuEntry: a label and the value the menu callback gets.
    Entry(String, c_int),
    /// glutAddSubMenu: a label and a menu number.
    Sub(String, c_int),
}

/// A menu (glutCreateMenu).
#[derive(Clone)]
pub struct Menu {
    /// The menu callback.
    pub callback: Option<StateCallback>,
    /// The entries, top first.
    pub items: Vec<MenuItem>,
}

/// Opens a window: title, position, size. An error names why it cannot.
pub type CreateWindow = fn(&str, (i32, i32), (i32, i32)) -> Result<(), String>;

/// What an on-screen window system does for GLUT (capi/glut_x11.rs registers it).
pub struct Screen {
    /// Opens the window ([`CreateWindow`]).
    pub create: CreateWindow,
    /// Shows the current context's front buffer.
    pub present: fn(),
    /// Runs the event loop; returns after glutLeaveMainLoop.
    pub main_loop: fn(),
    /// One round of the event loop (glutMainLoopEvent).
    pub main_loop_event: fn(),
    /// Window requests: title, size, position, full screen, show, hide, iconify, pointer warp.
    pub request: fn(Request),
    /// The screen's size in pixels.
    pub screen_size: fn() -> (i32, i32),
}

/// A change an on-screen window is asked for.
#[derive(Clone, Debug, PartialEq)]
pub enum Request {
    /// glutSetWindowTitle.
    Title(String),
    /// glutReshapeWindow.
    Resize(i32, i32),
    /// glutPositionWindow.
    Move(i32, i32),
    /// glutFullScreen.
    FullScreen,
    /// glutShowWindow.
    Show,
    /// glutHideWindow.
    Hide,
    /// glutIconifyWindow.
    Iconify,
    /// glutWarpPointer.
    Warp(i32, i32),
    /// glutDestroyWindow.
    Destroy,
}

static SCREEN: std::sync::OnceLock<Screen> = std::sync::OnceLock::new();

/// Registers the on-screen window system (once).
pub fn register_screen(screen: Screen) {
    let _ = SCREEN.set(screen);
}

/// The on-screen window system, when windows are real: `DISPLAY` set, `ILLUM_OUTPUT` not.
fn screen() -> Option<&'static Screen> {
    let wanted = std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty())
        && std::env::var_os("ILLUM_OUTPUT").is_none_or(|o| o.is_empty());
    if wanted { SCREEN.get() } else { None }
}

struct Timer {
    due_ms: f64,
    seq: u64,
    func: TimerCallback,
    value: c_int,
}

/// GLUT's state apart from the GL context.
struct GlutState {
    input: Input,
    menus: Vec<Option<Menu>>,
    current_menu: c_int,
    /// The menu attached to the left, middle and right buttons (0: none).
    attached: [c_int; 3],
    modifiers: c_int,
    /// Whether the window is a real one (see [`screen`]).
    on_screen: bool,
    /// When glutInit or the first window came (on-screen time is real).
    start: Option<std::time::Instant>,
    display_mode: u32,
    init_size: (i32, i32),
    init_pos: (i32, i32),
    window: Option<Window>,
    display: Option<VoidCallback>,
    reshape: Option<ReshapeCallback>,
    idle: Option<VoidCallback>,
    timers: Vec<Timer>,
    timer_seq: u64,
    redisplay: bool,
    leave: bool,
    in_display: bool,
    flushed: bool,
    frames_done: u32,
    captured: Option<Image>,
    clock_ms: f64,
}

struct Window {
    title: String,
    width: i32,
    height: i32,
    n_windows: i32,
    reshape_pending: bool,
}

impl Default for GlutState {
    fn default() -> GlutState {
        GlutState {
            input: Input::default(),
            menus: Vec::new(),
            current_menu: 0,
            attached: [0; 3],
            modifiers: 0,
            on_screen: false,
            start: None,
            display_mode: 0,
            init_size: DEFAULT_SIZE,
            init_pos: (-1, -1),
            window: None,
            display: None,
            reshape: None,
            idle: None,
            timers: Vec::new(),
            timer_seq: 0,
            redisplay: false,
            leave: false,
            in_display: false,
            flushed: false,
            frames_done: 0,
            captured: None,
            clock_ms: 0.0,
        }
    }
}

thread_local! {
    static GLUT: RefCell<GlutState> = RefCell::new(GlutState::default());
}

pub use crate::current::{make_current, with_current};

fn with_glut<R: Default>(f: impl FnOnce(&mut GlutState) -> R) -> R {
    GLUT.try_with(|g| g.try_borrow_mut().map(|mut s| f(&mut s)).unwrap_or_default()).unwrap_or_default()
}

/// Checks a window size against GL_MAX_VIEWPORT_DIMS and [`MAX_WINDOW_PIXELS`] (issue 28:
/// glutInitWindowSize(100000, 100000) used to allocate 16384² pixels).
///
/// # Errors
/// A message naming the size and the limit it passes.
pub fn check_window_size(width: i64, height: i64) -> Result<(u32, u32), String> {
    let max = i64::from(crate::MAX_VIEWPORT_DIM);
    if width < 1 || height < 1 {
        return Err(format!("the window size {width}x{height} is not positive"));
    }
    if width > max || height > max {
        return Err(format!("the window size {width}x{height} exceeds GL_MAX_VIEWPORT_DIMS ({max}x{max})"));
    }
    if (width * height) as u64 > MAX_WINDOW_PIXELS {
        return Err(format!(
            "the window size {width}x{height} has {} pixels, more than the limit of {MAX_WINDOW_PIXELS}",
            width * height
        ));
    }
    Ok((width as u32, height as u32))
}

/// The window size ILLUM_SIZE asks for: `None` when unset or empty.
///
/// # Errors
/// A message for a malformed or over-large value.
pub fn size_override() -> Result<Option<(u32, u32)>, String> {
    let Some(s) = std::env::var_os("ILLUM_SIZE").filter(|s| !s.is_empty()) else { return Ok(None) };
    let s = s.to_string_lossy();
    let parsed = s
        .split_once(['x', 'X'])
        .and_then(|(w, h)| Some((w.trim().parse::<i64>().ok()?, h.trim().parse::<i64>().ok()?)));
    let Some((w, h)) = parsed else {
        return Err(format!("ILLUM_SIZE={s:?} is not WIDTHxHEIGHT (e.g. 640x480)"));
    };
    check_window_size(w, h).map(Some).map_err(|e| format!("ILLUM_SIZE={s}: {e}"))
}

/// The frame to write, from ILLUM_FRAME (1 when unset or not a positive number).
fn target_frame() -> u32 {
    std::env::var("ILLUM_FRAME").ok().and_then(|s| s.trim().parse().ok()).filter(|&n| n >= 1).unwrap_or(1)
}

/// The file name a window title gives: letters, digits, `.`, `_` and `-` kept, everything else
/// `_`, `.png` appended; "illum.png" for an empty title.
#[must_use]
pub fn output_name(title: &str) -> String {
    let stem: String = title
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') { c } else { '_' })
        .collect();
    if stem.is_empty() { "illum.png".to_owned() } else { format!("{stem}.png") }
}

fn output_path(title: &str) -> PathBuf {
    match std::env::var_os("ILLUM_OUTPUT") {
        Some(p) if !p.is_empty() => PathBuf::from(p),
        _ => PathBuf::from(output_name(title)),
    }
}

/// glutInitDisplayMode.
pub fn init_display_mode(mode: u32) {
    with_glut(|g| g.display_mode = mode);
}

/// glutInitWindowSize; non-positive sizes are ignored, as GLUT ignores them (a size over the
/// limits is refused when the window is created).
pub fn init_window_size(width: i32, height: i32) {
    if width > 0 && height > 0 {
        with_glut(|g| g.init_size = (width, height));
    }
}

/// glutInit: the clock of GLUT_ELAPSED_TIME starts.
pub fn init() {
    with_glut(|g| {
        g.start.get_or_insert_with(std::time::Instant::now);
    });
}

/// glutInitWindowPosition (remembered for glutGet only).
pub fn init_window_position(x: i32, y: i32) {
    with_glut(|g| g.init_pos = (x, y));
}

/// glutCreateWindow: the first call creates the window's context and makes it current (and, on
/// screen, the X window); later calls return new window numbers that share it (one framebuffer
/// only, said on stderr). A size over the limits ([`check_window_size`], or a bad ILLUM_SIZE)
/// ends the program with status 1 and a message, as freeglut ends it for a fatal error.
pub fn create_window(title: &str) -> i32 {
    let (init, visual, existing) = with_glut(|g| {
        let m = g.display_mode;
        let visual =
            Visual { double: m & GLUT_DOUBLE != 0, alpha: m & GLUT_ALPHA != 0, stencil: m & GLUT_STENCIL != 0 };
        (g.init_size, visual, g.window.as_ref().map(|w| w.n_windows))
    });
    if let Some(n) = existing {
        if with_glut(|g| g.on_screen) {
            eprintln!("illum-gl: glutCreateWindow: illum's GLUT shows one window; window {} shares it", n + 1);
        }
        return with_glut(|g| {
            let w = g.window.as_mut().expect("checked just above");
            w.n_windows = n + 1;
            w.n_windows
        });
    }
    let size = match size_override().and_then(|o| o.map_or_else(|| check_window_size(init.0.into(), init.1.into()), Ok))
    {
        Ok((w, h)) => (w as i32, h as i32),
        Err(e) => {
            eprintln!("illum-gl: glutCreateWindow: {e}");
            std::process::exit(1);
        }
    };
    let screen = screen();
    if let Some(s) = screen {
        let pos = with_glut(|g| g.init_pos);
        if let Err(e) = (s.create)(title, pos, size) {
            eprintln!("illum-gl: glutCreateWindow: {e}");
            std::process::exit(1);
        }
    }
    with_glut(|g| {
        g.on_screen = screen.is_some();
        g.start.get_or_insert_with(std::time::Instant::now);
    });
    make_current(Some(Context::with_visual(size.0 as u32, size.1 as u32, visual)));
    with_glut(|g| {
        g.window = Some(Window {
            title: title.to_owned(),
            width: size.0,
            height: size.1,
            n_windows: 1,
            reshape_pending: true,
        });
        g.redisplay = true;
    });
    1
}

/// glutSetWindowTitle: also changes the default output file name.
pub fn set_window_title(title: &str) {
    with_glut(|g| {
        if let Some(w) = g.window.as_mut() {
            w.title = title.to_owned();
        }
    });
    request(Request::Title(title.to_owned()));
}

/// Passes a window request to the on-screen window (nothing off screen); true if there is one.
fn request(r: Request) -> bool {
    if !with_glut(|g| g.on_screen && g.window.is_some()) {
        return false;
    }
    match SCREEN.get() {
        Some(s) => {
            (s.request)(r);
            true
        }
        None => false,
    }
}

/// glutPositionWindow, glutFullScreen, glutShowWindow, glutHideWindow, glutIconifyWindow,
/// glutWarpPointer and glutDestroyWindow: carried out on screen; off screen there is nothing
/// to move or show.
pub fn window_request(r: Request) {
    request(r);
}

/// glutReshapeWindow: resizes the framebuffer and calls the reshape callback before the next
/// display.
pub fn reshape_window(width: i32, height: i32) {
    if width <= 0 || height <= 0 {
        return;
    }
    if let Err(e) = check_window_size(width.into(), height.into()) {
        eprintln!("illum-gl: glutReshapeWindow: {e}; the window keeps its size");
        return;
    }
    // On screen the window system resizes the window, and its ConfigureNotify resizes the
    // framebuffer (window_resized).
    if request(Request::Resize(width, height)) {
        return;
    }
    window_resized(width, height);
}

/// The window now has this size (glutReshapeWindow off screen, a ConfigureNotify on screen):
/// the framebuffer follows and the reshape callback runs before the next display.
pub fn window_resized(width: i32, height: i32) {
    let changed = with_glut(|g| match g.window.as_mut() {
        Some(w) if (w.width, w.height) != (width, height) => {
            (w.width, w.height) = (width, height);
            w.reshape_pending = true;
            g.redisplay = true;
            true
        }
        _ => false,
    });
    if changed {
        with_current(|c| c.resize(width as u32, height as u32));
    }
}

/// glutDisplayFunc.
pub fn display_func(f: Option<VoidCallback>) {
    with_glut(|g| g.display = f);
}

/// glutReshapeFunc.
pub fn reshape_func(f: Option<ReshapeCallback>) {
    with_glut(|g| g.reshape = f);
}

/// glutIdleFunc.
pub fn idle_func(f: Option<VoidCallback>) {
    with_glut(|g| g.idle = f);
}

/// The time GLUT_ELAPSED_TIME and timers count in, in ms: real on screen, virtual off screen.
fn now_ms(g: &GlutState) -> f64 {
    match g.start {
        Some(t) if g.on_screen => t.elapsed().as_secs_f64() * 1000.0,
        _ => g.clock_ms,
    }
}

/// glutTimerFunc: `f(value)` after `ms` milliseconds (real time on screen, virtual off screen).
pub fn timer_func(ms: u32, f: Option<TimerCallback>, value: c_int) {
    if let Some(func) = f {
        with_glut(|g| {
            g.timer_seq += 1;
            let t = Timer { due_ms: now_ms(g) + f64::from(ms), seq: g.timer_seq, func, value };
            g.timers.push(t);
        });
    }
}

/// glutPostRedisplay.
pub fn post_redisplay() {
    with_glut(|g| g.redisplay = true);
}

/// glutLeaveMainLoop (freeglut): glutMainLoop returns once the current callback has returned.
pub fn leave_main_loop() {
    with_glut(|g| g.leave = true);
}

/// glutGet for the window's size, position, display mode and the elapsed (virtual) time; other
/// queries give 0 (`None` here).
#[must_use]
pub fn get(what: u32) -> Option<i32> {
    with_glut(|g| {
        let win = g.window.as_ref();
        Some(match what {
            GLUT_WINDOW_WIDTH => win.map_or(0, |w| w.width),
            GLUT_WINDOW_HEIGHT => win.map_or(0, |w| w.height),
            GLUT_ELAPSED_TIME => now_ms(g) as i32,
            0x0064 | 0x0065 => 0,                                   // GLUT_WINDOW_X, _Y
            0x01F4 => g.init_pos.0,                                 // GLUT_INIT_WINDOW_X
            0x01F5 => g.init_pos.1,                                 // GLUT_INIT_WINDOW_Y
            0x01F6 => g.init_size.0,                                // GLUT_INIT_WINDOW_WIDTH
            0x01F7 => g.init_size.1,                                // GLUT_INIT_WINDOW_HEIGHT
            0x01F8 => g.display_mode as i32,                        // GLUT_INIT_DISPLAY_MODE
            0x0073 => i32::from(g.display_mode & GLUT_DOUBLE != 0), // GLUT_WINDOW_DOUBLEBUFFER
            0x0074 => 1,                                            // GLUT_WINDOW_RGBA
            0x006A => 24,                                           // GLUT_WINDOW_DEPTH_SIZE
            0x0068 => 24,                                           // GLUT_WINDOW_BUFFER_SIZE
            0x0190 => 1,                                            // GLUT_DISPLAY_MODE_POSSIBLE
            0x00C8 | 0x00C9 if g.on_screen => {
                let (w, h) = SCREEN.get().map_or((0, 0), |s| (s.screen_size)());
                if what == 0x00C8 { w } else { h }
            }
            0x00C8 | 0x00C9 => crate::MAX_VIEWPORT_DIM as i32, // GLUT_SCREEN_WIDTH, _HEIGHT
            _ => return None,
        })
    })
}

/// glutSwapBuffers: in a double-buffered window this completes a frame.
pub fn swap_buffers() {
    let (double, on_screen) = with_glut(|g| (g.display_mode & GLUT_DOUBLE != 0, g.on_screen));
    if on_screen {
        with_current(Context::swap_buffers);
        present();
        return;
    }
    if double {
        frame_completed();
    } else {
        with_current(Context::flush);
        notice_flush();
    }
}

/// Called by glFlush and glFinish: in a single-buffered window, a display callback that flushes
/// completes a frame when it returns.
pub fn notice_flush() {
    let on_screen = with_glut(|g| {
        if g.in_display {
            g.flushed = true;
        }
        g.on_screen
    });
    // On screen a front buffer drawn into is shown at each flush.
    if on_screen && with_current(|c| c.draws_front()) {
        present();
    }
}

fn present() {
    if let Some(s) = SCREEN.get() {
        (s.present)();
    }
}

fn frame_completed() {
    let (done, target) = with_glut(|g| {
        g.frames_done += 1;
        (g.frames_done, target_frame())
    });
    if done == target {
        let image = with_current(|c| Some(c.image()));
        with_glut(|g| g.captured = image);
    }
}

/// Writes the captured frame (or, with `fallback`, the current framebuffer) and reports a
/// failure on stderr; the process's exit status tells a caller whether it worked.
fn write_frame(fallback: bool) -> bool {
    let (captured, title) =
        with_glut(|g| (g.captured.take(), g.window.as_ref().map(|w| w.title.clone()).unwrap_or_default()));
    let image = match captured {
        Some(i) => i,
        None if fallback => match with_current(|c| Some(c.image())) {
            Some(i) => i,
            None => return false,
        },
        None => return false,
    };
    let path = output_path(&title);
    match illum_imageio::save(&image, &path, Transfer::Identity) {
        Ok(()) => true,
        Err(e) => {
            eprintln!("illum-gl: {e}");
            std::process::exit(1);
        }
    }
}

fn call_display() {
    let (display, reshape, size) = with_glut(|g| {
        g.redisplay = false;
        let reshape = g.window.as_mut().and_then(|w| {
            let pending = std::mem::replace(&mut w.reshape_pending, false);
            pending.then_some((w.width, w.height))
        });
        (g.display, g.reshape, reshape)
    });
    if let Some((w, h)) = size {
        match reshape {
            Some(f) => f(w, h),
            None => with_current(|c| c.viewport(0, 0, w, h)),
        }
    }
    with_glut(|g| {
        g.in_display = true;
        g.flushed = false;
    });
    if let Some(f) = display {
        f();
    }
    let (single, flushed, on_screen) = with_glut(|g| {
        g.in_display = false;
        g.clock_ms += FRAME_MS;
        (g.display_mode & GLUT_DOUBLE == 0, g.flushed, g.on_screen)
    });
    if single && flushed && !on_screen {
        frame_completed();
    }
}

/// After a callback: writes and exits when the frame is done; true if the loop must return
/// (glutLeaveMainLoop).
fn after_callback() -> bool {
    let (captured, leave) = with_glut(|g| (g.captured.is_some(), g.leave));
    if captured {
        write_frame(false);
        if !leave {
            std::process::exit(0);
        }
    }
    leave
}

/// Fires the timers due at the current virtual time, earliest first; true if any fired.
fn fire_due_timers() -> bool {
    let mut fired = false;
    loop {
        let next = with_glut(|g| {
            let now = now_ms(g);
            let i = (0..g.timers.len()).filter(|&i| g.timers[i].due_ms <= now).min_by(|&a, &b| {
                g.timers[a].due_ms.total_cmp(&g.timers[b].due_ms).then(g.timers[a].seq.cmp(&g.timers[b].seq))
            })?;
            let t = g.timers.remove(i);
            Some((t.func, t.value))
        });
        match next {
            Some((f, v)) => {
                f(v);
                fired = true;
            }
            None => return fired,
        }
    }
}

/// glutMainLoopEvent (freeglut): one round of the main loop.
pub fn main_loop_event() {
    if with_glut(|g| g.on_screen)
        && let Some(s) = SCREEN.get()
    {
        return (s.main_loop_event)();
    }
    if with_glut(|g| g.redisplay) {
        call_display();
    }
    after_callback();
}

/// glutMainLoop: reshape, display, and the frames that follow until frame N is complete; then
/// writes it and exits the process. Returns only after glutLeaveMainLoop.
pub fn main_loop() {
    if with_glut(|g| g.window.is_none()) {
        eprintln!("illum-gl: glutMainLoop called without a window");
        std::process::exit(1);
    }
    if with_glut(|g| g.on_screen)
        && let Some(s) = SCREEN.get()
    {
        return (s.main_loop)();
    }
    let mut idle_calls = 0u32;
    loop {
        if with_glut(|g| g.redisplay) {
            call_display();
            idle_calls = 0;
            if after_callback() {
                return;
            }
            continue;
        }
        if fire_due_timers() {
            if after_callback() {
                return;
            }
            continue;
        }
        let idle = with_glut(|g| g.idle);
        if let Some(f) = idle.filter(|_| idle_calls < MAX_IDLE_CALLS) {
            f();
            idle_calls += 1;
            if after_callback() {
                return;
            }
            continue;
        }
        let next_timer = with_glut(|g| g.timers.iter().map(|t| t.due_ms).min_by(f64::total_cmp));
        if let Some(due) = next_timer {
            with_glut(|g| g.clock_ms = g.clock_ms.max(due));
            idle_calls = 0;
            continue;
        }
        // Nothing will ever draw frame N: write the last one drawn.
        let done = with_glut(|g| g.frames_done);
        eprintln!(
            "illum-gl: the program completed {done} frame(s), fewer than the {} asked for; writing the last one drawn",
            target_frame()
        );
        let ok = write_frame(true);
        std::process::exit(if ok { 0 } else { 1 });
    }
}

// What the on-screen window system's event loop uses (capi/glut_x11.rs).

/// The input callbacks.
#[must_use]
pub fn input() -> Input {
    with_glut(|g| g.input)
}

/// Changes the input callbacks.
pub fn set_input(f: impl FnOnce(&mut Input)) {
    with_glut(|g| f(&mut g.input));
}

/// The modifiers glutGetModifiers reports while an input callback runs.
pub fn set_modifiers(m: c_int) {
    with_glut(|g| g.modifiers = m);
}

/// glutGetModifiers.
#[must_use]
pub fn get_modifiers() -> c_int {
    with_glut(|g| g.modifiers)
}

/// The window's title and size.
#[must_use]
pub fn window_state() -> Option<(String, i32, i32)> {
    with_glut(|g| g.window.as_ref().map(|w| (w.title.clone(), w.width, w.height)))
}

/// Calls reshape (if pending) and display when a redisplay was posted; true if it did.
pub fn display_if_posted() -> bool {
    if with_glut(|g| g.redisplay) {
        call_display();
        return true;
    }
    false
}

/// Fires the timers that are due; true if any fired.
pub fn fire_timers() -> bool {
    fire_due_timers()
}

/// Milliseconds until the next timer is due (`None`: no timer).
#[must_use]
pub fn next_timer_ms() -> Option<f64> {
    with_glut(|g| {
        let now = now_ms(g);
        g.timers.iter().map(|t| (t.due_ms - now).max(0.0)).min_by(f64::total_cmp)
    })
}

/// The idle callback.
#[must_use]
pub fn idle() -> Option<VoidCallback> {
    with_glut(|g| g.idle)
}

/// Whether glutLeaveMainLoop was called (and clears it).
pub fn take_leave() -> bool {
    with_glut(|g| std::mem::take(&mut g.leave))
}

/// glutCreateMenu: a new menu, made current; its number.
pub fn create_menu(callback: Option<StateCallback>) -> c_int {
    with_glut(|g| {
        g.menus.push(Some(Menu { callback, items: Vec::new() }));
        g.current_menu = g.menus.len() as c_int;
        g.current_menu
    })
}

/// glutDestroyMenu.
pub fn destroy_menu(menu: c_int) {
    with_glut(|g| {
        if let Some(m) = g.menus.get_mut((menu - 1) as usize) {
            *m = None;
        }
        if g.current_menu == menu {
            g.current_menu = 0;
        }
        for a in &mut g.attached {
            if *a == menu {
                *a = 0;
            }
        }
    });
}

/// glutSetMenu.
pub fn set_menu(menu: c_int) {
    with_glut(|g| {
        if g.menus.get((menu - 1) as usize).is_some_and(Option::is_some) {
            g.current_menu = menu;
        }
    });
}

/// glutGetMenu.
#[must_use]
pub fn get_menu() -> c_int {
    with_glut(|g| g.current_menu)
}

/// Edits the current menu's entries (glutAddMenuEntry, glutAddSubMenu, glutChangeTo…,
/// glutRemoveMenuItem).
pub fn edit_menu(f: impl FnOnce(&mut Vec<MenuItem>)) {
    with_glut(|g| {
        let i = (g.current_menu - 1) as usize;
        if let Some(Some(m)) = g.menus.get_mut(i) {
            f(&mut m.items);
        }
    });
}

/// glutAttachMenu / glutDetachMenu: the current menu (or none) for a button (0, 1, 2).
pub fn attach_menu(button: c_int, attach: bool) {
    with_glut(|g| {
        let current = g.current_menu;
        if let Some(a) = g.attached.get_mut(button as usize) {
            *a = if attach { current } else { 0 };
        }
    });
}

/// The menu attached to a button.
#[must_use]
pub fn menu_for_button(button: c_int) -> Option<c_int> {
    with_glut(|g| g.attached.get(button as usize).copied().filter(|&m| m != 0))
}

/// A menu by number.
#[must_use]
pub fn menu(menu: c_int) -> Option<Menu> {
    with_glut(|g| g.menus.get((menu.max(1) - 1) as usize).cloned().flatten())
}

/// An entry of `menu` was chosen: its callback runs with `menu` current (as in freeglut).
pub fn choose(menu_id: c_int, value: c_int) {
    let callback = with_glut(|g| {
        g.current_menu = menu_id;
        g.menus.get((menu_id - 1) as usize).and_then(|m| m.as_ref().and_then(|m| m.callback))
    });
    if let Some(f) = callback {
        f(value);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_sizes_over_the_limits_are_refused_with_the_limit() {
        assert_eq!(check_window_size(640, 480), Ok((640, 480)));
        assert_eq!(check_window_size(16384, 4096), Ok((16384, 4096)));
        let e = check_window_size(100_000, 100_000).expect_err("too wide");
        assert!(e.contains("100000x100000") && e.contains("16384"), "{e}");
        let e = check_window_size(16384, 16384).expect_err("too many pixels");
        assert!(e.contains("268435456") && e.contains("67108864"), "{e}");
        assert!(check_window_size(0, 5).is_err());
    }

    #[test]
    fn menus_keep_their_entries_and_buttons() {
        std::thread::spawn(|| {
            extern "C" fn chosen(_v: c_int) {}
            let m = create_menu(Some(chosen));
            edit_menu(|items| items.push(MenuItem::Entry("Red".into(), 1)));
            let sub = create_menu(None);
            set_menu(m);
            edit_menu(|items| items.push(MenuItem::Sub("More".into(), sub)));
            attach_menu(2, true);
            assert_eq!(menu_for_button(2), Some(m));
            assert_eq!(menu(m).expect("exists").items.len(), 2);
            destroy_menu(m);
            assert_eq!(menu_for_button(2), None);
        })
        .join()
        .expect("the thread does not panic");
    }

    #[test]
    fn titles_become_file_names() {
        assert_eq!(output_name("sphere.c: flat shading"), "sphere.c__flat_shading.png");
        assert_eq!(output_name(""), "illum.png");
        assert_eq!(output_name("a/b\\c"), "a_b_c.png");
    }

    #[test]
    fn without_a_window_gl_commands_do_nothing() {
        std::thread::spawn(|| {
            assert_eq!(with_current(|c| c.width()), 0);
            assert_eq!(get(GLUT_WINDOW_WIDTH), Some(0));
        })
        .join()
        .expect("the thread does not panic");
    }

    #[test]
    fn a_window_makes_a_current_context_of_its_size() {
        std::thread::spawn(|| {
            init_display_mode(GLUT_DOUBLE);
            init_window_size(40, 30);
            assert_eq!(create_window("t"), 1);
            assert_eq!(create_window("u"), 2);
            assert_eq!(get(GLUT_WINDOW_WIDTH), Some(40));
            assert_eq!(with_current(|c| (c.width(), c.height())), (40, 30));
        })
        .join()
        .expect("the thread does not panic");
    }
}
