//! The GLUT entry points: window, callbacks and menus over [`crate::glut`] (on screen through
//! [`super::glut_x11`]), the solids of [`crate::shapes`], and documented no-ops for what is not
//! implemented (cursor shapes, overlays, fonts: text is not drawn).

use std::ffi::{CStr, c_char, c_int, c_uchar, c_void};

use crate::glut::{
    self, KeyCallback, MenuItem, MotionCallback, MouseCallback, Request, ReshapeCallback, SpecialCallback,
    StateCallback, TimerCallback, VoidCallback, with_current,
};
use crate::shapes;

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

/// A C string argument as text; empty for NULL.
///
/// # Safety
/// `s` is NULL or points to a NUL-terminated string.
unsafe fn text(s: *const c_char) -> String {
    if s.is_null() {
        return String::new();
    }
    // SAFETY: `s` is non-null and NUL-terminated by this function's contract.
    unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned()
}

entry! {
    /// glutInitDisplayMode.
    fn glutInitDisplayMode(mode: u32) { glut::init_display_mode(mode) }
    /// glutInitWindowSize.
    fn glutInitWindowSize(w: c_int, h: c_int) { glut::init_window_size(w, h) }
    /// glutInitWindowPosition.
    fn glutInitWindowPosition(x: c_int, y: c_int) { glut::init_window_position(x, y) }
    /// glutDisplayFunc.
    fn glutDisplayFunc(f: Option<VoidCallback>) { glut::display_func(f) }
    /// glutReshapeFunc.
    fn glutReshapeFunc(f: Option<ReshapeCallback>) { glut::reshape_func(f) }
    /// glutIdleFunc.
    fn glutIdleFunc(f: Option<VoidCallback>) { glut::idle_func(f) }
    /// glutTimerFunc (virtual time).
    fn glutTimerFunc(ms: u32, f: Option<TimerCallback>, value: c_int) { glut::timer_func(ms, f, value) }
    /// glutKeyboardFunc (called on screen).
    fn glutKeyboardFunc(f: Option<KeyCallback>) { glut::set_input(|i| i.keyboard = f) }
    /// glutKeyboardUpFunc.
    fn glutKeyboardUpFunc(f: Option<KeyCallback>) { glut::set_input(|i| i.keyboard_up = f) }
    /// glutSpecialFunc.
    fn glutSpecialFunc(f: Option<SpecialCallback>) { glut::set_input(|i| i.special = f) }
    /// glutSpecialUpFunc.
    fn glutSpecialUpFunc(f: Option<SpecialCallback>) { glut::set_input(|i| i.special_up = f) }
    /// glutMouseFunc.
    fn glutMouseFunc(f: Option<MouseCallback>) { glut::set_input(|i| i.mouse = f) }
    /// glutMouseWheelFunc (freeglut).
    fn glutMouseWheelFunc(f: Option<MouseCallback>) { glut::set_input(|i| i.wheel = f) }
    /// glutMotionFunc.
    fn glutMotionFunc(f: Option<MotionCallback>) { glut::set_input(|i| i.motion = f) }
    /// glutPassiveMotionFunc.
    fn glutPassiveMotionFunc(f: Option<MotionCallback>) { glut::set_input(|i| i.passive = f) }
    /// glutEntryFunc.
    fn glutEntryFunc(f: Option<StateCallback>) { glut::set_input(|i| i.entry = f) }
    /// glutVisibilityFunc.
    fn glutVisibilityFunc(f: Option<StateCallback>) { glut::set_input(|i| i.visibility = f) }
    /// glutWindowStatusFunc.
    fn glutWindowStatusFunc(f: Option<StateCallback>) { glut::set_input(|i| i.status = f) }
    /// glutCloseFunc (freeglut).
    fn glutCloseFunc(f: Option<VoidCallback>) { glut::set_input(|i| i.close = f) }
    /// glutWMCloseFunc (freeglut).
    fn glutWMCloseFunc(f: Option<VoidCallback>) { glut::set_input(|i| i.close = f) }
    /// glutMenuStatusFunc.
    fn glutMenuStatusFunc(f: Option<SpecialCallback>) { glut::set_input(|i| i.menu_status = f) }
    /// glutMenuStateFunc (GLUT 3.7's, without the position).
    fn glutMenuStateFunc(f: Option<StateCallback>) { menu_state_func(f) }
    /// glutMainLoop: see [`crate::glut::main_loop`].
    fn glutMainLoop() { glut::main_loop() }
    /// glutMainLoopEvent (freeglut).
    fn glutMainLoopEvent() { glut::main_loop_event() }
    /// glutLeaveMainLoop (freeglut).
    fn glutLeaveMainLoop() { glut::leave_main_loop() }
    /// glutPostRedisplay.
    fn glutPostRedisplay() { glut::post_redisplay() }
    /// glutPostWindowRedisplay.
    fn glutPostWindowRedisplay(_window: c_int) { glut::post_redisplay() }
    /// glutSwapBuffers.
    fn glutSwapBuffers() { glut::swap_buffers() }
    /// glutGet.
    fn glutGet(what: u32) -> c_int { glut::get(what).unwrap_or(0) }
    /// glutDeviceGet: no devices.
    fn glutDeviceGet(_what: u32) -> c_int { 0 }
    /// glutGetModifiers: shift, control and alt during an input callback.
    fn glutGetModifiers() -> c_int { glut::get_modifiers() }
    /// glutLayerGet: no overlays.
    fn glutLayerGet(_what: u32) -> c_int { 0 }
    /// glutSetOption (accepted).
    fn glutSetOption(_what: u32, _value: c_int) {}
    /// glutGetWindow: the one window.
    fn glutGetWindow() -> c_int { i32::from(glut::get(glut::GLUT_WINDOW_WIDTH).unwrap_or(0) > 0) }
    /// glutSetWindow (accepted; one framebuffer).
    fn glutSetWindow(_window: c_int) {}
    /// glutDestroyWindow: on screen the window closes and the program ends (the last window,
    /// as with freeglut's GLUT_ACTION_EXIT).
    fn glutDestroyWindow(_window: c_int) { glut::window_request(Request::Destroy) }
    /// glutReshapeWindow.
    fn glutReshapeWindow(w: c_int, h: c_int) { glut::reshape_window(w, h) }
    /// glutPositionWindow (on screen).
    fn glutPositionWindow(x: c_int, y: c_int) { glut::window_request(Request::Move(x, y)) }
    /// glutFullScreen (on screen; off screen the window keeps its size).
    fn glutFullScreen() { glut::window_request(Request::FullScreen) }
    /// glutShowWindow (on screen).
    fn glutShowWindow() { glut::window_request(Request::Show) }
    /// glutHideWindow (on screen).
    fn glutHideWindow() { glut::window_request(Request::Hide) }
    /// glutIconifyWindow (on screen).
    fn glutIconifyWindow() { glut::window_request(Request::Iconify) }
    /// glutPopWindow (accepted).
    fn glutPopWindow() {}
    /// glutPushWindow (accepted).
    fn glutPushWindow() {}
    /// glutSetCursor (accepted).
    fn glutSetCursor(_cursor: c_int) {}
    /// glutWarpPointer (on screen).
    fn glutWarpPointer(x: c_int, y: c_int) { glut::window_request(Request::Warp(x, y)) }
    /// glutIgnoreKeyRepeat (accepted).
    fn glutIgnoreKeyRepeat(_ignore: c_int) {}
    /// glutSetKeyRepeat (accepted).
    fn glutSetKeyRepeat(_mode: c_int) {}
    /// glutCreateMenu: a menu number (menus open on screen; off screen they never do).
    fn glutCreateMenu(f: Option<StateCallback>) -> c_int { glut::create_menu(f) }
    /// glutDestroyMenu.
    fn glutDestroyMenu(menu: c_int) { glut::destroy_menu(menu) }
    /// glutSetMenu.
    fn glutSetMenu(menu: c_int) { glut::set_menu(menu) }
    /// glutGetMenu.
    fn glutGetMenu() -> c_int { glut::get_menu() }
    /// glutAttachMenu.
    fn glutAttachMenu(button: c_int) { glut::attach_menu(button, true) }
    /// glutDetachMenu.
    fn glutDetachMenu(button: c_int) { glut::attach_menu(button, false) }
    /// glutRemoveMenuItem (1-based).
    fn glutRemoveMenuItem(item: c_int) {
        glut::edit_menu(|items| {
            if item >= 1 && (item as usize) <= items.len() {
                items.remove(item as usize - 1);
            }
        })
    }
    /// glutInitDisplayString (accepted; use glutInitDisplayMode).
    fn glutInitDisplayString(_s: *const c_char) {}
    /// glutSetIconTitle (accepted).
    fn glutSetIconTitle(_title: *const c_char) {}
    /// glutGetProcAddress: no extension functions.
    fn glutGetProcAddress(_name: *const c_char) -> *const c_void { std::ptr::null() }
    /// glutBitmapCharacter (accepted; text is not drawn).
    fn glutBitmapCharacter(_font: *const c_void, _c: c_int) {}
    /// glutBitmapWidth.
    fn glutBitmapWidth(_font: *const c_void, _c: c_int) -> c_int { 0 }
    /// glutBitmapLength.
    fn glutBitmapLength(_font: *const c_void, _s: *const c_uchar) -> c_int { 0 }
    /// glutBitmapHeight.
    fn glutBitmapHeight(_font: *const c_void) -> c_int { 0 }
    /// glutStrokeCharacter (accepted; text is not drawn).
    fn glutStrokeCharacter(_font: *const c_void, _c: c_int) {}
    /// glutStrokeWidth.
    fn glutStrokeWidth(_font: *const c_void, _c: c_int) -> c_int { 0 }
    /// glutStrokeLength.
    fn glutStrokeLength(_font: *const c_void, _s: *const c_uchar) -> c_int { 0 }
    /// glutSolidSphere.
    fn glutSolidSphere(radius: f64, slices: c_int, stacks: c_int) {
        with_current(|c| shapes::solid_sphere(c, radius, slices, stacks))
    }
    /// glutWireSphere.
    fn glutWireSphere(radius: f64, slices: c_int, stacks: c_int) {
        with_current(|c| shapes::wire_sphere(c, radius, slices, stacks))
    }
    /// glutSolidCube.
    fn glutSolidCube(size: f64) { with_current(|c| shapes::solid_cube(c, size)) }
    /// glutWireCube.
    fn glutWireCube(size: f64) { with_current(|c| shapes::wire_cube(c, size)) }
    /// glutSolidTorus.
    fn glutSolidTorus(inner: f64, outer: f64, sides: c_int, rings: c_int) {
        with_current(|c| shapes::solid_torus(c, inner, outer, sides, rings))
    }
    /// glutWireTorus.
    fn glutWireTorus(inner: f64, outer: f64, sides: c_int, rings: c_int) {
        with_current(|c| shapes::wire_torus(c, inner, outer, sides, rings))
    }
    /// glutSolidCone.
    fn glutSolidCone(base: f64, height: f64, slices: c_int, stacks: c_int) {
        with_current(|c| shapes::solid_cone(c, base, height, slices, stacks))
    }
    /// glutWireCone.
    fn glutWireCone(base: f64, height: f64, slices: c_int, stacks: c_int) {
        with_current(|c| shapes::wire_cone(c, base, height, slices, stacks))
    }
    /// glutSolidTeapot.
    fn glutSolidTeapot(size: f64) { with_current(|c| shapes::solid_teapot(c, size)) }
    /// glutWireTeapot.
    fn glutWireTeapot(size: f64) { with_current(|c| shapes::wire_teapot(c, size)) }
}

