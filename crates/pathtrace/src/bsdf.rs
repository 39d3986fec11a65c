//! The path tracer's reading of illum's `Material`: a Lambertian lobe (k_d), an
//! energy-conserving Phong lobe (k_s, shininess), a mirror (k_r) and a dielectric's transmission
//! (k_t, ior), weighted as the Whitted tracer weights them.

#![allow(clippy::needless_range_loop, reason = "lane loops index several arrays by lane, the form that vectorises")]

use std::f32::consts::{FRAC_1_PI, TAU};

use illum_core::vectors::reflection;
use illum_core::{Color, Vec3};
use illum_lighting::Material;
use illum_raytrace::optics::split;
use illum_raytrace::{LANES, SurfaceLanes};

use crate::lanes::{Lf, V3, cosine_hemisphere, dot, lanes_of, mask_of, max0, on, select};
use crate::sampling::{phong_lobe, phong_lobe_pdf};

/// The scattering at the hits of up to [`LANES`] paths, one per lane, each seen from its
/// outgoing direction `wo`.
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
///
/// Lanes not in [`Bsdfs::fill`]'s mask hold a black BSDF.
#[derive(Clone, Copy, Debug, Default)]
// 64-byte aligned, as every lane array in it: one AVX-512 register, never split across cache lines.
#[repr(align(64))]
pub(crate) struct Bsdfs {
    n: V3,
    ng: V3,
    r: V3,
    k_d: V3,
    k_s: V3,
    exponent: Lf,
    reflect: V3,
    transmit: V3,
    reflected: V3,
    transmitted: V3,
    /// Lanes with a transmitted direction (not totally reflected).
    has_transmitted: u16,
    /// Lobe probabilities: diffuse, glossy, mirror, transmission (summing to 1, or all 0).
    p: [Lf; 4],
    /// Lanes with a glossy lobe (p[1] > 0), the only ones that need `powf`.
    glossy: u16,
}

/// Directions drawn from [`Bsdfs`].
#[derive(Clone, Copy, Debug, Default)]
// 64-byte aligned, as every lane array in it: one AVX-512 register, never split across cache lines.
#[repr(align(64))]
pub(crate) struct BsdfSamples {
    /// Lanes that drew a direction.
    pub(crate) valid: u16,
    /// Of those, the lanes whose direction came from a Dirac lobe, which light sampling cannot
    /// produce (no density).
    pub(crate) dirac: u16,
    /// The incident direction (unit, away from the surface).
    pub(crate) wi: V3,
    /// f · cos θ / pdf for smooth lobes, k / p for Dirac ones: what the path throughput is
    /// multiplied by.
    pub(crate) weight: V3,
    /// The density of `wi` per unit solid angle, for multiple importance sampling (smooth
    /// lobes only).
    pub(crate) pdf: Lf,
}

impl Bsdfs {
    /// [`Bsdfs::fill`] into a new value.
    #[cfg(test)]
    pub(crate) fn new(
        hits: &SurfaceLanes,
        material: impl Fn(u32) -> Material,
        wo: &V3,
        mask: u16,
        fresnel: impl Fn(&Material) -> bool,
    ) -> Bsdfs {
        let mut b = Bsdfs::default();
        b.fill(hits, material, wo, mask, fresnel);
        b
    }

