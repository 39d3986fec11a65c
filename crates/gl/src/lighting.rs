//! GL's lighting state as glLight, glLightModel and glMaterial set it (GL 2.1 §2.14.2, Table
//! 2.10 for the defaults), and its translation into `illum_lighting`'s [`Light`] and
//! [`Material`]. No lighting is computed here: `illum_lighting::illuminate_parts` does that.

use illum_core::{Color, Vec3, Vec4};
use illum_lighting::{Attenuation, Light, Material, Spot};

use crate::enums::{LightParam, MaterialParam};
use crate::error::{GlError, GlResult};

/// GL_MAX_LIGHTS.
pub const MAX_LIGHTS: usize = 8;
/// The largest shininess and spot exponent GL accepts (GL 2.1 §2.14.2).
pub const MAX_EXPONENT: f32 = 128.0;

/// One of the light sources GL_LIGHT0 … GL_LIGHT7.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct LightId(u8);

impl LightId {
    /// GL_LIGHT0, the one light that is white by default.
    pub const LIGHT0: LightId = LightId(0);
    /// GL_LIGHT1.
    pub const LIGHT1: LightId = LightId(1);
    /// GL_LIGHT2.
    pub const LIGHT2: LightId = LightId(2);
    /// GL_LIGHT3.
    pub const LIGHT3: LightId = LightId(3);
    /// GL_LIGHT4.
    pub const LIGHT4: LightId = LightId(4);
    /// GL_LIGHT5.
    pub const LIGHT5: LightId = LightId(5);
    /// GL_LIGHT6.
    pub const LIGHT6: LightId = LightId(6);
    /// GL_LIGHT7.
    pub const LIGHT7: LightId = LightId(7);

    /// Light number `index`, if below [`MAX_LIGHTS`].
    #[must_use]
    pub fn new(index: usize) -> Option<LightId> {
        (index < MAX_LIGHTS).then_some(LightId(index as u8))
    }

    /// The light's number, 0 to 7.
    #[must_use]
    pub fn index(self) -> usize {
        usize::from(self.0)
    }

    /// The light for GL_LIGHTi, `None` for any other enumerant.
    #[must_use]
    pub fn from_gl(value: u32) -> Option<LightId> {
        value.checked_sub(crate::consts::GL_LIGHT0).and_then(|i| LightId::new(i as usize))
    }

    /// GL_LIGHT0 + i.
    #[must_use]
    pub fn to_gl(self) -> u32 {
        crate::consts::GL_LIGHT0 + u32::from(self.0)
    }
}

/// The RGB part of an RGBA parameter.
pub(crate) fn rgb(c: [f32; 4]) -> Color {
    Color::new(c[0], c[1], c[2])
}

/// One light source's parameters, positions and directions already in eye coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LightState {
    pub(crate) ambient: [f32; 4],
    pub(crate) diffuse: [f32; 4],
    pub(crate) specular: [f32; 4],
    /// P_pli, transformed by the modelview current at glLight(GL_POSITION).
    pub(crate) position: Vec4,
    /// s_dli, transformed by the upper 3×3 of the modelview current at glLight(GL_SPOT_DIRECTION).
    pub(crate) spot_direction: Vec3,
    pub(crate) spot_exponent: f32,
    pub(crate) spot_cutoff_deg: f32,
    /// k0, k1, k2.
    pub(crate) attenuation: [f32; 3],
}

impl LightState {
    /// GL's defaults: light 0 white diffuse and specular, the others black; all at (0, 0, 1, 0).
    pub(crate) fn default_for(index: usize) -> LightState {
        let on = if index == 0 { [1.0, 1.0, 1.0, 1.0] } else { [0.0, 0.0, 0.0, 1.0] };
        LightState {
            ambient: [0.0, 0.0, 0.0, 1.0],
            diffuse: on,
            specular: on,
            position: Vec4::new(0.0, 0.0, 1.0, 0.0),
            spot_direction: Vec3::new(0.0, 0.0, -1.0),
            spot_exponent: 0.0,
            spot_cutoff_deg: 180.0,
            attenuation: [1.0, 0.0, 0.0],
        }
    }

