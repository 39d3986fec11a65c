//! illum-radiosity: the diffuse global illumination of lecture 6.10, B_i = E_i + ρ_i Σ_j F_ij B_j
//! (Goral, Torrance, Greenberg and Battaile 1984), solved once for a scene and displayed from
//! any camera.
//!
//! **Design.** [`mesh`] cuts every surface into *patches*, the unknowns of the linear system,
//! and each patch into *elements*, the receivers (Cohen, Greenberg, Immel and Brock 1986). Form
//! factors F (element → patch) come from [`formfactor`]: the hemicube of Cohen and Greenberg 1985
//! ([`hemicube`], patch or element ids rendered as an item buffer by illum's rasterizer) or
//! ray-cast point-to-area form factors through illum-accel's BVH ([`raycast`], Wallace, Elmquist
//! and Haines 1989). [`mod@solve`] iterates the patch system by Jacobi or Gauss–Seidel and lets each
//! element gather from it, or shoots unshot power patch by patch (progressive refinement, Cohen,
//! Chen, Wallace and Greenberg 1988) without storing any matrix. [`refine`] splits elements where
//! radiosity changes fast and computes only their form factors. [`display`] averages element
//! radiosities to the vertices and triangulates around T-vertices; the result is a
//! [`Solution`], view-independent, which [`solution`] encodes as a small binary file (written
//! by the command line, atomically) and [`SolutionRenderer`] draws through the rasterizer with
//! Gouraud interpolation.
//! [`HybridRenderer`] is the two-pass method: the solution for the diffuse part, ray tracing
//! (illum-raytrace's geometry and optics) for mirror reflection, refraction and highlights.
//!
//! Radiosities are in radiance units (radiosity / π), so a surface displays as its B and an
//! emitter as its material's `emission`, as in the rasterizer. Sources are emissive materials
//! only (`emission`, MTL `Ke`); the scene's point, spot and distant lights belong to the local
//! model and are ignored here (a scene file may carry them as the rasterizer's stand-in for its
//! area lights). ρ is the material's k_d; k_s, mirror and transmission are not diffuse and play
//! no part (the hybrid of radiosity and ray tracing adds them). Surfaces are one-sided: only
//! the front (counter-clockwise) side reflects and emits, the back is an occluder.
//!
//! ```
//! use illum_radiosity::{RadiosityOptions, solve};
//! use illum_scene::{NoProgress, load_str};
//!
//! // A 2 × 2 floor of reflectance 0.5 under an emitting square of radiance 1 at height 1,
//! // facing it, that reflects nothing.
//! let toml = r#"
//! [material.floor]
//! k_d = 0.5
//! [material.lamp]
//! k_d = 0
//! emission = 1
//! [[object]]
//! shape = "plane"
//! material = "floor"
//! [[object]]
//! shape = "plane"
//! material = "lamp"
//! translate = [0, 1, 0]
//! rotate = { axis = [1, 0, 0], angle = 180 }
//! "#;
//! let (scene, _) = load_str(toml, "two_squares.toml", None).unwrap();
//! let solution = solve(&scene, &RadiosityOptions::for_scene(&scene, 400), &NoProgress).unwrap();
//! assert!(solution.info.converged);
//! // At the floor's centre B = ρ E F, with F = 0.5541 from the centre of a square of
//! // half-width 1 to a coaxial one at distance 1 (Howell's catalogue, C-11).
//! let m = &solution.mesh;
//! let centre = (0..m.positions.len()).min_by(|&a, &b| m.positions[a].length().total_cmp(&m.positions[b].length())).unwrap();
//! assert!((m.radiosity[centre].r - 0.5 * 0.5541).abs() < 0.01, "{:?}", m.radiosity[centre]);
//! ```

pub mod display;
mod error;
pub mod formfactor;
pub mod hemicube;
mod hybrid;
pub mod mesh;
pub mod raycast;
pub mod refine;
mod render;
pub mod solution;
pub mod solve;
#[cfg(test)]
pub(crate) mod testutil;

use std::sync::atomic::AtomicBool;

pub use display::DisplayMesh;
pub use error::RadiosityError;
pub use formfactor::{FormFactorMethod, FormFactors};
pub use hybrid::HybridRenderer;
pub use mesh::{MAX_ELEMENTS, MeshOptions, RadiosityMesh, min_elements};
pub use raycast::{PointToArea, RayCast};
pub use refine::RefineOptions;
pub use render::SolutionRenderer;
pub use solution::{Solution, SolutionInfo};
pub use solve::{ElementSolution, Shooting, SolveOptions, Solver};

use illum_core::Color;
use illum_scene::{Progress, Scene};

