//! The plans: searching, fetching, delivering and transporting with the
//! structure of the paper and CRAM's failure handling, over motions that the
//! process modules carry out. Control flow lives here; every decision (where
//! to stand, which arm, which grasp, which key poses) comes from the
//! reasoning rules in [`crate::rules`] through designator groundings.
//!
//! Task tree of one transport (without retries):
//! ```text
//! transporting
//! ├── searching ── navigating (parking-arms, going) · looking · detecting
//! ├── fetching
//! │   ├── navigating ── parking-arms · going
//! │   ├── looking · detecting            (re-perceive before grasping)
//! │   └── picking-up
//! │       ├── looking ∥ opening-gripper
//! │       ├── reaching (moving-tcp) · gripping · lifting (moving-tcp)
//! └── delivering
//!     ├── navigating ── parking-arms · going
//!     └── placing ── reaching (moving-tcp) · releasing · retracting (moving-tcp)
//! ```

use std::time::Duration;

use prospect_designators::{Designator, Rules, Value};
use prospect_plan_core::{
    Ctx, Failure, FailureClass, PlanResult, Plans, Program, Recovery, RetryCounter, par,
    with_failure_handling,
};

use crate::domain::Agent;
use crate::pose::{base_of, from_desig, to_desig};
use crate::process_module::ProcessModules;
use crate::rules::pose_of;
/// An arm and a grasp: how the robot holds an object.
#[derive(Debug, Clone, PartialEq, Eq, Hash, serde::Serialize)]
pub struct ArmGrasp {
    /// The arm.
    pub arm: String,
    /// The grasp.
    pub grasp: String,
}

/// For how many base locations fetching keeps to the suggested arms and
/// grasps before it considers every combination again.
pub const SUGGESTION_BASE_LOCATIONS: u32 = 8;

/// The program of the domain: its plans and reasoning rules.
pub fn program() -> Program<Agent> {
    let mut plans = Plans::default();
    plans.register_motion("going", going);
    plans.register_motion("parking-arms", parking_arms);
    plans.register_motion("looking", looking_motion);
    plans.register_motion("detecting", detecting_motion);
    plans.register_motion("moving-tcp", moving_tcp);
    plans.register_motion("opening-gripper", opening_gripper);
    plans.register_motion("moving-torso", moving_torso);
    plans.register_motion("gripping", gripping);
    plans.register_motion("releasing", releasing);
    plans.register_action("reaching", arm_motion);
    plans.register_action("lifting", arm_motion);
    plans.register_action("retracting", arm_motion);
    plans.register_action("navigating", navigating);
    plans.register_action("looking", looking);
    plans.register_action("detecting", detecting);
    plans.register_action("searching", searching);
    plans.register_action("picking-up", picking_up);
    plans.register_action("placing", placing);
    plans.register_action("fetching", fetching);
    plans.register_action("delivering", delivering);
    plans.register_action("transporting", transporting);
    let mut rules = Rules::default();
    crate::rules::register(&mut rules);
    Program::new(plans, rules)
}

fn missing(what: &str, d: &Designator) -> Failure {
    Failure::new(
        FailureClass::DesignatorReferenceFailure,
        format!("{what} missing in {d}"),
    )
}

/// Runs one process-module call and waits the simulated time it takes.
async fn act(
    ctx: &Ctx<Agent>,
    f: impl FnOnce(&mut dyn ProcessModules) -> Result<Duration, Failure>,
) -> Result<(), Failure> {
    let took = ctx.with(|a| f(a.pm.as_mut()))?;
    ctx.sleep(took).await;
    Ok(())
}

fn poses_of(d: &Designator, key: &str) -> Result<Vec<nalgebra::Isometry3<f64>>, Failure> {
    let list = d
        .get(key)
        .and_then(Value::as_list)
        .ok_or_else(|| missing(key, d))?;
    list.iter()
        .map(|v| v.as_pose().map(from_desig).ok_or_else(|| missing(key, d)))
        .collect()
}

fn object_name(d: &Designator) -> Result<String, Failure> {
    d.get_designator("object")
        .and_then(|o| o.get_symbol("name"))
        .map(str::to_owned)
        .ok_or_else(|| missing("object name", d))
}

