//! illum-imageio: writes illum's images to disk and reads PNGs back for golden tests.
//!
//! An [`Image`] is linear RGB f32. [`save`] picks the format by the file's extension: `.png`
//! is 8-bit RGB through a [`Transfer`] ([`Transfer::Identity`], GL's framebuffer rounding, by
//! default; [`Transfer::Srgb`] for the global methods), `.exr` keeps the f32 values unchanged.
//! [`Format::from_path`] and [`check_writable`] let a caller reject an unknown extension or an
//! output that cannot be written before it spends time rendering. Every write is atomic: the
//! image is encoded in memory ([`encode`]), then the bytes are written to a temporary file beside
//! the target, synced and renamed over it ([`write_file`]), so the file appears complete or not
//! at all, a failed write leaves an existing file as it was, and the temporary file lives only
//! for the write itself. Errors name the path. [`font`] draws labels.
//!
//! ```
//! use illum_core::{Color, Image};
//! use illum_imageio::{decode_png, encode_png, Transfer};
//! let image = Image::new(2, 2, Color::new(0.5, 0.25, 1.0));
//! let mut bytes = Vec::new();
//! encode_png(&image, Transfer::Identity, &mut bytes).unwrap();
//! let back = decode_png(std::io::Cursor::new(bytes), Transfer::Identity).unwrap();
//! // 0.5·255 + 0.5 = 128, 0.25·255 + 0.5 = 64.25 → 64.
//! assert_eq!(back.get(1, 1), Color::new(128.0 / 255.0, 64.0 / 255.0, 1.0));
//! ```

mod atomic;
pub mod font;
mod openexr;
mod png;

use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

use illum_core::Image;

pub use crate::atomic::{STALE_AFTER, check_writable, remove_stale_temps};
pub use crate::openexr::encode_exr;
pub use crate::png::{MAX_DECODE_PIXELS, Transfer, decode_png, encode_png, to_rgb8};
pub use font::draw_text;

/// An image file format, chosen by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// 8-bit RGB PNG (`.png`).
    Png,
    /// OpenEXR with f32 RGB (`.exr`).
    Exr,
}

impl Format {
    /// The format for `path`'s extension (`.png` or `.exr`, in any case).
    ///
    /// # Errors
    /// [`ImageError::UnknownFormat`] for any other extension or none.
    pub fn from_path(path: &Path) -> Result<Format, ImageError> {
        let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
        match ext.as_deref() {
            Some("png") => Ok(Format::Png),
            Some("exr") => Ok(Format::Exr),
            _ => Err(ImageError::UnknownFormat { path: path.to_owned() }),
        }
    }
}

/// What can go wrong reading or writing an image file; every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// The extension is neither `.png` nor `.exr`.
    #[error("{}: unknown image format; the file name must end in .png or .exr", .path.display())]
    UnknownFormat {
        /// The offending path.
        path: PathBuf,
    },
    /// The directory the file would be written in does not exist.
    #[error("{}: the directory {} does not exist", .path.display(), .dir.display())]
    NoDirectory {
        /// The target path.
        path: PathBuf,
        /// Its directory.
        dir: PathBuf,
    },
    /// The target is a directory.
    #[error("{}: is a directory, not a file", .path.display())]
    IsADirectory {
        /// The target path.
        path: PathBuf,
    },
    /// The temporary file beside the target could not be created (missing or read-only directory).
    #[error("cannot create a file in the directory of {}", .path.display())]
    Create {
        /// The target path.
        path: PathBuf,
        /// The file system's error.
        #[source]
        source: std::io::Error,
    },
    /// Writing or syncing the temporary file failed.
    #[error("cannot write {}", .path.display())]
    Write {
        /// The target path.
        path: PathBuf,
        /// The file system's error.
        #[source]
        source: std::io::Error,
    },
    /// Renaming the finished temporary file over the target failed.
    #[error("cannot replace {}", .path.display())]
    Replace {
        /// The target path.
        path: PathBuf,
        /// The file system's error.
        #[source]
        source: std::io::Error,
    },
    /// The PNG encoder failed.
    #[error("cannot encode {} as PNG", .path.display())]
    EncodePng {
        /// The target path.
        path: PathBuf,
        /// The encoder's error.
        #[source]
        source: ::png::EncodingError,
    },
    /// The OpenEXR encoder failed. Its error is kept as text: the exr crate's I/O error repeats
    /// its cause in its own message, and encoding goes to memory, so it has no I/O error to give.
    #[error("cannot encode {} as OpenEXR: {message}", .path.display())]
    EncodeExr {
        /// The target path.
        path: PathBuf,
        /// The encoder's message.
        message: String,
    },
    /// The file could not be opened.
    #[error("cannot read {}", .path.display())]
    Read {
        /// The path.
        path: PathBuf,
        /// The file system's error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not a valid PNG.
    #[error("cannot decode {} as PNG", .path.display())]
    DecodePng {
        /// The path.
        path: PathBuf,
        /// The decoder's error.
        #[source]
        source: ::png::DecodingError,
    },
}

