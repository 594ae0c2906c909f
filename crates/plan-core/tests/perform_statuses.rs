//! perform: statuses after success and failure, grounding, propagation,
//! authoring errors.

use prospect_designators::{Designator, Kind, Solutions};
use prospect_plan_core::{Ctx, FailureClass, PlanError, PlanResult, RunConfig, Status};

use crate::fixtures::{Log, mv, mv_fail, program, span, statuses};

async fn two_moves(ctx: Ctx<Log>, _d: Designator) -> PlanResult {
    ctx.perform(mv("a", 1.0)).await?;
    ctx.perform(mv("b", 2.0)).await?;
    Ok(None)
}

async fn fails_second(ctx: Ctx<Log>, _d: Designator) -> PlanResult {
    ctx.perform(mv("a", 1.0)).await?;
    ctx.perform(mv_fail("b", 2.0, "manipulation-pose-unreachable"))
        .await?;
    ctx.perform(mv("never", 1.0)).await?;
    Ok(None)
}

#[test]
fn success_marks_every_task_succeeded_with_times() {
    let p = program(|plans, _| plans.register_action("going", two_moves));
    let r = p.perform(Log::new(), Designator::action("going")).unwrap();
    assert_eq!(r.outcome, Ok(None));
    assert_eq!(r.state, ["a done", "b done"]);
    assert_eq!(
        statuses(&r.tree),
        [
            "/ succeeded",
            "going succeeded",
            "going/moving succeeded",
            "going/moving#2 succeeded"
        ]
    );
    assert_eq!(span(&r.tree, "going/moving"), (0.0, Some(1.0)));
    assert_eq!(span(&r.tree, "going/moving#2"), (1.0, Some(3.0)));
    assert_eq!(span(&r.tree, "going"), (0.0, Some(3.0)));
    assert_eq!(r.end.sim.as_secs_f64(), 3.0);
    let n = r.tree.find(&"going/moving#2".into()).unwrap();
    assert_eq!(n.kind, Some(Kind::Motion));
    assert_eq!(n.plan, "moving");
    assert_eq!(n.given.as_ref().unwrap().get_symbol("name"), Some("b"));
    assert!(n.grounded.is_none(), "no rule applies to motions here");
}

#[test]
fn failure_propagates_with_its_class_and_origin() {
    let p = program(|plans, _| plans.register_action("going", fails_second));
    let r = p.perform(Log::new(), Designator::action("going")).unwrap();
    let f = r.outcome.unwrap_err();
    assert_eq!(f.class, FailureClass::ManipulationPoseUnreachable);
    assert!(f.is_a(FailureClass::Manipulation) && f.is_a(FailureClass::LowLevel));
    assert_eq!(f.origin.as_ref().unwrap().as_str(), "going/moving#2");
    assert_eq!(
        statuses(&r.tree),
        [
            "/ failed",
            "going failed",
            "going/moving succeeded",
            "going/moving#2 failed"
        ]
    );
    let going = r.tree.find(&"going".into()).unwrap();
    assert_eq!(
        going.failure.as_ref().unwrap().class,
        FailureClass::ManipulationPoseUnreachable
    );
    assert!(going.raised_failure().is_none(), "going only propagated it");
    let leaf = r.tree.find(&"going/moving#2".into()).unwrap();
    assert!(leaf.raised_failure().is_some());
    assert_eq!(r.state, ["a done"]);
}

#[test]
fn perform_records_the_grounded_designator() {
    let p = program(|plans, rules| {
        plans.register_action("going", two_moves);
        rules.register(Kind::Action, "going", |d: &Designator, _: &mut Log| {
            Solutions::once(d.clone().with("speed", "slow"))
        });
    });
    let given = Designator::action("going");
    let r = p.perform(Log::new(), given.clone()).unwrap();
    let n = r.tree.find(&"going".into()).unwrap();
    assert_eq!(n.given.as_ref(), Some(&given));
    let g = n.grounded.as_ref().unwrap();
    assert_eq!(g.get_symbol("speed"), Some("slow"));
    assert_eq!(g.first(), &given);
    assert_eq!(n.designator(), Some(g));
}

#[test]
fn no_grounding_is_a_designator_reference_failure() {
    let p = program(|plans, rules| {
        plans.register_action("going", two_moves);
        rules.register(Kind::Action, "going", |_: &Designator, _: &mut Log| {
            Solutions::empty()
        });
    });
    let r = p.perform(Log::new(), Designator::action("going")).unwrap();
    assert_eq!(
        r.outcome.unwrap_err().class,
        FailureClass::DesignatorReferenceFailure
    );
    assert_eq!(statuses(&r.tree), ["/ failed", "going failed"]);
}

#[test]
fn missing_plan_is_an_authoring_error() {
    let p = program(|_, _| {});
    let err = p
        .perform(Log::new(), Designator::action("flying"))
        .unwrap_err();
    assert_eq!(
        err,
        PlanError::NoPlan {
            kind: Kind::Action,
            type_name: Some("flying".into())
        }
    );
}

#[test]
fn authoring_errors_are_not_caught_by_handlers() {
    let p = program(|_, _| {});
    let err = p
        .run(Log::new(), RunConfig::default(), |ctx| async move {
            prospect_plan_core::try_in_order([
                ctx.perform(Designator::action("flying")),
                ctx.perform(mv("fallback", 1.0)),
            ])
            .await
        })
        .unwrap_err();
    assert!(matches!(err, PlanError::NoPlan { .. }));
}

#[test]
fn named_tasks_and_top_level_code() {
    let p = program(|_, _| {});
    let r = p
        .run(
            Log::new(),
            RunConfig {
                root_name: "demo".into(),
                observer: None,
            },
            |ctx| async move {
                ctx.task("segment", |ctx| async move {
                    ctx.perform(mv("x", 0.5)).await?;
                    Ok(ctx.task_path().to_string())
                })
                .await
            },
        )
        .unwrap();
    assert_eq!(r.outcome.unwrap(), "segment");
    assert_eq!(r.tree.root().unwrap().name, "demo");
    assert_eq!(
        statuses(&r.tree),
        [
            "/ succeeded",
            "segment succeeded",
            "segment/moving succeeded"
        ]
    );
    assert_eq!(
        r.tree.find(&"segment".into()).unwrap().status,
        Status::Succeeded
    );
}
