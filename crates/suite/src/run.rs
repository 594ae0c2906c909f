//! A suite: the experiment on many scenes (a directory of generated
//! kitchens, or hand-written scenes), one row per scene and pooled rows
//! over all of them.
//!
//! Per scene it runs the experiment
//! ([`run_experiment_until`]) and keeps, beside the summaries,
//! the projection's found rate: of the transports the feasibility oracle
//! calls feasible, the share whose projection found at least one successful
//! rollout. The pooled rows summarise every transport of every scene
//! together, with 95% intervals.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use prospect_introspect::{Estimate, percentile};
use serde::Serialize;

use prospect_fetch_deliver::experiment::{
    ExperimentConfig, Summary, run_experiment_until, summarise,
};
use prospect_fetch_deliver::fidelity::FidelitySummary;
use prospect_fetch_deliver::scenario::TransportResult;
use prospect_fetch_deliver::{Domain, FetchDeliverError, Scene};

use crate::feasibility::{FeasibilityOptions, TransportFeasibility, check};

/// A scene's transports as the feasibility oracle judged them.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Feasibility {
    /// Objects whose transport is feasible.
    pub feasible: Vec<String>,
    /// Objects whose transport is not.
    pub infeasible: Vec<String>,
}

/// One scene of a suite.
#[derive(Debug, Clone, Serialize)]
pub struct SceneRow {
    /// The scene's name.
    pub name: String,
    /// Its file.
    pub file: PathBuf,
    /// Transports in the scene.
    pub transports: usize,
    /// The runs without projection.
    pub without_projection: Summary,
    /// The runs with projection.
    pub with_projection: Summary,
    /// Transports the feasibility oracle calls feasible, if it was asked.
    pub feasible_transports: Option<usize>,
    /// Of the projected transports of feasible objects, the share whose
    /// projection found at least one successful rollout (all projected
    /// transports when the oracle was not asked).
    pub projection_found_rate: Estimate,
    /// The fidelity of projection (see [`prospect_fetch_deliver::fidelity`]).
    pub fidelity: FidelitySummary,
    /// Projection wall time per projected transport: median (ms).
    pub projection_wall_ms_p50: Option<f64>,
    /// Projection wall time per projected transport: 99th percentile (ms).
    pub projection_wall_ms_p99: Option<f64>,
    /// Transports that began while the robot still held an earlier
    /// transport's object, and failed (both ways together).
    pub failed_while_holding: usize,
}

/// A suite's outcome.
#[derive(Debug, Clone, Serialize)]
pub struct SuiteReport {
    /// Runs each way, per scene.
    pub runs: usize,
    /// The experiment's seed (the same for every scene).
    pub seed: u64,
    /// One row per scene, in the order given.
    pub scenes: Vec<SceneRow>,
    /// Every scene together.
    pub pooled: SceneRow,
}

/// One scene to run: its domain and, if the oracle was asked, which of its
/// transports are feasible.
#[derive(Debug, Clone)]
pub struct SuiteScene {
    /// The scene's domain.
    pub domain: Arc<Domain>,
    /// The oracle's verdict, if asked.
    pub feasibility: Option<Feasibility>,
}

impl SuiteScene {
    /// The scene of `domain` with the feasibility oracle's verdict on every
    /// transport (its default grid), as `prospect suite` runs it.
    pub fn judged(domain: Arc<Domain>) -> Result<SuiteScene, FetchDeliverError> {
        let report = check(&domain, &FeasibilityOptions::default())?;
        let (feasible, infeasible): (Vec<_>, Vec<_>) =
            report.transports.into_iter().partition(|t| t.feasible);
        let names = |ts: Vec<TransportFeasibility>| ts.into_iter().map(|t| t.object).collect();
        Ok(SuiteScene {
            domain,
            feasibility: Some(Feasibility {
                feasible: names(feasible),
                infeasible: names(infeasible),
            }),
        })
    }

    /// The scene file `file`, loaded and [`judged`](Self::judged).
    pub fn load(file: &Path) -> Result<SuiteScene, FetchDeliverError> {
        SuiteScene::judged(Domain::new(Scene::load(file)?)?)
    }
}

/// What one scene's experiment leaves for the pooled rows.
struct SceneRuns {
    without: Vec<Vec<TransportResult>>,
    with: Vec<Vec<TransportResult>>,
    feasible: Option<Vec<String>>,
}

/// Runs the experiment of `config` on every scene, one after the other
/// (each on rayon); `progress` is called once per finished run, `stop`
/// asked before each run starts (see [`run_experiment_until`]).
pub fn run_suite(
    scenes: &[SuiteScene],
    config: &ExperimentConfig,
    progress: &(dyn Fn() + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<SuiteReport, FetchDeliverError> {
    if scenes.is_empty() {
        return Err(FetchDeliverError::Invalid(
            "a suite needs at least one scene".into(),
        ));
    }
    let mut rows = Vec::new();
    let mut all = Vec::new();
    for scene in scenes {
        let report = run_experiment_until(&scene.domain, config, progress, stop)?;
        let runs = SceneRuns {
            without: report.runs_without,
            with: report.runs_with,
            feasible: scene.feasibility.as_ref().map(|f| f.feasible.clone()),
        };
        rows.push(row(
            &scene.domain.scene.name,
            &scene.domain.scene.file,
            std::slice::from_ref(&runs),
        ));
        all.push(runs);
    }
    Ok(SuiteReport {
        runs: config.runs,
        seed: config.seed,
        scenes: rows,
        pooled: row("pooled", Path::new(""), &all),
    })
}

/// The row of `scenes` taken together.
fn row(name: &str, file: &Path, scenes: &[SceneRuns]) -> SceneRow {
    let without: Vec<Vec<TransportResult>> = scenes
        .iter()
        .flat_map(|s| s.without.iter().cloned())
        .collect();
    let with: Vec<Vec<TransportResult>> =
        scenes.iter().flat_map(|s| s.with.iter().cloned()).collect();
    let projected: Vec<&TransportResult> = scenes
        .iter()
        .flat_map(|s| {
            s.with.iter().flatten().filter(move |t| {
                t.projection.is_some() && s.feasible.as_ref().is_none_or(|f| f.contains(&t.object))
            })
        })
        .collect();
    let found = projected
        .iter()
        .filter(|t| {
            t.projection
                .as_ref()
                .is_some_and(|p| p.successful_rollouts > 0)
        })
        .count();
    let walls: Vec<f64> = with
        .iter()
        .flatten()
        .filter_map(|t| t.projection.as_ref().map(|p| p.wall_ms))
        .collect();
    let failed_while_holding = without
        .iter()
        .chain(&with)
        .flatten()
        .filter(|t| !t.success && !t.held_at_start.is_empty())
        .count();
    let transports = scenes
        .iter()
        .filter_map(|s| s.without.first().map(Vec::len))
        .sum();
    SceneRow {
        name: name.to_owned(),
        file: file.to_path_buf(),
        transports,
        without_projection: summarise(&without, None, false),
        with_projection: summarise(&with, None, false),
        feasible_transports: scenes
            .iter()
            .map(|s| s.feasible.as_ref().map(Vec::len))
            .sum(),
        projection_found_rate: Estimate::proportion(found, projected.len()),
        fidelity: FidelitySummary::of(with.iter().flatten().filter_map(|t| t.fidelity.as_ref())),
        projection_wall_ms_p50: percentile(&walls, 50.0),
        projection_wall_ms_p99: percentile(&walls, 99.0),
        failed_while_holding,
    }
}
