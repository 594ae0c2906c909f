//! The query language (crates/introspect); the contract is
//! `prospect_fuzz_checks::query`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| prospect_fuzz_checks::query(data));
