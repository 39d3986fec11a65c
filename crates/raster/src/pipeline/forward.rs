//! The forward path: every fragment of every triangle is shaded and taken through the
//! per-fragment operations ([`crate::fragment`]) in primitive order, as GL describes it. The
//! deferred path of [`super`] shades only the last visible fragment of each pixel, which is
//! equivalent only when nothing reads the framebuffer or discards fragments; draws with
//! blending, the alpha or stencil test, a logic op, a colour mask, an alpha buffer, fog or
//! textures come here.
//!
//! Triangles are set up and binned exactly as for the deferred path; each band of rows is one
//! task, its triangles in submission order, so the image does not depend on the number of
//! threads. Within a triangle's row run the operations follow [`crate::fragment::process`]:
//! depth and the varyings are computed with the deferred path's arithmetic, and without an alpha
//! test the stencil and depth tests run before shading (their results do not depend on the
//! colour), so only fragments that reach the blend are shaded.

use illum_core::isa::Isa;

use super::*;
use crate::fragment::{Blend, BlendEquation, BlendFactor, FragmentOps, to_unorm8};

/// Most varyings a vertex may carry on the forward path (colours of both sides, the fog
/// coordinate, four texture units of four coordinates).
pub const MAX_FORWARD_VARYINGS: usize = 48;

/// Pixels of a row run processed together.
pub const BLOCK: usize = 64;

/// A fragment as the forward path hands it to a [`FragmentShader`].
#[derive(Clone, Copy, Debug)]
pub struct Fragment<'a> {
    /// Window x of the pixel.
    pub x: i32,
    /// Window y of the pixel (up).
    pub y: i32,
    /// Window depth.
    pub z: f32,
    /// Whether the primitive is front-facing (polygons; lines and points are).
    pub front: bool,
    /// The primitive's index: the triangle's in the batch, or the line's or point's as the
    /// caller of [`process_fragment`] numbers it.
    pub prim: u32,
    /// The varyings at the pixel centre, perspective-correct.
    pub varyings: &'a [f32],
    planes: Option<Planes<'a>>,
}

/// A triangle's interpolation, for [`Fragment::varyings_at`].
#[derive(Clone, Copy, Debug)]
struct Planes<'a> {
    interp: &'a Interp,
    verts: &'a [[f32; MAX_FORWARD_VARYINGS]; 3],
}

impl Planes<'_> {
    /// The barycentric weights at pixel (x, y), with the deferred path's arithmetic.
    #[inline(always)]
    fn weights(&self, x: i32, y: i32) -> [f32; 3] {
        let s = self.interp;
        let dx = (x - i32::from(s.x0)) as f32;
        let dy = (y - i32::from(s.y0)) as f32;
        let l1 = s.l1[0] * dx + s.l1[1] * dy + s.l1[2];
        let l2 = s.l2[0] * dx + s.l2[1] * dy + s.l2[2];
        let wl = [(1.0 - l1 - l2) * s.inv_w[0], l1 * s.inv_w[1], l2 * s.inv_w[2]];
        let inv = 1.0 / (wl[0] + wl[1] + wl[2]);
        [wl[0] * inv, wl[1] * inv, wl[2] * inv]
    }
}

impl Fragment<'_> {
    /// A fragment of a line or point, whose varyings are constant for [`Fragment::varyings_at`].
    #[must_use]
    pub fn new(x: i32, y: i32, z: f32, front: bool, prim: u32, varyings: &[f32]) -> Fragment<'_> {
        Fragment { x, y, z, front, prim, varyings, planes: None }
    }

    /// Varyings `first..first + out.len()` at pixel (x, y) of the same primitive, with the
    /// arithmetic of [`Fragment::varyings`] (a triangle's planes extend past its edges, so that
    /// the pixels of a 2×2 quad that the triangle does not cover have values, as a GPU's helper
    /// pixels do). For lines and points: the fragment's own values.
    pub fn varyings_at(&self, x: i32, y: i32, first: usize, out: &mut [f32]) {
        match &self.planes {
            Some(p) => {
                let b = p.weights(x, y);
                for (k, o) in out.iter_mut().enumerate() {
                    let k = first + k;
                    *o = b[0] * p.verts[0][k] + b[1] * p.verts[1][k] + b[2] * p.verts[2][k];
                }
            }
            None => out.copy_from_slice(&self.varyings[first..first + out.len()]),
        }
    }
}

/// Computes the colour of a fragment on the forward path.
pub trait FragmentShader: Sync {
    /// The fragment's RGBA, each in [0, 1] (values outside are clamped when stored).
    fn shade(&self, frag: &Fragment<'_>) -> [f32; 4];

    /// Whether the forward path should hand whole runs to [`FragmentShader::shade_run`] (worth
    /// it where shading a run in lanes costs much less than shading its fragments one by one).
    const RUNS: bool = false;

    /// The colours of a run of one triangle's fragments (at most [`BLOCK`] pixels of a row),
    /// in lanes: fragment `j` is at pixel (`run.x0 + j`, `run.y`) and has varying `k`
    /// `run.varyings[k][j]`. Only the colours of the pixels `run.alive` keeps are used (the
    /// others may be shaded or not). The default calls [`FragmentShader::shade`] for each; an
    /// override must give the same colours bit for bit.
    fn shade_run(&self, run: &FragmentRun<'_>, out: &mut [[f32; 4]]) {
        let mut vary = [0f32; MAX_FORWARD_VARYINGS];
        for (j, out) in out.iter_mut().enumerate() {
            if run.alive[j] {
                *out = self.shade(&run.fragment(j, &mut vary));
            }
        }
    }
}

/// A run of fragments of one triangle on one row, in lanes ([`FragmentShader::shade_run`]).
#[derive(Clone, Copy, Debug)]
pub struct FragmentRun<'a> {
    /// Window x of the first pixel.
    pub x0: i32,
    /// Window y of the row (up).
    pub y: i32,
    /// Each pixel's window depth.
    pub z: &'a [f32],
    /// Whether each pixel passed the tests before shading (and is to be shaded).
    pub alive: &'a [bool],
    /// Whether the triangle is front-facing.
    pub front: bool,
    /// The triangle's index in the batch.
    pub prim: u32,
    /// Varying `k` of pixel `j` is `varyings[k][j]`.
    pub varyings: &'a [[f32; BLOCK]],
    planes: Planes<'a>,
}

