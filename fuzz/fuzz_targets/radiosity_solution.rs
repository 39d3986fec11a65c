//! cargo-fuzz target `radiosity_solution`: see illum_fuzz::farm::radiosity_solution.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| illum_fuzz::farm::radiosity_solution(data));
