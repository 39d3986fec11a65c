//! The Whitted ray tracer against the rasterizer, across thread counts, and on bad input.

mod common;

use std::path::Path;

use common::{add, clear, emitter, ortho_scene, quad};
use illum_core::{Color, Image, Mat4, Mesh, Vec3, shapes};
use illum_lighting::{Light, Material};
use illum_raster::Rasterizer;
use illum_raytrace::{OptionsError, Whitted};
use illum_scene::{NoProgress, Renderer, Scene};
use illum_trace::{Fresnel, Geometry};

fn scene_file(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes").join(name);
    illum_scene::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Pixels whose 3×3 neighbourhood is covered (not background) in both images: silhouettes
/// are where a ray and a rasterizer's coverage rule may disagree by a pixel.
fn interior(a: &Image, b: &Image, background: Color) -> Vec<(u32, u32)> {
    let covered = |img: &Image, x: u32, y: u32| img.get(x, y) != background;
    let mut out = Vec::new();
    for y in 1..a.height - 1 {
        for x in 1..a.width - 1 {
            let all = (y - 1..=y + 1).all(|j| (x - 1..=x + 1).all(|i| covered(a, i, j) && covered(b, i, j)));
            if all {
                out.push((x, y));
            }
        }
    }
    out
}

#[test]
fn at_depth_0_without_shadows_whitted_is_the_rasterizers_phong_shading() {
    let whitted = Whitted { max_depth: 0, shadows: false, area_light_samples: 0, ..Whitted::default() };
    for name in ["05_phong_specular.toml", "09_spotlight.toml", "10_two_sided.toml"] {
        let mut scene = scene_file(name);
        scene.render.width = 80;
        scene.render.height = 60;
        scene.render.shading = illum_scene::ShadingMode::Phong;
        for o in &mut scene.objects {
            o.shading = None;
        }
        let raster = Rasterizer.render(&scene, &NoProgress);
        let traced = whitted.render(&scene, &NoProgress);
        let pixels = interior(&raster, &traced, scene.render.background);
        assert!(pixels.len() > 600, "{name}: only {} interior pixels", pixels.len());
        let mut worst = 0.0f32;
        for &(x, y) in &pixels {
            let (r, t) = (raster.get(x, y).clamp01(), traced.get(x, y).clamp01());
            worst = worst.max((r.r - t.r).abs()).max((r.g - t.g).abs()).max((r.b - t.b).abs());
        }
        assert!(worst <= 1.0 / 255.0, "{name}: largest difference {worst} over {} pixels", pixels.len());
    }
}

/// Mirror, glass and a lamp over a floor, with a point light: every kind of ray.
fn busy_scene(size: u32) -> Scene {
    let mut scene = ortho_scene(Vec3::new(0.5, 3.0, 5.0), Vec3::ZERO, Vec3::Y, 4.0, size, size);
    scene.camera.projection = illum_scene::Projection::Perspective { fov_y: 0.9 };
    scene.lighting.ambient = Color::splat(0.1);
    let floor = quad(
        Vec3::new(-4.0, -1.0, 4.0),
        Vec3::new(4.0, -1.0, 4.0),
        Vec3::new(4.0, -1.0, -4.0),
        Vec3::new(-4.0, -1.0, -4.0),
    );
    add(
        &mut scene,
        "floor",
        floor,
        Mat4::IDENTITY,
        Material { k_s: Color::splat(0.3), shininess: 20.0, ..Material::default() },
    );
    let sphere = shapes::tetra_sphere(3);
    let chrome = Material { mirror: Color::splat(0.8), k_d: Color::splat(0.1), ..Material::default() };
    add(&mut scene, "chrome", sphere.clone(), Mat4::from_translation(Vec3::new(-1.1, 0.0, 0.0)), chrome);
    let glass = Material { fresnel: true, ..clear(0.1, 0.9, 1.5) };
    add(&mut scene, "glass", sphere, Mat4::from_translation(Vec3::new(1.1, 0.0, 0.5)), glass);
    let lamp = quad(
        Vec3::new(-0.5, 2.5, -0.5),
        Vec3::new(0.5, 2.5, -0.5),
        Vec3::new(0.5, 2.5, 0.5),
        Vec3::new(-0.5, 2.5, 0.5),
    );
    add(&mut scene, "lamp", lamp, Mat4::IDENTITY, emitter(Color::splat(4.0)));
    scene.lights.push(Light::point(Vec3::new(2.0, 4.0, 3.0), Color::splat(0.7)));
    scene
}

#[test]
fn the_image_is_the_same_on_any_number_of_threads() {
    let scene = busy_scene(40);
    let whitted = Whitted { samples_per_side: 2, area_light_samples: 4, ..Whitted::default() };
    let render = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a pool");
        pool.install(|| whitted.render(&scene, &NoProgress))
    };
    let one = render(1);
    assert!(one.is_finite());
    assert!(one.pixels.iter().any(|c| c.r > 0.5), "something is lit");
    for threads in [2, 3] {
        assert!(render(threads) == one, "{threads} threads");
    }
}

