//! A small transporting domain on plan-core with scripted process modules:
//! the fixture the introspection tests ask their questions of.
//!
//! Scripted world: the base collides at pick location x = 1; from x = 2 the
//! left arm cannot reach the milk, the right arm can; delivering works at
//! the first place location.

use prospect_designators::{Designator, Kind, Rules, Solutions};
use prospect_plan_core::{
    Ctx, Failure, FailureClass, PlanResult, Plans, Program, Recovery, RetryCounter, TaskTree,
    with_failure_handling,
};

/// The run's state: what the scripted process modules report.
#[derive(Debug, Default)]
pub struct World {
    /// Motions executed, in order.
    pub log: Vec<String>,
}

async fn moving_base(ctx: Ctx<World>, d: Designator) -> PlanResult {
    let x = d
        .get_designator("target")
        .and_then(|t| t.get_number("x"))
        .unwrap_or(0.0);
    ctx.sleep(std::time::Duration::from_secs(2)).await;
    ctx.with(|w| w.log.push(format!("base to {x}")));
    if x == 1.0 {
        return Err(Failure::new(
            FailureClass::NavigationGoalInCollision,
            "base hits the counter",
        )
        .with_collision("base_link", "sink_area"));
    }
    Ok(None)
}

async fn moving_arm(ctx: Ctx<World>, d: Designator) -> PlanResult {
    ctx.sleep(std::time::Duration::from_secs(1)).await;
    let arm = d.get_symbol("arm").unwrap_or("?").to_owned();
    ctx.with(|w| w.log.push(format!("{arm} arm")));
    if arm == "left" && d.get_symbol("goal") == Some("reach") {
        return Err(
            Failure::new(FailureClass::ManipulationPoseUnreachable, "no IK solution")
                .with_ik_residual(0.04),
        );
    }
    Ok(None)
}

async fn navigating(ctx: Ctx<World>, d: Designator) -> PlanResult {
    let target = d.get_designator("location").cloned().unwrap();
    ctx.perform(Designator::motion("moving-base").with("target", target))
        .await
}

async fn picking_up(ctx: Ctx<World>, d: Designator) -> PlanResult {
    let arm = d.get_symbol("arm").unwrap();
    ctx.perform(
        Designator::motion("moving-arm")
            .with("arm", arm)
            .with("goal", "reach"),
    )
    .await?;
    ctx.perform(
        Designator::motion("moving-arm")
            .with("arm", arm)
            .with("goal", "lift"),
    )
    .await
}

async fn placing(ctx: Ctx<World>, d: Designator) -> PlanResult {
    let arm = d.get_symbol("arm").unwrap_or("right");
    ctx.perform(
        Designator::motion("moving-arm")
            .with("arm", arm)
            .with("goal", "put"),
    )
    .await
}

/// Navigate to the next base location until picking up works.
async fn fetching(ctx: Ctx<World>, d: Designator) -> PlanResult {
    let object = d.get_designator("object").cloned().unwrap();
    let mut relocations = RetryCounter::new(3);
    let mut location = ctx.reference(d.get_designator("robot-location").unwrap())?;
    with_failure_handling(
        &mut location,
        async |loc: &mut Designator| {
            ctx.perform(Designator::action("navigating").with("location", loc.clone()))
                .await?;
            let mut regrasps = RetryCounter::new(3);
            let mut pick =
                ctx.reference(&Designator::action("picking-up").with("object", object.clone()))?;
            with_failure_handling(
                &mut pick,
                async |pick: &mut Designator| ctx.perform(pick.clone()).await,
                async |pick: &mut Designator, f: Failure| {
                    if f.is_a(FailureClass::ManipulationLowLevel)
                        && regrasps.take()
                        && let Ok(Some(next)) = ctx.next_solution(pick)
                    {
                        *pick = next;
                        return Recovery::Retry;
                    }
                    Recovery::Fail(f)
                },
            )
            .await
        },
        async |loc: &mut Designator, f: Failure| {
            if f.is_a(FailureClass::LowLevel)
                && relocations.take()
                && let Ok(Some(next)) = ctx.next_solution(loc)
            {
                *loc = next;
                return Recovery::Retry;
            }
            Recovery::Fail(f.escalate(FailureClass::ObjectUnfetchable, "gave up fetching"))
        },
    )
    .await
}

async fn delivering(ctx: Ctx<World>, d: Designator) -> PlanResult {
    let object = d.get_designator("object").cloned().unwrap();
    let location = ctx.reference(d.get_designator("robot-location").unwrap())?;
    ctx.perform(Designator::action("navigating").with("location", location))
        .await?;
    ctx.perform(
        Designator::action("placing")
            .with("object", object)
            .with("arm", "right"),
    )
    .await
}

async fn transporting(ctx: Ctx<World>, d: Designator) -> PlanResult {
    let object = d.get_designator("object").cloned().unwrap();
    ctx.perform(
        Designator::action("fetching")
            .with("object", object.clone())
            .with(
                "robot-location",
                Designator::location().with("for", "picking"),
            ),
    )
    .await?;
    ctx.perform(
        Designator::action("delivering")
            .with("object", object)
            .with(
                "robot-location",
                Designator::location().with("for", "placing"),
            ),
    )
    .await
}

/// The program: plans and the reasoning rules (base locations x = 1, 2, 3
/// for picking and 5 for placing; arms left then right with a front grasp).
pub fn program() -> Program<World> {
    let mut plans = Plans::default();
    plans.register_action("transporting", transporting);
    plans.register_action("fetching", fetching);
    plans.register_action("delivering", delivering);
    plans.register_action("navigating", navigating);
    plans.register_action("picking-up", picking_up);
    plans.register_action("placing", placing);
    plans.register_motion("moving-base", moving_base);
    plans.register_motion("moving-arm", moving_arm);
    let mut rules = Rules::default();
    rules.register_any(Kind::Location, |d: &Designator, _: &mut World| {
        let d = d.clone();
        let xs: Vec<f64> = if d.get_symbol("for") == Some("placing") {
            vec![5.0]
        } else {
            vec![1.0, 2.0, 3.0]
        };
        Solutions::from_iter(xs.into_iter().map(move |x| d.clone().with("x", x)))
    });
    rules.register(
        Kind::Action,
        "picking-up",
        |d: &Designator, _: &mut World| {
            let d = d.clone();
            Solutions::from_iter(
                ["left", "right"].map(move |arm| d.clone().with("arm", arm).with("grasp", "front")),
            )
        },
    );
    Program::new(plans, rules)
}

/// The task tree of transporting the milk.
pub fn transport_tree() -> TaskTree {
    let r = program()
        .perform(
            World::default(),
            Designator::action("transporting").with("object", Designator::object("milk")),
        )
        .unwrap();
    assert!(r.outcome.is_ok(), "{:?}\n{}", r.outcome, r.tree);
    r.tree
}
