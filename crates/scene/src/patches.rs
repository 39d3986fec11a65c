//! Newell's teapot (1975): patch files in the indexed format it is published in, read by
//! illum-core's parser with errors naming `file:line`, and the built-in `teapot` shape,
//! tessellated from the patches embedded in illum-core (`illum_core::teapot`).

use illum_core::Mesh;
use illum_core::shapes::{BezierPatch, bezier_patches};
pub use illum_core::teapot::{MAX_PATCHES, TEAPOT_NEWELL, TEAPOT_PATCHES, teapot_patches};

use crate::error::{Location, SceneError};
use crate::obj::is_degenerate;

/// Parses the indexed Utah patch format ([`illum_core::teapot::parse_newell`]) of the file named
/// `file`.
///
/// # Errors
/// A [`SceneError::Syntax`] naming `file` and the line of a bad count, number or index, or of a
/// count over [`MAX_PATCHES`] (16 × that for points).
pub fn parse_newell(text: &str, file: &str) -> Result<Vec<BezierPatch>, SceneError> {
    illum_core::teapot::parse_newell(text)
        .map_err(|e| SceneError::Syntax { at: Location::line(file, e.line), message: e.message })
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
    use illum_core::Vec3;

    use super::*;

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
            ("65537\n", "p.txt:1: 65537 patches is over the limit of 65536 (illum_core::teapot::MAX_PATCHES)"),
        ] {
            let err = parse_newell(text, "p.txt").unwrap_err().to_string();
            assert_eq!(err, want);
        }
    }
}
