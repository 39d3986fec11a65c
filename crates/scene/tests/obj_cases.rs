//! The OBJ/MTL reader against real files: the parser edge cases of tinyobjloader and assimp
//! (tests/data/obj-cases, see tests/data/PROVENANCE.md), the bunny, the Cornell box and the
//! unwelded npm teapot.

use std::path::{Path, PathBuf};

use illum_core::normals::polygon_normal;
use illum_core::{Color, Vec3};
use illum_lighting::ColorMaterial;
use illum_scene::{MemoryFiles, Scene, SceneError, Warning, load_from, load_with_warnings};

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(rel)
}

fn asset(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets").join(rel)
}

fn load(path: &Path) -> (Scene, Vec<String>) {
    let (scene, warnings) = load_with_warnings(path).unwrap_or_else(|e| panic!("{e}"));
    (scene, warnings.iter().map(Warning::to_string).collect())
}

/// What loading each case gives: objects and triangles, or the start of the error message
/// after `file:`.
enum Expect {
    Ok(usize, usize),
    Err(&'static str),
}

use Expect::{Err, Ok};

const CASES: &[(&str, Expect)] = &[
    ("assimp/box_UTF16BE.obj", Ok(1, 12)),
    ("assimp/box_without_lineending.obj", Ok(1, 12)),
    ("assimp/concave_polygon.obj", Ok(1, 64)),
    ("assimp/cube_with_vertexcolors.obj", Ok(1, 12)),
    ("assimp/empty_mat.obj", Ok(1, 256)),
    ("assimp/multiple_spaces.obj", Ok(1, 1)),
    ("assimp/number_formats.obj", Err("11: bad number `3.1+e2`")),
    ("assimp/testmixed.obj", Ok(1, 12)),
    ("catmark_torus_creases0.obj", Err("62: normal index 1 is out of range: the file has 0 normals")),
    ("colorspace-issue-184.obj", Ok(1, 1)),
    ("cornell_box.obj", Ok(8, 36)),
    ("cornell_box_multimaterial.obj", Ok(9, 36)),
    ("cube-vertex-w-component.obj", Ok(6, 12)),
    ("cube-vertexcol.obj", Ok(6, 12)),
    ("cube.obj", Ok(6, 12)),
    ("invalid-face-definition.obj", Err("15: a face needs at least 3 vertices, found 1")),
    (
        "invalid-relative-texture-index.obj",
        Err("2: relative texture coordinate index -2 is out of range: only 1 texture coordinates so far"),
    ),
    ("invalid-relative-vertex-index.obj", Err("1: relative vertex index -4 is out of range: only 0 vertices so far")),
    ("issue-138.obj", Ok(2, 12)),
    ("issue-140-zero-face-idx.obj", Err("16: vertex index 0 is invalid (OBJ indices start at 1)")),
    ("issue-161-inconsistent-f.obj", Ok(1, 12)),
    ("issue-162-smoothing-group.obj", Ok(2, 12)),
    ("issue-235-usemtl-then-o.obj", Ok(2, 2)),
    ("issue-244-mtl-searchpaths.obj", Ok(2, 2)),
    ("issue-246-usemtl-whitespace.obj", Ok(1, 1)),
    ("issue-248-texres-texopt.obj", Ok(6, 12)),
    ("issue-295-trianguation-failure.obj", Ok(1, 28)),
    ("issue-319-002.obj", Ok(1, 13)),
    ("issue-319-003.obj", Ok(1, 8)),
    ("issue-330.obj", Ok(1, 3)),
    ("issue-356-leading-spaces-newmtl.obj", Err("1: no faces to draw")),
    ("issue-92.obj", Ok(1, 1)),
    ("issue-95-2.obj", Ok(1, 1)),
    ("issue-95.obj", Ok(1, 1)),
    ("leading-decimal-dot-issue-201.obj", Ok(1, 1)),
    ("leading-zero-in-exponent-notation-issue-210.obj", Ok(1, 1)),
    ("line-prim.obj", Err("1: no faces to draw")),
    ("map-bump.obj", Ok(2, 400)),
    ("missing_material_file.obj", Ok(8, 36)),
    ("mtl filename with whitespace issue46.obj", Ok(6, 12)),
    ("mtllib-multiple-files-issue-112.obj", Ok(1, 1)),
    ("no_material.obj", Ok(8, 36)),
    ("norm-texopt.obj", Ok(1, 1)),
    ("pbr-mat-ext.obj", Ok(1, 2)),
    ("points-prim.obj", Err("1: no faces to draw")),
    ("refl.obj", Ok(6, 12)),
    ("skin-weight.obj", Ok(6, 12)),
    ("smoothing-group-two-squares.obj", Err("21: normal index 1 is out of range: the file has 0 normals")),
    ("smoothing-normal.obj", Ok(2, 6)),
    ("test-nan.obj", Err("12: `nan` is not a finite number")),
    ("texture-filename-with-whitespace.obj", Ok(6, 12)),
    ("texture-options-issue-85.obj", Ok(1, 1)),
    ("tr-and-d-issue-43.obj", Ok(2, 400)),
    ("usemtl-issue-104.obj", Ok(1, 6)),
    ("usemtl-issue-68.obj", Ok(2, 400)),
];

#[test]
fn every_obj_case_loads_or_fails_with_its_documented_error() {
    for (file, expect) in CASES {
        let path = data(&format!("obj-cases/{file}"));
        let result = load_with_warnings(&path);
        match (expect, result) {
            (Ok(n_objects, n_triangles), std::result::Result::Ok((scene, _))) => {
                assert_eq!((scene.objects.len(), scene.n_triangles()), (*n_objects, *n_triangles), "{file}");
                for o in &scene.objects {
                    assert_eq!(o.mesh.normals.len(), o.mesh.positions.len(), "{file}");
                    assert!(o.mesh.normals.iter().all(|n| n.is_normalized()), "{file}: unit normals");
                }
            }
            (Err(want), std::result::Result::Err(e)) => {
                let want = format!("{}:{want}", path.display());
                assert!(e.to_string().starts_with(&want), "{file}: got {e}, want {want}");
            }
            (Ok(..), std::result::Result::Err(e)) => panic!("{file}: {e}"),
            (Err(want), std::result::Result::Ok(_)) => panic!("{file}: loaded, but expected {want}"),
        }
    }
}

#[test]
fn the_case_table_covers_every_obj_file() {
    let mut files = Vec::new();
    for dir in ["obj-cases", "obj-cases/assimp"] {
        for e in std::fs::read_dir(data(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "obj") {
                let rel = p.strip_prefix(data("obj-cases")).unwrap().to_str().unwrap().to_owned();
                files.push(rel);
            }
        }
    }
    files.sort();
    let mut listed: Vec<String> = CASES.iter().map(|(f, _)| (*f).to_owned()).collect();
    listed.sort();
    assert_eq!(files, listed);
}

#[test]
fn bunny_has_3674_smooth_triangles() {
    let (scene, warnings) = load(&asset("bunny/bunny.obj"));
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(scene.objects.len(), 1);
    assert_eq!(scene.objects[0].name, "bunny");
    assert_eq!(scene.n_triangles(), 3674);
    let b = scene.bounds();
    assert!((b.min.y - -0.003).abs() < 1e-3 && (b.max.y - 9.65).abs() < 1e-2, "{b:?}");
    // Watertight and wound outwards: the signed volume is positive.
    let mesh = &scene.objects[0].mesh;
    let volume: f32 = (0..mesh.n_triangles())
        .map(|t| {
            let [a, b, c] = mesh.corners(t);
            a.dot(b.cross(c)) / 6.0
        })
        .sum();
    assert!(volume > 100.0, "{volume}");
    // Vertex normals are averages: each agrees with the faces around it.
    for t in 0..mesh.n_triangles() {
        let n = mesh.face_normal(t);
        assert!(mesh.triangles[t].iter().all(|&v| mesh.normals[v as usize].dot(n) > 0.0), "triangle {t}");
    }
    // The default view frames it from the front, and lights it with the two-light rig.
    assert_eq!(illum_scene::default_view_from(&scene.objects), illum_scene::DEFAULT_VIEW_FROM);
    assert_eq!(scene.lights.len(), 2);
    assert!(scene.camera.eye.z > b.max.z && scene.camera.near > 0.0 && scene.camera.far > scene.camera.near);
}

#[test]
fn cornell_box_resolves_negative_indices_and_reads_its_lamp_as_emission() {
    let (scene, warnings) = load(&asset("cornell-box/cornell_box.obj"));
    let names: Vec<&str> = scene.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(
        names,
        ["floor", "light", "ceiling", "back_wall", "green_wall", "red_wall", "short_block", "tall_block"]
    );
    let tris: Vec<usize> = scene.objects.iter().map(|o| o.mesh.n_triangles()).collect();
    assert_eq!(tris, [6, 2, 2, 2, 2, 2, 10, 10]);
    // `f -4 -3 -2 -1` after the light's four `v` lines names exactly those four.
    let light = &scene.objects[1];
    let mut corners: Vec<Vec3> = light.mesh.positions.clone();
    corners.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.z.total_cmp(&b.z)));
    assert_eq!(
        corners,
        [
            Vec3::new(213.0, 548.0, 227.0),
            Vec3::new(213.0, 548.0, 332.0),
            Vec3::new(343.0, 548.0, 227.0),
            Vec3::new(343.0, 548.0, 332.0)
        ]
    );
    // The light faces down into the box.
    assert!(light.mesh.face_normal(0).abs_diff_eq(-Vec3::Y, 1e-6));
    let material = |i: usize| &scene.materials[scene.objects[i].material];
    assert_eq!(material(1).name, "light");
    assert_eq!(material(1).material.emission, Color::splat(20.0));
    assert_eq!(material(4).material.k_d, Color::new(0.0, 1.0, 0.0));
    assert_eq!(material(5).material.k_d, Color::new(1.0, 0.0, 0.0));
    // Blocks keep their edges: the 60° default crease leaves every normal a face normal.
    let block = &scene.objects[7].mesh;
    for t in 0..block.n_triangles() {
        let n = block.face_normal(t);
        assert!(block.triangles[t].iter().all(|&v| block.normals[v as usize].abs_diff_eq(n, 1e-5)));
    }
    // The box is open at −z, its walls facing inwards: the default view looks in from there.
    assert!(scene.camera.eye.z < 0.0, "{:?}", scene.camera);
    assert_eq!(scene.camera.target, scene.bounds().center());
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].contains("cornell_box.mtl:22: material `light`: Ka [20.0, 20.0, 20.0] is over 1"));
}

