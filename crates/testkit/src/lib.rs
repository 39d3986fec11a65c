//! illum-testkit: what illum's tests share. Golden-image comparison with a stated
//! [`Tolerance`] ([`assert_golden!`], [`GoldenDir`]), difference statistics in 8-bit steps
//! ([`DiffStats`]: RMSE, largest difference, share within k/255) and a seeded generator for
//! property tests ([`SplitMix64`]).
//!
//! Goldens live in each crate's `tests/golden/<name>.png`, stored as 8-bit PNG with values
//! written as they are (GL's UNORM8 rounding), and images are compared after the same
//! quantisation. On failure the actual, expected and diff PNGs go to
//! `<target dir>/golden-diff/<crate>/` and the panic message names them with the statistics;
//! `UPDATE_GOLDEN=1 cargo test` rewrites the goldens that are missing or differ, to be reviewed
//! as pictures before committing.
//!
//! ```
//! use illum_core::{Color, Image};
//! use illum_testkit::{DiffStats, SplitMix64, Tolerance};
//! let a = Image::new(4, 4, Color::splat(0.5));
//! let mut b = a.clone();
//! b.set(0, 0, Color::splat(0.5 + 3.0 / 255.0));
//! let stats = DiffStats::between(&a, &b).unwrap();
//! assert_eq!(stats.max_diff(), 3);
//! assert_eq!(stats.share_within(2), 15.0 / 16.0);
//! // One pixel in sixteen over 2/255 is within a 10 % allowance.
//! let tol = Tolerance { channel: 2.0 / 255.0, bad_pixels: 0.1 };
//! assert!(stats.n_over(tol.channel_steps()) as f32 <= tol.bad_pixels * 16.0);
//! assert_eq!(SplitMix64::new(0).next_u64(), 0xe220_a839_7b1d_cdaf);
//! ```

mod golden;
mod rng;
mod stats;

pub use golden::{GoldenDir, GoldenError, GoldenOutcome, Mismatch, Tolerance, assert_golden_in};
pub use rng::SplitMix64;
pub use stats::{DiffStats, SizeMismatch};

/// Asserts that an image matches the calling crate's golden `tests/golden/<name>.png` within a
/// [`Tolerance`]: `assert_golden!(&image, "gouraud_sphere", Tolerance { channel: 2.0 / 255.0,
/// bad_pixels: 0.001 })`. The directory comes from the caller's `CARGO_MANIFEST_DIR` at compile
/// time, so each crate's tests use their own goldens.
#[macro_export]
macro_rules! assert_golden {
    ($image:expr, $name:expr, $tolerance:expr $(,)?) => {
        $crate::assert_golden_in(
            ::std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join("golden"),
            $image,
            $name,
            $tolerance,
        )
    };
}
