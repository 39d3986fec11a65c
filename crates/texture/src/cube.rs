//! Cube map face selection (OpenGL 1.5 §3.8.6, Table 3.19) as llvmpipe does it
//! (`lp_build_cube_lookup`): the major axis is z when |r| ≥ max(|s|, |t|), else x when
//! |s| > |t|, else y; the face's (s_c, t_c) from the table, and
//! s' = ½ (s_c/|m_a| + 1), t' = ½ (t_c/|m_a| + 1). With mipmapping the derivatives of s', t'
//! follow from the quotient rule on the fragment's own face, per pixel.

use crate::lod::{BL, BR, TL, TR};

/// The faces in GL's order: +X, −X, +Y, −Y, +Z, −Z (GL_TEXTURE_CUBE_MAP_POSITIVE_X + i).
pub const FACES: usize = 6;

/// A direction's face and the coordinates on it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceCoords {
    /// 0..6 in GL's order.
    pub face: usize,
    /// s' in [0, 1].
    pub s: f32,
    /// t' in [0, 1].
    pub t: f32,
}

/// Which axis is major: 0 (x), 1 (y) or 2 (z).
#[inline]
fn major_axis(d: [f32; 3]) -> usize {
    let (a_s, a_t, a_r) = (d[0].abs(), d[1].abs(), d[2].abs());
    if a_r >= a_s.max(a_t) {
        2
    } else if a_s > a_t {
        0
    } else {
        1
    }
}

/// (s_c, t_c) of Table 3.19 for major axis `axis` whose coordinate has the sign of `neg`.
#[inline]
fn face_st(d: [f32; 3], axis: usize, neg: bool) -> (f32, f32) {
    let flip = |x: f32| if neg { -x } else { x };
    match axis {
        0 => (flip(-d[2]), -d[1]),
        1 => (d[0], flip(d[2])),
        _ => (flip(d[0]), -d[1]),
    }
}

/// The face of direction `d` = (s, t, r) and the coordinates on it.
#[must_use]
pub fn face_coords(d: [f32; 3]) -> FaceCoords {
    let axis = major_axis(d);
    let ma = d[axis];
    let neg = ma.is_sign_negative();
    let (sc, tc) = face_st(d, axis, neg);
    let a = ma.abs();
    let ima = if a > 0.0 { 0.5 / a } else { 0.0 };
    FaceCoords { face: 2 * axis + usize::from(neg), s: sc * ima + 0.5, t: tc * ima + 0.5 }
}

/// The face coordinates of pixel `me` of a quad of directions and their derivatives
/// (∂s'/∂x, ∂t'/∂x) and (∂s'/∂y, ∂t'/∂y): llvmpipe's per-pixel differences (x along the
/// pixel's row of the quad, y along its column) of the raw direction, carried to the face by
/// ∂s' = ½ (∂s_c − s_c ∂m_a / m_a) / m_a.
#[must_use]
pub fn face_coords_with_derivatives(quad: &[[f32; 3]; 4], me: usize) -> (FaceCoords, [f32; 2], [f32; 2]) {
    let d = quad[me];
    let (left, right) = if me == TL || me == TR { (TL, TR) } else { (BL, BR) };
    let (top, bottom) = if me == TL || me == BL { (TL, BL) } else { (TR, BR) };
    let ddx: [f32; 3] = std::array::from_fn(|a| quad[right][a] - quad[left][a]);
    let ddy: [f32; 3] = std::array::from_fn(|a| quad[bottom][a] - quad[top][a]);
    let axis = major_axis(d);
    let ma = d[axis];
    let neg = ma.is_sign_negative();
    let (sc, tc) = face_st(d, axis, neg);
    let (sdx, tdx) = face_st(ddx, axis, neg);
    let (sdy, tdy) = face_st(ddy, axis, neg);
    let ima = 1.0 / ma;
    let ima_half = 0.5 * ima;
    let ima_half_pos = ima_half.abs();
    let madx = ddx[axis] * ima;
    let mady = ddy[axis] * ima;
    let dx = [(sdx - madx * sc) * ima_half, (tdx - madx * tc) * ima_half];
    let dy = [(sdy - mady * sc) * ima_half, (tdy - mady * tc) * ima_half];
    let face = FaceCoords { face: 2 * axis + usize::from(neg), s: sc * ima_half_pos + 0.5, t: tc * ima_half_pos + 0.5 };
    (face, dx, dy)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_axis_picks_its_face_with_table_3_19s_orientation() {
        // The centre of each face.
        for (d, face) in [
            ([1.0, 0.0, 0.0], 0),
            ([-1.0, 0.0, 0.0], 1),
            ([0.0, 1.0, 0.0], 2),
            ([0.0, -1.0, 0.0], 3),
            ([0.0, 0.0, 1.0], 4),
            ([0.0, 0.0, -1.0], 5),
        ] {
            let f = face_coords(d);
            assert_eq!((f.face, f.s, f.t), (face, 0.5, 0.5), "{d:?}");
        }
        // +X: s_c = −r, t_c = −t.
        let f = face_coords([2.0, 1.0, 1.0]);
        assert_eq!((f.face, f.s, f.t), (0, 0.25, 0.25));
        // −Z: s_c = −s, t_c = −t.
        let f = face_coords([1.0, -1.0, -2.0]);
        assert_eq!((f.face, f.s, f.t), (5, 0.25, 0.75));
        // +Y: s_c = s, t_c = r.
        let f = face_coords([1.0, 2.0, 1.0]);
        assert_eq!((f.face, f.s, f.t), (2, 0.75, 0.75));
        // Ties go to z, then y.
        assert_eq!(face_coords([1.0, 1.0, 1.0]).face, 4);
        assert_eq!(face_coords([1.0, 1.0, 0.0]).face, 2);
    }

    #[test]
    fn derivatives_match_finite_differences_on_one_face() {
        let quad = [[1.0, 0.1, 0.2], [1.0, 0.1, 0.25], [1.0, 0.14, 0.2], [1.0, 0.14, 0.25]];
        let (f, dx, dy) = face_coords_with_derivatives(&quad, TL);
        assert_eq!(f, face_coords(quad[TL]));
        let (fr, fb) = (face_coords(quad[TR]), face_coords(quad[BL]));
        assert!((dx[0] - (fr.s - f.s)).abs() < 1e-6 && (dx[1] - (fr.t - f.t)).abs() < 1e-6);
        assert!((dy[0] - (fb.s - f.s)).abs() < 1e-6 && (dy[1] - (fb.t - f.t)).abs() < 1e-6);
    }
}
