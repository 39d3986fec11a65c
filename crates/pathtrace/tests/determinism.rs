//! The path-traced image depends only on (scene, seed, samples): not on threads, tiles or how
//! the samples were split; and bad input gives finite pixels.

use std::path::Path;

use illum_core::{Color, Mat4, Mesh, Vec3, shapes};
use illum_lighting::{Light, Material};
use illum_pathtrace::{Accumulator, OptionsError, PathTracer, Region};
use illum_raytrace::Whitted;
use illum_scene::{NamedMaterial, NoProgress, Object, Renderer, Scene};
use illum_trace::Geometry;

fn scene_file(name: &str, width: u32, height: u32) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes").join(name);
    let mut scene = illum_scene::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    scene.render.width = width;
    scene.render.height = height;
    scene
}

/// The lecture's sphere with a mirror ball, a glass ball and a lamp added: every kind of bounce.
fn busy_scene() -> Scene {
    let mut scene = scene_file("07_light_types.toml", 24, 20);
    let mut add = |mesh: Mesh, transform: Mat4, material: Material| {
        scene.materials.push(NamedMaterial { name: "extra".into(), material });
        scene.objects.push(Object {
            name: "extra".into(),
            mesh: std::sync::Arc::new(mesh),
            transform,
            material: scene.materials.len() - 1,
            back_material: None,
            shading: None,
            color_material: None,
            analytic: None,
        });
    };
    let ball = shapes::tetra_sphere(2);
    add(
        ball.clone(),
        Mat4::from_translation(Vec3::new(0.8, 0.3, 0.5)) * Mat4::from_scale(Vec3::splat(0.4)),
        Material { mirror: Color::splat(0.7), k_d: Color::splat(0.2), ..Material::default() },
    );
    add(
        ball,
        Mat4::from_translation(Vec3::new(-0.8, 0.3, 0.5)) * Mat4::from_scale(Vec3::splat(0.4)),
        Material {
            transmittance: Color::splat(0.9),
            ior: 1.5,
            fresnel: true,
            k_d: Color::BLACK,
            ..Material::default()
        },
    );
    add(
        shapes::cube(),
        Mat4::from_translation(Vec3::new(0.0, 2.5, 0.0)) * Mat4::from_scale(Vec3::splat(0.3)),
        Material { emission: Color::splat(6.0), ..Material::default() },
    );
    scene
}

#[test]
fn threads_tiles_and_sample_ranges_do_not_change_a_bit() {
    let scene = busy_scene();
    let pt = PathTracer { spp: 6, seed: 42, ..PathTracer::default() };
    let geometry = Geometry::new(&scene);
    let (w, h) = (scene.render.width, scene.render.height);
    let run = |threads: usize, region: Region, samples: std::ops::Range<u32>| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a pool");
        pool.install(|| pt.accumulate(&scene, &geometry, region, samples, &NoProgress).0)
    };
    let whole = run(1, Region::full(w, h), 0..6);
    let image = whole.to_image(Color::BLACK);
    assert!(image.is_finite() && image.pixels.iter().any(|c| c.r > 0.1));
    assert_eq!(image, pt.render(&scene, &NoProgress), "render is accumulate over the whole image");
    for threads in [2, 3] {
        assert!(run(threads, Region::full(w, h), 0..6) == whole, "{threads} threads");
    }
    // Five tiles, each in two sample ranges, merged in a scrambled order.
    let mut merged = Accumulator::new(w, h);
    for i in [3, 0, 4, 1, 2] {
        let tile = Region::tile(w, h, i, 5).expect("i < 5");
        for samples in [4..6, 0..4] {
            merged.merge(&run(2, tile, samples)).expect("one size");
        }
    }
    assert!(merged == whole, "merged tiles and ranges equal one run");
    // Another seed gives another image.
    let other = PathTracer { seed: 43, ..pt }.render(&scene, &NoProgress);
    assert!(other != image);
}

