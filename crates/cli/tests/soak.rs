//! Soak: random valid scenes (seeded: random lights, materials, shapes, transforms, cameras,
//! shading modes and backends) load, render without a panic and without a NaN or infinite
//! pixel, and memory stays flat from one scene to the next.
//!
//! The test renders 20 scenes; `ILLUM_SOAK_N` sets another number and `ILLUM_SOAK_SEED` the
//! first seed (scripts/soak.sh runs 1,000 in a release build). With `ILLUM_SOAK_DIR` set, every
//! scene is also written there as `NNNN.toml` with the command-line options of its backend in
//! `NNNN.args`, for soak.sh to render again through the `illum` binary.

use std::fmt::Write as _;
use std::path::PathBuf;

use illum_core::Image;
use illum_pathtrace::PathTracer;
use illum_raster::Rasterizer;
use illum_raytrace::Whitted;
use illum_scene::{NoProgress, Renderer};

/// SplitMix64 (Steele, Lea and Flood 2014): a seeded generator with no dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }

    /// Uniform in lo..=hi.
    fn int(&mut self, lo: u32, hi: u32) -> u32 {
        lo + (self.next() % u64::from(hi - lo + 1)) as u32
    }

    fn chance(&mut self, p: f32) -> bool {
        self.range(0.0, 1.0) < p
    }

    fn pick<'a>(&mut self, items: &[&'a str]) -> &'a str {
        items[self.next() as usize % items.len()]
    }

    fn vec3(&mut self, r: f32) -> String {
        format!("[{:.4}, {:.4}, {:.4}]", self.range(-r, r), self.range(-r, r), self.range(-r, r))
    }

    fn color(&mut self, max: f32) -> String {
        if self.chance(0.3) {
            format!("{:.4}", self.range(0.0, max))
        } else {
            format!("[{:.4}, {:.4}, {:.4}]", self.range(0.0, max), self.range(0.0, max), self.range(0.0, max))
        }
    }
}

/// The backend a scene is rendered with, and its `illum render` options.
#[derive(Clone, Copy, Debug)]
enum Backend {
    Raster,
    Raytrace,
    Path,
}

impl Backend {
    fn args(self) -> &'static str {
        match self {
            Backend::Raster => "",
            Backend::Raytrace => "--shading raytrace --depth 3",
            Backend::Path => "--shading path --spp 2 --depth 3",
        }
    }

    fn render(self, scene: &illum_scene::Scene) -> Image {
        match self {
            Backend::Raster => Rasterizer.render(scene, &NoProgress),
            Backend::Raytrace => Whitted { max_depth: 3, ..Whitted::default() }.render(scene, &NoProgress),
            Backend::Path => PathTracer { spp: 2, max_depth: 3, ..PathTracer::default() }.render(scene, &NoProgress),
        }
    }
}

