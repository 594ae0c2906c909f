//! Tests of prospect-designators, one file per scenario.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod grounding_chain;
mod lexer;
mod syntax_errors;
mod syntax_roundtrip;
