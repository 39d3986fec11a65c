//! The C ABI: GL, GLU and GLUT entry points with their C names and calling convention, exported
//! by the crate's cdylib (see the crate documentation for how it is installed).
//!
//! This is the only module allowed `unsafe` code. Every exported function runs its body under
//! [`guard`], which catches panics so that none unwinds into C; a caught panic makes the call
//! return a neutral value (0, NULL) as a GL call without effect would. Pointers from C are
//! checked for NULL and read unaligned; what they point to is trusted to be as large as the GL
//! command's contract says, which is all a C library can know. Bad enumerants are recorded as
//! GL_INVALID_ENUM on the current context. Functions of features that are not implemented
//! (fog, blending, stencil, bitmaps, menus, input devices) are exported as documented no-ops so
//! that programs using them link and run. Texturing is in texture.rs.

#![allow(unsafe_code)]

/// Declares safe entry points (no pointer arguments).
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

/// Declares entry points that read or write through pointer arguments.
macro_rules! entry_ptr {
    ($($(#[$m:meta])* fn $name:ident($($a:ident: $t:ty),* $(,)?) $(-> $r:ty)? $body:block)*) => {
        $(
            $(#[$m])*
            ///
            /// # Safety
            /// Each pointer argument is NULL or points to the values the GL command reads or
            /// writes (their number is fixed by the command, its arguments and the pixel-store
            /// state).
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name($($a: $t),*) $(-> $r)? {
                super::guard(move || $body)
            }
        )*
    };
}

mod egl;
mod fragment;
mod gl;
mod glu;
mod glut;
mod glut_x11;
mod glvnd;
mod glx;
mod osmesa;
mod texture;
mod x11;

use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::arrays::ClientMemory;
use crate::error::GlError;
use crate::glut::with_current;

/// What an entry point returns when its body panicked.
pub(crate) trait Fallback {
    fn fallback() -> Self;
}

macro_rules! fallback_zero {
    ($($t:ty),*) => { $(impl Fallback for $t { fn fallback() -> $t { <$t>::default() } })* };
}
fallback_zero!((), u8, i32, u32, u64, f32, f64, isize);

impl<T> Fallback for *const T {
    fn fallback() -> *const T {
        std::ptr::null()
    }
}

impl<T> Fallback for *mut T {
    fn fallback() -> *mut T {
        std::ptr::null_mut()
    }
}

/// Runs an entry point's body, turning a panic into the fallback value.
pub(crate) fn guard<R: Fallback>(body: impl FnOnce() -> R) -> R {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or_else(|_| R::fallback())
}

/// After glFlush and glFinish: the window systems show a front buffer that was drawn into, and
/// GLUT completes a single-buffered frame.
pub(crate) fn flushed() {
    crate::glut::notice_flush();
    glx::flushed();
    osmesa::flushed();
}

/// Records GL_INVALID_ENUM on the current context.
pub(crate) fn invalid_enum() {
    with_current(|c| c.record_error(GlError::InvalidEnum));
}

/// Converts a GL enumerant with `from`, recording GL_INVALID_ENUM when it is not accepted.
pub(crate) fn typed<T>(value: u32, from: impl FnOnce(u32) -> Option<T>) -> Option<T> {
    let t = from(value);
    if t.is_none() {
        invalid_enum();
    }
    t
}

/// Reads `N` values at `p`; `None` for NULL.
///
/// # Safety
/// `p` is NULL or points to `N` readable values of `T`.
pub(crate) unsafe fn read<T: Copy, const N: usize>(p: *const T) -> Option<[T; N]> {
    if p.is_null() {
        return None;
    }
    // SAFETY: `p` is non-null and, by this function's contract, points to N values of T;
    // read_unaligned copies them without requiring alignment.
    Some(unsafe { std::ptr::read_unaligned(p.cast::<[T; N]>()) })
}

/// Reads `n` values at `p` into a vector; empty for NULL or a non-positive count.
///
/// # Safety
/// `p` is NULL or points to `n` readable values of `T`.
pub(crate) unsafe fn read_n<T: Copy>(p: *const T, n: usize) -> Vec<T> {
    if p.is_null() {
        return Vec::new();
    }
    // SAFETY: `p` is non-null and points to n values of T by this function's contract; each is
    // read unaligned at its own offset within that range.
    (0..n).map(|i| unsafe { std::ptr::read_unaligned(p.add(i)) }).collect()
}

/// Writes `values` to `p`; nothing for NULL.
///
/// # Safety
/// `p` is NULL or points to room for `values.len()` values of `T`.
pub(crate) unsafe fn write<T: Copy>(p: *mut T, values: &[T]) {
    if p.is_null() {
        return;
    }
    for (i, v) in values.iter().enumerate() {
        // SAFETY: `p` is non-null with room for values.len() elements by this function's
        // contract; write_unaligned needs no alignment.
        unsafe { std::ptr::write_unaligned(p.add(i), *v) };
    }
}

/// The application's memory, for client-side vertex arrays and indices.
pub(crate) struct RawMemory;

impl ClientMemory for RawMemory {
    fn bytes(&self, address: usize, len: usize) -> Option<&[u8]> {
        if address == 0 || address.checked_add(len).is_none() {
            return None;
        }
        // SAFETY: GL's contract for client-side arrays: the application keeps the memory named
        // by gl*Pointer and by glDrawElements' indices readable for the elements a draw call
        // uses, for the duration of that call. `len` is exactly the extent of those elements,
        // and the slice lives no longer than the draw call that asked for it.
        Some(unsafe { std::slice::from_raw_parts(address as *const u8, len) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panics_become_fallback_values() {
        let prev = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let r: i32 = guard(|| panic!("inside a GL call"));
        std::panic::set_hook(prev);
        assert_eq!(r, 0);
        let p: *const u8 = guard(|| panic!("inside a GL call"));
        assert!(p.is_null());
    }

    #[test]
    fn null_pointers_read_and_write_nothing() {
        // SAFETY: NULL is allowed by the helpers' contracts.
        unsafe {
            assert_eq!(read::<f32, 3>(std::ptr::null()), None);
            assert!(read_n::<u8>(std::ptr::null(), 4).is_empty());
            write::<f32>(std::ptr::null_mut(), &[1.0]);
        }
        let v = [1.0f32, 2.0, 3.0];
        // SAFETY: `v` has three floats.
        assert_eq!(unsafe { read::<f32, 3>(v.as_ptr()) }, Some(v));
        assert_eq!(RawMemory.bytes(0, 4), None);
    }
}