#[test]
fn area_lights_cast_soft_shadows_and_match_a_point_light_from_afar() {
    // A floor under a square lamp with a small blocker between: with area lights the shadow has
    // grey levels between full shadow and full light; a point light at the lamp's centre casts a
    // hard one.
    let mut scene = busy_scene(48);
    scene.objects.retain(|o| o.name == "floor" || o.name == "lamp");
    scene.lights.clear();
    scene.lighting.ambient = Color::BLACK;
    let blocker = quad(
        Vec3::new(-0.3, 1.0, 0.3),
        Vec3::new(0.3, 1.0, 0.3),
        Vec3::new(0.3, 1.0, -0.3),
        Vec3::new(-0.3, 1.0, -0.3),
    );
    add(&mut scene, "blocker", blocker, Mat4::IDENTITY, emitter(Color::BLACK));
    let soft = Whitted { area_light_samples: 64, ..Whitted::default() }.render(&scene, &NoProgress);
    // Grey levels of the floor, in twentieths of its brightest pixel (the lamp itself is brighter).
    let levels = |img: &Image| {
        let floor: Vec<f32> = img.pixels.iter().map(|c| c.r).filter(|&r| r < 1.0).collect();
        let top = floor.iter().copied().fold(0.0, f32::max);
        let mut v: Vec<u32> = floor.iter().map(|&r| (r / top * 20.0) as u32).collect();
        v.sort_unstable();
        v.dedup();
        v.len()
    };
    assert!(levels(&soft) >= 12, "a penumbra: {} levels", levels(&soft));
    assert!(soft.is_finite());
    // The lamp shrunk to its centre: a Lambertian lamp of radiance L_e and area A sends the
    // intensity L_e A cos θ_e, which in the local model's terms (k_d L_d (l·n)/d², against the
    // reflected radiance k_d/π · E) is a spotlight down −y with a 90° cone, exponent 1 and
    // L_d = L_e A / π. Its shadow is hard: the floor is lit or dark.
    let mut hard = scene.clone();
    let m = hard.objects.iter().find(|o| o.name == "lamp").expect("the lamp").material;
    hard.materials[m].material.emission = Color::BLACK;
    let lamp = Color::splat(4.0 / std::f32::consts::PI);
    let mut light = Light::spot(Vec3::new(0.0, 2.5, 0.0), -Vec3::Y, 90f32.to_radians(), 1.0, lamp);
    light.attenuation = illum_lighting::Attenuation::INVERSE_SQUARE;
    hard.lights.push(light);
    let hard = Whitted { area_light_samples: 0, ..Whitted::default() }.render(&hard, &NoProgress);
    let dark = hard.pixels.iter().filter(|c| c.r == 0.0).count();
    assert!(dark > 40, "an umbra of {dark} pixels");
    // Away from the shadow, the two agree on the floor's brightness (the sampled lamp is
    // close to its centre's point light when it is small against the distance).
    let (x, y) = (2, 46);
    let (s, h) = (soft.get(x, y).r, hard.get(x, y).r);
    assert!(h > 0.0 && (s - h).abs() < 0.05 * h, "soft {s}, hard {h}");
}

