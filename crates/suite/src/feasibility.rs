//! A feasibility oracle for the transports of a scene, independent of the
//! plans' sampling: whether each transport *can* be done at all in the
//! belief without noise, found by exhaustive search rather than by rollouts.
//!
//! For each transport it searches, in the scene's initial world (every other
//! object where the scene puts it, as `prospect project` sees it):
//!
//! - **Base poses** on a grid around the object (for the pick) and around
//!   the target (for the place): positions every
//!   [`grid_step_m`](FeasibilityOptions::grid_step_m) (5 cm) within the
//!   *reach radius* of the reference point, and at each position headings
//!   every [`yaw_step_rad`](FeasibilityOptions::yaw_step_rad) (15°, rounded
//!   down to divide the full turn) starting from facing the reference point.
//!   The reach radius comes from the robot description: for every arm and
//!   torso height, the horizontal distance from the base to the arm's reach
//!   centre plus the arm's maximum reach (`prospect_ik::Chain::max_reach`),
//!   plus how far a grasp's tool pose lies from the reference point. No base
//!   pose farther away can reach the grasp (or place) pose. A robot without
//!   a `[base]` has one base pose: where it stands.
//! - **Every arm** of the robot and **every grasp** the object allows.
//! - **Every torso height** from the lower to the upper limit of the torso
//!   joint in steps of [`torso_step_m`](FeasibilityOptions::torso_step_m)
//!   (5 cm; the upper limit included), after the height the plans' rule
//!   ([`torso_height`]) gives for the key pose. A robot without a torso has
//!   one height.
//!
//! A transport is **feasible** when there are an arm and a grasp with
//!
//! 1. a *pick configuration*: a base pose on the floor reachable from the
//!    robot's start ([`FloorPlan::is_reachable`](prospect_fetch_deliver::costmap::FloorPlan::is_reachable))
//!    where the robot with parked arms touches neither the environment nor
//!    an object ([`Teleporter::place_base`], as navigation checks it), and a
//!    torso height from which the pick runs as the projection backend runs
//!    it: the gripper opened to the grasp's opening, the reaching key poses
//!    (pre-grasp, grasp) and, with the object attached, the lifting key pose
//!    ([`pick_poses`]) each reachable by IK and free of collisions
//!    ([`Teleporter::move_arm`]: robot against environment, objects and
//!    itself; the gripper may touch the object); and
//! 2. a *place configuration* for the same arm and grasp, starting from the
//!    world the pick left with the arms parked (the object in the hand): a
//!    base pose and torso height as above, checked with the object attached,
//!    from which the placing key poses (pre-place, place) are reachable and
//!    free, and, the object released, the retreat (or, as the plans do when
//!    backing off fails, going back up to the pre-place pose).
//!
//! IK uses the plans' settings ([`planning_ik_config`](prospect_fetch_deliver::teleport::planning_ik_config)),
//! seeded from the configuration each key pose starts from, with one fixed
//! seed: the search is a function of the scene and the options only. Before
//! IK, every key pose of a configuration is tested against the arm's reach
//! (`prospect_ik::Chain::reach_excess`, a necessary condition), and only
//! configurations that pass are solved; a base pose is checked for
//! collisions only when some configuration at it passes.
//!
//! What it does not check: searching and perceiving the object (looking at
//! it, its visibility from the pick base), the other targets near the
//! requested one that delivering may try, and the order of transports (each
//! is checked in the initial world, not after the ones before it). The
//! projection's pose margin ([`ProjectionSettings::pose_margin_m`](prospect_fetch_deliver::ProjectionSettings::pose_margin_m))
//! is off by default ([`pose_margin_m`](FeasibilityOptions::pose_margin_m)):
//! it is a preference of projection for parameters that survive noise, and
//! the oracle asks whether a transport is possible at all.
//!
//! The search goes through the base poses in a fixed order (heading offset
//! from facing the reference, then distance, then bearing) and, at each, the
//! arms in the description's order, the grasps in the scene's order and the
//! torso heights in the order above; the *first* feasible parameters are the
//! first in that order whose pick has a place. Base poses are checked in
//! chunks of [`CHUNK`] on rayon and a transport stops at the chunk where it
//! finds them, so the report, counts included, is the same on any number of
//! threads; only the wall times differ.
//!
//! ```
//! use prospect_fetch_deliver::{Domain, builtin};
//! use prospect_suite::feasibility::{FeasibilityOptions, check};
//!
//! let domain = Domain::new(builtin::breakfast()?)?;
//! let report = check(&domain, &FeasibilityOptions::default())?;
//! for t in &report.transports {
//!     match &t.first {
//!         Some(p) => println!("{}: feasible with the {} arm, {} grasp", t.object, p.arm, p.grasp),
//!         None => println!("{}: infeasible ({})", t.object, t.why.as_deref().unwrap_or("")),
//!     }
//! }
//! assert!(report.all_feasible());
//! # Ok::<(), prospect_fetch_deliver::FetchDeliverError>(())
//! ```

use std::sync::Arc;
use std::time::Instant;

use nalgebra::{Isometry3, Vector3};
use prospect_plan_core::Failure;
use prospect_world::{BasePose, World, WorldState};
use rayon::prelude::*;
use serde::Serialize;