/// glutInit: the arguments are left as they are (X options such as -display are not taken
/// from them; DISPLAY is); GLUT's clock starts.
///
/// # Safety
/// `argc` and `argv` are NULL or what `main` received.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn glutInit(_argc: *mut c_int, _argv: *mut *mut c_char) {
    super::guard(|| {
        super::glut_x11::register();
        glut::init();
    })
}

static MENU_STATE: std::sync::Mutex<Option<StateCallback>> = std::sync::Mutex::new(None);

extern "C" fn menu_state_shim(status: c_int, _x: c_int, _y: c_int) {
    let f = *MENU_STATE.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    if let Some(f) = f {
        f(status);
    }
}

fn menu_state_func(f: Option<StateCallback>) {
    *MENU_STATE.lock().unwrap_or_else(std::sync::PoisonError::into_inner) = f;
    glut::set_input(|i| i.menu_status = f.map(|_| menu_state_shim as SpecialCallback));
}

/// glutAddMenuEntry.
///
/// # Safety
/// `label` is NULL or a NUL-terminated string.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn glutAddMenuEntry(label: *const c_char, value: c_int) {
    super::guard(move || {
        // SAFETY: the caller passes NULL or a NUL-terminated string.
        let label = unsafe { text(label) };
        glut::edit_menu(|items| items.push(MenuItem::Entry(label, value)));
    })
}

