//! The path tracer's fast form: the random walks of [`crate::reference`], sixteen at a time in
//! SIMD lanes, with the rays of a bounce traced as packets.

#![allow(clippy::needless_range_loop, reason = "lane loops index several arrays by lane, the form that vectorises")]

use std::f32::consts::PI;
use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};

use illum_accel::{Isa, Ray, lookup16, lookup32};
use illum_core::{Image, Vec3};
use illum_scene::{Progress, Renderer, Scene};
use illum_trace::rng::{GAMMA, SampleRng, mix64, pixel_scramble, sobol_2d};
use illum_trace::{
    CameraRays, EmitterLanes, Fresnel, Geometry, LANES, RayLanes, SurfaceLanes, SurfacePoint, TraceStats,
};
use rayon::prelude::*;

use crate::accumulator::{Accumulator, Region};
use crate::bsdf::Bsdfs;
use crate::lanes::{Lf, V3, lanes_of, mask_of, offset_by_errors, offset_origins, on, positive, select};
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
/// BSDF (`bsdf::Bsdf`). Area lights (emissive triangles, chosen by power and sampled
/// uniformly by area) are sampled with multiple importance sampling against the BSDF, by the
/// power heuristic (Veach and Guibas 1995); the scene's point, spot and distant lights, which
/// no ray can hit, by light sampling alone, unless the scene says they stand in for its
/// emitters (`lights_stand_in_for_emitters`, [`Scene::lights_beside_emitters`]) and it has
/// some: then they are skipped, as the emitters light the scene here. After `rr_depth`
/// bounces Russian roulette ends a path with probability 1 − q, q = min(0.95, largest
/// component of the throughput), and divides the survivors by q, which keeps the estimate
/// unbiased; `max_depth` bounds the bounces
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

/// Paths traced together: [`LANES`] (16) paths walk in lockstep, one bounce at a time, in
/// structure-of-arrays lanes, so that the rays of a bounce (and its shadow rays) go through
/// the BVH as one packet and the shading maths runs in SIMD lanes. New paths start
/// [`LANES`] at a time, consecutive (pixel, sample) pairs of the row, and take their first
/// [`FRESH_BOUNCES`] bounces together: their rays leave nearly the same points, which the
/// packet queries trace faster. The paths still walking then wait for a lane of the main
/// packet, where a lane whose path ends takes the next waiting path at once, so the lanes stay
/// full until the row runs out.
///
/// Nothing a path computes depends on the lane it runs in or on the other paths: its random
/// numbers come from (seed, pixel, sample), each lane's arithmetic is its own, and the packet
/// queries answer each lane as a lone ray would be answered. The image is the one the reference
/// walker ([`crate::reference`], one path at a time) gives, bit for bit (tested on every example
/// scene), whatever the threads, tiles or sample ranges; and the same on every
/// machine, as the SIMD widths compute the same IEEE operations ([`crate::lanes`]).
struct Walker<'a> {
    scene: &'a Scene,
    geometry: &'a Geometry,
    opts: PathTracer,
}

impl Walker<'_> {
    /// The point, spot and distant lights sampled beside the emitters
    /// ([`Scene::lights_beside_emitters`]), as the reference's.
    fn lights(&self) -> &[illum_lighting::Light] {
        self.scene.lights_beside_emitters(self.geometry.has_emitters())
    }
}

/// The state of the paths in flight, one per lane.
#[derive(Clone, Copy, Debug, Default)]
// 64-byte aligned, as every lane array in it: one AVX-512 register, never split across cache lines.
#[repr(align(64))]
struct Paths {
    /// Lanes holding a path.
    live: u16,
    /// Index of each path's pixel in the row's sums.
    slot: [u32; LANES],
    /// Each path's random stream ([`SampleRng::counter`]).
    rng: [u64; LANES],
    /// The ray to trace next.
    origin: V3,
    direction: V3,
    t_max: Lf,
    /// Radiance gathered so far.
    l: V3,
    /// Throughput: the product of BSDF weights so far.
    beta: V3,
    /// The BSDF density of the last bounce, for weighting emission found by it; not used in
    /// the lanes of `dirac`, whose last bounce was the eye or a Dirac lobe, which light
    /// sampling cannot reproduce.
    last_pdf: Lf,
    dirac: u16,
    depth: [u32; LANES],
}

