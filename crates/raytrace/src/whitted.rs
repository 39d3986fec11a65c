//! The Whitted ray tracer (Whitted 1980, "An Improved Illumination Model for Shaded Display";
//! lecture 6.10): backward rays from the eye, the local model with shadow rays at each hit, and
//! the binary tree of reflected and transmitted rays.
//!
//! The recursion is written once, here. What a hit shows by itself before its children are
//! added is a hook, [`LocalTerm`]: Whitted's own is the local illumination model
//! ([`LocalModel`]); the hybrid of radiosity and ray tracing (illum-radiosity) is this same tracer
//! with the radiosity solution plus the highlights as its local term.

use std::f32::consts::PI;
use std::sync::atomic::{AtomicU64, Ordering};

use illum_accel::Ray;
use illum_core::{Color, Image};
use illum_lighting::{Attenuation, Light, LightingModel, Viewer, illuminate};
use illum_scene::{Progress, Renderer, Scene};
use rayon::prelude::*;

use illum_trace::optics::{Fresnel, reflects_or_transmits, split};
use illum_trace::rng::SampleRng;
use illum_trace::{CameraRays, Geometry, SurfaceHit, TraceStats, offset_origin};

/// The deepest ray tree [`Whitted::max_depth`] may ask for.
pub const MAX_DEPTH: u32 = 64;
/// The most strata per pixel side [`Whitted::samples_per_side`] may ask for (4096 rays a pixel).
pub const MAX_SAMPLES_PER_SIDE: u32 = 64;
/// The most area-light samples per shading point [`Whitted::area_light_samples`] may ask for.
pub const MAX_AREA_LIGHT_SAMPLES: u32 = 4096;
/// The most transparent surfaces a shadow ray crosses before it counts as blocked.
pub const MAX_SHADOW_SURFACES: u32 = 16;

/// An option of [`Whitted`] out of its range.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OptionsError {
    /// The depth limit is over [`MAX_DEPTH`].
    #[error("ray depth {value} is out of range 0 ..= {max}")]
    Depth {
        /// The value asked for.
        value: u32,
        /// The limit.
        max: u32,
    },
    /// Samples per pixel side not in 1 ..= [`MAX_SAMPLES_PER_SIDE`].
    #[error("{value} samples per pixel side is out of range 1 ..= {max} (n gives n×n samples per pixel)")]
    SamplesPerSide {
        /// The value asked for.
        value: u32,
        /// The limit.
        max: u32,
    },
    /// Area-light samples over [`MAX_AREA_LIGHT_SAMPLES`].
    #[error("{value} area-light samples is out of range 0 ..= {max}")]
    AreaLightSamples {
        /// The value asked for.
        value: u32,
        /// The limit.
        max: u32,
    },
    /// The contribution cut-off is not in [0, 1].
    #[error("minimum contribution {value} is out of range 0 ..= 1")]
    MinContribution {
        /// The value asked for.
        value: f32,
    },
}

/// The local term of the ray tree: what a hit sends towards the viewer by itself, before the
/// tree adds k_r times its reflected ray and k_t times its transmitted one.
pub trait LocalTerm: Sync {
    /// Whether [`LocalTerm::local`] reads its lights at `hit`: when false the tracer casts no
    /// shadow rays there and passes no lights.
    fn needs_lights(&self, hit: &SurfaceHit) -> bool {
        let _ = hit;
        true
    }

    /// The colour `hit`, met by `ray`, sends towards `viewer`, lit by `lights`: the scene's
    /// lights, each dimmed by what its shadow ray crossed (a blocked one keeps its ambient
    /// term), then one point light per area-light sample (see [`Whitted::render_with`]).
    fn local(&self, hit: &SurfaceHit, ray: &Ray, viewer: &Viewer, lights: &[Light], lighting: &LightingModel) -> Color;
}

/// Whitted's local term: the local illumination model, [`illuminate`] (the function the
/// rasterizer calls), with the hit's own material.
#[derive(Clone, Copy, Debug, Default)]
pub struct LocalModel;

impl LocalTerm for LocalModel {
    fn local(
        &self,
        hit: &SurfaceHit,
        _ray: &Ray,
        viewer: &Viewer,
        lights: &[Light],
        lighting: &LightingModel,
    ) -> Color {
        illuminate(hit.lit_point, hit.lit_normal, &hit.material, lights, lighting, viewer)
    }
}

