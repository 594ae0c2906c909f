//! One recorded stream: the reality of a run, or one rollout. Its
//! key-pose recorder logs the robot's links and the objects as frame
//! transforms after every process-module call, and failures as markers and
//! log lines; its task-tree observer logs every status change as JSON and
//! keeps the stream's clock (a process-module call is made by the motion
//! task the observer last saw start, so the observer's latest time is the
//! call's time).

use std::sync::{Arc, Mutex, PoisonError};

use foxglove::schemas::{
    ArrowPrimitive, Color, Duration as FgDuration, FrameTransform, FrameTransforms, Log,
    SceneEntity, SceneUpdate, TextPrimitive, log::Level,
};
use foxglove::{Channel, RawChannel};
use nalgebra::Isometry3;
use prospect_fetch_deliver::recording::{KeyPoseRecorder, Motion, MotionEvent, RunRecorder};
use prospect_plan_core::{Failure, FailureClass, Observer, Status, TaskNode, Timestamp};
use prospect_world::World;

use crate::convert::{nanos, pose, quaternion, rgba, timestamp, vector};
use crate::shapes::{
    collision_color, entity, link_in_world, object_in_world, robot_and_object_entities,
};
use crate::task_status::TaskStatusMessage;
use crate::topics::{StreamName, WORLD_FRAME};
use crate::writer::Recording;

/// How long failure markers stay visible (simulated seconds).
pub const FAILURE_MARKER_LIFETIME_S: u32 = 3;

struct StreamState {
    name: StreamName,
    offset_ns: u64,
    now_ns: u64,
    tf: Channel<FrameTransforms>,
    failures: Channel<SceneUpdate>,
    log: Channel<Log>,
    tree: Arc<RawChannel>,
    links: Vec<(String, String)>,
    objects: Vec<(String, String)>,
    failure_count: usize,
    _scene: Channel<SceneUpdate>,
}

impl StreamState {
    fn at(&self, local_ns: u64) -> u64 {
        self.offset_ns.saturating_add(local_ns)
    }

    fn transforms(&self, world: &World, t: u64) {
        let stamp = Some(timestamp(t));
        let mut transforms = Vec::with_capacity(self.links.len() + self.objects.len());
        let mut push = |child: &str, iso: Isometry3<f64>| {
            transforms.push(FrameTransform {
                timestamp: stamp,
                parent_frame_id: WORLD_FRAME.to_owned(),
                child_frame_id: child.to_owned(),
                translation: Some(vector(&iso.translation.vector)),
                rotation: Some(quaternion(&iso.rotation)),
            });
        };
        for (link, frame) in &self.links {
            if let Ok(iso) = world.link_pose(link) {
                push(frame, iso);
            }
        }
        for (object, frame) in &self.objects {
            if let Ok(iso) = world.object_pose(object) {
                push(frame, iso);
            }
        }
        self.tf.log_with_time(&FrameTransforms { transforms }, t);
    }

    fn failure(&mut self, event: &MotionEvent<'_>, failure: &Failure, t: u64) {
        self.failure_count += 1;
        let class = failure.class.name();
        self.log.log_with_time(
            &Log {
                timestamp: Some(timestamp(t)),
                level: Level::Warning as i32,
                message: format!("{} {class}: {}", event.motion.as_str(), failure.message),
                name: self.name.name.clone(),
                file: String::new(),
                line: 0,
            },
            t,
        );
        let id = format!("{}/failure_{}", self.name.name, self.failure_count);
        let mut marker = entity(id.clone(), WORLD_FRAME.to_owned());
        marker.frame_locked = false;
        marker.timestamp = Some(timestamp(t));
        marker.lifetime = Some(FgDuration::new(FAILURE_MARKER_LIFETIME_S as i32, 0));
        // Where the robot collided: for a refused base goal, at the goal.
        let goal_world = match (event.motion, event.targets.first()) {
            (Motion::Navigate, Some(goal)) => {
                let mut w = event.world.fork();
                let yaw = goal.rotation.euler_angles().2;
                w.set_base(goal.translation.x, goal.translation.y, yaw)
                    .ok()
                    .map(|()| w)
            }
            _ => None,
        };
        let world = goal_world.as_ref().unwrap_or(event.world);
        let mut entities = vec![];
        let robot = world.statics().robot();
        for (k, (a, b)) in failure.details.colliding_links.iter().enumerate() {
            for (j, name) in [a, b].into_iter().enumerate() {
                let id = format!("{id}/collision_{k}_{j}");
                let e = match robot.model().link_index(name) {
                    Some(link) => link_in_world(world, link, id, collision_color()),
                    None => object_in_world(world, name, id, collision_color()),
                };
                entities.extend(e);
            }
        }
        let unreachable = failure.is_a(FailureClass::ManipulationPoseUnreachable)
            || failure.is_a(FailureClass::NavigationPoseUnreachable);
        let key_pose = failure
            .detail("key-pose")
            .and_then(prospect_designators::Value::as_number)
            .map(|k| k as usize);
        let target = match key_pose {
            Some(k) => event.targets.get(k),
            None => event.targets.first(),
        };
        if unreachable && let Some(target) = target {
            marker.arrows.push(ArrowPrimitive {
                pose: Some(pose(target)),
                shaft_length: 0.15,
                shaft_diameter: 0.02,
                head_length: 0.06,
                head_diameter: 0.05,
                color: Some(rgba(1.0, 0.55, 0.0, 1.0)),
            });
        }
        let at = target
            .map(|t| t.translation.vector)
            .or_else(|| {
                let b = world.state().base;
                Some(nalgebra::Vector3::new(b.x, b.y, 1.0))
            })
            .unwrap_or_default();
        let mut text_pose = Isometry3::translation(at.x, at.y, at.z + 0.25);
        text_pose.rotation = nalgebra::UnitQuaternion::identity();
        marker.texts.push(TextPrimitive {
            pose: Some(pose(&text_pose)),
            billboard: true,
            font_size: 14.0,
            scale_invariant: true,
            color: Some(text_color(failure.class)),
            text: class.to_owned(),
        });
        for e in &mut entities {
            e.timestamp = marker.timestamp;
            e.lifetime = marker.lifetime;
        }
        entities.push(marker);
        self.failures.log_with_time(
            &SceneUpdate {
                deletions: Vec::new(),
                entities,
            },
            t,
        );
    }
}

