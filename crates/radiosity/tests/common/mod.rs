//! Scenes built in code for the integration tests.

use std::sync::Arc;

use illum_core::{Color, Mat4, Mesh, Vec3};
use illum_lighting::{LightingModel, Material};
use illum_scene::{Camera, NamedMaterial, Object, Projection, RenderSettings, Scene};

/// A scene of the given meshes, each with its own material (`m0`, `m1`, …) and object (`o0`,
/// …), no lights, a camera at `eye` looking at the origin.
pub fn scene_of(objects: Vec<(Mesh, Material)>, eye: Vec3) -> Scene {
    let mut scene = Scene {
        camera: Camera {
            eye,
            target: Vec3::ZERO,
            up: if eye.cross(Vec3::Y).length() > 1e-3 { Vec3::Y } else { Vec3::Z },
            projection: Projection::Perspective { fov_y: 60f32.to_radians() },
            near: 0.01,
            far: 100.0,
        },
        lights: Vec::new(),
        lighting: LightingModel::lecture_phong(),
        materials: Vec::new(),
        objects: Vec::new(),
        render: RenderSettings { width: 32, height: 32, ..RenderSettings::default() },
    };
    for (i, (mesh, material)) in objects.into_iter().enumerate() {
        scene.materials.push(NamedMaterial { name: format!("m{i}"), material });
        scene.objects.push(Object {
            name: format!("o{i}"),
            mesh: Arc::new(mesh),
            transform: Mat4::IDENTITY,
            material: i,
            back_material: None,
            shading: None,
            color_material: None,
            analytic: None,
        });
    }
    scene
}

/// One quad as two triangles; corners counter-clockwise from its front.
pub fn quad(c: [Vec3; 4]) -> Mesh {
    let n = (c[2] - c[0]).cross(c[3] - c[1]).normalize();
    Mesh { positions: c.to_vec(), normals: vec![n; 4], colors: None, triangles: vec![[0, 1, 2], [0, 2, 3]] }
}

/// The six walls of the box `lo..hi`, facing inwards, as separate meshes.
pub fn box_walls(lo: Vec3, hi: Vec3) -> Vec<Mesh> {
    let p = |x: f32, y: f32, z: f32| Vec3::new(x, y, z);
    let (a, b) = (lo, hi);
    vec![
        quad([p(a.x, a.y, a.z), p(b.x, a.y, a.z), p(b.x, a.y, b.z), p(a.x, a.y, b.z)]).flipped(), // floor, +y
        quad([p(a.x, b.y, a.z), p(b.x, b.y, a.z), p(b.x, b.y, b.z), p(a.x, b.y, b.z)]),           // ceiling, −y
        quad([p(a.x, a.y, a.z), p(a.x, b.y, a.z), p(a.x, b.y, b.z), p(a.x, a.y, b.z)]),           // x = lo, +x
        quad([p(b.x, a.y, a.z), p(b.x, b.y, a.z), p(b.x, b.y, b.z), p(b.x, a.y, b.z)]).flipped(), // x = hi, −x
        quad([p(a.x, a.y, a.z), p(b.x, a.y, a.z), p(b.x, b.y, a.z), p(a.x, b.y, a.z)]),           // z = lo, +z
        quad([p(a.x, a.y, b.z), p(b.x, a.y, b.z), p(b.x, b.y, b.z), p(a.x, b.y, b.z)]).flipped(), // z = hi, −z
    ]
}

/// Reverses a mesh's winding.
pub trait Flipped {
    /// The mesh facing the other way.
    fn flipped(self) -> Mesh;
}

impl Flipped for Mesh {
    fn flipped(mut self) -> Mesh {
        for t in &mut self.triangles {
            t.swap(1, 2);
        }
        for n in &mut self.normals {
            *n = -*n;
        }
        self
    }
}

/// A diffuse material of reflectance `rho` and emission `e`.
pub fn diffuse(rho: f32, e: f32) -> Material {
    Material { k_d: Color::splat(rho), emission: Color::splat(e), ..Material::default() }
}
