//! Atomic file replacement: encode in memory first, then write the bytes to a temporary file
//! beside the target, flush it to disk, rename it over the target. A reader sees the old file or
//! the new one, never a half-written one, and a failed write leaves the old file as it was.
//!
//! The temporary file exists only while finished bytes are written and synced (the *write
//! window*: milliseconds for a large PNG, docs/reliability.md), not while an image is encoded,
//! so that an interrupt waits only for that and a SIGKILL rarely lands inside it. A temporary
//! file that a killed writer did leave (`.NAME.PID.N.tmp`) is removed by the next write of the
//! same target once its process is gone ([`remove_stale_temps`]).

use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, SystemTime};

use crate::ImageError;

/// Distinguishes temporary files made by one process; with the process id it makes the name
/// unique among live writers.
static NEXT_TEMP: AtomicU64 = AtomicU64::new(0);

/// A temporary file of a process that no longer runs is removed only once it has not been
/// written for this long, so that a live writer on another machine sharing the folder (whose
/// process id means nothing here) is never disturbed while it writes.
pub const STALE_AFTER: Duration = Duration::from_secs(10);

/// The directory `path` is written in.
fn dir_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// The name of the target's temporary files without the process id and counter.
fn file_name_of(path: &Path) -> String {
    path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
}

/// The process id in `name` if it is one of our temporary files for `file_name`:
/// `.{file_name}.{pid}.{n}.tmp`.
fn temp_owner(name: &str, file_name: &str) -> Option<u32> {
    let rest = name.strip_prefix('.')?.strip_prefix(file_name)?.strip_prefix('.')?.strip_suffix(".tmp")?;
    let (pid, n) = rest.split_once('.')?;
    n.parse::<u64>().ok()?;
    pid.parse().ok()
}

/// Whether process `pid` runs on this machine (procfs; elsewhere every process counts as
/// running, so nothing is removed).
fn process_runs(pid: u32) -> bool {
    if cfg!(target_os = "linux") { Path::new("/proc").join(pid.to_string()).exists() } else { true }
}

/// Removes the temporary files for `path` left by writers that were killed inside their write
/// window: named as ours for this target, of a process id that is not running (and not ours),
/// untouched for [`STALE_AFTER`]. Returns how many were removed; errors are ignored (a file that
/// cannot be removed is harmless: no run reuses, trusts or mistakes it for the output).
pub fn remove_stale_temps(path: &Path) -> usize {
    let file_name = file_name_of(path);
    let Ok(entries) = fs::read_dir(dir_of(path)) else { return 0 };
    let now = SystemTime::now();
    let mut removed = 0;
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(|n| temp_owner(n, &file_name)) else { continue };
        if pid == std::process::id() || process_runs(pid) {
            continue;
        }
        let idle = entry
            .metadata()
            .ok()
            .filter(fs::Metadata::is_file)
            .and_then(|m| m.modified().ok())
            .and_then(|t| now.duration_since(t).ok());
        if idle.is_some_and(|d| d >= STALE_AFTER) && fs::remove_file(entry.path()).is_ok() {
            removed += 1;
        }
    }
    removed
}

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

/// Checks, before any work, that `path` can be written: its directory exists, `path` is not a
/// directory, and a file can be created beside it (made and removed at once: the only test that
/// holds for read-only mounts, procfs and root alike).
///
/// # Errors
/// [`ImageError::NoDirectory`], [`ImageError::IsADirectory`] or [`ImageError::Create`], naming
/// the path.
pub fn check_writable(path: &Path) -> Result<(), ImageError> {
    let dir = dir_of(path);
    if !dir.is_dir() {
        return Err(ImageError::NoDirectory { path: path.to_owned(), dir: dir.to_owned() });
    }
    if path.is_dir() {
        return Err(ImageError::IsADirectory { path: path.to_owned() });
    }
    let (temp, file) =
        create_temp(dir, &file_name_of(path)).map_err(|source| ImageError::Create { path: path.to_owned(), source })?;
    drop(file);
    let _ = fs::remove_file(temp);
    Ok(())
}

/// Writes `bytes` to `path` atomically: a temporary file in the same directory (so that the final
/// rename does not cross file systems), written, `fsync`ed, renamed over `path`, and the
/// directory synced.
///
/// The temporary file is synced before the rename, so that a crash cannot leave a renamed but
/// empty file. On any error the temporary file is removed and an existing file at `path` is left
/// untouched. A symbolic link at `path` is replaced by a regular file, not followed. Stale
/// temporary files of this target are removed first ([`remove_stale_temps`]).
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ImageError> {
    if path.is_dir() {
        return Err(ImageError::IsADirectory { path: path.to_owned() });
    }
    remove_stale_temps(path);
    let dir = dir_of(path);
    let (temp, file) =
        create_temp(dir, &file_name_of(path)).map_err(|source| ImageError::Create { path: path.to_owned(), source })?;
    let result = finish(path, &temp, file, bytes);
    if result.is_err() {
        // Best effort: the error being returned is the one worth reporting.
        let _ = fs::remove_file(&temp);
    }
    result
}

