//! The texturing a fragment gets (OpenGL 1.5 §3.8): each enabled unit samples its texture at
//! the fragment's coordinates, divided by q, with λ from the fragment's 2×2 quad, and its
//! environment combines the result with the colour from the unit before (the primary colour at
//! the first), in unit order. Built once per batch from the context's state; the fragment stage
//! calls [`TextureStage::apply`] between the interpolated colour and the colour sum.

use std::sync::Arc;

use illum_core::Vec4;
use illum_core::isa::Isa;
use illum_raster::pipeline::{BLOCK, Viewport};
use illum_texture::{RowQuads, Texture};

use super::MAX_TEXTURE_UNITS;
use super::env::{self, Combine, Inputs, RunInputs};

/// One unit that textures in a draw.
#[derive(Clone, Debug)]
pub(crate) struct StageUnit {
    /// The unit's number (for crossbar sources).
    pub(crate) unit: usize,
    pub(crate) texture: Arc<Texture>,
    /// The environment resolved for the texture's base format.
    pub(crate) combine: Combine,
    /// GL_TEXTURE_ENV_COLOR, clamped.
    pub(crate) constant: [f32; 4],
}

/// The texture units of a draw, in unit order; their coordinates are the fragment's texture
/// varyings, four (s, t, r, q) per unit in the same order.
#[derive(Clone, Debug)]
pub struct TextureStage {
    units: Vec<StageUnit>,
    pub(crate) needs_quad: bool,
    /// The texturing state's epoch it was built at: equal epochs, equal stages.
    epoch: u64,
}

impl PartialEq for TextureStage {
    fn eq(&self, other: &TextureStage) -> bool {
        self.epoch == other.epoch && self.units.len() == other.units.len()
    }
}

impl TextureStage {
    pub(crate) fn new(units: Vec<StageUnit>, epoch: u64) -> TextureStage {
        let needs_quad = units.iter().any(|u| u.texture.needs_quad());
        TextureStage { units, needs_quad, epoch }
    }

    /// The epoch of the texturing state the stage was built from.
    #[must_use]
    pub fn epoch(&self) -> u64 {
        self.epoch
    }

    /// Texture varyings a fragment needs: four per unit.
    #[must_use]
    pub fn coord_floats(&self) -> usize {
        4 * self.units.len()
    }

    /// The colour of a fragment after texturing: `primary` (RGBA in [0, 1]) through every
    /// unit's environment. `quad[p]` holds the texture varyings (4 per unit) at pixel p of the
    /// fragment's 2×2 quad (top left, top right, bottom left, bottom right, in llvmpipe's
    /// top-down order) and the fragment is pixel `me`; without [`TextureStage::needs_quad`]
    /// only `quad[me]` is read.
    #[must_use]
    pub fn apply(&self, primary: [f32; 4], quad: [&[f32]; 4], me: usize) -> [f32; 4] {
        let mut textures = [[0.0f32; 4]; MAX_TEXTURE_UNITS];
        for (i, u) in self.units.iter().enumerate() {
            let project = |v: &[f32]| {
                let c = &v[4 * i..4 * i + 4];
                // s/q, t/q, r/q as Mesa lowers the projective lookup: c · (1/q).
                let inv_q = 1.0 / c[3];
                [c[0] * inv_q, c[1] * inv_q, c[2] * inv_q]
            };
            let coords = if self.needs_quad {
                [project(quad[0]), project(quad[1]), project(quad[2]), project(quad[3])]
            } else {
                [project(quad[me]); 4]
            };
            textures[u.unit] = u.texture.sample(&coords, me);
        }
        let mut previous = primary;
        for u in &self.units {
            let inputs = Inputs { textures: &textures, unit: u.unit, constant: u.constant, primary, previous };
            previous = env::apply(&u.combine, &inputs);
        }
        previous
    }
}

/// Columns of a row run's quads: a run of [`BLOCK`] pixels that starts on a quad's right
/// column spans `BLOCK + 2`.
pub(crate) const RUN_COLUMNS: usize = BLOCK + 2;