/// glutAddSubMenu.
///
/// # Safety
/// `label` is NULL or a NUL-terminated string.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn glutAddSubMenu(label: *const c_char, menu: c_int) {
    super::guard(move || {
        // SAFETY: as above.
        let label = unsafe { text(label) };
        glut::edit_menu(|items| items.push(MenuItem::Sub(label, menu)));
    })
}

/// glutChangeToMenuEntry (1-based).
///
/// # Safety
/// `label` is NULL or a NUL-terminated string.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn glutChangeToMenuEntry(item: c_int, label: *const c_char, value: c_int) {
    super::guard(move || {
        // SAFETY: as above.
        let label = unsafe { text(label) };
        glut::edit_menu(|items| {
            if let Some(slot) = items.get_mut((item as usize).wrapping_sub(1)) {
                *slot = MenuItem::Entry(label, value);
            }
        });
    })
}

/// glutChangeToSubMenu (1-based).
///
/// # Safety
/// `label` is NULL or a NUL-terminated string.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn glutChangeToSubMenu(item: c_int, label: *const c_char, menu: c_int) {
    super::guard(move || {
        // SAFETY: as above.
        let label = unsafe { text(label) };
        glut::edit_menu(|items| {
            if let Some(slot) = items.get_mut((item as usize).wrapping_sub(1)) {
                *slot = MenuItem::Sub(label, menu);
            }
        });
    })
}

