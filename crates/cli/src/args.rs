//! The command line, as clap derive types, and the parsers for its values.

use std::path::PathBuf;

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{Args, Parser, Subcommand, ValueEnum};
use illum_lighting::LightingModel;
use illum_scene::{FlatNormal, MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE, ShadingMode};

/// `--elements` at most the radiosity mesh's limit, so that a bad count fails before meshing.
const MAX_ELEMENTS: i64 = illum_radiosity::MAX_ELEMENTS as i64;

/// The most worker threads `--threads` accepts: far above any core count this program will see,
/// low enough that a typo (`--threads 20000`) is an error instead of an exhausted process table.
pub const MAX_THREADS: u16 = 1024;

/// illum renders the shading lecture's scenes: the Phong model under point, spot and distant
/// lights, with wireframe, ambient, flat, Gouraud, Phong or mixed shading.
#[derive(Debug, Parser)]
#[command(name = "illum", version, propagate_version = true, max_term_width = 100)]
pub struct Cli {
    /// Print no progress bar and no summary line (warnings and errors still go to stderr).
    #[arg(short, long, global = true)]
    pub quiet: bool,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render a scene file or OBJ model to a PNG or EXR image.
    Render(RenderArgs),
    /// Render the lecture's "Rendering Options" slide: wireframe, ambient, flat, Gouraud and
    /// Phong shading side by side, labelled, under a title line.
    Sheet(SheetArgs),
    /// Print what a scene holds: triangles, objects, lights, materials, bounds, camera.
    Info(InfoArgs),
    /// Compile an OpenGL 1.x / GLUT program (or take a built one), run it against illum's
    /// libGL, libGLU and libglut, and write the frame it draws.
    GlRun(GlRunArgs),
    /// Print the folder holding illum's GL library under its names (libGL.so.1, libEGL.so.1,
    /// libOSMesa.so.8, libGLU.so.1, libglut.so.3; glvnd/ has libglvnd's vendor names), for
    /// LD_LIBRARY_PATH: GLUT programs then open windows on $DISPLAY, or write a frame to $ILLUM_OUTPUT.
    GlLibdir,
    /// Solve a scene's diffuse interreflection by radiosity once and save the view-independent
    /// solution, for `illum render --radiosity-solution`.
    Radiosity(RadiosityArgs),
    /// Trace a scene (Whitted, or path tracing with `--shading path`) and report rays cast, rays
    /// per pixel and per sample, rays/s, and the BVH's build time and memory: `illum render
    /// --stats` with the image optional (`-o` writes it too).
    #[command(mut_arg("output", |a| a.required(false)))]
    Stats(RenderArgs),
    /// Reassemble the parts of a path-traced render (tiles, regions, sample ranges) into the
    /// image one run gives, bit for bit.
    Merge(crate::merge::MergeArgs),
    /// Serve the shading lab (the browser page, built into illum) on 127.0.0.1 and print its
    /// address.
    Lab(LabArgs),
}

/// `illum lab`.
#[derive(Debug, Args)]
pub struct LabArgs {
    /// The TCP port; 0 picks a free one.
    #[arg(long, value_name = "P", default_value_t = 8080)]
    pub port: u16,
    /// The address to listen on. Anything but loopback exposes the lab to the network.
    #[arg(long, value_name = "ADDR", default_value = "127.0.0.1")]
    pub bind: std::net::IpAddr,
    /// Serve a folder of built lab files (as `--save` writes them) instead of the lab built into
    /// illum.
    #[arg(long, value_name = "DIR")]
    pub root: Option<PathBuf>,
    /// Write the lab's files (page, wasm, scenes) into DIR for any static web server, and exit.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["root", "port", "bind"])]
    pub save: Option<PathBuf>,
}

/// `illum radiosity`.
#[derive(Debug, Args)]
pub struct RadiosityArgs {
    /// Scene file (.toml) or Wavefront model (.obj) with emissive materials.
    pub scene: PathBuf,
    /// The solution file to write.
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
    /// About how many elements to cut the surfaces into before refinement [default: 2000].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=MAX_ELEMENTS))]
    pub elements: Option<u32>,
    /// The solver: `gauss-seidel` [default], `jacobi`, or `progressive` (shooting, as the lab's
    /// worker does).
    #[arg(long, value_name = "NAME", value_parser = solver_parser())]
    pub solver: Option<illum_radiosity::Solver>,
    /// The bound on the relative error to solve to, in (0, 1) [default: the scene's
    /// `[radiosity] tolerance`, else 0.001]: Jacobi and Gauss–Seidel stop once their a-posteriori
    /// error bound over the largest reflected radiosity is at most this, progressive refinement
    /// once its bound on the light still unshot over the reflected power is.
    #[arg(long, value_name = "T", value_parser = parse_tolerance)]
    pub tolerance: Option<f32>,
    /// Worker threads [default: all cores].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=i64::from(MAX_THREADS)))]
    pub threads: Option<u16>,
}

