//! cargo-fuzz target `mtl`: see illum_fuzz::scene::mtl.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| illum_fuzz::scene::mtl(data));