/// Everything a solve needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadiosityOptions {
    /// Patch and element sizes.
    pub mesh: MeshOptions,
    /// Hemicube or ray casting.
    pub form_factors: FormFactorMethod,
    /// Solver, tolerance, iteration limit.
    pub solve: SolveOptions,
    /// Adaptive element subdivision after the solve, or none.
    pub refine: Option<RefineOptions>,
}

impl RadiosityOptions {
    /// Defaults for `scene` at about `n_elements` elements before refinement
    /// ([`MeshOptions::for_scene`]): ray-cast form factors with the exact polygon estimator,
    /// Gauss–Seidel to a relative error of at most 0.1 % ([`solve::DEFAULT_TOLERANCE`]),
    /// refinement of two levels at threshold 0.5.
    #[must_use]
    pub fn for_scene(scene: &Scene, n_elements: usize) -> RadiosityOptions {
        RadiosityOptions::with_mesh(MeshOptions::for_scene(scene, n_elements))
    }

    /// The defaults of [`RadiosityOptions::for_scene`] with the mesh options `mesh` (from
    /// [`MeshOptions::for_scene_counted`], say).
    #[must_use]
    pub fn with_mesh(mesh: MeshOptions) -> RadiosityOptions {
        RadiosityOptions {
            mesh,
            form_factors: FormFactorMethod::default(),
            solve: SolveOptions::default(),
            refine: Some(RefineOptions::default()),
        }
    }
}

/// A solved mesh: its elements' radiosities before they are turned into a display mesh.
#[derive(Clone, Debug)]
pub struct Solved {
    /// The mesh, refined.
    pub mesh: RadiosityMesh,
    /// Element and patch radiosities.
    pub solution: ElementSolution,
    /// Elements split by refinement.
    pub n_split: usize,
}

impl Solved {
    /// The view-independent solution: element radiosities (with the ambient term of a partial
    /// progressive solution) averaged to the vertices.
    #[must_use]
    pub fn to_solution(&self) -> Solution {
        view_independent(&self.mesh, &self.solution)
    }
}

/// `solution` of `mesh` averaged to the vertices, with its summary.
fn view_independent(mesh: &RadiosityMesh, solution: &ElementSolution) -> Solution {
    let values: Vec<_> = (0..mesh.elements.len()).map(|e| solution.display_radiosity(mesh, e)).collect();
    Solution {
        mesh: display::display_mesh(mesh, &values),
        info: SolutionInfo {
            solver: solution.solver,
            n_patches: mesh.patches.len() as u32,
            n_elements: mesh.elements.len() as u32,
            iterations: solution.iterations,
            residual: solution.residual,
            converged: solution.converged,
        },
    }
}

/// A solve in steps, for a front end that shows the solution while it converges (the lab's
/// Web Worker). With the progressive solver each [`SolveSteps::step`] shoots for about the time
/// it is given, and [`SolveSteps::solution`] is the partial solution with its ambient term;
/// the step after convergence refines (as one step). The full solvers take one step. Stepped
/// to the end the solution is [`solve`](fn@solve)'s bit for bit: the same shots in the same order, however
/// they are grouped into steps.
#[derive(Debug)]
pub struct SolveSteps {
    mesh: RadiosityMesh,
    ff: FormFactors,
    options: RadiosityOptions,
    shooting: Option<Shooting>,
    /// The refined solution, once done.
    done: Option<ElementSolution>,
}

impl SolveSteps {
    /// Meshes `scene` and prepares its form factors; nothing is solved yet.
    ///
    /// # Errors
    /// As [`solve_elements`].
    pub fn new(scene: &Scene, options: &RadiosityOptions) -> Result<SolveSteps, RadiosityError> {
        options.solve.check()?;
        if let Some(r) = &options.refine {
            r.check()?;
        }
        let mesh = RadiosityMesh::from_scene(scene, &options.mesh)?;
        if !mesh.has_emitter() {
            return Err(RadiosityError::NoEmitter);
        }
        let ff = FormFactors::new(&mesh, options.form_factors)?;
        let shooting = match options.solve.solver {
            Solver::Progressive => Some(Shooting::new(&mesh, &options.solve)?),
            Solver::Jacobi | Solver::GaussSeidel => None,
        };
        Ok(SolveSteps { mesh, ff, options: *options, shooting, done: None })
    }

