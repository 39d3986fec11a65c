//! Newell's teapot (1975) as bicubic Bézier patches: the indexed patch format it is published in,
//! and the built-in `teapot` shape, embedded so that it needs no file at run time.

use illum_core::shapes::{BezierPatch, bezier_patches};
use illum_core::{Mesh, Vec3};

use crate::error::{Location, SceneError};
use crate::obj::is_degenerate;

/// The teapot's patch file (assets/teapot/teapot-newell.txt, see assets/teapot/PROVENANCE.md):
/// 32 patches over 306 control points, z up.
pub const TEAPOT_NEWELL: &str = include_str!("../../../assets/teapot/teapot-newell.txt");

/// The number of patches in [`TEAPOT_NEWELL`]: rim 4, body 8, handle 4, spout 4, lid 8, bottom 4.
pub const TEAPOT_PATCHES: usize = 32;

/// The most patches a patch file may declare, and 16 times that many control points: counts are
/// checked against these before memory is taken for them. Newell's teapot has 32.
pub const MAX_PATCHES: usize = 1 << 16;

/// Parses the indexed Utah patch format: a line with the patch count, one line per patch of 16
/// comma-separated 1-based control-point indices (row-major), a line with the point count, then
/// one `x,y,z` line per point. Blank lines are skipped. Points are returned as written.
///
/// # Errors
/// A [`SceneError::Syntax`] naming `file` and the line of a bad count, number or index, or of a
/// count over [`MAX_PATCHES`] (16 × that for points).
pub fn parse_newell(text: &str, file: &str) -> Result<Vec<BezierPatch>, SceneError> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i as u32 + 1, l.trim())).filter(|(_, l)| !l.is_empty());
    let mut last_line = 0;
    let syntax = |line: u32, message: String| SceneError::Syntax { at: Location::line(file, line), message };
    let mut next = |what: &str| {
        let got = lines.next();
        if let Some((n, _)) = got {
            last_line = n;
        }
        got.ok_or_else(|| syntax(last_line + 1, format!("file ends before {what}")))
    };
    let count = |(line, l): (u32, &str), what: &str, max: usize| {
        let n = l.parse::<usize>().map_err(|_| syntax(line, format!("expected the number of {what}, got `{l}`")))?;
        if n > max {
            return Err(syntax(
                line,
                format!("{n} {what} is over the limit of {max} (illum_scene::patches::MAX_PATCHES)"),
            ));
        }
        Ok(n)
    };
    let n_patches = count(next("the patch count")?, "patches", MAX_PATCHES)?;
    let mut indices = Vec::with_capacity(n_patches);
    for _ in 0..n_patches {
        let (line, l) = next("all patches")?;
        let idx: Vec<usize> = l
            .split(',')
            .map(|t| {
                t.trim().parse::<usize>().map_err(|_| syntax(line, format!("bad control-point index `{}`", t.trim())))
            })
            .collect::<Result<_, _>>()?;
        if idx.len() != 16 {
            return Err(syntax(line, format!("a patch needs 16 control-point indices, found {}", idx.len())));
        }
        indices.push((line, idx));
    }
    let n_points = count(next("the point count")?, "control points", 16 * MAX_PATCHES)?;
    let mut points = Vec::with_capacity(n_points);
    for _ in 0..n_points {
        let (line, l) = next("all control points")?;
        let xyz: Vec<f32> = l
            .split(',')
            .map(|t| match t.trim().parse::<f32>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(syntax(line, format!("bad coordinate `{}`", t.trim()))),
            })
            .collect::<Result<_, _>>()?;
        if xyz.len() != 3 {
            return Err(syntax(line, format!("a control point needs x,y,z, found {} numbers", xyz.len())));
        }
        points.push(Vec3::new(xyz[0], xyz[1], xyz[2]));
    }
    indices
        .into_iter()
        .map(|(line, idx)| {
            let mut patch = [Vec3::ZERO; 16];
            for (slot, &i) in patch.iter_mut().zip(&idx) {
                if i == 0 || i > points.len() {
                    return Err(syntax(line, format!("control-point index {i} is out of range 1..={}", points.len())));
                }
                *slot = points[i - 1];
            }
            Ok(patch)
        })
        .collect()
}

/// Newell's 32 patches turned to illum's y-up convention: (x, y, z) ↦ (x, z, −y), a rotation of
/// −90° about x, so the teapot stands on the plane y = 0 (its bottom), its lid knob at y = 3.15
/// and its spout towards +x.
#[must_use]
pub fn teapot_patches() -> Vec<BezierPatch> {
    let patches = parse_newell(TEAPOT_NEWELL, "teapot-newell.txt")
        .expect("the embedded teapot data parses (checked by the tests)");
    patches.into_iter().map(|p| p.map(|v| Vec3::new(v.x, v.z, -v.y))).collect()
}

