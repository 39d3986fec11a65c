//! illum-trace: the scene as the ray-based backends see it, shared by the Whitted ray tracer
//! (illum-raytrace), the path tracer (illum-pathtrace) and the hybrid of radiosity and ray
//! tracing (illum-radiosity).
//!
//! **Design.** [`Geometry`] puts every object's triangles, placed by their transforms, into one
//! `illum_accel` BVH (an object marked `Analytic::Sphere` as the exact sphere) and answers a ray
//! with a [`SurfaceHit`]: point, geometric and interpolated normals on the ray's side, the
//! material of the side hit (colour material applied), emission, and where and with which
//! normal a local model lights it (`lit_point`, `lit_normal`: on a flat object the face's
//! shading point, as the rasterizer's flat shading, so one colour per face). It lists the emissive
//! triangles and spheres as area lights and samples points on them ([`EmitterSample`]).
//! [`SurfacePoint`] starts the rays that leave a hit (reflected, transmitted, shadow rays to a
//! point or an area light) just off its surface, by the hit's own error bound
//! ([`offset_by_error`], pbrt-v4's, so that a scene moved far from the origin keeps its
//! shadows). [`CameraRays`] inverts the camera's GL
//! projection, so that an eye ray meets what the rasterizer draws in the same pixel. [`optics`]
//! holds the weights and directions of mirror reflection and refraction (Snell's law, total
//! internal reflection, Schlick's Fresnel) that both tracers use, [`rng`] the counter-based
//! random numbers keyed by (seed, pixel, sample), so that images do not depend on threads.
//!
//! Every query has a one-ray form, the reference, and a form for [`LANES`] rays at once in
//! structure-of-arrays lanes ([`Geometry::intersect_lanes`], [`Geometry::occluded_lanes`],
//! [`Geometry::sample_emitter_lanes`], [`CameraRays::ray_lanes`]) that gives each lane the
//! one-ray answer bit for bit, on every instruction set ([`Isa`]).
//!
//! ```
//! use illum_trace::{CameraRays, Geometry};
//! use illum_scene::Scene;
//! let scene = Scene::lecture_sphere(3);
//! let geometry = Geometry::new(&scene);
//! let ray = CameraRays::new(&scene.camera, 64, 64).ray(32.0, 32.0);
//! // The eye ray through the centre meets the sphere, facing the camera.
//! let hit = geometry.intersect(&ray).expect("the sphere");
//! assert!(hit.front && hit.geometric_normal.dot(ray.direction) < 0.0);
//! ```

mod camera;
mod geometry;
pub mod optics;
pub mod rng;

pub use camera::CameraRays;
pub use geometry::{
    Emitter, EmitterLanes, EmitterSample, Geometry, Isa, LANES, RayLanes, SurfaceHit, SurfaceLanes, SurfacePoint,
    offset_by_error, offset_coordinate, offset_origin,
};
pub use optics::Fresnel;

/// Ray counts of one render, by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TraceStats {
    /// Eye rays.
    pub primary_rays: u64,
    /// Reflected and transmitted rays.
    pub secondary_rays: u64,
    /// Shadow rays, to point lights and to area-light samples.
    pub shadow_rays: u64,
}

impl TraceStats {
    /// All rays cast.
    #[must_use]
    pub fn total(&self) -> u64 {
        self.primary_rays + self.secondary_rays + self.shadow_rays
    }
}
