//! `illum radiosity` and `illum render --shading radiosity`: solve a scene's diffuse
//! interreflection once (illum-radiosity), save the view-independent solution, or render it.

use std::path::Path;

use anyhow::{Context, Result};
use illum_radiosity::{RadiosityOptions, Solution};
use illum_scene::{Progress, Scene};

/// Elements the mesh is cut into when `--elements` is not given.
pub const DEFAULT_ELEMENTS: usize = 2000;

/// Solves `scene` with about `elements` elements before refinement.
pub fn solve(scene: &Scene, elements: Option<usize>, progress: &dyn Progress) -> Result<Solution> {
    let options = RadiosityOptions::for_scene(scene, elements.unwrap_or(DEFAULT_ELEMENTS));
    Ok(illum_radiosity::solve(scene, &options, progress)?)
}

/// Loads a solution written by `illum radiosity`.
pub fn load(path: &Path) -> Result<Solution> {
    Solution::load(path).with_context(|| format!("cannot use the radiosity solution {}", path.display()))
}

/// One line about a solution, for the summary.
pub fn describe(solution: &Solution) -> String {
    let i = &solution.info;
    format!(
        "{} patches, {} elements, {} iterations, residual {:.2e}{}",
        i.n_patches,
        i.n_elements,
        i.iterations,
        i.residual,
        if i.converged { "" } else { " (not converged)" }
    )
}
