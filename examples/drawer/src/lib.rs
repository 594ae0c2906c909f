//! A second domain on prospect's public API: the PR2 opens a drawer of the
//! built-in kitchen, and projection chooses where it stands and which arm
//! it pulls with (see `docs/writing-a-domain.md`).
//!
//! - the static part, loaded once, is a [`Kitchen`]: the kitchen with the
//!   example's drawer (`assets/drawer.urdf`) at each stage of its opening,
//!   and the robot;
//! - a run's state, forked per rollout, is a [`DrawerRun`];
//! - the [`process_modules`] `going`, `moving-tool` and `parking` check IK
//!   and collisions at each key pose and fail with the paper's classes, or
//!   with the domain's own below them ([`failures`]: the handle out of
//!   reach, the pull blocked);
//! - the [`rules()`] sample base poses in front of the drawer and order
//!   the arms;
//! - the [`plans()`] are `opening` (navigate, grasp, pull, with failure
//!   handling) and `opening-projected` (`with_projected_task_tree` around
//!   it);
//! - the parameters, read from a task tree, and their cost are
//!   [`DrawerParams`].
//!
//! ```no_run
//! use prospect_designators::Designator;
//! use prospect_example_drawer::{DrawerRun, Kitchen, program};
//! use prospect_world::BasePose;
//!
//! let kitchen = Kitchen::builtin()?;
//! let start = BasePose { x: -0.2, y: 0.3, yaw: 0.0 };
//! let report = program()
//!     .perform(DrawerRun::new(kitchen, start, 1)?, Designator::action("opening-projected"))
//!     .unwrap();
//! assert!(report.outcome.is_ok());
//! println!("chose {:?}", report.state.projections[0].best());
//! # Ok::<(), prospect_example_drawer::DrawerError>(())
//! ```

mod error;
pub mod failures;
mod kitchen;
mod params;
mod plans;
pub mod process_modules;
mod rules;
mod state;

pub use error::DrawerError;
pub use kitchen::{APPROACH, DRAWER, DRAWER_JOINT, HANDLE, Kitchen, PULL, builtin_files};
pub use params::{DrawerParams, TURN_WEIGHT_M_PER_RAD};
pub use plans::{RELOCATIONS, plans};
pub use rules::{BASE_SAMPLES, DISTANCE, LATERAL, TURN, base_poses, rules};
pub use state::DrawerRun;

use prospect_plan_core::Program;

/// The domain's program: [`plans()`], [`rules()`] and the domain's
/// failure classes ([`failures::failure_classes`]).
pub fn program() -> Program<DrawerRun> {
    Program::new(plans(), rules()).with_failure_classes(failures::failure_classes())
}
