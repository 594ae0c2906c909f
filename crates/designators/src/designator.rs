//! The designator: an ordered key → value description of an entity, and the
//! chain of groundings it came from.

use std::sync::Arc;

use crate::{Kind, Pose, Quantifier, Symbol, Value};

/// An entity description: `(an action (type picking-up) (arm left))`.
///
/// A designator is an immutable value, cheap to clone (shared), `Send` and
/// `Sync`. Its keys keep the order in which they were written. Building
/// returns new values ([`Designator::with`]), so a designator stored in a
/// task tree never changes under a reader.
///
/// **Groundings.** Resolving a designator with the reasoning rules (see
/// [`Resolver`](crate::Resolver)) yields designators that carry the keys
/// the rules inferred and remember where they came from: solution 0 was
/// grounded from the original description, solution *k* from solution
/// *k − 1* ([`Designator::source`]). [`Designator::first`] walks back to the
/// description as written; [`Designator::solution_index`] says which
/// solution this is. This is the chain CRAM keeps with `equate` and
/// `next-solution`.
///
/// **Equality** compares the descriptions (quantifier, kind and keys in
/// order), not the grounding history.
///
/// ```
/// use prospect_designators::{Designator, Kind};
///
/// let pick = Designator::action("picking-up")
///     .with("object", Designator::object("cup"))
///     .with("arm", "left");
/// assert_eq!(
///     pick.to_string(),
///     "(an action (type picking-up) (object (an object (type cup))) (arm left))"
/// );
/// assert_eq!(pick.kind(), Kind::Action);
/// assert_eq!(pick.type_name(), Some("picking-up"));
/// assert_eq!(pick.get_symbol("arm"), Some("left"));
/// let parsed: Designator = pick.to_string().parse().unwrap();
/// assert_eq!(parsed, pick);
/// ```
#[derive(Clone)]
pub struct Designator {
    inner: Arc<Inner>,
}

#[derive(Clone)]
struct Inner {
    quantifier: Quantifier,
    kind: Kind,
    props: Vec<(Symbol, Value)>,
    source: Option<Designator>,
    solution: Option<u32>,
}

impl Designator {
    /// An empty description of `kind` with the quantifier `quantifier`.
    pub fn new(quantifier: Quantifier, kind: Kind) -> Self {
        Designator {
            inner: Arc::new(Inner {
                quantifier,
                kind,
                props: Vec::new(),
                source: None,
                solution: None,
            }),
        }
    }

    /// A description of `kind` with the given `type`, e.g.
    /// `Designator::of(Kind::Location, "pose")` is `(a location (type pose))`.
    pub fn of(kind: Kind, type_name: &str) -> Self {
        Designator::new(Quantifier::indefinite_for(kind), kind).with("type", type_name)
    }

    /// `(an action (type <type_name>))`.
    pub fn action(type_name: &str) -> Self {
        Designator::of(Kind::Action, type_name)
    }

    /// `(an object (type <type_name>))`.
    pub fn object(type_name: &str) -> Self {
        Designator::of(Kind::Object, type_name)
    }

    /// `(a location)`, with no keys yet.
    pub fn location() -> Self {
        Designator::new(Quantifier::A, Kind::Location)
    }

    /// `(a motion (type <type_name>))`.
    pub fn motion(type_name: &str) -> Self {
        Designator::of(Kind::Motion, type_name)
    }

    /// This description with `key` set to `value`: replaces the first
    /// existing `key` in place, or appends it at the end.
    ///
    /// The result is a new description: it has no grounding history.
    #[must_use]
    pub fn with(self, key: impl Into<Symbol>, value: impl Into<Value>) -> Self {
        let key = key.into();
        let value = value.into();
        let mut d = self.into_description();
        let inner = Arc::make_mut(&mut d.inner);
        match inner.props.iter_mut().find(|(k, _)| *k == key) {
            Some(slot) => slot.1 = value,
            None => inner.props.push((key, value)),
        }
        d
    }

