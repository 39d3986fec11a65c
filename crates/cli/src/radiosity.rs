//! `illum radiosity` and `illum render --shading radiosity`: solve a scene's diffuse
//! interreflection once (illum-radiosity), save the view-independent solution, or render it.
//! [`Solve`] holds the options of a solve, whichever command gives them.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, Result, bail};
use illum_radiosity::{MAX_ELEMENTS, MeshOptions, RadiosityOptions, Solution, Solver, min_elements};
use illum_scene::{Progress, Scene};

use crate::info::plural;

/// Elements the mesh is cut into when `--elements` is not given.
pub const DEFAULT_ELEMENTS: usize = 2000;

/// The reflectance radiosity gives a k_d channel of 1 (valid in scenes, and common in MTL files
/// as `Kd 1 1 1`): B = E + ρFB converges only for ρ < 1 in a closed scene.
pub const REFLECTANCE_FOR_ONE: f32 = 0.99;

/// Up to this many triangles, a refusal for too many elements counts them exactly.
const EXACT_COUNT_TRIANGLES: usize = 1 << 20;

/// Where `render --shading radiosity|hybrid` gets its solution.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    /// Solved here.
    Solve(Solve),
    /// `--radiosity-solution`: written by `illum radiosity`.
    Saved(PathBuf),
}

/// The options of a solve, from `illum radiosity` or `illum render` (where clap refuses them
/// beside `--radiosity-solution`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Solve {
    /// `--elements`: about how many elements before refinement [default: [`DEFAULT_ELEMENTS`]].
    pub elements: Option<usize>,
    /// `--solver` [default: illum-radiosity's].
    pub solver: Option<Solver>,
    /// `--tolerance` [default: the scene's `[radiosity] tolerance`, else illum-radiosity's].
    pub tolerance: Option<f32>,
}

impl Solve {
    /// `illum radiosity`'s options.
    pub fn of_radiosity(args: &crate::args::RadiosityArgs) -> Solve {
        Solve { elements: args.elements.map(|n| n as usize), solver: args.solver, tolerance: args.tolerance }
    }

    /// `illum render`'s options.
    pub fn of_render(args: &crate::args::RenderArgs) -> Solve {
        Solve { elements: args.elements.map(|n| n as usize), solver: args.solver, tolerance: args.tolerance }
    }
}

/// The options for `scene` with about `solve.elements` elements before refinement,
/// `solve.solver` and `solve.tolerance` (else the scene's `[radiosity] tolerance`, else
/// illum-radiosity's default), checked against the number of elements that will actually be solved: a scene whose
/// triangles alone make more elements than asked for (or than [`MAX_ELEMENTS`]) is refused
/// before any meshing or form factor (they cost about elements × patches), with what to do.
/// Reflectances of 1 become [`REFLECTANCE_FOR_ONE`], with a warning naming the material.
fn options(scene: &Scene, solve: &Solve) -> Result<RadiosityOptions> {
    let Solve { elements, solver, tolerance } = *solve;
    let asked = elements.unwrap_or(DEFAULT_ELEMENTS);
    let what = match elements {
        Some(n) => format!("--elements {n}"),
        None => format!("the default of {DEFAULT_ELEMENTS} (--elements)"),
    };
    let refuse = |at_least: u64| -> Result<()> {
        let fix = if at_least <= MAX_ELEMENTS as u64 {
            format!("pass --elements {at_least} or more (form factors cost about elements × patches), or use")
        } else {
            format!("that is over radiosity's limit of {MAX_ELEMENTS}: use")
        };
        bail!(
            "radiosity: the scene's {} make at least {at_least} elements (every triangle, or pair of triangles \
             forming a quad, is one or more), more than {what}; {fix} a model with fewer triangles",
            plural(scene.n_triangles(), "triangle")
        )
    };
    // A bound that costs nothing first; the exact count (which takes time and memory in
    // proportion to the triangles) where the bound passes, or where it is cheap enough to say
    // exactly how many elements to ask for.
    let at_least = min_elements(scene);
    if at_least > MAX_ELEMENTS as u64 || (at_least > asked as u64 && scene.n_triangles() > EXACT_COUNT_TRIANGLES) {
        refuse(at_least)?;
    }
    let (mut mesh, count) = MeshOptions::for_scene_counted(scene, asked);
    if count > asked as u64 {
        refuse(count)?;
    }
    mesh.clamp_reflectance = Some(REFLECTANCE_FOR_ONE);
    warn_reflectance_one(scene);
    let mut options = RadiosityOptions::with_mesh(mesh);
    if let Some(solver) = solver {
        options.solve.solver = solver;
    }
    if let Some(t) = tolerance.or(scene.render.radiosity_tolerance) {
        options.solve.tolerance = t;
    }
    Ok(options)
}

/// Warns, once per material, of k_d channels of 1 that radiosity takes as
/// [`REFLECTANCE_FOR_ONE`].
fn warn_reflectance_one(scene: &Scene) {
    let mut warned = vec![false; scene.materials.len()];
    for object in &scene.objects {
        let m = &scene.materials[object.material];
        let k_d = m.material.k_d;
        let channels: Vec<&str> =
            [("red", k_d.r), ("green", k_d.g), ("blue", k_d.b)].iter().filter(|c| c.1 >= 1.0).map(|c| c.0).collect();
        if channels.is_empty() || std::mem::replace(&mut warned[object.material], true) {
            continue;
        }
        eprintln!(
            "warning: radiosity: material `{}` (object `{}`) has k_d 1 in {}; the solve needs a reflectance \
             below 1 to converge and uses {REFLECTANCE_FOR_ONE} there",
            m.name,
            object.name,
            channels.join(", ")
        );
    }
}

/// Solves `scene` with the options of `solve`.
pub fn solve(scene: &Scene, solve: &Solve, progress: &dyn Progress) -> Result<Solution> {
    Ok(illum_radiosity::solve(scene, &options(scene, solve)?, progress)?)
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
pub fn solve_interruptible(scene: &Scene, solve: &Solve, progress: &dyn Progress) -> Result<(Solution, bool)> {
    let options = options(scene, solve)?;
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
        "{} patches, {} elements, {} iterations, error bound {:.2e}{}",
        i.n_patches,
        i.n_elements,
        i.iterations,
        i.residual,
        if i.converged { "" } else { " (not converged)" }
    )
}
