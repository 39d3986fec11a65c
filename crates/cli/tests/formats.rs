//! The model formats end to end: a PLY renders as the OBJ of the same mesh does, pixel for
//! pixel, in every backend, and `illum render model.ply` works with no other input.

use std::path::{Path, PathBuf};
use std::process::Command;

use illum_raster::Rasterizer;
use illum_scene::{NoProgress, Renderer, Scene, ShadingMode, load};

fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets")
}

fn small(mut scene: Scene) -> Scene {
    scene.render.width = 96;
    scene.render.height = 96;
    scene
}

#[test]
fn the_ply_bunny_renders_as_the_obj_bunny_pixel_for_pixel() {
    let obj = small(load(&assets().join("bunny/bunny.obj")).unwrap());
    let ply = small(load(&assets().join("bunny/bunny.ply")).unwrap());
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        let (mut a, mut b) = (obj.clone(), ply.clone());
        a.render.shading = mode;
        b.render.shading = mode;
        let (ia, ib) = (Rasterizer.render(&a, &NoProgress), Rasterizer.render(&b, &NoProgress));
        assert!(ia.pixels.iter().filter(|c| c.max_component() > 0.0).count() > 1000, "the bunny is drawn");
        assert_eq!(ia, ib, "{mode:?}");
    }
    let whitted = illum_raytrace::Whitted::default();
    let traced = whitted.render(&obj, &NoProgress);
    assert!(traced.pixels.iter().filter(|c| c.max_component() > 0.0).count() > 1000, "the bunny is traced");
    assert_eq!(traced, whitted.render(&ply, &NoProgress), "Whitted");
    let path = illum_pathtrace::PathTracer { spp: 2, ..Default::default() };
    assert_eq!(path.render(&obj, &NoProgress), path.render(&ply, &NoProgress), "path tracer");
}

#[test]
fn illum_renders_a_ply_with_no_other_input() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("formats-ply");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("bunny.png");
    let ply = assets().join("bunny/bunny.ply");
    let run = Command::new(env!("CARGO_BIN_EXE_illum"))
        .args(["render", ply.to_str().unwrap(), "--size", "64x48", "-q", "-o", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let image = illum_imageio::load_png(&out, illum_imageio::Transfer::Identity).unwrap();
    assert_eq!((image.width, image.height), (64, 48));
    // Framed for 64×48: the bunny is in the middle and the corners are background.
    assert!(image.get(32, 24).max_component() > 0.0);
    assert_eq!(image.get(0, 0).max_component(), 0.0);
}
