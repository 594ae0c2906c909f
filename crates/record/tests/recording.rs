//! Recording real runs of the breakfast scene and reading them back: the
//! task trees rebuilt from the JSON channel are the runs' own trees, every
//! rollout is there, and damaged files give typed errors naming the file.

#![allow(clippy::unwrap_used, clippy::expect_used)] // a test that cannot load its assets fails

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use prospect_fetch_deliver::projected::{ProjectRequest, project};
use prospect_fetch_deliver::recording::ProjectionContext;
use prospect_fetch_deliver::scenario::{RunOptions, run_scenario};
use prospect_fetch_deliver::{Domain, ProjectionSettings, Scene};
use prospect_record::{RecordError, Recording, read_recording};

fn domain() -> &'static Arc<Domain> {
    static DOMAIN: OnceLock<Arc<Domain>> = OnceLock::new();
    DOMAIN.get_or_init(|| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/breakfast.toml");
        Domain::new(Scene::load(&path).unwrap()).unwrap()
    })
}

fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("prospect-record-{}-{name}", std::process::id()))
}

fn settings() -> ProjectionSettings {
    ProjectionSettings {
        rollouts: 4,
        max_rollouts: 4,
        ..ProjectionSettings::default()
    }
}

#[test]
fn a_projection_recording_holds_every_rollout_tree() {
    let d = domain();
    let scene = &d.scene;
    let (object, target) = prospect_fetch_deliver::plans::projection_inputs(scene, "milk").unwrap();
    let path = temp("project.mcap");
    let recording = Recording::create(&path).unwrap();
    let factory = recording.rollouts(None);
    let ctx = ProjectionContext {
        index: 0,
        object: "milk".into(),
        sim_start_s: 0.0,
    };
    let settings = settings();
    let request = ProjectRequest {
        recording: Some((factory.as_ref(), &ctx)),
        ..ProjectRequest::new(&settings, 7)
    };
    let record = project(d, &scene.initial, &object, &target, request);
    recording.close().unwrap();
    // Recording changes nothing: the same projection unrecorded chooses the same.
    let plain = project(
        d,
        &scene.initial,
        &object,
        &target,
        ProjectRequest::new(&settings, 7),
    );
    assert_eq!(plain.chosen, record.chosen);
    let contents = read_recording(&path).unwrap();
    assert_eq!(contents.truncated, None);
    assert_eq!(contents.trees.len(), record.rollouts.len());
    for r in &record.rollouts {
        let name = format!("projection/milk/rollout_{}", r.index);
        let rebuilt = &contents.trees[&name];
        let original = r.tree.as_ref().unwrap();
        assert_eq!(rebuilt.to_text(), original.to_text(), "{name}");
        assert_eq!(rebuilt.len(), original.len());
        let topic = format!("/{name}/tf");
        assert_eq!(contents.topics[&topic].schema, "foxglove.FrameTransforms");
        assert!(contents.topics[&topic].messages > 1);
    }
    assert_eq!(contents.topics["/environment"].messages, 1);
    let _ = std::fs::remove_file(&path);
}

#[test]
fn a_scenario_recording_holds_the_execution_and_the_projections() {
    let d = domain();
    let path = temp("run.mcap");
    let recording = Recording::create(&path).unwrap();
    let recorders = recording.scenario(None, &d.scene.initial).unwrap();
    let run = run_scenario(
        d,
        RunOptions::new(3)
            .projecting(Some(settings()))
            .recorded(recorders),
    )
    .unwrap();
    recording.close().unwrap();
    let plain = run_scenario(d, RunOptions::new(3).projecting(Some(settings()))).unwrap();
    assert_eq!(
        plain.tree.to_text(),
        run.tree.to_text(),
        "recording changed the run"
    );
    let contents = read_recording(&path).unwrap();
    assert_eq!(contents.trees["reality"].to_text(), run.tree.to_text());
    let rollouts: usize = run.projections.iter().map(|p| p.rollouts.len()).sum();
    assert_eq!(contents.trees.len(), 1 + rollouts);
    for p in &run.projections {
        for r in &p.rollouts {
            let name = format!("projection/{}/rollout_{}", p.object, r.index);
            assert_eq!(
                contents.trees[&name].to_text(),
                r.tree.as_ref().unwrap().to_text(),
                "{name}"
            );
        }
    }
    // The reality comes first, then its rollouts.
    assert_eq!(contents.ordered_trees()[0].0, "reality");

    // A file cut short is read up to the cut.
    let bytes = std::fs::read(&path).unwrap();
    let cut = temp("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    match read_recording(&cut) {
        Ok(c) => assert!(c.truncated.is_some()),
        Err(RecordError::Mcap { path, .. }) => assert_eq!(path, cut),
        Err(e) => panic!("unexpected error {e}"),
    }
    let _ = std::fs::remove_file(&path);
    let _ = std::fs::remove_file(&cut);
}

#[test]
fn a_file_that_is_not_mcap_is_a_typed_error_naming_it() {
    let path = temp("not.mcap");
    std::fs::write(&path, b"this is not an MCAP file at all").unwrap();
    let e = read_recording(&path).unwrap_err();
    assert!(matches!(e, RecordError::Mcap { .. }), "{e}");
    assert!(e.to_string().contains(&*path.to_string_lossy()), "{e}");
    let missing = temp("missing.mcap");
    assert!(matches!(
        read_recording(&missing).unwrap_err(),
        RecordError::Io { .. }
    ));
    let _ = std::fs::remove_file(&path);
}
