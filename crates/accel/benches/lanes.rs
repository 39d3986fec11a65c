//! Packet queries against single rays, one thread: rays per second of `Bvh::intersect_lanes`
//! and `Bvh::occluded_lanes` (16 rays per call) and of the same rays one by one, on (a) the
//! Cornell box of the path tracer's tests with random rays from inside it and (b) the
//! 1M-triangle sphere of `rays.rs` with its random rays.
//!
//! Two more ray sets in the Cornell box look like a path tracer's: `cornell-bounce`, rays leaving
//! the hit points of the random rays (origins offset off the surface as the path tracer does)
//! in cosine-weighted directions about the normal facing the incoming ray, and `cornell-shadow`,
//! segments from those points to uniform points on the lamp (`t_max` 1, as shadow rays).
//! `cornell-pixel-bounce` and `cornell-pixel-shadow` are the same kinds of rays with the 16 rays
//! of each packet leaving one point, as the samples of one pixel do at its first hit when a
//! renderer keeps them together (Mitsuba's LLVM variants trace a pixel's samples in one packet).
//! `--write-rays DIR` writes every set to `DIR/<name>.rays` (little-endian f32 records: origin,
//! direction, t_min, t_max) for `bench/embree/embree_bench --rays`, so that Embree traces the
//! very same rays.
//!
//! `cargo bench -p illum-accel --bench lanes -- --repeat 5` runs each comparison interleaved
//! `repeat` times and prints medians. `--only cornell-scalar-closest` (scene, kind and query
//! names as in the output) runs one workload once, for instruction counts under cachegrind;
//! `--rays N` sets the number of rays.

use std::time::Instant;

use illum_accel::{Bvh, LANES, Ray, RayLanes, offset_ray_origin};
use illum_core::{Vec3, shapes::tetra_sphere};

mod common;
use common::{SplitMix, cornell_box, median, normalize, random_rays};

fn bounds(p: &[Vec3]) -> (Vec3, Vec3) {
    p.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), &q| (lo.min(q), hi.max(q)))
}

/// Hits and the sum of their distances, one ray at a time.
fn scalar_closest(bvh: &Bvh, rays: &[Ray]) -> (u64, f64) {
    rays.iter().fold((0, 0.0), |(n, s), r| match bvh.intersect(r) {
        Some(h) => (n + 1, s + f64::from(h.t)),
        None => (n, s),
    })
}

fn lanes_closest(bvh: &Bvh, packets: &[RayLanes]) -> (u64, f64) {
    let mut out = [None; LANES];
    let (mut n, mut s) = (0, 0.0);
    for p in packets {
        bvh.intersect_lanes(p, u16::MAX, &mut out);
        for h in out.iter().flatten() {
            n += 1;
            s += f64::from(h.t);
        }
    }
    (n, s)
}

fn scalar_occluded(bvh: &Bvh, rays: &[Ray]) -> (u64, f64) {
    (rays.iter().filter(|r| bvh.occluded(r)).count() as u64, 0.0)
}

fn lanes_occluded(bvh: &Bvh, packets: &[RayLanes]) -> (u64, f64) {
    (packets.iter().map(|p| u64::from(bvh.occluded_lanes(p, u16::MAX).count_ones())).sum(), 0.0)
}

/// The bounce and shadow rays of the hits of `rays` (see the module comment), from stream
/// `seed`.
fn path_rays(bvh: &Bvh, rays: &[Ray], seed: u64) -> (Vec<Ray>, Vec<Ray>) {
    let mut rng = SplitMix(seed);
    let (mut bounce, mut shadow) = (Vec::new(), Vec::new());
    for r in rays {
        let Some(h) = bvh.intersect(r) else { continue };
        let n = if h.normal.dot(r.direction) < 0.0 { h.normal } else { -h.normal };
        let origin = offset_ray_origin(h.point, n);
        // Cosine-weighted about n (Malley's method) in a frame of n (Duff et al. 2017).
        let (u1, u2) = (rng.next_f32(), rng.next_f32());
        let (rad, phi) = (u1.sqrt(), std::f32::consts::TAU * u2);
        let (x, y, z) = (rad * phi.cos(), rad * phi.sin(), (1.0 - u1).max(0.0).sqrt());
        let sign = 1.0f32.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        let t = Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
        let bt = Vec3::new(b, sign + n.y * n.y * a, -n.y);
        bounce.push(Ray::new(origin, normalize(t * x + bt * y + n * z)));
        // The lamp of cornell.obj: x in [213, 343], z in [227, 332] at y = 548; the segment ends
        // just below it, as the path tracer moves shadow rays' ends off the light.
        let target = Vec3::new(213.0 + 130.0 * rng.next_f32(), 547.99, 227.0 + 105.0 * rng.next_f32());
        shadow.push(Ray { origin, direction: target - origin, t_min: 0.0, t_max: 1.0 });
    }
    (bounce, shadow)
}

