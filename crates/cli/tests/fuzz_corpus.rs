//! The committed fuzz corpus of the PNG decoder, the GL calls, the path tracer's parts and
//! radiosity solutions (`fuzz/corpus/{png,gl_calls,illumpart,radiosity_solution}`) replayed on stable through the fuzz targets' own entry points, so that
//! a fixed finding stays fixed without nightly. The scene parsers' corpora are replayed by
//! crates/scene/tests/regressions.rs.

use std::path::Path;

#[path = "../../../fuzz/src/farm.rs"]
mod farm;
#[path = "../../../fuzz/src/gl.rs"]
mod gl;
#[path = "../../../fuzz/src/media.rs"]
mod media;

/// Runs `entry` on every file of `target`'s corpus, naming the file that panics.
fn replay(target: &str, entry: fn(&[u8])) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus").join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("a readable directory entry").path())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{} has no seeds", dir.display());
    for path in files {
        let bytes = std::fs::read(&path).expect("a readable corpus file");
        if std::panic::catch_unwind(|| entry(&bytes)).is_err() {
            panic!("fuzz corpus file {} panics", path.display());
        }
    }
}

#[test]
fn the_png_corpus_decodes_without_panicking() {
    replay("png", media::png);
}

#[test]
fn the_gl_corpus_runs_without_panicking() {
    replay("gl_calls", gl::gl_calls);
}

#[test]
fn the_part_and_solution_corpora_read_back_without_panicking() {
    replay("illumpart", farm::illumpart);
    replay("radiosity_solution", farm::radiosity_solution);
    // The seeds include whole files, so the targets' round-trip checks run, not only the errors.
    let seed = |target: &str, name: &str| {
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus").join(target).join(name))
            .expect("a committed seed")
    };
    assert!(illum_pathtrace::Part::decode(&seed("illumpart", "cornell-tile.illumpart")[..]).is_ok());
    let solution = seed("radiosity_solution", "tiny.illumrad");
    assert!(illum_radiosity::Solution::from_bytes(&solution, Path::new("tiny.illumrad")).is_ok());
}
