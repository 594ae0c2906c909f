//! A suite from Python: `suite` runs `prospect suite`'s experiment on many
//! scene files ([`prospect_suite::run_suite`]) and returns its report as
//! the dict `prospect suite --json` prints; `is_scene_file` and
//! `percentile` let the package find a directory's scene files and pool a
//! sweep's rows as the suite does, with the same Rust code.

use std::path::{Path, PathBuf};

use prospect_fetch_deliver::experiment::ExperimentConfig;
use prospect_fetch_deliver::{Domain, FetchDeliverError, Scene};
use prospect_suite::{SuiteScene, run_suite};
use pyo3::prelude::*;

use crate::backend::Fatal;
use crate::errors::Error;
use crate::json::serialize;
use crate::plans::{PySettings, experiment_settings, interruptibly};

/// The experiment of `prospect suite` on the scene files `files`, in order:
/// `runs` runs without projection and `runs` with it per scene (seeded with
/// `seed`, the same for every scene), projecting as `projection` says
/// (None: the defaults; its `reproject` is not used: "with projection" is
/// the paper's policy, as in the CLI), on `run_threads` threads (default:
/// every core). `progress(done, total)` is called from this thread as runs
/// finish; Ctrl-C stops it cleanly. Returns the dict of `prospect suite
/// --json` (`runs`, `seed`, `scenes`, `pooled`).
#[pyfunction]
#[pyo3(signature = (files, runs=30, *, seed=1, projection=None, run_threads=None, progress=None))]
pub fn suite(
    py: Python<'_>,
    files: Vec<PathBuf>,
    runs: usize,
    seed: u64,
    projection: Option<PySettings<'_>>,
    run_threads: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> Result<Py<PyAny>, Error> {
    if files.is_empty() {
        return Err(Error::Value("a suite needs at least one scene file".into()));
    }
    let fatal = Fatal::default();
    let mut projection = experiment_settings(runs, run_threads, projection, &fatal)?;
    projection.reproject = None;
    let config = ExperimentConfig {
        runs,
        seed,
        projection,
        reprojection: None,
    };
    let scenes = py.detach(|| {
        files
            .iter()
            .map(|f| SuiteScene::load(f))
            .collect::<Result<Vec<_>, FetchDeliverError>>()
    })?;
    let total = 2 * runs * scenes.len();
    let report = interruptibly(py, total, progress, run_threads, &fatal, |done, stop| {
        run_suite(&scenes, &config, done, stop)
    });
    crate::plans::raise_fatal(&fatal)?;
    serialize(py, &report??)
}

/// Whether `path` is a scene file (a TOML file with an environment and
/// transports), as `prospect suite` tells a directory's scene files from
/// the other TOML files beside them.
#[pyfunction]
pub fn is_scene_file(path: PathBuf) -> bool {
    Scene::is_scene_file(Path::new(&path))
}

/// The objects of the scene file `path` (None: the built-in breakfast)
/// whose transports the feasibility oracle finds feasible, as `prospect
/// suite` counts them.
#[pyfunction]
#[pyo3(signature = (path=None))]
pub fn feasible_objects(py: Python<'_>, path: Option<PathBuf>) -> Result<Vec<String>, Error> {
    let scene = py.detach(|| -> Result<SuiteScene, FetchDeliverError> {
        match path {
            Some(p) => SuiteScene::load(&p),
            None => SuiteScene::judged(Domain::new(prospect_fetch_deliver::builtin::breakfast()?)?),
        }
    })?;
    Ok(scene.feasibility.map(|f| f.feasible).unwrap_or_default())
}

/// The `pct`th percentile of `samples` (nearest rank), as the suite's
/// projection wall times are given; None for no samples or a NaN.
#[pyfunction]
pub fn percentile(samples: Vec<f64>, pct: f64) -> Option<f64> {
    prospect_introspect::percentile(&samples, pct)
}