impl FragmentRun<'_> {
    /// Pixels in the run.
    #[must_use]
    pub fn len(&self) -> usize {
        self.z.len()
    }

    /// Whether the run has no pixels.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.z.is_empty()
    }

    /// Fragment `j` of the run, its varyings gathered into `vary`.
    pub fn fragment<'v>(&'v self, j: usize, vary: &'v mut [f32; MAX_FORWARD_VARYINGS]) -> Fragment<'v> {
        let stride = self.varyings.len();
        for (dst, lane) in vary.iter_mut().zip(self.varyings) {
            *dst = lane[j];
        }
        Fragment {
            x: self.x0 + j as i32,
            y: self.y,
            z: self.z[j],
            front: self.front,
            prim: self.prim,
            varyings: &vary[..stride],
            planes: Some(self.planes),
        }
    }
}

/// Draws `batch` into `fb` with `shader` through every per-fragment operation of `state`.
pub fn draw_triangles_forward<F: FragmentShader>(
    fb: &mut Rgba8Framebuffer,
    state: &DrawState,
    batch: &Batch<'_>,
    shader: &F,
) {
    draw_triangles_forward_with(Isa::detect(), fb, state, batch, shader);
}

/// [`draw_triangles_forward`] with the instructions of `isa`: the same pixels on each.
pub fn draw_triangles_forward_with<F: FragmentShader>(
    isa: Isa,
    fb: &mut Rgba8Framebuffer,
    state: &DrawState,
    batch: &Batch<'_>,
    shader: &F,
) {
    let (width, height) = (fb.width, fb.height);
    let band_px = BAND_ROWS as usize * width as usize;
    let alpha = fb.alpha;
    // GL 1.5 §4.1.5: without a stencil buffer the stencil test always passes and nothing is
    // written.
    let mut ops = state.ops;
    if fb.stencil.is_empty() {
        ops.stencil = None;
    }
    let Rgba8Framebuffer { color, depth, stencil, .. } = fb;
    for_each_pass(width, height, state, batch, MAX_FORWARD_VARYINGS, |chunks| {
        let ctx = ForwardBand { chunks, batch, state, ops: &ops, shader, width: width as usize, alpha, isa };
        let rows = color.par_chunks_mut(band_px).zip(depth.par_chunks_mut(band_px)).enumerate();
        if stencil.is_empty() {
            rows.for_each(|(band, (color, depth))| ctx.band(band, color, depth, &mut []));
        } else {
            rows.zip(stencil.par_chunks_mut(band_px))
                .for_each(|((band, (color, depth)), stencil)| ctx.band(band, color, depth, stencil));
        }
    });
}

/// The lanes of a run, kept for all the runs of a band (so that they are not cleared for
/// each run).
struct RunScratch {
    /// Barycentric weights of each pixel.
    b: [[f32; BLOCK]; 3],
    /// Varying `k` of pixel `j` is `vary[k][j]`.
    vary: [[f32; BLOCK]; MAX_FORWARD_VARYINGS],
    /// The shader's colours.
    rgba: [[f32; 4]; BLOCK],
}

impl RunScratch {
    fn new() -> RunScratch {
        RunScratch { b: [[0.0; BLOCK]; 3], vary: [[0.0; BLOCK]; MAX_FORWARD_VARYINGS], rgba: [[0.0; 4]; BLOCK] }
    }
}

illum_core::multiversion! {
    /// One band of the forward path ([`ForwardBand::band_any`], with the shader inlined)
    /// compiled for `isa`: the same IEEE operations on every copy, so the same pixels.
    fn forward_band<F: FragmentShader>(
        isa: Isa,
        ctx: &ForwardBand<'_, F>,
        band: usize,
        color: &mut [[u8; 4]],
        depth: &mut [f32],
        stencil: &mut [u8],
    ) {
        ctx.band_any(band, color, depth, stencil);
    }
}

/// What a band of the forward path reads.
struct ForwardBand<'a, F> {
    chunks: &'a [SetupChunk],
    batch: &'a Batch<'a>,
    state: &'a DrawState,
    ops: &'a FragmentOps,
    shader: &'a F,
    width: usize,
    alpha: bool,
    /// The instructions the band runs with.
    isa: Isa,
}