/// `illum gl-run`.
#[derive(Debug, Args)]
pub struct GlRunArgs {
    /// A C source file (.c), compiled with the system C compiler against illum's libraries, or
    /// a program already built (linked against Mesa or illum).
    pub program: PathBuf,
    /// The PNG to write.
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
    /// Force the window size instead of the program's own.
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub size: Option<Size>,
    /// Write the N-th frame (1-based) instead of the first.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub frame: Option<u32>,
    /// Arguments after `--` go to the C compiler (e.g. `-- -DLEVEL=4`).
    #[arg(last = true, value_name = "CC_ARGS")]
    pub cc_args: Vec<String>,
}

/// `illum render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// Scene file (.toml) or Wavefront model (.obj).
    pub scene: PathBuf,
    /// Output image: .png (8-bit) or .exr (linear float). An existing file is replaced only once
    /// the new one is complete.
    #[arg(short, long, value_name = "FILE", required = true)]
    pub output: Option<PathBuf>,
    /// Shading mode, overriding the scene's and every object's own: a rasterizer mode, or
    /// `raytrace` (Whitted), `path` (path tracing, the rendering equation), `radiosity`, or
    /// `hybrid` (radiosity, then ray tracing for the specular part).
    #[arg(long, value_name = "MODE", value_parser = method_parser())]
    pub shading: Option<Method>,
    /// Image size in pixels, overriding the scene's.
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub size: Option<Size>,
    /// Ray tracing: depth limit of the ray tree; path tracing: most bounces.
    #[arg(long, value_name = "N")]
    pub depth: Option<u32>,
    /// Path tracing: samples per pixel [default: 64]; ray tracing: n×n stratified samples per
    /// pixel with n = √N rounded down [default: 1].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub spp: Option<u32>,
    /// Path tracing: the seed of the random numbers [default: 0].
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Ray tracing: no shadow rays (every light reaches every point).
    #[arg(long)]
    pub no_shadows: bool,
    /// Radiosity: about how many elements to cut the surfaces into [default: 2000]. Not with
    /// --radiosity-solution, whose elements are fixed.
    #[arg(
        long,
        value_name = "N",
        value_parser = clap::value_parser!(u32).range(1..=MAX_ELEMENTS),
        conflicts_with = "radiosity_solution"
    )]
    pub elements: Option<u32>,
    /// Radiosity: the solver, `gauss-seidel` [default], `jacobi`, or `progressive` (shooting,
    /// as the lab's worker does). Not with --radiosity-solution, which is solved already.
    #[arg(long, value_name = "NAME", value_parser = solver_parser(), conflicts_with = "radiosity_solution")]
    pub solver: Option<illum_radiosity::Solver>,
    /// The bound on the relative error to solve to, in (0, 1) [default: the scene's
    /// `[radiosity] tolerance`, else 0.001]: Jacobi and Gauss–Seidel stop once their a-posteriori
    /// error bound over the largest reflected radiosity is at most this, progressive refinement
    /// once its bound on the light still unshot over the reflected power is. Not with
    /// --radiosity-solution.
    #[arg(long, value_name = "T", value_parser = parse_tolerance, conflicts_with = "radiosity_solution")]
    pub tolerance: Option<f32>,
    /// Render this solution of `illum radiosity` instead of solving (with --shading radiosity,
    /// the default, or hybrid).
    #[arg(long, value_name = "FILE")]
    pub radiosity_solution: Option<PathBuf>,
    /// Render-farm parts, progressive passes and statistics.
    #[command(flatten)]
    pub farm: crate::farm::FarmArgs,
    /// Options shared with `illum sheet`.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// What renders: the rasterizer in one of its shading modes, or a global method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The rasterizer (lecture 6.5).
    Raster(ShadingMode),
    /// Whitted ray tracing (lecture 6.10).
    Raytrace,
    /// Path tracing of the rendering equation (Kajiya 1986).
    Path,
    /// Radiosity: diffuse interreflection solved once, displayed by Gouraud interpolation.
    Radiosity,
    /// The two-pass hybrid: radiosity for the diffuse part, ray tracing for mirrors,
    /// refraction and highlights on top.
    Hybrid,
}

