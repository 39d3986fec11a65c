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
//!   [`crate::formfactor::patch_rows`]) is iterated from B = E until the bound on its error
//!   (the a-posteriori bound of a contraction, [`error_bound`]: ‖B* − B_k‖∞ ≤ q / (1 − q) ·
//!   ‖B_k − B_(k−1)‖∞ with q the largest row sum of ρF, at most ρ_max), over the largest
//!   reflected radiosity B − E, is at most the tolerance in every channel; then each element
//!   gathers B_e = E_e + ρ_e Σ_p F_ep B_p (whose error is at most the patches'). Memory grows
//!   with elements × patches. (A residual ‖E + ρFB − B‖ is not an error: it leaves one of
//!   about ρ/(1 − ρ) times itself, 4× in a furnace of ρ = 0.8, issue 21.)
//! - **Progressive refinement** (Cohen, Chen, Wallace and Greenberg 1988, "A Progressive
//!   Refinement Approach to Fast Radiosity Image Generation"): the patch with the most unshot
//!   power A_p ΔB_p shoots it to every element (one column of form factors, never stored), each
//!   element's gain adds to its patch's unshot radiosity, until the bound on the power still
//!   missing, U ρ_max / (1 − ρ_max) with U the unshot power Σ_p A_p ΔB_p, is at most the
//!   tolerance times the reflected power Σ_p A_p (B_p − E_p) in every channel (the same bound,
//!   in area-weighted 1-norms: shooting power Φ reflects at most ρ_max Φ). Partial solutions
//!   are displayed with the paper's ambient term: ambient = R Σ_p A_p ΔB_p / Σ_p A_p with
//!   R = 1 / (1 − ρ_avg) and ρ_avg the area-weighted mean reflectance, each element showing
//!   B_e + ρ_e · ambient. It spreads the missing light evenly, so it over-brightens what sees
//!   little of it (the Cornell box's short block's front face by 18 % at a 1 % unshot power,
//!   issue 21): a converged solution has no ambient term, its error being the bound's.
//!
//! **Near field.** Gathering from a patch's average radiosity is what makes substructuring
//! cheap, and it is accurate where the patch is far; next to it (a floor under the face of a
//! block, one wall at another's edge) the element sees a part of the patch much darker or
//! brighter than its average. So, with ray-cast form factors, a final gather replaces each link
//! to a patch whose centre lies within two of its radii by links to that patch's elements,
//! with their gathered radiosities (one Jacobi step at element level; a two-level version of
//! the hierarchy of Hanrahan, Salzman and Aupperle 1991), for patches of at most
//! [`MAX_NEAR_ELEMENTS`] elements. Shooting makes the same mistake (a patch shoots its
//! average), and once it ends gets the same step as a correction ([`Shooting::finish`]):
//! without it the Cornell box's short block's side and front faces came out 10 % below and
//! 7 % above the full solution at any tolerance (issue 21).
//!
//! Both report through [`illum_scene::Progress`]: the full solvers count element rows, the
//! progressive one the way to the tolerance on a log scale (1000 units: ln r / ln tolerance,
//! r its error bound), since the unshot power falls about geometrically. All three stop early,
//! with the current solution, when the stop flag is raised between iterations.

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

/// The default tolerance: a relative error of at most 0.1 % (of the largest reflected
/// radiosity, full solvers; of the reflected power, progressive refinement).
pub const DEFAULT_TOLERANCE: f32 = 1e-3;

/// How to solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveOptions {
    /// The solver.
    pub solver: Solver,
    /// Stop once the bound on the relative error is at most this (see the module documentation
    /// for each solver's), in (0, 1).
    pub tolerance: f32,
    /// Stop after this many iterations (sweeps, or shots) at most, converged or not.
    pub max_iterations: u32,
    /// Progressive refinement: add Cohen et al.'s ambient term to the displayed radiosities of
    /// a partial solution.
    pub ambient: bool,
    /// With ray casting: gather from the elements of nearby patches instead of their averages,
    /// or correct the shots of progressive refinement alike (see the module documentation).
    pub near_field: bool,
}

