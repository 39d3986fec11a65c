//! The optics of the ray tree: Schlick's Fresnel approximation, the weights k_r and k_t of the
//! reflected and transmitted rays, and the directions of those rays (lecture 6.4, 6.10).

use illum_core::vectors::{Refraction, reflection, refraction};
use illum_core::{Color, Vec3};
use illum_lighting::Material;

/// Whether `material` sends a mirror-reflected (k_r) or a transmitted (k_t) ray: the Dirac
/// lobes of the ray tree and of the path tracer's BSDF, which [`split`] weighs. The one test of
/// it (the Whitted tree, the path tracer's BSDF and the packet hits' `specular` lanes).
#[must_use]
#[inline]
pub fn reflects_or_transmits(material: &Material) -> bool {
    material.mirror.max_component() > 0.0 || material.transmittance.max_component() > 0.0
}

/// How the reflected and transmitted rays are weighted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Fresnel {
    /// As each material's `fresnel` flag says (MTL illum 5 and 7 set it).
    #[default]
    PerMaterial,
    /// Schlick's Fresnel weights for every reflecting or transmitting material.
    Always,
    /// The fixed k_r and k_t for every material.
    Never,
}

impl Fresnel {
    /// Whether `material` is weighted by Fresnel under this rule.
    #[must_use]
    pub fn applies_to(self, material: &Material) -> bool {
        match self {
            Fresnel::PerMaterial => material.fresnel,
            Fresnel::Always => true,
            Fresnel::Never => false,
        }
    }
}

/// Schlick's approximation of the Fresnel reflectance, F = F₀ + (1 − F₀)(1 − cos θ)⁵ (Schlick
/// 1994, "An Inexpensive BRDF Model for Physically-based Rendering").
///
/// `cos_theta` is the cosine of the angle on the optically thinner side of the interface (the
/// incident angle entering glass, the transmitted angle leaving it), clamped to [0, 1].
#[must_use]
pub fn schlick(f0: f32, cos_theta: f32) -> f32 {
    let m = 1.0 - cos_theta.clamp(0.0, 1.0);
    let m2 = m * m;
    f0 + (1.0 - f0) * m2 * m2 * m
}

/// Normal-incidence reflectance F₀ = ((η − 1)/(η + 1))² of an interface of relative index η.
#[must_use]
pub fn normal_reflectance(eta: f32) -> f32 {
    let r = (eta - 1.0) / (eta + 1.0);
    r * r
}

/// The index of refraction a ray tracer can use: the material's, or 1 (no bending) when it is
/// not a positive finite number. Loaded scenes hold only iors in [0.001, 10]; this covers scenes
/// built in code.
#[must_use]
pub fn usable_ior(material: &Material) -> f32 {
    if material.ior.is_finite() && material.ior > 0.0 { material.ior } else { 1.0 }
}

/// What leaves a surface point along the mirror and refraction directions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpecularSplit {
    /// k_r: the weight of the reflected ray (the left child of the ray tree).
    pub reflect: Color,
    /// k_t: the weight of the transmitted ray (the right child).
    pub transmit: Color,
    /// The reflected direction r = 2(v·n)n − v, away from the surface on the incident side.
    pub reflected: Vec3,
    /// The transmitted direction by Snell's law, into the far side; `None` when nothing is
    /// transmitted (k_t = 0, or total internal reflection, whose k_t was added to k_r).
    pub transmitted: Option<Vec3>,
}

