//! Directions drawn from the densities the path tracer needs: cosine-weighted hemispheres and
//! Phong lobes, in an orthonormal frame around a unit vector.

use std::f32::consts::{FRAC_1_PI, TAU};

use illum_core::Vec3;

use crate::lanes::max0;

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

/// (sin 2πu, cos 2πu) for u in [0, 1), without a library call: u is reduced exactly to
/// f ∈ [−1/8, 1/8] around the nearest quarter turn q/4, the sine and cosine of θ = 2πf come
/// from their Taylor series to θ⁹ and θ¹⁰ (truncation below 2·10⁻⁹ for |θ| ≤ π/4), and the
/// quarter turn swaps and negates them.
#[must_use]
#[inline(always)]
pub fn sin_cos_turns(u: f32) -> (f32, f32) {
    let q = (u * 4.0 + 0.5).floor();
    // Exact: q/4 has few bits and u − q/4 is a difference of nearby floats (Sterbenz).
    let f = u - q * 0.25;
    let t = f * TAU;
    let t2 = t * t;
    let s = t * (1.0 + t2 * (-1.0 / 6.0 + t2 * (1.0 / 120.0 + t2 * (-1.0 / 5040.0 + t2 * (1.0 / 362_880.0)))));
    let c =
        1.0 + t2 * (-0.5 + t2 * (1.0 / 24.0 + t2 * (-1.0 / 720.0 + t2 * (1.0 / 40_320.0 + t2 * (-1.0 / 3_628_800.0)))));
    // q ∈ {0, 1, 2, 3, 4} for u ∈ [0, 1); 4 is a whole turn, as 0. Quarter turn q maps
    // (s, c) to (s, c), (c, −s), (−s, −c), (−c, s): written as selects and exact sign flips,
    // which vectorise where a `match` would not.
    // q as an integer by the bits of 1.5 · 2²³ + q (exact for |q| < 2²²), a conversion that
    // vectorises where `as i32`'s saturation did not.
    let quarter = ((q + 12_582_912.0).to_bits() as i32).wrapping_sub(0x4b40_0000) & 3;
    let swap = quarter & 1 != 0;
    let sin_sign = if quarter & 2 != 0 { -1.0 } else { 1.0 };
    let cos_sign = if (quarter + 1) & 2 != 0 { -1.0 } else { 1.0 };
    let (a, b) = if swap { (c, s) } else { (s, c) };
    (a * sin_sign, b * cos_sign)
}

/// The direction with polar angle cos θ = `cos_theta` about unit `axis` and azimuth 2π·`u`,
/// normalised (the axis itself where rounding left it unnormalisable). Written without library
/// calls or branches ([`sin_cos_turns`], selects), so that the path tracer's lanes, which call it
/// for each lane, run it as SIMD code.
#[inline(always)]
fn around(axis: Vec3, cos_theta: f32, u: f32) -> Vec3 {
    let (t, b) = frame(axis);
    let sin_theta = max0(1.0 - cos_theta * cos_theta).sqrt();
    let (s, c) = sin_cos_turns(u);
    let v = t * (sin_theta * c) + b * (sin_theta * s) + axis * cos_theta;
    let rcp = 1.0 / v.length();
    if rcp.is_finite() && rcp > 0.0 { v * rcp } else { axis }
}

/// A direction on the hemisphere around `n` with density cos θ / π (Malley's method: a uniform
/// point on the disc, cos θ = √(1 − u₁), lifted to the hemisphere).
#[must_use]
#[inline(always)]
pub fn cosine_hemisphere(n: Vec3, u1: f32, u2: f32) -> Vec3 {
    around(n, max0(1.0 - u1).sqrt(), u2)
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
    use illum_trace::rng::SampleRng;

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

    #[test]
    fn sine_and_cosine_of_turns_match_the_library_to_a_few_ulps() {
        let mut worst = 0.0f64;
        for k in 0..(1 << 16) {
            let u = k as f32 / 65536.0;
            let (s, c) = sin_cos_turns(u);
            let (es, ec) = (f64::from(u) * std::f64::consts::TAU).sin_cos();
            worst = worst.max((f64::from(s) - es).abs()).max((f64::from(c) - ec).abs());
        }
        assert!(worst < 4e-7, "worst error {worst}");
        assert_eq!(sin_cos_turns(0.0), (0.0, 1.0));
        let (s, c) = sin_cos_turns(0.25);
        assert!((s - 1.0).abs() < 1e-7 && c.abs() < 1e-7);
    }
}