/// Bounces that new paths take together before they join other paths' lanes: two (the camera
/// rays and the first hits' shadow rays and bounce rays, from nearly one point), 1.09 times as
/// fast as one on the Cornell box (8 paired rounds, 7 above 1); three, 0.94 of two.
const FRESH_BOUNCES: usize = 2;

impl Paths {
    /// Moves the paths of lanes `src` of `from` into lanes `dst` of `self` (the same number of
    /// each; the k-th lane of `src` into the k-th of `dst`), which become live. Each field is
    /// moved for all lanes at once by one table lookup (a permute with AVX-512 and AVX2,
    /// [`lookup16`]) and a select: written lane by lane, the scalar stores stalled the vector
    /// loads of the bounce that reads them next. Moves, no arithmetic: the same bits.
    #[inline(always)]
    fn take(&mut self, isa: Isa, from: &Paths, src: u16, dst: u16) {
        // The source lane of each destination lane (0 elsewhere).
        let mut idx = [0u32; LANES];
        let (mut s, mut d) = (src, dst);
        while d != 0 && s != 0 {
            idx[d.trailing_zeros() as usize] = s.trailing_zeros();
            (s, d) = (s & (s - 1), d & (d - 1));
        }
        move_v3(isa, &mut self.origin, &from.origin, &idx, dst);
        move_v3(isa, &mut self.direction, &from.direction, &idx, dst);
        move_f32(isa, &mut self.t_max, &from.t_max, &idx, dst);
        move_v3(isa, &mut self.l, &from.l, &idx, dst);
        move_v3(isa, &mut self.beta, &from.beta, &idx, dst);
        move_f32(isa, &mut self.last_pdf, &from.last_pdf, &idx, dst);
        move_u32(isa, &mut self.slot, &from.slot, &idx, dst);
        move_u32(isa, &mut self.depth, &from.depth, &idx, dst);
        // The streams, 64 bits a lane: their 32-bit halves looked up in the 32 halves of
        // `from`, eight destination lanes at a time.
        let halves = |rng: &[u64; LANES]| -> [f32; 2 * LANES] {
            std::array::from_fn(|k| f32::from_bits((rng[k / 2] >> (32 * (k % 2))) as u32))
        };
        let table = halves(&from.rng);
        for part in 0..2 {
            let sub: [u32; LANES] = std::array::from_fn(|k| 2 * idx[8 * part + k / 2] + (k % 2) as u32);
            let got = lookup32(isa, &table, &sub);
            for k in 0..LANES / 2 {
                let i = 8 * part + k;
                let v = u64::from(got[2 * k].to_bits()) | (u64::from(got[2 * k + 1].to_bits()) << 32);
                self.rng[i] = if on(dst, i) { v } else { self.rng[i] };
            }
        }
        let dirac = mask_of(|i| (from.dirac >> (idx[i] % LANES as u32)) & 1 != 0);
        self.dirac = (self.dirac & !dst) | (dirac & dst);
        self.live |= dst;
    }

    /// Uniforms in [0, 1) for the lanes of `mask`, each from its own stream (the top 24 bits
    /// of the next 64, as [`SampleRng::next_f32`]); other lanes' streams do not move.
    #[inline(always)]
    fn next_f32(&mut self, mask: u16) -> Lf {
        let mut u = [0.0; LANES];
        for i in 0..LANES {
            let c = self.rng[i].wrapping_add(if on(mask, i) { GAMMA } else { 0 });
            self.rng[i] = c;
            u[i] = (mix64(c) >> 40) as f32 * (1.0 / (1u64 << 24) as f32);
        }
        u
    }

    /// Two uniforms per lane of `mask` from one draw, as [`SampleRng::next_2d`].
    #[inline(always)]
    fn next_2d(&mut self, mask: u16) -> (Lf, Lf) {
        let (mut a, mut b) = ([0.0; LANES], [0.0; LANES]);
        for i in 0..LANES {
            let c = self.rng[i].wrapping_add(if on(mask, i) { GAMMA } else { 0 });
            self.rng[i] = c;
            let bits = mix64(c);
            a[i] = (bits >> 40) as f32 * (1.0 / (1u64 << 24) as f32);
            b[i] = ((bits >> 8) & 0xff_ffff) as f32 * (1.0 / (1u64 << 24) as f32);
        }
        (a, b)
    }
}

