//! The hybrid of radiosity and ray tracing: diffuse scenes look as the radiosity display does,
//! mirrors show the radiosity of what they reflect, lights add highlights.

mod common;

use common::{box_walls, diffuse, quad, scene_of};
use illum_core::{Color, Vec3};
use illum_lighting::{Light, Material};
use illum_radiosity::{HybridRenderer, MeshOptions, RadiosityOptions, SolutionRenderer, solve};
use illum_scene::{NoProgress, Renderer, Scene};

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

/// A quad of half-sizes |a| and |b| around `c`, facing a × b.
fn rect(c: Vec3, a: Vec3, b: Vec3) -> illum_core::Mesh {
    quad([c - a - b, c + a - b, c + a + b, c - a + b])
}

fn options(scene: &Scene) -> RadiosityOptions {
    RadiosityOptions {
        mesh: MeshOptions::for_scene(scene, 400),
        refine: None,
        ..RadiosityOptions::for_scene(scene, 400)
    }
}

#[test]
fn a_diffuse_scene_looks_as_the_radiosity_display_does() {
    // Inside a closed box with a bright ceiling, seen from a corner.
    let mut walls: Vec<_> =
        box_walls(Vec3::ZERO, v(1.0, 1.0, 1.0)).into_iter().map(|m| (m, diffuse(0.6, 0.0))).collect();
    walls[1].1 = diffuse(0.2, 2.0);
    let mut scene = scene_of(walls, v(0.9, 0.5, 0.9));
    scene.camera.target = v(0.1, 0.4, 0.1);
    scene.render.width = 24;
    scene.render.height = 24;
    let solution = solve(&scene, &options(&scene), &NoProgress).unwrap();
    let a = SolutionRenderer::new(&solution).render(&scene, &NoProgress);
    let b = HybridRenderer::new(&solution).render(&scene, &NoProgress);
    // Pixel centres sample the same interpolated radiosities; pixels on the box's edges may
    // see either wall.
    let close = a.pixels.iter().zip(&b.pixels).filter(|(x, y)| (x.g - y.g).abs() <= 1e-3 * x.g.max(1e-3)).count();
    assert!(close as f32 >= 0.9 * a.pixels.len() as f32, "{close} of {} pixels agree", a.pixels.len());
}

#[test]
fn a_mirror_shows_the_radiosity_it_reflects_and_lights_add_highlights() {
    // The camera at the origin looks down −z at a mirror tilted 45° (normal (0, 1, 1)/√2),
    // which reflects the view straight up into an emitting ceiling of radiance 2.
    let s = std::f32::consts::FRAC_1_SQRT_2;
    let mirror = rect(v(0., 0., -2.), v(1., 0., 0.), v(0., s, -s));
    let lamp = rect(v(0., 2., -2.), v(3., 0., 0.), v(0., 0., 3.));
    let mirror_material = Material { k_d: Color::BLACK, mirror: Color::splat(0.8), ..Material::default() };
    let mut scene = scene_of(vec![(mirror, mirror_material), (lamp, diffuse(0.0, 2.0))], v(0., 0., 0.));
    scene.camera.target = v(0., 0., -1.);
    scene.camera.up = Vec3::Y;
    scene.camera.projection = illum_scene::Projection::Perspective { fov_y: 10f32.to_radians() };
    scene.render.width = 9;
    scene.render.height = 9;
    let solution = solve(&scene, &options(&scene), &NoProgress).unwrap();
    let centre = |image: &illum_core::Image| image.get(4, 4);
    // The radiosity display shows the mirror black (it reflects nothing diffusely) ...
    assert_eq!(centre(&SolutionRenderer::new(&solution).render(&scene, &NoProgress)), Color::BLACK);
    // ... the hybrid shows k_r times the lamp's radiosity.
    let hybrid = HybridRenderer::new(&solution);
    let c = centre(&hybrid.render(&scene, &NoProgress));
    assert!((c.r - 1.6).abs() < 1e-4, "{c:?}");
    // With depth 0 the reflected ray is not traced.
    let mut flat = hybrid.clone();
    flat.max_depth = 0;
    assert_eq!(centre(&flat.render(&scene, &NoProgress)), Color::BLACK);
    // A light along the mirror's reflection of the eye adds a highlight on a shiny mirror.
    scene.materials[0].material.k_s = Color::splat(0.5);
    scene.materials[0].material.shininess = 20.0;
    scene.lights = vec![Light::point(v(0., 1.5, -2.), Color::WHITE)];
    let lit = centre(&hybrid.render(&scene, &NoProgress));
    assert!(lit.r > c.r + 0.1, "{lit:?} against {c:?}");
}

#[test]
fn without_diffuse_light_the_hybrid_is_the_whitted_tracer_bit_for_bit() {
    // Specular-only materials, and the one emitter (which radiosity needs) under the floor,
    // facing down, where no ray reaches it: the solution is black wherever a ray meets the
    // scene, so the hybrid's local term is the local model's highlight alone, and its ray tree (reflection,
    // refraction, Fresnel, shadows, strata) must be Whitted's own, to the bit.
    let shiny = |mirror: f32| Material {
        k_a: Color::BLACK,
        k_d: Color::BLACK,
        k_s: Color::splat(0.6),
        shininess: 30.0,
        mirror: Color::splat(mirror),
        ..Material::default()
    };
    let glass = Material { transmittance: Color::splat(0.7), ior: 1.5, fresnel: true, ..shiny(0.1) };
    let floor = rect(v(0., -1., 0.), v(3., 0., 0.), v(0., 0., -3.));
    let tilted = rect(v(0.5, 0., -1.), v(0.5, 0., 0.3), v(0., 0.8, 0.));
    let pane = rect(v(-0.5, 0., 0.), v(0.4, 0., 0.), v(0., 0.6, 0.2));
    let hidden_lamp = rect(v(0., -2., 0.), v(0.5, 0., 0.), v(0., 0., 0.5));
    let objects = vec![(floor, shiny(0.5)), (tilted, shiny(0.9)), (pane, glass), (hidden_lamp, diffuse(0.0, 1.0))];
    let mut scene = scene_of(objects, v(0.3, 1.2, 3.0));
    scene.lights = vec![Light::point(v(1., 2., 1.), Color::WHITE), Light::point(v(-2., 1., 2.), Color::splat(0.5))];
    scene.render.width = 32;
    scene.render.height = 24;
    let solution = solve(&scene, &options(&scene), &NoProgress).unwrap();
    let mut hybrid = HybridRenderer::new(&solution);
    hybrid.samples_per_side = 2;
    hybrid.max_depth = 4;
    let ours = hybrid.render(&scene, &NoProgress);
    let whitted = hybrid.whitted();
    let theirs = whitted.render_with(&scene, &illum_trace::Geometry::meshes_only(&scene), &NoProgress).0;
    assert!(ours.pixels.iter().any(|c| c.r > 0.05), "the scene shows highlights");
    assert_eq!(ours.pixels, theirs.pixels);
}
