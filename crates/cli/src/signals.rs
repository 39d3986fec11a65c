//! Interrupts: Ctrl-C (SIGINT), SIGTERM and SIGHUP stop a render at once, but never in the
//! middle of writing its output.
//!
//! Rendering writes nothing, so stopping there loses nothing: the handler exits with status
//! [`INTERRUPTED`] (128 + SIGINT, the shell's convention) while the workers are still running.
//! The output is written by `illum_imageio::save` (a temporary file beside it, synced, then
//! renamed over it); [`while_writing`] holds a lock for that time, and the handler takes the same
//! lock before it exits, so an interrupt that arrives during the write lets the write finish
//! (a few milliseconds) and leaves neither a temporary file nor a half-written image. SIGKILL
//! cannot be caught: it can leave a temporary file only if it lands inside that write, and such a
//! file has a name of its own (`.NAME.PID.N.tmp`, docs/reliability.md), never the output's.

use std::sync::{Mutex, PoisonError};

use anyhow::{Context, Result};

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
