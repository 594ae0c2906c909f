//! Teleporting the robot through key poses: the geometric core that both
//! process-module backends share. A base goal is checked for collisions; an
//! arm motion solves IK for each key pose (after a cheap reach test) and
//! checks the robot, what it holds and the objects around it for collisions
//! at each solution. Failures come back with the paper's classes and the
//! colliding pairs or the IK residual.

use std::sync::Arc;

use nalgebra::Isometry3;
use prospect_ik::{Chain, IkConfig, IkWorkspace, solve_with};
use prospect_plan_core::{Failure, FailureClass};
use prospect_world::description::GripperDescription;
use prospect_world::visibility::VisibilityConfig;
use prospect_world::{Body, CollisionQuery, CollisionScratch, StaticWorld, World, WorldError};

use crate::error::FetchDeliverError;

/// An arm, resolved for teleporting.
#[derive(Debug, Clone)]
pub struct ArmKinematics {
    /// The arm's name in the robot description.
    pub name: String,
    /// Its index in `Robot::arms`.
    pub index: usize,
    /// From the robot's root link to the arm's chain root (e.g. through the torso).
    pub mount: Chain,
    /// Tree variables of `mount`.
    mount_variables: Vec<usize>,
    /// Tree variables of the arm chain.
    variables: Vec<usize>,
    /// Robot links of the arm's gripper (they may touch what the arm grasps).
    gripper_links: Vec<usize>,
    /// The park pose as (tree variable, value).
    park: Vec<(usize, f64)>,
    /// The pose it parks in while holding an object (the description's
    /// `carry`), as (tree variable, value); the park pose if empty.
    carry: Vec<(usize, f64)>,
    /// The gripper's joints closed (its narrowest opening), as (tree
    /// variable, value): an arm that parks holding nothing closes its
    /// gripper, so that the parked robot's shape does not depend on how
    /// the last pick attempt left the fingers.
    closed: Vec<(usize, f64)>,
}

/// What teleporting needs to know about a robot, built once per scene.
#[derive(Debug, Clone)]
pub struct Kinematics {
    /// The arms.
    pub arms: Vec<ArmKinematics>,
    /// The tree variable of the torso joint, if the robot has one.
    pub torso: Option<usize>,
    /// Where the base can drive (set by the domain); goals outside it are
    /// `navigation-pose-unreachable`.
    pub floor_plan: Option<Arc<crate::costmap::FloorPlan>>,
}

impl ArmKinematics {
    /// Puts the arm's joints of `world` at `q` (the arm chain's variables,
    /// in order).
    fn set_joints(&self, world: &mut World, q: &[f64]) -> Result<(), Failure> {
        let mut next = world.state().clone();
        for (&v, &x) in self.variables.iter().zip(q) {
            next.q[v] = x;
        }
        world.set_state(next).map_err(world_failure)
    }

    /// Whether the arm's gripper holds `object`.
    fn holds(&self, object: &prospect_world::ObjectState) -> bool {
        object
            .attached
            .as_ref()
            .is_some_and(|a| self.gripper_links.contains(&a.link))
    }

    /// Whether the pair `a`, `b` is the arm's gripper touching the object
    /// `touching`: the contact a grasp is made of, which is no collision.
    fn grasp_contact(&self, touching: Option<usize>, a: Body, b: Body) -> bool {
        match (a, b) {
            (Body::RobotLink(l), Body::Object(o)) | (Body::Object(o), Body::RobotLink(l)) => {
                Some(o) == touching && self.gripper_links.contains(&l)
            }
            _ => false,
        }
    }
}

impl Kinematics {
    /// Resolves every arm of the robot of `statics`.
    pub fn new(statics: &StaticWorld) -> Result<Kinematics, FetchDeliverError> {
        let robot = statics.robot();
        let tree = robot.model().tree();
        let root = tree.link_name(tree.root()).unwrap_or_default().to_string();
        let mut arms = Vec::new();
        for (index, arm) in robot.arms().iter().enumerate() {
            let mount_root = robot.link_name(arm.root_link).to_string();
            let mount = tree.chain(&root, &mount_root).map_err(|e| {
                FetchDeliverError::Invalid(format!(
                    "arm \"{}\": no chain from {root} to {mount_root}: {e}",
                    arm.description.name
                ))
            })?;
            let variables = |pose: &[f64]| -> Result<Vec<(usize, f64)>, FetchDeliverError> {
                let joints = arm.description.joints.iter().zip(pose);
                Ok(joints
                    .map(|(joint, &value)| robot.variable(joint).map(|v| (v, value)))
                    .collect::<Result<_, _>>()?)
            };
            let park = variables(&arm.description.park)?;
            let carry = variables(&arm.description.carry)?;
            let closed = match &arm.description.gripper {
                Some(g) => g
                    .joints
                    .iter()
                    .map(|j| robot.variable(j).map(|v| (v, g.joint_range[0])))
                    .collect::<Result<_, _>>()?,
                None => Vec::new(),
            };
            arms.push(ArmKinematics {
                park,
                carry,
                closed,
                name: arm.description.name.clone(),
                index,
                mount_variables: mount.tree_variables().to_vec(),
                mount,
                variables: arm.chain.tree_variables().to_vec(),
                gripper_links: arm
                    .gripper_links
                    .iter()
                    .copied()
                    .chain([arm.tool_link])
                    .collect(),
            });
        }
        let torso = robot
            .description()
            .torso
            .as_ref()
            .and_then(|t| robot.variable(&t.joint).ok());
        Ok(Kinematics {
            arms,
            torso,
            floor_plan: None,
        })
    }

    /// The arm called `name`.
    pub fn arm(&self, name: &str) -> Option<&ArmKinematics> {
        self.arms.iter().find(|a| a.name == name)
    }

