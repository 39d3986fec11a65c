//! The illumination equation at [`LANES`] points at once, for the case per-vertex GL lighting
//! meets most: every light distant and an infinite viewer with Blinn's halfway vector. Then
//! nothing but the normal varies from point to point, and everything that depends on the
//! material and the lights alone (k_a·L_a, k_d·L_d, k_s·L_s, the spot factor of each light's
//! fixed direction, the emission plus global ambient) is worked out once per material.
//!
//! Each lane performs the IEEE operations of [`crate::illuminate_parts_prepared`] in the same
//! order (the products above are the first operations of its expressions), so the results are
//! the same bit for bit; the lanes are arrays that the compiler turns into SIMD instructions.

use illum_core::{Color, Vec3};

use crate::model::{PreparedLight, Specular, power, whole_exponent};
use crate::{Incidence, LightingModel, Material};

/// Points lit per call of [`DistantLighting::parts`].
pub const LANES: usize = 8;

type Lanes = [f32; LANES];

/// One light's share with everything but the normal worked out.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Term {
    /// The unit direction towards the light.
    l: Vec3,
    /// The halfway vector (unused without specular).
    h: Vec3,
    /// k_a·L_a, times the spot factor if the model attenuates ambient.
    ambient: Color,
    /// k_d·L_d.
    kd_ld: Color,
    /// k_s·L_s; `specular` is false where it is black.
    ks_ls: Color,
    specular: bool,
    /// Attenuation (1) times spot factor.
    scale: f32,
}

/// A material under a set of distant lights with an infinite viewer, ready to light many
/// normals; see the module documentation.
#[derive(Clone, Debug, PartialEq)]
pub struct DistantLighting {
    /// Emission plus k_a times the global ambient.
    base: Color,
    shininess: f32,
    /// The shininess as a whole number, where it is one that [`power`] raises to by multiplying.
    whole: Option<u32>,
    needs_lit: bool,
    terms: Vec<Term>,
}

impl DistantLighting {
    /// Prepares `material` under `lights` (from [`crate::prepare_lights`] with the same model),
    /// or `None` where a light is not distant, the viewer is local, the specular term is
    /// Phong's, or a halfway vector was not precomputed.
    #[must_use]
    pub fn new(material: &Material, lights: &[PreparedLight], model: &LightingModel) -> Option<DistantLighting> {
        if model.local_viewer || model.specular != Specular::BlinnPhong {
            return None;
        }
        let m = material;
        let mut terms = Vec::with_capacity(lights.len());
        for prepared in lights {
            let light = &prepared.light;
            let l = prepared.distant_l?;
            let ks_ls = m.k_s * light.specular;
            let specular = ks_ls != Color::BLACK;
            let h = match prepared.halfway {
                Some(h) => h,
                None if !specular => Vec3::ZERO,
                None => return None,
            };
            let scale = Incidence::new(light, l, None).falloff();
            let ambient = m.k_a * light.ambient * if model.attenuate_ambient { scale } else { 1.0 };
            terms.push(Term { l, h, ambient, kd_ld: m.k_d * light.diffuse, ks_ls, specular, scale });
        }
        let e = m.shininess;
        let whole = whole_exponent(e);
        Some(DistantLighting {
            base: m.emission + m.k_a * model.ambient,
            shininess: e,
            whole,
            needs_lit: model.specular_needs_lit,
            terms,
        })
    }

    /// The primary and specular sums of [`crate::illuminate_parts_prepared`] at `LANES` points
    /// with unit normals `n`, bit for bit.
    #[must_use]
    pub fn parts(&self, n: &[Vec3; LANES]) -> ([Color; LANES], [Color; LANES]) {
        let nx: Lanes = std::array::from_fn(|j| n[j].x);
        let ny: Lanes = std::array::from_fn(|j| n[j].y);
        let nz: Lanes = std::array::from_fn(|j| n[j].z);
        let mut br = [self.base.r; LANES];
        let mut bg = [self.base.g; LANES];
        let mut bb = [self.base.b; LANES];
        let mut sr = [0.0f32; LANES];
        let mut sg = [0.0f32; LANES];
        let mut sb = [0.0f32; LANES];
        for t in &self.terms {
            // l·n, as Vec3::dot forms it.
            let ldn: Lanes = std::array::from_fn(|j| (t.l.x * nx[j] + t.l.y * ny[j]) + t.l.z * nz[j]);
            // All ones where the light reaches lane j, zero where its diffuse and specular
            // terms are exactly zero: `keep` then selects the term or +0 bit for bit.
            let lit: [u32; LANES] =
                std::array::from_fn(|j| if t.scale == 0.0 || ldn[j] <= 0.0 && self.needs_lit { 0 } else { u32::MAX });
            let keep = |x: f32, m: u32| f32::from_bits(x.to_bits() & m);
            let d: Lanes = std::array::from_fn(|j| ldn[j].max(0.0) * t.scale);
            for j in 0..LANES {
                br[j] += t.ambient.r + keep(t.kd_ld.r * d[j], lit[j]);
                bg[j] += t.ambient.g + keep(t.kd_ld.g * d[j], lit[j]);
                bb[j] += t.ambient.b + keep(t.kd_ld.b * d[j], lit[j]);
            }
            if !t.specular || lit.iter().all(|&m| m == 0) {
                // The lanes' specular terms are all exactly zero: adding them changes nothing.
                continue;
            }
            let c: Lanes = std::array::from_fn(|j| ((nx[j] * t.h.x + ny[j] * t.h.y) + nz[j] * t.h.z).max(0.0));
            let p = power_lanes(c, self.whole, self.shininess);
            for j in 0..LANES {
                let s = p[j] * t.scale;
                sr[j] += keep(t.ks_ls.r * s, lit[j]);
                sg[j] += keep(t.ks_ls.g * s, lit[j]);
                sb[j] += keep(t.ks_ls.b * s, lit[j]);
            }
        }
        (
            std::array::from_fn(|j| Color::new(br[j], bg[j], bb[j])),
            std::array::from_fn(|j| Color::new(sr[j], sg[j], sb[j])),
        )
    }
}

