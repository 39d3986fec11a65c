//! The colour buffers of the drawable (GL 1.5 §4.2.1, §4.3.2): front and back, glDrawBuffer and
//! glReadBuffer, and the hand-over of a drawable's buffers to the context that is made current
//! on it (GLX, EGL, OSMesa and GLUT all go through [`Context::bind_surface`]).
//!
//! The context draws into `fb`. A double-buffered drawable's other colour buffer is parked
//! beside it; glDrawBuffer swaps colour planes between `fb` and the parked buffers (no copy),
//! so that the rasterizer only ever sees one framebuffer. Depth (and whatever else is not a
//! colour plane) stays in `fb`: a drawable has one depth buffer whichever colour buffer is
//! drawn. [`swap_colour_planes`] is the one place that knows which planes are colour.
//!
//! Drawing into both buffers at once (GL_FRONT_AND_BACK, GL_LEFT of a double-buffered drawable)
//! is not implemented: it draws into the back buffer only and says so on stderr once.

use illum_raster::{Buffers as FbBuffers, Rgba8Framebuffer as Framebuffer};

use super::*;

/// Bits of red, green and blue that the colour buffers store (what visuals and configs report).
pub const COLOR_BITS: u32 = 8;
/// Bits of alpha the colour buffers of a drawable with alpha store.
pub const ALPHA_BITS: u32 = 8;
/// Bits of depth.
pub const DEPTH_BITS: u32 = 24;
/// Bits of stencil of a drawable with a stencil buffer.
pub const STENCIL_BITS: u32 = 8;

/// The buffers of a window-system drawable: every config has alpha and stencil (as Mesa's
/// 32-bit configs with 24 bits of depth and 8 of stencil do).
pub const SURFACE_BUFFERS: FbBuffers = FbBuffers { alpha: true, stencil: true };

/// Swaps the colour planes of `a` and `b` (both of one size).
pub(crate) fn swap_colour_planes(a: &mut Framebuffer, b: &mut Framebuffer) {
    std::mem::swap(&mut a.color, &mut b.color);
}

/// A drawable's buffers, as they are stored while no context draws into them.
#[derive(Debug)]
pub struct SurfaceBuffers {
    /// Every plane; its colour is the back buffer of a double-buffered drawable, the front of a
    /// single-buffered one.
    main: Framebuffer,
    /// A double-buffered drawable's front colour buffer (its other planes are unused).
    front: Option<Framebuffer>,
}

impl SurfaceBuffers {
    /// Buffers of `width × height` (clamped to 1 … [`MAX_VIEWPORT_DIM`]), black, depth 1.
    #[must_use]
    pub fn new(width: u32, height: u32, double: bool) -> SurfaceBuffers {
        let (w, h) = (width.clamp(1, MAX_VIEWPORT_DIM), height.clamp(1, MAX_VIEWPORT_DIM));
        SurfaceBuffers {
            main: Framebuffer::new(w, h, SURFACE_BUFFERS),
            front: double.then(|| Framebuffer::new(w, h, FbBuffers { alpha: true, stencil: false })),
        }
    }

    /// The same buffers single- or double-buffered: the front colour buffer stays what it
    /// shows; a new back buffer starts as a copy of it.
    #[must_use]
    pub fn with_double(self, double: bool) -> SurfaceBuffers {
        match (self.front, double) {
            (Some(front), false) => {
                let mut main = self.main;
                main.color = front.color;
                SurfaceBuffers { main, front: None }
            }
            (None, true) => {
                let mut front =
                    Framebuffer::new(self.main.width, self.main.height, FbBuffers { alpha: true, stencil: false });
                front.color.clone_from(&self.main.color);
                SurfaceBuffers { main: self.main, front: Some(front) }
            }
            (front, _) => SurfaceBuffers { main: self.main, front },
        }
    }

    /// Width and height.
    #[must_use]
    pub fn size(&self) -> (u32, u32) {
        (self.main.width, self.main.height)
    }

    /// Whether there is a back buffer.
    #[must_use]
    pub fn double(&self) -> bool {
        self.front.is_some()
    }

    /// The buffer that is shown: the front colour buffer.
    #[must_use]
    pub fn shown(&self) -> &Framebuffer {
        self.front.as_ref().unwrap_or(&self.main)
    }

    /// The front colour buffer, to load (OSMesa's buffer holds the first contents).
    pub fn shown_mut(&mut self) -> &mut Framebuffer {
        self.front.as_mut().unwrap_or(&mut self.main)
    }