use prospect_fetch_deliver::domain::Domain;
use prospect_fetch_deliver::error::FetchDeliverError;
use prospect_fetch_deliver::grasp::Grasp;
use prospect_fetch_deliver::rules::{GRIPPER_CLEARANCE, pick_poses, place_poses, torso_height};
use prospect_fetch_deliver::scene::SceneObject;
use prospect_fetch_deliver::teleport::{Teleporter, wrap_angle};

/// Base poses checked together on rayon before the search looks for the
/// first hit among them: fixed, so that the report does not depend on the
/// number of threads.
pub const CHUNK: usize = 32;

/// The seed of every IK solve of the oracle.
const IK_SEED: u64 = 0x0fea_5b1e;

/// How densely the oracle searches.
#[derive(Debug, Clone, PartialEq)]
pub struct FeasibilityOptions {
    /// Spacing of the base-position grid (metres; default 0.05, at least
    /// 0.01).
    pub grid_step_m: f64,
    /// Step of the base headings (radians; default 15°, at least 1°),
    /// rounded down to divide the full turn.
    pub yaw_step_rad: f64,
    /// Step of the torso heights (the torso joint's unit, metres for a
    /// prismatic torso; default 0.05, at least 0.005).
    pub torso_step_m: f64,
    /// Accept a key pose only if it stays reachable with the target moved
    /// this far in each horizontal direction, as projection does with its
    /// pose margin (metres; default 0: any reachable pose).
    pub pose_margin_m: f64,
}

impl Default for FeasibilityOptions {
    fn default() -> Self {
        FeasibilityOptions {
            grid_step_m: 0.05,
            yaw_step_rad: 15f64.to_radians(),
            torso_step_m: 0.05,
            pose_margin_m: 0.0,
        }
    }
}

impl FeasibilityOptions {
    /// `Err` naming the option that is out of range.
    pub fn validate(&self) -> Result<(), FetchDeliverError> {
        let check = |name: &str, v: f64, min: f64, unit: &str| {
            if v.is_finite() && v >= min {
                Ok(())
            } else {
                Err(FetchDeliverError::Invalid(format!(
                    "feasibility: {name} is {v}, expected a finite number >= {min} {unit}"
                )))
            }
        };
        check("the grid step", self.grid_step_m, 0.01, "m")?;
        check("the yaw step", self.yaw_step_rad, 1f64.to_radians(), "rad")?;
        check("the torso step", self.torso_step_m, 0.005, "m")?;
        check("the pose margin", self.pose_margin_m, 0.0, "m")?;
        if self.pose_margin_m > 0.5 {
            return Err(FetchDeliverError::Invalid(format!(
                "feasibility: the pose margin is {} m, expected at most 0.5 m",
                self.pose_margin_m
            )));
        }
        Ok(())
    }
}

/// A base pose of the report.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Base {
    /// Metres.
    pub x: f64,
    /// Metres.
    pub y: f64,
    /// Radians, in (-π, π].
    pub yaw: f64,
}

impl From<BasePose> for Base {
    fn from(b: BasePose) -> Self {
        Base {
            x: b.x,
            y: b.y,
            yaw: wrap_angle(b.yaw),
        }
    }
}

/// The first feasible parameters of a transport.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FeasibleParameters {
    /// The arm.
    pub arm: String,
    /// The grasp.
    pub grasp: Grasp,
    /// Where the robot stands to pick the object up.
    pub pick_base: Base,
    /// The torso height of the pick (`None` for a robot without a torso).
    pub pick_torso: Option<f64>,
    /// Where the robot stands to place it.
    pub place_base: Base,
    /// The torso height of the place.
    pub place_torso: Option<f64>,
}

/// How much one stage (pick or place) of a transport checked.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct StageCounts {
    /// Radius of the base-position grid around the reference point (metres).
    pub radius_m: f64,
    /// Grid base poses (position and heading) examined. After a pick whose
    /// arm and grasp have no place, the search goes on from that base pose
    /// without them, so the pick stage may count it again.
    pub base_poses: u64,
    /// Of these, those on the floor reachable from the start.
    pub on_floor: u64,
    /// Configurations (arm, grasp, torso height) tested against the arm's
    /// reach at the base poses on the floor.
    pub configurations: u64,
    /// Base poses where at least one configuration passed the reach test
    /// (checked for collisions then).
    pub in_reach: u64,
    /// Of these, the base poses free of collisions.
    pub collision_free: u64,
    /// Configurations solved with IK and checked for collisions (those that
    /// passed the reach test at a collision-free base pose, until the
    /// first success there).
    pub solved: u64,
}

impl StageCounts {
    fn add(&mut self, o: &StageCounts) {
        self.base_poses += o.base_poses;
        self.on_floor += o.on_floor;
        self.configurations += o.configurations;
        self.in_reach += o.in_reach;
        self.collision_free += o.collision_free;
        self.solved += o.solved;
    }
}

/// What the oracle found for one transport.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransportFeasibility {
    /// The object's name.
    pub object: String,
    /// Whether a pick configuration and a place configuration exist for one
    /// arm and grasp.
    pub feasible: bool,
    /// The first feasible parameters in the search order (`None` when
    /// infeasible).
    pub first: Option<FeasibleParameters>,
    /// Why it is infeasible (`None` when feasible).
    pub why: Option<String>,
    /// What the pick stage checked.
    pub pick: StageCounts,
    /// What the place stage checked (for every arm and grasp that had a pick).
    pub place: StageCounts,
    /// Wall time of this transport's search (milliseconds; machine-dependent).
    pub wall_ms: f64,
}

