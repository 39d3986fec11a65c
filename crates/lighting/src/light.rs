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
