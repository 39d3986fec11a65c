//! The triangle pipeline: clip, project, set up fixed-point edge functions, bin into bands, find
//! the visible triangle per pixel, then shade each visible pixel once.
//!
//! Rules follow OpenGL (GL 2.1 §3.5) and Mesa's llvmpipe where GL leaves a choice: pixel centres
//! at (i + ½, j + ½); vertices snapped to 1/256 pixel; a pixel centre exactly on an edge belongs
//! to the triangle if the edge is a left or a bottom edge (window y up), so triangles sharing an
//! edge cover every pixel along it exactly once. Depth is window z, interpolated linearly in
//! screen space; varyings are interpolated perspective-correctly.
//!
//! Determinism: every band of rows is processed by one thread, triangles in submission order,
//! and the colour of a pixel depends only on the triangle that is visible there, so the image is
//! the same for any number of threads. Shading after visibility ("deferred") is equivalent to
//! GL's shade-then-depth-test, because without blending only the last fragment that passes the
//! depth test is seen.

use illum_core::{Color, Vec4};
use rayon::prelude::*;

mod forward;

pub use forward::{
    BLOCK, Fragment, FragmentRun, FragmentShader, MAX_FORWARD_VARYINGS, draw_triangles_forward,
    draw_triangles_forward_with, draw_triangles_reference, process_fragment,
};

use crate::clip::{ClipVertex, GUARD, clip_polygon, outcode};
use crate::fragment::FragmentOps;
use crate::framebuffer::{Framebuffer, Rgba8Framebuffer};

/// Bits of sub-pixel precision of snapped vertex positions (llvmpipe uses 8).
pub const SUBPIXEL_BITS: u32 = 8;
const ONE: i64 = 1 << SUBPIXEL_BITS;
const HALF: i64 = ONE / 2;
/// Rows per band: the unit of work of one thread.
const BAND_ROWS: u32 = 16;
/// Most varyings a vertex may carry.
pub const MAX_VARYINGS: usize = 16;
/// Triangles per setup task.
const SETUP_CHUNK: usize = 4096;
/// Vertices per projection task.
const VERTEX_CHUNK: usize = 8192;
/// Pixels shaded together along a row (see [`Shader::shade_lanes`]).
pub const LANES: usize = 8;

/// A comparison (glDepthFunc; also glAlphaFunc's and glStencilFunc's).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DepthFunc {
    /// Never passes.
    Never,
    /// Passes if the incoming depth is less than the stored one (GL's default).
    Less,
    /// Passes if equal.
    Equal,
    /// Passes if less or equal.
    LessEqual,
    /// Passes if greater.
    Greater,
    /// Passes if not equal.
    NotEqual,
    /// Passes if greater or equal.
    GreaterEqual,
    /// Always passes.
    Always,
}

impl DepthFunc {
    #[inline]
    pub(crate) fn passes(self, incoming: f32, stored: f32) -> bool {
        match self {
            DepthFunc::Never => false,
            DepthFunc::Less => incoming < stored,
            DepthFunc::Equal => incoming == stored,
            DepthFunc::LessEqual => incoming <= stored,
            DepthFunc::Greater => incoming > stored,
            DepthFunc::NotEqual => incoming != stored,
            DepthFunc::GreaterEqual => incoming >= stored,
            DepthFunc::Always => true,
        }
    }

    /// The comparison of `incoming` with `stored` (or, for the alpha and stencil tests, the
    /// reference value), in any ordered type.
    #[inline]
    #[must_use]
    pub fn compare<T: PartialOrd>(self, incoming: T, stored: T) -> bool {
        match self {
            DepthFunc::Never => false,
            DepthFunc::Less => incoming < stored,
            DepthFunc::Equal => incoming == stored,
            DepthFunc::LessEqual => incoming <= stored,
            DepthFunc::Greater => incoming > stored,
            DepthFunc::NotEqual => incoming != stored,
            DepthFunc::GreaterEqual => incoming >= stored,
            DepthFunc::Always => true,
        }
    }
}

/// Which faces to cull (glCullFace).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cull {
    /// Draw both.
    None,
    /// Discard front faces.
    Front,
    /// Discard back faces.
    Back,
    /// Discard both (polygons vanish; lines and points are kept).
    FrontAndBack,
}

/// The GL viewport: lower-left corner and size in pixels, window y up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Viewport {
    /// Left edge.
    pub x: i32,
    /// Bottom edge.
    pub y: i32,
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
}

impl Viewport {
    /// The pixels of a `width` × `height` framebuffer inside the viewport, as inclusive bounds
    /// (x0, y0, x1, y1), or `None` when they do not overlap. In 64-bit arithmetic: GL allows any
    /// `int` corner, and `x + width` overflowed i32 for a corner near `INT_MAX` (a fuzz finding).
    #[must_use]
    pub fn pixel_bounds(&self, width: u32, height: u32) -> Option<(i32, i32, i32, i32)> {
        let (x, y) = (i64::from(self.x), i64::from(self.y));
        let x0 = x.max(0);
        let y0 = y.max(0);
        let x1 = (x + i64::from(self.width) - 1).min(i64::from(width) - 1);
        let y1 = (y + i64::from(self.height) - 1).min(i64::from(height) - 1);
        // Inside the framebuffer, so the bounds fit in i32.
        (x0 <= x1 && y0 <= y1).then_some((x0 as i32, y0 as i32, x1 as i32, y1 as i32))
    }
}

/// The scissor rectangle (glScissor): lower-left corner and size in pixels, window y up.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Scissor {
    /// Left edge.
    pub x: i32,
    /// Bottom edge.
    pub y: i32,
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
}

/// Fixed-function state a draw call reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrawState {
    /// The viewport.
    pub viewport: Viewport,
    /// glDepthRange (near, far).
    pub depth_range: (f32, f32),
    /// The depth test, or `None` when disabled (then depth is neither tested nor written).
    pub depth_test: Option<DepthFunc>,
    /// glDepthMask.
    pub depth_write: bool,
    /// Face culling.
    pub cull: Cull,
    /// glFrontFace(GL_CCW) when true (GL's default), GL_CW when false.
    pub front_ccw: bool,
    /// The scissor test, or `None` when disabled.
    pub scissor: Option<Scissor>,
    /// The other per-fragment operations (read by the forward path only: the deferred path is
    /// for draws whose [`FragmentOps::is_plain`] holds).
    pub ops: FragmentOps,
}

impl DrawState {
    /// GL's defaults for a `width × height` window, with the depth test on (GL_LESS).
    #[must_use]
    pub fn new(width: u32, height: u32) -> DrawState {
        DrawState {
            viewport: Viewport { x: 0, y: 0, width, height },
            depth_range: (0.0, 1.0),
            depth_test: Some(DepthFunc::Less),
            depth_write: true,
            cull: Cull::None,
            front_ccw: true,
            scissor: None,
            ops: FragmentOps::default(),
        }
    }

