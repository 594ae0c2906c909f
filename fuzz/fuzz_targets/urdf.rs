//! URDF loading (crates/world); the contract is `prospect_fuzz_checks::urdf`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| prospect_fuzz_checks::urdf(data));