    /// Puts every arm of `state` in its park pose with its gripper closed,
    /// or in its carry pose while its gripper holds an object; whether any
    /// joint moved.
    pub fn park(&self, state: &mut prospect_world::WorldState) -> bool {
        let mut moved = false;
        for k in &self.arms {
            let holding = state.objects.iter().any(|o| k.holds(o));
            let pose = if holding && !k.carry.is_empty() {
                &k.carry
            } else {
                &k.park
            };
            let gripper: &[(usize, f64)] = if holding { &[] } else { &k.closed };
            for &(v, x) in pose.iter().chain(gripper) {
                moved |= (state.q[v] - x).abs() > 1e-6;
                state.q[v] = x;
            }
        }
        moved
    }
}

/// The IK seed of every arm motion of projection and of the simulated
/// reality: an arm motion's IK is then a function of its key poses and the
/// robot's state, so that reality, at the parameters of the chosen rollout,
/// finds the arm configurations the rollout found (those reached through
/// the same random restarts and alternatives), and differs from it only by
/// its errors of perception and base placement.
pub const ARM_MOTION_IK_SEED: u64 = 0;

/// How many further IK solutions the process modules try for a key pose
/// whose first solution collides (see [`Teleporter::ik_alternatives`]).
pub const IK_ALTERNATIVES: usize = 16;

/// The share of an object's samples that a detection must see when the
/// teleporter has a pose margin: twice what it needs without
/// ([`VisibilityConfig::default`]). An object seen only at the edge of the
/// view, or past the robot's own arm, may be lost with the robot's error in
/// base placement, so projection prefers a base from which it is seen well.
pub const MARGIN_VISIBLE_FRACTION: f64 = 0.6;

/// Reusable buffers of one rollout (or one reality run): nothing here is
/// shared between rollouts.
pub struct Teleporter {
    statics: Arc<StaticWorld>,
    kinematics: Arc<Kinematics>,
    scratch: CollisionScratch,
    ik: IkWorkspace,
    mount_q: Vec<f64>,
    arm_q: Vec<f64>,
    /// IK settings used for every key pose.
    pub ik_config: IkConfig,
    /// If positive, a key pose counts as reachable only if it stays
    /// reachable with the target moved this far (metres) in each horizontal
    /// direction, the arm there touching no part of the environment
    /// (`manipulation-goal-in-collision` when it does, with the margin in
    /// the failure's details): the robot's expected error of perception
    /// and base placement, so that projection prefers parameters that
    /// survive it. A detection then needs [`MARGIN_VISIBLE_FRACTION`] of
    /// the object seen.
    pub pose_margin_m: f64,
    /// When the IK solution of a key pose collides, how many further
    /// solutions (IK from configurations drawn within the joint limits) to
    /// try before the key pose fails with `manipulation-goal-in-collision`,
    /// as a collision-aware IK does. A redundant arm reaches most poses with
    /// its elbow up or down, and which one IK lands on otherwise depends on
    /// the seed. 0 takes the first solution ([`Teleporter::new`]'s default).
    pub ik_alternatives: usize,
}

impl std::fmt::Debug for Teleporter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Teleporter")
            .field("ik_config", &self.ik_config)
            .finish()
    }
}

/// IK settings for plans: tolerances of a real controller, a small budget,
/// because unreachable key poses are the common case while sampling.
pub fn planning_ik_config() -> IkConfig {
    IkConfig {
        position_tolerance: 1e-4,
        orientation_tolerance: 1e-3,
        max_iterations: 40,
        max_restarts: 12,
        ..IkConfig::default()
    }
}

/// Collision failure of `class` naming every colliding pair in `scratch`.
fn collision_failure(
    scratch: &CollisionScratch,
    world: &World,
    class: FailureClass,
    what: &str,
) -> Failure {
    let pairs = world.named_pairs(scratch);
    let mut f = Failure::new(class, format!("{what} in collision"));
    for p in pairs {
        f = f.with_collision(p.a.1, p.b.1);
    }
    f
}

/// Whether the robot in `world` collides with anything, contacts of the
/// gripper of `arm` with the object `touching` excepted (see
/// [`Teleporter::robot_collides`]).
fn robot_collides_in(
    scratch: &mut CollisionScratch,
    world: &World,
    arm: Option<&ArmKinematics>,
    touching: Option<usize>,
) -> Result<bool, Failure> {
    if !world
        .check(scratch, &CollisionQuery::robot())
        .map_err(world_failure)?
    {
        return Ok(false);
    }
    let (Some(arm), Some(_)) = (arm, touching) else {
        return Ok(true);
    };
    Ok(scratch
        .pairs()
        .iter()
        .any(|p| !arm.grasp_contact(touching, p.a, p.b)))
}

/// Whether a pair of the last collision query on `scratch` involves the
/// gripper of `arm` or an object attached to it (contacts of the gripper
/// with `touching` excepted): bodies whose pose the key pose fixes.
fn gripper_side_collides(
    scratch: &CollisionScratch,
    world: &World,
    arm: &ArmKinematics,
    touching: Option<usize>,
) -> bool {
    let fixed = |b: Body| match b {
        Body::RobotLink(l) => arm.gripper_links.contains(&l),
        Body::Object(o) => world.state().objects.get(o).is_some_and(|o| arm.holds(o)),
        Body::Environment(_) => false,
    };
    scratch
        .pairs()
        .iter()
        .any(|p| !arm.grasp_contact(touching, p.a, p.b) && (fixed(p.a) || fixed(p.b)))
}

