//! Solving the radiosity system B_i = E_i + ρ_i Σ_j F_ij B_j (Goral, Torrance, Greenberg and
//! Battaile 1984; lecture 6.10) on the mesh's patches, with the elements gathering from them
//! (Cohen et al. 1986).
//!
//! B and E are in radiance units (W·sr⁻¹·m⁻², the radiosity divided by π), so that a surface
//! displays as its B and an emitter as its material's `emission`, as in the rasterizer. Three
//! solvers:
//!
//! - **Jacobi** and **Gauss–Seidel** on the full system: every element's row F_ep is computed
//!   and kept (sparse), the patch system (F_pq the average of its elements' rows,
//!   [`crate::formfactor::patch_rows`]) is iterated from B = E until its residual
//!   ‖E + ρFB − B‖ / ‖B‖ (area-weighted 1-norms over patches and channels) is at most the
//!   tolerance, then each element gathers B_e = E_e + ρ_e Σ_p F_ep B_p. Memory grows with
//!   elements × patches.
//! - **Progressive refinement** (Cohen, Chen, Wallace and Greenberg 1988, "A Progressive
//!   Refinement Approach to Fast Radiosity Image Generation"): the patch with the most unshot
//!   power A_p ΔB_p shoots it to every element (one column of form factors, never stored), each
//!   element's gain adds to its patch's unshot radiosity, until the unshot power is at most the
//!   tolerance times the emitted power. Partial solutions are displayed with the paper's
//!   ambient term: ambient = R Σ_p A_p ΔB_p / Σ_p A_p with R = 1 / (1 − ρ_avg) and ρ_avg the
//!   area-weighted mean reflectance, each element showing B_e + ρ_e · ambient.
//!
//! **Near field.** Gathering from a patch's average radiosity is what makes substructuring
//! cheap, and it is accurate where the patch is far; next to it (a floor under the face of a
//! block, one wall at another's edge) the element sees a part of the patch much darker or
//! brighter than its average. So, with ray-cast form factors, a final gather replaces each link
//! to a patch whose centre lies within two of its radii by links to that patch's elements,
//! with their gathered radiosities (one Jacobi step at element level; a two-level version of
//! the hierarchy of Hanrahan, Salzman and Aupperle 1991), for patches of at most
//! [`MAX_NEAR_ELEMENTS`] elements.
//!
//! Both report through [`illum_scene::Progress`]: the full solvers count element rows, the
//! progressive one the way to the tolerance on a log scale (1000 units: ln r / ln tolerance),
//! since the unshot power falls about geometrically. All three stop early, with the current
//! solution, when the stop flag is raised between iterations.

use illum_core::clock::Instant;
use std::sync::atomic::{AtomicBool, Ordering};

use illum_core::Color;
use illum_scene::Progress;
use rayon::prelude::*;

use crate::error::RadiosityError;
use crate::formfactor::{FormFactors, Row, patch_rows};
use crate::mesh::RadiosityMesh;

/// Which solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Solver {
    /// Jacobi iteration on the full patch system.
    Jacobi,
    /// Gauss–Seidel iteration on the full patch system.
    GaussSeidel,
    /// Progressive refinement (shooting), without storing the matrix.
    Progressive,
}

impl Solver {
    /// Every solver.
    pub const ALL: [Solver; 3] = [Solver::Jacobi, Solver::GaussSeidel, Solver::Progressive];

    /// The name on the command line and in solution files.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Solver::Jacobi => "jacobi",
            Solver::GaussSeidel => "gauss-seidel",
            Solver::Progressive => "progressive",
        }
    }

    /// The solver of that name.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Solver> {
        Solver::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// How to solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveOptions {
    /// The solver.
    pub solver: Solver,
    /// Stop at this residual (see the module documentation for each solver's), in (0, 1).
    pub tolerance: f32,
    /// Stop after this many iterations (sweeps, or shots) at most, converged or not.
    pub max_iterations: u32,
    /// Progressive refinement: add Cohen et al.'s ambient term to the displayed radiosities.
    pub ambient: bool,
    /// Full solvers with ray casting: gather from the elements of nearby patches instead of
    /// their averages (see the module documentation).
    pub near_field: bool,
}

