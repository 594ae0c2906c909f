//! `prospect report`: runs an experiment and writes its HTML report.

use anyhow::{Context, Result};
use prospect_fetch_deliver::experiment::{ExperimentConfig, run_experiment};

use crate::args::{ReportArgs, SceneArgs};
use crate::commands::{load_domain, settings_of};

/// `prospect report`.
pub(crate) fn report(a: ReportArgs) -> Result<()> {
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