/// The teapot tessellated into `resolution × resolution` quads per patch (at least 1), front faces
/// outwards, with the exact parametric normals: 2·32·n² triangles less the 8n that collapse at the
/// lid's and the bottom's centres.
#[must_use]
pub fn teapot(resolution: u32) -> Mesh {
    // The data winds its patches so that ∂p/∂u × ∂p/∂v points inwards (a rotation keeps that).
    let mut mesh = bezier_patches(&teapot_patches(), resolution, true);
    // Where the samples along a collapsed row differ in the last bit (the Bernstein weights of
    // 1/3 do not sum to exactly 1), bezier_patches keeps the slivers there, which its weld may
    // give a repeated corner. Drop them, as the exactly collapsed ones are.
    let positions = &mesh.positions;
    mesh.triangles.retain(|t| !is_degenerate(t.map(|i| positions[i as usize])));
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_file_has_32_patches_and_the_lid_and_bottom_poles() {
        let p = parse_newell(TEAPOT_NEWELL, "t").unwrap();
        assert_eq!(p.len(), TEAPOT_PATCHES);
        // Rows collapsed to one point: the lid top and the bottom centre, four patches each.
        let collapsed = p.iter().filter(|q| q[0] == q[1] && q[1] == q[2] && q[2] == q[3]).count();
        assert_eq!(collapsed, 8);
    }

    #[test]
    fn teapot_counts_match_the_patch_arithmetic() {
        for n in 2u32..=8 {
            let m = teapot(n);
            let n = n as usize;
            assert_eq!(m.n_triangles(), 2 * TEAPOT_PATCHES * n * n - 8 * n, "resolution {n}");
        }
        // PROVENANCE.md: at 8×8 per patch, welded, 4,032 triangles.
        assert_eq!(teapot(8).n_triangles(), 4032);
        // At 1×1 the two spout-tip patches collapse too (their corners pair up): 64 − 8 − 4.
        assert_eq!(teapot(1).n_triangles(), 52);
    }

    #[test]
    fn teapot_stands_on_y_zero_and_faces_outwards() {
        let m = teapot(6);
        let b = m.bounds();
        assert!(b.min.y.abs() < 1e-6 && (b.max.y - 3.15).abs() < 1e-4, "{b:?}");
        assert!(b.max.x > 3.4 && b.min.x >= -3.0, "spout towards +x, {b:?}");
        // Patch by patch (teapot() tessellates each alike): the body (4..12) faces away from the
        // y axis, the lid (24..28) up and the bottom (28..32) down.
        let patches = teapot_patches();
        let faces = |range: std::ops::Range<usize>| {
            let m = bezier_patches(&patches[range], 4, true);
            (0..m.n_triangles()).map(move |t| {
                let c = m.corners(t);
                ((c[0] + c[1] + c[2]) / 3.0, m.face_normal(t))
            })
        };
        assert!(faces(4..12).all(|(c, n)| n.dot(Vec3::new(c.x, 0.0, c.z)) > 0.0));
        assert!(faces(24..28).all(|(_, n)| n.y > 0.0));
        assert!(faces(28..32).all(|(_, n)| n.y < 0.0));
        // The vertex normals agree with the winding everywhere.
        for t in 0..m.n_triangles() {
            let vn: Vec3 = m.triangles[t].iter().map(|&v| m.normals[v as usize]).sum();
            assert!(vn.dot(m.face_normal(t)) > 0.0, "triangle {t}");
        }
    }

    #[test]
    fn bad_patch_files_name_the_line() {
        for (text, want) in [
            ("1\n1,2,3\n", "p.txt:2: a patch needs 16 control-point indices, found 3"),
            ("x\n", "p.txt:1: expected the number of patches, got `x`"),
            ("1\n1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,2\n1\n0,0,0\n", "p.txt:2: control-point index 2 is out of range 1..=1"),
            ("1\n1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1\n1\n0,nan,0\n", "p.txt:4: bad coordinate `nan`"),
            ("1\n", "p.txt:2: file ends before all patches"),
            ("65537\n", "p.txt:1: 65537 patches is over the limit of 65536 (illum_scene::patches::MAX_PATCHES)"),
        ] {
            let err = parse_newell(text, "p.txt").unwrap_err().to_string();
            assert_eq!(err, want);
        }
    }
}
