//! Golden-image tests: compare a rendered image with a reviewed PNG within a stated tolerance,
//! write pictures of the difference on failure, rewrite the PNG on request.

use std::fmt;
use std::path::{Path, PathBuf};

use illum_core::color::to_unorm8;
use illum_core::{Color, Image};
use illum_imageio::{ImageError, Transfer, load_png, save};

use crate::DiffStats;

/// How far an image may be from its golden: at most the share `bad_pixels` (0 to 1) of pixels may
/// have a channel that differs by more than `channel` (on the [0, 1] scale; 2.0 / 255.0 is two
/// 8-bit steps).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Largest difference in a channel that still counts as equal, on the [0, 1] scale.
    pub channel: f32,
    /// Largest share of pixels, 0 to 1, allowed to differ by more than `channel`.
    pub bad_pixels: f32,
}

impl Tolerance {
    /// Every pixel equal after 8-bit quantisation.
    pub const EXACT: Tolerance = Tolerance { channel: 0.0, bad_pixels: 0.0 };

    /// `channel` in whole 8-bit steps (a pixel is bad when a channel differs by more than this).
    #[must_use]
    pub fn channel_steps(self) -> u8 {
        // The small allowance makes 2.0 / 255.0 mean two steps despite rounding in the product.
        (self.channel * 255.0 + 1e-3).clamp(0.0, 255.0) as u8
    }
}

/// Why a golden comparison failed.
#[derive(Debug, thiserror::Error)]
pub enum GoldenError {
    /// The name is not a plain file stem (letters, digits, `_`, `-`).
    #[error("golden name `{name}` must contain only letters, digits, `_` and `-`")]
    BadName {
        /// The name given.
        name: String,
    },
    /// No golden file yet.
    #[error(
        "golden image {} does not exist; the actual image is in {}; run with UPDATE_GOLDEN=1 to accept it",
        .golden.display(), .actual.display()
    )]
    Missing {
        /// Where the golden should be.
        golden: PathBuf,
        /// Where the actual image was written.
        actual: PathBuf,
    },
    /// The golden has another size.
    #[error(
        "golden image {} is {}x{} but the image is {}x{}; the actual image is in {}; \
         run with UPDATE_GOLDEN=1 to accept it",
        .golden.display(), .expected.0, .expected.1, .found.0, .found.1, .actual.display()
    )]
    SizeMismatch {
        /// The golden file.
        golden: PathBuf,
        /// The golden's size.
        expected: (u32, u32),
        /// The image's size.
        found: (u32, u32),
        /// Where the actual image was written.
        actual: PathBuf,
    },
    /// Too many pixels are out of tolerance.
    #[error("{0}")]
    Differs(Box<Mismatch>),
    /// The golden could not be read, or a golden or diff image could not be written.
    #[error(transparent)]
    Image(#[from] ImageError),
}

/// The details of a failed comparison, with the pictures written for review.
#[derive(Debug)]
pub struct Mismatch {
    /// The golden file.
    pub golden: PathBuf,
    /// The statistics of the difference.
    pub stats: DiffStats,
    /// The tolerance that was exceeded.
    pub tolerance: Tolerance,
    /// The rendered image, as PNG.
    pub actual: PathBuf,
    /// A copy of the golden.
    pub expected: PathBuf,
    /// The difference picture: magenta where over tolerance, amplified grey where under.
    pub diff: PathBuf,
}

impl fmt::Display for Mismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let steps = self.tolerance.channel_steps();
        let (n_bad, n) = (self.stats.n_over(steps), self.stats.n_pixels());
        writeln!(
            f,
            "image differs from golden {}: {n_bad} of {n} pixels ({:.3} %) differ by more than {steps}/255 \
             (allowed {:.3} %); max difference {}/255, RMSE {:.3}/255",
            self.golden.display(),
            100.0 * n_bad as f64 / n.max(1) as f64,
            100.0 * self.tolerance.bad_pixels,
            self.stats.max_diff(),
            self.stats.rmse(),
        )?;
        writeln!(f, "  actual:   {}", self.actual.display())?;
        writeln!(f, "  expected: {}", self.expected.display())?;
        writeln!(f, "  diff:     {} (magenta: over tolerance)", self.diff.display())?;
        write!(f, "  run with UPDATE_GOLDEN=1 to accept the actual image")
    }
}