/// The arm called `arm` and the index of the object `touching` names, or
/// the failure of a motion that names either wrongly.
fn resolve_arm<'k>(
    kinematics: &'k Kinematics,
    statics: &StaticWorld,
    arm: &str,
    touching: Option<&str>,
) -> Result<(&'k ArmKinematics, Option<usize>), Failure> {
    let arm_k = kinematics.arm(arm).ok_or_else(|| {
        Failure::new(
            FailureClass::ManipulationPoseUnreachable,
            format!("the robot has no arm \"{arm}\""),
        )
    })?;
    let touching = match touching {
        Some(name) => Some(statics.object_index(name).map_err(world_failure)?),
        None => None,
    };
    Ok((arm_k, touching))
}

fn world_failure(e: WorldError) -> Failure {
    Failure::new(FailureClass::Simple, format!("world: {e}"))
}

impl Teleporter {
    /// A teleporter with the same settings and buffers of its own (for a
    /// copy of the process modules that runs apart).
    pub fn with_same_settings(&self) -> Teleporter {
        Teleporter {
            ik_config: self.ik_config.clone(),
            pose_margin_m: self.pose_margin_m,
            ik_alternatives: self.ik_alternatives,
            ..Teleporter::new(self.statics.clone(), self.kinematics.clone())
        }
    }

    /// A teleporter for worlds of `statics`.
    pub fn new(statics: Arc<StaticWorld>, kinematics: Arc<Kinematics>) -> Teleporter {
        let scratch = statics.scratch();
        Teleporter {
            statics,
            kinematics,
            scratch,
            ik: IkWorkspace::default(),
            mount_q: Vec::new(),
            arm_q: Vec::new(),
            ik_config: planning_ik_config(),
            pose_margin_m: 0.0,
            ik_alternatives: 0,
        }
    }

    /// The robot's kinematics.
    pub fn kinematics(&self) -> &Kinematics {
        &self.kinematics
    }

    /// Puts the base of `world` at `goal` and checks the robot against the
    /// environment and the objects: `navigation-goal-in-collision` naming the
    /// pairs if they touch; `navigation-pose-unreachable` for a goal off
    /// where a robot without a mobile base stands.
    pub fn place_base(
        &mut self,
        world: &mut World,
        x: f64,
        y: f64,
        yaw: f64,
    ) -> Result<(), Failure> {
        let from = world.state().base;
        if self.statics.robot().description().base.is_none()
            && ((x - from.x).hypot(y - from.y) > 1e-9 || wrap_angle(yaw - from.yaw).abs() > 1e-9)
        {
            return Err(Failure::new(
                FailureClass::NavigationPoseUnreachable,
                format!("the robot has no mobile base: it cannot drive to ({x:.2}, {y:.2})"),
            ));
        }
        if let Some(plan) = &self.kinematics.floor_plan
            && !plan.is_reachable(x, y)
        {
            return Err(Failure::new(
                FailureClass::NavigationPoseUnreachable,
                format!("no path to the base goal ({x:.2}, {y:.2})"),
            ));
        }
        world.set_base(x, y, yaw).map_err(|e| {
            Failure::new(
                FailureClass::NavigationPoseUnreachable,
                format!("base goal: {e}"),
            )
        })?;
        // With a pose margin (projection), the robot must also stay that far
        // from everything: reality's base lands within its error of the goal.
        let query = CollisionQuery {
            self_collision: false,
            margin: self.pose_margin_m as f32,
            ..CollisionQuery::robot()
        };
        if world
            .check(&mut self.scratch, &query)
            .map_err(world_failure)?
        {
            let class = FailureClass::NavigationGoalInCollision;
            if self.pose_margin_m <= 0.0 {
                return Err(collision_failure(&self.scratch, world, class, "base goal"));
            }
            // Within the margin only, or in collision: the failure says which.
            let within = collision_failure(
                &self.scratch,
                world,
                class,
                "base goal within the pose margin",
            )
            .with_detail("margin", self.pose_margin_m);
            let exact = CollisionQuery {
                margin: 0.0,
                ..query
            };
            return Err(
                if world
                    .check(&mut self.scratch, &exact)
                    .map_err(world_failure)?
                {
                    collision_failure(&self.scratch, world, class, "base goal")
                } else {
                    within
                },
            );
        }
        Ok(())
    }

    /// Whether the robot of `world` collides as it stands (environment,
    /// objects, itself), ignoring contacts of `arm`'s gripper with `touching`.
    pub fn robot_collides(
        &mut self,
        world: &World,
        arm: Option<&ArmKinematics>,
        touching: Option<usize>,
    ) -> Result<bool, Failure> {
        robot_collides_in(&mut self.scratch, world, arm, touching)
    }

    /// Moves the tool of `arm` through `key_poses`: for each, a reach test,
    /// IK seeded with the current configuration, and a collision check at the
    /// solution. On success the world holds the last configuration; on
    /// failure it holds the last one reached.
    pub fn move_arm(
        &mut self,
        world: &mut World,
        arm: &str,
        key_poses: &[Isometry3<f64>],
        touching: Option<&str>,
        seed: u64,
    ) -> Result<(), Failure> {
        self.move_arm_with(world, arm, key_poses, touching, seed, None)
    }