    /// The scattering of each hit of `hits` in `mask` (which must be hit lanes) towards
    /// `wo[i]` (= −ray direction), written into `self`, every field (built and returned, the
    /// 2.8 kB were zeroed and then copied once more on every bounce); `fresnel(material)`
    /// chooses Schlick's weights for the Dirac lobes, of the lanes whose materials reflect or
    /// transmit, which `material(index)` finds ([`illum_raytrace::Geometry::lane_material`]).
    #[inline(always)]
    pub(crate) fn fill(
        &mut self,
        hits: &SurfaceLanes,
        material: impl Fn(u32) -> Material,
        wo: &V3,
        mask: u16,
        fresnel: impl Fn(&Material) -> bool,
    ) {
        let b = self;
        let ns = V3 { x: hits.shading_normal[0], y: hits.shading_normal[1], z: hits.shading_normal[2] };
        let ng = V3 { x: hits.geometric_normal[0], y: hits.geometric_normal[1], z: hits.geometric_normal[2] };
        let facing = dot(&ns, wo);
        let mut weights = [[0.0f32; LANES]; 4];
        for i in 0..LANES {
            // A shading normal facing away from wo would flip the lobes: use the face instead.
            let shading = facing[i] > 0.0;
            let n = Vec3::new(
                select(shading, ns.x[i], ng.x[i]),
                select(shading, ns.y[i], ng.y[i]),
                select(shading, ns.z[i], ng.z[i]),
            );
            let wo = wo.get(i);
            b.n.set(i, n);
            b.r.set(i, reflection(wo, n));
            let shininess = hits.shininess[i];
            b.exponent[i] = if shininess.is_finite() { max0(shininess) } else { 0.0 };
            let k_d = Color::new(hits.k_d[0][i], hits.k_d[1][i], hits.k_d[2][i]);
            let k_s = Color::new(hits.k_s[0][i], hits.k_s[1][i], hits.k_s[2][i]);
            b.k_d.set_color(i, k_d);
            b.k_s.set_color(i, k_s);
            for (k, w) in [k_d.mean(), k_s.mean()].into_iter().enumerate() {
                weights[k][i] = if w.is_finite() { max0(w) } else { 0.0 };
            }
        }
        b.ng = ng;
        // The Dirac lobes' fields, zero but where the specular loop below sets them.
        (b.reflect, b.transmit, b.reflected, b.transmitted) = (V3::ZERO, V3::ZERO, V3::ZERO, V3::ZERO);
        b.has_transmitted = 0;
        for i in lanes_of(hits.specular & mask) {
            let m = material(hits.material[i]);
            let s = split(&m, wo.get(i), b.n.get(i), ng.get(i), on(hits.front, i), fresnel(&m));
            b.reflected.set(i, s.reflected);
            if let Some(t) = s.transmitted {
                b.transmitted.set(i, t);
                b.has_transmitted |= 1 << i;
            }
            b.reflect.set_color(i, s.reflect);
            b.transmit.set_color(i, s.transmit);
            for (k, w) in [s.reflect.mean(), s.transmit.mean()].into_iter().enumerate() {
                weights[k + 2][i] = if w.is_finite() { max0(w) } else { 0.0 };
            }
        }
        for i in 0..LANES {
            let total = weights[0][i] + weights[1][i] + weights[2][i] + weights[3][i];
            for k in 0..4 {
                let p = if total > 0.0 { weights[k][i] / total } else { 0.0 };
                b.p[k][i] = if on(mask, i) { p } else { 0.0 };
            }
        }
        b.glossy = mask_of(|i| b.p[1][i] > 0.0);
    }

    /// Lanes that scatter nothing (a black or purely emissive surface): their paths end.
    #[inline(always)]
    pub(crate) fn black(&self) -> u16 {
        mask_of(|i| (self.p[0][i] == 0.0) & (self.p[1][i] == 0.0) & (self.p[2][i] == 0.0) & (self.p[3][i] == 0.0))
    }

    /// Lanes where the smooth lobes scatter some light, so that light sampling can help.
    #[inline(always)]
    pub(crate) fn smooth(&self) -> u16 {
        mask_of(|i| self.p[0][i] + self.p[1][i] > 0.0)
    }

    /// max(0, cos θ) of `wi` against the shading normal, the cosine of the rendering equation.
    #[inline(always)]
    pub(crate) fn cos_theta(&self, wi: &V3) -> Lf {
        dot(wi, &self.n).map(max0)
    }

    /// The smooth part f(wo, wi) (the Dirac lobes are zero almost everywhere), in every lane.
    #[inline(always)]
    pub(crate) fn eval(&self, wi: &V3) -> V3 {
        let (cn, cg) = (dot(wi, &self.n), dot(wi, &self.ng));
        let mut f = V3::ZERO;
        for i in 0..LANES {
            let above = (cn[i] > 0.0) & (cg[i] > 0.0);
            f.x[i] = if above { self.k_d.x[i] * FRAC_1_PI } else { 0.0 };
            f.y[i] = if above { self.k_d.y[i] * FRAC_1_PI } else { 0.0 };
            f.z[i] = if above { self.k_d.z[i] * FRAC_1_PI } else { 0.0 };
        }
        if self.glossy != 0 {
            let c = dot(&self.r, wi);
            for i in lanes_of(self.glossy).filter(|&i| cn[i] > 0.0 && cg[i] > 0.0 && c[i] > 0.0) {
                let e = self.exponent[i];
                let g = (e + 2.0) / TAU * c[i].powf(e);
                f.set_color(i, f.color(i) + self.k_s.color(i) * g);
            }
        }
        f
    }

