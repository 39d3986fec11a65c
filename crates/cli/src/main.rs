//! `illum`, the command line: `render` a scene to PNG or EXR, make the lecture's shading
//! `sheet`, print a scene's `info`, serve the shading `lab`.
//!
//! `run` follows the data flow of STYLE.md: check the arguments that need no file (size,
//! output format, thread count) so that a typo fails at once, load and validate the scene
//! (`illum_scene::load`), apply the command-line overrides, render in a rayon pool of the
//! requested size, encode the image in memory and write it atomically (`signals::save_image`,
//! whose write an interrupt lets finish), and print a one-line summary on stderr. Every command
//! checks that its outputs can be written before it does any work. `main` prints any
//! error as `error: ` and its chain of causes and exits with status 2; clap's own usage errors
//! exit with 2 as well.

mod args;
mod farm;
mod info;
mod lab;
mod lab_site;
mod merge;
mod progress;
mod radiosity;
mod sheet;
mod signals;
mod stats;

use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::Parser;
use illum_imageio::{Format, Transfer};
use illum_pathtrace::PathTracer;
use illum_raster::Rasterizer;
use illum_raytrace::Whitted;
use illum_scene::{DEFAULT_VIEW_FROM, Renderer, Scene};

use crate::args::{Cli, Command, CommonArgs, GlRunArgs, Method, RadiosityArgs, RenderArgs, SheetArgs, Size};
use crate::info::plural;
use crate::progress::Bar;
use crate::sheet::{Layout, PANELS};

fn main() -> ExitCode {
    let cli = Cli::try_parse().unwrap_or_else(|e| e.exit());
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(2)
        }
    }
}

/// Runs one command.
fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Render(args) => render(&args, cli.quiet),
        Command::Stats(args) => stats(args, cli.quiet),
        Command::Sheet(args) => render_sheet(&args, cli.quiet),
        Command::Info(args) => {
            let scene = load(&args.scene)?;
            print!("{}", info::describe(&scene, &args.scene.display().to_string()));
            Ok(())
        }
        Command::GlRun(args) => gl_run(&args, cli.quiet),
        Command::GlLibdir => {
            println!("{}", illum_gl::tools::lib_dir()?.display());
            Ok(())
        }
        Command::Radiosity(args) => solve_radiosity(&args, cli.quiet),
        Command::Lab(args) => {
            if let Some(dir) = &args.save {
                let (n, bytes) = lab_site::save(dir)?;
                println!(
                    "illum lab: wrote {n} files ({:.1} MB) to {}; any static web server can serve them \
                     (.wasm as application/wasm)",
                    bytes as f64 / 1e6,
                    dir.display()
                );
                return Ok(());
            }
            let (root, what) = match args.root {
                Some(dir) => (lab::Root::Dir(dir.clone()), dir.display().to_string()),
                None => (lab::Root::Memory(lab_site::built_in()?), "the lab built into illum".to_owned()),
            };
            lab::serve(root, args.bind, args.port, |addr| {
                use std::io::Write;
                println!("illum lab: serving {what} at http://{addr}/ (Ctrl-C stops it)");
                let _ = std::io::stdout().flush();
            })
        }
        Command::Merge(args) => merge::merge(&args, cli.quiet),
    }
}

/// `illum gl-run`.
fn gl_run(args: &GlRunArgs, quiet: bool) -> Result<()> {
    let format = check_output(&args.output)?;
    if format != Format::Png {
        bail!("{}: gl-run writes PNG frames only", args.output.display());
    }
    let start = Instant::now();
    let outcome = illum_gl::tools::gl_run(&illum_gl::tools::GlRun {
        program: args.program.clone(),
        output: args.output.clone(),
        size: args.size.map(|s| (s.width, s.height)),
        frame: args.frame,
        cc_args: args.cc_args.clone(),
        program_args: Vec::new(),
        // Streamed, not captured: a program may print hundreds of megabytes (issue 28).
        inherit_stdio: true,
    })?;
    if !quiet {
        eprintln!(
            "ran {}{} in {:.2} s -> {}",
            args.program.display(),
            if outcome.compiled { " (compiled)" } else { "" },
            start.elapsed().as_secs_f64(),
            outcome.output.display()
        );
    }
    Ok(())
}

/// Checks that the image `output` can be written, as far as it can be known before rendering: a
/// known extension and [`check_writable`].
fn check_output(output: &Path) -> Result<Format> {
    let format = Format::from_path(output)?;
    check_writable(output)?;
    Ok(format)
}