#[test]
fn unwelded_teapot_is_welded_before_averaging() {
    // 792 vertices in the file, 263 of them repeats at patch seams: 529 places.
    let distinct = |positions: &[Vec3]| {
        let mut d: Vec<[u32; 3]> = positions.iter().map(|p| p.to_array().map(f32::to_bits)).collect();
        d.sort_unstable();
        d.dedup();
        d.len()
    };
    let (scene, _) = load(&data("teapot/teapot.obj"));
    assert_eq!(scene.n_triangles(), 992);
    assert_eq!(distinct(&scene.objects[0].mesh.positions), 529);
    // Averaged with no crease, one normal per place: no seam between the patches.
    let toml = "[[object]]\nshape = \"mesh\"\nfile = \"teapot/teapot.obj\"\ncrease_angle = 180\n";
    let (scene, _) = illum_scene::load_str(toml, "teapot.toml", Some(&data(""))).unwrap();
    let mesh = &scene.objects[0].mesh;
    assert_eq!(mesh.positions.len(), 529);
    assert_eq!(mesh.n_triangles(), 992);
}

#[test]
fn concave_polygon_is_ear_clipped_into_n_minus_2_triangles_of_its_area() {
    let text = std::fs::read_to_string(data("obj-cases/assimp/concave_polygon.obj")).unwrap();
    let vertices: Vec<Vec3> = text
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| {
            let n: Vec<f32> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
            Vec3::new(n[0], n[1], n[2])
        })
        .collect();
    let face = text.lines().find_map(|l| l.strip_prefix("f ")).unwrap();
    let polygon: Vec<Vec3> =
        face.split_whitespace().map(|t| vertices[t.split('/').next().unwrap().parse::<usize>().unwrap() - 1]).collect();
    assert_eq!(polygon.len(), 66);
    let normal = polygon_normal(&polygon);
    let polygon_area = normal.length() / 2.0;
    let tri_area = |t: &[Vec3; 3]| polygon_normal(t).length() / 2.0;

    let tris = illum_scene::obj::triangulate(&polygon);
    assert_eq!(tris.len(), 64);
    let area: f32 = tris.iter().map(|t| tri_area(&t.map(|i| polygon[i]))).sum();
    assert!((area - polygon_area).abs() < 1e-4 * polygon_area, "{area} vs {polygon_area}");
    for t in &tris {
        assert!(polygon_normal(&t.map(|i| polygon[i])).dot(normal) >= 0.0, "no triangle is flipped");
    }
    // A fan from the first corner covers more than the polygon (it crosses the hole).
    let fan: f32 = (1..65).map(|i| tri_area(&[polygon[0], polygon[i], polygon[i + 1]])).sum();
    assert!(fan > 1.05 * polygon_area, "{fan} vs {polygon_area}");

    // Through the loader: the same area, and the file's normal (+x) on every vertex.
    let (scene, _) = load(&data("obj-cases/assimp/concave_polygon.obj"));
    let mesh = &scene.objects[0].mesh;
    let loaded: f32 = (0..mesh.n_triangles()).map(|t| tri_area(&mesh.corners(t))).sum();
    assert!((loaded - polygon_area).abs() < 1e-4 * polygon_area);
    assert!(mesh.normals.iter().all(|n| *n == Vec3::X));
    assert_eq!(scene.materials[scene.objects[0].material].material.shininess, 400.0);
}

