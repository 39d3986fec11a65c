//! illum-scene: the one scene model every backend renders.
//!
//! A [`Scene`] is validated on construction by the loaders (`load`), so backends take it as
//! given and do not re-check it. Only this crate reads input files.
//!
//! ```
//! use illum_scene::{Scene, ShadingMode};
//! let scene = Scene::lecture_sphere(3);
//! assert_eq!(scene.n_triangles(), 4 * 4usize.pow(3));
//! assert_eq!(scene.render.shading, ShadingMode::Gouraud);
//! ```

mod camera;
mod error;
mod file;
mod load;
mod model;
pub mod mtl;
pub mod obj;
pub mod patches;
pub mod ply;
mod render;
pub mod triangulate;

pub use camera::{Camera, Projection};
pub use error::{Location, Place, SceneError, Warning};
pub use load::{
    DEFAULT_VIEW_FROM, FileSource, Fs, MAX_COORDINATE, MAX_INPUT_BYTES, MAX_SHININESS, MAX_SPOT_EXPONENT,
    MAX_TRIANGLES, MaterialSource, MemoryFiles, default_view_from, load, load_from, load_from_with_sources, load_str,
    load_with_warnings,
};
pub use model::{
    Analytic, FlatNormal, MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE, NamedMaterial, Object, RenderSettings, Scene, ShadingMode,
};
pub use render::{NoProgress, Progress, Renderer};
