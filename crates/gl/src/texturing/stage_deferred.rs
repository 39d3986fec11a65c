//! Textured triangles on the deferred path of `illum_raster::pipeline`, whose shader sees a
//! fragment's varyings but not its pixel: the vertex stage appends the clip position (x, y, w)
//! to the texture coordinates, from which the shader finds the pixel, and it evaluates the
//! texture coordinates at the other pixels of the fragment's 2×2 quad from the triangle's
//! vertices by homogeneous barycentrics (Olano and Greer 1997), valid for vertices behind the
//! eye too. This serves until the forward fragment path (which hands the quad over directly)
//! is in place; the texturing itself is [`TextureStage::apply`].

use illum_core::{Color, Vec4};
use illum_raster::pipeline::{DrawState, Shader, Viewport};

use super::stage::{LpPlanes, TextureStage};
use crate::render::{Layout, unorm8};

/// The shader of a textured batch.
pub(crate) struct TexturedShader<'a> {
    layout: Layout,
    /// Flat shading: each triangle's colour varyings.
    flat: Option<&'a [f32]>,
    stage: &'a TextureStage,
    /// Where the texture coordinates start in a vertex's varyings.
    first: usize,
    quad: Option<QuadSource<'a>>,
}

/// What the shader needs to evaluate a triangle's texture coordinates at any pixel.
struct QuadSource<'a> {
    clip: &'a [Vec4],
    varyings: &'a [f32],
    stride: usize,
    /// Where the texture coordinates start in a vertex's varyings.
    first: usize,
    triangles: &'a [[u32; 3]],
    viewport: Viewport,
    fb_height: u32,
}

impl<'a> TexturedShader<'a> {
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        layout: Layout,
        flat: Option<&'a [f32]>,
        stage: &'a TextureStage,
        state: &DrawState,
        clip: &'a [Vec4],
        varyings: &'a [f32],
        triangles: &'a [[u32; 3]],
        fb_height: u32,
    ) -> TexturedShader<'a> {
        let first = layout.floats();
        let stride = first + super::stage::textured_extra(stage);
        let quad = Some(QuadSource { clip, varyings, stride, first, triangles, viewport: state.viewport, fb_height });
        TexturedShader { layout, flat, stage, first, quad }
    }
}

impl QuadSource<'_> {
    /// The quad's texture varyings (TL, TR, BL, BR) and which of them the fragment is, for a
    /// fragment of triangle `tri` at clip position `pos` (x, y, w), interpolated as llvmpipe
    /// does; `None` for a triangle without area.
    fn quad(&self, tri: u32, pos: [f32; 3], n: usize, out: &mut [[f32; 16]; 4]) -> Option<usize> {
        let vp = self.viewport;
        let to_window = |c: f32, w: f32, origin: i32, size: u32| (c / w + 1.0) * 0.5 * size as f32 + origin as f32;
        let px = to_window(pos[0], pos[2], vp.x, vp.width).floor() as i32;
        let py = to_window(pos[1], pos[2], vp.y, vp.height).floor() as i32;
        let (pixels, me) = super::stage::quad_pixels(px, py, self.fb_height);
        let t = self.triangles[tri as usize].map(|i| i as usize);
        let attrs = t.map(|i| &self.varyings[i * self.stride + self.first..i * self.stride + self.first + n]);
        let planes = LpPlanes::new(t.map(|i| self.clip[i]), attrs, n, &vp, self.fb_height)?;
        for (o, (x, y)) in out.iter_mut().zip(pixels) {
            planes.eval(x, y, &mut o[..n]);
        }
        Some(me)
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
        let coords = &v[self.first..self.first + n];
        let c = match &self.quad {
            Some(q) => {
                let mut quad = [[0f32; 16]; 4];
                let p = self.first + n;
                match q.quad(tri_idx, [v[p], v[p + 1], v[p + 2]], n, &mut quad) {
                    Some(me) => {
                        let [a, b, c, d] = &quad;
                        self.stage.apply(primary, [&a[..n], &b[..n], &c[..n], &d[..n]], me)
                    }
                    None => self.stage.apply(primary, [coords; 4], 0),
                }
            }
            None => self.stage.apply(primary, [coords; 4], 0),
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

/// The clip position a textured vertex carries after its texture coordinates (when the stage
/// needs quads).
pub(crate) fn clip_varyings(clip: Vec4) -> [f32; 3] {
    [clip.x, clip.y, clip.w]
}
