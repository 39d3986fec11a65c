//! Normals (lecture 6.4): of a polygon by cross product, of an implicit surface by its gradient,
//! of a parametric surface by ∂p/∂u × ∂p/∂v.

use glam::Vec3;

/// Unnormalised normal of a planar polygon, by the cross product (lecture 6.4), generalised to
/// n-gons by Newell's method (the sum of the cross products of consecutive edges).
///
/// Counter-clockwise vertices (seen from the front) give a normal towards the viewer, as in
/// OpenGL's default `glFrontFace(GL_CCW)`. For a triangle this is exactly
/// (p1 − p0) × (p2 − p0); the lecture's slide writes (p2 − p0) × (p1 − p0), which is the same
/// normal for clockwise-wound polygons. The length is twice the polygon's area; it is zero for a
/// degenerate polygon, which callers must treat as an error or skip.
#[must_use]
pub fn polygon_normal(points: &[Vec3]) -> Vec3 {
    match points.len() {
        0..=2 => Vec3::ZERO,
        3 => (points[1] - points[0]).cross(points[2] - points[0]),
        _ => {
            // Newell: Σ (p_i − c) × (p_{i+1} − c) with c the first vertex; exact for planar
            // polygons and a least-squares-like average for slightly non-planar ones.
            let c = points[0];
            let mut sum = Vec3::ZERO;
            for i in 1..points.len() - 1 {
                sum += (points[i] - c).cross(points[i + 1] - c);
            }
            sum
        }
    }
}

/// Normal of the implicit surface f(x, y, z) = 0 at `p`: the gradient (∂f/∂x, ∂f/∂y, ∂f/∂z)
/// (lecture 6.4), by central differences with step `step`. Not normalised.
#[must_use]
pub fn implicit_normal(f: impl Fn(Vec3) -> f32, p: Vec3, step: f32) -> Vec3 {
    let dx = Vec3::new(step, 0.0, 0.0);
    let dy = Vec3::new(0.0, step, 0.0);
    let dz = Vec3::new(0.0, 0.0, step);
    Vec3::new(f(p + dx) - f(p - dx), f(p + dy) - f(p - dy), f(p + dz) - f(p - dz)) / (2.0 * step)
}

/// Normal of the parametric surface p(u, v): ∂p/∂u × ∂p/∂v (lecture 6.4), by central differences
/// with step `step`. Not normalised; zero where the parametrisation degenerates (a pole).
#[must_use]
pub fn parametric_normal(p: impl Fn(f32, f32) -> Vec3, u: f32, v: f32, step: f32) -> Vec3 {
    let dp_du = (p(u + step, v) - p(u - step, v)) / (2.0 * step);
    let dp_dv = (p(u, v + step) - p(u, v - step)) / (2.0 * step);
    dp_du.cross(dp_dv)
}

/// `n` as a unit vector, or zero when `n` is zero or not finite: glam's `normalize_or_zero`,
/// with the same bits wherever that gives a unit vector, but without its overflow and underflow.
/// The squared length of a cross product of edges longer than about 4·10⁹ (a scene at the
/// loader's ±10¹⁵) is above `f32::MAX`, which made such normals zero (issue 28); there, and
/// where the squares underflow, `n` is first divided by its largest component.
#[must_use]
pub fn unit_or_zero(n: Vec3) -> Vec3 {
    let direct = n.normalize_or_zero();
    if direct != Vec3::ZERO || !n.is_finite() {
        return direct;
    }
    let largest = n.abs().max_element();
    if largest > 0.0 { (n / largest).normalize_or_zero() } else { Vec3::ZERO }
}

/// The length of `n`, computed in double precision so that it does not overflow where `n`'s
/// components are finite (see [`unit_or_zero`]); `f32::INFINITY` only for a length above
/// `f32::MAX`.
#[must_use]
pub fn length_wide(n: Vec3) -> f32 {
    n.as_dvec3().length() as f32
}

#[cfg(test)]
mod tests {

