//! An off-screen GLUT subset: one window whose framebuffer is a [`Context`], callbacks, and a
//! main loop that draws a chosen frame, writes it to a PNG and exits.
//!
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

struct Timer {
    due_ms: f64,
    seq: u64,
    func: TimerCallback,
    value: c_int,
}

/// GLUT's state apart from the GL context.
struct GlutState {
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
    static CURRENT: RefCell<Option<Context>> = const { RefCell::new(None) };
    static GLUT: RefCell<GlutState> = RefCell::new(GlutState::default());
}

/// Runs `f` on the current context; `R::default()` when there is none or when called from
/// inside another call on it (a GL command without a current context does nothing).
pub fn with_current<R: Default>(f: impl FnOnce(&mut Context) -> R) -> R {
    CURRENT.with(|c| match c.try_borrow_mut() {
        Ok(mut guard) => guard.as_mut().map(f).unwrap_or_default(),
        Err(_) => R::default(),
    })
}

/// Makes `ctx` the current context of this thread (what GLUT does for its window), returning
/// the previous one.
pub fn make_current(ctx: Option<Context>) -> Option<Context> {
    CURRENT.with(|c| c.try_borrow_mut().map(|mut g| std::mem::replace(&mut *g, ctx)).unwrap_or(None))
}

fn with_glut<R: Default>(f: impl FnOnce(&mut GlutState) -> R) -> R {
    GLUT.with(|g| g.try_borrow_mut().map(|mut s| f(&mut s)).unwrap_or_default())
}

/// The window size ILLUM_SIZE asks for, if it is set and well formed.
fn size_override() -> Option<(i32, i32)> {
    let s = std::env::var("ILLUM_SIZE").ok()?;
    let (w, h) = s.split_once(['x', 'X'])?;
    let (w, h): (i32, i32) = (w.trim().parse().ok()?, h.trim().parse().ok()?);
    (w > 0 && h > 0 && w as u32 <= crate::MAX_VIEWPORT_DIM && h as u32 <= crate::MAX_VIEWPORT_DIM).then_some((w, h))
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

/// glutInitWindowSize; non-positive sizes are ignored, as GLUT ignores them.
pub fn init_window_size(width: i32, height: i32) {
    if width > 0 && height > 0 {
        with_glut(|g| g.init_size = (width, height));
    }
}

/// glutInitWindowPosition (remembered for glutGet only).
pub fn init_window_position(x: i32, y: i32) {
    with_glut(|g| g.init_pos = (x, y));
}

/// glutCreateWindow: the first call creates the window's context and makes it current; later
/// calls return new window numbers that share it (one framebuffer only).
pub fn create_window(title: &str) -> i32 {
    let (size, visual, existing) = with_glut(|g| {
        let size = size_override().unwrap_or(g.init_size);
        let m = g.display_mode;
        let visual =
            Visual { double: m & GLUT_DOUBLE != 0, alpha: m & GLUT_ALPHA != 0, stencil: m & GLUT_STENCIL != 0 };
        (size, visual, g.window.as_ref().map(|w| w.n_windows))
    });
    if let Some(n) = existing {
        return with_glut(|g| {
            let w = g.window.as_mut().expect("checked just above");
            w.n_windows = n + 1;
            w.n_windows
        });
    }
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
}

/// glutReshapeWindow: resizes the framebuffer and calls the reshape callback before the next
/// display.
pub fn reshape_window(width: i32, height: i32) {
    if width <= 0 || height <= 0 {
        return;
    }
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

/// glutTimerFunc: `f(value)` after `ms` milliseconds of virtual time.
pub fn timer_func(ms: u32, f: Option<TimerCallback>, value: c_int) {
    if let Some(func) = f {
        with_glut(|g| {
            g.timer_seq += 1;
            let t = Timer { due_ms: g.clock_ms + f64::from(ms), seq: g.timer_seq, func, value };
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
            GLUT_ELAPSED_TIME => g.clock_ms as i32,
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
            0x00C8 | 0x00C9 => crate::MAX_VIEWPORT_DIM as i32,      // GLUT_SCREEN_WIDTH, _HEIGHT
            _ => return None,
        })
    })
}

/// glutSwapBuffers: in a double-buffered window this completes a frame.
pub fn swap_buffers() {
    let double = with_glut(|g| g.display_mode & GLUT_DOUBLE != 0);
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
    with_glut(|g| {
        if g.in_display {
            g.flushed = true;
        }
    });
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
    let (single, flushed) = with_glut(|g| {
        g.in_display = false;
        g.clock_ms += FRAME_MS;
        (g.display_mode & GLUT_DOUBLE == 0, g.flushed)
    });
    if single && flushed {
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
            let i = (0..g.timers.len()).filter(|&i| g.timers[i].due_ms <= g.clock_ms).min_by(|&a, &b| {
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

#[cfg(test)]
mod tests {
    use super::*;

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