/// `to[i] = from[idx[i]]` in the lanes of `mask`, by [`lookup16`].
#[inline(always)]
fn move_f32(isa: Isa, to: &mut Lf, from: &Lf, idx: &[u32; LANES], mask: u16) {
    let got = lookup16(isa, from, idx);
    for i in 0..LANES {
        to[i] = if on(mask, i) { got[i] } else { to[i] };
    }
}

/// [`move_f32`] for each component of a [`V3`].
#[inline(always)]
fn move_v3(isa: Isa, to: &mut V3, from: &V3, idx: &[u32; LANES], mask: u16) {
    move_f32(isa, &mut to.x, &from.x, idx, mask);
    move_f32(isa, &mut to.y, &from.y, idx, mask);
    move_f32(isa, &mut to.z, &from.z, idx, mask);
}

/// [`move_f32`] for 32-bit integers (their bits moved as floats: permutes keep every bit).
#[inline(always)]
fn move_u32(isa: Isa, to: &mut [u32; LANES], from: &[u32; LANES], idx: &[u32; LANES], mask: u16) {
    let got = lookup16(isa, &from.map(f32::from_bits), idx);
    for i in 0..LANES {
        to[i] = if on(mask, i) { got[i].to_bits() } else { to[i] };
    }
}

/// The `n` lowest set bits of `mask`.
#[inline(always)]
fn lowest(mut mask: u16, n: u32) -> u16 {
    let mut out = 0;
    for _ in 0..n {
        let bit = mask & mask.wrapping_neg();
        out |= bit;
        mask &= !bit;
    }
    out
}

/// The shadow rays of one light source (or of the area-light sample), one per lane of `mask`,
/// with the light each brings if nothing blocks it.
#[derive(Clone, Copy, Debug)]
struct Shadows {
    mask: u16,
    rays: RayLanes,
    light: V3,
}

impl Default for Shadows {
    fn default() -> Shadows {
        Shadows { mask: 0, rays: RayLanes::default(), light: V3::ZERO }
    }
}

