//! Who runs a batch of rollouts: the calling thread and as many more
//! threads as there are cores besides it, each taking the next rollout when
//! it is free.
//!
//! A batch has only a few rollouts, and they differ in length by an order
//! of magnitude (a first grasp that works against several relocations).
//! Three things decide how well it uses the cores:
//!
//! - **Whole rollouts, one at a time.** Splitting the batch in halves up
//!   front, as a parallel iterator does, can leave one core idle while the
//!   other runs two long rollouts. Taking them one at a time keeps every
//!   core busy until the last one starts (`self_scheduled`).
//! - **One thread per core, the caller included.** A caller from outside any
//!   rayon pool works too: it starts at once instead of waiting for a pool
//!   thread to wake. Its helpers are then a pool of one thread fewer than
//!   the cores (`helpers`), not rayon's global pool: with the global
//!   pool's threads and the caller there would be one thread more than
//!   cores, and an idle pool thread that wakes to look for work takes a core
//!   from a rollout. A caller inside a rayon pool (the experiment's runs, a
//!   user's `pool.install`) shares that pool's threads.
//! - **A helper frees the trees it built, in its idle time.** A rollout's
//!   task tree is most of what it allocates, and the caller drops the
//!   record. Under mimalloc, memory another thread frees goes back to its
//!   owner later, last touched by the other core, and the owner's next
//!   rollouts run slower for it. So a helper keeps a handle on up to
//!   [`KEPT_TREES`] trees it built, and once no batch runs it frees those
//!   nobody else holds any more, a few tasks at a time, stopping as soon as
//!   a batch starts. A released tree waits for the end of the next batch to
//!   be freed.
//!
//! docs/decisions/0007 has the figures behind these choices.
//!
//! Which thread runs what changes no result: every job is a function of its
//! index, and results come back by index.

use std::cell::RefCell;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};

use prospect_plan_core::{TaskNode, TaskTree};

/// The helper pool, once built.
static HELPERS: OnceLock<Option<rayon::ThreadPool>> = OnceLock::new();

/// Batches that callers outside any pool have handed to the helpers and
/// that have not ended: while there is one, a helper frees nothing.
static BATCHES_RUNNING: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// On a helper thread: handles on the task trees it built.
    static BUILT_HERE: RefCell<Vec<TaskTree>> = const { RefCell::new(Vec::new()) };
    /// On a helper thread: the nodes of trees it built that nobody holds
    /// any more, being freed a few at a time.
    static TO_FREE: RefCell<Vec<Vec<TaskNode>>> = const { RefCell::new(Vec::new()) };
}

/// The threads that help a caller from outside any rayon pool: a pool of
/// one thread fewer than rayon's global pool has (so `RAYON_NUM_THREADS` and
/// a global pool the user built are respected), built on the first call
/// from outside any pool. `None` when called from inside a pool (whose size
/// says nothing of the global one), on one core, or if the pool cannot be
/// built (then the global pool helps, as it would without this; the library
/// has nowhere to report why).
fn helpers() -> Option<&'static rayon::ThreadPool> {
    if rayon::current_thread_index().is_some() {
        return None;
    }
    HELPERS
        .get_or_init(|| {
            let others = rayon::current_num_threads().saturating_sub(1);
            if others == 0 {
                return None;
            }
            rayon::ThreadPoolBuilder::new()
                .num_threads(others)
                .thread_name(|i| format!("prospect-rollout-{i}"))
                .build()
                .ok()
        })
        .as_ref()
}

/// The number of threads that run a batch of rollouts called from here: the
/// current pool's when called from inside one, otherwise the caller and its
/// helpers (as many as rayon's global pool has threads: one per core unless
/// `RAYON_NUM_THREADS` or the user's global pool says otherwise).
pub fn threads() -> usize {
    match rayon::current_thread_index() {
        Some(_) => rayon::current_num_threads(),
        None => helpers().map_or(rayon::current_num_threads(), |h| {
            h.current_num_threads() + 1
        }),
    }
}

