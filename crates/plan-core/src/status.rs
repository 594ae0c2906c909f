//! The status of a task.

use serde::{Deserialize, Serialize};

/// Where a task is in its life, as in the paper and CRAM.
///
/// `Created → Running → Succeeded | Failed | Evaporated`. A task evaporates
/// when its future is dropped before it finished: a `par` sibling failed, a
/// `pursue` sibling finished first. `Suspended` is part of the vocabulary
/// but this executor never suspends a task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Created, not yet started.
    Created,
    /// Started and not finished.
    Running,
    /// Paused (not produced by this executor).
    Suspended,
    /// Finished successfully.
    Succeeded,
    /// Dropped before it finished.
    Evaporated,
    /// Finished with a failure.
    Failed,
}

impl Status {
    /// All statuses, in declaration order.
    pub const ALL: [Status; 6] = [
        Status::Created,
        Status::Running,
        Status::Suspended,
        Status::Succeeded,
        Status::Evaporated,
        Status::Failed,
    ];

    /// Running or suspended.
    pub fn is_active(self) -> bool {
        matches!(self, Status::Running | Status::Suspended)
    }

    /// Succeeded, failed or evaporated: the task will not change again.
    pub fn is_completed(self) -> bool {
        matches!(
            self,
            Status::Succeeded | Status::Failed | Status::Evaporated
        )
    }

    /// Succeeded.
    pub fn is_success(self) -> bool {
        self == Status::Succeeded
    }

    /// The word used in the paper, the text tree and the query language.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Created => "created",
            Status::Running => "running",
            Status::Suspended => "suspended",
            Status::Succeeded => "succeeded",
            Status::Evaporated => "evaporated",
            Status::Failed => "failed",
        }
    }

    /// The status named `word`, if any.
    pub fn from_word(word: &str) -> Option<Status> {
        Status::ALL.into_iter().find(|s| s.as_str() == word)
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}
