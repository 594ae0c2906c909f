//! A run's state: the robot's belief (or, in execution, the stand-in for
//! reality) as a world fork, the drawer's opening, the seed of the rules
//! and the buffers of the geometric checks.

use std::sync::Arc;

use prospect_ik::IkWorkspace;
use prospect_projection::{ProjectionOptions, ProjectionRecord};
use prospect_world::{BasePose, CollisionScratch, World};

use crate::{DrawerParams, Kitchen};

/// The state of one run (a rollout, or the execution).
///
/// The robot's configuration is a [`World`] on the static world of the
/// drawer's current stage; moving the drawer moves the robot's state onto
/// the static world of the next stage.
#[derive(Debug)]
pub struct DrawerRun {
    /// The kitchen, shared by every run.
    pub kitchen: Arc<Kitchen>,
    /// The robot in the kitchen, the drawer at `stage`.
    pub world: World,
    /// How far the drawer is open: an index of the kitchen's stages.
    pub stage: usize,
    /// Where the robot stood when the run started (what the cost measures
    /// from).
    pub start: BasePose,
    /// The seed the rules sample base poses and order arms with.
    pub seed: u64,
    /// How `opening-projected` projects.
    pub projection: ProjectionOptions,
    /// The records of the projections this run made, in order.
    pub projections: Vec<ProjectionRecord<DrawerParams>>,
    pub(crate) scratch: CollisionScratch,
    pub(crate) ik: IkWorkspace,
}

impl DrawerRun {
    /// The robot parked at `start` in front of the closed drawer.
    pub fn new(
        kitchen: Arc<Kitchen>,
        start: BasePose,
        seed: u64,
    ) -> Result<DrawerRun, crate::DrawerError> {
        let statics = kitchen.world(0).clone();
        let mut world = World::new(statics.clone());
        world.set_base(start.x, start.y, start.yaw)?;
        Ok(DrawerRun {
            scratch: statics.scratch(),
            ik: IkWorkspace::new(7),
            kitchen,
            world,
            stage: 0,
            start,
            seed,
            projection: ProjectionOptions::default(),
            projections: Vec::new(),
        })
    }

    /// A fork for a rollout: the same robot, drawer and start, its own
    /// seed and buffers, no projections.
    pub fn fork(&self, seed: u64) -> DrawerRun {
        DrawerRun {
            kitchen: self.kitchen.clone(),
            world: self.world.fork(),
            stage: self.stage,
            start: self.start,
            seed,
            projection: self.projection.clone(),
            projections: Vec::new(),
            scratch: self.world.statics().scratch(),
            ik: IkWorkspace::new(7),
        }
    }
}
