//! The illumination equation at [`LANES`] points at once under any lights (point, spot,
//! distant), any viewer and either specular term: what per-pixel (Phong) shading evaluates at
//! every pixel. Everything that depends on the material and the lights alone is worked out once
//! per material: the products k_a·L_a, k_d·L_d and k_s·L_s, emission plus global ambient, a
//! distant light's direction, spot factor and (infinite viewer, Blinn) halfway vector, a point
//! light's position, and the shininess as a whole number where it is one.
//!
//! Each lane performs the IEEE operations of [`crate::illuminate_parts_prepared`] in the same
//! order, so the results are the same bit for bit (the tests check this over random lights,
//! materials, points and normals); the lanes are arrays that the compiler turns into SIMD
//! instructions. Only a spot light at a point evaluates its cone lane by lane with the scalar
//! code, `powf` having no vector form.

use illum_core::{Color, Vec3};

use crate::batch::{LANES, power_lanes};
use crate::model::{PreparedLight, Specular, finish, whole_exponent};
use crate::{Incidence, Light, LightingModel, Material, Viewer};

type Lanes = [f32; LANES];

/// [`LANES`] vectors, one lane per component: positions or normals of the points lit together
/// (the one lane vector type, `illum_core::lanes`).
pub type Vec3Lanes = illum_core::lanes::Vec3Lanes<LANES>;

/// Where a light is, with what of it is the same at every point.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Source {
    /// At infinity: the unit direction towards it, attenuation (1) times its spot factor, and
    /// the halfway vector where [`crate::prepare_lights`] made one.
    Distant { l: Vec3, scale: f32, halfway: Option<Vec3> },
    /// At a point (xyz / w).
    Local { position: Vec3 },
}

/// One light's constants.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Term {
    light: Light,
    source: Source,
    /// k_a·L_a.
    ka_la: Color,
    /// k_d·L_d.
    kd_ld: Color,
    /// k_s·L_s; `specular` is false where it is black (then the term adds exactly zero).
    ks_ls: Color,
    specular: bool,
}

/// A material under a set of lights, ready to light many points [`LANES`] at a time; see the
/// module documentation.
#[derive(Clone, Debug, PartialEq)]
pub struct LaneLighting {
    /// Emission plus k_a times the global ambient.
    base: Color,
    shininess: f32,
    /// The shininess as a whole number, where it is one that [`power`] raises to by multiplying.
    whole: Option<u32>,
    model: LightingModel,
    viewer: Viewer,
    terms: Vec<Term>,
}

impl LaneLighting {
    /// Prepares `material` under `lights` (from [`crate::prepare_lights`] with the same `model`
    /// and `viewer`).
    #[must_use]
    pub fn new(material: &Material, lights: &[PreparedLight], model: &LightingModel, viewer: &Viewer) -> LaneLighting {
        let m = material;
        let terms = lights
            .iter()
            .map(|prepared| {
                let light = prepared.light;
                let source = match light.point_position() {
                    Some(position) => Source::Local { position },
                    None => {
                        let l = prepared.distant_l.unwrap_or_else(|| light.direction_from(Vec3::ZERO).0);
                        let scale = Incidence::new(&light, l, None).falloff();
                        Source::Distant { l, scale, halfway: prepared.halfway }
                    }
                };
                let ks_ls = m.k_s * light.specular;
                Term {
                    light,
                    source,
                    ka_la: m.k_a * light.ambient,
                    kd_ld: m.k_d * light.diffuse,
                    ks_ls,
                    specular: ks_ls != Color::BLACK,
                }
            })
            .collect();
        let e = m.shininess;
        let whole = whole_exponent(e);
        LaneLighting {
            base: m.emission + m.k_a * model.ambient,
            shininess: e,
            whole,
            model: *model,
            viewer: *viewer,
            terms,
        }
    }

    /// [`crate::illuminate_prepared`] at `LANES` points `p` with unit normals `n`, bit for bit.
    #[must_use]
    pub fn illuminate(&self, p: &Vec3Lanes, n: &Vec3Lanes) -> [Color; LANES] {
        let (base, specular) = self.parts(p, n);
        std::array::from_fn(|j| finish(base[j], specular[j], &self.model))
    }

