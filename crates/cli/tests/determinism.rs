//! Determinism: every example in scenes/ renders to bit-identical images in rayon pools of 1, 2
//! and 7 threads (the `Renderer` contract, crates/scene/src/render.rs), with the rasterizer, the
//! Whitted ray tracer and the path tracer; `illum render --threads N` runs exactly these pools.

use std::path::{Path, PathBuf};

use illum_core::Image;
use illum_pathtrace::PathTracer;
use illum_raster::Rasterizer;
use illum_raytrace::Whitted;
use illum_scene::{NoProgress, Renderer, Scene};

/// Thread counts to compare: one (the reference), two (this machine), and seven (more workers
/// than bands of a small image divide evenly into).
const THREADS: [usize; 3] = [1, 2, 7];

fn examples() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    assert!(v.len() >= 10, "scenes/ holds the lecture's examples");
    v
}

/// `scene` at `width × height`, the camera unchanged (an odd size, so bands and tiles do not
/// divide it evenly).
fn load(path: &Path, width: u32, height: u32) -> Scene {
    let mut scene = illum_scene::load(path).unwrap_or_else(|e| panic!("{e}"));
    scene.render.width = width;
    scene.render.height = height;
    scene
}

fn render_in(threads: usize, renderer: &(dyn Renderer + Sync), scene: &Scene) -> Image {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a pool starts");
    pool.install(|| renderer.render(scene, &NoProgress))
}

/// The first pixel whose bits differ between `a` and `b`, if any.
fn first_difference(a: &Image, b: &Image) -> Option<(u32, u32)> {
    assert_eq!((a.width, a.height), (b.width, b.height));
    let bits = |i: &Image, k: usize| i.pixels[k].to_array().map(f32::to_bits);
    (0..a.pixels.len()).find(|&k| bits(a, k) != bits(b, k)).map(|k| (k as u32 % a.width, k as u32 / a.width))
}

fn assert_deterministic(name: &str, renderer: &(dyn Renderer + Sync), width: u32, height: u32) {
    for path in examples() {
        let scene = load(&path, width, height);
        let reference = render_in(THREADS[0], renderer, &scene);
        for &n in &THREADS[1..] {
            let image = render_in(n, renderer, &scene);
            if let Some((x, y)) = first_difference(&reference, &image) {
                panic!(
                    "{name}, {}: {n} threads differ from 1 at ({x}, {y}): {:?} vs {:?}",
                    path.display(),
                    image.get(x, y),
                    reference.get(x, y)
                );
            }
        }
    }
}

#[test]
fn the_rasterizer_is_bit_identical_at_1_2_and_7_threads() {
    assert_deterministic("raster", &Rasterizer, 203, 157);
}

#[test]
fn the_ray_tracer_is_bit_identical_at_1_2_and_7_threads() {
    assert_deterministic("raytrace", &Whitted::default(), 61, 47);
}

#[test]
fn the_path_tracer_is_bit_identical_at_1_2_and_7_threads() {
    let tracer = PathTracer { spp: 2, ..PathTracer::default() };
    assert_deterministic("path", &tracer, 41, 31);
}