#[test]
fn with_one_bounce_the_path_tracer_sees_what_whitted_sees_on_diffuse_surfaces() {
    // Point, spot and distant lights on Lambertian surfaces, no ambient light: the local model's
    // diffuse term k_d L_d (l·n)·attenuation·spot with shadows is the rendering equation's direct
    // light for the path tracer's reading of point lights (E = π L_d …). Compared as 4×4 block
    // means of antialiased images (both average over the pixel's area), since the spot cone's
    // edge and the shadows' edges are sharp.
    let mut scene = scene_file("07_light_types.toml", 48, 40);
    scene.lighting.ambient = Color::BLACK;
    for m in &mut scene.materials {
        m.material.k_s = Color::BLACK;
        m.material.k_a = Color::BLACK;
    }
    for l in &mut scene.lights {
        l.ambient = Color::BLACK;
    }
    let whitted = Whitted { max_depth: 0, samples_per_side: 4, ..Whitted::default() }.render(&scene, &NoProgress);
    let path = PathTracer { spp: 16, max_depth: 1, ..PathTracer::default() }.render(&scene, &NoProgress);
    let (mut compared, mut total) = (0, 0.0);
    for by in 0..10 {
        for bx in 0..12 {
            let mean = |img: &illum_core::Image| {
                let mut s = 0.0;
                for y in 0..4 {
                    for x in 0..4 {
                        s += img.get(bx * 4 + x, by * 4 + y).mean();
                    }
                }
                s / 16.0
            };
            let (a, b) = (mean(&whitted), mean(&path));
            if a > 0.05 {
                compared += 1;
                total += (a - b).abs() / a;
            }
        }
    }
    assert!(compared > 40, "{compared} lit blocks");
    let mean_error = total / compared as f32;
    assert!(mean_error < 0.015, "mean relative error of block means {mean_error}");
}

#[test]
fn degenerate_input_gives_finite_pixels() {
    let mut scene = busy_scene();
    let bad = Mesh {
        positions: vec![Vec3::splat(f32::NAN), Vec3::X, Vec3::Y, Vec3::splat(f32::INFINITY), Vec3::ZERO],
        normals: vec![Vec3::ZERO; 5],
        colors: None,
        triangles: vec![[0, 1, 2], [1, 2, 3], [4, 4, 1], [1, 2, 4], [0, 0, 0]],
    };
    let hot = Material {
        emission: Color::splat(3.0),
        ior: -1.0,
        transmittance: Color::splat(0.5),
        shininess: f32::NAN,
        ..Material::default()
    };
    scene.materials.push(NamedMaterial { name: "bad".into(), material: hot });
    scene.objects.push(Object {
        name: "bad".into(),
        mesh: std::sync::Arc::new(bad),
        transform: Mat4::IDENTITY,
        material: scene.materials.len() - 1,
        back_material: None,
        shading: None,
        color_material: None,
        analytic: None,
    });
    scene.lights.push(Light::point(Vec3::ZERO, Color::splat(f32::MAX)));
    scene.lights.push(Light { position: Vec3::ZERO.extend(0.0), ..Light::distant(Vec3::Y, Color::WHITE) });
    let image = PathTracer { spp: 2, ..PathTracer::default() }.render(&scene, &NoProgress);
    assert!(image.is_finite());
    let mut blind = scene;
    blind.camera.target = blind.camera.eye;
    let image = PathTracer { spp: 2, ..PathTracer::default() }.render(&blind, &NoProgress);
    assert!(image.is_finite());
}

#[test]
fn options_out_of_range_are_errors_to_check_and_clamped_by_render() {
    assert_eq!(PathTracer::default().check(), Ok(()));
    let none = PathTracer { spp: 0, ..PathTracer::default() };
    assert_eq!(none.check(), Err(OptionsError::Spp { value: 0, max: 1 << 24 }));
    assert_eq!(none.clamped().spp, 1);
    let deep = PathTracer { max_depth: 5000, ..PathTracer::default() };
    assert_eq!(deep.check(), Err(OptionsError::Depth { value: 5000, max: 1024 }));
    assert_eq!(deep.clamped().max_depth, 1024);
    assert_eq!(OptionsError::Spp { value: 0, max: 8 }.to_string(), "0 samples per pixel is out of range 1 ..= 8");
    let mut scene = busy_scene();
    scene.render.width = 4;
    scene.render.height = 4;
    assert!(none.render(&scene, &NoProgress).is_finite());
}

#[test]
fn every_example_scene_renders_finite_with_both_ray_tracers() {
    // A smoke test over scenes/: tiny images, few samples; nothing may panic or come out NaN.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .expect("scenes/")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 10, "{names:?}");
    for path in names {
        let mut scene = illum_scene::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        scene.render.width = 12;
        scene.render.height = 9;
        let whitted = Whitted { area_light_samples: 2, ..Whitted::default() }.render(&scene, &NoProgress);
        assert!(whitted.is_finite(), "{}: Whitted", path.display());
        let path_traced = PathTracer { spp: 2, ..PathTracer::default() }.render(&scene, &NoProgress);
        assert!(path_traced.is_finite(), "{}: path tracer", path.display());
    }
}