/// Encodes `image` in memory in the format of `path`'s extension: PNG (through `transfer`) or
/// EXR (unchanged f32, `transfer` ignored). `path` names the file in errors; nothing is written.
///
/// # Errors
/// An unknown extension, or the encoder's error (an empty image).
pub fn encode(image: &Image, path: &Path, transfer: Transfer) -> Result<Vec<u8>, ImageError> {
    // About the size of the result, so that the buffer rarely grows: 3 bytes a pixel for PNG
    // (compression makes it smaller), 12 and the offset table for EXR.
    let n_pixels = image.pixels.len();
    match Format::from_path(path)? {
        Format::Png => {
            let mut bytes = Vec::with_capacity(n_pixels * 3 + 1024);
            encode_png(image, transfer, &mut bytes)
                .map_err(|source| ImageError::EncodePng { path: path.to_owned(), source })?;
            Ok(bytes)
        }
        Format::Exr => {
            let mut bytes = std::io::Cursor::new(Vec::with_capacity(n_pixels * 12 + image.height as usize * 16 + 1024));
            encode_exr(image, &mut bytes)
                .map_err(|e| ImageError::EncodeExr { path: path.to_owned(), message: e.to_string() })?;
            Ok(bytes.into_inner())
        }
    }
}

/// Writes `image` to `path` atomically, as PNG (through `transfer`) or EXR (unchanged f32,
/// `transfer` ignored) by the extension: [`encode`], then [`write_file`].
///
/// # Errors
/// An unknown extension (before anything is written), or a failure to create, encode, write or
/// rename the file; in every case an existing file at `path` is left untouched.
pub fn save(image: &Image, path: &Path, transfer: Transfer) -> Result<(), ImageError> {
    write_file(path, &encode(image, path, transfer)?)
}

/// Writes `bytes` to `path` atomically: a temporary file beside it (`.NAME.PID.N.tmp`),
/// written, synced and renamed over `path`. Stale temporary files that killed writers left for
/// `path` are removed first ([`remove_stale_temps`]).
///
/// # Errors
/// A failure to create, write or rename the file, or `path` is a directory; an existing file at
/// `path` is left untouched.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), ImageError> {
    atomic::write_atomic(path, bytes)
}

/// Reads the PNG at `path` through `transfer` (see [`decode_png`]).
///
/// # Errors
/// The file cannot be opened or is not a valid PNG.
pub fn load_png(path: &Path, transfer: Transfer) -> Result<Image, ImageError> {
    let file = File::open(path).map_err(|source| ImageError::Read { path: path.to_owned(), source })?;
    decode_png(BufReader::new(file), transfer).map_err(|source| ImageError::DecodePng { path: path.to_owned(), source })
}

#[cfg(test)]
mod tests {
    use super::*;
    use illum_core::Color;
    use std::fs;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("illum-imageio-lib-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).expect("the system temporary directory is writable");
        dir
    }

    #[test]
    fn format_follows_the_extension_in_any_case() {
        assert_eq!(Format::from_path(Path::new("a/b.png")).unwrap(), Format::Png);
        assert_eq!(Format::from_path(Path::new("B.EXR")).unwrap(), Format::Exr);
        for bad in ["a.jpg", "png", "a.png.bak", "dir/"] {
            let err = Format::from_path(Path::new(bad)).unwrap_err();
            assert!(err.to_string().starts_with(bad.trim_end_matches('/')), "{err}");
            assert!(err.to_string().contains(".png or .exr"), "{err}");
        }
    }

    #[test]
    fn save_then_load_round_trips_a_png() {
        let dir = scratch("round-trip");
        let path = dir.join("x.png");
        let image = Image::new(5, 3, Color::new(1.0, 0.0, 0.2));
        save(&image, &path, Transfer::Identity).unwrap();
        assert_eq!(load_png(&path, Transfer::Identity).unwrap(), image);
        save(&image, &dir.join("x.exr"), Transfer::Identity).unwrap();
        write_file(&dir.join("x.bin"), b"bytes").unwrap();
        assert_eq!(fs::read(dir.join("x.bin")).unwrap(), b"bytes");
        assert_eq!(&fs::read(dir.join("x.exr")).unwrap()[..4], [0x76, 0x2f, 0x31, 0x01]); // EXR magic
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_failing_encoder_leaves_an_existing_file_untouched() {
        let dir = scratch("failing-encoder");
        for name in ["keep.png", "keep.exr"] {
            let path = dir.join(name);
            fs::write(&path, b"precious").unwrap();
            let err = save(&Image::new(0, 0, Color::BLACK), &path, Transfer::Identity).unwrap_err();
            assert!(matches!(err, ImageError::EncodePng { .. } | ImageError::EncodeExr { .. }), "{err:?}");
            assert!(err.to_string().contains(name), "{err}");
            assert!(std::error::Error::source(&err).is_none_or(|s| !err.to_string().contains(&s.to_string())));
            assert_eq!(fs::read(&path).unwrap(), b"precious");
        }
        let mut left: Vec<_> = fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        left.sort();
        assert_eq!(left, ["keep.exr", "keep.png"]);
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn load_errors_name_the_file() {
        let dir = scratch("load-errors");
        let missing = dir.join("missing.png");
        assert!(load_png(&missing, Transfer::Identity).unwrap_err().to_string().contains("missing.png"));
        let junk = dir.join("junk.png");
        fs::write(&junk, b"not a png").unwrap();
        let err = load_png(&junk, Transfer::Identity).unwrap_err();
        assert!(matches!(err, ImageError::DecodePng { .. }) && err.to_string().contains("junk.png"), "{err}");
        fs::remove_dir_all(dir).unwrap();
    }
}
