//! Lighting (GL 1.5 §2.14): lights, the light model, materials, colour material and the shade
//! model. The shading arithmetic itself is illum-lighting's; this keeps GL's state.

use super::*;

impl Context {
    /// Copies the current colour into the material parameters GL_COLOR_MATERIAL tracks.
    pub(super) fn track_color(&mut self) {
        let param = match self.color_material_mode {
            ColorMaterialMode::Emission => MaterialParam::Emission,
            ColorMaterialMode::Ambient => MaterialParam::Ambient,
            ColorMaterialMode::Diffuse => MaterialParam::Diffuse,
            ColorMaterialMode::Specular => MaterialParam::Specular,
            ColorMaterialMode::AmbientAndDiffuse => MaterialParam::AmbientAndDiffuse,
        };
        let c = self.current_color;
        for (side, on) in self.color_material_face.sides().into_iter().enumerate() {
            if on {
                self.materials[side].set(param, &c);
            }
        }
    }

    /// glLightfv: `values` holds [`LightParam::n_values`] numbers. A position is transformed by
    /// the current modelview matrix and a spot direction by its upper 3×3, now (GL 2.1
    /// §2.14.2). GL_INVALID_VALUE for out-of-range values (spot exponent outside [0, 128],
    /// cut-off outside [0, 90] and not 180, negative attenuation) or too few values.
    pub fn light(&mut self, light: LightId, param: LightParam, values: &[f32]) {
        if values.len() < param.n_values() {
            return self.record_error(GlError::InvalidValue);
        }
        let mut v = [0.0f32; 4];
        v[..param.n_values()].copy_from_slice(&values[..param.n_values()]);
        if !self.state_command(|| Command::Light(light, param, v)) {
            return;
        }
        let mv = self.modelview.top();
        let v = match param {
            LightParam::Position => (mv * Vec4::from_array(v)).to_array(),
            LightParam::SpotDirection => {
                let d = mv.transform_vector3(Vec3::new(v[0], v[1], v[2]));
                [d.x, d.y, d.z, 0.0]
            }
            _ => v,
        };
        let r = self.lights[light.index()].set(param, &v);
        self.check(r);
    }

    /// glGetLightfv: a light parameter, positions and directions in eye coordinates.
    #[must_use]
    pub fn get_light(&self, light: LightId, param: LightParam) -> Vec<f32> {
        self.lights[light.index()].get(param)
    }

    /// glLightModelfv. GL_LIGHT_MODEL_COLOR_CONTROL takes GL_SINGLE_COLOR or
    /// GL_SEPARATE_SPECULAR_COLOR as a number (GL_INVALID_ENUM otherwise).
    pub fn light_model(&mut self, param: LightModelParam, values: &[f32]) {
        let needed = if param == LightModelParam::Ambient { 4 } else { 1 };
        if values.len() < needed {
            return self.record_error(GlError::InvalidValue);
        }
        let mut v = [0.0f32; 4];
        v[..needed].copy_from_slice(&values[..needed]);
        if !self.state_command(|| Command::LightModel(param, v)) {
            return;
        }
        match param {
            LightModelParam::Ambient => self.model_ambient = v,
            LightModelParam::LocalViewer => self.local_viewer = v[0] != 0.0,
            LightModelParam::TwoSide => self.two_side = v[0] != 0.0,
            LightModelParam::ColorControl => match v[0] as u32 {
                GL_SINGLE_COLOR => self.separate_specular = false,
                GL_SEPARATE_SPECULAR_COLOR => self.separate_specular = true,
                _ => self.record_error(GlError::InvalidEnum),
            },
        }
    }

    /// glMaterialfv; allowed between glBegin and glEnd, where it applies to the vertices that
    /// follow. Parameters that GL_COLOR_MATERIAL tracks are left to the colour. GL_INVALID_VALUE
    /// for a shininess outside [0, 128].
    pub fn material(&mut self, face: Face, param: MaterialParam, values: &[f32]) {
        if values.len() < param.n_values() {
            return self.record_error(GlError::InvalidValue);
        }
        let mut v = [0.0f32; 4];
        v[..param.n_values()].copy_from_slice(&values[..param.n_values()]);
        if self.capture(|| Command::Material(face, param, v)) {
            return;
        }
        if let Err(e) = MaterialState::check(param, &v) {
            return self.record_error(e);
        }
        for (side, on) in face.sides().into_iter().enumerate() {
            if !on {
                continue;
            }
            let before = self.materials[side];
            self.materials[side].set(param, &v);
            if self.enabled.contains(&Capability::ColorMaterial) && self.color_material_face.sides()[side] {
                self.keep_tracked(side, before);
            }
        }
        if self.begin.is_some() {
            self.snapshots.push(self.materials);
        }
    }

    /// Restores the parameters of `side` that colour material tracks to their values `before`.
    pub(super) fn keep_tracked(&mut self, side: usize, before: MaterialState) {
        let m = &mut self.materials[side];
        match self.color_material_mode {
            ColorMaterialMode::Emission => m.emission = before.emission,
            ColorMaterialMode::Ambient => m.ambient = before.ambient,
            ColorMaterialMode::Diffuse => m.diffuse = before.diffuse,
            ColorMaterialMode::Specular => m.specular = before.specular,
            ColorMaterialMode::AmbientAndDiffuse => {
                m.ambient = before.ambient;
                m.diffuse = before.diffuse;
            }
        }
    }

    /// glGetMaterialfv for the front or the back (GL_INVALID_ENUM for GL_FRONT_AND_BACK).
    pub fn get_material(&mut self, face: Face, param: MaterialParam) -> Vec<f32> {
        match face {
            Face::Front => self.materials[0].get(param),
            Face::Back => self.materials[1].get(param),
            Face::FrontAndBack => {
                self.record_error(GlError::InvalidEnum);
                Vec::new()
            }
        }
    }

    /// glColorMaterial. While GL_COLOR_MATERIAL is on, the newly tracked parameters take the
    /// current colour at once.
    pub fn color_material(&mut self, face: Face, mode: ColorMaterialMode) {
        if self.state_command(|| Command::ColorMaterial(face, mode)) {
            self.color_material_face = face;
            self.color_material_mode = mode;
            if self.enabled.contains(&Capability::ColorMaterial) {
                self.track_color();
            }
        }
    }

    /// glShadeModel.
    pub fn shade_model(&mut self, mode: ShadeModel) {
        if self.state_command(|| Command::ShadeModel(mode)) {
            self.shade_model = mode;
        }
    }
}
