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

#[path = "../../../fuzz/src/replay.rs"]
mod corpus;

/// Runs `entry` on every file of `target`'s committed corpus, naming the file that panics.
fn replay(target: &str, entry: fn(&[u8])) {
    corpus::replay(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz"), target, entry);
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
