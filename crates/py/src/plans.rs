//! The plans from Python: `run` (one scenario run in simulated reality or on
//! a Python backend), `project` (one projection of fetch and deliver) and
//! `experiment` (the paper's breakfast experiment), with the GIL released
//! while Rust works.
//!
//! Results come back as the serde output the CLI prints with `--json`
//! (plain dicts) plus the task trees; the package `prospect` wraps them in
//! dataclasses (`prospect.results`).
//!
//! The projection options come as one argument, `projection`: any object
//! with the attributes of the package's `prospect.ProjectionSettings`
//! ([`PySettings`]), the names of [`ProjectionSettings`] with `deadline` in
//! seconds.
//!
//! A cost function may be a Python callable: it is called with the GIL for
//! each successful rollout as `cost(rollout: dict, tree: TaskTree,
//! base: (x, y, yaw)) -> float`. A Python exception in it fails that
//! rollout, with the exception in the rollout's outcome (the domain crate
//! isolates a failing cost function with `catch_unwind`; the exception
//! travels there as the unwinding payload, without a panic message).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Duration;

use prospect_fetch_deliver::cost::CostFunction;
use prospect_fetch_deliver::experiment::{ExperimentConfig, run_experiment_until};
use prospect_fetch_deliver::plans::projection_inputs;
use prospect_fetch_deliver::projected::{
    ProjectRequest, ProjectionRecord, Rollout, project as project_rust,
};
use prospect_fetch_deliver::scenario::{RunOptions, ScenarioRun, run_scenario};
use prospect_fetch_deliver::{FetchDeliverError, ProjectionSettings};
use prospect_introspect::Estimate;
use prospect_plan_core::derive_seed;
use prospect_world::BasePose;
use pyo3::exceptions::{PyException, PyTypeError};
use pyo3::prelude::*;

use crate::backend::{Fatal, PythonBackend};
use crate::errors::Error;
use crate::json::serialize;
use crate::scene::PyScene;
use crate::tree::PyTaskTree;

/// A rollout as Python sees it: its dict and its task tree.
type PyRollouts = Vec<(Py<PyAny>, Option<PyTaskTree>)>;
/// A projection record as Python sees it.
type PyRecord = (Py<PyAny>, PyRollouts);
/// A scenario run as Python sees it: its dict, its tree and its projections.
type PyRun = (Py<PyAny>, PyTaskTree, Vec<PyRecord>);

/// The cost function of a `cost` attribute: "distance", "failures" or a
/// Python callable (named by its `__name__`, else "python").
fn cost_function(cost: &Bound<'_, PyAny>, fatal: &Fatal) -> Result<CostFunction, Error> {
    if let Ok(name) = cost.extract::<String>() {
        return match name.as_str() {
            "distance" => Ok(CostFunction::Distance),
            "failures" => Ok(CostFunction::Failures),
            other => Err(Error::Value(format!(
                "cost must be \"distance\", \"failures\" or a callable, got \"{other}\""
            ))),
        };
    }
    if !cost.is_callable() {
        return Err(Error::Py(PyTypeError::new_err(
            "cost must be \"distance\", \"failures\" or a callable (rollout, tree, base) -> float",
        )));
    }
    let name = cost
        .getattr("__name__")
        .and_then(|n| n.extract::<String>())
        .unwrap_or_else(|_| "python".into());
    let f: Py<PyAny> = cost.clone().unbind();
    let fatal = fatal.clone();
    Ok(CostFunction::Custom(
        name,
        Arc::new(move |rollout: &Rollout, from: BasePose| -> f64 {
            let outcome = Python::attach(|py| -> PyResult<f64> {
                let d = serialize(py, &rollout.summary()).map_err(PyErr::from)?;
                let tree = rollout.tree.clone().map(|tree| PyTaskTree { tree });
                f.bind(py)
                    .call1((d, tree, (from.x, from.y, from.yaw)))?
                    .extract::<f64>()
            });
            match outcome {
                Ok(c) => c,
                Err(e) => {
                    let message = Python::attach(|py| {
                        if !e.is_instance_of::<PyException>(py) {
                            fatal.set(e.clone_ref(py));
                        }
                        let kind = e
                            .get_type(py)
                            .name()
                            .map(|n| n.to_string())
                            .unwrap_or_else(|_| "exception".into());
                        format!("Python cost function raised {kind}: {}", e.value(py))
                    });
                    // The domain crate ranks under catch_unwind: this fails
                    // the rollout with the message, without a panic hook.
                    std::panic::resume_unwind(Box::new(message))
                }
            }
        }),
    ))
}

