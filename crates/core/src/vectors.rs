//! The lecture's vectors (6.4): reflection r, Blinn's halfway vector h, and refraction t.
//!
//! Convention throughout illum: `n`, `l`, `v`, `r`, `h` are unit vectors pointing *away* from the
//! surface (`l` towards the light, `v` towards the eye).

use glam::Vec3;

/// Reflection vector r = 2(l·n)n − l (lecture 6.4).
///
/// `l` and `n` are unit vectors away from the surface; so is the result.
/// glam's `Vec3::reflect` takes the incident direction instead: `r == (-l).reflect(n)`.
#[must_use]
pub fn reflection(l: Vec3, n: Vec3) -> Vec3 {
    2.0 * l.dot(n) * n - l
}

/// Halfway vector h = (l + v)/|l + v| (Blinn 1977; lecture 6.4).
///
/// When `l == −v` the sum vanishes and no halfway direction exists; `n` is returned then, which
/// gives n·h = 1. Callers that care (GL's specular needs n·l > 0) never reach that case with a
/// lit surface.
#[must_use]
pub fn halfway(l: Vec3, v: Vec3, n: Vec3) -> Vec3 {
    (l + v).try_normalize().unwrap_or(n)
}

/// The outcome of Snell's law at an interface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Refraction {
    /// The transmitted direction t, a unit vector pointing *into* the far medium.
    Transmitted(Vec3),
    /// No transmitted ray: sin θ_t would exceed 1 (total internal reflection).
    TotalInternalReflection,
}

/// Refraction by Snell's law sin θ_l / sin θ_t = η = η_t / η_l (lecture 6.4).
///
/// `l` points away from the surface on the incident side, `n` is the unit normal on that same
/// side (l·n ≥ 0), and `eta` is η_t/η_l. With cos θ_t = √(1 − (1 − cos² θ_l)/η²),
/// t = −(1/η) l − (cos θ_t − (1/η) cos θ_l) n. A negative radicand is total internal reflection.
#[must_use]
pub fn refraction(l: Vec3, n: Vec3, eta: f32) -> Refraction {
    let cos_l = l.dot(n);
    let radicand = 1.0 - (1.0 - cos_l * cos_l) / (eta * eta);
    if radicand < 0.0 {
        return Refraction::TotalInternalReflection;
    }
    let cos_t = radicand.sqrt();
    Refraction::Transmitted(-l / eta - (cos_t - cos_l / eta) * n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn unit_vec3() -> impl Strategy<Value = Vec3> {
        (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0)
            .prop_filter("non-zero", |(x, y, z)| x * x + y * y + z * z > 1e-2)
            .prop_map(|(x, y, z)| Vec3::new(x, y, z).normalize())
    }

    proptest! {
        #[test]
        fn reflection_mirrors_l_about_n(l in unit_vec3(), n in unit_vec3()) {
            let r = reflection(l, n);
            prop_assert!((r.length() - 1.0).abs() < 1e-5);
            prop_assert!((r.dot(n) - l.dot(n)).abs() < 1e-5);
            prop_assert!(r.abs_diff_eq((-l).reflect(n), 1e-5));
            // r lies in the plane of l and n.
            prop_assert!(r.dot(l.cross(n)).abs() < 1e-5);
        }

        #[test]
        fn halfway_bisects_l_and_v(l in unit_vec3(), v in unit_vec3()) {
            prop_assume!((l + v).length() > 1e-2);
            let h = halfway(l, v, Vec3::Z);
            prop_assert!((h.length() - 1.0).abs() < 1e-5);
            prop_assert!((h.dot(l) - h.dot(v)).abs() < 1e-5);
            // The angle between l and v is twice the angle between l and h.
            let half = h.dot(l).clamp(-1.0, 1.0).acos();
            let full = l.dot(v).clamp(-1.0, 1.0).acos();
            prop_assert!((2.0 * half - full).abs() < 1e-3);
        }

        #[test]
        fn refraction_obeys_snell(l in unit_vec3(), eta in 0.3f32..3.0) {
            let n = Vec3::Z;
            let l = if l.z < 0.0 { Vec3::new(l.x, l.y, -l.z) } else { l };
            let sin_l = (1.0 - l.z * l.z).max(0.0).sqrt();
            match refraction(l, n, eta) {
                Refraction::Transmitted(t) => {
                    prop_assert!((t.length() - 1.0).abs() < 1e-4);
                    prop_assert!(t.dot(n) <= 1e-6, "t goes into the far side");
                    let sin_t = (1.0 - t.z * t.z).max(0.0).sqrt();
                    prop_assert!((sin_l - eta * sin_t).abs() < 1e-3, "sin θ_l = η sin θ_t");
                    // t lies in the plane of incidence, on the opposite side of n from l.
                    prop_assert!(t.dot(l.cross(n)).abs() < 1e-4);
                    let lt = Vec3::new(l.x, l.y, 0.0);
                    let tt = Vec3::new(t.x, t.y, 0.0);
                    prop_assert!(lt.dot(tt) <= 1e-6);
                }
                Refraction::TotalInternalReflection => {
                    prop_assert!(sin_l / eta > 1.0 - 1e-5, "TIR only beyond the critical angle");
                }
            }
        }
    }

    #[test]
    fn normal_incidence_passes_straight_through() {
        let t = refraction(Vec3::Z, Vec3::Z, 1.5);
        assert_eq!(t, Refraction::Transmitted(-Vec3::Z));
    }

    #[test]
    fn glass_to_air_beyond_critical_angle_is_total_internal_reflection() {
        // Critical angle for η = 1/1.5 is asin(1/1.5) = 41.81°.
        let eta = 1.0 / 1.5;
        let at = |deg: f32| {
            let a = deg.to_radians();
            refraction(Vec3::new(a.sin(), 0.0, a.cos()), Vec3::Z, eta)
        };
        assert!(matches!(at(41.0), Refraction::Transmitted(_)));
        assert_eq!(at(42.5), Refraction::TotalInternalReflection);
    }

    #[test]
    fn halfway_of_opposite_vectors_falls_back_to_normal() {
        assert_eq!(halfway(Vec3::X, -Vec3::X, Vec3::Y), Vec3::Y);
    }
}
