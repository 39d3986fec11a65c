//! The path tracer proper: Kajiya's rendering equation estimated by random walks from the eye,
//! with light sampled at every smooth bounce.

use std::f32::consts::PI;
use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};

use illum_accel::Ray;
use illum_core::{Color, Image};
use illum_raytrace::rng::{SampleRng, pixel_scramble, sobol_2d};
use illum_raytrace::{CameraRays, Fresnel, Geometry, SurfaceHit, TraceStats, offset_origin};
use illum_scene::{Progress, Renderer, Scene};
use rayon::prelude::*;

use crate::accumulator::{Accumulator, Region};
use crate::bsdf::Bsdf;
use crate::sampling::power_heuristic;

/// The most samples per pixel [`PathTracer::spp`] may ask for in one run.
pub const MAX_SPP: u32 = 1 << 24;
/// The most bounces [`PathTracer::max_depth`] may ask for.
pub const MAX_DEPTH: u32 = 1024;

/// An option of [`PathTracer`] out of its range.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum OptionsError {
    /// Samples per pixel not in 1 ..= [`MAX_SPP`].
    #[error("{value} samples per pixel is out of range 1 ..= {max}")]
    Spp {
        /// The value asked for.
        value: u32,
        /// The limit.
        max: u32,
    },
    /// The depth limit is over [`MAX_DEPTH`].
    #[error("path depth {value} is out of range 0 ..= {max}")]
    Depth {
        /// The value asked for.
        value: u32,
        /// The limit.
        max: u32,
    },
}

/// A unidirectional path tracer for the rendering equation
/// L_o(x, ω_o) = L_e(x, ω_o) + ∫ f(x, ω_i, ω_o) L_i(x, ω_i) cos θ_i dω_i (Kajiya 1986).
///
/// Each sample of a pixel starts at a point of the pixel (a box filter) drawn from the pixel's
/// scrambled Sobol (0, 2)-sequence ([`sobol_2d`]), so that any 2^k first samples are stratified
/// (edges against bright lamps converge far faster than with independent jitter), and walks: at every hit it adds the emission it sees, samples the light at smooth surfaces
/// (next-event estimation), and continues in a direction drawn from the surface's
/// [`Bsdf`](crate::Bsdf). Area lights (emissive triangles, chosen by power and sampled
/// uniformly by area) are sampled with multiple importance sampling against the BSDF, by the
/// power heuristic (Veach and Guibas 1995); the scene's point, spot and distant lights, which
/// no ray can hit, by light sampling alone. After `rr_depth` bounces Russian roulette ends a
/// path with probability 1 − q, q = min(0.95, largest component of the throughput), and
/// divides the survivors by q, which keeps the estimate unbiased; `max_depth` bounds the bounces
/// (0: only emitters seen directly; 1: direct light).
///
/// Every random number of a sample comes from [`SampleRng`] keyed by (seed, pixel, sample), so
/// the image depends on those alone, never on threads or tiles. Samples are accumulated in
/// fixed point ([`Accumulator`]), so tiles and sample ranges rendered apart merge exactly.
///
/// What the local model's lights mean here: a point or spot light of diffuse intensity L_d
/// gives the irradiance E = π L_d · attenuation(d) · spot factor · cos θ, so that a Lambertian
/// surface of reflectance k_d shows k_d L_d (l·n) · attenuation, the local model's diffuse term
/// (the rendering equation's Lambertian BRDF is k_d/π). Distant lights likewise, unattenuated.
/// Specular intensities L_s and all ambient terms have no counterpart: the ambient term stands
/// for the indirect light that the path tracer computes. Rays that leave the scene see the
/// background colour as radiance from every direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathTracer {
    /// Samples per pixel.
    pub spp: u32,
    /// Seed of the random numbers.
    pub seed: u64,
    /// Most bounces of a path.
    pub max_depth: u32,
    /// Bounces before Russian roulette starts.
    pub rr_depth: u32,
    /// Which materials are weighted by Fresnel (as in the Whitted tracer).
    pub fresnel: Fresnel,
}

impl Default for PathTracer {
    /// 64 samples per pixel, seed 0, at most 64 bounces, Russian roulette from the third.
    fn default() -> PathTracer {
        PathTracer { spp: 64, seed: 0, max_depth: 64, rr_depth: 3, fresnel: Fresnel::PerMaterial }
    }
}

impl PathTracer {
    /// Checks every option against its range, for a front end that wants an error rather than
    /// the clamping [`Renderer::render`] applies.
    ///
    /// # Errors
    ///
    /// The first option out of range.
    pub fn check(&self) -> Result<(), OptionsError> {
        if !(1..=MAX_SPP).contains(&self.spp) {
            return Err(OptionsError::Spp { value: self.spp, max: MAX_SPP });
        }
        if self.max_depth > MAX_DEPTH {
            return Err(OptionsError::Depth { value: self.max_depth, max: MAX_DEPTH });
        }
        Ok(())
    }

