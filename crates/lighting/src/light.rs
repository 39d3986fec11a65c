//! Light sources (lecture 6.2): point, spotlight and distant, each with ambient, diffuse and
//! specular intensities.

use illum_core::{Color, Vec3, Vec4};

/// Distance attenuation 1 / (a + b·d + c·d²) (lecture 6.3; GL_CONSTANT/LINEAR/QUADRATIC_ATTENUATION).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attenuation {
    /// a, GL_CONSTANT_ATTENUATION.
    pub constant: f32,
    /// b, GL_LINEAR_ATTENUATION.
    pub linear: f32,
    /// c, GL_QUADRATIC_ATTENUATION.
    pub quadratic: f32,
}

impl Attenuation {
    /// No attenuation: a = 1, b = c = 0 (GL's default).
    pub const NONE: Attenuation = Attenuation { constant: 1.0, linear: 0.0, quadratic: 0.0 };

    /// The lecture's physical point light, 1/d² (6.2).
    pub const INVERSE_SQUARE: Attenuation = Attenuation { constant: 0.0, linear: 0.0, quadratic: 1.0 };

    /// The factor 1 / (a + b·d + c·d²) at distance `d`.
    ///
    /// A denominator of zero (a = b = c = 0, or 1/d² at d = 0) is undefined in GL; scene
    /// validation rejects a = b = c = 0, and here the denominator is kept above the smallest
    /// positive float so that no infinity or NaN reaches an image.
    #[must_use]
    pub fn factor(self, d: f32) -> f32 {
        let Attenuation { constant: a, linear: b, quadratic: c } = self;
        1.0 / (a + b * d + c * d * d).max(f32::MIN_POSITIVE)
    }
}

impl Default for Attenuation {
    fn default() -> Attenuation {
        Attenuation::NONE
    }
}

/// A spotlight's cone (lecture 6.2): light direction, cut-off angle θ and the cos^e φ falloff.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spot {
    direction: Vec3,
    cutoff: f32,
    cos_cutoff: f32,
    exponent: f32,
}

impl Spot {
    /// A cone around `direction` (normalised here) with half-angle `cutoff` (radians) and
    /// falloff exponent `exponent` (GL_SPOT_EXPONENT). A zero direction falls back to −z (GL's
    /// default spot direction).
    #[must_use]
    pub fn new(direction: Vec3, cutoff: f32, exponent: f32) -> Spot {
        let direction = direction.try_normalize().unwrap_or(Vec3::NEG_Z);
        Spot { direction, cutoff, cos_cutoff: cutoff.cos(), exponent }
    }

    /// Unit direction of the cone's axis, from the apex outwards.
    #[must_use]
    pub fn direction(&self) -> Vec3 {
        self.direction
    }

    /// Half-angle of the cone in radians.
    #[must_use]
    pub fn cutoff(&self) -> f32 {
        self.cutoff
    }

    /// The falloff exponent e.
    #[must_use]
    pub fn exponent(&self) -> f32 {
        self.exponent
    }

    /// The spot factor for the unit vector `from_light` (apex to surface point): (cos φ)^e
    /// inside the cone, 0 outside (GL 2.1 §2.14.1; the edge itself counts as inside, as the
    /// specification's ≥ says).
    #[must_use]
    pub fn factor(&self, from_light: Vec3) -> f32 {
        let cos_phi = from_light.dot(self.direction).max(0.0);
        if cos_phi >= self.cos_cutoff { cos_phi.powf(self.exponent) } else { 0.0 }
    }
}

/// A light as one surface point receives it: the direction towards it and the two factors that
/// scale its diffuse and specular terms (lecture 6.2-6.3; GL 2.1 §2.14.1's att_i and spot_i).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Incidence {
    /// l, the unit vector from the point towards the light.
    pub l: Vec3,
    /// The distance to the light; `None` for a distant light.
    pub distance: Option<f32>,
    /// 1 / (a + b d + c d²), or 1 for a distant light.
    pub attenuation: f32,
    /// The spot factor (cos φ)^e, 0 outside the cone, 1 without a cone.
    pub spot: f32,
}

impl Incidence {
    /// The incidence of `light` along `l` at `distance` (`None`: a distant light).
    #[must_use]
    #[inline]
    pub fn new(light: &Light, l: Vec3, distance: Option<f32>) -> Incidence {
        let attenuation = distance.map_or(1.0, |d| light.attenuation.factor(d));
        Incidence { l, distance, attenuation, spot: light.spot_factor(l) }
    }

    /// attenuation · spot: the share of the light's intensity that reaches the point.
    #[must_use]
    #[inline]
    pub fn falloff(&self) -> f32 {
        self.attenuation * self.spot
    }
}

/// The lecture's four kinds of light source, less ambient (which is [`crate::LightingModel::ambient`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightKind {
    /// A point light at p₀ emitting equally in all directions.
    Point,
    /// A point light restricted to a cone.
    Spot,
    /// A light at infinity: a direction, homogeneous w = 0, never attenuated.
    Distant,
}

