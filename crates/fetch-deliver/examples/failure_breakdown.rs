//! Why transports fail, with and without projection, over N runs of the
//! built-in scene (a development aid):
//! `cargo run --release --example failure_breakdown -- N [SCENE]` (the breakfast
//! scene's file if no SCENE is given).
use std::collections::BTreeMap;

use prospect_fetch_deliver::scenario::{RunOptions, run_scenario};
use prospect_fetch_deliver::{Domain, ProjectionSettings, Scene};
use prospect_introspect::FailureStats;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(50);
    let path = std::env::args().nth(2).map_or_else(
        || {
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../assets/scenes/breakfast.toml")
        },
        std::path::PathBuf::from,
    );
    let domain = Domain::new(Scene::load(&path)?)?;
    for projects in [false, true] {
        let mut why: BTreeMap<String, usize> = BTreeMap::new();
        let mut stats = FailureStats::default();
        let mut phases: BTreeMap<String, usize> = BTreeMap::new();
        for seed in 0..n {
            let reproject = std::env::var("REPROJECT")
                .ok()
                .and_then(|s| s.parse::<f64>().ok())
                .map(|m| (m, 0.5));
            let settings = ProjectionSettings {
                reproject,
                ..ProjectionSettings::default()
            };
            let run = run_scenario(
                &domain,
                RunOptions::new(seed).projecting(projects.then(|| settings.clone())),
            )?;
            stats.add_tree(&run.tree);
            count_by_phase(&run.tree, &mut phases);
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
        let mut by_phase: Vec<_> = phases.iter().collect();
        by_phase.sort_by_key(|(_, k)| std::cmp::Reverse(**k));
        for (p, k) in by_phase.iter().take(25) {
            println!("    {p}: {:.2}", **k as f64 / n as f64);
        }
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

/// Counts each raised failure under "phase / action / class", where the phase
/// is the nearest enclosing searching, fetching or delivering task.
fn count_by_phase(tree: &prospect_plan_core::TaskTree, out: &mut BTreeMap<String, usize>) {
    for node in tree.nodes() {
        let Some(f) = node.raised_failure() else {
            continue;
        };
        if f.class == prospect_plan_core::FailureClass::Composite {
            continue;
        }
        let mut action = None;
        let mut phase = "-".to_owned();
        let mut n = Some(node);
        while let Some(task) = n {
            if task.is_action() && action.is_none() {
                action = Some(task.name.clone());
            }
            if ["searching", "fetching", "delivering"].contains(&task.name.as_str()) {
                phase = task.name.clone();
                break;
            }
            n = task.parent.and_then(|p| tree.get(p));
        }
        let key = format!(
            "{phase} / {} / {}",
            action.unwrap_or_default(),
            f.class.name()
        );
        *out.entry(key).or_default() += 1;
    }
}
