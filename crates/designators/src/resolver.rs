//! The resolver: the lazy solutions of each designator of one run, cached
//! so that `next_solution` walks forward through them.

use std::collections::HashMap;
use std::sync::Arc;

use crate::{Designator, DesignatorError, Rules, Solutions};

/// Resolves designators with the [`Rules`] and remembers, per original
/// description, the solutions computed so far and the stream that yields
/// the rest.
///
/// One resolver belongs to one run (it is not shared between threads);
/// the rules it reads are shared. Designators are identified by their
/// shared value, so a clone of a designator is the same designator.
///
/// * [`reference`](Self::reference) is CRAM's `reference`: the current
///   grounding (solution 0 for a description as written; a grounding is
///   its own reference).
/// * [`next_solution`](Self::next_solution) is CRAM's `next-solution`: the
///   grounding after the one given, chained to it.
///
/// ```
/// use std::sync::Arc;
/// use prospect_designators::{Designator, Kind, Resolver, Rules, Solutions};
///
/// let mut rules: Rules<()> = Rules::default();
/// rules.register(Kind::Action, "picking-up", |d: &Designator, _: &mut ()| {
///     let d = d.clone();
///     Solutions::from_iter(["left", "right"].map(move |arm| d.clone().with("arm", arm)))
/// });
/// let mut resolver = Resolver::new(Arc::new(rules));
/// let pick = Designator::action("picking-up");
/// let first = resolver.reference(&pick, &mut ()).unwrap().unwrap();
/// assert_eq!(first.get_symbol("arm"), Some("left"));
/// let second = resolver.next_solution(&first, &mut ()).unwrap().unwrap();
/// assert_eq!(second.get_symbol("arm"), Some("right"));
/// assert_eq!(second.source(), Some(&first));
/// assert_eq!(second.first(), &pick);
/// assert!(resolver.next_solution(&second, &mut ()).unwrap().is_none());
/// ```
pub struct Resolver<C> {
    rules: Arc<Rules<C>>,
    entries: HashMap<usize, Entry<C>>,
}

struct Entry<C> {
    /// Keeps the original alive, so its identity stays unique.
    root: Designator,
    solutions: Vec<Designator>,
    stream: Option<Solutions<C>>,
}

impl<C> std::fmt::Debug for Resolver<C> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Resolver")
            .field("designators", &self.entries.len())
            .finish_non_exhaustive()
    }
}

impl<C: 'static> Resolver<C> {
    /// A resolver with no solutions computed yet.
    pub fn new(rules: Arc<Rules<C>>) -> Self {
        Resolver {
            rules,
            entries: HashMap::new(),
        }
    }

    /// The rules this resolver uses.
    pub fn rules(&self) -> &Arc<Rules<C>> {
        &self.rules
    }

    /// The current grounding of `desig`: `desig` itself if it already is a
    /// grounding, else its first solution. `Ok(None)` if the rules have no
    /// solution; `Err(NoRule)` if no rule applies at all.
    pub fn reference(
        &mut self,
        desig: &Designator,
        ctx: &mut C,
    ) -> Result<Option<Designator>, DesignatorError> {
        if desig.is_grounded() {
            return Ok(Some(desig.clone()));
        }
        self.solution(desig, 0, ctx)
    }

    /// The grounding after `desig` (after its reference, for a description
    /// as written), or `Ok(None)` once the solutions are exhausted.
    pub fn next_solution(
        &mut self,
        desig: &Designator,
        ctx: &mut C,
    ) -> Result<Option<Designator>, DesignatorError> {
        let next = desig.solution_index().map_or(1, |i| i.saturating_add(1));
        self.solution(desig.first(), next, ctx)
    }

    /// Solution `index` (from 0) of the description `root`, computing the
    /// solutions before it if needed.
    pub fn solution(
        &mut self,
        root: &Designator,
        index: u32,
        ctx: &mut C,
    ) -> Result<Option<Designator>, DesignatorError> {
        let root = root.first();
        let key = root.identity();
        if !self.entries.contains_key(&key) {
            let mut rules = self.rules.rules_for(root).peekable();
            if rules.peek().is_none() {
                return Err(DesignatorError::NoRule {
                    kind: root.kind(),
                    type_name: root.type_name().map(str::to_owned),
                });
            }
            let mut stream: Option<Solutions<C>> = None;
            let streams: Vec<Solutions<C>> = rules.map(|r| r.solutions(root, ctx)).collect();
            for s in streams.into_iter().rev() {
                stream = Some(match stream {
                    None => s,
                    Some(rest) => s.chain(rest),
                });
            }
            self.entries.insert(
                key,
                Entry {
                    root: root.clone(),
                    solutions: Vec::new(),
                    stream,
                },
            );
        }
        let Some(entry) = self.entries.get_mut(&key) else {
            return Ok(None);
        };
        let index = index as usize;
        while entry.solutions.len() <= index {
            let Some(stream) = &mut entry.stream else {
                return Ok(None);
            };
            match stream.next(ctx) {
                Some(d) => {
                    let i = entry.solutions.len();
                    let source = entry.solutions.last().unwrap_or(&entry.root).clone();
                    entry
                        .solutions
                        .push(d.grounded_from(&source, u32::try_from(i).unwrap_or(u32::MAX)));
                }
                None => {
                    entry.stream = None;
                    return Ok(None);
                }
            }
        }
        Ok(entry.solutions.get(index).cloned())
    }

    /// The solutions of `desig` computed so far, in order.
    pub fn computed(&self, desig: &Designator) -> &[Designator] {
        self.entries
            .get(&desig.first().identity())
            .map(|e| e.solutions.as_slice())
            .unwrap_or(&[])
    }
}
