//! Composition of plans with the semantics of CRAM's plan language.

mod failure_handling;
mod par;
mod pursue;
mod seq;
mod try_all;
mod try_in_order;

pub use failure_handling::{Recovery, RetryCounter, with_failure_handling};
pub use par::par;
pub use pursue::pursue;
pub use seq::seq;
pub use try_all::try_all;
pub use try_in_order::try_in_order;
