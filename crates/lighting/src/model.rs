//! The illumination equation at one point: the lecture's Phong model, Blinn's variant and the
//! OpenGL fixed-function equation, as one function with the differences as options.

use illum_core::vectors::{halfway, reflection};
use illum_core::{Color, Vec3};

use crate::{Incidence, Light, Material};

/// The specular term.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Specular {
    /// The lecture's Phong term k_s L_s (r·v)^α with r = 2(l·n)n − l (Phong 1975; lecture 6.3).
    Phong,
    /// Blinn's term k_s L_s (n·h)^α' with h = (l+v)/|l+v| (Blinn 1977; lecture 6.4; what GL uses).
    BlinnPhong,
}

/// Where the eye is, for the view vector v.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viewer {
    /// The eye position (centre of projection), used with a local viewer.
    pub position: Vec3,
    /// Unit direction towards the viewer used with an infinite viewer: GL's (0, 0, 1) in eye
    /// space, i.e. minus the camera's forward axis.
    pub direction: Vec3,
}

impl Viewer {
    /// A viewer at `position` looking at the origin.
    #[must_use]
    pub fn at(position: Vec3) -> Viewer {
        Viewer { position, direction: position.normalize_or(Vec3::Z) }
    }
}

/// The options of the illumination equation: everything in which the lecture's formula and GL's
/// differ is one field here (docs/lighting-models.md has the table).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightingModel {
    /// Global ambient light (the lecture's L_a, GL_LIGHT_MODEL_AMBIENT), reflected as k_a · L_a.
    pub ambient: Color,
    /// Phong's (r·v)^α or Blinn's (n·h)^α'.
    pub specular: Specular,
    /// v from the surface point to the eye (true) or a constant direction (false, GL's default).
    pub local_viewer: bool,
    /// Back faces are lit with the flipped normal and the back material (GL_LIGHT_MODEL_TWO_SIDE).
    pub two_sided: bool,
    /// GL multiplies each light's own ambient term k_a L_a,i by the attenuation and spot factor;
    /// the lecture's formula leaves the ambient term outside the 1/(a + bd + cd²).
    pub attenuate_ambient: bool,
    /// No specular where n·l ≤ 0 (GL's f_i). Without it a grazing light can put a highlight on a
    /// surface that faces away from it.
    pub specular_needs_lit: bool,
    /// Clamp each evaluation to [0, 1], as GL does per vertex before interpolation (§2.14.6).
    pub clamp: bool,
    /// GL_SEPARATE_SPECULAR_COLOR: the specular sum is clamped on its own and added after the
    /// rest is clamped (only visible with clamping).
    pub separate_specular: bool,
}

impl LightingModel {
    /// The lecture's Phong model (6.3): I = emission + k_a L_a + Σ_i [k_a L_a,i +
    /// (k_d L_d,i (l·n) + k_s L_s,i (r·v)^α) / (a + b d + c d²) · spot_i]; unclamped (the image
    /// encoder clamps), infinite viewer, one-sided, no highlight where n·l ≤ 0.
    #[must_use]
    pub fn lecture_phong() -> LightingModel {
        LightingModel {
            ambient: Color::splat(0.2),
            specular: Specular::Phong,
            local_viewer: false,
            two_sided: false,
            attenuate_ambient: false,
            specular_needs_lit: true,
            clamp: false,
            separate_specular: false,
        }
    }

    /// The lecture's model with Blinn's halfway vector (6.4) in place of r·v.
    #[must_use]
    pub fn lecture_blinn() -> LightingModel {
        LightingModel { specular: Specular::BlinnPhong, ..LightingModel::lecture_phong() }
    }

    /// The OpenGL 1.x fixed-function equation with GL's defaults (GL 2.1 §2.14.1): Blinn
    /// specular, light ambient attenuated and spot-cut, specular only where n·l > 0, clamped per
    /// evaluation, infinite viewer, one-sided, global ambient 0.2.
    #[must_use]
    pub fn opengl() -> LightingModel {
        LightingModel {
            specular: Specular::BlinnPhong,
            attenuate_ambient: true,
            clamp: true,
            ..LightingModel::lecture_phong()
        }
    }
}

impl Default for LightingModel {
    fn default() -> LightingModel {
        LightingModel::lecture_phong()
    }
}

