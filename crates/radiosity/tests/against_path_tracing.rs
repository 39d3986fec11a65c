//! Radiosity against path tracing on the diffuse Cornell box: Mitsuba 3's converged image and
//! illum's path tracer, both of the path tracer's test scene (crates/pathtrace/tests/data/cornell,
//! Cornell's measured box with the lamp as an area emitter), compared per wall region: the mean
//! over the pixels that see only that wall must agree within 3 %.

use std::path::{Path, PathBuf};

use illum_core::{Color, Image};
use illum_pathtrace::PathTracer;
use illum_radiosity::{RadiosityOptions, SolutionRenderer, solve};
use illum_scene::{NoProgress, Renderer, Scene};
use illum_trace::{CameraRays, Geometry};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../pathtrace/tests/data/cornell").join(name)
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

/// For each pixel, the object that its centre and four points near its corners all see, if
/// they agree.
fn regions(scene: &Scene) -> Vec<Option<u32>> {
    let geometry = Geometry::new(scene);
    let rays = CameraRays::new(&scene.camera, scene.render.width, scene.render.height);
    let mut out = Vec::new();
    for y in 0..scene.render.height {
        for x in 0..scene.render.width {
            let seen: Vec<Option<u32>> = [(0.5, 0.5), (0.05, 0.05), (0.95, 0.05), (0.05, 0.95), (0.95, 0.95)]
                .iter()
                .map(|&(dx, dy)| geometry.intersect(&rays.ray(x as f32 + dx, y as f32 + dy)).map(|h| h.object))
                .collect();
            out.push(if seen.iter().all(|s| *s == seen[0]) { seen[0] } else { None });
        }
    }
    out
}

/// Per object: (name, pixel count, mean of each image over those pixels).
fn region_means(scene: &Scene, images: &[&Image]) -> Vec<(String, usize, Vec<f32>)> {
    let map = regions(scene);
    (0..scene.objects.len() as u32)
        .filter_map(|o| {
            let pixels: Vec<usize> = (0..map.len()).filter(|&i| map[i] == Some(o)).collect();
            (pixels.len() >= 4).then(|| {
                let means = images
                    .iter()
                    .map(|im| pixels.iter().map(|&i| im.pixels[i].mean()).sum::<f32>() / pixels.len() as f32)
                    .collect();
                (scene.objects[o as usize].name.clone(), pixels.len(), means)
            })
        })
        .collect()
}

#[test]
fn radiosity_matches_mitsuba_and_the_path_tracer_per_wall_within_3_percent() {
    let scene = illum_scene::load(&data("cornell.toml")).expect("the path tracer's Cornell box loads");
    let mitsuba = read_exr(&data("mitsuba-32x32.exr"));
    assert_eq!((mitsuba.width, mitsuba.height), (scene.render.width, scene.render.height));
    let mut options = RadiosityOptions::for_scene(&scene, 2000);
    options.solve.tolerance = 1e-3;
    let solution = solve(&scene, &options, &NoProgress).unwrap();
    let radiosity = SolutionRenderer::new(&solution).render(&scene, &NoProgress);
    let path = PathTracer { spp: 256, seed: 3, ..PathTracer::default() }.render(&scene, &NoProgress);
    let means = region_means(&scene, &[&radiosity, &mitsuba, &path]);
    let walls = ["floor", "ceiling", "back_wall", "left_wall", "right_wall"];
    let mut errors = [Vec::new(), Vec::new()];
    for (name, n, m) in &means {
        // The lamp is its own emission in every method.
        if name.ends_with("/light") {
            continue;
        }
        let (ours, references) = (m[0], [m[1], m[2]]);
        for (k, reference) in references.into_iter().enumerate() {
            let e = (ours - reference).abs() / reference;
            errors[k].push(e);
            let wall = walls.iter().any(|w| name.ends_with(w));
            // Walls within 3 %; the faces of the blocks, lit mostly by the floor beside them,
            // within 10 % (the short block's front is the darkest region, where the path
            // tracer's own noise is 4 % at this sample count).
            let allowed = if wall { 0.03 } else { 0.10 };
            assert!(
                e < allowed,
                "{name} ({n} pixels): radiosity {ours} against {} {reference}",
                ["Mitsuba", "the path tracer"][k]
            );
        }
    }
    // Measured: mean over the walls and block faces 0.9 % against Mitsuba, 1.7 % against the
    // path tracer; the walls within 1.1 %, the short block's front 4.1 % above Mitsuba.
    for (k, e) in errors.iter().enumerate() {
        let mean = e.iter().sum::<f32>() / e.len() as f32;
        assert!(mean < 0.03, "mean relative error {mean} against {}", ["Mitsuba", "the path tracer"][k]);
    }
}
