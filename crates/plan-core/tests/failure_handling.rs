//! with_failure_handling with retry counters consuming next solutions
//! (`Ctx::retry_with_next_solution`).

use prospect_designators::{Designator, Kind, Solutions};
use prospect_plan_core::{
    Ctx, Failure, FailureClass, PlanResult, Recovery, RetryCounter, with_failure_handling,
};

use crate::fixtures::{Log, mv, program, statuses};

/// Navigating to a location collides unless its x is at least `3`.
async fn navigating(ctx: Ctx<Log>, d: Designator) -> PlanResult {
    let x = d
        .get_designator("target")
        .and_then(|t| t.get_number("x"))
        .unwrap();
    ctx.perform(mv("drive", 1.0)).await?;
    if x < 3.0 {
        return Err(Failure::new(
            FailureClass::NavigationGoalInCollision,
            "base hits the table",
        )
        .with_collision("base_link", "table"));
    }
    Ok(None)
}

/// Retries navigation with the next base location, `retries` times, then
/// escalates to object-unfetchable.
async fn fetch_with(ctx: Ctx<Log>, retries: u32) -> PlanResult {
    let mut counter = RetryCounter::new(retries);
    let mut loc = ctx.reference(&Designator::location().with("for", "cup"))?;
    let out = with_failure_handling(
        &mut loc,
        async |loc: &mut Designator| {
            ctx.perform(Designator::action("navigating").with("target", loc.clone()))
                .await
        },
        async |loc: &mut Designator, f: Failure| {
            if f.is_a(FailureClass::NavigationLowLevel)
                && ctx.retry_with_next_solution(loc, &mut counter)
            {
                return Recovery::Retry;
            }
            Recovery::Fail(f.escalate(FailureClass::ObjectUnfetchable, "no base location works"))
        },
    )
    .await;
    ctx.with(|log| log.push(format!("retries used: {}", counter.used())));
    out
}

fn fetch_program() -> prospect_plan_core::Program<Log> {
    program(|plans, rules| {
        plans.register_action("navigating", navigating);
        plans.register_action("fetching", |ctx, d: Designator| async move {
            let retries = d.get("retries").and_then(|v| v.as_int()).unwrap_or(0) as u32;
            fetch_with(ctx, retries).await
        });
        rules.register_any(Kind::Location, |d: &Designator, _: &mut Log| {
            let d = d.clone();
            Solutions::from_iter((1..=10).map(move |x| d.clone().with("x", f64::from(x))))
        });
    })
}

#[test]
fn retries_consume_next_solutions_until_success() {
    let r = fetch_program()
        .perform(
            Log::new(),
            Designator::action("fetching").with("retries", 5),
        )
        .unwrap();
    assert!(r.outcome.is_ok());
    assert_eq!(r.state.last().unwrap(), "retries used: 2");
    let xs: Vec<f64> = r
        .tree
        .nodes()
        .iter()
        .filter(|n| n.name == "navigating")
        .map(|n| {
            n.designator()
                .unwrap()
                .get_designator("target")
                .unwrap()
                .get_number("x")
                .unwrap()
        })
        .collect();
    assert_eq!(xs, [1.0, 2.0, 3.0]);
    assert_eq!(
        statuses(&r.tree),
        [
            "/ succeeded",
            "fetching succeeded",
            "fetching/navigating failed",
            "fetching/navigating/moving succeeded",
            "fetching/navigating#2 failed",
            "fetching/navigating#2/moving succeeded",
            "fetching/navigating#3 succeeded",
            "fetching/navigating#3/moving succeeded",
        ]
    );
    let last = r.tree.find(&"fetching/navigating#3".into()).unwrap();
    let target = last
        .given
        .as_ref()
        .unwrap()
        .get_designator("target")
        .unwrap();
    assert_eq!(
        target.solution_index(),
        Some(2),
        "the third solution, chained to the first two"
    );
    assert_eq!(target.chain().count(), 4);
}

#[test]
fn exhausted_counter_escalates() {
    let r = fetch_program()
        .perform(
            Log::new(),
            Designator::action("fetching").with("retries", 1),
        )
        .unwrap();
    let f = r.outcome.unwrap_err();
    assert_eq!(f.class, FailureClass::ObjectUnfetchable);
    assert!(f.is_a(FailureClass::HighLevel));
    assert_eq!(f.causes[0].class, FailureClass::NavigationGoalInCollision);
    assert_eq!(
        f.causes[0].details.colliding_links,
        [("base_link".into(), "table".into())]
    );
    assert_eq!(f.origin.as_ref().unwrap().as_str(), "fetching");
    assert_eq!(r.state.last().unwrap(), "retries used: 1");
    let navs = r
        .tree
        .nodes()
        .iter()
        .filter(|n| n.name == "navigating")
        .count();
    assert_eq!(navs, 2);
}

#[test]
fn handler_can_recover_with_a_value() {
    let r = program(|_, _| {})
        .run(Log::new(), Default::default(), |ctx| async move {
            let mut attempts = 0;
            with_failure_handling(
                &mut attempts,
                async |n: &mut i32| {
                    *n += 1;
                    ctx.perform(mv("x", 1.0).with("fail", "manipulation-goal-not-reached"))
                        .await
                },
                async |_: &mut i32, _f| Recovery::Return(Some("recovered".into())),
            )
            .await
        })
        .unwrap();
    assert_eq!(
        r.outcome,
        Ok(Some(prospect_designators::Value::symbol("recovered")))
    );
    assert_eq!(statuses(&r.tree), ["/ succeeded", "moving failed"]);
}
