//! Scenes built in code for the unit tests.

use std::sync::Arc;

use illum_core::{Mat4, Mesh, Vec3};
use illum_lighting::{LightingModel, Material};
use illum_scene::{Camera, NamedMaterial, Object, Projection, RenderSettings, Scene};

/// A scene of the given meshes, each with its own material (`m0`, `m1`, …) and object
/// (`o0`, …), no lights, a camera looking down −z from z = 5.
pub(crate) fn scene_of(objects: Vec<(Mesh, Mat4, Material)>) -> Scene {
    let mut scene = Scene {
        camera: Camera {
            eye: Vec3::new(0.0, 0.0, 5.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            projection: Projection::Perspective { fov_y: 45f32.to_radians() },
            near: 0.1,
            far: 100.0,
        },
        lights: Vec::new(),
        lighting: LightingModel::lecture_phong(),
        materials: Vec::new(),
        objects: Vec::new(),
        render: RenderSettings { width: 32, height: 32, ..RenderSettings::default() },
    };
    for (i, (mesh, transform, material)) in objects.into_iter().enumerate() {
        scene.materials.push(NamedMaterial { name: format!("m{i}"), material });
        scene.objects.push(Object {
            name: format!("o{i}"),
            mesh: Arc::new(mesh),
            transform,
            material: i,
            back_material: None,
            shading: None,
            color_material: None,
            analytic: None,
        });
    }
    scene
}

/// A mesh of one quad (two triangles), corners counter-clockwise from its front.
pub(crate) fn quad(c: [Vec3; 4]) -> Mesh {
    let n = (c[2] - c[0]).cross(c[3] - c[1]).normalize();
    Mesh { positions: c.to_vec(), normals: vec![n; 4], colors: None, triangles: vec![[0, 1, 2], [0, 2, 3]] }
}
