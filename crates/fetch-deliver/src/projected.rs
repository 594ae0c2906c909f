//! `with_projected_task_tree`: project a segment of a plan several times in
//! forks of the belief state, read the parameters of each successful rollout
//! back from its task tree by introspection, rank them with a cost function,
//! and run the segment for real with the best ones suggested.
//!
//! Rollouts run concurrently on rayon (see [`crate::rollout_workers`]). Each has its own fork, process
//! modules, RNG (seeded from the run seed and the rollout index) and task
//! tree; nothing mutable is shared, so the choice is the same on any number
//! of threads. A rollout that panics (a bug, a user callback) is recorded as
//! a failed rollout with its cause; the others go on.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::time::Instant;

use prospect_designators::{Designator, Pose};
use prospect_introspect::{FailureStats, successful_fetch_and_deliver_params};
use prospect_plan_core::{Ctx, FailureClass, PlanResult, RunConfig, TaskPath, TaskTree};
use prospect_world::{BasePose, World};
use serde::Serialize;

use crate::attempts_ahead::{AttemptBoard, AttemptsAhead};
use crate::domain::{Agent, Domain, ProjectionSettings};
use crate::plans::{Suggestion, fetch_and_deliver};
use crate::pose::base_of;
use crate::process_module::ProcessModules;
use crate::projection::Projection;
use crate::recording::{ProjectionContext, Recorded, RecorderFactory, RunRecorder};
use crate::rollout_workers::self_scheduled;
use crate::seed::derive_seed;

/// The parameters projection chooses: the paper's four.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Parameters {
    /// Where the base stood to pick the object up.
    pub pick_base: Pose,
    /// The arm it picked with.
    pub arm: String,
    /// The grasp.
    pub grasp: String,
    /// Where the base stood to place it.
    pub place_base: Pose,
}

impl Parameters {
    /// The pick base pose as a planar pose.
    pub fn pick_base_pose(&self) -> BasePose {
        base_of(&self.pick_base)
    }

    /// The place base pose as a planar pose.
    pub fn place_base_pose(&self) -> BasePose {
        base_of(&self.place_base)
    }

    /// The parameters of a successful rollout's task tree, by introspection
    /// (the paper's `successful_fetch_and_deliver_params`).
    pub fn from_tree(tree: &TaskTree) -> Option<Parameters> {
        let found = successful_fetch_and_deliver_params(tree, &TaskPath::root());
        let p = found.last()?;
        let pose_of = |nav: &Designator| {
            nav.get_designator("location")
                .and_then(|l| l.get_pose("pose"))
                .copied()
        };
        Some(Parameters {
            pick_base: pose_of(&p.pick_navigating)?,
            arm: p.picking_up.get_symbol("arm")?.to_owned(),
            grasp: p.picking_up.get_symbol("grasp")?.to_owned(),
            place_base: pose_of(&p.place_navigating)?,
        })
    }
}

/// One rollout of a projection.
#[derive(Debug, Clone, Serialize)]
pub struct Rollout {
    /// Its index in the projection.
    pub index: usize,
    /// Its seed.
    pub seed: u64,
    /// Whether fetch and deliver succeeded.
    pub success: bool,
    /// The parameters it used, if it succeeded.
    pub parameters: Option<Parameters>,
    /// Failures raised in it (handled ones included).
    pub failures: usize,
    /// Collision failures among them.
    pub collision_failures: usize,
    /// Reachability failures among them.
    pub reachability_failures: usize,
    /// Why it failed, if it did: the top-level failure class.
    pub outcome: Option<String>,
    /// Its cost, if it succeeded.
    pub cost: Option<f64>,
    /// Simulated time the segment would take (seconds).
    pub sim_time_s: f64,
    /// Wall time of the rollout (milliseconds).
    pub wall_ms: f64,
    /// When it started, in milliseconds after the projection started.
    pub wall_start_ms: f64,
    /// The index of the rayon thread that ran it, in its pool (the caller's
    /// pool, or the helpers of [`crate::rollout_workers`]); `None` for the
    /// thread that called the projection from outside any pool. Like the
    /// wall times, it depends on scheduling, not on the seed.
    pub wall_thread: Option<usize>,
    /// Its task tree.
    #[serde(skip)]
    pub tree: Option<TaskTree>,
}