/// One light's share of the illumination at a point, term by term.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LightTerms {
    /// k_a L_a,i (after attenuation and spot factor if the model attenuates ambient).
    pub ambient: Color,
    /// k_d L_d,i (l·n) · attenuation · spot.
    pub diffuse: Color,
    /// k_s L_s,i (r·v)^α or (n·h)^α' · attenuation · spot.
    pub specular: Color,
    /// 1 / (a + b d + c d²), or 1 for a distant light.
    pub attenuation: f32,
    /// The spot factor (cos φ)^e, 0 outside the cone, 1 without a cone.
    pub spot: f32,
    /// l·n, before clamping at zero.
    pub l_dot_n: f32,
}

/// The whole illumination at a point, term by term (what the lab shows under the cursor).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Terms {
    /// The material's emission.
    pub emission: Color,
    /// k_a times the global ambient.
    pub global_ambient: Color,
    /// One entry per light, in order.
    pub lights: Vec<LightTerms>,
    /// The final colour, exactly what [`illuminate`] returns.
    pub total: Color,
}

/// Evaluates one light at point `p` with unit normal `n` and unit view vector `v`.
#[inline(always)]
fn light_terms(p: Vec3, n: Vec3, v: Vec3, m: &Material, light: &PreparedLight, model: &LightingModel) -> LightTerms {
    let PreparedLight { light, distant_l, halfway: pre_h } = light;
    let Incidence { l, attenuation, spot, .. } = match distant_l {
        Some(l) => Incidence::new(light, *l, None),
        None => light.incidence(p),
    };
    let scale = attenuation * spot;
    let ambient = m.k_a * light.ambient * if model.attenuate_ambient { scale } else { 1.0 };
    let l_dot_n = l.dot(n);
    if scale == 0.0 || l_dot_n <= 0.0 && model.specular_needs_lit {
        return LightTerms { ambient, attenuation, spot, l_dot_n, ..LightTerms::default() };
    }
    let diffuse = m.k_d * light.diffuse * (l_dot_n.max(0.0) * scale);
    let k_s_l_s = m.k_s * light.specular;
    if k_s_l_s == Color::BLACK {
        // Nothing to scale: skip the power (the product would be exactly zero).
        return LightTerms { ambient, diffuse, attenuation, spot, l_dot_n, ..LightTerms::default() };
    }
    let cos_spec = match model.specular {
        Specular::Phong => reflection(l, n).dot(v),
        Specular::BlinnPhong => n.dot(pre_h.unwrap_or_else(|| halfway(l, v, n))),
    };
    // powf(0, 0) = 1: shininess 0 gives the full k_s L_s wherever specular is allowed, as GL says.
    let specular = k_s_l_s * (power(cos_spec.max(0.0), m.shininess) * scale);
    LightTerms { ambient, diffuse, specular, attenuation, spot, l_dot_n }
}

/// x^e for the specular and spot exponents: by repeated multiplication when e is a whole number
/// (as shininess almost always is: GL's range is 0..128), which is several times cheaper than
/// `powf` and within 10⁻⁵ of it relatively (a few tens of ulps at e = 128, far below an 8-bit
/// step); `powf` otherwise. 0⁰ = 1, as GL says.
#[inline(always)]
pub(crate) fn power(x: f32, e: f32) -> f32 {
    match whole_exponent(e) {
        Some(n) => powi(x, n),
        None => x.powf(e),
    }
}

/// The exponent `e` as the whole number that [`power`] raises to by multiplication, or `None`
/// where it uses `powf`; the lane lighters decide once per material with it.
#[inline(always)]
pub(crate) fn whole_exponent(e: f32) -> Option<u32> {
    (e == e.trunc() && (0.0..=1024.0).contains(&e)).then_some(e as u32)
}

/// x^n by binary exponentiation, the operations of `f32::powi` (LLVM's `__powisf2`: square the
/// base, multiply in each set bit, low bit first) in the same order, so the result is the same
/// bit for bit; inline, because that library call took a quarter of GL lighting's time.
#[inline(always)]
pub(crate) fn powi(mut x: f32, mut n: u32) -> f32 {
    let mut r = 1.0;
    loop {
        if n & 1 != 0 {
            r *= x;
        }
        n /= 2;
        if n == 0 {
            return r;
        }
        x *= x;
    }
}

