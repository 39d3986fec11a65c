//! cargo-fuzz target `illumpart`: see illum_fuzz::farm::illumpart.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| illum_fuzz::farm::illumpart(data));
