//! The bad-input catalogue of docs/reliability.md, the entries that need a renderer: models the
//! loader accepts with a warning (zero-length and overflowing normals, degenerate triangles,
//! nothing in view) render with every backend to finite pixels.

use std::path::Path;

use illum_core::Image;
use illum_pathtrace::PathTracer;
use illum_raster::Rasterizer;
use illum_raytrace::Whitted;
use illum_scene::{MemoryFiles, NoProgress, Renderer, Scene, ShadingMode, load_from};

/// `obj` loaded as `m/a.obj`, at 48 × 48.
fn model(obj: &str) -> (Scene, Vec<String>) {
    let mut files = MemoryFiles::new();
    files.insert("m/a.obj", obj);
    let (mut scene, warnings) = load_from(Path::new("m/a.obj"), &files).unwrap_or_else(|e| panic!("{e}\n{obj}"));
    scene.render.width = 48;
    scene.render.height = 48;
    (scene, warnings.iter().map(ToString::to_string).collect())
}

/// Renders `scene` in every raster shading mode and with both ray tracers; every pixel must be
/// finite.
fn assert_renders_finite(what: &str, scene: &Scene) {
    let mut images: Vec<(String, Image)> = Vec::new();
    for mode in ShadingMode::ALL {
        let mut s = scene.clone();
        s.render.shading = mode;
        images.push((mode.name().to_owned(), Rasterizer.render(&s, &NoProgress)));
    }
    images.push(("raytrace".into(), Whitted::default().render(scene, &NoProgress)));
    images.push(("path".into(), PathTracer { spp: 2, ..PathTracer::default() }.render(scene, &NoProgress)));
    for (name, image) in images {
        let bad = image.pixels.iter().position(|c| !c.to_array().iter().all(|x| x.is_finite()));
        if let Some(k) = bad {
            panic!("{what}, {name}: pixel {k} is {:?}", image.pixels[k]);
        }
    }
}

const SQUARE: &str = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n";

#[test]
fn zero_length_normals_are_replaced_by_the_face_normal() {
    let (scene, warnings) = model(&format!("{SQUARE}vn 0 0 0\nf 1//1 2//1 3//1 4//1\n"));
    assert!(warnings.iter().any(|w| w.contains("zero")), "{warnings:?}");
    let normals = &scene.objects[0].mesh.normals;
    assert!(normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-6), "{normals:?}");
    assert_renders_finite("vn 0 0 0", &scene);
}

#[test]
fn issue_7_normals_whose_squared_length_overflows_are_still_unit_vectors() {
    // |(10³⁰, 10³⁰, 10³⁰)|² overflows f32, and `normalize` gave the zero vector: a zero normal
    // in the mesh, which the loader promises never to hand a backend.
    let (scene, _) = model(&format!("{SQUARE}vn 1e30 1e30 1e30\nf 1//1 2//1 3//1 4//1\n"));
    let normals = &scene.objects[0].mesh.normals;
    assert!(normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-5), "{normals:?}");
    assert_renders_finite("vn 1e30 1e30 1e30", &scene);
}

#[test]
fn degenerate_triangles_are_dropped_and_the_rest_renders() {
    let obj = format!("{SQUARE}v 2 2 0\nv 3 3 0\nf 1 2 3\nf 3 5 6\nf 1 1 2\nf 4 4 4\n");
    let (scene, warnings) = model(&obj);
    assert_eq!(scene.n_triangles(), 1);
    assert!(warnings.iter().any(|w| w.contains("dropped 3 zero-area triangle(s)")), "{warnings:?}");
    assert_renders_finite("degenerate triangles", &scene);
}

#[test]
fn a_tiny_or_far_away_model_renders() {
    // A model 10⁻⁶ across, and one 10¹² away from the origin: the framing camera still finds them.
    for obj in ["v 0 0 0\nv 1e-6 0 0\nv 0 1e-6 0\nf 1 2 3\n", "v 1e12 0 0\nv 1.000001e12 0 0\nv 1e12 1e6 0\nf 1 2 3\n"]
    {
        let (scene, _) = model(obj);
        assert_renders_finite(obj, &scene);
    }
}

#[test]
fn an_empty_scene_renders_its_background() {
    let (mut scene, _) = illum_scene::load_str("[render]\nbackground = 0.25\n", "e.toml", None).unwrap();
    scene.render.width = 8;
    scene.render.height = 8;
    assert_renders_finite("an empty scene", &scene);
    let image = Rasterizer.render(&scene, &NoProgress);
    assert!(image.pixels.iter().all(|&c| c == illum_core::Color::splat(0.25)));
}