#[test]
fn smoothing_groups_share_normals_only_within_a_group() {
    // smoothing-normal.obj: the front (z = 2) and bottom (y = 0) quads, both `s 1`, share an
    // edge; the back quad is `s off`.
    let (scene, _) = load(&data("obj-cases/smoothing-normal.obj"));
    let front = &scene.objects[0].mesh;
    let edge = (Vec3::Z - Vec3::Y).normalize();
    let on_edge: Vec<Vec3> =
        front.positions.iter().zip(&front.normals).filter(|(p, _)| p.y == 0.0 && p.z == 2.0).map(|(_, n)| *n).collect();
    assert_eq!(on_edge.len(), 2, "one vertex per corner of the shared edge");
    assert!(on_edge.iter().all(|n| n.abs_diff_eq(edge, 1e-6)), "{on_edge:?}");
    let back = &scene.objects[1].mesh;
    assert!(back.normals.iter().all(|n| n.abs_diff_eq(-Vec3::Z, 1e-6)));
}

#[test]
fn explicit_normals_win_over_smoothing_groups() {
    // issue-162: `s off`, `s 0` and numbered groups, but every face has its `vn`.
    let (scene, _) = load(&data("obj-cases/issue-162-smoothing-group.obj"));
    for o in &scene.objects {
        for t in 0..o.mesh.n_triangles() {
            let n = o.mesh.face_normal(t);
            assert!(o.mesh.triangles[t].iter().all(|&v| o.mesh.normals[v as usize].dot(n).abs() > 0.999));
        }
    }
}

