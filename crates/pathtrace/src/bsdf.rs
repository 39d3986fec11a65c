//! The path tracer's reading of illum's `Material`: a Lambertian lobe (k_d), an
//! energy-conserving Phong lobe (k_s, shininess), a mirror (k_r) and a dielectric's transmission
//! (k_t, ior), weighted as the Whitted tracer weights them.

use std::f32::consts::{FRAC_1_PI, TAU};

use illum_core::vectors::reflection;
use illum_core::{Color, Vec3};
use illum_raytrace::SurfaceHit;
use illum_raytrace::optics::split;

use crate::sampling::{cosine_hemisphere, cosine_hemisphere_pdf, phong_lobe, phong_lobe_pdf};

/// The scattering at one hit, seen from the outgoing direction `wo`.
///
/// f(wo, wi) = k_d/π + k_s (α + 2)/(2π) max(0, r·wi)^α for wi on the side of `wo` (both the
/// shading and the geometric normal must agree), with r the mirror direction of wo: the
/// Lambertian lobe and the normalised Phong lobe of Lafortune and Willems (1994), which
/// reflects at most k_s of the incident power (Lewis 1994, "Making Shaders More Physically
/// Plausible"). On top come two Dirac lobes, the mirror direction with weight k_r and the
/// refracted one with k_t, with the weights of [`illum_raytrace::optics::split`] (fixed, or
/// Schlick's Fresnel), so that the path tracer and the Whitted tracer agree on every material.
///
/// Sampling picks one of the four lobes with probability proportional to the mean of its
/// weight (k_d, k_s, k_r, k_t), then a direction in it: cosine-weighted for the Lambertian lobe,
/// cos^α about r for the Phong lobe. The two smooth lobes share directions, so the density of a
/// direction is the mixture p_d·pdf_d + p_s·pdf_s.
#[derive(Clone, Copy, Debug)]
pub struct Bsdf {
    n: Vec3,
    ng: Vec3,
    r: Vec3,
    k_d: Color,
    k_s: Color,
    exponent: f32,
    reflect: Color,
    transmit: Color,
    reflected: Vec3,
    transmitted: Option<Vec3>,
    /// Lobe probabilities: diffuse, glossy, mirror, transmission (summing to 1, or all 0).
    p: [f32; 4],
}

/// A direction drawn from a [`Bsdf`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample {
    /// The incident direction (unit, away from the surface).
    pub wi: Vec3,
    /// f · cos θ / pdf for smooth lobes, k / p for Dirac ones: what the path throughput is
    /// multiplied by.
    pub weight: Color,
    /// The density of `wi` per unit solid angle for smooth lobes (for multiple importance
    /// sampling); `None` for Dirac lobes, which light sampling cannot produce.
    pub pdf: Option<f32>,
}

impl Bsdf {
    /// The scattering of `hit`'s material towards `wo` (= −ray direction); `fresnel` chooses
    /// Schlick's weights for the Dirac lobes.
    #[must_use]
    pub fn new(hit: &SurfaceHit, wo: Vec3, fresnel: bool) -> Bsdf {
        let m = &hit.material;
        let (n, ng) = (hit.shading_normal, hit.geometric_normal);
        // A shading normal facing away from wo would flip the lobes: use the face instead.
        let n = if n.dot(wo) > 0.0 { n } else { ng };
        let exponent = if m.shininess.is_finite() { m.shininess.max(0.0) } else { 0.0 };
        let (reflect, transmit, reflected, transmitted) =
            if m.mirror.max_component() > 0.0 || m.transmittance.max_component() > 0.0 {
                let s = split(m, wo, n, ng, hit.front, fresnel);
                (s.reflect, s.transmit, s.reflected, s.transmitted)
            } else {
                (Color::BLACK, Color::BLACK, Vec3::ZERO, None)
            };
        let weights = [m.k_d.mean(), m.k_s.mean(), reflect.mean(), transmit.mean()]
            .map(|w| if w.is_finite() { w.max(0.0) } else { 0.0 });
        let total: f32 = weights.iter().sum();
        let p = if total > 0.0 { weights.map(|w| w / total) } else { [0.0; 4] };
        Bsdf {
            n,
            ng,
            r: reflection(wo, n),
            k_d: m.k_d,
            k_s: m.k_s,
            exponent,
            reflect,
            transmit,
            reflected,
            transmitted,
            p,
        }
    }