/// A light with what does not depend on the surface point worked out once: the unit direction
/// of a distant light, and, for an infinite viewer, its halfway vector (GL's `_HalfVector` in
/// Mesa). [`illuminate_prepared`] with these gives bit for bit what [`illuminate`] gives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreparedLight {
    /// The light.
    pub light: Light,
    pub(crate) distant_l: Option<Vec3>,
    pub(crate) halfway: Option<Vec3>,
}

/// Prepares `lights` for many evaluations under `model` seen by `viewer`.
#[must_use]
pub fn prepare_lights(lights: &[Light], model: &LightingModel, viewer: &Viewer) -> Vec<PreparedLight> {
    lights
        .iter()
        .map(|light| {
            let distant_l = (light.position.w == 0.0).then(|| light.position.truncate().normalize_or_zero());
            // Same expression as halfway(l, v, n), kept only where it does not fall back to n.
            let halfway = match (distant_l, model.local_viewer, model.specular) {
                (Some(l), false, Specular::BlinnPhong) => (l + viewer.direction).try_normalize(),
                _ => None,
            };
            PreparedLight { light: *light, distant_l, halfway }
        })
        .collect()
}

/// [`illuminate`] over prepared lights (see [`prepare_lights`]); the same colour, faster when
/// evaluated at many points.
#[must_use]
pub fn illuminate_prepared(
    p: Vec3,
    n: Vec3,
    material: &Material,
    lights: &[PreparedLight],
    model: &LightingModel,
    viewer: &Viewer,
) -> Color {
    let (base, specular) = illuminate_parts_prepared(p, n, material, lights, model, viewer);
    finish(base, specular, model)
}

/// [`illuminate_parts`] over prepared lights: the primary and specular sums, bit for bit those of
/// [`illuminate_parts`] (the GL layer interpolates the two apart for separate specular).
#[must_use]
pub fn illuminate_parts_prepared(
    p: Vec3,
    n: Vec3,
    material: &Material,
    lights: &[PreparedLight],
    model: &LightingModel,
    viewer: &Viewer,
) -> (Color, Color) {
    sum_parts(p, n, material, lights.iter().copied(), model, viewer)
}

/// The primary and specular sums over `lights`: the one loop behind [`illuminate_parts`] and
/// [`illuminate_parts_prepared`], so that the two agree bit for bit.
#[inline(always)]
fn sum_parts(
    p: Vec3,
    n: Vec3,
    material: &Material,
    lights: impl Iterator<Item = PreparedLight>,
    model: &LightingModel,
    viewer: &Viewer,
) -> (Color, Color) {
    let v = view_vector(p, viewer, model);
    let mut base = material.emission + material.k_a * model.ambient;
    let mut specular = Color::BLACK;
    for light in lights {
        let t = light_terms(p, n, v, material, &light, model);
        base += t.ambient + t.diffuse;
        specular += t.specular;
    }
    (base, specular)
}

/// A light evaluated with nothing precomputed.
#[inline]
fn unprepared(light: &Light) -> PreparedLight {
    PreparedLight { light: *light, distant_l: None, halfway: None }
}

#[inline]
fn view_vector(p: Vec3, viewer: &Viewer, model: &LightingModel) -> Vec3 {
    if model.local_viewer { (viewer.position - p).normalize_or(viewer.direction) } else { viewer.direction }
}

#[inline]
pub(crate) fn finish(base: Color, specular: Color, model: &LightingModel) -> Color {
    match (model.clamp, model.separate_specular) {
        (false, _) => base + specular,
        (true, false) => (base + specular).clamp01(),
        (true, true) => (base.clamp01() + specular.clamp01()).clamp01(),
    }
}

/// The colour leaving point `p` towards the viewer: emission, global ambient and every light's
/// ambient, diffuse and specular term (lecture 6.3–6.4, 6.7–6.8; GL 2.1 §2.14.1).
///
/// `n` is the unit normal on the side being lit (the caller flips it, and picks the back
/// material, for two-sided lighting of a back face).
#[must_use]
pub fn illuminate(
    p: Vec3,
    n: Vec3,
    material: &Material,
    lights: &[Light],
    model: &LightingModel,
    viewer: &Viewer,
) -> Color {
    let (base, specular) = illuminate_parts(p, n, material, lights, model, viewer);
    finish(base, specular, model)
}

