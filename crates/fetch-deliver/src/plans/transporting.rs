//! Transporting: search, then fetch and deliver, projected first when the
//! run projects; and the suggestion that projection gives the body.

use prospect_designators::{Designator, Value};
use prospect_plan_core::{Ctx, FailureClass, PlanResult};

use super::{ArmGrasp, missing};
use crate::domain::Agent;
use crate::pose::to_desig;

/// What projection suggests to the body: any of the paper's four
/// parameters. Suggestions are tried first; the plans' own reasoning follows.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Suggestion {
    /// Where to stand to pick up.
    pub pick_base: Option<prospect_designators::Pose>,
    /// Which arm and grasp to pick up with.
    pub arm_grasps: Vec<ArmGrasp>,
    /// Where to stand to place.
    pub place_base: Option<prospect_designators::Pose>,
    /// Where the successful rollouts stood to place, best first, each with
    /// the arm and grasp it held the object with: when reality picked the
    /// object up another way than the chosen rollout, delivering starts
    /// from a place base projected for the grasp it actually holds.
    pub place_bases: Vec<(ArmGrasp, prospect_designators::Pose)>,
    /// Where to place: the chosen rollout's target, tried before the
    /// requested target and the targets near it.
    pub place_target: Option<prospect_designators::Pose>,
    /// The grasp turn of a round object with which the chosen rollout
    /// picked it up: taken with its arm and grasp at its pick base.
    pub grasp_turn: Option<f64>,
}

impl Suggestion {
    /// The place base to try first when the object is held with `arm` and
    /// `grasp`: the best rollout's that held it so; the chosen one's if
    /// no rollout says which grasp it held.
    pub fn place_base_for(&self, arm: &str, grasp: &str) -> Option<prospect_designators::Pose> {
        if self.place_bases.is_empty() {
            return self.place_base;
        }
        self.place_bases
            .iter()
            .find(|(ag, _)| ag.arm == arm && ag.grasp == grasp)
            .map(|(_, p)| *p)
    }
}

impl From<&crate::params::Parameters> for Suggestion {
    fn from(p: &crate::params::Parameters) -> Self {
        Suggestion {
            pick_base: Some(p.pick_base),
            arm_grasps: vec![p.arm_grasp()],
            place_base: Some(p.place_base),
            place_bases: vec![(p.arm_grasp(), p.place_base)],
            place_target: p.place_target,
            grasp_turn: Some(p.grasp_turn),
        }
    }
}

/// `[[arm grasp] ...]`, as `suggested-grasps` holds them.
pub fn grasps_value(pairs: &[ArmGrasp]) -> Value {
    Value::List(
        pairs
            .iter()
            .map(|p| Value::List(vec![Value::symbol(&p.arm), Value::symbol(&p.grasp)]))
            .collect(),
    )
}

/// The body that projection rolls out and reality executes: fetch, then
/// deliver, with `suggestion` given to the designators.
pub async fn fetch_and_deliver(
    ctx: &Ctx<Agent>,
    object: &Designator,
    target: &Designator,
    suggestion: &Suggestion,
) -> PlanResult {
    let mut fetch = Designator::action("fetching").with("object", object.clone());
    if let Some(p) = suggestion.pick_base {
        fetch = fetch.with(
            "robot-location",
            Designator::location()
                .with("reachable-for", "robot")
                .with("object", object.clone())
                .with("suggested-pose", p),
        );
    }
    if !suggestion.arm_grasps.is_empty() {
        let mut pick_up = Designator::action("picking-up")
            .with("suggested-grasps", grasps_value(&suggestion.arm_grasps));
        if let Some(turn) = suggestion.grasp_turn {
            pick_up = pick_up.with("suggested-turn", turn);
        }
        fetch = fetch.with("pick-up-action", pick_up);
    }
    let held = ctx.perform(fetch).await?;
    let held = held
        .and_then(|v| v.as_designator().cloned())
        .ok_or_else(|| missing("held object", object))?;
    ctx.with(|a| a.held.push(held.clone()));
    let (arm, grasp) = (
        held.get_symbol("arm").unwrap_or_default().to_owned(),
        held.get_symbol("grasp").unwrap_or_default().to_owned(),
    );
    // The chosen rollout's target comes first when it is not the requested
    // one (which the target's own stream tries first anyway).
    let target = match suggestion.place_target {
        Some(p) if target.get_pose("target-pose") != Some(&p) => {
            target.clone().with("suggested-pose", p)
        }
        _ => target.clone(),
    };
    let mut deliver = Designator::action("delivering")
        .with("object", held)
        .with("target", target);
    // A re-projection while fetching may have chosen a new place base.
    let place_base = ctx
        .with(|a| a.pending_place_base.take())
        .or_else(|| suggestion.place_base_for(&arm, &grasp));
    if let Some(p) = place_base {
        deliver = deliver.with(
            "robot-location",
            Designator::location()
                .with("reachable-for", "robot")
                .with("suggested-pose", p),
        );
    }
    let delivered = ctx.perform(deliver).await;
    if delivered.is_ok() {
        let name = object.get_symbol("name");
        ctx.with(|a| a.held.retain(|h| h.get_symbol("name") != name));
    }
    delivered
}

