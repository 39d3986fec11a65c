//! Matrix stacks and the matrices of glRotate, glTranslate, glScale and GLU (GL 2.1 §2.11.2,
//! GLU 1.3 §4.2), in single precision as GL keeps them.
//!
//! glFrustum and glOrtho use `illum_core::transforms`. GLU builds its matrices as the GLU
//! library does: gluPerspective in double precision, then converted (glMultMatrixd);
//! gluLookAt as a rotation built in single precision followed by glTranslated(−eye), which is
//! what the gluLookAt manual page defines it as. Rounding the same way keeps vertices on the
//! same sub-pixel positions as Mesa's, which matters for the pixels on triangle edges.

use illum_core::{Mat3, Mat4, Vec3, Vec4};

use crate::error::{GlError, GlResult};

/// A matrix stack: the top is the current matrix; depth is at least 1.
#[derive(Clone, Debug)]
pub(crate) struct MatrixStack {
    stack: Vec<Mat4>,
    max_depth: usize,
}

impl MatrixStack {
    /// A stack holding the identity, allowed to grow to `max_depth` entries.
    pub(crate) fn new(max_depth: usize) -> MatrixStack {
        MatrixStack { stack: vec![Mat4::IDENTITY], max_depth }
    }

    pub(crate) fn top(&self) -> Mat4 {
        *self.stack.last().expect("a matrix stack is never empty: pop refuses the last entry")
    }

    pub(crate) fn set_top(&mut self, m: Mat4) {
        *self.stack.last_mut().expect("a matrix stack is never empty: pop refuses the last entry") = m;
    }

    pub(crate) fn depth(&self) -> usize {
        self.stack.len()
    }

    pub(crate) fn max_depth(&self) -> usize {
        self.max_depth
    }

    pub(crate) fn push(&mut self) -> GlResult {
        if self.stack.len() >= self.max_depth {
            return Err(GlError::StackOverflow);
        }
        self.stack.push(self.top());
        Ok(())
    }

    pub(crate) fn pop(&mut self) -> GlResult {
        if self.stack.len() <= 1 {
            return Err(GlError::StackUnderflow);
        }
        self.stack.pop();
        Ok(())
    }
}