// ------------------------------------------------------------------ motions

async fn going(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let goal = d
        .get_pose("pose")
        .map(base_of)
        .ok_or_else(|| missing("pose", &d))?;
    act(&ctx, |pm| pm.navigate(goal)).await?;
    Ok(None)
}

async fn parking_arms(ctx: Ctx<Agent>, _d: Designator) -> PlanResult {
    act(&ctx, |pm| pm.park_arms()).await?;
    Ok(None)
}

async fn looking_motion(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let p = pose_of(&d, "target").ok_or_else(|| missing("target", &d))?;
    let point = nalgebra::Point3::new(p.position[0], p.position[1], p.position[2]);
    act(&ctx, |pm| pm.look_at(point)).await?;
    Ok(None)
}

async fn detecting_motion(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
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

async fn moving_tcp(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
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
async fn raise_torso(ctx: &Ctx<Agent>, d: &Designator) -> Result<(), Failure> {
    if let Some(h) = d.get_number("torso-height") {
        ctx.perform(Designator::motion("moving-torso").with("height", h))
            .await?;
    }
    Ok(())
}

async fn moving_torso(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let height = d
        .get_number("height")
        .ok_or_else(|| missing("height", &d))?;
    act(&ctx, |pm| pm.move_torso(height)).await?;
    Ok(None)
}

async fn opening_gripper(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let arm = d
        .get_symbol("arm")
        .ok_or_else(|| missing("arm", &d))?
        .to_owned();
    let opening = d.get_number("opening").unwrap_or(0.09);
    act(&ctx, |pm| pm.set_gripper(&arm, opening)).await?;
    Ok(None)
}

async fn gripping(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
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

async fn releasing(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let arm = d
        .get_symbol("arm")
        .ok_or_else(|| missing("arm", &d))?
        .to_owned();
    act(&ctx, |pm| pm.release(&arm)).await?;
    Ok(None)
}

// ------------------------------------------------------------------ actions

/// Reaching, lifting, retracting: an arm motion through key poses.
async fn arm_motion(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let motion = d
        .get_designator("motion")
        .ok_or_else(|| missing("motion", &d))?
        .clone();
    ctx.perform(motion).await
}

/// Parks the arms, then drives to the grounded location.
async fn navigating(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let location = d
        .get_designator("location")
        .ok_or_else(|| missing("location", &d))?;
    let pose = *location
        .get_pose("pose")
        .ok_or_else(|| missing("location pose", &d))?;
    ctx.perform(Designator::motion("parking-arms")).await?;
    ctx.perform(Designator::motion("going").with("pose", pose))
        .await?;
    Ok(None)
}

async fn looking(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let target = d
        .get("target")
        .cloned()
        .ok_or_else(|| missing("target", &d))?;
    ctx.perform(Designator::motion("looking").with("target", target))
        .await
}

async fn detecting(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let object = d
        .get_designator("object")
        .ok_or_else(|| missing("object", &d))?
        .clone();
    ctx.perform(Designator::motion("detecting").with("object", object))
        .await
}

/// Looks at points of the search surface from places that see them until
/// the object is detected; `object-nowhere-to-be-found` when every point
/// failed. Returns the object designator with the perceived pose.
async fn searching(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let object = d
        .get_designator("object")
        .ok_or_else(|| missing("object", &d))?
        .clone();
    let location = d
        .get_designator("location")
        .ok_or_else(|| missing("location", &d))?
        .clone();
    let mut point = ctx.reference(&location).map_err(|f| {
        f.escalate(
            FailureClass::ObjectNowhereToBeFound,
            "search surface has no point",
        )
    })?;
    let mut retries = RetryCounter::new(ctx.with(|a| a.domain.retries.search_poses));
    with_failure_handling(
        &mut point,
        async |point: &mut Designator| {
            let p = point
                .get_pose("pose")
                .copied()
                .ok_or_else(|| missing("pose", point))?;
            let view = ctx.reference(
                &Designator::location()
                    .with("visible-for", "robot")
                    .with("point", p),
            )?;
            ctx.perform(Designator::action("navigating").with("location", view))
                .await?;
            ctx.perform(Designator::action("looking").with("target", p))
                .await?;
            ctx.perform(Designator::action("detecting").with("object", object.clone()))
                .await
        },
        async |point: &mut Designator, f: Failure| {
            if (f.is_a(FailureClass::Perception)
                || f.is_a(FailureClass::Navigation)
                || f.is_a(FailureClass::DesignatorReferenceFailure))
                && ctx.retry_with_next_solution(point, &mut retries)
            {
                return Recovery::Retry;
            }
            Recovery::Fail(f.escalate(FailureClass::ObjectNowhereToBeFound, "searched every point"))
        },
    )
    .await
}

/// Looks at the object while opening the gripper, reaches, grips, lifts.
async fn picking_up(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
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
            .with("grasp", d.get_symbol("grasp").unwrap_or("front")),
    )))
}