    /// The pixels of a `width` × `height` framebuffer that fragments may reach: inside the
    /// viewport (which bounds rasterization) and the scissor rectangle, as inclusive bounds
    /// (x0, y0, x1, y1); `None` when there are none.
    #[must_use]
    pub fn bounds(&self, width: u32, height: u32) -> Option<(i32, i32, i32, i32)> {
        let (x0, y0, x1, y1) = self.viewport.pixel_bounds(width, height)?;
        let Some(s) = self.scissor else { return Some((x0, y0, x1, y1)) };
        let (sx0, sy0, sx1, sy1) =
            Viewport { x: s.x, y: s.y, width: s.width, height: s.height }.pixel_bounds(width, height)?;
        let b = (x0.max(sx0), y0.max(sy0), x1.min(sx1), y1.min(sy1));
        (b.0 <= b.2 && b.1 <= b.3).then_some(b)
    }
}

/// Where triangle set-up may put pixels ([`DrawState::bounds`]) and the lowest corner its
/// planes may start from (the viewport's: see `Coverage::ox`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bounds {
    pub(crate) pixels: (i32, i32, i32, i32),
    pub(crate) origin: (i32, i32),
}

impl Bounds {
    pub(crate) fn of(state: &DrawState, width: u32, height: u32) -> Option<Bounds> {
        let pixels = state.bounds(width, height)?;
        let (vx, vy, _, _) = state.viewport.pixel_bounds(width, height)?;
        Some(Bounds { pixels, origin: (vx, vy) })
    }
}

/// Triangles to draw: clip-space positions, `stride` varyings per vertex, and index triples.
#[derive(Clone, Copy, Debug)]
pub struct Batch<'a> {
    /// Clip-space position of each vertex.
    pub clip: &'a [Vec4],
    /// `stride` varyings per vertex, vertex-major.
    pub varyings: &'a [f32],
    /// Varyings per vertex (at most [`MAX_VARYINGS`]).
    pub stride: usize,
    /// Triangles as vertex indices.
    pub triangles: &'a [[u32; 3]],
}

/// What a colour buffer stores per pixel: [`Color`] for the scene renderer's float buffer,
/// `[u8; 4]` for an [`Rgba8Framebuffer`].
pub trait Pixel: Copy + Default + Send + Sync {}

impl<T: Copy + Default + Send + Sync> Pixel for T {}

/// Computes the colour of a visible fragment as the colour buffer stores it (`P`).
pub trait Shader<P: Pixel = Color>: Sync {
    /// The colour of a fragment of triangle `tri_idx` (index into the batch's triangles) whose
    /// varyings, interpolated perspective-correctly, are `varyings`; `front_facing` follows the
    /// triangle's window-space winding and glFrontFace.
    fn shade(&self, tri_idx: u32, front_facing: bool, varyings: &[f32]) -> P;

    /// Whether the pipeline should gather fragments into lanes for [`Shader::shade_lanes`]
    /// (worth it where shading a lane costs much less than shading its fragments one by one).
    const LANES: bool = false;

    /// The colours of the first `out.len()` (at most [`LANES`]) of the fragments in lanes:
    /// fragment `j` is of triangle `tri_idx[j]`, faces `front_facing[j]` and has varying `k`
    /// `varyings[k][j]`. Lanes past `out.len()` hold stale values and are to be ignored. Called
    /// instead of [`Shader::shade`] where [`Shader::LANES`] is true; the default calls
    /// [`Shader::shade`] for each fragment, and an override must give the same colours.
    fn shade_lanes(
        &self,
        tri_idx: &[u32; LANES],
        front_facing: &[bool; LANES],
        varyings: &[[f32; LANES]],
        out: &mut [P],
    ) {
        let mut vary = [0f32; MAX_VARYINGS];
        for (j, out) in out.iter_mut().enumerate() {
            for (dst, lane) in vary.iter_mut().zip(varyings) {
                *dst = lane[j];
            }
            *out = self.shade(tri_idx[j], front_facing[j], &vary[..varyings.len()]);
        }
    }
}

/// Fragments gathered for [`Shader::shade_lanes`]: up to [`LANES`] visible pixels of a band,
/// from any triangles, with their varyings.
struct Lanes {
    varyings: [[f32; LANES]; MAX_VARYINGS],
    tri_idx: [u32; LANES],
    front: [bool; LANES],
    /// Index of each fragment's pixel in the band's colours.
    at: [usize; LANES],
    len: usize,
}

impl Lanes {
    fn new() -> Lanes {
        Lanes {
            varyings: [[0.0; LANES]; MAX_VARYINGS],
            tri_idx: [0; LANES],
            front: [false; LANES],
            at: [0; LANES],
            len: 0,
        }
    }

    /// Shades the gathered fragments into `color` and empties the lanes.
    #[inline(always)]
    fn flush<P: Pixel, S: Shader<P>>(&mut self, shader: &S, stride: usize, color: &mut [P]) {
        let mut out = [P::default(); LANES];
        shader.shade_lanes(&self.tri_idx, &self.front, &self.varyings[..stride], &mut out[..self.len]);
        for (&at, &c) in self.at.iter().zip(&out).take(self.len) {
            color[at] = c;
        }
        self.len = 0;
    }
}

/// The part of a set-up triangle that scan conversion reads, wound counter-clockwise.
#[derive(Clone, Copy, Debug)]
struct Coverage {
    /// Edge functions e_i = a_i X + b_i Y + c_i in sub-pixel units, edge i opposite vertex i,
    /// with the fill-rule bias (0 or −1) folded into c_i.
    a: [i32; 3],
    b: [i32; 3],
    c: [i64; 3],
    /// Inclusive pixel bounds.
    x0: u16,
    y0: u16,
    x1: u16,
    y1: u16,
    /// The lower-left pixel the planes are over: the bounding box's corner within the viewport,
    /// never moved by the scissor box, so that a scissored draw gets the same depths and
    /// varyings as an unscissored one (GL 1.5 Appendix A, rule 2).
    ox: u16,
    oy: u16,
    /// Window depth as a plane z = z_x (x − ox) + z_y (y − oy) + z_0 over pixel centres.
    z: [f32; 3],
}

/// The part of a set-up triangle that shading reads.
#[derive(Clone, Copy, Debug)]
struct Interp {
    /// Screen-space barycentrics λ₁, λ₂ as planes (λ₀ = 1 − λ₁ − λ₂) over pixel offsets from
    /// the bounding box's lower-left pixel (x0, y0), which keeps the constants small and exact.
    l1: [f32; 3],
    l2: [f32; 3],
    x0: u16,
    y0: u16,
    /// 1/w per vertex.
    inv_w: [f32; 3],
    /// Vertex references: batch index, or (top bit set) an index into the chunk's clipped
    /// vertices.
    verts: [u32; 3],
    tri_idx: u32,
    front: bool,
}

const EXTRA: u32 = 1 << 31;

/// A task's set-up triangles, binned by band, in submission order.
struct SetupChunk {
    coverage: Vec<Coverage>,
    interp: Vec<Interp>,
    /// For each band, indices into `coverage`.
    bins: Vec<Vec<u32>>,
    /// Varyings of vertices made by clipping.
    extra: Vec<f32>,
}

