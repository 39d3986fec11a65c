//! Flat shading in the ray tracer is the rasterizer's: one colour per face from the local model,
//! lit at the face's shading point (the centroid with the face normal, or with
//! `flat_normal = "provoking"` the last corner with its vertex normal), not at each hit.
//!
//! Regression (issue 21): Whitted lit each hit with the face normal but at the hit point, so a
//! flat face under a near light or with a highlight had a gradient of colours, where the
//! rasterizer draws one.

use illum_raster::Rasterizer;
use illum_raytrace::Whitted;
use illum_scene::{NoProgress, Renderer, Scene};
use illum_trace::{CameraRays, Geometry};

const SIZE: u32 = 96;

/// A flat-shaded lecture sphere of 4 · 4² triangles, shiny, under a point light close to it
/// (so that l and the highlight change across each face), with ambient light.
fn scene(flat_normal: &str) -> Scene {
    let text = format!(
        r#"
[camera]
eye = [0, 0, 4]
target = [0, 0, 0]
fov = 40

[lighting]
model = "phong"
ambient = 0.2

[[light]]
type = "point"
position = [1.2, 1.5, 1.8]

[material.shiny]
k_d = [0.7, 0.3, 0.2]
k_s = 0.6
shininess = 12

[[object]]
shape = "sphere"
level = 2
material = "shiny"
shading = "flat"

[render]
width = {SIZE}
height = {SIZE}
flat_normal = "{flat_normal}"
"#
    );
    let (scene, warnings) = illum_scene::load_str(&text, "flat.toml", None).expect("the scene loads");
    assert!(warnings.is_empty(), "{warnings:?}");
    scene
}

/// The local model alone: no reflected rays, no shadow rays, no area lights.
fn local_only() -> Whitted {
    Whitted { max_depth: 0, shadows: false, area_light_samples: 0, ..Whitted::default() }
}

/// Pixels whose ray and its eight neighbours' (through the pixel centres) meet the same
/// triangle: inside a face, away from the edges, where both renderers cover the whole pixel.
fn face_interiors(scene: &Scene) -> Vec<(u32, u32)> {
    let geometry = Geometry::new(scene);
    let rays = CameraRays::new(&scene.camera, SIZE, SIZE);
    let tri = |x: u32, y: u32| geometry.intersect(&rays.ray(x as f32 + 0.5, y as f32 + 0.5)).map(|h| h.triangle);
    let mut inside = Vec::new();
    for y in 1..SIZE - 1 {
        for x in 1..SIZE - 1 {
            let t = tri(x, y);
            if t.is_some() && (0..9).all(|k| tri(x + k % 3 - 1, y + k / 3 - 1) == t) {
                inside.push((x, y));
            }
        }
    }
    inside
}

#[test]
fn a_flat_face_ray_traced_is_the_rasterizers_colour_within_one_step() {
    for flat_normal in ["face", "provoking"] {
        let scene = scene(flat_normal);
        let raster = Rasterizer.render(&scene, &NoProgress);
        let traced = local_only().render(&scene, &NoProgress);
        let inside = face_interiors(&scene);
        assert!(inside.len() > 1000, "{} pixels inside faces", inside.len());
        let mut worst = 0.0f32;
        for &(x, y) in &inside {
            let (r, t) = (raster.get(x, y).to_array(), traced.get(x, y).to_array());
            for (a, b) in r.into_iter().zip(t) {
                // The rasterizer's framebuffer holds 8 bits: its colour is within half a step
                // of the exact one; the tracer's is not rounded.
                worst = worst.max((a - b.clamp(0.0, 1.0)).abs());
            }
        }
        assert!(worst <= 1.0 / 255.0, "flat_normal = {flat_normal}: a face pixel differs by {worst}");
    }
}