    /// [`Teleporter::move_arm`], appending the arm's configuration at each
    /// key pose reached to `trail` (the arm chain's variables, key pose
    /// after key pose): a plan that [`Teleporter::replay_arm`] carries out
    /// in another world.
    pub fn move_arm_with(
        &mut self,
        world: &mut World,
        arm: &str,
        key_poses: &[Isometry3<f64>],
        touching: Option<&str>,
        seed: u64,
        mut trail: Option<&mut Vec<f64>>,
    ) -> Result<(), Failure> {
        // Borrowed field by field: the kinematics and the static world are
        // shared by the rollouts on every core, and cloning their `Arc`s
        // here, once per motion, bounced the reference counts between the
        // cores.
        let Teleporter {
            statics,
            kinematics,
            scratch,
            ik,
            mount_q,
            arm_q,
            ik_config,
            pose_margin_m,
            ik_alternatives,
        } = self;
        let (arm_k, touching) = resolve_arm(kinematics, statics, arm, touching)?;
        let chain = &statics.robot().arms()[arm_k.index].chain;
        for (k, target) in key_poses.iter().enumerate() {
            let state = world.state();
            mount_q.clear();
            mount_q.extend(arm_k.mount_variables.iter().map(|&v| state.q[v]));
            let b = state.base;
            let base = Isometry3::new(
                nalgebra::Vector3::new(b.x, b.y, 0.0),
                nalgebra::Vector3::z() * b.yaw,
            );
            let mount = base * arm_k.mount.fk(mount_q);
            let local = mount.inv_mul(target);
            let beyond = chain.reach_excess(&local);
            if beyond > 0.0 {
                return Err(Failure::new(
                    FailureClass::ManipulationPoseUnreachable,
                    format!("key pose {k} is {beyond:.3} m beyond the arm's reach"),
                )
                .with_ik_residual(beyond)
                .with_detail("arm", arm)
                .with_detail("key-pose", k as f64));
            }
            arm_q.clear();
            arm_q.extend(arm_k.variables.iter().map(|&v| state.q[v]));
            let mut config = ik_config.clone();
            config.seed = seed.wrapping_add(k as u64);
            match solve_with(chain, &local, arm_q, &config, ik) {
                Ok(sol) => {
                    if *pose_margin_m > 0.0 {
                        let at = Solved {
                            chain,
                            arm: arm_k,
                            mount: &mount,
                            target,
                            q: &sol.q,
                        };
                        let m = *pose_margin_m;
                        if let Err(miss) = margin_holds(ik, m, &at, &config, world, scratch) {
                            let failure = match miss {
                                MarginMiss::Unreachable(residual) => Failure::new(
                                    FailureClass::ManipulationPoseUnreachable,
                                    format!("key pose {k} is not reachable {m:.3} m around it"),
                                )
                                .with_ik_residual(residual),
                                MarginMiss::Collides => collision_failure(
                                    scratch,
                                    world,
                                    FailureClass::ManipulationGoalInCollision,
                                    &format!("key pose {k}, {m:.3} m off,"),
                                ),
                            };
                            // Back where this key pose began: the margin's
                            // neighbours were tests, not motions.
                            arm_k.set_joints(world, arm_q)?;
                            return Err(failure
                                .with_detail("arm", arm)
                                .with_detail("key-pose", k as f64)
                                .with_detail("margin", m));
                        }
                    }
                    arm_k.set_joints(world, &sol.q)?;
                }
                Err(prospect_ik::IkError::NotConverged {
                    position_error,
                    orientation_error,
                    ..
                }) => {
                    return Err(Failure::new(
                        FailureClass::ManipulationPoseUnreachable,
                        format!("no IK solution for key pose {k}"),
                    )
                    .with_ik_residual(position_error + orientation_error)
                    .with_detail("arm", arm)
                    .with_detail("key-pose", k as f64));
                }
                Err(e) => {
                    return Err(Failure::new(
                        FailureClass::ManipulationPoseUnreachable,
                        format!("IK: {e}"),
                    ));
                }
            }
            if robot_collides_in(scratch, world, Some(arm_k), touching)? {
                let failure = collision_failure(
                    scratch,
                    world,
                    FailureClass::ManipulationGoalInCollision,
                    &format!("key pose {k}"),
                )
                .with_detail("arm", arm)
                .with_detail("key-pose", k as f64);
                // Another arm configuration moves the links before the
                // gripper, not the gripper or what it holds: when one of
                // those collides, no alternative can help.
                if gripper_side_collides(scratch, world, arm_k, touching) {
                    return Err(failure);
                }
                let first = world.state().clone();
                let search = Alternatives {
                    chain,
                    arm: arm_k,
                    mount: &mount,
                    target,
                    touching,
                    margin: *pose_margin_m,
                    config: &config,
                    tries: *ik_alternatives,
                };
                if !search.find(world, scratch, ik)? {
                    world.set_state(first).map_err(world_failure)?;
                    return Err(failure);
                }
            }
            if let Some(trail) = trail.as_deref_mut() {
                let q = &world.state().q;
                trail.extend(arm_k.variables.iter().map(|&v| q[v]));
            }
        }
        Ok(())
    }

    /// Carries out in `world` an arm motion planned elsewhere: puts the arm
    /// in each configuration of `trail` (as [`Teleporter::move_arm_with`]
    /// wrote it) and checks the robot for collisions there, with the
    /// failures `move_arm` raises. The base and the mount (torso) must be
    /// where they were when the motion was planned.
    pub fn replay_arm(
        &mut self,
        world: &mut World,
        arm: &str,
        trail: &[f64],
        touching: Option<&str>,
    ) -> Result<(), Failure> {
        let Teleporter {
            statics,
            kinematics,
            scratch,
            ..
        } = self;
        let (arm_k, touching) = resolve_arm(kinematics, statics, arm, touching)?;
        let n = arm_k.variables.len().max(1);
        for (k, q) in trail.chunks(n).enumerate() {
            arm_k.set_joints(world, q)?;
            if robot_collides_in(scratch, world, Some(arm_k), touching)? {
                return Err(collision_failure(
                    scratch,
                    world,
                    FailureClass::ManipulationGoalInCollision,
                    &format!("key pose {k}"),
                )
                .with_detail("arm", arm)
                .with_detail("key-pose", k as f64));
            }
        }
        Ok(())
    }
}

/// The search for another IK solution of a key pose whose first one
/// collides (see [`Teleporter::ik_alternatives`]).
struct Alternatives<'a> {
    chain: &'a Chain,
    arm: &'a ArmKinematics,
    mount: &'a Isometry3<f64>,
    target: &'a Isometry3<f64>,
    touching: Option<usize>,
    margin: f64,
    config: &'a IkConfig,
    tries: usize,
}

