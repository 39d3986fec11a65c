//! The Cornell box path traced by illum against Mitsuba 3 on the same scene description.
//!
//! tests/data/cornell/ holds the scene (written from Cornell's measured data by
//! scripts/cornell-box.py) and Mitsuba 3.9's image of it (scalar_rgb, `path` integrator, box
//! filter, 32x32 at 65,536 samples per pixel, by scripts/mitsuba-cornell.py), converged far
//! below the tolerance. illum renders the same 32x32 image at 192 samples per pixel; the 16
//! block means of 8x8 pixels must agree within 2 % on average (the criterion), each
//! within 8 % and each channel of each within 10 % (the block holding the ceiling's corner, lit
//! only indirectly, is the noisiest: over seeds 0 to 5 the mean error was 0.5-1.0 % and the
//! worst block 1.5-6 %).

use std::path::{Path, PathBuf};

use illum_core::{Color, Image, Vec3};
use illum_pathtrace::PathTracer;
use illum_raytrace::{CameraRays, Geometry};
use illum_scene::{NoProgress, Renderer};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/cornell").join(name)
}

fn read_exr(path: &Path) -> Image {
    let image = exr::prelude::read_first_rgba_layer_from_file(
        path,
        |resolution, _| Image::new(resolution.width() as u32, resolution.height() as u32, Color::BLACK),
        |image: &mut Image, pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            image.set(pos.x() as u32, pos.y() as u32, Color::new(r, g, b))
        },
    )
    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    image.layer_data.channel_data.pixels
}

/// Means of the 8x8 blocks, per channel.
fn block_means(image: &Image) -> Vec<Color> {
    let mut out = Vec::new();
    for by in 0..image.height / 8 {
        for bx in 0..image.width / 8 {
            let mut sum = Color::BLACK;
            for y in 0..8 {
                for x in 0..8 {
                    sum += image.get(bx * 8 + x, by * 8 + y);
                }
            }
            out.push(sum * (1.0 / 64.0));
        }
    }
    out
}

#[test]
fn the_cornell_box_matches_mitsuba_within_2_percent_in_8x8_block_means() {
    let (scene, warnings) = illum_scene::load_with_warnings(&data("cornell.toml")).expect("the scene loads");
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!((scene.render.width, scene.render.height), (32, 32));
    let reference = read_exr(&data("mitsuba-32x32.exr"));
    assert_eq!((reference.width, reference.height), (32, 32));
    let image = PathTracer { spp: 192, seed: 7, ..PathTracer::default() }.render(&scene, &NoProgress);
    let (ours, theirs) = (block_means(&image), block_means(&reference));
    let mut errors = Vec::new();
    for (a, b) in ours.iter().zip(&theirs) {
        // The relative error of the block's mean over the three channels, and of each channel.
        errors.push((a.mean() - b.mean()).abs() / b.mean());
        for (x, y) in a.to_array().into_iter().zip(b.to_array()) {
            assert!((x - y).abs() <= 0.1 * y, "block {a:?} against Mitsuba's {b:?}");
        }
    }
    let mean_error = errors.iter().sum::<f32>() / errors.len() as f32;
    let worst = errors.iter().copied().fold(0.0, f32::max);
    assert!(mean_error < 0.02, "mean relative error {mean_error} (worst block {worst})");
    assert!(worst < 0.08, "worst block {worst}");
}

/// Direct light from the lamp (radiance `le`, the rectangle 213 ≤ x ≤ 343, 227 ≤ z ≤ 332 in
/// y = 548, facing down) reflected by a Lambertian point `p` (normal `n`, reflectance `k_d`):
/// k_d/π ∫ L_e cos θ cos θ_e / d² dA by the midpoint rule on 200 × 200 cells.
fn direct_light(p: Vec3, n: Vec3, k_d: Color, le: Color) -> Color {
    let (cells, mut e) = (200, 0.0f64);
    for i in 0..cells {
        for j in 0..cells {
            let q = Vec3::new(
                213.0 + 130.0 * (i as f32 + 0.5) / cells as f32,
                548.0,
                227.0 + 105.0 * (j as f32 + 0.5) / cells as f32,
            );
            let d = q - p;
            let w = d.normalize();
            e += f64::from(w.dot(n).max(0.0) * w.y.max(0.0) / d.length_squared());
        }
    }
    k_d * le * ((e * 130.0 * 105.0 / f64::from(cells * cells)) as f32 / std::f32::consts::PI)
}

#[test]
fn direct_light_on_the_walls_matches_the_closed_form() {
    // One bounce: the lamp's light on the walls, against quadrature at the pixels' centres.
    // Regression: shadow rays leaving the green wall (in x = 0, with y and z in the hundreds)
    // found the wall itself at t = -0.0, and the wall came out 19 % dark.
    let (scene, _) = illum_scene::load_with_warnings(&data("cornell.toml")).expect("the scene loads");
    let image = PathTracer { spp: 512, max_depth: 1, ..PathTracer::default() }.render(&scene, &NoProgress);
    let geometry = Geometry::new(&scene);
    let rays = CameraRays::new(&scene.camera, 32, 32);
    let lamp = Color::new(17.1977, 11.4752, 3.06251);
    // Green wall (x = 0) at two heights, the back wall, the red wall.
    for (x, y) in [(29, 18), (27, 15), (16, 12), (10, 10), (2, 16)] {
        let hit = geometry.intersect(&rays.ray(x as f32 + 0.5, y as f32 + 0.5)).expect("a wall");
        let expect = direct_light(hit.point, hit.shading_normal, hit.material.k_d, lamp);
        let got = image.get(x, y);
        assert!(
            (got.mean() - expect.mean()).abs() < 0.03 * expect.mean(),
            "pixel ({x}, {y}) at {}: {got:?}, closed form {expect:?}",
            hit.point
        );
    }
}
