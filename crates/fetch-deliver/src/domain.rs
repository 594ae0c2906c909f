//! The domain of one scene, built once and shared, read-only, by every run
//! and rollout (`Arc`), and the [`Agent`]: the state one run owns, which its plans reach
//! through their `Ctx`.

use std::sync::Arc;

use prospect_plan_core::Program;

use crate::cost::CostFunction;
use crate::costmap::FloorPlan;
use crate::error::FetchDeliverError;
use crate::process_module::ProcessModules;
use crate::random::Rng;
use crate::scene::Scene;
use crate::teleport::Kinematics;

/// How often the plans retry (CRAM's fetch and deliver retries by default).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Retries {
    /// Search: other poses on the search surface.
    pub search_poses: u32,
    /// Fetch: other base locations (relocation).
    pub base_locations: u32,
    /// Fetch: other arm and grasp combinations at one base location.
    pub grasps: u32,
    /// Fetch: grasping again after the gripper closed on nothing.
    pub regrasps: u32,
    /// Deliver: other base locations for one target.
    pub place_locations: u32,
    /// Deliver: other target locations near the requested one.
    pub target_locations: u32,
}

impl Default for Retries {
    fn default() -> Self {
        Retries {
            search_poses: 20,
            base_locations: 50,
            grasps: 5,
            regrasps: 2,
            place_locations: 20,
            target_locations: 2,
        }
    }
}

/// How `with_projected_task_tree` projects.
#[derive(Clone)]
pub struct ProjectionSettings {
    /// Rollouts per batch (the paper: 4, one batch).
    pub rollouts: usize,
    /// While no rollout has succeeded, further batches run up to this many
    /// rollouts in all; equal to `rollouts` for the paper's single batch.
    pub max_rollouts: usize,
    /// Ranks the successful rollouts.
    pub cost: CostFunction,
    /// Re-project before grasping when re-perception moved the object by
    /// more than this (metres, radians); `None` keeps the projected choice
    /// (the paper's policy).
    pub reproject: Option<(f64, f64)>,
    /// Rollouts accept a key pose only if it stays reachable with the target
    /// moved this far (metres) in each horizontal direction, with the arm
    /// there clear of the environment, and a base goal
    /// only if the robot stays this far from everything: the robot's
    /// expected error of perception and base placement, so that the chosen
    /// parameters survive it in reality. The last batch of several runs
    /// without it, the one before with half of it
    /// ([`margin_of`](crate::projected::margin_of)). 0 accepts
    /// any reachable pose (the paper's projection).
    pub pose_margin_m: f64,
    /// A wall-clock budget for the whole projection, for a robot that must
    /// decide in time: a rollout still running when it passes fails at its
    /// next motion (`plan-failure`: "the projection deadline passed"), a
    /// rollout not yet started is not run, and the choice is the best of the
    /// rollouts that succeeded in time. `None` (the default) makes the
    /// projection a function of its inputs only; with a deadline, how many
    /// rollouts finish depends on the machine.
    pub deadline: Option<std::time::Duration>,
    /// The rayon pool that projections run their rollouts on, built once
    /// by the caller ([`with_threads`](Self::with_threads)) and shared by
    /// every projection made with these settings; a pool of one thread runs
    /// them one after the other, leaving the other cores to the rest of the
    /// robot. `None` (the default): on the pool the caller runs in, else
    /// rayon's global pool (one thread per core unless `RAYON_NUM_THREADS`
    /// says otherwise). Without a `deadline` no result depends on it; with
    /// one, fewer threads finish fewer rollouts in time.
    pub pool: Option<Arc<rayon::ThreadPool>>,
}

impl ProjectionSettings {
    /// These settings with projections on a pool of their own of `threads`
    /// threads (at least 1).
    ///
    /// ```
    /// use prospect_fetch_deliver::ProjectionSettings;
    /// let s = ProjectionSettings::default().with_threads(1).unwrap();
    /// assert_eq!(s.threads(), Some(1));
    /// assert_eq!(ProjectionSettings::default().threads(), None);
    /// ```
    pub fn with_threads(mut self, threads: usize) -> Result<Self, FetchDeliverError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.max(1))
            .build()
            .map_err(|e| {
                FetchDeliverError::Invalid(format!(
                    "cannot start {threads} projection threads: {e}"
                ))
            })?;
        self.pool = Some(Arc::new(pool));
        Ok(self)
    }

    /// The number of threads of [`pool`](Self::pool), if the settings have one.
    pub fn threads(&self) -> Option<usize> {
        self.pool.as_ref().map(|p| p.current_num_threads())
    }
}

impl std::fmt::Debug for ProjectionSettings {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ProjectionSettings")
            .field("rollouts", &self.rollouts)
            .field("max_rollouts", &self.max_rollouts)
            .field("cost", &self.cost.name())
            .field("reproject", &self.reproject)
            .field("pose_margin_m", &self.pose_margin_m)
            .field("deadline", &self.deadline)
            .field("threads", &self.threads())
            .finish()
    }
}