    /// glXSwapBuffers on buffers no context holds: the back buffer's colours become the front's
    /// (the back keeps its contents, which GLX leaves undefined).
    pub fn swap(&mut self) {
        if let Some(front) = self.front.as_mut() {
            front.color.clone_from(&self.main.color);
        }
    }
}

/// A colour buffer of the drawable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Plane {
    Front,
    Back,
    /// Where colours go under glDrawBuffer(GL_NONE): written and never shown.
    Discard,
}

/// The colour-buffer state of a context.
#[derive(Debug)]
pub(crate) struct ColourBuffers {
    /// glDrawBuffer's and glReadBuffer's values.
    pub(crate) draw: u32,
    pub(crate) read: u32,
    /// The plane `fb`'s colour is now.
    in_fb: Plane,
    /// The drawable's other colour planes, each while it is not in `fb`.
    front: Option<Framebuffer>,
    back: Option<Framebuffer>,
    discard: Option<Framebuffer>,
    warned_both: bool,
}

impl ColourBuffers {
    pub(crate) fn new(double: bool) -> ColourBuffers {
        let initial = if double { GL_BACK } else { GL_FRONT };
        ColourBuffers {
            draw: initial,
            read: initial,
            in_fb: if double { Plane::Back } else { Plane::Front },
            front: None,
            back: None,
            discard: None,
            warned_both: false,
        }
    }

    /// After a resize: the parked planes are of the old size; they start again black.
    pub(crate) fn resized(&mut self) {
        self.front = None;
        self.back = None;
        self.discard = None;
    }

    fn parked(&mut self, p: Plane) -> &mut Option<Framebuffer> {
        match p {
            Plane::Front => &mut self.front,
            Plane::Back => &mut self.back,
            Plane::Discard => &mut self.discard,
        }
    }
}

/// GL_FRONT_LEFT, GL_FRONT_RIGHT, GL_BACK_LEFT, GL_BACK_RIGHT, GL_LEFT, GL_RIGHT,
/// GL_FRONT_AND_BACK, GL_AUX0.
const FRONT_LEFT: u32 = 0x0400;
const FRONT_RIGHT: u32 = 0x0401;
const BACK_LEFT: u32 = 0x0402;
const BACK_RIGHT: u32 = 0x0403;
const LEFT: u32 = 0x0406;
const RIGHT: u32 = 0x0407;
const FRONT_AND_BACK: u32 = 0x0408;
const AUX0: u32 = 0x0409;
const AUX3: u32 = 0x040C;

impl Context {
    /// Whether the context's drawables have a back buffer.
    #[must_use]
    pub fn double_buffered(&self) -> bool {
        self.double_buffered
    }

    /// The colour plane `mode` names for drawing: `Ok(None)` for both front and back; the GL
    /// error for a name that is not a buffer (INVALID_ENUM) or a buffer that does not exist
    /// (INVALID_OPERATION: a back buffer of a single-buffered drawable, right or aux buffers).
    fn draw_plane(&self, mode: u32) -> Result<Option<Plane>, GlError> {
        let double = self.double_buffered;
        match mode {
            0 => Ok(Some(Plane::Discard)),
            GL_FRONT | FRONT_LEFT => Ok(Some(Plane::Front)),
            GL_BACK | BACK_LEFT if double => Ok(Some(Plane::Back)),
            LEFT | FRONT_AND_BACK if double => Ok(None),
            LEFT | FRONT_AND_BACK => Ok(Some(Plane::Front)),
            GL_BACK | BACK_LEFT | FRONT_RIGHT | BACK_RIGHT | RIGHT | AUX0..=AUX3 => Err(GlError::InvalidOperation),
            _ => Err(GlError::InvalidEnum),
        }
    }

    /// The colour plane `mode` names for reading (GL 2.1 §4.3.2).
    fn read_plane(&self, mode: u32) -> Result<Plane, GlError> {
        match mode {
            GL_FRONT | FRONT_LEFT | LEFT => Ok(Plane::Front),
            GL_BACK | BACK_LEFT if self.double_buffered => Ok(Plane::Back),
            GL_BACK | BACK_LEFT | FRONT_RIGHT | BACK_RIGHT | RIGHT | AUX0..=AUX3 => Err(GlError::InvalidOperation),
            _ => Err(GlError::InvalidEnum),
        }
    }

    /// Makes `fb`'s colour plane `p`, parking the one it held.
    fn select_plane(&mut self, p: Plane) {
        let held = self.colour.in_fb;
        if held == p {
            return;
        }
        self.pending.flush(&mut self.fb);
        let (w, h) = (self.fb.width, self.fb.height);
        let mut incoming = self.colour.parked(p).take().unwrap_or_else(|| Framebuffer::new(w, h, self.fb.buffers()));
        swap_colour_planes(&mut self.fb, &mut incoming);
        *self.colour.parked(held) = Some(incoming);
        self.colour.in_fb = p;
    }

