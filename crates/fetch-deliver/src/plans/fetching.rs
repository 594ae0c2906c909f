//! Fetching: stand at a base location, re-perceive the object and pick it
//! up, with CRAM's failure handling (another arm or grasp, another base
//! location).

use prospect_designators::{Designator, Value};
use prospect_plan_core::{
    Ctx, Failure, FailureClass, PlanResult, Recovery, RetryCounter, par, with_failure_handling,
};

use super::motions::raise_torso;
use super::transporting::grasps_value;
use super::{missing, object_name};
use crate::domain::Agent;

/// For how many base locations fetching keeps to the suggested arms and
/// grasps before it considers every combination again.
pub const SUGGESTION_BASE_LOCATIONS: u32 = 8;

/// Fetching: stand at a base location, re-perceive the object, pick it up;
/// on failure another arm or grasp, then another base location (CRAM's
/// relocation); `object-unfetchable` when the budget is spent. Returns the
/// held object's designator (with the arm and grasp used).
///
/// Every attempt (one base location, [`fetch_attempt`]) goes on from where
/// the one before it left the robot, in projection as in reality, and
/// draws from the run's one random stream.
pub(super) async fn fetching(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let object = d
        .get_designator("object")
        .ok_or_else(|| missing("object", &d))?
        .clone();
    let retries = ctx.with(|a| a.domain.retries.clone());
    let location = d
        .get_designator("robot-location")
        .cloned()
        .unwrap_or_else(|| {
            Designator::location()
                .with("reachable-for", "robot")
                .with("object", object.clone())
        });
    let pick_up = d
        .get_designator("pick-up-action")
        .cloned()
        .unwrap_or_else(|| Designator::action("picking-up"));
    // Base locations from the reachability map are drawn for the arms and
    // grasps that picking will try first.
    let location = match pick_up.get("suggested-grasps") {
        Some(pairs) if !location.has("for-grasps") => location.with("for-grasps", pairs.clone()),
        _ => location,
    };
    let mut loc = ctx
        .reference(&location)
        .map_err(|f| f.escalate(FailureClass::ObjectUnfetchable, "no base location"))?;
    let mut relocations = RetryCounter::new(retries.base_locations);
    let attempts = std::cell::Cell::new(0u32);
    with_failure_handling(
        &mut loc,
        async |loc: &mut Designator| {
            let k = attempts.get();
            attempts.set(k + 1);
            fetch_attempt(&ctx, &object, &pick_up, k, loc.clone()).await
        },
        async |loc: &mut Designator, f: Failure| {
            if (f.is_a(FailureClass::Navigation)
                || f.is_a(FailureClass::Manipulation)
                || f.is_a(FailureClass::Perception))
                && ctx.retry_with_next_solution(loc, &mut relocations)
            {
                return Recovery::Retry;
            }
            Recovery::Fail(f.escalate(FailureClass::ObjectUnfetchable, "gave up fetching"))
        },
    )
    .await
}

