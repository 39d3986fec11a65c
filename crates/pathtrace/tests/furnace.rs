//! Analytic tests of the path tracer: the white furnace, a lossless glass sphere that vanishes
//! in it, and the irradiance under a square lamp by its closed-form form factor.

use std::sync::Arc;

use illum_core::{Color, Image, Mat4, Mesh, Vec3, shapes};
use illum_lighting::{LightingModel, Material};
use illum_pathtrace::PathTracer;
use illum_scene::{
    Analytic, Camera, NamedMaterial, NoProgress, Object, Projection, RenderSettings, Renderer, Scene, ShadingMode,
};

fn object(scene: &mut Scene, mesh: Mesh, transform: Mat4, material: Material) {
    scene.materials.push(NamedMaterial { name: format!("m{}", scene.materials.len()), material });
    scene.objects.push(Object {
        name: format!("o{}", scene.objects.len()),
        mesh: Arc::new(mesh),
        transform,
        material: scene.materials.len() - 1,
        back_material: None,
        shading: None,
        color_material: None,
        analytic: None,
    });
}

fn empty_scene(camera: Camera, size: u32) -> Scene {
    Scene {
        camera,
        lights: Vec::new(),
        lighting: LightingModel { ambient: Color::BLACK, ..LightingModel::lecture_phong() },
        materials: Vec::new(),
        objects: Vec::new(),
        render: RenderSettings { width: size, height: size, shading: ShadingMode::Phong, ..RenderSettings::default() },
    }
}

/// The cube −1..1 with its faces turned inwards.
fn inward_cube() -> Mesh {
    let mut m = shapes::cube();
    m.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    m.normals.iter_mut().for_each(|n| *n = -*n);
    m
}

/// The mean of the whole image and the worst relative error of its 8×8 block means against `expect`.
fn block_errors(image: &Image, expect: f32) -> (f32, f32) {
    let mut worst = 0.0f32;
    for by in 0..image.height / 8 {
        for bx in 0..image.width / 8 {
            let mut sum = 0.0;
            for y in 0..8 {
                for x in 0..8 {
                    sum += image.get(bx * 8 + x, by * 8 + y).mean();
                }
            }
            worst = worst.max((sum / 64.0 - expect).abs() / expect);
        }
    }
    let mean = image.pixels.iter().map(|c| c.mean()).sum::<f32>() / image.pixels.len() as f32;
    (mean, worst)
}

fn furnace(rho: f32, emission: f32) -> Scene {
    let camera = Camera {
        eye: Vec3::new(0.1, -0.2, 0.3),
        target: Vec3::new(-0.4, 0.1, -1.0),
        up: Vec3::Y,
        projection: Projection::Perspective { fov_y: 80f32.to_radians() },
        near: 0.01,
        far: 10.0,
    };
    let mut scene = empty_scene(camera, 32);
    let wall = Material { k_d: Color::splat(rho), emission: Color::splat(emission), ..Material::default() };
    object(&mut scene, inward_cube(), Mat4::IDENTITY, wall);
    scene
}

/// L = E / (1 − ρ) over the image: its mean within 1 %, every 8×8 block mean within 4 %.
fn assert_glows_at_e_over_one_minus_rho(image: &Image, rho: f32, e: f32) {
    let expect = e / (1.0 - rho);
    let (mean, worst) = block_errors(image, expect);
    assert!((mean - expect).abs() < 0.01 * expect, "ρ = {rho}: mean {mean}, expected {expect}");
    assert!(worst < 0.04, "ρ = {rho}: a block mean is {worst} off");
}

/// Fresnel-weighted clear glass (η 1.5) and where its ball of radius 0.3 sits in the furnace.
fn lossless_glass_ball() -> (Material, Mat4) {
    let glass = Material {
        k_a: Color::BLACK,
        k_d: Color::BLACK,
        transmittance: Color::WHITE,
        ior: 1.5,
        fresnel: true,
        ..Material::default()
    };
    (glass, Mat4::from_translation(Vec3::new(-0.3, 0.05, -0.6)) * Mat4::from_scale(Vec3::splat(0.3)))
}

