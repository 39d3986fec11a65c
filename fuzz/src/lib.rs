//! The fuzz targets' entry points, one function per target, each taking arbitrary bytes.
//!
//! The files are plain Rust on stable too: the workspace's tests include them by path
//! (`crates/scene/tests/regressions.rs` the scene parsers, `crates/cli/tests/fuzz_corpus.rs` the
//! PNG decoder, the GL calls, path-tracer parts and radiosity solutions) to replay the committed
//! corpus `fuzz/corpus/<target>/` in every `cargo test`, so that a finding stays fixed without
//! nightly.

pub mod farm;
pub mod gl;
pub mod media;
pub mod scene;