/// The Whitted ray tracer and its options.
///
/// Each pixel is sampled on an n×n grid of strata (n = `samples_per_side`), jittered within each
/// stratum by counter-based random numbers (the centre itself when n = 1), and the samples are
/// averaged (a box filter). At each hit the colour is the local model, [`illuminate`], with the
/// scene's own lighting model, evaluated with every light whose shadow ray reaches it; a light
/// whose shadow ray is blocked keeps only its ambient term, k_a L_a,i, which like the global
/// ambient is not shadowed. Then, while the tree is shallower than `max_depth` and a child's
/// weight (the product of the k's along its path) is at least `min_contribution`, the reflected
/// ray adds k_r times what it sees and the transmitted ray k_t times what it sees (see
/// [`illum_trace::optics::split`] for the weights and directions). Rays that leave the scene see the
/// background colour.
///
/// Shadow rays are stopped by opaque surfaces and, with `transparent_shadows`, dimmed by the
/// transmittance of transparent ones (Whitted's original rule, every surface opaque, without).
/// Emissive triangles (area lights) are sampled `area_light_samples` times per shading point,
/// each sample acting as a point light; see [`Whitted::render_with`] for how it is weighted.
///
/// Primary rays use the camera's viewer (its eye position, or the constant direction towards
/// the eye for an infinite viewer), exactly as the rasterizer does, so that at depth 0 without
/// shadows or area lights the image is the rasterizer's Phong shading of the same scene.
/// Secondary rays are seen from where they start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Whitted {
    /// Depth limit of the ray tree: 0 is the local model with shadows only.
    pub max_depth: u32,
    /// Rays whose weight (largest component) falls below this are not traced (Hall and
    /// Greenberg 1983's adaptive tree depth).
    pub min_contribution: f32,
    /// n: each pixel is sampled n×n times, stratified.
    pub samples_per_side: u32,
    /// Trace shadow rays (false: every light reaches every point).
    pub shadows: bool,
    /// Let shadow rays through transparent surfaces, weighted by their k_t (false: every
    /// surface casts a full shadow, Whitted's rule).
    pub transparent_shadows: bool,
    /// Which materials are weighted by Fresnel.
    pub fresnel: Fresnel,
    /// Samples of the area lights per shading point (0 ignores them as light sources; they
    /// still show their emission).
    pub area_light_samples: u32,
}

impl Default for Whitted {
    /// Depth 5, cut-off 1/256 (below half an 8-bit step), one sample per pixel, shadows
    /// (transparent ones through clear surfaces), Fresnel per material, 16 area-light samples.
    fn default() -> Whitted {
        Whitted {
            max_depth: 5,
            min_contribution: 1.0 / 256.0,
            samples_per_side: 1,
            shadows: true,
            transparent_shadows: true,
            fresnel: Fresnel::PerMaterial,
            area_light_samples: 16,
        }
    }
}

impl Whitted {
    /// Checks every option against its range, for a front end that wants an error rather than
    /// the clamping [`Renderer::render`] applies.
    ///
    /// # Errors
    ///
    /// The first option out of range.
    pub fn check(&self) -> Result<(), OptionsError> {
        if self.max_depth > MAX_DEPTH {
            return Err(OptionsError::Depth { value: self.max_depth, max: MAX_DEPTH });
        }
        if !(1..=MAX_SAMPLES_PER_SIDE).contains(&self.samples_per_side) {
            return Err(OptionsError::SamplesPerSide { value: self.samples_per_side, max: MAX_SAMPLES_PER_SIDE });
        }
        if self.area_light_samples > MAX_AREA_LIGHT_SAMPLES {
            return Err(OptionsError::AreaLightSamples { value: self.area_light_samples, max: MAX_AREA_LIGHT_SAMPLES });
        }
        if !(0.0..=1.0).contains(&self.min_contribution) {
            return Err(OptionsError::MinContribution { value: self.min_contribution });
        }
        Ok(())
    }

    /// The options clamped into their ranges (a NaN cut-off becomes 0: trace everything).
    #[must_use]
    pub fn clamped(&self) -> Whitted {
        Whitted {
            max_depth: self.max_depth.min(MAX_DEPTH),
            min_contribution: if self.min_contribution.is_nan() { 0.0 } else { self.min_contribution.clamp(0.0, 1.0) },
            samples_per_side: self.samples_per_side.clamp(1, MAX_SAMPLES_PER_SIDE),
            area_light_samples: self.area_light_samples.min(MAX_AREA_LIGHT_SAMPLES),
            ..*self
        }
    }

