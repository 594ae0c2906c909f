//! Why transports fail, with and without projection, over N runs of the
//! built-in scene (a development aid):
//! `cargo run --release --example failure_breakdown -- N`.
use std::collections::BTreeMap;

use prospect_fetch_deliver::scenario::run_scenario;
use prospect_fetch_deliver::{Domain, ProjectionSettings, Scene};
use prospect_introspect::FailureStats;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(50);
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/breakfast.toml");
    let domain = Domain::new(Scene::load(&path)?)?;
    for projects in [false, true] {
        let mut why: BTreeMap<String, usize> = BTreeMap::new();
        let mut stats = FailureStats::default();
        for seed in 0..n {
            let reproject = std::env::var("REPROJECT")
                .ok()
                .and_then(|s| s.parse::<f64>().ok())
                .map(|m| (m, 0.5));
            let settings = ProjectionSettings {
                reproject,
                ..ProjectionSettings::default()
            };
            let run = run_scenario(&domain, seed, projects.then(|| settings.clone()))?;
            stats.add_tree(&run.tree);
            for t in &run.transports {
                if !t.success {
                    let chosen = t.projection.as_ref().map_or("", |p| {
                        if p.chosen.is_some() {
                            " (projection chose)"
                        } else {
                            " (no rollout succeeded)"
                        }
                    });
                    *why.entry(format!(
                        "{} {}{}",
                        t.object,
                        t.failure.as_deref().unwrap_or("?"),
                        chosen
                    ))
                    .or_default() += 1;
                }
            }
        }
        println!("projection {projects}: transports failed {why:#?}");
        let mut by_action: Vec<_> = stats.by_action.iter().collect();
        by_action.sort_by_key(|(_, k)| std::cmp::Reverse(**k));
        println!(
            "  by action: {:?}",
            by_action
                .iter()
                .map(|(a, k)| format!("{a} {:.2}", **k as f64 / n as f64))
                .collect::<Vec<_>>()
        );
        for (object, classes) in &stats.by_object_class {
            let per_run: Vec<String> = classes
                .iter()
                .map(|(c, k)| format!("{} {:.2}", c.name(), *k as f64 / n as f64))
                .collect();
            println!("  {object}: {}", per_run.join(", "));
        }
    }
    Ok(())
}
