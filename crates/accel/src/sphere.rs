//! Analytic spheres: the second primitive kind the BVH holds.

use glam::Vec3;

/// A sphere |p − center| = radius, in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre.
    pub center: Vec3,
    /// Radius; spheres with a radius that is not finite and positive are excluded at build time.
    pub radius: f32,
}

/// The smallest root t ∈ [t_min, t_max) of |o + t·d − c|² = r², or `None`.
///
/// With f = o − c, the quadratic is a·t² + 2b·t + c' = 0 with a = d·d, b = f·d, c' = f·f − r².
/// Its discriminant b² − a·c' is computed as a·(r² − |f − (b/a)·d|²): the vector is the part of
/// f perpendicular to the ray, which avoids the cancellation of b² − a·c' for rays that pass far
/// from the centre relative to the radius (Haines, Günther and Akenine-Möller 2019, "Precision
/// Improvements for Ray/Sphere Intersection", Ray Tracing Gems ch. 7). The roots are then
/// q / a and c' / q with q = −(b + sign(b)·√disc), which keeps the smaller root from cancelling.
/// From inside the sphere the near root is negative and the far one is returned.
pub(crate) fn intersect_sphere(
    center: Vec3,
    radius: f32,
    origin: Vec3,
    d: Vec3,
    t_min: f32,
    t_max: f32,
) -> Option<f32> {
    let f = origin - center;
    let a = d.dot(d);
    let b = f.dot(d);
    let perp = f - (b / a) * d;
    let disc = a * (radius * radius - perp.dot(perp));
    // NaN (from a degenerate ray) fails too.
    if disc.is_nan() || disc < 0.0 {
        return None;
    }
    let q = -(b + disc.sqrt().copysign(b));
    if q == 0.0 {
        // Tangent at the origin itself.
        return None;
    }
    let c = f.dot(f) - radius * radius;
    let (r0, r1) = (q / a, c / q);
    let (near, far) = if r0 <= r1 { (r0, r1) } else { (r1, r0) };
    if near >= t_min && near < t_max {
        Some(near)
    } else if far >= t_min && far < t_max {
        Some(far)
    } else {
        None
    }
}

/// Outward unit normal, the hit re-projected onto the surface, and (u, v) = (φ/2π, θ/π).
pub(crate) fn sphere_surface(center: Vec3, radius: f32, p: Vec3) -> (Vec3, Vec3, f32, f32) {
    let n = (p - center).normalize_or(Vec3::Z);
    let phi = n.y.atan2(n.x);
    let u = if phi < 0.0 { phi / std::f32::consts::TAU + 1.0 } else { phi / std::f32::consts::TAU };
    // 1 − 2^-24 rounds up to 1 for tiny negative φ; keep u < 1.
    let u = if u >= 1.0 { 0.0 } else { u };
    let v = n.z.clamp(-1.0, 1.0).acos() / std::f32::consts::PI;
    (n, center + radius * n, u, v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_outside_the_near_root_from_inside_the_far_one() {
        let c = Vec3::new(1.0, 2.0, 3.0);
        let out = intersect_sphere(c, 2.0, c - Vec3::new(0.0, 0.0, 10.0), Vec3::Z, 0.0, f32::INFINITY);
        assert_eq!(out, Some(8.0));
        // Direction of length 2 halves t.
        let out = intersect_sphere(c, 2.0, c - Vec3::new(0.0, 0.0, 10.0), 2.0 * Vec3::Z, 0.0, f32::INFINITY);
        assert_eq!(out, Some(4.0));
        let inside = intersect_sphere(c, 2.0, c + Vec3::new(0.0, 1.0, 0.0), Vec3::Y, 0.0, f32::INFINITY);
        assert_eq!(inside, Some(1.0));
        let inside = intersect_sphere(c, 2.0, c + Vec3::new(0.0, 1.0, 0.0), -Vec3::Y, 0.0, f32::INFINITY);
        assert_eq!(inside, Some(3.0));
    }

    #[test]
    fn misses_beside_behind_and_past_t_max() {
        let c = Vec3::ZERO;
        assert_eq!(intersect_sphere(c, 1.0, Vec3::new(0.0, 1.5, -5.0), Vec3::Z, 0.0, f32::INFINITY), None);
        assert_eq!(intersect_sphere(c, 1.0, Vec3::new(0.0, 0.0, 5.0), Vec3::Z, 0.0, f32::INFINITY), None);
        assert_eq!(intersect_sphere(c, 1.0, Vec3::new(0.0, 0.0, -5.0), Vec3::Z, 0.0, 4.0), None);
        assert_eq!(intersect_sphere(c, 1.0, Vec3::new(0.0, 0.0, -5.0), Vec3::Z, 4.5, 8.0), Some(6.0));
    }

    #[test]
    fn a_far_small_sphere_is_still_hit_at_the_right_distance() {
        // 1e4 radii away: b² − a·c' would lose most digits in f32.
        let c = Vec3::new(0.0, 0.0, 1.0e4);
        let t = intersect_sphere(c, 1.0, Vec3::new(0.0, 0.5, 0.0), Vec3::Z, 0.0, f32::INFINITY).expect("hit");
        let expect = 1.0e4 - (0.75f32).sqrt();
        assert!((t - expect).abs() <= 1e-3, "{t} vs {expect}");
    }

    #[test]
    fn surface_parameters_at_the_axes() {
        let (n, p, u, v) = sphere_surface(Vec3::ZERO, 2.0, Vec3::new(0.0, 2.1, 0.0));
        assert_eq!(n, Vec3::Y);
        assert_eq!(p, Vec3::new(0.0, 2.0, 0.0));
        assert!((u - 0.25).abs() < 1e-6 && (v - 0.5).abs() < 1e-6);
        let (_, _, u, v) = sphere_surface(Vec3::ZERO, 1.0, Vec3::new(0.0, -1.0, 0.0));
        assert!((u - 0.75).abs() < 1e-6 && (v - 0.5).abs() < 1e-6);
        let (_, _, _, v) = sphere_surface(Vec3::ZERO, 1.0, Vec3::Z);
        assert_eq!(v, 0.0);
    }
}
