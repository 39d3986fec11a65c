//! Textured triangles on the forward path of `illum_raster::pipeline`, whose fragment shader
//! sees each fragment's pixel and triangle. A textured vertex's texture coordinates stay beside
//! the batch instead of among its varyings; the shader evaluates them at the pixels of the
//! fragment's 2×2 quad from its triangle's plane equations ([`LpPlanes`], set up once per
//! triangle before the batch is drawn), as llvmpipe interpolates them. So the number of units is
//! not bounded by the pipeline's varyings. The texturing itself is [`TextureStage::apply`]; the
//! colour sum, fog and the per-fragment operations follow it (`render::ForwardShader`).

use illum_core::Vec4;
use illum_raster::pipeline::DrawState;
use rayon::prelude::*;

use super::stage::{LpPlanes, TextureStage};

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