/// A vertex in window space: snapped sub-pixel position, depth, 1/w and clip outcode.
#[derive(Clone, Copy, Debug, Default)]
struct Projected {
    x: i64,
    y: i64,
    z: f32,
    inv_w: f32,
    outcode: u8,
}

/// The outcode bit of a vertex that has no window position: w ≤ 0, NaN, or so small that 1/w
/// overflows, or a non-finite coordinate. A triangle with such a vertex that no clip plane cuts
/// (a corner at the eye, or NaN, which compares inside every plane) is not drawn.
const UNPROJECTABLE: u8 = 0x80;

fn project(clip: Vec4, vp: &Viewport, depth_range: (f32, f32)) -> Projected {
    let outcode = outcode(clip);
    let inv_w = 1.0 / clip.w;
    if !(clip.w > 0.0 && inv_w.is_finite()) {
        return Projected { outcode: outcode | UNPROJECTABLE, ..Projected::default() };
    }
    let (nx, ny, nz) = (clip.x * inv_w, clip.y * inv_w, clip.z * inv_w);
    let xw = (nx + 1.0) * 0.5 * vp.width as f32 + vp.x as f32;
    let yw = (ny + 1.0) * 0.5 * vp.height as f32 + vp.y as f32;
    if !(xw.is_finite() && yw.is_finite()) {
        // A fuzz finding: w = 1e-40 gave 1/w = inf and x = i64::MAX, and setup's edge
        // products overflowed.
        return Projected { outcode: outcode | UNPROJECTABLE, ..Projected::default() };
    }
    if !(nx.abs() <= 2.0 * GUARD && ny.abs() <= 2.0 * GUARD) {
        // Far outside the guard band. Only a vertex that clipping made can be drawn from here
        // (those of a triangle drawn unclipped are inside the band), and clipping keeps
        // |x|, |y| ≤ GUARD · w up to rounding; but from corners with w near the smallest normal
        // float it did not (a fuzz finding: y = 1.2e-10, w = 1.9e-38 after clipping gave
        // y/w = 6e27, which saturated the sub-pixel i64 and overflowed setup's edge
        // differences). Such a vertex has no usable window position.
        return Projected { outcode: outcode | UNPROJECTABLE, ..Projected::default() };
    }
    let (n, f) = depth_range;
    let z = (nz * (f - n) + (n + f)) * 0.5;
    Projected { x: (xw * ONE as f32).round() as i64, y: (yw * ONE as f32).round() as i64, z, inv_w, outcode }
}

/// Sets up one triangle in window space; `None` if culled, degenerate or off-screen.
fn setup(
    p: [&Projected; 3],
    verts: [u32; 3],
    tri_idx: u32,
    state: &DrawState,
    bounds: Bounds,
) -> Option<(Coverage, Interp)> {
    let area2 = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y);
    if area2 == 0 {
        return None;
    }
    let ccw = area2 > 0;
    let front = ccw == state.front_ccw;
    let culled = match state.cull {
        Cull::None => false,
        Cull::Front => front,
        Cull::Back => !front,
        Cull::FrontAndBack => true,
    };
    if culled {
        return None;
    }
    let min_x = p[0].x.min(p[1].x).min(p[2].x);
    let max_x = p[0].x.max(p[1].x).max(p[2].x);
    let min_y = p[0].y.min(p[1].y).min(p[2].y);
    let max_y = p[0].y.max(p[1].y).max(p[2].y);
    // Pixels whose centres (i·256 + 128) can lie inside [min, max].
    let first = |m: i64| (m - HALF + ONE - 1).div_euclid(ONE) as i32;
    let last = |m: i64| (m - HALF).div_euclid(ONE) as i32;
    let (ox, oy) = (first(min_x).max(bounds.origin.0), first(min_y).max(bounds.origin.1));
    let (x0, y0) = (ox.max(bounds.pixels.0), oy.max(bounds.pixels.1));
    let (x1, y1) = (last(max_x).min(bounds.pixels.2), last(max_y).min(bounds.pixels.3));
    if x0 > x1 || y0 > y1 {
        return None;
    }
    // Order the vertices counter-clockwise for scan conversion.
    let order = if ccw { [0, 1, 2] } else { [0, 2, 1] };
    let q = order.map(|i| p[i]);
    let mut cov = Coverage {
        a: [0; 3],
        b: [0; 3],
        c: [0; 3],
        x0: x0 as u16,
        y0: y0 as u16,
        x1: x1 as u16,
        y1: y1 as u16,
        ox: ox as u16,
        oy: oy as u16,
        z: [0.0; 3],
    };
    let mut unbiased = [0i64; 3];
    for (i, u) in unbiased.iter_mut().enumerate() {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let (dx, dy) = (q[k].x - q[j].x, q[k].y - q[j].y);
        // e(X, Y) = dx (Y − y_j) − dy (X − x_j): positive to the left of j→k, i.e. inside.
        cov.a[i] = -dy as i32;
        cov.b[i] = dx as i32;
        *u = dy * q[j].x - dx * q[j].y;
        // Left edges (going down) and bottom edges (going right) own their pixel centres.
        let owns = dy < 0 || (dy == 0 && dx > 0);
        cov.c[i] = *u - i64::from(!owns);
    }
    // Barycentrics λ_i = e_i / (e₀ + e₁ + e₂) as planes over pixel offsets from (ox, oy); the
    // constant term is exact (integer edge functions at that pixel's centre).
    let (xc, yc) = (i64::from(ox) * ONE + HALF, i64::from(oy) * ONE + HALF);
    let inv_area = 1.0 / area2.abs() as f32;
    let plane = |i: usize| {
        let e0 = i64::from(cov.a[i]) * xc + i64::from(cov.b[i]) * yc + unbiased[i];
        [cov.a[i] as f32 * ONE as f32 * inv_area, cov.b[i] as f32 * ONE as f32 * inv_area, e0 as f32 * inv_area]
    };
    let (l1, l2) = (plane(1), plane(2));
    let l0 = [-l1[0] - l2[0], -l1[1] - l2[1], 1.0 - l1[2] - l2[2]];
    let zv = q.map(|v| v.z);
    cov.z = std::array::from_fn(|k| l0[k] * zv[0] + l1[k] * zv[1] + l2[k] * zv[2]);
    let interp = Interp {
        l1,
        l2,
        x0: ox as u16,
        y0: oy as u16,
        inv_w: q.map(|v| v.inv_w),
        verts: order.map(|i| verts[i]),
        tri_idx,
        front,
    };
    Some((cov, interp))
}

/// Bands touched by rows y0..=y1.
fn bands(y0: u16, y1: u16) -> std::ops::RangeInclusive<usize> {
    (y0 as u32 / BAND_ROWS) as usize..=(y1 as u32 / BAND_ROWS) as usize
}

