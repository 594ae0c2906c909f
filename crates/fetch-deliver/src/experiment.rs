//! The paper's breakfast experiment: N scenario runs without projection and
//! N with it, on the same seeds (paired: run i meets the same noise both
//! ways), summarised per run and per object with 95% confidence intervals.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use crate::domain::{Domain, ProjectionSettings};
use crate::error::FetchDeliverError;
use crate::fidelity::FidelitySummary;
use crate::scenario::{RunOptions, ScenarioRun, TransportResult, run_scenario};
use prospect_introspect::Estimate;
use prospect_plan_core::derive_seed;

/// What an experiment runs.
#[derive(Debug, Clone)]
pub struct ExperimentConfig {
    /// Scenario runs each way.
    pub runs: usize,
    /// The experiment's seed; run i uses `derive_seed(seed, i)` both ways.
    pub seed: u64,
    /// How the runs with projection project.
    pub projection: ProjectionSettings,
    /// If set, a third way: the same runs again with projection and the
    /// re-projection policy at these thresholds (metres, radians), whatever
    /// `projection.reproject` says.
    pub reprojection: Option<(f64, f64)>,
}

/// One way of running the scenarios.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Way {
    Without,
    With,
    Reprojecting,
}

/// Per-run averages of one way of running (or of one object in it).
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Share of transports that delivered their object.
    pub success_rate: Estimate,
    /// Collision plus reachability failures per run (the paper's "total failures").
    pub failures_per_run: Estimate,
    /// Collision failures per run.
    pub collision_failures_per_run: Estimate,
    /// Reachability failures per run.
    pub reachability_failures_per_run: Estimate,
    /// Every failure raised, per run (perception and grasp slips included).
    pub all_failures_per_run: Estimate,
    /// Simulated execution time per run (seconds).
    pub sim_runtime_per_run_s: Estimate,
    /// Projection wall time per projected transport (milliseconds), with projection only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub projection_wall_ms_per_object: Option<Estimate>,
    /// Rollouts per projected transport, with projection only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rollouts_per_object: Option<Estimate>,
    /// The fidelity of projection: how often reality's first try with the
    /// projected parameters succeeded, with projection only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fidelity: Option<FidelitySummary>,
    /// The same, per object.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub per_object: BTreeMap<String, Summary>,
}

/// The outcome of an experiment.
#[derive(Debug, Clone, Serialize)]
pub struct ExperimentReport {
    /// Scenario runs each way.
    pub runs: usize,
    /// The seed.
    pub seed: u64,
    /// Rollouts per projection batch.
    pub rollouts: usize,
    /// The cost function.
    pub cost: String,
    /// Runs without projection.
    pub without_projection: Summary,
    /// Runs with projection.
    pub with_projection: Summary,
    /// Runs with projection and re-projection, if the experiment had that
    /// third way.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub with_reprojection: Option<Summary>,
    /// The re-projection thresholds of that third way (metres, radians).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reprojection_thresholds: Option<(f64, f64)>,
    /// Wall time of the whole experiment (seconds).
    pub wall_s: f64,
    /// The first run without projection (the paper's "one scenario run" table).
    pub first_without: ScenarioRun,
    /// The first run with projection.
    pub first_with: ScenarioRun,
    /// Every run without projection: its transports (for pooling over
    /// scenes, as `prospect_suite::run_suite` does).
    #[serde(skip)]
    pub runs_without: Vec<Vec<TransportResult>>,
    /// Every run with projection: its transports.
    #[serde(skip)]
    pub runs_with: Vec<Vec<TransportResult>>,
}

/// One run as the experiment keeps it: its way, its transport results and,
/// for the first run only, the whole run.
type FinishedRun = (Way, Vec<TransportResult>, Option<ScenarioRun>);

/// The summary of `runs` (of `object`'s transports only, if given); with
/// `per_object`, also one summary per object of the first run. Runs of
/// different scenes may be summarised together (a suite's pooled rows).
pub fn summarise(runs: &[Vec<TransportResult>], object: Option<&str>, per_object: bool) -> Summary {
    let pick = |r: &Vec<TransportResult>| -> Vec<TransportResult> {
        r.iter()
            .filter(|t| object.is_none_or(|o| o == t.object))
            .cloned()
            .collect()
    };
    let per_run = |f: &dyn Fn(&crate::scenario::TransportResult) -> f64| -> Estimate {
        Estimate::mean(
            &runs
                .iter()
                .map(|r| pick(r).iter().map(f).sum::<f64>())
                .collect::<Vec<_>>(),
        )
    };
    let transports: Vec<_> = runs.iter().flat_map(pick).collect();
    let successes = transports.iter().filter(|t| t.success).count();
    let projected: Vec<_> = transports
        .iter()
        .filter_map(|t| t.projection.as_ref())
        .collect();
    let mut objects = BTreeMap::new();
    if per_object
        && object.is_none()
        && let Some(first) = runs.first()
    {
        for t in first {
            objects.insert(t.object.clone(), summarise(runs, Some(&t.object), false));
        }
    }
    Summary {
        success_rate: Estimate::proportion(successes, transports.len()),
        failures_per_run: per_run(&|t| (t.collision_failures + t.reachability_failures) as f64),
        collision_failures_per_run: per_run(&|t| t.collision_failures as f64),
        reachability_failures_per_run: per_run(&|t| t.reachability_failures as f64),
        all_failures_per_run: per_run(&|t| t.all_failures as f64),
        sim_runtime_per_run_s: per_run(&|t| t.sim_time_s),
        projection_wall_ms_per_object: (!projected.is_empty())
            .then(|| Estimate::mean(&projected.iter().map(|p| p.wall_ms).collect::<Vec<_>>())),
        rollouts_per_object: (!projected.is_empty()).then(|| {
            Estimate::mean(
                &projected
                    .iter()
                    .map(|p| p.rollouts as f64)
                    .collect::<Vec<_>>(),
            )
        }),
        fidelity: (!projected.is_empty())
            .then(|| FidelitySummary::of(transports.iter().filter_map(|t| t.fidelity.as_ref()))),
        per_object: objects,
    }
}

