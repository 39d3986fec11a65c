//! The committed corpus of one fuzz target replayed through its entry point, on stable: the
//! stable test suites include this file by path (crates/scene/tests/regressions.rs,
//! crates/cli/tests/fuzz_corpus.rs), so that a fixed finding stays fixed without nightly.

use std::path::{Path, PathBuf};

/// The files of `fuzz/corpus/<target>` (from `fuzz`, the fuzz project's folder) with their
/// bytes, sorted by name; panics if there are none.
pub fn corpus(fuzz: &Path, target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = fuzz.join("corpus").join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("a readable directory entry").path())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{} has no seeds", dir.display());
    files.into_iter().map(|p| (p.clone(), std::fs::read(&p).expect("a readable corpus file"))).collect()
}

/// Runs `entry` on every file of `target`'s corpus, naming the file that panics.
pub fn replay(fuzz: &Path, target: &str, entry: fn(&[u8])) {
    for (path, bytes) in corpus(fuzz, target) {
        if std::panic::catch_unwind(|| entry(&bytes)).is_err() {
            panic!("fuzz corpus file {} panics", path.display());
        }
    }
}
