//! illum-raster: a software rasterizer that follows OpenGL's rules, and the lecture's rendering
//! options on top of it (6.5): wireframe, ambient only, flat, Gouraud, Phong and mixed shading.
//!
//! Two layers. [`pipeline`] is GL's triangle pipeline without the lighting: homogeneous clipping,
//! perspective division, viewport, fixed-point edge functions with the left/bottom fill rule,
//! a z-buffer, perspective-correct varyings and a [`pipeline::Shader`] per visible pixel; the GL
//! layer drives it directly. [`Rasterizer`] renders a [`Scene`]: it lights vertices, faces or
//! pixels with `illum_lighting::illuminate` according to the shading mode and draws each object.
//! Work is split over rayon's pool in bands of rows; the image does not depend on the number of
//! threads. The second layer, and with it illum-scene, is the `scene` feature (on by default);
//! illum-gl takes the pipeline alone.
//!
//! ```
//! use illum_raster::Rasterizer;
//! use illum_scene::{NoProgress, Renderer, Scene};
//! let mut scene = Scene::lecture_sphere(2);
//! scene.render.width = 32;
//! scene.render.height = 32;
//! let image = Rasterizer.render(&scene, &NoProgress);
//! // The sphere covers the centre; the corner shows the black background.
//! assert!(image.get(16, 16).r > 0.1);
//! assert_eq!(image.get(0, 0), illum_core::Color::BLACK);
//! ```

mod clip;
pub mod fragment;
mod framebuffer;
pub mod line;
pub mod pipeline;
#[cfg(feature = "scene")]
mod render;

pub use framebuffer::{Buffers, Framebuffer, Rgba8Framebuffer};
#[cfg(feature = "scene")]
pub use render::render_into;

#[cfg(feature = "scene")]
use illum_core::Image;
#[cfg(feature = "scene")]
use illum_scene::{Progress, Renderer, Scene};

/// The rasterizer backend.
#[cfg(feature = "scene")]
#[derive(Clone, Copy, Debug, Default)]
pub struct Rasterizer;

#[cfg(feature = "scene")]
impl Renderer for Rasterizer {
    fn render(&self, scene: &Scene, progress: &dyn Progress) -> Image {
        let mut fb = Framebuffer::new(scene.render.width, scene.render.height, scene.render.background);
        render_into(scene, &mut fb, progress);
        fb.to_image()
    }
}