/// Everything after the temporary file exists: write, sync, rename.
fn finish(path: &Path, temp: &Path, mut file: File, bytes: &[u8]) -> Result<(), ImageError> {
    let io_error = |source| ImageError::Write { path: path.to_owned(), source };
    file.write_all(bytes).map_err(io_error)?;
    file.sync_all().map_err(io_error)?;
    drop(file);
    fs::rename(temp, path).map_err(|source| ImageError::Replace { path: path.to_owned(), source })?;
    // Make the rename itself durable. Not every file system lets a directory be opened and
    // synced; the new file is in place either way, so a failure here is not an error.
    #[cfg(unix)]
    if let Ok(d) = File::open(dir_of(path)) {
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

    /// Sets `path`'s modification time `age` into the past.
    fn age(path: &Path, age: Duration) {
        let file = OpenOptions::new().write(true).open(path).unwrap();
        file.set_modified(SystemTime::now() - age).unwrap();
    }

    /// A process id that does not run: past the kernel's largest (`pid_max` is at most 2²²).
    const DEAD_PID: u32 = 4_194_305;

    #[test]
    fn replaces_the_target_and_leaves_no_temporary_file() {
        let dir = scratch("replace");
        let target = dir.join("a.bin");
        fs::write(&target, b"old").unwrap();
        write_atomic(&target, b"new").unwrap();
        assert_eq!(fs::read(&target).unwrap(), b"new");
        assert_eq!(names(&dir), ["a.bin"]);
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_directory_at_the_target_is_refused_and_left_alone() {
        let dir = scratch("failing-rename");
        let target = dir.join("taken");
        fs::create_dir(&target).unwrap();
        fs::write(target.join("inside"), b"keep").unwrap();
        let err = write_atomic(&target, b"new").unwrap_err();
        assert!(matches!(err, ImageError::IsADirectory { .. }), "{err:?}");
        assert_eq!(err.to_string(), format!("{}: is a directory, not a file", target.display()));
        let err = check_writable(&target).unwrap_err();
        assert!(matches!(err, ImageError::IsADirectory { .. }), "{err:?}");
        assert_eq!(names(&dir), ["taken"]);
        assert_eq!(fs::read(target.join("inside")).unwrap(), b"keep");
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_missing_directory_is_an_error_naming_the_path() {
        let dir = scratch("missing-dir");
        let target = dir.join("no/such/dir/a.bin");
        let err = write_atomic(&target, b"x").unwrap_err();
        assert!(matches!(err, ImageError::Create { .. }), "{err:?}");
        assert!(err.to_string().contains("no/such/dir/a.bin"), "{err}");
        let err = check_writable(&target).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!("{}: the directory {} does not exist", target.display(), dir.join("no/such/dir").display())
        );
        fs::remove_dir_all(dir).unwrap();
    }

    /// A directory no one may create files in, not even root (permission bits do not stop root,
    /// so a `chmod 555` test would pass vacuously under it): procfs.
    #[cfg(target_os = "linux")]
    #[test]
    fn a_non_writable_directory_leaves_the_existing_file_untouched() {
        let target = Path::new("/proc/version");
        let before = fs::read(target).unwrap();
        let err = write_atomic(target, b"x").unwrap_err();
        assert!(err.to_string().contains("/proc/version"), "{err}");
        let err = check_writable(target).unwrap_err();
        assert!(matches!(err, ImageError::Create { .. }), "{err:?}");
        assert_eq!(fs::read(target).unwrap(), before);
    }

    #[test]
    fn check_writable_leaves_nothing_behind() {
        let dir = scratch("check");
        check_writable(&dir.join("new.png")).unwrap();
        fs::write(dir.join("old.png"), b"old").unwrap();
        check_writable(&dir.join("old.png")).unwrap();
        assert_eq!(names(&dir), ["old.png"]);
        assert_eq!(fs::read(dir.join("old.png")).unwrap(), b"old");
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn temporary_names_are_recognised_only_for_their_target() {
        assert_eq!(temp_owner(".a.png.123.0.tmp", "a.png"), Some(123));
        assert_eq!(temp_owner(".a.b.png.7.12.tmp", "a.b.png"), Some(7));
        for other in [".a.png.123.tmp", ".b.png.1.0.tmp", "a.png.1.0.tmp", ".a.png.x.0.tmp", ".a.png.1.0.tmpx"] {
            assert_eq!(temp_owner(other, "a.png"), None, "{other}");
        }
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn issue_28_stale_temporary_files_of_dead_writers_are_removed_at_the_next_write() {
        let dir = scratch("stale");
        let target = dir.join("out.png");
        let stale = dir.join(format!(".out.png.{DEAD_PID}.0.tmp"));
        let fresh = dir.join(format!(".out.png.{DEAD_PID}.1.tmp"));
        let live = dir.join(".out.png.1.0.tmp"); // init: a running process
        let other = dir.join(format!(".other.png.{DEAD_PID}.0.tmp"));
        for f in [&stale, &fresh, &live, &other] {
            fs::write(f, b"half an image").unwrap();
        }
        for f in [&stale, &live, &other] {
            age(f, STALE_AFTER + Duration::from_secs(5));
        }
        write_atomic(&target, b"new").unwrap();
        // Only the dead writer's idle file for this target goes; one still being written (as a
        // writer on another machine would) stays, and so do a live process's and another
        // target's.
        let fresh_name = fresh.file_name().unwrap().to_string_lossy().into_owned();
        let other_name = other.file_name().unwrap().to_string_lossy().into_owned();
        assert_eq!(names(&dir), [other_name, ".out.png.1.0.tmp".to_owned(), fresh_name, "out.png".to_owned()]);
        fs::remove_dir_all(dir).unwrap();
    }
}