/// Transporting: search the object, then fetch and deliver it, projected
/// first when the run projects (`with_projected_task_tree`).
pub(super) async fn transporting(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let object = d
        .get_designator("object")
        .ok_or_else(|| missing("object", &d))?
        .clone();
    let search = d
        .get_designator("search-location")
        .ok_or_else(|| missing("search-location", &d))?
        .clone();
    let target = d
        .get_designator("target")
        .ok_or_else(|| missing("target", &d))?
        .clone();
    let found = ctx
        .perform(
            Designator::action("searching")
                .with("object", object.clone())
                .with("location", search),
        )
        .await?;
    let found = found
        .and_then(|v| v.as_designator().cloned())
        .unwrap_or(object);
    let result = if ctx.with(|a| a.projection.is_some()) {
        crate::projected::with_projected_task_tree(&ctx, &found, &target).await
    } else {
        fetch_and_deliver(&ctx, &found, &target, &Suggestion::default()).await
    };
    if let Err(f) = &result
        && f.is_a(FailureClass::ObjectUndeliverable)
    {
        put_down(&ctx, &found).await;
    }
    result
}

/// After a failed delivery: if the robot still holds `object`, puts it down
/// where it was found or on the nearest support surface, so that the next
/// transports have the hand free. Whether that worked is in the task tree
/// (a `putting-down` task); the transport fails either way.
async fn put_down(ctx: &Ctx<Agent>, object: &Designator) {
    let name = object.get_symbol("name");
    let held = ctx.with(|a| {
        let belief = a.pm.belief();
        let in_hand = name
            .and_then(|n| belief.statics().object_index(n).ok())
            .and_then(|i| belief.state().objects.get(i))
            .is_some_and(|o| o.attached.is_some());
        let held = a
            .held
            .iter()
            .find(|h| h.get_symbol("name") == name)
            .cloned();
        held.filter(|_| in_hand)
    });
    let Some(held) = held else { return };
    let mut put = Designator::action("putting-down").with("object", held);
    if let Some(p) = object.get_pose("pose") {
        put = put.with("found-at", *p);
    }
    if ctx.perform(put).await.is_ok() {
        ctx.with(|a| a.held.retain(|h| h.get_symbol("name") != name));
    }
}

/// What projecting the transport of `object` in `scene` starts from, as
/// `prospect project` does: the object designator with the pose the scene's
/// initial belief gives it (projection without perception noise), and the
/// target location designator.
pub fn projection_inputs(
    scene: &crate::scene::Scene,
    object: &str,
) -> Result<(Designator, Designator), crate::error::FetchDeliverError> {
    let transport = scene.transport(object)?;
    let o = scene.object(object)?;
    let pose = to_desig(&scene.initial.object_pose(object)?);
    let d = transport_designator(transport, &o.object_type);
    let part = |key: &str| {
        d.get_designator(key).cloned().ok_or_else(|| {
            crate::error::FetchDeliverError::Invalid(format!(
                "the transport designator of \"{object}\" has no {key}"
            ))
        })
    };
    Ok((part("object")?.with("pose", pose), part("target")?))
}

/// The designator of the transport of `object` in a scene.
pub fn transport_designator(t: &crate::scene::Transport, object_type: &str) -> Designator {
    Designator::action("transporting")
        .with(
            "object",
            Designator::object(object_type).with("name", t.object.as_str()),
        )
        .with(
            "search-location",
            Designator::location().with("on", t.search_surface.as_str()),
        )
        .with(
            "target",
            Designator::location()
                .with("on", t.target_surface.as_str())
                .with("target-pose", to_desig(&t.target)),
        )
}
