//! The simulated clock of a run and its timers.

use std::cell::{Cell, RefCell};
use std::collections::BTreeMap;
use std::future::Future;
use std::pin::Pin;
use std::rc::Rc;
use std::task::{Context, Poll, Waker};
use std::time::{Duration, Instant};

use crate::{SimTime, Timestamp};

/// The clocks of one run: simulated time (advanced only by the executor
/// when every task waits on a timer) and the wall clock measured beside it.
pub(crate) struct Clock {
    sim: Cell<SimTime>,
    wall_start: Instant,
    timers: RefCell<BTreeMap<(SimTime, u64), Waker>>,
    next_seq: Cell<u64>,
}

impl Clock {
    pub(crate) fn new() -> Self {
        Clock {
            sim: Cell::new(SimTime::ZERO),
            wall_start: Instant::now(),
            timers: RefCell::new(BTreeMap::new()),
            next_seq: Cell::new(0),
        }
    }

    pub(crate) fn sim(&self) -> SimTime {
        self.sim.get()
    }

    pub(crate) fn now(&self) -> Timestamp {
        Timestamp {
            sim: self.sim.get(),
            wall_ns: u64::try_from(self.wall_start.elapsed().as_nanos()).unwrap_or(u64::MAX),
        }
    }

    /// Fires the earliest timer: advances simulated time to its deadline and
    /// wakes its task. `false` if no timer is set.
    pub(crate) fn fire_next(&self) -> bool {
        let Some(((deadline, _), waker)) = self.timers.borrow_mut().pop_first() else {
            return false;
        };
        if deadline > self.sim.get() {
            self.sim.set(deadline);
        }
        waker.wake();
        true
    }
}

/// A future that completes when the simulated clock reaches its deadline.
/// Made by [`Ctx::sleep`](crate::Ctx::sleep).
#[must_use = "futures do nothing unless awaited"]
pub struct Sleep {
    clock: Rc<Clock>,
    duration: Duration,
    key: Option<(SimTime, u64)>,
}

impl std::fmt::Debug for Sleep {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Sleep")
            .field("duration", &self.duration)
            .finish_non_exhaustive()
    }
}

impl Sleep {
    pub(crate) fn new(clock: Rc<Clock>, duration: Duration) -> Self {
        Sleep {
            clock,
            duration,
            key: None,
        }
    }
}

impl Future for Sleep {
    type Output = ();
    fn poll(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<()> {
        let now = self.clock.sim();
        let key = match self.key {
            Some(k) => k,
            None => {
                if self.duration.is_zero() {
                    return Poll::Ready(());
                }
                let seq = self.clock.next_seq.get();
                self.clock.next_seq.set(seq + 1);
                let k = (now.after(self.duration), seq);
                self.key = Some(k);
                k
            }
        };
        if now >= key.0 {
            self.clock.timers.borrow_mut().remove(&key);
            return Poll::Ready(());
        }
        self.clock
            .timers
            .borrow_mut()
            .insert(key, cx.waker().clone());
        Poll::Pending
    }
}

impl Drop for Sleep {
    fn drop(&mut self) {
        if let Some(k) = self.key
            && let Ok(mut timers) = self.clock.timers.try_borrow_mut()
        {
            timers.remove(&k);
        }
    }
}

/// A future that lets other branches of a `par` or `pursue` run once
/// before it completes, without advancing simulated time. Made by
/// [`Ctx::yield_now`](crate::Ctx::yield_now).
#[derive(Debug, Default)]
#[must_use = "futures do nothing unless awaited"]
pub struct YieldNow {
    yielded: bool,
}

impl Future for YieldNow {
    type Output = ();
    fn poll(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<()> {
        if self.yielded {
            return Poll::Ready(());
        }
        self.yielded = true;
        cx.waker().wake_by_ref();
        Poll::Pending
    }
}
