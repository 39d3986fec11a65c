//! The rasterizer on the lecture sphere (level 8, 262,144 triangles, 1920×1080), Gouraud and
//! Phong, 1 and 8 lights: frames/s, triangles/s and CPU time per frame. A frame is what a GL
//! frame is: clear, transform and light the vertices, rasterize, shade (no readback).
//!
//! `cargo bench -p illum-bench --bench raster -- [--frames N] [--warmup N] [--level K]
//! [--size WxH] [--modes gouraud,phong,flat] [--lights 1,8]`; prints one `illum ...` line per
//! configuration in the key=value format of bench/mesa/sphere_bench.c. scripts/bench-raster.sh
//! runs it side by side with Mesa.

use std::time::Instant;

use illum_bench::{mesa_sphere_scene, process_cpu_seconds};
use illum_raster::{Framebuffer, render_into};
use illum_scene::{FlatNormal, NoProgress, ShadingMode};

fn arg<'a>(args: &'a [String], name: &str) -> Option<&'a str> {
    args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).map(String::as_str)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let frames: u32 = arg(&args, "--frames").map_or(30, |s| s.parse().expect("--frames N"));
    let warmup: u32 = arg(&args, "--warmup").map_or(3, |s| s.parse().expect("--warmup N"));
    let level: u32 = arg(&args, "--level").map_or(8, |s| s.parse().expect("--level K"));
    let (width, height) = arg(&args, "--size")
        .map(|s| {
            let (w, h) = s.split_once('x').expect("--size WxH");
            (w.parse().expect("width"), h.parse().expect("height"))
        })
        .unwrap_or((1920, 1080));
    let modes = arg(&args, "--modes").unwrap_or("gouraud,phong");
    let lights = arg(&args, "--lights").unwrap_or("1,8");
    let threads = rayon::current_num_threads();
    for light_count in lights.split(',').map(|s| s.parse::<usize>().expect("--lights 1,8")) {
        let mut scene = mesa_sphere_scene(level, light_count, width, height);
        for mode_name in modes.split(',') {
            let mode = ShadingMode::from_name(mode_name).expect("a shading mode");
            scene.render.shading = mode;
            // GL_FLAT is the provoking vertex's colour.
            scene.render.flat_normal = FlatNormal::ProvokingVertex;
            let mut fb = Framebuffer::new(width, height, scene.render.background);
            for _ in 0..warmup {
                render_into(&scene, &mut fb, &NoProgress);
            }
            let cpu0 = process_cpu_seconds();
            let t0 = Instant::now();
            for _ in 0..frames {
                render_into(&scene, &mut fb, &NoProgress);
            }
            let seconds = t0.elapsed().as_secs_f64();
            let cpu = process_cpu_seconds().zip(cpu0).map(|(b, a)| b - a);
            let fps = f64::from(frames) / seconds;
            println!(
                "illum mode={} lights={light_count} level={level} triangles={} width={width} height={height} \
                 threads={threads} frames={frames} seconds={seconds:.3} cpu_seconds={} fps={fps:.2} tris_per_s={:.3e}",
                mode.name(),
                scene.n_triangles(),
                cpu.map_or("nan".to_string(), |c| format!("{c:.3}")),
                fps * scene.n_triangles() as f64,
            );
        }
    }
}
