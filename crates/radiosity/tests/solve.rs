//! The solvers: a closed box of uniform reflectance and emission converges to B = E / (1 − ρ)
//! with every solver and form-factor method; bad input gives errors, never a panic or NaN;
//! progress and the stop flag behave as documented; refinement finds a shadow's boundary.

mod common;

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use common::{box_walls, diffuse, quad, scene_of};
use illum_core::{Color, Mesh, Vec3};
use illum_radiosity::{
    FormFactorMethod, MeshOptions, RadiosityError, RadiosityOptions, RayCast, RefineOptions, SolveOptions, SolveSteps,
    Solver, solve, solve_elements, solve_until,
};
use illum_scene::{NoProgress, Progress, Scene};
use proptest::prelude::*;

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

fn closed_box(rho: f32, e: f32) -> Scene {
    let walls = box_walls(Vec3::ZERO, v(1.0, 0.6, 0.8));
    scene_of(walls.into_iter().map(|m| (m, diffuse(rho, e))).collect(), v(0.5, 0.3, 0.4))
}

fn options(solver: Solver, method: FormFactorMethod, tolerance: f32) -> RadiosityOptions {
    RadiosityOptions {
        mesh: MeshOptions { patch_size: 0.3, element_size: 0.15, ..MeshOptions::default() },
        form_factors: method,
        solve: SolveOptions { solver, tolerance, ..SolveOptions::default() },
        refine: None,
    }
}

#[test]
fn a_closed_box_converges_to_e_over_one_minus_rho() {
    let (rho, e) = (0.5, 0.3);
    let exact = e / (1.0 - rho);
    let scene = closed_box(rho, e);
    for method in [FormFactorMethod::Hemicube { resolution: 64 }, FormFactorMethod::RayCast(RayCast::POLYGON)] {
        for solver in Solver::ALL {
            let solved =
                solve_elements(&scene, &options(solver, method, 1e-4), &NoProgress, &AtomicBool::new(false)).unwrap();
            assert!(solved.solution.converged);
            let (mut worst, mut sum, mut area) = (0f32, 0f64, 0f64);
            for el in 0..solved.mesh.elements.len() {
                let b = solved.solution.display_radiosity(&solved.mesh, el);
                worst = worst.max((b.g / exact - 1.0).abs());
                sum += f64::from(b.g * solved.mesh.elements[el].area);
                area += f64::from(solved.mesh.elements[el].area);
            }
            let mean = (sum / area) as f32;
            assert!((mean / exact - 1.0).abs() < 0.005, "{solver:?} {method:?}: mean {mean}, not {exact}");
            // Shooting with a hemicube (Cohen et al. 1988) takes F from the shooter's centre to
            // each element as the patch's: it conserves power (so the mean is right) but
            // misplaces it where patches are large for their distance, as here (0.3 patches in
            // a 1 × 0.6 × 0.8 box): measured 10.5 % at the worst element. Gathering and
            // ray-cast shooting integrate over the source patch: within 0.5 %.
            let hemicube_shooting = solver == Solver::Progressive && method != FormFactorMethod::default();
            let allowed = if hemicube_shooting { 0.12 } else { 0.005 };
            assert!(worst < allowed, "{solver:?} {method:?}: an element is {worst} off {exact}");
            let display = solved.to_solution();
            assert!(display.mesh.radiosity.iter().all(|c| (c.r / exact - 1.0).abs() < allowed));
        }
    }
}