impl Default for SolveOptions {
    fn default() -> SolveOptions {
        SolveOptions {
            solver: Solver::GaussSeidel,
            tolerance: DEFAULT_TOLERANCE,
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
                expected: "a relative error in (0, 1)",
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
    /// The bound on the relative error reached (see the module documentation).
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
    let elements_of = mesh.elements_by_patch();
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

/// Progressive refinement's near-field pass (see the module documentation). Every shot from a
/// near patch q reached element `e` as if q were uniform at its average B_q; with the links
/// g_et to q's elements t, the full solvers' near-field gather ρ_e Σ_t g_et B_t in place of
/// ρ_e F_eq B_q is, with F_eq ≈ Σ_t g_et, the correction B_e += ρ_e Σ_t g_et (B_t − B_q),
/// which needs no stored row (and is zero where q is uniform, whatever the links' sum). Returns
/// the new element values `values`; once `stop` is raised the rest keep theirs. Without
/// element links (the hemicube) the values unchanged. A difference of sums can round below
/// zero where an element receives almost nothing (−10⁻²² was seen next to a black quad); a
/// radiosity is never negative, so each channel is clamped at zero.
pub(crate) fn near_field_shot(
    mesh: &RadiosityMesh,
    ff: &FormFactors,
    values: &[Color],
    patch_radiosity: &[Color],
    stop: &AtomicBool,
) -> Vec<Color> {
    let elements_of = mesh.elements_by_patch();
    (0..mesh.elements.len())
        .into_par_iter()
        .map(|e| {
            if stop.load(Ordering::Relaxed) {
                return values[e];
            }
            let mut sum = Color::BLACK;
            for (q, targets) in elements_of.iter().enumerate() {
                let n = targets.len();
                if !(n > 1 && n <= MAX_NEAR_ELEMENTS && is_near(mesh, e, q)) {
                    continue;
                }
                let Some(links) = ff.element_links(mesh, e, q, targets) else { continue };
                for (&t, &g) in targets.iter().zip(&links) {
                    sum += (values[t] + patch_radiosity[q] * -1.0) * g;
                }
            }
            let b = values[e] + mesh.element_surface(e).rho * sum;
            // `if` rather than `max`, which would turn a NaN into 0 and hide it from the checks.
            let clamp = |c: f32| if c < 0.0 { 0.0 } else { c };
            Color::new(clamp(b.r), clamp(b.g), clamp(b.b))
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
        Solver::Progressive => solve_progressive(mesh, ff, options, progress, stop),
    };
    if let Some(e) = solution.element_radiosity.iter().position(|c| !c.is_finite()) {
        return Err(RadiosityError::NotFinite { solver: options.solver.name(), element: e });
    }
    Ok(solution)
}

/// The a-posteriori error bound of a contraction: if one step of the iteration x ↦ T x
/// contracts the ∞-norm by q < 1 (‖T x − T y‖ ≤ q ‖x − y‖), the fixed point x* satisfies
/// ‖x* − x_k‖ ≤ q / (1 − q) · ‖x_k − x_(k−1)‖ (Banach's fixed-point theorem, the a-posteriori
/// estimate; Kreyszig 1978, *Introductory Functional Analysis with Applications*, Theorem
/// 5.1-3 and (5.1-7)), per channel, `step` being ‖x_k − x_(k−1)‖∞; infinite where q ≥ 1.
///
/// For B = E + M B with M = ρF ≥ 0 and every row sum of M at most q: a **Jacobi** sweep
/// contracts by q at once (|(M e)_i| ≤ Σ_j m_ij ‖e‖). A **Gauss–Seidel** sweep does too, by
/// induction over the rows in the order they are updated: the new error of row i is
/// Σ_(j<i) m_ij e'_j + Σ_(j≥i) m_ij e_j, at most q max(‖e'‖ over the rows before i, ‖e‖) ≤ q ‖e‖.
/// Since Σ_q F_pq ≤ 1 (the patch sees at most its whole hemisphere), q ≤ ρ_max.
#[must_use]
pub fn error_bound(q: f32, step: f32) -> f32 {
    if q < 1.0 { q / (1.0 - q) * step } else { f32::INFINITY }
}

/// ‖a − b‖∞ per channel.
fn max_abs_difference(a: &[Color], b: &[Color]) -> Color {
    a.iter().zip(b).fold(Color::BLACK, |m, (&x, &y)| {
        let d = x + y * -1.0;
        Color::new(m.r.max(d.r.abs()), m.g.max(d.g.abs()), m.b.max(d.b.abs()))
    })
}

/// The full solvers' stopping measure: per channel, [`error_bound`] of the last sweep over the
/// largest reflected radiosity B − E of the patches (the part the solve computes: the
/// emission is exact), the worst channel. A channel that reflects nothing (q = 0, or all of
/// B − E zero after a sweep that changed nothing) has no error.
fn relative_error_bound(q: Color, step: Color, b: &[Color], emission: &[Color]) -> f32 {
    let reflected = max_abs_difference(b, emission);
    let channel = |q: f32, step: f32, size: f32| {
        let bound = if step == 0.0 { 0.0 } else { error_bound(q, step) };
        if bound == 0.0 {
            0.0
        } else if size > 0.0 {
            bound / size
        } else {
            f32::INFINITY
        }
    };
    channel(q.r, step.r, reflected.r).max(channel(q.g, step.g, reflected.g)).max(channel(q.b, step.b, reflected.b))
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
    let gathered = |p: usize, b: &[Color]| -> Color {
        let sum: Color = patch_rows[p].iter().map(|&(q, f)| b[q as usize] * f).sum();
        emission[p] + rho[p] * sum
    };
    // The iteration's contraction factor per channel: the largest row sum of ρF (see
    // [`error_bound`]).
    let q = (0..n_p)
        .map(|p| rho[p] * patch_rows[p].iter().map(|&(_, f)| f).sum::<f32>())
        .fold(Color::BLACK, |a, c| Color::new(a.r.max(c.r), a.g.max(c.g), a.b.max(c.b)));
    let mut b = emission.clone();
    let mut residual = f32::INFINITY;
    let mut iterations = 0;
    while residual > options.tolerance && iterations < options.max_iterations && !stop.load(Ordering::Relaxed) {
        let step = match options.solver {
            Solver::Jacobi => {
                let next: Vec<Color> = (0..n_p).into_par_iter().map(|p| gathered(p, &b)).collect();
                let step = max_abs_difference(&next, &b);
                b = next;
                step
            }
            _ => {
                let mut step = Color::BLACK;
                for p in 0..n_p {
                    let v = gathered(p, &b);
                    let d = v + b[p] * -1.0;
                    step = Color::new(step.r.max(d.r.abs()), step.g.max(d.g.abs()), step.b.max(d.b.abs()));
                    b[p] = v;
                }
                step
            }
        };
        iterations += 1;
        residual = relative_error_bound(q, step, &b, &emission);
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
    progress: &dyn Progress,
    stop: &AtomicBool,
) -> ElementSolution {
    const STEPS: u64 = 1000;
    let mut shooting = Shooting::start(mesh, options);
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
    shooting.finish(mesh, ff, stop)
}

/// Progressive refinement one shot at a time (see the module documentation), for a front end
/// that shows the solution while it converges: [`solve_mesh`] with [`Solver::Progressive`]
/// makes exactly these shots, so stepping a `Shooting` to the end gives its solution bit for
/// bit, however the shots are grouped.
#[derive(Clone, Debug)]
pub struct Shooting {
    options: SolveOptions,
    element: Vec<Color>,
    patch: Vec<Color>,
    unshot: Vec<Color>,
    rho_e: Vec<Color>,
    /// The largest patch reflectance per channel: the contraction factor of shooting.
    rho_max: Color,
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
        Ok(Shooting::start(mesh, options))
    }

    fn start(mesh: &RadiosityMesh, options: &SolveOptions) -> Shooting {
        let (n_e, n_p) = (mesh.elements.len(), mesh.patches.len());
        let element: Vec<Color> = (0..n_e).map(|e| mesh.element_surface(e).emission).collect();
        let patch: Vec<Color> = (0..n_p).map(|p| mesh.patch_surface(p).emission).collect();
        let unshot = patch.clone();
        let rho_e: Vec<Color> = (0..n_e).map(|e| mesh.element_surface(e).rho).collect();
        let rho_max = (0..n_p)
            .map(|p| mesh.patch_surface(p).rho)
            .fold(Color::BLACK, |a, c| Color::new(a.r.max(c.r), a.g.max(c.g), a.b.max(c.b)));
        let mut shooting = Shooting {
            options: SolveOptions { solver: Solver::Progressive, ..*options },
            element,
            patch,
            unshot,
            rho_e,
            rho_max,
            iterations: 0,
            residual: 0.0,
            form_factor_seconds: 0.0,
            start: Instant::now(),
        };
        shooting.residual = shooting.residual_now(mesh);
        shooting
    }

    /// The stopping measure: per channel, the bound on the power still missing, U q / (1 − q)
    /// with U the unshot power Σ_p A_p ΔB_p and q = ρ_max (each shot of power Φ is reflected
    /// as at most ρ_max Φ, the form factors from a patch summing to at most 1, so the shots to
    /// come add at most U (q + q² + …)), over the reflected power Σ_p A_p (B_p − E_p) found so
    /// far (which only grows, so the ratio bounds the relative error of the final reflected
    /// power); the worst channel. Infinite before anything was reflected.
    fn residual_now(&self, mesh: &RadiosityMesh) -> f32 {
        let (mut unshot, mut reflected) = ([0f64; 3], [0f64; 3]);
        for (p, (u, b)) in mesh.patches.iter().zip(self.unshot.iter().zip(&self.patch)) {
            let (a, e) = (f64::from(p.area), mesh.surfaces[p.surface as usize].emission.to_array());
            let (u, b) = (u.to_array(), b.to_array());
            for k in 0..3 {
                unshot[k] += a * f64::from(u[k]);
                reflected[k] += a * f64::from(b[k] - e[k]);
            }
        }
        let q = self.rho_max.to_array();
        (0..3)
            .map(|k| {
                let bound = if unshot[k] > 0.0 { f64::from(error_bound(q[k], 1.0)) * unshot[k] } else { 0.0 };
                if bound == 0.0 {
                    0.0
                } else if reflected[k] > 0.0 {
                    (bound / reflected[k]) as f32
                } else {
                    f32::INFINITY
                }
            })
            .fold(0.0, f32::max)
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

    /// The bound on the relative error of the reflected power (see the module documentation).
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

    /// The solution once shooting ends: [`Shooting::solution`] with the near-field pass if the
    /// options ask for it (see the module documentation), given up for the elements not yet
    /// done once `stop` is raised.
    #[must_use]
    pub fn finish(&self, mesh: &RadiosityMesh, ff: &FormFactors, stop: &AtomicBool) -> ElementSolution {
        let mut solution = self.solution(mesh);
        if self.options.near_field {
            solution.element_radiosity =
                near_field_shot(mesh, ff, &solution.element_radiosity, &solution.patch_radiosity, stop);
        }
        solution
    }

    /// The solution so far, with the ambient term if the options ask for it and it has not
    /// converged (see the module documentation).
    #[must_use]
    pub fn solution(&self, mesh: &RadiosityMesh) -> ElementSolution {
        let n_p = mesh.patches.len();
        let converged = self.residual <= self.options.tolerance;
        let ambient = if self.options.ambient && !converged {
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
            converged,
            form_factors: u64::from(self.iterations) * mesh.elements.len() as u64,
            form_factor_seconds: self.form_factor_seconds,
            solve_seconds,
        }
    }
}
