//! Interrupts: Ctrl-C (SIGINT), SIGTERM and SIGHUP stop a render at once, but never in the
//! middle of writing its output.
//!
//! Rendering writes nothing, so stopping there loses nothing: the handler exits with status
//! [`INTERRUPTED`] (128 + SIGINT, the shell's convention) while the workers are still running.
//! An output is encoded in memory first ([`save_image`]; encoding writes nothing either), then
//! its bytes are written by `illum_imageio::write_file` (a temporary file beside it, synced, then
//! renamed over it); [`while_writing`] holds a lock for that write alone, and the handler takes
//! the same lock before it exits, so an interrupt that arrives during the write lets the write
//! finish (the write window: milliseconds, docs/reliability.md) and leaves neither a temporary
//! file nor a half-written image. SIGKILL cannot be caught: it can leave a temporary file only if
//! it lands inside that window; such a file has a name of its own (`.NAME.PID.N.tmp`), never the
//! output's, and the next write of the same output removes it.

use std::path::Path;
use std::sync::{Mutex, PoisonError};

use anyhow::{Context, Result};
use illum_core::Image;
use illum_imageio::Transfer;

/// The exit status after an interrupt: 128 + 2 (SIGINT), as shells report a process that
/// SIGINT ended.
pub const INTERRUPTED: i32 = 130;

/// Held while the output file is being written; the interrupt handler takes it before exiting.
static WRITING: Mutex<()> = Mutex::new(());

/// What the handler adds to its message: the state of a checkpoint, once one is written.
static NOTE: Mutex<String> = Mutex::new(String::new());

/// Installs the handler for SIGINT, SIGTERM and SIGHUP (once per process).
///
/// # Errors
/// The handler cannot be installed (another one is in place).
pub fn install() -> Result<()> {
    ctrlc::set_handler(|| {
        // Wait for a write in progress; the lock is never released again, so no new write
        // starts before the exit.
        let _writing = WRITING.lock().unwrap_or_else(PoisonError::into_inner);
        let note = NOTE.lock().unwrap_or_else(PoisonError::into_inner);
        let note = if note.is_empty() { String::new() } else { format!("; {note}") };
        eprintln!("illum: interrupted; the output file is unchanged or complete{note}");
        std::process::exit(INTERRUPTED);
    })
    .context("cannot install the interrupt handler")
}

/// Sets what an interrupt reports beside the output (e.g. what the last checkpoint holds).
pub fn set_note(note: String) {
    *NOTE.lock().unwrap_or_else(PoisonError::into_inner) = note;
}

/// Runs `write` so that an interrupt waits for it to finish.
pub fn while_writing<T>(write: impl FnOnce() -> T) -> T {
    let _writing = WRITING.lock().unwrap_or_else(PoisonError::into_inner);
    write()
}

/// Writes `bytes` to `path` atomically; an interrupt waits for the write.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    while_writing(|| illum_imageio::write_file(path, bytes))?;
    Ok(())
}

/// Encodes `image` in memory for `path` (PNG or EXR by its extension), then writes it
/// atomically; an interrupt during the encoding ends the process at once, one during the write
/// waits for it.
pub fn save_image(image: &Image, path: &Path, transfer: Transfer) -> Result<()> {
    write_bytes(path, &illum_imageio::encode(image, path, transfer)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn while_writing_returns_the_writers_value_and_releases_the_lock() {
        assert_eq!(while_writing(|| 7), 7);
        // Released: a second writer (and the handler) can take it.
        assert!(WRITING.try_lock().is_ok());
        assert_eq!(while_writing(|| "again"), "again");
    }
}