/// Reaches the target with the held object, releases it, retracts.
async fn placing(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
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
            .with("motion", tcp(reach)),
    )
    .await?;
    ctx.perform(Designator::motion("releasing").with("arm", arm.as_str()))
        .await?;
    ctx.perform(
        Designator::action("retracting")
            .with("arm", arm.as_str())
            .with("motion", tcp(retreat)),
    )
    .await?;
    Ok(None)
}

/// Fetching: stand at a base location, re-perceive the object, pick it up;
/// on failure another arm or grasp, then another base location (CRAM's
/// relocation); `object-unfetchable` when the budget is spent. Returns the
/// held object's designator (with the arm and grasp used).
///
/// Every attempt (one base location, [`fetch_attempt`]) goes on from where
/// the one before it left the robot, in projection as in reality, and
/// draws from the run's one random stream.
async fn fetching(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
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
async fn fetch_attempt(
    ctx: &Ctx<Agent>,
    object: &Designator,
    pick_up: &Designator,
    attempt: u32,
    loc: Designator,
) -> PlanResult {
    let retries = ctx.with(|a| a.domain.retries.clone());
    // Suggested arms and grasps hold for the first few base locations;
    // after that the plan reasons on its own.
    let mut pick_up = if attempt < SUGGESTION_BASE_LOCATIONS {
        pick_up.clone()
    } else {
        pick_up.clone().without("suggested-grasps")
    };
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
                    .with("grasp", action.get_symbol("grasp").unwrap_or("front"));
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

/// Delivering: for the target (then nearby targets), stand at a base
/// location and place the object; relocate on failure (nested recovery as in
/// the paper); `object-undeliverable` when every target failed.
async fn delivering(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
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
            let location = match &given_location {
                Some(l) => l.clone().with("target-pose", pose),
                None => Designator::location()
                    .with("reachable-for", "robot")
                    .with("target-pose", pose),
            };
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

impl From<&crate::projected::Parameters> for Suggestion {
    fn from(p: &crate::projected::Parameters) -> Self {
        Suggestion {
            pick_base: Some(p.pick_base),
            arm_grasps: vec![p.arm_grasp()],
            place_base: Some(p.place_base),
            place_bases: vec![(p.arm_grasp(), p.place_base)],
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
        fetch = fetch.with(
            "pick-up-action",
            Designator::action("picking-up")
                .with("suggested-grasps", grasps_value(&suggestion.arm_grasps)),
        );
    }
    let held = ctx.perform(fetch).await?;
    let held = held
        .and_then(|v| v.as_designator().cloned())
        .ok_or_else(|| missing("held object", object))?;
    let (arm, grasp) = (
        held.get_symbol("arm").unwrap_or_default().to_owned(),
        held.get_symbol("grasp").unwrap_or_default().to_owned(),
    );
    let mut deliver = Designator::action("delivering")
        .with("object", held)
        .with("target", target.clone());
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
    ctx.perform(deliver).await
}

/// Transporting: search the object, then fetch and deliver it, projected
/// first when the run projects (`with_projected_task_tree`).
async fn transporting(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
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
    if ctx.with(|a| a.projection.is_some()) {
        crate::projected::with_projected_task_tree(&ctx, &found, &target).await
    } else {
        fetch_and_deliver(&ctx, &found, &target, &Suggestion::default()).await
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
