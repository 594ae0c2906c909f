//! `try_all`: run alternatives concurrently; the first success wins.

use std::future::{Future, poll_fn};
use std::pin::Pin;
use std::task::Poll;

use crate::Failure;

/// Runs `alternatives` concurrently; the first to succeed evaporates the
/// others and gives the value. If all fail, the result is a
/// [`Composite`](crate::FailureClass::Composite) failure of their failures
/// in the order of the alternatives, as CRAM's `try-all`. Authoring errors
/// end it at once.
pub async fn try_all<T, F>(alternatives: impl IntoIterator<Item = F>) -> Result<T, Failure>
where
    F: Future<Output = Result<T, Failure>>,
{
    let mut live: Vec<Option<Pin<Box<F>>>> = alternatives
        .into_iter()
        .map(|f| Some(Box::pin(f)))
        .collect();
    let mut failures: Vec<Option<Failure>> = live.iter().map(|_| None).collect();
    poll_fn(move |cx| {
        let mut pending = false;
        for (slot, failure) in live.iter_mut().zip(failures.iter_mut()) {
            let Some(f) = slot else { continue };
            match f.as_mut().poll(cx) {
                Poll::Ready(Ok(v)) => {
                    *slot = None;
                    for other in live.iter_mut() {
                        *other = None;
                    }
                    return Poll::Ready(Ok(v));
                }
                Poll::Ready(Err(e)) if !e.is_recoverable() => {
                    *slot = None;
                    for other in live.iter_mut() {
                        *other = None;
                    }
                    return Poll::Ready(Err(e));
                }
                Poll::Ready(Err(e)) => {
                    *failure = Some(e);
                    *slot = None;
                }
                Poll::Pending => pending = true,
            }
        }
        if pending {
            Poll::Pending
        } else {
            let causes = failures.iter_mut().filter_map(Option::take).collect();
            Poll::Ready(Err(Failure::composite("every alternative failed", causes)))
        }
    })
    .await
}