#[test]
fn a_furnace_box_is_solved_within_the_error_bound_the_tolerance_promises() {
    // Every wall emits 1 and reflects 0.8: B = 1 / (1 − 0.8) = 5 everywhere, of which 4 is
    // reflected. A solve stops once its error bound over the largest reflected radiosity (full
    // solvers: ∞-norm) or over the reflected power (progressive: area-weighted) is at most the
    // tolerance τ, so every element (full) or the mean (progressive) is within 4τ of 5; the
    // exact polygon form factors of this unoccluded box sum to 1 within 1e-4 (measured
    // 4.9991 Gauss–Seidel, 4.9969 Jacobi at τ = 10⁻³; a residual of 1 % stopped at 4.839 and
    // 4.829, issue 21).
    let (rho, e) = (0.8, 1.0);
    let exact = e / (1.0 - rho);
    let scene = closed_box(rho, e);
    for tolerance in [illum_radiosity::solve::DEFAULT_TOLERANCE, 1e-5] {
        let allowed = tolerance * (exact - e) + 1e-4 * exact;
        for solver in Solver::ALL {
            let mut o = options(solver, FormFactorMethod::RayCast(RayCast::POLYGON), tolerance);
            o.solve.ambient = false;
            let solved = solve_elements(&scene, &o, &NoProgress, &AtomicBool::new(false)).unwrap();
            assert!(solved.solution.converged && solved.solution.residual <= tolerance, "{solver:?}");
            let m = &solved.mesh;
            let (mut worst, mut sum, mut area) = (0f32, 0f64, 0f64);
            for el in 0..m.elements.len() {
                let b = solved.solution.display_radiosity(m, el).g;
                worst = worst.max((b - exact).abs());
                sum += f64::from(b * m.elements[el].area);
                area += f64::from(m.elements[el].area);
            }
            let mean = (sum / area) as f32;
            assert!((mean - exact).abs() <= allowed, "{solver:?} at {tolerance}: mean {mean}, not {exact} ± {allowed}");
            if solver != Solver::Progressive {
                assert!(worst <= allowed, "{solver:?} at {tolerance}: an element is {worst} off {exact}");
            }
        }
    }
}

#[test]
fn progressive_refinement_shows_the_answer_at_once_through_its_ambient_term() {
    // Stopped before its first shot, a uniform closed box displays E + ρ·ambient, and Cohen et
    // al.'s ambient term R·ΔB with R = 1/(1 − ρ) is then exactly the missing ρE/(1 − ρ).
    let scene = closed_box(0.5, 0.3);
    let o = options(Solver::Progressive, FormFactorMethod::RayCast(RayCast::POLYGON), 1e-3);
    let solution = solve_until(&scene, &o, &NoProgress, &AtomicBool::new(true)).unwrap();
    assert!(!solution.info.converged);
    assert_eq!(solution.info.iterations, 0);
    assert!(solution.mesh.radiosity.iter().all(|c| (c.b - 0.6).abs() < 1e-5), "{:?}", solution.mesh.radiosity[0]);
    // Without the ambient term only the emission shows.
    let mut o = o;
    o.solve.ambient = false;
    let solution = solve_until(&scene, &o, &NoProgress, &AtomicBool::new(true)).unwrap();
    assert!(solution.mesh.radiosity.iter().all(|c| (c.b - 0.3).abs() < 1e-6));
    // The full solvers have nothing to show before their form factors exist.
    let o = options(Solver::GaussSeidel, FormFactorMethod::RayCast(RayCast::POLYGON), 1e-3);
    let err = solve_until(&scene, &o, &NoProgress, &AtomicBool::new(true)).unwrap_err();
    assert!(matches!(err, RadiosityError::Interrupted { .. }), "{err}");
}

#[derive(Default)]
struct Counting {
    total: AtomicU64,
    done: AtomicU64,
}

impl Progress for Counting {
    fn start(&self, total: u64, _unit: &str) {
        self.total.store(total, Ordering::Relaxed);
        self.done.store(0, Ordering::Relaxed);
    }
    fn advance(&self, n: u64) {
        self.done.fetch_add(n, Ordering::Relaxed);
    }
}

#[test]
fn progress_reaches_its_total_when_the_solve_converges() {
    // An open scene (a floor under a lamp) so that progressive refinement has work to do.
    let floor = quad([v(-1., 0., -1.), v(-1., 0., 1.), v(1., 0., 1.), v(1., 0., -1.)]);
    let lamp = quad([v(-0.3, 1., -0.3), v(0.3, 1., -0.3), v(0.3, 1., 0.3), v(-0.3, 1., 0.3)]);
    let wall = quad([v(-1., 0., -1.), v(1., 0., -1.), v(1., 1., -1.), v(-1., 1., -1.)]);
    let scene =
        scene_of(vec![(floor, diffuse(0.7, 0.0)), (lamp, diffuse(0.0, 5.0)), (wall, diffuse(0.7, 0.0))], v(0., 2., 4.));
    for solver in Solver::ALL {
        let p = Counting::default();
        let o = options(solver, FormFactorMethod::RayCast(RayCast::POLYGON), 1e-3);
        let s = solve(&scene, &o, &p).unwrap();
        assert!(s.info.converged && s.info.residual <= 1e-3, "{solver:?}: {:?}", s.info);
        let (total, done) = (p.total.load(Ordering::Relaxed), p.done.load(Ordering::Relaxed));
        assert!(total > 0 && done == total, "{solver:?}: {done} of {total}");
    }
}

