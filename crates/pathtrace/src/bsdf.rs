//! The path tracer's reading of illum's `Material`: a Lambertian lobe (k_d), an
//! energy-conserving Phong lobe (k_s, shininess), a mirror (k_r) and a dielectric's transmission
//! (k_t, ior), weighted as the Whitted tracer weights them. [`Bsdf`] is the scattering at one
//! hit, the reference that [`Bsdfs`] computes for sixteen hits at once, bit for bit.

#![allow(clippy::needless_range_loop, reason = "lane loops index several arrays by lane, the form that vectorises")]

use std::f32::consts::{FRAC_1_PI, TAU};

use illum_core::vectors::reflection;
use illum_core::{Color, Vec3};
use illum_lighting::Material;
use illum_trace::optics::{SpecularSplit, reflects_or_transmits, split};
use illum_trace::{LANES, SurfaceHit, SurfaceLanes};

use crate::lanes::{Lf, V3, lanes_of, mask_of, max0, on, select};
use crate::sampling::{cosine_hemisphere, phong_lobe, phong_lobe_pdf};

/// The scattering at one hit, seen from its outgoing direction `wo` (unit, away from the
/// surface).
///
/// f(wo, wi) = k_d/π + k_s (α + 2)/(2π) max(0, r·wi)^α for wi on the side of `wo` (both the
/// shading and the geometric normal must agree), with r the mirror direction of wo: the
/// Lambertian lobe and the normalised Phong lobe of Lafortune and Willems (1994), which
/// reflects at most k_s of the incident power (Lewis 1994, "Making Shaders More Physically
/// Plausible"). On top come two Dirac lobes, the mirror direction with weight k_r and the
/// refracted one with k_t, with the weights of [`illum_trace::optics::split`] (fixed, or
/// Schlick's Fresnel), so that the path tracer and the Whitted tracer agree on every material.
///
/// Sampling picks one of the four lobes with probability proportional to the mean of its
/// weight (k_d, k_s, k_r, k_t), then a direction in it: cosine-weighted for the Lambertian lobe,
/// cos^α about r for the Phong lobe. The two smooth lobes share directions, so the density of a
/// direction is the mixture p_d·pdf_d + p_s·pdf_s.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bsdf {
    /// The shading normal on the side of `wo` (the face's where the shading normal faces away).
    n: Vec3,
    /// The geometric normal on the side of `wo`.
    ng: Vec3,
    /// The mirror direction of `wo` about `n`, the axis of the Phong lobe.
    r: Vec3,
    k_d: Color,
    k_s: Color,
    /// The Phong exponent α (a negative or non-finite shininess reads as 0).
    exponent: f32,
    /// The Dirac lobes' weights and directions, for a material that reflects or transmits.
    specular: Option<SpecularSplit>,
    /// Lobe probabilities: diffuse, glossy, mirror, transmission (summing to 1, or all 0).
    p: [f32; 4],
}

/// A direction drawn from a [`Bsdf`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BsdfSample {
    /// The incident direction (unit, away from the surface).
    pub(crate) wi: Vec3,
    /// f · cos θ / pdf for a smooth lobe, k / p for a Dirac one: what the path throughput is
    /// multiplied by.
    pub(crate) weight: Color,
    /// The density of `wi` per unit solid angle, for multiple importance sampling; `None` for
    /// a Dirac lobe, which light sampling cannot produce.
    pub(crate) pdf: Option<f32>,
}

/// A lobe's weight as a probability weight: its mean, or 0 when that is negative or not finite.
#[inline(always)]
fn lobe_weight(k: Color) -> f32 {
    let w = k.mean();
    if w.is_finite() { max0(w) } else { 0.0 }
}

impl Bsdf {
    /// The scattering at `hit` towards `wo` (= −ray direction); `fresnel` chooses Schlick's
    /// weights for the Dirac lobes.
    pub(crate) fn at(hit: &SurfaceHit, wo: Vec3, fresnel: bool) -> Bsdf {
        let m = &hit.material;
        // A shading normal facing away from wo would flip the lobes: use the face instead.
        let n = if hit.shading_normal.dot(wo) > 0.0 { hit.shading_normal } else { hit.geometric_normal };
        let ng = hit.geometric_normal;
        let specular = reflects_or_transmits(m).then(|| split(m, wo, n, ng, hit.front, fresnel));
        let weights = [
            lobe_weight(m.k_d),
            lobe_weight(m.k_s),
            specular.map_or(0.0, |s| lobe_weight(s.reflect)),
            specular.map_or(0.0, |s| lobe_weight(s.transmit)),
        ];
        let total = weights[0] + weights[1] + weights[2] + weights[3];
        Bsdf {
            n,
            ng,
            r: reflection(wo, n),
            k_d: m.k_d,
            k_s: m.k_s,
            exponent: if m.shininess.is_finite() { max0(m.shininess) } else { 0.0 },
            specular,
            p: weights.map(|w| if total > 0.0 { w / total } else { 0.0 }),
        }
    }

