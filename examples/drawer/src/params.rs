//! The parameters projection chooses, read back from a rollout's task
//! tree, and what they cost.

use prospect_designators::Pose;
use prospect_introspect::{action_subtask, action_task_previous_sibling};
use prospect_plan_core::{Status, TaskPath, TaskTree};
use prospect_world::BasePose;

use crate::PULL;
use crate::process_modules::{base_of, wrap_angle};

/// Metres of driving that one radian of turning costs.
pub const TURN_WEIGHT_M_PER_RAD: f64 = 0.3;

/// What projection chooses for opening the drawer.
#[derive(Debug, Clone, PartialEq)]
pub struct DrawerParams {
    /// Where the base stood: the pose of the location designator, as the
    /// rollout used it (binding it back repeats the very same pose).
    pub base: Pose,
    /// The arm that pulled.
    pub arm: String,
}

impl DrawerParams {
    /// The parameters of a successful opening, by introspection: the arm
    /// of the last successful `pulling` task, and the base pose of the
    /// `navigating` task before it (the paper's
    /// `successful_fetch_and_deliver_params`, for this plan).
    ///
    /// Only a pull that opened the drawer from closed counts (all of
    /// [`PULL`]'s key poses): a rollout that finished a pull an earlier
    /// attempt began succeeded from a state the execution will not start
    /// in, so it has no parameters to bind.
    pub fn from_tree(tree: &TaskTree) -> Option<DrawerParams> {
        let root = TaskPath::root();
        let (pull, pulling) = action_subtask(tree, &root, Some("pulling"))
            .filter(|(task, _)| task.status == Status::Succeeded)
            .last()?;
        let key_poses = pull
            .children
            .iter()
            .filter_map(|&c| tree.get(c))
            .filter(|c| c.name == "moving-tool" && c.status == Status::Succeeded)
            .count();
        if key_poses != PULL.len() {
            return None;
        }
        let nav = action_task_previous_sibling(tree, &root, pull, "navigating")?;
        let location = nav.designator()?.get_designator("location")?;
        Some(DrawerParams {
            base: *location.get_pose("pose")?,
            arm: pulling.get_symbol("arm")?.to_owned(),
        })
    }

    /// The base pose as a planar pose.
    pub fn base_pose(&self) -> BasePose {
        base_of(&self.base)
    }

    /// The cost of these parameters for a robot at `from`: the drive to
    /// the base pose, turning weighted by [`TURN_WEIGHT_M_PER_RAD`].
    pub fn cost(&self, from: BasePose) -> f64 {
        let to = self.base_pose();
        let distance = (to.x - from.x).hypot(to.y - from.y);
        distance + TURN_WEIGHT_M_PER_RAD * wrap_angle(to.yaw - from.yaw).abs()
    }
}
