//! Regression tests for the loaders: the committed fuzz corpus (`fuzz/corpus/`) replayed through
//! the fuzz targets' own entry points on stable, and one test named for each bug the fuzzers or
//! the bad-input catalogue of docs/reliability.md found.

use std::path::{Path, PathBuf};

use illum_scene::{MAX_TRIANGLES, load_str};

#[path = "../../../fuzz/src/scene.rs"]
mod entries;

fn corpus(target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus").join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("a readable directory entry").path())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{} has no seeds", dir.display());
    files.into_iter().map(|p| (p.clone(), std::fs::read(&p).expect("a readable corpus file"))).collect()
}

/// Runs `entry` on every file of `target`'s corpus, naming the file that panics.
fn replay(target: &str, entry: fn(&[u8])) {
    for (path, bytes) in corpus(target) {
        if std::panic::catch_unwind(|| entry(&bytes)).is_err() {
            panic!("fuzz corpus file {} panics", path.display());
        }
    }
}

#[test]
fn the_toml_corpus_loads_without_panicking() {
    replay("scene_toml", entries::scene_toml);
}

#[test]
fn the_obj_corpus_loads_without_panicking() {
    replay("scene_obj", entries::scene_obj);
}

#[test]
fn the_mtl_corpus_parses_without_panicking() {
    replay("mtl", entries::mtl);
}

#[test]
fn the_newell_corpus_parses_without_panicking() {
    replay("newell", entries::newell);
}

fn error(text: &str) -> String {
    match load_str(text, "s.toml", None) {
        Ok((scene, _)) => panic!("loaded {} triangles from\n{text}", scene.n_triangles()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn issue_7_teapot_resolution_near_u32_max_is_over_the_triangle_limit() {
    // 2 · 32 · n² overflowed u64 for n ≥ 2³¹: a panic in debug builds, a wrapped count in release.
    let e = error("[[object]]\nshape = \"teapot\"\nresolution = 4294967295\n");
    assert!(e.contains(&format!("over the limit of {MAX_TRIANGLES}")), "{e}");
    assert!(e.starts_with("s.toml:1:1:"), "{e}");
}

#[test]
fn issue_7_huge_plane_sphere_and_torus_counts_are_over_the_triangle_limit() {
    for shape in [
        "shape = \"plane\"\ncells = 4294967295",
        "shape = \"uv_sphere\"\nslices = 4294967295\nstacks = 4294967295",
        "shape = \"torus\"\nslices = 4294967295\nrings = 4294967295",
    ] {
        let e = error(&format!("[[object]]\n{shape}\n"));
        assert!(e.contains(&format!("over the limit of {MAX_TRIANGLES}")), "{shape}: {e}");
    }
}

#[test]
fn issue_7_a_huge_patch_count_is_refused_before_allocating() {
    // Found by the newell fuzz target (fuzz/corpus/newell/issue-7-huge-patch-count): the count
    // went straight to Vec::with_capacity, asking for 10¹⁶ bytes.
    let err = illum_scene::patches::parse_newell("32888888888888881\n1,1,1\n", "p.txt").unwrap_err().to_string();
    assert_eq!(
        err,
        "p.txt:1: 32888888888888881 patches is over the limit of 65536 (illum_scene::patches::MAX_PATCHES)"
    );
    let text = "1\n1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1\n1048577\n0,0,0\n";
    let err = illum_scene::patches::parse_newell(text, "p.txt").unwrap_err().to_string();
    assert!(err.starts_with("p.txt:3: 1048577 control points is over the limit of 1048576"), "{err}");
}

#[test]
fn issue_7_a_normal_whose_squared_length_overflows_keeps_its_direction() {
    // `vn 1e30 1e30 1e30`: |n|² is infinite in f32 and glam's normalize gave (0, 0, 0).
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 1e30 0 1e30\nvn 0 0 1e-30\nf 1//1 2//1 3//2\n";
    let (scene, warnings) = load_str(obj, "n.obj", None).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    let normals = &scene.objects[0].mesh.normals;
    let h = std::f32::consts::FRAC_1_SQRT_2;
    assert!(normals[..2].iter().all(|n| (n.x - h).abs() < 1e-6 && n.y == 0.0 && (n.z - h).abs() < 1e-6), "{normals:?}");
    assert_eq!(normals[2], illum_core::Vec3::Z);
}