/// Like `path_rays`, with the 16 rays of each packet leaving one point: a pixel's samples
/// traced together, as Mitsuba's LLVM variant traces them (one hit of every 16th ray of `rays`).
fn pixel_rays(bvh: &Bvh, rays: &[Ray], seed: u64) -> (Vec<Ray>, Vec<Ray>) {
    let (mut bounce, mut shadow) = (Vec::new(), Vec::new());
    for (k, r) in rays.iter().step_by(LANES).enumerate() {
        let (b, s) = path_rays(bvh, &[*r; LANES], seed ^ k as u64);
        bounce.extend(b);
        shadow.extend(s);
    }
    (bounce, shadow)
}

/// `rays` as little-endian f32 records (origin, direction, t_min, t_max).
fn write_rays(path: &std::path::Path, rays: &[Ray]) {
    let mut bytes = Vec::with_capacity(rays.len() * 32);
    for r in rays {
        for f in [r.origin.x, r.origin.y, r.origin.z, r.direction.x, r.direction.y, r.direction.z, r.t_min, r.t_max] {
            bytes.extend_from_slice(&f.to_le_bytes());
        }
    }
    std::fs::write(path, bytes).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

fn main() {
    let mut repeat = 5;
    let mut only: Option<String> = None;
    let mut n_rays: Option<usize> = None;
    let mut write_dir: Option<std::path::PathBuf> = None;
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        match flag.as_str() {
            "--repeat" => repeat = it.next().and_then(|s| s.parse().ok()).expect("--repeat N"),
            "--only" => only = it.next(),
            "--rays" => n_rays = it.next().and_then(|s| s.parse().ok()),
            "--write-rays" => write_dir = it.next().map(std::path::PathBuf::from),
            _ => {}
        }
    }
    let (cp, ct) = cornell_box();
    let (clo, chi) = bounds(&cp);
    let sphere_needed = only.as_deref().is_none_or(|o| o.starts_with("sphere"));
    let cornell_needed = only.as_deref().is_none_or(|o| o.starts_with("cornell"));
    let mut scenes: Vec<(&str, Bvh, Vec<Ray>)> = Vec::new();
    if cornell_needed {
        let rays = random_rays(n_rays.unwrap_or(1 << 20), clo, chi, 0x1234_5678);
        let bvh = Bvh::from_triangles(&cp, &ct);
        let (bounce, shadow) = path_rays(&bvh, &rays, 0x9abc_def0);
        let (pixel_bounce, pixel_shadow) = pixel_rays(&bvh, &rays, 0x5555_aaaa);
        scenes.push(("cornell", bvh.clone(), rays));
        scenes.push(("cornell-bounce", bvh.clone(), bounce));
        scenes.push(("cornell-shadow", bvh.clone(), shadow));
        scenes.push(("cornell-pixel-bounce", bvh.clone(), pixel_bounce));
        scenes.push(("cornell-pixel-shadow", bvh, pixel_shadow));
    }
    if sphere_needed {
        let mesh = tetra_sphere(9);
        let (lo, hi) = bounds(&mesh.positions);
        let bvh = Bvh::from_triangles(&mesh.positions, &mesh.triangles);
        scenes.push(("sphere", bvh, random_rays(n_rays.unwrap_or(1 << 19), lo, hi, 0x1234_5678)));
    }
    if let Some(dir) = &write_dir {
        for (name, _, rays) in &scenes {
            write_rays(&dir.join(format!("{name}.rays")), rays);
        }
    }
    for (name, bvh, rays) in &scenes {
        let packets: Vec<RayLanes> = rays.chunks(LANES).map(RayLanes::from_rays).collect();
        type Run<'a> = (&'a str, Box<dyn Fn() -> (u64, f64) + 'a>);
        let runs: Vec<Run> = vec![
            ("scalar-closest", Box::new(|| scalar_closest(bvh, rays))),
            ("lanes-closest", Box::new(|| lanes_closest(bvh, &packets))),
            ("scalar-occluded", Box::new(|| scalar_occluded(bvh, rays))),
            ("lanes-occluded", Box::new(|| lanes_occluded(bvh, &packets))),
        ];
        if let Some(o) = &only {
            for (kind, f) in &runs {
                if format!("{name}-{kind}") == *o {
                    let (n, s) = f();
                    println!("{o} rays={} hits={n} tsum={s:.3}", rays.len());
                }
            }
            continue;
        }
        let mut times: Vec<Vec<f64>> = vec![Vec::new(); runs.len()];
        let mut results = vec![(0, 0.0); runs.len()];
        for _ in 0..repeat {
            for (k, (_, f)) in runs.iter().enumerate() {
                let start = Instant::now();
                results[k] = f();
                times[k].push(start.elapsed().as_secs_f64());
            }
        }
        for (k, (kind, _)) in runs.iter().enumerate() {
            let t = median(times[k].clone());
            println!(
                "{name} {kind:16} {:8.2} Mrays/s  (median of {repeat}; hits={} tsum={:.3})",
                rays.len() as f64 / t / 1e6,
                results[k].0,
                results[k].1
            );
        }
    }
}