impl Walker<'_> {
    /// Traces samples `samples` of pixels `xs` of row `y`; the fixed-point sums of each pixel.
    fn row(
        &self,
        rays: &CameraRays,
        y: u32,
        xs: Range<u32>,
        samples: Range<u32>,
        stats: &mut TraceStats,
    ) -> Vec<[u64; 3]> {
        row_with(Isa::detect(), self, rays, y, xs, samples, stats)
    }

    /// [`Walker::row`] with the instructions of `isa`, inlined into each copy of [`row_with`].
    #[inline(always)]
    fn row_lanes(
        &self,
        isa: Isa,
        rays: &CameraRays,
        y: u32,
        xs: Range<u32>,
        samples: Range<u32>,
        stats: &mut TraceStats,
    ) -> Vec<[u64; 3]> {
        let w = u64::from(self.scene.render.width);
        let n_samples = samples.end.saturating_sub(samples.start) as usize;
        let n_paths = xs.len() * n_samples;
        let mut sums = vec![[0u64; 3]; xs.len()];
        let mut paths = Paths::default();
        // New paths take their first `FRESH_BOUNCES` bounces together, a packet of consecutive
        // (pixel, sample) pairs at a time (one pixel's samples at 16 spp): their camera rays,
        // the shadow rays of their first hits and the rays leaving them start from nearly the
        // same points, so the packet queries that serve them are cheap. The paths still walking
        // then wait in their lanes of `fresh` (`waiting`) for a lane of `paths`, where the walks
        // go on among other paths.
        let mut fresh = Paths::default();
        let mut waiting = 0u16;
        // One batch for the area-light sample, one per point, spot or distant light.
        let mut shadows = vec![Shadows::default(); 1 + self.lights().len()];
        let mut hits = SurfaceLanes::default();
        let mut bsdf = Bsdfs::default();
        let mut next = 0usize;
        let mut eye = RayLanes::default();
        // The slot and sample of the next path, advanced without divisions; the keys of the
        // last pixel started, which all its samples share.
        let (mut slot_next, mut sample_next) = (0usize, 0usize);
        let mut keys: Option<(usize, u64, u64)> = None;
        let add = |sums: &mut Vec<[u64; 3]>, p: &Paths, ends: u16| {
            for i in lanes_of(ends) {
                let sum = &mut sums[p.slot[i] as usize];
                for (acc, v) in sum.iter_mut().zip(p.l.get(i).to_array()) {
                    *acc = acc.saturating_add(Accumulator::quantize(v));
                }
            }
        };
        loop {
            // Fill the idle lanes with the waiting paths (the lowest idle lanes take them in lane
            // order), starting new paths when none wait.
            let mut idle = !paths.live;
            while idle != 0 {
                if waiting == 0 {
                    if next == n_paths {
                        break;
                    }
                    // The next paths' camera rays, all lanes at once.
                    let made = (n_paths - next).min(LANES);
                    let (mut px, mut py) = ([0.0f32; LANES], [0.0f32; LANES]);
                    for k in 0..made {
                        let (slot, s) = (slot_next, samples.start + sample_next as u32);
                        sample_next += 1;
                        if sample_next == n_samples {
                            (slot_next, sample_next) = (slot_next + 1, 0);
                        }
                        let x = xs.start + slot as u32;
                        let (scramble, key) = match keys {
                            Some((cached, scramble, key)) if cached == slot => (scramble, key),
                            _ => {
                                let pixel = u64::from(y) * w + u64::from(x);
                                let seed = self.opts.seed;
                                let (scramble, key) = (pixel_scramble(seed, pixel), SampleRng::pixel_key(seed, pixel));
                                keys = Some((slot, scramble, key));
                                (scramble, key)
                            }
                        };
                        let (jx, jy) = sobol_2d(s, scramble);
                        (px[k], py[k]) = (x as f32 + jx, y as f32 + jy);
                        fresh.slot[k] = slot as u32;
                        fresh.rng[k] = SampleRng::of_pixel(key, u64::from(s)).counter();
                    }
                    rays.ray_lanes(&px, &py, &mut eye);
                    next += made;
                    stats.primary_rays += made as u64;
                    fresh.live = if made == LANES { u16::MAX } else { (1u16 << made) - 1 };
                    fresh.dirac = fresh.live;
                    [fresh.origin.x, fresh.origin.y, fresh.origin.z] = eye.origin;
                    [fresh.direction.x, fresh.direction.y, fresh.direction.z] = eye.direction;
                    fresh.t_max = eye.t_max;
                    fresh.l = V3::ZERO;
                    fresh.beta = V3 { x: [1.0; LANES], y: [1.0; LANES], z: [1.0; LANES] };
                    fresh.depth = [0; LANES];
                    for _ in 0..FRESH_BOUNCES {
                        if fresh.live == 0 {
                            break;
                        }
                        let ends = bounce_with(isa, self, &mut fresh, &mut hits, &mut bsdf, &mut shadows, stats);
                        add(&mut sums, &fresh, ends);
                        fresh.live &= !ends;
                    }
                    waiting = fresh.live;
                    continue;
                }
                let n = idle.count_ones().min(waiting.count_ones());
                let (src, dst) = (lowest(waiting, n), lowest(idle, n));
                paths.take(isa, &fresh, src, dst);
                (waiting, idle) = (waiting & !src, idle & !dst);
            }
            if paths.live == 0 {
                break;
            }
            let ends = bounce_with(isa, self, &mut paths, &mut hits, &mut bsdf, &mut shadows, stats);
            add(&mut sums, &paths, ends);
            paths.live &= !ends;
        }
        sums
    }

    /// One bounce of every live path: the closest hits of their rays, the emission seen there,
    /// next-event estimation with its shadow rays, and the next rays. Returns the lanes whose
    /// walks ended (their radiance is complete). `isa` is the instruction set the caller is
    /// compiled for ([`bounce_with`]), for the lookups that use its instructions
    /// ([`illum_accel::lookup16`]).
    #[inline(always)]
    fn bounce(
        &self,
        isa: Isa,
        paths: &mut Paths,
        hits: &mut SurfaceLanes,
        bsdf: &mut Bsdfs,
        shadows: &mut [Shadows],
        stats: &mut TraceStats,
    ) -> u16 {
        let live = paths.live;
        let packet = RayLanes {
            origin: [paths.origin.x, paths.origin.y, paths.origin.z],
            direction: [paths.direction.x, paths.direction.y, paths.direction.z],
            t_min: [0.0; LANES],
            t_max: paths.t_max,
        };
        self.geometry.intersect_lanes(isa, &packet, live, hits);
        let hit_mask = hits.hit & live;
        let point = V3 { x: hits.point[0], y: hits.point[1], z: hits.point[2] };
        let ng = V3 { x: hits.geometric_normal[0], y: hits.geometric_normal[1], z: hits.geometric_normal[2] };
        let error = hits.error;
        let mut ends = live & !hit_mask;
        let background = self.scene.render.background;
        for i in lanes_of(ends) {
            paths.l.set_color(i, paths.l.color(i) + paths.beta.color(i) * background);
        }
        // Emission seen, weighted against light sampling unless the last bounce was Dirac.
        let emission = V3 { x: hits.emission[0], y: hits.emission[1], z: hits.emission[2] };
        let emits = mask_of(|i| positive(&emission, i)) & hit_mask;
        for i in lanes_of(emits) {
            let weight = if on(paths.dirac, i) {
                1.0
            } else {
                let ray = packet.ray(i);
                let t = hits.t[i];
                let cos_e = ng.get(i).dot(-ray.direction).abs();
                let p_light =
                    self.geometry.emitter_pdf_area(ray.origin, hits.object[i], hits.triangle[i], point.get(i)) * t * t
                        / cos_e;
                power_heuristic(paths.last_pdf[i], p_light)
            };
            paths.l.set_color(i, paths.l.color(i) + paths.beta.color(i) * emission.color(i) * weight);
        }
        ends |= mask_of(|i| paths.depth[i] >= self.opts.max_depth) & hit_mask;
        let going = hit_mask & !ends;
        let mut wo = V3::ZERO;
        for i in 0..LANES {
            wo.x[i] = -paths.direction.x[i];
            wo.y[i] = -paths.direction.y[i];
            wo.z[i] = -paths.direction.z[i];
        }
        bsdf.fill(hits, |i| *self.geometry.lane_material(i), &wo, going, |m| self.opts.fresnel.applies_to(m));
        let bsdf = &*bsdf;
        let black = bsdf.black();
        ends |= black & going;
        let going = going & !black;
        let smooth = bsdf.smooth() & going;
        let direct_beta = paths.beta;
        if smooth != 0 {
            self.direct(isa, paths, (&point, &ng, &error), bsdf, smooth, shadows);
        }
        let u = paths.next_f32(going);
        let (u1, u2) = paths.next_2d(going);
        let s = bsdf.sample(going, &u, &u1, &u2);
        ends |= going & !s.valid;
        let going = going & s.valid;
        let origin = spawn_origins(&point, &ng, &error, &s.wi);
        // By selects in every lane (with a branch per lane, the stores were scalar, and the
        // next bounce's vector loads of these fields waited for them).
        for i in 0..LANES {
            let g = on(going, i);
            paths.beta.x[i] = select(g, paths.beta.x[i] * s.weight.x[i], paths.beta.x[i]);
            paths.beta.y[i] = select(g, paths.beta.y[i] * s.weight.y[i], paths.beta.y[i]);
            paths.beta.z[i] = select(g, paths.beta.z[i] * s.weight.z[i], paths.beta.z[i]);
            paths.last_pdf[i] = select(g, s.pdf[i], paths.last_pdf[i]);
            paths.origin.x[i] = select(g, origin.x[i], paths.origin.x[i]);
            paths.origin.y[i] = select(g, origin.y[i], paths.origin.y[i]);
            paths.origin.z[i] = select(g, origin.z[i], paths.origin.z[i]);
            paths.direction.x[i] = select(g, s.wi.x[i], paths.direction.x[i]);
            paths.direction.y[i] = select(g, s.wi.y[i], paths.direction.y[i]);
            paths.direction.z[i] = select(g, s.wi.z[i], paths.direction.z[i]);
            paths.t_max[i] = select(g, f32::INFINITY, paths.t_max[i]);
            paths.depth[i] += u32::from(g);
        }
        paths.dirac = (paths.dirac & !going) | (s.dirac & going);
        stats.secondary_rays += u64::from(going.count_ones());
        // Russian roulette: a path survives with probability q and is reweighted by 1/q.
        let roulette = mask_of(|i| paths.depth[i] >= self.opts.rr_depth) & going;
        if roulette != 0 {
            let u = paths.next_f32(roulette);
            let mut killed = 0u16;
            for i in 0..LANES {
                let q = paths.beta.x[i].max(paths.beta.y[i]).max(paths.beta.z[i]).min(0.95);
                let dies = q.is_nan() || u[i] >= q;
                killed |= u16::from(dies && on(roulette, i)) << i;
                let k = if on(roulette, i) && !dies { 1.0 / q } else { 1.0 };
                paths.beta.x[i] *= k;
                paths.beta.y[i] *= k;
                paths.beta.z[i] *= k;
            }
            ends |= killed;
        }
        ends |= mask_of(|i| {
            let b = paths.beta.color(i);
            // Not finite, or nothing above zero (max_component() <= 0 for finite colours).
            !b.is_finite() || !positive(&paths.beta, i)
        }) & going
            & !ends;
        if smooth != 0 {
            // The shadow rays, one light at a time, and the direct light they let through, in
            // the order the lights were sampled.
            let mut direct = V3::ZERO;
            for batch in shadows.iter().filter(|b| b.mask != 0) {
                stats.shadow_rays += u64::from(batch.mask.count_ones());
                let blocked = self.geometry.occluded_lanes(&batch.rays, batch.mask);
                let open = batch.mask & !blocked;
                for i in 0..LANES {
                    if on(open, i) {
                        direct.x[i] += batch.light.x[i];
                        direct.y[i] += batch.light.y[i];
                        direct.z[i] += batch.light.z[i];
                    }
                }
            }
            for i in 0..LANES {
                if on(smooth, i) {
                    paths.l.x[i] += direct_beta.x[i] * direct.x[i];
                    paths.l.y[i] += direct_beta.y[i] * direct.y[i];
                    paths.l.z[i] += direct_beta.z[i] * direct.z[i];
                }
            }
        }
        ends
    }

    /// The shadow rays of the light arriving directly at the hits of the lanes in `smooth`,
    /// each with the radiance it brings times the smooth part of the BSDF, into `shadows`: one
    /// sample of the area lights (weighted against BSDF sampling) in `shadows[0]`, and each
    /// point, spot and distant light in the next.
    #[inline(always)]
    #[allow(clippy::too_many_arguments, reason = "the bounce's state, passed apart as it is kept")]
    fn direct(
        &self,
        isa: Isa,
        paths: &mut Paths,
        (point, ng, error): (&V3, &V3, &[f32; LANES]),
        bsdf: &Bsdfs,
        smooth: u16,
        shadows: &mut [Shadows],
    ) {
        let u = paths.next_f32(smooth);
        let (u1, u2) = paths.next_2d(smooth);
        // The area-light sample: a point on an emitter per lane.
        let (area, rest) = shadows.split_first_mut().expect("the area-light batch");
        area.mask = 0;
        let mut e = EmitterLanes::default();
        self.geometry.sample_emitter_lanes(isa, &[point.x, point.y, point.z], &u, &u1, &u2, smooth, &mut e);
        let sampled = e.sampled;
        let on_light = V3 { x: e.point[0], y: e.point[1], z: e.point[2] };
        let normal = V3 { x: e.normal[0], y: e.normal[1], z: e.normal[2] };
        let front = V3 { x: e.front[0], y: e.front[1], z: e.front[2] };
        let back = V3 { x: e.back[0], y: e.back[1], z: e.back[2] };
        let pdf_area = e.pdf_area;
        if sampled != 0 {
            // Towards the light; the radiance its sampled side sends (`radiance_towards`); the
            // shadow ray's end moved off the light towards the receiver.
            let mut to_light = V3::ZERO;
            let mut radiance = V3::ZERO;
            let mut side = V3::ZERO;
            for i in 0..LANES {
                let d = on_light.get(i) - point.get(i);
                to_light.set(i, d);
                let n = normal.get(i);
                let lit = (-d).dot(n) > 0.0;
                radiance.x[i] = select(lit, front.x[i], back.x[i]);
                radiance.y[i] = select(lit, front.y[i], back.y[i]);
                radiance.z[i] = select(lit, front.z[i], back.z[i]);
                let towards = d.dot(n) < 0.0;
                side.set(
                    i,
                    Vec3::new(select(towards, n.x, -n.x), select(towards, n.y, -n.y), select(towards, n.z, -n.z)),
                );
            }
            let target = offset_origins(&on_light, &side);
            let d2 = to_light.dot(&to_light);
            let mut wi = V3::ZERO;
            for i in 0..LANES {
                let r = d2[i].sqrt();
                wi.x[i] = to_light.x[i] / r;
                wi.y[i] = to_light.y[i] / r;
                wi.z[i] = to_light.z[i] / r;
            }
            let cos_e = wi.dot(&normal).map(f32::abs);
            let f = bsdf.eval(&wi);
            let pdf = bsdf.pdf(&wi);
            let cos = bsdf.cos_theta(&wi);
            let lit = mask_of(|i| positive(&radiance, i) && cos_e[i] > 0.0 && positive(&f, i) && d2[i] > 0.0) & sampled;
            let origins = shadow_origins(point, ng, error, &target);
            for i in 0..LANES {
                let p_light = pdf_area[i] * d2[i] / cos_e[i];
                let weight = power_heuristic(p_light, pdf[i]);
                let k = cos[i] * weight / p_light;
                area.light.x[i] = f.x[i] * radiance.x[i] * k;
                area.light.y[i] = f.y[i] * radiance.y[i] * k;
                area.light.z[i] = f.z[i] * radiance.z[i] * k;
            }
            for i in lanes_of(lit) {
                let o = origins.get(i);
                area.rays.set(i, &Ray { origin: o, direction: target.get(i) - o, t_min: 0.0, t_max: 1.0 });
            }
            area.mask = lit;
        }
        for (light, batch) in self.lights().iter().zip(rest) {
            // Lane by lane, as the reference's `direct_light`.
            batch.mask = 0;
            let mut wi = V3::ZERO;
            let mut e = V3::ZERO;
            for i in lanes_of(smooth) {
                let incidence = light.incidence(point.get(i));
                wi.set(i, incidence.l);
                e.set_color(i, light.diffuse * (PI * incidence.falloff()));
            }
            let f = bsdf.eval(&wi);
            let cos = bsdf.cos_theta(&wi);
            for i in lanes_of(smooth) {
                let (w, e_i, f_i) = (wi.get(i), e.color(i), f.color(i));
                if e_i.max_component() <= 0.0 || f_i.max_component() <= 0.0 || !w.is_finite() {
                    continue;
                }
                let from = SurfacePoint { point: point.get(i), normal: ng.get(i), error: error[i] };
                batch.rays.set(i, &from.shadow_ray(light));
                batch.light.set_color(i, f_i * e_i * cos[i]);
                batch.mask |= 1 << i;
            }
        }
    }
}

