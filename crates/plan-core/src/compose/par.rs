//! `par`: run branches concurrently; all must succeed.

use std::future::{Future, poll_fn};
use std::pin::Pin;
use std::task::Poll;

use crate::Failure;

/// Runs `branches` concurrently (interleaved on the run's thread, waiting
/// on the simulated clock together) and returns all their values in order.
/// The first failure evaporates the branches still running and is the
/// result, as CRAM's `par`.
///
/// Branches are polled in order, so the interleaving is deterministic.
/// Heterogeneous branches can be boxed with
/// `futures::FutureExt::boxed_local`.
pub async fn par<T, F>(branches: impl IntoIterator<Item = F>) -> Result<Vec<T>, Failure>
where
    F: Future<Output = Result<T, Failure>>,
{
    let mut live: Vec<Option<Pin<Box<F>>>> =
        branches.into_iter().map(|f| Some(Box::pin(f))).collect();
    let mut values: Vec<Option<T>> = live.iter().map(|_| None).collect();
    poll_fn(move |cx| {
        let mut pending = false;
        for (slot, value) in live.iter_mut().zip(values.iter_mut()) {
            let Some(f) = slot else { continue };
            match f.as_mut().poll(cx) {
                Poll::Ready(Ok(v)) => {
                    *value = Some(v);
                    *slot = None;
                }
                Poll::Ready(Err(e)) => {
                    *slot = None;
                    // Dropping the others evaporates their tasks.
                    for other in live.iter_mut() {
                        *other = None;
                    }
                    return Poll::Ready(Err(e));
                }
                Poll::Pending => pending = true,
            }
        }
        if pending {
            Poll::Pending
        } else {
            Poll::Ready(Ok(values.iter_mut().filter_map(Option::take).collect()))
        }
    })
    .await
}
