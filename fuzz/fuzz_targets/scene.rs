//! Scene loading (crates/fetch-deliver); the contract is
//! `prospect_fuzz_checks::scene`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| prospect_fuzz_checks::scene(data));
