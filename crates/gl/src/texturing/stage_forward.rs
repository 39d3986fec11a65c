//! Textured triangles on the forward path of `illum_raster::pipeline`, whose fragment shader
//! sees each fragment's pixel and triangle. A textured vertex's texture coordinates stay beside
//! the batch instead of among its varyings; the shader evaluates them at the pixels of the
//! fragment's 2×2 quad from its triangle's plane equations ([`LpPlanes`], set up once per
//! triangle before the batch is drawn), as llvmpipe interpolates them. So the number of units is
//! not bounded by the pipeline's varyings. The texturing itself is [`TextureStage::apply`]; the
//! colour sum, fog and the per-fragment operations follow it (`render::ForwardShader`).

use illum_core::Vec4;
use illum_core::isa::Isa;
use illum_raster::pipeline::DrawState;
use rayon::prelude::*;

use super::stage::{LpPlanes, RUN_COLUMNS, RowCoords, TextureStage};

illum_core::multiversion! {
    /// [`TexturedFragments::run_lanes`] compiled for `isa`.
    fn textured_run(
        isa: Isa,
        t: &TexturedFragments<'_>,
        planes: &LpPlanes,
        x0: i32,
        y: i32,
        colors: &mut [[f32; 4]],
    ) {
        t.run_lanes(isa, planes, x0, y, colors);
    }
}

/// Triangles per parallel task of the plane set-up.
const PLANE_CHUNK: usize = 1024;

/// The texturing of a textured batch's fragments.
pub(crate) struct TexturedFragments<'a> {
    stage: &'a TextureStage,
    /// Each triangle's texture coordinate planes (`None`: no area in llvmpipe's arithmetic).
    planes: Vec<Option<LpPlanes>>,
    /// The batch's texture coordinates and triangles, for a triangle without planes: it takes
    /// its first vertex's coordinates.
    coords: &'a [f32],
    triangles: &'a [[u32; 3]],
    fb_height: u32,
}

