//! Regression tests for the loaders: the committed fuzz corpus (`fuzz/corpus/`) replayed through
//! the fuzz targets' own entry points on stable, and one test named for each bug the fuzzers or
//! the bad-input catalogue of docs/reliability.md found.

use std::path::Path;

use illum_scene::{MAX_TRIANGLES, load_str};

#[path = "../../../fuzz/src/scene.rs"]
mod entries;

#[path = "../../../fuzz/src/replay.rs"]
mod corpus;

/// Runs `entry` on every file of `target`'s committed corpus, naming the file that panics.
fn replay(target: &str, entry: fn(&[u8])) {
    corpus::replay(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz"), target, entry);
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

#[test]
fn the_ply_corpus_loads_without_panicking() {
    replay("scene_ply", entries::scene_ply);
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
    assert_eq!(err, "p.txt:1: 32888888888888881 patches is over the limit of 65536 (illum_core::teapot::MAX_PATCHES)");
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

/// SplitMix64, for the garbage inputs.
fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// `bytes` loaded as `m/NAME` (with `m/a.mtl` beside it, empty), through the byte decoder.
fn load_bytes(name: &str, bytes: &[u8]) -> Result<illum_scene::Scene, illum_scene::SceneError> {
    let mut files = illum_scene::MemoryFiles::new();
    files.insert(format!("m/{name}"), bytes);
    files.insert("m/a.mtl", "");
    illum_scene::load_from(Path::new(&format!("m/{name}")), &files).map(|(s, _)| s)
}

#[test]
fn every_prefix_of_a_scene_and_a_model_loads_or_fails_with_a_place() {
    // Truncated files: each prefix is a valid file or an error naming a line, never a panic.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for (name, path) in [("s.toml", "scenes/09_spotlight.toml"), ("a.obj", "assets/cornell-box/cornell_box.obj")] {
        let bytes = std::fs::read(root.join(path)).unwrap();
        for end in 0..bytes.len() {
            match load_bytes(name, &bytes[..end]) {
                Ok(scene) => entries::check_scene(&scene),
                Err(e) => assert!(e.location().is_some(), "{path} cut at {end}: {e}"),
            }
        }
    }
}

#[test]
fn binary_garbage_is_an_error_naming_the_file() {
    let mut state = 7;
    for round in 0..200 {
        let len = (splitmix(&mut state) % 2000) as usize;
        let bytes: Vec<u8> = (0..len).map(|_| splitmix(&mut state) as u8).collect();
        for name in ["g.toml", "g.obj"] {
            match load_bytes(name, &bytes) {
                Ok(scene) => entries::check_scene(&scene),
                Err(e) => assert!(e.to_string().starts_with(&format!("m/{name}:")), "round {round}: {e}"),
            }
        }
    }
    // Invalid UTF-8 in a scene file is an encoding error at its line; OBJ files read it as Latin-1
    // comments would be, with U+FFFD and a warning.
    let e = load_bytes("g.toml", b"[render]\nwidth = 64\n\xff\xfe\x00\n").unwrap_err().to_string();
    assert_eq!(e, "m/g.toml:3: not valid UTF-8 (save the file as UTF-8, or UTF-16 with a byte-order mark)");
}

#[test]
fn negative_counts_are_type_errors_at_their_column() {
    for (text, want) in [
        ("[[object]]\nshape = \"sphere\"\nlevel = -1\n", "s.toml:3:9: invalid value: integer `-1`, expected u32"),
        ("[render]\nwidth = -64\n", "s.toml:2:9: invalid value: integer `-64`, expected u32"),
        ("[[object]]\nshape = \"teapot\"\nresolution = 0\n", "s.toml:3:14: resolution must be at least 1, got 0"),
    ] {
        assert_eq!(error(text), want);
    }
}

#[test]
fn a_model_whose_mtllib_names_itself_is_read_once_as_a_library() {
    // No format includes itself: a scene names OBJ files, an OBJ names MTL files, an MTL names
    // only textures (not read). An OBJ listing itself as its MTL library is parsed once as MTL
    // (its statements unsupported there: warnings), so there is no cycle to follow.
    let obj = "mtllib a.obj\nusemtl x\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    let mut files = illum_scene::MemoryFiles::new();
    files.insert("m/a.obj", obj);
    let (scene, warnings) = illum_scene::load_from(Path::new("m/a.obj"), &files).unwrap();
    assert_eq!(scene.n_triangles(), 1);
    assert!(warnings.iter().any(|w| w.to_string().contains("unsupported statement `mtllib` ignored")), "{warnings:?}");
    // A scene whose mesh is the scene file itself: read as OBJ, it has no faces.
    let mut files = illum_scene::MemoryFiles::new();
    files.insert("m/s.toml", "[[object]]\nshape = \"mesh\"\nfile = \"s.toml\"\n");
    let e = illum_scene::load_from(Path::new("m/s.toml"), &files).unwrap_err().to_string();
    assert_eq!(e, "m/s.toml:3:8: m/s.toml has no faces to draw");
}

#[test]
fn absolute_and_parent_paths_are_followed_as_written() {
    // Like a compiler's #include: relative to the referring file, `..` allowed, an absolute path
    // as it is. A front end that must not read the disk passes its own FileSource.
    let tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    let mut files = illum_scene::MemoryFiles::new();
    files.insert("scenes/s.toml", "[[object]]\nshape = \"mesh\"\nfile = \"../models/t.obj\"\n");
    files.insert("scenes/../models/t.obj", tri);
    files.insert("/abs/u.obj", tri);
    files.insert("scenes/abs.toml", "[[object]]\nshape = \"mesh\"\nfile = \"/abs/u.obj\"\n");
    for scene in ["scenes/s.toml", "scenes/abs.toml"] {
        let (s, _) = illum_scene::load_from(Path::new(scene), &files).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.n_triangles(), 1, "{scene}");
    }
    files.insert("scenes/missing.toml", "[[object]]\nshape = \"mesh\"\nfile = \"/no/such.obj\"\n");
    let e = illum_scene::load_from(Path::new("scenes/missing.toml"), &files).unwrap_err().to_string();
    assert_eq!(e, "scenes/missing.toml:3:8: cannot read /no/such.obj");
}

#[test]
fn an_empty_scene_file_is_an_empty_scene_and_an_empty_model_an_error() {
    let (scene, warnings) = load_str("", "s.toml", None).unwrap();
    assert!(scene.objects.is_empty() && scene.lights.is_empty() && warnings.is_empty());
    entries::check_scene(&scene);
    for text in ["", "# only a comment\n", "v 0 0 0\nv 1 0 0\n"] {
        assert_eq!(load_str(text, "m.obj", None).unwrap_err().to_string(), "m.obj:1: no faces to draw");
    }
}

#[test]
fn issue_7_a_quad_folded_over_itself_gets_a_unit_normal() {
    // Found by the scene_obj fuzz target (fuzz/corpus/scene_obj/issue-7-folded-quad): the
    // corners (0,0,2) (2,0,0) (2,2,0) (2,0,0) make two triangles of opposite winding, whose
    // Newell normal is zero; with `s off` every corner got the zero vector as its normal.
    let obj = "v 0 0 2\nv 2 0 0\nv 2 2 0\nv 2 0 0\ns off\nf 1 2 3 4\n";
    let (scene, _) = load_str(obj, "fold.obj", None).unwrap();
    entries::check_scene(&scene);
    let mesh = &scene.objects[0].mesh;
    assert_eq!(mesh.n_triangles(), 2);
    let first = (mesh.positions[1] - mesh.positions[0]).cross(mesh.positions[2] - mesh.positions[0]).normalize();
    assert!(mesh.normals.iter().all(|n| n.abs_diff_eq(first, 1e-6)), "{:?}", mesh.normals);
}
