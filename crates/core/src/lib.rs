//! illum-core: the vocabulary every other illum crate speaks.
//!
//! Geometry is `glam` (f32); [`Color`] is linear RGB in its own type so that a colour is never
//! mistaken for a direction. [`vectors`] holds the lecture's reflection, halfway and refraction
//! vectors (6.4), [`normals`] the three ways to get a normal (polygon, implicit, parametric) and
//! vertex-normal averaging (6.5), [`mesh`] the indexed triangle mesh all backends consume, and
//! [`shapes`] the lecture's tetrahedron-subdivision sphere (6.6) and other primitives, [`teapot`]
//! Newell's teapot patches, [`lanes`] the lane vector type of every backend's SIMD code, and
//! [`isa`] the run-time choice of its instructions ([`multiversion!`], one function compiled per
//! instruction set).
//!
//! ```
//! use illum_core::{vectors::reflection, Vec3};
//! let n = Vec3::Y;
//! let l = Vec3::new(1.0, 1.0, 0.0).normalize();
//! let r = reflection(l, n);
//! assert!((r - Vec3::new(-1.0, 1.0, 0.0).normalize()).length() < 1e-6);
//! ```

pub mod clock;
pub mod color;
pub mod image;
pub mod isa;
pub mod lanes;
pub mod mesh;
pub mod normals;
pub mod shapes;
pub mod teapot;
pub mod transforms;
pub mod vectors;

pub use color::Color;
pub use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
pub use image::Image;
pub use mesh::Mesh;
