//! `prospect suite PATH...`: the experiment on every scene file under the
//! paths, a row per scene and pooled rows.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use prospect_fetch_deliver::experiment::ExperimentConfig;
use prospect_fetch_deliver::{ProjectionSettings, Scene};
use prospect_introspect::Estimate;
use prospect_suite::{SceneRow, SuiteScene, run_suite};

use crate::args::{ProjectionArgs, SuiteArgs};
use crate::commands::settings_of;
use crate::output::{Table, f, print_json, progress_bar};

/// Every scene file under `paths` (recursively, in path order; other TOML
/// files, e.g. a robot description beside generated scenes, are skipped); a
/// path that is a file is taken as it is.
pub(crate) fn scene_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for path in paths {
        if path.is_file() {
            files.push(path.clone());
            continue;
        }
        if !path.is_dir() {
            bail!("{}: no such file or directory", path.display());
        }
        let before = files.len();
        collect(path, &mut files)?;
        if files.len() == before {
            bail!("no scene files under {}", path.display());
        }
    }
    Ok(files)
}

fn collect(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("{}: cannot read the directory", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            collect(&p, out)?;
        } else if p.extension().is_some_and(|e| e == "toml") && Scene::is_scene_file(&p) {
            out.push(p);
        }
    }
    Ok(())
}

/// The scenes of the suite under `paths`, each with the feasibility
/// oracle's verdict on its transports.
pub(crate) fn load_suite(paths: &[PathBuf]) -> Result<Vec<SuiteScene>> {
    Ok(scene_files(paths)?
        .iter()
        .map(|f| SuiteScene::load(f))
        .collect::<Result<_, _>>()?)
}

/// The experiment every scene of a suite runs: `runs` each way, `seed`, and
/// for "with projection" the paper's policy (no re-projection).
pub(crate) fn suite_config(
    runs: u32,
    seed: u64,
    projection: &ProjectionArgs,
) -> Result<ExperimentConfig> {
    Ok(ExperimentConfig {
        runs: runs as usize,
        seed,
        projection: ProjectionSettings {
            reproject: None,
            ..settings_of(projection)?
        },
        reprojection: None,
    })
}

pub(crate) fn suite(a: SuiteArgs) -> Result<()> {
    let scenes = load_suite(&a.paths)?;
    let config = suite_config(a.runs, a.seed, &a.projection)?;
    let total = 2 * config.runs as u64 * scenes.len() as u64;
    let bar = progress_bar(total, "runs", "suite", a.json);
    let report = run_suite(&scenes, &config, &|| bar.inc(1), &|| false)?;
    bar.finish_and_clear();
    if a.json {
        return print_json(&serde_json::to_value(&report)?);
    }
    println!(
        "{} scenes, {} runs each way per scene, seed {}\n",
        report.scenes.len(),
        report.runs,
        report.seed
    );
    let mut t = Table::new([
        "scene",
        "transports",
        "feasible",
        "delivered without",
        "delivered with",
        "failures/run without",
        "failures/run with",
        "found",
        "fidelity",
        "proj. ms p50",
        "p99",
    ]);
    for row in report.scenes.iter().chain(std::iter::once(&report.pooled)) {
        t.row(cells(row));
    }
    print!("{}", t.render());
    println!(
        "\nfound: of the feasible transports, those whose projection found a successful rollout; \
         fidelity: reality's first try with the projected parameters succeeded. Pooled rows: \
         every transport of every scene, 95% intervals."
    );
    Ok(())
}

fn pct(e: &Estimate) -> String {
    format!(
        "{}% [{}, {}]",
        f(100.0 * e.value, 1),
        f(100.0 * e.ci_low, 1),
        f(100.0 * e.ci_high, 1)
    )
}

fn cells(row: &SceneRow) -> Vec<String> {
    let ms = |x: Option<f64>| x.map_or("-".to_owned(), |v| f(v, 1));
    vec![
        row.name.clone(),
        row.transports.to_string(),
        row.feasible_transports
            .map_or("-".to_owned(), |n| n.to_string()),
        pct(&row.without_projection.success_rate),
        pct(&row.with_projection.success_rate),
        f(row.without_projection.failures_per_run.value, 2),
        f(row.with_projection.failures_per_run.value, 2),
        pct(&row.projection_found_rate),
        pct(&row.fidelity.first_try_success_rate),
        ms(row.projection_wall_ms_p50),
        ms(row.projection_wall_ms_p99),
    ]
}