    /// Sets a parameter whose geometric values (position, direction) are already in eye space.
    ///
    /// # Errors
    /// GL_INVALID_VALUE for a spot exponent outside [0, 128], a cut-off outside [0, 90] other
    /// than 180, or a negative attenuation; the state is then unchanged.
    pub(crate) fn set(&mut self, param: LightParam, v: &[f32]) -> GlResult {
        let at = |i: usize| v.get(i).copied().ok_or(GlError::InvalidValue);
        match param {
            LightParam::Ambient => self.ambient = [at(0)?, at(1)?, at(2)?, at(3)?],
            LightParam::Diffuse => self.diffuse = [at(0)?, at(1)?, at(2)?, at(3)?],
            LightParam::Specular => self.specular = [at(0)?, at(1)?, at(2)?, at(3)?],
            LightParam::Position => self.position = Vec4::new(at(0)?, at(1)?, at(2)?, at(3)?),
            LightParam::SpotDirection => self.spot_direction = Vec3::new(at(0)?, at(1)?, at(2)?),
            LightParam::SpotExponent => {
                let e = at(0)?;
                if !(0.0..=MAX_EXPONENT).contains(&e) {
                    return Err(GlError::InvalidValue);
                }
                self.spot_exponent = e;
            }
            LightParam::SpotCutoff => {
                let c = at(0)?;
                if !((0.0..=90.0).contains(&c) || c == 180.0) {
                    return Err(GlError::InvalidValue);
                }
                self.spot_cutoff_deg = c;
            }
            LightParam::ConstantAttenuation | LightParam::LinearAttenuation | LightParam::QuadraticAttenuation => {
                let k = at(0)?;
                // NaN fails this test too.
                if k.is_nan() || k < 0.0 {
                    return Err(GlError::InvalidValue);
                }
                let i = match param {
                    LightParam::ConstantAttenuation => 0,
                    LightParam::LinearAttenuation => 1,
                    _ => 2,
                };
                self.attenuation[i] = k;
            }
        }
        Ok(())
    }

    /// The parameter's values as glGetLight reports them (eye-space position and direction).
    pub(crate) fn get(&self, param: LightParam) -> Vec<f32> {
        match param {
            LightParam::Ambient => self.ambient.to_vec(),
            LightParam::Diffuse => self.diffuse.to_vec(),
            LightParam::Specular => self.specular.to_vec(),
            LightParam::Position => self.position.to_array().to_vec(),
            LightParam::SpotDirection => self.spot_direction.to_array().to_vec(),
            LightParam::SpotExponent => vec![self.spot_exponent],
            LightParam::SpotCutoff => vec![self.spot_cutoff_deg],
            LightParam::ConstantAttenuation => vec![self.attenuation[0]],
            LightParam::LinearAttenuation => vec![self.attenuation[1]],
            LightParam::QuadraticAttenuation => vec![self.attenuation[2]],
        }
    }

    /// The light in `illum_lighting`'s terms. A cut-off of 180° is no cone; any other cut-off is
    /// a cone on point and directional lights alike (GL cone-tests w = 0 lights too).
    pub(crate) fn light(&self) -> Light {
        let [constant, linear, quadratic] = self.attenuation;
        let spot = (self.spot_cutoff_deg != 180.0)
            .then(|| Spot::new(self.spot_direction, self.spot_cutoff_deg.to_radians(), self.spot_exponent));
        Light {
            position: self.position,
            ambient: rgb(self.ambient),
            diffuse: rgb(self.diffuse),
            specular: rgb(self.specular),
            attenuation: Attenuation { constant, linear, quadratic },
            spot,
        }
    }
}

/// One face's material (GL 2.1 Table 2.10; defaults 0.2 / 0.8 / 0 / 0, shininess 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct MaterialState {
    pub(crate) ambient: [f32; 4],
    pub(crate) diffuse: [f32; 4],
    pub(crate) specular: [f32; 4],
    pub(crate) emission: [f32; 4],
    pub(crate) shininess: f32,
}

impl Default for MaterialState {
    fn default() -> MaterialState {
        MaterialState {
            ambient: [0.2, 0.2, 0.2, 1.0],
            diffuse: [0.8, 0.8, 0.8, 1.0],
            specular: [0.0, 0.0, 0.0, 1.0],
            emission: [0.0, 0.0, 0.0, 1.0],
            shininess: 0.0,
        }
    }
}

impl MaterialState {
    /// Checks a glMaterial call without changing anything.
    ///
    /// # Errors
    /// GL_INVALID_VALUE for a shininess outside [0, 128] or too few values.
    pub(crate) fn check(param: MaterialParam, v: &[f32]) -> GlResult {
        if v.len() < param.n_values() {
            return Err(GlError::InvalidValue);
        }
        if param == MaterialParam::Shininess && !(0.0..=MAX_EXPONENT).contains(&v[0]) {
            return Err(GlError::InvalidValue);
        }
        Ok(())
    }

