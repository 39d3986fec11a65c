//! The golden-image machinery tested on itself: within tolerance passes, a differing image fails
//! and leaves its pictures, update mode writes goldens, bad inputs are errors.

use std::fs;
use std::path::PathBuf;

use illum_core::{Color, Image};
use illum_imageio::{Transfer, load_png};
use illum_testkit::{GoldenDir, GoldenError, GoldenOutcome, Tolerance, assert_golden};

/// A fresh scratch directory for one test, with a golden dir and a diff dir inside.
fn scratch(name: &str) -> (PathBuf, GoldenDir) {
    let root = std::env::temp_dir().join(format!("illum-testkit-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&root);
    let golden = GoldenDir::new(root.join("golden")).with_diff_dir(root.join("diff")).updating(false);
    (root, golden)
}

/// A 16×16 gradient.
fn gradient() -> Image {
    let mut image = Image::new(16, 16, Color::BLACK);
    for y in 0..16 {
        for x in 0..16 {
            image.set(x, y, Color::new(x as f32 / 15.0, y as f32 / 15.0, 0.5));
        }
    }
    image
}

#[test]
fn missing_golden_fails_then_update_writes_it_then_it_matches() {
    let (root, golden) = scratch("update");
    let image = gradient();
    let err = golden.check(&image, "grad", Tolerance::EXACT).unwrap_err();
    let GoldenError::Missing { actual, .. } = &err else { panic!("expected Missing, got {err:?}") };
    assert!(err.to_string().contains("UPDATE_GOLDEN=1"), "{err}");
    assert_eq!(load_png(actual, Transfer::Identity).unwrap().width, 16);

    let outcome = golden.clone().updating(true).check(&image, "grad", Tolerance::EXACT).unwrap();
    assert!(matches!(outcome, GoldenOutcome::Updated(ref p) if p == &golden.path("grad")), "{outcome:?}");
    let outcome = golden.check(&image, "grad", Tolerance::EXACT).unwrap();
    assert!(matches!(outcome, GoldenOutcome::Matched(ref s) if s.is_identical()), "{outcome:?}");
    golden.assert(&image, "grad", Tolerance::EXACT);
    fs::remove_dir_all(root).unwrap();
}

#[test]
fn within_tolerance_passes_and_beyond_fails_with_pictures_and_stats() {
    let (root, golden) = scratch("tolerance");
    let image = gradient();
    golden.clone().updating(true).check(&image, "grad", Tolerance::EXACT).unwrap();

    // Two pixels off by 3 steps, one by 1 step: 2 of 256 are over 2/255.
    let mut changed = image.clone();
    let bump = |c: Color, steps: f32| Color::new(c.r, c.g, c.b + steps / 255.0);
    changed.set(0, 0, bump(changed.get(0, 0), 3.0));
    changed.set(5, 5, bump(changed.get(5, 5), 3.0));
    changed.set(9, 9, bump(changed.get(9, 9), 1.0));

    let loose = Tolerance { channel: 2.0 / 255.0, bad_pixels: 2.0 / 256.0 };
    golden.check(&changed, "grad", loose).unwrap();
    golden.check(&changed, "grad", Tolerance { channel: 3.0 / 255.0, bad_pixels: 0.0 }).unwrap();

    let strict = Tolerance { channel: 2.0 / 255.0, bad_pixels: 1.0 / 256.0 };
    let err = golden.check(&changed, "grad", strict).unwrap_err();
    let GoldenError::Differs(m) = &err else { panic!("expected Differs, got {err:?}") };
    let msg = err.to_string();
    for needle in ["2 of 256 pixels", "more than 2/255", "max difference 3/255", "grad.actual.png", "grad.diff.png"] {
        assert!(msg.contains(needle), "`{needle}` not in: {msg}");
    }
    assert_eq!(load_png(&m.actual, Transfer::Identity).unwrap(), load_png_quantised(&changed));
    assert_eq!(load_png(&m.expected, Transfer::Identity).unwrap(), load_png_quantised(&image));
    let diff = load_png(&m.diff, Transfer::Identity).unwrap();
    assert_eq!(diff.get(0, 0), Color::new(1.0, 0.0, 1.0)); // over tolerance
    assert_eq!(diff.get(9, 9), Color::splat(16.0 / 255.0)); // 1 step, amplified ×16
    // Equal pixels show the expected image at a fifth: 0.5·0.2 = 0.1 → 26/255 in blue.
    assert_eq!(diff.get(1, 0).b, 26.0 / 255.0);
    fs::remove_dir_all(root).unwrap();
}

/// `image` as it reads back from its PNG.
fn load_png_quantised(image: &Image) -> Image {
    let mut bytes = Vec::new();
    illum_imageio::encode_png(image, Transfer::Identity, &mut bytes).unwrap();
    illum_imageio::decode_png(std::io::Cursor::new(bytes), Transfer::Identity).unwrap()
}

#[test]
fn a_different_size_fails_and_update_mode_replaces_it() {
    let (root, golden) = scratch("size");
    golden.clone().updating(true).check(&gradient(), "g", Tolerance::EXACT).unwrap();
    let small = Image::new(8, 4, Color::WHITE);
    let err = golden.check(&small, "g", Tolerance { channel: 1.0, bad_pixels: 1.0 }).unwrap_err();
    assert!(matches!(err, GoldenError::SizeMismatch { expected: (16, 16), found: (8, 4), .. }), "{err:?}");
    assert!(err.to_string().contains("16x16 but the image is 8x4"), "{err}");
    golden.clone().updating(true).check(&small, "g", Tolerance::EXACT).unwrap();
    golden.check(&small, "g", Tolerance::EXACT).unwrap();
    fs::remove_dir_all(root).unwrap();
}

#[test]
fn bad_names_and_broken_goldens_are_errors() {
    let (root, golden) = scratch("bad");
    for name in ["", "../escape", "a b", "x.png"] {
        let err = golden.check(&gradient(), name, Tolerance::EXACT).unwrap_err();
        assert!(matches!(err, GoldenError::BadName { .. }), "{name}: {err:?}");
    }
    fs::create_dir_all(root.join("golden")).unwrap();
    fs::write(golden.path("junk"), b"not a png").unwrap();
    let err = golden.check(&gradient(), "junk", Tolerance::EXACT).unwrap_err();
    assert!(err.to_string().contains("junk.png"), "{err}");
    fs::remove_dir_all(root).unwrap();
}

#[test]
fn the_macro_finds_this_crates_own_golden() {
    // crates/testkit/tests/golden/testkit_checker.png: a 4×4 checkerboard, committed.
    let mut image = Image::new(4, 4, Color::BLACK);
    for y in 0..4 {
        for x in 0..4 {
            if (x + y) % 2 == 0 {
                image.set(x, y, Color::WHITE);
            }
        }
    }
    assert_golden!(&image, "testkit_checker", Tolerance::EXACT);
}
