//! cargo-fuzz target `scene_toml`: see illum_fuzz::scene::scene_toml.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| illum_fuzz::scene::scene_toml(data));
