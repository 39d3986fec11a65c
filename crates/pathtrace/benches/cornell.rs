//! Samples per second of the path tracer on the Cornell box (crates/pathtrace/tests/data/cornell,
//! the scene Mitsuba 3 renders in scripts/mitsuba-cornell.py), for scripts/bench-cornell.sh and
//! docs/performance.md.
//!
//! `cargo bench -p illum-pathtrace --bench cornell -- --size 256 --spp 64 --threads 1,2
//! --repeat 3 [--rr-depth 3]` prints one `key=value` line per round: load and BVH time, render
//! time, samples (camera paths) per second and rays (all kinds) per sample. `--scene FILE` renders
//! another scene instead: `benches/data/open_room.toml` is the second small scene that the special
//! paths of small scenes are measured on (docs/performance.md, "Cornell box").

use std::path::PathBuf;
use std::time::Instant;

use illum_pathtrace::{PathTracer, Region};
use illum_scene::NoProgress;
use illum_trace::Geometry;

fn main() {
    let (mut size, mut spp, mut threads, mut repeat) = (256u32, 64u32, vec![1usize, 2], 3usize);
    let mut rr_depth = PathTracer::default().rr_depth;
    let mut scene_path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/cornell/cornell.toml");
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().unwrap_or_else(|| panic!("{flag} needs a value"));
        let number = |s: String| s.parse::<usize>().unwrap_or_else(|_| panic!("not a number: {s}"));
        match flag.as_str() {
            "--size" => size = number(value()) as u32,
            "--spp" => spp = number(value()) as u32,
            "--threads" => threads = value().split(',').map(|s| number(s.to_string())).collect(),
            "--repeat" => repeat = number(value()).max(1),
            "--scene" => scene_path = PathBuf::from(value()),
            "--rr-depth" => rr_depth = number(value()) as u32,
            "--bench" => {}
            other => panic!("unknown flag {other}"),
        }
    }
    let pt = PathTracer { spp, rr_depth, ..PathTracer::default() };
    for round in 0..repeat {
        for &n in &threads {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(n).build().expect("a thread pool");
            pool.install(|| {
                let start = Instant::now();
                let mut scene = illum_scene::load(&scene_path).unwrap_or_else(|e| panic!("{e}"));
                scene.render.width = size;
                scene.render.height = size;
                let geometry = Geometry::new(&scene);
                let built = Instant::now();
                let (acc, stats) = pt.accumulate(&scene, &geometry, Region::full(size, size), 0..spp, &NoProgress);
                let done = Instant::now();
                assert!(acc.to_image(scene.render.background).is_finite());
                let render_s = (done - built).as_secs_f64();
                let samples = f64::from(size) * f64::from(size) * f64::from(spp);
                println!(
                    "round={round} threads={n} size={size} spp={spp} rr_depth={rr_depth} setup_ms={:.1} render_ms={:.1} samples_per_second={:.0} rays_per_second={:.0} rays_per_sample={:.3}",
                    (built - start).as_secs_f64() * 1e3,
                    render_s * 1e3,
                    samples / render_s,
                    stats.total() as f64 / render_s,
                    stats.total() as f64 / samples,
                );
            });
        }
    }
}