#[test]
fn bad_input_gives_clear_errors() {
    // No emitter.
    let scene = closed_box(0.5, 0.0);
    let o = options(Solver::GaussSeidel, FormFactorMethod::default(), 0.01);
    let err = solve(&scene, &o, &NoProgress).unwrap_err().to_string();
    assert!(err.starts_with("the scene has no emitting surface"), "{err}");
    // ρ = 1 in a closed box would never converge: an error naming the material, unless clamped.
    let scene = closed_box(1.0, 0.3);
    let err = solve(&scene, &o, &NoProgress).unwrap_err().to_string();
    assert!(err.contains("material `m0` (object `o0`): k_d red = 1"), "{err}");
    let mut clamped = o;
    clamped.mesh.clamp_reflectance = Some(0.9);
    clamped.solve.tolerance = 1e-4;
    let s = solve(&scene, &clamped, &NoProgress).unwrap();
    assert!(
        s.mesh.radiosity.iter().all(|c| (c.r / 3.0 - 1.0).abs() < 0.02),
        "B = 0.3 / 0.1: {:?}",
        s.mesh.radiosity[0]
    );
    // Options out of range.
    for bad in [
        RadiosityOptions { solve: SolveOptions { tolerance: 0.0, ..o.solve }, ..o },
        RadiosityOptions { solve: SolveOptions { tolerance: f32::NAN, ..o.solve }, ..o },
        RadiosityOptions { form_factors: FormFactorMethod::Hemicube { resolution: 33 }, ..o },
        RadiosityOptions { form_factors: FormFactorMethod::RayCast(RayCast { max_cells: 0, ..RayCast::POLYGON }), ..o },
        RadiosityOptions { refine: Some(RefineOptions { threshold: -1.0, ..RefineOptions::default() }), ..o },
    ] {
        let err = solve(&closed_box(0.5, 0.3), &bad, &NoProgress).unwrap_err();
        assert!(matches!(err, RadiosityError::BadOption { .. }), "{err}");
    }
}

#[test]
fn zero_area_and_non_planar_input_solves_without_nan() {
    // A closed box, plus a zero-area triangle and a bent quad (0.3 out of plane) inside it.
    let mut objects: Vec<(Mesh, _)> =
        box_walls(Vec3::ZERO, v(1.0, 1.0, 1.0)).into_iter().map(|m| (m, diffuse(0.6, 0.2))).collect();
    let sliver = Mesh {
        positions: vec![v(0.2, 0.5, 0.5), v(0.4, 0.5, 0.5), v(0.6, 0.5, 0.5)],
        normals: vec![Vec3::Y; 3],
        colors: None,
        triangles: vec![[0, 1, 2]],
    };
    let bent = Mesh {
        positions: vec![v(0.3, 0.2, 0.3), v(0.7, 0.2, 0.3), v(0.7, 0.5, 0.7), v(0.3, 0.2, 0.7)],
        normals: vec![Vec3::Y; 4],
        colors: None,
        triangles: vec![[0, 2, 1], [0, 3, 2]],
    };
    objects.push((sliver, diffuse(0.5, 0.0)));
    objects.push((bent, diffuse(0.5, 0.0)));
    let scene = scene_of(objects, v(0.5, 0.5, 0.9));
    for solver in Solver::ALL {
        let solved = solve_elements(
            &scene,
            &options(solver, FormFactorMethod::default(), 0.01),
            &NoProgress,
            &AtomicBool::new(false),
        )
        .unwrap();
        assert_eq!(solved.mesh.stats.n_degenerate, 1);
        assert_eq!(solved.mesh.stats.n_nonplanar_pairs, 1);
        let s = solved.to_solution();
        assert!(s.mesh.radiosity.iter().all(|c| c.is_finite() && c.r >= 0.0), "{solver:?}");
    }
}