impl Rollout {
    /// A rollout that ended before it had a task tree (an authoring error,
    /// a panic), with why.
    fn failed(index: usize, seed: u64, outcome: String, wall_ms: f64) -> Rollout {
        Rollout {
            index,
            seed,
            success: false,
            parameters: None,
            failures: 0,
            collision_failures: 0,
            reachability_failures: 0,
            outcome: Some(outcome),
            cost: None,
            sim_time_s: 0.0,
            wall_ms,
            wall_start_ms: 0.0,
            wall_thread: None,
            tree: None,
        }
    }
}

/// What one projection did.
#[derive(Debug, Clone, Serialize)]
pub struct ProjectionRecord {
    /// The object projected for.
    pub object: String,
    /// Every rollout, in index order.
    pub rollouts: Vec<Rollout>,
    /// The index of the chosen rollout, if any succeeded.
    pub chosen: Option<usize>,
    /// Wall time of the whole projection (milliseconds).
    pub wall_ms: f64,
    /// The cost function used.
    pub cost_function: String,
}

impl ProjectionRecord {
    /// The chosen parameters.
    pub fn chosen_parameters(&self) -> Option<&Parameters> {
        self.chosen
            .and_then(|i| self.rollouts.get(i))
            .and_then(|r| r.parameters.as_ref())
    }
}