/// One light source with separate ambient, diffuse and specular intensities (L_a, L_d, L_s).
///
/// The position is homogeneous, as in `glLightfv(GL_POSITION)`: w = 0 is a distant light whose
/// xyz is the direction *towards* the light; w ≠ 0 is a point at xyz / w. A spot cone may be set
/// on either (GL cone-tests distant lights too); the lecture's spotlight is a point light with a
/// cone, and a cut-off of 180° is no cone at all.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Homogeneous position (w ≠ 0) or direction towards the light (w = 0).
    pub position: Vec4,
    /// L_a, the light's ambient intensity.
    pub ambient: Color,
    /// L_d, the diffuse intensity.
    pub diffuse: Color,
    /// L_s, the specular intensity.
    pub specular: Color,
    /// Distance attenuation (ignored when w = 0).
    pub attenuation: Attenuation,
    /// The spot cone, if any.
    pub spot: Option<Spot>,
}

impl Light {
    /// A white-ish point light at `position` with diffuse and specular `color`, no ambient and
    /// no attenuation.
    #[must_use]
    pub fn point(position: Vec3, color: Color) -> Light {
        Light {
            position: position.extend(1.0),
            ambient: Color::BLACK,
            diffuse: color,
            specular: color,
            attenuation: Attenuation::NONE,
            spot: None,
        }
    }

    /// A distant light shining from `towards_light` (the direction to the light).
    #[must_use]
    pub fn distant(towards_light: Vec3, color: Color) -> Light {
        Light { position: towards_light.normalize_or_zero().extend(0.0), ..Light::point(Vec3::ZERO, color) }
    }

    /// A spotlight at `apex` pointing along `direction`, with cut-off `cutoff` (radians) and
    /// exponent `exponent`.
    #[must_use]
    pub fn spot(apex: Vec3, direction: Vec3, cutoff: f32, exponent: f32, color: Color) -> Light {
        Light { spot: Some(Spot::new(direction, cutoff, exponent)), ..Light::point(apex, color) }
    }

    /// Where a point or spot light is (xyz / w); `None` for a distant light (w = 0).
    #[must_use]
    #[inline]
    pub fn point_position(&self) -> Option<Vec3> {
        let p = self.position;
        (p.w != 0.0).then(|| p.truncate() / p.w)
    }

    /// The unit vector l from surface point `p` towards the light, and the distance d to it
    /// (`None` for a distant light, which is at infinity). A distant light's l is its direction
    /// normalised; a point light at `p` itself gives l = 0.
    #[must_use]
    #[inline]
    pub fn direction_from(&self, p: Vec3) -> (Vec3, Option<f32>) {
        match self.point_position() {
            None => (self.position.truncate().normalize_or_zero(), None),
            Some(q) => {
                let to_light = q - p;
                let d = to_light.length();
                (to_light / d.max(f32::MIN_POSITIVE), Some(d))
            }
        }
    }

    /// The spot factor towards unit vector `l` (surface to light): (cos φ)^e with φ the angle
    /// between −l and the cone's axis, 0 outside the cone, 1 without one.
    #[must_use]
    #[inline]
    pub fn spot_factor(&self, l: Vec3) -> f32 {
        self.spot.map_or(1.0, |s| s.factor(-l))
    }

    /// The light as surface point `p` receives it ([`Incidence`]): l, the distance
    /// attenuation (1 for a distant light) and the spot factor.
    #[must_use]
    #[inline]
    pub fn incidence(&self, p: Vec3) -> Incidence {
        let (l, distance) = self.direction_from(p);
        Incidence::new(self, l, distance)
    }

    /// Which of the lecture's kinds this is.
    #[must_use]
    pub fn kind(&self) -> LightKind {
        match (self.position.w == 0.0, self.spot.is_some()) {
            (true, _) => LightKind::Distant,
            (false, true) => LightKind::Spot,
            (false, false) => LightKind::Point,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn incidence_by_hand() {
        // A point light 2 above the origin, 1 / (1 + 0.5 d + 0.25 d²) = 1/3 at d = 2.
        let mut light = Light::point(Vec3::new(0.0, 0.0, 2.0), Color::WHITE);
        light.attenuation = Attenuation { constant: 1.0, linear: 0.5, quadratic: 0.25 };
        let i = light.incidence(Vec3::ZERO);
        assert_eq!((i.l, i.distance, i.spot), (Vec3::Z, Some(2.0), 1.0));
        assert!((i.attenuation - 1.0 / 3.0).abs() < 1e-7 && i.falloff() == i.attenuation);
        // A distant light: its direction normalised, at no distance, never attenuated.
        light.position = Vec4::new(0.0, 3.0, 4.0, 0.0);
        let i = light.incidence(Vec3::new(100.0, 0.0, 0.0));
        assert!(i.l.abs_diff_eq(Vec3::new(0.0, 0.6, 0.8), 1e-7));
        assert_eq!((i.distance, i.attenuation), (None, 1.0));
        assert_eq!(light.point_position(), None);
        // A spotlight at (0, 0, 2) pointing down, 30° cone, exponent 2: at 20° off its axis the
        // factor is cos² 20°, outside the cone 0.
        let spot = Light::spot(Vec3::new(0.0, 0.0, 2.0), -Vec3::Z, 30f32.to_radians(), 2.0, Color::WHITE);
        let at = |deg: f32| spot.incidence(Vec3::new(2.0 * deg.to_radians().tan(), 0.0, 0.0)).spot;
        assert!((at(20.0) - 20f32.to_radians().cos().powi(2)).abs() < 1e-6);
        assert_eq!(at(31.0), 0.0);
        // A point light at the point itself: no direction, nothing finite lost.
        let i = Light::point(Vec3::ONE, Color::WHITE).incidence(Vec3::ONE);
        assert_eq!((i.l, i.distance), (Vec3::ZERO, Some(0.0)));
    }
}
