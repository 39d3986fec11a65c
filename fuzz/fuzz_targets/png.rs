//! cargo-fuzz target `png`: see illum_fuzz::media::png.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| illum_fuzz::media::png(data));