impl<F: FragmentShader> ForwardBand<'_, F> {
    fn band(&self, band: usize, color: &mut [[u8; 4]], depth: &mut [f32], stencil: &mut [u8]) {
        forward_band(self.isa, self, band, color, depth, stencil);
    }

    #[inline(always)]
    fn band_any(&self, band: usize, color: &mut [[u8; 4]], depth: &mut [f32], stencil: &mut [u8]) {
        let mut scratch = RunScratch::new();
        let y_base = (band as u32 * BAND_ROWS) as i32;
        let rows = color.len() / self.width;
        let y_top = y_base + rows as i32 - 1;
        let stride = self.batch.stride;
        let mut verts = [[0f32; MAX_FORWARD_VARYINGS]; 3];
        for chunk in self.chunks {
            for &t in &chunk.bins[band] {
                let cov = &chunk.coverage[t as usize];
                let interp = &chunk.interp[t as usize];
                for (dst, &r) in verts.iter_mut().zip(&interp.verts) {
                    dst[..stride].copy_from_slice(vertex_varyings(self.batch, chunk, r));
                }
                let planes = Planes { interp, verts: &verts };
                let (ya, yb) = (i32::from(cov.y0).max(y_base), i32::from(cov.y1).min(y_top));
                // The band's covered rows first, then their runs outside the closure, so that
                // the runs' code is compiled into the multiversioned copy (`forward_band`)
                // rather than into a closure of the baseline target.
                let mut spans = [(0i32, 0i32, 0i32); BAND_ROWS as usize];
                let mut count = 0;
                for_each_covered_row(cov, ya, yb, |y, xa, xb| {
                    spans[count] = (y, xa, xb);
                    count += 1;
                });
                for &(y, xa, xb) in &spans[..count] {
                    let base = (y - y_base) as usize * self.width;
                    let mut x = xa;
                    while x <= xb {
                        let end = (x + BLOCK as i32 - 1).min(xb);
                        let r = base + x as usize..=base + end as usize;
                        let st = if stencil.is_empty() { &mut [][..] } else { &mut stencil[r.clone()] };
                        self.run(cov, &planes, y, x, &mut color[r.clone()], &mut depth[r], st, &mut scratch);
                        x = end + 1;
                    }
                }
            }
        }
    }

    /// Pixels x0.. of row y (at most [`BLOCK`]) of one triangle: their colour, depth and
    /// stencil slices.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn run(
        &self,
        cov: &Coverage,
        planes: &Planes<'_>,
        y: i32,
        x0: i32,
        color: &mut [[u8; 4]],
        depth: &mut [f32],
        stencil: &mut [u8],
        scratch: &mut RunScratch,
    ) {
        let n = color.len();
        let ops = self.ops;
        // Window depth, with the deferred path's arithmetic (see `cover`).
        let zy = cov.z[1] * (y - i32::from(cov.oy)) as f32;
        let dx0 = x0 - i32::from(cov.ox);
        let mut z = [0f32; BLOCK];
        for (k, z) in z.iter_mut().enumerate().take(n) {
            *z = (cov.z[0] * (dx0 + k as i32) as f32 + zy + cov.z[2]).clamp(0.0, 1.0);
        }
        let mut alive = [true; BLOCK];
        let mut src = [[0u8; 4]; BLOCK];
        let mut shaded = false;
        if let Some((func, reference)) = ops.alpha_test {
            // The alpha test comes before the stencil and depth tests, which write.
            self.shade(planes, y, x0, &z[..n], &alive[..n], &mut src[..n], scratch);
            shaded = true;
            for (a, s) in alive.iter_mut().zip(&src).take(n) {
                *a = func.compare(s[3], reference);
            }
        }
        if let Some(s) = &ops.stencil {
            for k in 0..n {
                if !alive[k] {
                    continue;
                }
                let stored = stencil[k];
                if !s.passes(stored) {
                    stencil[k] = s.update(s.fail, stored);
                    alive[k] = false;
                    continue;
                }
                let pass = self.state.depth_test.is_none_or(|f| f.passes(z[k], depth[k]));
                if pass {
                    if self.state.depth_test.is_some() && self.state.depth_write {
                        depth[k] = z[k];
                    }
                    stencil[k] = s.update(s.depth_pass, stored);
                } else {
                    stencil[k] = s.update(s.depth_fail, stored);
                    alive[k] = false;
                }
            }
        } else if let Some(func) = self.state.depth_test {
            let write = self.state.depth_write;
            match func {
                DepthFunc::Less => depth_lanes(&z[..n], depth, &mut alive[..n], write, |a, b| a < b),
                DepthFunc::LessEqual => depth_lanes(&z[..n], depth, &mut alive[..n], write, |a, b| a <= b),
                f => depth_lanes(&z[..n], depth, &mut alive[..n], write, |a, b| f.passes(a, b)),
            }
        }
        if !shaded {
            self.shade(planes, y, x0, &z[..n], &alive[..n], &mut src[..n], scratch);
        }
        combine_run(ops, &src[..n], &alive[..n], color, self.alpha);
    }

    /// The 8-bit colours of the pixels of a run that are `alive`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn shade(
        &self,
        planes: &Planes<'_>,
        y: i32,
        x0: i32,
        z: &[f32],
        alive: &[bool],
        out: &mut [[u8; 4]],
        scratch: &mut RunScratch,
    ) {
        if F::RUNS {
            return self.shade_run(planes, y, x0, z, alive, out, scratch);
        }
        let stride = self.batch.stride;
        let mut vary = [0f32; MAX_FORWARD_VARYINGS];
        let s = planes.interp;
        for (k, out) in out.iter_mut().enumerate() {
            if !alive[k] {
                continue;
            }
            let x = x0 + k as i32;
            let b = planes.weights(x, y);
            for (j, v) in vary.iter_mut().enumerate().take(stride) {
                *v = b[0] * planes.verts[0][j] + b[1] * planes.verts[1][j] + b[2] * planes.verts[2][j];
            }
            let frag = Fragment {
                x,
                y,
                z: z[k],
                front: s.front,
                prim: s.tri_idx,
                varyings: &vary[..stride],
                planes: Some(*planes),
            };
            *out = self.shader.shade(&frag).map(to_unorm8);
        }
    }

    /// [`ForwardBand::shade`] through [`FragmentShader::shade_run`]: the run's weights and
    /// varyings in lanes, with [`Planes::weights`]'s arithmetic, then the shader on all of it.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn shade_run(
        &self,
        planes: &Planes<'_>,
        y: i32,
        x0: i32,
        z: &[f32],
        alive: &[bool],
        out: &mut [[u8; 4]],
        scratch: &mut RunScratch,
    ) {
        let n = out.len();
        let stride = self.batch.stride;
        let s = planes.interp;
        let RunScratch { b, vary, rgba } = scratch;
        let dy = (y - i32::from(s.y0)) as f32;
        let dx0 = x0 - i32::from(s.x0);
        // Three planes written per pixel: indexed rather than zipped three ways.
        #[allow(clippy::needless_range_loop)]
        for k in 0..n {
            let dx = (dx0 + k as i32) as f32;
            let l1 = s.l1[0] * dx + s.l1[1] * dy + s.l1[2];
            let l2 = s.l2[0] * dx + s.l2[1] * dy + s.l2[2];
            let wl = [(1.0 - l1 - l2) * s.inv_w[0], l1 * s.inv_w[1], l2 * s.inv_w[2]];
            let inv = 1.0 / (wl[0] + wl[1] + wl[2]);
            b[0][k] = wl[0] * inv;
            b[1][k] = wl[1] * inv;
            b[2][k] = wl[2] * inv;
        }
        for (j, lane) in vary.iter_mut().enumerate().take(stride) {
            let (v0, v1, v2) = (planes.verts[0][j], planes.verts[1][j], planes.verts[2][j]);
            for k in 0..n {
                lane[k] = b[0][k] * v0 + b[1][k] * v1 + b[2][k] * v2;
            }
        }
        let run = FragmentRun {
            x0,
            y,
            z,
            alive,
            front: s.front,
            prim: s.tri_idx,
            varyings: &vary[..stride],
            planes: *planes,
        };
        self.shader.shade_run(&run, &mut rgba[..n]);
        // Every pixel converted, as one flat loop over the components (which vectorises); the
        // colours of the pixels `alive` drops are not used.
        for (o, &c) in out.as_flattened_mut().iter_mut().zip(rgba[..n].as_flattened()) {
            *o = to_unorm8(c);
        }
    }
}

