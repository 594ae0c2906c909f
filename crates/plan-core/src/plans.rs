//! The registry of plans, keyed by designator kind and type.

use std::collections::HashMap;
use std::future::Future;

use futures::future::LocalBoxFuture;
use prospect_designators::{Designator, Kind, Value};

use crate::{Ctx, Failure};

/// What a plan returns: an optional value on success, or a failure.
pub type PlanResult = Result<Option<Value>, Failure>;

/// A plan: an async function of the run's context handle and the grounded
/// designator it performs.
///
/// Any `Fn(Ctx<S>, Designator) -> impl Future<Output = PlanResult>` that is
/// `Send + Sync` is a plan, so an `async fn name(ctx: Ctx<S>, d: Designator)
/// -> PlanResult` registers directly. Plans are shared read-only by all
/// runs; the future a plan returns lives on the run's thread only.
pub trait Plan<S>: Send + Sync {
    /// Starts performing `desig` within the task of `ctx`.
    fn start(&self, ctx: Ctx<S>, desig: Designator) -> LocalBoxFuture<'static, PlanResult>;
}

impl<S, F, Fut> Plan<S> for F
where
    F: Fn(Ctx<S>, Designator) -> Fut + Send + Sync,
    Fut: Future<Output = PlanResult> + 'static,
{
    fn start(&self, ctx: Ctx<S>, desig: Designator) -> LocalBoxFuture<'static, PlanResult> {
        Box::pin(self(ctx, desig))
    }
}

struct Registered<S> {
    name: String,
    plan: Box<dyn Plan<S>>,
}

/// The plans of a domain: which plan performs a designator of a given kind
/// and type.
pub struct Plans<S> {
    by_kind: [HashMap<String, Registered<S>>; 4],
}

impl<S> Default for Plans<S> {
    fn default() -> Self {
        Plans {
            by_kind: std::array::from_fn(|_| HashMap::new()),
        }
    }
}

impl<S> std::fmt::Debug for Plans<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut m = f.debug_map();
        for kind in Kind::ALL {
            let mut types: Vec<&str> = self.by_kind[kind_index(kind)]
                .keys()
                .map(String::as_str)
                .collect();
            types.sort_unstable();
            m.entry(&kind.as_str(), &types);
        }
        m.finish()
    }
}

fn kind_index(kind: Kind) -> usize {
    match kind {
        Kind::Action => 0,
        Kind::Object => 1,
        Kind::Location => 2,
        Kind::Motion => 3,
    }
}

impl<S> Plans<S> {
    /// Registers `plan` for designators of `kind` and type `type_name`; the
    /// plan's name in the task tree is the type. A second registration for
    /// the same kind and type replaces the first.
    pub fn register(&mut self, kind: Kind, type_name: &str, plan: impl Plan<S> + 'static) {
        self.register_named(kind, type_name, type_name, plan);
    }

    /// Registers `plan` for actions of type `type_name`.
    pub fn register_action(&mut self, type_name: &str, plan: impl Plan<S> + 'static) {
        self.register(Kind::Action, type_name, plan);
    }

    /// Registers `plan` for motions of type `type_name` (process modules).
    pub fn register_motion(&mut self, type_name: &str, plan: impl Plan<S> + 'static) {
        self.register(Kind::Motion, type_name, plan);
    }

    /// Registers `plan` under its own `name` (recorded as the task's plan).
    pub fn register_named(
        &mut self,
        kind: Kind,
        type_name: &str,
        name: &str,
        plan: impl Plan<S> + 'static,
    ) {
        self.by_kind[kind_index(kind)].insert(
            type_name.to_owned(),
            Registered {
                name: name.to_owned(),
                plan: Box::new(plan),
            },
        );
    }

    /// The name and plan that perform `desig`, if one is registered.
    pub fn get(&self, desig: &Designator) -> Option<(&str, &dyn Plan<S>)> {
        let r = self.by_kind[kind_index(desig.kind())].get(desig.type_name()?)?;
        Some((r.name.as_str(), &*r.plan))
    }
}