/// A random valid scene file for `seed`, and the backend to render it with.
fn random_scene(seed: u64) -> (String, Backend) {
    let mut r = Rng(seed);
    let mut t = String::new();
    let backend = match r.int(0, 9) {
        0 => Backend::Raytrace,
        1 => Backend::Path,
        _ => Backend::Raster,
    };
    // Camera: on a sphere around the origin, looking at a point near it; up is y unless the view
    // is nearly vertical.
    let distance = r.range(2.0, 12.0);
    let (theta, phi) = (r.range(0.0, std::f32::consts::TAU), r.range(-1.4, 1.4));
    let eye = [distance * phi.cos() * theta.sin(), distance * phi.sin(), distance * phi.cos() * theta.cos()];
    let _ = writeln!(t, "[camera]\neye = [{:.4}, {:.4}, {:.4}]\ntarget = {}", eye[0], eye[1], eye[2], r.vec3(0.5));
    match r.int(0, 3) {
        0 => {
            let _ = writeln!(t, "ortho_height = {:.3}", r.range(1.0, 8.0));
        }
        1 => {
            let (w, h) = (r.range(0.05, 0.5), r.range(0.05, 0.5));
            let _ = writeln!(t, "frustum = [{:.3}, {:.3}, {:.3}, {:.3}]", -w, w * 1.2, -h, h);
        }
        _ => {
            let _ = writeln!(t, "fov = {:.2}", r.range(10.0, 120.0));
        }
    }
    if r.chance(0.3) {
        let _ = writeln!(t, "near = {:.3}\nfar = {:.3}", r.range(0.05, 1.0), r.range(20.0, 100.0));
    }
    let _ = writeln!(
        t,
        "\n[lighting]\nmodel = \"{}\"\nambient = {}\nlocal_viewer = {}\ntwo_sided = {}",
        r.pick(&["phong", "blinn", "opengl"]),
        r.color(0.4),
        r.chance(0.5),
        r.chance(0.3)
    );
    for _ in 0..r.int(0, 4) {
        let kind = r.pick(&["point", "spot", "distant"]);
        let _ = writeln!(t, "\n[[light]]\ntype = \"{kind}\"\ncolor = {}", r.color(1.5));
        if kind != "distant" {
            let _ = writeln!(t, "position = {}", r.vec3(8.0));
            if r.chance(0.5) {
                let _ = writeln!(
                    t,
                    "attenuation = [{:.3}, {:.3}, {:.3}]",
                    r.range(0.5, 1.5),
                    r.range(0.0, 0.5),
                    r.range(0.0, 0.1)
                );
            }
        }
        if kind != "point" {
            let _ = writeln!(
                t,
                "direction = [{:.3}, {:.3}, {:.3}]",
                r.range(-1.0, 1.0),
                r.range(-1.0, -0.1),
                r.range(-1.0, 1.0)
            );
        }
        if kind == "spot" {
            let cutoff = if r.chance(0.2) { 180.0 } else { r.range(0.0, 90.0) };
            let _ = writeln!(t, "cutoff = {cutoff:.2}\nexponent = {:.2}", r.range(0.0, 128.0));
        }
        if r.chance(0.3) {
            let _ = writeln!(t, "ambient = {}", r.color(0.3));
        }
    }
    let n_materials = r.int(1, 3);
    for m in 0..n_materials {
        let _ = writeln!(
            t,
            "\n[material.m{m}]\nk_a = {}\nk_d = {}\nk_s = {}\nshininess = {:.2}",
            r.color(1.0),
            r.color(1.0),
            r.color(1.0),
            r.range(0.0, 200.0)
        );
        if r.chance(0.2) {
            let _ = writeln!(t, "emission = {}", r.color(0.5));
        }
        if r.chance(0.2) {
            let _ = writeln!(t, "mirror = {}\nior = {:.3}", r.color(0.8), r.range(1.0, 2.5));
        }
    }
    for _ in 0..r.int(1, 4) {
        let shape = r.pick(&["sphere", "uv_sphere", "cube", "plane", "torus", "teapot"]);
        let _ = writeln!(t, "\n[[object]]\nshape = \"{shape}\"\nmaterial = \"m{}\"", r.int(0, n_materials - 1));
        match shape {
            "sphere" => {
                let _ = writeln!(t, "level = {}", r.int(0, 4));
            }
            "uv_sphere" => {
                let _ = writeln!(t, "slices = {}\nstacks = {}", r.int(3, 24), r.int(2, 12));
            }
            "plane" => {
                let _ = writeln!(t, "cells = {}", r.int(1, 6));
            }
            "torus" => {
                let _ = writeln!(
                    t,
                    "major = {:.3}\nminor = {:.3}\nslices = {}\nrings = {}",
                    r.range(0.5, 1.5),
                    r.range(0.05, 0.5),
                    r.int(3, 24),
                    r.int(3, 12)
                );
            }
            "teapot" => {
                let _ = writeln!(t, "resolution = {}\nscale = 0.3", r.int(1, 4));
            }
            _ => {}
        }
        // Analytic spheres for the ray tracers; they need a uniform scale.
        let analytic = matches!(shape, "sphere" | "uv_sphere") && r.chance(0.5);
        if analytic {
            let _ = writeln!(t, "analytic = true");
        }
        let _ = writeln!(t, "translate = {}", r.vec3(1.5));
        if r.chance(0.5) {
            let _ = writeln!(t, "rotate = {}", r.vec3(180.0));
        }
        if r.chance(0.3) && shape != "teapot" {
            let _ = writeln!(
                t,
                "scale = {}",
                if !analytic && r.chance(0.5) {
                    "[1.0, -0.5, 2.0]".to_owned()
                } else {
                    format!("{:.3}", r.range(0.2, 2.0))
                }
            );
        }
        if r.chance(0.2) {
            let _ =
                writeln!(t, "shading = \"{}\"", r.pick(&["wireframe", "ambient", "flat", "gouraud", "phong", "mixed"]));
        }
    }
    let (w, h) =
        if matches!(backend, Backend::Raster) { (r.int(8, 200), r.int(8, 200)) } else { (r.int(4, 48), r.int(4, 48)) };
    let _ = writeln!(
        t,
        "\n[render]\nwidth = {w}\nheight = {h}\nshading = \"{}\"\nflat_normal = \"{}\"\ncull = {}\nbackground = {}",
        r.pick(&["wireframe", "ambient", "flat", "gouraud", "phong", "mixed"]),
        r.pick(&["face", "provoking"]),
        r.chance(0.3),
        r.color(0.3)
    );
    (t, backend)
}

