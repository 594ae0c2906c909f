//! The process modules: motions that teleport the robot through key poses
//! in its world fork and check each (the projection backend of the paper).
//! The same modules stand in for reality in execution: the robot cannot
//! tell projection from execution, so no plan can take a shortcut.

use std::time::Duration;

use nalgebra::{Isometry3, Vector3};
use prospect_designators::{Designator, Pose};
use prospect_ik::{IkConfig, IkError, solve_with};
use prospect_plan_core::{Ctx, Failure, FailureClass, PlanResult};
use prospect_world::{BasePose, Body, CollisionQuery, World, WorldError};

use crate::DrawerRun;
use crate::failures::{HANDLE_UNREACHABLE, PULL_BLOCKED};

/// Base speed (m/s) and turning speed (rad/s) for the simulated clock.
const DRIVE_SPEED: f64 = 0.5;
const TURN_SPEED: f64 = 1.0;
/// Simulated time per arm key pose.
const KEY_POSE_TIME: Duration = Duration::from_secs(1);

/// `(a motion (type going) (pose P))`: drives the base to `P` with the arms
/// parked. `navigation-goal-in-collision` if the robot there touches the
/// kitchen or itself.
pub async fn going(ctx: Ctx<DrawerRun>, d: Designator) -> PlanResult {
    let goal = base_of(
        d.get_pose("pose")
            .ok_or_else(|| Failure::new(FailureClass::Simple, "going: no pose"))?,
    );
    let secs = ctx.with(|run| run.drive_to(goal))?;
    ctx.sleep(Duration::from_secs_f64(secs)).await;
    Ok(None)
}

/// `(a motion (type moving-tool) (arm A) (pose P) [(drawer-stage K)]
/// [(holding-drawer true)])`: moves the tool of arm `A` to `P` (IK from the
/// arm's current configuration), with the drawer moved to stage `K` if
/// given, and checks the robot for collisions there; contacts of the
/// arm's gripper with the drawer are allowed when it holds the drawer.
/// [`HANDLE_UNREACHABLE`] (a `manipulation-pose-unreachable`, with the IK
/// residual) or `manipulation-goal-in-collision` (with the colliding
/// pairs); with a drawer stage (a key pose of the pull), either is
/// [`PULL_BLOCKED`].
pub async fn moving_tool(ctx: Ctx<DrawerRun>, d: Designator) -> PlanResult {
    let arm = d
        .get_symbol("arm")
        .ok_or_else(|| Failure::new(FailureClass::Simple, "moving-tool: no arm"))?;
    let target = d
        .get_pose("pose")
        .map(iso_of)
        .ok_or_else(|| Failure::new(FailureClass::Simple, "moving-tool: no pose"))?;
    let stage = d.get_number("drawer-stage").map(|k| k as usize);
    let holding = d.get_symbol("holding-drawer") == Some("true");
    ctx.with(|run| run.move_tool(arm, &target, stage, holding))?;
    ctx.sleep(KEY_POSE_TIME).await;
    Ok(None)
}

/// `(a motion (type parking))`: lets go of the handle and parks the arms
/// (the configuration the robot drives in; the drawer stays as it is).
pub async fn parking(ctx: Ctx<DrawerRun>, _d: Designator) -> PlanResult {
    ctx.with(|run| run.park())?;
    ctx.sleep(KEY_POSE_TIME).await;
    Ok(None)
}

impl DrawerRun {
    /// Every joint to the robot's default configuration (arms parked).
    fn park(&mut self) -> Result<(), Failure> {
        let mut state = self.world.state().clone();
        state.q = self
            .world
            .statics()
            .robot()
            .default_configuration()
            .to_vec();
        self.world.set_state(state).map_err(world_failure)
    }

    /// Puts the base at `goal`, arms parked; the seconds the drive takes.
    /// A goal in collision leaves the robot where it was.
    fn drive_to(&mut self, goal: BasePose) -> Result<f64, Failure> {
        let from = self.world.state().base;
        let mut world = self.world.fork();
        let mut state = world.state().clone();
        state.base = goal;
        state.q = world.statics().robot().default_configuration().to_vec();
        world.set_state(state).map_err(world_failure)?;
        if world
            .check(&mut self.scratch, &CollisionQuery::robot())
            .map_err(world_failure)?
        {
            return Err(self.collision_failure(
                &world,
                FailureClass::NavigationGoalInCollision,
                "the base goal",
            ));
        }
        self.world = world;
        let distance = (goal.x - from.x).hypot(goal.y - from.y);
        let turn = wrap_angle(goal.yaw - from.yaw).abs();
        Ok(distance / DRIVE_SPEED + turn / TURN_SPEED)
    }