/// The depth test of a run in lanes (as the deferred path's `cover`): `alive` keeps the pixels
/// that pass, whose depth is written where `write` holds.
#[inline(always)]
fn depth_lanes(z: &[f32], depth: &mut [f32], alive: &mut [bool], write: bool, passes: impl Fn(f32, f32) -> bool) {
    for ((z, d), a) in z.iter().zip(depth.iter_mut()).zip(alive.iter_mut()) {
        let pass = passes(*z, *d);
        if write && pass {
            *d = *z;
        }
        *a = pass;
    }
}

/// Blending (or the logic op) and the colour mask of a run's `alive` pixels into `color`.
#[inline(always)]
fn combine_run(ops: &FragmentOps, src: &[[u8; 4]], alive: &[bool], color: &mut [[u8; 4]], alpha: bool) {
    if ops.logic_op.is_none()
        && let Some(b) = &ops.blend
    {
        let mut out = [[0u8; 4]; BLOCK];
        let n = src.len();
        blend_run(b, src, color, &mut out[..n]);
        for k in 0..n {
            if alive[k] {
                color[k] = mask(ops.color_mask, out[k], color[k], alpha);
            }
        }
        return;
    }
    if ops.logic_op.is_none() {
        // Neither blending nor a logic op: the source through the colour mask
        // (FragmentOps::combine's last step).
        for k in 0..src.len() {
            if alive[k] {
                color[k] = mask(ops.color_mask, src[k], color[k], alpha);
            }
        }
        return;
    }
    for k in 0..src.len() {
        if alive[k] {
            color[k] = ops.combine(src[k], color[k], alpha);
        }
    }
}

/// The colour mask: channels that are off keep the stored value; alpha is 255 without an alpha
/// buffer.
#[inline(always)]
fn mask(m: [bool; 4], c: [u8; 4], d: [u8; 4], alpha: bool) -> [u8; 4] {
    let mut out: [u8; 4] = std::array::from_fn(|ch| if m[ch] { c[ch] } else { d[ch] });
    if !alpha {
        out[3] = 255;
    }
    out
}