impl<'a> TexturedFragments<'a> {
    /// The texturing of the batch of `triangles` whose vertices have clip positions `clip` and
    /// texture coordinates `coords` ([`TextureStage::coord_floats`] each).
    pub(crate) fn new(
        stage: &'a TextureStage,
        state: &DrawState,
        clip: &[Vec4],
        coords: &'a [f32],
        triangles: &'a [[u32; 3]],
        fb_height: u32,
    ) -> TexturedFragments<'a> {
        let n = stage.coord_floats();
        let viewport = state.viewport;
        let of = |i: u32| &coords[i as usize * n..(i as usize + 1) * n];
        let planes = triangles
            .par_iter()
            .with_min_len(PLANE_CHUNK)
            .map(|t| LpPlanes::new(t.map(|i| clip[i as usize]), t.map(of), n, &viewport, fb_height))
            .collect();
        TexturedFragments { stage, planes, coords, triangles, fb_height }
    }

    /// [`TexturedFragments::apply`] of a run of at most [`illum_raster::pipeline::BLOCK`] pixels of triangle `prim`
    /// on row `y` from column `x0`: `colors[j]`, the interpolated primary colour of pixel
    /// (`x0 + j`, `y`), becomes its textured colour, bit for bit, where `alive[j]` (the other
    /// pixels may change too). Each pixel's
    /// varyings are evaluated once for the whole run (and once on the quads' other row when λ
    /// needs them), and each unit samples the run at once ([`TextureStage::apply_row`]).
    pub(crate) fn apply_run(&self, prim: u32, x0: i32, y: i32, alive: &[bool], colors: &mut [[f32; 4]]) {
        self.apply_run_with(Isa::detect(), prim, x0, y, alive, colors);
    }

    /// [`TexturedFragments::apply_run`] with the instructions of `isa` (the same bits on each).
    pub(crate) fn apply_run_with(&self, isa: Isa, prim: u32, x0: i32, y: i32, alive: &[bool], colors: &mut [[f32; 4]]) {
        match &self.planes[prim as usize] {
            Some(planes) => textured_run(isa, self, planes, x0, y, colors),
            None => {
                for (j, c) in colors.iter_mut().enumerate() {
                    if alive[j] {
                        *c = self.apply(prim, x0 + j as i32, y, *c);
                    }
                }
            }
        }
    }

    /// [`TexturedFragments::apply_run`] of a triangle with planes.
    #[inline(always)]
    fn run_lanes(&self, isa: Isa, planes: &LpPlanes, x0: i32, y: i32, colors: &mut [[f32; 4]]) {
        let (pixels, me) = super::stage::quad_pixels(x0, y, self.fb_height);
        let (first, bottom) = (me & 1, me >= 2);
        let left = x0 - first as i32;
        let columns = (first + colors.len() + 1) & !1;
        let mut own = [[0f32; RUN_COLUMNS]; 16];
        planes.eval_row(left, y, columns, &mut own);
        if self.stage.needs_quad {
            // (Only here: the other row's array is not even zeroed for runs that need none.)
            let mut other = [[0f32; RUN_COLUMNS]; 16];
            let y_other = if bottom { pixels[0].1 } else { pixels[2].1 };
            planes.eval_row(left, y_other, columns, &mut other);
            self.stage.apply_row(isa, &RowCoords { own: &own, other: &other, columns, first, bottom }, colors);
        } else {
            self.stage.apply_row(isa, &RowCoords { own: &own, other: &own, columns, first, bottom }, colors);
        }
    }

    /// The textured colour of triangle `prim`'s fragment at pixel (x, y) (y from the bottom)
    /// whose interpolated primary colour is `primary` (RGBA).
    pub(crate) fn apply(&self, prim: u32, x: i32, y: i32, primary: [f32; 4]) -> [f32; 4] {
        let n = self.stage.coord_floats();
        match &self.planes[prim as usize] {
            Some(planes) => {
                let (pixels, me) = super::stage::quad_pixels(x, y, self.fb_height);
                let mut quad = [[0f32; 16]; 4];
                if self.stage.needs_quad {
                    for (out, (px, py)) in quad.iter_mut().zip(pixels) {
                        planes.eval(px, py, &mut out[..n]);
                    }
                } else {
                    planes.eval(x, y, &mut quad[me][..n]);
                }
                let [a, b, c, d] = &quad;
                self.stage.apply(primary, [&a[..n], &b[..n], &c[..n], &d[..n]], me)
            }
            None => {
                let first = self.triangles[prim as usize][0] as usize;
                let coords = &self.coords[first * n..(first + 1) * n];
                self.stage.apply(primary, [coords; 4], 0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use illum_texture::{Filter, Format, Image, MipFilter, Sampler, Target, Texture, Wrap};

    use super::*;
    use crate::texturing::env::TexEnv;
    use crate::texturing::stage::StageUnit;

    #[test]
    fn runs_texture_like_fragments_on_every_instruction_set() {
        // A mipmapped 8 × 8 RGBA8 texture (the sampler's fast case, λ from quads) on one
        // perspective triangle covering a 70 × 9 framebuffer: every run, on each copy, against
        // TexturedFragments::apply at each of its pixels.
        let mut levels = Vec::new();
        for (l, n) in [8u32, 4, 2, 1].into_iter().enumerate() {
            let mut im = Image::new(Format::Rgba8, 2, n, n, 1, 0).expect("valid size");
            for j in 0..n as i32 {
                for i in 0..n as i32 {
                    let v = ((i * 37 + j * 11 + l as i32 * 5) % 256) as f32 / 255.0;
                    im.set(i, j, 0, [v, 1.0 - v, 0.5 * v, 1.0]);
                }
            }
            levels.push(Arc::new(im));
        }
        let sampler = Sampler::new(Filter::Linear, MipFilter::Linear, Filter::Linear, Wrap::Repeat);
        let texture = Arc::new(Texture::new(Target::D2, vec![levels], sampler).expect("complete"));
        let env = TexEnv::default();
        let unit = StageUnit {
            unit: 0,
            texture: Arc::clone(&texture),
            combine: env.resolve(texture.base_format()),
            constant: [0.0; 4],
        };
        let stage = TextureStage::new(vec![unit], 0);
        let (w, h) = (70u32, 9u32);
        let state = DrawState::new(w, h);
        let clip = [Vec4::new(-3.0, -1.0, 0.0, 1.0), Vec4::new(6.0, -3.0, 0.0, 3.0), Vec4::new(-2.0, 4.0, 0.0, 2.0)];
        let coords = [0.0, 0.0, 0.0, 1.0, 9.0, 0.5, 0.0, 1.0, 0.25, 4.0, 0.0, 1.0];
        let triangles = [[0, 1, 2]];
        let t = TexturedFragments::new(&stage, &state, &clip, &coords, &triangles, h);
        assert!(t.planes[0].is_some());
        let primary = |x: i32, y: i32| [x as f32 / w as f32, y as f32 / h as f32, 0.5, 1.0];
        for isa in Isa::available() {
            for y in 0..h as i32 {
                for (x0, len) in [(0, 64), (1, 64), (6, 63), (64, 6), (3, 1)] {
                    let alive = [true; 64];
                    let mut got: Vec<[f32; 4]> = (0..len).map(|j| primary(x0 + j as i32, y)).collect();
                    t.apply_run_with(isa, 0, x0, y, &alive[..len], &mut got);
                    for (j, c) in got.iter().enumerate() {
                        let x = x0 + j as i32;
                        let want = t.apply(0, x, y, primary(x, y));
                        assert_eq!(c.map(f32::to_bits), want.map(f32::to_bits), "{isa:?} pixel ({x}, {y})");
                    }
                }
            }
        }
    }
}
