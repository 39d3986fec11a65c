//! Rasterizer images against closed-form values, and determinism across thread counts.

use std::sync::Arc;

use illum_core::{Color, Mat4, Vec3, shapes};
use illum_lighting::{Light, LightingModel, Material};
use illum_raster::Rasterizer;
use illum_scene::{
    Camera, NamedMaterial, NoProgress, Object, Projection, RenderSettings, Renderer, Scene, ShadingMode,
};

fn object(mesh: illum_core::Mesh, material: usize) -> Object {
    Object {
        name: "o".into(),
        mesh: Arc::new(mesh),
        transform: Mat4::IDENTITY,
        material,
        back_material: None,
        shading: None,
        color_material: None,
        analytic: None,
    }
}

/// An orthographic view of the unit sphere (level 6) under one distant light, looking down −z.
fn ortho_sphere(shading: ShadingMode, size: u32) -> (Scene, Material, Vec3) {
    let material = Material {
        k_a: Color::new(0.1, 0.1, 0.2),
        k_d: Color::new(0.6, 0.3, 0.2),
        k_s: Color::splat(0.3),
        shininess: 8.0,
        ..Material::default()
    };
    let l = Vec3::new(0.4, 0.5, 0.8).normalize();
    let scene = Scene {
        camera: Camera {
            eye: Vec3::new(0.0, 0.0, 5.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            projection: Projection::Orthographic { height: 2.2 },
            near: 1.0,
            far: 10.0,
        },
        lights: vec![Light::distant(l, Color::WHITE)],
        lighting: LightingModel { ambient: Color::splat(0.5), ..LightingModel::lecture_phong() },
        materials: vec![NamedMaterial { name: "m".into(), material }],
        objects: vec![object(shapes::tetra_sphere(6), 0)],
        render: RenderSettings { width: size, height: size, shading, ..RenderSettings::default() },
    };
    (scene, material, l)
}

/// The lecture's Phong model in closed form on the true sphere at pixel (px, py).
fn closed_form(px: u32, py: u32, size: u32, m: &Material, l: Vec3) -> Option<Color> {
    let x = ((px as f32 + 0.5) / size as f32 * 2.0 - 1.0) * 1.1;
    let y = (1.0 - (py as f32 + 0.5) / size as f32 * 2.0) * 1.1;
    let r2 = x * x + y * y;
    if r2 >= 1.0 {
        return None;
    }
    let n = Vec3::new(x, y, (1.0 - r2).sqrt());
    let v = Vec3::Z;
    let r = 2.0 * l.dot(n) * n - l;
    let diffuse = m.k_d * l.dot(n).max(0.0);
    let specular = if l.dot(n) > 0.0 { m.k_s * r.dot(v).max(0.0).powf(m.shininess) } else { Color::BLACK };
    Some(m.k_a * Color::splat(0.5) + diffuse + specular)
}

#[test]
fn phong_shaded_sphere_matches_the_closed_form_within_one_level() {
    let size = 96;
    let (scene, m, l) = ortho_sphere(ShadingMode::Phong, size);
    let image = Rasterizer.render(&scene, &NoProgress);
    let (mut checked, mut worst) = (0, 0.0f32);
    for py in 0..size {
        for px in 0..size {
            let Some(expect) = closed_form(px, py, size, &m, l) else { continue };
            let x = ((px as f32 + 0.5) / size as f32 * 2.0 - 1.0) * 1.1;
            let y = (1.0 - (py as f32 + 0.5) / size as f32 * 2.0) * 1.1;
            // The tessellated silhouette lies inside the true one; compare where the mesh (level 6,
            // edge length ≈ 0.03) certainly covers the pixel: r < 0.97.
            if x * x + y * y > 0.97 * 0.97 {
                continue;
            }
            let got = image.get(px, py);
            let d = (got.r - expect.r).abs().max((got.g - expect.g).abs()).max((got.b - expect.b).abs());
            worst = worst.max(d);
            checked += 1;
        }
    }
    assert!(checked > 5000, "{checked} pixels checked");
    assert!(worst <= 1.0 / 255.0, "largest difference {worst} (×255 = {})", worst * 255.0);
}

#[test]
fn gouraud_and_flat_differ_from_phong_as_the_lecture_says() {
    // Gouraud interpolates colours: the highlight is smeared, so its peak is lower than Phong's;
    // flat gives one colour per face.
    let size = 96;
    let peak = |mode| {
        let (mut scene, _, _) = ortho_sphere(mode, size);
        scene.objects[0].mesh = Arc::new(shapes::tetra_sphere(2));
        let img = Rasterizer.render(&scene, &NoProgress);
        img.pixels.iter().map(|c| c.r).fold(0.0, f32::max)
    };
    assert!(peak(ShadingMode::Gouraud) < peak(ShadingMode::Phong) - 0.02);
    let (mut scene, _, _) = ortho_sphere(ShadingMode::Flat, size);
    scene.objects[0].mesh = Arc::new(shapes::tetra_sphere(1));
    let img = Rasterizer.render(&scene, &NoProgress);
    let mut distinct: Vec<[u32; 3]> = img.pixels.iter().map(|c| c.to_array().map(f32::to_bits)).collect();
    distinct.sort_unstable();
    distinct.dedup();
    // 16 faces, at most 10 or so visible, plus the background.
    assert!(distinct.len() <= 17 && distinct.len() >= 5, "{} colours", distinct.len());
}

#[test]
fn every_mode_renders_the_same_image_on_1_2_and_7_threads() {
    let mut scene = Scene::lecture_sphere(4);
    scene.render.width = 80;
    scene.render.height = 60;
    scene.lighting.two_sided = true;
    for mode in ShadingMode::ALL {
        scene.render.shading = mode;
        let images: Vec<_> = [1, 2, 7]
            .iter()
            .map(|&n| {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(n).build().expect("a thread pool");
                pool.install(|| Rasterizer.render(&scene, &NoProgress))
            })
            .collect();
        assert!(images[0] == images[1] && images[1] == images[2], "{mode:?} differs between thread counts");
    }
}

#[test]
fn a_floor_crossing_the_near_plane_is_clipped_cleanly() {
    // A huge floor y = −1 seen from a camera at the origin looking along −z: everything below the
    // horizon row is floor, everything above it background, including pixels whose floor lies
    // behind the near plane or beside the frustum.
    let floor = {
        let mut m = shapes::plane(1);
        m.transform(Mat4::from_translation(Vec3::new(0.0, -1.0, 0.0)) * Mat4::from_scale(Vec3::splat(1000.0)));
        m
    };
    let size = 64;
    let scene = Scene {
        camera: Camera {
            eye: Vec3::ZERO,
            target: -Vec3::Z,
            up: Vec3::Y,
            projection: Projection::Perspective { fov_y: 90f32.to_radians() },
            near: 0.5,
            far: 2000.0,
        },
        lights: vec![],
        lighting: LightingModel { ambient: Color::WHITE, ..LightingModel::lecture_phong() },
        materials: vec![NamedMaterial {
            name: "m".into(),
            material: Material { k_a: Color::WHITE, ..Material::default() },
        }],
        objects: vec![object(floor, 0)],
        render: RenderSettings {
            width: size,
            height: size,
            shading: ShadingMode::Gouraud,
            ..RenderSettings::default()
        },
    };
    let img = Rasterizer.render(&scene, &NoProgress);
    assert!(img.is_finite());
    // The horizon of a floor 1000 units away is 1/1000 below the centre line: rows ≥ 33 are floor.
    for y in 0..size {
        for x in 0..size {
            let lit = img.get(x, y) != Color::BLACK;
            if y >= 33 {
                assert!(lit, "({x}, {y}) should be floor");
            } else if y < 32 {
                assert!(!lit, "({x}, {y}) should be sky");
            }
        }
    }
}

#[test]
fn two_sided_lighting_lights_the_inside_with_the_back_material() {
    // A hemisphere-like view into a sphere cut by the near plane: the camera sits inside the
    // sphere, so every visible face is a back face.
    let back = Material { k_a: Color::new(0.0, 1.0, 0.0), k_d: Color::BLACK, ..Material::default() };
    let front = Material { k_a: Color::new(1.0, 0.0, 0.0), k_d: Color::BLACK, ..Material::default() };
    let mut scene = Scene::lecture_sphere(3);
    scene.camera.eye = Vec3::ZERO;
    scene.camera.target = -Vec3::Z;
    scene.camera.near = 0.1;
    scene.lights.clear();
    scene.lighting = LightingModel { ambient: Color::WHITE, two_sided: true, ..LightingModel::opengl() };
    scene.materials =
        vec![NamedMaterial { name: "f".into(), material: front }, NamedMaterial { name: "b".into(), material: back }];
    scene.objects[0].back_material = Some(1);
    scene.render.width = 16;
    scene.render.height = 16;
    let img = Rasterizer.render(&scene, &NoProgress);
    // Interpolating three equal colours may round in the last bit.
    let near = |c: Color, e: Color| (c.r - e.r).abs() < 1e-5 && (c.g - e.g).abs() < 1e-5 && (c.b - e.b).abs() < 1e-5;
    assert!(img.pixels.iter().all(|&c| near(c, Color::new(0.0, 1.0, 0.0))));
    scene.lighting.two_sided = false;
    let img = Rasterizer.render(&scene, &NoProgress);
    assert!(img.pixels.iter().all(|&c| near(c, Color::new(1.0, 0.0, 0.0))), "one-sided: front material everywhere");
}

#[test]
fn colour_material_makes_k_a_and_k_d_follow_the_vertex_colours() {
    // A square of two triangles whose four vertices are all pure green, lit head-on by a white
    // distant light with no specular: with colour material (ambient and diffuse) every pixel is
    // green · (L_a + (n·l) L_d) = green · 1.2, clamped by the GL model to green; without it the
    // material's grey.
    let mut mesh = shapes::plane(1);
    mesh.colors = Some(vec![Color::new(0.0, 1.0, 0.0); mesh.positions.len()]);
    mesh.transform(Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2)); // face +z
    let mut obj = object(mesh, 0);
    obj.color_material = Some(illum_lighting::ColorMaterial::AmbientAndDiffuse);
    let mut scene = Scene {
        camera: Camera {
            eye: Vec3::new(0.0, 0.0, 5.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            projection: Projection::Orthographic { height: 1.5 },
            near: 1.0,
            far: 10.0,
        },
        lights: vec![Light::distant(Vec3::Z, Color::WHITE)],
        lighting: LightingModel { ambient: Color::splat(0.2), ..LightingModel::opengl() },
        materials: vec![NamedMaterial { name: "grey".into(), material: Material::default() }],
        objects: vec![obj],
        render: RenderSettings { width: 8, height: 8, shading: ShadingMode::Gouraud, ..RenderSettings::default() },
    };
    let near = |c: Color, e: Color| (c.r - e.r).abs() < 1e-5 && (c.g - e.g).abs() < 1e-5 && (c.b - e.b).abs() < 1e-5;
    for mode in [ShadingMode::Gouraud, ShadingMode::Phong, ShadingMode::Flat] {
        scene.render.shading = mode;
        let img = Rasterizer.render(&scene, &NoProgress);
        assert!(img.pixels.iter().all(|&c| near(c, Color::new(0.0, 1.0, 0.0))), "{mode:?}: {:?}", img.get(4, 4));
    }
    scene.objects[0].color_material = None;
    let img = Rasterizer.render(&scene, &NoProgress);
    // Grey: 0.2 · 0.2 + 0.8 · 1 = 0.84.
    assert!(img.pixels.iter().all(|&c| near(c, Color::splat(0.84))));
}