/// Checks that a file can be written at `output`: its directory exists and takes a new file,
/// and `output` is not a directory (`illum_imageio::check_writable`).
fn check_writable(output: &Path) -> Result<()> {
    illum_imageio::check_writable(output)?;
    Ok(())
}

/// The rayon pool the renderer runs in: `threads` workers, or one per core.
fn thread_pool(threads: Option<u16>) -> Result<rayon::ThreadPool> {
    let n = threads.map_or_else(|| std::thread::available_parallelism().map_or(1, usize::from), usize::from);
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .thread_name(|i| format!("illum-worker-{i}"))
        .build()
        .with_context(|| format!("cannot start {n} worker threads"))
}

/// Loads a scene, printing the loader's warnings to stderr.
fn load(path: &Path) -> Result<Scene> {
    let (scene, warnings) = illum_scene::load_with_warnings(path)?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
    Ok(scene)
}

/// Is `path` an OBJ or PLY model (whose camera the loader framed for the default image size)?
fn is_model(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("obj") || e.eq_ignore_ascii_case("ply"))
}

/// Applies the options shared by `render` and `sheet`, and the image size, to `scene`.
fn apply(scene: &mut Scene, common: &CommonArgs, size: Option<Size>, model: bool) {
    if let Some(Size { width, height }) = size {
        scene.render.width = width;
        scene.render.height = height;
        if model {
            // The loader framed the model for its default size; frame it again for this one,
            // from the direction it chose (an open model is seen from its open side).
            let from = (scene.camera.eye - scene.camera.target).try_normalize().unwrap_or(DEFAULT_VIEW_FROM);
            scene.camera = Scene::framing_camera(scene.bounds(), from, width as f32 / height as f32);
        }
    }
    if let Some(n) = common.flat_normal {
        scene.render.flat_normal = n.into();
    }
    if let Some(m) = common.model {
        scene.lighting = m.apply(&scene.lighting);
    }
}

/// `illum stats`: `render --stats`, Whitted unless `--shading path`, the image optional.
fn stats(mut args: RenderArgs, quiet: bool) -> Result<()> {
    match args.shading {
        None => args.shading = Some(Method::Raytrace),
        Some(Method::Raytrace | Method::Path) => {}
        Some(m) => bail!("illum stats traces rays: --shading raytrace or path, not {}", m.name()),
    }
    args.farm.stats = true;
    render(&args, quiet)
}

/// `illum render` (and `illum stats`, which may leave `output` out: then nothing is written).
fn render(args: &RenderArgs, quiet: bool) -> Result<()> {
    let output = args.output.as_deref();
    // The farm's options apply to a method the command line names, so they are checked before
    // the scene is loaded.
    if args.shading == Some(Method::Path) {
        if let Some(output) = output {
            farm::check_outputs(&args.farm, output)?;
        }
    } else {
        let named = args.shading.map_or("the scene's shading", Method::name);
        if let Some(flag) = args.farm.path_only() {
            bail!("{flag} applies to --shading path, not {named}");
        }
        if args.farm.stats && args.shading != Some(Method::Raytrace) {
            bail!("--stats applies to --shading raytrace or path, not {named}");
        }
        if let Some(output) = output {
            check_output(output)?;
        }
    }
    signals::install()?;
    let pool = thread_pool(args.common.threads)?;
    let mut scene = load(&args.scene)?;
    apply(&mut scene, &args.common, args.size, is_model(&args.scene));
    let method = match (args.shading, &args.radiosity_solution) {
        (None | Some(Method::Radiosity), Some(_)) => Method::Radiosity,
        (Some(Method::Hybrid), Some(_)) => Method::Hybrid,
        (Some(m), Some(_)) => bail!("--radiosity-solution renders radiosity, not --shading {}", m.name()),
        (m, None) => m.unwrap_or(Method::Raster(scene.render.shading)),
    };
    if let (Method::Raster(mode), Some(_)) = (method, args.shading) {
        scene.render.shading = mode;
        for o in &mut scene.objects {
            o.shading = None;
        }
    }
    if matches!(method, Method::Raytrace | Method::Path) {
        return render_traced(method, args, &scene, &pool, quiet);
    }
    let Some(output) = output else { bail!("render needs an output: -o FILE") };
    let renderer = renderer(method, args)?;
    if method == Method::Hybrid {
        // The hybrid's ray-tracing pass has the ray tracer's limits: check them before solving.
        whitted(args)?;
    }
    let bar = Bar::new(quiet);
    let start = Instant::now();
    let image = if matches!(method, Method::Radiosity | Method::Hybrid) {
        let solution = match &args.radiosity_solution {
            Some(path) => radiosity::load(path)?,
            None => pool.install(|| {
                radiosity::solve(&scene, args.elements.map(|n| n as usize), args.solver, args.tolerance, &bar)
            })?,
        };
        if !quiet {
            eprintln!("radiosity: {}", radiosity::describe(&solution));
        }
        if method == Method::Hybrid {
            let mut hybrid = illum_radiosity::HybridRenderer::new(&solution);
            if let Some(d) = args.depth {
                hybrid.max_depth = d;
            }
            if let Some(n) = args.spp {
                hybrid.samples_per_side = n.isqrt().max(1);
            }
            hybrid.check()?;
            pool.install(|| hybrid.render(&scene, &bar))
        } else {
            pool.install(|| illum_radiosity::SolutionRenderer::new(&solution).render(&scene, &bar))
        }
    } else {
        pool.install(|| renderer.render(&scene, &bar))
    };
    let seconds = start.elapsed().as_secs_f64();
    bar.finish();
    let transfer = if args.common.srgb { Transfer::Srgb } else { Transfer::Identity };
    signals::save_image(&image, output, transfer)?;
    if !quiet {
        report((image.width, image.height), method, &scene, seconds, &pool, Some(output));
    }
    Ok(())
}