/// What a successful check did.
#[derive(Debug)]
pub enum GoldenOutcome {
    /// The image matched within tolerance.
    Matched(DiffStats),
    /// Update mode: the golden was missing or differed and has been (re)written.
    Updated(PathBuf),
}

/// A directory of golden PNGs, with where to put diff pictures and whether to rewrite goldens.
#[derive(Clone, Debug)]
pub struct GoldenDir {
    dir: PathBuf,
    diff_dir: PathBuf,
    update: bool,
}

impl GoldenDir {
    /// Goldens in `dir` (usually `crates/<crate>/tests/golden`). Diff pictures go to
    /// `<target dir>/golden-diff/<crate>/`; goldens are rewritten when the environment variable
    /// `UPDATE_GOLDEN` is `1`.
    #[must_use]
    pub fn new(dir: impl Into<PathBuf>) -> GoldenDir {
        let dir = dir.into();
        let crate_name = dir.parent().and_then(Path::parent).and_then(Path::file_name).unwrap_or_default();
        let diff_dir = target_dir().join("golden-diff").join(crate_name);
        GoldenDir { dir, diff_dir, update: std::env::var_os("UPDATE_GOLDEN").is_some_and(|v| v == "1") }
    }

    /// The same goldens with diff pictures written to `diff_dir` instead.
    #[must_use]
    pub fn with_diff_dir(self, diff_dir: impl Into<PathBuf>) -> GoldenDir {
        GoldenDir { diff_dir: diff_dir.into(), ..self }
    }

    /// The same goldens, rewritten on mismatch (`true`) or only compared (`false`), whatever the
    /// environment says.
    #[must_use]
    pub fn updating(self, update: bool) -> GoldenDir {
        GoldenDir { update, ..self }
    }

    /// The path of golden `name`.
    #[must_use]
    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(format!("{name}.png"))
    }

    /// Compares `image` with golden `name` (quantised to 8 bits as the PNG stores it).
    ///
    /// # Errors
    /// [`GoldenError`] when the golden is missing, of another size or too different (not in
    /// update mode; then the actual, expected and diff PNGs are written), or on I/O failure.
    pub fn check(&self, image: &Image, name: &str, tolerance: Tolerance) -> Result<GoldenOutcome, GoldenError> {
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
            return Err(GoldenError::BadName { name: name.to_owned() });
        }
        let golden = self.path(name);
        let actual_path = self.diff_dir.join(format!("{name}.actual.png"));
        let expected = if golden.exists() { Some(load_png(&golden, Transfer::Identity)?) } else { None };
        let stats = expected.as_ref().and_then(|e| DiffStats::between(image, e).ok());
        if self.update {
            if stats.as_ref().is_some_and(DiffStats::is_identical) {
                return Ok(GoldenOutcome::Matched(stats.expect("checked just above")));
            }
            std::fs::create_dir_all(&self.dir).map_err(|source| ImageError::Create { path: golden.clone(), source })?;
            save(image, &golden, Transfer::Identity)?;
            return Ok(GoldenOutcome::Updated(golden));
        }
        let write_actual = || -> Result<(), GoldenError> {
            std::fs::create_dir_all(&self.diff_dir)
                .map_err(|source| ImageError::Create { path: actual_path.clone(), source })?;
            Ok(save(image, &actual_path, Transfer::Identity)?)
        };
        let (expected, stats) = match (expected, stats) {
            (None, _) => {
                write_actual()?;
                return Err(GoldenError::Missing { golden, actual: actual_path });
            }
            (Some(e), None) => {
                write_actual()?;
                return Err(GoldenError::SizeMismatch {
                    golden,
                    expected: (e.width, e.height),
                    found: (image.width, image.height),
                    actual: actual_path,
                });
            }
            (Some(e), Some(s)) => (e, s),
        };
        let steps = tolerance.channel_steps();
        if stats.n_over(steps) as f64 <= f64::from(tolerance.bad_pixels) * stats.n_pixels() as f64 {
            return Ok(GoldenOutcome::Matched(stats));
        }
        write_actual()?;
        let expected_path = self.diff_dir.join(format!("{name}.expected.png"));
        let diff_path = self.diff_dir.join(format!("{name}.diff.png"));
        save(&expected, &expected_path, Transfer::Identity)?;
        save(&diff_image(image, &expected, steps), &diff_path, Transfer::Identity)?;
        Err(GoldenError::Differs(Box::new(Mismatch {
            golden,
            stats,
            tolerance,
            actual: actual_path,
            expected: expected_path,
            diff: diff_path,
        })))
    }

    /// [`GoldenDir::check`], panicking with the error's message (a test failure) unless it passes.
    pub fn assert(&self, image: &Image, name: &str, tolerance: Tolerance) {
        if let Err(e) = self.check(image, name, tolerance) {
            panic!("{e}");
        }
    }
}