/// [`Blend::apply`] of every pixel of a run: the channels split into planes of 16-bit values,
/// the factors chosen once per run, then each channel computed over the run's pixels with the
/// same 8-bit operations (a·b/255 as [`mul8`] rounds it, which never exceeds 16 bits, and
/// saturation at 0 and 255), so that it vectorises; a test holds it to [`Blend::apply`].
#[inline(always)]
fn blend_run(b: &Blend, src: &[[u8; 4]], dst: &[[u8; 4]], out: &mut [[u8; 4]]) {
    let n = src.len();
    let mut s = [[0u16; BLOCK]; 4];
    let mut d = [[0u16; BLOCK]; 4];
    for k in 0..n {
        for ch in 0..4 {
            s[ch][k] = u16::from(src[k][ch]);
            d[ch][k] = u16::from(dst[k][ch]);
        }
    }
    let mut res = [[0u16; BLOCK]; 4];
    let mut fs = [0u16; BLOCK];
    let mut fd = [0u16; BLOCK];
    for ch in 0..4 {
        let (sf, df, eq) =
            if ch < 3 { (b.src_rgb, b.dst_rgb, b.eq_rgb) } else { (b.src_alpha, b.dst_alpha, b.eq_alpha) };
        let (sc, dc, o) = (&s[ch][..n], &d[ch][..n], &mut res[ch][..n]);
        if !matches!(eq, BlendEquation::Min | BlendEquation::Max) {
            factor_run(sf, ch, &s, &d, b.color, &mut fs[..n]);
            factor_run(df, ch, &s, &d, b.color, &mut fd[..n]);
        }
        let (fs, fd) = (&fs[..n], &fd[..n]);
        match eq {
            BlendEquation::Add => {
                for k in 0..n {
                    o[k] = (mul16(sc[k], fs[k]) + mul16(dc[k], fd[k])).min(255);
                }
            }
            BlendEquation::Subtract => {
                for k in 0..n {
                    o[k] = mul16(sc[k], fs[k]).saturating_sub(mul16(dc[k], fd[k]));
                }
            }
            BlendEquation::ReverseSubtract => {
                for k in 0..n {
                    o[k] = mul16(dc[k], fd[k]).saturating_sub(mul16(sc[k], fs[k]));
                }
            }
            BlendEquation::Min => {
                for k in 0..n {
                    o[k] = sc[k].min(dc[k]);
                }
            }
            BlendEquation::Max => {
                for k in 0..n {
                    o[k] = sc[k].max(dc[k]);
                }
            }
        }
    }
    for (k, out) in out.iter_mut().enumerate() {
        *out = [res[0][k] as u8, res[1][k] as u8, res[2][k] as u8, res[3][k] as u8];
    }
}

/// [`mul8`] of two values in 0..=255 held in 16 bits: a·b ≤ 65,025, and the rounding's sums stay
/// below 2^16.
#[inline(always)]
fn mul16(a: u16, b: u16) -> u16 {
    let t = a * b;
    let t = t + (t >> 8);
    (t + 128) >> 8
}

/// The factor `f` of channel `ch` for each pixel of a run whose source and destination channels
/// are the planes `s` and `d`.
#[inline(always)]
fn factor_run(f: BlendFactor, ch: usize, s: &[[u16; BLOCK]; 4], d: &[[u16; BLOCK]; 4], c: [u8; 4], out: &mut [u16]) {
    let n = out.len();
    let c = c.map(u16::from);
    let (sc, sa, dc, da) = (&s[ch][..n], &s[3][..n], &d[ch][..n], &d[3][..n]);
    match f {
        BlendFactor::Zero => out.fill(0),
        BlendFactor::One => out.fill(255),
        BlendFactor::SrcColor => out.copy_from_slice(sc),
        BlendFactor::OneMinusSrcColor => (0..n).for_each(|k| out[k] = 255 - sc[k]),
        BlendFactor::DstColor => out.copy_from_slice(dc),
        BlendFactor::OneMinusDstColor => (0..n).for_each(|k| out[k] = 255 - dc[k]),
        BlendFactor::SrcAlpha => out.copy_from_slice(sa),
        BlendFactor::OneMinusSrcAlpha => (0..n).for_each(|k| out[k] = 255 - sa[k]),
        BlendFactor::DstAlpha => out.copy_from_slice(da),
        BlendFactor::OneMinusDstAlpha => (0..n).for_each(|k| out[k] = 255 - da[k]),
        BlendFactor::ConstantColor => out.fill(c[ch]),
        BlendFactor::OneMinusConstantColor => out.fill(255 - c[ch]),
        BlendFactor::ConstantAlpha => out.fill(c[3]),
        BlendFactor::OneMinusConstantAlpha => out.fill(255 - c[3]),
        BlendFactor::SrcAlphaSaturate => {
            if ch == 3 {
                out.fill(255);
            } else {
                (0..n).for_each(|k| out[k] = sa[k].min(255 - da[k]));
            }
        }
    }
}

/// One fragment of a line or point through the per-fragment operations: `shader` gives its
/// colour (after the alpha test's place in the order, so that a fragment the scissor rejects is
/// not shaded). `bounds` are the state's ([`DrawState::bounds`]).
pub fn process_fragment<F: FragmentShader>(
    fb: &mut Rgba8Framebuffer,
    state: &DrawState,
    bounds: (i32, i32, i32, i32),
    frag: &Fragment<'_>,
    shader: &F,
) -> crate::fragment::Outcome {
    let (x0, y0, x1, y1) = bounds;
    if frag.x < x0 || frag.x > x1 || frag.y < y0 || frag.y > y1 {
        return crate::fragment::Outcome::Owned;
    }
    let st = crate::fragment::FragmentState {
        bounds,
        depth_test: state.depth_test,
        depth_write: state.depth_write,
        ops: &state.ops,
    };
    crate::fragment::process(fb, &st, frag.x, frag.y, frag.z, shader.shade(frag))
}

