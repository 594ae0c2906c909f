//! Instruments for measuring how general prospect's plans are, on top of
//! the fetch-and-deliver domain: [`run_suite`] runs the experiment on many
//! scenes (a directory of generated kitchens, or hand-written scenes) and
//! pools the figures over them; [`feasibility`] is an oracle that settles,
//! by exhaustive search and independently of the plans' sampling, whether
//! each transport of a scene can be done at all. See ARCHITECTURE.md.
#![warn(missing_docs)]

pub mod feasibility;
mod run;

pub use run::{Feasibility, SceneRow, SuiteReport, SuiteScene, run_suite};
