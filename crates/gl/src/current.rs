//! Contexts and drawables as handles, and the current context of each thread: what GLX, EGL and
//! OSMesa share (capi/glx.rs, capi/egl.rs, capi/osmesa.rs put their window-system parts on top).
//!
//! **Design.** The library owns every context and drawable in one registry, by number. A
//! context is current on at most one thread: making it current *moves* the [`Context`] out of
//! the registry into that thread's slot, so that a GL call finds it with one thread-local
//! borrow and no lock (immediate-mode programs call glVertex millions of times); releasing it
//! moves it back. A drawable's buffers ([`SurfaceBuffers`]) move the same way, into the context
//! that draws into them. A context destroyed while current stays until it is released, and a
//! drawable destroyed while current stays until no context draws into it (GLX 1.4 §3.3.7 and
//! §3.3.5, EGL 1.5 §3.7.3). A thread that exits with a context current releases it.
//!
//! After a swap (and at glViewport) the window may have been resized; the thread's slot then
//! holds a `stale` flag, and the next GL call first asks the window system (a hook it
//! registered) for the drawable's size, as Mesa's drivers revalidate a drawable after a swap
//! and at glViewport.

use std::cell::RefCell;
use std::collections::HashMap;
use std::sync::{Mutex, MutexGuard};
use std::thread::ThreadId;

use crate::Context;
use crate::context::buffers::SurfaceBuffers;
use crate::context::shared::SharedObjects;

/// A context's number in the registry (never 0).
pub type ContextId = u64;
/// A drawable's number in the registry (never 0).
pub type SurfaceId = u64;

/// Why a window-system call was refused; each names the error of GLX and EGL it becomes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum WinsysError {
    /// No such context, or one already destroyed (GLXBadContext, EGL_BAD_CONTEXT).
    #[error("no such context")]
    BadContext,
    /// The context is current on another thread, or the drawable is drawn into by a context
    /// current on another thread (BadAccess, EGL_BAD_ACCESS).
    #[error("the context or drawable is current on another thread")]
    BadAccess,
    /// No such drawable (GLXBadDrawable, EGL_BAD_SURFACE).
    #[error("no such drawable")]
    BadDrawable,
    /// The drawable does not suit the context: single- against double-buffered, or a separate
    /// read drawable (BadMatch, EGL_BAD_MATCH).
    #[error("the drawable does not match the context")]
    BadMatch,
}

/// How the window system that owns a drawable is told about it.
pub type Revalidate = fn(&mut Context, SurfaceId);

struct ContextEntry {
    /// `None` while current on `thread`.
    ctx: Option<Context>,
    thread: Option<ThreadId>,
    destroyed: bool,
    double: bool,
    shared: SharedObjects,
    ever_current: bool,
    /// The drawable it draws into while current.
    surface: Option<SurfaceId>,
}

struct SurfaceEntry {
    /// `None` while a current context draws into it.
    buffers: Option<SurfaceBuffers>,
    user: Option<ContextId>,
    destroyed: bool,
    double: bool,
    size: (u32, u32),
}

#[derive(Default)]
struct Registry {
    contexts: HashMap<ContextId, ContextEntry>,
    surfaces: HashMap<SurfaceId, SurfaceEntry>,
    next: u64,
}

static REGISTRY: Mutex<Option<Registry>> = Mutex::new(None);

/// The registry, locked. Its maps stay consistent at every unlock, so a poisoned lock (a panic
/// elsewhere while holding it) is used as it is.
fn registry() -> MutexGuard<'static, Option<Registry>> {
    REGISTRY.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

fn with_registry<R>(f: impl FnOnce(&mut Registry) -> R) -> R {
    let mut guard = registry();
    f(guard.get_or_insert_with(Registry::default))
}

/// A thread's current context and what it is bound to.
#[derive(Default)]
struct Slot {
    ctx: Option<Context>,
    /// The registry's number of `ctx`; `None` for a context GLUT made current privately.
    id: Option<ContextId>,
    surface: Option<SurfaceId>,
    stale: bool,
    revalidate: Option<Revalidate>,
}

impl Drop for Slot {
    fn drop(&mut self) {
        // The thread ends: its context goes back to the registry for other threads.
        release_slot(self);
    }
}

thread_local! {
    static CURRENT: RefCell<Slot> = RefCell::new(Slot::default());
}

