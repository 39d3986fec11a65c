//! `illum render`'s validated arguments: the one [`Backend`] that renders, each variant holding
//! exactly the options that backend takes, checked against their ranges.
//!
//! `render` turns clap's raw [`RenderArgs`] into a `Backend` ([`Backend::from_args`]) before
//! any work: which method `--shading` and `--radiosity-solution` name together, then that every
//! option given applies to it (an option another backend takes is an error naming the option,
//! the methods that take it and the one named, never silently ignored), then the tracers'
//! limits. Where `--shading` is not given, a misapplied option's error ([`Misapplied`]) can name
//! the scene's shading only once the scene is read, which `render` does for that message
//! alone. [`Backend::check_outputs`] then checks the files the render will write. After the
//! scene is loaded, `main.rs`'s `render` matches on the value once.

use std::path::Path;

use anyhow::{Result, anyhow, bail};
use illum_pathtrace::PathTracer;
use illum_radiosity::{HybridRenderer, Solution};
use illum_raytrace::Whitted;
use illum_scene::{Scene, ShadingMode};

use crate::args::{Method, RenderArgs};
use crate::farm::{self, FarmArgs};
use crate::radiosity;

/// What renders a scene, with its options.
#[derive(Debug)]
pub enum Backend {
    /// The rasterizer, in the mode `--shading` names (overriding the scene's and every
    /// object's), or with the scene's own modes for `None`.
    Raster(Option<ShadingMode>),
    /// Whitted ray tracing.
    Whitted(WhittedOptions),
    /// Path tracing, with the render farm's and progressive rendering's options.
    Path(PathOptions),
    /// Radiosity's solution displayed by the rasterizer.
    Radiosity(radiosity::Source),
    /// Radiosity, then ray tracing for the specular part.
    Hybrid(HybridOptions),
}

/// `--shading raytrace`.
#[derive(Debug)]
pub struct WhittedOptions {
    /// The tracer, its limits checked.
    pub tracer: Whitted,
    /// `--stats`.
    pub stats: bool,
}

/// `--shading path`.
#[derive(Debug)]
pub struct PathOptions {
    /// The tracer, its limits checked.
    pub tracer: PathTracer,
    /// Parts, passes and `--stats` (farm.rs).
    pub farm: FarmArgs,
}

/// `--shading hybrid`.
#[derive(Debug)]
pub struct HybridOptions {
    /// Where the diffuse part comes from.
    pub radiosity: radiosity::Source,
    /// `--depth`: most reflections and refractions [default: the hybrid's].
    pub max_depth: Option<u32>,
    /// `--spp`, as n×n samples per pixel with n = √N rounded down [default: the hybrid's].
    pub spp: Option<u32>,
}

impl HybridOptions {
    /// The hybrid over `solution` with these options, checked against its limits.
    pub fn renderer<'a>(&self, solution: &'a Solution) -> Result<HybridRenderer<'a>> {
        let mut hybrid = HybridRenderer::new(solution);
        if let Some(d) = self.max_depth {
            hybrid.max_depth = d;
        }
        if let Some(n) = self.spp {
            hybrid.samples_per_side = n.isqrt().max(1);
        }
        hybrid.check()?;
        Ok(hybrid)
    }
}

/// An option given that the method does not take: `{flag} applies to --shading {takes}, not
/// {method}`.
#[derive(Debug)]
pub struct Misapplied {
    /// The option, as typed (`--seed`).
    pub flag: &'static str,
    /// The methods that take it, after `--shading`.
    pub takes: &'static str,
    /// The method named, `None` for the scene's own shading (not known before it is read).
    pub method: Option<&'static str>,
}

impl Misapplied {
    /// The same error said of `scene`'s shading where `--shading` named none.
    pub fn in_scene(&self, scene: &Scene) -> Misapplied {
        Misapplied { method: Some(self.method.unwrap_or(scene.render.shading.name())), ..*self }
    }
}

impl std::fmt::Display for Misapplied {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let method = self.method.unwrap_or("the scene's shading");
        write!(f, "{} applies to --shading {}, not {method}", self.flag, self.takes)
    }
}

impl std::error::Error for Misapplied {}

/// Which methods take an option, for [`Backend::from_args`]'s messages.
#[derive(Clone, Copy)]
enum Takes {
    Path,
    Raytrace,
    Tracers,
    TracersAndHybrid,
    RadiosityAndHybrid,
    Raster,
    RasterWhittedAndHybrid,
}