    /// This description with `key` appended even if it already exists
    /// (descriptions may repeat a key, as in CRAM).
    #[must_use]
    pub fn with_repeated(self, key: impl Into<Symbol>, value: impl Into<Value>) -> Self {
        let mut d = self.into_description();
        Arc::make_mut(&mut d.inner)
            .props
            .push((key.into(), value.into()));
        d
    }

    /// This description without any `key`.
    #[must_use]
    pub fn without(self, key: &str) -> Self {
        let mut d = self.into_description();
        Arc::make_mut(&mut d.inner).props.retain(|(k, _)| k != key);
        d
    }

    /// An equal description that shares no memory with this one: every
    /// nested description, symbol and list is copied. Clones share, and
    /// each clone or drop updates a reference count. When work on several
    /// cores keeps cloning one description (each rollout its object, say),
    /// one copy per core is cheaper than one count that the cores take
    /// turns to update.
    ///
    /// ```
    /// use prospect_designators::Designator;
    /// let cup = Designator::object("cup").with("name", "cup-1");
    /// let mine = cup.unshared();
    /// assert_eq!(mine, cup);
    /// ```
    pub fn unshared(&self) -> Designator {
        let i = &*self.inner;
        Designator {
            inner: Arc::new(Inner {
                quantifier: i.quantifier,
                kind: i.kind,
                props: i
                    .props
                    .iter()
                    .map(|(k, v)| (k.unshared(), v.unshared()))
                    .collect(),
                source: i.source.as_ref().map(Designator::unshared),
                solution: i.solution,
            }),
        }
    }

    /// This description with the quantifier `quantifier`.
    #[must_use]
    pub fn with_quantifier(self, quantifier: Quantifier) -> Self {
        let mut d = self.into_description();
        Arc::make_mut(&mut d.inner).quantifier = quantifier;
        d
    }

    /// The same description, without grounding history.
    fn into_description(mut self) -> Self {
        if self.inner.source.is_some() || self.inner.solution.is_some() {
            let inner = Arc::make_mut(&mut self.inner);
            inner.source = None;
            inner.solution = None;
        }
        self
    }

    /// Marks `self` as solution `index` grounded from `source`.
    pub(crate) fn grounded_from(mut self, source: &Designator, index: u32) -> Self {
        let inner = Arc::make_mut(&mut self.inner);
        inner.source = Some(source.clone());
        inner.solution = Some(index);
        self
    }

    /// The kind: action, object, location or motion.
    pub fn kind(&self) -> Kind {
        self.inner.kind
    }

    /// The quantifier: a, an or the.
    pub fn quantifier(&self) -> Quantifier {
        self.inner.quantifier
    }

    /// The keys and values, in order.
    pub fn props(&self) -> &[(Symbol, Value)] {
        &self.inner.props
    }

