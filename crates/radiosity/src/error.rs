//! Why a radiosity solution could not be computed, saved or loaded.

use std::path::PathBuf;

/// Errors of meshing, solving and solution files. Scene problems name the object or material;
/// file problems name the file and the byte offset.
#[derive(Debug, thiserror::Error)]
pub enum RadiosityError {
    /// Nothing emits light: radiosity's sources are emissive surfaces (a material's `emission`,
    /// MTL `Ke`); point, spot and distant lights belong to the local model.
    #[error(
        "the scene has no emitting surface: radiosity needs a material with `emission` > 0 on some object \
         (point, spot and distant lights are not radiosity sources)"
    )]
    NoEmitter,
    /// A reflectance of 1 or more would let a closed scene gain energy on every bounce, so the
    /// iteration B = E + ρFB would not converge.
    #[error(
        "material `{material}` (object `{object}`): k_d {channel} = {value} but radiosity needs reflectance \
         ρ < 1 in every channel; lower k_d below 1 in the scene or in its MTL file (Kd)"
    )]
    ReflectanceNotBelowOne {
        /// The material's name.
        material: String,
        /// The first object using it.
        object: String,
        /// `red`, `green` or `blue`.
        channel: &'static str,
        /// The offending value.
        value: f32,
    },
    /// Every triangle of the scene has zero area (or there are none): there is nothing to mesh.
    #[error("the scene has no surface of non-zero area to mesh ({n_degenerate} degenerate triangles dropped)")]
    NoSurfaces {
        /// How many zero-area triangles were dropped.
        n_degenerate: usize,
    },
    /// An option is outside its range.
    #[error("radiosity option `{name}` = {value}: {expected}")]
    BadOption {
        /// The option.
        name: &'static str,
        /// Its value, as text.
        value: String,
        /// The allowed range.
        expected: &'static str,
    },
    /// The mesh would exceed [`crate::MAX_ELEMENTS`] elements.
    #[error(
        "meshing would make {n} elements, more than the limit of {limit}; ask for fewer (larger) patches and \
         elements, or use a model with fewer triangles"
    )]
    TooManyElements {
        /// Elements requested.
        n: u64,
        /// The limit.
        limit: usize,
    },
    /// The iteration produced a value that is not finite (a bug, reported rather than drawn).
    #[error("the {solver} solver produced a non-finite radiosity at element {element}")]
    NotFinite {
        /// Which solver.
        solver: &'static str,
        /// The element.
        element: usize,
    },
    /// The solve was stopped before it had any solution to return.
    #[error("the radiosity solve was interrupted before a solution existed ({stage})")]
    Interrupted {
        /// Where it was stopped.
        stage: &'static str,
    },
    /// A solution file could not be read or written.
    #[error("cannot {action} {}", .path.display())]
    Io {
        /// `read` or `write`.
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// A solution file is malformed.
    #[error("{}: byte {offset}: {message}", .path.display())]
    BadSolution {
        /// The file (or the name given for an in-memory buffer).
        path: PathBuf,
        /// Where in the file.
        offset: u64,
        /// What is wrong.
        message: String,
    },
}
