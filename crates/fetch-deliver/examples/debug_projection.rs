//! Prints the task tree of the first rollout of every failed projection of
//! one scenario run (a debugging aid): `cargo run --example debug_projection -- SEED [SCENE]`
//! (the built-in breakfast scene's file if no SCENE is given).
use prospect_fetch_deliver::scenario::{RunOptions, run_scenario};
use prospect_fetch_deliver::{Domain, ProjectionSettings, Scene};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let seed: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let path = std::env::args().nth(2).map_or_else(
        || {
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../assets/scenes/breakfast.toml")
        },
        std::path::PathBuf::from,
    );
    let domain = Domain::new(Scene::load(&path)?)?;
    let run = run_scenario(
        &domain,
        RunOptions::new(seed).projecting(Some(ProjectionSettings::default())),
    )?;
    for p in &run.projections {
        if p.chosen.is_none() {
            println!("projection of {} failed; rollout 0:", p.object);
            if let Some(t) = p.rollouts.first().and_then(|r| r.tree.as_ref()) {
                println!("{}", t.to_text());
            }
        }
    }
    Ok(())
}