    /// True when nothing is scattered (a black or purely emissive surface): the path ends.
    #[must_use]
    pub fn is_black(&self) -> bool {
        self.p.iter().all(|&p| p == 0.0)
    }

    /// True when some light is scattered by the smooth lobes, so that light sampling can help.
    #[must_use]
    pub fn has_smooth(&self) -> bool {
        self.p[0] + self.p[1] > 0.0
    }

    /// max(0, cos θ) of `wi` against the shading normal, the cosine of the rendering equation.
    #[must_use]
    pub fn cos_theta(&self, wi: Vec3) -> f32 {
        wi.dot(self.n).max(0.0)
    }

    /// The smooth part f(wo, wi) (the Dirac lobes are zero almost everywhere).
    #[must_use]
    pub fn eval(&self, wi: Vec3) -> Color {
        if wi.dot(self.n) <= 0.0 || wi.dot(self.ng) <= 0.0 {
            return Color::BLACK;
        }
        let mut f = self.k_d * FRAC_1_PI;
        if self.p[1] > 0.0 {
            let c = self.r.dot(wi);
            if c > 0.0 {
                f += self.k_s * ((self.exponent + 2.0) / TAU * c.powf(self.exponent));
            }
        }
        f
    }

    /// Density of `wi` under [`Bsdf::sample`]'s smooth lobes, per unit solid angle.
    #[must_use]
    pub fn pdf(&self, wi: Vec3) -> f32 {
        if wi.dot(self.n) <= 0.0 || wi.dot(self.ng) <= 0.0 {
            return 0.0;
        }
        let mut pdf = self.p[0] * cosine_hemisphere_pdf(wi.dot(self.n));
        if self.p[1] > 0.0 {
            pdf += self.p[1] * phong_lobe_pdf(self.r.dot(wi), self.exponent);
        }
        pdf
    }