impl Method {
    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Method::Raster(m) => m.name(),
            Method::Raytrace => "raytrace",
            Method::Path => "path",
            Method::Radiosity => "radiosity",
            Method::Hybrid => "hybrid",
        }
    }
}

/// `illum sheet`.
#[derive(Debug, Args)]
pub struct SheetArgs {
    /// Scene file (.toml) or Wavefront model (.obj).
    pub scene: PathBuf,
    /// Output image: .png or .exr.
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
    /// Size of each of the five panels in pixels.
    #[arg(long, value_name = "WxH", value_parser = parse_size, default_value = "256x256")]
    pub size: Size,
    /// Options shared with `illum render`.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `illum info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    /// Scene file (.toml) or Wavefront model (.obj).
    pub scene: PathBuf,
}

/// Options of both `render` and `sheet`.
#[derive(Debug, Args)]
pub struct CommonArgs {
    /// Worker threads [default: all cores].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=i64::from(MAX_THREADS)))]
    pub threads: Option<u16>,
    /// Which normal flat shading uses: the face's (lit at its centroid) or GL's provoking vertex's.
    #[arg(long, value_name = "NORMAL")]
    pub flat_normal: Option<FlatNormalArg>,
    /// Reflection model: the lecture's Phong (r·v)^α, with Blinn's halfway vector, or OpenGL's
    /// fixed-function equation (Blinn, clamped, light ambient attenuated). The scene's global
    /// ambient, viewer and two-sidedness are kept.
    #[arg(long, value_name = "MODEL")]
    pub model: Option<ModelArg>,
    /// Encode PNG with the sRGB transfer function instead of writing the values as they are
    /// (as a GL framebuffer stores them).
    #[arg(long)]
    pub srgb: bool,
}

/// `--flat-normal`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FlatNormalArg {
    /// The face normal by cross product (the lecture's flat shading).
    Face,
    /// The last vertex's normal and position, as glShadeModel(GL_FLAT) shows.
    Provoking,
}

impl From<FlatNormalArg> for FlatNormal {
    fn from(a: FlatNormalArg) -> FlatNormal {
        match a {
            FlatNormalArg::Face => FlatNormal::Face,
            FlatNormalArg::Provoking => FlatNormal::ProvokingVertex,
        }
    }
}

/// `--model`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModelArg {
    /// The lecture's Phong model (6.3).
    Phong,
    /// The lecture's model with Blinn's halfway vector (6.4).
    Blinn,
    /// OpenGL 1.x fixed-function lighting (GL 2.1 §2.14.1).
    Opengl,
}

impl ModelArg {
    /// `scene`'s lighting with this model's equation: specular term, ambient attenuation,
    /// specular cut-off and clamping come from the preset; global ambient, local viewer,
    /// two-sided lighting and separate specular stay as the scene set them.
    #[must_use]
    pub fn apply(self, scene: &LightingModel) -> LightingModel {
        let preset = match self {
            ModelArg::Phong => LightingModel::lecture_phong(),
            ModelArg::Blinn => LightingModel::lecture_blinn(),
            ModelArg::Opengl => LightingModel::opengl(),
        };
        LightingModel {
            ambient: scene.ambient,
            local_viewer: scene.local_viewer,
            two_sided: scene.two_sided,
            separate_specular: scene.separate_specular,
            ..preset
        }
    }
}

/// An image size.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Size {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

impl Size {
    /// Checks the size against illum's limits, [`MAX_IMAGE_SIDE`] and [`MAX_IMAGE_PIXELS`].
    ///
    /// # Errors
    /// A message stating the limit that is exceeded.
    pub fn check(self) -> Result<Size, String> {
        let Size { width: w, height: h } = self;
        if w == 0 || h == 0 {
            return Err(format!("{w}x{h}: width and height must be at least 1"));
        }
        if w > MAX_IMAGE_SIDE || h > MAX_IMAGE_SIDE {
            return Err(format!("{w}x{h}: a side is over the limit of {MAX_IMAGE_SIDE} pixels"));
        }
        let n = u64::from(w) * u64::from(h);
        if n > MAX_IMAGE_PIXELS {
            return Err(format!("{w}x{h} is {n} pixels, over the limit of {MAX_IMAGE_PIXELS}"));
        }
        Ok(self)
    }
}

