//! `illum render --shading path|raytrace` on the CLI's side: render-farm parts (`--region`,
//! `--tile`, `--spp-range`, written as `.illumpart` files for `illum merge`), progressive
//! passes with a live `--preview` image and a `--checkpoint` part that an interrupt leaves
//! complete, and the `--stats` report (stats.rs).
//!
//! The path tracer's sums are integers (illum_pathtrace::Accumulator), so passes, tiles and
//! sample ranges all add up to the bits of one run; docs/farm.md describes the workflow.

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use clap::Args;
use illum_core::Image;
use illum_imageio::Transfer;
use illum_pathtrace::{Accumulator, MAX_SPP, Part, PartHeader, PathTracer, Region};
use illum_raytrace::Whitted;
use illum_scene::{Progress, Scene};
use illum_trace::{Geometry, TraceStats};

use crate::progress::Bar;
use crate::signals;
use crate::stats::Report;

/// The extension of part files.
pub const PART_EXTENSION: &str = "illumpart";

/// Samples per pass at most when `--pass-spp` is not given.
pub const DEFAULT_PASS_SPP: u32 = 16;

/// `illum render`'s options for farms, progressive rendering and statistics.
#[derive(Clone, Debug, Args)]
pub struct FarmArgs {
    /// Path tracing: render only the pixels x0 ≤ x < x1, y0 ≤ y < y1 (row 0 at the top), into a
    /// part file (`-o NAME.illumpart`) for `illum merge`.
    #[arg(long, value_name = "x0,y0,x1,y1", value_parser = parse_region, conflicts_with = "tile")]
    pub region: Option<Region>,
    /// Path tracing: render tile I of N (0-based bands of rows, together covering the image
    /// once) into a part file for `illum merge`.
    #[arg(long, value_name = "I/N", value_parser = parse_tile)]
    pub tile: Option<(u32, u32)>,
    /// Path tracing: render the sample indices A ≤ s < B of each pixel (instead of 0..--spp)
    /// into a part file for `illum merge`; ranges of different runs add up.
    #[arg(long, value_name = "A..B", value_parser = parse_spp_range, conflicts_with = "spp")]
    pub spp_range: Option<Range<u32>>,
    /// Path tracing: after every pass, write the samples so far as a part file (.illumpart),
    /// atomically; an interrupted render leaves the last one complete.
    #[arg(long, value_name = "FILE")]
    pub checkpoint: Option<PathBuf>,
    /// Path tracing: after every pass, write the image so far (.png or .exr), atomically.
    #[arg(long, value_name = "FILE")]
    pub preview: Option<PathBuf>,
    /// Path tracing with --checkpoint or --preview: the most samples per pixel in one pass;
    /// passes grow 1, 1, 2, 4, … up to it [default: 16].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub pass_spp: Option<u32>,
    /// Ray and path tracing: print rays, rays per pixel, rays/s and the BVH's build time and
    /// memory to stdout at the end of the run.
    #[arg(long)]
    pub stats: bool,
}

impl FarmArgs {
    /// The option given that makes the output a part, if any.
    fn part_only(&self) -> Option<&'static str> {
        [
            (self.region.is_some(), "--region"),
            (self.tile.is_some(), "--tile"),
            (self.spp_range.is_some(), "--spp-range"),
        ]
        .into_iter()
        .find_map(|(given, flag)| given.then_some(flag))
    }
}

/// Is `path` a part file (by its extension)?
pub fn is_part(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case(PART_EXTENSION))
}

/// Parses `x0,y0,x1,y1`.
///
/// # Errors
/// A message naming the value unless it is four integers with x0 < x1 and y0 < y1.
pub fn parse_region(s: &str) -> Result<Region, String> {
    let v: Vec<u32> = s
        .split(',')
        .map(|t| t.trim().parse::<u32>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("`{s}` is not a region; expected x0,y0,x1,y1, e.g. 0,0,64,32"))?;
    let [x0, y0, x1, y1] = v[..] else {
        return Err(format!("`{s}` is not a region; expected four numbers x0,y0,x1,y1"));
    };
    if x0 >= x1 || y0 >= y1 {
        return Err(format!("region `{s}` is empty: it needs x0 < x1 and y0 < y1"));
    }
    Ok(Region { x0, y0, x1, y1 })
}

