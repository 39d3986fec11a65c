//! illum-pathtrace: a Monte Carlo path tracer for Kajiya's rendering equation (1986), the ground
//! truth against which illum's other methods are compared.
//!
//! **Design.** The scene is ray traced through `illum_trace::Geometry` (one BVH, the same
//! hits, normals and materials as the Whitted tracer). `bsdf::Bsdf` reads illum's `Material` as a
//! Lambertian lobe (k_d), a normalised Phong lobe (k_s, shininess), a mirror (k_r) and a
//! dielectric (k_t, ior), with the Whitted tracer's weights for the last two; emission makes a
//! triangle an area light. [`PathTracer`] walks paths from the eye with next-event estimation
//! (area lights by multiple importance sampling, point lights directly) and Russian roulette.
//! `reference` is that walk one path at a time, written as the rendering equation reads
//! ([`PathTracer::accumulate_reference`]); the renderer runs it sixteen paths at a time in SIMD
//! lanes (`integrator`), which give the reference's bits on every instruction set (tested on
//! every example scene), so a change to the physics is made in the reference first.
//! Random numbers are counter-based, keyed by (seed, pixel, sample); sums are fixed point
//! ([`Accumulator`]), so the image depends on nothing but the scene, the seed and the sample
//! count, and tiles or sample ranges rendered apart merge into the same bits.
//!
//! ```
//! use illum_pathtrace::PathTracer;
//! use illum_scene::{NoProgress, Renderer, Scene};
//! let mut scene = Scene::lecture_sphere(2);
//! scene.render.width = 16;
//! scene.render.height = 16;
//! let image = PathTracer { spp: 4, ..PathTracer::default() }.render(&scene, &NoProgress);
//! assert!(image.get(8, 8).r > 0.05);
//! assert!(image.is_finite());
//! ```

mod accumulator;
mod bsdf;
mod integrator;
mod lanes;
mod part;
mod reference;
pub mod sampling;

pub use accumulator::{Accumulator, DecodeError, MAGIC, MAX_SAMPLE_VALUE, MergeError, Region};
pub use integrator::{MAX_DEPTH, MAX_SPP, OptionsError, PathTracer};
pub use part::{AssembleError, Assembly, Fnv1a, PART_MAGIC, Part, PartError, PartHeader};
