//! The context handle a plan gets: perform sub-tasks, read and change the
//! run's state, resolve designators, wait on the simulated clock.

use std::cell::RefCell;
use std::future::Future;
use std::rc::Rc;
use std::sync::Arc;
use std::time::Duration;

use prospect_designators::{Designator, Resolver};

use crate::clock::{Clock, Sleep, YieldNow};
use crate::{
    Failure, FailureClass, FailureClasses, NodeId, PlanError, PlanResult, Plans, Program,
    RetryCounter, TaskPath, TaskTree, TaskTreeBuilder, Timestamp,
};

/// Everything one run owns. Lives on the run's thread only.
pub(crate) struct RunShared<S> {
    pub(crate) state: RefCell<S>,
    pub(crate) resolver: RefCell<Resolver<S>>,
    pub(crate) plans: Arc<Plans<S>>,
    pub(crate) failure_classes: Arc<FailureClasses>,
    pub(crate) tree: RefCell<TaskTreeBuilder>,
    pub(crate) clock: Rc<Clock>,
    pub(crate) error: RefCell<Option<PlanError>>,
}

/// The handle through which a plan reaches its run: a cheap clone
/// (reference-counted) that also knows which task it runs in.
///
/// A run is single-threaded, so the handle is `!Send`; the *run as a whole*
/// (its [`Program`](crate::Program), state and designator) is what moves to
/// a worker thread. The run's state `S` — for the domain, the world fork
/// and the seeded RNG — is reached with [`with`](Self::with), which lends
/// `&mut S` for the length of a closure. The closure cannot await, so no
/// borrow of the state is ever held across a suspension point; do not call
/// `with` from inside another `with` on the same run (that would borrow the
/// state twice and panic).
///
/// ```
/// use prospect_designators::{Designator, Value};
/// use prospect_plan_core::{Ctx, Failure, FailureClass, PlanResult, Plans, Program};
/// use std::time::Duration;
///
/// /// The run's state: a stand-in for the world fork.
/// #[derive(Default)]
/// struct World { base_x: f64, moves: u32 }
///
/// /// A process-module stand-in: moves the base, takes 2 s of simulated time.
/// async fn go(ctx: Ctx<World>, d: Designator) -> PlanResult {
///     let x = d.get_number("x").unwrap_or(0.0);
///     if x > 10.0 {
///         return Err(Failure::new(FailureClass::NavigationPoseUnreachable, "too far"));
///     }
///     ctx.sleep(Duration::from_secs(2)).await;
///     ctx.with(|w| { w.base_x = x; w.moves += 1; });
///     Ok(None)
/// }
///
/// /// A two-level plan: patrol performs two motions in sequence.
/// async fn patrol(ctx: Ctx<World>, _d: Designator) -> PlanResult {
///     ctx.perform(Designator::motion("going").with("x", 1.0)).await?;
///     ctx.perform(Designator::motion("going").with("x", 3.0)).await?;
///     Ok(Some(Value::from(ctx.with(|w| w.base_x))))
/// }
///
/// let mut plans = Plans::default();
/// plans.register_action("patrolling", patrol);
/// plans.register_motion("going", go);
/// let program = Program::new(plans, Default::default());
/// let report = program.perform(World::default(), Designator::action("patrolling")).unwrap();
/// assert_eq!(report.outcome, Ok(Some(Value::Number(3.0))));
/// assert_eq!(report.state.moves, 2);
/// assert_eq!(report.end.sim.as_secs_f64(), 4.0);
/// let paths: Vec<_> = report.tree.nodes().iter().map(|n| n.path.to_string()).collect();
/// assert_eq!(paths, ["/", "patrolling", "patrolling/going", "patrolling/going#2"]);
/// ```
pub struct Ctx<S> {
    pub(crate) run: Rc<RunShared<S>>,
    pub(crate) task: NodeId,
}

impl<S> Clone for Ctx<S> {
    fn clone(&self) -> Self {
        Ctx {
            run: self.run.clone(),
            task: self.task,
        }
    }
}

impl<S> std::fmt::Debug for Ctx<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Ctx").field("task", &self.task).finish()
    }
}

/// Marks its task evaporated if the task's future is dropped unfinished.
struct TaskGuard<S> {
    run: Rc<RunShared<S>>,
    id: NodeId,
    done: bool,
}

impl<S> Drop for TaskGuard<S> {
    fn drop(&mut self) {
        if !self.done
            && let Ok(mut tree) = self.run.tree.try_borrow_mut()
        {
            tree.evaporate(self.id, self.run.clock.now());
        }
    }
}