const _: () = assert!(BLOCK <= illum_texture::ROW_PIXELS, "the sampler takes whole runs");

/// The texture varyings of a row run's quads by column, `[varying][column]` (4 per unit):
/// column `c` is the `c`-th pixel from the left of the run's first quad.
pub(crate) type RunVaryings = [[f32; RUN_COLUMNS]; 16];

/// A row run's texture varyings and those of the other row of its 2×2 quads, for
/// [`TextureStage::apply_row`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct RowCoords<'a> {
    /// On the run's own row.
    pub(crate) own: &'a RunVaryings,
    /// On the quads' other row (unread without [`TextureStage::needs_quad`]: may be `own`).
    pub(crate) other: &'a RunVaryings,
    /// Columns in use (even).
    pub(crate) columns: usize,
    /// The run's first pixel's column (0 or 1).
    pub(crate) first: usize,
    /// Whether the run is the quads' bottom row.
    pub(crate) bottom: bool,
}

/// Unit `i`'s s, t, r divided by q (as [`TextureStage::apply`] projects them) at the first
/// `columns` columns.
#[inline(always)]
fn project(v: &RunVaryings, i: usize, columns: usize, out: &mut [[f32; RUN_COLUMNS]; 3]) {
    let [s, t, r, q] = [&v[4 * i], &v[4 * i + 1], &v[4 * i + 2], &v[4 * i + 3]];
    let [os, ot, or] = out;
    // (Bounded by the arrays' length, so that the loop runs without bounds checks, in lanes.)
    for c in 0..columns.min(RUN_COLUMNS) {
        let inv_q = 1.0 / q[c];
        os[c] = s[c] * inv_q;
        ot[c] = t[c] * inv_q;
        or[c] = r[c] * inv_q;
    }
}

impl TextureStage {
    /// [`TextureStage::apply`] of a run of at most [`BLOCK`] pixels on one row: `colors[j]`,
    /// the primary colour of the run's pixel `j` (column `first + j` of `coords`), becomes its
    /// textured colour, bit for bit what `apply` gives. Each unit samples the whole run at once
    /// ([`Texture::sample_row_with`] with the instructions of `isa`) and combines it
    /// ([`env::apply_run`]).
    #[inline(always)]
    pub(crate) fn apply_row(&self, isa: Isa, coords: &RowCoords<'_>, colors: &mut [[f32; 4]]) {
        let len = colors.len();
        let columns = coords.columns;
        let mut sampled = [[[0f32; 4]; BLOCK]; MAX_TEXTURE_UNITS];
        let mut own = [[0f32; RUN_COLUMNS]; 3];
        let mut other = [[0f32; RUN_COLUMNS]; 3];
        for (i, u) in self.units.iter().enumerate() {
            project(coords.own, i, columns, &mut own);
            if self.needs_quad {
                project(coords.other, i, columns, &mut other);
            }
            let own_rows = [&own[0][..columns], &own[1][..columns], &own[2][..columns]];
            let other_rows = if self.needs_quad {
                [&other[0][..columns], &other[1][..columns], &other[2][..columns]]
            } else {
                own_rows
            };
            let (top, bottom) = if coords.bottom { (other_rows, own_rows) } else { (own_rows, other_rows) };
            let row = RowQuads { top, bottom, first: coords.first, on_bottom: coords.bottom };
            u.texture.sample_row_with(isa, &row, &mut sampled[u.unit][..len]);
        }
        let mut primary = [[0f32; 4]; BLOCK];
        primary[..len].copy_from_slice(colors);
        for u in &self.units {
            let inputs = RunInputs { textures: &sampled, unit: u.unit, constant: u.constant, primary: &primary[..len] };
            env::apply_run(&u.combine, &inputs, colors);
        }
    }
}

