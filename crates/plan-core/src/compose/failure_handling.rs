//! `with_failure_handling` and retry counters, as CRAM's
//! `with-failure-handling`, `with-retry-counters` and `do-retry`.

use crate::Failure;

/// What a failure handler decides.
#[derive(Debug, Clone, PartialEq)]
pub enum Recovery<T> {
    /// Run the body again (usually after changing the shared state, e.g.
    /// to the next solution of a designator).
    Retry,
    /// Recover: the construct returns this value.
    Return(T),
    /// Give up with this failure (the original, or an escalated one).
    Fail(Failure),
}

/// Counts retries down, as CRAM's `with-retry-counters`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RetryCounter {
    remaining: u32,
    used: u32,
}

impl RetryCounter {
    /// A counter allowing `retries` retries.
    pub fn new(retries: u32) -> Self {
        RetryCounter {
            remaining: retries,
            used: 0,
        }
    }

    /// Takes one retry if any is left (CRAM's `do-retry`): `true` means
    /// "retry".
    pub fn take(&mut self) -> bool {
        if self.remaining == 0 {
            return false;
        }
        self.remaining -= 1;
        self.used += 1;
        true
    }

    /// Retries left.
    pub fn remaining(&self) -> u32 {
        self.remaining
    }

    /// Retries taken so far.
    pub fn used(&self) -> u32 {
        self.used
    }
}

/// Runs `body` with `state`; when it fails, asks `handler` (with the same
/// state and the failure) whether to [`Retry`](Recovery::Retry),
/// [`Return`](Recovery::Return) a value or [`Fail`](Recovery::Fail).
///
/// `state` is what the handler changes between attempts and the body reads
/// — typically designators the handler moves to their next solution. It is
/// passed to both so that neither closure has to borrow it from the other.
/// Authoring errors are not handed to the handler.
///
/// ```
/// use prospect_designators::{Designator, Kind, Rules, Solutions};
/// use prospect_plan_core::{
///     Ctx, Failure, FailureClass, PlanResult, Plans, Program, Recovery, RetryCounter,
///     with_failure_handling,
/// };
///
/// async fn navigating(_ctx: Ctx<()>, d: Designator) -> PlanResult {
///     let x = d.get_designator("target").and_then(|t| t.get_number("x")).unwrap_or(0.0);
///     if x < 3.0 {
///         return Err(Failure::new(FailureClass::NavigationGoalInCollision, "table"));
///     }
///     Ok(None)
/// }
///
/// async fn fetching(ctx: Ctx<()>, _d: Designator) -> PlanResult {
///     let mut retries = RetryCounter::new(5);
///     let mut location = ctx.reference(&Designator::location())?;
///     with_failure_handling(
///         &mut location,
///         async |loc: &mut Designator| {
///             ctx.perform(Designator::action("navigating").with("target", loc.clone())).await
///         },
///         async |loc: &mut Designator, f: Failure| {
///             if f.is_a(FailureClass::Navigation) && ctx.retry_with_next_solution(loc, &mut retries) {
///                 return Recovery::Retry;
///             }
///             Recovery::Fail(f.escalate(FailureClass::ObjectUnfetchable, "no base location"))
///         },
///     )
///     .await
/// }
///
/// let mut plans = Plans::default();
/// plans.register_action("navigating", navigating);
/// plans.register_action("fetching", fetching);
/// let mut rules: Rules<()> = Rules::default();
/// rules.register_any(Kind::Location, |d: &Designator, _: &mut ()| {
///     let d = d.clone();
///     Solutions::from_iter((1..=10).map(move |x| d.clone().with("x", f64::from(x))))
/// });
/// let report = Program::new(plans, rules)
///     .perform((), Designator::action("fetching"))
///     .unwrap();
/// assert!(report.outcome.is_ok());
/// let paths: Vec<_> = report.tree.nodes().iter().map(|n| n.path.to_string()).collect();
/// assert_eq!(
///     paths,
///     ["/", "fetching", "fetching/navigating", "fetching/navigating#2", "fetching/navigating#3"]
/// );
/// ```
pub async fn with_failure_handling<St, T>(
    state: &mut St,
    mut body: impl AsyncFnMut(&mut St) -> Result<T, Failure>,
    mut handler: impl AsyncFnMut(&mut St, Failure) -> Recovery<T>,
) -> Result<T, Failure> {
    loop {
        match body(state).await {
            Ok(v) => return Ok(v),
            Err(f) if !f.is_recoverable() => return Err(f),
            Err(f) => match handler(state, f).await {
                Recovery::Retry => {}
                Recovery::Return(v) => return Ok(v),
                Recovery::Fail(f) => return Err(f),
            },
        }
    }
}