impl<S: 'static> Ctx<S> {
    /// Lends the run's state to `f`.
    pub fn with<R>(&self, f: impl FnOnce(&mut S) -> R) -> R {
        f(&mut self.run.state.borrow_mut())
    }

    /// The program this run executes (its plans and rules), e.g. to
    /// project a segment of the plan in runs of its own (the paper's
    /// `with-projected-task-tree`): each projection is a separate
    /// [`Program::run`](crate::Program::run) on a fork of the state, on
    /// this or another thread.
    pub fn program(&self) -> Program<S> {
        Program::from_shared(
            self.run.plans.clone(),
            self.run.resolver.borrow().rules().clone(),
            self.run.failure_classes.clone(),
        )
    }

    /// A copy of the task tree as recorded so far (tasks still running
    /// show as running).
    pub fn tree_snapshot(&self) -> TaskTree {
        self.run.tree.borrow().snapshot()
    }

    /// The task this handle runs in.
    pub fn task_id(&self) -> NodeId {
        self.task
    }

    /// The path of the task this handle runs in.
    pub fn task_path(&self) -> TaskPath {
        self.run
            .tree
            .borrow()
            .node(self.task)
            .map(|n| n.path.clone())
            .unwrap_or_default()
    }

    /// The current time (simulated and wall).
    pub fn now(&self) -> Timestamp {
        self.run.clock.now()
    }

    /// Waits `duration` of simulated time. Process modules call this to
    /// say how long a motion takes; parallel branches wait concurrently.
    pub fn sleep(&self, duration: Duration) -> Sleep {
        Sleep::new(self.run.clock.clone(), duration)
    }

    /// Lets the other branches of a `par`/`pursue` run once, without
    /// advancing the clock.
    pub fn yield_now(&self) -> YieldNow {
        YieldNow::default()
    }

    /// Records an authoring mistake; the run will end with it as its
    /// error. Returns the unrecoverable failure that carries it out.
    pub fn authoring_error(&self, error: PlanError) -> Failure {
        let message = error.to_string();
        let mut slot = self.run.error.borrow_mut();
        if slot.is_none() {
            *slot = Some(error);
        }
        Failure::new(FailureClass::AuthoringError, message)
    }

    /// The current grounding of `desig` (CRAM's `reference`): `desig`
    /// itself if it is a grounding, else its first solution. No solution is
    /// a [`DesignatorReferenceFailure`](FailureClass::DesignatorReferenceFailure);
    /// no applicable rule is an authoring error.
    pub fn reference(&self, desig: &Designator) -> Result<Designator, Failure> {
        let r = {
            let mut state = self.run.state.borrow_mut();
            self.run.resolver.borrow_mut().reference(desig, &mut state)
        };
        match r {
            Ok(Some(d)) => Ok(d),
            Ok(None) => Err(Failure::new(
                FailureClass::DesignatorReferenceFailure,
                format!("no solution for {desig}"),
            )),
            Err(e) => Err(self.authoring_error(e.into())),
        }
    }

    /// The grounding after `desig` (CRAM's `next-solution`), or `Ok(None)`
    /// when the rules have no more.
    pub fn next_solution(&self, desig: &Designator) -> Result<Option<Designator>, Failure> {
        let r = {
            let mut state = self.run.state.borrow_mut();
            self.run
                .resolver
                .borrow_mut()
                .next_solution(desig, &mut state)
        };
        r.map_err(|e| self.authoring_error(e.into()))
    }

    /// A failure handler's retry with the next solution (CRAM's
    /// `(cpl:do-retry counter (setf d (next-solution d)) (cpl:retry))`):
    /// takes a retry from `retries` and moves `desig` to its next
    /// grounding. `true` when both worked: the handler then returns
    /// [`Recovery::Retry`](crate::Recovery::Retry). `false`, leaving `desig`
    /// as it was, when no retry is left or the rules have no more solutions
    /// (a retry taken then stays taken): the handler gives up. A rule
    /// that errs is recorded as the run's authoring error, as with
    /// [`next_solution`](Self::next_solution).
    ///
    /// ```
    /// use prospect_designators::{Designator, Kind, Rules, Solutions};
    /// use prospect_plan_core::{Ctx, PlanResult, Plans, Program, RetryCounter};
    ///
    /// async fn counting(ctx: Ctx<()>, _d: Designator) -> PlanResult {
    ///     let mut loc = ctx.reference(&Designator::location())?;
    ///     let mut retries = RetryCounter::new(5);
    ///     let mut seen = vec![loc.get_number("x")];
    ///     while ctx.retry_with_next_solution(&mut loc, &mut retries) {
    ///         seen.push(loc.get_number("x"));
    ///     }
    ///     // Three solutions: the first, then two retries; the third retry
    ///     // found none.
    ///     assert_eq!(seen, [Some(1.0), Some(2.0), Some(3.0)]);
    ///     assert_eq!(retries.used(), 3);
    ///     Ok(None)
    /// }
    ///
    /// let mut plans = Plans::default();
    /// plans.register_action("counting", counting);
    /// let mut rules: Rules<()> = Rules::default();
    /// rules.register_any(Kind::Location, |d: &Designator, _: &mut ()| {
    ///     let d = d.clone();
    ///     Solutions::from_iter((1..=3).map(move |x| d.clone().with("x", f64::from(x))))
    /// });
    /// let report = Program::new(plans, rules)
    ///     .perform((), Designator::action("counting"))
    ///     .unwrap();
    /// assert!(report.outcome.is_ok());
    /// ```
    pub fn retry_with_next_solution(
        &self,
        desig: &mut Designator,
        retries: &mut RetryCounter,
    ) -> bool {
        if !retries.take() {
            return false;
        }
        match self.next_solution(desig) {
            Ok(Some(next)) => {
                *desig = next;
                true
            }
            Ok(None) | Err(_) => false,
        }
    }

    /// Performs `desig` as a child task of this one: creates the task,
    /// grounds `desig` with the reasoning rules if any apply (recording the
    /// grounding), and runs the plan registered for its kind and type with
    /// it. The task succeeds or fails with the plan, or evaporates if this
    /// future is dropped first.
    ///
    /// Nothing happens until the returned future is first polled, so
    /// `perform` futures can be built ahead and handed to `par`, `pursue`,
    /// `try_in_order`, ...
    pub fn perform(&self, desig: Designator) -> impl Future<Output = PlanResult> + 'static {
        let ctx = self.clone();
        async move { ctx.perform_now(desig).await }
    }

    async fn perform_now(self, desig: Designator) -> PlanResult {
        let run = &self.run;
        let Some((plan_name, plan)) = run.plans.get(&desig) else {
            return Err(self.authoring_error(PlanError::NoPlan {
                kind: desig.kind(),
                type_name: desig.type_name().map(str::to_owned),
            }));
        };
        let kind = desig.kind();
        let now = run.clock.now();
        let id = {
            let mut tree = run.tree.borrow_mut();
            let name = desig.type_name().unwrap_or(kind.as_str());
            let id = tree.create(
                self.task,
                name,
                Some(kind),
                plan_name,
                Some(desig.clone()),
                now,
            );
            tree.start(id, now);
            id
        };
        let mut guard = TaskGuard {
            run: run.clone(),
            id,
            done: false,
        };
        let grounded = if run.resolver.borrow().rules().has_rule(&desig) {
            match self.reference(&desig) {
                Ok(g) => {
                    run.tree.borrow_mut().set_grounded(id, g.clone());
                    g
                }
                Err(f) => {
                    guard.done = true;
                    return Err(run.tree.borrow_mut().fail(id, f, run.clock.now()));
                }
            }
        } else {
            desig
        };
        let child = Ctx {
            run: run.clone(),
            task: id,
        };
        let fut = plan.start(child, grounded);
        let out = fut.await;
        guard.done = true;
        let mut tree = run.tree.borrow_mut();
        match out {
            Ok(v) => {
                tree.succeed(id, v.clone(), run.clock.now());
                Ok(v)
            }
            Err(f) => Err(tree.fail(id, f, run.clock.now())),
        }
    }

    /// Runs `body` as a named child task that performs no designator (a
    /// segment of a plan worth its own node, e.g. a projection segment).
    pub fn task<T, F, Fut>(
        &self,
        name: &str,
        body: F,
    ) -> impl Future<Output = Result<T, Failure>> + 'static
    where
        F: FnOnce(Ctx<S>) -> Fut + 'static,
        Fut: Future<Output = Result<T, Failure>> + 'static,
        T: 'static,
    {
        let ctx = self.clone();
        let name = name.to_owned();
        async move {
            let run = &ctx.run;
            let now = run.clock.now();
            let id = {
                let mut tree = run.tree.borrow_mut();
                let id = tree.create(ctx.task, &name, None, &name, None, now);
                tree.start(id, now);
                id
            };
            let mut guard = TaskGuard {
                run: run.clone(),
                id,
                done: false,
            };
            let out = body(Ctx {
                run: run.clone(),
                task: id,
            })
            .await;
            guard.done = true;
            let mut tree = run.tree.borrow_mut();
            match out {
                Ok(v) => {
                    tree.succeed(id, None, run.clock.now());
                    Ok(v)
                }
                Err(f) => Err(tree.fail(id, f, run.clock.now())),
            }
        }
    }
}
