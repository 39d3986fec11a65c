//! Textured triangles on the deferred path of `illum_raster::pipeline`, whose shader sees a
//! fragment's varyings but not its pixel. A textured vertex carries only its colours and its
//! clip position (x, y, w) as varyings, from which the shader finds the fragment's pixel; its
//! texture coordinates stay beside the batch, and the shader evaluates them at the pixels of
//! the fragment's 2×2 quad from its triangle's plane equations ([`LpPlanes`], set up once per
//! triangle before the batch is drawn), as llvmpipe interpolates them. So the number of units
//! is not bounded by the pipeline's varyings. The texturing itself is [`TextureStage::apply`].

use illum_core::{Color, Vec4};
use illum_raster::pipeline::{DrawState, Shader, Viewport};
use rayon::prelude::*;

use super::stage::{LpPlanes, TextureStage};
use crate::render::{Layout, unorm8};

/// Varyings a textured vertex carries after its colours: the clip position x, y, w.
pub(crate) const CLIP_VARYINGS: usize = 3;

/// Triangles per parallel task of the plane set-up.
const PLANE_CHUNK: usize = 1024;

/// The shader of a textured batch.
pub(crate) struct TexturedShader<'a> {
    layout: Layout,
    /// Flat shading: each triangle's colour varyings.
    flat: Option<&'a [f32]>,
    stage: &'a TextureStage,
    /// Each triangle's texture coordinate planes (`None`: no area in llvmpipe's arithmetic).
    planes: Vec<Option<LpPlanes>>,
    /// The batch's texture coordinates and triangles, for a triangle without planes: it takes
    /// its first vertex's coordinates.
    coords: &'a [f32],
    triangles: &'a [[u32; 3]],
    viewport: Viewport,
    fb_height: u32,
}

impl<'a> TexturedShader<'a> {
    /// The shader of the batch of `triangles` whose vertices have clip positions `clip` and
    /// texture coordinates `coords` ([`TextureStage::coord_floats`] each).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        layout: Layout,
        flat: Option<&'a [f32]>,
        stage: &'a TextureStage,
        state: &DrawState,
        clip: &[Vec4],
        coords: &'a [f32],
        triangles: &'a [[u32; 3]],
        fb_height: u32,
    ) -> TexturedShader<'a> {
        let n = stage.coord_floats();
        let viewport = state.viewport;
        let of = |i: u32| &coords[i as usize * n..(i as usize + 1) * n];
        let planes = triangles
            .par_iter()
            .with_min_len(PLANE_CHUNK)
            .map(|t| LpPlanes::new(t.map(|i| clip[i as usize]), t.map(of), n, &viewport, fb_height))
            .collect();
        TexturedShader { layout, flat, stage, planes, coords, triangles, viewport, fb_height }
    }

    /// The window pixel of a fragment at interpolated clip position `pos` (x, y, w).
    fn pixel(&self, pos: &[f32]) -> (i32, i32) {
        let vp = self.viewport;
        let to_window = |c: f32, w: f32, origin: i32, size: u32| (c / w + 1.0) * 0.5 * size as f32 + origin as f32;
        (
            to_window(pos[0], pos[2], vp.x, vp.width).floor() as i32,
            to_window(pos[1], pos[2], vp.y, vp.height).floor() as i32,
        )
    }
}

impl Shader for TexturedShader<'_> {
    fn shade(&self, tri_idx: u32, front_facing: bool, v: &[f32]) -> Color {
        let k = self.layout.floats();
        let colors = match self.flat {
            Some(table) => &table[tri_idx as usize * k..(tri_idx as usize + 1) * k],
            None => &v[..k],
        };
        let o = if self.layout.two_sided && !front_facing { self.layout.side_floats() } else { 0 };
        let primary = [colors[o], colors[o + 1], colors[o + 2], 1.0];
        let n = self.stage.coord_floats();
        let c = match &self.planes[tri_idx as usize] {
            Some(planes) => {
                let (x, y) = self.pixel(&v[k..k + CLIP_VARYINGS]);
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
                let first = self.triangles[tri_idx as usize][0] as usize;
                let coords = &self.coords[first * n..(first + 1) * n];
                self.stage.apply(primary, [coords; 4], 0)
            }
        };
        // The colour sum (GL 1.5 §3.9): the secondary colour added after texturing.
        let mut rgb = [c[0], c[1], c[2]];
        if self.layout.separate {
            for (x, s) in rgb.iter_mut().zip(&colors[o + 3..o + 6]) {
                *x += s;
            }
        }
        Color::new(unorm8(rgb[0]), unorm8(rgb[1]), unorm8(rgb[2]))
    }
}

/// The clip position a textured vertex carries after its colours.
pub(crate) fn clip_varyings(clip: Vec4) -> [f32; CLIP_VARYINGS] {
    [clip.x, clip.y, clip.w]
}