    /// The value of the first `key`, if present.
    pub fn get(&self, key: &str) -> Option<&Value> {
        self.inner
            .props
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v)
    }

    /// All values of `key`, in order.
    pub fn get_all<'a>(&'a self, key: &'a str) -> impl Iterator<Item = &'a Value> + 'a {
        self.inner
            .props
            .iter()
            .filter(move |(k, _)| k == key)
            .map(|(_, v)| v)
    }

    /// Whether `key` is present.
    pub fn has(&self, key: &str) -> bool {
        self.get(key).is_some()
    }

    /// The symbol under `key`, if it is one.
    pub fn get_symbol(&self, key: &str) -> Option<&str> {
        self.get(key).and_then(Value::as_symbol)
    }

    /// The number under `key`, if it is a number or an integer.
    pub fn get_number(&self, key: &str) -> Option<f64> {
        self.get(key).and_then(Value::as_number)
    }

    /// The pose under `key`, if it is one.
    pub fn get_pose(&self, key: &str) -> Option<&Pose> {
        self.get(key).and_then(Value::as_pose)
    }

    /// The nested designator under `key`, if it is one.
    pub fn get_designator(&self, key: &str) -> Option<&Designator> {
        self.get(key).and_then(Value::as_designator)
    }

    /// The symbol under the key `type`: the action, object, location or
    /// motion type that plans and rules are registered for.
    pub fn type_name(&self) -> Option<&str> {
        self.get_symbol("type")
    }

    /// The designator this one was grounded from, if it is a grounding.
    pub fn source(&self) -> Option<&Designator> {
        self.inner.source.as_ref()
    }

    /// Which solution of [`first`](Self::first) this is (0 for the first
    /// grounding), or `None` for a description that was not grounded.
    pub fn solution_index(&self) -> Option<u32> {
        self.inner.solution
    }

    /// Whether this designator is a grounding produced by the rules.
    pub fn is_grounded(&self) -> bool {
        self.inner.solution.is_some()
    }

    /// The description as originally written: the end of the chain.
    pub fn first(&self) -> &Designator {
        let mut d = self;
        while let Some(s) = d.source() {
            d = s;
        }
        d
    }

    /// This designator and every one it was grounded from, newest first.
    pub fn chain(&self) -> impl Iterator<Item = &Designator> {
        std::iter::successors(Some(self), |d| d.source())
    }

    /// Whether `self` and `other` are the same shared value (not just equal).
    pub fn ptr_eq(&self, other: &Designator) -> bool {
        Arc::ptr_eq(&self.inner, &other.inner)
    }

    /// A key identifying the shared value, for caches keyed by identity.
    pub(crate) fn identity(&self) -> usize {
        Arc::as_ptr(&self.inner) as usize
    }

    /// The keys of `self` that are not in [`first`](Self::first) or differ
    /// from it: what grounding added.
    pub fn inferred(&self) -> Vec<(Symbol, Value)> {
        let first = self.first();
        self.props()
            .iter()
            .filter(|(k, v)| first.get(k.as_str()) != Some(v))
            .cloned()
            .collect()
    }
}

impl PartialEq for Designator {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.inner, &other.inner)
            || (self.inner.quantifier == other.inner.quantifier
                && self.inner.kind == other.inner.kind
                && self.inner.props == other.inner.props)
    }
}

impl std::fmt::Debug for Designator {
    /// The text syntax, plus the solution index for groundings.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        crate::print::write_designator(f, self)?;
        if let Some(i) = self.inner.solution {
            write!(f, " #solution {i}")?;
        }
        Ok(())
    }
}

impl std::fmt::Display for Designator {
    /// The text syntax on one line; `{:#}` prints one key per line.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if f.alternate() {
            crate::print::write_designator_pretty(f, self, 0)
        } else {
            crate::print::write_designator(f, self)
        }
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::Designator;
    use crate::Value;

    /// An unshared copy is equal and shares no description, at any depth:
    /// cloning and dropping it leaves the original's reference counts alone.
    #[test]
    fn an_unshared_copy_shares_no_description() {
        let location = Designator::location().with("on", "counter");
        let cup = Designator::object("cup")
            .with("name", "cup-1")
            .with("location", location.clone())
            .with(
                "grasps",
                Value::List(vec!["front".into(), location.clone().into()]),
            );
        let mine = cup.unshared();
        assert_eq!(mine, cup);
        assert!(!Arc::ptr_eq(&mine.inner, &cup.inner));
        let nested = |d: &Designator| match d.get("location") {
            Some(Value::Designator(l)) => l.clone(),
            other => panic!("no nested location: {other:?}"),
        };
        assert!(!Arc::ptr_eq(&nested(&mine).inner, &location.inner));
        let (cup_count, location_count) = (
            Arc::strong_count(&cup.inner),
            Arc::strong_count(&location.inner),
        );
        let clones: Vec<Designator> = (0..8).map(|_| mine.clone()).collect();
        let inner: Vec<Designator> = clones.iter().map(nested).collect();
        assert_eq!(Arc::strong_count(&cup.inner), cup_count);
        assert_eq!(Arc::strong_count(&location.inner), location_count);
        drop((clones, inner));
    }
}
