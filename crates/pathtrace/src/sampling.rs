//! Directions drawn from the densities the path tracer needs: cosine-weighted hemispheres and
//! Phong lobes, in an orthonormal frame around a unit vector.

use std::f32::consts::{FRAC_1_PI, TAU};

use illum_core::Vec3;

/// An orthonormal basis (t, b, n) around the unit vector `n`, without branches on the axis
/// (Duff, Burgess, Christensen, Hery, Kensler, Liani and Villemin 2017, "Building an
/// Orthonormal Basis, Revisited", JCGT 6(1)).
#[must_use]
#[inline(always)]
pub fn frame(n: Vec3) -> (Vec3, Vec3) {
    let sign = 1f32.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x), Vec3::new(b, sign + n.y * n.y * a, -n.y))
}

/// The direction with polar angle cos θ = `cos_theta` about `axis` and azimuth 2π·`u`.
fn around(axis: Vec3, cos_theta: f32, u: f32) -> Vec3 {
    let (t, b) = frame(axis);
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let (s, c) = (TAU * u).sin_cos();
    (t * (sin_theta * c) + b * (sin_theta * s) + axis * cos_theta).normalize_or(axis)
}

/// A direction on the hemisphere around `n` with density cos θ / π (Malley's method: a uniform
/// point on the disc, cos θ = √(1 − u₁), lifted to the hemisphere).
#[must_use]
pub fn cosine_hemisphere(n: Vec3, u1: f32, u2: f32) -> Vec3 {
    around(n, (1.0 - u1).max(0.0).sqrt(), u2)
}

/// Density of [`cosine_hemisphere`] per unit solid angle: max(0, cos θ)/π.
#[must_use]
pub fn cosine_hemisphere_pdf(cos_theta: f32) -> f32 {
    cos_theta.max(0.0) * FRAC_1_PI
}

/// A direction about `axis` with density (α + 1)/(2π) · cos^α θ, by cos θ = u₁^{1/(α + 1)}
/// (Lafortune and Willems 1994, "Using the Modified Phong Reflectance Model for Physically
/// Based Rendering").
#[must_use]
pub fn phong_lobe(axis: Vec3, exponent: f32, u1: f32, u2: f32) -> Vec3 {
    around(axis, u1.powf(1.0 / (exponent + 1.0)), u2)
}

/// Density of [`phong_lobe`] per unit solid angle.
#[must_use]
pub fn phong_lobe_pdf(cos_theta: f32, exponent: f32) -> f32 {
    if cos_theta <= 0.0 { 0.0 } else { (exponent + 1.0) / TAU * cos_theta.powf(exponent) }
}

/// The power heuristic with β = 2, w = p_a² / (p_a² + p_b²) (Veach and Guibas 1995, "Optimally
/// Combining Sampling Techniques for Monte Carlo Rendering").
#[must_use]
pub fn power_heuristic(p_a: f32, p_b: f32) -> f32 {
    let (a, b) = (p_a * p_a, p_b * p_b);
    if a + b > 0.0 && (a + b).is_finite() {
        a / (a + b)
    } else if p_a > p_b {
        1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use illum_raytrace::rng::SampleRng;

    #[test]
    fn frames_are_orthonormal_for_every_axis() {
        for n in [
            Vec3::Z,
            -Vec3::Z,
            Vec3::X,
            Vec3::new(0.3, -0.5, 0.81).normalize(),
            Vec3::new(0.0, 0.0, -0.999_999).normalize(),
        ] {
            let (t, b) = frame(n);
            for (u, v) in [(t, b), (t, n), (b, n)] {
                assert!(u.dot(v).abs() < 1e-5, "{n}");
            }
            assert!((t.length() - 1.0).abs() < 1e-5 && (b.length() - 1.0).abs() < 1e-5);
            assert!(t.cross(b).abs_diff_eq(n, 1e-5), "right-handed around {n}");
        }
    }

    /// Monte Carlo means of cos θ under each density against their closed forms.
    #[test]
    fn sampled_directions_have_the_stated_densities() {
        let n = Vec3::new(0.2, 0.3, 0.9).normalize();
        let count = 40_000;
        let (mut cos_mean, mut lobe_mean, mut pdf_check) = (0.0f64, 0.0f64, 0.0f64);
        let alpha = 9.0;
        for i in 0..count {
            let mut rng = SampleRng::new(3, i, 0);
            let (u1, u2) = rng.next_2d();
            let d = cosine_hemisphere(n, u1, u2);
            assert!(d.dot(n) >= -1e-6 && (d.length() - 1.0).abs() < 1e-5);
            cos_mean += f64::from(d.dot(n));
            let l = phong_lobe(n, alpha, u1, u2);
            lobe_mean += f64::from(l.dot(n));
            // E[1/pdf] over the hemisphere's cosine density is its solid angle's share: 2π.
            pdf_check += 1.0 / f64::from(cosine_hemisphere_pdf(d.dot(n)));
        }
        let c = count as f64;
        // E[cos θ] = ∫ cos²θ/π dω = 2/3 for the cosine density; (α + 1)/(α + 2) for the lobe.
        assert!((cos_mean / c - 2.0 / 3.0).abs() < 0.005, "{}", cos_mean / c);
        let lobe_expect = f64::from((alpha + 1.0) / (alpha + 2.0));
        assert!((lobe_mean / c - lobe_expect).abs() < 0.003, "{}", lobe_mean / c);
        assert!((pdf_check / c - std::f64::consts::TAU).abs() < 0.1, "{}", pdf_check / c);
    }

    #[test]
    fn the_phong_lobe_density_integrates_to_one() {
        // ∫ (α + 1)/(2π) cos^α θ dω over the hemisphere = 1; midpoint rule in cos θ.
        for alpha in [0.0, 1.0, 20.0] {
            let m = 10_000;
            let sum: f32 = (0..m).map(|i| phong_lobe_pdf((i as f32 + 0.5) / m as f32, alpha) * TAU / m as f32).sum();
            assert!((sum - 1.0).abs() < 1e-3, "α = {alpha}: {sum}");
        }
    }

    #[test]
    fn power_heuristic_weights_sum_to_one() {
        assert_eq!(power_heuristic(1.0, 0.0), 1.0);
        assert!((power_heuristic(1.0, 2.0) - 0.2).abs() < 1e-7);
        assert!((power_heuristic(3.0, 1.5) + power_heuristic(1.5, 3.0) - 1.0).abs() < 1e-6);
        assert_eq!(power_heuristic(f32::INFINITY, 1.0), 1.0);
        assert_eq!(power_heuristic(0.0, 0.0), 0.0);
    }
}