/// Runs `f` on the current context; `R::default()` when there is none or when called from
/// inside another call on it (a GL command without a current context does nothing).
#[inline]
pub fn with_current<R: Default>(f: impl FnOnce(&mut Context) -> R) -> R {
    // try_with: at process exit, after this thread's storage is gone, atexit handlers may
    // still call GL; they find no context.
    CURRENT
        .try_with(|c| match c.try_borrow_mut() {
            Ok(mut guard) => {
                let slot = &mut *guard;
                if slot.stale {
                    revalidate(slot);
                }
                slot.ctx.as_mut().map(f).unwrap_or_default()
            }
            Err(_) => R::default(),
        })
        .unwrap_or_default()
}

#[cold]
fn revalidate(slot: &mut Slot) {
    slot.stale = false;
    if let (Some(r), Some(ctx), Some(s)) = (slot.revalidate, slot.ctx.as_mut(), slot.surface) {
        r(ctx, s);
        let size = (ctx.width(), ctx.height());
        with_registry(|reg| {
            if let Some(e) = reg.surfaces.get_mut(&s) {
                e.size = size;
            }
        });
    }
}

/// Makes `ctx` this thread's current context outside the registry (GLUT's window context),
/// returning the previous private one. A context of the registry current on this thread is
/// released first.
pub fn make_current(ctx: Option<Context>) -> Option<Context> {
    CURRENT
        .try_with(|c| {
            let Ok(mut slot) = c.try_borrow_mut() else { return None };
            if slot.id.is_some() {
                release_slot(&mut slot);
            }
            std::mem::replace(&mut slot.ctx, ctx)
        })
        .unwrap_or(None)
}

/// Moves the slot's registry context (and its drawable's buffers) back into the registry.
fn release_slot(slot: &mut Slot) {
    let Some(id) = slot.id.take() else { return };
    let surface = slot.surface.take();
    slot.stale = false;
    slot.revalidate = None;
    let Some(mut ctx) = slot.ctx.take() else { return };
    let buffers = surface.map(|_| ctx.bind_surface(SurfaceBuffers::new(1, 1, ctx.double_buffered())));
    with_registry(|reg| {
        if let (Some(s), Some(b)) = (surface, buffers) {
            let remove = match reg.surfaces.get_mut(&s) {
                Some(e) => {
                    e.buffers = Some(b);
                    e.user = None;
                    e.destroyed
                }
                None => false,
            };
            if remove {
                reg.surfaces.remove(&s);
            }
        }
        let remove = match reg.contexts.get_mut(&id) {
            Some(e) => {
                e.thread = None;
                e.surface = None;
                if !e.destroyed {
                    e.ctx = Some(ctx);
                }
                e.destroyed
            }
            None => false,
        };
        if remove {
            reg.contexts.remove(&id);
        }
    });
}

/// Makes surface `id` single- or double-buffered, keeping what its front buffer shows, if no
/// context draws into it (one that does keeps it as it is: making another context current on it
/// is then BadAccess or BadMatch as usual).
pub fn rebuffer_surface(id: SurfaceId, double: bool) {
    with_registry(|reg| {
        if let Some(se) = reg.surfaces.get_mut(&id).filter(|e| !e.destroyed && e.user.is_none() && e.double != double)
            && let Some(b) = se.buffers.take()
        {
            se.buffers = Some(b.with_double(double));
            se.double = double;
        }
    });
}

/// A new context of the registry, single- or double-buffered, sharing display lists with
/// `share` if given.
///
/// # Errors
/// [`WinsysError::BadContext`] when `share` is no live context.
pub fn create_context(double: bool, share: Option<ContextId>) -> Result<ContextId, WinsysError> {
    with_registry(|reg| {
        let shared = match share {
            Some(s) => match reg.contexts.get(&s) {
                Some(e) if !e.destroyed => e.shared.clone(),
                _ => return Err(WinsysError::BadContext),
            },
            None => SharedObjects::default(),
        };
        let mut ctx = Context::new_sharing(1, 1, &shared);
        ctx.set_double_buffered(double);
        reg.next += 1;
        let id = reg.next;
        reg.contexts.insert(
            id,
            ContextEntry {
                ctx: Some(ctx),
                thread: None,
                destroyed: false,
                double,
                shared,
                ever_current: false,
                surface: None,
            },
        );
        Ok(id)
    })
}

/// Whether `id` is a live context.
#[must_use]
pub fn context_exists(id: ContextId) -> bool {
    with_registry(|reg| reg.contexts.get(&id).is_some_and(|e| !e.destroyed))
}

/// Whether context `id` is double-buffered (`None` for no live context).
#[must_use]
pub fn context_double(id: ContextId) -> Option<bool> {
    with_registry(|reg| reg.contexts.get(&id).filter(|e| !e.destroyed).map(|e| e.double))
}

