//! A scene moved far from the origin keeps its shadows: shadow rays start off a hit by the
//! hit's own error bound (`Hit::error`, pbrt-v4's), which depends on the triangle, not on how
//! far the scene lies from (0, 0, 0).
//!
//! Regression (issue 21): the offset was 2⁻¹⁶ · max_i |p_i| along the normal, so a scene moved
//! by (1000, 0, 1000) had its shadow rays start 0.02 above the floor instead of 3 · 10⁻⁵, and a
//! sheet lying 4 mm above the floor (in metres) cast no shadow at all there.

use illum_accel::Ray;
use illum_core::Vec3;
use illum_scene::Scene;
use illum_trace::{CameraRays, Geometry};

const SIZE: u32 = 96;

/// A 4 × 4 floor in y = 0 (8 × 8 cells), a 1 × 1 sheet 4 mm above it (a flat box from
/// y = 0.004 to 0.008) and a point light low to its side, so that the sheet's shadow reaches
/// about 0.25 beyond it, the camera looking down at them; everything moved by `offset`.
fn scene(offset: Vec3) -> Scene {
    let (x, z) = (offset.x, offset.z);
    let text = format!(
        r#"
[camera]
eye = [{ex}, 3.0, {ez}]
target = [{x}, 0.0, {z}]
fov = 50

[[light]]
type = "point"
position = [{lx}, 0.12, {lz}]

[[object]]
shape = "plane"
scale = 2
translate = [{x}, 0.0, {z}]

[[object]]
shape = "cube"
scale = [0.5, 0.002, 0.5]
translate = [{x}, 0.006, {z}]

[render]
width = {SIZE}
height = {SIZE}
"#,
        ex = x + 0.5,
        ez = z + 2.0,
        lx = x - 4.0,
        lz = z + 0.2,
    );
    let (scene, warnings) = illum_scene::load_str(&text, "sheet.toml", None).expect("the scene loads");
    assert!(warnings.is_empty(), "{warnings:?}");
    scene
}

/// Per pixel: whether the camera ray meets the floor (object 0) at a point the light does not
/// reach.
fn floor_shadow(scene: &Scene) -> Vec<bool> {
    let geometry = Geometry::new(scene);
    let rays = CameraRays::new(&scene.camera, SIZE, SIZE);
    let light = &scene.lights[0];
    let mut mask = Vec::new();
    for y in 0..SIZE {
        for x in 0..SIZE {
            let hit = geometry.intersect(&rays.ray(x as f32 + 0.5, y as f32 + 0.5));
            mask.push(hit.is_some_and(|h| h.object == 0 && geometry.occluded(&h.shadow_ray(light))));
        }
    }
    mask
}

#[test]
fn a_scene_moved_by_1000_keeps_its_shadow_pixels() {
    let home = floor_shadow(&scene(Vec3::ZERO));
    let far = floor_shadow(&scene(Vec3::new(1000.0, 0.0, 1000.0)));
    let shadowed = home.iter().filter(|&&s| s).count();
    // The strip of the sheet's shadow that shows beside it.
    assert!(shadowed > 200, "{shadowed} shadow pixels at the origin");
    // Moved, the camera rays' hit points round to ulps of 1000 (6 · 10⁻⁵), so a pixel whose ray
    // or shadow ray grazes an edge may turn: at most 1 % of the shadow's pixels may differ
    // (before the fix: every one of them, the shadow was gone).
    let differ = home.iter().zip(&far).filter(|(a, b)| a != b).count();
    assert!(differ <= shadowed / 100, "{differ} of {shadowed} shadow pixels differ when the scene is moved");
}

#[test]
fn a_hit_far_from_the_origin_starts_its_rays_as_close_to_its_surface_as_near_it() {
    // The error bound of a floor hit (y = 0) does not grow with x and z: its shadow ray starts
    // within 10⁻⁴ of the floor at (1000, 0, 1000) as at the origin.
    for offset in [Vec3::ZERO, Vec3::new(1000.0, 0.0, 1000.0)] {
        let scene = scene(offset);
        let geometry = Geometry::new(&scene);
        let down = Ray::new(offset + Vec3::new(1.3, 1.0, 1.1), -Vec3::Y);
        let hit = geometry.intersect(&down).expect("the floor");
        assert_eq!(hit.object, 0);
        let up = hit.shadow_ray(&scene.lights[0]);
        assert!(up.origin.y > 0.0 && up.origin.y < 1e-4, "{offset}: shadow ray from {}", up.origin);
    }
}