#[test]
fn refinement_splits_elements_along_a_shadow_boundary() {
    // A small lamp over a floor with a blocker between them: the blocker's shadow is a dark
    // disc-like region in the middle of the floor, ringed by a penumbra.
    let floor = quad([v(-2., 0., -2.), v(-2., 0., 2.), v(2., 0., 2.), v(2., 0., -2.)]);
    let lamp = quad([v(-0.2, 2., -0.2), v(0.2, 2., -0.2), v(0.2, 2., 0.2), v(-0.2, 2., 0.2)]);
    let blocker = quad([v(-0.4, 1., -0.4), v(-0.4, 1., 0.4), v(0.4, 1., 0.4), v(0.4, 1., -0.4)]);
    let scene = scene_of(
        vec![(floor, diffuse(0.5, 0.0)), (lamp, diffuse(0.0, 10.0)), (blocker, diffuse(0.5, 0.0))],
        v(0., 5., 5.),
    );
    let mut o = options(Solver::GaussSeidel, FormFactorMethod::default(), 0.01);
    o.mesh = MeshOptions { patch_size: 1.0, element_size: 0.25, ..MeshOptions::default() };
    o.refine = Some(RefineOptions::default());
    let solved = solve_elements(&scene, &o, &NoProgress, &AtomicBool::new(false)).unwrap();
    assert!(solved.n_split > 0);
    // The umbra's edge lies about 0.8 from the centre (the blocker's shadow from the lamp's
    // centre): refined floor elements are near it, the floor's far corners are not refined.
    let floor_elements = (0..solved.mesh.elements.len()).filter(|&e| solved.mesh.element_surface(e).object == 0);
    for e in floor_elements {
        let el = &solved.mesh.elements[e];
        let r = el.center.x.abs().max(el.center.z.abs());
        if el.level > 0 {
            assert!(r > 0.3 && r < 1.6, "refined element at {:?}", el.center);
        }
        if r > 1.75 {
            assert_eq!(el.level, 0, "corner element at {:?}", el.center);
        }
    }
    // And everything is finite and non-negative.
    assert!(solved.solution.element_radiosity.iter().all(|c: &Color| c.is_finite() && c.r.min(c.g).min(c.b) >= 0.0));
}

