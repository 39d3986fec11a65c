//! Wall time of the Whitted ray tracer on a scene file (by default the POV-Ray comparison scene,
//! scenes/16_whitted.toml), for scripts/bench-whitted.sh and docs/performance.md.
//!
//! `cargo bench -p illum-raytrace --bench whitted -- --threads 1,2 --repeat 3 [--scene FILE]
//! [--depth 5] [--meshes]` prints one `key=value` line per round: the time to load the scene
//! and build its meshes (`load_ms`), to build the BVH (`bvh_ms`), to trace (`trace_ms`) and
//! their sum (`total_ms`), the primitives traced and the rays cast. `--meshes` traces every
//! object's mesh, analytic spheres included (`Geometry::meshes_only`).

use std::path::PathBuf;
use std::time::Instant;

use illum_raytrace::Whitted;
use illum_scene::NoProgress;
use illum_trace::Geometry;

struct Args {
    scene: PathBuf,
    threads: Vec<usize>,
    repeat: usize,
    depth: u32,
    samples_per_side: u32,
    meshes: bool,
}

fn parse_args() -> Args {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut a = Args {
        scene: root.join("scenes/16_whitted.toml"),
        threads: vec![1, 2],
        repeat: 3,
        depth: 5,
        samples_per_side: 1,
        meshes: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().unwrap_or_else(|| panic!("{flag} needs a value"));
        let number = |s: String| s.parse::<usize>().unwrap_or_else(|_| panic!("not a number: {s}"));
        match flag.as_str() {
            "--scene" => a.scene = PathBuf::from(value()),
            "--threads" => a.threads = value().split(',').map(|s| number(s.to_string())).collect(),
            "--repeat" => a.repeat = number(value()).max(1),
            "--depth" => a.depth = number(value()) as u32,
            "--samples-per-side" => a.samples_per_side = number(value()) as u32,
            "--meshes" => a.meshes = true,
            // cargo bench passes --bench to every harness = false target.
            "--bench" => {}
            other => panic!("unknown flag {other}"),
        }
    }
    a
}

fn main() {
    let args = parse_args();
    let whitted = Whitted { max_depth: args.depth, samples_per_side: args.samples_per_side, ..Whitted::default() };
    for round in 0..args.repeat {
        for &threads in &args.threads {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a thread pool");
            pool.install(|| {
                let start = Instant::now();
                let scene = illum_scene::load(&args.scene).unwrap_or_else(|e| panic!("{e}"));
                let loaded = Instant::now();
                let geometry = if args.meshes { Geometry::meshes_only(&scene) } else { Geometry::new(&scene) };
                let built = Instant::now();
                let (image, stats) = whitted.render_with(&scene, &geometry, &NoProgress);
                let traced = Instant::now();
                assert!(image.is_finite());
                let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
                let trace_s = (traced - built).as_secs_f64();
                println!(
                    "round={round} threads={threads} width={} height={} triangles={} spheres={} load_ms={:.1} bvh_ms={:.1} trace_ms={:.1} total_ms={:.1} rays={} mrays_per_s={:.2}",
                    scene.render.width,
                    scene.render.height,
                    geometry.build_stats().n_triangles,
                    geometry.build_stats().n_spheres,
                    ms(start, loaded),
                    ms(loaded, built),
                    ms(built, traced),
                    ms(start, traced),
                    stats.total(),
                    stats.total() as f64 / trace_s / 1e6,
                );
            });
        }
    }
}
