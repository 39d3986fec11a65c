//! Ray-casting throughput of illum-accel: BVH build time, coherent primary rays, incoherent
//! random rays (closest hit) and the same rays as shadow queries, on the lecture's sphere.
//!
//! `cargo bench -p illum-accel --bench rays -- --level 9 --threads 1,2 --repeat 3` prints one
//! `key=value` line per thread count, for `scripts/bench-accel.sh`. The mesh, camera and random
//! rays are generated exactly as in `bench/embree/embree_bench.c` (same float operations in the
//! same order), so both programs trace bit-identical rays; the mesh hash and hit checksums let
//! that be checked.

use std::time::Instant;

use illum_accel::{Branching, BuildOptions, Bvh, BvhBuilder, Ray};
use illum_core::{Mat4, Vec3, shapes::tetra_sphere};
use rayon::prelude::*;

mod common;
use common::{median, normalize, random_rays};

/// tan(22.5°): a vertical field of view of 45°.
const TAN_HALF_FOV: f32 = 0.414_213_56;
/// The camera sits on +z looking at the origin.
const EYE: Vec3 = Vec3::new(0.0, 0.0, 3.0);
/// Seed of the random rays.
const SEED: u64 = 0x1234_5678;

struct Args {
    level: u32,
    threads: Vec<usize>,
    repeat: usize,
    width: u32,
    height: u32,
    n_random: usize,
    branching: Vec<Branching>,
}

fn parse_args() -> Args {
    let mut a = Args {
        level: 9,
        threads: vec![1, 2],
        repeat: 3,
        width: 1920,
        height: 1080,
        n_random: 1 << 21,
        branching: vec![BuildOptions::default().branching],
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().unwrap_or_else(|| panic!("{flag} needs a value"));
        let number = |s: String| s.parse::<usize>().unwrap_or_else(|_| panic!("not a number: {s}"));
        match flag.as_str() {
            "--level" => a.level = number(value()) as u32,
            "--threads" => a.threads = value().split(',').map(|s| number(s.to_string())).collect(),
            "--repeat" => a.repeat = number(value()).max(1),
            "--width" => a.width = number(value()) as u32,
            "--height" => a.height = number(value()) as u32,
            "--random" => a.n_random = number(value()),
            "--branching" => {
                a.branching = value()
                    .split(',')
                    .map(|s| match s {
                        "binary" => Branching::Binary,
                        "quad" => Branching::Quad,
                        "oct" => Branching::Oct,
                        _ => panic!("--branching takes binary, quad and/or oct, not {s}"),
                    })
                    .collect()
            }
            // cargo bench appends --bench; criterion-style filters are not used here.
            _ => {}
        }
    }
    a
}

/// Pinhole camera rays through pixel centres, row by row from the top.
fn primary_rays(width: u32, height: u32) -> Vec<Ray> {
    let aspect = width as f32 / height as f32;
    let (w, h) = (width as f32, height as f32);
    let mut rays = Vec::with_capacity((width * height) as usize);
    for y in 0..height {
        for x in 0..width {
            let px = (2.0 * (x as f32 + 0.5) / w - 1.0) * aspect * TAN_HALF_FOV;
            let py = (1.0 - 2.0 * (y as f32 + 0.5) / h) * TAN_HALF_FOV;
            rays.push(Ray::new(EYE, normalize(Vec3::new(px, py, -1.0))));
        }
    }
    rays
}

