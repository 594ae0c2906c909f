//! One scenario run in simulated reality: every transport of the scene, in
//! order, with or without projection, judged by the ground truth.

use std::sync::Arc;
use std::time::Instant;

use prospect_introspect::FailureStats;
use prospect_plan_core::{FailureClass, RunConfig, Status, TaskPath, TaskTree};
use serde::Serialize;

use crate::domain::{Agent, Domain, ProjectionSettings};
use crate::error::FetchDeliverError;
use crate::fidelity::{TransportFidelity, transport_fidelity};
use crate::plans::transport_designator;
use crate::process_module::ProcessModules;
use crate::projected::{ProjectionRecord, paper_counts};
use crate::reality::SimulatedReality;
use crate::recording::{Recorded, ScenarioRecorders};
use prospect_plan_core::derive_seed;

/// An object counts as delivered when the ground truth has it this close
/// (horizontally, metres) to its target, standing.
pub const DELIVERY_TOLERANCE_M: f64 = 0.10;

/// How one transport went.
#[derive(Debug, Clone, Serialize)]
pub struct TransportResult {
    /// The object.
    pub object: String,
    /// Delivered, as the ground truth says.
    pub success: bool,
    /// The failure the transport ended with, if it failed.
    pub failure: Option<String>,
    /// Collision failures (manipulation- and navigation-goal-in-collision).
    pub collision_failures: usize,
    /// Reachability failures (manipulation-pose-unreachable,
    /// navigation-pose-unreachable, object-unreachable).
    pub reachability_failures: usize,
    /// Every failure raised (perception and grasp slips included).
    pub all_failures: usize,
    /// Simulated execution time (seconds).
    pub sim_time_s: f64,
    /// The arm of the successful pick-up.
    pub arm: Option<String>,
    /// Its grasp.
    pub grasp: Option<String>,
    /// The projection before fetching, if the run projects.
    pub projection: Option<ProjectionSummary>,
    /// The objects the robot held (in the ground truth) when this transport
    /// began: an earlier transport's object it did not put down.
    pub held_at_start: Vec<String>,
    /// How reality's first try with the projected parameters went, if the
    /// transport was projected and projection chose (see
    /// [`crate::fidelity`]).
    pub fidelity: Option<TransportFidelity>,
}

/// What a projection did, in brief.
#[derive(Debug, Clone, Serialize)]
pub struct ProjectionSummary {
    /// Rollouts that succeeded.
    pub successful_rollouts: usize,
    /// Rollouts run.
    pub rollouts: usize,
    /// Wall time of the projection (milliseconds).
    pub wall_ms: f64,
    /// The chosen arm and grasp, if any rollout succeeded.
    pub chosen: Option<crate::plans::ArmGrasp>,
}

impl From<&ProjectionRecord> for ProjectionSummary {
    fn from(r: &ProjectionRecord) -> Self {
        ProjectionSummary {
            successful_rollouts: r.succeeded(),
            rollouts: r.rollouts.len(),
            wall_ms: r.wall_ms,
            chosen: r.chosen_parameters().map(|p| p.arm_grasp()),
        }
    }
}

/// One scenario run.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioRun {
    /// Its seed.
    pub seed: u64,
    /// Whether it projected.
    pub projection: bool,
    /// Every transport, in order.
    pub transports: Vec<TransportResult>,
    /// Simulated time of the whole run (seconds).
    pub sim_time_s: f64,
    /// Wall time of the whole run (milliseconds).
    pub wall_ms: f64,
    /// The task tree of the run.
    #[serde(skip)]
    pub tree: TaskTree,
    /// Every projection's record (rollouts with their trees).
    #[serde(skip)]
    pub projections: Vec<ProjectionRecord>,
}

fn subtree_stats(tree: &TaskTree, path: &TaskPath) -> FailureStats {
    let mut s = FailureStats::default();
    s.add_subtree(tree, path);
    s
}