illum_core::multiversion! {
    /// [`Walker::row`] with the instructions of `isa` (the lanes' arithmetic, the packet
    /// queries and the lookups all compiled for it).
    fn row_with(
        isa: Isa,
        walker: &Walker<'_>,
        rays: &CameraRays,
        y: u32,
        xs: Range<u32>,
        samples: Range<u32>,
        stats: &mut TraceStats,
    ) -> Vec<[u64; 3]> {
        walker.row_lanes(isa, rays, y, xs, samples, stats)
    }
}

illum_core::multiversion! {
    #![inline(never)]
    /// [`Walker::bounce`] compiled for `isa`, one copy per instruction set, never inlined:
    /// inlined into the row loop at both of its calls, the bounce made that loop 61 kB of code
    /// (twice the first-level instruction cache), 7 kB and one 27 kB bounce now; no change of
    /// speed measured on the Cornell box.
    fn bounce_with(
        isa: Isa,
        walker: &Walker<'_>,
        paths: &mut Paths,
        hits: &mut SurfaceLanes,
        bsdf: &mut Bsdfs,
        shadows: &mut [Shadows],
        stats: &mut TraceStats,
    ) -> u16 {
        walker.bounce(isa, paths, hits, bsdf, shadows, stats)
    }
}

/// Origins of rays leaving surface points `p` (geometric normals `n`, either side, error
/// bounds `error`) along `wi`: [`illum_trace::offset_by_error`] towards the side each goes into
/// (`SurfaceHit::spawn`), in every lane.
#[inline(always)]
fn spawn_origins(p: &V3, n: &V3, error: &[f32; LANES], wi: &V3) -> V3 {
    let side = n.dot(wi);
    let mut toward = V3::ZERO;
    for i in 0..LANES {
        let k = if side[i] < 0.0 { -1.0 } else { 1.0 };
        toward.x[i] = n.x[i] * k;
        toward.y[i] = n.y[i] * k;
        toward.z[i] = n.z[i] * k;
    }
    offset_by_errors(p, &toward, error)
}