/// Parses `i/n` with i < n.
///
/// # Errors
/// A message naming the value otherwise.
pub fn parse_tile(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("`{s}` is not a tile; expected I/N with 0 ≤ I < N, e.g. 3/16");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n) = (i.parse::<u32>().map_err(|_| bad())?, n.parse::<u32>().map_err(|_| bad())?);
    if i >= n {
        return Err(format!("tile `{s}`: I must be less than N (tiles are numbered from 0)"));
    }
    Ok((i, n))
}

/// Parses `a..b` with a < b ≤ [`MAX_SPP`].
///
/// # Errors
/// A message naming the value otherwise.
pub fn parse_spp_range(s: &str) -> Result<Range<u32>, String> {
    let bad = || format!("`{s}` is not a sample range; expected A..B, e.g. 0..64");
    let (a, b) = s.split_once("..").ok_or_else(bad)?;
    let (a, b) = (a.parse::<u32>().map_err(|_| bad())?, b.parse::<u32>().map_err(|_| bad())?);
    if a >= b {
        return Err(format!("sample range `{s}` is empty: it needs A < B"));
    }
    if b > MAX_SPP {
        return Err(format!("sample range `{s}` ends past the limit of {MAX_SPP} samples per pixel"));
    }
    Ok(a..b)
}

/// Checks, before any work, the files `render` will write for the path tracer: the output
/// (a part or an image), the checkpoint (a part) and the preview (an image).
pub fn check_outputs(args: &FarmArgs, output: &Path) -> Result<()> {
    if is_part(output) {
        crate::check_writable(output)?;
    } else {
        if let Some(flag) = args.part_only() {
            bail!(
                "{flag} renders a part for `illum merge`: name the output FILE.{PART_EXTENSION}, not {}",
                output.display()
            );
        }
        crate::check_output(output)?;
    }
    if let Some(c) = &args.checkpoint {
        if !is_part(c) {
            bail!("--checkpoint {}: a checkpoint is a part file; name it FILE.{PART_EXTENSION}", c.display());
        }
        crate::check_writable(c)?;
    }
    if let Some(p) = &args.preview {
        crate::check_output(p).with_context(|| format!("--preview {}", p.display()))?;
    }
    Ok(())
}

/// What one render made, for the summary line.
pub struct Rendered {
    /// Width of the image.
    pub width: u32,
    /// Height of the image.
    pub height: u32,
    /// Wall time: for the tracers from the start of the BVH build to the end of the last pass.
    pub seconds: f64,
}

