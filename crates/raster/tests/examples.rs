//! Golden images of the examples in scenes/ (the lecture's order), rendered at half size.
//!
//! Tolerance: at most 0.1 % of pixels may differ by more than 2/255 in a channel, which absorbs
//! last-bit differences of libm between machines but not a changed picture. `UPDATE_GOLDEN=1
//! cargo test -p illum-raster --test examples` rewrites them; look at them before committing.

use std::path::{Path, PathBuf};

use illum_raster::Rasterizer;
use illum_scene::{NoProgress, Renderer};
use illum_testkit::{Tolerance, assert_golden};

fn scenes() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("the scenes/ folder")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_example_matches_its_golden_image() {
    let files = scenes();
    assert!(files.len() >= 14, "found {} scenes", files.len());
    for path in files {
        let mut scene = illum_scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        scene.render.width = (scene.render.width / 2).max(1);
        scene.render.height = (scene.render.height / 2).max(1);
        let image = Rasterizer.render(&scene, &NoProgress);
        assert!(image.is_finite());
        let name = path.file_stem().and_then(|s| s.to_str()).expect("a UTF-8 file name");
        assert_golden!(&image, name, Tolerance { channel: 2.0 / 255.0, bad_pixels: 0.001 });
    }
}