    #[test]
    fn unit_normals_and_lengths_of_huge_cross_products_do_not_overflow() {
        // Edges of 4e9: the cross product's components are 1.6e19, its squared length 2.6e38
        // per component, over f32::MAX in sum.
        let (a, b, c) = (Vec3::ZERO, Vec3::new(4e9, 0.0, 0.0), Vec3::new(4e9, 4e9, 4e9));
        let n = polygon_normal(&[a, b, c]);
        assert!(n.length_squared().is_infinite(), "the case this guards against");
        let u = unit_or_zero(n);
        assert!((u - Vec3::new(0.0, -1.0, 1.0).normalize()).length() < 1e-6, "{u}");
        assert!((length_wide(n) - 1.6e19 * 2f32.sqrt()).abs() < 1e13, "{}", length_wide(n));
        // At the loader's largest coordinates, 1e15: components 1e30, still a unit vector.
        let big = Vec3::new(1e30, 1e30, 0.0);
        assert!((unit_or_zero(big) - Vec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-6);
        assert_eq!(unit_or_zero(Vec3::ZERO), Vec3::ZERO);
        assert_eq!(unit_or_zero(Vec3::new(f32::NAN, 1.0, 0.0)), Vec3::ZERO);
        assert_eq!(unit_or_zero(Vec3::new(f32::INFINITY, 1.0, 0.0)), Vec3::ZERO);
        // Ordinary vectors as glam gives them, bit for bit; tiny ones too.
        let v = Vec3::new(0.3, -2.0, 5.0);
        assert_eq!(unit_or_zero(v).to_array().map(f32::to_bits), v.normalize().to_array().map(f32::to_bits));
        assert!((unit_or_zero(Vec3::new(1e-30, 0.0, 1e-30)) - Vec3::new(1.0, 0.0, 1.0).normalize()).length() < 1e-6);
    }

    use super::*;

    #[test]
    fn ccw_triangle_faces_plus_z_with_twice_its_area() {
        let n = polygon_normal(&[Vec3::ZERO, Vec3::X, Vec3::Y]);
        assert_eq!(n, Vec3::Z);
    }

    #[test]
    fn newell_handles_a_concave_pentagon() {
        // A concave pentagon in the plane z = 2, counter-clockwise; area 2.5 by the shoelace formula.
        let pts = [
            Vec3::new(0.0, 0.0, 2.0),
            Vec3::new(2.0, 0.0, 2.0),
            Vec3::new(2.0, 1.0, 2.0),
            Vec3::new(1.0, 1.0, 2.0),
            Vec3::new(0.0, 2.0, 2.0),
        ];
        let n = polygon_normal(&pts);
        assert!(n.abs_diff_eq(Vec3::new(0.0, 0.0, 2.0 * 2.5), 1e-5), "{n}");
    }

    #[test]
    fn degenerate_polygons_have_zero_normal() {
        assert_eq!(polygon_normal(&[Vec3::ZERO, Vec3::X, 2.0 * Vec3::X]), Vec3::ZERO);
        assert_eq!(polygon_normal(&[Vec3::ZERO, Vec3::X]), Vec3::ZERO);
    }

    #[test]
    fn unit_sphere_gradient_is_twice_the_position() {
        // f = x² + y² + z² − 1, ∇f = 2p (lecture 6.4).
        let f = |p: Vec3| p.length_squared() - 1.0;
        let p = Vec3::new(0.48, 0.6, 0.64);
        assert!(implicit_normal(f, p, 1e-3).abs_diff_eq(2.0 * p, 1e-3));
    }

    #[test]
    fn lecture_parametric_sphere_normal_is_radial() {
        // x = cos u sin v, y = cos u cos v, z = sin u (lecture 6.4).
        let p = |u: f32, v: f32| Vec3::new(u.cos() * v.sin(), u.cos() * v.cos(), u.sin());
        let (u, v) = (0.3, 1.1);
        let n = parametric_normal(p, u, v, 1e-3).normalize();
        let radial = p(u, v);
        // ∂p/∂u × ∂p/∂v = cos u · p(u, v): radial and outwards for |u| < π/2.
        assert!(n.dot(radial) > 1.0 - 1e-4, "{n} vs {radial}");
    }
}