/// Parses `WxH` (also `WXH`), e.g. `512x512`, and checks it against the limits.
///
/// # Errors
/// A message naming what is wrong and, for a size too large, the limit.
pub fn parse_size(s: &str) -> Result<Size, String> {
    let bad = || format!("`{s}` is not a size; expected WIDTHxHEIGHT, e.g. 512x512");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let side = |t: &str| {
        if t.is_empty() || !t.bytes().all(|b| b.is_ascii_digit()) {
            return Err(bad());
        }
        // A number too large for any type is still a number: it is over the limit, said in the
        // user's own digits.
        match t.parse::<u32>() {
            Ok(v) if v <= MAX_IMAGE_SIDE => Ok(v),
            _ => Err(format!("{s}: a side is over the limit of {MAX_IMAGE_SIDE} pixels")),
        }
    };
    Size { width: side(w)?, height: side(h)? }.check()
}

/// Parses `--tolerance`: a relative error in (0, 1).
///
/// # Errors
/// A message naming the value.
pub fn parse_tolerance(s: &str) -> Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(t) if t > 0.0 && t < 1.0 => Ok(t),
        Ok(t) => Err(format!("the tolerance must be a relative error in (0, 1), got {t}")),
        Err(_) => Err(format!("`{s}` is not a number; the tolerance is a relative error in (0, 1), e.g. 1e-3")),
    }
}

/// The `--shading` parser: the names of [`ShadingMode::ALL`], `raytrace` and `path`.
fn method_parser() -> impl TypedValueParser<Value = Method> {
    let mut names: Vec<&'static str> = ShadingMode::ALL.map(ShadingMode::name).to_vec();
    names.extend(["raytrace", "path", "radiosity", "hybrid"]);
    PossibleValuesParser::new(names).map(|name| match name.as_str() {
        "raytrace" => Method::Raytrace,
        "path" => Method::Path,
        "radiosity" => Method::Radiosity,
        "hybrid" => Method::Hybrid,
        other => {
            Method::Raster(ShadingMode::from_name(other).expect("PossibleValuesParser admits only the names listed"))
        }
    })
}

/// `--solver`: a radiosity solver by its name.
fn solver_parser() -> impl TypedValueParser<Value = illum_radiosity::Solver> {
    let names = illum_radiosity::Solver::ALL.map(illum_radiosity::Solver::name);
    PossibleValuesParser::new(names).map(|name| {
        illum_radiosity::Solver::from_name(&name).expect("PossibleValuesParser admits only the names listed")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_limits_are_stated() {
        assert_eq!(parse_size("64x48"), Ok(Size { width: 64, height: 48 }));
        assert_eq!(parse_size("1X1"), Ok(Size { width: 1, height: 1 }));
        for bad in ["", "64", "64x", "x64", "-1x5", "6 4x4", "axb", "64x48x2", "+5x5"] {
            assert!(parse_size(bad).unwrap_err().contains("expected WIDTHxHEIGHT"), "{bad}");
        }
        assert!(parse_size("0x5").unwrap_err().contains("at least 1"));
        assert!(parse_size("16385x1").unwrap_err().contains("limit of 16384 pixels"));
        // The user's digits, not a saturated u32 (issue 28: 99999999999x1 read as 4294967295x1).
        assert_eq!(parse_size("99999999999x1").unwrap_err(), "99999999999x1: a side is over the limit of 16384 pixels");
        assert!(parse_size("99999999999999999999x1").unwrap_err().starts_with("99999999999999999999x1: a side"));
        assert!(parse_size("1x4294967296").unwrap_err().starts_with("1x4294967296: a side"));
        assert!(parse_size("16384x16384").unwrap_err().contains("over the limit of 67108864"));
        assert_eq!(parse_size("16384x4096"), Ok(Size { width: 16384, height: 4096 }));
    }

    #[test]
    fn model_keeps_the_scenes_ambient_and_viewer() {
        let scene = LightingModel { ambient: illum_core::Color::splat(0.5), local_viewer: true, ..Default::default() };
        let gl = ModelArg::Opengl.apply(&scene);
        assert_eq!(gl, LightingModel { ambient: scene.ambient, local_viewer: true, ..LightingModel::opengl() });
        assert_eq!(ModelArg::Phong.apply(&LightingModel::opengl()), LightingModel::lecture_phong());
    }

    #[test]
    fn the_command_line_is_well_formed() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }
}