/// What the oracle found for a scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FeasibilityReport {
    /// The scene's name.
    pub scene: String,
    /// The scene's file.
    pub file: String,
    /// The grid spacing used (metres).
    pub grid_step_m: f64,
    /// The heading step used (degrees, after rounding to divide the turn).
    pub yaw_step_deg: f64,
    /// The torso step used (`None` for a robot without a torso).
    pub torso_step_m: Option<f64>,
    /// The pose margin used (metres).
    pub pose_margin_m: f64,
    /// How many transports are feasible.
    pub feasible: usize,
    /// One entry per transport, in the scene's order.
    pub transports: Vec<TransportFeasibility>,
    /// Wall time of the whole check (milliseconds; machine-dependent).
    pub wall_ms: f64,
}

impl FeasibilityReport {
    /// Whether every transport is feasible.
    pub fn all_feasible(&self) -> bool {
        self.feasible == self.transports.len()
    }

    /// The names of the objects whose transport is infeasible.
    pub fn infeasible(&self) -> Vec<&str> {
        self.transports
            .iter()
            .filter(|t| !t.feasible)
            .map(|t| t.object.as_str())
            .collect()
    }
}

/// Checks every transport of `domain`'s scene (see the module
/// documentation for what exactly).
pub fn check(
    domain: &Arc<Domain>,
    options: &FeasibilityOptions,
) -> Result<FeasibilityReport, FetchDeliverError> {
    check_each(domain, options, |_, _| {})
}

/// [`check`], calling `done(index, result)` after each transport (for a
/// progress bar).
pub fn check_each(
    domain: &Arc<Domain>,
    options: &FeasibilityOptions,
    mut done: impl FnMut(usize, &TransportFeasibility),
) -> Result<FeasibilityReport, FetchDeliverError> {
    options.validate()?;
    let started = Instant::now();
    let setup = Setup::new(domain, options)?;
    let mut transports = Vec::with_capacity(domain.scene.transports.len());
    for (i, t) in domain.scene.transports.iter().enumerate() {
        let r = setup.transport(&t.object, &t.target)?;
        done(i, &r);
        transports.push(r);
    }
    Ok(FeasibilityReport {
        scene: domain.scene.name.clone(),
        file: domain.scene.file.display().to_string(),
        grid_step_m: options.grid_step_m,
        yaw_step_deg: (std::f64::consts::TAU / setup.yaws as f64).to_degrees(),
        torso_step_m: setup.torso_range.map(|_| options.torso_step_m),
        pose_margin_m: options.pose_margin_m,
        feasible: transports.iter().filter(|t| t.feasible).count(),
        transports,
        wall_ms: started.elapsed().as_secs_f64() * 1e3,
    })
}

/// The oracle for the transport of `object` alone, as [`check`] reports it
/// (for a caller that stops at the first infeasible transport, such as a
/// scene generator rejecting a scene).
///
/// ```
/// use prospect_fetch_deliver::{Domain, builtin};
/// use prospect_suite::feasibility::{FeasibilityOptions, check_transport};
///
/// let domain = Domain::new(builtin::breakfast()?)?;
/// let options = FeasibilityOptions::default();
/// let rejected = domain.scene.transports.iter().find_map(|t| {
///     match check_transport(&domain, &t.object, &options) {
///         Ok(r) if r.feasible => None,
///         other => Some(other),
///     }
/// });
/// assert!(rejected.is_none());
/// # Ok::<(), prospect_fetch_deliver::FetchDeliverError>(())
/// ```
pub fn check_transport(
    domain: &Arc<Domain>,
    object: &str,
    options: &FeasibilityOptions,
) -> Result<TransportFeasibility, FetchDeliverError> {
    options.validate()?;
    let t = domain.scene.transport(object)?;
    Setup::new(domain, options)?.transport(&t.object, &t.target)
}

/// One arm, resolved for the search.
struct ArmSetup {
    name: String,
    /// Index into `Robot::arms` (for its chain).
    index: usize,
    /// The tool frame's link name (what a grasped object is attached to).
    tool: String,
}

/// What every transport of a scene shares.
struct Setup<'d> {
    domain: &'d Arc<Domain>,
    options: FeasibilityOptions,
    arms: Vec<ArmSetup>,
    /// The initial world with the arms parked, as the robot drives.
    parked: World,
    /// Headings per position.
    yaws: usize,
    /// Whether the robot drives.
    mobile: bool,
    torso_range: Option<(f64, f64)>,
    torso_offset: f64,
    /// Torso heights of the grid (one `None` without a torso).
    torso_grid: Vec<Option<f64>>,
    /// The largest horizontal distance from the base to a tool pose any arm
    /// may reach, over the torso grid.
    reach_radius: f64,
}

/// A configuration that passed the reach test: (combination, torso index).
type Passing = (usize, usize);

/// A pick that worked.
struct PickHit {
    combo: usize,
    base: BasePose,
    torso: Option<f64>,
    /// The world after the pick, the arms parked: where the place starts.
    held: WorldState,
}

/// A place that worked.
#[derive(Clone, Copy)]
struct PlaceHit {
    base: BasePose,
    torso: Option<f64>,
}

