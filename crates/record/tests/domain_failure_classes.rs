//! A run whose failures are of a domain's own classes, recorded and read
//! back: with the domain's classes the tree comes back as it was; without
//! them the reader says which class it does not know.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test that cannot load its assets fails

use std::path::Path;

use prospect_designators::{Designator, Rules};
use prospect_fetch_deliver::Scene;
use prospect_plan_core::{
    Ctx, DomainClass, Failure, FailureClass as F, FailureClasses, PlanResult, Plans, Program,
    RunConfig,
};
use prospect_record::{RecordError, Recording, read_recording, read_recording_with};

const PULL_BLOCKED: F = F::Domain(&DomainClass::new(
    "drawer-pull-blocked",
    &[F::ManipulationLowLevel],
));
const HANDLE_LOOSE: F = F::Domain(&DomainClass::new(
    "drawer-handle-loose",
    &[PULL_BLOCKED, F::GripperLowLevel],
));

/// `opening`: a pull whose handle comes loose, a navigation that collides
/// (the paper's class), and the pull's failure escalated.
async fn opening(ctx: Ctx<()>, _d: Designator) -> PlanResult {
    let pulled = ctx.perform(Designator::action("pulling")).await;
    let _ = ctx.perform(Designator::action("navigating")).await;
    match pulled {
        Err(f) if f.is_a(F::ManipulationLowLevel) => {
            Err(f.escalate(F::ObjectUnreachable, "the drawer stays shut"))
        }
        other => other,
    }
}

fn program() -> Program<()> {
    let mut plans = Plans::default();
    plans.register_action("opening", opening);
    plans.register_action("pulling", async |_ctx: Ctx<()>, _d: Designator| {
        Err(Failure::new(HANDLE_LOOSE, "the gripper slipped off").with_detail("arm", "left"))
    });
    plans.register_action("navigating", async |_ctx: Ctx<()>, _d: Designator| {
        Err(
            Failure::new(F::NavigationGoalInCollision, "base hits the counter")
                .with_collision("base_link", "sink_area"),
        )
    });
    Program::new(plans, Rules::default())
        .with_failure_classes(FailureClasses::new([HANDLE_LOOSE]).unwrap())
}

#[test]
fn a_domain_s_failure_classes_survive_a_recording_read_with_them() {
    let scene = Scene::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/breakfast.toml"),
    )
    .unwrap();
    let path = std::env::temp_dir().join(format!(
        "prospect-record-{}-domain-classes.mcap",
        std::process::id()
    ));
    let recording = Recording::create(&path).unwrap();
    let recorders = recording.scenario(None, &scene.initial).unwrap();
    let program = program();
    let report = program
        .perform_with(
            (),
            Designator::action("opening"),
            RunConfig {
                observer: Some(recorders.reality.observer),
                ..RunConfig::default()
            },
        )
        .unwrap();
    recording.close().unwrap();
    let failure = report.outcome.unwrap_err();
    assert_eq!(failure.class, F::ObjectUnreachable);
    assert_eq!(failure.causes[0].class, HANDLE_LOOSE);

    // Read with the domain's classes: the same tree, the same failures.
    let contents = read_recording_with(&path, program.failure_classes()).unwrap();
    let tree = &contents.trees["reality"];
    assert_eq!(tree.to_text(), report.tree.to_text());
    assert_eq!(tree.len(), report.tree.len());
    for (read, ran) in tree.nodes().iter().zip(report.tree.nodes()) {
        assert_eq!(read.failure, ran.failure, "{}", ran.path);
    }
    let pull = tree.find(&"opening/pulling".into()).unwrap();
    let f = pull.raised_failure().unwrap();
    assert_eq!(f.class, HANDLE_LOOSE);
    assert!(f.is_a(F::Manipulation) && f.is_a(PULL_BLOCKED));
    assert_eq!(
        FailureClasses::of_tree(tree).domain(),
        program.failure_classes().domain()
    );

    // Without them: a typed error naming the class and where it was met.
    for classes in [None, Some(FailureClasses::new([PULL_BLOCKED]).unwrap())] {
        let e = match &classes {
            None => read_recording(&path).unwrap_err(),
            Some(c) => read_recording_with(&path, c).unwrap_err(),
        };
        match &e {
            RecordError::UnknownFailureClass {
                path: p,
                topic,
                name,
                ..
            } => {
                assert_eq!(p, &path);
                assert_eq!(topic, "/reality/task_tree");
                assert_eq!(name, "drawer-handle-loose");
            }
            other => panic!("unexpected error {other}"),
        }
        assert!(e.to_string().contains("drawer-handle-loose"), "{e}");
    }
    let _ = std::fs::remove_file(&path);
}
