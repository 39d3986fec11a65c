//! The camera: a look-at frame and a perspective (field of view or frustum) or orthographic
//! projection, producing GL-convention matrices (clip space z in [−w, w]).

use illum_core::transforms::{frustum, look_at, ortho, perspective};
use illum_core::{Mat4, Vec3};

/// How the view volume maps to the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Symmetric perspective with vertical field of view `fov_y` (radians), like gluPerspective.
    Perspective {
        /// Vertical field of view in radians.
        fov_y: f32,
    },
    /// A general perspective frustum at the near plane, like glFrustum.
    Frustum {
        /// Left edge at the near plane.
        left: f32,
        /// Right edge at the near plane.
        right: f32,
        /// Bottom edge at the near plane.
        bottom: f32,
        /// Top edge at the near plane.
        top: f32,
    },
    /// Orthographic, like glOrtho with the box −w/2..w/2 × −height/2..height/2 where w follows
    /// the image's aspect ratio.
    Orthographic {
        /// Height of the view volume in world units.
        height: f32,
    },
}

/// A look-at camera (gluLookAt) with a projection and near/far planes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Centre of projection.
    pub eye: Vec3,
    /// The point looked at.
    pub target: Vec3,
    /// The up direction (need not be orthogonal to the view direction).
    pub up: Vec3,
    /// The projection.
    pub projection: Projection,
    /// Distance to the near clipping plane (> 0).
    pub near: f32,
    /// Distance to the far clipping plane (> near).
    pub far: f32,
}

impl Camera {
    /// The view matrix, world to eye space (right-handed, looking down −z), as gluLookAt.
    #[must_use]
    pub fn view_from_world(&self) -> Mat4 {
        look_at(self.eye, self.target, self.up)
    }

    /// The projection matrix for an image of aspect ratio `aspect` = width / height, in GL's
    /// convention (clip z in [−w, w], as glFrustum and glOrtho).
    #[must_use]
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        let (n, f) = (self.near, self.far);
        match self.projection {
            Projection::Perspective { fov_y } => perspective(fov_y, aspect, n, f),
            Projection::Frustum { left, right, bottom, top } => frustum(left, right, bottom, top, n, f),
            Projection::Orthographic { height } => {
                let (h, w) = (height / 2.0, height * aspect / 2.0);
                ortho(-w, w, -h, h, n, f)
            }
        }
    }

    /// Unit vector from the target towards the eye: the infinite viewer's v.
    #[must_use]
    pub fn towards_eye(&self) -> Vec3 {
        (self.eye - self.target).normalize_or(Vec3::Z)
    }

    /// True for perspective projections.
    #[must_use]
    pub fn is_perspective(&self) -> bool {
        !matches!(self.projection, Projection::Orthographic { .. })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use illum_core::Vec4;

    #[test]
    fn near_and_far_map_to_minus_and_plus_one() {
        let cam = Camera {
            eye: Vec3::ZERO,
            target: -Vec3::Z,
            up: Vec3::Y,
            projection: Projection::Perspective { fov_y: 1.0 },
            near: 1.0,
            far: 10.0,
        };
        let m = cam.clip_from_view(1.0);
        let near = m * Vec4::new(0.0, 0.0, -1.0, 1.0);
        let far = m * Vec4::new(0.0, 0.0, -10.0, 1.0);
        assert!((near.z / near.w + 1.0).abs() < 1e-6);
        assert!((far.z / far.w - 1.0).abs() < 1e-5);
    }
}
