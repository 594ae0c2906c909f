//! Projection speed in the breakfast scene (divan):
//! `cargo bench -p prospect-fetch-deliver --bench rollout`.
//!
//! - `rollout`: one transport rollout (fetch and deliver of one object with
//!   their internal retries) on one core, per object, over cycling seeds;
//! - `projection_4`: the projection of 4 rollouts (one batch) on the calling
//!   thread and its helpers (one thread per core), per object;
//! - `scenario_run`: one scenario run in simulated reality (all five
//!   transports), without and with projection.
//!
//! `prospect bench --json` reports the same figures as medians in one run,
//! with the parallel efficiency.
//!
//! A bench that cannot load its assets has nothing to measure: it unwraps.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::sync::{Arc, OnceLock};

use prospect_designators::Designator;
use prospect_fetch_deliver::projected::{ProjectRequest, project};
use prospect_fetch_deliver::scenario::{RunOptions, run_scenario};
use prospect_fetch_deliver::{Domain, ProjectionSettings, Scene};

const OBJECTS: [&str; 5] = ["milk", "cup", "breakfast_cereal", "bowl", "spoon"];

fn main() {
    divan::main();
}

fn domain() -> &'static Arc<Domain> {
    static DOMAIN: OnceLock<Arc<Domain>> = OnceLock::new();
    DOMAIN.get_or_init(|| {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../assets/scenes/breakfast.toml");
        Domain::new(Scene::load(&path).unwrap()).unwrap()
    })
}

/// The projection inputs of transporting `name`, as `prospect project`
/// builds them: the object where the scene puts it.
fn inputs(name: &str) -> (Designator, Designator) {
    prospect_fetch_deliver::plans::projection_inputs(&domain().scene, name).unwrap()
}

fn settings(rollouts: usize) -> ProjectionSettings {
    ProjectionSettings {
        rollouts,
        max_rollouts: rollouts,
        ..ProjectionSettings::default()
    }
}

/// One transport rollout on one core (the calling thread).
#[divan::bench(args = OBJECTS, sample_count = 50, sample_size = 1)]
fn rollout(bencher: divan::Bencher, name: &str) {
    let domain = domain();
    let (object, target) = inputs(name);
    let one = settings(1).with_threads(1).unwrap();
    let mut seed = 0u64;
    bencher.bench_local(|| {
        seed += 1;
        project(
            domain,
            &domain.scene.initial,
            &object,
            &target,
            ProjectRequest::new(&one, seed),
        )
    });
}

/// The projection of 4 rollouts, one thread per core.
#[divan::bench(args = OBJECTS, sample_count = 30, sample_size = 1)]
fn projection_4(bencher: divan::Bencher, name: &str) {
    let domain = domain();
    let (object, target) = inputs(name);
    let four = settings(4);
    let mut seed = 0u64;
    bencher.bench_local(|| {
        seed += 1;
        project(
            domain,
            &domain.scene.initial,
            &object,
            &target,
            ProjectRequest::new(&four, seed),
        )
    });
}

/// One scenario run (five transports in simulated reality).
#[divan::bench(args = [false, true], sample_count = 10, sample_size = 1)]
fn scenario_run(bencher: divan::Bencher, projection: bool) {
    let domain = domain();
    let mut seed = 0u64;
    bencher.bench_local(|| {
        seed += 1;
        run_scenario(
            domain,
            RunOptions::new(seed).projecting(projection.then(ProjectionSettings::default)),
        )
        .unwrap()
    });
}
