//! Lazy streams of groundings, the answers of reasoning rules.

use crate::Designator;

/// A lazy stream of groundings: each call to [`next`](Self::next) may
/// sample, search or compute with the context `C` (the world, an RNG, ...)
/// and returns the next solution, or `None` once there are no more.
///
/// Most rules build one with the constructors of [`Solutions`]; implement
/// this trait for streams with state of their own.
pub trait SolutionStream<C> {
    /// The next solution, or `None` if the stream is exhausted.
    fn next(&mut self, ctx: &mut C) -> Option<Designator>;
}

/// A boxed [`SolutionStream`]: what a [`Rule`](crate::Rule) returns.
///
/// ```
/// use prospect_designators::{Designator, Solutions};
///
/// // A stream that samples with the context (here a plain counter).
/// let base = Designator::location();
/// let mut s = Solutions::from_fn(move |n: &mut u32| {
///     *n += 1;
///     (*n <= 2).then(|| base.clone().with("x", f64::from(*n)))
/// });
/// let mut counter = 0;
/// assert!(s.next(&mut counter).is_some());
/// assert!(s.next(&mut counter).is_some());
/// assert!(s.next(&mut counter).is_none());
/// ```
pub struct Solutions<C> {
    stream: Box<dyn SolutionStream<C>>,
}

impl<C> std::fmt::Debug for Solutions<C> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Solutions(..)")
    }
}

struct FromFn<F>(F);

impl<C, F: FnMut(&mut C) -> Option<Designator>> SolutionStream<C> for FromFn<F> {
    fn next(&mut self, ctx: &mut C) -> Option<Designator> {
        (self.0)(ctx)
    }
}

struct FromIter<I>(I);

impl<C, I: Iterator<Item = Designator>> SolutionStream<C> for FromIter<I> {
    fn next(&mut self, _ctx: &mut C) -> Option<Designator> {
        self.0.next()
    }
}

struct Chain<C> {
    first: Option<Solutions<C>>,
    second: Solutions<C>,
}

impl<C: 'static> SolutionStream<C> for Chain<C> {
    fn next(&mut self, ctx: &mut C) -> Option<Designator> {
        if let Some(first) = &mut self.first {
            if let Some(d) = first.next(ctx) {
                return Some(d);
            }
            self.first = None;
        }
        self.second.next(ctx)
    }
}

struct Take<C> {
    inner: Solutions<C>,
    left: usize,
}

impl<C: 'static> SolutionStream<C> for Take<C> {
    fn next(&mut self, ctx: &mut C) -> Option<Designator> {
        if self.left == 0 {
            return None;
        }
        self.left -= 1;
        self.inner.next(ctx)
    }
}

impl<C: 'static> Solutions<C> {
    /// A stream from any [`SolutionStream`].
    pub fn new(stream: impl SolutionStream<C> + 'static) -> Self {
        Solutions {
            stream: Box::new(stream),
        }
    }

    /// No solutions.
    pub fn empty() -> Self {
        Solutions::from_iter(std::iter::empty())
    }

    /// Exactly one solution.
    pub fn once(d: Designator) -> Self {
        Solutions::from_iter(std::iter::once(d))
    }

    /// The solutions of an iterator that needs no context (e.g. the arms
    /// `left`, `right` in order). The iterator is consumed lazily.
    #[allow(clippy::should_implement_trait)]
    pub fn from_iter(iter: impl IntoIterator<Item = Designator, IntoIter: 'static>) -> Self {
        Solutions::new(FromIter(iter.into_iter()))
    }

    /// A stream that calls `f` with the context for each solution until it
    /// returns `None` (e.g. sampling base locations with the run's RNG).
    pub fn from_fn(f: impl FnMut(&mut C) -> Option<Designator> + 'static) -> Self {
        Solutions::new(FromFn(f))
    }

    /// The solutions of `self`, then those of `other`.
    #[must_use]
    pub fn chain(self, other: Solutions<C>) -> Self {
        Solutions::new(Chain {
            first: Some(self),
            second: other,
        })
    }

    /// At most `n` solutions of `self`.
    #[must_use]
    pub fn take(self, n: usize) -> Self {
        Solutions::new(Take {
            inner: self,
            left: n,
        })
    }

    /// The next solution, or `None` if the stream is exhausted.
    pub fn next(&mut self, ctx: &mut C) -> Option<Designator> {
        self.stream.next(ctx)
    }

    /// Every solution for each solution of `self`: `f` maps one solution of
    /// `self` to a stream of refined solutions (a cartesian product, as
    /// Prolog's backtracking over two rules gives). `f` runs lazily, once
    /// per outer solution.
    #[must_use]
    pub fn flat_map(self, f: impl FnMut(Designator, &mut C) -> Solutions<C> + 'static) -> Self {
        Solutions::new(FlatMap {
            outer: self,
            inner: None,
            f,
        })
    }
}

struct FlatMap<C, F> {
    outer: Solutions<C>,
    inner: Option<Solutions<C>>,
    f: F,
}

impl<C: 'static, F: FnMut(Designator, &mut C) -> Solutions<C>> SolutionStream<C> for FlatMap<C, F> {
    fn next(&mut self, ctx: &mut C) -> Option<Designator> {
        loop {
            if let Some(inner) = &mut self.inner
                && let Some(d) = inner.next(ctx)
            {
                return Some(d);
            }
            let outer = self.outer.next(ctx)?;
            self.inner = Some((self.f)(outer, ctx));
        }
    }
}
