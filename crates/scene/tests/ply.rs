//! PLY files as models and as TOML meshes: the bunny as binary PLY (assets/bunny/bunny.ply, made
//! from bunny.obj by scripts/obj-to-ply.py) loads into the very scene the OBJ gives, in every
//! encoding, and a scene file can place a PLY mesh.

use std::path::{Path, PathBuf};

use illum_scene::{MemoryFiles, Scene, load, load_from, load_with_warnings};

fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets")
}

/// The parts of two scenes every backend reads, compared exactly.
fn assert_same_scene(a: &Scene, b: &Scene) {
    assert_eq!(a.objects.len(), b.objects.len());
    for (x, y) in a.objects.iter().zip(&b.objects) {
        assert_eq!(x.name, y.name);
        assert_eq!(*x.mesh, *y.mesh, "{}", x.name);
        assert_eq!(x.transform, y.transform);
        assert_eq!(x.color_material, y.color_material);
        assert_eq!(a.materials[x.material], b.materials[y.material]);
    }
    assert_eq!(a.camera, b.camera);
    assert_eq!(a.lights, b.lights);
    assert_eq!(a.lighting, b.lighting);
    assert_eq!(a.render, b.render);
}

#[test]
fn the_ply_bunny_is_the_obj_bunny() {
    let obj = load(&assets().join("bunny/bunny.obj")).unwrap();
    let (ply, warnings) = load_with_warnings(&assets().join("bunny/bunny.ply")).unwrap();
    let w: Vec<String> = warnings.iter().map(ToString::to_string).collect();
    let path = assets().join("bunny/bunny.ply");
    assert_eq!(w, [format!("{}:1: ignored vertex properties `confidence`, `intensity`", path.display())]);
    assert_eq!(ply.n_triangles(), 3674);
    assert_same_scene(&obj, &ply);
}

/// The bunny's PLY rewritten as ASCII and as big-endian binary, from the little-endian file's
/// values (the test's own small writer, so that the three encodings hold the same numbers).
fn reencode(ply: &[u8], ascii: bool) -> Vec<u8> {
    let end = ply.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    let header = std::str::from_utf8(&ply[..end]).unwrap();
    let count = |name: &str| -> usize {
        header.lines().find_map(|l| l.strip_prefix(&format!("element {name} "))).unwrap().parse().unwrap()
    };
    let (n_vertices, n_faces) = (count("vertex"), count("face"));
    let format = if ascii { "ascii" } else { "binary_big_endian" };
    let mut out = header.replace("binary_little_endian", format).into_bytes();
    let mut pos = end;
    let f32_at = |pos: &mut usize| {
        let v = f32::from_le_bytes(ply[*pos..*pos + 4].try_into().unwrap());
        *pos += 4;
        v
    };
    for _ in 0..n_vertices {
        let v: Vec<f32> = (0..5).map(|_| f32_at(&mut pos)).collect();
        if ascii {
            // `{:?}` prints the shortest text that reads back as the same f32.
            let line: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
            out.extend(format!("{}\n", line.join(" ")).bytes());
        } else {
            v.iter().for_each(|x| out.extend(x.to_be_bytes()));
        }
    }
    for _ in 0..n_faces {
        let n = ply[pos] as usize;
        pos += 1;
        let idx: Vec<i32> =
            (0..n).map(|k| i32::from_le_bytes(ply[pos + 4 * k..pos + 4 * k + 4].try_into().unwrap())).collect();
        pos += 4 * n;
        if ascii {
            let line: Vec<String> = idx.iter().map(ToString::to_string).collect();
            out.extend(format!("{n} {}\n", line.join(" ")).bytes());
        } else {
            out.push(n as u8);
            idx.iter().for_each(|i| out.extend(i.to_be_bytes()));
        }
    }
    assert_eq!(pos, ply.len());
    out
}

#[test]
fn ascii_and_big_endian_bunnies_are_the_same_scene() {
    let little = std::fs::read(assets().join("bunny/bunny.ply")).unwrap();
    let mut files = MemoryFiles::new();
    files.insert("a/little.ply", little.clone());
    files.insert("a/ascii.ply", reencode(&little, true));
    files.insert("a/big.ply", reencode(&little, false));
    let (reference, _) = load_from(Path::new("a/little.ply"), &files).unwrap();
    for name in ["a/ascii.ply", "a/big.ply"] {
        let (scene, _) = load_from(Path::new(name), &files).unwrap();
        for (x, y) in reference.objects.iter().zip(&scene.objects) {
            assert_eq!(*x.mesh, *y.mesh, "{name}");
        }
    }
}

#[test]
fn a_scene_file_places_a_ply_mesh_with_its_options() {
    let mut files = MemoryFiles::new();
    files.insert("s/bunny.ply", std::fs::read(assets().join("bunny/bunny.ply")).unwrap());
    let scene = |files: &mut MemoryFiles, extra: &str| {
        let text = format!(
            "[material.clay]\nk_d = 0.7\n[[object]]\nshape = \"mesh\"\nfile = \"bunny.ply\"\nmaterial = \"clay\"\n\
             translate = [1, 0, 0]\n{extra}"
        );
        files.insert("s/scene.toml", text);
        load_from(Path::new("s/scene.toml"), files)
    };
    let (smooth, _) = scene(&mut files, "").unwrap();
    assert_eq!(smooth.n_triangles(), 3674);
    assert_eq!(smooth.materials[smooth.objects[0].material].name, "clay");
    assert_eq!(smooth.objects[0].transform.w_axis.x, 1.0);
    let (flat, _) = scene(&mut files, "smooth = false\n").unwrap();
    assert_eq!(flat.objects[0].mesh.positions.len(), 3 * 3674, "face normals: a vertex per corner");
    let err = scene(&mut files, "materials = { a = \"clay\" }\n").unwrap_err().to_string();
    assert!(err.starts_with("s/scene.toml:8:13: s/bunny.ply has no materials to replace"), "{err}");
}