fn setup_chunk(
    batch: &Batch<'_>,
    projected: &[Projected],
    first_tri: usize,
    last_tri: usize,
    state: &DrawState,
    bounds: Bounds,
    n_bands: usize,
) -> SetupChunk {
    let end = (first_tri + SETUP_CHUNK).min(last_tri);
    let mut out = SetupChunk {
        coverage: Vec::with_capacity(end - first_tri),
        interp: Vec::with_capacity(end - first_tri),
        bins: vec![Vec::new(); n_bands],
        extra: Vec::new(),
    };
    let push = |out: &mut SetupChunk, s: Option<(Coverage, Interp)>| {
        if let Some((cov, interp)) = s {
            let idx = out.coverage.len() as u32;
            for band in bands(cov.y0, cov.y1) {
                out.bins[band].push(idx);
            }
            out.coverage.push(cov);
            out.interp.push(interp);
        }
    };
    let mut poly: Vec<ClipVertex> = Vec::new();
    for (tri_idx, tri) in batch.triangles[first_tri..end].iter().enumerate().map(|(i, t)| (first_tri + i, t)) {
        let p = tri.map(|v| &projected[v as usize]);
        let codes = p.map(|v| v.outcode & 0x3f);
        if codes[0] & codes[1] & codes[2] != 0 {
            continue; // wholly outside one plane
        }
        let planes = codes[0] | codes[1] | codes[2];
        if planes == 0 {
            if p.iter().all(|v| v.outcode & UNPROJECTABLE == 0) {
                push(&mut out, setup(p, *tri, tri_idx as u32, state, bounds));
            }
            continue;
        }
        poly.clear();
        for &v in tri {
            let o = v as usize * batch.stride;
            poly.push(ClipVertex {
                clip: batch.clip[v as usize],
                varyings: batch.varyings[o..o + batch.stride].to_vec(),
            });
        }
        clip_polygon(&mut poly, planes);
        if poly.len() < 3 {
            continue;
        }
        let pp: Vec<Projected> = poly.iter().map(|v| project(v.clip, &state.viewport, state.depth_range)).collect();
        if pp.iter().any(|v| v.outcode & UNPROJECTABLE != 0) {
            continue;
        }
        let base = (out.extra.len() / batch.stride.max(1)) as u32;
        for v in &poly {
            out.extra.extend_from_slice(&v.varyings);
        }
        // The clipped polygon is convex: fan it from its first vertex.
        for k in 1..pp.len() - 1 {
            let verts = [EXTRA | base, EXTRA | (base + k as u32), EXTRA | (base + k as u32 + 1)];
            push(&mut out, setup([&pp[0], &pp[k], &pp[k + 1]], verts, tri_idx as u32, state, bounds));
        }
    }
    out
}

/// Calls `f(y, xa, xb)` for every row `y` of `ya..=yb` that `cov` covers, with the covered pixels
/// `xa..=xb` of that row (the edge functions are linear in x, so each row's covered pixels are
/// one run). The run is found exactly in integers: pixel k of the row is inside edge i when
/// r_i + k s_i >= 0, with r_i the (biased) edge value at the row's first pixel and s_i its step.
#[inline(always)]
fn for_each_covered_row(cov: &Coverage, ya: i32, yb: i32, mut f: impl FnMut(i32, i32, i32)) {
    let px0 = i64::from(cov.x0) * ONE + HALF;
    let py0 = i64::from(ya) * ONE + HALF;
    let step_x: [i64; 3] = std::array::from_fn(|i| i64::from(cov.a[i]) * ONE);
    let step_y: [i64; 3] = std::array::from_fn(|i| i64::from(cov.b[i]) * ONE);
    let mut row: [i64; 3] = std::array::from_fn(|i| i64::from(cov.a[i]) * px0 + i64::from(cov.b[i]) * py0 + cov.c[i]);
    let last = i64::from(cov.x1) - i64::from(cov.x0);
    for y in ya..=yb {
        let (mut lo, mut hi) = (0i64, last);
        for i in 0..3 {
            let (r, s) = (row[i], step_x[i]);
            if s > 0 {
                // First k with r + k s >= 0.
                if r < 0 {
                    lo = lo.max((-r + s - 1) / s);
                }
            } else if s < 0 {
                // Last k with r + k s >= 0.
                if r < 0 {
                    hi = -1;
                } else {
                    hi = hi.min(r / -s);
                }
            } else if r < 0 {
                hi = -1;
            }
        }
        if lo <= hi {
            let x0 = i32::from(cov.x0);
            f(y, x0 + lo as i32, x0 + hi as i32);
        }
        row[0] += step_y[0];
        row[1] += step_y[1];
        row[2] += step_y[2];
    }
}

/// Calls `f(x, y)` for every pixel of rows `ya..=yb` covered by `cov`, left to right.
fn for_each_covered(cov: &Coverage, ya: i32, yb: i32, mut f: impl FnMut(i32, i32)) {
    for_each_covered_row(cov, ya, yb, |y, xa, xb| (xa..=xb).for_each(|x| f(x, y)));
}

/// Draws `batch` into `fb` with `shader`, under `state` (the deferred path: the depth test, then
/// one shading call per visible pixel; `state.ops` is not read).
pub fn draw_triangles<S: Shader>(fb: &mut Framebuffer, state: &DrawState, batch: &Batch<'_>, shader: &S) {
    draw_deferred(fb.width, fb.height, &mut fb.color, &mut fb.depth, state, batch, shader);
}

/// [`draw_triangles`] into an 8-bit framebuffer: the shader gives the stored RGBA (alpha 255
/// where the framebuffer keeps none). For draws whose per-fragment operations are plain
/// ([`FragmentOps::is_plain`]); the others take [`draw_triangles_forward`].
pub fn draw_triangles_rgba8<S: Shader<[u8; 4]>>(
    fb: &mut Rgba8Framebuffer,
    state: &DrawState,
    batch: &Batch<'_>,
    shader: &S,
) {
    draw_deferred(fb.width, fb.height, &mut fb.color, &mut fb.depth, state, batch, shader);
}

/// Projects the batch's vertices and sets up its triangles, a pass of at most
/// [`DRAW_CHUNKS`] chunks at a time, calling `draw` with each pass's chunks.
fn for_each_pass(
    width: u32,
    height: u32,
    state: &DrawState,
    batch: &Batch<'_>,
    max_stride: usize,
    mut draw: impl FnMut(&[SetupChunk]),
) {
    assert!(batch.stride <= max_stride, "at most {max_stride} varyings per vertex");
    let vp = &state.viewport;
    let Some(bounds) = Bounds::of(state, width, height) else { return };
    let n_bands = height.div_ceil(BAND_ROWS) as usize;
    let mut projected = vec![Projected::default(); batch.clip.len()];
    projected.par_chunks_mut(VERTEX_CHUNK).enumerate().for_each(|(k, out)| {
        for (i, p) in out.iter_mut().enumerate() {
            *p = project(batch.clip[k * VERTEX_CHUNK + i], vp, state.depth_range);
        }
    });
    // Passes of at most DRAW_CHUNKS chunks, one after the other: the same as one pass, since
    // triangles are drawn in submission order either way.
    let n = batch.triangles.len();
    for pass in (0..n).step_by(DRAW_CHUNKS * SETUP_CHUNK) {
        let end = (pass + DRAW_CHUNKS * SETUP_CHUNK).min(n);
        let chunks: Vec<SetupChunk> = (pass..end)
            .into_par_iter()
            .step_by(SETUP_CHUNK)
            .map(|first| setup_chunk(batch, &projected, first, end, state, bounds, n_bands))
            .collect();
        draw(&chunks);
    }
}

