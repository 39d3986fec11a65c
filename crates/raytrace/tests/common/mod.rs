//! Scenes built in code for the analytic tests: quads, emitters, an orthographic camera.

use std::sync::Arc;

use illum_core::{Color, Mat4, Mesh, Vec3};
use illum_lighting::{LightingModel, Material};
use illum_scene::{Camera, NamedMaterial, Object, Projection, RenderSettings, Scene, ShadingMode};

/// A quad with corners a, b, c, d (counter-clockwise from its front), as two triangles.
pub fn quad(a: Vec3, b: Vec3, c: Vec3, d: Vec3) -> Mesh {
    let n = (b - a).cross(c - a).normalize();
    Mesh { positions: vec![a, b, c, d], normals: vec![n; 4], colors: None, triangles: vec![[0, 1, 2], [0, 2, 3]] }
}

/// A material that shows only its emission `e` (no reflection of any kind).
pub fn emitter(e: Color) -> Material {
    Material { k_a: Color::BLACK, k_d: Color::BLACK, k_s: Color::BLACK, emission: e, ..Material::default() }
}

/// A material that reflects nothing locally: only its mirror and transmitted rays show.
pub fn clear(mirror: f32, transmittance: f32, ior: f32) -> Material {
    Material {
        k_a: Color::BLACK,
        k_d: Color::BLACK,
        k_s: Color::BLACK,
        mirror: Color::splat(mirror),
        transmittance: Color::splat(transmittance),
        ior,
        ..Material::default()
    }
}

/// An empty scene: no ambient light, no lights, black background, the lecture's Phong model,
/// an orthographic camera at `eye` looking at `target` showing `height` units vertically.
pub fn ortho_scene(eye: Vec3, target: Vec3, up: Vec3, height: f32, width_px: u32, height_px: u32) -> Scene {
    Scene {
        camera: Camera { eye, target, up, projection: Projection::Orthographic { height }, near: 0.1, far: 100.0 },
        lights: Vec::new(),
        lighting: LightingModel { ambient: Color::BLACK, ..LightingModel::lecture_phong() },
        materials: Vec::new(),
        objects: Vec::new(),
        render: RenderSettings {
            width: width_px,
            height: height_px,
            shading: ShadingMode::Phong,
            ..RenderSettings::default()
        },
    }
}

/// Adds `mesh` placed by `transform` with `material`; returns the object index.
pub fn add(scene: &mut Scene, name: &str, mesh: Mesh, transform: Mat4, material: Material) -> usize {
    scene.materials.push(NamedMaterial { name: name.into(), material });
    scene.objects.push(Object {
        name: name.into(),
        mesh: Arc::new(mesh),
        transform,
        material: scene.materials.len() - 1,
        back_material: None,
        shading: None,
        color_material: None,
        analytic: None,
    });
    scene.objects.len() - 1
}