    /// The surface scatters nothing (black, or purely emissive): a path ends here.
    pub(crate) fn is_black(&self) -> bool {
        self.p == [0.0; 4]
    }

    /// The smooth lobes scatter some light, so that light sampling can help.
    pub(crate) fn has_smooth(&self) -> bool {
        self.p[0] + self.p[1] > 0.0
    }

    /// max(0, cos θ) of `wi` against the shading normal, the cosine of the rendering equation.
    pub(crate) fn cos_theta(&self, wi: Vec3) -> f32 {
        max0(wi.dot(self.n))
    }

    /// `wi` lies above the surface for both normals, where the smooth lobes live.
    fn above(&self, wi: Vec3) -> bool {
        wi.dot(self.n) > 0.0 && wi.dot(self.ng) > 0.0
    }

    /// The smooth part f(wo, wi) (the Dirac lobes are zero almost everywhere).
    pub(crate) fn eval(&self, wi: Vec3) -> Color {
        if !self.above(wi) {
            return Color::BLACK;
        }
        let diffuse = self.k_d * FRAC_1_PI;
        let cos_r = self.r.dot(wi);
        if self.p[1] > 0.0 && cos_r > 0.0 {
            let e = self.exponent;
            diffuse + self.k_s * ((e + 2.0) / TAU * cos_r.powf(e))
        } else {
            diffuse
        }
    }

    /// Density of `wi` under [`Bsdf::sample`]'s smooth lobes, per unit solid angle.
    pub(crate) fn pdf(&self, wi: Vec3) -> f32 {
        if !self.above(wi) {
            return 0.0;
        }
        let diffuse = self.p[0] * (wi.dot(self.n) * FRAC_1_PI);
        if self.p[1] > 0.0 { diffuse + self.p[1] * phong_lobe_pdf(self.r.dot(wi), self.exponent) } else { diffuse }
    }

    /// Draws an incident direction from `u_lobe` (which lobe) and (`u1`, `u2`) (where in it);
    /// `None` when the surface scatters nothing or the drawn direction falls below it.
    pub(crate) fn sample(&self, u_lobe: f32, (u1, u2): (f32, f32)) -> Option<BsdfSample> {
        if self.is_black() {
            return None;
        }
        let [p_d, p_s, p_r, p_t] = self.p;
        if u_lobe < p_d + p_s {
            let wi = if u_lobe < p_d {
                cosine_hemisphere(self.n, u1, u2)
            } else {
                phong_lobe(self.r, self.exponent, u1, u2)
            };
            let pdf = self.pdf(wi);
            let weight = self.eval(wi) * (wi.dot(self.n) / pdf);
            return (pdf > 0.0 && pdf.is_finite()).then_some(BsdfSample { wi, weight, pdf: Some(pdf) });
        }
        let s = self.specular?;
        match s.transmitted {
            Some(wi) if u_lobe >= p_d + p_s + p_r => {
                Some(BsdfSample { wi, weight: s.transmit * (1.0 / p_t), pdf: None })
            }
            _ => (p_r > 0.0).then_some(BsdfSample { wi: s.reflected, weight: s.reflect * (1.0 / p_r), pdf: None }),
        }
    }
}

