//! `with_projected_task_tree` for fetch and deliver: project the transport
//! with [`prospect_projection::project`] in forks of the belief, read each
//! successful rollout's parameters back from its task tree by
//! introspection, rank them with the settings' cost function, and run the
//! transport for real with the best ones suggested.
//!
//! Each rollout has its own fork, process modules, RNG (seeded from the run
//! seed and the rollout index) and task tree; nothing mutable is shared, so
//! the choice is the same on any number of threads. A rollout that panics
//! (a bug, a user callback) is recorded as [`Panicked`](prospect_projection::RolloutOutcome::Panicked);
//! the others go on.

use std::sync::Arc;

use prospect_designators::Designator;
use prospect_introspect::FailureStats;
use prospect_plan_core::{Ctx, FailureClass, PlanResult, RunConfig};
use prospect_projection::{ProjectionOptions, RolloutId, RolloutStart, RolloutSummary};
use prospect_world::World;
use serde::Serialize;

use crate::domain::{Agent, Domain, ProjectionSettings};
use crate::params::Parameters;
use crate::plans::{ArmGrasp, Suggestion, fetch_and_deliver};
use crate::process_module::ProcessModules;
use crate::projection::Projection;
use crate::recording::{ProjectionContext, Recorded, RecorderFactory};
use prospect_plan_core::derive_seed;

/// One rollout of a projection of fetch and deliver: the generic rollout
/// with fetch and deliver's [`Parameters`].
pub type Rollout = prospect_projection::Rollout<Parameters>;

/// What one projection did: the generic record, with the object it
/// projected for and the cost function that ranked it. It dereferences to
/// the generic record (`rollouts`, `chosen`, `ranked`, `wall_ms`).
///
/// Its JSON (the CLI's `project --json`, the recordings, Python's
/// `to_dict()`) is flat: `object`, `cost_function`, `chosen`, `wall_ms` and
/// `rollouts`, each rollout its [`RolloutSummary`].
#[derive(Debug, Clone)]
pub struct ProjectionRecord {
    /// The object projected for.
    pub object: String,
    /// The cost function used.
    pub cost_function: String,
    /// Every rollout, the ranking and the choice.
    pub record: prospect_projection::ProjectionRecord<Parameters>,
}

impl Serialize for ProjectionRecord {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let rollouts: Vec<RolloutSummary<'_, Parameters>> =
            self.record.rollouts.iter().map(Rollout::summary).collect();
        let mut s = serializer.serialize_struct("ProjectionRecord", 5)?;
        s.serialize_field("object", &self.object)?;
        s.serialize_field("rollouts", &rollouts)?;
        s.serialize_field("chosen", &self.record.chosen)?;
        s.serialize_field("wall_ms", &self.record.wall_ms)?;
        s.serialize_field("cost_function", &self.cost_function)?;
        s.end()
    }
}

impl std::ops::Deref for ProjectionRecord {
    type Target = prospect_projection::ProjectionRecord<Parameters>;

    fn deref(&self) -> &Self::Target {
        &self.record
    }
}

impl ProjectionRecord {
    /// The chosen parameters.
    pub fn chosen_parameters(&self) -> Option<&Parameters> {
        self.record.best()
    }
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

/// The options of [`prospect_projection::project`] for `settings`: batches
/// of `rollouts`, at most `max_rollouts` (never fewer than one batch), the
/// deadline and the settings' pool.
fn options(settings: &ProjectionSettings) -> ProjectionOptions {
    let batch = settings.rollouts.max(1);
    ProjectionOptions {
        batch,
        max_rollouts: settings.max_rollouts.max(batch),
        deadline: settings.deadline,
        pool: settings.pool.clone(),
    }
}

/// What one projection of fetch and deliver is asked: the settings, the
/// seed its rollouts' seeds derive from, and optionally a recorder for every
/// rollout.
#[derive(Clone, Copy)]
pub struct ProjectRequest<'a> {
    /// How to project.
    pub settings: &'a ProjectionSettings,
    /// The projection's seed.
    pub seed: u64,
    /// Records each rollout with a recorder of the factory (see
    /// [`crate::recording`]); `None` records nothing.
    pub recording: Option<(&'a dyn RecorderFactory, &'a ProjectionContext)>,
}

impl<'a> ProjectRequest<'a> {
    /// A projection with `settings` seeded with `seed`, not recorded.
    pub fn new(settings: &'a ProjectionSettings, seed: u64) -> Self {
        ProjectRequest {
            settings,
            seed,
            recording: None,
        }
    }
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
    request: ProjectRequest<'_>,
) -> ProjectionRecord {
    let ProjectRequest {
        settings,
        seed,
        recording,
    } = request;
    let from = belief.state().base;
    let combos = first_choices(domain, object, seed);
    let options = options(settings);
    let fork = |id: RolloutId| {
        let world = belief.fork();
        let recorder = recording.and_then(|(f, p)| f.rollout(p, id.index, &world));
        let pm = Projection::new(
            world,
            domain.kinematics.clone(),
            domain.scene.timing.clone(),
        )
        .with_pose_margin(margin_of(settings, id.index))
        .with_deadline(id.deadline);
        let (pm, observer): (Box<dyn ProcessModules>, _) = match recorder {
            None => (Box::new(pm), None),
            Some(r) => (
                Box::new(Recorded::new(Box::new(pm), r.key_poses, None)),
                Some(r.observer),
            ),
        };
        RolloutStart {
            state: Agent::new(pm, domain.clone(), derive_seed(id.seed, 1)),
            config: RunConfig {
                root_name: "projection".into(),
                observer,
            },
        }
    };
    let record = prospect_projection::project(
        &domain.program,
        &options,
        seed,
        fork,
        |ctx, id| {
            // The rollout's own copies: the plans clone the object and the
            // target all the time, and clones of the caller's would update
            // reference counts that the rollouts on the other cores update too.
            let (object, target) = (object.unshared(), target.unshared());
            let suggestion = Suggestion {
                arm_grasps: first_choice(&combos, id.index).into_iter().collect(),
                ..Suggestion::default()
            };
            async move { fetch_and_deliver(&ctx, &object, &target, &suggestion).await }
        },
        Parameters::from_tree,
        |rollout| settings.cost.cost(rollout, from),
    );
    ProjectionRecord {
        object: object.get_symbol("name").unwrap_or("?").to_owned(),
        cost_function: settings.cost.name().to_owned(),
        record,
    }
}