#[test]
fn degenerate_input_gives_finite_pixels_and_no_panic() {
    let mut scene = busy_scene(24);
    // NaN and infinite vertices, zero-area triangles (some emissive), out-of-range indices.
    let bad = Mesh {
        positions: vec![Vec3::splat(f32::NAN), Vec3::X, Vec3::Y, Vec3::splat(f32::INFINITY), Vec3::ZERO],
        normals: vec![Vec3::ZERO; 5],
        colors: None,
        triangles: vec![[0, 1, 2], [1, 2, 3], [4, 4, 1], [1, 1, 1], [1, 2, 4]],
    };
    add(&mut scene, "bad", bad, Mat4::IDENTITY, emitter(Color::splat(2.0)));
    let line = Mesh {
        positions: vec![Vec3::ZERO, Vec3::X, 2.0 * Vec3::X],
        normals: Vec::new(),
        colors: None,
        triangles: vec![[0, 1, 2]],
    };
    add(&mut scene, "zero-area lamp", line, Mat4::IDENTITY, emitter(Color::splat(5.0)));
    // Glass with an index of refraction of zero, negative and NaN; a singular transform.
    for ior in [0.0, -1.5, f32::NAN] {
        add(&mut scene, "bad glass", shapes::tetra_sphere(1), Mat4::from_translation(Vec3::Y), clear(0.2, 0.8, ior));
    }
    add(&mut scene, "flattened", shapes::cube(), Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0)), Material::default());
    // A point light on a surface, and one at infinity in a zero direction.
    scene.lights.push(Light::point(Vec3::new(0.0, -1.0, 0.0), Color::WHITE));
    scene.lights.push(Light { position: Vec3::ZERO.extend(0.0), ..Light::distant(Vec3::Y, Color::WHITE) });
    let whitted = Whitted { samples_per_side: 2, ..Whitted::default() };
    let image = whitted.render(&scene, &NoProgress);
    assert!(image.is_finite());
    assert!(Geometry::new(&scene).build_stats().n_excluded() >= 4);
    // A camera looking at its own eye position sees only background.
    let mut blind = scene.clone();
    blind.camera.target = blind.camera.eye;
    let image = whitted.render(&blind, &NoProgress);
    assert!(image.pixels.iter().all(|&c| c == blind.render.background));
    // An emission of infinity is dropped from the pixel rather than written.
    let mut hot = scene;
    let lamp = hot.objects.iter().position(|o| o.name == "lamp").expect("the lamp");
    let m = hot.objects[lamp].material;
    hot.materials[m].material.emission = Color::splat(f32::INFINITY);
    assert!(whitted.render(&hot, &NoProgress).is_finite());
}

#[test]
fn options_out_of_range_are_errors_to_check_and_clamped_by_render() {
    let ok = Whitted::default();
    assert_eq!(ok.check(), Ok(()));
    let deep = Whitted { max_depth: 1000, ..ok };
    assert_eq!(deep.check(), Err(OptionsError::Depth { value: 1000, max: 64 }));
    assert_eq!(deep.clamped().max_depth, 64);
    let none = Whitted { samples_per_side: 0, ..ok };
    assert!(matches!(none.check(), Err(OptionsError::SamplesPerSide { value: 0, .. })));
    assert_eq!(none.clamped().samples_per_side, 1);
    let nan = Whitted { min_contribution: f32::NAN, ..ok };
    assert!(matches!(nan.check(), Err(OptionsError::MinContribution { .. })));
    assert_eq!(nan.clamped().min_contribution, 0.0);
    assert!(Whitted { area_light_samples: 1 << 20, ..ok }.check().is_err());
    assert_eq!(OptionsError::Depth { value: 1000, max: 64 }.to_string(), "ray depth 1000 is out of range 0 ..= 64");
    // Rendering with clamped options works.
    let mut scene = busy_scene(8);
    scene.render.width = 8;
    let image =
        Whitted { samples_per_side: 0, max_depth: 999, fresnel: Fresnel::Always, ..ok }.render(&scene, &NoProgress);
    assert!(image.is_finite());
}

/// scenes/15_cornell_box.toml's point light stands in for its lamp
/// (`lights_stand_in_for_emitters`): Whitted, which samples the lamp as an area light by
/// default, lights the box with the lamp alone, as the path tracer does; without area-light
/// samples it uses the point light, as the rasterizer does.
#[test]
fn whitted_with_area_light_samples_skips_the_lamps_stand_in() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/15_cornell_box.toml");
    let mut scene = illum_scene::load(&path).expect("the scene loads");
    (scene.render.width, scene.render.height) = (24, 24);
    assert_eq!(scene.lights.len(), 1);
    let mut lamp_only = scene.clone();
    lamp_only.lights.clear();
    let sampled = Whitted::default();
    assert!(sampled.area_light_samples > 0);
    let render = |w: &Whitted, s: &illum_scene::Scene| w.render(s, &illum_scene::NoProgress);
    assert!(render(&sampled, &scene) == render(&sampled, &lamp_only), "the stand-in lit the box twice");
    let unsampled = Whitted { area_light_samples: 0, ..Whitted::default() };
    assert!(render(&unsampled, &scene) != render(&unsampled, &lamp_only), "without samples the point light lights it");
}
