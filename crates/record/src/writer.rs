//! The MCAP file of a recording (foxglove SDK, zstd chunks): its own
//! foxglove context, the environment, and the recorders of the runs and
//! rollouts written into it. Messages are written as they happen; the file
//! is valid once [`Recording::close`] ran (or the recording was dropped),
//! which the CLI also does on an error and on Ctrl-C.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, PoisonError};

use foxglove::schemas::SceneUpdate;
use foxglove::{Context, McapCompression, McapWriteOptions, McapWriterHandle, RawChannel, Schema};
use prospect_fetch_deliver::recording::{
    ProjectionContext, RecorderFactory, RunRecorder, ScenarioRecorders,
};
use prospect_world::World;

use crate::error::RecordError;
use crate::shapes::{environment_entities, reality_color, rollout_color};
use crate::stream::open_stream;
use crate::task_status::{SCHEMA, SCHEMA_NAME};
use crate::topics::{ENVIRONMENT_TOPIC, StreamName};

/// An MCAP recording being written.
pub struct Recording {
    path: PathBuf,
    context: Arc<Context>,
    handle: Mutex<Option<McapWriterHandle<BufWriter<File>>>>,
    environment: Mutex<Option<foxglove::Channel<SceneUpdate>>>,
}

impl std::fmt::Debug for Recording {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recording")
            .field("path", &self.path)
            .finish()
    }
}

impl Recording {
    /// Creates (or replaces) the MCAP file at `path`.
    pub fn create(path: &Path) -> Result<Arc<Recording>, RecordError> {
        let file = File::create(path).map_err(|source| RecordError::Io {
            path: path.to_owned(),
            source,
        })?;
        let context = Context::new();
        let options = McapWriteOptions::new()
            .compression(Some(McapCompression::Zstd))
            .profile("prospect");
        let handle = context
            .mcap_writer_with_options(options)
            .create(BufWriter::new(file))
            .map_err(|e| RecordError::Write {
                path: path.to_owned(),
                message: e.to_string(),
            })?;
        Ok(Arc::new(Recording {
            path: path.to_owned(),
            context,
            handle: Mutex::new(Some(handle)),
            environment: Mutex::new(None),
        }))
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    pub(crate) fn context(&self) -> &Arc<Context> {
        &self.context
    }

    pub(crate) fn task_tree_channel(&self, topic: &str) -> Result<Arc<RawChannel>, RecordError> {
        self.context
            .channel_builder(topic)
            .message_encoding("json")
            .schema(Schema::new(
                SCHEMA_NAME,
                "jsonschema",
                SCHEMA.as_bytes().to_vec(),
            ))
            .build_raw()
            .map_err(|e| RecordError::Write {
                path: self.path.clone(),
                message: e.to_string(),
            })
    }

    /// Writes the environment of `world` on `/environment` (once per file;
    /// later calls do nothing).
    pub fn environment(&self, world: &World) {
        let mut env = self
            .environment
            .lock()
            .unwrap_or_else(PoisonError::into_inner);
        if env.is_some() {
            return;
        }
        let channel = self
            .context
            .channel_builder(ENVIRONMENT_TOPIC)
            .build::<SceneUpdate>();
        channel.log_with_time(
            &SceneUpdate {
                deletions: Vec::new(),
                entities: environment_entities(world),
            },
            0u64,
        );
        *env = Some(channel);
    }

    /// Writes metadata (`name` → key/value pairs), e.g. the command line.
    pub fn metadata(
        &self,
        name: &str,
        values: BTreeMap<String, String>,
    ) -> Result<(), RecordError> {
        let handle = self.handle.lock().unwrap_or_else(PoisonError::into_inner);
        match handle.as_ref() {
            Some(h) => h
                .write_metadata(name, values)
                .map_err(|e| self.write_error(e)),
            None => Ok(()),
        }
    }

    fn write_error(&self, e: impl std::fmt::Display) -> RecordError {
        RecordError::Write {
            path: self.path.clone(),
            message: e.to_string(),
        }
    }

    /// The recorders of one scenario run starting from `initial` (the
    /// ground truth at the start): its reality and every rollout of its
    /// projections. `run` names the run when the file holds several.
    pub fn scenario(
        self: &Arc<Self>,
        run: Option<&str>,
        initial: &World,
    ) -> Result<ScenarioRecorders, RecordError> {
        self.environment(initial);
        Ok(ScenarioRecorders {
            reality: open_stream(
                self,
                StreamName::reality(run),
                initial,
                0.0,
                reality_color(),
            )?,
            rollouts: self.rollouts(run),
        })
    }

    /// The recorders of rollouts of run `run`.
    pub fn rollouts(self: &Arc<Self>, run: Option<&str>) -> Arc<dyn RecorderFactory> {
        Arc::new(Rollouts {
            recording: self.clone(),
            run: run.map(str::to_owned),
            seen: Mutex::new(Vec::new()),
        })
    }

    /// Finishes the file: everything logged so far is in it, with its
    /// index. Later messages are dropped; closing twice does nothing.
    pub fn close(&self) -> Result<(), RecordError> {
        let handle = self
            .handle
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .take();
        match handle {
            Some(h) => h.close().map(|_| ()).map_err(|e| self.write_error(e)),
            None => Ok(()),
        }
    }
}

/// The rollout recorders of one run.
struct Rollouts {
    recording: Arc<Recording>,
    run: Option<String>,
    /// (projection index, object) in order of first rollout.
    seen: Mutex<Vec<(usize, String)>>,
}

impl RecorderFactory for Rollouts {
    fn rollout(
        &self,
        projection: &ProjectionContext,
        index: usize,
        belief: &World,
    ) -> Option<RunRecorder> {
        let nth = {
            let mut seen = self.seen.lock().unwrap_or_else(PoisonError::into_inner);
            if !seen.iter().any(|(i, _)| *i == projection.index) {
                seen.push((projection.index, projection.object.clone()));
            }
            let pos = seen
                .iter()
                .position(|(i, _)| *i == projection.index)
                .unwrap_or(0);
            seen.iter()
                .take(pos + 1)
                .filter(|(_, o)| *o == projection.object)
                .count()
        };
        self.recording.environment(belief);
        let name = StreamName::rollout(self.run.as_deref(), &projection.object, nth, index);
        open_stream(
            &self.recording,
            name,
            belief,
            projection.sim_start_s,
            rollout_color(),
        )
        .ok()
    }
}