/// glRotate's matrix: a rotation by `angle_deg` degrees about (x, y, z), counter-clockwise when
/// the axis points at the viewer (GL 2.1 §2.11.2, R = uuᵀ + cos θ (I − uuᵀ) + sin θ S).
///
/// sin and cos are taken in double precision of the angle in radians and rounded, and a
/// rotation about a coordinate axis gets exact zeros and ones off the rotation plane (as Mesa's
/// `_math_matrix_rotate` does), so that glRotatef(90, 0, 0, 1) leaves z exactly unchanged. An
/// axis shorter than 1e−4 gives the identity.
#[must_use]
pub fn rotation(angle_deg: f32, x: f32, y: f32, z: f32) -> Mat4 {
    let radians = f64::from(angle_deg) * std::f64::consts::PI / 180.0;
    let (s, c) = (radians.sin() as f32, radians.cos() as f32);
    let axis_only = |a: f32, b: f32| a == 0.0 && b == 0.0;
    // Column-major entries m[col][row].
    let mut m = [[1.0f32, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
    let plane = |m: &mut [[f32; 4]; 4], i: usize, j: usize, sign: f32| {
        // Rotation in the (i, j) plane: i → j for a positive angle about the third axis.
        m[i][i] = c;
        m[j][j] = c;
        m[i][j] = sign * s;
        m[j][i] = -sign * s;
    };
    if axis_only(x, y) && z != 0.0 {
        plane(&mut m, 0, 1, z.signum());
    } else if axis_only(x, z) && y != 0.0 {
        plane(&mut m, 2, 0, y.signum());
    } else if axis_only(y, z) && x != 0.0 {
        plane(&mut m, 1, 2, x.signum());
    } else {
        let mag = (x * x + y * y + z * z).sqrt();
        if mag <= 1.0e-4 {
            return Mat4::IDENTITY;
        }
        let (x, y, z) = (x / mag, y / mag, z / mag);
        let one_c = 1.0 - c;
        let (xx, yy, zz, xy, yz, zx) = (x * x, y * y, z * z, x * y, y * z, z * x);
        let (xs, ys, zs) = (x * s, y * s, z * s);
        m[0] = [one_c * xx + c, one_c * xy + zs, one_c * zx - ys, 0.0];
        m[1] = [one_c * xy - zs, one_c * yy + c, one_c * yz + xs, 0.0];
        m[2] = [one_c * zx + ys, one_c * yz - xs, one_c * zz + c, 0.0];
    }
    Mat4::from_cols_array_2d(&m)
}

/// glTranslate's matrix.
#[must_use]
pub fn translation(x: f32, y: f32, z: f32) -> Mat4 {
    Mat4::from_translation(Vec3::new(x, y, z))
}

/// glScale's matrix.
#[must_use]
pub fn scaling(x: f32, y: f32, z: f32) -> Mat4 {
    Mat4::from_scale(Vec3::new(x, y, z))
}

/// gluPerspective's matrix (GLU 1.3 §4.2), computed in double precision as GLU does and rounded
/// to single precision; `None` where GLU draws nothing (zero depth range, aspect or field of view).
#[must_use]
pub fn glu_perspective(fovy_deg: f64, aspect: f64, z_near: f64, z_far: f64) -> Option<Mat4> {
    let radians = fovy_deg / 2.0 * std::f64::consts::PI / 180.0;
    let delta_z = z_far - z_near;
    let sine = radians.sin();
    if delta_z == 0.0 || sine == 0.0 || aspect == 0.0 {
        return None;
    }
    let cot = radians.cos() / sine;
    let m = [
        [cot / aspect, 0.0, 0.0, 0.0],
        [0.0, cot, 0.0, 0.0],
        [0.0, 0.0, -(z_far + z_near) / delta_z, -1.0],
        [0.0, 0.0, -2.0 * z_near * z_far / delta_z, 0.0],
    ];
    Some(Mat4::from_cols_array_2d(&m.map(|col| col.map(|v| v as f32))))
}

/// The rotation part of gluLookAt (GLU 1.3 §4.2): rows s, u, −f with f = normalize(center − eye),
/// s = normalize(f × up), u = s × f, in single precision. The whole of gluLookAt is this matrix
/// followed by a translation by −eye; `None` when f or s vanishes (GLU then leaves the zero
/// vector unnormalised, which gives a degenerate matrix; here nothing is multiplied).
#[must_use]
pub fn glu_look_at_rotation(eye: [f64; 3], center: [f64; 3], up: [f64; 3]) -> Option<Mat4> {
    let f = Vec3::new((center[0] - eye[0]) as f32, (center[1] - eye[1]) as f32, (center[2] - eye[2]) as f32);
    let up = Vec3::new(up[0] as f32, up[1] as f32, up[2] as f32);
    let normalize = |v: Vec3| {
        let r = (v.x * v.x + v.y * v.y + v.z * v.z).sqrt();
        (r != 0.0).then(|| Vec3::new(v.x / r, v.y / r, v.z / r))
    };
    let f = normalize(f)?;
    let s = normalize(f.cross(up))?;
    let u = s.cross(f);
    Some(Mat4::from_cols(
        Vec4::new(s.x, u.x, -f.x, 0.0),
        Vec4::new(s.y, u.y, -f.y, 0.0),
        Vec4::new(s.z, u.z, -f.z, 0.0),
        Vec4::W,
    ))
}

/// The normal matrix (M⁻¹)ᵀ of the upper-left 3×3 of the modelview, so that n' = n·M⁻¹
/// (GL 2.1 §2.11.3), and the GL_RESCALE_NORMAL factor f = 1/√(m₃₁² + m₃₂² + m₃₃²) from the third
/// row of M⁻¹. A singular modelview gives the zero matrix (normals then vanish, as their
/// lighting is undefined in GL).
#[must_use]
pub fn normal_matrix(modelview: &Mat4) -> (Mat3, f32) {
    let upper = Mat3::from_mat4(*modelview);
    if upper.determinant() == 0.0 {
        return (Mat3::ZERO, 1.0);
    }
    let inv = upper.inverse();
    let row3 = Vec3::new(inv.x_axis.z, inv.y_axis.z, inv.z_axis.z);
    let len = row3.length();
    (inv.transpose(), if len > 0.0 { 1.0 / len } else { 1.0 })
}

#[cfg(test)]
mod tests {
    use super::*;
    use illum_core::transforms;

    #[test]
    fn axis_rotations_are_exact_off_their_plane() {
        let r = rotation(90.0, 0.0, 0.0, 1.0);
        assert_eq!(r.z_axis, Vec4::Z);
        assert!(r.transform_vector3(Vec3::X).abs_diff_eq(Vec3::Y, 1e-6));
        let r = rotation(90.0, 0.0, 1.0, 0.0);
        assert!(r.transform_vector3(Vec3::Z).abs_diff_eq(Vec3::X, 1e-6));
        assert_eq!(r.y_axis, Vec4::Y);
        let r = rotation(90.0, 2.0, 0.0, 0.0);
        assert!(r.transform_vector3(Vec3::Y).abs_diff_eq(Vec3::Z, 1e-6));
        let r = rotation(90.0, 0.0, 0.0, -1.0);
        assert!(r.transform_vector3(Vec3::X).abs_diff_eq(-Vec3::Y, 1e-6));
    }

    #[test]
    fn general_rotation_matches_the_axis_angle_formula() {
        let axis = Vec3::new(1.0, 2.0, 3.0);
        let r = rotation(37.0, axis.x, axis.y, axis.z);
        let expected = Mat4::from_axis_angle(axis.normalize(), 37f32.to_radians());
        assert!(r.abs_diff_eq(expected, 1e-6));
        assert_eq!(rotation(30.0, 0.0, 0.0, 0.0), Mat4::IDENTITY);
    }

    #[test]
    fn glu_matrices_agree_with_the_closed_forms() {
        let p = glu_perspective(45.0, 1.5, 1.0, 10.0).expect("valid arguments");
        assert!(p.abs_diff_eq(transforms::perspective(45f32.to_radians(), 1.5, 1.0, 10.0), 1e-6));
        assert_eq!(glu_perspective(45.0, 1.0, 1.0, 1.0), None);
        let eye = [0.0, 1.0, 3.0];
        let r = glu_look_at_rotation(eye, [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]).expect("valid arguments");
        let look = r * translation(0.0, -1.0, -3.0);
        let expected = transforms::look_at(Vec3::new(0.0, 1.0, 3.0), Vec3::ZERO, Vec3::Y);
        assert!(look.abs_diff_eq(expected, 1e-6));
        assert_eq!(glu_look_at_rotation(eye, eye, [0.0, 1.0, 0.0]), None);
    }

    #[test]
    fn normal_matrix_of_a_scale_and_its_rescale_factor() {
        // Uniform scale by 2: n·M⁻¹ halves the normal; the rescale factor 2 restores it.
        let (n, f) = normal_matrix(&scaling(2.0, 2.0, 2.0));
        assert!((n * Vec3::Z).abs_diff_eq(Vec3::Z * 0.5, 1e-7));
        assert!((f - 2.0).abs() < 1e-6);
        // Non-uniform: the normal of the plane x = y stays perpendicular to it after scaling.
        let m = scaling(1.0, 3.0, 1.0);
        let (n, _) = normal_matrix(&m);
        let tangent = m.transform_vector3(Vec3::new(1.0, 1.0, 0.0));
        assert!((n * Vec3::new(1.0, -1.0, 0.0)).dot(tangent).abs() < 1e-6);
    }

    #[test]
    fn stack_limits_are_errors() {
        let mut s = MatrixStack::new(2);
        assert_eq!(s.pop(), Err(GlError::StackUnderflow));
        s.set_top(scaling(2.0, 2.0, 2.0));
        assert_eq!(s.push(), Ok(()));
        assert_eq!(s.push(), Err(GlError::StackOverflow));
        s.set_top(Mat4::IDENTITY);
        assert_eq!(s.pop(), Ok(()));
        assert_eq!(s.top(), scaling(2.0, 2.0, 2.0));
    }
}