/// Runs `job(k)` for every `k` in `order`, each worker taking the next one
/// in `order` when it is free (greedy list scheduling), and returns the
/// results by `k` (`order` is a permutation of `0..order.len()`; a `k` out
/// of range has no result). The workers are the calling thread and, up to
/// one per job and `max_threads` in all (0 counts as 1), the threads of
/// [`threads`]. With one worker every job runs on the calling thread, in
/// `order`.
///
/// Callers from several threads outside any pool share the helpers. That
/// is safe (each caller runs its own jobs if no helper is free), but a
/// caller's scope ends only once its helper jobs have been dequeued, which
/// can be after another caller's rollouts: give such callers
/// `max_threads = Some(1)` or pools of their own.
///
/// A worker left with no job to start calls `help`, if given (it does a
/// piece of a running job's work, e.g. computes a fetch attempt ahead, and
/// says whether there was one), until every job has finished. Only from a
/// caller outside any pool: a pool's threads leave for other work instead.
pub(crate) fn self_scheduled<T: Send>(
    order: &[usize],
    max_threads: Option<usize>,
    job: impl Fn(usize) -> T + Sync,
    help: Option<&(dyn Fn() -> bool + Sync)>,
) -> Vec<Option<T>> {
    let n = order.len();
    let next = AtomicUsize::new(0);
    let finished = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<T>>> = (0..n).map(|_| Mutex::new(None)).collect();
    let outside = rayon::current_thread_index().is_none();
    let help = help.filter(|_| outside);
    let work = || {
        while let Some(&k) = order.get(next.fetch_add(1, Ordering::Relaxed)) {
            // Counted even if the job unwinds, so no one waits for it forever.
            let _done = Finished(&finished);
            let Some(slot) = slots.get(k) else { continue };
            let r = job(k);
            if let Ok(mut g) = slot.lock() {
                *g = Some(r);
            }
        }
        if let Some(help) = help {
            while finished.load(Ordering::Acquire) < n {
                if !help() {
                    std::thread::yield_now();
                }
            }
            // Once more, with every job done: `help` lets go of what it
            // kept for jobs that have ended.
            help();
        }
    };
    let workers = threads()
        .min(max_threads.unwrap_or(usize::MAX))
        .clamp(1, n.max(1));
    let all_done = || {
        // Every job is taken now, each by a thread that is running it. A
        // caller outside the pool would sleep in the scope until they
        // finish, and a sleeping thread takes 50-200 µs to wake on a
        // virtual machine: the length of a short rollout. It waits awake
        // instead, yielding its core to any other thread that wants it. A
        // pool thread leaves the waiting to rayon, which steals other work
        // meanwhile.
        if outside {
            while finished.load(Ordering::Acquire) < n {
                std::thread::yield_now();
            }
        }
    };
    let pool = if outside && workers > 1 {
        helpers()
    } else {
        None
    };
    match pool {
        _ if workers == 1 => work(),
        Some(pool) => {
            BATCHES_RUNNING.fetch_add(1, Ordering::AcqRel);
            let _ended = BatchEnded(pool);
            pool.in_place_scope(|s| {
                spawn_workers(s, workers - 1, &work);
                work();
                all_done();
            });
        }
        None => rayon::in_place_scope(|s| {
            spawn_workers(s, workers - 1, &work);
            work();
            all_done();
        }),
    }
    slots
        .into_iter()
        .map(|m| m.into_inner().ok().flatten())
        .collect()
}

/// Spawns `count` more workers running `work` in the scope `s`.
fn spawn_workers<'scope>(s: &rayon::Scope<'scope>, count: usize, work: &'scope (dyn Fn() + Sync)) {
    for _ in 0..count {
        s.spawn(move |_| work());
    }
}

/// Whether this thread is one of the helpers.
fn on_a_helper() -> bool {
    HELPERS
        .get()
        .and_then(Option::as_ref)
        .is_some_and(|h| h.current_thread_index().is_some())
}

/// On a helper thread, keeps a handle on `tree`, which this thread built,
/// so that this thread frees it once nobody else holds it, in its idle time
/// after a batch ([`free_in_idle_time`]). Elsewhere it does nothing.
///
/// Why: a rollout's task tree is most of what the rollout allocates (about
/// 1,350–1,450 bytes in 12–14 blocks per task, for the breakfast objects),
/// and the caller drops the record.
/// Under mimalloc, memory that another thread frees goes back to its owner
/// later, last touched by the other core, and the helper's next rollouts
/// ran slower for it.
///
/// A helper keeps at most [`KEPT_TREES`] handles: trees it built beyond
/// those are freed by whoever drops them last, as any value is. So at most
/// that many released trees wait for the next batch's end to be freed.
pub(crate) fn free_here_later(tree: &TaskTree) {
    if on_a_helper() {
        keep_here(tree);
    }
}