/// Splits the light leaving along `v` (unit, away from the surface) into its reflected and
/// transmitted parents (Whitted 1980; lecture 6.10).
///
/// `n` is the unit shading normal on `v`'s side and `ng` the unit geometric normal on that side;
/// `entering` says whether `v` is outside the material (the ray hit the front face), which
/// makes the relative index η = ior (entering) or 1/ior (leaving). Without Fresnel the weights
/// are the material's k_r (`mirror`) and k_t (`transmittance`). With Fresnel (`fresnel`): a
/// transmitting material reflects F (white) and transmits (1 − F)·k_t, with Schlick's F for
/// F₀ = ((η − 1)/(η + 1))²; a mirror that transmits nothing reflects Schlick's F with F₀ = k_r
/// per channel (a metal's colour at normal incidence rising to white at grazing angles).
/// On total internal reflection the transmitted weight is added to the reflected one.
///
/// A shading normal on the far side from `v` is replaced by `ng`; a direction that it would
/// send to the wrong side of the geometric surface (possible where interpolated normals tilt far
/// from the face) is recomputed with `ng`.
#[must_use]
pub fn split(material: &Material, v: Vec3, n: Vec3, ng: Vec3, entering: bool, fresnel: bool) -> SpecularSplit {
    // A shading normal facing away from v says nothing about this side of the surface.
    let n = if v.dot(n) > 0.0 { n } else { ng };
    let mut reflected = reflection(v, n);
    if reflected.dot(ng) <= 0.0 {
        reflected = reflection(v, ng);
    }
    let k_t = material.transmittance;
    let transmits = k_t.max_component() > 0.0;
    let ior = usable_ior(material);
    let eta = if entering { ior } else { 1.0 / ior };
    let transmitted = if transmits {
        match refraction(v, n, eta) {
            Refraction::Transmitted(t) if t.dot(ng) < 0.0 => Some(t),
            Refraction::Transmitted(_) => match refraction(v, ng, eta) {
                Refraction::Transmitted(t) => Some(t),
                Refraction::TotalInternalReflection => None,
            },
            Refraction::TotalInternalReflection => None,
        }
    } else {
        None
    };
    let cos_v = v.dot(n).clamp(0.0, 1.0);
    let (mut reflect, transmit) = if !fresnel {
        (material.mirror, k_t)
    } else if transmits {
        let f = match transmitted {
            // Schlick's cosine is taken on the thinner side: the incident one when η ≥ 1.
            Some(t) if eta < 1.0 => schlick(normal_reflectance(eta), (-t).dot(n)),
            Some(_) => schlick(normal_reflectance(eta), cos_v),
            None => 1.0,
        };
        (Color::splat(f), k_t * (1.0 - f))
    } else {
        let f0 = material.mirror;
        let fr = |c: f32| if c > 0.0 { schlick(c, cos_v) } else { 0.0 };
        (Color::new(fr(f0.r), fr(f0.g), fr(f0.b)), Color::BLACK)
    };
    if transmits && transmitted.is_none() {
        // Total internal reflection: the light that would have been transmitted is reflected.
        reflect += transmit;
    }
    SpecularSplit {
        reflect,
        transmit: if transmitted.is_some() { transmit } else { Color::BLACK },
        reflected,
        transmitted,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glass(fresnel: bool) -> Material {
        Material {
            mirror: Color::splat(0.1),
            transmittance: Color::splat(0.9),
            ior: 1.5,
            fresnel,
            ..Material::default()
        }
    }

    #[test]
    fn schlick_is_f0_head_on_and_one_at_grazing_incidence() {
        assert_eq!(schlick(0.04, 1.0), 0.04);
        assert_eq!(schlick(0.04, 0.0), 1.0);
        // cos θ = 0.5: 0.04 + 0.96 · 0.5⁵ = 0.07.
        assert!((schlick(0.04, 0.5) - 0.07).abs() < 1e-7);
        assert!((normal_reflectance(1.5) - 0.04).abs() < 1e-7);
    }

    #[test]
    fn fixed_weights_are_k_r_and_k_t_and_the_rays_obey_the_laws() {
        let a = 30f32.to_radians();
        let v = Vec3::new(a.sin(), 0.0, a.cos());
        let s = split(&glass(false), v, Vec3::Z, Vec3::Z, true, false);
        assert_eq!((s.reflect, s.transmit), (Color::splat(0.1), Color::splat(0.9)));
        assert!(s.reflected.abs_diff_eq(Vec3::new(-a.sin(), 0.0, a.cos()), 1e-6));
        let t = s.transmitted.expect("no TIR entering glass");
        // sin θ_t = sin 30° / 1.5 = 1/3, on the far side, continuing away from v.
        assert!((t.x + 1.0 / 3.0).abs() < 1e-6 && t.z < 0.0, "{t}");
    }

    #[test]
    fn leaving_glass_beyond_the_critical_angle_reflects_everything() {
        // Critical angle asin(1/1.5) = 41.8°; at 45° the ray is totally reflected.
        let a = 45f32.to_radians();
        let v = Vec3::new(a.sin(), 0.0, a.cos());
        for fresnel in [false, true] {
            let s = split(&glass(fresnel), v, Vec3::Z, Vec3::Z, false, fresnel);
            assert_eq!(s.transmitted, None);
            assert_eq!(s.transmit, Color::BLACK);
            // k_r + k_t = 0.1 + 0.9 without Fresnel; F = 1 with it.
            assert!((s.reflect.r - 1.0).abs() < 1e-6, "{fresnel}: {:?}", s.reflect);
        }
        // At 40° the ray still leaves.
        let b = 40f32.to_radians();
        let s = split(&glass(false), Vec3::new(b.sin(), 0.0, b.cos()), Vec3::Z, Vec3::Z, false, false);
        assert!(s.transmitted.is_some());
    }

    #[test]
    fn fresnel_glass_reflects_four_percent_head_on() {
        let s = split(&glass(true), Vec3::Z, Vec3::Z, Vec3::Z, true, true);
        assert!((s.reflect.r - 0.04).abs() < 1e-6);
        assert!((s.transmit.r - 0.96 * 0.9).abs() < 1e-6);
        // Leaving, head on, the same.
        let s = split(&glass(true), Vec3::Z, Vec3::Z, Vec3::Z, false, true);
        assert!((s.reflect.r - 0.04).abs() < 1e-6);
    }

    #[test]
    fn a_fresnel_mirror_keeps_its_colour_head_on_and_whitens_at_grazing() {
        let m = Material { mirror: Color::new(0.9, 0.6, 0.0), fresnel: true, ..Material::default() };
        let head_on = split(&m, Vec3::Z, Vec3::Z, Vec3::Z, true, true);
        assert_eq!(head_on.reflect, Color::new(0.9, 0.6, 0.0));
        let grazing = split(&m, Vec3::new(1.0, 0.0, 1e-3).normalize(), Vec3::Z, Vec3::Z, true, true);
        assert!(grazing.reflect.r > 0.99 && grazing.reflect.g > 0.98 && grazing.reflect.b == 0.0);
    }

    #[test]
    fn a_shading_normal_that_would_reflect_below_the_surface_falls_back_to_the_face() {
        // v grazes the face; the shading normal, tilted away from v, would send r into it.
        let v = Vec3::new(1.0, 0.0, 0.05).normalize();
        let tilted = Vec3::new(-0.04, 0.0, 1.0).normalize();
        assert!(v.dot(tilted) > 0.0 && reflection(v, tilted).z < 0.0);
        let s = split(&Material { mirror: Color::WHITE, ..Material::default() }, v, tilted, Vec3::Z, true, false);
        assert!(s.reflected.z > 0.0);
        assert!(s.reflected.abs_diff_eq(reflection(v, Vec3::Z), 1e-6));
    }

    #[test]
    fn a_bad_ior_does_not_bend_the_ray() {
        let m = Material { transmittance: Color::WHITE, ior: -2.0, ..Material::default() };
        let v = Vec3::new(0.6, 0.0, 0.8);
        let s = split(&m, v, Vec3::Z, Vec3::Z, true, false);
        assert!(s.transmitted.expect("straight through").abs_diff_eq(-v, 1e-6));
        assert_eq!(usable_ior(&Material { ior: f32::NAN, ..m }), 1.0);
    }
}
