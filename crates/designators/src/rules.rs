//! The registry of reasoning rules, keyed by designator kind and type.

use std::collections::HashMap;
use std::sync::Arc;

use crate::{Designator, Kind, Solutions};

/// A reasoning rule: turns a description into a lazy stream of groundings,
/// using a context `C` that this crate knows nothing about (the domain's
/// world view, its seeded RNG, ...).
///
/// Any `Fn(&Designator, &mut C) -> Solutions<C> + Send + Sync` is a rule.
/// Rules are shared read-only by every run (on any thread); the state of
/// one resolution lives in the [`Solutions`] the rule returns.
pub trait Rule<C>: Send + Sync {
    /// The groundings of `desig`, lazily.
    fn solutions(&self, desig: &Designator, ctx: &mut C) -> Solutions<C>;
}

impl<C, F> Rule<C> for F
where
    F: Fn(&Designator, &mut C) -> Solutions<C> + Send + Sync,
{
    fn solutions(&self, desig: &Designator, ctx: &mut C) -> Solutions<C> {
        self(desig, ctx)
    }
}

/// The reasoning rules of a domain, per kind and type.
///
/// Several rules for one kind and type are tried in registration order,
/// like Prolog clauses: their streams are concatenated. Rules registered
/// with [`register_any`](Self::register_any) apply to every designator of
/// the kind and come after the type-specific ones.
///
/// ```
/// use prospect_designators::{Designator, Kind, Rules, Solutions};
///
/// struct World; // the domain's context
/// let mut rules: Rules<World> = Rules::default();
/// rules.register(Kind::Action, "picking-up", |d: &Designator, _w: &mut World| {
///     let d = d.clone();
///     Solutions::from_iter(["left", "right"].map(move |arm| d.clone().with("arm", arm)))
/// });
/// assert!(rules.has_rule(&Designator::action("picking-up")));
/// ```
pub struct Rules<C> {
    by_kind: [KindRules<C>; 4],
}

struct KindRules<C> {
    by_type: HashMap<String, Vec<Arc<dyn Rule<C>>>>,
    any: Vec<Arc<dyn Rule<C>>>,
}

impl<C> Default for KindRules<C> {
    fn default() -> Self {
        KindRules {
            by_type: HashMap::new(),
            any: Vec::new(),
        }
    }
}

impl<C> Default for Rules<C> {
    fn default() -> Self {
        Rules {
            by_kind: std::array::from_fn(|_| KindRules::default()),
        }
    }
}

impl<C> std::fmt::Debug for Rules<C> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut m = f.debug_map();
        for kind in Kind::ALL {
            let k = &self.by_kind[kind.index()];
            let mut types: Vec<&str> = k.by_type.keys().map(String::as_str).collect();
            types.sort_unstable();
            m.entry(&kind.as_str(), &(types, k.any.len()));
        }
        m.finish()
    }
}

impl<C> Rules<C> {
    /// Registers `rule` for designators of `kind` whose `type` is
    /// `type_name`.
    pub fn register(&mut self, kind: Kind, type_name: &str, rule: impl Rule<C> + 'static) {
        self.by_kind[kind.index()]
            .by_type
            .entry(type_name.to_owned())
            .or_default()
            .push(Arc::new(rule));
    }

    /// Registers `rule` for every designator of `kind`, after the
    /// type-specific rules (e.g. a location rule keyed on other properties
    /// than `type`).
    pub fn register_any(&mut self, kind: Kind, rule: impl Rule<C> + 'static) {
        self.by_kind[kind.index()].any.push(Arc::new(rule));
    }

    /// The rules that apply to `desig`, in the order they are tried.
    pub fn rules_for<'a>(&'a self, desig: &Designator) -> impl Iterator<Item = &'a dyn Rule<C>> {
        let k = &self.by_kind[desig.kind().index()];
        let typed = desig
            .type_name()
            .and_then(|t| k.by_type.get(t))
            .map(Vec::as_slice)
            .unwrap_or(&[]);
        typed.iter().chain(k.any.iter()).map(|r| &**r)
    }

    /// Whether any rule applies to `desig`.
    pub fn has_rule(&self, desig: &Designator) -> bool {
        self.rules_for(desig).next().is_some()
    }
}