fn draw_deferred<P: Pixel, S: Shader<P>>(
    width: u32,
    height: u32,
    color: &mut [P],
    depth: &mut [f32],
    state: &DrawState,
    batch: &Batch<'_>,
    shader: &S,
) {
    let band_px = BAND_ROWS as usize * width as usize;
    for_each_pass(width, height, state, batch, MAX_VARYINGS, |chunks| {
        let ctx = BandContext { chunks, batch, state, shader, width: width as usize };
        color
            .par_chunks_mut(band_px)
            .zip(depth.par_chunks_mut(band_px))
            .enumerate()
            .for_each(|(band, (color, depth))| ctx.band(band, color, depth));
    });
}

struct BandContext<'a, S> {
    chunks: &'a [SetupChunk],
    batch: &'a Batch<'a>,
    state: &'a DrawState,
    shader: &'a S,
    width: usize,
}

thread_local! {
    /// Per-thread visibility buffer, reused across bands and draws.
    static VISIBLE: std::cell::RefCell<Vec<u32>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// A pixel that no fragment reached.
const NONE: u32 = u32::MAX;

/// Bits of a visibility id that hold the set-up triangle's index within its chunk: a chunk of
/// [`SETUP_CHUNK`] triangles sets up at most 7 each (a triangle clipped by six planes is a
/// polygon of at most nine vertices), fewer than 2^16. The chunk's index takes the other 16
/// bits, so one draw holds at most [`DRAW_CHUNKS`] chunks.
const ID_BITS: u32 = 16;

/// Chunks per pass of [`draw_triangles`] (ids below [`NONE`]).
const DRAW_CHUNKS: usize = (1 << (32 - ID_BITS)) - 1;

impl<S> BandContext<'_, S> {
    fn band<P: Pixel>(&self, band: usize, color: &mut [P], depth: &mut [f32])
    where
        S: Shader<P>,
    {
        if self.chunks.iter().all(|c| c.bins[band].is_empty()) {
            return;
        }
        let y_base = (band as u32 * BAND_ROWS) as i32;
        let rows = color.len() / self.width;
        let y_top = y_base + rows as i32 - 1;
        let mut run = |visible: &mut Vec<u32>| {
            visible.clear();
            visible.resize(color.len(), NONE);
            // Visibility: the last fragment passing the depth test wins, as without blending.
            // The common tests get their own monomorphised loop.
            let write = self.state.depth_test.is_some() && self.state.depth_write;
            let span = match (self.state.depth_test, write) {
                (Some(DepthFunc::Less), true) => self.cover(band, y_base, y_top, visible, depth, true, |z, d| z < d),
                (Some(DepthFunc::LessEqual), true) => {
                    self.cover(band, y_base, y_top, visible, depth, true, |z, d| z <= d)
                }
                (None, _) => self.cover(band, y_base, y_top, visible, depth, false, |_, _| true),
                (Some(f), write) => self.cover(band, y_base, y_top, visible, depth, write, |z, d| f.passes(z, d)),
            };
            if span.0 <= span.1 {
                self.shade(visible, y_base, color, span);
            }
        };
        // A thread that is exiting has lost its buffer, yet may still draw: a GL context made
        // current on it flushes its last commands when the thread's current-context slot is
        // dropped (piglit's longprim, at the end of main). It then gets a buffer of its own.
        if VISIBLE.try_with(|v| run(&mut v.borrow_mut())).is_err() {
            run(&mut Vec::new());
        }
    }

    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn cover(
        &self,
        band: usize,
        y_base: i32,
        y_top: i32,
        visible: &mut [u32],
        depth: &mut [f32],
        write: bool,
        passes: impl Fn(f32, f32) -> bool,
    ) -> (usize, usize) {
        let mut span = (usize::MAX, 0);
        for (chunk_idx, chunk) in self.chunks.iter().enumerate() {
            for &t in &chunk.bins[band] {
                let cov = &chunk.coverage[t as usize];
                span = (span.0.min(usize::from(cov.x0)), span.1.max(usize::from(cov.x1)));
                let id = (chunk_idx as u32) << ID_BITS | t;
                let (ya, yb) = (i32::from(cov.y0).max(y_base), i32::from(cov.y1).min(y_top));
                for_each_covered_row(cov, ya, yb, |y, xa, xb| {
                    let base = (y - y_base) as usize * self.width;
                    let (xa, xb) = (xa as usize, xb as usize);
                    let zy = cov.z[1] * (y - i32::from(cov.oy)) as f32;
                    let dx0 = (xa - usize::from(cov.ox)) as i32;
                    let depth_row = &mut depth[base + xa..=base + xb];
                    let visible_row = &mut visible[base + xa..=base + xb];
                    // Branch-free, in blocks of eight, so that the loop vectorises; same
                    // arithmetic, in the same order, as z = z_x dx + z_y dy + z_0.
                    let (z_x, z_0) = (cov.z[0], cov.z[2]);
                    let test = |k: i32, d: &mut f32, v: &mut u32| {
                        let z = (z_x * k as f32 + zy + z_0).clamp(0.0, 1.0);
                        let pass = passes(z, *d);
                        if write {
                            *d = if pass { z } else { *d };
                        }
                        *v = if pass { id } else { *v };
                    };
                    let mut d8 = depth_row.chunks_exact_mut(8);
                    let mut v8 = visible_row.chunks_exact_mut(8);
                    let mut k = dx0;
                    for (d, v) in (&mut d8).zip(&mut v8) {
                        let d: &mut [f32; 8] = d.try_into().unwrap_or_else(|_| unreachable!());
                        let v: &mut [u32; 8] = v.try_into().unwrap_or_else(|_| unreachable!());
                        // The lanes of `test`, with the choices made by masks.
                        let z: [f32; 8] =
                            std::array::from_fn(|j| (z_x * (k + j as i32) as f32 + zy + z_0).clamp(0.0, 1.0));
                        let m: [u32; 8] = std::array::from_fn(|j| if passes(z[j], d[j]) { u32::MAX } else { 0 });
                        if write {
                            for j in 0..8 {
                                d[j] = f32::from_bits(z[j].to_bits() & m[j] | d[j].to_bits() & !m[j]);
                            }
                        }
                        for j in 0..8 {
                            v[j] = id & m[j] | v[j] & !m[j];
                        }
                        k += 8;
                    }
                    for (d, v) in d8.into_remainder().iter_mut().zip(v8.into_remainder()) {
                        test(k, d, v);
                        k += 1;
                    }
                });
            }
        }
        span
    }

    /// Shades the visible pixels of columns `span.0..=span.1` (the band's covered extent).
    fn shade<P: Pixel>(&self, visible: &[u32], y_base: i32, color: &mut [P], span: (usize, usize))
    where
        S: Shader<P>,
    {
        if <S as Shader<P>>::LANES {
            match self.batch.stride {
                6 => self.shade_gathered::<6, P>(visible, y_base, color, span),
                9 => self.shade_gathered::<9, P>(visible, y_base, color, span),
                _ => self.shade_gathered::<MAX_VARYINGS, P>(visible, y_base, color, span),
            }
            return;
        }
        // The interpolation loop is specialised for the strides the renderers use.
        match self.batch.stride {
            0 => self.shade_n::<0, P>(visible, y_base, color, span),
            3 => self.shade_n::<3, P>(visible, y_base, color, span),
            6 => self.shade_n::<6, P>(visible, y_base, color, span),
            9 => self.shade_n::<9, P>(visible, y_base, color, span),
            _ => self.shade_n::<MAX_VARYINGS, P>(visible, y_base, color, span),
        }
    }

    /// Shades the visible pixels with `N` varyings (or the batch's stride when `N` is
    /// [`MAX_VARYINGS`]).
    #[inline(always)]
    fn shade_n<const N: usize, P: Pixel>(&self, visible: &[u32], y_base: i32, color: &mut [P], span: (usize, usize))
    where
        S: Shader<P>,
    {
        let stride = if N == MAX_VARYINGS { self.batch.stride } else { N };
        let mut vary = [0f32; MAX_VARYINGS];
        let mut last = NONE;
        let mut s = &self.chunks[0].interp[0..0];
        // The current triangle's vertex varyings, copied into fixed-size arrays so that the
        // interpolation below is unrolled and free of bounds checks.
        let mut v = [[0f32; MAX_VARYINGS]; 3];
        for (row, (vis_row, color_row)) in visible.chunks(self.width).zip(color.chunks_mut(self.width)).enumerate() {
            let y = y_base as usize + row;
            let mut x = span.0;
            while x <= span.1 {
                let id = vis_row[x];
                if id == NONE {
                    x += 1;
                    continue;
                }
                // The run of pixels showing the same triangle.
                let end = vis_row[x + 1..=span.1].iter().position(|&i| i != id).map_or(span.1 + 1, |k| x + 1 + k);
                if id != last {
                    // Neighbouring pixels mostly show the same triangle: look it up once.
                    last = id;
                    let chunk = &self.chunks[(id >> ID_BITS) as usize];
                    let t = (id & ((1 << ID_BITS) - 1)) as usize;
                    s = &chunk.interp[t..t + 1];
                    for (dst, &r) in v.iter_mut().zip(&s[0].verts) {
                        dst[..stride].copy_from_slice(vertex_varyings(self.batch, chunk, r));
                    }
                }
                let s = &s[0];
                let dy = (y - usize::from(s.y0)) as f32;
                if end - x < LANES / 2 {
                    // A short run (a small triangle): pixel by pixel, the same arithmetic.
                    for (x, out) in (x..end).zip(&mut color_row[x..end]) {
                        let dx = (x - usize::from(s.x0)) as f32;
                        let l1 = s.l1[0] * dx + s.l1[1] * dy + s.l1[2];
                        let l2 = s.l2[0] * dx + s.l2[1] * dy + s.l2[2];
                        let wl = [(1.0 - l1 - l2) * s.inv_w[0], l1 * s.inv_w[1], l2 * s.inv_w[2]];
                        let inv = 1.0 / (wl[0] + wl[1] + wl[2]);
                        let b = [wl[0] * inv, wl[1] * inv, wl[2] * inv];
                        let n = if N == MAX_VARYINGS { stride } else { N };
                        for k in 0..n {
                            vary[k] = b[0] * v[0][k] + b[1] * v[1][k] + b[2] * v[2][k];
                        }
                        *out = self.shader.shade(s.tri_idx, s.front, &vary[..stride]);
                    }
                    x = end;
                    continue;
                }
                // The run's pixels in blocks of LANES, each lane with the arithmetic of one
                // pixel; lanes past the run's end are computed and dropped.
                for start in (x..end).step_by(LANES) {
                    let dx0 = (start - usize::from(s.x0)) as i32;
                    let dx: [f32; LANES] = std::array::from_fn(|j| (dx0 + j as i32) as f32);
                    let l1: [f32; LANES] = std::array::from_fn(|j| s.l1[0] * dx[j] + s.l1[1] * dy + s.l1[2]);
                    let l2: [f32; LANES] = std::array::from_fn(|j| s.l2[0] * dx[j] + s.l2[1] * dy + s.l2[2]);
                    // Perspective correction: weight by 1/w and renormalise.
                    let w0: [f32; LANES] = std::array::from_fn(|j| (1.0 - l1[j] - l2[j]) * s.inv_w[0]);
                    let w1: [f32; LANES] = std::array::from_fn(|j| l1[j] * s.inv_w[1]);
                    let w2: [f32; LANES] = std::array::from_fn(|j| l2[j] * s.inv_w[2]);
                    let inv: [f32; LANES] = std::array::from_fn(|j| 1.0 / (w0[j] + w1[j] + w2[j]));
                    let b0: [f32; LANES] = std::array::from_fn(|j| w0[j] * inv[j]);
                    let b1: [f32; LANES] = std::array::from_fn(|j| w1[j] * inv[j]);
                    let b2: [f32; LANES] = std::array::from_fn(|j| w2[j] * inv[j]);
                    let mut lanes = [[0f32; LANES]; MAX_VARYINGS];
                    let n = if N == MAX_VARYINGS { stride } else { N };
                    for (k, lane) in lanes.iter_mut().enumerate().take(n) {
                        *lane = std::array::from_fn(|j| b0[j] * v[0][k] + b1[j] * v[1][k] + b2[j] * v[2][k]);
                    }
                    let count = (end - start).min(LANES);
                    for (j, out) in color_row[start..start + count].iter_mut().enumerate() {
                        for (dst, lane) in vary.iter_mut().zip(&lanes).take(n) {
                            *dst = lane[j];
                        }
                        *out = self.shader.shade(s.tri_idx, s.front, &vary[..stride]);
                    }
                }
                x = end;
            }
        }
    }
}