impl Default for SolveOptions {
    fn default() -> SolveOptions {
        SolveOptions {
            solver: Solver::GaussSeidel,
            tolerance: 0.01,
            max_iterations: 100_000,
            ambient: true,
            near_field: true,
        }
    }
}

impl SolveOptions {
    pub(crate) fn check(&self) -> Result<(), RadiosityError> {
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(RadiosityError::BadOption {
                name: "tolerance",
                value: self.tolerance.to_string(),
                expected: "a residual in (0, 1)",
            });
        }
        Ok(())
    }
}

/// The radiosities of a mesh's elements and patches, and how they were reached.
#[derive(Clone, Debug, PartialEq)]
pub struct ElementSolution {
    /// B of each element (radiance units), without the ambient term.
    pub element_radiosity: Vec<Color>,
    /// B of each patch.
    pub patch_radiosity: Vec<Color>,
    /// The ambient term (progressive refinement; black otherwise).
    pub ambient: Color,
    /// The solver.
    pub solver: Solver,
    /// Sweeps (Jacobi, Gauss–Seidel) or shots (progressive) made.
    pub iterations: u32,
    /// The residual reached.
    pub residual: f32,
    /// Whether it reached the tolerance.
    pub converged: bool,
    /// Element–patch form factors evaluated.
    pub form_factors: u64,
    /// Seconds spent computing form factors.
    pub form_factor_seconds: f64,
    /// Seconds spent iterating.
    pub solve_seconds: f64,
}

impl ElementSolution {
    /// What element `e` displays: B_e + ρ_e · ambient.
    #[must_use]
    pub fn display_radiosity(&self, mesh: &RadiosityMesh, e: usize) -> Color {
        self.element_radiosity[e] + mesh.element_surface(e).rho * self.ambient
    }
}

fn l1(c: Color) -> f64 {
    f64::from(c.r.abs()) + f64::from(c.g.abs()) + f64::from(c.b.abs())
}

/// B_e = E_e + ρ_e Σ_p F_ep B_p.
pub(crate) fn gather(mesh: &RadiosityMesh, e: usize, row: &Row, patch_radiosity: &[Color]) -> Color {
    let s = mesh.element_surface(e);
    let sum: Color = row.iter().map(|&(p, f)| patch_radiosity[p as usize] * f).sum();
    s.emission + s.rho * sum
}

/// The near-field gather links to the elements of patches of at most this many elements; a
/// patch of more keeps its one link, so that the pass costs at most this many form factors per
/// near patch (with far more elements than patches, patches should be made smaller instead).
pub const MAX_NEAR_ELEMENTS: usize = 64;

/// Whether element `e` should link to the elements of patch `q` rather than to the patch.
fn is_near(mesh: &RadiosityMesh, e: usize, q: usize) -> bool {
    let p = &mesh.patches[q];
    mesh.elements[e].patch as usize != q && (mesh.elements[e].center - p.center).length() < 2.0 * p.radius
}

/// The near-field gather of `elements` (whose rows are `rows[k]` for `elements[k]`, or
/// `rows[e]` when `elements` is every element): links to near patches go to their elements'
/// radiosities `values`, the rest to the patches' `patch_radiosity`. Returns the new values of
/// `elements`, in order; without element links (the hemicube) the plain gather.
///
/// Once `stop` is raised, the elements not yet done keep their plain gather (`values`), so that
/// an interrupt leaves a whole solution without the near-field correction of the rest.
pub(crate) fn near_field(
    mesh: &RadiosityMesh,
    ff: &FormFactors,
    elements: &[usize],
    rows: &[Row],
    values: &[Color],
    patch_radiosity: &[Color],
    stop: &AtomicBool,
) -> Vec<Color> {
    let mut elements_of = vec![Vec::new(); mesh.patches.len()];
    for (e, el) in mesh.elements.iter().enumerate() {
        elements_of[el.patch as usize].push(e);
    }
    elements
        .par_iter()
        .zip(rows.par_iter())
        .map(|(&e, row)| {
            if stop.load(Ordering::Relaxed) {
                return values[e];
            }
            let s = mesh.element_surface(e);
            let mut sum = Color::BLACK;
            for &(q, f) in row {
                let q = q as usize;
                let n = elements_of[q].len();
                let links = (n > 1 && n <= MAX_NEAR_ELEMENTS && is_near(mesh, e, q))
                    .then(|| ff.element_links(mesh, e, q, &elements_of[q]))
                    .flatten();
                match links {
                    Some(links) => {
                        for (&t, &g) in elements_of[q].iter().zip(&links) {
                            sum += values[t] * g;
                        }
                    }
                    None => sum += patch_radiosity[q] * f,
                }
            }
            s.emission + s.rho * sum
        })
        .collect()
}