#[test]
fn a_closed_diffuse_box_glows_at_e_over_one_minus_rho() {
    // Every surface emits E and reflects ρ of what arrives: L = E + ρ L, so L = E / (1 − ρ)
    // everywhere, in every direction (the white furnace).
    for (rho, e, spp) in [(0.5, 1.0, 16), (0.8, 0.5, 32)] {
        let scene = furnace(rho, e);
        let image = PathTracer { spp, ..PathTracer::default() }.render(&scene, &NoProgress);
        assert_glows_at_e_over_one_minus_rho(&image, rho, e);
    }
}

#[test]
fn a_lossless_glass_sphere_vanishes_in_the_furnace() {
    // Fresnel-weighted glass reflects F and transmits 1 − F: it loses nothing, so in a uniform,
    // isotropic radiance field it is invisible.
    let mut scene = furnace(0.5, 1.0);
    let (glass, ball) = lossless_glass_ball();
    object(&mut scene, shapes::tetra_sphere(3), ball, glass);
    let image = PathTracer { spp: 16, ..PathTracer::default() }.render(&scene, &NoProgress);
    let (mean, worst) = block_errors(&image, 2.0);
    assert!((mean - 2.0).abs() < 0.02, "mean {mean}");
    assert!(worst < 0.04, "a block mean is {worst} off");
    // Absorbing glass (k_t = 0.5) shows as a darker disc in the same furnace.
    let m = scene.objects[1].material;
    scene.materials[m].material.transmittance = Color::splat(0.5);
    let dark = PathTracer { spp: 16, ..PathTracer::default() }.render(&scene, &NoProgress);
    let centre = dark.get(16, 16).mean();
    assert!(centre < 1.6, "the absorbing ball shows: {centre}");
}

/// Form factor from a point to a parallel a × b rectangle at height c, with the rectangle's
/// corner above the point: F = 1/(2π) [A/√(1+A²) atan(B/√(1+A²)) + B/√(1+B²) atan(A/√(1+B²))],
/// A = a/c, B = b/c (Howell, "A Catalog of Radiation Heat Transfer Configuration Factors", B-3).
fn corner_form_factor(a: f32, b: f32, c: f32) -> f32 {
    let (x, y) = (a / c, b / c);
    let (sx, sy) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    (x / sx * (y / sx).atan() + y / sy * (x / sy).atan()) / std::f32::consts::TAU
}

/// A floor (k_d 0.6) of half-width `half` in y = 0, seen straight down through a tiny
/// orthographic window at the origin (16x16 pixels over 0.002 units).
fn floor_from_above(half: f32) -> Scene {
    let camera = Camera {
        eye: Vec3::new(0.0, 0.5, 0.0),
        target: Vec3::ZERO,
        up: Vec3::NEG_Z,
        projection: Projection::Orthographic { height: 0.002 },
        near: 0.01,
        far: 1.0,
    };
    let mut scene = empty_scene(camera, 16);
    let floor = Mesh {
        positions: vec![
            Vec3::new(-half, 0.0, half),
            Vec3::new(half, 0.0, half),
            Vec3::new(half, 0.0, -half),
            Vec3::new(-half, 0.0, -half),
        ],
        normals: vec![Vec3::Y; 4],
        colors: None,
        triangles: vec![[0, 1, 2], [0, 2, 3]],
    };
    object(&mut scene, floor, Mat4::IDENTITY, Material { k_d: Color::splat(0.6), ..Material::default() });
    scene
}

#[test]
fn direct_light_under_a_square_lamp_matches_its_form_factor() {
    // A white floor (k_d = 0.6) seen straight down through a tiny orthographic window, under a
    // square lamp of side 2s = 1 and radiance 5 at height c = 0.8: L = k_d L_e F, F the form
    // factor of four s × s corner rectangles. Direct light only (one bounce).
    let mut scene = floor_from_above(2.0);
    let (s, c) = (0.5, 0.8);
    let lamp = Mesh {
        positions: vec![Vec3::new(-s, c, -s), Vec3::new(s, c, -s), Vec3::new(s, c, s), Vec3::new(-s, c, s)],
        normals: vec![-Vec3::Y; 4],
        colors: None,
        triangles: vec![[0, 1, 2], [0, 2, 3]],
    };
    let lamp_material = Material { k_d: Color::BLACK, emission: Color::splat(5.0), ..Material::default() };
    object(&mut scene, lamp, Mat4::IDENTITY, lamp_material);
    let expect = 0.6 * 5.0 * 4.0 * corner_form_factor(s, s, c);
    for max_depth in [1, 64] {
        let image = PathTracer { spp: 64, max_depth, ..PathTracer::default() }.render(&scene, &NoProgress);
        let mean = image.pixels.iter().map(|c| c.r).sum::<f32>() / image.pixels.len() as f32;
        // With more bounces, light goes floor → lamp's black back → nowhere: the same answer.
        assert!((mean - expect).abs() < 0.01 * expect, "depth {max_depth}: {mean} against {expect}");
    }
}

