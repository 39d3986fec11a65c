//! Primary rays: the camera's GL projection inverted, so that the ray through a pixel centre
//! meets exactly the points the rasterizer draws in that pixel.

use glam::{DMat4, DVec4};
use illum_accel::{LANES, Ray, RayLanes};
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

    /// [`CameraRays::ray`] of image points (`x[i]`, `y[i]`) into lane `i` of `out`, for every
    /// lane: the same f64 operations in the same order, bit for bit, written lane by lane so
    /// that they run in SIMD lanes (the eleven divisions of a ray cost the path tracer 5 % of its
    /// time one ray at a time). Inlined, so that it runs with the SIMD width of its caller.
    #[inline(always)]
    #[allow(clippy::needless_range_loop, reason = "lane loops index several arrays by lane, the form that vectorises")]
    pub fn ray_lanes(&self, x: &[f32; LANES], y: &[f32; LANES], out: &mut RayLanes) {
        let m = self.world_from_clip;
        let (cx, cy, cz, cw) = (m.x_axis, m.y_axis, m.z_axis, m.w_axis);
        for i in 0..LANES {
            let nx = 2.0 * f64::from(x[i]) / self.width - 1.0;
            let ny = 1.0 - 2.0 * f64::from(y[i]) / self.height;
            // DMat4 · DVec4 as glam computes it: column by column, left to right.
            let unproject = |z: f64| {
                let px = cx.x * nx + cy.x * ny + cz.x * z + cw.x * 1.0;
                let py = cx.y * nx + cy.y * ny + cz.y * z + cw.y * 1.0;
                let pz = cx.z * nx + cy.z * ny + cz.z * z + cw.z * 1.0;
                let pw = cx.w * nx + cy.w * ny + cz.w * z + cw.w * 1.0;
                (px / pw, py / pw, pz / pw)
            };
            let near = unproject(-1.0);
            let far = unproject(1.0);
            let d = (far.0 - near.0, far.1 - near.1, far.2 - near.2);
            let length = (d.0 * d.0 + d.1 * d.1 + d.2 * d.2).sqrt();
            out.origin[0][i] = near.0 as f32;
            out.origin[1][i] = near.1 as f32;
            out.origin[2][i] = near.2 as f32;
            out.direction[0][i] = (d.0 / length) as f32;
            out.direction[1][i] = (d.1 / length) as f32;
            out.direction[2][i] = (d.2 / length) as f32;
            out.t_min[i] = 0.0;
            out.t_max[i] = length as f32;
        }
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
    fn rays_in_lanes_are_the_one_by_one_rays_bit_for_bit() {
        let projections = [
            Projection::Perspective { fov_y: 0.7 },
            Projection::Orthographic { height: 4.0 },
            Projection::Frustum { left: -0.2, right: 1.0, bottom: -0.5, top: 0.3 },
        ];
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 40) as f32 / (1u64 << 24) as f32
        };
        for projection in projections {
            let mut cam = camera(projection);
            // Looking obliquely, so that no entry of the inverse is zero and every sum counts.
            cam.eye = Vec3::new(278.0, 273.0, -800.0);
            cam.target = Vec3::new(310.0, 240.0, 10.0);
            cam.up = Vec3::new(0.1, 1.0, 0.05);
            cam.near = 10.0;
            cam.far = 3000.0;
            let rays = CameraRays::new(&cam, 257, 191);
            for _ in 0..64 {
                let (mut x, mut y) = ([0.0f32; LANES], [0.0f32; LANES]);
                for i in 0..LANES {
                    // Pixel corners, centres and jittered points, and a few past the edges.
                    x[i] = (next() * 1.2 - 0.1) * 257.0;
                    y[i] = if i % 4 == 0 { (i / 4) as f32 } else { (next() * 1.2 - 0.1) * 191.0 };
                }
                let mut lanes = RayLanes::default();
                rays.ray_lanes(&x, &y, &mut lanes);
                for i in 0..LANES {
                    let (a, b) = (rays.ray(x[i], y[i]), lanes.ray(i));
                    let bits = |r: &Ray| {
                        [r.origin.to_array(), r.direction.to_array(), [r.t_min, r.t_max, 0.0]]
                            .map(|v| v.map(f32::to_bits))
                    };
                    assert_eq!(bits(&a), bits(&b), "{projection:?} at ({}, {})", x[i], y[i]);
                }
            }
        }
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