/// A triangle's texture coordinates as llvmpipe interpolates them (lp_state_setup.c and
/// lp_bld_interp.c, Mesa 22.3): from the vertices' window positions in its top-down framebuffer
/// (x_w = (x_c · (1/w_c)) · s_x + t_x, fused, with the viewport's scale and translation), plane
/// equations a = a₀ + (∂a/∂x) x + (∂a/∂y) y of a/w and of 1/w through the pixel centres,
/// evaluated at a pixel as fused multiply-adds and divided by the interpolated 1/w. Matching
/// its arithmetic, not only its mathematics, keeps texel choices at exact texel edges and the
/// 8-bit filter weights the same as Mesa's where minification magnifies tiny differences.
#[derive(Clone, Debug)]
pub(crate) struct LpPlanes {
    /// Per texture varying: a₀, ∂a/∂x, ∂a/∂y of a/w.
    a: [[f32; 3]; 16],
    /// The same of 1/w.
    w: [f32; 3],
    n: usize,
    height: u32,
}

impl LpPlanes {
    /// The planes of the triangle with clip positions `clip` and texture varyings `attrs`
    /// (`n` each) in viewport `vp` of a framebuffer `height` rows high; `None` for a triangle
    /// without area.
    pub(crate) fn new(clip: [Vec4; 3], attrs: [&[f32]; 3], n: usize, vp: &Viewport, height: u32) -> Option<LpPlanes> {
        let half_w = 0.5 * vp.width as f32;
        let half_h = 0.5 * vp.height as f32;
        let (sx, tx) = (half_w, half_w + vp.x as f32);
        // Mesa's window-system framebuffers are upside down: y' = H − (y scaled and moved).
        let (sy, ty) = (-half_h, height as f32 - (half_h + vp.y as f32));
        let win = |c: Vec4| {
            let oow = 1.0 / c.w;
            ((c.x * oow).mul_add(sx, tx), (c.y * oow).mul_add(sy, ty), oow)
        };
        let mut v = clip.map(win);
        let mut attrs = attrs;
        // llvmpipe sets up counter-clockwise triangles in its own coordinates as they come and
        // swaps the first two vertices of the others (lp_setup_tri.c, triangle_both).
        let area = (v[0].0 - v[1].0) * (v[2].1 - v[0].1) - (v[2].0 - v[0].0) * (v[0].1 - v[1].1);
        if area == 0.0 || !area.is_finite() {
            return None;
        }
        if area < 0.0 {
            v.swap(0, 1);
            attrs.swap(0, 1);
        }
        let (x0c, y0c) = (v[0].0 - 0.5, v[0].1 - 0.5);
        let (dx01, dy01) = (v[0].0 - v[1].0, v[0].1 - v[1].1);
        let (dx20, dy20) = (v[2].0 - v[0].0, v[2].1 - v[0].1);
        let ooa = 1.0 / (dx01 * dy20 - dy01 * dx20);
        let (dx20, dy20, dx01, dy01) = (dx20 * ooa, dy20 * ooa, dx01 * ooa, dy01 * ooa);
        let coef = |a0: f32, a1: f32, a2: f32| {
            let da01 = a0 - a1;
            let da20 = a2 - a0;
            let dadx = da01 * dy20 - da20 * dy01;
            let dady = da20 * dx01 - da01 * dx20;
            [a0 - (dadx * x0c + dady * y0c), dadx, dady]
        };
        let mut a = [[0.0; 3]; 16];
        for (k, plane) in a.iter_mut().enumerate().take(n) {
            *plane = coef(attrs[0][k] * v[0].2, attrs[1][k] * v[1].2, attrs[2][k] * v[2].2);
        }
        Some(LpPlanes { a, w: coef(v[0].2, v[1].2, v[2].2), n, height })
    }

    /// [`LpPlanes::eval`] at the first `columns` pixels of row `y` from column `x0`:
    /// `out[k][c]` is varying `k` at pixel (`x0 + c`, `y`), with the same arithmetic.
    #[inline(always)]
    pub(crate) fn eval_row(&self, x0: i32, y: i32, columns: usize, out: &mut RunVaryings) {
        let py = (self.height as i32 - 1 - y) as f32;
        let at = |p: &[f32; 3], px: f32| p[2].mul_add(py, p[1].mul_add(px, p[0]));
        let mut px = [0f32; RUN_COLUMNS];
        for (c, x) in px.iter_mut().enumerate() {
            *x = (x0 + c as i32) as f32;
        }
        let mut oow = [0f32; RUN_COLUMNS];
        for (o, &x) in oow.iter_mut().zip(&px) {
            *o = 1.0 / at(&self.w, x);
        }
        for (lane, p) in out.iter_mut().zip(&self.a).take(self.n) {
            for ((v, &x), &o) in lane[..columns].iter_mut().zip(&px[..columns]).zip(&oow[..columns]) {
                *v = at(p, x) * o;
            }
        }
    }

