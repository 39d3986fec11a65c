//! cargo-fuzz target `scene_ply`: see illum_fuzz::scene::scene_ply.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| illum_fuzz::scene::scene_ply(data));