/// Destroys a context: at once if it is current nowhere, otherwise when it is released.
///
/// # Errors
/// [`WinsysError::BadContext`] for no live context.
pub fn destroy_context(id: ContextId) -> Result<(), WinsysError> {
    with_registry(|reg| match reg.contexts.get_mut(&id) {
        Some(e) if !e.destroyed => {
            if e.thread.is_some() {
                e.destroyed = true;
            } else {
                reg.contexts.remove(&id);
            }
            Ok(())
        }
        _ => Err(WinsysError::BadContext),
    })
}

/// A new drawable's buffers, in the registry.
#[must_use]
pub fn create_surface(width: u32, height: u32, double: bool) -> SurfaceId {
    with_registry(|reg| {
        reg.next += 1;
        let id = reg.next;
        let buffers = SurfaceBuffers::new(width, height, double);
        let size = buffers.size();
        reg.surfaces.insert(id, SurfaceEntry { buffers: Some(buffers), user: None, destroyed: false, double, size });
        id
    })
}

/// Destroys a drawable: at once if no context draws into it, otherwise when none does.
///
/// # Errors
/// [`WinsysError::BadDrawable`] for no live drawable.
pub fn destroy_surface(id: SurfaceId) -> Result<(), WinsysError> {
    with_registry(|reg| match reg.surfaces.get_mut(&id) {
        Some(e) if !e.destroyed => {
            if e.user.is_some() {
                e.destroyed = true;
            } else {
                reg.surfaces.remove(&id);
            }
            Ok(())
        }
        _ => Err(WinsysError::BadDrawable),
    })
}

/// The size of a live drawable.
#[must_use]
pub fn surface_size(id: SurfaceId) -> Option<(u32, u32)> {
    with_registry(|reg| reg.surfaces.get(&id).filter(|e| !e.destroyed).map(|e| e.size))
}

/// This thread's current context of the registry and its drawable.
#[must_use]
pub fn current() -> (Option<ContextId>, Option<SurfaceId>) {
    CURRENT.try_with(|c| c.try_borrow().map(|s| (s.id, s.surface)).unwrap_or((None, None))).unwrap_or((None, None))
}

/// Makes context `id` current on this thread with drawable `surface` (or none: a context
/// without a default framebuffer), releasing the one current before; `None` releases only.
/// `revalidate` is the window system's hook for the drawable's size (see the module docs).
///
/// # Errors
/// BadContext, BadDrawable, BadMatch (single against double buffering) and BadAccess (the
/// context, or the drawable, in use on another thread); nothing changes then.
pub fn make_context_current(
    id: Option<ContextId>,
    surface: Option<SurfaceId>,
    revalidate: Option<Revalidate>,
) -> Result<(), WinsysError> {
    let r = CURRENT.try_with(|c| {
        let Ok(mut slot) = c.try_borrow_mut() else { return Err(WinsysError::BadAccess) };
        let Some(id) = id else {
            release_slot(&mut slot);
            slot.ctx = None;
            return Ok(());
        };
        if slot.id == Some(id) && slot.surface == surface {
            slot.revalidate = revalidate;
            return Ok(());
        }
        let me = std::thread::current().id();
        // Check everything before changing anything.
        with_registry(|reg| {
            let e = reg.contexts.get(&id).filter(|e| !e.destroyed).ok_or(WinsysError::BadContext)?;
            if e.thread.is_some_and(|t| t != me) {
                return Err(WinsysError::BadAccess);
            }
            let double = e.double;
            if let Some(s) = surface {
                let se = reg.surfaces.get(&s).filter(|e| !e.destroyed).ok_or(WinsysError::BadDrawable)?;
                if se.double != double {
                    return Err(WinsysError::BadMatch);
                }
                if se.user.is_some_and(|u| Some(u) != slot.id) {
                    return Err(WinsysError::BadAccess);
                }
            }
            Ok(())
        })?;
        release_slot(&mut slot);
        slot.ctx = None;
        let (mut ctx, first, buffers) = with_registry(|reg| {
            let e = reg.contexts.get_mut(&id).expect("checked above, under the slot's borrow");
            e.thread = Some(me);
            e.surface = surface;
            let first = !std::mem::replace(&mut e.ever_current, true);
            let ctx = e.ctx.take().expect("not current elsewhere: checked above");
            let buffers = surface.and_then(|s| {
                let se = reg.surfaces.get_mut(&s).expect("checked above");
                se.user = Some(id);
                se.buffers.take()
            });
            (ctx, first, buffers)
        });
        if let Some(b) = buffers {
            ctx.bind_surface(b);
        }
        ctx.surface_bound(first && surface.is_some());
        slot.ctx = Some(ctx);
        slot.id = Some(id);
        slot.surface = surface;
        slot.revalidate = revalidate;
        // The window may have changed since the drawable's buffers were last sized.
        slot.stale = revalidate.is_some();
        Ok(())
    });
    // After this thread's storage is gone (at exit) nothing can be current: releasing is all
    // that is left to do, and it has been done.
    r.unwrap_or(if id.is_none() { Ok(()) } else { Err(WinsysError::BadAccess) })
}

