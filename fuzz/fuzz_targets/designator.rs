//! The designator and value parsers (crates/designators); the contract is
//! `prospect_fuzz_checks::designator`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| prospect_fuzz_checks::designator(data));
