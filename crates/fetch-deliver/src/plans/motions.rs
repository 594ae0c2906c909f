//! The motions, and the actions that are one motion or a few: reaching,
//! lifting and retracting, navigating, looking and detecting.

use prospect_designators::{Designator, Value};
use prospect_plan_core::{Ctx, Failure, FailureClass, PlanResult};

use super::{act, missing, poses_of};
use crate::domain::Agent;
use crate::pose::{base_of, to_desig};
use crate::rules::pose_of;

pub(super) async fn going(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let goal = d
        .get_pose("pose")
        .map(base_of)
        .ok_or_else(|| missing("pose", &d))?;
    act(&ctx, |pm| pm.navigate(goal)).await?;
    Ok(None)
}

pub(super) async fn parking_arms(ctx: Ctx<Agent>, _d: Designator) -> PlanResult {
    act(&ctx, |pm| pm.park_arms()).await?;
    Ok(None)
}

pub(super) async fn looking_motion(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let p = pose_of(&d, "target").ok_or_else(|| missing("target", &d))?;
    let point = nalgebra::Point3::new(p.position[0], p.position[1], p.position[2]);
    act(&ctx, |pm| pm.look_at(point)).await?;
    Ok(None)
}

pub(super) async fn detecting_motion(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let object = d
        .get_designator("object")
        .ok_or_else(|| missing("object", &d))?
        .clone();
    let object_type = object
        .type_name()
        .ok_or_else(|| missing("object type", &d))?
        .to_owned();
    let wanted = object.get_symbol("name").map(str::to_owned);
    let (found, took) = ctx.with(|a| a.pm.detect(&object_type))?;
    ctx.sleep(took).await;
    let hit = found
        .into_iter()
        .find(|det| wanted.as_ref().is_none_or(|w| *w == det.object))
        .ok_or_else(|| {
            Failure::new(
                FailureClass::PerceptionObjectNotFound,
                format!("{object_type} not in view"),
            )
        })?;
    Ok(Some(Value::Designator(
        object
            .with("name", hit.object.as_str())
            .with("pose", to_desig(&hit.pose)),
    )))
}

pub(super) async fn moving_tcp(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let arm = d
        .get_symbol("arm")
        .ok_or_else(|| missing("arm", &d))?
        .to_owned();
    let poses = poses_of(&d, "poses")?;
    let touching = d.get_symbol("touching").map(str::to_owned);
    act(&ctx, |pm| pm.move_arm(&arm, &poses, touching.as_deref())).await?;
    Ok(None)
}

/// Moves the torso to the grounded `torso-height`, if the action has one.
pub(super) async fn raise_torso(ctx: &Ctx<Agent>, d: &Designator) -> Result<(), Failure> {
    if let Some(h) = d.get_number("torso-height") {
        ctx.perform(Designator::motion("moving-torso").with("height", h))
            .await?;
    }
    Ok(())
}

pub(super) async fn moving_torso(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let height = d
        .get_number("height")
        .ok_or_else(|| missing("height", &d))?;
    act(&ctx, |pm| pm.move_torso(height)).await?;
    Ok(None)
}

pub(super) async fn opening_gripper(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let arm = d
        .get_symbol("arm")
        .ok_or_else(|| missing("arm", &d))?
        .to_owned();
    let opening = d.get_number("opening").unwrap_or(0.09);
    act(&ctx, |pm| pm.set_gripper(&arm, opening)).await?;
    Ok(None)
}

pub(super) async fn gripping(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let arm = d
        .get_symbol("arm")
        .ok_or_else(|| missing("arm", &d))?
        .to_owned();
    let object = d
        .get_symbol("object")
        .ok_or_else(|| missing("object", &d))?
        .to_owned();
    let force = d.get_number("force").unwrap_or(30.0);
    act(&ctx, |pm| pm.grip(&arm, &object, force)).await?;
    Ok(None)
}

pub(super) async fn releasing(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let arm = d
        .get_symbol("arm")
        .ok_or_else(|| missing("arm", &d))?
        .to_owned();
    act(&ctx, |pm| pm.release(&arm)).await?;
    Ok(None)
}

/// Reaching, lifting, retracting: an arm motion through key poses.
pub(super) async fn arm_motion(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let motion = d
        .get_designator("motion")
        .ok_or_else(|| missing("motion", &d))?
        .clone();
    ctx.perform(motion).await
}

/// Parks the arms, then drives to the grounded location.
pub(super) async fn navigating(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let location = d
        .get_designator("location")
        .ok_or_else(|| missing("location", &d))?;
    let pose = *location
        .get_pose("pose")
        .ok_or_else(|| missing("location pose", &d))?;
    ctx.perform(Designator::motion("parking-arms")).await?;
    raise_torso(&ctx, location).await?;
    ctx.perform(Designator::motion("going").with("pose", pose))
        .await?;
    Ok(None)
}

pub(super) async fn looking(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let target = d
        .get("target")
        .cloned()
        .ok_or_else(|| missing("target", &d))?;
    ctx.perform(Designator::motion("looking").with("target", target))
        .await
}

pub(super) async fn detecting(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let object = d
        .get_designator("object")
        .ok_or_else(|| missing("object", &d))?
        .clone();
    ctx.perform(Designator::motion("detecting").with("object", object))
        .await
}