impl<'d> Setup<'d> {
    fn new(
        domain: &'d Arc<Domain>,
        options: &FeasibilityOptions,
    ) -> Result<Self, FetchDeliverError> {
        let statics = &domain.scene.statics;
        let robot = statics.robot();
        let arms = domain
            .kinematics
            .arms
            .iter()
            .map(|a| ArmSetup {
                name: a.name.clone(),
                index: a.index,
                tool: robot.link_name(robot.arms()[a.index].tool_link).to_string(),
            })
            .collect();
        let mut parked = domain.scene.initial.fork();
        let mut state = parked.state().clone();
        domain.kinematics.park(&mut state);
        parked.set_state(state)?;
        let yaws = ((std::f64::consts::TAU / options.yaw_step_rad).ceil() as usize).max(1);
        let torso_range = domain
            .torso_range
            .filter(|_| domain.kinematics.torso.is_some());
        let torso_grid = match torso_range {
            Some((lo, hi)) => {
                let n = ((hi - lo) / options.torso_step_m).floor() as usize;
                let mut v: Vec<Option<f64>> = (0..=n)
                    .map(|i| Some(lo + i as f64 * options.torso_step_m))
                    .collect();
                if v.last().is_some_and(|t| t.is_some_and(|t| hi - t > 1e-9)) {
                    v.push(Some(hi));
                }
                v
            }
            None => vec![None],
        };
        let torso_offset = robot
            .description()
            .torso
            .as_ref()
            .map_or(0.0, |t| t.height_offset);
        let mut setup = Setup {
            domain,
            options: options.clone(),
            arms,
            parked,
            yaws,
            mobile: robot.description().base.is_some(),
            torso_range,
            torso_offset,
            torso_grid,
            reach_radius: 0.0,
        };
        let mut radius: f64 = 0.0;
        for (a, arm) in setup.arms.iter().enumerate() {
            let chain = &robot.arms()[arm.index].chain;
            for t in &setup.torso_grid {
                let centre = setup.mount(a, *t) * nalgebra::Point3::from(chain.reach_center());
                radius = radius.max(centre.x.hypot(centre.y) + chain.max_reach());
            }
        }
        setup.reach_radius = radius;
        Ok(setup)
    }

    /// The pose of arm `a`'s chain root in the base frame with the torso at
    /// `torso` (the other joints as parked).
    fn mount(&self, a: usize, torso: Option<f64>) -> Isometry3<f64> {
        let k = &self.domain.kinematics.arms[a];
        let mut q = self.parked.state().q.clone();
        if let (Some(v), Some(t)) = (self.domain.kinematics.torso, torso) {
            q[v] = t;
        }
        let mq: Vec<f64> = k.mount.tree_variables().iter().map(|&v| q[v]).collect();
        k.mount.fk(&mq)
    }

    /// The torso heights for a key pose at height `z`: the plans' rule
    /// first, then the grid.
    fn torso_heights(&self, z: f64) -> Vec<Option<f64>> {
        let Some(_) = self.torso_range else {
            return vec![None];
        };
        let rule = torso_height(&self.torso_range, z, self.torso_offset);
        let mut v = vec![Some(rule)];
        v.extend(
            self.torso_grid
                .iter()
                .filter(|t| t.is_some_and(|t| (t - rule).abs() > 1e-9)),
        );
        v
    }

    /// The grid base poses around `centre` within `radius`, in search order.
    fn grid(&self, centre: [f64; 2], radius: f64) -> Vec<BasePose> {
        if !self.mobile {
            return vec![self.parked.state().base];
        }
        let step = self.options.grid_step_m;
        let n = (radius / step).ceil() as i64;
        let mut cells: Vec<(f64, f64, f64, f64)> = Vec::new();
        for i in -n..=n {
            for j in -n..=n {
                let (dx, dy) = (i as f64 * step, j as f64 * step);
                let d = dx.hypot(dy);
                if d <= radius + 1e-9 {
                    let (x, y) = (centre[0] + dx, centre[1] + dy);
                    cells.push((d, dy.atan2(dx), x, y));
                }
            }
        }
        cells.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let turn = std::f64::consts::TAU / self.yaws as f64;
        let mut offsets: Vec<i64> = Vec::with_capacity(self.yaws);
        let mut m = 0i64;
        while offsets.len() < self.yaws {
            let k = if m % 2 == 1 { (m + 1) / 2 } else { -(m / 2) };
            m += 1;
            let r = k.rem_euclid(self.yaws as i64);
            if !offsets.iter().any(|o| o.rem_euclid(self.yaws as i64) == r) {
                offsets.push(k);
            }
        }
        let mut poses = Vec::with_capacity(cells.len() * offsets.len());
        for k in offsets {
            for &(_, bearing, x, y) in &cells {
                // Facing the centre: the bearing from the centre turned around.
                let facing = bearing + std::f64::consts::PI;
                poses.push(BasePose {
                    x,
                    y,
                    yaw: wrap_angle(facing + k as f64 * turn),
                });
            }
        }
        poses
    }

    fn teleporter(&self) -> Teleporter {
        let mut t = Teleporter::new(
            self.domain.scene.statics.clone(),
            self.domain.kinematics.clone(),
        );
        t.pose_margin_m = self.options.pose_margin_m;
        t
    }

    /// Whether every key pose in `keys` is within the reach of arm `a` with
    /// its chain root at `mount` (world frame).
    fn in_reach(&self, a: usize, mount: &Isometry3<f64>, keys: &[Isometry3<f64>]) -> bool {
        let chain = &self.domain.scene.statics.robot().arms()[self.arms[a].index].chain;
        keys.iter()
            .all(|k| chain.reach_excess(&mount.inv_mul(k)) <= 0.0)
    }