/// Renders `scene` with the path tracer under `args`, writing the output (an image or a part;
/// nothing for `None`) and the progressive files.
pub fn render_path(
    tracer: PathTracer,
    scene: &Scene,
    args: &FarmArgs,
    output: Option<&Path>,
    srgb: bool,
    pool: &rayon::ThreadPool,
    bar: &Bar,
) -> Result<Rendered> {
    let (w, h) = (scene.render.width, scene.render.height);
    let (region, tile) = match (args.region, args.tile) {
        (Some(r), _) => {
            if r.x1 > w || r.y1 > h {
                bail!("--region {},{},{},{} is not inside the {w}x{h} image", r.x0, r.y0, r.x1, r.y1);
            }
            (r, None)
        }
        (None, Some((i, n))) => {
            if n > h {
                bail!("--tile {i}/{n}: the {w}x{h} image has only {h} rows, fewer than {n} tiles");
            }
            (Region::tile(w, h, i, n).expect("parse_tile checked i < n"), Some((i, n)))
        }
        (None, None) => (Region::full(w, h), None),
    };
    let samples = args.spp_range.clone().unwrap_or(0..tracer.spp);
    let tracer = PathTracer { spp: samples.end, ..tracer };
    tracer.check().map_err(|e| anyhow::anyhow!("{e}"))?;
    // Hashing the scene's text takes time on big meshes: once, and only when a part is written.
    let fingerprint = std::cell::OnceCell::new();
    let header = |done: u32| PartHeader {
        width: w,
        height: h,
        region,
        samples: samples.start..done,
        seed: tracer.seed,
        max_depth: tracer.max_depth,
        fingerprint: *fingerprint.get_or_init(|| tracer.fingerprint(scene)),
        tile,
    };
    let transfer = if srgb { Transfer::Srgb } else { Transfer::Identity };
    let progressive = args.checkpoint.is_some() || args.preview.is_some();
    let pass_cap = args.pass_spp.unwrap_or(DEFAULT_PASS_SPP);
    let start = Instant::now();
    let geometry = pool.install(|| Geometry::new(scene));
    let progress = Passes { bar, started: AtomicBool::new(false) };
    bar.start(region.n_pixels() * u64::from(samples.end - samples.start), "samples");
    progress.started.store(true, Ordering::Relaxed);
    // The region's samples so far, of the region's size (a tile of a huge image needs only the
    // tile's memory).
    let mut total = Accumulator::new(region.x1 - region.x0, region.y1 - region.y0);
    let mut trace = TraceStats::default();
    let mut tracing = Duration::ZERO;
    let mut done = samples.start;
    while done < samples.end {
        let n = if progressive { (done - samples.start).clamp(1, pass_cap) } else { samples.end - done };
        let pass = done..(done + n).min(samples.end);
        let t = Instant::now();
        let (acc, stats) = pool.install(|| tracer.accumulate_region(scene, &geometry, region, pass.clone(), &progress));
        tracing += t.elapsed();
        total.merge(&acc).expect("every pass accumulates the same region");
        trace = add(trace, stats);
        done = pass.end;
        if let Some(p) = &args.preview {
            let image = image_of(&total, region, scene);
            signals::save_image(&image, p, transfer)?;
        }
        if let Some(c) = &args.checkpoint {
            let bytes = part_bytes(&Part { header: header(done), accumulator: total.clone() });
            // The note changes under the same lock, so an interrupt never reports a checkpoint
            // other than the one on disk.
            signals::while_writing(|| {
                illum_imageio::write_file(c, &bytes)?;
                signals::set_note(format!("{} holds samples {}..{done}", c.display(), samples.start));
                anyhow::Ok(())
            })?;
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    bar.finish();
    match output {
        Some(output) if is_part(output) => {
            signals::write_bytes(output, &part_bytes(&Part { header: header(samples.end), accumulator: total }))?;
        }
        Some(output) => {
            let image = image_of(&total, region, scene);
            signals::save_image(&image, output, transfer)?;
        }
        None => {}
    }
    if args.stats {
        let report = Report::new(&geometry, trace, region.n_pixels(), samples.end - samples.start, tracing);
        print!("{}", report.describe(pool.current_num_threads()));
    }
    Ok(Rendered { width: w, height: h, seconds })
}

/// Renders `scene` with the Whitted tracer, writing the image (nothing for `None`).
pub fn render_whitted(
    whitted: &Whitted,
    scene: &Scene,
    stats: bool,
    output: Option<&Path>,
    srgb: bool,
    pool: &rayon::ThreadPool,
    bar: &Bar,
) -> Result<Rendered> {
    let start = Instant::now();
    let geometry = pool.install(|| Geometry::new(scene));
    let t = Instant::now();
    let (image, trace) = pool.install(|| whitted.render_with(scene, &geometry, bar));
    let tracing = t.elapsed();
    let seconds = start.elapsed().as_secs_f64();
    bar.finish();
    let transfer = if srgb { Transfer::Srgb } else { Transfer::Identity };
    if let Some(output) = output {
        signals::save_image(&image, output, transfer)?;
    }
    if stats {
        let spp = whitted.clamped().samples_per_side.pow(2);
        let n_pixels = u64::from(image.width) * u64::from(image.height);
        print!("{}", Report::new(&geometry, trace, n_pixels, spp, tracing).describe(pool.current_num_threads()));
    }
    Ok(Rendered { width: image.width, height: image.height, seconds })
}

/// The image of `region`'s accumulator `acc` in the whole picture: the background elsewhere.
fn image_of(acc: &Accumulator, region: Region, scene: &Scene) -> Image {
    let background = scene.render.background;
    let inside = acc.to_image(background);
    if region == Region::full(scene.render.width, scene.render.height) {
        return inside;
    }
    let mut image = Image::new(scene.render.width, scene.render.height, background);
    for y in 0..inside.height {
        for x in 0..inside.width {
            image.set(region.x0 + x, region.y0 + y, inside.get(x, y));
        }
    }
    image
}

/// The bytes of `part`'s file, encoded in memory (so that only their write holds off an
/// interrupt).
pub fn part_bytes(part: &Part) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(512 + 16 + 28 * part.accumulator.counts().len());
    part.encode(&mut bytes).expect("encoding into memory cannot fail");
    bytes
}

/// Reads the part file at `path`, naming it in every error.
pub fn read_part(path: &Path) -> Result<Part> {
    let file = std::fs::File::open(path).with_context(|| format!("cannot read {}", path.display()))?;
    Part::decode(std::io::BufReader::new(file)).with_context(|| format!("{}: not a valid part file", path.display()))
}

/// The sum of two ray counts.
fn add(a: TraceStats, b: TraceStats) -> TraceStats {
    TraceStats {
        primary_rays: a.primary_rays + b.primary_rays,
        secondary_rays: a.secondary_rays + b.secondary_rays,
        shadow_rays: a.shadow_rays + b.shadow_rays,
    }
}

/// The passes of one render on one bar: the first `start` sets the total of all passes, later
/// ones (each pass starts its own count) are ignored, so the bar's ETA covers the whole render.
struct Passes<'a> {
    bar: &'a Bar,
    started: AtomicBool,
}