/// glXCopyContext: copies the attribute groups of `mask` (glPushAttrib's bits) from context
/// `src` (current on this thread or on none) to `dst` (current on no thread).
///
/// # Errors
/// BadContext for a context that is none; BadAccess when `dst` is current, or `src` current on
/// another thread.
pub fn copy_context(src: ContextId, dst: ContextId, mask: u32) -> Result<(), WinsysError> {
    let here = current().0;
    let me = std::thread::current().id();
    let mut target = with_registry(|reg| {
        let s = reg.contexts.get(&src).filter(|e| !e.destroyed).ok_or(WinsysError::BadContext)?;
        if s.thread.is_some_and(|t| t != me) {
            return Err(WinsysError::BadAccess);
        }
        let d = reg.contexts.get_mut(&dst).filter(|e| !e.destroyed).ok_or(WinsysError::BadContext)?;
        d.ctx.take().ok_or(WinsysError::BadAccess)
    })?;
    let mut copy = |from: &mut Context| from.copy_attribs_to(&mut target, mask);
    if here == Some(src) {
        with_current(copy);
    } else {
        let mut from = with_registry(|reg| reg.contexts.get_mut(&src).and_then(|e| e.ctx.take()));
        if let Some(f) = from.as_mut() {
            copy(f);
        }
        with_registry(|reg| {
            if let (Some(e), Some(f)) = (reg.contexts.get_mut(&src), from) {
                e.ctx = Some(f);
            }
        });
    }
    with_registry(|reg| {
        if let Some(e) = reg.contexts.get_mut(&dst) {
            e.ctx = Some(target);
        }
    });
    Ok(())
}

/// Marks this thread's drawable as possibly resized (after a swap, and at glViewport); see the
/// module docs.
pub fn mark_stale() {
    let _ = CURRENT.try_with(|c| {
        if let Ok(mut s) = c.try_borrow_mut() {
            s.stale = s.revalidate.is_some();
        }
    });
}

