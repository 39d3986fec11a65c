//! illum-lighting: the lecture's light sources (6.2), the Phong reflection model with distance
//! attenuation (6.3), Blinn's halfway vector (6.4) and the exact OpenGL 1.x fixed-function
//! lighting equation (GL 2.1 §2.14.1), evaluated at one surface point.
//!
//! The three reflection models differ in a handful of places, and each difference is a field of
//! [`LightingModel`] rather than an accident of code: which specular term ([`Specular`]), whether
//! a light's own ambient term is attenuated and cut by the spot cone, whether specular needs
//! n·l > 0, whether the result is clamped per evaluation. [`LightingModel::lecture_phong`],
//! [`LightingModel::lecture_blinn`] and [`LightingModel::opengl`] are the presets.
//!
//! **Invariant:** this crate knows nothing of pixels, triangles, rays or files. The rasterizer,
//! the GL state machine and the ray tracer all call [`illuminate`]; that is why their images can
//! be compared.
//!
//! ```
//! use illum_lighting::{illuminate, Light, LightingModel, Material, Viewer};
//! use illum_core::{Color, Vec3};
//! // A distant white light straight above a surface facing up, seen from above.
//! let light = Light::distant(Vec3::Y, Color::WHITE);
//! let material = Material { k_a: Color::BLACK, k_s: Color::BLACK, ..Material::default() };
//! let model = LightingModel { ambient: Color::BLACK, ..LightingModel::lecture_phong() };
//! let viewer = Viewer::at(Vec3::new(0.0, 5.0, 0.0));
//! let c = illuminate(Vec3::ZERO, Vec3::Y, &material, &[light], &model, &viewer);
//! // Only the diffuse term: k_d L_d (l·n) = 0.8 · 1 · 1.
//! assert!((c.r - 0.8).abs() < 1e-6);
//! ```

mod batch;
mod lanes;
mod light;
mod material;
mod model;

pub use batch::{DistantLighting, LANES};
pub use lanes::{LaneLighting, Vec3Lanes};
pub use light::{Attenuation, Incidence, Light, LightKind, Spot};
pub use material::{ColorMaterial, Material};
pub use model::{
    LightTerms, LightingModel, PreparedLight, Specular, Terms, Viewer, illuminate, illuminate_parts,
    illuminate_parts_prepared, illuminate_prepared, illuminate_terms, prepare_lights,
};