/// [`Bsdf`] at the hits of up to [`LANES`] paths, one per lane, each seen from its outgoing
/// direction `wo`: the same operations in the same order, lane by lane, so that each lane holds
/// the bits of the [`Bsdf`] of its hit, in structure-of-arrays form for SIMD.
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
    /// transmit, which `material(index)` finds ([`illum_trace::Geometry::lane_material`]).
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
        let facing = ns.dot(wo);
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
            weights[0][i] = lobe_weight(k_d);
            weights[1][i] = lobe_weight(k_s);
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
            weights[2][i] = lobe_weight(s.reflect);
            weights[3][i] = lobe_weight(s.transmit);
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
        wi.dot(&self.n).map(max0)
    }

    /// The smooth part f(wo, wi) (the Dirac lobes are zero almost everywhere), in every lane.
    #[inline(always)]
    pub(crate) fn eval(&self, wi: &V3) -> V3 {
        let (cn, cg) = (wi.dot(&self.n), wi.dot(&self.ng));
        let mut f = V3::ZERO;
        for i in 0..LANES {
            let above = (cn[i] > 0.0) & (cg[i] > 0.0);
            f.x[i] = if above { self.k_d.x[i] * FRAC_1_PI } else { 0.0 };
            f.y[i] = if above { self.k_d.y[i] * FRAC_1_PI } else { 0.0 };
            f.z[i] = if above { self.k_d.z[i] * FRAC_1_PI } else { 0.0 };
        }
        if self.glossy != 0 {
            let c = self.r.dot(wi);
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
        let (cn, cg) = (wi.dot(&self.n), wi.dot(&self.ng));
        let mut pdf = [0.0; LANES];
        for i in 0..LANES {
            let above = (cn[i] > 0.0) & (cg[i] > 0.0);
            // cn > 0 where it counts: max(cn, 0) is cn.
            pdf[i] = if above { self.p[0][i] * (cn[i] * FRAC_1_PI) } else { 0.0 };
        }
        if self.glossy != 0 {
            let c = self.r.dot(wi);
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
        let cn = s.wi.dot(&self.n);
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
    use illum_trace::rng::SampleRng;

    /// The BSDF of `material` hit on the front of the plane z = 0, seen from `wo`.
    fn plane(material: Material, wo: Vec3, fresnel: bool) -> Bsdf {
        let hit = SurfaceHit {
            t: 1.0,
            point: Vec3::ZERO,
            error: 0.0,
            geometric_normal: Vec3::Z,
            shading_normal: Vec3::Z,
            lit_normal: Vec3::Z,
            lit_point: Vec3::ZERO,
            front: true,
            material,
            emission: Color::BLACK,
            object: 0,
            triangle: 0,
        };
        Bsdf::at(&hit, wo, fresnel)
    }

    /// ∫ f cos θ dω by importance sampling: the directional albedo seen from `wo`.
    fn albedo(bsdf: &Bsdf, n: u64) -> Color {
        let mut sum = Color::BLACK;
        for i in 0..n {
            let mut rng = SampleRng::new(11, i, 0);
            let u = rng.next_f32();
            if let Some(s) = bsdf.sample(u, rng.next_2d()) {
                sum += s.weight;
            }
        }
        sum * (1.0 / n as f32)
    }

    #[test]
    fn a_lambertian_surface_reflects_k_d() {
        let m = Material { k_d: Color::new(0.5, 0.25, 0.75), ..Material::default() };
        let b = plane(m, Vec3::new(0.3, 0.0, 0.95).normalize(), false);
        // Every cosine-sampled direction carries exactly k_d.
        let s = b.sample(0.3, (0.2, 0.9)).expect("a direction");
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
            let a = albedo(&plane(m, Vec3::Z, false), 20_000);
            assert!((a.r - 0.8).abs() < 0.02, "α = {alpha}: {a:?}");
            let grazing = albedo(&plane(m, Vec3::new(0.95, 0.0, 0.3).normalize(), false), 20_000);
            assert!(grazing.r < 0.8, "α = {alpha}: {grazing:?}");
        }
    }

    #[test]
    fn mirror_and_glass_lobes_carry_their_weights() {
        let chrome = Material { k_d: Color::BLACK, mirror: Color::splat(0.9), ..Material::default() };
        let wo = Vec3::new(0.6, 0.0, 0.8);
        let s = plane(chrome, wo, false).sample(0.5, (0.1, 0.1)).expect("the mirror");
        assert_eq!(s.pdf, None);
        assert!(s.wi.abs_diff_eq(Vec3::new(-0.6, 0.0, 0.8), 1e-6) && (s.weight.r - 0.9).abs() < 1e-6);
        let glass = Material {
            k_d: Color::BLACK,
            mirror: Color::splat(0.1),
            transmittance: Color::splat(0.9),
            ior: 1.5,
            ..Material::default()
        };
        let b = plane(glass, wo, false);
        let a = albedo(&b, 4000);
        assert!((a.r - 1.0).abs() < 1e-3, "k_r + k_t in expectation: {a:?}");
        let t = b.sample(0.95, (0.0, 0.0)).expect("transmitted");
        assert!(t.wi.z < 0.0 && (t.weight.r - 1.0).abs() < 1e-6, "{t:?}");
    }

    #[test]
    fn a_black_surface_scatters_nothing() {
        let m = Material { k_d: Color::BLACK, ..Material::default() };
        let b = plane(m, Vec3::Z, true);
        assert!(b.is_black() && !b.has_smooth());
        assert_eq!(b.sample(0.5, (0.5, 0.5)), None);
    }

    /// [`Bsdfs`] holds in each lane the [`Bsdf`] of that lane's hit: the same values, samples,
    /// densities and weights, bit for bit, for materials of every lobe and tilted normals.
    #[test]
    fn the_lanes_hold_the_bsdf_of_each_hit_bit_for_bit() {
        let materials = [
            Material { k_d: Color::new(0.5, 0.25, 0.75), ..Material::default() },
            Material { k_d: Color::splat(0.2), k_s: Color::splat(0.6), shininess: 17.0, ..Material::default() },
            Material { k_d: Color::BLACK, mirror: Color::new(0.9, 0.6, 0.3), fresnel: true, ..Material::default() },
            Material {
                k_d: Color::splat(0.1),
                mirror: Color::splat(0.1),
                transmittance: Color::splat(0.8),
                ior: 1.5,
                ..Material::default()
            },
        ];
        let mut rng = SampleRng::new(7, 0, 0);
        let unit = |rng: &mut SampleRng| {
            let (a, b) = rng.next_2d();
            crate::sampling::cosine_hemisphere(Vec3::new(a - 0.5, b - 0.5, 1.0).normalize(), a, b)
        };
        for round in 0..32 {
            let mut hits = SurfaceLanes { hit: u16::MAX, ..SurfaceLanes::default() };
            let mut wo = V3::ZERO;
            let mut scalar = Vec::new();
            for i in 0..LANES {
                let material = materials[(round + i) % materials.len()];
                let ng = unit(&mut rng);
                let ns = (ng + 0.3 * unit(&mut rng)).normalize();
                let w = unit(&mut rng);
                let front = i % 3 != 0;
                let hit = SurfaceHit {
                    t: 1.0,
                    point: Vec3::ZERO,
                    error: 0.0,
                    geometric_normal: ng,
                    shading_normal: ns,
                    lit_normal: ns,
                    lit_point: Vec3::ZERO,
                    front,
                    material,
                    emission: Color::BLACK,
                    object: 0,
                    triangle: 0,
                };
                for axis in 0..3 {
                    hits.geometric_normal[axis][i] = ng[axis];
                    hits.shading_normal[axis][i] = ns[axis];
                }
                for (c, (d, s)) in material.k_d.to_array().into_iter().zip(material.k_s.to_array()).enumerate() {
                    hits.k_d[c][i] = d;
                    hits.k_s[c][i] = s;
                }
                hits.shininess[i] = material.shininess;
                hits.material[i] = ((round + i) % materials.len()) as u32;
                hits.front |= u16::from(front) << i;
                hits.specular |=
                    u16::from(material.mirror != Color::BLACK || material.transmittance != Color::BLACK) << i;
                wo.set(i, w);
                scalar.push(Bsdf::at(&hit, w, material.fresnel));
            }
            let lanes = Bsdfs::new(&hits, |k| materials[k as usize], &wo, u16::MAX, |m| m.fresnel);
            let mut wi = V3::ZERO;
            let (mut u, mut u1, mut u2) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
            for i in 0..LANES {
                wi.set(i, unit(&mut rng));
                u[i] = rng.next_f32();
                (u1[i], u2[i]) = rng.next_2d();
            }
            let (f, pdf, cos) = (lanes.eval(&wi), lanes.pdf(&wi), lanes.cos_theta(&wi));
            let s = lanes.sample(u16::MAX, &u, &u1, &u2);
            for (i, b) in scalar.iter().enumerate() {
                let w = wi.get(i);
                assert_eq!(f.color(i), b.eval(w), "round {round}, lane {i}: f");
                assert_eq!(pdf[i].to_bits(), b.pdf(w).to_bits(), "round {round}, lane {i}: pdf");
                assert_eq!(cos[i].to_bits(), b.cos_theta(w).to_bits(), "round {round}, lane {i}: cos θ");
                assert_eq!(on(lanes.black(), i), b.is_black());
                assert_eq!(on(lanes.smooth(), i), b.has_smooth());
                let lane = on(s.valid, i).then(|| BsdfSample {
                    wi: s.wi.get(i),
                    weight: s.weight.color(i),
                    pdf: (!on(s.dirac, i)).then_some(s.pdf[i]),
                });
                assert_eq!(lane, b.sample(u[i], (u1[i], u2[i])), "round {round}, lane {i}: sample");
            }
        }
    }
}
