//! `seq`: run steps one after the other; the first failure stops.

use std::future::Future;

use crate::Failure;

/// Runs `steps` in order; returns their values, or the first failure (the
/// later steps never start). Plain `.await?` in a plan does the same; `seq`
/// is for a list of steps built ahead.
pub async fn seq<T, F>(steps: impl IntoIterator<Item = F>) -> Result<Vec<T>, Failure>
where
    F: Future<Output = Result<T, Failure>>,
{
    let mut out = Vec::new();
    for step in steps {
        out.push(step.await?);
    }
    Ok(out)
}
