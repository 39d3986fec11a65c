//! The rasterizer under the OpenGL lighting model against Mesa's llvmpipe: the lecture's sphere
//! at level 5, 512×512, one distant light, in GL_SMOOTH and GL_FLAT (bench/README.md has the
//! scene; bench/mesa/reference/ the frames, made by `scripts/bench-mesa.sh --reference`).

use std::path::Path;

use illum_core::{Color, Vec3};
use illum_lighting::{Light, LightingModel};
use illum_raster::Rasterizer;
use illum_scene::{FlatNormal, NoProgress, Renderer, Scene, ShadingMode};
use illum_testkit::DiffStats;

fn gl_scene(shading: ShadingMode) -> Scene {
    let mut scene = Scene::lecture_sphere(5);
    scene.render.width = 512;
    scene.render.height = 512;
    scene.render.shading = shading;
    scene.render.flat_normal = FlatNormal::ProvokingVertex; // what glShadeModel(GL_FLAT) does
    scene.lighting = LightingModel::opengl();
    scene.lights = vec![Light { specular: Color::WHITE, ..Light::distant(Vec3::ONE, Color::WHITE) }];
    // gluPerspective(45, 1, 1, 10) and gluLookAt((0, 0, 3), origin, +y), as Scene::lecture_sphere.
    scene
}

fn compare(shading: ShadingMode, reference: &str) -> DiffStats {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../bench/mesa/reference").join(reference);
    let mesa =
        illum_imageio::load_png(&path, illum_imageio::Transfer::Identity).expect("the committed reference frame");
    let ours = Rasterizer.render(&gl_scene(shading), &NoProgress);
    DiffStats::between(&ours, &mesa).expect("same size")
}

#[test]
fn gouraud_under_the_gl_model_matches_llvmpipe_smooth() {
    let s = compare(ShadingMode::Gouraud, "sphere-level5-512-smooth.png");
    // Tolerance: llvmpipe and softpipe differ from each other by up to RMSE 0.7 with every pixel
    // within 1 except edge pixels (FACTS.md); hold illum to that spread, the goal of issue 3:
    // RMSE ≤ 0.7 (8-bit steps) and ≥ 99.99 % of pixels within 1. Measured: RMSE 0.015, max 1.
    assert!(
        s.rmse() <= 0.7 && s.share_within(1) >= 0.9999,
        "rmse {:.3}, within 1: {:.5}, max {}",
        s.rmse(),
        s.share_within(1),
        s.max_diff()
    );
}

#[test]
fn provoking_vertex_flat_matches_llvmpipe_flat() {
    let s = compare(ShadingMode::Flat, "sphere-level5-512-flat.png");
    // Measured: RMSE 0.013, all but 3 pixels (edge pixels) within 1.
    assert!(
        s.rmse() <= 0.7 && s.share_within(1) >= 0.9999,
        "rmse {:.3}, within 1: {:.5}, max {}",
        s.rmse(),
        s.share_within(1),
        s.max_diff()
    );
}
