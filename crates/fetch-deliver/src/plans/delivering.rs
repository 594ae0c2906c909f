//! Delivering: stand at a base location and place the object at the
//! target, relocating on failure.

use prospect_designators::{Designator, Value};
use prospect_plan_core::{
    Ctx, Failure, FailureClass, PlanResult, Recovery, RetryCounter, with_failure_handling,
};

use super::motions::raise_torso;
use super::{missing, object_name};
use crate::domain::Agent;

/// Delivering: for the target (then nearby targets), stand at a base
/// location and place the object; relocate on failure (nested recovery as in
/// the paper); `object-undeliverable` when every target failed.
pub(super) async fn delivering(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let object = d
        .get_designator("object")
        .ok_or_else(|| missing("object", &d))?
        .clone();
    let target = d
        .get_designator("target")
        .ok_or_else(|| missing("target", &d))?
        .clone();
    let retries = ctx.with(|a| a.domain.retries.clone());
    let given_location = d.get_designator("robot-location").cloned();
    let place = d
        .get_designator("place-action")
        .cloned()
        .unwrap_or_else(|| Designator::action("placing"));
    let mut goal = ctx
        .reference(&target)
        .map_err(|f| f.escalate(FailureClass::ObjectUndeliverable, "no target location"))?;
    let mut targets = RetryCounter::new(retries.target_locations);
    with_failure_handling(
        &mut goal,
        async |goal: &mut Designator| {
            let pose = goal
                .get_pose("pose")
                .copied()
                .ok_or_else(|| missing("target pose", goal))?;
            // The held object (with its arm and grasp) tells the rules
            // which tool pose the base location must reach.
            let location = given_location
                .clone()
                .unwrap_or_else(|| Designator::location().with("reachable-for", "robot"))
                .with("target-pose", pose)
                .with("object", object.clone());
            let mut loc = ctx.reference(&location)?;
            let mut relocations = RetryCounter::new(retries.place_locations);
            with_failure_handling(
                &mut loc,
                async |loc: &mut Designator| {
                    ctx.perform(Designator::action("navigating").with("location", loc.clone()))
                        .await?;
                    let action = place
                        .clone()
                        .with("object", object.clone())
                        .with("target", goal.clone());
                    ctx.perform(action).await
                },
                async |loc: &mut Designator, f: Failure| {
                    if (f.is_a(FailureClass::Navigation) || f.is_a(FailureClass::Manipulation))
                        && ctx.retry_with_next_solution(loc, &mut relocations)
                    {
                        return Recovery::Retry;
                    }
                    Recovery::Fail(f.escalate(
                        FailureClass::ObjectUnreachable,
                        "no base location to place from",
                    ))
                },
            )
            .await
        },
        async |goal: &mut Designator, f: Failure| {
            if f.is_a(FailureClass::Manipulation)
                && ctx.retry_with_next_solution(goal, &mut targets)
            {
                return Recovery::Retry;
            }
            Recovery::Fail(f.escalate(
                FailureClass::ObjectUndeliverable,
                "no target location worked",
            ))
        },
    )
    .await
}

/// Reaches the target with the held object, releases it, retracts.
pub(super) async fn placing(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let arm = d
        .get_symbol("arm")
        .ok_or_else(|| missing("arm", &d))?
        .to_owned();
    let name = object_name(&d)?;
    let reach = d
        .get("reach-poses")
        .cloned()
        .ok_or_else(|| missing("reach-poses", &d))?;
    let retreat = d
        .get("retreat-poses")
        .cloned()
        .ok_or_else(|| missing("retreat-poses", &d))?;
    let tcp = |poses: Value| {
        Designator::motion("moving-tcp")
            .with("arm", arm.as_str())
            .with("poses", poses)
            .with("touching", name.as_str())
    };
    raise_torso(&ctx, &d).await?;
    ctx.perform(
        Designator::action("reaching")
            .with("arm", arm.as_str())
            .with("motion", tcp(reach.clone())),
    )
    .await?;
    ctx.perform(Designator::motion("releasing").with("arm", arm.as_str()))
        .await?;
    let retracted = ctx
        .perform(
            Designator::action("retracting")
                .with("arm", arm.as_str())
                .with("motion", tcp(retreat)),
        )
        .await;
    if let Err(failure) = retracted {
        // Backing off along the approach can leave the arm's reach (a hand
        // whose forearm comes from the side of the grasp) or hit something;
        // the object stands where it should, so the hand goes back up to the
        // first reach pose instead, above the place, which the arm held a
        // moment ago. The backing off's failure stays in the task tree.
        let Value::List(reach_poses) = &reach else {
            return Err(failure);
        };
        let Some(above) = reach_poses.first().cloned() else {
            return Err(failure);
        };
        ctx.perform(
            Designator::action("retracting")
                .with("arm", arm.as_str())
                .with("motion", tcp(Value::List(vec![above]))),
        )
        .await?;
    }
    Ok(None)
}