/// This process's resident set in KiB (Linux), or 0 where /proc is not there.
fn rss_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap_or(0)
}

fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

#[test]
fn random_valid_scenes_render_without_panic_or_nan_and_memory_stays_flat() {
    let n = env_u64("ILLUM_SOAK_N", 20);
    let first = env_u64("ILLUM_SOAK_SEED", 1);
    let dir = std::env::var_os("ILLUM_SOAK_DIR").map(PathBuf::from);
    let mut rss = Vec::new();
    for seed in first..first + n {
        let (text, backend) = random_scene(seed);
        let (scene, _) = illum_scene::load_str(&text, &format!("soak-{seed}.toml"), None)
            .unwrap_or_else(|e| panic!("seed {seed}: the generator wrote an invalid scene: {e}\n{text}"));
        if let Some(dir) = &dir {
            std::fs::write(dir.join(format!("{seed:04}.toml")), &text).unwrap();
            std::fs::write(dir.join(format!("{seed:04}.args")), backend.args()).unwrap();
        }
        let image = backend.render(&scene);
        assert_eq!((image.width, image.height), (scene.render.width, scene.render.height), "seed {seed}");
        if let Some((k, c)) = image.pixels.iter().enumerate().find(|(_, c)| !c.to_array().iter().all(|x| x.is_finite()))
        {
            let (x, y) = (k as u32 % image.width, k as u32 / image.width);
            panic!("seed {seed} ({backend:?}): pixel ({x}, {y}) is {c:?}\n{text}");
        }
        rss.push(rss_kib());
    }
    // Flat memory: after the first quarter (allocator warm-up, rayon's pool), the resident set
    // grows by less than 64 MiB however many scenes follow. A leak of one image per scene
    // would pass that within a few hundred scenes of soak.sh.
    let warm = rss[rss.len() / 4..].first().copied().unwrap_or(0);
    let last = rss.iter().skip(rss.len() / 4).copied().max().unwrap_or(0);
    eprintln!("soak: {n} scenes from seed {first}; resident set {warm} KiB after a quarter, at most {last} KiB after");
    assert!(last <= warm + 64 * 1024, "resident set grew from {warm} KiB to {last} KiB");
}
