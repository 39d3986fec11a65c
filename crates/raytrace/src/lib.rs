//! illum-raytrace: the Whitted ray tracer (lecture 6.10): the binary ray tree of shadow,
//! reflected and transmitted rays over the ray-traced scene of illum-trace.
//!
//! **Design.** [`Whitted`] traces the lecture's binary ray tree through the ray-traced scene
//! of `illum_trace` (its `Geometry`, camera rays and optics): at each hit
//! `illum_lighting::illuminate`, the same function the rasterizer calls, with the lights that
//! the shadow rays reach (ambient terms are not shadowed), plus k_r times the reflected ray and
//! k_t times the transmitted one (Snell's law, total internal reflection, Schlick's Fresnel), to
//! a depth limit and a contribution cut-off. The local model is evaluated at the hit's
//! `lit_point` with its `lit_normal` (illum-trace): the hit itself, or on a flat object the
//! face's shading point, so that each flat face gets the rasterizer's one colour (shadow and
//! secondary rays still leave the hit; docs/scene-format.md, "Shading modes in the ray-based
//! backends"). Rows run in parallel on rayon; random numbers
//! (stratified jitter, area-light samples) are counter-based, so the image is the same on any
//! number of threads.
//!
//! ```
//! use illum_raytrace::Whitted;
//! use illum_scene::{NoProgress, Renderer, Scene};
//! let mut scene = Scene::lecture_sphere(3);
//! scene.render.width = 24;
//! scene.render.height = 24;
//! let image = Whitted::default().render(&scene, &NoProgress);
//! // The sphere covers the centre; the corner shows the black background.
//! assert!(image.get(12, 12).r > 0.1);
//! assert_eq!(image.get(0, 0), illum_core::Color::BLACK);
//! ```

mod whitted;

pub use whitted::{
    LocalModel, LocalTerm, MAX_AREA_LIGHT_SAMPLES, MAX_DEPTH, MAX_SAMPLES_PER_SIDE, MAX_SHADOW_SURFACES, OptionsError,
    Whitted,
};
