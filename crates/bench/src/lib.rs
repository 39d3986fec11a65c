//! illum-bench: scenes and measuring helpers shared by the benchmarks in `benches/`.
//!
//! The benchmark scenes reproduce bench/mesa/sphere_bench.c exactly (bench/README.md), so that
//! illum and Mesa's llvmpipe draw the same triangles with the same lights.
//!
//! ```
//! let scene = illum_bench::mesa_sphere_scene(2, 1, 64, 48);
//! assert_eq!(scene.lights.len(), 1);
//! assert_eq!(scene.n_triangles(), 64);
//! ```

use illum_core::{Color, Vec3, Vec4};
use illum_lighting::{Light, LightingModel};
use illum_scene::Scene;

/// Light directions of sphere_bench.c, light 0 first.
pub const LIGHT_XYZ: [[f32; 3]; 8] = [
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
    [1.0, -1.0, 1.0],
    [-1.0, -1.0, 1.0],
    [0.0, 0.0, 1.0],
    [1.0, 0.0, 0.5],
    [-1.0, 0.0, 0.5],
    [0.0, 1.0, 0.5],
];

/// The lecture sphere at `level` with `n_lights` distant lights under the GL model, as
/// sphere_bench.c sets it up: light 0 white, lights 1-7 grey 0.25, no light ambient, global
/// ambient 0.2, material 0.2/0.05/0.05, 0.8/0.2/0.2, 0.6, shininess 40.
#[must_use]
pub fn mesa_sphere_scene(level: u32, n_lights: usize, width: u32, height: u32) -> Scene {
    let mut scene = Scene::lecture_sphere(level);
    scene.render.width = width;
    scene.render.height = height;
    scene.lighting = LightingModel::opengl();
    scene.lights = LIGHT_XYZ
        .iter()
        .take(n_lights.clamp(1, 8))
        .enumerate()
        .map(|(i, p)| {
            let c = if i == 0 { Color::WHITE } else { Color::splat(0.25) };
            // GL does not normalise a directional light's position; illuminate does (w = 0).
            Light { position: Vec4::new(p[0], p[1], p[2], 0.0), ..Light::distant(Vec3::from_array(*p), c) }
        })
        .collect();
    scene
}

/// CPU time of this process so far (all threads), in seconds, from /proc/self/stat (Linux);
/// `None` where that is not available.
#[must_use]
pub fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which is in parentheses and may hold spaces).
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    // USER_HZ is 100 on every Linux configuration that matters here.
    Some((utime + stime) / 100.0)
}