impl Alternatives<'_> {
    /// Tries up to `tries` solutions, each from a configuration drawn within
    /// the joint limits (seeded from the key pose's IK seed, so the search is
    /// a function of its inputs); `true` with the world in the first one
    /// that keeps the pose margin and collides with nothing.
    fn find(
        &self,
        world: &mut World,
        scratch: &mut CollisionScratch,
        ik: &mut IkWorkspace,
    ) -> Result<bool, Failure> {
        let local = self.mount.inv_mul(self.target);
        let limits = self.chain.limits();
        let mut start = vec![0.0; self.chain.dof()];
        for j in 0..self.tries {
            let seed = prospect_plan_core::derive_seed(self.config.seed, j as u64);
            let mut rng = crate::random::Rng::new(seed);
            for (q, l) in start.iter_mut().zip(limits) {
                *q = match l {
                    Some(l) => rng.uniform(l.lower, l.upper),
                    None => rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
                };
            }
            let config = IkConfig {
                seed,
                ..self.config.clone()
            };
            let Ok(sol) = solve_with(self.chain, &local, &start, &config, ik) else {
                continue;
            };
            if self.margin > 0.0 {
                let at = Solved {
                    chain: self.chain,
                    arm: self.arm,
                    mount: self.mount,
                    target: self.target,
                    q: &sol.q,
                };
                if margin_holds(ik, self.margin, &at, &config, world, scratch).is_err() {
                    continue;
                }
            }
            self.arm.set_joints(world, &sol.q)?;
            if !robot_collides_in(scratch, world, Some(self.arm), self.touching)? {
                return Ok(true);
            }
        }
        Ok(false)
    }
}

/// A key pose's IK solution, as the pose margin tests it.
struct Solved<'a> {
    chain: &'a prospect_ik::Chain,
    arm: &'a ArmKinematics,
    mount: &'a Isometry3<f64>,
    target: &'a Isometry3<f64>,
    q: &'a [f64],
}

/// Why a key pose's solution does not keep the pose margin.
enum MarginMiss {
    /// A moved target is out of reach; the IK residual.
    Unreachable(f64),
    /// The arm reaching a moved target touches the environment; the world
    /// holds that configuration and `scratch` the pair.
    Collides,
}

/// Solves IK for the solved target moved by the pose margin `m` along +x,
/// -x, +y and -y of the world, each from the target's own solution (so a
/// reachable neighbour converges in a few iterations), and checks the arm
/// there against the environment: the first neighbour out of reach, or
/// whose arm touches the environment, is the miss. Reality's errors of
/// perception and base placement move the target so, and an arm brushing
/// a counter at its target hits it a few centimetres off. The world's arm
/// is left at the last neighbour tested.
fn margin_holds(
    ik: &mut IkWorkspace,
    m: f64,
    at: &Solved<'_>,
    config: &IkConfig,
    world: &mut World,
    scratch: &mut CollisionScratch,
) -> Result<(), MarginMiss> {
    let config = IkConfig {
        max_restarts: 2,
        ..config.clone()
    };
    let environment = CollisionQuery::robot_environment().first_only();
    for (dx, dy) in [(m, 0.0), (-m, 0.0), (0.0, m), (0.0, -m)] {
        let mut moved = *at.target;
        moved.translation.vector += nalgebra::Vector3::new(dx, dy, 0.0);
        let local = at.mount.inv_mul(&moved);
        if !at.chain.may_reach(&local) {
            return Err(MarginMiss::Unreachable(m));
        }
        let sol = solve_with(at.chain, &local, at.q, &config, ik).map_err(|e| {
            MarginMiss::Unreachable(match e {
                prospect_ik::IkError::NotConverged {
                    position_error,
                    orientation_error,
                    ..
                } => position_error + orientation_error,
                _ => m,
            })
        })?;
        if at.arm.set_joints(world, &sol.q).is_err()
            || world.check(scratch, &environment).unwrap_or(true)
        {
            return Err(MarginMiss::Collides);
        }
    }
    Ok(())
}

impl Teleporter {
    /// Points the camera of the robot in `world` at `point` by setting its
    /// pan and tilt joints (as far as the description names them):
    /// `ptu-goal-unreachable` if the point is outside their limits.
    pub fn aim_camera(
        &mut self,
        world: &mut World,
        point: &nalgebra::Point3<f64>,
    ) -> Result<(), Failure> {
        let robot = self.statics.robot();
        let Some(camera) = robot.camera() else {
            return Err(Failure::new(
                FailureClass::PtuGoalUnreachable,
                "the robot has no camera",
            ));
        };
        let d = camera.description.clone();
        let cam = world
            .link_pose(robot.link_name(camera.link))
            .map_err(world_failure)?;
        let b = world.state().base;
        let (dx, dy) = (point.x - b.x, point.y - b.y);
        let mut joints: Vec<(String, f64)> = Vec::new();
        if let Some(pan) = &d.pan_joint {
            let current = world.joint(pan).map_err(world_failure)?;
            // The pan that faces the point from the base centre.
            let wanted = wrap_angle(dy.atan2(dx) - b.yaw);
            joints.push((pan.clone(), wrap_angle(wanted - current) + current));
        }
        if let Some(tilt) = &d.tilt_joint {
            let horizontal = ((point.x - cam.translation.x).powi(2)
                + (point.y - cam.translation.y).powi(2))
            .sqrt();
            let down = cam.translation.z - point.z;
            let angle = down.atan2(horizontal);
            // Whether a positive tilt looks down depends on the joint's
            // axis: take the sign that turns the optical axis to the point.
            let mut best = (f64::NEG_INFINITY, angle);
            let mut q = world.state().q.clone();
            for (name, value) in &joints {
                robot
                    .set_joint(&mut q, name, *value)
                    .map_err(world_failure)?;
            }
            for value in [angle, -angle] {
                if robot.set_joint(&mut q, tilt, value).is_err() {
                    continue;
                }
                let c = world
                    .link_pose_at(&q, robot.link_name(camera.link))
                    .map_err(world_failure)?;
                let to = point.coords - c.translation.vector;
                let facing = (c.rotation * nalgebra::Vector3::z()).dot(&to) / to.norm().max(1e-9);
                if facing > best.0 {
                    best = (facing, value);
                }
            }
            joints.push((tilt.clone(), best.1));
        }
        for (name, value) in &joints {
            let limits = robot.model().joint(name).and_then(|j| j.limits);
            if let Some(l) = limits
                && !(l.0..=l.1).contains(value)
            {
                return Err(Failure::new(
                    FailureClass::PtuGoalUnreachable,
                    format!(
                        "{name} would need {value:.2} rad, outside [{:.2}, {:.2}]",
                        l.0, l.1
                    ),
                ));
            }
        }
        let refs: Vec<(&str, f64)> = joints.iter().map(|(n, v)| (n.as_str(), *v)).collect();
        world.set_joints(&refs).map_err(world_failure)
    }

