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
    /// A task-tree message names a failure class the reader was not given:
    /// a class the recorded domain added. Read the recording with that
    /// domain's classes
    /// ([`read_recording_with`](crate::read_recording_with)`(path,
    /// program.failure_classes())`); a reader never turns it into another
    /// class.
    #[error(
        "{}: task-tree message {index} on {topic}: unknown failure class \"{name}\" (a domain's class: read the recording with that domain's failure classes)",
        path.display()
    )]
    UnknownFailureClass {
        /// The file.
        path: PathBuf,
        /// The channel.
        topic: String,
        /// The message's position on the channel (0-based).
        index: usize,
        /// The class's name.
        name: String,
    },
    /// The recording holds no task tree (it was made by another program,
    /// or stopped before the first task).
    #[error("{}: the recording holds no task tree (no topic ending in /task_tree)", path.display())]
    NoTaskTree {
        /// The file.
        path: PathBuf,
    },
}