/// The readable reference of [`draw_triangles_forward`]: each set-up triangle in submission
/// order, each pixel it covers in turn, its varyings from the triangle's planes, its colour from
/// [`FragmentShader::shade`] (never [`FragmentShader::shade_run`]), then `fragment::process`
/// (the per-fragment operations in the specification's order, one fragment at a time). The
/// forward path and every shader's runs are tested bit for bit against it.
pub fn draw_triangles_reference<F: FragmentShader>(
    fb: &mut Rgba8Framebuffer,
    state: &DrawState,
    batch: &Batch<'_>,
    shader: &F,
) {
    let Some(bounds) = state.bounds(fb.width, fb.height) else { return };
    let mut ops = state.ops;
    if fb.stencil.is_empty() {
        ops.stencil = None;
    }
    let st = crate::fragment::FragmentState {
        bounds,
        depth_test: state.depth_test,
        depth_write: state.depth_write,
        ops: &ops,
    };
    let stride = batch.stride;
    for_each_pass(fb.width, fb.height, state, batch, MAX_FORWARD_VARYINGS, |chunks| {
        for chunk in chunks {
            for (cov, interp) in chunk.coverage.iter().zip(&chunk.interp) {
                let mut verts = [[0f32; MAX_FORWARD_VARYINGS]; 3];
                for (dst, &r) in verts.iter_mut().zip(&interp.verts) {
                    dst[..stride].copy_from_slice(vertex_varyings(batch, chunk, r));
                }
                let planes = Planes { interp, verts: &verts };
                for_each_covered(cov, cov.y0.into(), cov.y1.into(), |x, y| {
                    let z = (cov.z[0] * (x - i32::from(cov.ox)) as f32
                        + cov.z[1] * (y - i32::from(cov.oy)) as f32
                        + cov.z[2])
                        .clamp(0.0, 1.0);
                    let mut v = [0f32; MAX_FORWARD_VARYINGS];
                    let probe = Fragment {
                        x,
                        y,
                        z,
                        front: interp.front,
                        prim: interp.tri_idx,
                        varyings: &[],
                        planes: Some(planes),
                    };
                    probe.varyings_at(x, y, 0, &mut v[..stride]);
                    let frag = Fragment { varyings: &v[..stride], ..probe };
                    crate::fragment::process(fb, &st, x, y, z, shader.shade(&frag));
                });
            }
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fragment::{LogicOp, Stencil, StencilOp};
    use crate::framebuffer::Buffers;

    /// A deterministic generator (SplitMix64).
    fn next(seed: &mut u64) -> u64 {
        *seed = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = *seed;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn unit(seed: &mut u64) -> f32 {
        (next(seed) >> 40) as f32 / (1u64 << 24) as f32
    }

    /// RGBA varyings as the colour.
    struct Rgba;

    impl FragmentShader for Rgba {
        fn shade(&self, f: &Fragment<'_>) -> [f32; 4] {
            [f.varyings[0], f.varyings[1], f.varyings[2], f.varyings[3]]
        }
    }

    /// [`Rgba`] handed runs: the forward path's lanes of weights and varyings, then the
    /// default [`FragmentShader::shade_run`].
    struct RgbaRuns;

    impl FragmentShader for RgbaRuns {
        fn shade(&self, f: &Fragment<'_>) -> [f32; 4] {
            FragmentShader::shade(&Rgba, f)
        }

        const RUNS: bool = true;
    }

    impl Shader<[u8; 4]> for Rgba {
        fn shade(&self, _: u32, _: bool, v: &[f32]) -> [u8; 4] {
            [to_unorm8(v[0]), to_unorm8(v[1]), to_unorm8(v[2]), 255]
        }
    }

    /// Random triangles (some clipped, some behind others) with random RGBA corners.
    fn scene(seed: &mut u64, n: usize) -> (Vec<Vec4>, Vec<f32>, Vec<[u32; 3]>) {
        let mut clip = Vec::new();
        let mut vary = Vec::new();
        let mut tris = Vec::new();
        for t in 0..n {
            for _ in 0..3 {
                let w = 0.5 + unit(seed) * 2.0;
                let (x, y, z) = (unit(seed) * 2.6 - 1.3, unit(seed) * 2.6 - 1.3, unit(seed) * 2.2 - 1.1);
                clip.push(Vec4::new(x * w, y * w, z * w, w));
                for _ in 0..4 {
                    vary.push(unit(seed));
                }
            }
            tris.push([3 * t as u32, 3 * t as u32 + 1, 3 * t as u32 + 2]);
        }
        (clip, vary, tris)
    }

    /// The reference: each set-up triangle in order, each covered pixel through
    /// `fragment::process`, with the colour from the varyings at the pixel.
    fn reference(fb: &mut Rgba8Framebuffer, state: &DrawState, batch: &Batch<'_>) {
        draw_triangles_reference(fb, state, batch, &Rgba);
    }

    fn states(seed: &mut u64, w: u32, h: u32) -> Vec<DrawState> {
        let base = DrawState::new(w, h);
        let blend = |sf, df, eq| Blend {
            src_rgb: sf,
            dst_rgb: df,
            src_alpha: BlendFactor::One,
            dst_alpha: BlendFactor::OneMinusSrcAlpha,
            eq_rgb: eq,
            eq_alpha: BlendEquation::Add,
            color: [60, 120, 180, 90],
        };
        let stencil = Stencil {
            func: DepthFunc::NotEqual,
            reference: 3,
            value_mask: 0x7,
            fail: StencilOp::Incr,
            depth_fail: StencilOp::Invert,
            depth_pass: StencilOp::DecrWrap,
            write_mask: 0xfd,
        };
        let _ = seed;
        vec![
            DrawState {
                ops: FragmentOps {
                    blend: Some(blend(BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha, BlendEquation::Add)),
                    ..FragmentOps::default()
                },
                ..base
            },
            DrawState {
                depth_test: None,
                ops: FragmentOps {
                    blend: Some(blend(
                        BlendFactor::DstColor,
                        BlendFactor::ConstantAlpha,
                        BlendEquation::ReverseSubtract,
                    )),
                    color_mask: [true, false, true, true],
                    ..FragmentOps::default()
                },
                ..base
            },
            DrawState {
                depth_test: Some(DepthFunc::GreaterEqual),
                depth_write: false,
                scissor: Some(Scissor { x: 5, y: -3, width: 30, height: 25 }),
                ops: FragmentOps {
                    alpha_test: Some((DepthFunc::Greater, 100)),
                    stencil: Some(stencil),
                    blend: Some(blend(BlendFactor::SrcAlphaSaturate, BlendFactor::One, BlendEquation::Max)),
                    ..FragmentOps::default()
                },
                ..base
            },
            DrawState {
                ops: FragmentOps {
                    stencil: Some(Stencil { func: DepthFunc::Always, ..stencil }),
                    logic_op: Some(LogicOp::Xor),
                    blend: Some(blend(BlendFactor::One, BlendFactor::One, BlendEquation::Add)),
                    ..FragmentOps::default()
                },
                ..base
            },
            DrawState {
                depth_test: None,
                ops: FragmentOps { stencil: Some(stencil), ..FragmentOps::default() },
                ..base
            },
        ]
    }

    #[test]
    fn the_forward_path_equals_the_reference_fragment_by_fragment_at_any_thread_count() {
        let (w, h) = (45u32, 38u32);
        let mut seed = 5;
        let (clip, vary, tris) = scene(&mut seed, 60);
        let batch = Batch { clip: &clip, varyings: &vary, stride: 4, triangles: &tris };
        for (i, state) in states(&mut seed, w, h).iter().enumerate() {
            for buffers in [Buffers { alpha: true, stencil: true }, Buffers::default()] {
                let start = |fb: &mut Rgba8Framebuffer| {
                    for (k, c) in fb.color.iter_mut().enumerate() {
                        *c =
                            [(k * 7) as u8, (k * 13) as u8, (k * 29) as u8, if fb.alpha { (k * 3) as u8 } else { 255 }];
                    }
                    for (k, s) in fb.stencil.iter_mut().enumerate() {
                        *s = (k % 11) as u8;
                    }
                };
                let mut expect = Rgba8Framebuffer::new(w, h, buffers);
                start(&mut expect);
                reference(&mut expect, state, &batch);
                for (threads, isa) in
                    [1, 2, 7].into_iter().flat_map(|t| Isa::available().into_iter().map(move |i| (t, i)))
                {
                    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a pool");
                    let mut fb = Rgba8Framebuffer::new(w, h, buffers);
                    start(&mut fb);
                    pool.install(|| draw_triangles_forward_with(isa, &mut fb, state, &batch, &Rgba));
                    let at = format!("state {i}, {buffers:?}, {threads} threads, {isa:?}");
                    assert!(fb.color == expect.color, "{at}: colour");
                    assert!(fb.depth == expect.depth, "{at}: depth");
                    assert!(fb.stencil == expect.stencil, "{at}: stencil");
                    let mut runs = Rgba8Framebuffer::new(w, h, buffers);
                    start(&mut runs);
                    pool.install(|| draw_triangles_forward_with(isa, &mut runs, state, &batch, &RgbaRuns));
                    assert!(runs.color == expect.color && runs.depth == expect.depth, "{at}: runs");
                }
            }
        }
    }

    #[test]
    fn plain_operations_on_the_forward_path_give_the_deferred_paths_pixels() {
        let (w, h) = (50u32, 40u32);
        let mut seed = 9;
        let (clip, mut vary, tris) = scene(&mut seed, 80);
        for v in vary.chunks_mut(4) {
            v[3] = 1.0;
        }
        let batch = Batch { clip: &clip, varyings: &vary, stride: 4, triangles: &tris };
        for state in [
            DrawState::new(w, h),
            DrawState { depth_test: Some(DepthFunc::Always), depth_write: false, ..DrawState::new(w, h) },
        ] {
            let mut forward = Rgba8Framebuffer::new(w, h, Buffers::default());
            draw_triangles_forward(&mut forward, &state, &batch, &Rgba);
            let mut deferred = Rgba8Framebuffer::new(w, h, Buffers::default());
            draw_triangles_rgba8(&mut deferred, &state, &batch, &Rgba);
            assert!(forward.color == deferred.color && forward.depth == deferred.depth);
            let drawn = forward.color.iter().filter(|c| **c != [0, 0, 0, 255]).count();
            assert!(drawn > 500, "{drawn} pixels drawn");
        }
    }

    #[test]
    fn a_scissored_draw_gives_the_unscissored_pixels_inside_the_box() {
        // GL 1.5 Appendix A, rule 2: the scissor test does not change the fragments a primitive
        // makes. Depths are compared bit for bit, so that a second pass with GL_EQUAL or
        // GL_NOTEQUAL (as in shadow volumes) sees its first pass's depths.
        let (w, h) = (48u32, 40u32);
        let mut seed = 17;
        let (clip, vary, tris) = scene(&mut seed, 40);
        let batch = Batch { clip: &clip, varyings: &vary, stride: 4, triangles: &tris };
        let plain = DrawState::new(w, h);
        let scissor = Scissor { x: 13, y: 9, width: 20, height: 17 };
        let cut = DrawState { scissor: Some(scissor), ..plain };
        let mut whole = Rgba8Framebuffer::new(w, h, Buffers::default());
        draw_triangles_forward(&mut whole, &plain, &batch, &Rgba);
        let draws: [fn(&mut Rgba8Framebuffer, &DrawState, &Batch<'_>, &Rgba); 2] =
            [draw_triangles_forward::<Rgba>, draw_triangles_rgba8::<Rgba>];
        for draw in draws {
            let mut part = Rgba8Framebuffer::new(w, h, Buffers::default());
            draw(&mut part, &cut, &batch, &Rgba);
            let mut inside = 0;
            for y in 0..h as i32 {
                for x in 0..w as i32 {
                    let k = (y as u32 * w + x as u32) as usize;
                    if (scissor.x..scissor.x + scissor.width as i32).contains(&x)
                        && (scissor.y..scissor.y + scissor.height as i32).contains(&y)
                    {
                        assert_eq!(part.depth[k].to_bits(), whole.depth[k].to_bits(), "depth at ({x}, {y})");
                        assert_eq!(part.color[k], whole.color[k], "colour at ({x}, {y})");
                        inside += usize::from(whole.depth[k] < 1.0);
                    } else {
                        assert_eq!(part.depth[k], 1.0, "nothing outside the box at ({x}, {y})");
                    }
                }
            }
            assert!(inside > 200, "{inside} pixels drawn inside the box");
        }
    }

    #[test]
    fn blending_a_run_gives_each_pixels_blend() {
        use crate::fragment::{Blend, BlendEquation, BlendFactor};
        const FACTORS: [BlendFactor; 15] = [
            BlendFactor::Zero,
            BlendFactor::One,
            BlendFactor::SrcColor,
            BlendFactor::OneMinusSrcColor,
            BlendFactor::DstColor,
            BlendFactor::OneMinusDstColor,
            BlendFactor::SrcAlpha,
            BlendFactor::OneMinusSrcAlpha,
            BlendFactor::DstAlpha,
            BlendFactor::OneMinusDstAlpha,
            BlendFactor::ConstantColor,
            BlendFactor::OneMinusConstantColor,
            BlendFactor::ConstantAlpha,
            BlendFactor::OneMinusConstantAlpha,
            BlendFactor::SrcAlphaSaturate,
        ];
        const EQUATIONS: [BlendEquation; 5] = [
            BlendEquation::Add,
            BlendEquation::Subtract,
            BlendEquation::ReverseSubtract,
            BlendEquation::Min,
            BlendEquation::Max,
        ];
        let mut seed = 77;
        let pixel = |seed: &mut u64| std::array::from_fn::<u8, 4, _>(|_| (next(seed) >> 56) as u8);
        let src: Vec<[u8; 4]> = (0..BLOCK).map(|_| pixel(&mut seed)).collect();
        let mut dst: Vec<[u8; 4]> = (0..BLOCK).map(|_| pixel(&mut seed)).collect();
        // The extremes too.
        dst[0] = [0, 255, 0, 255];
        dst[1] = [255, 0, 255, 0];
        for (i, sf) in FACTORS.iter().enumerate() {
            for (j, df) in FACTORS.iter().enumerate() {
                let eq = EQUATIONS[(i + j) % 5];
                let b = Blend {
                    src_rgb: *sf,
                    dst_rgb: *df,
                    src_alpha: FACTORS[(i + 3) % 15],
                    dst_alpha: FACTORS[(j + 7) % 15],
                    eq_rgb: eq,
                    eq_alpha: EQUATIONS[(i + 2 * j + 1) % 5],
                    color: pixel(&mut seed),
                };
                let n = 1 + (i * 15 + j) % BLOCK;
                let mut out = vec![[0u8; 4]; n];
                blend_run(&b, &src[..n], &dst[..n], &mut out);
                for k in 0..n {
                    assert_eq!(out[k], b.apply(src[k], dst[k]), "{b:?}, pixel {k}");
                }
            }
        }
    }

    #[test]
    fn helper_pixels_extend_the_triangles_planes() {
        // A triangle's varyings at a pixel it does not cover continue its linear planes (here
        // w = 1, so the varying is affine in the window position).
        let clip = [Vec4::new(-1.0, -1.0, 0.0, 1.0), Vec4::new(1.0, -1.0, 0.0, 1.0), Vec4::new(-1.0, 1.0, 0.0, 1.0)];
        let vary = [0.0, 0.0, 0.0, 1.0, 8.0, 0.0, 0.0, 1.0, 0.0, 8.0, 0.0, 1.0];
        struct Probe(std::sync::Mutex<Vec<(i32, i32, [f32; 2])>>);
        impl FragmentShader for Probe {
            fn shade(&self, f: &Fragment<'_>) -> [f32; 4] {
                let mut v = [0.0; 2];
                f.varyings_at(7, 7, 0, &mut v);
                self.0.lock().expect("not poisoned").push((f.x, f.y, v));
                [0.0; 4]
            }
        }
        let probe = Probe(std::sync::Mutex::new(Vec::new()));
        let batch = Batch { clip: &clip, varyings: &vary, stride: 4, triangles: &[[0, 1, 2]] };
        let mut fb = Rgba8Framebuffer::new(8, 8, Buffers::default());
        draw_triangles_forward(&mut fb, &DrawState::new(8, 8), &batch, &probe);
        let seen = probe.0.into_inner().expect("not poisoned");
        assert!(!seen.is_empty());
        for (_, _, v) in seen {
            // Pixel (7, 7)'s centre is (7.5, 7.5): 7.5/8 · 8 = 7.5 in each, outside the triangle.
            assert!((v[0] - 7.5).abs() < 1e-4 && (v[1] - 7.5).abs() < 1e-4, "{v:?}");
        }
    }
}