/// Solves `mesh` with `ff`, stopping early (with what it has) when `stop` is raised.
///
/// # Errors
/// [`RadiosityError::NoEmitter`] if nothing emits, a bad tolerance, a non-finite result, or
/// [`RadiosityError::Interrupted`] if stopped while the full solvers' form factors were being
/// computed (there is no solution yet then).
pub fn solve_mesh(
    mesh: &RadiosityMesh,
    ff: &FormFactors,
    options: &SolveOptions,
    progress: &dyn Progress,
    stop: &AtomicBool,
) -> Result<ElementSolution, RadiosityError> {
    options.check()?;
    let emitted: f64 =
        mesh.patches.iter().map(|p| f64::from(p.area) * l1(mesh.surfaces[p.surface as usize].emission)).sum();
    if emitted <= 0.0 {
        return Err(RadiosityError::NoEmitter);
    }
    let solution = match options.solver {
        Solver::Jacobi | Solver::GaussSeidel => solve_full(mesh, ff, options, progress, stop)?,
        Solver::Progressive => solve_progressive(mesh, ff, options, emitted, progress, stop),
    };
    if let Some(e) = solution.element_radiosity.iter().position(|c| !c.is_finite()) {
        return Err(RadiosityError::NotFinite { solver: options.solver.name(), element: e });
    }
    Ok(solution)
}