/// [`power`] in every lane, bit for bit: x^e by [`powi_lanes`] where `whole` is the exponent
/// as a whole number ([`crate::model::whole_exponent`] of `e`), by `powf` otherwise.
#[inline(always)]
pub(crate) fn power_lanes(x: Lanes, whole: Option<u32>, e: f32) -> Lanes {
    match whole {
        Some(n) => powi_lanes(x, n),
        None => x.map(|x| power(x, e)),
    }
}

/// `powi` (the whole-number case of [`power`]) in every lane: the same multiplications in the same order.
#[inline(always)]
fn powi_lanes(mut x: Lanes, mut n: u32) -> Lanes {
    let mut r = [1.0f32; LANES];
    loop {
        if n & 1 != 0 {
            for (r, x) in r.iter_mut().zip(&x) {
                *r *= x;
            }
        }
        n /= 2;
        if n == 0 {
            return r;
        }
        for x in &mut x {
            *x *= *x;
        }
    }
}

#[cfg(test)]
mod tests {
    use illum_core::Vec4;

    use super::*;
    use crate::{Light, Spot, Viewer, illuminate_parts_prepared, prepare_lights};

    fn lights() -> Vec<Light> {
        vec![
            Light::distant(Vec3::new(0.3, 0.9, 0.4), Color::new(0.9, 0.8, 0.7)),
            Light {
                ambient: Color::new(0.1, 0.2, 0.3),
                ..Light::distant(Vec3::new(-1.0, 0.2, 0.5), Color::splat(0.3))
            },
            Light { spot: Some(Spot::new(-Vec3::Y, 0.8, 2.0)), ..Light::distant(Vec3::Y, Color::WHITE) },
            Light { spot: Some(Spot::new(Vec3::Y, 0.3, 2.0)), ..Light::distant(Vec3::Y, Color::WHITE) },
            Light { position: Vec4::new(0.0, 0.0, 1.0, 0.0), ..Light::distant(Vec3::Y, Color::splat(0.6)) },
        ]
    }

    #[test]
    fn lanes_give_the_scalar_sums_bit_for_bit() {
        let viewer = Viewer { position: Vec3::ZERO, direction: Vec3::Z };
        for shininess in [0.0, 1.0, 7.0, 40.0, 128.0, 12.5] {
            for k_s in [Color::splat(0.4), Color::BLACK] {
                let m = Material {
                    k_a: Color::new(0.1, 0.2, 0.3),
                    k_d: Color::new(0.5, 0.6, 0.7),
                    k_s,
                    emission: Color::new(0.01, 0.0, 0.02),
                    shininess,
                    ..Material::default()
                };
                for model in [LightingModel::opengl(), LightingModel::lecture_blinn()] {
                    let prepared = prepare_lights(&lights(), &model, &viewer);
                    let fast = DistantLighting::new(&m, &prepared, &model).expect("distant lights");
                    for k in 0..40 {
                        let n: [Vec3; LANES] = std::array::from_fn(|j| {
                            let a = (k * LANES + j) as f32 * 0.37;
                            Vec3::new(a.cos(), (1.3 * a).sin(), a.sin()).normalize_or_zero()
                        });
                        let (base, spec) = fast.parts(&n);
                        for j in 0..LANES {
                            let (b, s) = illuminate_parts_prepared(Vec3::ONE, n[j], &m, &prepared, &model, &viewer);
                            let bits = |c: Color| c.to_array().map(f32::to_bits);
                            assert_eq!(bits(base[j]), bits(b), "base, shininess {shininess}, lane {j}");
                            assert_eq!(bits(spec[j]), bits(s), "specular, shininess {shininess}, lane {j}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn only_distant_lights_and_an_infinite_viewer_with_blinn() {
        let viewer = Viewer { position: Vec3::ZERO, direction: Vec3::Z };
        let m = Material::default();
        let model = LightingModel::opengl();
        let point = [Light::point(Vec3::ONE, Color::WHITE)];
        assert!(DistantLighting::new(&m, &prepare_lights(&point, &model, &viewer), &model).is_none());
        let local = LightingModel { local_viewer: true, ..model };
        assert!(DistantLighting::new(&m, &prepare_lights(&lights(), &local, &viewer), &local).is_none());
        let phong = LightingModel::lecture_phong();
        assert!(DistantLighting::new(&m, &prepare_lights(&lights(), &phong, &viewer), &phong).is_none());
    }
}
