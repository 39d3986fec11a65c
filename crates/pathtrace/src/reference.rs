//! The reference path tracer: one path at a time, each step a term of Kajiya's rendering
//! equation. The sixteen-lane tracer ([`crate::integrator`]) computes exactly this, bit for bit
//! (tested on every example scene and every instruction set); a change to the physics is made
//! here first, and the lanes follow.

use std::f32::consts::PI;
use std::ops::Range;

use illum_accel::Ray;
use illum_core::Color;
use illum_scene::Scene;
use illum_trace::rng::{SampleRng, pixel_scramble, sobol_2d};
use illum_trace::{CameraRays, Geometry, SurfaceHit, offset_origin};

use crate::PathTracer;
use crate::accumulator::{Accumulator, Region};
use crate::bsdf::Bsdf;
use crate::sampling::power_heuristic;

/// How the direction of a path's last segment was drawn, which decides how emission found
/// along it is weighted.
#[derive(Clone, Copy, Debug)]
enum Drawn {
    /// By the camera or a Dirac lobe (mirror, refraction): light sampling cannot find that
    /// direction, so emission seen along it counts in full.
    Dirac,
    /// From a smooth lobe with this density per unit solid angle: light sampling could have
    /// found the same emitter point, and the two estimates share it by their MIS weights.
    Smooth(f32),
}

/// One random walk per sample, the readable form of [`PathTracer`].
pub(crate) struct Reference<'a> {
    pub(crate) scene: &'a Scene,
    pub(crate) geometry: &'a Geometry,
    pub(crate) opts: PathTracer,
}

