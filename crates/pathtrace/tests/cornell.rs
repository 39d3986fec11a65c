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
//!
//! cornell-spheres.toml adds a perfect mirror ball and a Fresnel glass ball (analytic spheres)
//! and has its own Mitsuba image (`--scene cornell-spheres`, the same settings): the Dirac
//! lobes, refraction and the emitter sampling around them against an independent renderer,
//! by block means and by the pixels inside each ball.

use std::path::{Path, PathBuf};

use illum_core::{Color, Image, Vec3};
use illum_pathtrace::PathTracer;
use illum_scene::{NoProgress, Renderer};
use illum_trace::{CameraRays, Geometry};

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

/// Loads `name` from tests/data/cornell (a 32x32 scene, without warnings) and Mitsuba's image
/// of it, `reference`.
fn scene_and_reference(name: &str, reference: &str) -> (illum_scene::Scene, Image) {
    let (scene, warnings) = illum_scene::load_with_warnings(&data(name)).expect("the scene loads");
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!((scene.render.width, scene.render.height), (32, 32));
    let reference = read_exr(&data(reference));
    assert_eq!((reference.width, reference.height), (32, 32));
    (scene, reference)
}

/// Mean and worst relative error of the 8x8 block means of `image` against Mitsuba's
/// `reference`; panics where a channel of a block is off by more than `channel_tolerance` of
/// Mitsuba's value.
fn block_errors(image: &Image, reference: &Image, channel_tolerance: f32) -> (f32, f32) {
    let (ours, theirs) = (block_means(image), block_means(reference));
    let mut errors = Vec::new();
    for (i, (a, b)) in ours.iter().zip(&theirs).enumerate() {
        // The relative error of the block's mean over the three channels, and of each channel.
        errors.push((a.mean() - b.mean()).abs() / b.mean());
        for (x, y) in a.to_array().into_iter().zip(b.to_array()) {
            assert!((x - y).abs() <= channel_tolerance * y, "block {i}: {a:?} against Mitsuba's {b:?}");
        }
    }
    let mean_error = errors.iter().sum::<f32>() / errors.len() as f32;
    let worst = errors.iter().copied().fold(0.0, f32::max);
    (mean_error, worst)
}

/// The criterion: 8x8 block means within 2 % of Mitsuba's on average, each within 8 %
/// and each channel of each within 10 %.
fn assert_block_means_match(image: &Image, reference: &Image) {
    let (mean_error, worst) = block_errors(image, reference, 0.1);
    assert!(mean_error < 0.02, "mean relative error {mean_error} (worst block {worst})");
    assert!(worst < 0.08, "worst block {worst}");
}

#[test]
fn the_cornell_box_matches_mitsuba_within_2_percent_in_8x8_block_means() {
    let (scene, reference) = scene_and_reference("cornell.toml", "mitsuba-32x32.exr");
    let image = PathTracer { spp: 192, seed: 7, ..PathTracer::default() }.render(&scene, &NoProgress);
    assert_block_means_match(&image, &reference);
}

/// The relative L1 error Σ|ours − Mitsuba's| / Σ Mitsuba's (of the channel means) over the
/// pixels whose whole footprint (the rays through its four corners) sees the object named
/// `object`, and how many pixels those are.
fn object_error(scene: &illum_scene::Scene, image: &Image, reference: &Image, object: &str) -> (f32, usize) {
    let index = scene.objects.iter().position(|o| o.name == object).expect("the object is in the scene") as u32;
    let geometry = Geometry::new(scene);
    let rays = CameraRays::new(&scene.camera, image.width, image.height);
    let (mut diff, mut sum, mut n) = (0.0, 0.0, 0);
    for y in 0..image.height {
        for x in 0..image.width {
            let inside = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)].iter().all(|&(dx, dy)| {
                geometry.intersect(&rays.ray(x as f32 + dx, y as f32 + dy)).is_some_and(|h| h.object == index)
            });
            if inside {
                diff += (image.get(x, y).mean() - reference.get(x, y).mean()).abs();
                sum += reference.get(x, y).mean();
                n += 1;
            }
        }
    }
    (diff / sum, n)
}

#[test]
fn a_mirror_ball_and_a_glass_ball_in_the_box_match_mitsuba() {
    // cornell-spheres.toml: the box with a perfect mirror ball on the floor and a Fresnel glass
    // ball (ior 1.5) on the short block, analytic spheres; Mitsuba's `conductor` (reflectance
    // 1) and smooth `dielectric` (exact Fresnel, against illum's Schlick) at 65,536 spp.
    let (scene, reference) = scene_and_reference("cornell-spheres.toml", "mitsuba-spheres-32x32.exr");
    let image = PathTracer { spp: 2048, seed: 7, ..PathTracer::default() }.render(&scene, &NoProgress);
    // The whole image, as for the empty box: over seeds 0 to 7 the mean error was 0.6-1.3 %
    // and the worst block 2.1-5.9 % (caustics through the glass ball make it the noisier box).
    assert_block_means_match(&image, &reference);
    // Block means hardly see a ball of a few pixels, so the balls' own pixels are compared
    // too. Over seeds 0 to 7 the relative L1 error was 1.7-4.1 % on the mirror ball and
    // 1.8-5.2 % on the glass ball. Wrong optics fail: a mirror of reflectance 0.95 gave
    // 6.3-8.2 %, glass without Fresnel 9.5-11.6 %, glass of ior 1.3 12-14 % (ior 1.6, 4.4-7.8 %,
    // is within the noise of 14 pixels).
    let (mirror, n_mirror) = object_error(&scene, &image, &reference, "mirror ball");
    let (glass, n_glass) = object_error(&scene, &image, &reference, "glass ball");
    assert_eq!((n_mirror, n_glass), (32, 14), "pixels inside the balls");
    assert!(mirror < 0.055, "mirror ball: relative L1 error {mirror}");
    assert!(glass < 0.075, "glass ball: relative L1 error {glass}");
}

