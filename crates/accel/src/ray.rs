//! Rays, hits, and the origin offset that keeps a secondary ray from re-hitting its own surface.

use glam::Vec3;

/// A ray `origin + t · direction` restricted to `t_min ≤ t < t_max`.
///
/// `direction` need not be unit length: `t` is measured in multiples of it, so a shadow ray
/// from `p` to a light at `q` can use `direction = q − p` and `t_max = 1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where the ray starts (for secondary rays: see [`offset_ray_origin`]).
    pub origin: Vec3,
    /// Where it goes; must be finite and non-zero, or nothing is hit.
    pub direction: Vec3,
    /// Smallest accepted ray parameter (usually 0).
    pub t_min: f32,
    /// Hits must lie before this parameter (`f32::INFINITY` for an unbounded ray).
    pub t_max: f32,
}

impl Ray {
    /// The ray from `origin` along `direction` with `t` in `[0, ∞)`.
    #[must_use]
    pub fn new(origin: Vec3, direction: Vec3) -> Ray {
        Ray { origin, direction, t_min: 0.0, t_max: f32::INFINITY }
    }

    /// A secondary ray leaving surface point `p` (geometric normal `normal`, either side) along
    /// `direction`: the origin is moved off the surface to the side `direction` goes into, by
    /// [`offset_ray_origin`], so that the ray cannot hit the surface it starts on.
    #[must_use]
    pub fn spawn(p: Vec3, normal: Vec3, direction: Vec3) -> Ray {
        let n = if normal.dot(direction) < 0.0 { -normal } else { normal };
        Ray::new(offset_ray_origin(p, n), direction)
    }

    /// A shadow ray from surface point `p` (geometric normal `normal`) to `target`, with
    /// `t ∈ [0, 1)` covering the segment. `target` itself must not lie on a surface: offset it
    /// with [`offset_ray_origin`] first when it does (a point sampled on an area light).
    #[must_use]
    pub fn spawn_to(p: Vec3, normal: Vec3, target: Vec3) -> Ray {
        let n = if normal.dot(target - p) < 0.0 { -normal } else { normal };
        let origin = offset_ray_origin(p, n);
        Ray { origin, direction: target - origin, t_min: 0.0, t_max: 1.0 }
    }

    /// The point at parameter `t`.
    #[must_use]
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + t * self.direction
    }
}

/// The closest (or any) intersection found along a [`Ray`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter of the hit, `t_min ≤ t < t_max`.
    pub t: f32,
    /// Index of the primitive in the order it was given to the builder (see
    /// [`crate::Bvh::origin`] for the object it came from).
    pub prim_idx: u32,
    /// Barycentric coordinates: the hit is `(1 − u − v)·p0 + u·p1 + v·p2` on a triangle
    /// `(p0, p1, p2)`. On a sphere, `u = φ / 2π ∈ [0, 1)` (longitude about +z, from +x) and
    /// `v = θ / π ∈ [0, 1]` (colatitude from +z).
    pub u: f32,
    /// See [`Hit::u`].
    pub v: f32,
    /// Unit geometric normal: `(p1 − p0) × (p2 − p0)` normalised for a triangle (the front side
    /// of a counter-clockwise triangle), outward for a sphere. It does not depend on the ray's
    /// side; flip it towards `−direction` where a facing normal is needed.
    pub normal: Vec3,
    /// The hit position, from the barycentrics on a triangle (accurate to a few ulps of the
    /// vertices, better than `origin + t · direction`) and re-projected onto a sphere.
    pub point: Vec3,
    /// How far along `normal` (either way) the surface may lie from `point` for a ray that
    /// leaves it ([`hit_error`] and [`sphere_hit_error`]): where a secondary ray must start
    /// beyond so that it cannot meet the surface it leaves. Relative to the primitive's own
    /// coordinates, not the scene's extent, so that a translated scene gets the same offsets.
    pub error: f32,
}