/// Keeps a handle on `tree` in this thread's list, up to [`KEPT_TREES`].
fn keep_here(tree: &TaskTree) {
    BUILT_HERE.with(|b| {
        let mut b = b.borrow_mut();
        if b.len() < KEPT_TREES {
            b.push(tree.clone());
        }
    });
}

/// How many task trees a helper keeps handles on to free them itself (see
/// the module docs): its share of several projections of 4 rollouts. At
/// most that many released trees wait for the end of the next batch.
pub const KEPT_TREES: usize = 16;

/// Frees, on this helper thread, the trees it built that nobody holds any
/// more, and stops as soon as a batch is running (the rest waits for the
/// next idle time).
fn free_in_idle_time() {
    free_released(|| BATCHES_RUNNING.load(Ordering::Acquire) == 0);
}

/// Frees the trees kept on this thread that nobody else holds, 64 tasks at
/// a time while `idle()` says so.
fn free_released(idle: impl Fn() -> bool) {
    const TASKS_AT_A_TIME: usize = 64;
    let kept = BUILT_HERE.with(|b| std::mem::take(&mut *b.borrow_mut()));
    let mut held = Vec::with_capacity(kept.len());
    for tree in kept {
        match tree.into_nodes() {
            Ok(nodes) => TO_FREE.with(|f| f.borrow_mut().push(nodes)),
            Err(tree) => held.push(tree),
        }
    }
    BUILT_HERE.with(|b| b.borrow_mut().extend(held));
    while idle() {
        let Some(mut nodes) = TO_FREE.with(|f| f.borrow_mut().pop()) else {
            return;
        };
        let keep = nodes.len().saturating_sub(TASKS_AT_A_TIME);
        nodes.truncate(keep);
        if !nodes.is_empty() {
            TO_FREE.with(|f| f.borrow_mut().push(nodes));
        }
    }
}

/// Counts one finished job of [`self_scheduled`] when dropped.
struct Finished<'a>(&'a AtomicUsize);

impl Drop for Finished<'_> {
    fn drop(&mut self) {
        self.0.fetch_add(1, Ordering::Release);
    }
}