/// Origins of shadow rays from surface points `p` (geometric normals `n`) to `target`
/// (`SurfaceHit::spawn_to`), in every lane.
#[inline(always)]
fn shadow_origins(p: &V3, n: &V3, error: &[f32; LANES], target: &V3) -> V3 {
    let mut d = V3::ZERO;
    for i in 0..LANES {
        d.set(i, target.get(i) - p.get(i));
    }
    spawn_origins(p, n, error, &d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The row sums of a whole image, traced with `isa`.
    fn image_sums(scene: &Scene, isa: Isa) -> Vec<Vec<[u64; 3]>> {
        let geometry = Geometry::new(scene);
        let walker =
            Walker { scene, geometry: &geometry, opts: PathTracer { spp: 6, seed: 5, ..PathTracer::default() } };
        let (w, h) = (scene.render.width, scene.render.height);
        let rays = CameraRays::new(&scene.camera, w, h);
        let mut stats = TraceStats::default();
        (0..h).map(|y| row_with(isa, &walker, &rays, y, 0..w, 0..6, &mut stats)).collect()
    }

    /// Every path-traced example: the scenes of `scenes/` (the lecture's examples, the Cornell
    /// box and Whitted's scene among them) and the Cornell boxes the path tracer is checked
    /// against Mitsuba 3 with (Lambertian walls and an area light; a mirror and a glass ball).
    fn scenes() -> Vec<std::path::PathBuf> {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut files: Vec<_> = std::fs::read_dir(root.join("../../scenes"))
            .expect("the scenes folder")
            .map(|e| e.expect("a folder entry").path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
        files.sort();
        files.extend(["cornell.toml", "cornell-spheres.toml"].map(|f| root.join("tests/data/cornell").join(f)));
        files
    }

    #[test]
    fn the_lanes_trace_the_reference_bits_with_every_instruction_set() {
        let scenes = scenes();
        assert!(scenes.len() >= 18, "{scenes:?}");
        for file in &scenes {
            let mut scene = illum_scene::load(file).expect("the scene loads");
            (scene.render.width, scene.render.height) = (20, 16);
            let geometry = Geometry::new(&scene);
            let opts = PathTracer { spp: 6, seed: 5, ..PathTracer::default() };
            let reference = opts.accumulate_reference(&scene, &geometry, Region::full(20, 16), 0..6);
            let expect: Vec<Vec<[u64; 3]>> = (0..16).map(|y| (0..20).map(|x| reference.sums(x, y)).collect()).collect();
            assert!(expect.iter().flatten().any(|s| s.iter().any(|&v| v > 0)), "{} is lit", file.display());
            for isa in Isa::available() {
                let lanes = image_sums(&scene, isa);
                let differ = (0..16 * 20).filter(|&k| lanes[k / 20][k % 20] != expect[k / 20][k % 20]).count();
                assert!(differ == 0, "{}: {isa:?} differs from the reference in {differ} pixels", file.display());
            }
        }
    }
}
