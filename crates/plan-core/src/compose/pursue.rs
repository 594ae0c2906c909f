//! `pursue`: run branches concurrently; the first to finish wins.

use std::future::{Future, poll_fn};
use std::pin::Pin;
use std::task::Poll;

use crate::{Failure, FailureClass};

/// Runs `branches` concurrently until one finishes, evaporates the others
/// and returns the result of the finished one (its value or its failure),
/// as CRAM's `pursue`. Pursuing no branch at all is a
/// [`Simple`](FailureClass::Simple) failure.
pub async fn pursue<T, F>(branches: impl IntoIterator<Item = F>) -> Result<T, Failure>
where
    F: Future<Output = Result<T, Failure>>,
{
    let mut live: Vec<Pin<Box<F>>> = branches.into_iter().map(Box::pin).collect();
    if live.is_empty() {
        return Err(Failure::new(FailureClass::Simple, "pursue of no branches"));
    }
    poll_fn(move |cx| {
        for f in live.iter_mut() {
            if let Poll::Ready(r) = f.as_mut().poll(cx) {
                live.clear();
                return Poll::Ready(r);
            }
        }
        Poll::Pending
    })
    .await
}