/// Projection settings as Python hands them: any object with the
/// attributes of `prospect.ProjectionSettings` (read by name; the package
/// checks them when they are made, and the native functions again).
#[derive(FromPyObject)]
pub struct PySettings<'py> {
    rollouts: usize,
    max_rollouts: usize,
    /// "distance", "failures" or a callable `(rollout dict, tree, base)`,
    /// named by its `__name__`.
    cost: Bound<'py, PyAny>,
    /// (metres, radians).
    reproject: Option<(f64, f64)>,
    pose_margin_m: f64,
    /// Seconds.
    deadline: Option<f64>,
    threads: Option<usize>,
}

/// The longest deadline (seconds): a day, as the CLI's `--deadline-ms`.
const MAX_DEADLINE_S: f64 = 86_400.0;

/// The Rust projection settings of `p`, checked.
pub(crate) fn settings(p: PySettings<'_>, fatal: &Fatal) -> Result<ProjectionSettings, Error> {
    if p.rollouts == 0 {
        return Err(Error::Value("rollouts must be at least 1".into()));
    }
    if p.max_rollouts == 0 {
        return Err(Error::Value("max_rollouts must be at least 1".into()));
    }
    if p.threads == Some(0) {
        return Err(Error::Value(
            "threads must be at least 1 (the calling thread), got 0".into(),
        ));
    }
    if let Some((m, a)) = p.reproject
        && !(m.is_finite() && m >= 0.0 && a.is_finite() && a >= 0.0)
    {
        return Err(Error::Value(format!(
            "reproject must be finite distances >= 0 (metres, radians), got ({m}, {a})"
        )));
    }
    if !(p.pose_margin_m.is_finite() && p.pose_margin_m >= 0.0) {
        return Err(Error::Value(format!(
            "pose_margin_m must be a finite distance >= 0 (metres), got {}",
            p.pose_margin_m
        )));
    }
    let deadline = match p.deadline {
        None => None,
        Some(s) if s.is_finite() && (0.0..=MAX_DEADLINE_S).contains(&s) => {
            Some(Duration::from_secs_f64(s))
        }
        Some(s) => {
            return Err(Error::Value(format!(
                "deadline must be a time budget from 0 to {MAX_DEADLINE_S} seconds, got {s}"
            )));
        }
    };
    let s = ProjectionSettings {
        rollouts: p.rollouts,
        max_rollouts: p.max_rollouts,
        cost: cost_function(&p.cost, fatal)?,
        reproject: p.reproject,
        pose_margin_m: p.pose_margin_m,
        deadline,
        pool: None,
    };
    match p.threads {
        Some(n) => s.with_threads(n).map_err(|e| Error::Value(e.to_string())),
        None => Ok(s),
    }
}

/// Rust's default projection settings as the dict of
/// `prospect.ProjectionSettings`'s fields (`deadline` in seconds), so that
/// the tests can check that the package's defaults are Rust's.
#[pyfunction]
pub fn projection_defaults(py: Python<'_>) -> Result<Py<PyAny>, Error> {
    let d = ProjectionSettings::default();
    let value = serde_json::json!({
        "rollouts": d.rollouts,
        "max_rollouts": d.max_rollouts,
        "cost": d.cost.name(),
        "reproject": d.reproject,
        "pose_margin_m": d.pose_margin_m,
        "deadline": d.deadline.map(|t| t.as_secs_f64()),
        "threads": d.threads(),
    });
    Ok(crate::json::to_py(py, &value)?)
}

fn record_to_py(py: Python<'_>, r: &ProjectionRecord) -> Result<PyRecord, Error> {
    let d = serialize(py, r)?;
    let rollouts = r
        .rollouts
        .iter()
        .map(|x| {
            Ok((
                serialize(py, &x.summary())?,
                x.tree.clone().map(|tree| PyTaskTree { tree }),
            ))
        })
        .collect::<Result<_, Error>>()?;
    Ok((d, rollouts))
}

