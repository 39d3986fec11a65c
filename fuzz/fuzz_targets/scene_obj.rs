//! cargo-fuzz target `scene_obj`: see illum_fuzz::scene::scene_obj.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| illum_fuzz::scene::scene_obj(data));