    /// Whether drawing goes into the front buffer (so that glFlush shows it).
    #[must_use]
    pub fn draws_front(&self) -> bool {
        self.colour.in_fb == Plane::Front
    }

    /// glDrawBuffer.
    pub fn draw_buffer(&mut self, mode: u32) {
        if !self.state_command(|| Command::DrawBuffer(mode)) {
            return;
        }
        let plane = match self.draw_plane(mode) {
            Ok(p) => p,
            Err(e) => return self.record_error(e),
        };
        self.colour.draw = mode;
        let plane = plane.unwrap_or_else(|| {
            if !self.colour.warned_both {
                self.colour.warned_both = true;
                eprintln!(
                    "illum-gl: glDrawBuffer(0x{mode:04X}) names the front and the back buffer; drawing into both at once \
                     is not implemented, so this context draws into the back buffer only"
                );
            }
            Plane::Back
        });
        self.select_plane(plane);
    }

    /// glReadBuffer.
    pub fn read_buffer(&mut self, mode: u32) {
        if !self.state_command(|| Command::ReadBuffer(mode)) {
            return;
        }
        match self.read_plane(mode) {
            Ok(_) => self.colour.read = mode,
            Err(e) => self.record_error(e),
        }
    }

    /// The read buffer's colours and the depth buffer (row-major from the bottom left, as
    /// `fb.color`) and the stencil buffer, after drawing everything pending.
    pub(crate) fn read_planes(&mut self) -> (&[[u8; 4]], &[f32], &[u8]) {
        self.pending.flush(&mut self.fb);
        let want = self.read_plane(self.colour.read).unwrap_or(Plane::Front);
        if want == self.colour.in_fb {
            return (&self.fb.color, &self.fb.depth, &self.fb.stencil);
        }
        let (w, h) = (self.fb.width, self.fb.height);
        let parked = self.colour.parked(want).get_or_insert_with(|| Framebuffer::new(w, h, self.fb.buffers()));
        (&parked.color, &self.fb.depth, &self.fb.stencil)
    }

    /// glXSwapBuffers (and eglSwapBuffers, glutSwapBuffers) for this context's drawable: draws
    /// what is pending, then the back buffer's colours become the front's. Nothing for a
    /// single-buffered drawable.
    pub fn swap_buffers(&mut self) {
        if !self.double_buffered {
            return self.flush();
        }
        self.pending.flush(&mut self.fb);
        let back = if self.colour.in_fb == Plane::Back { &self.fb } else { self.colour.back.as_ref().expect("parked") };
        let colours = back.color.clone();
        match self.colour.in_fb {
            Plane::Front => self.fb.color = colours,
            _ => {
                let (w, h) = (self.fb.width, self.fb.height);
                self.colour.front.get_or_insert_with(|| Framebuffer::new(w, h, self.fb.buffers())).color = colours;
            }
        }
    }

    /// The colour buffer that is shown (the front), top row first, after drawing what is pending.
    pub fn front_image(&mut self) -> Image {
        self.pending.flush(&mut self.fb);
        if self.colour.in_fb == Plane::Front {
            return self.fb.to_image();
        }
        match self.colour.front.as_ref() {
            Some(f) => f.to_image(),
            None => Framebuffer::new(self.fb.width, self.fb.height, self.fb.buffers()).to_image(),
        }
    }

    /// Calls `f` with the front colour buffer, after drawing what is pending (for putting it on
    /// screen without a copy).
    pub fn with_front<R>(&mut self, f: impl FnOnce(&Framebuffer) -> R) -> R {
        self.pending.flush(&mut self.fb);
        if self.colour.in_fb == Plane::Front {
            return f(&self.fb);
        }
        let (w, h) = (self.fb.width, self.fb.height);
        f(self.colour.front.get_or_insert_with(|| Framebuffer::new(w, h, self.fb.buffers())))
    }