fn run_to_py(py: Python<'_>, r: &ScenarioRun) -> Result<PyRun, Error> {
    Ok((
        serialize(py, r)?,
        PyTaskTree {
            tree: r.tree.clone(),
        },
        r.projections
            .iter()
            .map(|p| record_to_py(py, p))
            .collect::<Result<_, _>>()?,
    ))
}

/// Raises the error a Python callback kept, if any.
pub(crate) fn raise_fatal(fatal: &Fatal) -> Result<(), Error> {
    match fatal.take() {
        Some(e) => Err(Error::Py(e)),
        None => Ok(()),
    }
}

/// One scenario run: every transport of the scene, in simulated reality
/// (or on the Python process-module `backend`), projecting before each
/// fetch as `projection` says (None: without projection). Returns `(run
/// dict, task tree, projections)`.
#[pyfunction]
#[pyo3(signature = (scene, *, seed=1, projection=None, backend=None))]
pub fn run(
    py: Python<'_>,
    scene: &PyScene,
    seed: u64,
    projection: Option<PySettings<'_>>,
    backend: Option<Py<PyAny>>,
) -> Result<PyRun, Error> {
    let fatal = Fatal::default();
    let projection = projection.map(|p| settings(p, &fatal)).transpose()?;
    let domain = scene.domain.clone();
    let f = fatal.clone();
    let result = py.detach(move || -> Result<ScenarioRun, FetchDeliverError> {
        match backend {
            None => run_scenario(&domain, RunOptions::new(seed).projecting(projection)),
            Some(object) => {
                let pm = PythonBackend::new(domain.clone(), domain.scene.initial.fork(), object, f);
                run_scenario(
                    &domain,
                    RunOptions::new(seed)
                        .projecting(projection)
                        .on(Box::new(pm)),
                )
            }
        }
    });
    raise_fatal(&fatal)?;
    run_to_py(py, &result?)
}

/// One projection of fetching and delivering `object` to its target, from
/// the belief a search would leave (the scene's initial state), as
/// `projection` says (None: the defaults). Returns `(record dict,
/// [(rollout dict, task tree or None), ...])`.
#[pyfunction]
#[pyo3(signature = (scene, object="milk", *, seed=1, projection=None))]
pub fn project(
    py: Python<'_>,
    scene: &PyScene,
    object: &str,
    seed: u64,
    projection: Option<PySettings<'_>>,
) -> Result<PyRecord, Error> {
    let fatal = Fatal::default();
    let s = match projection {
        Some(p) => settings(p, &fatal)?,
        None => ProjectionSettings::default(),
    };
    let domain = scene.domain.clone();
    let sc = &domain.scene;
    let (obj, target) = projection_inputs(sc, object)?;
    let dom = domain.clone();
    let record = py.detach(move || {
        let belief = dom.scene.initial.fork();
        project_rust(&dom, &belief, &obj, &target, ProjectRequest::new(&s, seed))
    });
    raise_fatal(&fatal)?;
    record_to_py(py, &record)
}

