//! The contract between the CLI and the backends.

use illum_core::Image;

use crate::Scene;

/// Reports work done, so that the CLI can show a progress bar. Implementations must be cheap
/// to call from many threads.
pub trait Progress: Sync {
    /// Work of `total` units (named by `unit`, e.g. "rows", "samples") begins.
    fn start(&self, total: u64, unit: &str) {
        let _ = (total, unit);
    }
    /// `n` more units are done.
    fn advance(&self, n: u64) {
        let _ = n;
    }
}

/// A [`Progress`] that reports nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoProgress;

impl Progress for NoProgress {}

/// A backend: turns a validated [`Scene`] into a linear RGB image of `scene.render` size.
///
/// Backends are deterministic: the same scene gives the same image whatever the number of
/// threads in the rayon pool the call runs in.
pub trait Renderer {
    /// Renders `scene`.
    fn render(&self, scene: &Scene, progress: &dyn Progress) -> Image;
}
