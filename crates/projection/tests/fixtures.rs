//! A small domain for the tests: a robot that must stand at a base x at
//! or beyond an obstacle to fetch. The location rule samples x from the
//! rollout's seed; fetching relocates on navigation failures.

use std::time::Duration;

use prospect_designators::{Designator, Kind, Rules, Solutions};
use prospect_plan_core::{
    Ctx, Failure, FailureClass, PlanResult, Plans, Program, Recovery, RetryCounter, Status,
    TaskTree, with_failure_handling,
};
use prospect_projection::{ProjectionRecord, Rollout, RolloutId};

/// A run's state: base x below `blocked_below` collides; `seed` orders the
/// sampled locations; `relocations` is fetching's retry budget.
#[derive(Debug, Clone)]
pub struct Fork {
    pub blocked_below: f64,
    pub seed: u64,
    pub relocations: u32,
    /// The navigating plan panics (a bug in a process module).
    pub panic_in_plan: bool,
}

impl Fork {
    /// A fork of `belief` for rollout `id`.
    pub fn for_rollout(belief: &Fork, id: RolloutId) -> Fork {
        Fork {
            seed: id.seed,
            ..belief.clone()
        }
    }
}

/// Eight base locations x = 0..8, starting at `seed % 8`.
pub const LOCATIONS: u64 = 8;

async fn navigating(ctx: Ctx<Fork>, d: Designator) -> PlanResult {
    let x = d
        .get_designator("location")
        .and_then(|l| l.get_number("x"))
        .unwrap_or(-1.0);
    ctx.sleep(Duration::from_secs(1)).await;
    let (blocked, panics) = ctx.with(|f| (f.blocked_below, f.panic_in_plan));
    if panics {
        panic!("navigating: a bug at x = {x}");
    }
    if x < blocked {
        return Err(Failure::new(
            FailureClass::NavigationGoalInCollision,
            format!("x = {x} is blocked"),
        ));
    }
    Ok(None)
}

async fn fetching(ctx: Ctx<Fork>, d: Designator) -> PlanResult {
    let mut retries = RetryCounter::new(ctx.with(|f| f.relocations));
    let given = d
        .get_designator("robot-location")
        .cloned()
        .unwrap_or_else(Designator::location);
    let mut loc = ctx.reference(&given)?;
    with_failure_handling(
        &mut loc,
        async |loc: &mut Designator| {
            ctx.perform(Designator::action("navigating").with("location", loc.clone()))
                .await
        },
        async |loc: &mut Designator, f: Failure| {
            if ctx.retry_with_next_solution(loc, &mut retries) {
                Recovery::Retry
            } else {
                Recovery::Fail(f.escalate(FailureClass::ObjectUnfetchable, "no location worked"))
            }
        },
    )
    .await
}

/// Does nothing; a reader in the tests panics when it sees it.
async fn marking(_ctx: Ctx<Fork>, _d: Designator) -> PlanResult {
    Ok(None)
}

/// The plans: navigating, fetching and marking.
pub fn plans() -> Plans<Fork> {
    let mut plans = Plans::default();
    plans.register_action("navigating", navigating);
    plans.register_action("fetching", fetching);
    plans.register_action("marking", marking);
    plans
}

/// The location rule: eight x from the seed, a bound x kept.
pub fn rules() -> Rules<Fork> {
    let mut rules: Rules<Fork> = Rules::default();
    rules.register_any(Kind::Location, |d: &Designator, f: &mut Fork| {
        let d = d.clone();
        if d.get_number("x").is_some() {
            return Solutions::once(d);
        }
        let seed = f.seed;
        Solutions::from_iter(
            (0..LOCATIONS).map(move |i| d.clone().with("x", ((i + seed) % LOCATIONS) as f64)),
        )
    });
    rules
}

/// The program of [`plans`] and [`rules`].
pub fn program() -> Program<Fork> {
    Program::new(plans(), rules())
}

/// The segment: fetching, with the location bound to `x` if given.
pub fn fetch_designator(x: Option<f64>) -> Designator {
    let loc = match x {
        Some(x) => Designator::location().with("x", x),
        None => Designator::location(),
    };
    Designator::action("fetching").with("robot-location", loc)
}

/// The segment of most tests: fetching, nothing bound.
pub async fn fetch(ctx: Ctx<Fork>, _id: RolloutId) -> PlanResult {
    ctx.perform(fetch_designator(None)).await
}

/// The reader: the x of the last successful navigation.
pub fn read_x(tree: &TaskTree) -> Option<f64> {
    tree.nodes()
        .iter()
        .rfind(|n| n.name == "navigating" && n.status == Status::Succeeded)?
        .designator()?
        .get_designator("location")?
        .get_number("x")
}

/// The cost: the base x (nearer is cheaper).
pub fn cost_x(r: &Rollout<f64>) -> f64 {
    r.parameters.unwrap_or(f64::INFINITY)
}

/// What must not depend on threads or timing: every rollout's result and
/// the choice.
pub type Decisions = (
    Vec<(usize, u64, String, Option<f64>, Option<f64>, u64, usize)>,
    Option<usize>,
    Vec<usize>,
);

pub fn decisions(record: &ProjectionRecord<f64>) -> Decisions {
    (
        record
            .rollouts
            .iter()
            .map(|r| {
                (
                    r.index,
                    r.seed,
                    r.outcome.to_string(),
                    r.parameters,
                    r.cost,
                    r.sim_time.0,
                    r.failures.total,
                )
            })
            .collect(),
        record.chosen,
        record.ranked.clone(),
    )
}

/// A belief where x ≥ 5 is free, with `relocations` retries.
pub fn belief(relocations: u32) -> Fork {
    Fork {
        blocked_below: 5.0,
        seed: 0,
        relocations,
        panic_in_plan: false,
    }
}