    /// Sets a parameter that [`MaterialState::check`] accepted.
    pub(crate) fn set(&mut self, param: MaterialParam, v: &[f32]) {
        let c = || [v[0], v[1], v[2], v[3]];
        match param {
            MaterialParam::Ambient => self.ambient = c(),
            MaterialParam::Diffuse => self.diffuse = c(),
            MaterialParam::Specular => self.specular = c(),
            MaterialParam::Emission => self.emission = c(),
            MaterialParam::Shininess => self.shininess = v[0],
            MaterialParam::AmbientAndDiffuse => {
                self.ambient = c();
                self.diffuse = c();
            }
            MaterialParam::ColorIndexes => {}
        }
    }

    /// The parameter's values as glGetMaterial reports them.
    pub(crate) fn get(&self, param: MaterialParam) -> Vec<f32> {
        match param {
            MaterialParam::Ambient => self.ambient.to_vec(),
            MaterialParam::Diffuse | MaterialParam::AmbientAndDiffuse => self.diffuse.to_vec(),
            MaterialParam::Specular => self.specular.to_vec(),
            MaterialParam::Emission => self.emission.to_vec(),
            MaterialParam::Shininess => vec![self.shininess],
            MaterialParam::ColorIndexes => vec![0.0, 1.0, 1.0],
        }
    }

    /// The material in `illum_lighting`'s terms; its alpha is the diffuse alpha, which is the
    /// alpha of the lit colour (GL 2.1 §2.14.1).
    pub(crate) fn material(&self) -> Material {
        Material {
            k_a: rgb(self.ambient),
            k_d: rgb(self.diffuse),
            k_s: rgb(self.specular),
            shininess: self.shininess,
            emission: rgb(self.emission),
            alpha: self.diffuse[3],
            ..Material::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_follow_table_2_10() {
        assert_eq!(LightState::default_for(0).diffuse, [1.0; 4]);
        assert_eq!(LightState::default_for(3).diffuse, [0.0, 0.0, 0.0, 1.0]);
        assert_eq!(LightState::default_for(3).specular, [0.0, 0.0, 0.0, 1.0]);
        let l = LightState::default_for(0).light();
        assert_eq!(l.position, Vec4::new(0.0, 0.0, 1.0, 0.0));
        assert_eq!(l.spot, None);
        assert_eq!(l.attenuation, Attenuation::NONE);
        let m = MaterialState::default().material();
        assert_eq!(
            (m.k_a, m.k_d, m.k_s, m.shininess, m.alpha),
            (Color::splat(0.2), Color::splat(0.8), Color::BLACK, 0.0, 1.0)
        );
    }

    #[test]
    fn out_of_range_values_are_rejected_and_change_nothing() {
        let mut l = LightState::default_for(1);
        let before = l;
        assert_eq!(l.set(LightParam::SpotExponent, &[129.0]), Err(GlError::InvalidValue));
        assert_eq!(l.set(LightParam::SpotCutoff, &[91.0]), Err(GlError::InvalidValue));
        assert_eq!(l.set(LightParam::SpotCutoff, &[-1.0]), Err(GlError::InvalidValue));
        assert_eq!(l.set(LightParam::LinearAttenuation, &[-0.5]), Err(GlError::InvalidValue));
        assert_eq!(l.set(LightParam::QuadraticAttenuation, &[f32::NAN]), Err(GlError::InvalidValue));
        assert_eq!(l, before);
        assert_eq!(l.set(LightParam::SpotCutoff, &[180.0]), Ok(()));
        assert_eq!(l.set(LightParam::SpotCutoff, &[90.0]), Ok(()));
        assert_eq!(l.set(LightParam::SpotExponent, &[128.0]), Ok(()));
        assert_eq!(MaterialState::check(MaterialParam::Shininess, &[129.0]), Err(GlError::InvalidValue));
        assert_eq!(MaterialState::check(MaterialParam::Shininess, &[128.0]), Ok(()));
    }

    #[test]
    fn a_cutoff_other_than_180_makes_a_cone_even_on_a_directional_light() {
        let mut l = LightState::default_for(0);
        l.set(LightParam::SpotCutoff, &[30.0]).expect("in range");
        let light = l.light();
        let spot = light.spot.expect("a cone");
        assert!((spot.cutoff() - 30f32.to_radians()).abs() < 1e-7);
        assert_eq!(light.position.w, 0.0);
    }
}