/// Asserts that `image` matches golden `name` in `golden_dir` within `tolerance`; see
/// [`GoldenDir`]. The [`assert_golden!`](crate::assert_golden) macro supplies the calling crate's
/// `tests/golden`.
pub fn assert_golden_in(golden_dir: impl Into<PathBuf>, image: &Image, name: &str, tolerance: Tolerance) {
    GoldenDir::new(golden_dir).assert(image, name, tolerance);
}

/// The build's target directory: `CARGO_TARGET_DIR` if set, else the directory above the test
/// executable's `<profile>/deps/`, else the system temporary directory.
fn target_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("CARGO_TARGET_DIR") {
        return PathBuf::from(dir);
    }
    std::env::current_exe()
        .ok()
        .and_then(|exe| {
            let deps = exe.ancestors().find(|p| p.file_name().is_some_and(|n| n == "deps"))?.to_owned();
            Some(deps.parent()?.parent()?.to_owned())
        })
        .unwrap_or_else(std::env::temp_dir)
}

/// The difference picture: magenta where a channel differs by more than `steps`, grey amplified
/// ×16 where it differs by less, and the expected image at a fifth of its brightness where equal,
/// so that the differences can be placed.
fn diff_image(actual: &Image, expected: &Image, steps: u8) -> Image {
    let pixels = actual
        .pixels
        .iter()
        .zip(&expected.pixels)
        .map(|(&a, &e)| {
            let d = a.to_array().into_iter().zip(e.to_array()).map(|(x, y)| to_unorm8(x).abs_diff(to_unorm8(y)));
            let d = d.max().unwrap_or(0);
            match d {
                0 => e.clamp01() * 0.2,
                d if d > steps => Color::new(1.0, 0.0, 1.0),
                d => Color::splat((f32::from(d) * 16.0 / 255.0).min(1.0)),
            }
        })
        .collect();
    Image { width: actual.width, height: actual.height, pixels }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channel_tolerance_counts_whole_steps() {
        let steps = |channel| Tolerance { channel, bad_pixels: 0.0 }.channel_steps();
        assert_eq!(steps(2.0 / 255.0), 2);
        assert_eq!(steps(0.5 / 255.0), 0);
        assert_eq!(steps(1.0), 255);
        assert_eq!(steps(-1.0), 0);
    }

    #[test]
    fn diff_pictures_go_under_the_target_dir_by_crate() {
        let g = GoldenDir::new("/repo/crates/raster/tests/golden");
        assert!(g.diff_dir.ends_with("golden-diff/raster"), "{}", g.diff_dir.display());
        assert!(g.diff_dir.starts_with(target_dir()));
        assert_eq!(g.path("x"), Path::new("/repo/crates/raster/tests/golden/x.png"));
    }
}