/// γ(n) = n·u / (1 − n·u) with u = 2⁻²⁴, the unit roundoff of f32: a bound on the relative
/// error of n roundings (Higham; Pharr, Jakob and Humphreys, *Physically Based Rendering*, 4th
/// ed., §6.8.1).
#[must_use]
pub const fn gamma(n: u32) -> f32 {
    let nu = n as f32 * (f32::EPSILON * 0.5);
    nu / (1.0 - nu)
}

/// The watertight test's own error for a ray that starts on the primitive, relative to the
/// primitive's extent: the test works in coordinates relative to the ray's origin, so the
/// error of the distance it finds grows with how far the corners lie from that origin (the
/// Cornell box's 559 mm green wall re-hit itself from 2⁻¹⁶ away: the distance came out −0.0).
/// pbrt-v4 rejects hits with t below a bound on the test's error instead (§6.8.6); this test
/// keeps t ≥ t_min exact, and the offset covers that error once, 256 units of roundoff of the
/// extent (Wächter and Binder 2019's 2⁻¹⁶).
pub const TEST_ERROR: f32 = 1.0 / 65536.0;

/// [`Hit::error`] of a hit with weights (w, u, v) on the triangle (a, b, d) (so at
/// w·a + u·b + v·d), unit normal `n`: the bound on the point's error per axis,
/// γ(7) Σ |b_i p_i| (the interpolation's roundings; pbrt-v4 §6.8.6), projected on the normal as
/// Σ |n_axis| · bound_axis, plus [`TEST_ERROR`] × the triangle's largest extent along an axis.
/// `Bvh::hit` and the lanes compute it with this function, so with the same bits.
#[inline(always)]
#[must_use]
pub fn hit_error(a: [f32; 3], b: [f32; 3], d: [f32; 3], (w, u, v): (f32, f32, f32), n: [f32; 3]) -> f32 {
    let mut along = 0.0;
    let mut extent = 0.0;
    for axis in 0..3 {
        let bound = gamma(7) * ((w * a[axis]).abs() + (u * b[axis]).abs() + (v * d[axis]).abs());
        along += n[axis].abs() * bound;
        let hi = max(max(a[axis], b[axis]), d[axis]);
        let lo = min(min(a[axis], b[axis]), d[axis]);
        extent = max(extent, hi - lo);
    }
    along + extent * TEST_ERROR
}

/// [`Hit::error`] on the sphere (`center`, `radius`) at `center + radius · n`: per axis
/// γ(5) (|c_i| + r) (the re-projection's roundings, as pbrt-v4 bounds its spheres' points),
/// projected on the normal, plus [`TEST_ERROR`] × the radius.
#[inline]
#[must_use]
pub fn sphere_hit_error(center: Vec3, radius: f32, n: Vec3) -> f32 {
    let bound = gamma(5) * (center.abs() + Vec3::splat(radius.abs()));
    n.abs().dot(bound) + radius.abs() * TEST_ERROR
}