    /// Whether the robot's camera sees object `object` in `world`, and from
    /// how far. With a pose margin, the object must be seen as well as
    /// [`MARGIN_VISIBLE_FRACTION`] says.
    pub fn sees(&mut self, world: &World, object: &str) -> Result<(bool, f64), Failure> {
        let config = if self.pose_margin_m > 0.0 {
            VisibilityConfig {
                min_visible_fraction: MARGIN_VISIBLE_FRACTION,
            }
        } else {
            VisibilityConfig::default()
        };
        let v = prospect_world::visibility::object_visibility(
            world,
            &mut self.scratch,
            object,
            &config,
        )
        .map_err(world_failure)?;
        // The visibility query left the camera's and the object's poses in
        // the scratch.
        let robot = self.statics.robot();
        let o = self.statics.object_index(object).map_err(world_failure)?;
        let distance = match (robot.camera(), self.scratch.object_poses().get(o)) {
            (Some(c), Some(o)) => self
                .scratch
                .link_poses()
                .get(c.link)
                .map_or(f64::INFINITY, |cam| {
                    (cam.translation.vector - o.translation.vector).norm()
                }),
            _ => f64::INFINITY,
        };
        Ok((v.visible, distance))
    }

    /// Puts every arm of the robot in `world` into its park pose; whether
    /// anything moved.
    pub fn park(&mut self, world: &mut World) -> Result<bool, Failure> {
        let mut state = world.state().clone();
        let moved = self.kinematics.park(&mut state);
        if moved {
            world.set_state(state).map_err(world_failure)?;
        }
        Ok(moved)
    }

    /// Moves the torso of the robot in `world` to `height`; how far it moved
    /// (0 for a robot without a torso).
    pub fn move_torso(&self, world: &mut World, height: f64) -> Result<f64, Failure> {
        let Some(v) = self.kinematics.torso else {
            return Ok(0.0);
        };
        let current = world.state().q[v];
        let name = self.statics.robot().model().tree().variables()[v]
            .name
            .clone();
        world.set_joint(&name, height).map_err(|e| {
            Failure::new(
                FailureClass::ManipulationGoalNotReached,
                format!("torso: {e}"),
            )
        })?;
        Ok((height - current).abs())
    }

    /// The objects of `object_type` (of every type if `None`) that the
    /// robot's camera sees in `world`: name, pose in `world` and distance
    /// from the camera, in the static world's order.
    pub fn visible_objects(
        &mut self,
        world: &World,
        object_type: Option<&str>,
    ) -> Result<Vec<(String, Isometry3<f64>, f64)>, Failure> {
        let names: Vec<String> = self
            .statics
            .objects()
            .iter()
            .filter(|o| object_type.is_none_or(|t| o.kind == t))
            .map(|o| o.name.clone())
            .collect();
        let mut seen = Vec::new();
        for name in names {
            let (visible, distance) = self.sees(world, &name)?;
            if visible {
                let pose = world.object_pose(&name).map_err(world_failure)?;
                seen.push((name, pose, distance));
            }
        }
        Ok(seen)
    }

    /// The gripper of `arm`, borrowed from the robot's description (a
    /// rollout asks for it at every gripper motion: nothing is copied).
    pub fn gripper(&self, arm: &str) -> Result<GripperHandle<'_>, Failure> {
        let robot = self.statics.robot();
        let a = robot.arm(arm).ok_or_else(|| {
            Failure::new(
                FailureClass::GripperLowLevel,
                format!("the robot has no arm \"{arm}\""),
            )
        })?;
        let description = a.description.gripper.as_ref().ok_or_else(|| {
            Failure::new(
                FailureClass::GripperLowLevel,
                format!("arm \"{arm}\" has no gripper"),
            )
        })?;
        Ok(GripperHandle {
            description,
            tool: robot.link_name(a.tool_link),
        })
    }
}

/// The gripper of one arm, resolved from the description.
#[derive(Debug, Clone, Copy)]
pub struct GripperHandle<'a> {
    description: &'a GripperDescription,
    /// The tool frame's link name (what a grasped object is attached to).
    pub tool: &'a str,
}