    /// Renders `scene` with a prebuilt [`Geometry`] (which must be of this scene), and counts
    /// the rays. Options out of range are clamped ([`Whitted::clamped`]).
    ///
    /// Rows are traced in parallel on the current rayon pool; every pixel depends only on the
    /// scene and its own coordinates, so the image is the same for any number of threads.
    /// A sample that comes out NaN or infinite (which valid scenes do not produce) is dropped
    /// from its pixel's average; a pixel with no finite sample shows the background.
    ///
    /// An area-light sample at point y of emitter e, chosen with density p(y) per unit area
    /// ([`Geometry::sample_emitter`]), is a point light at y with L_d = L_s = L_e cos θ_e /
    /// (π N p(y)) and 1/d² attenuation, N being the number of samples: then the local model's
    /// diffuse sum k_d Σ L_d (l·n)/d² is a Monte Carlo estimate of k_d/π ∫ L_e cos θ_e cos θ / d²
    /// dA, the radiance a Lambertian surface of reflectance k_d reflects (the rendering
    /// equation's direct term), and the same intensity lights the specular term.
    pub fn render_with(&self, scene: &Scene, geometry: &Geometry, progress: &dyn Progress) -> (Image, TraceStats) {
        self.render_local(scene, geometry, &LocalModel, progress)
    }

    /// The pixels of rows `rows` (top row 0) of [`Whitted::render_with`]'s image, row after
    /// row: each pixel depends only on the scene and its own coordinates, so rendering an image
    /// in bands gives the same pixels as rendering it whole. `progress` advances once a row.
    pub fn render_rows(
        &self,
        scene: &Scene,
        geometry: &Geometry,
        rows: std::ops::Range<u32>,
        progress: &dyn Progress,
    ) -> (Vec<Color>, TraceStats) {
        self.render_rows_local(scene, geometry, &LocalModel, rows, progress)
    }

    /// [`Whitted::render_with`] with `local` as the ray tree's local term instead of
    /// [`LocalModel`].
    pub fn render_local<L: LocalTerm>(
        &self,
        scene: &Scene,
        geometry: &Geometry,
        local: &L,
        progress: &dyn Progress,
    ) -> (Image, TraceStats) {
        let (w, h) = (scene.render.width, scene.render.height);
        progress.start(u64::from(h), "rows");
        let (pixels, stats) = self.render_rows_local(scene, geometry, local, 0..h, progress);
        (Image { width: w, height: h, pixels }, stats)
    }

    /// [`Whitted::render_rows`] with `local` as the ray tree's local term.
    pub fn render_rows_local<L: LocalTerm>(
        &self,
        scene: &Scene,
        geometry: &Geometry,
        local: &L,
        rows: std::ops::Range<u32>,
        progress: &dyn Progress,
    ) -> (Vec<Color>, TraceStats) {
        let opts = self.clamped();
        let (w, h) = (scene.render.width, scene.render.height);
        let rows = rows.start.min(h)..rows.end.min(h);
        let area_lights = opts.area_light_samples > 0 && geometry.has_emitters();
        let tracer = Tracer {
            scene,
            geometry,
            local,
            opts,
            rays: CameraRays::new(&scene.camera, w, h),
            eye: Viewer { position: scene.camera.eye, direction: scene.camera.towards_eye() },
            // With area-light samples the emitters light the scene themselves, so lights that
            // only stand in for them are left out, as the path tracer leaves them out.
            lights: scene.lights_beside_emitters(area_lights),
            area_lights,
            transparent_shadows: opts.transparent_shadows
                && scene.materials.iter().any(|m| m.material.transmittance.max_component() > 0.0),
        };
        let counters = [AtomicU64::new(0), AtomicU64::new(0), AtomicU64::new(0)];
        let rows: Vec<Vec<Color>> = rows
            .into_par_iter()
            .map(|y| {
                let mut work = Work { lights: Vec::with_capacity(tracer.lights.len()), stats: TraceStats::default() };
                let row = (0..w).map(|x| tracer.pixel(x, y, &mut work)).collect();
                counters[0].fetch_add(work.stats.primary_rays, Ordering::Relaxed);
                counters[1].fetch_add(work.stats.secondary_rays, Ordering::Relaxed);
                counters[2].fetch_add(work.stats.shadow_rays, Ordering::Relaxed);
                progress.advance(1);
                row
            })
            .collect();
        let [primary_rays, secondary_rays, shadow_rays] = counters.map(AtomicU64::into_inner);
        (rows.into_iter().flatten().collect(), TraceStats { primary_rays, secondary_rays, shadow_rays })
    }
}