/// Runs the experiment: `config.runs` runs each way (two ways, or three
/// with `config.reprojection`), concurrently on rayon; `progress` is called
/// once per finished run (from any thread).
pub fn run_experiment(
    domain: &Arc<Domain>,
    config: &ExperimentConfig,
    progress: &(dyn Fn() + Sync),
) -> Result<ExperimentReport, FetchDeliverError> {
    run_experiment_until(domain, config, progress, &|| false)
}

/// [`run_experiment`] that stops early: `stop` is asked before each run
/// starts (from any thread); once it says `true`, no further run starts and
/// the experiment ends with [`FetchDeliverError::Interrupted`] when the
/// running ones have finished (Ctrl-C in the CLI or Python).
pub fn run_experiment_until(
    domain: &Arc<Domain>,
    config: &ExperimentConfig,
    progress: &(dyn Fn() + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<ExperimentReport, FetchDeliverError> {
    if config.runs == 0 {
        return Err(FetchDeliverError::Invalid(
            "an experiment needs at least one run".into(),
        ));
    }
    let start = Instant::now();
    let mut ways = vec![Way::Without, Way::With];
    if config.reprojection.is_some() {
        ways.push(Way::Reprojecting);
    }
    let jobs: Vec<(usize, Way)> = (0..config.runs)
        .flat_map(|i| ways.iter().map(move |&w| (i, w)))
        .collect();
    let settings = |way: Way| match way {
        Way::Without => None,
        Way::With => Some(config.projection.clone()),
        Way::Reprojecting => Some(ProjectionSettings {
            reproject: config.reprojection,
            ..config.projection.clone()
        }),
    };
    // Each run keeps only its transport results: the task trees of a
    // thousand runs with their rollouts would take gigabytes. The first
    // run of each way is kept whole for the report.
    let results: Result<Vec<FinishedRun>, FetchDeliverError> = jobs
        .par_iter()
        .map(|&(i, way)| {
            if stop() {
                return Err(FetchDeliverError::Interrupted);
            }
            let run = run_scenario(
                domain,
                RunOptions::new(derive_seed(config.seed, i as u64)).projecting(settings(way)),
            )?;
            progress();
            let transports = run.transports.clone();
            Ok((way, transports, (i == 0).then_some(run)))
        })
        .collect();
    let (mut without, mut with, mut reprojecting) = (Vec::new(), Vec::new(), Vec::new());
    let (mut first_without, mut first_with) = (None, None);
    for (way, transports, full) in results? {
        match way {
            Way::Without => {
                without.push(transports);
                first_without = first_without.or(full);
            }
            Way::With => {
                with.push(transports);
                first_with = first_with.or(full);
            }
            Way::Reprojecting => reprojecting.push(transports),
        }
    }
    let first_without = first_without.ok_or_else(|| FetchDeliverError::Invalid("no run".into()))?;
    let first_with = first_with.ok_or_else(|| FetchDeliverError::Invalid("no run".into()))?;
    Ok(ExperimentReport {
        runs: config.runs,
        seed: config.seed,
        rollouts: config.projection.rollouts,
        cost: config.projection.cost.name().to_owned(),
        without_projection: summarise(&without, None, true),
        with_projection: summarise(&with, None, true),
        with_reprojection: (!reprojecting.is_empty()).then(|| summarise(&reprojecting, None, true)),
        reprojection_thresholds: config.reprojection,
        wall_s: start.elapsed().as_secs_f64(),
        first_without,
        first_with,
        runs_without: without,
        runs_with: with,
    })
}

#[cfg(test)]
mod tests {
    use std::path::Path;
    use std::sync::atomic::{AtomicUsize, Ordering};

    use super::*;
    use crate::Scene;

    fn breakfast() -> Arc<Domain> {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/breakfast.toml");
        Domain::new(Scene::load(&path).unwrap()).unwrap()
    }

    #[test]
    fn an_experiment_asked_to_stop_starts_no_further_run() {
        let domain = breakfast();
        let config = ExperimentConfig {
            runs: 50,
            seed: 1,
            projection: ProjectionSettings::default(),
            reprojection: None,
        };
        let finished = AtomicUsize::new(0);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let r = pool.install(|| {
            run_experiment_until(
                &domain,
                &config,
                &|| {
                    finished.fetch_add(1, Ordering::Relaxed);
                },
                &|| finished.load(Ordering::Relaxed) >= 3,
            )
        });
        assert!(matches!(r, Err(FetchDeliverError::Interrupted)), "{r:?}");
        assert_eq!(finished.load(Ordering::Relaxed), 3);
    }
}
