//! Reading a recording back (the crate's one loader): its topics with their
//! schemas and message counts, and the task trees of its streams rebuilt
//! from the task-tree channels. A file cut short (a killed writer) yields
//! what it holds up to the cut, and says where it stopped.
//!
//! Failure classes are read by name: the paper's always, a domain's with
//! the [`FailureClasses`] the domain hands over ([`read_recording_with`]).
//! A class the reader was not given is
//! [`RecordError::UnknownFailureClass`], never another class.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use prospect_plan_core::{FailureClasses, TaskTree};

use crate::error::RecordError;
use crate::task_status::{TaskStatusMessage, TreeBuilder, Unreadable};
use crate::topics::{StreamName, TASK_TREE};

/// One topic of a recording.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicInfo {
    /// The schema's name (e.g. `foxglove.FrameTransforms`), empty without one.
    pub schema: String,
    /// The message encoding (`protobuf`, `json`).
    pub encoding: String,
    /// How many messages it holds.
    pub messages: usize,
}

/// What a recording holds.
#[derive(Debug, Clone)]
pub struct RecordingContents {
    /// The file.
    pub path: PathBuf,
    /// Every topic, by name.
    pub topics: BTreeMap<String, TopicInfo>,
    /// The task tree of every stream, by stream name (`reality`,
    /// `projection/milk/rollout_0`, ...), in name order.
    pub trees: BTreeMap<String, TaskTree>,
    /// Why reading stopped early, if the file was cut short.
    pub truncated: Option<String>,
}

impl RecordingContents {
    /// The trees in display order: each reality first, then its rollouts.
    pub fn ordered_trees(&self) -> Vec<(&str, &TaskTree)> {
        let mut v: Vec<(&str, &TaskTree)> =
            self.trees.iter().map(|(k, t)| (k.as_str(), t)).collect();
        v.sort_by_key(|(k, _)| {
            let s = StreamName {
                name: (*k).to_owned(),
            };
            (
                s.run().unwrap_or("").to_owned(),
                s.is_rollout(),
                rollout_order(k),
            )
        });
        v
    }
}

/// Sort key of a stream name: its text with rollout numbers compared as numbers.
fn rollout_order(name: &str) -> (String, usize) {
    match name.rsplit_once("rollout_") {
        Some((head, n)) => (head.to_owned(), n.parse().unwrap_or(usize::MAX)),
        None => (name.to_owned(), 0),
    }
}

/// Reads the recording at `path`, whose failures are of the paper's
/// classes (a domain's class is
/// [`RecordError::UnknownFailureClass`]; see [`read_recording_with`]).
pub fn read_recording(path: &Path) -> Result<RecordingContents, RecordError> {
    read_recording_with(path, &FailureClasses::default())
}

/// Reads the recording at `path`, whose failures are of the paper's classes
/// or of `classes` (those the recorded domain added, e.g.
/// `program.failure_classes()`).
pub fn read_recording_with(
    path: &Path,
    classes: &FailureClasses,
) -> Result<RecordingContents, RecordError> {
    let bytes = std::fs::read(path).map_err(|source| RecordError::Io {
        path: path.to_owned(),
        source,
    })?;
    let mcap_error = |e: mcap::McapError| RecordError::Mcap {
        path: path.to_owned(),
        message: e.to_string(),
    };
    let stream = mcap::MessageStream::new(&bytes).map_err(mcap_error)?;
    let mut topics: BTreeMap<String, TopicInfo> = BTreeMap::new();
    let mut builder = TreeBuilder::default();
    let mut truncated = None;
    let mut tree_counts: BTreeMap<String, usize> = BTreeMap::new();
    for message in stream {
        let message = match message {
            Ok(m) => m,
            Err(e) => {
                truncated = Some(e.to_string());
                break;
            }
        };
        let channel = &message.channel;
        let info = topics
            .entry(channel.topic.clone())
            .or_insert_with(|| TopicInfo {
                schema: channel
                    .schema
                    .as_ref()
                    .map(|s| s.name.clone())
                    .unwrap_or_default(),
                encoding: channel.message_encoding.clone(),
                messages: 0,
            });
        info.messages += 1;
        if StreamName::of_task_tree_topic(&channel.topic).is_some()
            && channel.topic.ends_with(TASK_TREE)
        {
            let index = tree_counts.entry(channel.topic.clone()).or_default();
            let bad = |message: String| RecordError::TaskMessage {
                path: path.to_owned(),
                topic: channel.topic.clone(),
                index: *index,
                message,
            };
            let m = TaskStatusMessage::read(&message.data, classes).map_err(|e| match e {
                Unreadable::Json(e) => bad(e.to_string()),
                Unreadable::UnknownClass(name) => RecordError::UnknownFailureClass {
                    path: path.to_owned(),
                    topic: channel.topic.clone(),
                    index: *index,
                    name,
                },
            })?;
            builder.add(&m).map_err(bad)?;
            *index += 1;
        }
    }
    if topics.is_empty() && truncated.is_some() {
        return Err(RecordError::Mcap {
            path: path.to_owned(),
            message: truncated.unwrap_or_default(),
        });
    }
    Ok(RecordingContents {
        path: path.to_owned(),
        topics,
        trees: builder.finish(),
        truncated,
    })
}