/// The larger of two numbers, the second where they compare false (NaN): a compare and a
/// select, which vectorises where `f32::max`'s NaN rule does not.
#[inline(always)]
fn max(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

/// The smaller, likewise.
#[inline(always)]
fn min(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}

/// Moves a surface point `p` off its surface along the geometric normal `normal`, by an amount
/// that scales with the floating-point error of `p` (Wächter and Binder 2019, "A Fast and Robust
/// Method for Avoiding Self-Intersection", Ray Tracing Gems ch. 6).
///
/// `normal` must point to the side the new ray travels into (flip it for transmission).
/// Away from the origin each coordinate moves by `256 · n_i` units in the last place: the error
/// of a computed hit point is a few ulps of its coordinates, whatever their magnitude, so a fixed
/// epsilon would be too small far from the origin and too large near it. Within `1/32` of zero,
/// where ulps shrink towards denormals but the error of `p` still stems from larger vertex
/// coordinates, it moves by the fixed `n_i / 65536` instead. Both constants are the chapter's.
#[inline]
#[must_use]
pub fn offset_ray_origin(p: Vec3, normal: Vec3) -> Vec3 {
    const NEAR_ZERO: f32 = 1.0 / 32.0;
    const FLOAT_SCALE: f32 = 1.0 / 65536.0;
    const INT_SCALE: f32 = 256.0;
    let offset = |p: f32, n: f32| -> f32 {
        if p.abs() < NEAR_ZERO {
            return p + FLOAT_SCALE * n;
        }
        // Integer steps on the bit pattern: a step up grows the magnitude, so a negative
        // coordinate moving towards +n steps down.
        let ulps = (INT_SCALE * n) as i32;
        let ulps = if p < 0.0 { -ulps } else { ulps };
        f32::from_bits((p.to_bits() as i32).wrapping_add(ulps) as u32)
    };
    Vec3::new(offset(p.x, normal.x), offset(p.y, normal.y), offset(p.z, normal.z))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offset_moves_by_ulps_away_from_zero_and_by_a_fixed_step_near_it() {
        let p = Vec3::new(1000.0, -1000.0, 0.0);
        let q = offset_ray_origin(p, Vec3::new(1.0, 1.0, 1.0));
        // 1000 has an ulp of 2^-14; 256 of them are 2^-6.
        assert_eq!(q.x, 1000.0 + 256.0 * 2f32.powi(-14));
        assert_eq!(q.y, -1000.0 + 256.0 * 2f32.powi(-14));
        assert_eq!(q.z, 1.0 / 65536.0);
        // The offset follows the normal's sign and size.
        let r = offset_ray_origin(p, Vec3::new(-0.5, 0.0, -1.0));
        assert_eq!(r.x, 1000.0 - 128.0 * 2f32.powi(-14));
        assert_eq!(r.y, -1000.0);
        assert_eq!(r.z, -1.0 / 65536.0);
    }

    #[test]
    fn a_triangle_hits_error_is_its_points_bound_along_the_normal_plus_the_tests() {
        // A triangle in z = 2 with extent 4 along x: at its centroid the point's bound along
        // z is γ(7) · (|2/3| · 3), and the test's 2⁻¹⁶ · 4.
        let (a, b, d) = ([0.0, 0.0, 2.0], [4.0, 0.0, 2.0], [0.0, 3.0, 2.0]);
        let third = 1.0 / 3.0;
        let e = hit_error(a, b, d, (third, third, third), [0.0, 0.0, 1.0]);
        let along = gamma(7) * (3.0 * (third * 2.0f32).abs());
        assert_eq!(e, along + 4.0 * TEST_ERROR);
        // Moved by 1000 along x and y, the bound along z does not change.
        let m = |p: [f32; 3]| [p[0] + 1000.0, p[1] + 1000.0, p[2]];
        assert_eq!(hit_error(m(a), m(b), m(d), (third, third, third), [0.0, 0.0, 1.0]), e);
        assert!((gamma(7) - 7.0 * 2f32.powi(-24)).abs() < 1e-12);
    }

    #[test]
    fn spawn_offsets_to_the_side_the_ray_goes() {
        let p = Vec3::new(5.0, 0.0, 0.0);
        let up = Ray::spawn(p, Vec3::Y, Vec3::new(1.0, 1.0, 0.0));
        assert!(up.origin.y > 0.0);
        let down = Ray::spawn(p, Vec3::Y, Vec3::new(1.0, -1.0, 0.0));
        assert!(down.origin.y < 0.0);
        let shadow = Ray::spawn_to(p, -Vec3::Y, Vec3::new(5.0, 3.0, 0.0));
        assert!(shadow.origin.y > 0.0);
        assert!(shadow.at(1.0).abs_diff_eq(Vec3::new(5.0, 3.0, 0.0), 1e-6));
    }
}