impl<S> BandContext<'_, S> {
    /// [`BandContext::shade_n`] for shaders of lanes: the same interpolation, pixel by pixel, of
    /// every visible pixel in row order, gathered [`LANES`] at a time across runs, triangles and
    /// rows for [`Shader::shade_lanes`], so that lanes are full even where triangles cover only
    /// a few pixels of a row.
    #[inline(always)]
    fn shade_gathered<const N: usize, P: Pixel>(
        &self,
        visible: &[u32],
        y_base: i32,
        color: &mut [P],
        span: (usize, usize),
    ) where
        S: Shader<P>,
    {
        let stride = if N == MAX_VARYINGS { self.batch.stride } else { N };
        let mut lanes = Lanes::new();
        let mut last = NONE;
        let mut s = &self.chunks[0].interp[0..0];
        let mut v = [[0f32; MAX_VARYINGS]; 3];
        for (row, vis_row) in visible.chunks(self.width).enumerate() {
            let y = y_base as usize + row;
            for (x, &id) in vis_row.iter().enumerate().take(span.1 + 1).skip(span.0) {
                if id == NONE {
                    continue;
                }
                if id != last {
                    last = id;
                    let chunk = &self.chunks[(id >> ID_BITS) as usize];
                    let t = (id & ((1 << ID_BITS) - 1)) as usize;
                    s = &chunk.interp[t..t + 1];
                    for (dst, &r) in v.iter_mut().zip(&s[0].verts) {
                        dst[..stride].copy_from_slice(vertex_varyings(self.batch, chunk, r));
                    }
                }
                let s = &s[0];
                let dy = (y - usize::from(s.y0)) as f32;
                let dx = (x - usize::from(s.x0)) as f32;
                // The arithmetic of shade_n's pixels, so that the varyings are the same bits.
                let l1 = s.l1[0] * dx + s.l1[1] * dy + s.l1[2];
                let l2 = s.l2[0] * dx + s.l2[1] * dy + s.l2[2];
                let wl = [(1.0 - l1 - l2) * s.inv_w[0], l1 * s.inv_w[1], l2 * s.inv_w[2]];
                let inv = 1.0 / (wl[0] + wl[1] + wl[2]);
                let b = [wl[0] * inv, wl[1] * inv, wl[2] * inv];
                let j = lanes.len;
                let n = if N == MAX_VARYINGS { stride } else { N };
                for (k, lane) in lanes.varyings.iter_mut().enumerate().take(n) {
                    lane[j] = b[0] * v[0][k] + b[1] * v[1][k] + b[2] * v[2][k];
                }
                lanes.tri_idx[j] = s.tri_idx;
                lanes.front[j] = s.front;
                lanes.at[j] = row * self.width + x;
                lanes.len += 1;
                if lanes.len == LANES {
                    lanes.flush(self.shader, stride, color);
                }
            }
        }
        if lanes.len > 0 {
            lanes.flush(self.shader, stride, color);
        }
    }
}