impl Takes {
    /// Whether `method` (`None`: the scene's shading, which is the rasterizer's) takes it.
    fn admits(self, method: Option<Method>) -> bool {
        use Method as M;
        let raster = matches!(method, None | Some(M::Raster(_)));
        let is = |m: M| method == Some(m);
        match self {
            Takes::Path => is(M::Path),
            Takes::Raytrace => is(M::Raytrace),
            Takes::Tracers => is(M::Raytrace) || is(M::Path),
            Takes::TracersAndHybrid => is(M::Raytrace) || is(M::Path) || is(M::Hybrid),
            Takes::RadiosityAndHybrid => is(M::Radiosity) || is(M::Hybrid),
            Takes::Raster => raster,
            Takes::RasterWhittedAndHybrid => raster || is(M::Raytrace) || is(M::Hybrid),
        }
    }

    /// The methods, as the message says them after `--shading`.
    fn names(self) -> &'static str {
        match self {
            Takes::Path => "path",
            Takes::Raytrace => "raytrace",
            Takes::Tracers => "raytrace or path",
            Takes::TracersAndHybrid => "raytrace, path or hybrid",
            Takes::RadiosityAndHybrid => "radiosity or hybrid",
            Takes::Raster => "a rasterizer mode",
            Takes::RasterWhittedAndHybrid => "a rasterizer mode, raytrace or hybrid",
        }
    }
}

impl Backend {
    /// The backend `args` name, every option given checked to apply to it and to be in range.
    /// Reads no file: the scene's own shading, when `--shading` is not given, is a rasterizer
    /// mode, and options are checked against that.
    ///
    /// # Errors
    /// `--radiosity-solution` with a method other than radiosity or hybrid; an option the
    /// method does not take ([`Misapplied`], naming the option, the methods that take it and
    /// the method); a tracer's option out of its range.
    pub fn from_args(args: &RenderArgs) -> Result<Backend> {
        let method = match (args.shading, &args.radiosity_solution) {
            (None | Some(Method::Radiosity), Some(_)) => Some(Method::Radiosity),
            (Some(Method::Hybrid), Some(_)) => Some(Method::Hybrid),
            (Some(m), Some(_)) => bail!("--radiosity-solution renders radiosity, not --shading {}", m.name()),
            (m, None) => m,
        };
        let farm = &args.farm;
        let given = [
            (farm.region.is_some(), "--region", Takes::Path),
            (farm.tile.is_some(), "--tile", Takes::Path),
            (farm.spp_range.is_some(), "--spp-range", Takes::Path),
            (farm.checkpoint.is_some(), "--checkpoint", Takes::Path),
            (farm.preview.is_some(), "--preview", Takes::Path),
            (farm.pass_spp.is_some(), "--pass-spp", Takes::Path),
            (farm.stats, "--stats", Takes::Tracers),
            (args.depth.is_some(), "--depth", Takes::TracersAndHybrid),
            (args.spp.is_some(), "--spp", Takes::TracersAndHybrid),
            (args.seed.is_some(), "--seed", Takes::Path),
            (args.no_shadows, "--no-shadows", Takes::Raytrace),
            (args.elements.is_some(), "--elements", Takes::RadiosityAndHybrid),
            (args.solver.is_some(), "--solver", Takes::RadiosityAndHybrid),
            (args.tolerance.is_some(), "--tolerance", Takes::RadiosityAndHybrid),
            // The path tracer's materials and radiosity's reflectances have no lighting model.
            (args.common.model.is_some(), "--model", Takes::RasterWhittedAndHybrid),
            // Only the rasterizer's flat shading has a choice of normal.
            (args.common.flat_normal.is_some(), "--flat-normal", Takes::Raster),
        ];
        if let Some(&(_, flag, takes)) = given.iter().find(|(given, _, takes)| *given && !takes.admits(method)) {
            return Err(Misapplied { flag, takes: takes.names(), method: method.map(Method::name) }.into());
        }
        let source = || match &args.radiosity_solution {
            Some(path) => radiosity::Source::Saved(path.clone()),
            None => radiosity::Source::Solve(radiosity::Solve::of_render(args)),
        };
        Ok(match method {
            None => Backend::Raster(None),
            Some(Method::Raster(mode)) => Backend::Raster(Some(mode)),
            Some(Method::Raytrace) => {
                Backend::Whitted(WhittedOptions { tracer: whitted(args)?, stats: args.farm.stats })
            }
            Some(Method::Path) => Backend::Path(PathOptions { tracer: path_tracer(args)?, farm: args.farm.clone() }),
            Some(Method::Radiosity) => Backend::Radiosity(source()),
            Some(Method::Hybrid) => {
                // The hybrid's ray-tracing pass has the ray tracer's limits: checked before solving.
                whitted(args)?;
                Backend::Hybrid(HybridOptions { radiosity: source(), max_depth: args.depth, spp: args.spp })
            }
        })
    }

