//! Primary rays: the camera's GL projection inverted, so that the ray through a pixel centre
//! meets exactly the points the rasterizer draws in that pixel.

use glam::{DMat4, DVec4};
use illum_accel::Ray;
use illum_core::Vec3;
use illum_scene::Camera;

/// Generates the eye rays of a camera for an image of a given size.
///
/// Image point (x, y) is in pixels from the top-left corner, so that (i + ½, j + ½) is the centre
/// of pixel (i, j) (column i, row j from the top). It maps to normalised device coordinates as
/// GL's viewport does, x_ndc = 2x/w − 1 and y_ndc = 1 − 2y/h (window y points up, image rows
/// down), and is unprojected through (clip_from_view · view_from_world)⁻¹ at z_ndc = −1 and +1.
/// The ray starts on the near plane and ends at the far one (`t_max`), with a unit direction:
/// what GL clips away, the ray tracer does not see either. This one construction serves
/// perspective (gluPerspective), general frusta (glFrustum) and orthographic cameras (glOrtho).
/// The inverse is taken in f64, so that a far plane many times the near distance loses no
/// precision in the unprojected points.
#[derive(Clone, Copy, Debug)]
pub struct CameraRays {
    world_from_clip: DMat4,
    width: f64,
    height: f64,
}

impl CameraRays {
    /// Rays of `camera` for a `width × height` image (the aspect ratio is width / height).
    #[must_use]
    pub fn new(camera: &Camera, width: u32, height: u32) -> CameraRays {
        let aspect = width as f32 / height.max(1) as f32;
        let clip_from_world = camera.clip_from_view(aspect) * camera.view_from_world();
        CameraRays {
            world_from_clip: clip_from_world.as_dmat4().inverse(),
            width: f64::from(width.max(1)),
            height: f64::from(height.max(1)),
        }
    }

    /// The ray through image point (`x`, `y`). A singular camera gives a ray with NaN
    /// components, which hits nothing.
    #[must_use]
    pub fn ray(&self, x: f32, y: f32) -> Ray {
        let nx = 2.0 * f64::from(x) / self.width - 1.0;
        let ny = 1.0 - 2.0 * f64::from(y) / self.height;
        let unproject = |z: f64| {
            let p = self.world_from_clip * DVec4::new(nx, ny, z, 1.0);
            p.truncate() / p.w
        };
        let near = unproject(-1.0);
        let far = unproject(1.0);
        let d = far - near;
        let length = d.length();
        Ray { origin: near.as_vec3(), direction: (d / length).as_vec3(), t_min: 0.0, t_max: length as f32 }
    }

    /// The point on the near plane that pixel point (`x`, `y`) sees (the ray's origin).
    #[must_use]
    pub fn origin(&self, x: f32, y: f32) -> Vec3 {
        self.ray(x, y).origin
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use illum_scene::Projection;

    fn camera(projection: Projection) -> Camera {
        Camera { eye: Vec3::new(0.0, 0.0, 5.0), target: Vec3::ZERO, up: Vec3::Y, projection, near: 1.0, far: 20.0 }
    }

    #[test]
    fn centre_ray_of_a_perspective_camera_looks_at_the_target_from_the_near_plane() {
        let rays = CameraRays::new(&camera(Projection::Perspective { fov_y: 1.0 }), 64, 32);
        let r = rays.ray(32.0, 16.0);
        assert!(r.origin.abs_diff_eq(Vec3::new(0.0, 0.0, 4.0), 1e-5), "{r:?}");
        assert!(r.direction.abs_diff_eq(-Vec3::Z, 1e-6));
        assert!((r.t_max - 19.0).abs() < 1e-3);
    }

    #[test]
    fn the_top_edge_ray_makes_half_the_vertical_field_of_view() {
        let fov_y = 50f32.to_radians();
        let rays = CameraRays::new(&camera(Projection::Perspective { fov_y }), 40, 20);
        let top = rays.ray(20.0, 0.0);
        // Row 0 is the top: the ray goes up (+y), at fov_y / 2 from the axis.
        assert!(top.direction.y > 0.0);
        assert!((top.direction.dot(-Vec3::Z).acos() - fov_y / 2.0).abs() < 1e-5);
        // The right edge (x = w) is at atan(aspect · tan(fov_y / 2)) to the right (+x).
        let right = rays.ray(40.0, 10.0);
        let expect = (2.0 * (fov_y / 2.0).tan()).atan();
        assert!(right.direction.x > 0.0);
        assert!((right.direction.dot(-Vec3::Z).acos() - expect).abs() < 1e-5);
    }

    #[test]
    fn orthographic_rays_are_parallel_and_span_the_view_height() {
        let rays = CameraRays::new(&camera(Projection::Orthographic { height: 4.0 }), 20, 20);
        let a = rays.ray(0.0, 0.0);
        let b = rays.ray(20.0, 20.0);
        assert!(a.direction.abs_diff_eq(-Vec3::Z, 1e-6) && b.direction.abs_diff_eq(-Vec3::Z, 1e-6));
        assert!(a.origin.abs_diff_eq(Vec3::new(-2.0, 2.0, 4.0), 1e-5), "{a:?}");
        assert!(b.origin.abs_diff_eq(Vec3::new(2.0, -2.0, 4.0), 1e-5), "{b:?}");
    }

    #[test]
    fn an_off_centre_frustum_shifts_the_rays() {
        let p = Projection::Frustum { left: 0.0, right: 1.0, bottom: -0.5, top: 0.5 };
        let rays = CameraRays::new(&camera(p), 10, 10);
        // The left edge of this frustum is the view axis.
        let r = rays.ray(0.0, 5.0);
        assert!(r.direction.abs_diff_eq(-Vec3::Z, 1e-6), "{r:?}");
    }
}