fn solve_full(
    mesh: &RadiosityMesh,
    ff: &FormFactors,
    options: &SolveOptions,
    progress: &dyn Progress,
    stop: &AtomicBool,
) -> Result<ElementSolution, RadiosityError> {
    let (n_e, n_p) = (mesh.elements.len(), mesh.patches.len());
    let start = Instant::now();
    progress.start(n_e as u64, "element rows");
    let all: Vec<usize> = (0..n_e).collect();
    let Some(rows) = ff.rows_until(mesh, &all, progress, stop) else {
        return Err(RadiosityError::Interrupted { stage: "computing form factors" });
    };
    let patch_rows = patch_rows(mesh, &rows);
    let form_factor_seconds = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let emission: Vec<Color> = (0..n_p).map(|p| mesh.patch_surface(p).emission).collect();
    let rho: Vec<Color> = (0..n_p).map(|p| mesh.patch_surface(p).rho).collect();
    let area: Vec<f64> = mesh.patches.iter().map(|p| f64::from(p.area)).collect();
    let gathered = |p: usize, b: &[Color]| -> Color {
        let sum: Color = patch_rows[p].iter().map(|&(q, f)| b[q as usize] * f).sum();
        emission[p] + rho[p] * sum
    };
    let residual_of = |b: &[Color]| -> f32 {
        let (num, den) = (0..n_p)
            .into_par_iter()
            .map(|p| {
                let r = gathered(p, b) + b[p] * -1.0;
                (area[p] * l1(r), area[p] * l1(b[p]))
            })
            .reduce(|| (0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
        if den > 0.0 { (num / den) as f32 } else { 0.0 }
    };
    let mut b = emission.clone();
    let mut residual = residual_of(&b);
    let mut iterations = 0;
    while residual > options.tolerance && iterations < options.max_iterations && !stop.load(Ordering::Relaxed) {
        match options.solver {
            Solver::Jacobi => b = (0..n_p).into_par_iter().map(|p| gathered(p, &b)).collect(),
            _ => {
                for p in 0..n_p {
                    let v = gathered(p, &b);
                    b[p] = v;
                }
            }
        }
        iterations += 1;
        residual = residual_of(&b);
    }
    let mut element_radiosity: Vec<Color> = (0..n_e).into_par_iter().map(|e| gather(mesh, e, &rows[e], &b)).collect();
    if options.near_field {
        let all: Vec<usize> = (0..n_e).collect();
        let refined = near_field(mesh, ff, &all, &rows, &element_radiosity, &b, stop);
        element_radiosity = refined;
    }
    Ok(ElementSolution {
        element_radiosity,
        patch_radiosity: b,
        ambient: Color::BLACK,
        solver: options.solver,
        iterations,
        residual,
        converged: residual <= options.tolerance,
        form_factors: (n_e * n_p) as u64,
        form_factor_seconds,
        solve_seconds: start.elapsed().as_secs_f64(),
    })
}

fn solve_progressive(
    mesh: &RadiosityMesh,
    ff: &FormFactors,
    options: &SolveOptions,
    emitted: f64,
    progress: &dyn Progress,
    stop: &AtomicBool,
) -> ElementSolution {
    const STEPS: u64 = 1000;
    let mut shooting = Shooting::start(mesh, options, emitted);
    progress.start(STEPS, "‰ of the way to the residual (log scale)");
    let mut reported = 0;
    while !shooting.converged_or_spent() && !stop.load(Ordering::Relaxed) {
        if !shooting.shoot_until(mesh, ff, stop) {
            break;
        }
        let done = ((f64::from(shooting.residual).ln() / f64::from(options.tolerance).ln()).clamp(0.0, 1.0)
            * STEPS as f64) as u64;
        if done > reported {
            progress.advance(done - reported);
            reported = done;
        }
    }
    shooting.solution(mesh)
}

/// Progressive refinement one shot at a time (see the module documentation), for a front end
/// that shows the solution while it converges: [`solve_mesh`] with [`Solver::Progressive`]
/// makes exactly these shots, so stepping a `Shooting` to the end gives its solution bit for
/// bit, however the shots are grouped.
#[derive(Clone, Debug)]
pub struct Shooting {
    options: SolveOptions,
    emitted: f64,
    element: Vec<Color>,
    patch: Vec<Color>,
    unshot: Vec<Color>,
    rho_e: Vec<Color>,
    iterations: u32,
    residual: f32,
    form_factor_seconds: f64,
    start: Instant,
}

impl Shooting {
    /// Starts shooting on `mesh` from B = E, with `options`' tolerance, iteration limit and
    /// ambient term (its solver is taken to be progressive).
    ///
    /// # Errors
    /// A bad tolerance, or [`RadiosityError::NoEmitter`].
    pub fn new(mesh: &RadiosityMesh, options: &SolveOptions) -> Result<Shooting, RadiosityError> {
        options.check()?;
        let emitted: f64 =
            mesh.patches.iter().map(|p| f64::from(p.area) * l1(mesh.surfaces[p.surface as usize].emission)).sum();
        if emitted <= 0.0 {
            return Err(RadiosityError::NoEmitter);
        }
        Ok(Shooting::start(mesh, options, emitted))
    }

    fn start(mesh: &RadiosityMesh, options: &SolveOptions, emitted: f64) -> Shooting {
        let (n_e, n_p) = (mesh.elements.len(), mesh.patches.len());
        let element: Vec<Color> = (0..n_e).map(|e| mesh.element_surface(e).emission).collect();
        let patch: Vec<Color> = (0..n_p).map(|p| mesh.patch_surface(p).emission).collect();
        let unshot = patch.clone();
        let rho_e: Vec<Color> = (0..n_e).map(|e| mesh.element_surface(e).rho).collect();
        let mut shooting = Shooting {
            options: SolveOptions { solver: Solver::Progressive, ..*options },
            emitted,
            element,
            patch,
            unshot,
            rho_e,
            iterations: 0,
            residual: 0.0,
            form_factor_seconds: 0.0,
            start: Instant::now(),
        };
        shooting.residual = shooting.residual_now(mesh);
        shooting
    }

    fn residual_now(&self, mesh: &RadiosityMesh) -> f32 {
        let power: f64 = mesh.patches.iter().zip(&self.unshot).map(|(p, &u)| f64::from(p.area) * l1(u)).sum();
        (power / self.emitted) as f32
    }

    /// Whether the unshot power is down to the tolerance or the iteration limit is reached.
    #[must_use]
    pub fn converged_or_spent(&self) -> bool {
        self.residual <= self.options.tolerance || self.iterations >= self.options.max_iterations
    }

    /// Shots made so far.
    #[must_use]
    pub fn iterations(&self) -> u32 {
        self.iterations
    }

    /// The unshot power over the emitted power.
    #[must_use]
    pub fn residual(&self) -> f32 {
        self.residual
    }

    /// The patch with the most unshot power shoots it to every element (`ff` for `mesh`, the
    /// mesh it was started on). Shoots even when converged; see [`Shooting::converged_or_spent`].
    pub fn shoot(&mut self, mesh: &RadiosityMesh, ff: &FormFactors) {
        self.shoot_until(mesh, ff, &AtomicBool::new(false));
    }

    /// [`Shooting::shoot`], given up before the shot changes anything once `stop` is raised
    /// (while its column of form factors is computed); true if the shot was made.
    pub fn shoot_until(&mut self, mesh: &RadiosityMesh, ff: &FormFactors, stop: &AtomicBool) -> bool {
        let unshot = &mut self.unshot;
        let s = (0..mesh.patches.len())
            .max_by(|&i, &j| {
                let w = |k: usize| f64::from(mesh.patches[k].area) * l1(unshot[k]);
                w(i).total_cmp(&w(j))
            })
            .expect("a mesh has patches");
        let t = Instant::now();
        let column = ff.column_until(mesh, s, stop);
        self.form_factor_seconds += t.elapsed().as_secs_f64();
        let Some(column) = column else { return false };
        let shot = unshot[s];
        unshot[s] = Color::BLACK;
        for (e, &f) in column.iter().enumerate() {
            if f > 0.0 {
                let gain = self.rho_e[e] * shot * f;
                self.element[e] += gain;
                let el = &mesh.elements[e];
                let share = gain * (el.area / mesh.patches[el.patch as usize].area);
                unshot[el.patch as usize] += share;
                self.patch[el.patch as usize] += share;
            }
        }
        self.iterations += 1;
        self.residual = self.residual_now(mesh);
        true
    }

    /// The solution so far, with the ambient term if the options ask for it.
    #[must_use]
    pub fn solution(&self, mesh: &RadiosityMesh) -> ElementSolution {
        let n_p = mesh.patches.len();
        let ambient = if self.options.ambient {
            let total_area: f64 = mesh.patches.iter().map(|p| f64::from(p.area)).sum();
            let mean = |f: &dyn Fn(usize) -> Color| {
                let s = (0..n_p).fold([0f64; 3], |acc, p| {
                    let c = f(p).to_array();
                    let a = f64::from(mesh.patches[p].area);
                    [acc[0] + a * f64::from(c[0]), acc[1] + a * f64::from(c[1]), acc[2] + a * f64::from(c[2])]
                });
                s.map(|v| v / total_area)
            };
            let rho_avg = mean(&|p| mesh.patch_surface(p).rho);
            let unshot_avg = mean(&|p| self.unshot[p]);
            Color::new(
                (unshot_avg[0] / (1.0 - rho_avg[0])) as f32,
                (unshot_avg[1] / (1.0 - rho_avg[1])) as f32,
                (unshot_avg[2] / (1.0 - rho_avg[2])) as f32,
            )
        } else {
            Color::BLACK
        };
        let solve_seconds = self.start.elapsed().as_secs_f64() - self.form_factor_seconds;
        ElementSolution {
            element_radiosity: self.element.clone(),
            patch_radiosity: self.patch.clone(),
            ambient,
            solver: Solver::Progressive,
            iterations: self.iterations,
            residual: self.residual,
            converged: self.residual <= self.options.tolerance,
            form_factors: u64::from(self.iterations) * mesh.elements.len() as u64,
            form_factor_seconds: self.form_factor_seconds,
            solve_seconds,
        }
    }
}
