//! The plans: searching, fetching, delivering and transporting with the
//! structure of the paper and CRAM's failure handling, over motions that the
//! process modules carry out. Control flow lives here; every decision (where
//! to stand, which arm, which grasp, which key poses) comes from the
//! reasoning rules in [`crate::rules`] through designator groundings.
//!
//! Task tree of one transport (without retries):
//! ```text
//! transporting
//! ├── searching ── navigating (parking-arms, going) · looking · detecting
//! ├── fetching
//! │   ├── navigating ── parking-arms · going
//! │   ├── looking · detecting            (re-perceive before grasping)
//! │   └── picking-up
//! │       ├── looking ∥ opening-gripper
//! │       ├── reaching (moving-tcp) · gripping · lifting (moving-tcp)
//! └── delivering
//!     ├── navigating ── parking-arms · going
//!     └── placing ── reaching (moving-tcp) · releasing · retracting (moving-tcp)
//! ```

mod delivering;
mod fetching;
mod motions;
mod putting_down;
mod searching;
mod transporting;

use std::time::Duration;

use prospect_designators::{Designator, Rules, Value};
use prospect_plan_core::{Ctx, Failure, FailureClass, Plans, Program};

use crate::domain::Agent;
use crate::pose::from_desig;
use crate::process_module::ProcessModules;
use delivering::{delivering, placing};
use fetching::{fetching, picking_up};
use motions::{
    arm_motion, detecting, detecting_motion, going, gripping, looking, looking_motion, moving_tcp,
    moving_torso, navigating, opening_gripper, parking_arms, releasing,
};
use putting_down::putting_down;
use searching::searching;
use transporting::transporting;

pub use fetching::SUGGESTION_BASE_LOCATIONS;
pub use transporting::{
    Suggestion, fetch_and_deliver, grasps_value, projection_inputs, transport_designator,
};

/// An arm and a grasp: how the robot holds an object.
#[derive(Debug, Clone, PartialEq, Eq, Hash, serde::Serialize)]
pub struct ArmGrasp {
    /// The arm.
    pub arm: String,
    /// The grasp.
    pub grasp: String,
}

/// The program of the domain: its plans and reasoning rules.
pub fn program() -> Program<Agent> {
    let mut plans = Plans::default();
    plans.register_motion("going", going);
    plans.register_motion("parking-arms", parking_arms);
    plans.register_motion("looking", looking_motion);
    plans.register_motion("detecting", detecting_motion);
    plans.register_motion("moving-tcp", moving_tcp);
    plans.register_motion("opening-gripper", opening_gripper);
    plans.register_motion("moving-torso", moving_torso);
    plans.register_motion("gripping", gripping);
    plans.register_motion("releasing", releasing);
    plans.register_action("reaching", arm_motion);
    plans.register_action("lifting", arm_motion);
    plans.register_action("retracting", arm_motion);
    plans.register_action("navigating", navigating);
    plans.register_action("looking", looking);
    plans.register_action("detecting", detecting);
    plans.register_action("searching", searching);
    plans.register_action("picking-up", picking_up);
    plans.register_action("placing", placing);
    plans.register_action("fetching", fetching);
    plans.register_action("delivering", delivering);
    plans.register_action("putting-down", putting_down);
    plans.register_action("transporting", transporting);
    let mut rules = Rules::default();
    crate::rules::register(&mut rules);
    Program::new(plans, rules)
}

fn missing(what: &str, d: &Designator) -> Failure {
    Failure::new(
        FailureClass::DesignatorReferenceFailure,
        format!("{what} missing in {d}"),
    )
}

/// Runs one process-module call and waits the simulated time it takes.
async fn act(
    ctx: &Ctx<Agent>,
    f: impl FnOnce(&mut dyn ProcessModules) -> Result<Duration, Failure>,
) -> Result<(), Failure> {
    let took = ctx.with(|a| f(a.pm.as_mut()))?;
    ctx.sleep(took).await;
    Ok(())
}

fn poses_of(d: &Designator, key: &str) -> Result<Vec<nalgebra::Isometry3<f64>>, Failure> {
    let list = d
        .get(key)
        .and_then(Value::as_list)
        .ok_or_else(|| missing(key, d))?;
    list.iter()
        .map(|v| v.as_pose().map(from_desig).ok_or_else(|| missing(key, d)))
        .collect()
}

fn object_name(d: &Designator) -> Result<String, Failure> {
    d.get_designator("object")
        .and_then(|o| o.get_symbol("name"))
        .map(str::to_owned)
        .ok_or_else(|| missing("object name", d))
}
