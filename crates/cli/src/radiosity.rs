//! `illum radiosity` and `illum render --shading radiosity`: solve a scene's diffuse
//! interreflection once (illum-radiosity), save the view-independent solution, or render it.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, Result};
use illum_radiosity::{RadiosityOptions, Solution, Solver};
use illum_scene::{Progress, Scene};

/// Elements the mesh is cut into when `--elements` is not given.
pub const DEFAULT_ELEMENTS: usize = 2000;

/// The options for `scene` with about `elements` elements before refinement and `solver`.
fn options(scene: &Scene, elements: Option<usize>, solver: Option<Solver>) -> RadiosityOptions {
    let mut options = RadiosityOptions::for_scene(scene, elements.unwrap_or(DEFAULT_ELEMENTS));
    if let Some(solver) = solver {
        options.solve.solver = solver;
    }
    options
}

/// Solves `scene` with about `elements` elements before refinement.
pub fn solve(
    scene: &Scene,
    elements: Option<usize>,
    solver: Option<Solver>,
    progress: &dyn Progress,
) -> Result<Solution> {
    Ok(illum_radiosity::solve(scene, &options(scene, elements, solver), progress)?)
}

/// Raised by Ctrl-C (SIGINT), SIGTERM or SIGHUP during `illum radiosity`: the solver stops
/// after its current step and the partial solution is written (progressive refinement's
/// ambient term keeps it displayable).
static STOP: AtomicBool = AtomicBool::new(false);

/// Makes interrupts raise [`STOP`] instead of ending the process.
pub fn install_stop() -> Result<()> {
    ctrlc::set_handler(|| STOP.store(true, Ordering::SeqCst)).context("cannot install the interrupt handler")
}

/// Solves like [`solve`], stopping early when interrupted; the flag tells whether it was.
pub fn solve_interruptible(
    scene: &Scene,
    elements: Option<usize>,
    solver: Option<Solver>,
    progress: &dyn Progress,
) -> Result<(Solution, bool)> {
    let options = options(scene, elements, solver);
    match illum_radiosity::solve_until(scene, &options, progress, &STOP) {
        Ok(solution) => Ok((solution, STOP.load(Ordering::SeqCst))),
        // Stopped before there was anything to write: an interrupt all the same (status 130).
        Err(e @ illum_radiosity::RadiosityError::Interrupted { .. }) => {
            eprintln!("illum: interrupted: {e}; nothing was written");
            std::process::exit(crate::signals::INTERRUPTED)
        }
        Err(e) => Err(e.into()),
    }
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
