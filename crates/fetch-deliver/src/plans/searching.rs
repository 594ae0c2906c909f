//! Searching: look at the search surface from places that see it until
//! the object is detected.

use prospect_designators::Designator;
use prospect_plan_core::{
    Ctx, Failure, FailureClass, PlanResult, Recovery, RetryCounter, with_failure_handling,
};

use super::missing;
use crate::domain::Agent;

/// Looks at points of the search surface from places that see them until
/// the object is detected; `object-nowhere-to-be-found` when every point
/// failed. Returns the object designator with the perceived pose.
pub(super) async fn searching(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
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