/// The breakfast experiment: `runs` scenario runs without projection and
/// `runs` with it (as `projection` says, None: the defaults), paired by
/// seed, on a pool of `run_threads` threads (default: rayon's global pool,
/// every core); with `projection.reproject` set, the runs with projection
/// keep the paper's policy and a third way runs the re-projection policy at
/// that threshold, as the CLI's `--with-reprojection`.
/// `progress(done, total)` is called from this thread as runs finish.
/// Ctrl-C stops it cleanly: no new run starts, the running ones finish, and
/// `KeyboardInterrupt` is raised. Returns `(report dict, first run without
/// projection, first run with projection)`.
#[pyfunction]
#[pyo3(signature = (scene, runs=100, *, seed=1, projection=None, run_threads=None, progress=None))]
pub fn experiment(
    py: Python<'_>,
    scene: &PyScene,
    runs: usize,
    seed: u64,
    projection: Option<PySettings<'_>>,
    run_threads: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> Result<(Py<PyAny>, PyRun, PyRun), Error> {
    let fatal = Fatal::default();
    let s = experiment_settings(runs, run_threads, projection, &fatal)?;
    // As in the CLI: "with projection" is the paper's policy; re-projection
    // (if asked for) is a third way of running.
    let config = ExperimentConfig {
        runs,
        seed,
        reprojection: s.reproject,
        projection: ProjectionSettings {
            reproject: None,
            ..s
        },
    };
    let domain = scene.domain.clone();
    let total = if config.reprojection.is_some() { 3 } else { 2 } * runs;
    let report = interruptibly(py, total, progress, run_threads, &fatal, |done, stop| {
        run_experiment_until(&domain, &config, done, stop)
    });
    raise_fatal(&fatal)?;
    let report = report??;
    let mut d = serde_json::to_value(&report)
        .map_err(|e| Error::Value(format!("cannot convert the report: {e}")))?;
    if let Some(o) = d.as_object_mut() {
        o.remove("first_without");
        o.remove("first_with");
    }
    Ok((
        crate::json::to_py(py, &d)?,
        run_to_py(py, &report.first_without)?,
        run_to_py(py, &report.first_with)?,
    ))
}

/// The projection settings of an experiment of `runs` runs on
/// `run_threads` threads, checked (None: the defaults).
pub(crate) fn experiment_settings(
    runs: usize,
    run_threads: Option<usize>,
    projection: Option<PySettings<'_>>,
    fatal: &Fatal,
) -> Result<ProjectionSettings, Error> {
    if runs == 0 {
        return Err(Error::Value("runs must be at least 1".into()));
    }
    if run_threads == Some(0) {
        return Err(Error::Value("run_threads must be at least 1".into()));
    }
    match projection {
        Some(p) => settings(p, fatal),
        None => Ok(ProjectionSettings::default()),
    }
}

/// Runs `work` on a thread of its own, on a pool of `run_threads` threads
/// (default: rayon's global pool), while this thread waits without the GIL
/// and, between runs, takes it to check for Ctrl-C and to call
/// `progress(done, total)`. `work` gets the callback to call once per
/// finished run and the question to ask before each run starts (`true`
/// after Ctrl-C, an exception in `progress`, or one kept in `fatal`).
/// Ctrl-C stops it cleanly: no new run starts, the running ones finish,
/// and `KeyboardInterrupt` is raised.
pub(crate) fn interruptibly<R: Send>(
    py: Python<'_>,
    total: usize,
    progress: Option<Py<PyAny>>,
    run_threads: Option<usize>,
    fatal: &Fatal,
    work: impl FnOnce(&(dyn Fn() + Sync), &(dyn Fn() -> bool + Sync)) -> Result<R, FetchDeliverError>
    + Send,
) -> Result<Result<R, FetchDeliverError>, Error> {
    let done = Arc::new(AtomicUsize::new(0));
    let stop = Arc::new(AtomicBool::new(false));
    let (tx, rx) = mpsc::channel::<()>();
    std::thread::scope(|s| -> Result<_, Error> {
        let worker = {
            let (done, stop, fatal) = (done.clone(), stop.clone(), fatal.clone());
            s.spawn(move || {
                let tx = std::sync::Mutex::new(tx);
                let go = || {
                    work(
                        &|| {
                            done.fetch_add(1, Ordering::Relaxed);
                            if let Ok(tx) = tx.lock() {
                                let _ = tx.send(());
                            }
                        },
                        &|| stop.load(Ordering::Relaxed) || fatal.is_set(),
                    )
                };
                match run_threads {
                    None => go(),
                    Some(t) => match rayon::ThreadPoolBuilder::new().num_threads(t).build() {
                        Ok(pool) => pool.install(go),
                        Err(e) => Err(FetchDeliverError::Invalid(format!(
                            "cannot start {t} threads: {e}"
                        ))),
                    },
                }
            })
        };
        // This (the main) thread waits without the GIL, and between runs
        // takes it to check for Ctrl-C and to report progress.
        let mut interrupted: Option<PyErr> = None;
        let mut reported = 0;
        let mut rx = rx;
        loop {
            let (finished, back) = py.detach(move || {
                let finished = match rx.recv_timeout(Duration::from_millis(50)) {
                    Ok(()) | Err(mpsc::RecvTimeoutError::Timeout) => false,
                    Err(mpsc::RecvTimeoutError::Disconnected) => true,
                };
                (finished, rx)
            });
            rx = back;
            if interrupted.is_none() {
                if let Err(e) = py.check_signals() {
                    stop.store(true, Ordering::Relaxed);
                    interrupted = Some(e);
                } else if let Some(p) = &progress {
                    let now = done.load(Ordering::Relaxed);
                    if now != reported {
                        reported = now;
                        if let Err(e) = p.call1(py, (now, total)) {
                            stop.store(true, Ordering::Relaxed);
                            interrupted = Some(e);
                        }
                    }
                }
            }
            if finished {
                break;
            }
        }
        let result = py.detach(|| worker.join());
        if let Some(e) = interrupted {
            return Err(Error::Py(e));
        }
        match result {
            Ok(r) => Ok(r),
            Err(_) => Err(Error::Value("the experiment thread panicked".into())),
        }
    })
}

/// Scenario runs of the scene for each of `seeds`, in parallel on a pool of
/// `run_threads` threads (default: rayon's global pool, every core) with
/// the GIL released, projecting as `projection` says (None: without
/// projection): the unit of work of a sweep. Returns one run dict per seed,
/// in order (as `run` returns them, without task trees).
#[pyfunction]
#[pyo3(signature = (scene, seeds, *, projection=None, run_threads=None))]
pub fn scenario_runs(
    py: Python<'_>,
    scene: &PyScene,
    seeds: Vec<u64>,
    projection: Option<PySettings<'_>>,
    run_threads: Option<usize>,
) -> Result<Vec<Py<PyAny>>, Error> {
    use rayon::prelude::*;
    if run_threads == Some(0) {
        return Err(Error::Value("run_threads must be at least 1".into()));
    }
    let fatal = Fatal::default();
    let projection = projection.map(|p| settings(p, &fatal)).transpose()?;
    let domain = scene.domain.clone();
    let runs = py.detach(move || -> Result<Vec<ScenarioRun>, FetchDeliverError> {
        let go = || {
            seeds
                .par_iter()
                .map(|&seed| {
                    run_scenario(
                        &domain,
                        RunOptions::new(seed).projecting(projection.clone()),
                    )
                })
                .collect::<Result<Vec<_>, _>>()
        };
        match run_threads {
            None => go(),
            Some(t) => match rayon::ThreadPoolBuilder::new().num_threads(t).build() {
                Ok(pool) => pool.install(go),
                Err(e) => Err(FetchDeliverError::Invalid(format!(
                    "cannot start {t} threads: {e}"
                ))),
            },
        }
    });
    raise_fatal(&fatal)?;
    runs?.iter().map(|r| serialize(py, r)).collect()
}

/// The seed of run `index` of an experiment seeded with `seed` (both ways
/// of running use it), as `prospect experiment` derives it.
#[pyfunction]
pub fn derive_run_seed(seed: u64, index: u64) -> u64 {
    derive_seed(seed, index)
}

/// The mean of `samples` with the 95% bootstrap interval of `prospect
/// experiment` (`Estimate::mean` of the Rust crate), as the dict
/// `{"value", "ci_low", "ci_high", "n"}`: `prospect.sweep` computes its
/// means with it, so that they equal the experiment's bit for bit.
#[pyfunction]
pub fn estimate_mean(py: Python<'_>, samples: Vec<f64>) -> Result<Py<PyAny>, Error> {
    let e = py.detach(|| Estimate::mean(&samples));
    serialize(py, &e)
}

/// A rate `successes / trials` with the Wilson score 95% interval of
/// `prospect experiment` (`Estimate::proportion` of the Rust crate), as the
/// dict `{"value", "ci_low", "ci_high", "n"}`.
#[pyfunction]
pub fn estimate_proportion(
    py: Python<'_>,
    successes: usize,
    trials: usize,
) -> Result<Py<PyAny>, Error> {
    serialize(py, &Estimate::proportion(successes, trials))
}
