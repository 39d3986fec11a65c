//! illum-raytrace: the Whitted ray tracer (lecture 6.10), and the ray-traced view of a scene that
//! every ray-based backend shares.
//!
//! **Design.** [`Geometry`] puts every object's triangles, placed by their transforms, into one
//! `illum_accel` BVH and answers a ray with a [`SurfaceHit`]: point, geometric and interpolated
//! normals on the ray's side, the material of the side hit (colour material applied), emission.
//! It also lists the emissive triangles as area lights and samples points on them.
//! [`CameraRays`] inverts the camera's GL projection, so that an eye ray meets what the
//! rasterizer draws in the same pixel. [`Whitted`] traces the lecture's binary ray tree: at each
//! hit `illum_lighting::illuminate`, the same function the rasterizer calls, with the lights
//! that the shadow rays reach (ambient terms are not shadowed), plus k_r times the reflected ray
//! and k_t times the transmitted one ([`optics`]: Snell's law, total internal reflection,
//! Schlick's Fresnel), to a depth limit and a contribution cut-off. Rows run in parallel on
//! rayon; random numbers (stratified jitter, area-light samples) are counter-based
//! ([`rng::SampleRng`]), so the image is the same on any number of threads.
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

mod camera;
mod geometry;
pub mod optics;
pub mod rng;
mod whitted;

pub use camera::CameraRays;
pub use geometry::{
    Emitter, EmitterLanes, EmitterSample, Geometry, LANES, RayLanes, SurfaceHit, SurfaceLanes, SurfacePoint,
    offset_origin,
};
pub use optics::Fresnel;
pub use whitted::{
    MAX_AREA_LIGHT_SAMPLES, MAX_DEPTH, MAX_SAMPLES_PER_SIDE, MAX_SHADOW_SURFACES, OptionsError, TraceStats, Whitted,
};