    /// The primary and specular sums of [`crate::illuminate_parts_prepared`] at `LANES` points
    /// `p` with unit normals `n`, bit for bit.
    #[must_use]
    pub fn parts(&self, p: &Vec3Lanes, n: &Vec3Lanes) -> ([Color; LANES], [Color; LANES]) {
        let model = &self.model;
        let v = if model.local_viewer {
            let to_eye = Vec3Lanes {
                x: std::array::from_fn(|j| self.viewer.position.x - p.x[j]),
                y: std::array::from_fn(|j| self.viewer.position.y - p.y[j]),
                z: std::array::from_fn(|j| self.viewer.position.z - p.z[j]),
            };
            to_eye.normalize_or(&Vec3Lanes::splat(self.viewer.direction))
        } else {
            Vec3Lanes::splat(self.viewer.direction)
        };
        let mut br = [self.base.r; LANES];
        let mut bg = [self.base.g; LANES];
        let mut bb = [self.base.b; LANES];
        let mut sr = [0.0f32; LANES];
        let mut sg = [0.0f32; LANES];
        let mut sb = [0.0f32; LANES];
        for t in &self.terms {
            let (l, scale, pre_h) = match t.source {
                Source::Distant { l, scale, halfway } => (Vec3Lanes::splat(l), [scale; LANES], halfway),
                Source::Local { position } => {
                    let to_light = Vec3Lanes {
                        x: std::array::from_fn(|j| position.x - p.x[j]),
                        y: std::array::from_fn(|j| position.y - p.y[j]),
                        z: std::array::from_fn(|j| position.z - p.z[j]),
                    };
                    let d: Lanes = to_light.dot(&to_light).map(f32::sqrt);
                    let dm: Lanes = d.map(|d| d.max(f32::MIN_POSITIVE));
                    let l = Vec3Lanes {
                        x: std::array::from_fn(|j| to_light.x[j] / dm[j]),
                        y: std::array::from_fn(|j| to_light.y[j] / dm[j]),
                        z: std::array::from_fn(|j| to_light.z[j] / dm[j]),
                    };
                    let attenuation: Lanes = d.map(|d| t.light.attenuation.factor(d));
                    let scale: Lanes = match t.light.spot {
                        None => std::array::from_fn(|j| attenuation[j] * 1.0),
                        Some(s) => std::array::from_fn(|j| attenuation[j] * s.factor(-l.get(j))),
                    };
                    (l, scale, None)
                }
            };
            let ambient_scale: Lanes = if model.attenuate_ambient { scale } else { [1.0; LANES] };
            let ldn = l.dot(n);
            // All ones where the light reaches lane j, zero where its diffuse and specular
            // terms are exactly zero: `keep` then selects the term or +0 bit for bit.
            let lit: [u32; LANES] = std::array::from_fn(|j| {
                if scale[j] == 0.0 || ldn[j] <= 0.0 && model.specular_needs_lit { 0 } else { u32::MAX }
            });
            let keep = |x: f32, m: u32| f32::from_bits(x.to_bits() & m);
            let d: Lanes = std::array::from_fn(|j| ldn[j].max(0.0) * scale[j]);
            for j in 0..LANES {
                br[j] += t.ka_la.r * ambient_scale[j] + keep(t.kd_ld.r * d[j], lit[j]);
                bg[j] += t.ka_la.g * ambient_scale[j] + keep(t.kd_ld.g * d[j], lit[j]);
                bb[j] += t.ka_la.b * ambient_scale[j] + keep(t.kd_ld.b * d[j], lit[j]);
            }
            if !t.specular || lit.iter().all(|&m| m == 0) {
                // The lanes' specular terms are all exactly zero: adding them changes nothing.
                continue;
            }
            let c: Lanes = match (model.specular, pre_h) {
                (Specular::Phong, _) => {
                    // r = 2(l·n)n − l, then r·v.
                    let twice: Lanes = ldn.map(|x| 2.0 * x);
                    let r = Vec3Lanes {
                        x: std::array::from_fn(|j| twice[j] * n.x[j] - l.x[j]),
                        y: std::array::from_fn(|j| twice[j] * n.y[j] - l.y[j]),
                        z: std::array::from_fn(|j| twice[j] * n.z[j] - l.z[j]),
                    };
                    r.dot(&v)
                }
                (Specular::BlinnPhong, Some(h)) => n.dot(&Vec3Lanes::splat(h)),
                (Specular::BlinnPhong, None) => {
                    // h = (l + v) / |l + v|, or n where that fails (halfway()).
                    let sum = Vec3Lanes {
                        x: std::array::from_fn(|j| l.x[j] + v.x[j]),
                        y: std::array::from_fn(|j| l.y[j] + v.y[j]),
                        z: std::array::from_fn(|j| l.z[j] + v.z[j]),
                    };
                    n.dot(&sum.normalize_or(n))
                }
            };
            let c = c.map(|x| x.max(0.0));
            let pw = power_lanes(c, self.whole, self.shininess);
            for j in 0..LANES {
                let s = pw[j] * scale[j];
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

#[cfg(test)]
mod tests {
    use illum_core::Vec4;

    use super::*;
    use crate::{Attenuation, Spot, illuminate, illuminate_parts_prepared, illuminate_prepared, prepare_lights};

    /// SplitMix64 (Steele, Lea and Flood 2014) as a uniform float in [0, 1).
    struct Rng(u64);

    impl Rng {
        fn unit(&mut self) -> f32 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            ((z ^ (z >> 31)) >> 40) as f32 / (1u32 << 24) as f32
        }
        fn range(&mut self, lo: f32, hi: f32) -> f32 {
            lo + (hi - lo) * self.unit()
        }
        fn vec(&mut self, r: f32) -> Vec3 {
            Vec3::new(self.range(-r, r), self.range(-r, r), self.range(-r, r))
        }
        fn color(&mut self) -> Color {
            // One channel in four exactly zero, to reach the black-product shortcuts.
            let mut c = || if self.unit() < 0.25 { 0.0 } else { self.unit() };
            Color::new(c(), c(), c())
        }
        fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
            xs[(self.unit() * xs.len() as f32) as usize % xs.len()]
        }
    }

    fn random_light(rng: &mut Rng) -> Light {
        let spot = |rng: &mut Rng| {
            Spot::new(rng.vec(1.0), rng.range(0.0, 90.0).to_radians(), rng.pick(&[0.0, 1.0, 2.5, 10.0, 128.0]))
        };
        let mut light = match rng.pick(&[0, 1, 2, 3]) {
            0 => Light::point(rng.vec(4.0), rng.color()),
            1 => Light { spot: Some(spot(rng)), ..Light::point(rng.vec(4.0), rng.color()) },
            2 => Light::distant(rng.vec(1.0), rng.color()),
            // A distant light with a cone, and one whose position is not of unit length.
            _ => Light {
                position: rng.vec(3.0).extend(0.0),
                spot: Some(spot(rng)),
                ..Light::distant(Vec3::Y, rng.color())
            },
        };
        light.ambient = rng.color();
        light.specular = rng.color();
        if rng.unit() < 0.5 {
            light.attenuation = Attenuation {
                constant: rng.range(0.0, 2.0),
                linear: rng.range(0.0, 1.0),
                quadratic: rng.range(0.0, 1.0),
            };
        }
        light
    }

    fn random_material(rng: &mut Rng) -> Material {
        Material {
            k_a: rng.color(),
            k_d: rng.color(),
            k_s: if rng.unit() < 0.2 { Color::BLACK } else { rng.color() },
            emission: if rng.unit() < 0.5 { Color::BLACK } else { rng.color() },
            shininess: rng.pick(&[0.0, 1.0, 7.0, 40.0, 128.0, 12.5, 0.3]),
            ..Material::default()
        }
    }

    fn bits(c: Color) -> [u32; 3] {
        c.to_array().map(f32::to_bits)
    }

    #[test]
    fn lanes_give_the_scalar_colours_bit_for_bit_for_every_light_kind() {
        let mut rng = Rng(2026);
        let models = [LightingModel::lecture_phong(), LightingModel::lecture_blinn(), LightingModel::opengl()];
        let (mut compared, mut highlights) = (0, 0);
        for case in 0..300 {
            let n_lights = 1 + case % 4;
            let lights: Vec<Light> = (0..n_lights).map(|_| random_light(&mut rng)).collect();
            let m = random_material(&mut rng);
            let base = models[case % 3];
            let model = LightingModel {
                local_viewer: case % 2 == 1,
                separate_specular: case % 5 == 0,
                specular_needs_lit: case % 7 != 0,
                ..base
            };
            let viewer = Viewer { position: rng.vec(5.0), direction: rng.vec(1.0).normalize_or(Vec3::Z) };
            let prepared = prepare_lights(&lights, &model, &viewer);
            let fast = LaneLighting::new(&m, &prepared, &model, &viewer);
            let mut p = Vec3Lanes::default();
            let mut n = Vec3Lanes::default();
            for j in 0..LANES {
                let q = match j {
                    // A point exactly at a light, where d = 0.
                    0 if lights[0].position.w != 0.0 => lights[0].position.truncate() / lights[0].position.w,
                    _ => rng.vec(2.0),
                };
                let nn = match (case + j) % 11 {
                    0 => Vec3::ZERO,
                    _ => rng.vec(1.0).normalize_or_zero(),
                };
                (p.x[j], p.y[j], p.z[j]) = (q.x, q.y, q.z);
                (n.x[j], n.y[j], n.z[j]) = (nn.x, nn.y, nn.z);
            }
            let (b8, s8) = fast.parts(&p, &n);
            let c8 = fast.illuminate(&p, &n);
            for j in 0..LANES {
                let (pj, nj) = (p.get(j), n.get(j));
                let (b, s) = illuminate_parts_prepared(pj, nj, &m, &prepared, &model, &viewer);
                assert_eq!(bits(b8[j]), bits(b), "case {case} lane {j}: primary sum");
                assert_eq!(bits(s8[j]), bits(s), "case {case} lane {j}: specular sum");
                let c = illuminate_prepared(pj, nj, &m, &prepared, &model, &viewer);
                assert_eq!(bits(c8[j]), bits(c), "case {case} lane {j}: colour");
                assert_eq!(bits(c8[j]), bits(illuminate(pj, nj, &m, &lights, &model, &viewer)), "case {case} lane {j}");
                compared += 1;
                highlights += usize::from(s != Color::BLACK);
            }
        }
        assert_eq!(compared, 300 * LANES);
        // The random cases reach the specular code, not only its shortcuts.
        assert!(highlights > compared / 5, "{highlights} of {compared} lanes with a highlight");
    }

    #[test]
    fn lanes_light_a_hand_worked_point() {
        // A white point light 2 above a surface facing it, 1/d attenuation, viewer along n,
        // lecture Phong: diffuse k_d · 1 · (l·n = 1) / (0 + 1·2) = 0.25, r = n so (r·v)^10 = 1
        // and specular 0.4 / 2 = 0.2; global ambient 0.2 · k_a 0.1 = 0.02.
        let light = Light {
            attenuation: Attenuation { constant: 0.0, linear: 1.0, quadratic: 0.0 },
            ..Light::point(Vec3::new(0.0, 0.0, 2.0), Color::WHITE)
        };
        let m = Material {
            k_a: Color::splat(0.1),
            k_d: Color::splat(0.5),
            k_s: Color::splat(0.4),
            shininess: 10.0,
            ..Material::default()
        };
        let model = LightingModel::lecture_phong();
        let viewer = Viewer::at(Vec3::new(0.0, 0.0, 5.0));
        let fast = LaneLighting::new(&m, &prepare_lights(&[light], &model, &viewer), &model, &viewer);
        let c = fast.illuminate(&Vec3Lanes::default(), &Vec3Lanes::splat(Vec3::Z));
        for c in c {
            assert!((c.r - (0.02 + 0.25 + 0.2)).abs() < 1e-6, "{c:?}");
        }
    }

    #[test]
    fn lane_normalisation_is_glams_bit_for_bit() {
        let mut rng = Rng(7);
        let special = [Vec3::ZERO, Vec3::splat(1e-30), Vec3::splat(3e38), Vec3::new(0.0, -0.0, 1e-20), -Vec3::X];
        for k in 0..100 {
            let v: [Vec3; LANES] =
                std::array::from_fn(|j| if k == 0 && j < special.len() { special[j] } else { rng.vec(10.0) });
            let lanes = Vec3Lanes { x: v.map(|v| v.x), y: v.map(|v| v.y), z: v.map(|v| v.z) };
            let n = lanes.normalize_or_zero();
            for (j, v) in v.iter().enumerate() {
                assert_eq!(n.get(j).to_array().map(f32::to_bits), v.normalize_or_zero().to_array().map(f32::to_bits));
            }
        }
    }

    #[test]
    fn a_homogeneous_point_light_is_at_xyz_over_w() {
        // w = 2: the light is at (0, 0, 1), not (0, 0, 2); against the scalar code.
        let light = Light { position: Vec4::new(0.0, 0.0, 2.0, 2.0), ..Light::point(Vec3::ZERO, Color::WHITE) };
        let m = Material::default();
        let model = LightingModel::opengl();
        let viewer = Viewer::at(Vec3::Z);
        let prepared = prepare_lights(&[light], &model, &viewer);
        let p = Vec3Lanes { x: std::array::from_fn(|j| j as f32 * 0.25), ..Vec3Lanes::default() };
        let c = LaneLighting::new(&m, &prepared, &model, &viewer).illuminate(&p, &Vec3Lanes::splat(Vec3::Z));
        for (j, c) in c.iter().enumerate() {
            assert_eq!(*c, illuminate(p.get(j), Vec3::Z, &m, &[light], &model, &viewer));
        }
        // At the origin l = n: 0.2·0.2 global + 0.8 diffuse.
        assert!((c[0].r - 0.84).abs() < 1e-6);
    }
}