/// glutCreateWindow: the window's title names the output file by default.
///
/// # Safety
/// `title` is NULL or a NUL-terminated string.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn glutCreateWindow(title: *const c_char) -> c_int {
    super::guard(move || {
        // SAFETY: the caller passes NULL or a NUL-terminated string.
        let title = unsafe { text(title) };
        super::glut_x11::register();
        glut::create_window(&title)
    })
}

/// glutCreateSubWindow: shares the one framebuffer.
///
/// # Safety
/// No pointer arguments; unsafe only for symmetry with the other window functions.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn glutCreateSubWindow(_win: c_int, _x: c_int, _y: c_int, _w: c_int, _h: c_int) -> c_int {
    super::guard(|| glut::create_window(""))
}

/// glutSetWindowTitle.
///
/// # Safety
/// `title` is NULL or a NUL-terminated string.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn glutSetWindowTitle(title: *const c_char) {
    super::guard(move || {
        // SAFETY: the caller passes NULL or a NUL-terminated string.
        let title = unsafe { text(title) };
        glut::set_window_title(&title);
    })
}

/// glutExtensionSupported: none are.
///
/// # Safety
/// `name` is NULL or a NUL-terminated string (it is not read).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn glutExtensionSupported(_name: *const c_char) -> c_int {
    0
}

/// The font handles of `<GL/freeglut_std.h>`: programs pass their addresses to the text
/// functions, which draw nothing. Pointer-sized, as the header declares them `void *`.
macro_rules! fonts {
    ($($name:ident),*) => {
        $(
            #[doc = concat!("The font handle `", stringify!($name), "`.")]
            #[unsafe(no_mangle)]
            pub static $name: usize = 0;
        )*
    };
}
fonts!(
    glutStrokeRoman,
    glutStrokeMonoRoman,
    glutBitmap9By15,
    glutBitmap8By13,
    glutBitmapTimesRoman10,
    glutBitmapTimesRoman24,
    glutBitmapHelvetica10,
    glutBitmapHelvetica12,
    glutBitmapHelvetica18
);