    /// The options clamped into their ranges.
    #[must_use]
    pub fn clamped(&self) -> PathTracer {
        PathTracer { spp: self.spp.clamp(1, MAX_SPP), max_depth: self.max_depth.min(MAX_DEPTH), ..*self }
    }

    /// Traces samples `samples` (sample indices, e.g. `0..spp`, or `256..512` for a second pass)
    /// of every pixel in `region`, on the current rayon pool, into an accumulator of the whole
    /// image; pixels outside the region get no samples. `geometry` must be of `scene`.
    ///
    /// Progress is reported in samples (pixels × samples), one row at a time.
    pub fn accumulate(
        &self,
        scene: &Scene,
        geometry: &Geometry,
        region: Region,
        samples: Range<u32>,
        progress: &dyn Progress,
    ) -> (Accumulator, TraceStats) {
        let (w, h) = (scene.render.width, scene.render.height);
        let region = region.clipped(w, h);
        let (part, stats) = self.accumulate_region(scene, geometry, region, samples, progress);
        let mut acc = Accumulator::new(w, h);
        acc.merge_at(region.x0, region.y0, &part).expect("the clipped region lies inside the image");
        (acc, stats)
    }

    /// Like [`PathTracer::accumulate`], into an accumulator of the region's size only (its top
    /// left pixel is the region's), as a render-farm part needs: a tile of a huge image takes
    /// the tile's memory, not the image's. The region is clipped to the image first.
    pub fn accumulate_region(
        &self,
        scene: &Scene,
        geometry: &Geometry,
        region: Region,
        samples: Range<u32>,
        progress: &dyn Progress,
    ) -> (Accumulator, TraceStats) {
        let opts = self.clamped();
        let (w, h) = (scene.render.width, scene.render.height);
        let region = region.clipped(w, h);
        let walker = Walker { scene, geometry, opts };
        let rays = CameraRays::new(&scene.camera, w, h);
        let n_samples = u64::from(samples.end.saturating_sub(samples.start));
        let row_work = u64::from(region.x1 - region.x0) * n_samples;
        let counters = [AtomicU64::new(0), AtomicU64::new(0), AtomicU64::new(0)];
        progress.start(region.n_pixels() * n_samples, "samples");
        let rows: Vec<Vec<[u64; 3]>> = (region.y0..region.y1)
            .into_par_iter()
            .map(|y| {
                let mut stats = TraceStats::default();
                let row = (region.x0..region.x1)
                    .map(|x| {
                        let pixel = u64::from(y) * u64::from(w) + u64::from(x);
                        let scramble = pixel_scramble(opts.seed, pixel);
                        let mut sum = [0u64; 3];
                        for s in samples.clone() {
                            let mut rng = SampleRng::new(opts.seed, pixel, u64::from(s));
                            let (jx, jy) = sobol_2d(s, scramble);
                            let ray = rays.ray(x as f32 + jx, y as f32 + jy);
                            stats.primary_rays += 1;
                            let c = walker.radiance(ray, &mut rng, &mut stats);
                            for (acc, v) in sum.iter_mut().zip(c.to_array()) {
                                *acc = acc.saturating_add(Accumulator::quantize(v));
                            }
                        }
                        sum
                    })
                    .collect();
                counters[0].fetch_add(stats.primary_rays, Ordering::Relaxed);
                counters[1].fetch_add(stats.secondary_rays, Ordering::Relaxed);
                counters[2].fetch_add(stats.shadow_rays, Ordering::Relaxed);
                progress.advance(row_work);
                row
            })
            .collect();
        let rw = (region.x1 - region.x0) as usize;
        let mut acc = Accumulator::new(region.x1 - region.x0, region.y1 - region.y0);
        let count = n_samples.min(u64::from(u32::MAX)) as u32;
        for (dy, row) in rows.into_iter().enumerate() {
            for (dx, sum) in row.into_iter().enumerate() {
                acc.add_fixed(dy * rw + dx, sum, count);
            }
        }
        let [primary_rays, secondary_rays, shadow_rays] = counters.map(AtomicU64::into_inner);
        (acc, TraceStats { primary_rays, secondary_rays, shadow_rays })
    }
}

