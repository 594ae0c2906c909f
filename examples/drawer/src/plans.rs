//! The plans: opening a drawer (navigate, grasp the handle, pull), its
//! failure handling, and `opening-projected`, which wraps it in
//! `with_projected_task_tree`.

use prospect_designators::Designator;
use prospect_plan_core::{Ctx, Failure, FailureClass, PlanResult, Plans, RetryCounter};
use prospect_projection::{Binding, RolloutId, with_projected_task_tree};

use crate::kitchen::PULL;
use crate::process_modules::{going, moving_tool, parking, pose_of};
use crate::{DRAWER, DrawerParams, DrawerRun};

/// How many other base poses opening tries after the first.
pub const RELOCATIONS: u32 = 6;

/// The plans of the domain, by type: actions `opening-projected`,
/// `opening`, `navigating`, `grasping`, `pulling`; motions `going`,
/// `moving-tool` and `parking` (the process modules).
pub fn plans() -> Plans<DrawerRun> {
    let mut plans = Plans::default();
    plans.register_action("opening-projected", opening_projected);
    plans.register_action("opening", opening);
    plans.register_action("navigating", navigating);
    plans.register_action("grasping", grasping);
    plans.register_action("pulling", pulling);
    plans.register_motion("going", going);
    plans.register_motion("moving-tool", moving_tool);
    plans.register_motion("parking", parking);
    plans
}

/// `(an action (type opening) (drawer D) [(robot-location L)] [(arm A)])`:
/// navigates to a base pose for the drawer, grasps its handle and pulls.
/// A manipulation failure tries the next arm from the same base pose; when
/// the arms are used up, or the base goal collides, the next base pose
/// (at most [`RELOCATIONS`] more), then `object-unreachable`.
async fn opening(ctx: Ctx<DrawerRun>, d: Designator) -> PlanResult {
    let drawer = d.get_symbol("drawer").unwrap_or(DRAWER).to_owned();
    let given = d
        .get_designator("robot-location")
        .cloned()
        .unwrap_or_else(|| Designator::location().with("to-open", drawer.as_str()));
    let mut location = ctx.reference(&given)?;
    let mut relocations = RetryCounter::new(RELOCATIONS);
    loop {
        let failure = match attempt(&ctx, &d, &drawer, &location).await {
            Ok(v) => return Ok(v),
            Err(f) if !f.is_recoverable() => return Err(f),
            Err(f) => f,
        };
        if !ctx.retry_with_next_solution(&mut location, &mut relocations) {
            return Err(failure.escalate(
                FailureClass::ObjectUnreachable,
                format!("{drawer}: no base pose tried worked"),
            ));
        }
    }
}

/// One base pose of [`opening`]: navigate, then grasp and pull with each
/// arm in turn until one works.
async fn attempt(
    ctx: &Ctx<DrawerRun>,
    d: &Designator,
    drawer: &str,
    location: &Designator,
) -> PlanResult {
    ctx.perform(Designator::action("navigating").with("location", location.clone()))
        .await?;
    let mut grasp = Designator::action("grasping").with("drawer", drawer);
    if let Some(arm) = d.get_symbol("arm") {
        grasp = grasp.with("arm", arm);
    }
    let mut grasp = ctx.reference(&grasp)?;
    let mut other_arms = RetryCounter::new(1);
    loop {
        let arm = grasp.get_symbol("arm").unwrap_or_default().to_owned();
        let pulled = async {
            ctx.perform(grasp.clone()).await?;
            ctx.perform(
                Designator::action("pulling")
                    .with("drawer", drawer)
                    .with("arm", arm.as_str()),
            )
            .await
        };
        match pulled.await {
            Err(f)
                if f.is_a(FailureClass::Manipulation)
                    && ctx.retry_with_next_solution(&mut grasp, &mut other_arms) =>
            {
                // Let go and park, so that the next arm starts as it would
                // from this base pose in any run.
                ctx.perform(Designator::motion("parking")).await?;
            }
            done => return done,
        }
    }
}