/// The pose margin of rollout `index`: the settings' margin, except in the
/// last two batches of three or more, which run only when no earlier
/// rollout succeeded: the one before the last halves the margin, and the
/// last accepts any reachable pose (a choice that may not survive reality's
/// error is better than none). Of two batches, the second drops it.
///
/// ```
/// use prospect_fetch_deliver::ProjectionSettings;
/// use prospect_fetch_deliver::projected::margin_of;
/// let s = ProjectionSettings { rollouts: 4, max_rollouts: 16, ..ProjectionSettings::default() };
/// assert_eq!(margin_of(&s, 0), s.pose_margin_m);
/// assert_eq!(margin_of(&s, 7), s.pose_margin_m);
/// assert_eq!(margin_of(&s, 8), s.pose_margin_m / 2.0);
/// assert_eq!(margin_of(&s, 11), s.pose_margin_m / 2.0);
/// assert_eq!(margin_of(&s, 12), 0.0);
/// let paper = ProjectionSettings { rollouts: 4, max_rollouts: 4, ..s.clone() };
/// assert_eq!(margin_of(&paper, 3), paper.pose_margin_m);
/// let two = ProjectionSettings { rollouts: 4, max_rollouts: 8, ..s.clone() };
/// assert_eq!(margin_of(&two, 3), two.pose_margin_m);
/// assert_eq!(margin_of(&two, 4), 0.0);
/// let uneven = ProjectionSettings { rollouts: 4, max_rollouts: 10, ..s };
/// assert_eq!(margin_of(&uneven, 3), uneven.pose_margin_m);
/// assert_eq!(margin_of(&uneven, 7), uneven.pose_margin_m / 2.0);
/// assert_eq!(margin_of(&uneven, 8), 0.0);
/// ```
pub fn margin_of(settings: &ProjectionSettings, index: usize) -> f64 {
    let batch = settings.rollouts.max(1);
    // Where the last batch starts: batches of `batch`, the last one cut at
    // `max_rollouts`.
    let last = settings.max_rollouts.saturating_sub(1) / batch * batch;
    if settings.max_rollouts > batch && index >= last {
        0.0
    } else if settings.max_rollouts > 2 * batch && index >= last - batch {
        settings.pose_margin_m / 2.0
    } else {
        settings.pose_margin_m
    }
}

/// The (arm, grasp) that rollout `index` tries first, given the
/// combinations of [`first_choices`] (`None` when the object allows none).
///
/// ```
/// use prospect_fetch_deliver::plans::ArmGrasp;
/// use prospect_fetch_deliver::projected::first_choice;
/// let combo = |arm: &str| ArmGrasp { arm: arm.into(), grasp: "top".into() };
/// let combos = [combo("left"), combo("right")];
/// assert_eq!(first_choice(&combos, 3), Some(combo("right")));
/// assert_eq!(first_choice(&[], 3), None);
/// ```
pub fn first_choice(combos: &[ArmGrasp], index: usize) -> Option<ArmGrasp> {
    (!combos.is_empty()).then(|| combos[index % combos.len()].clone())
}

/// Every (arm, grasp) combination the object allows, in a seeded order:
/// rollout `i` of a projection with `seed` tries combination
/// `i % len` first.
pub fn first_choices(domain: &Domain, object: &Designator, seed: u64) -> Vec<ArmGrasp> {
    let name = object.get_symbol("name").unwrap_or_default();
    let Some(o) = domain.scene.objects.iter().find(|o| o.name == name) else {
        return Vec::new();
    };
    let mut combos: Vec<ArmGrasp> = domain
        .kinematics
        .arms
        .iter()
        .flat_map(|a| {
            o.grasps.iter().map(move |g| ArmGrasp {
                arm: a.name.clone(),
                grasp: g.as_str().to_owned(),
            })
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
    let request = ProjectRequest {
        settings: &settings,
        seed,
        recording: recording.as_ref().map(|(f, p)| (f.as_ref(), p)),
    };
    let record = project(&domain, &belief, seen, &from.target, request);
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
    for p in record.ranked_parameters().skip(1) {
        let pair = p.arm_grasp();
        if !s.arm_grasps.contains(&pair) {
            s.arm_grasps.push(pair.clone());
            s.place_bases.push((pair, p.place_base));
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
    let request = ProjectRequest {
        settings: &settings,
        seed,
        recording: recording.as_ref().map(|(f, p)| (f.as_ref(), p)),
    };
    let record = project(&domain, &belief, object, target, request);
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
