//! Instruments for measuring how general prospect's plans are, on top of
//! the fetch-and-deliver domain: [`run_suite`] runs the experiment on many
//! scenes (a directory of generated kitchens, or hand-written scenes) and
//! pools the figures over them. See ARCHITECTURE.md.
#![warn(missing_docs)]

mod run;

pub use run::{Feasibility, SceneRow, SuiteReport, SuiteScene, run_suite};