/// The message of a caught panic.
fn panic_message(cause: &(dyn std::any::Any + Send)) -> String {
    cause
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| cause.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Counts of collision and reachability failures as the paper tables them.
pub fn paper_counts(stats: &FailureStats) -> (usize, usize) {
    let collision = stats.count_is_a(FailureClass::ManipulationGoalInCollision)
        + stats.count_is_a(FailureClass::NavigationGoalInCollision);
    let reach = stats.count_is_a(FailureClass::ManipulationPoseUnreachable)
        + stats.count_is_a(FailureClass::NavigationPoseUnreachable)
        + stats.count_is_a(FailureClass::ObjectUnreachable);
    (collision, reach)
}

#[allow(clippy::too_many_arguments)] // one rollout's inputs, passed once
fn run_rollout(
    domain: &Arc<Domain>,
    belief: World,
    (object, target): (&Designator, &Designator),
    first: Option<(String, String)>,
    index: usize,
    seed: u64,
    (pose_margin_m, deadline): (f64, Option<Instant>),
    recorder: Option<RunRecorder>,
    attempts_ahead: Option<Arc<AttemptBoard>>,
) -> Rollout {
    let start = Instant::now();
    let pm = Projection::new(
        belief,
        domain.kinematics.clone(),
        domain.scene.timing.clone(),
        derive_seed(seed, 0),
    )
    .with_pose_margin(pose_margin_m)
    .with_deadline(deadline);
    let (pm, observer): (Box<dyn ProcessModules>, _) = match recorder {
        None => (Box::new(pm), None),
        Some(r) => (
            Box::new(Recorded::new(Box::new(pm), r.key_poses, None)),
            Some(r.observer),
        ),
    };
    let mut agent = Agent::new(pm, domain.clone(), derive_seed(seed, 1));
    agent.attempts_ahead = attempts_ahead;
    // The rollout's own copies: the plans clone the object and the target
    // all the time, and clones of the caller's would update reference
    // counts that the rollouts on the other cores update too.
    let (object, target) = (&object.unshared(), &target.unshared());
    let config = RunConfig {
        root_name: "projection".into(),
        observer,
    };
    let run = catch_unwind(AssertUnwindSafe(|| {
        let suggestion = Suggestion {
            arm_grasps: first.into_iter().collect(),
            ..Suggestion::default()
        };
        domain.program.run(agent, config, |ctx| async move {
            fetch_and_deliver(&ctx, object, target, &suggestion).await
        })
    }));
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    let failed = |outcome: String| Rollout::failed(index, seed, outcome, wall_ms);
    let report = match run {
        Ok(Ok(r)) => r,
        Ok(Err(e)) => return failed(format!("authoring-error: {e}")),
        Err(cause) => return failed(format!("panic: {}", panic_message(&*cause))),
    };
    let stats = FailureStats::from_trees([&report.tree]);
    let (collision, reach) = paper_counts(&stats);
    let parameters = if report.outcome.is_ok() {
        Parameters::from_tree(&report.tree)
    } else {
        None
    };
    Rollout {
        index,
        seed,
        success: parameters.is_some(),
        parameters,
        failures: stats.total,
        collision_failures: collision,
        reachability_failures: reach,
        outcome: report
            .outcome
            .as_ref()
            .err()
            .map(|f| f.class.name().to_owned()),
        cost: None,
        sim_time_s: report.end.sim.as_secs_f64(),
        wall_ms,
        wall_start_ms: 0.0,
        wall_thread: None,
        tree: Some(report.tree),
    }
}

/// The board on which a batch's rollouts compute fetch attempts ahead for
/// each other, if `settings` ask for it and the batch can (see
/// [`AttemptsAhead`]): not under a deadline or while recording
/// (`apart_not_allowed`), and for [`AttemptsAhead::OnIdleCores`] only with more than one
/// worker from outside any pool.
fn attempt_board(
    domain: &Arc<Domain>,
    belief: &World,
    settings: &ProjectionSettings,
    apart_not_allowed: bool,
) -> Option<Arc<AttemptBoard>> {
    if apart_not_allowed {
        return None;
    }
    let always = match settings.attempts_ahead {
        AttemptsAhead::Off => return None,
        AttemptsAhead::Always => true,
        AttemptsAhead::OnIdleCores => {
            let workers =
                crate::rollout_workers::threads().min(settings.threads.unwrap_or(usize::MAX));
            if rayon::current_thread_index().is_some() || workers < 2 {
                return None;
            }
            false
        }
    };
    // The rollouts' process modules (see `run_rollout`), on any world.
    let template = Projection::new(
        belief.fork(),
        domain.kinematics.clone(),
        domain.scene.timing.clone(),
        0,
    )
    .with_pose_margin(settings.pose_margin_m);
    Some(AttemptBoard::new(domain.clone(), template, always))
}

/// Projects fetching and delivering `object` to `target` from the belief
/// state `belief`, ranked by `settings.cost` from the robot's current base
/// pose.
///
/// Rollouts run in batches of `settings.rollouts`, concurrently; another
/// batch follows while none has succeeded, up to `settings.max_rollouts`.
/// Each rollout tries a different arm and grasp first (stratified over the
/// combinations the object allows, in a seeded order), then reasons as the
/// plan would.
pub fn project(
    domain: &Arc<Domain>,
    belief: &World,
    object: &Designator,
    target: &Designator,
    settings: &ProjectionSettings,
    seed: u64,
) -> ProjectionRecord {
    project_recorded(domain, belief, object, target, settings, seed, None)
}

/// [`project`], each rollout recorded by a recorder from `recording` (see
/// [`crate::recording`]); with `None` it is [`project`].
pub fn project_recorded(
    domain: &Arc<Domain>,
    belief: &World,
    object: &Designator,
    target: &Designator,
    settings: &ProjectionSettings,
    seed: u64,
    recording: Option<(&dyn RecorderFactory, &ProjectionContext)>,
) -> ProjectionRecord {
    let start = Instant::now();
    let from = belief.state().base;
    let combos = first_choices(domain, object, seed);
    let object_type = object.get_symbol("type").unwrap_or_default().to_owned();
    let batch = settings.rollouts.max(1);
    let limit = settings.max_rollouts.max(batch);
    let mut rollouts: Vec<Rollout> = Vec::new();
    let deadline = settings.deadline.map(|d| start + d);
    let late = || deadline.is_some_and(|d| Instant::now() >= d);
    // The first batch always runs (its rollouts record a passed deadline);
    // another follows while none has succeeded and there is time.
    while rollouts.len() < limit
        && (rollouts.is_empty() || !(late() || rollouts.iter().any(|r| r.success)))
    {
        let first = rollouts.len();
        let n = batch.min(limit - first);
        let choices = batch_choices(&combos, first, n);
        let order = batch_order(domain, &object_type, &choices, settings);
        let board = attempt_board(
            domain,
            belief,
            settings,
            deadline.is_some() || recording.is_some(),
        );
        let help = board.as_ref().map(|b| move || b.help());
        let more = self_scheduled(
            &order,
            settings.threads,
            |k| {
                let i = first + k;
                let wall_start_ms = start.elapsed().as_secs_f64() * 1e3;
                let mut r = if late() {
                    let why = "not run: the projection deadline passed".to_owned();
                    Rollout::failed(i, derive_seed(seed, i as u64), why, 0.0)
                } else {
                    let fork = belief.fork();
                    let recorder = recording.and_then(|(f, p)| f.rollout(p, i, &fork));
                    run_rollout(
                        domain,
                        fork,
                        (object, target),
                        choices[k].clone(),
                        i,
                        derive_seed(seed, i as u64),
                        (settings.pose_margin_m, deadline),
                        recorder,
                        board.clone(),
                    )
                };
                if let Some(tree) = &r.tree {
                    crate::rollout_workers::free_here_later(tree);
                }
                r.wall_start_ms = wall_start_ms;
                r.wall_thread = rayon::current_thread_index();
                r
            },
            help.as_ref().map(|h| h as _),
        );
        for (k, r) in more.into_iter().enumerate() {
            let i = first + k;
            if let Some(r) = r.as_ref().filter(|r| r.tree.is_some()) {
                domain
                    .rollout_durations
                    .record(&object_type, &choices[k], r.wall_ms);
            }
            let lost = || {
                let why = "lost: its worker returned no result".to_owned();
                Rollout::failed(i, derive_seed(seed, i as u64), why, 0.0)
            };
            rollouts.push(r.unwrap_or_else(lost));
        }
    }
    let mut chosen: Option<(usize, f64)> = None;
    for r in &mut rollouts {
        if !r.success {
            continue;
        }
        let c = match catch_unwind(AssertUnwindSafe(|| settings.cost.cost(r, from))) {
            Ok(c) if !c.is_nan() => c,
            Ok(_) => {
                r.success = false;
                r.outcome = Some("cost function failed: it returned NaN".into());
                continue;
            }
            Err(cause) => {
                r.success = false;
                r.outcome = Some(format!(
                    "cost function failed: panic: {}",
                    panic_message(&*cause)
                ));
                continue;
            }
        };
        r.cost = Some(c);
        if chosen.is_none_or(|(_, best)| c < best) {
            chosen = Some((r.index, c));
        }
    }
    ProjectionRecord {
        object: object.get_symbol("name").unwrap_or("?").to_owned(),
        rollouts,
        chosen: chosen.map(|(i, _)| i),
        wall_ms: start.elapsed().as_secs_f64() * 1e3,
        cost_function: settings.cost.name().to_owned(),
    }
}

/// The first choice of rollouts `first..first + n`: the combinations in
/// turn.
fn batch_choices(
    combos: &[(String, String)],
    first: usize,
    n: usize,
) -> Vec<Option<(String, String)>> {
    (first..first + n)
        .map(|i| first_choice(combos, i))
        .collect()
}

/// The (arm, grasp) that rollout `index` tries first, given the
/// combinations of [`first_choices`] (`None` when the object allows none):
/// the key under which [`crate::rollout_order::RolloutDurations`]
/// remembers its length.
///
/// ```
/// use prospect_fetch_deliver::projected::first_choice;
/// let combos = [("left".to_string(), "top".to_string()), ("right".to_string(), "top".to_string())];
/// assert_eq!(first_choice(&combos, 3), Some(combos[1].clone()));
/// assert_eq!(first_choice(&[], 3), None);
/// ```
pub fn first_choice(combos: &[(String, String)], index: usize) -> Option<(String, String)> {
    (!combos.is_empty()).then(|| combos[index % combos.len()].clone())
}

/// The order in which a batch whose rollouts make `choices` first is
/// started: longest expected first, which keeps the cores busy to the end;
/// under a deadline, index order, so that which rollouts run in time does
/// not depend on what earlier projections took.
fn batch_order(
    domain: &Domain,
    object_type: &str,
    choices: &[Option<(String, String)>],
    settings: &ProjectionSettings,
) -> Vec<usize> {
    match settings.deadline {
        None => domain.rollout_durations.longest_first(object_type, choices),
        Some(_) => (0..choices.len()).collect(),
    }
}

/// The order in which [`project`] with these arguments would start the
/// rollouts of its first batch now (indices into the batch): what the
/// bench compares with the best order in hindsight.
pub fn first_batch_order(
    domain: &Domain,
    object: &Designator,
    settings: &ProjectionSettings,
    seed: u64,
) -> Vec<usize> {
    let combos = first_choices(domain, object, seed);
    let object_type = object.get_symbol("type").unwrap_or_default();
    let n = settings.rollouts.max(1).min(settings.max_rollouts.max(1));
    batch_order(domain, object_type, &batch_choices(&combos, 0, n), settings)
}

/// Every (arm, grasp) combination the object allows, in a seeded order:
/// rollout `i` of a projection with `seed` tries combination
/// `i % len` first.
pub fn first_choices(domain: &Domain, object: &Designator, seed: u64) -> Vec<(String, String)> {
    let name = object.get_symbol("name").unwrap_or_default();
    let Some(o) = domain.scene.objects.iter().find(|o| o.name == name) else {
        return Vec::new();
    };
    let mut combos: Vec<(String, String)> = domain
        .kinematics
        .arms
        .iter()
        .flat_map(|a| {
            o.grasps
                .iter()
                .map(move |g| (a.name.clone(), g.as_str().to_owned()))
        })
        .collect();
    crate::random::Rng::new(derive_seed(seed, u64::MAX)).shuffle(&mut combos);
    combos
}

/// Where the object was believed to be when the current transport was
/// projected, and what it was projected for.
#[derive(Debug, Clone)]
pub struct ProjectedFrom {
    /// The object designator (with the believed pose) projection used.
    pub object: Designator,
    /// The target designator.
    pub target: Designator,
}

/// The re-projection policy (beyond the paper): when the object re-perceived
/// before grasping (`seen`) is farther than the threshold from where it was
/// when the transport was projected, or its axis turned by more than the
/// angle threshold (the paper's flipped axes), project again from the current
/// belief, with the robot where it stands, and return what it suggests (the
/// place base is left for delivering in `Agent::pending_place_base`).
/// `None` when the policy is off, nothing moved, or nothing was projected.
pub fn reproject_if_moved(ctx: &Ctx<Agent>, seen: &Designator) -> Option<Suggestion> {
    let (domain, belief, settings, from, seed, recording) = ctx.with(|a| {
        let settings = a.projection.clone()?;
        settings.reproject?;
        let from = a.projected_from.clone()?;
        Some((
            a.domain.clone(),
            a.pm.belief().fork(),
            settings,
            from,
            derive_seed(a.seed, 2_000 + a.projections.len() as u64),
            recording_of(ctx, a, seen),
        ))
    })?;
    let (max_move, max_turn) = settings.reproject?;
    let before = crate::pose::from_desig(from.object.get_pose("pose")?);
    let now = crate::pose::from_desig(seen.get_pose("pose")?);
    let moved = (before.translation.vector - now.translation.vector).norm();
    let turned = before.rotation.angle_to(&now.rotation);
    if moved <= max_move && turned <= max_turn {
        return None;
    }
    let record = project_recorded(
        &domain,
        &belief,
        seen,
        &from.target,
        &settings,
        seed,
        recording.as_ref().map(|(f, p)| (f.as_ref(), p)),
    );
    let ranked = ranked_suggestion(&record);
    ctx.with(|a| {
        a.pending_place_base = ranked.place_base;
        a.projections.push(record);
    });
    Some(ranked)
}

/// The rollouts' recorders of a recorded run, and which projection is next.
fn recording_of(
    ctx: &Ctx<Agent>,
    a: &Agent,
    object: &Designator,
) -> Option<(Arc<dyn RecorderFactory>, ProjectionContext)> {
    let factory = a.pm.rollout_recorders()?.clone();
    Some((
        factory,
        ProjectionContext {
            index: a.projections.len(),
            object: object.get_symbol("name").unwrap_or("?").to_owned(),
            sim_start_s: ctx.now().sim.as_secs_f64(),
        },
    ))
}

/// The chosen rollout's parameters, with the arm and grasp (and the place
/// base for that grasp) of every other successful rollout after it (by
/// cost) as fallbacks.
pub fn ranked_suggestion(record: &ProjectionRecord) -> Suggestion {
    let Some(best) = record.chosen_parameters() else {
        return Suggestion::default();
    };
    let mut s = Suggestion::from(best);
    let mut others: Vec<&Rollout> = record
        .rollouts
        .iter()
        .filter(|r| r.cost.is_some() && Some(r.index) != record.chosen)
        .collect();
    others.sort_by(|a, b| {
        a.cost
            .unwrap_or(f64::INFINITY)
            .total_cmp(&b.cost.unwrap_or(f64::INFINITY))
    });
    for r in others {
        if let Some(p) = &r.parameters {
            let pair = (p.arm.clone(), p.grasp.clone());
            if !s.arm_grasps.contains(&pair) {
                s.arm_grasps.push(pair);
                s.place_bases
                    .push((p.arm.clone(), p.grasp.clone(), p.place_base));
            }
        }
    }
    s
}

/// The paper's `with-projected-task-tree` around fetch and deliver: projects
/// the segment from the current belief, then performs it for real with the
/// chosen pick base location, arm, grasp and place base location suggested
/// to the designators (or with none if no rollout succeeded: the plan's own
/// failure handling then works as without projection).
pub async fn with_projected_task_tree(
    ctx: &Ctx<Agent>,
    object: &Designator,
    target: &Designator,
) -> PlanResult {
    let (domain, belief, settings, seed, recording) = ctx.with(|a| {
        (
            a.domain.clone(),
            a.pm.belief().fork(),
            a.projection.clone().unwrap_or_default(),
            derive_seed(a.seed, 1_000 + a.projections.len() as u64),
            recording_of(ctx, a, object),
        )
    });
    let record = project_recorded(
        &domain,
        &belief,
        object,
        target,
        &settings,
        seed,
        recording.as_ref().map(|(f, p)| (f.as_ref(), p)),
    );
    let suggestion = ranked_suggestion(&record);
    ctx.with(|a| {
        a.projections.push(record);
        a.projected_from = Some(ProjectedFrom {
            object: object.clone(),
            target: target.clone(),
        });
    });
    fetch_and_deliver(ctx, object, target, &suggestion).await
}