#[test]
fn a_solve_in_steps_ends_at_the_one_shot_solution_bit_for_bit() {
    // The shadow scene of the test above, refined: progressive refinement one shot a step
    // shows a brighter floor as it goes and ends where `solve` does; a full solver takes one step.
    let floor = quad([v(-2., 0., -2.), v(-2., 0., 2.), v(2., 0., 2.), v(2., 0., -2.)]);
    let lamp = quad([v(-0.2, 2., -0.2), v(0.2, 2., -0.2), v(0.2, 2., 0.2), v(-0.2, 2., 0.2)]);
    let blocker = quad([v(-0.4, 1., -0.4), v(-0.4, 1., 0.4), v(0.4, 1., 0.4), v(0.4, 1., -0.4)]);
    let scene = scene_of(
        vec![(floor, diffuse(0.5, 0.0)), (lamp, diffuse(0.0, 10.0)), (blocker, diffuse(0.5, 0.0))],
        v(0., 5., 5.),
    );
    let total = |s: &illum_radiosity::Solution| s.mesh.radiosity.iter().map(|c| f64::from(c.r)).sum::<f64>();
    for solver in [Solver::Progressive, Solver::GaussSeidel] {
        let mut o = options(solver, FormFactorMethod::default(), 0.01);
        o.mesh = MeshOptions { patch_size: 1.0, element_size: 0.25, ..MeshOptions::default() };
        o.refine = Some(RefineOptions::default());
        o.solve.ambient = false; // so that the partial solutions only grow
        let once = solve(&scene, &o, &NoProgress).unwrap();
        let mut steps = SolveSteps::new(&scene, &o).unwrap();
        let mut n_steps = 0;
        let mut last = total(&steps.solution());
        while !steps.step(std::time::Duration::ZERO).unwrap() {
            n_steps += 1;
            let now = total(&steps.solution());
            assert!(now >= last, "{solver:?} step {n_steps}: {now} < {last}");
            last = now;
        }
        let stepped = steps.solution();
        assert_eq!(stepped.mesh, once.mesh, "{solver:?}");
        assert_eq!(stepped.info, once.info, "{solver:?}");
        if solver == Solver::Progressive {
            assert_eq!(n_steps as u32, once.info.iterations, "one shot a step, then the refining step");
            assert!(n_steps >= 2);
        } else {
            assert_eq!(n_steps, 0, "a full solver finishes in its first step");
        }
        assert!(steps.step(std::time::Duration::ZERO).unwrap(), "done stays done");
    }
    let mut o = options(Solver::Progressive, FormFactorMethod::default(), 0.01);
    o.solve.tolerance = 2.0;
    assert!(SolveSteps::new(&scene, &o).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    /// Random quads (some tiny, some degenerate, some crossing each other) under a lamp:
    /// whatever the solver, the result is finite and non-negative or a clear error.
    #[test]
    fn random_scenes_never_panic_or_give_nan(
        quads in proptest::collection::vec(
            (proptest::array::uniform3(-1.0f32..1.0), proptest::array::uniform3(-1.0f32..1.0), 0.0f32..0.9),
            1..6,
        ),
        solver in 0usize..3,
    ) {
        let lamp = quad([v(-0.3, 2., -0.3), v(0.3, 2., -0.3), v(0.3, 2., 0.3), v(-0.3, 2., 0.3)]);
        let mut objects = vec![(lamp, diffuse(0.0, 3.0))];
        for (c, d, rho) in quads {
            let (c, d) = (Vec3::from_array(c), Vec3::from_array(d));
            // A quad spanned by d and a perpendicular of it (zero when d is zero).
            let e = d.cross(Vec3::Y).normalize_or_zero() * d.length();
            objects.push((quad([c - d - e, c + d - e, c + d + e, c - d + e]), diffuse(rho, 0.0)));
        }
        let scene = scene_of(objects, v(0., 1., 4.));
        let mut o = options(Solver::ALL[solver], FormFactorMethod::default(), 0.01);
        o.mesh = MeshOptions { patch_size: 0.5, element_size: 0.25, ..MeshOptions::default() };
        o.refine = Some(RefineOptions::default());
        match solve(&scene, &o, &NoProgress) {
            Ok(s) => prop_assert!(s.mesh.radiosity.iter().all(|c| c.is_finite() && c.r.min(c.g).min(c.b) >= 0.0)),
            Err(e) => prop_assert!(matches!(e, RadiosityError::NoSurfaces { .. }), "{e}"),
        }
    }
}

/// proptest's case of `random_scenes_never_panic_or_give_nan` that progressive refinement's
/// near-field pass once failed: two crossing quads, one black, under the lamp.
#[test]
fn crossing_quads_under_a_lamp_stay_finite_and_non_negative() {
    let lamp = quad([v(-0.3, 2., -0.3), v(0.3, 2., -0.3), v(0.3, 2., 0.3), v(-0.3, 2., 0.3)]);
    let mut objects = vec![(lamp, diffuse(0.0, 3.0))];
    for (c, d, rho) in [
        (v(0.0, 0.0, 0.0), v(0.0, -0.897_969_5, 0.895_65), 0.0),
        (v(0.570_237_5, 0.0, -0.596_688_5), v(0.0, 0.856_490_25, 0.320_610_58), 0.446_953_1),
    ] {
        let e = d.cross(Vec3::Y).normalize_or_zero() * d.length();
        objects.push((quad([c - d - e, c + d - e, c + d + e, c - d + e]), diffuse(rho, 0.0)));
    }
    let scene = scene_of(objects, v(0., 1., 4.));
    for solver in Solver::ALL {
        let mut o = options(solver, FormFactorMethod::default(), 0.01);
        o.mesh = MeshOptions { patch_size: 0.5, element_size: 0.25, ..MeshOptions::default() };
        o.refine = Some(RefineOptions::default());
        let s = solve(&scene, &o, &NoProgress).expect("a solution");
        let bad: Vec<_> =
            s.mesh.radiosity.iter().filter(|c| !(c.is_finite() && c.r.min(c.g).min(c.b) >= 0.0)).collect();
        assert!(
            bad.is_empty(),
            "{solver:?}: {} of {} vertices: {:?}",
            bad.len(),
            s.mesh.radiosity.len(),
            &bad[..bad.len().min(4)]
        );
    }
}