/// Direct light from the lamp (radiance `le`, the rectangle 213 ≤ x ≤ 343, 227 ≤ z ≤ 332 in
/// y = `lamp_y`, facing down) reflected by a Lambertian point `p` (normal `n`, reflectance
/// `k_d`): k_d/π ∫ L_e cos θ cos θ_e / d² dA by the midpoint rule on 200 × 200 cells.
fn direct_light(p: Vec3, n: Vec3, k_d: Color, le: Color, lamp_y: f32) -> Color {
    let (cells, mut e) = (200, 0.0f64);
    for i in 0..cells {
        for j in 0..cells {
            let q = Vec3::new(
                213.0 + 130.0 * (i as f32 + 0.5) / cells as f32,
                lamp_y,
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
        let expect = direct_light(hit.point, hit.shading_normal, hit.material.k_d, lamp, 548.0);
        let got = image.get(x, y);
        assert!(
            (got.mean() - expect.mean()).abs() < 0.03 * expect.mean(),
            "pixel ({x}, {y}) at {}: {got:?}, closed form {expect:?}",
            hit.point
        );
    }
}

/// The example scene scenes/15_cornell_box.toml, which README.md recommends with `--shading
/// path`: its point light stands in for the lamp in the local model (rasterizer, Whitted), and
/// `lights_stand_in_for_emitters = true` says so, so the path tracer lights the box with the
/// lamp alone, as the scene's comment says. Regression (issue 21): the path tracer sampled the
/// point light too, and the image came out 5-25 times too bright (floor mean (0.67, 0.57, 0.46)
/// against (0.12, 0.07, 0.02) without it, at 256 spp).
#[test]
fn the_example_cornell_box_is_path_traced_by_its_lamp_alone() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/15_cornell_box.toml");
    let (mut scene, warnings) = illum_scene::load_with_warnings(&path).expect("the scene loads");
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(scene.lights.len(), 1, "the rasterizer's stand-in for the lamp");
    (scene.render.width, scene.render.height) = (32, 32);
    // Exactly the image of the box without its point light.
    let tracer = PathTracer { spp: 8, seed: 3, ..PathTracer::default() };
    let mut lamp_only = scene.clone();
    lamp_only.lights.clear();
    let (image, expect) = (tracer.render(&scene, &NoProgress), tracer.render(&lamp_only, &NoProgress));
    assert!(image == expect, "the point light changed the path-traced image");
    // One bounce: the floor's direct light against the lamp's closed form at the pixels'
    // centres, over the floor's pixels that see the whole lamp (its corners and centre
    // unoccluded), within 2 % per channel in the mean (the point light added 4 to 20 times the
    // lamp's light here).
    let image = PathTracer { spp: 512, max_depth: 1, ..PathTracer::default() }.render(&scene, &NoProgress);
    let geometry = Geometry::new(&scene);
    let rays = CameraRays::new(&scene.camera, 32, 32);
    let lamp = Color::new(17.0, 11.8, 4.0);
    let lamp_points = [(213.0, 227.0), (343.0, 227.0), (213.0, 332.0), (343.0, 332.0), (278.0, 279.5)];
    let (mut got, mut expect, mut n) = (Color::BLACK, Color::BLACK, 0);
    for y in 20..32 {
        for x in 0..32 {
            let Some(hit) = geometry.intersect(&rays.ray(x as f32 + 0.5, y as f32 + 0.5)) else { continue };
            let sees_lamp =
                lamp_points.iter().all(|&(lx, lz)| !geometry.occluded(&hit.spawn_to(Vec3::new(lx, 548.7, lz))));
            // On the floor, and far enough from the walls that the whole pixel is floor.
            let inside = (60.0..500.0).contains(&hit.point.x) && hit.point.z > 30.0;
            if hit.point.y.abs() > 1e-3 || !inside || !sees_lamp {
                continue;
            }
            got += image.get(x, y);
            expect += direct_light(hit.point, hit.shading_normal, hit.material.k_d, lamp, 548.8);
            n += 1;
        }
    }
    assert!(n >= 20, "{n} floor pixels");
    let (got, expect) = (got * (1.0 / n as f32), expect * (1.0 / n as f32));
    for (g, e) in got.to_array().into_iter().zip(expect.to_array()) {
        assert!((g - e).abs() <= 0.02 * e, "floor mean over {n} pixels {got:?}, closed form {expect:?}");
    }
}
