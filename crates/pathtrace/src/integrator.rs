//! The path tracer proper: Kajiya's rendering equation estimated by random walks from the eye,
//! with light sampled at every smooth bounce.

use std::f32::consts::PI;
use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};

use illum_accel::Ray;
use illum_core::{Color, Image, Vec3};
use illum_raytrace::rng::{SampleRng, pixel_scramble, sobol_2d};
use illum_raytrace::{CameraRays, Fresnel, Geometry, LANES, SurfaceHit, TraceStats, offset_origin};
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
                let row = walker.row(&rays, y, region.x0..region.x1, samples.clone(), &mut stats);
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

/// Paths traced together: [`LANES`] (16) paths walk in lockstep, one bounce at a time, so that the
/// rays of a bounce (and its shadow rays) go through the BVH as one packet. A lane whose path
/// ends takes the next (pixel, sample) of its row at once, so the lanes stay full until the
/// row runs out.
///
/// Nothing a path computes depends on the lane it runs in or on the other paths: its random
/// numbers come from (seed, pixel, sample) and the packet queries answer each lane as a lone
/// ray would be answered. The image is the one paths traced one by one give, whatever the
/// threads, tiles or sample ranges.
/// What the paths of a row share.
struct Walker<'a> {
    scene: &'a Scene,
    geometry: &'a Geometry,
    opts: PathTracer,
}

/// A shadow ray of next-event estimation and the light it brings if nothing blocks it.
#[derive(Clone, Copy, Debug)]
struct Shadow {
    ray: Ray,
    light: Color,
    blocked: bool,
}

/// One path in flight.
#[derive(Clone, Debug)]
struct Path {
    /// Index of its pixel in the row's sums.
    slot: usize,
    rng: SampleRng,
    /// The ray to trace next.
    ray: Ray,
    /// Radiance gathered so far.
    l: Color,
    /// Throughput: the product of BSDF weights so far.
    beta: Color,
    /// The BSDF density of the last bounce, for weighting emission found by it; `None` after
    /// the eye or a Dirac bounce, which light sampling cannot reproduce.
    last_pdf: Option<f32>,
    depth: u32,
    /// This bounce's direct light: the throughput it is weighted by, and its shadow rays with
    /// what each adds when unoccluded (in the order they were drawn).
    direct_beta: Color,
    shadows: Vec<Shadow>,
    /// The walk ends once this bounce's shadow rays are resolved.
    ends: bool,
}

