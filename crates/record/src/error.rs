//! The one error type of prospect-record.

use std::path::PathBuf;

/// What can go wrong writing or reading a recording, or writing a report.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The file could not be created, written or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// The MCAP writer failed (the file system or the foxglove SDK).
    #[error("{}: writing MCAP: {message}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// The file is not an MCAP recording, or it is damaged; the error says
    /// where reading stopped.
    #[error("{}: not a readable MCAP recording: {message}", path.display())]
    Mcap {
        /// The file.
        path: PathBuf,
        /// What the reader said.
        message: String,
    },
    /// A task-tree message of the recording does not follow the documented
    /// schema (docs/recording.md).
    #[error("{}: task-tree message {index} on {topic}: {message}", path.display())]
    TaskMessage {
        /// The file.
        path: PathBuf,
        /// The channel.
        topic: String,
        /// The message's position on the channel (0-based).
        index: usize,
        /// What is wrong with it.
        message: String,
    },
    /// The recording holds no task tree (it was made by another program,
    /// or stopped before the first task).
    #[error("{}: the recording holds no task tree (no topic ending in /task_tree)", path.display())]
    NoTaskTree {
        /// The file.
        path: PathBuf,
    },
}