impl Renderer for Whitted {
    fn render(&self, scene: &Scene, progress: &dyn Progress) -> Image {
        let geometry = Geometry::new(scene);
        self.render_with(scene, &geometry, progress).0
    }
}

/// Per-row scratch space and counts.
struct Work {
    lights: Vec<Light>,
    stats: TraceStats,
}

/// Everything a ray needs, shared by all rows.
struct Tracer<'a, L> {
    scene: &'a Scene,
    geometry: &'a Geometry,
    local: &'a L,
    /// The scene's lights this render uses ([`Scene::lights_beside_emitters`]).
    lights: &'a [Light],
    opts: Whitted,
    rays: CameraRays,
    eye: Viewer,
    area_lights: bool,
    transparent_shadows: bool,
}

impl<L: LocalTerm> Tracer<'_, L> {
    fn pixel(&self, x: u32, y: u32, work: &mut Work) -> Color {
        let n = self.opts.samples_per_side;
        let pixel = u64::from(y) * u64::from(self.scene.render.width) + u64::from(x);
        let inv = 1.0 / n as f32;
        let (mut sum, mut count) = (Color::BLACK, 0u32);
        for sy in 0..n {
            for sx in 0..n {
                let mut rng = SampleRng::new(0, pixel, u64::from(sy * n + sx));
                let (jx, jy) = if n == 1 { (0.5, 0.5) } else { rng.next_2d() };
                let ray = self.rays.ray(x as f32 + (sx as f32 + jx) * inv, y as f32 + (sy as f32 + jy) * inv);
                work.stats.primary_rays += 1;
                let c = self.trace(&ray, 0, Color::WHITE, None, &mut rng, work);
                if c.is_finite() {
                    sum += c;
                    count += 1;
                }
            }
        }
        if count == 0 { self.scene.render.background } else { sum * (1.0 / count as f32) }
    }

    /// The colour seen along `ray` at tree depth `depth`, whose contribution to the pixel is
    /// `weight`. `viewer` is `None` for eye rays (the camera's viewer is used).
    fn trace(
        &self,
        ray: &Ray,
        depth: u32,
        weight: Color,
        viewer: Option<Viewer>,
        rng: &mut SampleRng,
        work: &mut Work,
    ) -> Color {
        let Some(hit) = self.geometry.intersect(ray) else {
            return self.scene.render.background;
        };
        let viewer = viewer.unwrap_or(self.eye);
        let mut color = self.local(&hit, ray, &viewer, rng, work);
        let m = &hit.material;
        if depth >= self.opts.max_depth || !reflects_or_transmits(m) {
            return color;
        }
        let v = -ray.direction;
        let s = split(m, v, hit.shading_normal, hit.geometric_normal, hit.front, self.opts.fresnel.applies_to(m));
        let children = [(s.reflect, Some(s.reflected)), (s.transmit, s.transmitted)];
        for (k, direction) in children {
            let Some(direction) = direction else { continue };
            let w = weight * k;
            let strength = w.max_component();
            if !(strength > 0.0 && strength >= self.opts.min_contribution) {
                continue;
            }
            let child = hit.spawn(direction);
            work.stats.secondary_rays += 1;
            let from = Viewer { position: child.origin, direction: -child.direction };
            color += k * self.trace(&child, depth + 1, w, Some(from), rng, work);
        }
        color
    }

    /// The local term at `hit` with the lights the shadow rays reach.
    fn local(&self, hit: &SurfaceHit, ray: &Ray, viewer: &Viewer, rng: &mut SampleRng, work: &mut Work) -> Color {
        let scene = self.scene;
        if !self.local.needs_lights(hit) {
            return self.local.local(hit, ray, viewer, &[], &scene.lighting);
        }
        if !self.opts.shadows && !self.area_lights {
            return self.local.local(hit, ray, viewer, self.lights, &scene.lighting);
        }
        work.lights.clear();
        for light in self.lights {
            let reach = if self.opts.shadows && self.matters(hit, light) {
                self.transmission(hit.shadow_ray(light), work)
            } else {
                Color::WHITE
            };
            work.lights.push(if reach == Color::WHITE {
                *light
            } else {
                Light { diffuse: light.diffuse * reach, specular: light.specular * reach, ..*light }
            });
        }
        if self.area_lights {
            self.sample_area_lights(hit, rng, work);
        }
        self.local.local(hit, ray, viewer, &work.lights, &scene.lighting)
    }

    /// Whether `light` can add diffuse or specular light at `hit` at all: outside a spot cone,
    /// or behind the surface where the model allows no highlight, its terms are zero and no
    /// shadow ray is needed.
    fn matters(&self, hit: &SurfaceHit, light: &Light) -> bool {
        let incidence = light.incidence(hit.lit_point);
        incidence.spot > 0.0 && (incidence.l.dot(hit.lit_normal) > 0.0 || !self.scene.lighting.specular_needs_lit)
    }

    /// The fraction of light that gets through along the shadow ray `ray`: white when nothing is
    /// in the way, black behind an opaque surface, and, with transparent shadows, the product of
    /// the transmittances k_t of the transparent surfaces it crosses (straight through, without
    /// refraction: the light that a glass ball lets through lands elsewhere, but this keeps its
    /// shadow as light as the glass is clear, as POV-Ray's filtered shadows do). At most
    /// [`MAX_SHADOW_SURFACES`] surfaces are crossed, and a fraction below the contribution
    /// cut-off counts as black.
    fn transmission(&self, mut ray: Ray, work: &mut Work) -> Color {
        work.stats.shadow_rays += 1;
        if !self.transparent_shadows {
            return if self.geometry.occluded(&ray) { Color::BLACK } else { Color::WHITE };
        }
        let target = ray.t_max.is_finite().then(|| ray.at(ray.t_max));
        let mut through = Color::WHITE;
        for _ in 0..MAX_SHADOW_SURFACES {
            let Some(h) = self.geometry.intersect(&ray) else { return through };
            through = through * h.material.transmittance;
            let strength = through.max_component();
            if strength <= 0.0 || strength < self.opts.min_contribution {
                return Color::BLACK;
            }
            // Continue from just past the surface, on its far side.
            let origin = offset_origin(h.point, -h.geometric_normal);
            ray = match target {
                Some(q) => Ray { origin, direction: q - origin, t_min: 0.0, t_max: 1.0 },
                None => Ray::new(origin, ray.direction),
            };
            work.stats.shadow_rays += 1;
        }
        Color::BLACK
    }

    /// Appends one point light per area-light sample that reaches `hit` (see
    /// [`Whitted::render_with`]); the choice of emitter is stratified over the samples.
    fn sample_area_lights(&self, hit: &SurfaceHit, rng: &mut SampleRng, work: &mut Work) {
        let n = self.opts.area_light_samples;
        for i in 0..n {
            let u_pick = (i as f32 + rng.next_f32()) / n as f32;
            let (u, v) = rng.next_2d();
            let Some(s) = self.geometry.sample_emitter(hit.point, u_pick.min(1.0 - f32::EPSILON), u, v) else {
                continue;
            };
            let to_hit = hit.point - s.point;
            let d = to_hit.length();
            if d.is_nan() || d <= 0.0 {
                continue;
            }
            let cos_e = (to_hit / d).dot(s.normal).abs();
            let mut radiance = s.radiance_towards(to_hit);
            if cos_e.is_nan() || cos_e <= 0.0 || radiance.max_component() <= 0.0 {
                continue;
            }
            if self.opts.shadows {
                let side = if to_hit.dot(s.normal) > 0.0 { s.normal } else { -s.normal };
                let target = offset_origin(s.point, side);
                let reach = self.transmission(hit.spawn_to(target), work);
                if reach.max_component() <= 0.0 {
                    continue;
                }
                radiance = radiance * reach;
            }
            let intensity = radiance * (cos_e / (PI * n as f32 * s.pdf_area));
            work.lights.push(Light {
                position: s.point.extend(1.0),
                ambient: Color::BLACK,
                diffuse: intensity,
                specular: intensity,
                attenuation: Attenuation::INVERSE_SQUARE,
                spot: None,
            });
        }
    }
}