impl Walker<'_> {
    /// Traces samples `samples` of pixels `xs` of row `y`; the fixed-point sums of each pixel.
    fn row(&self, rays: &CameraRays, y: u32, xs: Range<u32>, samples: Range<u32>, stats: &mut TraceStats) -> Vec<[u64; 3]> {
        let w = u64::from(self.scene.render.width);
        let n_samples = samples.end.saturating_sub(samples.start) as usize;
        let n_paths = xs.len() * n_samples;
        let mut sums = vec![[0u64; 3]; xs.len()];
        let mut lanes: [Option<Path>; LANES] = std::array::from_fn(|_| None);
        // Shadow-ray lists, kept per lane so that their storage is reused.
        let mut spare: Vec<Vec<Shadow>> = (0..LANES).map(|_| Vec::new()).collect();
        let mut next = 0usize;
        let mut hits: [Option<SurfaceHit>; LANES] = [None; LANES];
        loop {
            // Fill the idle lanes with the next paths of the row.
            for lane in lanes.iter_mut().filter(|l| l.is_none()) {
                if next == n_paths {
                    break;
                }
                let (slot, s) = (next / n_samples, samples.start + (next % n_samples) as u32);
                next += 1;
                let x = xs.start + slot as u32;
                let pixel = u64::from(y) * w + u64::from(x);
                let (jx, jy) = sobol_2d(s, pixel_scramble(self.opts.seed, pixel));
                stats.primary_rays += 1;
                *lane = Some(Path {
                    slot,
                    rng: SampleRng::new(self.opts.seed, pixel, u64::from(s)),
                    ray: rays.ray(x as f32 + jx, y as f32 + jy),
                    l: Color::BLACK,
                    beta: Color::WHITE,
                    last_pdf: None,
                    depth: 0,
                    direct_beta: Color::BLACK,
                    shadows: spare.pop().unwrap_or_default(),
                    ends: false,
                });
            }
            let active = lane_mask(&lanes, |_| true);
            if active == 0 {
                break;
            }
            let mut packet = [Ray::new(Vec3::ZERO, Vec3::Z); LANES];
            for (i, p) in lanes.iter().enumerate() {
                if let Some(p) = p {
                    packet[i] = p.ray;
                }
            }
            self.geometry.intersect_lanes(&packet, active, &mut hits);
            for (path, hit) in lanes.iter_mut().zip(&hits) {
                if let Some(path) = path {
                    self.bounce(path, hit.as_ref(), stats);
                }
            }
            // The shadow rays, k-th of every lane together.
            let mut k = 0;
            loop {
                let pending = lane_mask(&lanes, |p| p.shadows.len() > k);
                if pending == 0 {
                    break;
                }
                for (i, p) in lanes.iter().enumerate() {
                    if let Some(p) = p.as_ref().filter(|p| p.shadows.len() > k) {
                        packet[i] = p.shadows[k].ray;
                    }
                }
                stats.shadow_rays += u64::from(pending.count_ones());
                let blocked = self.geometry.occluded_lanes(&packet, pending);
                for (i, p) in lanes.iter_mut().enumerate() {
                    if let Some(p) = p.as_mut().filter(|_| pending & blocked & (1 << i) != 0) {
                        p.shadows[k].blocked = true;
                    }
                }
                k += 1;
            }
            for lane in &mut lanes {
                let Some(p) = lane else { continue };
                if !p.shadows.is_empty() {
                    let mut direct = Color::BLACK;
                    for s in p.shadows.iter().filter(|s| !s.blocked) {
                        direct += s.light;
                    }
                    p.l += p.direct_beta * direct;
                    p.shadows.clear();
                }
                if p.ends {
                    for (acc, v) in sums[p.slot].iter_mut().zip(p.l.to_array()) {
                        *acc = acc.saturating_add(Accumulator::quantize(v));
                    }
                    let done = lane.take().expect("a path in flight");
                    spare.push(done.shadows);
                }
            }
        }
        sums
    }

    /// One bounce of `path` at `hit` (its ray's closest surface, if any): the emission seen,
    /// the shadow rays of next-event estimation, and the next ray or the end of the walk.
    fn bounce(&self, path: &mut Path, hit: Option<&SurfaceHit>, stats: &mut TraceStats) {
        let ray = path.ray;
        let Some(hit) = hit else {
            path.l += path.beta * self.scene.render.background;
            path.ends = true;
            return;
        };
        if hit.emission.max_component() > 0.0 {
            let weight = match path.last_pdf {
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
            path.l += path.beta * hit.emission * weight;
        }
        if path.depth >= self.opts.max_depth {
            path.ends = true;
            return;
        }
        let bsdf = Bsdf::new(hit, -ray.direction, self.opts.fresnel.applies_to(&hit.material));
        if bsdf.is_black() {
            path.ends = true;
            return;
        }
        if bsdf.has_smooth() {
            path.direct_beta = path.beta;
            self.direct(hit, &bsdf, &mut path.rng, &mut path.shadows);
        }
        let rng = &mut path.rng;
        let u = rng.next_f32();
        let (u1, u2) = rng.next_2d();
        let Some(s) = bsdf.sample(u, u1, u2) else {
            path.ends = true;
            return;
        };
        path.beta = path.beta * s.weight;
        path.last_pdf = s.pdf;
        path.ray = hit.spawn(s.wi);
        stats.secondary_rays += 1;
        path.depth += 1;
        if path.depth >= self.opts.rr_depth {
            let q = path.beta.max_component().min(0.95);
            if q.is_nan() || rng.next_f32() >= q {
                path.ends = true;
                return;
            }
            path.beta *= 1.0 / q;
        }
        if !path.beta.is_finite() || path.beta.max_component() <= 0.0 {
            path.ends = true;
        }
    }

    /// The shadow rays of the light arriving at `hit` directly, each with the radiance it
    /// brings times the smooth part of the BSDF: one sample of the area lights (weighted against
    /// BSDF sampling) and every point, spot and distant light.
    fn direct(&self, hit: &SurfaceHit, bsdf: &Bsdf, rng: &mut SampleRng, shadows: &mut Vec<Shadow>) {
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
                let p_light = s.pdf_area * d2 / cos_e;
                let weight = power_heuristic(p_light, bsdf.pdf(wi));
                let light = f * radiance * (bsdf.cos_theta(wi) * weight / p_light);
                shadows.push(Shadow { ray: shadow, light, blocked: false });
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
            shadows.push(Shadow { ray: shadow, light: f * e * bsdf.cos_theta(wi), blocked: false });
        }
    }
}

/// Bit `i` set for each lane `i` holding a path for which `f` holds.
fn lane_mask(lanes: &[Option<Path>; LANES], f: impl Fn(&Path) -> bool) -> u16 {
    let mut mask = 0u16;
    for (i, p) in lanes.iter().enumerate() {
        if p.as_ref().is_some_and(&f) {
            mask |= 1 << i;
        }
    }
    mask
}