/// Runs `f` on the buffers of drawable `id`: through the current context when it draws into
/// them on this thread, directly when no context does. `None` when the drawable is gone or in
/// use on another thread.
pub fn with_surface<R>(id: SurfaceId, f: impl FnOnce(SurfaceAccess<'_>) -> R) -> Option<R> {
    let mut f = Some(f);
    let here = CURRENT
        .try_with(|c| {
            let mut slot = c.try_borrow_mut().ok()?;
            if slot.surface != Some(id) {
                return None;
            }
            let ctx = slot.ctx.as_mut()?;
            let f = f.take()?;
            Some(f(SurfaceAccess::Context(ctx)))
        })
        .ok()
        .flatten();
    if here.is_some() {
        return here;
    }
    let f = f?;
    let mut buffers = with_registry(|reg| {
        let e = reg.surfaces.get_mut(&id).filter(|e| !e.destroyed && e.user.is_none())?;
        e.buffers.take()
    })?;
    let r = f(SurfaceAccess::Buffers(&mut buffers));
    let size = buffers.size();
    with_registry(|reg| {
        if let Some(e) = reg.surfaces.get_mut(&id) {
            e.buffers = Some(buffers);
            e.size = size;
        }
    });
    Some(r)
}

/// A drawable's buffers as [`with_surface`] gives them.
pub enum SurfaceAccess<'a> {
    /// Held by this thread's current context.
    Context(&'a mut Context),
    /// Held by no context.
    Buffers(&'a mut SurfaceBuffers),
}

impl SurfaceAccess<'_> {
    /// Swaps the front and back buffers.
    pub fn swap(&mut self) {
        match self {
            SurfaceAccess::Context(c) => c.swap_buffers(),
            SurfaceAccess::Buffers(b) => b.swap(),
        }
    }

    /// Calls `f` with the front buffer.
    pub fn with_front<R>(&mut self, f: impl FnOnce(&illum_raster::Rgba8Framebuffer) -> R) -> R {
        match self {
            SurfaceAccess::Context(c) => c.with_front(f),
            SurfaceAccess::Buffers(b) => f(b.shown()),
        }
    }

    /// Resizes the buffers (their contents start black).
    pub fn resize(&mut self, width: u32, height: u32) {
        match self {
            SurfaceAccess::Context(c) => c.resize(width, height),
            SurfaceAccess::Buffers(b) => {
                let double = b.double();
                **b = SurfaceBuffers::new(width, height, double);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ClearBuffers, DataType, PixelFormat};

    #[test]
    fn a_context_is_current_on_one_thread_at_a_time() {
        let ctx = create_context(false, None).expect("created");
        let s = create_surface(8, 8, false);
        make_context_current(Some(ctx), Some(s), None).expect("current here");
        assert_eq!(with_current(|c| c.width()), 8);
        assert_eq!(with_current(|c| c.get(crate::consts::GL_VIEWPORT).expect("valid").to_i32()), [0, 0, 8, 8]);
        let other = std::thread::spawn(move || make_context_current(Some(ctx), None, None)).join().expect("joined");
        assert_eq!(other, Err(WinsysError::BadAccess));
        let t = std::thread::spawn(move || make_context_current(Some(ctx), Some(create_surface(2, 2, true)), None));
        assert_eq!(t.join().expect("joined"), Err(WinsysError::BadAccess));
        // Drawn here, released, and current on another thread with its drawable's contents.
        with_current(|c| {
            c.clear_color(0.0, 1.0, 0.0, 1.0);
            c.clear(ClearBuffers { color: true, depth: true, stencil: false });
        });
        make_context_current(None, None, None).expect("released");
        assert_eq!(with_current(|c| c.width()), 0, "nothing current");
        let green = std::thread::spawn(move || {
            make_context_current(Some(ctx), Some(s), None).expect("free now");
            let px = with_current(|c| c.read_pixels(0, 0, 1, 1, PixelFormat::Rgb, crate::DataType::UnsignedByte));
            // The thread ends with the context current: it is released for others.
            px
        })
        .join()
        .expect("joined");
        assert_eq!(green, [0, 255, 0], "one row: no padding after the last row's pixels");
        make_context_current(Some(ctx), Some(s), None).expect("released by the thread's end");
        make_context_current(None, None, None).expect("released");
    }

    #[test]
    fn destroyed_contexts_and_mismatched_drawables_are_refused() {
        let ctx = create_context(true, None).expect("created");
        let single = create_surface(4, 4, false);
        assert_eq!(make_context_current(Some(ctx), Some(single), None), Err(WinsysError::BadMatch));
        let double = create_surface(4, 4, true);
        make_context_current(Some(ctx), Some(double), None).expect("current");
        destroy_context(ctx).expect("destroyed later");
        assert!(!context_exists(ctx));
        assert_eq!(with_current(|c| c.width()), 4, "still usable while current");
        make_context_current(None, None, None).expect("released, then freed");
        assert_eq!(make_context_current(Some(ctx), Some(double), None), Err(WinsysError::BadContext));
        assert_eq!(destroy_context(ctx), Err(WinsysError::BadContext));
        assert_eq!(create_context(false, Some(ctx)), Err(WinsysError::BadContext));
        destroy_surface(double).expect("destroyed");
        assert_eq!(destroy_surface(double), Err(WinsysError::BadDrawable));
        let c2 = create_context(true, None).expect("created");
        assert_eq!(make_context_current(Some(c2), Some(double), None), Err(WinsysError::BadDrawable));
    }

    #[test]
    fn a_window_takes_the_buffering_of_the_context_made_current_on_it() {
        // A GLX window first drawn by a double-buffered context, then by a single-buffered one
        // (piglit's programs do this): rebuffer_surface keeps what the window shows.
        let window = create_surface(2, 2, true);
        let double = create_context(true, None).expect("created");
        make_context_current(Some(double), Some(window), None).expect("current");
        with_current(|c| {
            c.clear_color(0.0, 1.0, 0.0, 1.0);
            c.clear(ClearBuffers { color: true, depth: false, stencil: false });
            c.swap_buffers();
        });
        rebuffer_surface(window, false);
        make_context_current(None, None, None).expect("released");
        let single = create_context(false, None).expect("created");
        assert_eq!(make_context_current(Some(single), Some(window), None), Err(WinsysError::BadMatch));
        rebuffer_surface(window, false);
        make_context_current(Some(single), Some(window), None).expect("single-buffered now");
        let green = with_current(|c| c.read_pixels(0, 0, 1, 1, PixelFormat::Rgb, DataType::UnsignedByte));
        assert_eq!(green, [0, 255, 0], "the front buffer's colours");
        make_context_current(None, None, None).expect("released");
    }
}
