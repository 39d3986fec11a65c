//! Fuzz entry points for illum-scene's parsers: the TOML scene loader, the OBJ reader with its
//! MTL libraries, the MTL parser alone, Newell's patch format and the PLY reader.
//!
//! Shared by the cargo-fuzz targets (`fuzz/fuzz_targets/`, nightly) and by the stable test
//! `crates/scene/tests/regressions.rs`, which replays the committed corpus `fuzz/corpus/` through
//! these same functions. Each takes arbitrary bytes and must return without panicking, hanging or
//! allocating without bound; where a parse succeeds it also checks what every backend relies on
//! (STYLE.md: backends take a validated `Scene` as given).

use std::path::Path;

use illum_core::shapes::bezier_patches;
use illum_scene::{MAX_TRIANGLES, MemoryFiles, Scene, load_from, load_str};

/// Checks the invariants the loaders promise for a scene they accepted: material indices in
/// range, a finite camera, at most [`MAX_TRIANGLES`] triangles, vertex indices in range, finite
/// positions and unit normals.
///
/// # Panics
/// When an invariant does not hold (a bug in the loader: that is what the fuzzer looks for).
pub fn check_scene(scene: &Scene) {
    let n_materials = scene.materials.len();
    assert!(scene.n_triangles() as u64 <= MAX_TRIANGLES);
    let c = &scene.camera;
    assert!(c.eye.is_finite() && c.target.is_finite() && c.up.is_finite(), "camera {c:?}");
    assert!(c.near.is_finite() && c.far.is_finite() && c.near > 0.0 && c.far > c.near, "camera {c:?}");
    for o in &scene.objects {
        assert!(o.material < n_materials, "{}: material {} of {n_materials}", o.name, o.material);
        assert!(o.back_material.is_none_or(|m| m < n_materials));
        assert!(o.transform.is_finite(), "{}: transform", o.name);
        let m = &o.mesh;
        assert_eq!(m.positions.len(), m.normals.len(), "{}", o.name);
        assert!(m.colors.as_ref().is_none_or(|c| c.len() == m.positions.len()), "{}", o.name);
        assert!(m.positions.iter().all(|p| p.is_finite()), "{}: positions", o.name);
        assert!(m.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-3), "{}: normals not unit", o.name);
        assert!(m.triangles.iter().flatten().all(|&i| (i as usize) < m.positions.len()), "{}: indices", o.name);
    }
}

/// A TOML scene from text, as `illum render scene.toml` reads it, without a base directory (no
/// mesh or MTL file is read).
pub fn scene_toml(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok((scene, _)) = load_str(text, "fuzz.toml", None) {
        check_scene(&scene);
    }
}

/// An OBJ model with one MTL library, from bytes: the input is split at its first NUL byte into
/// `m/a.obj` and `m/a.mtl` (every `mtllib` other than `a.mtl` is missing), and loaded as
/// `illum render m/a.obj` would, through the byte decoder (UTF-8, Latin-1, UTF-16).
pub fn scene_obj(data: &[u8]) {
    let (obj, mtl) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (data, &[][..]),
    };
    let mut files = MemoryFiles::new();
    files.insert("m/a.obj", obj);
    files.insert("m/a.mtl", mtl);
    if let Ok((scene, _)) = load_from(Path::new("m/a.obj"), &files) {
        check_scene(&scene);
    }
}

/// The MTL parser alone.
pub fn mtl(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let mut warnings = Vec::new();
    if let Ok(materials) = illum_scene::mtl::parse_mtl(&text, "fuzz.mtl", &mut warnings) {
        for m in materials {
            let k = &m.material;
            for c in [k.k_a, k.k_d, k.k_s, k.emission] {
                assert!(c.to_array().iter().all(|x| x.is_finite() && *x >= 0.0), "{}: {c:?}", m.name);
            }
            assert!(k.shininess.is_finite() && k.shininess >= 0.0, "{}", m.name);
        }
    }
}

/// Newell's patch format, then the patches tessellated at resolution 2 (as the `teapot` shape
/// tessellates its own), when there are few enough of them to do so quickly.
pub fn newell(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(patches) = illum_scene::patches::parse_newell(&text, "fuzz.txt")
        && patches.len() <= 64
    {
        let mesh = bezier_patches(&patches, 2, true);
        assert!(mesh.positions.iter().all(|p| p.is_finite()));
        assert!(mesh.triangles.iter().flatten().all(|&i| (i as usize) < mesh.positions.len()));
    }
}

/// A PLY model from bytes, loaded as `illum render m/a.ply` would (ASCII or binary by its header).
pub fn scene_ply(data: &[u8]) {
    let mut files = MemoryFiles::new();
    files.insert("m/a.ply", data);
    if let Ok((scene, _)) = load_from(Path::new("m/a.ply"), &files) {
        check_scene(&scene);
    }
}