    /// Makes the context draw into `surface` (a drawable made current) and gives back the buffers
    /// it drew into until now, with everything pending drawn. The draw buffer chosen by
    /// glDrawBuffer stays chosen. `surface` must be single- or double-buffered as the context
    /// is (the window systems check this: BadMatch).
    pub fn bind_surface(&mut self, surface: SurfaceBuffers) -> SurfaceBuffers {
        self.pending.flush(&mut self.fb);
        let draw = self.colour.in_fb;
        let base = if self.double_buffered { Plane::Back } else { Plane::Front };
        self.select_plane(base);
        let (w, h) = (self.fb.width, self.fb.height);
        let old_front = if self.double_buffered {
            Some(self.colour.front.take().unwrap_or_else(|| Framebuffer::new(w, h, self.fb.buffers())))
        } else {
            None
        };
        self.colour.discard = None;
        let old = SurfaceBuffers { main: std::mem::replace(&mut self.fb, surface.main), front: old_front };
        self.colour.front = surface.front;
        self.colour.in_fb = base;
        self.select_plane(draw);
        old
    }

    /// glXCopyContext's copy: the attribute groups of `mask` (glPushAttrib's bits) become
    /// `dst`'s, through the attribute stack (so they copy exactly what glPopAttrib restores).
    pub fn copy_attribs_to(&mut self, dst: &mut Context, mask: u32) {
        self.pending.flush(&mut self.fb);
        let (saved_error, saved_dst_error) = (self.error.take(), dst.error.take());
        self.push_attrib(mask);
        if let Some(a) = self.attrib_stack.pop() {
            dst.attrib_stack.push(a);
            dst.pop_attrib();
        }
        (self.error, dst.error) = (saved_error, saved_dst_error);
    }

    /// A context's viewport and scissor start as its first drawable's size (GLX 1.4 §3.3.7);
    /// `first_time` is whether this is the first time it is made current.
    pub fn surface_bound(&mut self, first_time: bool) {
        if first_time {
            let (width, height) = (self.fb.width, self.fb.height);
            self.viewport = Viewport { x: 0, y: 0, width, height };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn red_at(gl: &mut Context) -> u8 {
        gl.read_pixels(0, 0, 1, 1, PixelFormat::Rgb, DataType::UnsignedByte)[0]
    }

    #[test]
    fn the_front_shows_the_back_after_a_swap_and_reads_follow_the_read_buffer() {
        let mut gl = Context::new(4, 4);
        gl.set_double_buffered(true);
        let old = gl.bind_surface(SurfaceBuffers::new(4, 4, true));
        assert_eq!(old.size(), (4, 4));
        assert_eq!(gl.get(GL_DOUBLEBUFFER).expect("valid").values, [1.0]);
        gl.clear_color(1.0, 0.0, 0.0, 1.0);
        gl.clear(ClearBuffers { color: true, depth: true, stencil: false });
        assert_eq!(red_at(&mut gl), 255, "the back buffer is read by default");
        gl.read_buffer(GL_FRONT);
        assert_eq!(red_at(&mut gl), 0, "the front is still black");
        gl.swap_buffers();
        assert_eq!(red_at(&mut gl), 255, "the front shows what was drawn");
        // Drawing into the front leaves the back alone.
        gl.draw_buffer(GL_FRONT);
        gl.clear_color(0.0, 0.0, 0.0, 1.0);
        gl.clear(ClearBuffers { color: true, depth: false, stencil: false });
        assert_eq!(red_at(&mut gl), 0);
        gl.read_buffer(GL_BACK);
        assert_eq!(red_at(&mut gl), 255);
        let image = gl.front_image();
        assert_eq!(image.get(0, 0), illum_core::Color::BLACK);
        // The buffers travel with the drawable: bound elsewhere and back, they are the same.
        let taken = gl.bind_surface(SurfaceBuffers::new(2, 2, true));
        assert_eq!(taken.shown().color[0], [0, 0, 0, 255], "cleared to opaque black");
        assert_eq!(taken.main.color[0][0], 255);
        gl.bind_surface(taken);
        assert_eq!(gl.get(0x0C01).expect("valid").values, [f64::from(GL_FRONT)]);
        assert_eq!(red_at(&mut gl), 255);
    }

    #[test]
    fn buffers_that_do_not_exist_are_refused() {
        let mut gl = Context::new(2, 2);
        gl.draw_buffer(GL_BACK);
        assert_eq!(gl.get_error(), Some(GlError::InvalidOperation), "single-buffered");
        gl.read_buffer(0x0401);
        assert_eq!(gl.get_error(), Some(GlError::InvalidOperation), "no right buffer");
        gl.draw_buffer(0x1234);
        assert_eq!(gl.get_error(), Some(GlError::InvalidEnum));
        gl.draw_buffer(0);
        gl.clear_color(1.0, 1.0, 1.0, 1.0);
        gl.clear(ClearBuffers { color: true, depth: false, stencil: false });
        assert_eq!(red_at(&mut gl), 0, "GL_NONE discards colours");
        assert_eq!(gl.get_error(), None);
    }
}