#[test]
fn utf16_file_reads_like_its_utf8_twin() {
    let (a, _) = load(&data("obj-cases/assimp/box_UTF16BE.obj"));
    let (b, _) = load(&data("obj-cases/assimp/box_without_lineending.obj"));
    assert_eq!(a.objects[0].mesh.positions, b.objects[0].mesh.positions);
    assert_eq!(a.objects[0].mesh.triangles, b.objects[0].mesh.triangles);
}

#[test]
fn odd_utf16_and_invalid_utf8_are_reported() {
    let mut files = MemoryFiles::new();
    files.insert("odd.obj", vec![0xFE, 0xFF, 0x00]);
    files.insert("latin1.obj", b"# caf\xe9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_vec());
    let err = load_from(Path::new("odd.obj"), &files).unwrap_err();
    assert_eq!(err.to_string(), "odd.obj:1: UTF-16 (by its byte-order mark) but of odd length");
    let (scene, warnings) = load_from(Path::new("latin1.obj"), &files).unwrap();
    assert_eq!(scene.n_triangles(), 1);
    assert_eq!(warnings[0].to_string(), "latin1.obj:1: not valid UTF-8; bad bytes replaced by U+FFFD");
}

#[test]
fn vertex_colours_are_kept_and_tracked() {
    let (scene, _) = load(&data("obj-cases/cube-vertexcol.obj"));
    let o = &scene.objects[0];
    let colors = o.mesh.colors.as_ref().expect("v x y z r g b");
    assert!(colors.contains(&Color::new(0.0, 1.0, 1.0)));
    assert_eq!(o.color_material, Some(ColorMaterial::AmbientAndDiffuse));
}

#[test]
fn escaped_mtllib_names_and_missing_libraries_are_warnings() {
    let path = data("obj-cases/mtl filename with whitespace issue46.obj");
    let (scene, warnings) = load(&path);
    let material_names: Vec<&str> = scene.materials.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(material_names, ["green"], "from the third, escaped, file name");
    let prefix = format!("{}:1: cannot read MTL file `invalid file with spaces.mtl`", path.display());
    assert!(warnings.iter().any(|w| w.starts_with(&prefix)), "{warnings:?}");

    let path = data("obj-cases/missing_material_file.obj");
    let (scene, warnings) = load(&path);
    assert_eq!(scene.materials.len(), 1);
    assert_eq!(scene.materials[0].name, "default");
    assert_eq!(
        warnings[0],
        format!(
            "{}:11: material `white` is not defined (the file has no mtllib); using the default material",
            path.display()
        )
    );
}

#[test]
fn lines_and_points_are_ignored_with_a_warning() {
    let path = data("obj-cases/assimp/testmixed.obj");
    let (_, warnings) = load(&path);
    assert!(warnings.contains(&format!("{}:15: lines (`l`) are not drawn (6 statements)", path.display())));
    assert!(warnings.contains(&format!("{}:23: points (`p`) are not drawn (6 statements)", path.display())));
}

#[test]
fn collinear_corners_are_dropped_with_a_warning() {
    let path = data("obj-cases/issue-319-002.obj");
    let (scene, warnings) = load(&path);
    // 5-, 7- and 8-gons: 3 + 5 + 6 = 14 triangles, one of zero area.
    assert_eq!(scene.n_triangles(), 13);
    assert!(warnings.iter().any(|w| w.starts_with(&format!("{}:36: dropped 1 zero-area triangle", path.display()))));
}

#[test]
fn d_wins_over_tr_and_mtl_search_falls_back_to_the_obj_folder() {
    let (scene, _) = load(&data("obj-cases/tr-and-d-issue-43.obj"));
    assert!(scene.materials.iter().all(|m| m.material.alpha == 0.75));
    // An mtllib written with the exporter's folder is also looked for beside the OBJ.
    let mut files = MemoryFiles::new();
    files.insert("m/x.obj", "mtllib C:\\export\\x.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    files.insert("m/x.mtl", "newmtl a\nKd 0.1 0.2 0.3\n");
    let (scene, warnings) = load_from(Path::new("m/x.obj"), &files).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(scene.materials[0].material.k_d, Color::new(0.1, 0.2, 0.3));
}

#[test]
fn a_missing_obj_file_names_its_path() {
    let path = data("obj-cases/no-such-file.obj");
    let err = load_with_warnings(&path).unwrap_err();
    assert!(matches!(err, SceneError::Io { .. }));
    assert_eq!(err.to_string(), format!("cannot read {}", path.display()));
}