/// The one-line summary of a render on stderr.
fn report(
    size: (u32, u32),
    method: Method,
    scene: &Scene,
    seconds: f64,
    pool: &rayon::ThreadPool,
    output: Option<&Path>,
) {
    eprintln!(
        "rendered {}x{} {}, {}, {} in {seconds:.2} s ({}) -> {}",
        size.0,
        size.1,
        method.name(),
        plural(scene.objects.len(), "object"),
        plural(scene.n_triangles(), "triangle"),
        plural(pool.current_num_threads(), "thread"),
        output.map_or_else(|| "(not written)".into(), |o| o.display().to_string())
    );
}

/// `illum render --shading raytrace|path`: the tracers, with their BVH built here so that
/// `--stats` can report it, and the path tracer's farm and progressive options (farm.rs).
fn render_traced(
    method: Method,
    args: &RenderArgs,
    scene: &Scene,
    pool: &rayon::ThreadPool,
    quiet: bool,
) -> Result<()> {
    check_options(method, args)?;
    let bar = Bar::new(quiet);
    let srgb = args.common.srgb;
    let traced = if method == Method::Path {
        farm::render_path(path_tracer(args)?, scene, &args.farm, args.output.as_deref(), srgb, pool, &bar)?
    } else {
        farm::render_whitted(&whitted(args)?, scene, &args.farm, args.output.as_deref(), srgb, pool, &bar)?
    };
    if !quiet {
        report((traced.width, traced.height), method, scene, traced.seconds, pool, args.output.as_deref());
    }
    Ok(())
}

/// Checks that every option given applies to `method`.
fn check_options(method: Method, args: &RenderArgs) -> Result<()> {
    let only = |flag: &str, methods: &str, ok: bool| {
        if ok { Ok(()) } else { Err(anyhow::anyhow!("{flag} applies to --shading {methods}, not {}", method.name())) }
    };
    let global = matches!(method, Method::Raytrace | Method::Path | Method::Hybrid);
    only("--depth", "raytrace, path or hybrid", args.depth.is_none() || global)?;
    only("--spp", "raytrace, path or hybrid", args.spp.is_none() || global)?;
    only("--seed", "path", args.seed.is_none() || method == Method::Path)?;
    only("--no-shadows", "raytrace", !args.no_shadows || method == Method::Raytrace)?;
    only(
        "--elements",
        "radiosity or hybrid",
        args.elements.is_none() || matches!(method, Method::Radiosity | Method::Hybrid),
    )?;
    only(
        "--solver",
        "radiosity or hybrid",
        args.solver.is_none() || matches!(method, Method::Radiosity | Method::Hybrid),
    )?;
    only(
        "--tolerance",
        "radiosity or hybrid",
        args.tolerance.is_none() || matches!(method, Method::Radiosity | Method::Hybrid),
    )
}

