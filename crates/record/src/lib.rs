//! Recordings of prospect runs, for people who want to look at what the
//! robot thought: MCAP files for Foxglove with the robot's links and the
//! objects at every key pose, the environment's, objects' and robot's
//! collision shapes, every projection rollout beside the real execution,
//! failures as log lines and markers, and the task trees as JSON (schema
//! in [`task_status`], topics in [`topics`], both in docs/recording.md);
//! reading them back ([`loader`]); and the self-contained HTML reports of
//! an experiment ([`report`]) and of a suite of scenes ([`suite_report`]).
//!
//! The crate plugs into a run through the hook of
//! `prospect_fetch_deliver::recording`; a run without recorders does not
//! touch this crate.
#![warn(missing_docs)]

pub mod convert;
pub mod error;
pub mod loader;
pub mod report;
pub mod shapes;
pub mod stream;
pub mod suite_report;
pub mod task_status;
pub mod topics;
pub mod writer;

pub use error::RecordError;
pub use loader::{RecordingContents, TopicInfo, read_recording, read_recording_with};
pub use writer::Recording;
