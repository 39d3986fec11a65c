//! The GLUT entry points: window and callbacks over [`crate::glut`], the solids of
//! [`crate::shapes`], and no-ops for what an off-screen window has no use for (input callbacks,
//! menus, cursors, fonts).

use std::ffi::{CStr, c_char, c_int, c_uchar, c_void};

use crate::glut::{self, ReshapeCallback, TimerCallback, VoidCallback, with_current};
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

/// Callbacks an off-screen window never calls (keyboard, mouse and the like).
type KeyCallback = extern "C" fn(c_uchar, c_int, c_int);
type SpecialCallback = extern "C" fn(c_int, c_int, c_int);
type MouseCallback = extern "C" fn(c_int, c_int, c_int, c_int);
type MotionCallback = extern "C" fn(c_int, c_int);
type StateCallback = extern "C" fn(c_int);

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
    /// glutKeyboardFunc (accepted; there is no keyboard).
    fn glutKeyboardFunc(_f: Option<KeyCallback>) {}
    /// glutKeyboardUpFunc (accepted).
    fn glutKeyboardUpFunc(_f: Option<KeyCallback>) {}
    /// glutSpecialFunc (accepted).
    fn glutSpecialFunc(_f: Option<SpecialCallback>) {}
    /// glutSpecialUpFunc (accepted).
    fn glutSpecialUpFunc(_f: Option<SpecialCallback>) {}
    /// glutMouseFunc (accepted; there is no mouse).
    fn glutMouseFunc(_f: Option<MouseCallback>) {}
    /// glutMouseWheelFunc (accepted).
    fn glutMouseWheelFunc(_f: Option<MouseCallback>) {}
    /// glutMotionFunc (accepted).
    fn glutMotionFunc(_f: Option<MotionCallback>) {}
    /// glutPassiveMotionFunc (accepted).
    fn glutPassiveMotionFunc(_f: Option<MotionCallback>) {}
    /// glutEntryFunc (accepted).
    fn glutEntryFunc(_f: Option<StateCallback>) {}
    /// glutVisibilityFunc (accepted; the window counts as always visible).
    fn glutVisibilityFunc(_f: Option<StateCallback>) {}
    /// glutWindowStatusFunc (accepted).
    fn glutWindowStatusFunc(_f: Option<StateCallback>) {}
    /// glutCloseFunc (accepted).
    fn glutCloseFunc(_f: Option<VoidCallback>) {}
    /// glutWMCloseFunc (accepted).
    fn glutWMCloseFunc(_f: Option<VoidCallback>) {}
    /// glutMenuStatusFunc (accepted).
    fn glutMenuStatusFunc(_f: Option<MouseCallback>) {}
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
    /// glutGetModifiers: none.
    fn glutGetModifiers() -> c_int { 0 }
    /// glutLayerGet: no overlays.
    fn glutLayerGet(_what: u32) -> c_int { 0 }
    /// glutSetOption (accepted).
    fn glutSetOption(_what: u32, _value: c_int) {}
    /// glutGetWindow: the one window.
    fn glutGetWindow() -> c_int { i32::from(glut::get(glut::GLUT_WINDOW_WIDTH).unwrap_or(0) > 0) }
    /// glutSetWindow (accepted; one framebuffer).
    fn glutSetWindow(_window: c_int) {}
    /// glutDestroyWindow (accepted).
    fn glutDestroyWindow(_window: c_int) {}
    /// glutReshapeWindow.
    fn glutReshapeWindow(w: c_int, h: c_int) { glut::reshape_window(w, h) }
    /// glutPositionWindow (accepted).
    fn glutPositionWindow(_x: c_int, _y: c_int) {}
    /// glutFullScreen (accepted; the window keeps its size).
    fn glutFullScreen() {}
    /// glutShowWindow (accepted).
    fn glutShowWindow() {}
    /// glutHideWindow (accepted).
    fn glutHideWindow() {}
    /// glutIconifyWindow (accepted).
    fn glutIconifyWindow() {}
    /// glutPopWindow (accepted).
    fn glutPopWindow() {}
    /// glutPushWindow (accepted).
    fn glutPushWindow() {}
    /// glutSetCursor (accepted).
    fn glutSetCursor(_cursor: c_int) {}
    /// glutWarpPointer (accepted).
    fn glutWarpPointer(_x: c_int, _y: c_int) {}
    /// glutIgnoreKeyRepeat (accepted).
    fn glutIgnoreKeyRepeat(_ignore: c_int) {}
    /// glutSetKeyRepeat (accepted).
    fn glutSetKeyRepeat(_mode: c_int) {}
    /// glutCreateMenu (accepted; menus never open): a menu number.
    fn glutCreateMenu(_f: Option<StateCallback>) -> c_int { 1 }
    /// glutDestroyMenu (accepted).
    fn glutDestroyMenu(_menu: c_int) {}
    /// glutSetMenu (accepted).
    fn glutSetMenu(_menu: c_int) {}
    /// glutGetMenu.
    fn glutGetMenu() -> c_int { 0 }
    /// glutAddSubMenu (accepted).
    fn glutAddSubMenu(_label: *const c_char, _menu: c_int) {}
    /// glutAddMenuEntry (accepted).
    fn glutAddMenuEntry(_label: *const c_char, _value: c_int) {}
    /// glutAttachMenu (accepted).
    fn glutAttachMenu(_button: c_int) {}
    /// glutDetachMenu (accepted).
    fn glutDetachMenu(_button: c_int) {}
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

/// glutInit: the arguments are left as they are (no X options to remove).
///
/// # Safety
/// `argc` and `argv` are NULL or what `main` received.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn glutInit(_argc: *mut c_int, _argv: *mut *mut c_char) {}

/// glutCreateWindow: the window's title names the output file by default.
///
/// # Safety
/// `title` is NULL or a NUL-terminated string.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn glutCreateWindow(title: *const c_char) -> c_int {
    super::guard(move || {
        // SAFETY: the caller passes NULL or a NUL-terminated string.
        let title = unsafe { text(title) };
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