/// Ends a batch handed to the helpers when dropped (also on unwind): once
/// no batch runs, every helper frees what it can in its idle time.
struct BatchEnded(&'static rayon::ThreadPool);

impl Drop for BatchEnded {
    fn drop(&mut self) {
        if BATCHES_RUNNING.fetch_sub(1, Ordering::AcqRel) == 1 {
            self.0.spawn_broadcast(|_| free_in_idle_time());
        }
    }
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    use std::time::Duration;

    use super::{KEPT_TREES, helpers, self_scheduled, threads};

    /// Every index runs exactly once and its result lands at its index, on
    /// any number of threads, in any order, called from inside a pool or
    /// from outside.
    #[test]
    fn self_scheduled_returns_every_result_by_index() {
        for pool_threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(pool_threads)
                .build()
                .unwrap();
            for n in [0, 1, 2, 5, 17] {
                let in_order: Vec<usize> = (0..n).collect();
                let reversed: Vec<usize> = (0..n).rev().collect();
                for order in [in_order, reversed] {
                    let runs = AtomicUsize::new(0);
                    let job = |i: usize| {
                        runs.fetch_add(1, Ordering::Relaxed);
                        // Unequal lengths, as rollouts have.
                        std::thread::sleep(Duration::from_micros((i % 3) as u64 * 200));
                        i * i
                    };
                    let inside = pool.install(|| self_scheduled(&order, None, job, None));
                    let expected: Vec<Option<usize>> = (0..n).map(|i| Some(i * i)).collect();
                    assert_eq!(
                        inside, expected,
                        "{pool_threads} threads, {order:?}, in the pool"
                    );
                    assert_eq!(
                        self_scheduled(&order, None, job, None),
                        expected,
                        "{order:?}, outside"
                    );
                    assert_eq!(runs.load(Ordering::Relaxed), 2 * n);
                }
            }
        }
    }

    /// From outside any pool, the caller and its helpers are as many threads
    /// as rayon's global pool has, and the helpers are not the global
    /// pool's threads; from inside a pool, they are that pool's threads.
    #[test]
    fn a_caller_outside_any_pool_is_one_of_the_workers() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap();
        // Regression: the helpers were once built on the first call from
        // anywhere, sized by whatever pool that call came from.
        assert!(pool.install(|| helpers().is_none()));
        assert_eq!(pool.install(threads), 3);
        assert_eq!(threads(), rayon::current_num_threads());
        let caller = std::thread::current().id();
        let order: Vec<usize> = (0..6).collect();
        let ran_on = self_scheduled(
            &order,
            None,
            |_| {
                std::thread::sleep(Duration::from_millis(2));
                let me = std::thread::current();
                (me.id(), me.name().map(str::to_owned))
            },
            None,
        );
        for (id, name) in ran_on.into_iter().flatten() {
            let helper = name
                .as_deref()
                .is_some_and(|n| n.starts_with("prospect-rollout-"));
            assert!(id == caller || helper, "a job ran on {name:?}");
        }
    }

    /// With one thread at most, every job runs on the calling thread, in
    /// the order given.
    #[test]
    fn one_thread_runs_every_job_on_the_caller_in_order() {
        let caller = std::thread::current().id();
        let started = std::sync::Mutex::new(Vec::new());
        let order = [2, 0, 3, 1];
        let ran_on = self_scheduled(
            &order,
            Some(1),
            |k| {
                if let Ok(mut s) = started.lock() {
                    s.push(k);
                }
                std::thread::current().id()
            },
            None,
        );
        assert!(ran_on.iter().all(|t| *t == Some(caller)));
        assert_eq!(started.into_inner().unwrap(), order);
    }

    /// A thread frees the trees it kept once nobody else holds them, only
    /// while idle, and keeps those still held; it keeps at most
    /// `KEPT_TREES` handles.
    #[test]
    fn kept_trees_are_freed_once_released_and_idle() {
        use prospect_plan_core::{TaskNode, TaskTree};
        std::thread::spawn(|| {
            let waiting = || {
                let kept = super::BUILT_HERE.with(|b| b.borrow().len());
                let freeing = super::TO_FREE.with(|f| f.borrow().len());
                (kept, freeing)
            };
            let trees: Vec<TaskTree> = (0..2 * KEPT_TREES + 4)
                .map(|_| TaskTree::from_nodes(Vec::<TaskNode>::new()))
                .collect();
            trees.iter().for_each(super::keep_here);
            super::free_released(|| true);
            assert_eq!(waiting(), (KEPT_TREES, 0), "held: kept, up to the cap");
            drop(trees);
            super::free_released(|| false);
            assert_eq!(waiting(), (0, KEPT_TREES), "released, not idle: not freed");
            super::free_released(|| true);
            assert_eq!(waiting(), (0, 0), "released and idle: freed");
        })
        .join()
        .unwrap();
    }

    /// Outside the helpers, nothing is kept.
    #[test]
    fn only_helpers_keep_trees() {
        std::thread::spawn(|| {
            super::free_here_later(&prospect_plan_core::TaskTree::from_nodes(Vec::new()));
            assert_eq!(super::BUILT_HERE.with(|b| b.borrow().len()), 0);
        })
        .join()
        .unwrap();
    }

    /// A job that panics on a helper thread does not leave a caller from
    /// outside the pool waiting for it forever: the call returns (rayon
    /// re-raises the panic at the end of the scope).
    #[test]
    fn self_scheduled_returns_when_a_pool_job_panics() {
        let on_pool = AtomicBool::new(false);
        let order: Vec<usize> = (0..8).collect();
        let out = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            self_scheduled(
                &order,
                None,
                |i| {
                    if rayon::current_thread_index().is_some() {
                        on_pool.store(true, Ordering::Relaxed);
                        panic!("job {i} fails");
                    }
                    std::thread::sleep(Duration::from_micros(300));
                    i
                },
                None,
            )
        }));
        if on_pool.load(Ordering::Relaxed) {
            assert!(out.is_err(), "the panic is re-raised");
        } else {
            assert_eq!(out.ok(), Some((0..8).map(Some).collect::<Vec<_>>()));
        }
    }
}