impl GripperHandle<'_> {
    /// Sets the gripper of `world` to `opening` metres.
    pub fn open_to(&self, world: &mut World, opening: f64) -> Result<(), Failure> {
        let g = self.description;
        let [lo, hi] = g.opening;
        let t = if hi > lo {
            ((opening.clamp(lo, hi)) - lo) / (hi - lo)
        } else {
            0.0
        };
        let value = g.joint_range[0] + t * (g.joint_range[1] - g.joint_range[0]);
        let joints: Vec<(&str, f64)> = g.joints.iter().map(|j| (j.as_str(), value)).collect();
        world.set_joints(&joints).map_err(world_failure)
    }

    /// The widest opening.
    pub fn max_opening(&self) -> f64 {
        self.description.opening[1]
    }
}

/// `a` wrapped into `(-π, π]`.
pub fn wrap_angle(a: f64) -> f64 {
    let mut x = a % std::f64::consts::TAU;
    if x > std::f64::consts::PI {
        x -= std::f64::consts::TAU;
    } else if x <= -std::f64::consts::PI {
        x += std::f64::consts::TAU;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Turning the camera away from the milk step by step until only part
    /// of it is in view: an object seen by less than
    /// [`MARGIN_VISIBLE_FRACTION`] counts as seen without a pose margin and
    /// not with one.
    /// The breakfast, with a teleporter without and one with a 5 cm pose
    /// margin.
    fn exact_and_margin() -> (crate::scene::Scene, Teleporter, Teleporter) {
        let scene = crate::builtin::breakfast().unwrap();
        let kinematics = Arc::new(Kinematics::new(&scene.statics).unwrap());
        let exact = Teleporter::new(scene.statics.clone(), kinematics.clone());
        let mut margin = Teleporter::new(scene.statics.clone(), kinematics);
        margin.pose_margin_m = 0.05;
        (scene, exact, margin)
    }

    #[test]
    fn with_a_pose_margin_an_object_at_the_edge_of_the_view_is_not_seen() {
        let (scene, mut exact, mut margin) = exact_and_margin();
        let mut world = scene.initial.fork();
        let milk = world.object_pose("milk").unwrap().translation.vector;
        let mut scratch = scene.statics.scratch();
        let mut partly = None;
        for k in 0..200 {
            let aside = nalgebra::Point3::new(milk.x, milk.y + f64::from(k) * 0.005, milk.z);
            exact.aim_camera(&mut world, &aside).unwrap();
            let v = prospect_world::visibility::object_visibility(
                &world,
                &mut scratch,
                "milk",
                &VisibilityConfig::default(),
            )
            .unwrap();
            if k == 0 {
                assert!(v.visible_fraction >= MARGIN_VISIBLE_FRACTION, "{v:?}");
            }
            if v.visible && v.visible_fraction < MARGIN_VISIBLE_FRACTION {
                partly = Some(v.visible_fraction);
                break;
            }
        }
        let fraction = partly.expect("the milk is never only partly in view");
        assert!(exact.sees(&world, "milk").unwrap().0, "{fraction}");
        assert!(!margin.sees(&world, "milk").unwrap().0, "{fraction}");
    }

    /// Driving from the start towards +x until the robot first touches
    /// something, and stopping 2 cm short of that: the goal is free, but
    /// within a 5 cm pose margin, which projection's teleporter refuses
    /// with the margin in the failure's details.
    #[test]
    fn a_base_goal_within_the_pose_margin_fails_and_says_so() {
        let (scene, mut exact, mut margin) = exact_and_margin();
        let b = scene.initial.state().base;
        let mut world = scene.initial.fork();
        let (mut free, mut hit) = (0.0, 0.0);
        for k in 1..=400 {
            let d = f64::from(k) * 0.01;
            if exact.place_base(&mut world, b.x + d, b.y, b.yaw).is_err() {
                hit = d;
                break;
            }
            free = d;
        }
        assert!(hit > 0.0, "nothing within 4 m along +x");
        // Bisect the free side down to a millimetre.
        while hit - free > 1e-3 {
            let mid = 0.5 * (free + hit);
            if exact.place_base(&mut world, b.x + mid, b.y, b.yaw).is_ok() {
                free = mid;
            } else {
                hit = mid;
            }
        }
        let goal = b.x + free - 0.02;
        assert!(exact.place_base(&mut world, goal, b.y, b.yaw).is_ok());
        let f = margin.place_base(&mut world, goal, b.y, b.yaw).unwrap_err();
        assert_eq!(f.class, FailureClass::NavigationGoalInCollision);
        assert!(f.details.extra.iter().any(|(k, _)| k == "margin"), "{f:?}");
        // In collision, the failure is a collision, not a margin.
        let f = margin
            .place_base(&mut world, b.x + hit + 0.01, b.y, b.yaw)
            .unwrap_err();
        assert!(!f.details.extra.iter().any(|(k, _)| k == "margin"), "{f:?}");
    }

    /// Tool poses around the breakfast robot's right arm, the robot at
    /// its start, judged with and without alternative IK solutions.
    #[test]
    fn alternative_ik_solutions_avoid_collisions_the_first_one_hits() {
        let scene = crate::builtin::breakfast().unwrap();
        let kinematics = Arc::new(Kinematics::new(&scene.statics).unwrap());
        let mut first = Teleporter::new(scene.statics.clone(), kinematics.clone());
        let mut search = Teleporter::new(scene.statics.clone(), kinematics);
        search.ik_alternatives = IK_ALTERNATIVES;
        let b = scene.initial.state().base;
        let mut rng = crate::random::Rng::new(11);
        let (mut rescued, mut both) = (0, 0);
        for i in 0..300u64 {
            let (r, a) = (rng.uniform(0.4, 0.8), b.yaw + rng.uniform(-1.2, 0.4));
            let target = Isometry3::new(
                nalgebra::Vector3::new(b.x + r * a.cos(), b.y + r * a.sin(), rng.uniform(0.5, 1.1)),
                nalgebra::Vector3::new(rng.normal(1.0), rng.normal(1.0), rng.normal(1.0)),
            );
            let mut w0 = scene.initial.fork();
            let mut w1 = scene.initial.fork();
            let r0 = first.move_arm(&mut w0, "right", &[target], None, i);
            let r1 = search.move_arm(&mut w1, "right", &[target], None, i);
            match (&r0, &r1) {
                (Ok(()), Ok(())) => {
                    both += 1;
                    assert_eq!(w0.state().q, w1.state().q, "a free first solution is kept");
                }
                (Err(f), Ok(())) => {
                    assert_eq!(f.class, FailureClass::ManipulationGoalInCollision);
                    rescued += 1;
                }
                (Ok(()), Err(f)) => panic!("the search lost a free solution: {f:?}"),
                (Err(_), Err(_)) => {}
            }
            if r1.is_ok() {
                let arm = kinematics_arm(&search).cloned();
                assert!(!search.robot_collides(&w1, arm.as_ref(), None).unwrap());
            }
        }
        assert!(both > 0 && rescued > 0, "both {both}, rescued {rescued}");
    }

    fn kinematics_arm(t: &Teleporter) -> Option<&ArmKinematics> {
        t.kinematics.arm("right")
    }

    #[test]
    fn a_planned_arm_motion_replays_to_the_same_configuration() {
        let scene = crate::builtin::breakfast().unwrap();
        let kinematics = Arc::new(Kinematics::new(&scene.statics).unwrap());
        let mut t = Teleporter::new(scene.statics.clone(), kinematics);
        let b = scene.initial.state().base;
        let mut rng = crate::random::Rng::new(5);
        let mut replayed = 0;
        for i in 0..50u64 {
            let target = Isometry3::new(
                nalgebra::Vector3::new(
                    b.x + rng.uniform(0.3, 0.7),
                    b.y - rng.uniform(0.0, 0.4),
                    0.9,
                ),
                nalgebra::Vector3::zeros(),
            );
            let mut planned = scene.initial.fork();
            let mut trail = Vec::new();
            if t.move_arm_with(
                &mut planned,
                "right",
                &[target, target],
                None,
                i,
                Some(&mut trail),
            )
            .is_err()
            {
                continue;
            }
            let mut other = scene.initial.fork();
            t.replay_arm(&mut other, "right", &trail, None).unwrap();
            assert_eq!(other.state().q, planned.state().q);
            replayed += 1;
        }
        assert!(replayed > 0);
    }

    #[test]
    fn an_arm_that_holds_an_object_parks_in_its_carry_pose() {
        let scene = crate::builtin::breakfast().unwrap();
        let mut k = Kinematics::new(&scene.statics).unwrap();
        let carry: Vec<(usize, f64)> = k.arms[0].park.iter().map(|&(v, _)| (v, 0.1)).collect();
        k.arms[0].carry = carry.clone();
        let tool = scene.statics.robot().arms()[0].tool_link;
        let tool_name = scene.statics.robot().link_name(tool).to_string();

        let mut world = scene.initial.fork();
        world.attach("milk", &tool_name).unwrap();
        let mut state = world.state().clone();
        k.park(&mut state);
        for &(v, x) in &carry {
            assert_eq!(state.q[v], x, "holding: the carry pose");
        }
        // The other arm holds nothing: its park pose.
        for &(v, x) in &k.arms[1].park {
            assert_eq!(state.q[v], x);
        }

        world.detach("milk").unwrap();
        let mut state = world.state().clone();
        k.park(&mut state);
        for &(v, x) in &k.arms[0].park {
            assert_eq!(state.q[v], x, "empty-handed: the park pose");
        }
    }

    /// Over the breakfast's pick key poses, from bases on rings around each
    /// object: every key pose a 5 cm margin accepts, the exact teleporter
    /// accepts, and some that the exact one reaches without touching
    /// anything fail with the margin because the arm, reaching a target
    /// 5 cm off, touches the environment (`manipulation-goal-in-collision`
    /// with the margin in its details).
    #[test]
    fn with_a_pose_margin_an_arm_that_touches_the_environment_a_margin_off_fails() {
        let (scene, mut exact, mut margin) = exact_and_margin();
        let mut brushed = 0;
        for object in &scene.objects {
            let pose = scene.initial.object_pose(&object.name).unwrap();
            for &grasp in &object.grasps {
                let k = crate::rules::pick_poses(object, &pose, grasp, 0.0);
                for step in 0..24 {
                    let heading = f64::from(step) * std::f64::consts::TAU / 24.0;
                    for radius in [0.5, 0.6, 0.7, 0.8, 0.9] {
                        let (x, y) = (
                            pose.translation.x - radius * heading.cos(),
                            pose.translation.y - radius * heading.sin(),
                        );
                        let mut base = scene.initial.fork();
                        exact.park(&mut base).unwrap();
                        if exact.place_base(&mut base, x, y, heading).is_err() {
                            continue;
                        }
                        exact.move_torso(&mut base, 0.3).unwrap();
                        for arm in ["left", "right"] {
                            let keys = [k.pre_grasp, k.grasp];
                            let touching = Some(object.name.as_str());
                            let mut w = base.fork();
                            let without = exact.move_arm(&mut w, arm, &keys, touching, 0);
                            let mut w = base.fork();
                            let with = margin.move_arm(&mut w, arm, &keys, touching, 0);
                            assert!(with.is_err() || without.is_ok(), "{with:?} {without:?}");
                            if let (Ok(()), Err(f)) = (&without, &with)
                                && f.class == FailureClass::ManipulationGoalInCollision
                            {
                                assert!(
                                    f.details.extra.iter().any(|(k, _)| k == "margin"),
                                    "{f:?}"
                                );
                                brushed += 1;
                            }
                        }
                    }
                }
            }
        }
        assert!(
            brushed > 0,
            "no key pose touches the environment a margin off"
        );
    }
}
