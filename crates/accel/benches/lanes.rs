//! Packet queries against single rays, one thread: rays per second of `Bvh::intersect_lanes`
//! and `Bvh::occluded_lanes` (16 rays per call) and of the same rays one by one, on (a) the
//! Cornell box of the path tracer's tests with random rays from inside it and (b) the
//! 1M-triangle sphere of `rays.rs` with its random rays.
//!
//! `cargo bench -p illum-accel --bench lanes -- --repeat 5` runs each comparison interleaved
//! `repeat` times and prints medians. `--only cornell-scalar-closest` (scene, kind and query
//! names as in the output) runs one workload once, for instruction counts under cachegrind;
//! `--rays N` sets the number of rays.

use std::time::Instant;

use illum_accel::{Bvh, LANES, Ray, RayLanes};
use illum_core::{Vec3, shapes::tetra_sphere};

mod common;
use common::{cornell_box, median, random_rays};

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

fn main() {
    let mut repeat = 5;
    let mut only: Option<String> = None;
    let mut n_rays: Option<usize> = None;
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        match flag.as_str() {
            "--repeat" => repeat = it.next().and_then(|s| s.parse().ok()).expect("--repeat N"),
            "--only" => only = it.next(),
            "--rays" => n_rays = it.next().and_then(|s| s.parse().ok()),
            _ => {}
        }
    }
    let (cp, ct) = cornell_box();
    let (clo, chi) = bounds(&cp);
    let sphere_needed = only.as_deref().is_none_or(|o| o.starts_with("sphere"));
    let cornell_needed = only.as_deref().is_none_or(|o| o.starts_with("cornell"));
    let mut scenes: Vec<(&str, Bvh, Vec<Ray>)> = Vec::new();
    if cornell_needed {
        scenes.push((
            "cornell",
            Bvh::from_triangles(&cp, &ct),
            random_rays(n_rays.unwrap_or(1 << 20), clo, chi, 0x1234_5678),
        ));
    }
    if sphere_needed {
        let mesh = tetra_sphere(9);
        let (lo, hi) = bounds(&mesh.positions);
        let bvh = Bvh::from_triangles(&mesh.positions, &mesh.triangles);
        scenes.push(("sphere", bvh, random_rays(n_rays.unwrap_or(1 << 19), lo, hi, 0x1234_5678)));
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