    /// The first of `units` (from chunk to chunk, in order) where `eval`
    /// finds a hit, and the counts of every unit evaluated.
    fn first_hit<H: Send>(
        &self,
        units: &[BasePose],
        from: usize,
        counts: &mut StageCounts,
        eval: impl Fn(&mut Teleporter, BasePose, &mut StageCounts) -> Option<H> + Sync,
    ) -> Option<(usize, H)> {
        let mut start = from;
        while start < units.len() {
            let end = (start + CHUNK).min(units.len());
            let results: Vec<(StageCounts, Option<H>)> = units[start..end]
                .par_iter()
                .map_init(
                    || self.teleporter(),
                    |tp, &b| {
                        let mut c = StageCounts::default();
                        let hit = eval(tp, b, &mut c);
                        (c, hit)
                    },
                )
                .collect();
            let mut found = None;
            for (i, (c, hit)) in results.into_iter().enumerate() {
                counts.add(&c);
                if found.is_none()
                    && let Some(h) = hit
                {
                    found = Some((start + i, h));
                }
            }
            if found.is_some() {
                return found;
            }
            start = end;
        }
        None
    }

    /// The oracle for the transport of `object` to `target`.
    fn transport(
        &self,
        object: &str,
        target: &Isometry3<f64>,
    ) -> Result<TransportFeasibility, FetchDeliverError> {
        let started = Instant::now();
        let scene = &self.domain.scene;
        let o = scene.object(object)?;
        let pose = scene.initial.object_pose(object)?;
        let combos: Vec<(usize, Grasp)> = (0..self.arms.len())
            .flat_map(|a| o.grasps.iter().map(move |g| (a, *g)))
            .collect();
        // Per combination: the pick key poses, their torso heights and the
        // arm's mount at each.
        let picks: Vec<ComboPoses> = combos
            .iter()
            .map(|&(a, g)| {
                let k = pick_poses(o, &pose, g, 0.0);
                self.combo_poses(
                    (a, g),
                    vec![k.pre_grasp, k.grasp, k.lift],
                    3,
                    k.grasp.translation.z,
                )
            })
            .collect();
        let reference = pose * o.grasp_frame;
        let pick_radius = self.reach_radius + tool_offset(&reference, &picks);
        let pick_units = self.grid(
            [reference.translation.x, reference.translation.y],
            pick_radius,
        );
        let place_reference = target * o.grasp_frame;
        let places: Vec<ComboPoses> = combos
            .iter()
            .map(|&(a, g)| {
                let k = place_poses(o, target, g, 0.0);
                // The retreat need not be in reach: the plans' placing goes
                // back up to the pre-place pose when backing off fails.
                self.combo_poses(
                    (a, g),
                    vec![k.pre_place, k.place, k.retreat],
                    2,
                    k.place.translation.z,
                )
            })
            .collect();
        let place_radius = self.reach_radius + tool_offset(&place_reference, &places);
        let place_units = self.grid(
            [place_reference.translation.x, place_reference.translation.y],
            place_radius,
        );
        let mut pick_counts = StageCounts {
            radius_m: pick_radius,
            ..StageCounts::default()
        };
        let mut place_counts = StageCounts {
            radius_m: place_radius,
            ..StageCounts::default()
        };
        let mut excluded = vec![false; combos.len()];
        let mut no_place: Vec<String> = Vec::new();
        let mut from = 0;
        let first = loop {
            let hit = self.first_hit(&pick_units, from, &mut pick_counts, |tp, b, c| {
                self.pick_at(tp, b, o, &picks, &excluded, c)
            });
            let Some((unit, pick)) = hit else {
                break None;
            };
            let (a, g) = combos[pick.combo];
            let place = self.place_for(
                o,
                &places[pick.combo],
                &pick.held,
                &place_units,
                &mut place_counts,
            );
            match place {
                Some(place) => {
                    break Some(FeasibleParameters {
                        arm: self.arms[a].name.clone(),
                        grasp: g,
                        pick_base: pick.base.into(),
                        pick_torso: pick.torso,
                        place_base: place.base.into(),
                        place_torso: place.torso,
                    });
                }
                None => {
                    excluded[pick.combo] = true;
                    no_place.push(format!("{} arm {} grasp", self.arms[a].name, g));
                    from = unit;
                }
            }
        };
        let why = match (&first, no_place.is_empty()) {
            (Some(_), _) => None,
            (None, true) => Some(format!(
                "no pick configuration for any arm and grasp ({} solved)",
                pick_counts.solved
            )),
            (None, false) => Some(format!(
                "picked with the {}, but no place configuration for {}",
                no_place.join(", the "),
                if no_place.len() == 1 { "it" } else { "any" }
            )),
        };
        Ok(TransportFeasibility {
            object: object.to_string(),
            feasible: first.is_some(),
            first,
            why,
            pick: pick_counts,
            place: place_counts,
            wall_ms: started.elapsed().as_secs_f64() * 1e3,
        })
    }

    fn combo_poses(
        &self,
        (arm, grasp): (usize, Grasp),
        keys: Vec<Isometry3<f64>>,
        reach_keys: usize,
        z: f64,
    ) -> ComboPoses {
        let torso = self.torso_heights(z);
        let mounts = torso.iter().map(|t| self.mount(arm, *t)).collect();
        ComboPoses {
            arm,
            grasp,
            keys,
            reach_keys,
            torso,
            mounts,
        }
    }