    /// Checks, before any work, that the files this backend writes can be written: `output`
    /// (none for `illum stats` without `-o`), and the path tracer's parts, checkpoint and
    /// preview.
    ///
    /// # Errors
    /// An unknown image extension, a part's extension where an image is written or the other
    /// way round, or a file that cannot be created.
    pub fn check_outputs(&self, output: Option<&Path>) -> Result<()> {
        match (self, output) {
            (Backend::Path(p), Some(output)) => farm::check_outputs(&p.farm, output),
            (_, Some(output)) => crate::check_output(output).map(|_| ()),
            (_, None) => Ok(()),
        }
    }

    /// The method's name in the summary line: the scene's shading for the rasterizer, once
    /// `--shading` has been applied to it.
    pub fn name(&self, scene: &Scene) -> &'static str {
        match self {
            Backend::Raster(_) => scene.render.shading.name(),
            Backend::Whitted(_) => Method::Raytrace.name(),
            Backend::Path(_) => Method::Path.name(),
            Backend::Radiosity(_) => Method::Radiosity.name(),
            Backend::Hybrid(_) => Method::Hybrid.name(),
        }
    }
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
    w.check().map_err(|e| anyhow!("{e}"))?;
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
    p.check().map_err(|e| anyhow!("{e}"))?;
    Ok(p)
}

#[cfg(test)]
mod tests {
    use clap::Parser;

    use super::*;
    use crate::args::{Cli, Command};

    /// The backend of `illum render scene.toml -o out.png ARGS`.
    fn backend(args: &[&str]) -> Result<Backend> {
        let cli = Cli::try_parse_from([&["illum", "render", "scene.toml", "-o", "out.png"][..], args].concat())
            .unwrap_or_else(|e| panic!("{args:?} parses: {e}"));
        let Command::Render(args) = cli.command else { unreachable!("a render command") };
        Backend::from_args(&args)
    }

    fn error(args: &[&str]) -> String {
        format!("{:#}", backend(args).expect_err("refused"))
    }

    #[test]
    fn each_method_gets_its_own_options() {
        assert!(matches!(backend(&[]).unwrap(), Backend::Raster(None)));
        assert!(matches!(
            backend(&["--shading", "flat", "--flat-normal", "provoking"]).unwrap(),
            Backend::Raster(Some(ShadingMode::Flat))
        ));
        let Backend::Whitted(w) =
            backend(&["--shading", "raytrace", "--depth", "2", "--spp", "10", "--no-shadows"]).unwrap()
        else {
            panic!("Whitted")
        };
        // 10 samples are 3×3 (√10 rounded down).
        assert_eq!((w.tracer.max_depth, w.tracer.samples_per_side, w.tracer.shadows, w.stats), (2, 3, false, false));
        let Backend::Path(p) = backend(&["--shading", "path", "--spp", "10", "--seed", "7", "--tile", "1/4"]).unwrap()
        else {
            panic!("path")
        };
        assert_eq!((p.tracer.spp, p.tracer.seed, p.farm.tile), (10, 7, Some((1, 4))));
        let Backend::Radiosity(radiosity::Source::Solve(s)) =
            backend(&["--shading", "radiosity", "--elements", "300", "--solver", "jacobi", "--tolerance", "1e-4"])
                .unwrap()
        else {
            panic!("a radiosity solve")
        };
        assert_eq!((s.elements, s.solver, s.tolerance), (Some(300), Some(illum_radiosity::Solver::Jacobi), Some(1e-4)));
        // A saved solution renders radiosity without --shading, and the hybrid with it.
        let saved = |b: &radiosity::Source| matches!(b, radiosity::Source::Saved(p) if p == Path::new("s.rad"));
        assert!(matches!(backend(&["--radiosity-solution", "s.rad"]).unwrap(), Backend::Radiosity(s) if saved(&s)));
        let Backend::Hybrid(h) =
            backend(&["--radiosity-solution", "s.rad", "--shading", "hybrid", "--depth", "3"]).unwrap()
        else {
            panic!("hybrid")
        };
        assert!(saved(&h.radiosity));
        assert_eq!((h.max_depth, h.spp), (Some(3), None));
    }