/// Attempt `attempt` of fetching: drive to base location `loc`, look,
/// re-perceive the object and pick it up with `pick_up` (another arm or
/// grasp on failure).
pub(super) async fn fetch_attempt(
    ctx: &Ctx<Agent>,
    object: &Designator,
    pick_up: &Designator,
    attempt: u32,
    loc: Designator,
) -> PlanResult {
    let retries = ctx.with(|a| a.domain.retries.clone());
    // Suggested arms and grasps hold for the first few base locations,
    // the suggested grasp turn at the first (the chosen rollout's base);
    // after that the plan reasons on its own.
    let mut pick_up = if attempt < SUGGESTION_BASE_LOCATIONS {
        pick_up.clone()
    } else {
        pick_up.clone().without("suggested-grasps")
    };
    if attempt > 0 {
        pick_up = pick_up.without("suggested-turn");
    }
    // The arm and grasp the base location was drawn for, if any, come first.
    if let Some(pair) = loc.get("reaching-with") {
        pick_up = pick_up.with("reaching-with", pair.clone());
    }
    ctx.perform(Designator::action("navigating").with("location", loc))
        .await?;
    let believed = object
        .get_pose("pose")
        .copied()
        .ok_or_else(|| missing("object pose", object))?;
    ctx.perform(Designator::action("looking").with("target", believed))
        .await?;
    let seen = ctx
        .perform(Designator::action("detecting").with("object", object.clone()))
        .await?;
    let mut seen = seen
        .and_then(|v| v.as_designator().cloned())
        .unwrap_or_else(|| object.clone());
    // Beyond the paper: if re-perception moved the object too much,
    // project again from here and prefer what that projection found.
    if let Some(s) = crate::projected::reproject_if_moved(ctx, &seen) {
        pick_up = pick_up.with("suggested-grasps", grasps_value(&s.arm_grasps));
        pick_up = match s.grasp_turn {
            Some(turn) => pick_up.with("suggested-turn", turn),
            None => pick_up.without("suggested-turn"),
        };
    }
    let mut action = ctx.reference(&pick_up.clone().with("object", seen.clone()))?;
    let mut grasps = RetryCounter::new(retries.grasps);
    let mut regrasps = RetryCounter::new(retries.regrasps);
    with_failure_handling(
        &mut action,
        async |action: &mut Designator| ctx.perform(action.clone()).await,
        async |action: &mut Designator, f: Failure| {
            if f.is_a(FailureClass::GripperClosedCompletely) && regrasps.take() {
                // Look again and grasp the same way where the object now seems to be.
                if let Ok(Some(v)) = ctx
                    .perform(Designator::action("detecting").with("object", seen.clone()))
                    .await
                    && let Some(o) = v.as_designator()
                {
                    seen = o.clone();
                }
                let again = pick_up
                    .clone()
                    .with("object", seen.clone())
                    .with("arm", action.get_symbol("arm").unwrap_or("right"))
                    .with("grasp", action.get_symbol("grasp").unwrap_or("front"))
                    .with("grasp-turn", action.get_number("grasp-turn").unwrap_or(0.0));
                if let Ok(g) = ctx.reference(&again) {
                    *action = g;
                    return Recovery::Retry;
                }
            }
            if f.is_a(FailureClass::Manipulation)
                && ctx.retry_with_next_solution(action, &mut grasps)
            {
                return Recovery::Retry;
            }
            Recovery::Fail(f.escalate(
                FailureClass::ObjectUnreachable,
                "no arm and grasp worked from here",
            ))
        },
    )
    .await
}

/// Looks at the object while opening the gripper, reaches, grips, lifts.
pub(super) async fn picking_up(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let arm = d
        .get_symbol("arm")
        .ok_or_else(|| missing("arm", &d))?
        .to_owned();
    let object = d
        .get_designator("object")
        .ok_or_else(|| missing("object", &d))?
        .clone();
    let name = object_name(&d)?;
    let pose = *object
        .get_pose("pose")
        .ok_or_else(|| missing("object pose", &d))?;
    let opening = d.get_number("gripper-opening").unwrap_or(0.09);
    raise_torso(&ctx, &d).await?;
    par([
        ctx.perform(Designator::action("looking").with("target", pose)),
        ctx.perform(
            Designator::motion("opening-gripper")
                .with("arm", arm.as_str())
                .with("opening", opening),
        ),
    ])
    .await?;
    let reach = d
        .get("reach-poses")
        .cloned()
        .ok_or_else(|| missing("reach-poses", &d))?;
    let lift = d
        .get("lift-poses")
        .cloned()
        .ok_or_else(|| missing("lift-poses", &d))?;
    let tcp = |poses: Value| {
        Designator::motion("moving-tcp")
            .with("arm", arm.as_str())
            .with("poses", poses)
            .with("touching", name.as_str())
    };
    ctx.perform(
        Designator::action("reaching")
            .with("arm", arm.as_str())
            .with("motion", tcp(reach)),
    )
    .await?;
    let force = d.get_number("grasping-force").unwrap_or(30.0);
    ctx.perform(
        Designator::motion("gripping")
            .with("arm", arm.as_str())
            .with("object", name.as_str())
            .with("force", force),
    )
    .await?;
    let lifted = ctx
        .perform(
            Designator::action("lifting")
                .with("arm", arm.as_str())
                .with("motion", tcp(lift)),
        )
        .await;
    if let Err(failure) = lifted {
        // Let go of what could not be lifted before the caller tries again
        // from elsewhere: a hand that keeps it can grasp nothing else. The
        // lifting failure is what the caller handles.
        let _ = ctx
            .perform(Designator::motion("releasing").with("arm", arm.as_str()))
            .await;
        return Err(failure);
    }
    Ok(Some(Value::Designator(
        object
            .with("arm", arm.as_str())
            .with("grasp", d.get_symbol("grasp").unwrap_or("front"))
            .with("grasp-turn", d.get_number("grasp-turn").unwrap_or(0.0)),
    )))
}
