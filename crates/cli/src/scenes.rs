//! `prospect scenes generate`: writes a suite of generated kitchens
//! (`prospect-kitchens`, docs/generated-kitchens.md) and reports what it
//! wrote and how many candidates were rejected, by the scene loader and by
//! the acceptance check.

use std::path::Path;

use anyhow::{Result, bail};
use prospect_kitchens::{GenerateOptions, GenerateReport, generate as generate_kitchens};

use crate::args::ScenesGenerateArgs;
use crate::output::{Table, print_json, progress_bar};

/// Runs `prospect scenes generate`.
pub fn generate(a: ScenesGenerateArgs) -> Result<()> {
    if a.count == 0 {
        bail!("--count 0: generate at least one scene");
    }
    let options = GenerateOptions {
        count: usize::try_from(a.count)?,
        seed: a.seed,
        out: a.out.clone(),
        robot: a.robot.clone(),
        max_attempts: a.max_attempts as usize,
    };
    let bar = progress_bar(a.count, "scenes", "generating", a.json);
    let keep = a.keep_infeasible;
    let report = generate_kitchens(
        &options,
        |scene: &Path| if keep { Ok(true) } else { accept(scene) },
        |_| bar.inc(1),
    )?;
    bar.finish_and_clear();
    if a.json {
        return print_json(&json_of(&report, &options));
    }
    print_report(&report, &options);
    Ok(())
}

/// The acceptance check every written scene that loads must pass: every
/// transport feasible by the feasibility oracle (`prospect_suite::feasibility`,
/// with its default grid), checked one transport at a time so that a scene
/// is rejected at its first infeasible transport.
fn accept(scene: &Path) -> Result<bool, prospect_fetch_deliver::FetchDeliverError> {
    use prospect_suite::feasibility::{FeasibilityOptions, check_transport};
    let domain = prospect_fetch_deliver::Domain::new(prospect_fetch_deliver::Scene::load(scene)?)?;
    let options = FeasibilityOptions::default();
    for t in &domain.scene.transports {
        if !check_transport(&domain, &t.object, &options)?.feasible {
            return Ok(false);
        }
    }
    Ok(true)
}

fn json_of(r: &GenerateReport, o: &GenerateOptions) -> serde_json::Value {
    serde_json::json!({
        "out": o.out.display().to_string(),
        "seed": o.seed,
        "robot": r.robot.display().to_string(),
        "base_width_m": r.base_width,
        "passage_m": r.passage,
        "scenes": r.scenes.iter().map(|s| serde_json::json!({
            "name": s.name,
            "file": s.file.display().to_string(),
            "environment": s.environment.display().to_string(),
            "objects": s.objects,
            "attempts": s.attempts,
        })).collect::<Vec<_>>(),
        "rejected": {
            "layout": r.rejected.layout,
            "loader": r.rejected.loader,
            "feasibility": r.rejected.accept,
        },
        "loader_messages": r.loader_messages,
    })
}

fn print_report(r: &GenerateReport, o: &GenerateOptions) {
    println!(
        "{} scenes in {} (seed {}), for {}: passages at least {:.2} m (base {:.2} m + 0.10)\n",
        r.scenes.len(),
        o.out.display(),
        o.seed,
        r.robot.display(),
        r.passage,
        r.base_width
    );
    let mut t = Table::new(["scene", "objects", "candidate"]);
    for s in &r.scenes {
        t.row([
            s.name.clone(),
            s.objects.to_string(),
            s.attempts.to_string(),
        ]);
    }
    print!("{}", t.render());
    println!(
        "\nrejected candidates: {} drawn without a valid layout, {} by the scene loader, {} by feasibility",
        r.rejected.layout, r.rejected.loader, r.rejected.accept
    );
    if let Some(first) = r.loader_messages.first() {
        println!("first loader rejection: {first}");
    }
}
