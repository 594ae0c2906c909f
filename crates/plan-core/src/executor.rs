//! The deterministic single-threaded executor of one run.
//!
//! It polls the run's root future until it completes. When the future is
//! pending and was woken (a task yielded), it polls again; otherwise it
//! fires the earliest simulated timer, advancing the simulated clock, and
//! polls again. No threads, no OS timers, no other runtime: the same plan
//! with the same state does the same thing, however fast the machine is.

use std::future::Future;
use std::pin::pin;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::task::{Context, Poll, Wake, Waker};

use crate::PlanError;
use crate::clock::Clock;

struct Flag(AtomicBool);

impl Wake for Flag {
    fn wake(self: Arc<Self>) {
        self.0.store(true, Ordering::Relaxed);
    }
    fn wake_by_ref(self: &Arc<Self>) {
        self.0.store(true, Ordering::Relaxed);
    }
}

/// Drives `fut` to completion on this thread with the run's clock.
pub(crate) fn drive<F: Future>(clock: &Clock, fut: F) -> Result<F::Output, PlanError> {
    let flag = Arc::new(Flag(AtomicBool::new(false)));
    let waker = Waker::from(flag.clone());
    let mut cx = Context::from_waker(&waker);
    let mut fut = pin!(fut);
    loop {
        if let Poll::Ready(out) = fut.as_mut().poll(&mut cx) {
            return Ok(out);
        }
        if flag.0.swap(false, Ordering::Relaxed) {
            continue;
        }
        if !clock.fire_next() {
            return Err(PlanError::Stalled { time: clock.sim() });
        }
        flag.0.store(false, Ordering::Relaxed);
    }
}