/// Makes the last object an analytic sphere (its mesh stays, for the rasterizer).
fn make_analytic(scene: &mut Scene) {
    scene.objects.last_mut().expect("an object").analytic = Some(Analytic::Sphere);
}

#[test]
fn inside_an_analytic_sphere_the_furnace_glows_at_e_over_one_minus_rho() {
    // The enclosure is the exact sphere of radius 2 (its level-1 mesh would not even hold the
    // camera's view). Seen from inside, the ray meets its back side: with two-sided lighting the
    // back emits and reflects as the front. Emitter sampling of the sphere and the MIS weight of
    // hitting it (emitter_pdf_area) must agree for L = E / (1 − ρ) to come out.
    for (rho, e) in [(0.5, 1.0), (0.8, 0.5)] {
        let mut scene = furnace(rho, e);
        scene.objects.clear();
        scene.lighting.two_sided = true;
        let wall = Material { k_d: Color::splat(rho), emission: Color::splat(e), ..Material::default() };
        object(&mut scene, shapes::tetra_sphere(1), Mat4::from_scale(Vec3::splat(2.0)), wall);
        make_analytic(&mut scene);
        let image = PathTracer { spp: 32, ..PathTracer::default() }.render(&scene, &NoProgress);
        assert_glows_at_e_over_one_minus_rho(&image, rho, e);
    }
}

#[test]
fn a_lossless_analytic_glass_sphere_vanishes_in_the_furnace() {
    let mut scene = furnace(0.5, 1.0);
    let (glass, ball) = lossless_glass_ball();
    object(&mut scene, shapes::tetra_sphere(0), ball, glass);
    make_analytic(&mut scene);
    let image = PathTracer { spp: 16, ..PathTracer::default() }.render(&scene, &NoProgress);
    let (mean, worst) = block_errors(&image, 2.0);
    assert!((mean - 2.0).abs() < 0.02, "mean {mean}");
    assert!(worst < 0.04, "a block mean is {worst} off");
}

#[test]
fn direct_light_under_a_spherical_lamp_matches_the_closed_form() {
    // A sphere of radius R and radiance L_e whose centre is at height d over a point of a
    // Lambertian floor sends it the irradiance E = π L_e (R/d)²: the form factor from a
    // differential element to a sphere centred on its normal is (R/d)² (Howell's catalogue of
    // configuration factors, element to sphere), so the floor's radiance there is
    // k_d E / π = k_d L_e (R/d)². The lamp is exact (analytic); its level-0 mesh, a
    // tetrahedron, would give a very different answer.
    let mut scene = floor_from_above(4.0);
    let (r, d, l_e) = (0.25, 1.0, 4.0);
    let lamp = Material { k_d: Color::BLACK, emission: Color::splat(l_e), ..Material::default() };
    let at = Mat4::from_translation(Vec3::new(0.0, d, 0.0)) * Mat4::from_scale(Vec3::splat(r));
    object(&mut scene, shapes::tetra_sphere(0), at, lamp);
    make_analytic(&mut scene);
    let expect = 0.6 * l_e * (r / d) * (r / d);
    let image = PathTracer { spp: 256, max_depth: 1, ..PathTracer::default() }.render(&scene, &NoProgress);
    let mean = image.pixels.iter().map(|c| c.r).sum::<f32>() / image.pixels.len() as f32;
    assert!((mean - expect).abs() < 0.01 * expect, "{mean} against {expect}");
}