impl Default for ProjectionSettings {
    fn default() -> Self {
        ProjectionSettings {
            rollouts: 4,
            max_rollouts: 16,
            cost: CostFunction::Distance,
            reproject: None,
            pose_margin_m: 0.05,
            deadline: None,
            pool: None,
        }
    }
}

/// Everything about a scene that does not change while the robot acts.
pub struct Domain {
    /// The scene.
    pub scene: Scene,
    /// The robot's arms and torso, resolved for teleporting.
    pub kinematics: Arc<Kinematics>,
    /// The environment's floor plan, for base-location costmaps.
    pub floor_plan: FloorPlan,
    /// The radius of the base's inscribed circle (for costmaps).
    pub footprint: f64,
    /// Retry budgets of the plans.
    pub retries: Retries,
    /// The torso joint's limits, if the robot has a torso.
    pub torso_range: Option<(f64, f64)>,
    /// Where the arms reach with each grasp family: base locations for
    /// picking and placing are drawn from it.
    pub reachability: crate::reachability::ReachabilityMap,
    /// The plans and reasoning rules.
    pub program: Program<Agent>,
}

impl std::fmt::Debug for Domain {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Domain")
            .field("scene", &self.scene.name)
            .field("retries", &self.retries)
            .finish()
    }
}

impl Domain {
    /// The domain of `scene` with the default retries.
    pub fn new(scene: Scene) -> Result<Arc<Domain>, FetchDeliverError> {
        Self::with_retries(scene, Retries::default())
    }

    /// The domain of `scene` with `retries`.
    pub fn with_retries(scene: Scene, retries: Retries) -> Result<Arc<Domain>, FetchDeliverError> {
        let mut kinematics = Kinematics::new(&scene.statics)?;
        if kinematics.arms.is_empty() {
            return Err(FetchDeliverError::invalid(
                &scene.file,
                "[robot]",
                "the robot has no arm: fetch and deliver need one",
            ));
        }
        let radius = scene
            .statics
            .robot()
            .description()
            .base
            .as_ref()
            .map_or(0.0, |b| b.footprint_radius);
        // The inscribed circle of a square base is 1/√2 of its corner radius.
        let footprint = radius * std::f64::consts::FRAC_1_SQRT_2;
        let start = scene.initial.state().base;
        let floor_plan =
            FloorPlan::new(&scene.statics).with_reachable_from(start.x, start.y, footprint);
        kinematics.floor_plan = Some(Arc::new(floor_plan.clone()));
        let kinematics = Arc::new(kinematics);
        let robot = scene.statics.robot();
        let torso_range = robot
            .description()
            .torso
            .as_ref()
            .and_then(|t| robot.model().joint(&t.joint))
            .and_then(|j| j.limits);
        let reachability = crate::reachability::ReachabilityMap::new(robot);
        Ok(Arc::new(Domain {
            reachability,
            scene,
            kinematics,
            floor_plan,
            footprint,
            retries,
            torso_range,
            program: crate::plans::program(),
        }))
    }
}

/// The state of one run: its process modules, its own seeded RNG and what
/// it recorded. Nothing in it is shared with another run.
pub struct Agent {
    /// The process modules (projection or reality).
    pub pm: Box<dyn ProcessModules>,
    /// Sampling in reasoning rules (costmaps, arm and grasp order).
    pub rng: Rng,
    /// The scene's domain.
    pub domain: Arc<Domain>,
    /// `Some` when transports project before they execute.
    pub projection: Option<ProjectionSettings>,
    /// The run's seed, from which projections derive their rollouts' seeds.
    pub seed: u64,
    /// What each projection of this run did.
    pub projections: Vec<crate::projected::ProjectionRecord>,
    /// What the current transport was projected from (for re-projection).
    pub projected_from: Option<crate::projected::ProjectedFrom>,
    /// A place base chosen by a re-projection while fetching, for delivering.
    pub pending_place_base: Option<prospect_designators::Pose>,
    /// The objects the robot has fetched and not yet delivered or put down,
    /// as picked up (with the arm and grasp): what the robot knows it holds.
    pub held: Vec<prospect_designators::Designator>,
}

impl std::fmt::Debug for Agent {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Agent")
            .field("seed", &self.seed)
            .field("projection", &self.projection)
            .finish()
    }
}

impl Agent {
    /// An agent acting through `pm` with its RNG seeded by `seed`.
    pub fn new(pm: Box<dyn ProcessModules>, domain: Arc<Domain>, seed: u64) -> Agent {
        Agent {
            pm,
            rng: Rng::new(seed),
            domain,
            projection: None,
            seed,
            projections: Vec::new(),
            projected_from: None,
            pending_place_base: None,
            held: Vec::new(),
        }
    }
}