/// `(an action (type navigating) (location L))`: going to `L`'s pose.
async fn navigating(ctx: Ctx<DrawerRun>, d: Designator) -> PlanResult {
    let pose = d
        .get_designator("location")
        .and_then(|l| l.get_pose("pose"))
        .copied()
        .ok_or_else(|| Failure::new(FailureClass::DesignatorReferenceFailure, "no base pose"))?;
    ctx.perform(Designator::motion("going").with("pose", pose))
        .await
}

/// `(an action (type grasping) (drawer D) (arm A))`: the tool of `A` to
/// the pre-grasp pose, then onto the handle, where the drawer is now.
async fn grasping(ctx: Ctx<DrawerRun>, d: Designator) -> PlanResult {
    let arm = d.get_symbol("arm").unwrap_or_default().to_owned();
    let (pre, at) = ctx.with(|run| {
        let k = &run.kitchen;
        (
            pose_of(&k.pre_grasp(run.stage)),
            pose_of(&k.grasp(run.stage)),
        )
    });
    let tool = |pose, holding: bool| {
        Designator::motion("moving-tool")
            .with("arm", arm.as_str())
            .with("pose", pose)
            .with("holding-drawer", if holding { "true" } else { "false" })
    };
    ctx.perform(tool(pre, false)).await?;
    ctx.perform(tool(at, true)).await
}

/// `(an action (type pulling) (drawer D) (arm A))`: the handle, held by
/// `A`, through the pull's key poses still ahead.
async fn pulling(ctx: Ctx<DrawerRun>, d: Designator) -> PlanResult {
    let arm = d.get_symbol("arm").unwrap_or_default().to_owned();
    let (from, grasps) = ctx.with(|run| {
        let poses: Vec<_> = (0..=PULL.len())
            .map(|k| pose_of(&run.kitchen.grasp(k)))
            .collect();
        (run.stage, poses)
    });
    for (stage, pose) in grasps.into_iter().enumerate().skip(from + 1) {
        ctx.perform(
            Designator::motion("moving-tool")
                .with("arm", arm.as_str())
                .with("pose", pose)
                .with("drawer-stage", stage as f64)
                .with("holding-drawer", "true"),
        )
        .await?;
    }
    Ok(None)
}

/// `(an action (type opening-projected) (drawer D))`: opening, projected
/// first: the rollouts choose the base pose and the arm, the cheapest by
/// [`DrawerParams::cost`] is bound into `opening`'s designators, and the
/// record is kept in [`DrawerRun::projections`].
async fn opening_projected(ctx: Ctx<DrawerRun>, d: Designator) -> PlanResult {
    let drawer = d.get_symbol("drawer").unwrap_or(DRAWER).to_owned();
    let (options, seed, start) = ctx.with(|run| (run.projection.clone(), run.seed, run.start));
    let (result, record) = with_projected_task_tree(
        &ctx,
        &options,
        seed,
        |now: &DrawerRun| {
            let belief = now.fork(0);
            move |id: RolloutId| belief.fork(id.seed)
        },
        move |ctx, binding| opening_bound(ctx, drawer.clone(), binding),
        DrawerParams::from_tree,
        move |rollout| {
            rollout
                .parameters
                .as_ref()
                .map_or(f64::INFINITY, |p| p.cost(start))
        },
    )
    .await;
    ctx.with(|run| run.projections.push(record));
    result
}

/// `opening` with the chosen base pose and arm bound, if any.
async fn opening_bound(
    ctx: Ctx<DrawerRun>,
    drawer: String,
    binding: Binding<DrawerParams>,
) -> PlanResult {
    let mut opening = Designator::action("opening").with("drawer", drawer.as_str());
    if let Some(best) = binding.best() {
        let location = Designator::location()
            .with("to-open", drawer.as_str())
            .with("pose", best.base);
        opening = opening
            .with("robot-location", location)
            .with("arm", best.arm.as_str());
    }
    ctx.perform(opening).await
}