    /// Shoots until `budget` has passed (at least one shot) or the solve has converged; once it
    /// has, refines and finishes (the full solvers do everything in their first step). True
    /// once done.
    ///
    /// # Errors
    /// As [`solve_elements`] (a non-finite result).
    pub fn step(&mut self, budget: std::time::Duration) -> Result<bool, RadiosityError> {
        if self.done.is_some() {
            return Ok(true);
        }
        if let Some(shooting) = &mut self.shooting
            && !shooting.converged_or_spent()
        {
            let start = illum_core::clock::Instant::now();
            loop {
                shooting.shoot(&self.mesh, &self.ff);
                if shooting.converged_or_spent() || start.elapsed() >= budget {
                    return Ok(false);
                }
            }
        }
        let mut solution = match &self.shooting {
            Some(shooting) => {
                let solution = shooting.finish(&self.mesh, &self.ff, &AtomicBool::new(false));
                if let Some(e) = solution.element_radiosity.iter().position(|c| !c.is_finite()) {
                    return Err(RadiosityError::NotFinite { solver: Solver::Progressive.name(), element: e });
                }
                solution
            }
            None => solve::solve_mesh(
                &self.mesh,
                &self.ff,
                &self.options.solve,
                &illum_scene::NoProgress,
                &AtomicBool::new(false),
            )?,
        };
        if let Some(r) = &self.options.refine {
            refine::refine(
                &mut self.mesh,
                &self.ff,
                &mut solution,
                r,
                self.options.solve.near_field,
                &illum_scene::NoProgress,
            );
        }
        self.done = Some(solution);
        Ok(true)
    }

    /// Shots so far (progressive), or the solver's iterations once done.
    #[must_use]
    pub fn iterations(&self) -> u32 {
        match (&self.done, &self.shooting) {
            (Some(d), _) => d.iterations,
            (None, Some(s)) => s.iterations(),
            (None, None) => 0,
        }
    }

    /// The view-independent solution so far: the final one once done, before that the shots'
    /// partial one (a full solver has none before its step: emission only).
    #[must_use]
    pub fn solution(&self) -> Solution {
        match (&self.done, &self.shooting) {
            (Some(d), _) => view_independent(&self.mesh, d),
            (None, Some(s)) => view_independent(&self.mesh, &s.solution(&self.mesh)),
            (None, None) => {
                let emission: Vec<Color> =
                    (0..self.mesh.elements.len()).map(|e| self.mesh.element_surface(e).emission).collect();
                let n_p = self.mesh.patches.len();
                let none = ElementSolution {
                    element_radiosity: emission,
                    patch_radiosity: vec![Color::BLACK; n_p],
                    ambient: Color::BLACK,
                    solver: self.options.solve.solver,
                    iterations: 0,
                    residual: f32::INFINITY,
                    converged: false,
                    form_factors: 0,
                    form_factor_seconds: 0.0,
                    solve_seconds: 0.0,
                };
                view_independent(&self.mesh, &none)
            }
        }
    }
}

/// Meshes, solves and refines `scene`, stopping early with the current solution when `stop` is
/// raised (progressive refinement, or between the full solvers' sweeps).
///
/// # Errors
/// Meshing errors (bad options, reflectance ≥ 1, nothing to mesh, too many elements),
/// [`RadiosityError::NoEmitter`], or an interruption before any solution existed.
pub fn solve_elements(
    scene: &Scene,
    options: &RadiosityOptions,
    progress: &dyn Progress,
    stop: &AtomicBool,
) -> Result<Solved, RadiosityError> {
    options.solve.check()?;
    if let Some(r) = &options.refine {
        r.check()?;
    }
    let mut mesh = RadiosityMesh::from_scene(scene, &options.mesh)?;
    if !mesh.has_emitter() {
        return Err(RadiosityError::NoEmitter);
    }
    let ff = FormFactors::new(&mesh, options.form_factors)?;
    let mut solution = solve::solve_mesh(&mesh, &ff, &options.solve, progress, stop)?;
    let mut n_split = 0;
    if let Some(r) = &options.refine
        && !stop.load(std::sync::atomic::Ordering::Relaxed)
    {
        n_split = refine::refine_until(&mut mesh, &ff, &mut solution, r, options.solve.near_field, progress, stop);
    }
    Ok(Solved { mesh, solution, n_split })
}

/// Solves `scene` into a view-independent [`Solution`].
///
/// # Errors
/// As [`solve_elements`].
pub fn solve(scene: &Scene, options: &RadiosityOptions, progress: &dyn Progress) -> Result<Solution, RadiosityError> {
    solve_until(scene, options, progress, &AtomicBool::new(false))
}

/// [`solve()`], stopping early with the current solution when `stop` is raised (an interrupted
/// run can still write what it has; its [`SolutionInfo::converged`] is false).
///
/// # Errors
/// As [`solve_elements`].
pub fn solve_until(
    scene: &Scene,
    options: &RadiosityOptions,
    progress: &dyn Progress,
    stop: &AtomicBool,
) -> Result<Solution, RadiosityError> {
    Ok(solve_elements(scene, options, progress, stop)?.to_solution())
}