fn text_color(class: FailureClass) -> Color {
    if class.is_a(FailureClass::ManipulationGoalInCollision)
        || class.is_a(FailureClass::NavigationGoalInCollision)
    {
        rgba(1.0, 0.2, 0.2, 1.0)
    } else {
        rgba(1.0, 0.6, 0.1, 1.0)
    }
}

type Shared = Arc<Mutex<StreamState>>;

fn lock(s: &Shared) -> std::sync::MutexGuard<'_, StreamState> {
    s.lock().unwrap_or_else(PoisonError::into_inner)
}

struct KeyPoses(Shared);

impl KeyPoseRecorder for KeyPoses {
    fn motion(&mut self, event: &MotionEvent<'_>) {
        let mut s = lock(&self.0);
        let start = s.at(s.now_ns);
        let end =
            start.saturating_add(u64::try_from(event.duration.as_nanos()).unwrap_or(u64::MAX));
        match event.failure {
            None => s.transforms(event.world, end),
            Some(f) => {
                s.transforms(event.world, start);
                s.failure(event, f, start);
            }
        }
    }
}

struct TreeObserver(Shared);

impl Observer for TreeObserver {
    fn on_status(&mut self, time: Timestamp, node: &TaskNode, prev: Option<Status>, new: Status) {
        let mut s = lock(&self.0);
        s.now_ns = time.sim.0;
        let t = s.at(s.now_ns);
        let message = TaskStatusMessage::of(&s.name.name, time, node, prev, new);
        if let Ok(bytes) = serde_json::to_vec(&message) {
            s.tree
                .log_with_meta(&bytes, foxglove::PartialMetadata::with_log_time(t));
        }
        // Failures of plans (not of process modules, which the key-pose
        // recorder logs) as log lines.
        if new == Status::Failed
            && node.kind != Some(prospect_designators::Kind::Motion)
            && let Some(f) = node.raised_failure()
        {
            s.log.log_with_time(
                &Log {
                    timestamp: Some(timestamp(t)),
                    level: Level::Warning as i32,
                    message: format!("{} {}: {}", node.path, f.class.name(), f.message),
                    name: s.name.name.clone(),
                    file: String::new(),
                    line: 0,
                },
                t,
            );
        }
    }
}

/// Opens stream `name` in `recording`: its channels, the robot's and the
/// objects' entities, and the transforms of `initial`, at `offset_s`
/// simulated seconds on the recording's timeline.
pub fn open_stream(
    recording: &Recording,
    name: StreamName,
    initial: &World,
    offset_s: f64,
    robot_color: Color,
) -> Result<RunRecorder, crate::RecordError> {
    let ctx = recording.context();
    let offset_ns = nanos(offset_s);
    let scene = ctx
        .channel_builder(name.topic("scene"))
        .build::<SceneUpdate>();
    let mut entities: Vec<SceneEntity> = robot_and_object_entities(initial, &name, robot_color);
    for e in &mut entities {
        e.timestamp = Some(timestamp(offset_ns));
    }
    scene.log_with_time(
        &SceneUpdate {
            deletions: Vec::new(),
            entities,
        },
        offset_ns,
    );
    let statics = initial.statics();
    let robot = statics.robot();
    let links = robot
        .bodies()
        .iter()
        .map(|b| robot.link_name(b.link).to_owned())
        .map(|l| (l.clone(), name.frame(&l)))
        .collect();
    let objects = statics
        .objects()
        .iter()
        .map(|o| (o.name.clone(), name.frame(&o.name)))
        .collect();
    let tree = recording.task_tree_channel(&name.topic(crate::topics::TASK_TREE))?;
    let state = StreamState {
        tf: ctx.channel_builder(name.topic("tf")).build(),
        failures: ctx.channel_builder(name.topic("failures")).build(),
        log: ctx.channel_builder(name.topic("log")).build(),
        tree,
        name,
        offset_ns,
        now_ns: 0,
        links,
        objects,
        failure_count: 0,
        _scene: scene,
    };
    state.transforms(initial, offset_ns);
    let shared = Arc::new(Mutex::new(state));
    Ok(RunRecorder {
        key_poses: Box::new(KeyPoses(shared.clone())),
        observer: Box::new(TreeObserver(shared)),
    })
}
