//! Newell's teapot (1975) as bicubic Bézier patches, embedded so that it needs no file at run
//! time: the indexed patch format it is published in ([`parse_newell`]) and the 32 patches
//! turned to illum's y up ([`teapot_patches`]). The scene's `teapot` shape (illum-scene's
//! `patches`) and GLUT's `glutSolidTeapot` (illum-gl's `shapes`) both start from these.

use crate::Vec3;
use crate::shapes::BezierPatch;

/// The teapot's patch file (assets/teapot/teapot-newell.txt, see assets/teapot/PROVENANCE.md):
/// 32 patches over 306 control points, z up.
pub const TEAPOT_NEWELL: &str = include_str!("../../../assets/teapot/teapot-newell.txt");

/// The number of patches in [`TEAPOT_NEWELL`]: rim 4, body 8, handle 4, spout 4, lid 8, bottom 4.
pub const TEAPOT_PATCHES: usize = 32;

/// The most patches a patch file may declare, and 16 times that many control points: counts are
/// checked against these before memory is taken for them. Newell's teapot has 32.
pub const MAX_PATCHES: usize = 1 << 16;

/// What is wrong with a patch file, at which line.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("line {line}: {message}")]
pub struct NewellError {
    /// The 1-based line.
    pub line: u32,
    /// What is wrong there.
    pub message: String,
}

/// Parses the indexed Utah patch format: a line with the patch count, one line per patch of 16
/// comma-separated 1-based control-point indices (row-major), a line with the point count, then
/// one `x,y,z` line per point. Blank lines are skipped. Points are returned as written.
///
/// # Errors
/// A [`NewellError`] naming the line of a bad count, number or index, or of a count over
/// [`MAX_PATCHES`] (16 × that for points).
pub fn parse_newell(text: &str) -> Result<Vec<BezierPatch>, NewellError> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i as u32 + 1, l.trim())).filter(|(_, l)| !l.is_empty());
    let mut last_line = 0;
    let syntax = |line: u32, message: String| NewellError { line, message };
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
                format!("{n} {what} is over the limit of {max} (illum_core::teapot::MAX_PATCHES)"),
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
    let patches = parse_newell(TEAPOT_NEWELL).expect("the embedded teapot data parses (checked by the tests)");
    patches.into_iter().map(|p| p.map(|v| Vec3::new(v.x, v.z, -v.y))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_file_has_32_patches_and_the_lid_and_bottom_poles() {
        let p = parse_newell(TEAPOT_NEWELL).unwrap();
        assert_eq!(p.len(), TEAPOT_PATCHES);
        // Rows collapsed to one point: the lid top and the bottom centre, four patches each.
        let collapsed = p.iter().filter(|q| q[0] == q[1] && q[1] == q[2] && q[2] == q[3]).count();
        assert_eq!(collapsed, 8);
        // The first patch's first control point is the file's point 1, (1.4, 0, 2.4) with z up:
        // stood up it is (1.4, 2.4, 0).
        assert_eq!(p[0][0], Vec3::new(1.4, 0.0, 2.4));
        assert_eq!(teapot_patches()[0][0], Vec3::new(1.4, 2.4, 0.0));
    }

    #[test]
    fn a_bad_line_is_numbered() {
        // Blank lines count: the patch is on line 3.
        let e = parse_newell("1\n\n1,2\n").unwrap_err();
        assert_eq!(e, NewellError { line: 3, message: "a patch needs 16 control-point indices, found 2".into() });
        assert_eq!(e.to_string(), "line 3: a patch needs 16 control-point indices, found 2");
    }
}