impl Progress for Passes<'_> {
    fn start(&self, total: u64, unit: &str) {
        if !self.started.swap(true, Ordering::Relaxed) {
            self.bar.start(total, unit);
        }
    }

    fn advance(&self, n: u64) {
        self.bar.advance(n);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn farm_values_parse_and_bad_ones_are_named() {
        assert_eq!(parse_region("1,2,30,40"), Ok(Region { x0: 1, y0: 2, x1: 30, y1: 40 }));
        assert!(parse_region("1,2,3").unwrap_err().contains("four numbers"));
        assert!(parse_region("a,b,c,d").unwrap_err().contains("`a,b,c,d` is not a region"));
        assert!(parse_region("5,0,5,9").unwrap_err().contains("empty"));
        assert_eq!(parse_tile("3/16"), Ok((3, 16)));
        assert!(parse_tile("16/16").unwrap_err().contains("less than N"));
        assert!(parse_tile("3").unwrap_err().contains("expected I/N"));
        assert_eq!(parse_spp_range("16..32"), Ok(16..32));
        assert!(parse_spp_range("32..16").unwrap_err().contains("empty"));
        assert!(parse_spp_range("0-16").unwrap_err().contains("expected A..B"));
        assert!(parse_spp_range("0..99999999").unwrap_err().contains("limit of 16777216"));
        assert!(is_part(Path::new("a/t3.illumpart")) && !is_part(Path::new("t3.exr")));
    }

    #[test]
    fn later_passes_do_not_restart_the_bar() {
        let bar = Bar::new(true);
        let p = Passes { bar: &bar, started: AtomicBool::new(false) };
        p.start(100, "samples");
        p.advance(40);
        p.start(60, "samples");
        p.advance(60);
        assert_eq!(bar.position_and_length(), (100, Some(100)));
    }
}
