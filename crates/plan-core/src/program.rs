//! A program (plans + reasoning rules) and the runs it executes.

use std::cell::RefCell;
use std::future::Future;
use std::rc::Rc;
use std::sync::Arc;

use prospect_designators::{Designator, Resolver, Rules};

use crate::clock::Clock;
use crate::ctx::RunShared;
use crate::executor::drive;
use crate::{
    Ctx, Failure, FailureClasses, NodeId, Observer, PlanError, Plans, TaskTree, TaskTreeBuilder,
    Timestamp,
};

/// The plans and reasoning rules of a domain, shared read-only by every
/// run. Cloning shares them. `Send + Sync`: one program serves rollouts on
/// many threads, each run with its own state.
///
/// ```
/// use prospect_designators::{Designator, Kind, Rules, Solutions};
/// use prospect_plan_core::{Ctx, Failure, FailureClass, PlanResult, Plans, Program};
///
/// // The domain's per-run state: the world fork and the seeded RNG.
/// struct Run { grasp_ok: &'static str }
///
/// async fn picking_up(ctx: Ctx<Run>, d: Designator) -> PlanResult {
///     // `d` is grounded: the rule below added the grasp.
///     let grasp = d.get_symbol("grasp").unwrap_or("none");
///     if ctx.with(|s| s.grasp_ok) != grasp {
///         return Err(Failure::new(FailureClass::ManipulationPoseUnreachable, grasp));
///     }
///     Ok(None)
/// }
///
/// let mut plans = Plans::default();
/// plans.register_action("picking-up", picking_up);
/// let mut rules = Rules::default();
/// rules.register(Kind::Action, "picking-up", |d: &Designator, _: &mut Run| {
///     let d = d.clone();
///     Solutions::from_iter(["front", "top"].map(move |g| d.clone().with("grasp", g)))
/// });
/// let program = Program::new(plans, rules);
///
/// // One run per rollout, e.g. on a rayon thread: everything it needs is Send.
/// let report = std::thread::spawn({
///     let program = program.clone();
///     move || program.perform(Run { grasp_ok: "front" }, Designator::action("picking-up"))
/// })
/// .join()
/// .unwrap()
/// .unwrap();
/// assert!(report.outcome.is_ok());
/// let task = report.tree.find(&"picking-up".into()).unwrap();
/// assert_eq!(task.grounded.as_ref().unwrap().get_symbol("grasp"), Some("front"));
/// ```
pub struct Program<S> {
    plans: Arc<Plans<S>>,
    rules: Arc<Rules<S>>,
    failure_classes: Arc<FailureClasses>,
}

impl<S> Clone for Program<S> {
    fn clone(&self) -> Self {
        Program {
            plans: self.plans.clone(),
            rules: self.rules.clone(),
            failure_classes: self.failure_classes.clone(),
        }
    }
}

impl<S> std::fmt::Debug for Program<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Program")
            .field("plans", &self.plans)
            .field("rules", &self.rules)
            .field("failure_classes", &self.failure_classes.domain())
            .finish()
    }
}

/// How to run: the name of the root task and the observer.
pub struct RunConfig {
    /// The name of the root task (its path is empty).
    pub root_name: String,
    /// Told about every status change; `None` costs nothing.
    pub observer: Option<Box<dyn Observer>>,
}

impl Default for RunConfig {
    fn default() -> Self {
        RunConfig {
            root_name: "top-level".to_owned(),
            observer: None,
        }
    }
}

impl std::fmt::Debug for RunConfig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunConfig")
            .field("root_name", &self.root_name)
            .field("observer", &self.observer.is_some())
            .finish()
    }
}

/// What a finished run leaves: the outcome, the task tree, the state as
/// the run left it, and when it ended.
#[derive(Debug, Clone)]
pub struct Report<S, T = Option<prospect_designators::Value>> {
    /// The value of the top-level code, or the failure it ended with.
    pub outcome: Result<T, Failure>,
    /// The task tree of the run.
    pub tree: TaskTree,
    /// The run's state after the run.
    pub state: S,
    /// When the run ended.
    pub end: Timestamp,
}

