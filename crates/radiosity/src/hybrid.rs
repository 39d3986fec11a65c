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
//! emission zeroed, which leaves the highlight; reflected and transmitted rays recurse to
//! `max_depth`. What this pass does not do: light reflected by a mirror onto a diffuse surface
//! (caustics, and a mirror's own share of the lamp's light) is not in the radiosity solution,
//! which treats every surface as diffuse with ρ = k_d; the extended form factors of Wallace et
//! al. 1987 would add it.

use illum_accel::{Bvh, Ray};
use illum_core::{Color, Image};
use illum_lighting::{Light, Material, Viewer, illuminate};
use illum_raytrace::{MAX_DEPTH, MAX_SAMPLES_PER_SIDE, OptionsError};
use illum_scene::{Progress, Renderer, Scene};
use illum_trace::optics::split;
use illum_trace::{CameraRays, Geometry, SurfaceHit};
use rayon::prelude::*;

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
        if self.max_depth > MAX_DEPTH {
            return Err(OptionsError::Depth { value: self.max_depth, max: MAX_DEPTH });
        }
        if !(1..=MAX_SAMPLES_PER_SIDE).contains(&self.samples_per_side) {
            return Err(OptionsError::SamplesPerSide { value: self.samples_per_side, max: MAX_SAMPLES_PER_SIDE });
        }
        if !(0.0..=1.0).contains(&self.min_contribution) {
            return Err(OptionsError::MinContribution { value: self.min_contribution });
        }
        Ok(())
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

struct Pass<'a> {
    hybrid: &'a HybridRenderer<'a>,
    scene: &'a Scene,
    geometry: Geometry,
    tolerance: f32,
}

impl Pass<'_> {
    fn trace(&self, ray: &Ray, depth: u32, weight: Color, viewer: Viewer) -> Color {
        let Some(hit) = self.geometry.intersect(ray) else { return self.scene.render.background };
        let tolerance = self.tolerance * (1.0 + hit.t * ray.direction.length());
        let mut color = self.hybrid.radiosity_along(ray, hit.t, tolerance) + self.highlight(&hit, &viewer);
        let m = &hit.material;
        if depth >= self.hybrid.max_depth || (m.mirror.max_component() <= 0.0 && m.transmittance.max_component() <= 0.0)
        {
            return color;
        }
        let v = -ray.direction.normalize_or_zero();
        let fresnel = m.fresnel;
        let s = split(m, v, hit.shading_normal, hit.geometric_normal, hit.front, fresnel);
        for (k, direction) in [(s.reflect, Some(s.reflected)), (s.transmit, s.transmitted)] {
            let Some(direction) = direction else { continue };
            let w = weight * k;
            let strength = w.max_component();
            if !(strength > 0.0 && strength >= self.hybrid.min_contribution) {
                continue;
            }
            let child = hit.spawn(direction);
            let from = Viewer { position: child.origin, direction: -child.direction };
            color += k * self.trace(&child, depth + 1, w, from);
        }
        color
    }

    /// The local model's specular term alone, with the lights the shadow rays reach.
    fn highlight(&self, hit: &SurfaceHit, viewer: &Viewer) -> Color {
        let m = &hit.material;
        if m.k_s.max_component() <= 0.0 || self.scene.lights.is_empty() {
            return Color::BLACK;
        }
        let specular_only = Material { k_a: Color::BLACK, k_d: Color::BLACK, emission: Color::BLACK, ..*m };
        let lights: Vec<Light> =
            self.scene.lights.iter().filter(|light| !self.geometry.occluded(&hit.shadow_ray(light))).copied().collect();
        illuminate(hit.point, hit.lit_normal, &specular_only, &lights, &self.scene.lighting, viewer)
    }
}

impl Renderer for HybridRenderer<'_> {
    fn render(&self, scene: &Scene, progress: &dyn Progress) -> Image {
        let (w, h) = (scene.render.width, scene.render.height);
        let b = scene.bounds();
        let size = if b.is_empty() { 1.0 } else { (b.max - b.min).length() };
        let pass =
            Pass { hybrid: self, scene, geometry: Geometry::meshes_only(scene), tolerance: 1e-4 * size.max(1e-30) };
        let rays = CameraRays::new(&scene.camera, w, h);
        let eye = Viewer { position: scene.camera.eye, direction: scene.camera.towards_eye() };
        let n = self.samples_per_side.max(1);
        progress.start(u64::from(h), "rows");
        let rows: Vec<Vec<Color>> = (0..h)
            .into_par_iter()
            .map(|y| {
                let row = (0..w)
                    .map(|x| {
                        let mut sum = Color::BLACK;
                        for sy in 0..n {
                            for sx in 0..n {
                                let (px, py) = ((sx as f32 + 0.5) / n as f32, (sy as f32 + 0.5) / n as f32);
                                let ray = rays.ray(x as f32 + px, y as f32 + py);
                                let c = pass.trace(&ray, 0, Color::WHITE, eye);
                                sum += if c.is_finite() { c } else { scene.render.background };
                            }
                        }
                        sum * (1.0 / (n * n) as f32)
                    })
                    .collect();
                progress.advance(1);
                row
            })
            .collect();
        Image { width: w, height: h, pixels: rows.into_iter().flatten().collect() }
    }
}