    #[test]
    fn an_option_of_another_method_is_refused_by_name() {
        for (args, want) in [
            (
                &["--shading", "phong", "--depth", "3"][..],
                "--depth applies to --shading raytrace, path or hybrid, not phong",
            ),
            (&["--spp", "4"], "--spp applies to --shading raytrace, path or hybrid, not the scene's shading"),
            (&["--shading", "raytrace", "--seed", "1"], "--seed applies to --shading path, not raytrace"),
            (&["--shading", "path", "--no-shadows"], "--no-shadows applies to --shading raytrace, not path"),
            (&["--shading", "hybrid", "--no-shadows"], "--no-shadows applies to --shading raytrace, not hybrid"),
            (
                &["--shading", "raytrace", "--elements", "9"],
                "--elements applies to --shading radiosity or hybrid, not raytrace",
            ),
            (
                &["--shading", "gouraud", "--solver", "jacobi"],
                "--solver applies to --shading radiosity or hybrid, not gouraud",
            ),
            (
                &["--shading", "path", "--tolerance", "1e-4"],
                "--tolerance applies to --shading radiosity or hybrid, not path",
            ),
            (&["--shading", "radiosity", "--tile", "0/2"], "--tile applies to --shading path, not radiosity"),
            (
                &["--radiosity-solution", "s.rad", "--pass-spp", "2"],
                "--pass-spp applies to --shading path, not radiosity",
            ),
            (&["--checkpoint", "c.illumpart"], "--checkpoint applies to --shading path, not the scene's shading"),
            (&["--shading", "hybrid", "--stats"], "--stats applies to --shading raytrace or path, not hybrid"),
            (
                &["--shading", "path", "--model", "opengl"],
                "--model applies to --shading a rasterizer mode, raytrace or hybrid, not path",
            ),
            (
                &["--shading", "radiosity", "--model", "blinn"],
                "--model applies to --shading a rasterizer mode, raytrace or hybrid, not radiosity",
            ),
            (
                &["--shading", "raytrace", "--flat-normal", "face"],
                "--flat-normal applies to --shading a rasterizer mode, not raytrace",
            ),
            (
                &["--shading", "hybrid", "--flat-normal", "face"],
                "--flat-normal applies to --shading a rasterizer mode, not hybrid",
            ),
            (
                &["--radiosity-solution", "s.rad", "--shading", "path"],
                "--radiosity-solution renders radiosity, not --shading path",
            ),
        ] {
            assert_eq!(error(args), want, "{args:?}");
        }
        // The options each method takes are accepted together.
        backend(&[
            "--shading",
            "raytrace",
            "--model",
            "opengl",
            "--depth",
            "1",
            "--spp",
            "4",
            "--no-shadows",
            "--stats",
        ])
        .expect("Whitted's options");
        backend(&["--shading", "path", "--depth", "1", "--spp", "4", "--seed", "3", "--stats", "--pass-spp", "2"])
            .expect("the path tracer's options");
        backend(&["--shading", "hybrid", "--model", "phong", "--depth", "1", "--spp", "4", "--elements", "50"])
            .expect("the hybrid's options");
        backend(&["--model", "blinn", "--flat-normal", "face"]).expect("the rasterizer's options");
    }

    #[test]
    fn the_scenes_own_shading_is_left_for_the_scene_to_name() {
        let e = backend(&["--seed", "3"]).expect_err("refused");
        let m = e.downcast_ref::<Misapplied>().expect("a misapplied option");
        assert_eq!((m.flag, m.takes, m.method), ("--seed", "path", None));
        // A saved solution names radiosity without --shading.
        let e = backend(&["--radiosity-solution", "s.rad", "--seed", "3"]).expect_err("refused");
        assert_eq!(e.downcast_ref::<Misapplied>().expect("misapplied").method, Some("radiosity"));
    }

    #[test]
    fn tracer_limits_are_checked_before_any_work() {
        for shading in ["raytrace", "hybrid"] {
            let e = error(&["--shading", shading, "--depth", "1000000"]);
            assert!(e.contains("1000000"), "{shading}: {e}");
        }
        let e = error(&["--shading", "path", "--depth", "1000000"]);
        assert!(e.contains("1000000"), "{e}");
    }
}
