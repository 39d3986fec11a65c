//! Atomic file replacement: write a temporary file beside the target, flush it to disk, rename
//! it over the target. A reader sees the old file or the new one, never a half-written one, and
//! a failed write leaves the old file as it was.

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::ImageError;

/// Distinguishes temporary files made by one process; with the process id it makes the name
/// unique among live writers.
static NEXT_TEMP: AtomicU64 = AtomicU64::new(0);

/// Creates a new temporary file in `dir` named after `file_name`, never reusing an existing
/// name (a leftover of a crashed process with the same id is skipped).
fn create_temp(dir: &Path, file_name: &str) -> io::Result<(PathBuf, File)> {
    loop {
        let n = NEXT_TEMP.fetch_add(1, Ordering::Relaxed);
        let temp = dir.join(format!(".{file_name}.{}.{n}.tmp", std::process::id()));
        match OpenOptions::new().write(true).create_new(true).open(&temp) {
            Ok(file) => return Ok((temp, file)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {}
            Err(e) => return Err(e),
        }
    }
}

/// Writes `path` atomically with `write`, which receives a buffered writer on a temporary file
/// in the same directory (so that the final rename does not cross file systems).
///
/// The temporary file is flushed and `fsync`ed before the rename, so that a crash cannot leave a
/// renamed but empty file. On any error, the writer's or the file system's, the temporary file is
/// removed and an existing file at `path` is left untouched. A symbolic link at `path` is
/// replaced by a regular file, not followed.
pub(crate) fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<(), ImageError>,
) -> Result<(), ImageError> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let file_name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let (temp, file) =
        create_temp(dir, &file_name).map_err(|source| ImageError::Create { path: path.to_owned(), source })?;
    let result = finish(path, &temp, file, write);
    if result.is_err() {
        // Best effort: the error being returned is the one worth reporting.
        let _ = fs::remove_file(&temp);
    }
    result
}

/// Everything after the temporary file exists: write, flush, sync, rename.
fn finish(
    path: &Path,
    temp: &Path,
    file: File,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<(), ImageError>,
) -> Result<(), ImageError> {
    let io_error = |source| ImageError::Write { path: path.to_owned(), source };
    let mut writer = BufWriter::new(file);
    write(&mut writer)?;
    writer.flush().map_err(io_error)?;
    let file = writer.into_inner().map_err(|e| io_error(e.into_error()))?;
    file.sync_all().map_err(io_error)?;
    drop(file);
    fs::rename(temp, path).map_err(|source| ImageError::Replace { path: path.to_owned(), source })?;
    // Make the rename itself durable. Not every file system lets a directory be opened and
    // synced; the new file is in place either way, so a failure here is not an error.
    #[cfg(unix)]
    if let Ok(d) = File::open(path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."))) {
        let _ = d.sync_all();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh empty directory under the system's temporary directory.
    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("illum-imageio-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).expect("the system temporary directory is writable");
        dir
    }

    /// The names in `dir`, sorted.
    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .expect("scratch directory exists")
            .map(|e| e.expect("readable entry").file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn replaces_the_target_and_leaves_no_temporary_file() {
        let dir = scratch("replace");
        let target = dir.join("a.bin");
        fs::write(&target, b"old").unwrap();
        write_atomic(&target, |w| w.write_all(b"new").map_err(|e| panic!("{e}"))).unwrap();
        assert_eq!(fs::read(&target).unwrap(), b"new");
        assert_eq!(names(&dir), ["a.bin"]);
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_failing_writer_leaves_the_old_file_and_no_temporary_file() {
        let dir = scratch("failing-writer");
        let target = dir.join("a.bin");
        fs::write(&target, b"old").unwrap();
        let err = write_atomic(&target, |w| {
            w.write_all(&[7; 100_000]).unwrap();
            Err(ImageError::Write { path: target.clone(), source: io::Error::other("encoder gave up") })
        })
        .unwrap_err();
        assert!(err.to_string().contains("a.bin"), "{err}");
        assert_eq!(fs::read(&target).unwrap(), b"old");
        assert_eq!(names(&dir), ["a.bin"]);
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_failing_rename_removes_the_temporary_file() {
        // Renaming a file over a directory fails (EISDIR) after the data has been written.
        let dir = scratch("failing-rename");
        let target = dir.join("taken");
        fs::create_dir(&target).unwrap();
        fs::write(target.join("inside"), b"keep").unwrap();
        let err = write_atomic(&target, |w| w.write_all(b"new").map_err(|e| panic!("{e}"))).unwrap_err();
        assert!(matches!(err, ImageError::Replace { .. }), "{err:?}");
        assert!(err.to_string().contains("taken"), "{err}");
        assert_eq!(names(&dir), ["taken"]);
        assert_eq!(fs::read(target.join("inside")).unwrap(), b"keep");
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_missing_directory_is_an_error_naming_the_path() {
        let dir = scratch("missing-dir");
        let target = dir.join("no/such/dir/a.bin");
        let err = write_atomic(&target, |_| panic!("never called")).unwrap_err();
        assert!(matches!(err, ImageError::Create { .. }), "{err:?}");
        assert!(err.to_string().contains("no/such/dir/a.bin"), "{err}");
        fs::remove_dir_all(dir).unwrap();
    }

    /// A directory no one may create files in, not even root (permission bits do not stop root,
    /// so a `chmod 555` test would pass vacuously under it): procfs.
    #[cfg(target_os = "linux")]
    #[test]
    fn a_non_writable_directory_leaves_the_existing_file_untouched() {
        let target = Path::new("/proc/version");
        let before = fs::read(target).unwrap();
        let err = write_atomic(target, |_| panic!("never called")).unwrap_err();
        assert!(err.to_string().contains("/proc/version"), "{err}");
        assert_eq!(fs::read(target).unwrap(), before);
    }
}
