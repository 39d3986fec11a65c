//! `illum`, the command line: `render` a scene to PNG or EXR, make the lecture's shading
//! `sheet`, print a scene's `info`, serve the shading `lab`.
//!
//! `run` follows the data flow of STYLE.md: check the arguments that need no file (size,
//! output format, thread count; for `render`, the one validated `backend::Backend` with its
//! options) so that a typo fails at once, load and validate the scene
//! (`illum_scene::load`), apply the command-line overrides, render in a rayon pool of the
//! requested size, encode the image in memory and write it atomically (`signals::save_image`,
//! whose write an interrupt lets finish), and print a one-line summary on stderr. Every command
//! checks that its outputs can be written before it does any work. `main` prints any
//! error as `error: ` and its chain of causes and exits with status 2; clap's own usage errors
//! exit with 2 as well.

mod args;
mod backend;
mod farm;
mod gl_tools;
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
use illum_raster::Rasterizer;
use illum_scene::{DEFAULT_VIEW_FROM, Renderer, Scene};

use crate::args::{Cli, Command, CommonArgs, GlRunArgs, Method, RadiosityArgs, RenderArgs, SheetArgs, Size};
use crate::backend::{Backend, Misapplied};
use crate::farm::Rendered;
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
            println!("{}", gl_tools::lib_dir()?.display());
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
    let outcome = gl_tools::gl_run(&gl_tools::GlRun {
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
    // Arguments first, then files to write, before the scene is loaded.
    let backend = Backend::from_args(args).or_else(|e| match e.downcast_ref::<Misapplied>() {
        // Said of the scene's own shading, which only its file names.
        Some(m) if m.method.is_none() => Err(m.in_scene(&load(&args.scene)?).into()),
        _ => Err(e),
    })?;
    backend.check_outputs(output)?;
    signals::install()?;
    let pool = thread_pool(args.common.threads)?;
    let mut scene = load(&args.scene)?;
    apply(&mut scene, &args.common, args.size, is_model(&args.scene));
    if let Backend::Raster(Some(mode)) = backend {
        scene.render.shading = mode;
        for o in &mut scene.objects {
            o.shading = None;
        }
    }
    let bar = Bar::new(quiet);
    let srgb = args.common.srgb;
    let start = Instant::now();
    // The tracers build their BVH in farm.rs, so that `--stats` can report it; the others
    // render through `Renderer` (`draw`).
    let rendered = match &backend {
        Backend::Raster(_) => draw(&Rasterizer, &scene, output, srgb, &pool, &bar, start)?,
        Backend::Whitted(w) => farm::render_whitted(&w.tracer, &scene, w.stats, output, srgb, &pool, &bar)?,
        Backend::Path(p) => farm::render_path(p.tracer, &scene, &p.farm, output, srgb, &pool, &bar)?,
        Backend::Radiosity(source) => {
            let solution = radiosity_solution(source, &scene, &pool, &bar, quiet)?;
            draw(&illum_radiosity::SolutionRenderer::new(&solution), &scene, output, srgb, &pool, &bar, start)?
        }
        Backend::Hybrid(h) => {
            let solution = radiosity_solution(&h.radiosity, &scene, &pool, &bar, quiet)?;
            draw(&h.renderer(&solution)?, &scene, output, srgb, &pool, &bar, start)?
        }
    };
    if !quiet {
        report(&rendered, backend.name(&scene), &scene, &pool, output);
    }
    Ok(())
}

/// Renders `scene` with `renderer` in `pool` and writes the image to `output` (nothing for
/// `None`); the time is counted from `start`.
fn draw(
    renderer: &(dyn Renderer + Sync),
    scene: &Scene,
    output: Option<&Path>,
    srgb: bool,
    pool: &rayon::ThreadPool,
    bar: &Bar,
    start: Instant,
) -> Result<Rendered> {
    let image = pool.install(|| renderer.render(scene, bar));
    let seconds = start.elapsed().as_secs_f64();
    bar.finish();
    if let Some(output) = output {
        let transfer = if srgb { Transfer::Srgb } else { Transfer::Identity };
        signals::save_image(&image, output, transfer)?;
    }
    Ok(Rendered { width: image.width, height: image.height, seconds })
}

/// The solution `source` names: solved in `pool`, or read from its file.
fn radiosity_solution(
    source: &radiosity::Source,
    scene: &Scene,
    pool: &rayon::ThreadPool,
    bar: &Bar,
    quiet: bool,
) -> Result<illum_radiosity::Solution> {
    let solution = match source {
        radiosity::Source::Saved(path) => radiosity::load(path)?,
        radiosity::Source::Solve(solve) => pool.install(|| radiosity::solve(scene, solve, bar))?,
    };
    if !quiet {
        eprintln!("radiosity: {}", radiosity::describe(&solution));
    }
    Ok(solution)
}

/// The one-line summary of a render on stderr.
fn report(rendered: &Rendered, method: &str, scene: &Scene, pool: &rayon::ThreadPool, output: Option<&Path>) {
    eprintln!(
        "rendered {}x{} {method}, {}, {} in {:.2} s ({}) -> {}",
        rendered.width,
        rendered.height,
        plural(scene.objects.len(), "object"),
        plural(scene.n_triangles(), "triangle"),
        rendered.seconds,
        plural(pool.current_num_threads(), "thread"),
        output.map_or_else(|| "(not written)".into(), |o| o.display().to_string())
    );
}

/// `illum radiosity`.
fn solve_radiosity(args: &RadiosityArgs, quiet: bool) -> Result<()> {
    check_writable(&args.output)?;
    let pool = thread_pool(args.threads)?;
    let scene = load(&args.scene)?;
    radiosity::install_stop()?;
    let bar = Bar::new(quiet);
    let start = Instant::now();
    let solve = radiosity::Solve::of_radiosity(args);
    let (solution, interrupted) = pool.install(|| radiosity::solve_interruptible(&scene, &solve, &bar))?;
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
