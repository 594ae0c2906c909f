//! The textual query language: a conjunction of predicate calls with
//! variables, read like the paper's Prolog listing.

mod ast;
mod binding;
mod eval;
mod parse;

pub use ast::{Arg, Goal, PREDICATES, Query};
pub use binding::Binding;
pub use eval::{Answers, query};
pub use parse::parse_query;
