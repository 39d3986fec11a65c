//! Radiosity on the Cornell box (scenes/15_cornell_box.toml) at growing element counts: form
//! factors per second and solve time, and the log-log slope of time against elements.
//!
//! `cargo bench -p illum-radiosity --bench cornell [-- COUNTS… [--solver NAME] [--hemicube RES]
//! [--rounds N]]`, counts of elements before refinement (default 1000 10000 100000), solver
//! `gauss-seidel` (default), `jacobi` or `progressive`, ray-cast form factors unless
//! `--hemicube` gives a resolution. No refinement, so that the element count is the one asked
//! for (grids round it up). Each count runs `--rounds` times (default 3); the table gives the
//! median round. Prints a Markdown table for docs/performance.md.

use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use illum_radiosity::{FormFactorMethod, FormFactors, RadiosityOptions, Solver, solve_elements};
use illum_scene::NoProgress;

struct Round {
    clear: f64,
    elements: usize,
    patches: usize,
    iterations: u32,
    residual: f32,
    form_factors: u64,
    form_factor_seconds: f64,
    total_seconds: f64,
}

fn main() {
    let mut counts = Vec::new();
    let mut solver = Solver::GaussSeidel;
    let mut method = FormFactorMethod::default();
    let mut rounds = 3;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--solver" => solver = args.next().and_then(|s| Solver::from_name(&s)).expect("--solver NAME"),
            "--hemicube" => {
                let resolution = args.next().and_then(|s| s.parse().ok()).expect("--hemicube RESOLUTION");
                method = FormFactorMethod::Hemicube { resolution };
            }
            "--rounds" => rounds = args.next().and_then(|s| s.parse().ok()).expect("--rounds N"),
            "--bench" => {}
            n => counts.push(n.parse::<usize>().unwrap_or_else(|_| panic!("unknown argument `{n}`"))),
        }
    }
    if counts.is_empty() {
        counts = vec![1000, 10_000, 100_000];
    }
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/15_cornell_box.toml");
    let scene = illum_scene::load(&path).expect("the Cornell box loads");
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "solver {}, {:?}, {} threads, tolerance 0.01, load average before: {}",
        solver.name(),
        method,
        rayon::current_num_threads(),
        load.split_whitespace().take(3).collect::<Vec<_>>().join(" ")
    );
    println!();
    println!(
        "| elements asked | elements | patches | clear pairs | iterations | error bound | form factors | form factors/s | form-factor s | total s (median of {rounds}) | total s (best) |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let mut points = Vec::new();
    for &n in &counts {
        let mut options = RadiosityOptions::for_scene(&scene, n);
        options.form_factors = method;
        options.solve.solver = solver;
        options.refine = None;
        let mut results: Vec<Round> = (0..rounds)
            .map(|_| {
                let start = Instant::now();
                let solved = solve_elements(&scene, &options, &NoProgress, &AtomicBool::new(false)).expect("solves");
                let total_seconds = start.elapsed().as_secs_f64();
                let s = &solved.solution;
                let ff = FormFactors::new(&solved.mesh, method).expect("valid method");
                Round {
                    clear: ff.clear_share(solved.mesh.patches.len()),
                    elements: solved.mesh.elements.len(),
                    patches: solved.mesh.patches.len(),
                    iterations: s.iterations,
                    residual: s.residual,
                    form_factors: s.form_factors,
                    form_factor_seconds: s.form_factor_seconds,
                    total_seconds,
                }
            })
            .collect();
        results.sort_by(|a, b| a.total_seconds.total_cmp(&b.total_seconds));
        let best = results[0].total_seconds;
        let r = &results[results.len() / 2];
        println!(
            "| {n} | {} | {} | {:.1} % | {} | {:.4} | {:.3e} | {:.3e} | {:.3} | {:.3} | {:.3} |",
            r.elements,
            r.patches,
            100.0 * r.clear,
            r.iterations,
            r.residual,
            r.form_factors as f64,
            r.form_factors as f64 / r.form_factor_seconds,
            r.form_factor_seconds,
            r.total_seconds,
            best
        );
        points.push(((r.elements as f64).ln(), r.total_seconds.ln()));
    }
    if points.len() >= 2 {
        // Least-squares slope of ln(time) against ln(elements).
        let n = points.len() as f64;
        let (mx, my) = (points.iter().map(|p| p.0).sum::<f64>() / n, points.iter().map(|p| p.1).sum::<f64>() / n);
        let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
        println!();
        println!("log-log slope of total time against elements: {:.2}", sxy / sxx);
    }
}
