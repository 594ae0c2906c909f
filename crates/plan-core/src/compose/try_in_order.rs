//! `try_in_order`: try alternatives one after the other until one succeeds.

use std::future::Future;

use crate::Failure;

/// Tries `alternatives` in order and returns the value of the first that
/// succeeds; the later ones never start. If all fail, the result is a
/// [`Composite`](crate::FailureClass::Composite) failure whose causes are
/// their failures, in order. Authoring errors are not caught.
pub async fn try_in_order<T, F>(alternatives: impl IntoIterator<Item = F>) -> Result<T, Failure>
where
    F: Future<Output = Result<T, Failure>>,
{
    let mut failures = Vec::new();
    for alt in alternatives {
        match alt.await {
            Ok(v) => return Ok(v),
            Err(f) if !f.is_recoverable() => return Err(f),
            Err(f) => failures.push(f),
        }
    }
    Err(Failure::composite("every alternative failed", failures))
}
