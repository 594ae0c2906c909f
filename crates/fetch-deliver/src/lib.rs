//! The fetch-and-deliver domain of prospect: process modules (projection and
//! simulated reality), reasoning rules, the searching / fetching / delivering
//! / transporting plans, `with_projected_task_tree` (on `prospect-projection`),
//! scenes and the breakfast experiment. See ARCHITECTURE.md.
#![warn(missing_docs)]

pub mod builtin;
pub mod cost;
pub mod costmap;
pub mod domain;
pub mod error;
pub mod experiment;
pub mod fidelity;
pub mod grasp;
pub mod grasping;
pub mod noise;
pub mod params;
pub mod plans;
pub mod pose;
pub mod process_module;
pub mod projected;
pub mod projection;
pub mod random;
pub mod reachability;
pub mod reality;
pub mod recording;
pub mod rules;
pub mod scenario;
pub mod scene;
pub mod teleport;

pub use domain::{Agent, Domain, ProjectionSettings, Retries};
pub use error::FetchDeliverError;
pub use scene::Scene;