/// How to run a scenario: everything but the domain.
///
/// ```
/// use prospect_fetch_deliver::{ProjectionSettings, scenario::RunOptions};
/// // Seed 7, projecting with the paper's settings, in simulated reality.
/// let options = RunOptions::new(7).projecting(Some(ProjectionSettings::default()));
/// assert!(options.projection.is_some());
/// assert!(options.backend.is_none() && options.recorders.is_none());
/// ```
#[derive(Default)]
pub struct RunOptions {
    /// The run's seed: the simulated reality's noise, the plans' sampling
    /// and every projection's rollouts derive from it.
    pub seed: u64,
    /// `Some`: project before each fetch with these settings.
    pub projection: Option<ProjectionSettings>,
    /// The process modules to act through (a real robot, or any backend of
    /// the user's); `None`: a fresh simulated reality of the scene, its
    /// noise seeded from the scene's noise seed and `seed`. A backend
    /// without a ground truth is judged by its belief.
    pub backend: Option<Box<dyn ProcessModules>>,
    /// Records reality and every rollout of the run's projections (see
    /// [`crate::recording`]); `None` records nothing.
    pub recorders: Option<ScenarioRecorders>,
}

impl RunOptions {
    /// A run seeded with `seed`, without projection, in simulated reality,
    /// not recorded.
    pub fn new(seed: u64) -> RunOptions {
        RunOptions {
            seed,
            ..RunOptions::default()
        }
    }

    /// These options, projecting with `projection` when it is `Some`.
    pub fn projecting(self, projection: Option<ProjectionSettings>) -> RunOptions {
        RunOptions { projection, ..self }
    }

    /// These options, acting through `backend`.
    pub fn on(self, backend: Box<dyn ProcessModules>) -> RunOptions {
        RunOptions {
            backend: Some(backend),
            ..self
        }
    }

    /// These options, recorded by `recorders`.
    pub fn recorded(self, recorders: ScenarioRecorders) -> RunOptions {
        RunOptions {
            recorders: Some(recorders),
            ..self
        }
    }
}