/// The two sums of [`illuminate`] before they are added and clamped: the primary colour
/// c_pri = e_cm + a_cm·a_cs + Σ_i att_i·spot_i·(a_cm·a_cli + (n⊙l) d_cm·d_cli) and the specular
/// sum c_sec = Σ_i att_i·spot_i·f_i·(n⊙h)^s s_cm·s_cli (GL 2.1 §2.14.1, equations of
/// GL_SEPARATE_SPECULAR_COLOR).
///
/// GL interpolates the clamped primary and secondary colours across a primitive separately and
/// adds them per fragment (§3.9, colour sum); a per-vertex lighting caller that wants that needs
/// both parts. [`illuminate`] is `finish` of exactly these two values, so the two functions agree
/// bit for bit. `model.clamp` and `model.separate_specular` are not applied here.
#[must_use]
pub fn illuminate_parts(
    p: Vec3,
    n: Vec3,
    material: &Material,
    lights: &[Light],
    model: &LightingModel,
    viewer: &Viewer,
) -> (Color, Color) {
    sum_parts(p, n, material, lights.iter().map(unprepared), model, viewer)
}

/// [`illuminate`] term by term; `total` is bit-identical to what [`illuminate`] returns.
#[must_use]
pub fn illuminate_terms(
    p: Vec3,
    n: Vec3,
    material: &Material,
    lights: &[Light],
    model: &LightingModel,
    viewer: &Viewer,
) -> Terms {
    let v = view_vector(p, viewer, model);
    let emission = material.emission;
    let global_ambient = material.k_a * model.ambient;
    let mut base = emission + global_ambient;
    let mut specular = Color::BLACK;
    let mut terms = Vec::with_capacity(lights.len());
    for light in lights {
        let t = light_terms(p, n, v, material, &unprepared(light), model);
        base += t.ambient + t.diffuse;
        specular += t.specular;
        terms.push(t);
    }
    Terms { emission, global_ambient, lights: terms, total: finish(base, specular, model) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Attenuation, Spot};
    use illum_core::Vec4;

    fn plain() -> Material {
        Material {
            k_a: Color::splat(0.1),
            k_d: Color::splat(0.5),
            k_s: Color::splat(0.4),
            shininess: 10.0,
            ..Material::default()
        }
    }

    fn no_ambient(model: LightingModel) -> LightingModel {
        LightingModel { ambient: Color::BLACK, ..model }
    }

    #[test]
    fn diffuse_with_l_equal_n_is_k_d_times_l_d() {
        let m = Material { k_s: Color::BLACK, ..plain() };
        let light = Light::distant(Vec3::Z, Color::new(1.0, 0.5, 0.25));
        let c = illuminate(
            Vec3::ZERO,
            Vec3::Z,
            &m,
            &[light],
            &no_ambient(LightingModel::lecture_phong()),
            &Viewer::at(Vec3::Z),
        );
        assert_eq!(c, Color::new(0.5, 0.25, 0.125));
    }

    #[test]
    fn lambert_cosine_at_60_degrees_halves_the_diffuse() {
        let m = Material { k_s: Color::BLACK, ..plain() };
        let a = 60f32.to_radians();
        let light = Light::distant(Vec3::new(a.sin(), 0.0, a.cos()), Color::WHITE);
        let c = illuminate(
            Vec3::ZERO,
            Vec3::Z,
            &m,
            &[light],
            &no_ambient(LightingModel::lecture_phong()),
            &Viewer::at(Vec3::Z),
        );
        assert!((c.r - 0.25).abs() < 1e-6);
    }

    #[test]
    fn phong_and_blinn_specular_by_hand() {
        // Light at 30° from n in the xz-plane, viewer at −30°: r = v exactly, so (r·v)^α = 1;
        // h = n, so (n·h)^α = 1 too. Move the viewer to 0°: r·v = cos 30°, n·h = cos 15°.
        let m = Material { k_a: Color::BLACK, k_d: Color::BLACK, ..plain() };
        let a = 30f32.to_radians();
        let light = Light::distant(Vec3::new(a.sin(), 0.0, a.cos()), Color::WHITE);
        let mirror_view = Viewer { position: Vec3::ZERO, direction: Vec3::new(-a.sin(), 0.0, a.cos()) };
        for model in [LightingModel::lecture_phong(), LightingModel::lecture_blinn()] {
            let c = illuminate(Vec3::ZERO, Vec3::Z, &m, &[light], &no_ambient(model), &mirror_view);
            assert!((c.r - 0.4).abs() < 1e-5, "{model:?}");
        }
        let straight = Viewer { position: Vec3::ZERO, direction: Vec3::Z };
        let phong =
            illuminate(Vec3::ZERO, Vec3::Z, &m, &[light], &no_ambient(LightingModel::lecture_phong()), &straight);
        let blinn =
            illuminate(Vec3::ZERO, Vec3::Z, &m, &[light], &no_ambient(LightingModel::lecture_blinn()), &straight);
        assert!((phong.r - 0.4 * a.cos().powf(10.0)).abs() < 1e-6);
        assert!((blinn.r - 0.4 * (a / 2.0).cos().powf(10.0)).abs() < 1e-6);
    }

    #[test]
    fn attenuation_by_hand_and_gl_attenuates_the_lights_ambient() {
        let m = Material { k_s: Color::BLACK, ..plain() };
        let mut light = Light::point(Vec3::new(0.0, 0.0, 2.0), Color::WHITE);
        light.ambient = Color::WHITE;
        light.attenuation = Attenuation { constant: 1.0, linear: 0.5, quadratic: 0.25 };
        // d = 2: 1 / (1 + 1 + 1) = 1/3.
        assert!((light.attenuation.factor(2.0) - 1.0 / 3.0).abs() < 1e-7);
        let viewer = Viewer::at(Vec3::Z);
        let lecture =
            illuminate(Vec3::ZERO, Vec3::Z, &m, &[light], &no_ambient(LightingModel::lecture_phong()), &viewer);
        assert!((lecture.r - (0.1 + 0.5 / 3.0)).abs() < 1e-6, "ambient outside the attenuation");
        let gl = illuminate(Vec3::ZERO, Vec3::Z, &m, &[light], &no_ambient(LightingModel::opengl()), &viewer);
        assert!((gl.r - (0.1 + 0.5) / 3.0).abs() < 1e-6, "GL attenuates the ambient term");
    }

    #[test]
    fn distant_lights_are_never_attenuated() {
        let m = Material { k_s: Color::BLACK, k_a: Color::BLACK, ..plain() };
        let mut light = Light::distant(Vec3::Z, Color::WHITE);
        light.attenuation = Attenuation { constant: 5.0, linear: 3.0, quadratic: 1.0 };
        let c = illuminate(
            Vec3::new(0.0, 0.0, -100.0),
            Vec3::Z,
            &m,
            &[light],
            &LightingModel::opengl(),
            &Viewer::at(Vec3::Z),
        );
        assert!((c.r - 0.5).abs() < 1e-6);
    }

    #[test]
    fn spot_factor_by_hand() {
        // Cone of 30° with exponent 2, light at the origin pointing down −z.
        let spot = Spot::new(-Vec3::Z, 30f32.to_radians(), 2.0);
        assert_eq!(spot.factor(-Vec3::Z), 1.0);
        let at = |deg: f32| spot.factor(Vec3::new(deg.to_radians().sin(), 0.0, -deg.to_radians().cos()));
        assert!((at(20.0) - 20f32.to_radians().cos().powi(2)).abs() < 1e-6);
        assert_eq!(at(31.0), 0.0);
        // Exponent 0: a hard-edged cone of factor 1.
        let flat = Spot::new(-Vec3::Z, 30f32.to_radians(), 0.0);
        assert_eq!(flat.factor(Vec3::new(0.4, 0.0, -1.0).normalize()), 1.0);
    }

    #[test]
    fn spot_cone_cuts_ambient_only_in_gl() {
        let m = plain();
        let mut light = Light::spot(Vec3::new(0.0, 0.0, 1.0), Vec3::X, 10f32.to_radians(), 1.0, Color::WHITE);
        light.ambient = Color::WHITE;
        let viewer = Viewer::at(Vec3::Z);
        let gl = illuminate(Vec3::ZERO, Vec3::Z, &m, &[light], &no_ambient(LightingModel::opengl()), &viewer);
        assert_eq!(gl, Color::BLACK, "outside the cone GL's light gives nothing, not even ambient");
        let lecture =
            illuminate(Vec3::ZERO, Vec3::Z, &m, &[light], &no_ambient(LightingModel::lecture_phong()), &viewer);
        assert_eq!(lecture, Color::splat(0.1));
    }

    #[test]
    fn gl_has_no_specular_where_n_dot_l_is_not_positive() {
        let m = Material { k_a: Color::BLACK, k_d: Color::BLACK, shininess: 0.0, ..plain() };
        // Light just below the horizon; shininess 0 would otherwise give the full k_s.
        let light = Light::distant(Vec3::new(1.0, 0.0, -0.01), Color::WHITE);
        let viewer = Viewer { position: Vec3::ZERO, direction: Vec3::new(-1.0, 0.0, 0.05).normalize() };
        let gl = illuminate(Vec3::ZERO, Vec3::Z, &m, &[light], &LightingModel::opengl(), &viewer);
        assert_eq!(gl, Color::splat(0.0));
        let unguarded = LightingModel { specular_needs_lit: false, ..no_ambient(LightingModel::opengl()) };
        let c = illuminate(Vec3::ZERO, Vec3::Z, &m, &[light], &unguarded, &viewer);
        assert_eq!(c, Color::splat(0.4), "shininess 0 makes (n·h)^0 = 1");
    }

    #[test]
    fn emission_and_global_ambient_without_lights() {
        let m = Material { emission: Color::new(0.0, 0.3, 0.3), ..plain() };
        let c = illuminate(Vec3::ZERO, Vec3::Z, &m, &[], &LightingModel::opengl(), &Viewer::at(Vec3::Z));
        assert!((c.g - (0.3 + 0.1 * 0.2)).abs() < 1e-7);
        assert!((c.r - 0.1 * 0.2).abs() < 1e-7);
    }

    #[test]
    fn gl_clamps_and_separate_specular_clamps_each_part() {
        let m =
            Material { k_a: Color::BLACK, k_d: Color::new(1.0, 0.0, 0.0), k_s: Color::new(0.5, 0.5, 0.5), ..plain() };
        let mut light = Light::distant(Vec3::Z, Color::splat(2.0));
        light.specular = Color::WHITE;
        let viewer = Viewer::at(Vec3::Z);
        let model = no_ambient(LightingModel { separate_specular: false, ..LightingModel::opengl() });
        assert_eq!(illuminate(Vec3::ZERO, Vec3::Z, &m, &[light], &model, &viewer), Color::new(1.0, 0.5, 0.5));
        let sep = LightingModel { separate_specular: true, ..model };
        assert_eq!(illuminate(Vec3::ZERO, Vec3::Z, &m, &[light], &sep, &viewer), Color::new(1.0, 0.5, 0.5));
        let lecture = no_ambient(LightingModel::lecture_phong());
        assert_eq!(illuminate(Vec3::ZERO, Vec3::Z, &m, &[light], &lecture, &viewer), Color::new(2.5, 0.5, 0.5));
    }

    #[test]
    fn local_viewer_moves_the_highlight() {
        // Point light and eye both at (0, 0, 1): a local viewer sees the peak at the origin; an
        // infinite viewer along +x-tilted direction does not.
        let m = Material { k_a: Color::BLACK, k_d: Color::BLACK, shininess: 50.0, ..plain() };
        let light = Light::point(Vec3::new(0.0, 0.0, 1.0), Color::WHITE);
        let local = LightingModel { local_viewer: true, ..no_ambient(LightingModel::opengl()) };
        let viewer = Viewer { position: Vec3::new(0.0, 0.0, 1.0), direction: Vec3::new(0.6, 0.0, 0.8) };
        let c_local = illuminate(Vec3::ZERO, Vec3::Z, &m, &[light], &local, &viewer);
        assert!((c_local.r - 0.4).abs() < 1e-6);
        let infinite = no_ambient(LightingModel::opengl());
        let c_inf = illuminate(Vec3::ZERO, Vec3::Z, &m, &[light], &infinite, &viewer);
        assert!(c_inf.r < 0.1);
    }

    #[test]
    fn parts_are_the_primary_and_specular_sums() {
        // One distant light along n, viewer along n: n·l = 1, h = n, (n·h)^10 = 1.
        let m = plain();
        let light = Light::distant(Vec3::Z, Color::WHITE);
        let model = no_ambient(LightingModel { separate_specular: true, ..LightingModel::opengl() });
        let (base, spec) = illuminate_parts(Vec3::ZERO, Vec3::Z, &m, &[light], &model, &Viewer::at(Vec3::Z));
        assert_eq!(base, Color::splat(0.5));
        assert!((spec.r - 0.4).abs() < 1e-6);
        let c = illuminate(Vec3::ZERO, Vec3::Z, &m, &[light], &model, &Viewer::at(Vec3::Z));
        assert_eq!(c, (base.clamp01() + spec.clamp01()).clamp01());
    }

    #[test]
    fn power_agrees_with_powf_and_keeps_zero_to_the_zero() {
        for &e in &[0.0f32, 1.0, 2.0, 10.0, 40.0, 128.0, 0.5, 12.7] {
            for k in 0..=100 {
                let x = k as f32 / 100.0;
                let (a, b) = (power(x, e), x.powf(e));
                assert!((a - b).abs() <= 1e-5 * b + 1e-7, "{x}^{e}: {a} vs {b}");
            }
        }
        assert_eq!(power(0.0, 0.0), 1.0);
        for n in 0..=1024u32 {
            for x in [0.0f32, 0.3, 0.5, 0.7, 0.9, 0.99, 0.999_9, 1.0] {
                assert_eq!(powi(x, n).to_bits(), x.powi(n as i32).to_bits(), "{x}^{n}");
            }
        }
        assert_eq!(power(0.0, 5.0), 0.0);
    }

    #[test]
    fn prepared_lights_give_the_same_colour_bit_for_bit() {
        let m = plain();
        let lights = [
            Light::distant(Vec3::new(0.3, 0.9, 0.4), Color::new(0.9, 0.8, 0.7)),
            Light { position: Vec4::new(1.0, 2.0, 3.0, 0.0), ..Light::distant(Vec3::Y, Color::splat(0.3)) },
            Light::point(Vec3::new(1.0, 2.0, 3.0), Color::WHITE),
            Light { spot: Some(Spot::new(-Vec3::Y, 0.8, 2.0)), ..Light::distant(Vec3::Y, Color::WHITE) },
        ];
        for model in [LightingModel::lecture_phong(), LightingModel::lecture_blinn(), LightingModel::opengl()] {
            for local_viewer in [false, true] {
                let model = LightingModel { local_viewer, ..model };
                let viewer = Viewer::at(Vec3::new(0.5, 1.0, 5.0));
                let prepared = prepare_lights(&lights, &model, &viewer);
                for k in 0..50 {
                    let a = k as f32 * 0.37;
                    let p = Vec3::new(a.sin(), a.cos(), 0.1 * a);
                    let n = Vec3::new(a.cos(), 0.5, a.sin()).normalize();
                    assert_eq!(
                        illuminate_prepared(p, n, &m, &prepared, &model, &viewer),
                        illuminate(p, n, &m, &lights, &model, &viewer)
                    );
                    assert_eq!(
                        illuminate_parts_prepared(p, n, &m, &prepared, &model, &viewer),
                        illuminate_parts(p, n, &m, &lights, &model, &viewer)
                    );
                }
            }
        }
    }

    #[test]
    fn terms_add_up_to_illuminate_bit_for_bit() {
        let m = plain();
        let lights = [
            Light::point(Vec3::new(1.0, 2.0, 3.0), Color::new(0.9, 0.8, 0.7)),
            Light { position: Vec4::new(0.0, 1.0, 1.0, 0.0), ..Light::distant(Vec3::Y, Color::splat(0.3)) },
            Light::spot(Vec3::new(0.0, 0.0, 4.0), -Vec3::Z, 0.5, 3.0, Color::WHITE),
        ];
        for model in [LightingModel::lecture_phong(), LightingModel::lecture_blinn(), LightingModel::opengl()] {
            let p = Vec3::new(0.1, -0.2, 0.0);
            let n = Vec3::new(0.1, 0.2, 1.0).normalize();
            let viewer = Viewer::at(Vec3::new(0.0, 1.0, 5.0));
            let t = illuminate_terms(p, n, &m, &lights, &model, &viewer);
            assert_eq!(t.total, illuminate(p, n, &m, &lights, &model, &viewer));
            assert_eq!(t.lights.len(), 3);
        }
    }
}
