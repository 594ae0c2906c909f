//! Entity descriptions (designators) for plans: what they say, how they
//! are written, and how reasoning rules ground them.
//!
//! A [`Designator`] describes an action, object, location or motion as an
//! ordered list of keys and [`Value`]s, in the text syntax of CRAM and the
//! paper:
//!
//! ```text
//! (an action (type picking-up) (object (an object (type cup))) (arm left))
//! ```
//!
//! [`Rules`] map a kind and type to reasoning rules that turn a description
//! into a lazy stream of groundings ([`Solutions`]); a [`Resolver`] keeps
//! those streams for one run so that a retry can ask for the
//! [`next_solution`](Resolver::next_solution). Rules are generic over a
//! context `C` that the domain chooses (its world view and seeded RNG);
//! this crate knows nothing of robots, worlds or async.
//!
//! ```
//! use std::sync::Arc;
//! use prospect_designators::{Designator, Kind, Resolver, Rules, Solutions};
//!
//! /// The domain's context: here only a deterministic "RNG".
//! struct Ctx { next: u32 }
//!
//! let mut rules: Rules<Ctx> = Rules::default();
//! // Grasp types for cups, in order of preference.
//! rules.register(Kind::Action, "picking-up", |d: &Designator, _: &mut Ctx| {
//!     let d = d.clone();
//!     Solutions::from_iter(["front", "top"].map(move |g| d.clone().with("grasp", g)))
//! });
//! // Base locations sampled with the context, lazily.
//! rules.register_any(Kind::Location, |d: &Designator, _: &mut Ctx| {
//!     let d = d.clone();
//!     Solutions::from_fn(move |ctx: &mut Ctx| {
//!         ctx.next += 1;
//!         Some(d.clone().with("x", f64::from(ctx.next) * 0.1))
//!     })
//!     .take(3)
//! });
//!
//! let mut resolver = Resolver::new(Arc::new(rules));
//! let mut ctx = Ctx { next: 0 };
//! let pick: Designator = "(an action (type picking-up) (object (an object (type cup))))"
//!     .parse()
//!     .unwrap();
//! let grounded = resolver.reference(&pick, &mut ctx).unwrap().unwrap();
//! assert_eq!(grounded.get_symbol("grasp"), Some("front"));
//! let retry = resolver.next_solution(&grounded, &mut ctx).unwrap().unwrap();
//! assert_eq!(retry.get_symbol("grasp"), Some("top"));
//! assert_eq!(retry.chain().count(), 3); // top ← front ← as written
//! ```

mod designator;
mod error;
mod kind;
pub mod lex;
mod parse;
mod pose;
mod print;
mod resolver;
mod rules;
mod serde_impl;
mod solutions;
mod symbol;
mod value;

pub use designator::Designator;
pub use error::{DesignatorError, Position};
pub use kind::{Kind, Quantifier};
pub use parse::{parse_designator, parse_value};
pub use pose::Pose;
pub use resolver::Resolver;
pub use rules::{Rule, Rules};
pub use solutions::{SolutionStream, Solutions};
pub use symbol::Symbol;
pub use value::Value;
