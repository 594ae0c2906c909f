//! Fault isolation (issue 7): a rollout that panics (a bug in a plan, a user
//! cost function) is recorded as a failed rollout with its cause, and the
//! other rollouts and the execution go on.

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use prospect_designators::{Designator, Pose, Rules, Value};
use prospect_fetch_deliver::cost::CostFunction;
use prospect_fetch_deliver::params::successful_fetch_and_deliver_params;
use prospect_fetch_deliver::pose::to_desig;
use prospect_fetch_deliver::projected::{ProjectRequest, ProjectionRecord, Rollout, project};
use prospect_fetch_deliver::scenario::{RunOptions, run_scenario};
use prospect_fetch_deliver::{Agent, Domain, ProjectionSettings};
use prospect_plan_core::{Ctx, PlanResult, Plans, Program, TaskPath};
use prospect_projection::RolloutOutcome;
use prospect_world::BasePose;

use crate::common;

const PLAN_PANIC: &str = "mock fetching: a bug";
const COST_PANIC: &str = "cost of rollout 1";

async fn nothing(_ctx: Ctx<Agent>, _d: Designator) -> PlanResult {
    Ok(None)
}

fn at(x: f64, y: f64) -> Designator {
    Designator::location().with("pose", Pose::from_position([x, y, 0.0]))
}

/// A stand-in program for the domain's: fetching and delivering that always
/// succeed (navigating, then picking up or placing), except that the first
/// fetching to start, in whichever rollout, panics.
fn mock_program(started: Arc<AtomicUsize>) -> Program<Agent> {
    let mut plans = Plans::default();
    plans.register_action("navigating", nothing);
    plans.register_action("picking-up", nothing);
    plans.register_action("placing", nothing);
    plans.register_action("fetching", move |ctx: Ctx<Agent>, d: Designator| {
        if started.fetch_add(1, Ordering::SeqCst) == 0 {
            panic!("{PLAN_PANIC}");
        }
        async move {
            let object = d.get_designator("object").cloned().unwrap();
            ctx.perform(Designator::action("navigating").with("location", at(0.6, 0.1)))
                .await?;
            let pick = Designator::action("picking-up")
                .with("object", object.clone())
                .with("arm", "right")
                .with("grasp", "front");
            ctx.perform(pick).await?;
            Ok(Some(Value::Designator(
                object.with("arm", "right").with("grasp", "front"),
            )))
        }
    });
    plans.register_action("delivering", |ctx: Ctx<Agent>, d: Designator| async move {
        ctx.perform(Designator::action("navigating").with("location", at(-0.3, -0.6)))
            .await?;
        let place = Designator::action("placing").with("object", d.get("object").cloned().unwrap());
        ctx.perform(place).await?;
        Ok(None)
    });
    Program::new(plans, Rules::default())
}

/// The breakfast domain with the mock program.
fn mock_domain(started: Arc<AtomicUsize>) -> Arc<Domain> {
    let real = Arc::try_unwrap(Domain::new(common::breakfast()).unwrap()).unwrap();
    Arc::new(Domain {
        program: mock_program(started),
        ..real
    })
}

/// Projects the milk's transport of `domain`'s scene from its initial state.
fn project_milk(
    domain: &Arc<Domain>,
    settings: &ProjectionSettings,
    seed: u64,
) -> ProjectionRecord {
    let scene = &domain.scene;
    let transport = scene.transport("milk").unwrap();
    let d = prospect_fetch_deliver::plans::transport_designator(transport, "milk");
    let pose = to_desig(&scene.initial.object_pose("milk").unwrap());
    let object = d
        .get_designator("object")
        .unwrap()
        .clone()
        .with("pose", pose);
    let target = d.get_designator("target").unwrap();
    project(
        domain,
        &scene.initial.fork(),
        &object,
        target,
        ProjectRequest::new(settings, seed),
    )
}

fn panicked(r: &Rollout) -> bool {
    matches!(r.outcome, RolloutOutcome::Panicked { .. })
}