    /// The configurations of `combos` (those not `excluded`) that pass the
    /// reach test at base pose `b`, in search order.
    fn passing(
        &self,
        b: BasePose,
        poses: &[ComboPoses],
        excluded: &[bool],
        c: &mut StageCounts,
    ) -> Vec<Passing> {
        let base = base_iso(b);
        let mut passing = Vec::new();
        for (ci, p) in poses.iter().enumerate() {
            if excluded[ci] {
                continue;
            }
            for (ti, mount) in p.mounts.iter().enumerate() {
                c.configurations += 1;
                if self.in_reach(p.arm, &(base * mount), &p.keys[..p.reach_keys]) {
                    passing.push((ci, ti));
                }
            }
        }
        passing
    }

    /// The first pick configuration at base pose `b`.
    fn pick_at(
        &self,
        tp: &mut Teleporter,
        b: BasePose,
        o: &SceneObject,
        poses: &[ComboPoses],
        excluded: &[bool],
        c: &mut StageCounts,
    ) -> Option<PickHit> {
        let mut world = self.parked.fork();
        let passing = self.stand_at(tp, &mut world, b, poses, excluded, c)?;
        for (ci, ti) in passing {
            c.solved += 1;
            let p = &poses[ci];
            let mut w = world.fork();
            if self.pick(tp, &mut w, o, p, p.torso[ti]).is_ok() && tp.park(&mut w).is_ok() {
                return Some(PickHit {
                    combo: ci,
                    base: b,
                    torso: p.torso[ti],
                    held: w.state().clone(),
                });
            }
        }
        None
    }

    /// Counts base pose `b`, checks that it is on the floor, that some
    /// configuration passes the reach test there and that the robot of
    /// `world` stands there free of collisions: the passing configurations.
    fn stand_at(
        &self,
        tp: &mut Teleporter,
        world: &mut World,
        b: BasePose,
        poses: &[ComboPoses],
        excluded: &[bool],
        c: &mut StageCounts,
    ) -> Option<Vec<Passing>> {
        c.base_poses += 1;
        if self.mobile && !self.domain.floor_plan.is_reachable(b.x, b.y) {
            return None;
        }
        c.on_floor += 1;
        let passing = self.passing(b, poses, excluded, c);
        if passing.is_empty() {
            return None;
        }
        c.in_reach += 1;
        tp.place_base(world, b.x, b.y, b.yaw).ok()?;
        c.collision_free += 1;
        Some(passing)
    }

    /// The pick of the plans, as the projection backend runs it: torso,
    /// gripper opening, reaching (pre-grasp, grasp), gripping, lifting.
    fn pick(
        &self,
        tp: &mut Teleporter,
        w: &mut World,
        o: &SceneObject,
        p: &ComboPoses,
        torso: Option<f64>,
    ) -> Result<(), Failure> {
        let (arm, g, keys) = (&self.arms[p.arm], p.grasp, &p.keys);
        if let Some(t) = torso {
            tp.move_torso(w, t)?;
        }
        let gripper = tp.gripper(&arm.name)?;
        let opening = g.gripper_opening(o.grasp_size(), GRIPPER_CLEARANCE, gripper.max_opening());
        gripper.open_to(w, opening)?;
        tp.move_arm(w, &arm.name, &keys[..2], Some(&o.name), IK_SEED)?;
        w.attach(&o.name, &arm.tool).map_err(world_failure)?;
        tp.move_arm(w, &arm.name, &keys[2..], Some(&o.name), IK_SEED + 2)
    }

    /// The first place configuration for the arm of `poses` holding `o` as
    /// `held` says.
    fn place_for(
        &self,
        o: &SceneObject,
        poses: &ComboPoses,
        held: &WorldState,
        units: &[BasePose],
        counts: &mut StageCounts,
    ) -> Option<PlaceHit> {
        let mut start = self.parked.fork();
        start.set_state(held.clone()).ok()?;
        let poses = std::slice::from_ref(poses);
        self.first_hit(units, 0, counts, |tp, b, c| {
            let mut world = start.fork();
            let passing = self.stand_at(tp, &mut world, b, poses, &[false], c)?;
            for (_, ti) in passing {
                c.solved += 1;
                let mut w = world.fork();
                if self
                    .place(tp, &mut w, o, &poses[0], poses[0].torso[ti])
                    .is_ok()
                {
                    return Some(PlaceHit {
                        base: b,
                        torso: poses[0].torso[ti],
                    });
                }
            }
            None
        })
        .map(|(_, h)| h)
    }

    /// The place of the plans: torso, reaching (pre-place, place) with the
    /// object, releasing, retreating.
    fn place(
        &self,
        tp: &mut Teleporter,
        w: &mut World,
        o: &SceneObject,
        p: &ComboPoses,
        torso: Option<f64>,
    ) -> Result<(), Failure> {
        let (arm, keys) = (&self.arms[p.arm], &p.keys);
        if let Some(t) = torso {
            tp.move_torso(w, t)?;
        }
        tp.move_arm(w, &arm.name, &keys[..2], Some(&o.name), IK_SEED + 4)?;
        w.detach(&o.name).map_err(world_failure)?;
        let g = tp.gripper(&arm.name)?;
        g.open_to(w, g.max_opening())?;
        // As the plans' placing: when backing off fails, back up to the
        // pre-place pose.
        tp.move_arm(w, &arm.name, &keys[2..], Some(&o.name), IK_SEED + 6)
            .or_else(|_| tp.move_arm(w, &arm.name, &keys[..1], Some(&o.name), IK_SEED + 6))
    }
}

