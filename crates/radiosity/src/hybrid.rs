//! The two-pass hybrid of radiosity and ray tracing (Wallace, Cohen and Greenberg 1987, "A
//! Two-Pass Solution to the Rendering Equation"; Sillion and Puech 1989): the view-independent
//! radiosity solution supplies the diffuse interreflection, and a view-dependent ray-tracing
//! pass adds what radiosity cannot hold, the specular part: mirror reflection (k_r),
//! refraction (k_t, Snell's law and optionally Fresnel, as the Whitted tracer does) and Phong
//! highlights (k_s) of the scene's point, spot and distant lights, with shadow rays.
//!
//! At each hit the diffuse term is the solution's radiosity there, interpolated across the
//! display triangle that the same ray hits (so it matches [`crate::SolutionRenderer`] pixel for
//! pixel on diffuse scenes, emitters included); the local model is evaluated with k_a, k_d and
//! emission zeroed, which leaves the highlight. The ray tree is the Whitted tracer's own
//! (`illum_raytrace::Whitted::render_local`) with this as its local term, so reflection,
//! refraction, Fresnel, shadows and sampling are those of the ray tracer, written once. What this pass does not do: light reflected by a mirror onto a diffuse surface
//! (caustics, and a mirror's own share of the lamp's light) is not in the radiosity solution,
//! which treats every surface as diffuse with ρ = k_d; the extended form factors of Wallace et
//! al. 1987 would add it.

use illum_accel::{Bvh, Ray};
use illum_core::{Color, Image};
use illum_lighting::{Light, LightingModel, Material, Viewer, illuminate};
use illum_raytrace::{LocalTerm, OptionsError, Whitted};
use illum_scene::{Progress, Renderer, Scene};
use illum_trace::{Geometry, SurfaceHit};

use crate::solution::Solution;

/// The hybrid renderer over a solution of the scene it renders.
#[derive(Clone, Debug)]
pub struct HybridRenderer<'a> {
    solution: &'a Solution,
    display: Bvh,
    /// Most reflections and refractions along a path from the eye (≥ 0).
    pub max_depth: u32,
    /// A ray whose weight in the pixel is below this is not traced.
    pub min_contribution: f32,
    /// n × n samples per pixel on a regular grid (≥ 1).
    pub samples_per_side: u32,
}

impl<'a> HybridRenderer<'a> {
    /// The hybrid over `solution`, with depth 5, cut-off 10⁻³ and one sample per pixel.
    #[must_use]
    pub fn new(solution: &'a Solution) -> HybridRenderer<'a> {
        let m = &solution.mesh;
        HybridRenderer {
            solution,
            display: Bvh::from_triangles(&m.positions, &m.triangles),
            max_depth: 5,
            min_contribution: 1e-3,
            samples_per_side: 1,
        }
    }

    /// Checks the options against the ray tracer's limits ([`MAX_DEPTH`],
    /// [`MAX_SAMPLES_PER_SIDE`]) and the cut-off's range 0 ..= 1.
    ///
    /// # Errors
    /// The first option out of its range.
    pub fn check(&self) -> Result<(), OptionsError> {
        self.whitted().check()
    }

    /// The solution's radiosity where `ray` first meets its display mesh, if that is (to within
    /// `tolerance` along the ray) where the scene's geometry meets it at `t`.
    fn radiosity_along(&self, ray: &Ray, t: f32, tolerance: f32) -> Color {
        let Some(h) = self.display.intersect(ray) else { return Color::BLACK };
        if (h.t - t).abs() > tolerance {
            return Color::BLACK;
        }
        let m = &self.solution.mesh;
        let [a, b, c] = m.triangles[h.prim_idx as usize].map(|v| m.radiosity[v as usize]);
        a * (1.0 - h.u - h.v) + b * h.u + c * h.v
    }
}

/// The hybrid's local term in Whitted's ray tree: the solution's radiosity where the ray meets
/// the display mesh (the diffuse interreflection, emitters included), plus the local model's
/// specular term alone (k_a, k_d and emission zeroed) with the lights the shadow rays reach.
struct RadiosityLocal<'a> {
    hybrid: &'a HybridRenderer<'a>,
    /// How far apart, along a unit of ray, the display mesh's hit and the scene's may be.
    tolerance: f32,
}

impl LocalTerm for RadiosityLocal<'_> {
    fn needs_lights(&self, hit: &SurfaceHit) -> bool {
        hit.material.k_s.max_component() > 0.0
    }

    fn local(&self, hit: &SurfaceHit, ray: &Ray, viewer: &Viewer, lights: &[Light], lighting: &LightingModel) -> Color {
        let tolerance = self.tolerance * (1.0 + hit.t * ray.direction.length());
        let diffuse = self.hybrid.radiosity_along(ray, hit.t, tolerance);
        if lights.is_empty() || !self.needs_lights(hit) {
            return diffuse;
        }
        let specular_only = Material { k_a: Color::BLACK, k_d: Color::BLACK, emission: Color::BLACK, ..hit.material };
        diffuse + illuminate(hit.lit_point, hit.lit_normal, &specular_only, lights, lighting, viewer)
    }
}

impl HybridRenderer<'_> {
    /// The Whitted tracer this hybrid runs: its depth, cut-off and samples, shadows through
    /// transparent surfaces, Fresnel per material, and no area-light samples (what the area
    /// lights give diffuse surfaces is in the solution).
    #[must_use]
    pub fn whitted(&self) -> Whitted {
        Whitted {
            max_depth: self.max_depth,
            min_contribution: self.min_contribution,
            samples_per_side: self.samples_per_side,
            area_light_samples: 0,
            ..Whitted::default()
        }
    }
}

impl Renderer for HybridRenderer<'_> {
    fn render(&self, scene: &Scene, progress: &dyn Progress) -> Image {
        let b = scene.bounds();
        let size = if b.is_empty() { 1.0 } else { (b.max - b.min).length() };
        let local = RadiosityLocal { hybrid: self, tolerance: 1e-4 * size.max(1e-30) };
        // Triangles only, as the display mesh is: an analytic sphere would meet rays off it.
        let geometry = Geometry::meshes_only(scene);
        self.whitted().render_local(scene, &geometry, &local, progress).0
    }
}