/// Runs every transport of the domain's scene as `options` say, in order,
/// and judges each by the ground truth.
pub fn run_scenario(
    domain: &Arc<Domain>,
    options: RunOptions,
) -> Result<ScenarioRun, FetchDeliverError> {
    let RunOptions {
        seed,
        projection,
        backend,
        recorders,
    } = options;
    let start = Instant::now();
    let scene = &domain.scene;
    let pm = backend.unwrap_or_else(|| {
        Box::new(SimulatedReality::new(
            scene.initial.fork(),
            domain.kinematics.clone(),
            scene.noise.clone(),
            scene.timing.clone(),
            derive_seed(scene.noise.seed, seed),
        ))
    });
    let (pm, observer): (Box<dyn ProcessModules>, _) = match recorders {
        None => (pm, None),
        Some(r) => (
            Box::new(Recorded::new(pm, r.reality.key_poses, Some(r.rollouts))),
            Some(r.reality.observer),
        ),
    };
    let mut agent = Agent::new(pm, domain.clone(), derive_seed(seed, 0x5eed));
    let projects = projection.is_some();
    agent.projection = projection;
    let mut designators = Vec::new();
    for t in &scene.transports {
        let o = scene.object(&t.object)?;
        designators.push(transport_designator(t, &o.object_type));
    }
    let config = RunConfig {
        root_name: scene.name.clone(),
        observer,
    };
    let report = domain
        .program
        .run(agent, config, |ctx| async move {
            let mut outcomes = Vec::new();
            for d in designators {
                let started = ctx.now().sim.as_secs_f64();
                let held = ctx.with(|a| held_objects(a.pm.as_ref()));
                let r = ctx.perform(d).await;
                outcomes.push((
                    r.err().map(|f| f.class),
                    ctx.now().sim.as_secs_f64() - started,
                    held,
                ));
            }
            Ok(outcomes)
        })
        .map_err(|e| {
            FetchDeliverError::Invalid(format!(
                "{}: plan authoring error: {e}",
                scene.file.display()
            ))
        })?;
    let outcomes = report.outcome.unwrap_or_default();
    let tree = report.tree;
    let agent = report.state;
    let root = TaskPath::root();
    let transport_tasks: Vec<_> = tree
        .nodes()
        .iter()
        .filter(|n| n.name == "transporting" && n.path.parent().is_some_and(|p| p == root))
        .cloned()
        .collect();
    let mut transports = Vec::new();
    // The first projection of each transport (re-projections follow it).
    let first_projection = |object: &str| agent.projections.iter().find(|p| p.object == object);
    for (i, t) in scene.transports.iter().enumerate() {
        let task = transport_tasks.get(i);
        let stats = task
            .map(|n| subtree_stats(&tree, &n.path))
            .unwrap_or_default();
        let (collision, reach) = paper_counts(&stats);
        let (failure, sim, held_at_start) =
            outcomes
                .get(i)
                .cloned()
                .unwrap_or((Some(FailureClass::Simple), 0.0, Vec::new()));
        let delivered = agent
            .pm
            .belief()
            .statics()
            .object_index(&t.object)
            .ok()
            .and_then(|_| truth_pose(agent.pm.as_ref(), &t.object))
            .is_some_and(|p| {
                (p.translation.vector - t.target.translation.vector)
                    .xy()
                    .norm()
                    <= DELIVERY_TOLERANCE_M
            });
        let pick = task.and_then(|n| {
            tree.nodes()
                .iter()
                .rev()
                .find(|m| {
                    m.path.is_within(&n.path)
                        && m.name == "picking-up"
                        && m.status == Status::Succeeded
                })
                .and_then(|m| m.designator().cloned())
        });
        let projected = if projects {
            task.and_then(|_| first_projection(&t.object))
        } else {
            None
        };
        let projection = projected.map(ProjectionSummary::from);
        let fidelity = projected.zip(task).and_then(|(p, task)| {
            let chosen = p.rollouts.get(p.chosen?)?.tree.as_ref()?;
            Some(transport_fidelity(&tree, task, chosen))
        });
        transports.push(TransportResult {
            object: t.object.clone(),
            success: failure.is_none() && delivered,
            failure: failure
                .map(|c| c.name().to_owned())
                .or_else(|| (!delivered).then(|| "not-at-target".to_owned())),
            collision_failures: collision,
            reachability_failures: reach,
            all_failures: stats.total,
            sim_time_s: sim,
            arm: pick
                .as_ref()
                .and_then(|d| d.get_symbol("arm").map(str::to_owned)),
            grasp: pick
                .as_ref()
                .and_then(|d| d.get_symbol("grasp").map(str::to_owned)),
            projection,
            held_at_start,
            fidelity,
        });
    }
    Ok(ScenarioRun {
        seed,
        projection: projects,
        transports,
        sim_time_s: report.end.sim.as_secs_f64(),
        wall_ms: start.elapsed().as_secs_f64() * 1e3,
        tree,
        projections: agent.projections,
    })
}

/// The objects attached to the robot, in the ground truth (the belief of a
/// backend without one), in the static world's order.
fn held_objects(pm: &dyn ProcessModules) -> Vec<String> {
    let world = pm.truth().unwrap_or(pm.belief());
    world
        .statics()
        .objects()
        .iter()
        .zip(&world.state().objects)
        .filter(|(_, s)| s.attached.is_some())
        .map(|(o, _)| o.name.clone())
        .collect()
}

/// The judge's view: where the ground truth has `object`. Only a simulated
/// reality has a ground truth; other backends are judged by their belief.
fn truth_pose(
    pm: &dyn crate::process_module::ProcessModules,
    object: &str,
) -> Option<nalgebra::Isometry3<f64>> {
    pm.truth().unwrap_or(pm.belief()).object_pose(object).ok()
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::Scene;
    use crate::projection::Projection;

    #[test]
    fn a_backend_without_ground_truth_is_judged_by_its_belief() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/breakfast.toml");
        let domain = Domain::new(Scene::load(&path).unwrap()).unwrap();
        // Projection as the backend: no noise, no ground truth.
        let pm = Projection::new(
            domain.scene.initial.fork(),
            domain.kinematics.clone(),
            domain.scene.timing.clone(),
        );
        let run = run_scenario(&domain, RunOptions::new(7).on(Box::new(pm))).unwrap();
        assert_eq!(run.transports.len(), domain.scene.transports.len());
        assert!(
            run.transports.iter().any(|t| t.success),
            "{:?}",
            run.transports
        );
        for t in run.transports.iter().filter(|t| t.success) {
            assert!(t.failure.is_none() && t.arm.is_some());
        }
    }
}