/// The backend for `method` (a rasterizer-based one), with the command line's options checked.
fn renderer(method: Method, args: &RenderArgs) -> Result<Box<dyn Renderer + Sync>> {
    check_options(method, args)?;
    Ok(match method {
        // Radiosity renders its solution with a renderer that borrows it (see `render`).
        Method::Raster(_) | Method::Radiosity | Method::Hybrid => Box::new(Rasterizer),
        Method::Raytrace => Box::new(whitted(args)?),
        Method::Path => Box::new(path_tracer(args)?),
    })
}

/// The Whitted tracer of the command line's options, checked against their ranges.
fn whitted(args: &RenderArgs) -> Result<Whitted> {
    let mut w = Whitted::default();
    if let Some(d) = args.depth {
        w.max_depth = d;
    }
    if let Some(n) = args.spp {
        w.samples_per_side = n.isqrt().max(1);
    }
    w.shadows = !args.no_shadows;
    w.check().map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(w)
}

/// The path tracer of the command line's options, checked against their ranges.
fn path_tracer(args: &RenderArgs) -> Result<PathTracer> {
    let mut p = PathTracer::default();
    if let Some(d) = args.depth {
        p.max_depth = d;
    }
    if let Some(n) = args.spp {
        p.spp = n;
    }
    if let Some(s) = args.seed {
        p.seed = s;
    }
    p.check().map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(p)
}

/// `illum radiosity`.
fn solve_radiosity(args: &RadiosityArgs, quiet: bool) -> Result<()> {
    check_writable(&args.output)?;
    let pool = thread_pool(args.threads)?;
    let scene = load(&args.scene)?;
    radiosity::install_stop()?;
    let bar = Bar::new(quiet);
    let start = Instant::now();
    let (solution, interrupted) = pool.install(|| {
        radiosity::solve_interruptible(&scene, args.elements.map(|n| n as usize), args.solver, args.tolerance, &bar)
    })?;
    bar.finish();
    // The interrupt handler only raises the stop flag, so a second interrupt cannot cut this
    // write short.
    illum_imageio::write_file(&args.output, &solution.to_bytes())?;
    if interrupted {
        eprintln!(
            "illum: interrupted; wrote the solution so far: {} -> {}",
            radiosity::describe(&solution),
            args.output.display()
        );
        std::process::exit(signals::INTERRUPTED);
    }
    if !quiet {
        eprintln!(
            "solved {} in {:.2} s ({}) -> {}",
            radiosity::describe(&solution),
            start.elapsed().as_secs_f64(),
            plural(pool.current_num_threads(), "thread"),
            args.output.display()
        );
    }
    Ok(())
}

/// `illum sheet`.
fn render_sheet(args: &SheetArgs, quiet: bool) -> Result<()> {
    check_output(&args.output)?;
    let Size { width, height } = args.size;
    let layout = Layout::new(width, height, PANELS.len() as u32);
    let (w, h) = layout.size();
    Size { width: w.try_into().unwrap_or(u32::MAX), height: h.try_into().unwrap_or(u32::MAX) }
        .check()
        .map_err(|e| anyhow::anyhow!("--size {width}x{height}: the sheet of {} panels would be {e}", PANELS.len()))?;
    signals::install()?;
    let pool = thread_pool(args.common.threads)?;
    let mut scene = load(&args.scene)?;
    apply(&mut scene, &args.common, Some(args.size), is_model(&args.scene));
    for o in &mut scene.objects {
        o.shading = None;
    }
    let bar = Bar::new(quiet);
    let start = Instant::now();
    let panels: Vec<_> = PANELS
        .iter()
        .map(|&(mode, label)| {
            bar.set_prefix(format!("{label} "));
            let mut s = scene.clone();
            s.render.shading = mode;
            (pool.install(|| Rasterizer.render(&s, &bar)), label)
        })
        .collect();
    let seconds = start.elapsed().as_secs_f64();
    bar.finish();
    let name = args.scene.file_stem().map_or_else(|| args.scene.display().to_string(), |s| s.to_string_lossy().into());
    let title = format!("{name}: {}", plural(scene.n_triangles(), "triangle"));
    let image = layout.compose(&title, &panels);
    let transfer = if args.common.srgb { Transfer::Srgb } else { Transfer::Identity };
    signals::save_image(&image, &args.output, transfer)?;
    if !quiet {
        eprintln!(
            "rendered sheet {}x{} of {} panels {width}x{height}, {}, {} in {seconds:.2} s ({}) -> {}",
            image.width,
            image.height,
            PANELS.len(),
            plural(scene.objects.len(), "object"),
            plural(scene.n_triangles(), "triangle"),
            plural(pool.current_num_threads(), "thread"),
            args.output.display()
        );
    }
    Ok(())
}
