//! Materials (lecture 6.3, 6.8): k_a, k_d, k_s, shininess, emission; and what the global methods
//! need (mirror reflectance, transmittance, index of refraction).

use illum_core::Color;

/// A surface material.
///
/// The local model reads `k_a`, `k_d`, `k_s`, `shininess` and `emission`. The ray tracer and
/// path tracer also read `mirror` (k_r, the reflected ray's weight), `transmittance` (k_t, the
/// transmitted ray's weight), `ior` (η) and `fresnel`; radiosity reads `k_d` as reflectance ρ and
/// `emission` as E. Defaults are GL's (0.2 / 0.8 / 0 / 0, shininess 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// k_a, ambient reflection coefficient.
    pub k_a: Color,
    /// k_d, diffuse reflection coefficient.
    pub k_d: Color,
    /// k_s, specular reflection coefficient.
    pub k_s: Color,
    /// The specular exponent α (α' for Blinn's halfway form).
    pub shininess: f32,
    /// Self-emission, added unlit (lecture 6.8).
    pub emission: Color,
    /// Opacity (MTL `d`, GL's diffuse alpha); 1 is opaque.
    pub alpha: f32,
    /// k_r, weight of the mirror-reflected ray (global methods).
    pub mirror: Color,
    /// k_t, weight of the transmitted ray (global methods).
    pub transmittance: Color,
    /// Index of refraction η of the material (outside is vacuum, η = 1).
    pub ior: f32,
    /// Weight reflection and transmission by Fresnel (Schlick) instead of the fixed k_r, k_t.
    pub fresnel: bool,
}

impl Default for Material {
    fn default() -> Material {
        Material {
            k_a: Color::splat(0.2),
            k_d: Color::splat(0.8),
            k_s: Color::BLACK,
            shininess: 0.0,
            emission: Color::BLACK,
            alpha: 1.0,
            mirror: Color::BLACK,
            transmittance: Color::BLACK,
            ior: 1.0,
            fresnel: false,
        }
    }
}

/// Which material parameters follow the per-vertex colour (`glColorMaterial`, lecture 6.8
/// "color tracking").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColorMaterial {
    /// k_a follows the colour.
    Ambient,
    /// k_d follows the colour.
    Diffuse,
    /// k_a and k_d follow the colour (GL's default mode).
    AmbientAndDiffuse,
    /// k_s follows the colour.
    Specular,
    /// Emission follows the colour.
    Emission,
}

impl ColorMaterial {
    /// `material` with the tracked parameters replaced by `color`.
    #[must_use]
    pub fn apply(self, material: &Material, color: Color) -> Material {
        let mut m = *material;
        match self {
            ColorMaterial::Ambient => m.k_a = color,
            ColorMaterial::Diffuse => m.k_d = color,
            ColorMaterial::AmbientAndDiffuse => {
                m.k_a = color;
                m.k_d = color;
            }
            ColorMaterial::Specular => m.k_s = color,
            ColorMaterial::Emission => m.emission = color,
        }
        m
    }
}
