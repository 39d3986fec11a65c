//! Displaying a solution from any camera: the display mesh through illum's rasterizer, vertex
//! radiosities interpolated across each triangle (Gouraud 1971; perspective-correct, as GL's
//! smooth shading is).

use illum_core::{Color, Image, Vec4};
use illum_raster::Framebuffer;
use illum_raster::pipeline::{Batch, Cull, DrawState, Shader, draw_triangles};
use illum_scene::{Progress, Renderer, Scene};

use crate::solution::Solution;

/// Renders a [`Solution`] with the scene's camera and render settings (size, background,
/// back-face culling). Radiosity is view-independent: the scene's lights, materials and shading
/// mode play no part here.
#[derive(Clone, Copy, Debug)]
pub struct SolutionRenderer<'a> {
    solution: &'a Solution,
}

impl<'a> SolutionRenderer<'a> {
    /// A renderer of `solution`.
    #[must_use]
    pub fn new(solution: &'a Solution) -> SolutionRenderer<'a> {
        SolutionRenderer { solution }
    }
}

struct Interpolated;

impl Shader for Interpolated {
    fn shade(&self, _tri_idx: u32, _front_facing: bool, v: &[f32]) -> Color {
        Color::new(v[0], v[1], v[2])
    }
}

impl Renderer for SolutionRenderer<'_> {
    fn render(&self, scene: &Scene, progress: &dyn Progress) -> Image {
        let (w, h) = (scene.render.width, scene.render.height);
        let m = &self.solution.mesh;
        progress.start(m.triangles.len() as u64, "triangles");
        let mut fb = Framebuffer::new(w, h, scene.render.background);
        let clip_from_world = scene.camera.clip_from_view(w as f32 / h as f32) * scene.camera.view_from_world();
        let clip: Vec<Vec4> = m.positions.iter().map(|p| clip_from_world * p.extend(1.0)).collect();
        let varyings: Vec<f32> = m.radiosity.iter().flat_map(|c| c.to_array()).collect();
        let state = DrawState {
            cull: if scene.render.cull_back_faces { Cull::Back } else { Cull::None },
            ..DrawState::new(w, h)
        };
        let batch = Batch { clip: &clip, varyings: &varyings, stride: 3, triangles: &m.triangles };
        draw_triangles(&mut fb, &state, &batch, &Interpolated);
        progress.advance(m.triangles.len() as u64);
        fb.to_image()
    }
}