impl Renderer for PathTracer {
    fn render(&self, scene: &Scene, progress: &dyn Progress) -> Image {
        let geometry = Geometry::new(scene);
        let (w, h) = (scene.render.width, scene.render.height);
        let spp = self.clamped().spp;
        let (acc, _) = self.accumulate(scene, &geometry, Region::full(w, h), 0..spp, progress);
        acc.to_image(scene.render.background)
    }
}

/// One path at a time.
struct Walker<'a> {
    scene: &'a Scene,
    geometry: &'a Geometry,
    opts: PathTracer,
}

impl Walker<'_> {
    /// The radiance arriving along `ray`, one random walk.
    fn radiance(&self, mut ray: Ray, rng: &mut SampleRng, stats: &mut TraceStats) -> Color {
        let (mut l, mut beta) = (Color::BLACK, Color::WHITE);
        // The BSDF density of the last bounce, for weighting emission found by it; `None` after
        // the eye or a Dirac bounce, which light sampling cannot reproduce.
        let mut last_pdf: Option<f32> = None;
        let mut depth = 0;
        loop {
            let Some(hit) = self.geometry.intersect(&ray) else {
                l += beta * self.scene.render.background;
                break;
            };
            if hit.emission.max_component() > 0.0 {
                let weight = match last_pdf {
                    None => 1.0,
                    Some(pdf) => {
                        let cos_e = hit.geometric_normal.dot(-ray.direction).abs();
                        let p_light = self.geometry.emitter_pdf_area(ray.origin, hit.object, hit.triangle, hit.point)
                            * hit.t
                            * hit.t
                            / cos_e;
                        power_heuristic(pdf, p_light)
                    }
                };
                l += beta * hit.emission * weight;
            }
            if depth >= self.opts.max_depth {
                break;
            }
            let bsdf = Bsdf::new(&hit, -ray.direction, self.opts.fresnel.applies_to(&hit.material));
            if bsdf.is_black() {
                break;
            }
            if bsdf.has_smooth() {
                l += beta * self.direct(&hit, &bsdf, rng, stats);
            }
            let u = rng.next_f32();
            let (u1, u2) = rng.next_2d();
            let Some(s) = bsdf.sample(u, u1, u2) else { break };
            beta = beta * s.weight;
            last_pdf = s.pdf;
            ray = hit.spawn(s.wi);
            stats.secondary_rays += 1;
            depth += 1;
            if depth >= self.opts.rr_depth {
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

    /// Light arriving at `hit` directly, times the smooth part of the BSDF: one sample of the
    /// area lights (weighted against BSDF sampling) and every point, spot and distant light.
    fn direct(&self, hit: &SurfaceHit, bsdf: &Bsdf, rng: &mut SampleRng, stats: &mut TraceStats) -> Color {
        let mut l = Color::BLACK;
        let u = rng.next_f32();
        let (u1, u2) = rng.next_2d();
        if let Some(s) = self.geometry.sample_emitter(hit.point, u, u1, u2) {
            let to_light = s.point - hit.point;
            let d2 = to_light.length_squared();
            let wi = to_light / d2.sqrt();
            let radiance = s.radiance_towards(-to_light);
            let cos_e = wi.dot(s.normal).abs();
            let f = bsdf.eval(wi);
            if radiance.max_component() > 0.0 && cos_e > 0.0 && f.max_component() > 0.0 && d2 > 0.0 {
                let side = if to_light.dot(s.normal) < 0.0 { s.normal } else { -s.normal };
                let shadow = hit.spawn_to(offset_origin(s.point, side));
                stats.shadow_rays += 1;
                if !self.geometry.occluded(&shadow) {
                    let p_light = s.pdf_area * d2 / cos_e;
                    let weight = power_heuristic(p_light, bsdf.pdf(wi));
                    l += f * radiance * (bsdf.cos_theta(wi) * weight / p_light);
                }
            }
        }
        for light in &self.scene.lights {
            let p = light.position;
            let (wi, attenuation, target) = if p.w == 0.0 {
                (p.truncate().normalize_or_zero(), 1.0, None)
            } else {
                let q = p.truncate() / p.w;
                let d = (q - hit.point).length();
                ((q - hit.point) / d, light.attenuation.factor(d), Some(q))
            };
            let spot = light.spot.map_or(1.0, |s| s.factor(-wi));
            let e = light.diffuse * (PI * attenuation * spot);
            let f = bsdf.eval(wi);
            if e.max_component() <= 0.0 || f.max_component() <= 0.0 || !wi.is_finite() {
                continue;
            }
            let shadow = match target {
                Some(q) => hit.spawn_to(q),
                None => hit.spawn(wi),
            };
            stats.shadow_rays += 1;
            if !self.geometry.occluded(&shadow) {
                l += f * e * bsdf.cos_theta(wi);
            }
        }
        l
    }
}
