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

/// splitmix64 (Steele, Lea and Flood 2014), top 24 bits as a float in [0, 1).
struct SplitMix(u64);

impl SplitMix {
    fn next_f32(&mut self) -> f32 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 40) as f32 * (1.0 / 16_777_216.0)
    }
}

/// Origins uniform in the box, directions uniform on the sphere (rejection from the cube),
/// as `rays.rs` makes them.
fn random_rays(n: usize, lo: Vec3, hi: Vec3, seed: u64) -> Vec<Ray> {
    let mut rng = SplitMix(seed);
    (0..n)
        .map(|_| {
            let ox = lo.x + (hi.x - lo.x) * rng.next_f32();
            let oy = lo.y + (hi.y - lo.y) * rng.next_f32();
            let oz = lo.z + (hi.z - lo.z) * rng.next_f32();
            let d = loop {
                let d = Vec3::new(2.0 * rng.next_f32() - 1.0, 2.0 * rng.next_f32() - 1.0, 2.0 * rng.next_f32() - 1.0);
                let l2 = d.x * d.x + d.y * d.y + d.z * d.z;
                if l2 > 1.0e-4 && l2 <= 1.0 {
                    break d;
                }
            };
            let inv = 1.0 / (d.x * d.x + d.y * d.y + d.z * d.z).sqrt();
            Ray::new(Vec3::new(ox, oy, oz), Vec3::new(d.x * inv, d.y * inv, d.z * inv))
        })
        .collect()
}

/// The `v` and `f` lines of an OBJ file (1-based indices, polygons as fans).
fn parse_obj(text: &str) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let (mut positions, mut triangles) = (Vec::new(), Vec::new());
    for line in text.lines() {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let c: Vec<f32> = it.take(3).map(|x| x.parse().expect("a coordinate")).collect();
                positions.push(Vec3::new(c[0], c[1], c[2]));
            }
            Some("f") => {
                let idx: Vec<u32> = it
                    .map(|x| x.split('/').next().and_then(|i| i.parse::<u32>().ok()).expect("an index") - 1)
                    .collect();
                for k in 1..idx.len() - 1 {
                    triangles.push([idx[0], idx[k], idx[k + 1]]);
                }
            }
            _ => {}
        }
    }
    (positions, triangles)
}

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

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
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
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../pathtrace/tests/data/cornell/cornell.obj");
    let (cp, ct) = parse_obj(&std::fs::read_to_string(path).expect("the Cornell box OBJ"));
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