impl Reference<'_> {
    /// Samples `samples` of pixels `xs` of row `y`, as fixed-point sums per pixel.
    pub(crate) fn row(&self, rays: &CameraRays, y: u32, xs: Range<u32>, samples: Range<u32>) -> Vec<[u64; 3]> {
        let width = u64::from(self.scene.render.width);
        xs.map(|x| {
            let pixel = u64::from(y) * width + u64::from(x);
            let scramble = pixel_scramble(self.opts.seed, pixel);
            let mut sum = [0u64; 3];
            for s in samples.clone() {
                // A point of the pixel from its scrambled Sobol sequence (a box filter), then
                // the sample's own random stream.
                let (jx, jy) = sobol_2d(s, scramble);
                let ray = rays.ray(x as f32 + jx, y as f32 + jy);
                let mut rng = SampleRng::new(self.opts.seed, pixel, u64::from(s));
                let l = self.radiance(ray, &mut rng);
                for (acc, v) in sum.iter_mut().zip(l.to_array()) {
                    *acc = acc.saturating_add(Accumulator::quantize(v));
                }
            }
            sum
        })
        .collect()
    }

    /// The radiance arriving along `ray`, estimated by one random walk:
    ///
    /// L(x, ω_o) = L_e(x, ω_o) + ∫ f(x, ω_i, ω_o) L(x', −ω_i) cos θ_i dω_i,
    ///
    /// at each vertex x the emission seen (L_e), the light arriving directly from the light
    /// sources (next-event estimation), and one direction ω_i drawn from the BSDF to continue
    /// the integral; β, the throughput, is the product of f cos θ / p along the path.
    fn radiance(&self, mut ray: Ray, rng: &mut SampleRng) -> Color {
        let mut l = Color::BLACK;
        let mut beta = Color::WHITE;
        let mut drawn = Drawn::Dirac;
        for depth in 0.. {
            let Some(hit) = self.geometry.intersect(&ray) else {
                // The background is radiance from every direction.
                return l + beta * self.scene.render.background;
            };
            // L_e, weighted against the light sample that could have found the same point.
            if hit.emission.max_component() > 0.0 {
                let weight = match drawn {
                    Drawn::Dirac => 1.0,
                    Drawn::Smooth(p_bsdf) => power_heuristic(p_bsdf, self.emitter_pdf(&ray, &hit)),
                };
                l += beta * hit.emission * weight;
            }
            if depth >= self.opts.max_depth {
                break;
            }
            let wo = -ray.direction;
            let bsdf = Bsdf::at(&hit, wo, self.opts.fresnel.applies_to(&hit.material));
            if bsdf.is_black() {
                break;
            }
            // Next-event estimation: the light sources' direct share of the integral.
            if bsdf.has_smooth() {
                l += beta * self.direct_light(&hit, &bsdf, rng);
            }
            // The integral's next direction, drawn from the BSDF.
            let u_lobe = rng.next_f32();
            let Some(s) = bsdf.sample(u_lobe, rng.next_2d()) else { break };
            beta = beta * s.weight;
            drawn = s.pdf.map_or(Drawn::Dirac, Drawn::Smooth);
            ray = hit.spawn(s.wi);
            // Russian roulette: past `rr_depth` bounces a path goes on with probability
            // q = min(0.95, max β) and is reweighted by 1/q, which keeps the estimate unbiased.
            if depth + 1 >= self.opts.rr_depth {
                let q = beta.max_component().min(0.95);
                if q.is_nan() || rng.next_f32() >= q {
                    break;
                }
                beta *= 1.0 / q;
            }
            if !beta.is_finite() || beta.max_component() <= 0.0 {
                break;
            }
        }
        l
    }

    /// The density per unit solid angle, seen from `ray`'s origin, with which light sampling
    /// picks the emitter point `hit` (the area density times d²/cos θ_e).
    fn emitter_pdf(&self, ray: &Ray, hit: &SurfaceHit) -> f32 {
        let cos_e = hit.geometric_normal.dot(-ray.direction).abs();
        let p_area = self.geometry.emitter_pdf_area(ray.origin, hit.object, hit.triangle, hit.point);
        p_area * hit.t * hit.t / cos_e
    }

    /// The light arriving at `hit` directly from the light sources, times the smooth part of the
    /// BSDF and cos θ: one point sampled on the area lights (weighted against BSDF sampling by
    /// the power heuristic, Veach and Guibas 1995), and every point, spot and distant light,
    /// each seen if its shadow ray is unblocked.
    fn direct_light(&self, hit: &SurfaceHit, bsdf: &Bsdf, rng: &mut SampleRng) -> Color {
        let x = hit.point;
        let mut direct = Color::BLACK;
        let u_pick = rng.next_f32();
        let (u, v) = rng.next_2d();
        if let Some(e) = self.geometry.sample_emitter(x, u_pick, u, v) {
            let to_light = e.point - x;
            let radiance = e.radiance_towards(-to_light);
            // The shadow ray ends just off the light, on the receiver's side of it.
            let side = if to_light.dot(e.normal) < 0.0 { e.normal } else { -e.normal };
            let target = offset_origin(e.point, side);
            let d2 = to_light.dot(to_light);
            let wi = to_light / d2.sqrt();
            let cos_e = wi.dot(e.normal).abs();
            let f = bsdf.eval(wi);
            let p_bsdf = bsdf.pdf(wi);
            let cos = bsdf.cos_theta(wi);
            let lit = radiance.max_component() > 0.0 && cos_e > 0.0 && f.max_component() > 0.0 && d2 > 0.0;
            if lit && !self.geometry.occluded(&hit.spawn_to(target)) {
                // The area density as a solid-angle density: p_A d² / cos θ_e.
                let p_light = e.pdf_area * d2 / cos_e;
                let weight = power_heuristic(p_light, p_bsdf);
                direct += f * radiance * (cos * weight / p_light);
            }
        }
        // Not the lights that stand in for the emitters sampled above (the scene says which).
        for light in self.scene.lights_beside_emitters(self.geometry.has_emitters()) {
            // A point or spot light of diffuse intensity L_d gives the irradiance
            // E = π L_d · attenuation · spot · cos θ, so that a Lambertian surface shows the
            // local model's diffuse term k_d L_d (l·n) · attenuation · spot (PathTracer's doc).
            let incidence = light.incidence(x);
            let wi = incidence.l;
            let e = light.diffuse * (PI * incidence.falloff());
            let f = bsdf.eval(wi);
            if e.max_component() <= 0.0 || f.max_component() <= 0.0 || !wi.is_finite() {
                continue;
            }
            if !self.geometry.occluded(&hit.shadow_ray(light)) {
                direct += f * e * bsdf.cos_theta(wi);
            }
        }
        direct
    }
}

impl PathTracer {
    /// The reference form of [`PathTracer::accumulate_region`]: every path walked alone, by the
    /// code that reads like the rendering equation, on the calling thread. It gives the same
    /// accumulator, bit for bit; it is the slower of the two and exists to be read and to test
    /// the lanes against.
    #[must_use]
    pub fn accumulate_reference(
        &self,
        scene: &Scene,
        geometry: &Geometry,
        region: Region,
        samples: Range<u32>,
    ) -> Accumulator {
        let opts = self.clamped();
        let (w, h) = (scene.render.width, scene.render.height);
        let region = region.clipped(w, h);
        let walker = Reference { scene, geometry, opts };
        let rays = CameraRays::new(&scene.camera, w, h);
        let (rw, rh) = (region.x1 - region.x0, region.y1 - region.y0);
        let mut acc = Accumulator::new(rw, rh);
        let count = samples.end.saturating_sub(samples.start);
        for y in region.y0..region.y1 {
            let row = walker.row(&rays, y, region.x0..region.x1, samples.clone());
            for (dx, sum) in row.into_iter().enumerate() {
                acc.add_fixed((y - region.y0) as usize * rw as usize + dx, sum, count);
            }
        }
        acc
    }
}
