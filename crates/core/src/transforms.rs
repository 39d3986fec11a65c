//! The GL matrices (OpenGL 2.1 §2.11; GLU 1.3 §4.1), written out so that every backend and the
//! GL layer build bit-identical transforms. Column-major, right-handed, eye looks down −z, clip
//! space z in [−w, w].

use glam::{Mat4, Vec3, Vec4};

/// gluLookAt: world to eye. `up` need not be orthogonal to `target − eye`.
#[must_use]
pub fn look_at(eye: Vec3, target: Vec3, up: Vec3) -> Mat4 {
    let f = (target - eye).normalize();
    let s = f.cross(up).normalize();
    let u = s.cross(f);
    Mat4::from_cols(
        Vec4::new(s.x, u.x, -f.x, 0.0),
        Vec4::new(s.y, u.y, -f.y, 0.0),
        Vec4::new(s.z, u.z, -f.z, 0.0),
        Vec4::new(-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
    )
}

/// glFrustum (GL 2.1 §2.11.1).
#[must_use]
pub fn frustum(l: f32, r: f32, b: f32, t: f32, n: f32, f: f32) -> Mat4 {
    Mat4::from_cols(
        Vec4::new(2.0 * n / (r - l), 0.0, 0.0, 0.0),
        Vec4::new(0.0, 2.0 * n / (t - b), 0.0, 0.0),
        Vec4::new((r + l) / (r - l), (t + b) / (t - b), -(f + n) / (f - n), -1.0),
        Vec4::new(0.0, 0.0, -2.0 * f * n / (f - n), 0.0),
    )
}

/// gluPerspective: vertical field of view `fov_y` in radians.
#[must_use]
pub fn perspective(fov_y: f32, aspect: f32, n: f32, f: f32) -> Mat4 {
    let cot = 1.0 / (fov_y / 2.0).tan();
    Mat4::from_cols(
        Vec4::new(cot / aspect, 0.0, 0.0, 0.0),
        Vec4::new(0.0, cot, 0.0, 0.0),
        Vec4::new(0.0, 0.0, (f + n) / (n - f), -1.0),
        Vec4::new(0.0, 0.0, 2.0 * f * n / (n - f), 0.0),
    )
}

/// glOrtho (GL 2.1 §2.11.1).
#[must_use]
pub fn ortho(l: f32, r: f32, b: f32, t: f32, n: f32, f: f32) -> Mat4 {
    Mat4::from_cols(
        Vec4::new(2.0 / (r - l), 0.0, 0.0, 0.0),
        Vec4::new(0.0, 2.0 / (t - b), 0.0, 0.0),
        Vec4::new(0.0, 0.0, -2.0 / (f - n), 0.0),
        Vec4::new(-(r + l) / (r - l), -(t + b) / (t - b), -(f + n) / (f - n), 1.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn look_at_maps_eye_to_origin_and_target_down_minus_z() {
        let eye = Vec3::new(1.0, 2.0, 3.0);
        let m = look_at(eye, Vec3::new(1.0, 2.0, -1.0), Vec3::Y);
        assert!(m.transform_point3(eye).abs_diff_eq(Vec3::ZERO, 1e-6));
        assert!(m.transform_point3(Vec3::new(1.0, 2.0, -1.0)).abs_diff_eq(Vec3::new(0.0, 0.0, -4.0), 1e-6));
        assert!(m.transform_point3(Vec3::new(2.0, 2.0, 3.0)).abs_diff_eq(Vec3::X, 1e-6));
    }

    #[test]
    fn symmetric_frustum_equals_perspective() {
        let fov_y = 60f32.to_radians();
        let (n, f, aspect) = (0.5, 20.0, 1.5);
        let t = n * (fov_y / 2.0).tan();
        assert!(frustum(-t * aspect, t * aspect, -t, t, n, f).abs_diff_eq(perspective(fov_y, aspect, n, f), 1e-5));
    }

    #[test]
    fn near_and_far_map_to_minus_and_plus_one() {
        for m in [perspective(1.0, 1.0, 1.0, 10.0), ortho(-1.0, 1.0, -1.0, 1.0, 1.0, 10.0)] {
            let near = m * Vec4::new(0.0, 0.0, -1.0, 1.0);
            let far = m * Vec4::new(0.0, 0.0, -10.0, 1.0);
            assert!((near.z / near.w + 1.0).abs() < 1e-6);
            assert!((far.z / far.w - 1.0).abs() < 1e-5);
        }
    }
}