    /// The varyings at pixel (x, y) (window coordinates, y up) into `out`.
    pub(crate) fn eval(&self, x: i32, y: i32, out: &mut [f32]) {
        let (px, py) = (x as f32, (self.height as i32 - 1 - y) as f32);
        let at = |p: &[f32; 3]| p[2].mul_add(py, p[1].mul_add(px, p[0]));
        let oow = 1.0 / at(&self.w);
        for (o, p) in out.iter_mut().zip(&self.a).take(self.n) {
            *o = at(p) * oow;
        }
    }
}

/// The four pixels of the 2×2 quad holding pixel (x, y) (window coordinates, y up, in a
/// framebuffer `height` rows high) in llvmpipe's order, TL, TR, BL, BR: llvmpipe aligns quads
/// to even columns and even rows counted from the top of the framebuffer, its first row. Also
/// which of the four (x, y) is.
#[must_use]
pub fn quad_pixels(x: i32, y: i32, height: u32) -> ([(i32, i32); 4], usize) {
    let x0 = x & !1;
    let m = height as i32 - 1 - y;
    let m0 = m & !1;
    let (top, bottom) = (height as i32 - 1 - m0, height as i32 - 2 - m0);
    ([(x0, top), (x0 + 1, top), (x0, bottom), (x0 + 1, bottom)], ((x - x0) + 2 * (m - m0)) as usize)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texturing::env::TexEnv;
    use illum_texture::{Filter, Format, Image, MipFilter, Sampler, Target, Wrap};

    fn texture(c: [f32; 4]) -> Arc<Texture> {
        let mut im = Image::new(Format::Rgba8, 2, 1, 1, 1, 0).expect("valid");
        im.set(0, 0, 0, c);
        let s = Sampler::new(Filter::Nearest, MipFilter::None, Filter::Nearest, Wrap::Repeat);
        Arc::new(Texture::new(Target::D2, vec![vec![Arc::new(im)]], s).expect("complete"))
    }

    #[test]
    fn quads_align_to_even_rows_from_the_top() {
        // A 128-row framebuffer: rows 127 and 126 (top down 0 and 1) form a quad.
        assert_eq!(quad_pixels(5, 126, 128), ([(4, 127), (5, 127), (4, 126), (5, 126)], 3));
        assert_eq!(quad_pixels(4, 127, 128).1, 0);
        // An odd height shifts the pairs: rows 126 and 125 of a 127-row framebuffer.
        assert_eq!(quad_pixels(0, 126, 127).0[0], (0, 126));
        assert_eq!(quad_pixels(0, 125, 127), ([(0, 126), (1, 126), (0, 125), (1, 125)], 2));
    }

    #[test]
    fn units_modulate_in_order() {
        let t0 = texture([1.0, 0.5, 0.0, 1.0]);
        let t1 = texture([0.5, 1.0, 1.0, 1.0]);
        let env = TexEnv::default();
        let unit = |unit, texture: &Arc<Texture>| StageUnit {
            unit,
            texture: Arc::clone(texture),
            combine: env.resolve(texture.base_format()),
            constant: [0.0; 4],
        };
        let stage = TextureStage::new(vec![unit(0, &t0), unit(1, &t1)], 0);
        assert_eq!(stage.coord_floats(), 8);
        assert!(!stage.needs_quad);
        let coords = [0.5, 0.5, 0.0, 1.0, 0.5, 0.5, 0.0, 1.0];
        let out = stage.apply([1.0; 4], [&coords; 4], 0);
        let half = illum_texture::image::unorm8_to_f32(128);
        assert_eq!(out, [half, half, 0.0, 1.0]);
    }
}
