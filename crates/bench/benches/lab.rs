//! The lab's frame natively: what crates/lab/browser/bench.mjs times in chromium (the level-5
//! lecture sphere, 4,096 triangles, 512×512, the scene's distant light plus a white point light
//! at (−2, 2, 2); each frame turns the camera by 0.01 rad and calls `Lab::render`, which also
//! converts the frame to RGBA8), so that the browser's numbers can be read against the native
//! code's and changes to the per-pixel path measured without a browser.
//!
//! `RAYON_NUM_THREADS=1 cargo bench -p illum-bench --bench lab -- [--frames N] [--warmup N]
//! [--rounds N] [--modes gouraud,phong]`; prints one `lab ...` line per mode and round with the
//! CPU time per frame (the browser runs single-threaded, hence one rayon thread).

use std::time::Instant;

use illum_bench::process_cpu_seconds;
use illum_core::{Color, Vec3};
use illum_lab::Lab;
use illum_lighting::Light;
use illum_scene::ShadingMode;

fn arg<'a>(args: &'a [String], name: &str) -> Option<&'a str> {
    args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).map(String::as_str)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let frames: u32 = arg(&args, "--frames").map_or(60, |s| s.parse().expect("--frames N"));
    let warmup: u32 = arg(&args, "--warmup").map_or(5, |s| s.parse().expect("--warmup N"));
    let rounds: u32 = arg(&args, "--rounds").map_or(3, |s| s.parse().expect("--rounds N"));
    let modes = arg(&args, "--modes").unwrap_or("gouraud,phong");
    let mut lab = Lab::lecture_sphere();
    lab.set_size(512, 512).expect("512x512 is within the lab's limits");
    lab.set_level(5).expect("level 5 is within the lab's limits");
    // bench.mjs's second light: kind 0 (point) at (-2, 2, 2), white, no ambient, no attenuation.
    lab.set_light(1, Light::point(Vec3::new(-2.0, 2.0, 2.0), Color::WHITE)).expect("a second light");
    let threads = rayon::current_num_threads();
    for round in 0..rounds {
        for mode_name in modes.split(',') {
            let mode = ShadingMode::from_name(mode_name).expect("a shading mode");
            lab.set_mode(Some(mode));
            for _ in 0..warmup {
                lab.orbit(0.01, 0.0, 1.0);
                lab.render();
            }
            let cpu0 = process_cpu_seconds();
            let t0 = Instant::now();
            for _ in 0..frames {
                lab.orbit(0.01, 0.0, 1.0);
                lab.render();
            }
            let seconds = t0.elapsed().as_secs_f64();
            let cpu = process_cpu_seconds().zip(cpu0).map(|(b, a)| b - a);
            println!(
                "lab mode={} round={round} threads={threads} frames={frames} wall_ms_per_frame={:.2} \
                 cpu_ms_per_frame={}",
                mode.name(),
                seconds * 1e3 / f64::from(frames),
                cpu.map_or("nan".to_string(), |c| format!("{:.2}", c * 1e3 / f64::from(frames))),
            );
        }
    }
}
