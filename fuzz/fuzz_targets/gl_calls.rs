//! cargo-fuzz target `gl_calls`: see illum_fuzz::gl::gl_calls.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| illum_fuzz::gl::gl_calls(data));
