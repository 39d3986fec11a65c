//! illum-raster: the software rasterizer (work in progress in this commit: the pipeline lands next).

use illum_core::Image;
use illum_scene::{Progress, Renderer, Scene};

/// The rasterizer backend.
#[derive(Clone, Copy, Debug, Default)]
pub struct Rasterizer;

impl Renderer for Rasterizer {
    fn render(&self, scene: &Scene, _progress: &dyn Progress) -> Image {
        Image::new(scene.render.width, scene.render.height, scene.render.background)
    }
}
