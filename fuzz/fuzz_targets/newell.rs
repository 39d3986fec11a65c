//! cargo-fuzz target `newell`: see illum_fuzz::scene::newell.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| illum_fuzz::scene::newell(data));