    /// Moves the tool of `arm` to `target` (see [`moving_tool`]).
    fn move_tool(
        &mut self,
        arm: &str,
        target: &Isometry3<f64>,
        stage: Option<usize>,
        holding: bool,
    ) -> Result<(), Failure> {
        // The robot where it is, the drawer at the motion's stage; the run
        // keeps it only if the key pose works.
        // The tool only ever goes to the handle: an unreachable pose is the
        // handle out of reach; during the pull, any failure is the pull
        // blocked.
        let pulling = stage.is_some();
        let (unreachable_class, collision_class) = if pulling {
            (PULL_BLOCKED, PULL_BLOCKED)
        } else {
            (
                HANDLE_UNREACHABLE,
                FailureClass::ManipulationGoalInCollision,
            )
        };
        let stage = stage.unwrap_or(self.stage);
        let mut world = if stage == self.stage {
            self.world.fork()
        } else {
            let mut moved = World::new(self.kitchen.world(stage).clone());
            moved
                .set_state(self.world.state().clone())
                .map_err(world_failure)?;
            moved
        };
        let statics = world.statics().clone();
        let robot = statics.robot();
        let arm_model = robot.arm(arm).ok_or_else(|| {
            Failure::new(
                FailureClass::ManipulationPoseUnreachable,
                format!("no arm \"{arm}\""),
            )
        })?;
        let chain = &arm_model.chain;
        let mount = world
            .link_pose(robot.link_name(arm_model.root_link))
            .map_err(world_failure)?;
        let local = mount.inv_mul(target);
        let unreachable = |message: String, residual: f64| {
            Failure::new(unreachable_class, message)
                .with_ik_residual(residual)
                .with_detail("arm", arm)
        };
        let beyond = chain.reach_excess(&local);
        if beyond > 0.0 {
            return Err(unreachable(
                format!("{beyond:.3} m beyond the arm's reach"),
                beyond,
            ));
        }
        let q0: Vec<f64> = chain
            .tree_variables()
            .iter()
            .map(|&v| world.state().q[v])
            .collect();
        // A fixed IK seed: the solution is a function of the start
        // configuration and the target, so execution reaches the very key
        // poses its projection did.
        let solution = match solve_with(chain, &local, &q0, &ik_config(), &mut self.ik) {
            Ok(s) => s,
            Err(IkError::NotConverged {
                position_error,
                orientation_error,
                ..
            }) => {
                let residual = position_error + orientation_error;
                return Err(unreachable("no IK solution".into(), residual));
            }
            Err(e) => return Err(unreachable(format!("IK: {e}"), f64::INFINITY)),
        };
        let mut state = world.state().clone();
        for (&v, &x) in chain.tree_variables().iter().zip(&solution.q) {
            state.q[v] = x;
        }
        world.set_state(state).map_err(world_failure)?;
        let collides = world
            .check(&mut self.scratch, &CollisionQuery::robot())
            .map_err(world_failure)?;
        let gripper = |l: usize| arm_model.gripper_links.contains(&l) || l == arm_model.tool_link;
        let allowed = |a: Body, b: Body| match (a, b) {
            (Body::RobotLink(r), Body::Environment(e))
            | (Body::Environment(e), Body::RobotLink(r)) => {
                holding && gripper(r) && self.kitchen.is_drawer_link(e)
            }
            _ => false,
        };
        if collides && !self.scratch.pairs().iter().all(|p| allowed(p.a, p.b)) {
            return Err(self
                .collision_failure(&world, collision_class, "the key pose")
                .with_detail("arm", arm));
        }
        self.world = world;
        self.stage = stage;
        Ok(())
    }

    /// A failure of `class` naming the colliding pairs of the last check
    /// (on `world`).
    fn collision_failure(&self, world: &World, class: FailureClass, what: &str) -> Failure {
        let mut f = Failure::new(class, format!("{what} is in collision"));
        for p in world.named_pairs(&self.scratch) {
            f = f.with_collision(p.a.1, p.b.1);
        }
        f
    }
}

/// IK for key poses: a real controller's tolerances, a small budget
/// (unreachable poses are common while sampling), a fixed seed.
fn ik_config() -> IkConfig {
    IkConfig {
        position_tolerance: 1e-4,
        orientation_tolerance: 1e-3,
        max_restarts: 12,
        ..IkConfig::default()
    }
}

fn world_failure(e: WorldError) -> Failure {
    Failure::new(FailureClass::Simple, format!("world: {e}"))
}

/// `a` wrapped into `(-π, π]`.
pub fn wrap_angle(a: f64) -> f64 {
    let w = a.rem_euclid(std::f64::consts::TAU);
    if w > std::f64::consts::PI {
        w - std::f64::consts::TAU
    } else {
        w
    }
}

/// A planar base pose as a designator pose (on the floor, turned about z).
pub fn pose_of_base(b: BasePose) -> Pose {
    let half = b.yaw / 2.0;
    Pose::new([b.x, b.y, 0.0], [0.0, 0.0, half.sin(), half.cos()])
}

/// The planar base pose of a designator pose.
pub fn base_of(p: &Pose) -> BasePose {
    let [qx, qy, qz, qw] = p.orientation;
    let yaw = (2.0 * (qw * qz + qx * qy)).atan2(1.0 - 2.0 * (qy * qy + qz * qz));
    BasePose {
        x: p.position[0],
        y: p.position[1],
        yaw,
    }
}

/// A designator pose as an isometry.
pub fn iso_of(p: &Pose) -> Isometry3<f64> {
    let [x, y, z] = p.position;
    let [qx, qy, qz, qw] = p.orientation;
    let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(qw, qx, qy, qz));
    Isometry3::from_parts(Vector3::new(x, y, z).into(), q)
}

/// An isometry as a designator pose.
pub fn pose_of(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.coords;
    Pose::new([t.x, t.y, t.z], [q.x, q.y, q.z, q.w])
}