/// FNV-1a over the corner coordinates' bits, triangle by triangle.
fn mesh_hash(positions: &[Vec3], triangles: &[[u32; 3]]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for t in triangles {
        for &i in t {
            for c in positions[i as usize].to_array() {
                h = (h ^ u64::from(c.to_bits())).wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
    }
    h
}

/// Hits and the sum of their distances.
fn trace(bvh: &Bvh, rays: &[Ray]) -> (u64, f64) {
    rays.par_chunks(4096)
        .map(|c| {
            c.iter().fold((0u64, 0.0f64), |(n, s), r| match bvh.intersect(r) {
                Some(h) => (n + 1, s + f64::from(h.t)),
                None => (n, s),
            })
        })
        .reduce(|| (0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1))
}

fn occluded(bvh: &Bvh, rays: &[Ray]) -> u64 {
    rays.par_chunks(4096).map(|c| c.iter().filter(|r| bvh.occluded(r)).count() as u64).sum()
}

/// CPU seconds used so far by this process's live threads: the sum over /proc/self/task of
/// each thread's run time in nanoseconds (`schedstat`); 0 where that cannot be read. On a shared
/// machine, wall time counts time lost to other processes and CPU time does not; both are
/// reported.
fn cpu_seconds() -> f64 {
    let Ok(tasks) = std::fs::read_dir("/proc/self/task") else { return 0.0 };
    let ns: u64 = tasks
        .filter_map(|t| std::fs::read_to_string(t.ok()?.path().join("schedstat")).ok())
        .filter_map(|s| s.split_whitespace().next()?.parse::<u64>().ok())
        .sum();
    ns as f64 * 1e-9
}

fn main() {
    let args = parse_args();
    let mesh = tetra_sphere(args.level);
    let (lo, hi) =
        mesh.positions.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), &p| (lo.min(p), hi.max(p)));
    let primary = primary_rays(args.width, args.height);
    let random = random_rays(args.n_random, lo, hi, SEED);
    let hash = mesh_hash(&mesh.positions, &mesh.triangles);
    for (&threads, &branching) in args.threads.iter().flat_map(|t| args.branching.iter().map(move |b| (t, b))) {
        let options = BuildOptions { branching, ..BuildOptions::default() };
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a thread pool");
        pool.install(|| {
            let (mut builds, mut build_cpu) = (Vec::new(), Vec::new());
            let mut bvh = None;
            for _ in 0..args.repeat {
                drop(bvh.take());
                let mut b = BvhBuilder::new();
                b.add_mesh(&mesh.positions, &mesh.triangles, Mat4::IDENTITY);
                let (start, cpu_start) = (Instant::now(), cpu_seconds());
                let built = b.build(&options);
                builds.push(start.elapsed().as_secs_f64());
                build_cpu.push(cpu_seconds() - cpu_start);
                bvh = Some(built);
            }
            let bvh = bvh.expect("repeat is at least 1");
            // Median wall seconds, median CPU seconds (all threads), and the result. Rays per
            // CPU-second measure the work a ray costs, whatever share of the cores the run got.
            let time = |f: &dyn Fn() -> (u64, f64)| {
                let (mut wall, mut cpu) = (Vec::new(), Vec::new());
                let mut result = (0, 0.0);
                for _ in 0..args.repeat {
                    let (start, cpu_start) = (Instant::now(), cpu_seconds());
                    result = f();
                    wall.push(start.elapsed().as_secs_f64());
                    cpu.push(cpu_seconds() - cpu_start);
                }
                (median(wall), median(cpu), result)
            };
            let (t_primary, c_primary, (primary_hits, primary_tsum)) = time(&|| trace(&bvh, &primary));
            let (t_random, c_random, (random_hits, random_tsum)) = time(&|| trace(&bvh, &random));
            let (t_shadow, c_shadow, (shadow_hits, _)) = time(&|| (occluded(&bvh, &random), 0.0));
            let mrays = |n: usize, s: f64| if s > 0.0 { n as f64 / s / 1e6 } else { 0.0 };
            let mem = bvh.memory();
            let s = bvh.stats();
            println!(
                "illum level={} triangles={} mesh_hash={hash:016x} threads={threads} branching={branching:?} build_s={:.4} build_cpu_s={:.4} \
                 primary_mrays={:.3} random_mrays={:.3} shadow_mrays={:.3} \
                 primary_cpu_mrays={:.3} random_cpu_mrays={:.3} shadow_cpu_mrays={:.3} \
                 primary_rays={} primary_hits={primary_hits} primary_tsum={primary_tsum:.3} \
                 random_rays={} random_hits={random_hits} random_tsum={random_tsum:.3} shadow_hits={shadow_hits} \
                 nodes={} leaves={} depth={} bytes_per_tri={:.1} excluded={}",
                args.level,
                s.n_triangles,
                median(builds),
                median(build_cpu),
                mrays(primary.len(), t_primary),
                mrays(random.len(), t_random),
                mrays(random.len(), t_shadow),
                mrays(primary.len(), c_primary),
                mrays(random.len(), c_random),
                mrays(random.len(), c_shadow),
                primary.len(),
                random.len(),
                s.n_nodes,
                s.n_leaves,
                s.max_depth,
                mem.bytes_per_primitive(),
                s.n_excluded(),
            );
        });
    }
}
