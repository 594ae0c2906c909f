//! `prospect report`: runs an experiment, or with `--suite` the experiment
//! on every scene of a suite, and writes its HTML report.

use anyhow::{Context, Result};
use prospect_fetch_deliver::experiment::{ExperimentConfig, run_experiment};
use prospect_suite::run_suite;

use crate::args::{ReportArgs, SceneArgs};
use crate::commands::{load_domain, settings_of};
use crate::output::progress_bar;
use crate::suite::{load_suite, suite_config};

/// `prospect report`.
pub(crate) fn report(a: ReportArgs) -> Result<()> {
    if !a.suite.is_empty() {
        return suite_report(a);
    }
    let domain = load_domain(&SceneArgs {
        scene: a.scene.clone(),
        seed: a.seed,
        json: false,
    })?;
    let config = ExperimentConfig {
        runs: a.runs as usize,
        seed: a.seed,
        projection: settings_of(&a.projection)?,
        reprojection: None,
    };
    let report = run_experiment(&domain, &config, &|| {})?;
    let title = format!("prospect: the {} experiment", domain.scene.name);
    let html = prospect_record::report::render(&title, &report, &domain.scene.initial);
    std::fs::write(&a.output, html)
        .with_context(|| format!("{}: cannot write the report", a.output.display()))?;
    println!(
        "wrote {} ({} runs each way, success {:.1}% without and {:.1}% with projection)",
        a.output.display(),
        report.runs,
        100.0 * report.without_projection.success_rate.value,
        100.0 * report.with_projection.success_rate.value
    );
    Ok(())
}

/// `prospect report --suite PATH...`: the runs of `prospect suite`, as a page.
fn suite_report(a: ReportArgs) -> Result<()> {
    let scenes = load_suite(&a.suite)?;
    let config = suite_config(a.runs, a.seed, &a.projection)?;
    let bar = progress_bar(
        2 * config.runs as u64 * scenes.len() as u64,
        "runs",
        "suite",
        false,
    );
    let report = run_suite(&scenes, &config, &|| bar.inc(1), &|| false)?;
    bar.finish_and_clear();
    let title = format!("prospect: a suite of {} scenes", report.scenes.len());
    let html = prospect_record::suite_report::render_suite(&title, &report);
    std::fs::write(&a.output, html)
        .with_context(|| format!("{}: cannot write the report", a.output.display()))?;
    let (w, p) = (
        &report.pooled.without_projection,
        &report.pooled.with_projection,
    );
    println!(
        "wrote {} ({} scenes, {} runs each way per scene, pooled success {:.1}% without and {:.1}% with projection)",
        a.output.display(),
        report.scenes.len(),
        report.runs,
        100.0 * w.success_rate.value,
        100.0 * p.success_rate.value
    );
    Ok(())
}
