//! The TOML scene file as written, mirrored with serde (docs/scene-format.md describes every key).
//!
//! Nothing here is checked beyond its type: unknown keys are errors (`deny_unknown_fields`), so a
//! typo never passes silently, and values keep their spans so that [`crate::load`]'s validation
//! can name the line of a bad one.

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

/// A value with its byte span in the file.
pub(crate) type S<T> = Spanned<T>;

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SceneFile {
    pub camera: Option<S<CameraFile>>,
    pub lighting: Option<LightingFile>,
    #[serde(default)]
    pub light: Vec<S<LightFile>>,
    #[serde(default)]
    pub material: BTreeMap<S<String>, S<MaterialFile>>,
    #[serde(default)]
    pub object: Vec<S<ObjectFile>>,
    pub render: Option<RenderFile>,
    pub radiosity: Option<RadiosityFile>,
}

/// `[camera]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CameraFile {
    pub eye: S<[f32; 3]>,
    pub target: S<[f32; 3]>,
    pub up: Option<S<[f32; 3]>>,
    pub fov: Option<S<f32>>,
    pub frustum: Option<S<[f32; 4]>>,
    pub ortho_height: Option<S<f32>>,
    pub near: Option<S<f32>>,
    pub far: Option<S<f32>>,
}

/// `[lighting]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LightingFile {
    pub model: Option<ModelName>,
    pub specular: Option<SpecularName>,
    pub ambient: Option<S<ColorFile>>,
    pub local_viewer: Option<bool>,
    pub two_sided: Option<bool>,
    pub attenuate_ambient: Option<bool>,
    pub specular_needs_lit: Option<bool>,
    pub clamp: Option<bool>,
    pub separate_specular: Option<bool>,
}

/// `model = ...`: a [`illum_lighting::LightingModel`] preset.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(crate) enum ModelName {
    Phong,
    Blinn,
    Opengl,
}

/// `specular = ...`: which specular term.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(crate) enum SpecularName {
    Phong,
    Blinn,
}

/// `[[light]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LightFile {
    #[serde(rename = "type")]
    pub kind: S<LightType>,
    pub position: Option<S<[f32; 3]>>,
    pub direction: Option<S<[f32; 3]>>,
    pub spot_direction: Option<S<[f32; 3]>>,
    pub color: Option<S<ColorFile>>,
    pub ambient: Option<S<ColorFile>>,
    pub diffuse: Option<S<ColorFile>>,
    pub specular: Option<S<ColorFile>>,
    pub attenuation: Option<S<[f32; 3]>>,
    pub cutoff: Option<S<f32>>,
    pub exponent: Option<S<f32>>,
}

/// `type = ...` of a light.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(crate) enum LightType {
    Point,
    Spot,
    Distant,
}

/// A colour: `[r, g, b]`, or one number for a grey.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(untagged, expecting = "a colour: [r, g, b] or a single number for a grey")]
pub(crate) enum ColorFile {
    Grey(f32),
    Rgb([f32; 3]),
}

impl ColorFile {
    pub(crate) fn rgb(self) -> [f32; 3] {
        match self {
            ColorFile::Grey(v) => [v; 3],
            ColorFile::Rgb(c) => c,
        }
    }
}

/// `[material.NAME]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MaterialFile {
    pub k_a: Option<S<ColorFile>>,
    pub k_d: Option<S<ColorFile>>,
    pub k_s: Option<S<ColorFile>>,
    pub shininess: Option<S<f32>>,
    pub emission: Option<S<ColorFile>>,
    pub alpha: Option<S<f32>>,
    pub mirror: Option<S<ColorFile>>,
    pub transmittance: Option<S<ColorFile>>,
    pub ior: Option<S<f32>>,
    pub fresnel: Option<bool>,
}

/// `[[object]]`: one flat table for every shape; [`crate::load`] rejects keys that do not apply
/// to the chosen shape, so that `level` on a cube is an error rather than silently ignored.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ObjectFile {
    pub name: Option<String>,
    pub shape: S<ShapeName>,
    pub level: Option<S<u32>>,
    pub slices: Option<S<u32>>,
    pub stacks: Option<S<u32>>,
    pub cells: Option<S<u32>>,
    pub major: Option<S<f32>>,
    pub minor: Option<S<f32>>,
    pub rings: Option<S<u32>>,
    pub resolution: Option<S<u32>>,
    pub file: Option<S<String>>,
    pub smooth: Option<S<bool>>,
    pub crease_angle: Option<S<f32>>,
    pub analytic: Option<S<bool>>,
    pub material: Option<S<String>>,
    /// `materials = { MTL_NAME = "scene material", ... }`: a mesh's MTL materials replaced one
    /// by one.
    pub materials: Option<S<BTreeMap<S<String>, S<String>>>>,
    pub back_material: Option<S<String>>,
    pub shading: Option<ShadingName>,
    pub color_material: Option<ColorMaterialName>,
    pub translate: Option<S<[f32; 3]>>,
    pub rotate: Option<S<RotateFile>>,
    pub scale: Option<S<ScaleFile>>,
}

/// `shape = ...`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub(crate) enum ShapeName {
    Sphere,
    UvSphere,
    Cube,
    Plane,
    Torus,
    Teapot,
    Mesh,
}

impl ShapeName {
    pub(crate) fn name(self) -> &'static str {
        match self {
            ShapeName::Sphere => "sphere",
            ShapeName::UvSphere => "uv_sphere",
            ShapeName::Cube => "cube",
            ShapeName::Plane => "plane",
            ShapeName::Torus => "torus",
            ShapeName::Teapot => "teapot",
            ShapeName::Mesh => "mesh",
        }
    }
}

/// A shading mode by name.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(crate) enum ShadingName {
    Wireframe,
    Ambient,
    Flat,
    Gouraud,
    Phong,
    Mixed,
}

/// `color_material = ...`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub(crate) enum ColorMaterialName {
    None,
    Ambient,
    Diffuse,
    AmbientAndDiffuse,
    Specular,
    Emission,
}

/// `rotate = { axis = [x, y, z], angle = degrees }` or `rotate = [x, y, z]` (Euler degrees).
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(untagged, expecting = "a rotation: { axis = [x, y, z], angle = degrees } or Euler angles [x, y, z] in degrees")]
pub(crate) enum RotateFile {
    AxisAngle(AxisAngleFile),
    Euler([f32; 3]),
}

/// The axis-angle form of `rotate`.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct AxisAngleFile {
    pub axis: [f32; 3],
    pub angle: f32,
}

/// `scale = s` or `scale = [x, y, z]`.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(untagged, expecting = "a scale: one number or [x, y, z]")]
pub(crate) enum ScaleFile {
    Uniform(f32),
    Axes([f32; 3]),
}

/// `[render]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RenderFile {
    pub width: Option<S<u32>>,
    pub height: Option<S<u32>>,
    pub shading: Option<ShadingName>,
    pub flat_normal: Option<FlatNormalName>,
    pub cull: Option<bool>,
    pub background: Option<S<ColorFile>>,
    pub wire_color: Option<S<ColorFile>>,
    pub lights_stand_in_for_emitters: Option<S<bool>>,
}

/// `[radiosity]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RadiosityFile {
    pub tolerance: Option<S<f32>>,
}

/// `flat_normal = ...`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(crate) enum FlatNormalName {
    Face,
    Provoking,
}