    /// Draws an incident direction from `u_lobe` (which lobe) and (`u1`, `u2`) (where in it).
    /// `None` when the surface scatters nothing or the drawn direction falls below it.
    #[must_use]
    pub fn sample(&self, u_lobe: f32, u1: f32, u2: f32) -> Option<BsdfSample> {
        let [pd, ps, pr, _] = self.p;
        if self.is_black() {
            return None;
        }
        if u_lobe < pd + ps {
            let wi =
                if u_lobe < pd { cosine_hemisphere(self.n, u1, u2) } else { phong_lobe(self.r, self.exponent, u1, u2) };
            let pdf = self.pdf(wi);
            if pdf <= 0.0 || !pdf.is_finite() {
                return None;
            }
            let weight = self.eval(wi) * (wi.dot(self.n) / pdf);
            return Some(BsdfSample { wi, weight, pdf: Some(pdf) });
        }
        if u_lobe < pd + ps + pr || self.transmitted.is_none() {
            return Some(BsdfSample { wi: self.reflected, weight: self.reflect * (1.0 / self.p[2]), pdf: None })
                .filter(|_| self.p[2] > 0.0);
        }
        let wi = self.transmitted?;
        Some(BsdfSample { wi, weight: self.transmit * (1.0 / self.p[3]), pdf: None })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use illum_lighting::Material;
    use illum_raytrace::rng::SampleRng;

    fn hit(material: Material) -> SurfaceHit {
        SurfaceHit {
            t: 1.0,
            point: Vec3::ZERO,
            geometric_normal: Vec3::Z,
            shading_normal: Vec3::Z,
            lit_normal: Vec3::Z,
            front: true,
            material,
            emission: Color::BLACK,
            object: 0,
            triangle: 0,
        }
    }

    /// ∫ f cos θ dω by importance sampling: the directional albedo seen from `wo`.
    fn albedo(bsdf: &Bsdf, n: u64) -> Color {
        let mut sum = Color::BLACK;
        for i in 0..n {
            let mut rng = SampleRng::new(11, i, 0);
            let u = rng.next_f32();
            let (u1, u2) = rng.next_2d();
            if let Some(s) = bsdf.sample(u, u1, u2) {
                sum += s.weight;
            }
        }
        sum * (1.0 / n as f32)
    }

    #[test]
    fn a_lambertian_surface_reflects_k_d() {
        let m = Material { k_d: Color::new(0.5, 0.25, 0.75), ..Material::default() };
        let b = Bsdf::new(&hit(m), Vec3::new(0.3, 0.0, 0.95).normalize(), false);
        // Every cosine-sampled direction carries exactly k_d.
        let s = b.sample(0.3, 0.2, 0.9).expect("a direction");
        assert!((s.weight.r - 0.5).abs() < 1e-5 && (s.weight.b - 0.75).abs() < 1e-5);
        assert!((b.eval(Vec3::Z).g - 0.25 / std::f32::consts::PI).abs() < 1e-7);
        assert!(b.eval(-Vec3::Z) == Color::BLACK && b.pdf(-Vec3::Z) == 0.0);
    }

    #[test]
    fn the_normalised_phong_lobe_reflects_at_most_k_s() {
        // Head on (r = n) the albedo is k_s exactly: ∫ (α + 2)/(2π) cos^{α+1} θ dω = 1 over the
        // hemisphere. At grazing angles part of the lobe falls below the surface: less.
        for alpha in [1.0, 30.0, 300.0] {
            let m = Material { k_d: Color::BLACK, k_s: Color::splat(0.8), shininess: alpha, ..Material::default() };
            let a = albedo(&Bsdf::new(&hit(m), Vec3::Z, false), 20_000);
            assert!((a.r - 0.8).abs() < 0.02, "α = {alpha}: {a:?}");
            let grazing = albedo(&Bsdf::new(&hit(m), Vec3::new(0.95, 0.0, 0.3).normalize(), false), 20_000);
            assert!(grazing.r < 0.8, "α = {alpha}: {grazing:?}");
        }
    }

    #[test]
    fn mirror_and_glass_lobes_carry_their_weights() {
        let chrome = Material { k_d: Color::BLACK, mirror: Color::splat(0.9), ..Material::default() };
        let wo = Vec3::new(0.6, 0.0, 0.8);
        let s = Bsdf::new(&hit(chrome), wo, false).sample(0.5, 0.1, 0.1).expect("the mirror");
        assert_eq!(s.pdf, None);
        assert!(s.wi.abs_diff_eq(Vec3::new(-0.6, 0.0, 0.8), 1e-6) && (s.weight.r - 0.9).abs() < 1e-6);
        let glass = Material {
            k_d: Color::BLACK,
            mirror: Color::splat(0.1),
            transmittance: Color::splat(0.9),
            ior: 1.5,
            ..Material::default()
        };
        let b = Bsdf::new(&hit(glass), wo, false);
        let a = albedo(&b, 4000);
        assert!((a.r - 1.0).abs() < 1e-3, "k_r + k_t in expectation: {a:?}");
        let t = b.sample(0.95, 0.0, 0.0).expect("transmitted");
        assert!(t.wi.z < 0.0 && (t.weight.r - 1.0).abs() < 1e-6, "{t:?}");
    }

    #[test]
    fn a_black_surface_scatters_nothing() {
        let m = Material { k_d: Color::BLACK, ..Material::default() };
        let b = Bsdf::new(&hit(m), Vec3::Z, true);
        assert!(b.is_black() && !b.has_smooth());
        assert_eq!(b.sample(0.5, 0.5, 0.5), None);
    }
}