impl<S: 'static> Program<S> {
    /// A program of `plans` and `rules`, whose failures are of the
    /// paper's classes.
    pub fn new(plans: Plans<S>, rules: Rules<S>) -> Self {
        Program {
            plans: Arc::new(plans),
            rules: Arc::new(rules),
            failure_classes: Arc::default(),
        }
    }

    /// The program with the failure classes its domain adds: what a reader
    /// of its failures' names (a recording, a Python process module) needs
    /// to know besides the paper's classes. Running does not need them: a
    /// failure carries its class.
    ///
    /// ```
    /// use prospect_designators::Rules;
    /// use prospect_plan_core::{DomainClass, FailureClass as F, FailureClasses, Plans, Program};
    /// const PULL_BLOCKED: F =
    ///     F::Domain(&DomainClass::new("drawer-pull-blocked", &[F::ManipulationLowLevel]));
    /// let program: Program<()> = Program::new(Plans::default(), Rules::default())
    ///     .with_failure_classes(FailureClasses::new([PULL_BLOCKED]).unwrap());
    /// assert_eq!(program.failure_classes().from_name("drawer-pull-blocked"), Some(PULL_BLOCKED));
    /// ```
    #[must_use]
    pub fn with_failure_classes(self, classes: FailureClasses) -> Self {
        Program {
            failure_classes: Arc::new(classes),
            ..self
        }
    }

    pub(crate) fn from_shared(
        plans: Arc<Plans<S>>,
        rules: Arc<Rules<S>>,
        failure_classes: Arc<FailureClasses>,
    ) -> Self {
        Program {
            plans,
            rules,
            failure_classes,
        }
    }

    /// The failure classes of the program's domain (the paper's, and those
    /// given to [`with_failure_classes`](Self::with_failure_classes)).
    pub fn failure_classes(&self) -> &FailureClasses {
        &self.failure_classes
    }

    /// The plans.
    pub fn plans(&self) -> &Arc<Plans<S>> {
        &self.plans
    }

    /// The reasoning rules.
    pub fn rules(&self) -> &Arc<Rules<S>> {
        &self.rules
    }

    /// Runs one `perform` of `desig` with `state`, no observer.
    pub fn perform(&self, state: S, desig: Designator) -> Result<Report<S>, PlanError> {
        self.perform_with(state, desig, RunConfig::default())
    }

    /// Runs one `perform` of `desig` with `state` and `config`.
    pub fn perform_with(
        &self,
        state: S,
        desig: Designator,
        config: RunConfig,
    ) -> Result<Report<S>, PlanError> {
        self.run(
            state,
            config,
            move |ctx| async move { ctx.perform(desig).await },
        )
    }

    /// Runs top-level code `body` (which performs designators through its
    /// [`Ctx`]) to completion on this thread, with a fresh resolver, clock
    /// and task tree.
    ///
    /// `Err` only for authoring mistakes ([`PlanError`]); plan failures are
    /// in `outcome` and in the tree.
    pub fn run<T, F, Fut>(
        &self,
        state: S,
        config: RunConfig,
        body: F,
    ) -> Result<Report<S, T>, PlanError>
    where
        F: FnOnce(Ctx<S>) -> Fut,
        Fut: Future<Output = Result<T, Failure>>,
    {
        let clock = Rc::new(Clock::new());
        let shared = Rc::new(RunShared {
            state: RefCell::new(state),
            resolver: RefCell::new(Resolver::new(self.rules.clone())),
            plans: self.plans.clone(),
            failure_classes: self.failure_classes.clone(),
            tree: RefCell::new(TaskTreeBuilder::new(
                &config.root_name,
                clock.now(),
                config.observer,
            )),
            clock: clock.clone(),
            error: RefCell::new(None),
        });
        let ctx = Ctx {
            run: shared.clone(),
            task: NodeId::ROOT,
        };
        let outcome = drive(&clock, body(ctx))?;
        if let Some(e) = shared.error.borrow_mut().take() {
            return Err(e);
        }
        let end = clock.now();
        let outcome = {
            let mut tree = shared.tree.borrow_mut();
            match outcome {
                Ok(v) => {
                    tree.succeed(NodeId::ROOT, None, end);
                    Ok(v)
                }
                Err(f) => Err(tree.fail(NodeId::ROOT, f, end)),
            }
        };
        let shared = Rc::try_unwrap(shared).map_err(|_| PlanError::CtxLeaked)?;
        Ok(Report {
            outcome,
            tree: shared.tree.into_inner().finish(),
            state: shared.state.into_inner(),
            end,
        })
    }
}