#[inline]
fn vertex_varyings<'a>(batch: &'a Batch<'_>, chunk: &'a SetupChunk, r: u32) -> &'a [f32] {
    let stride = batch.stride;
    if r & EXTRA != 0 {
        let o = (r & !EXTRA) as usize * stride;
        &chunk.extra[o..o + stride]
    } else {
        let o = r as usize * stride;
        &batch.varyings[o..o + stride]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Per-pixel fragment counts for triangles given in window coordinates (pixels, y up).
    fn coverage_counts(w: u32, h: u32, tris: &[[(f64, f64); 3]]) -> Vec<u32> {
        let state = DrawState::new(w, h);
        let bounds = Bounds { pixels: (0, 0, w as i32 - 1, h as i32 - 1), origin: (0, 0) };
        let mut counts = vec![0u32; (w * h) as usize];
        for t in tris {
            let p = t.map(|(x, y)| Projected {
                x: (x * ONE as f64).round() as i64,
                y: (y * ONE as f64).round() as i64,
                z: 0.5,
                inv_w: 1.0,
                outcode: 0,
            });
            if let Some((cov, _)) = setup([&p[0], &p[1], &p[2]], [0, 1, 2], 0, &state, bounds) {
                for_each_covered(&cov, cov.y0.into(), cov.y1.into(), |x, y| {
                    counts[(y as u32 * w + x as u32) as usize] += 1
                });
            }
        }
        counts
    }

    /// A tiny deterministic generator (SplitMix64) for jittered meshes.
    fn rng(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = *seed;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn each_row_run_is_exactly_the_pixels_inside_all_three_edges() {
        // The run finder against the per-pixel test (e_0 | e_1 | e_2) >= 0 it replaces, on
        // random, thin, large and pixel-centre-aligned triangles, both windings.
        let (w, h) = (48u32, 40u32);
        let state = DrawState::new(w, h);
        let bounds = Bounds { pixels: (0, 0, w as i32 - 1, h as i32 - 1), origin: (0, 0) };
        let mut seed = 11;
        let mut checked = 0;
        for n in 0..3000 {
            let mut pt = || {
                let (x, y) = (rng(&mut seed) * 70.0 - 11.0, rng(&mut seed) * 60.0 - 10.0);
                if n % 7 == 0 { (x.floor() + 0.5, y.floor() + 0.5) } else { (x, y) }
            };
            let mut t = [pt(), pt(), pt()];
            if n % 5 == 0 {
                t[2] = (t[0].0 + 0.3 * (t[1].0 - t[0].0) + 0.01, t[0].1 + 0.3 * (t[1].1 - t[0].1)); // a sliver
            }
            let p = t.map(|(x, y)| Projected {
                x: (x * ONE as f64).round() as i64,
                y: (y * ONE as f64).round() as i64,
                z: 0.5,
                inv_w: 1.0,
                outcode: 0,
            });
            let Some((cov, _)) = setup([&p[0], &p[1], &p[2]], [0, 1, 2], 0, &state, bounds) else { continue };
            let mut runs = std::collections::BTreeSet::new();
            for_each_covered(&cov, cov.y0.into(), cov.y1.into(), |x, y| assert!(runs.insert((x, y))));
            let mut brute = std::collections::BTreeSet::new();
            for y in i32::from(cov.y0)..=i32::from(cov.y1) {
                for x in i32::from(cov.x0)..=i32::from(cov.x1) {
                    let (px, py) = (i64::from(x) * ONE + HALF, i64::from(y) * ONE + HALF);
                    let e: [i64; 3] =
                        std::array::from_fn(|i| i64::from(cov.a[i]) * px + i64::from(cov.b[i]) * py + cov.c[i]);
                    if (e[0] | e[1] | e[2]) >= 0 {
                        brute.insert((x, y));
                    }
                }
            }
            assert_eq!(runs, brute, "triangle {n}: {t:?}");
            checked += 1;
        }
        assert!(checked > 1000, "only {checked} triangles were set up");
    }

    #[test]
    fn shared_edges_leave_no_gap_and_no_double_pixel() {
        // A jittered 12×12 grid of quads, each split into two triangles with mixed windings,
        // some vertices snapped exactly onto pixel centres to hit the tie-breaking rule.
        let (w, h, n) = (64u32, 64u32, 12usize);
        let mut seed = 7;
        let mut grid = vec![(0.0, 0.0); (n + 1) * (n + 1)];
        for j in 0..=n {
            for i in 0..=n {
                let border = i == 0 || j == 0 || i == n || j == n;
                let (jx, jy) = if border { (0.0, 0.0) } else { (rng(&mut seed) - 0.5, rng(&mut seed) - 0.5) };
                let mut x = 4.0 + i as f64 * 4.5 + jx * 3.0;
                let mut y = 4.0 + j as f64 * 4.5 + jy * 3.0;
                if (i + j) % 5 == 0 {
                    x = x.floor() + 0.5;
                    y = y.floor() + 0.5;
                }
                grid[j * (n + 1) + i] = (x, y);
            }
        }
        let mut tris = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let v = |a: usize, b: usize| grid[b * (n + 1) + a];
                let (a, b, c, d) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
                if (i + j) % 2 == 0 {
                    tris.push([a, b, c]);
                    tris.push([a, d, c]); // clockwise: coverage must not depend on winding
                } else {
                    tris.push([a, b, d]);
                    tris.push([b, c, d]);
                }
            }
        }
        let counts = coverage_counts(w, h, &tris);
        // Every pixel centre strictly inside the outer square [4, 58] is covered exactly once.
        for y in 0..h {
            for x in 0..w {
                let (cx, cy) = (x as f64 + 0.5, y as f64 + 0.5);
                let c = counts[(y * w + x) as usize];
                if cx > 4.0 && cx < 58.0 && cy > 4.0 && cy < 58.0 {
                    assert_eq!(c, 1, "pixel ({x}, {y})");
                } else if !(4.0..=58.0).contains(&cx) || !(4.0..=58.0).contains(&cy) {
                    assert_eq!(c, 0, "pixel ({x}, {y}) outside");
                }
            }
        }
    }

    #[test]
    fn a_centre_on_a_left_or_bottom_edge_is_inside_and_on_top_or_right_is_not() {
        // Axis-aligned right triangles whose edges pass exactly through pixel centres.
        let lower_left = [(2.5, 2.5), (6.5, 2.5), (2.5, 6.5)]; // left and bottom edges through centres
        let c = coverage_counts(8, 8, &[lower_left]);
        assert_eq!(c[(2 * 8 + 2) as usize], 1, "corner on the left and bottom edges");
        assert_eq!(c[(2 * 8 + 5) as usize], 1, "on the bottom edge");
        assert_eq!(c[(5 * 8 + 2) as usize], 1, "on the left edge");
        let upper_right = [(6.5, 6.5), (2.5, 6.5), (6.5, 2.5)]; // top and right edges through centres
        let c = coverage_counts(8, 8, &[upper_right]);
        assert_eq!(c[(6 * 8 + 4) as usize], 0, "on the top edge");
        assert_eq!(c[(4 * 8 + 6) as usize], 0, "on the right edge");
        assert_eq!(c[(5 * 8 + 5) as usize], 1, "inside");
    }

    #[test]
    fn degenerate_and_offscreen_triangles_draw_nothing() {
        let c = coverage_counts(8, 8, &[[(1.0, 1.0), (5.0, 5.0), (3.0, 3.0)], [(20.0, 1.0), (30.0, 1.0), (25.0, 6.0)]]);
        assert!(c.iter().all(|&n| n == 0));
    }

    #[test]
    fn vertices_without_a_window_position_draw_nothing_and_do_not_overflow() {
        // Fuzz finding (gl_calls): w = 1e-40 passes every clip test (|x| <= 4w) but 1/w is
        // infinite, so x became i64::MAX and setup's edge products overflowed. Such a vertex,
        // a NaN one, or one at the eye (w = 0) that no plane cuts, gives no triangle.
        struct White;
        impl Shader for White {
            fn shade(&self, _: u32, _: bool, _: &[f32]) -> Color {
                Color::WHITE
            }
        }
        let ok = [Vec4::new(-0.5, -0.5, 0.0, 1.0), Vec4::new(0.5, -0.5, 0.0, 1.0), Vec4::new(0.0, 0.5, 0.0, 1.0)];
        for bad in [
            Vec4::new(1e-40, 1e-40, 0.0, 1e-40),
            Vec4::new(f32::NAN, 0.0, 0.0, 1.0),
            Vec4::new(0.0, 0.0, 0.0, 0.0),
            Vec4::new(0.0, 0.0, 0.0, f32::NAN),
        ] {
            let clip = [ok[0], ok[1], ok[2], bad];
            let triangles = [[0, 1, 3], [3, 1, 2], [0, 1, 2]];
            let batch = Batch { clip: &clip, varyings: &[], stride: 0, triangles: &triangles };
            let mut fb = Framebuffer::new(16, 16, Color::BLACK);
            draw_triangles(&mut fb, &DrawState::new(16, 16), &batch, &White);
            let lit = fb.color.iter().filter(|&&c| c == Color::WHITE).count();
            // Only the third, well-formed triangle is drawn: about half of its 8 × 8 box.
            assert!((20..=44).contains(&lit), "{bad}: {lit} pixels");
            let alone = Batch { triangles: &triangles[2..], ..batch };
            let mut reference = Framebuffer::new(16, 16, Color::BLACK);
            draw_triangles(&mut reference, &DrawState::new(16, 16), &alone, &White);
            assert_eq!(fb.color, reference.color, "{bad}");
        }
    }

    #[test]
    fn a_vertex_far_outside_the_guard_band_has_no_window_position() {
        // The fuzz finding's clipped vertex: y/w = 6e27 would saturate the sub-pixel i64.
        let vp = Viewport { x: 0, y: 0, width: 32, height: 32 };
        let far = project(Vec4::new(3.67342e-40, 1.191438e-10, 1.120393e-38, 1.8918112e-38), &vp, (0.0, 1.0));
        assert_ne!(far.outcode & UNPROJECTABLE, 0);
        // On the guard plane (|x| = GUARD · w), and at the viewport's corner, it has one.
        let edge = project(Vec4::new(GUARD * 2.0, -2.0, 0.0, 2.0), &vp, (0.0, 1.0));
        assert_eq!(edge.outcode & UNPROJECTABLE, 0);
        assert_eq!((edge.x, edge.y), (16 * 5 * ONE, 0));
    }

    #[test]
    fn viewport_bounds_do_not_overflow_at_extreme_corners() {
        let vp = |x, y, width, height| Viewport { x, y, width, height };
        assert_eq!(vp(0, 0, 16, 8).pixel_bounds(10, 10), Some((0, 0, 9, 7)));
        assert_eq!(vp(-4, 3, 8, 100).pixel_bounds(10, 10), Some((0, 3, 3, 9)));
        // Fuzz finding (gl_calls): x + width - 1 overflowed i32 here.
        assert_eq!(vp(i32::MAX, 0, 16384, 16).pixel_bounds(10, 10), None);
        assert_eq!(vp(i32::MIN, i32::MIN, 0, 0).pixel_bounds(10, 10), None);
        assert_eq!(vp(i32::MIN, 0, u32::MAX, 4).pixel_bounds(10, 10), Some((0, 0, 9, 3)));
        assert_eq!(vp(0, 0, 0, 5).pixel_bounds(10, 10), None);
    }

    #[test]
    fn cull_and_front_face_follow_window_winding() {
        let p = [(1.0, 1.0), (7.0, 1.0), (1.0, 7.0)].map(|(x, y)| Projected {
            x: (x * ONE as f64) as i64,
            y: (y * ONE as f64) as i64,
            z: 0.5,
            inv_w: 1.0,
            outcode: 0,
        });
        let b = Bounds { pixels: (0, 0, 7, 7), origin: (0, 0) };
        let ccw = [&p[0], &p[1], &p[2]];
        let cw = [&p[0], &p[2], &p[1]];
        let back = DrawState { cull: Cull::Back, ..DrawState::new(8, 8) };
        assert!(setup(ccw, [0, 1, 2], 0, &back, b).is_some_and(|(_, i)| i.front));
        assert!(setup(cw, [0, 1, 2], 0, &back, b).is_none());
        let cw_front = DrawState { front_ccw: false, ..back };
        assert!(setup(cw, [0, 1, 2], 0, &cw_front, b).is_some_and(|(_, i)| i.front));
    }
}