/// The key poses of one arm and grasp, the torso heights to try and the
/// arm's mount (base frame) at each.
struct ComboPoses {
    /// The arm (index into `Setup::arms`).
    arm: usize,
    /// The grasp.
    grasp: Grasp,
    keys: Vec<Isometry3<f64>>,
    /// How many of `keys`, from the first, the reach test requires.
    reach_keys: usize,
    torso: Vec<Option<f64>>,
    mounts: Vec<Isometry3<f64>>,
}

/// How far horizontally the second key pose (grasp or place) of any
/// combination lies from `reference`.
fn tool_offset(reference: &Isometry3<f64>, poses: &[ComboPoses]) -> f64 {
    poses
        .iter()
        .filter_map(|p| p.keys.get(1))
        .map(|k| {
            let d = k.translation.vector - reference.translation.vector;
            d.x.hypot(d.y)
        })
        .fold(0.0, f64::max)
}

fn base_iso(b: BasePose) -> Isometry3<f64> {
    Isometry3::new(Vector3::new(b.x, b.y, 0.0), Vector3::z() * b.yaw)
}

fn world_failure(e: prospect_world::WorldError) -> Failure {
    Failure::new(
        prospect_plan_core::FailureClass::Simple,
        format!("world: {e}"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use prospect_fetch_deliver::builtin;

    fn breakfast() -> prospect_fetch_deliver::Scene {
        builtin::breakfast().unwrap()
    }

    /// The report without its wall times (the one thing the machine decides).
    fn timeless(r: &FeasibilityReport) -> serde_json::Value {
        let mut v = serde_json::to_value(r).unwrap();
        v["wall_ms"] = 0.into();
        for t in v["transports"].as_array_mut().unwrap() {
            t["wall_ms"] = 0.into();
        }
        v
    }

    #[test]
    fn the_breakfast_transports_are_feasible() {
        let domain = Domain::new(breakfast()).unwrap();
        let r = check(&domain, &FeasibilityOptions::default()).unwrap();
        assert_eq!(r.transports.len(), 5);
        assert!(r.all_feasible(), "{:?}", r.infeasible());
        for t in &r.transports {
            let p = t.first.as_ref().unwrap();
            assert!(t.why.is_none());
            assert!(domain.kinematics.arm(&p.arm).is_some());
            let o = domain.scene.object(&t.object).unwrap();
            assert!(o.grasps.contains(&p.grasp), "{}: {}", t.object, p.grasp);
            // The torso heights are within the joint's range.
            let (lo, hi) = domain.torso_range.unwrap();
            for h in [p.pick_torso.unwrap(), p.place_torso.unwrap()] {
                assert!((lo - 1e-9..=hi + 1e-9).contains(&h), "{h}");
            }
            // The pick base is within the stage's radius of the object.
            let at = domain.scene.initial.object_pose(&t.object).unwrap();
            let d = (p.pick_base.x - at.translation.x).hypot(p.pick_base.y - at.translation.y);
            assert!(d <= t.pick.radius_m + 1e-9, "{d}");
            assert!(t.pick.solved >= 1 && t.place.solved >= 1);
            assert!(t.pick.collision_free <= t.pick.in_reach);
            assert!(t.pick.in_reach <= t.pick.on_floor);
            assert!(t.pick.on_floor <= t.pick.base_poses);
        }
    }

    /// The found parameters work when replayed through the projection
    /// backend's geometry by hand: the oracle reports what it checked.
    #[test]
    fn the_first_parameters_replay() {
        let domain = Domain::new(breakfast()).unwrap();
        let r = check(&domain, &FeasibilityOptions::default()).unwrap();
        let t = &r.transports[0];
        let p = t.first.as_ref().unwrap();
        let o = domain.scene.object(&t.object).unwrap();
        let mut tp = Teleporter::new(domain.scene.statics.clone(), domain.kinematics.clone());
        let mut w = domain.scene.initial.fork();
        tp.park(&mut w).unwrap();
        let b = p.pick_base;
        tp.place_base(&mut w, b.x, b.y, b.yaw).unwrap();
        tp.move_torso(&mut w, p.pick_torso.unwrap()).unwrap();
        let pose = domain.scene.initial.object_pose(&t.object).unwrap();
        let k = pick_poses(o, &pose, p.grasp, 0.0);
        tp.move_arm(
            &mut w,
            &p.arm,
            &[k.pre_grasp, k.grasp],
            Some(&o.name),
            IK_SEED,
        )
        .unwrap();
        // Another base pose, far from the object, does not reach it.
        let mut far = domain.scene.initial.fork();
        tp.park(&mut far).unwrap();
        let off = b.x - 0.6;
        if tp.place_base(&mut far, off, b.y, b.yaw).is_ok() {
            assert!(
                tp.move_arm(
                    &mut far,
                    &p.arm,
                    &[k.pre_grasp, k.grasp],
                    Some(&o.name),
                    IK_SEED
                )
                .is_err()
            );
        }
    }

    #[test]
    fn a_target_out_of_reach_is_infeasible() {
        let mut scene = breakfast();
        // The milk's target 1.5 m above the dining table: no base pose and
        // torso height reaches it.
        scene.transports[0].target.translation.vector.z += 1.5;
        scene.transports.truncate(2);
        let domain = Domain::new(scene).unwrap();
        let r = check(&domain, &FeasibilityOptions::default()).unwrap();
        let milk = &r.transports[0];
        assert!(!milk.feasible);
        assert!(milk.first.is_none());
        let why = milk.why.as_deref().unwrap();
        assert!(why.contains("no place configuration"), "{why}");
        // Every place base pose was examined and none reached the target.
        assert!(milk.place.base_poses > 1000, "{:?}", milk.place);
        assert_eq!(milk.place.in_reach, 0, "{:?}", milk.place);
        assert!(r.transports[1].feasible);
        assert_eq!(r.feasible, 1);
        assert_eq!(r.infeasible(), vec!["milk"]);
    }

    #[test]
    fn an_enclosed_object_is_infeasible() {
        let mut scene = breakfast();
        // The cup put into the cereal box's place, the box around it.
        let cereal = scene.initial.object_pose("breakfast_cereal").unwrap();
        let mut cup = cereal;
        cup.translation.vector.z = scene.initial.object_pose("cup").unwrap().translation.z;
        // A box of the cereal's size around the cup: the other objects stand
        // where they are; the cup sits inside the sink counter's top.
        cup.translation.vector.z -= 0.2;
        scene.initial.set_object_pose("cup", cup).unwrap();
        scene.transports.retain(|t| t.object == "cup");
        let domain = Domain::new(scene).unwrap();
        let r = check(&domain, &FeasibilityOptions::default()).unwrap();
        let t = &r.transports[0];
        assert!(!t.feasible, "{:?}", t.first);
        assert!(t.why.as_deref().unwrap().contains("no pick configuration"));
        // It tried: base poses reached the cup, and IK ran.
        assert!(t.pick.in_reach > 0 && t.pick.solved > 0, "{:?}", t.pick);
        assert_eq!(t.place.base_poses, 0);
    }

    #[test]
    fn the_report_is_the_same_on_one_and_two_threads() {
        let mut scene = breakfast();
        // One infeasible transport too, so that a search runs to its end.
        scene.transports[1].target.translation.vector.z += 1.5;
        let domain = Domain::new(scene).unwrap();
        let on = |threads| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| check(&domain, &FeasibilityOptions::default()).unwrap())
        };
        let one = on(1);
        let two = on(2);
        assert_eq!(timeless(&one), timeless(&two));
        assert!(!one.transports[1].feasible);
    }

    #[test]
    fn one_transport_alone_is_reported_as_in_the_scene() {
        let domain = Domain::new(breakfast()).unwrap();
        let options = FeasibilityOptions::default();
        let all = check(&domain, &options).unwrap();
        let mut cup = check_transport(&domain, "cup", &options).unwrap();
        cup.wall_ms = 0.0;
        let mut expected = all.transports[1].clone();
        expected.wall_ms = 0.0;
        assert_eq!(cup, expected);
        let e = check_transport(&domain, "toaster", &options).unwrap_err();
        assert!(e.to_string().contains("toaster"), "{e}");
    }

    #[test]
    fn bad_options_are_refused() {
        let domain = Domain::new(breakfast()).unwrap();
        for o in [
            FeasibilityOptions {
                grid_step_m: 0.0,
                ..Default::default()
            },
            FeasibilityOptions {
                yaw_step_rad: f64::NAN,
                ..Default::default()
            },
            FeasibilityOptions {
                torso_step_m: -1.0,
                ..Default::default()
            },
            FeasibilityOptions {
                pose_margin_m: 2.0,
                ..Default::default()
            },
        ] {
            let e = check(&domain, &o).unwrap_err().to_string();
            assert!(e.starts_with("feasibility: "), "{e}");
        }
    }

    #[test]
    fn the_grid_covers_the_turn_once_facing_first() {
        let domain = Domain::new(breakfast()).unwrap();
        let setup = Setup::new(&domain, &FeasibilityOptions::default()).unwrap();
        assert_eq!(setup.yaws, 24);
        let g = setup.grid([1.0, 2.0], 0.3);
        // Positions within 0.3 m, 5 cm apart: the 113 cells (i, j) with
        // i² + j² <= 36; 24 headings each.
        assert_eq!(g.len(), 113 * 24);
        // The first 113 face the centre (the first one, at the centre, is
        // any heading), nearest first.
        for w in g[..113].windows(2) {
            assert!(
                (w[0].x - 1.0).hypot(w[0].y - 2.0) <= (w[1].x - 1.0).hypot(w[1].y - 2.0) + 1e-12
            );
        }
        for b in &g[1..113] {
            let facing = (2.0 - b.y).atan2(1.0 - b.x);
            assert!(wrap_angle(b.yaw - facing).abs() < 1e-9);
        }
        // Every position has 24 distinct headings.
        let mut at: Vec<f64> = g
            .iter()
            .filter(|b| (b.x - 1.1).abs() < 1e-9 && (b.y - 2.0).abs() < 1e-9)
            .map(|b| b.yaw)
            .collect();
        at.sort_by(f64::total_cmp);
        assert_eq!(at.len(), 24);
        for w in at.windows(2) {
            assert!((w[1] - w[0] - 15f64.to_radians()).abs() < 1e-6);
        }
        // The reach radius comes from the PR2's arms: about a metre.
        assert!(
            (0.8..1.4).contains(&setup.reach_radius),
            "{}",
            setup.reach_radius
        );
    }
}