#[test]
fn a_rollout_whose_plan_panics_is_a_failed_rollout_and_the_others_go_on() {
    let started = Arc::new(AtomicUsize::new(0));
    let domain = mock_domain(started.clone());
    let settings = ProjectionSettings {
        rollouts: 4,
        max_rollouts: 4,
        ..ProjectionSettings::default()
    };
    // Twice: on one thread and on two, so the panic also meets a rollout
    // running beside it.
    for threads in [1, 2] {
        started.store(0, Ordering::SeqCst);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let record = pool.install(|| project_milk(&domain, &settings, 9));
        assert_eq!(record.rollouts.len(), 4, "{threads} threads");
        assert_eq!(
            started.load(Ordering::SeqCst),
            4,
            "every rollout started fetching"
        );
        let bad: Vec<&Rollout> = record.rollouts.iter().filter(|r| panicked(r)).collect();
        assert_eq!(bad.len(), 1, "{threads} threads: {:?}", record.rollouts);
        let bad = bad[0];
        assert!(!bad.outcome.is_success() && bad.parameters.is_none() && bad.cost.is_none());
        let outcome = bad.outcome.to_string();
        assert!(outcome.contains(PLAN_PANIC), "the cause is lost: {outcome}");
        for r in record.rollouts.iter().filter(|r| r.index != bad.index) {
            assert!(r.outcome.is_success(), "rollout {}: {}", r.index, r.outcome);
            assert!(r.parameters.is_some() && r.cost.is_some_and(f64::is_finite));
            let tree = r.tree.as_ref().unwrap();
            assert_eq!(
                successful_fetch_and_deliver_params(tree, &TaskPath::root()).len(),
                1
            );
        }
        let chosen = record.chosen.expect("a surviving rollout is chosen");
        assert_ne!(chosen, bad.index);
    }
}

/// A user cost function that panics when it ranks rollout 1.
fn panicking_cost() -> CostFunction {
    CostFunction::Custom(
        "distance, but panics for rollout 1".into(),
        Arc::new(|r: &Rollout, from: BasePose| {
            if r.index == 1 {
                panic!("{COST_PANIC}");
            }
            CostFunction::Distance.cost(r, from)
        }),
    )
}

fn cost_settings() -> ProjectionSettings {
    ProjectionSettings {
        rollouts: 4,
        max_rollouts: 4,
        cost: panicking_cost(),
        ..ProjectionSettings::default()
    }
}

/// Whether the body of a rollout succeeded (so the cost function ranked it).
fn body_succeeded(r: &Rollout) -> bool {
    r.tree
        .as_ref()
        .is_some_and(|t| !successful_fetch_and_deliver_params(t, &TaskPath::root()).is_empty())
}

/// A projection of the milk in the breakfast scene whose rollout 1 succeeded.
fn record_with_rollout_1_ranked() -> ProjectionRecord {
    let domain = Domain::new(common::breakfast()).unwrap();
    (0..20)
        .map(|seed| project_milk(&domain, &cost_settings(), seed))
        .find(|r| r.rollouts.get(1).is_some_and(body_succeeded))
        .expect("in 20 seeds, rollout 1 succeeded once")
}

#[test]
fn a_cost_function_that_panics_does_not_take_the_projection_down() {
    let record = record_with_rollout_1_ranked();
    let one = &record.rollouts[1];
    assert!(one.cost.is_none(), "rollout 1 was ranked: {:?}", one.cost);
    assert_ne!(record.chosen, Some(1));
    assert!(
        matches!(one.outcome, RolloutOutcome::CostFailed { .. }),
        "rollout 1's failure is not recorded: {}",
        one.outcome
    );
    let others: Vec<&Rollout> = record.rollouts.iter().filter(|r| r.index != 1).collect();
    for r in &others {
        assert_eq!(r.cost.is_some(), body_succeeded(r), "rollout {}", r.index);
    }
    if others.iter().any(|r| body_succeeded(r)) {
        let chosen = record.chosen.expect("a ranked rollout is chosen");
        let best = others
            .iter()
            .filter_map(|r| r.cost)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(record.rollouts[chosen].cost, Some(best));
    }
}

#[test]
fn a_cost_function_that_panics_is_recorded_with_its_cause() {
    let record = record_with_rollout_1_ranked();
    let one = &record.rollouts[1];
    assert!(
        !one.outcome.is_success(),
        "rollout 1 counts as successful although it could not be ranked"
    );
    let outcome = one.outcome.to_string();
    assert!(
        outcome.contains(COST_PANIC),
        "the cause is lost: {outcome:?}"
    );
}

#[test]
fn a_scenario_run_goes_on_when_its_cost_function_panics() {
    let mut scene = common::breakfast();
    scene.transports.truncate(2); // milk, cup
    let domain = Domain::new(scene).unwrap();
    let run = run_scenario(
        &domain,
        RunOptions::new(4).projecting(Some(cost_settings())),
    )
    .unwrap();
    assert_eq!(run.transports.len(), 2);
    assert!(!run.projections.is_empty());
    for p in &run.projections {
        assert_eq!(p.cost_function, "distance, but panics for rollout 1");
        assert!(p.rollouts.iter().all(|r| r.index != 1 || r.cost.is_none()));
        assert_ne!(p.chosen, Some(1));
    }
    for t in &run.transports {
        assert!(t.projection.is_some(), "{} was not projected", t.object);
    }
}