    /// Density of `wi` under [`Bsdfs::sample`]'s smooth lobes, per unit solid angle, in every
    /// lane.
    #[inline(always)]
    pub(crate) fn pdf(&self, wi: &V3) -> Lf {
        let (cn, cg) = (dot(wi, &self.n), dot(wi, &self.ng));
        let mut pdf = [0.0; LANES];
        for i in 0..LANES {
            let above = (cn[i] > 0.0) & (cg[i] > 0.0);
            // cn > 0 where it counts: max(cn, 0) is cn.
            pdf[i] = if above { self.p[0][i] * (cn[i] * FRAC_1_PI) } else { 0.0 };
        }
        if self.glossy != 0 {
            let c = dot(&self.r, wi);
            for i in lanes_of(self.glossy).filter(|&i| cn[i] > 0.0 && cg[i] > 0.0) {
                pdf[i] += self.p[1][i] * phong_lobe_pdf(c[i], self.exponent[i]);
            }
        }
        pdf
    }

    /// Draws an incident direction in each lane of `mask` from `u_lobe` (which lobe) and
    /// (`u1`, `u2`) (where in it). A lane is not valid when its surface scatters nothing or
    /// the drawn direction falls below it.
    #[inline(always)]
    pub(crate) fn sample(&self, mask: u16, u_lobe: &Lf, u1: &Lf, u2: &Lf) -> BsdfSamples {
        let mut s = BsdfSamples::default();
        let mask = mask & !self.black();
        let [pd, ps, pr, _] = &self.p;
        // Directions of the Lambertian lobe everywhere; the others replace them where chosen.
        for i in 0..LANES {
            s.wi.set(i, cosine_hemisphere(self.n.get(i), u1[i], u2[i]));
        }
        let smooth = mask_of(|i| u_lobe[i] < pd[i] + ps[i]) & mask;
        let glossy = mask_of(|i| u_lobe[i] >= pd[i]) & smooth;
        for i in lanes_of(glossy) {
            s.wi.set(i, phong_lobe(self.r.get(i), self.exponent[i], u1[i], u2[i]));
        }
        let mirror = mask_of(|i| u_lobe[i] < pd[i] + ps[i] + pr[i] || !on(self.has_transmitted, i)) & mask & !smooth;
        let transmitted = mask & !smooth & !mirror;
        let pdf = self.pdf(&s.wi);
        let f = self.eval(&s.wi);
        let cn = dot(&s.wi, &self.n);
        // In two plain loops (one loop with the three divisions and if/else-if chains stayed
        // scalar): the smooth weight f·cos θ/pdf and the Dirac weights k/p, then the choice by
        // bit selects.
        let mut k = [0.0f32; LANES];
        let (mut rm, mut rt) = ([0.0f32; LANES], [0.0f32; LANES]);
        for i in 0..LANES {
            k[i] = cn[i] / pdf[i];
            rm[i] = 1.0 / self.p[2][i];
            rt[i] = 1.0 / self.p[3][i];
        }
        for i in 0..LANES {
            let (is_m, is_t) = (on(mirror, i), on(transmitted, i));
            let pick = |m: f32, t: f32, w: f32| select(is_m, m, select(is_t, t, w));
            s.weight.x[i] = pick(self.reflect.x[i] * rm[i], self.transmit.x[i] * rt[i], f.x[i] * k[i]);
            s.weight.y[i] = pick(self.reflect.y[i] * rm[i], self.transmit.y[i] * rt[i], f.y[i] * k[i]);
            s.weight.z[i] = pick(self.reflect.z[i] * rm[i], self.transmit.z[i] * rt[i], f.z[i] * k[i]);
            s.wi.x[i] = pick(self.reflected.x[i], self.transmitted.x[i], s.wi.x[i]);
            s.wi.y[i] = pick(self.reflected.y[i], self.transmitted.y[i], s.wi.y[i]);
            s.wi.z[i] = pick(self.reflected.z[i], self.transmitted.z[i], s.wi.z[i]);
        }
        s.pdf = pdf;
        let smooth_ok = mask_of(|i| (pdf[i] > 0.0) & pdf[i].is_finite()) & smooth;
        let mirror_ok = mask_of(|i| self.p[2][i] > 0.0) & mirror;
        s.valid = smooth_ok | mirror_ok | transmitted;
        s.dirac = mirror_ok | transmitted;
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use illum_core::Vec3;
    use illum_raytrace::rng::SampleRng;

    /// The BSDF of one hit, in lane 0, and a scalar face for the tests.
    struct Bsdf(Bsdfs);

    /// A direction drawn from lane 0.
    #[derive(Debug, PartialEq)]
    struct BsdfSample {
        wi: Vec3,
        weight: Color,
        pdf: Option<f32>,
    }

    impl Bsdf {
        /// The BSDF of `material` hit on the front of the plane z = 0, seen from `wo`.
        fn new(material: Material, wo: Vec3, fresnel: bool) -> Bsdf {
            let mut hits = SurfaceLanes { hit: 1, front: 1, ..SurfaceLanes::default() };
            hits.geometric_normal[2][0] = 1.0;
            hits.shading_normal[2][0] = 1.0;
            for (c, (d, s)) in material.k_d.to_array().into_iter().zip(material.k_s.to_array()).enumerate() {
                hits.k_d[c][0] = d;
                hits.k_s[c][0] = s;
            }
            hits.shininess[0] = material.shininess;
            if material.mirror.max_component() > 0.0 || material.transmittance.max_component() > 0.0 {
                hits.specular = 1;
            }
            let mut w = V3::ZERO;
            w.set(0, wo);
            Bsdf(Bsdfs::new(&hits, |_| material, &w, 1, |_| fresnel))
        }

        fn is_black(&self) -> bool {
            self.0.black() & 1 != 0
        }

        fn has_smooth(&self) -> bool {
            self.0.smooth() & 1 != 0
        }

        fn splat(wi: Vec3) -> V3 {
            let mut w = V3::ZERO;
            w.set(0, wi);
            w
        }

        fn eval(&self, wi: Vec3) -> Color {
            self.0.eval(&Bsdf::splat(wi)).color(0)
        }

        fn pdf(&self, wi: Vec3) -> f32 {
            self.0.pdf(&Bsdf::splat(wi))[0]
        }

        fn sample(&self, u: f32, u1: f32, u2: f32) -> Option<BsdfSample> {
            let s = self.0.sample(1, &[u; LANES], &[u1; LANES], &[u2; LANES]);
            (s.valid & 1 != 0).then(|| BsdfSample {
                wi: s.wi.get(0),
                weight: s.weight.color(0),
                pdf: (s.dirac & 1 == 0).then_some(s.pdf[0]),
            })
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
        let b = Bsdf::new(m, Vec3::new(0.3, 0.0, 0.95).normalize(), false);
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
            let a = albedo(&Bsdf::new(m, Vec3::Z, false), 20_000);
            assert!((a.r - 0.8).abs() < 0.02, "α = {alpha}: {a:?}");
            let grazing = albedo(&Bsdf::new(m, Vec3::new(0.95, 0.0, 0.3).normalize(), false), 20_000);
            assert!(grazing.r < 0.8, "α = {alpha}: {grazing:?}");
        }
    }

    #[test]
    fn mirror_and_glass_lobes_carry_their_weights() {
        let chrome = Material { k_d: Color::BLACK, mirror: Color::splat(0.9), ..Material::default() };
        let wo = Vec3::new(0.6, 0.0, 0.8);
        let s = Bsdf::new(chrome, wo, false).sample(0.5, 0.1, 0.1).expect("the mirror");
        assert_eq!(s.pdf, None);
        assert!(s.wi.abs_diff_eq(Vec3::new(-0.6, 0.0, 0.8), 1e-6) && (s.weight.r - 0.9).abs() < 1e-6);
        let glass = Material {
            k_d: Color::BLACK,
            mirror: Color::splat(0.1),
            transmittance: Color::splat(0.9),
            ior: 1.5,
            ..Material::default()
        };
        let b = Bsdf::new(glass, wo, false);
        let a = albedo(&b, 4000);
        assert!((a.r - 1.0).abs() < 1e-3, "k_r + k_t in expectation: {a:?}");
        let t = b.sample(0.95, 0.0, 0.0).expect("transmitted");
        assert!(t.wi.z < 0.0 && (t.weight.r - 1.0).abs() < 1e-6, "{t:?}");
    }

    #[test]
    fn a_black_surface_scatters_nothing() {
        let m = Material { k_d: Color::BLACK, ..Material::default() };
        let b = Bsdf::new(m, Vec3::Z, true);
        assert!(b.is_black() && !b.has_smooth());
        assert_eq!(b.sample(0.5, 0.5, 0.5), None);
    }
}
