//! The task-tree channel: one JSON message per status change of a task, as
//! the plan-core observer reports it, and the trees rebuilt from them.
//!
//! Schema `prospect.TaskStatus` (JSON Schema in [`SCHEMA`], documented in
//! docs/recording.md). A task's first message (`prev` null, `status`
//! `created`) carries what never changes (parent, name, index, path, kind,
//! plan, the designator as given); later messages carry the grounded
//! designator once it is known, and the failure when the task fails.
//!
//! A failure's class is written by name, a domain's classes as the paper's.
//! Reading it back needs the domain's classes
//! ([`FailureClasses`], e.g. `Program::failure_classes`): a class name the
//! reader was not given is an error
//! ([`RecordError::UnknownFailureClass`](crate::RecordError::UnknownFailureClass)),
//! never another class.

use std::collections::BTreeMap;

use prospect_designators::{Kind, parse_designator};
use prospect_plan_core::{
    Failure, FailureClasses, NodeId, SimTime, Status, TaskNode, TaskPath, TaskTree, Timestamp,
};
use serde::{Deserialize, Serialize};

/// The schema's name on the channel.
pub const SCHEMA_NAME: &str = "prospect.TaskStatus";

/// The version of the schema this crate writes and reads.
pub const SCHEMA_VERSION: u32 = 1;

/// The JSON Schema of a task-status message.
pub const SCHEMA: &str = r##"{
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "prospect.TaskStatus",
  "description": "One status change of one task of a task tree (plan-core Observer).",
  "type": "object",
  "required": ["version", "stream", "time_s", "sim_ns", "wall_ns", "id", "path", "name", "status"],
  "properties": {
    "version": {"type": "integer", "const": 1},
    "stream": {"type": "string", "description": "reality, or projection/<object>/rollout_<i> (run_<k>/ in front in experiments)"},
    "time_s": {"type": "number", "description": "simulated seconds on the stream's own clock (a rollout starts at 0)"},
    "sim_ns": {"type": "integer", "description": "the same in nanoseconds (exact)"},
    "wall_ns": {"type": "integer", "description": "wall-clock nanoseconds since the run started"},
    "id": {"type": "integer", "description": "the task's index in its tree; the root is 0"},
    "parent": {"type": ["integer", "null"]},
    "name": {"type": "string"},
    "index": {"type": "integer", "description": "1-based index among siblings of the same name"},
    "path": {"type": "string", "description": "the task path, e.g. transporting/fetching/navigating#2; empty for the root"},
    "kind": {"enum": ["action", "object", "location", "motion", null]},
    "plan": {"type": "string"},
    "prev": {"enum": ["created", "running", "suspended", "succeeded", "failed", "evaporated", null]},
    "status": {"enum": ["created", "running", "suspended", "succeeded", "failed", "evaporated"]},
    "given": {"type": ["string", "null"], "description": "the designator as given, in the paper's syntax (creation only)"},
    "grounded": {"type": ["string", "null"], "description": "the grounded designator, in the paper's syntax"},
    "failure": {
      "type": ["object", "null"],
      "description": "the failure the task ended with",
      "properties": {
        "class": {"type": "string", "description": "failure class, e.g. manipulation-goal-in-collision, or one the domain added"},
        "message": {"type": "string"},
        "origin": {"type": ["string", "null"], "description": "path of the task that raised it"},
        "details": {"type": "object", "description": "colliding_links [[a, b]], ik_residual, pose, extra"}
      }
    }
  }
}"##;

/// One message of the task-tree channel. Its `Deserialize` knows the
/// paper's failure classes only; [`TaskStatusMessage::from_json`] reads a
/// domain's too.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TaskStatusMessage {
    /// [`SCHEMA_VERSION`].
    pub version: u32,
    /// The stream's name.
    pub stream: String,
    /// Simulated seconds on the stream's clock.
    pub time_s: f64,
    /// The same in nanoseconds (exact).
    pub sim_ns: u64,
    /// Wall nanoseconds since the run started.
    pub wall_ns: u64,
    /// The task's index.
    pub id: u32,
    /// The parent's index (creation only; `None` for the root).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parent: Option<u32>,
    /// The task's name.
    pub name: String,
    /// Index among same-named siblings.
    #[serde(default = "one")]
    pub index: u32,
    /// The task path.
    pub path: String,
    /// The designator kind.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<Kind>,
    /// The plan that ran it.
    #[serde(default)]
    pub plan: String,
    /// The status before.
    #[serde(default)]
    pub prev: Option<Status>,
    /// The status after.
    pub status: Status,
    /// The designator as given (creation only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub given: Option<String>,
    /// The grounded designator.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grounded: Option<String>,
    /// The failure.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<Failure>,
}

fn one() -> u32 {
    1
}

/// Why a message could not be read.
#[derive(Debug)]
pub(crate) enum Unreadable {
    /// Not a message of the schema.
    Json(serde_json::Error),
    /// Its failure (or a cause) names a class the reader was not given.
    UnknownClass(String),
}

/// The first class name of `failure` (a failure's JSON) or of its causes
/// that `classes` does not know.
fn unknown_class<'a>(failure: &'a serde_json::Value, classes: &FailureClasses) -> Option<&'a str> {
    if let Some(name) = failure.get("class").and_then(serde_json::Value::as_str)
        && classes.from_name(name).is_none()
    {
        return Some(name);
    }
    failure
        .get("causes")
        .and_then(serde_json::Value::as_array)
        .into_iter()
        .flatten()
        .find_map(|c| unknown_class(c, classes))
}

impl TaskStatusMessage {
    /// Reads a message from its JSON, resolving failure classes by
    /// `classes` (the paper's and a domain's). `Err` names the first class
    /// it does not know, or says how the JSON is not a message.
    ///
    /// ```
    /// use prospect_plan_core::{DomainClass, FailureClass as F, FailureClasses};
    /// use prospect_record::task_status::TaskStatusMessage;
    /// const PULL_BLOCKED: F =
    ///     F::Domain(&DomainClass::new("drawer-pull-blocked", &[F::ManipulationLowLevel]));
    /// let json = br#"{"version": 1, "stream": "reality", "time_s": 1.0, "sim_ns": 1000000000,
    ///     "wall_ns": 5, "id": 3, "name": "pulling", "path": "opening/pulling",
    ///     "prev": "running", "status": "failed",
    ///     "failure": {"class": "drawer-pull-blocked", "message": "the arm cannot follow"}}"#;
    /// let classes = FailureClasses::new([PULL_BLOCKED]).unwrap();
    /// let m = TaskStatusMessage::from_json(json, &classes).unwrap();
    /// assert_eq!(m.failure.unwrap().class, PULL_BLOCKED);
    /// let e = TaskStatusMessage::from_json(json, &FailureClasses::default()).unwrap_err();
    /// assert_eq!(e, "unknown failure class \"drawer-pull-blocked\" (read with the domain's failure classes)");
    /// ```
    pub fn from_json(data: &[u8], classes: &FailureClasses) -> Result<Self, String> {
        Self::read(data, classes).map_err(|e| match e {
            Unreadable::Json(e) => e.to_string(),
            Unreadable::UnknownClass(name) => {
                format!("unknown failure class {name:?} (read with the domain's failure classes)")
            }
        })
    }

    /// [`from_json`](Self::from_json) with the reason typed.
    pub(crate) fn read(data: &[u8], classes: &FailureClasses) -> Result<Self, Unreadable> {
        let mut value: serde_json::Value =
            serde_json::from_slice(data).map_err(Unreadable::Json)?;
        let failure = value
            .as_object_mut()
            .and_then(|o| o.remove("failure"))
            .filter(|f| !f.is_null());
        let mut message: TaskStatusMessage =
            serde_json::from_value(value).map_err(Unreadable::Json)?;
        if let Some(f) = failure {
            if let Some(name) = unknown_class(&f, classes) {
                return Err(Unreadable::UnknownClass(name.to_owned()));
            }
            message.failure =
                Some(Failure::deserialize_with(&f, classes).map_err(Unreadable::Json)?);
        }
        Ok(message)
    }

    /// The message of one observed change of `node`.
    pub fn of(
        stream: &str,
        time: Timestamp,
        node: &TaskNode,
        prev: Option<Status>,
        new: Status,
    ) -> Self {
        let created = prev.is_none();
        TaskStatusMessage {
            version: SCHEMA_VERSION,
            stream: stream.to_owned(),
            time_s: time.sim.as_secs_f64(),
            sim_ns: time.sim.0,
            wall_ns: time.wall_ns,
            id: node.id.0,
            parent: node.parent.map(|p| p.0),
            name: node.name.clone(),
            index: node.index,
            path: node.path.as_str().to_owned(),
            kind: node.kind,
            plan: node.plan.clone(),
            prev,
            status: new,
            given: if created {
                node.given.as_ref().map(ToString::to_string)
            } else {
                None
            },
            grounded: if created {
                None
            } else {
                node.grounded.as_ref().map(ToString::to_string)
            },
            failure: if new == Status::Failed {
                node.failure.clone()
            } else {
                None
            },
        }
    }
}

/// Rebuilds task trees, one per stream, from their messages in order.
#[derive(Debug, Default)]
pub struct TreeBuilder {
    streams: BTreeMap<String, BTreeMap<u32, TaskNode>>,
}

impl TreeBuilder {
    /// Adds one message; `Err` with a sentence if it makes no sense (a task
    /// changed before it was created, a designator that does not parse).
    pub fn add(&mut self, m: &TaskStatusMessage) -> Result<(), String> {
        if m.version != SCHEMA_VERSION {
            return Err(format!(
                "schema version {} (this reader reads {SCHEMA_VERSION})",
                m.version
            ));
        }
        let nodes = self.streams.entry(m.stream.clone()).or_default();
        let time = Timestamp {
            sim: SimTime(m.sim_ns),
            wall_ns: m.wall_ns,
        };
        let parse = |text: &Option<String>| match text {
            Some(t) => parse_designator(t)
                .map(Some)
                .map_err(|e| format!("designator {t:?}: {e}")),
            None => Ok(None),
        };
        if m.prev.is_none() {
            let given = parse(&m.given)?;
            let parent = m.parent.map(NodeId);
            nodes.insert(
                m.id,
                TaskNode {
                    id: NodeId(m.id),
                    parent,
                    children: Vec::new(),
                    name: m.name.clone(),
                    index: m.index,
                    path: TaskPath::new(&m.path),
                    kind: m.kind,
                    plan: m.plan.clone(),
                    status: m.status,
                    given,
                    grounded: None,
                    failure: None,
                    result: None,
                    created: time,
                    started: None,
                    ended: None,
                },
            );
            if let Some(p) = parent.and_then(|p| nodes.get_mut(&p.0)) {
                p.children.push(NodeId(m.id));
            }
            return Ok(());
        }
        let node = nodes
            .get_mut(&m.id)
            .ok_or_else(|| format!("task {} ({}) changed before it was created", m.id, m.path))?;
        node.status = m.status;
        if let Some(g) = parse(&m.grounded)? {
            node.grounded = Some(g);
        }
        if m.status == Status::Running && node.started.is_none() {
            node.started = Some(time);
        }
        if m.status.is_completed() {
            node.ended = Some(time);
        }
        if m.failure.is_some() {
            node.failure.clone_from(&m.failure);
        }
        Ok(())
    }

    /// The trees, by stream name. A tree's tasks are its messages' tasks in
    /// index order; a stream whose indices have gaps keeps its tasks up to
    /// the first gap (a recording cut short).
    pub fn finish(self) -> BTreeMap<String, TaskTree> {
        self.streams
            .into_iter()
            .map(|(stream, nodes)| {
                let mut list = Vec::with_capacity(nodes.len());
                for (i, (id, node)) in nodes.into_iter().enumerate() {
                    if id as usize != i {
                        break;
                    }
                    list.push(node);
                }
                let n = list.len();
                for node in &mut list {
                    node.children.retain(|c| c.index() < n);
                }
                (stream, TaskTree::from_nodes(list))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use prospect_designators::Designator;
    use prospect_plan_core::{FailureClass, Observer, TaskTreeBuilder};
    use std::cell::RefCell;
    use std::rc::Rc;

    #[derive(Default, Clone)]
    struct Sink(Rc<RefCell<Vec<String>>>);

    impl Observer for Sink {
        fn on_status(
            &mut self,
            time: Timestamp,
            node: &TaskNode,
            prev: Option<Status>,
            new: Status,
        ) {
            let m = TaskStatusMessage::of("reality", time, node, prev, new);
            self.0
                .borrow_mut()
                .push(serde_json::to_string(&m).unwrap_or_default());
        }
    }

    #[test]
    fn a_tree_survives_the_channel() {
        let sink = Sink::default();
        let t = Timestamp::default();
        let later = Timestamp {
            sim: SimTime(2_000_000_000),
            wall_ns: 5,
        };
        let mut b = TaskTreeBuilder::new("top-level", t, Some(Box::new(sink.clone())));
        let nav = b.create(
            NodeId::ROOT,
            "navigating",
            Some(Kind::Action),
            "navigating",
            Some(Designator::action("navigating").with("speed", 1.0)),
            t,
        );
        b.start(nav, t);
        b.set_grounded(nav, Designator::action("navigating").with("speed", 2.0));
        b.fail(
            nav,
            Failure::new(
                FailureClass::NavigationGoalInCollision,
                "base goal in collision",
            )
            .with_collision("base_link", "wall"),
            later,
        );
        let nav2 = b.create(
            NodeId::ROOT,
            "navigating",
            Some(Kind::Action),
            "navigating",
            None,
            later,
        );
        b.start(nav2, later);
        b.succeed(nav2, None, later);
        b.succeed(NodeId::ROOT, None, later);
        let original = b.finish();

        let mut rebuilt = TreeBuilder::default();
        for line in sink.0.borrow().iter() {
            let m: TaskStatusMessage =
                serde_json::from_str(line).unwrap_or_else(|e| panic!("{e}: {line}"));
            rebuilt.add(&m).unwrap_or_else(|e| panic!("{e}"));
        }
        let trees = rebuilt.finish();
        let tree = &trees["reality"];
        assert_eq!(tree.to_text(), original.to_text());
        let n = tree.get(nav).unwrap();
        assert_eq!(n.status, Status::Failed);
        assert_eq!(
            n.failure.as_ref().map(|f| f.class),
            Some(FailureClass::NavigationGoalInCollision)
        );
        assert_eq!(
            n.grounded.as_ref().and_then(|d| d.get_number("speed")),
            Some(2.0)
        );
        assert_eq!(
            n.given.as_ref().and_then(|d| d.get_number("speed")),
            Some(1.0)
        );
        assert_eq!(n.ended.map(|e| e.sim), Some(SimTime(2_000_000_000)));
        assert_eq!(tree.get(nav2).unwrap().path.as_str(), "navigating#2");
    }

    /// A domain's class in a cause is found too: read with the domain's
    /// classes it resolves, without them it is named, not replaced.
    #[test]
    fn a_domain_class_among_the_causes_is_resolved_or_named() {
        use prospect_plan_core::DomainClass;
        const STUCK: FailureClass = FailureClass::Domain(&DomainClass::new(
            "drawer-stuck",
            &[FailureClass::ManipulationLowLevel],
        ));
        let failure = Failure::new(STUCK, "the drawer did not move")
            .escalate(FailureClass::ObjectUnreachable, "no base pose worked");
        let mut b = TaskTreeBuilder::new("top-level", Timestamp::default(), None);
        b.fail(NodeId::ROOT, failure.clone(), Timestamp::default());
        let tree = b.finish();
        let root = tree.get(NodeId::ROOT).unwrap();
        let m = TaskStatusMessage::of(
            "reality",
            Timestamp::default(),
            root,
            Some(Status::Running),
            Status::Failed,
        );
        let json = serde_json::to_vec(&m).unwrap();
        let classes = FailureClasses::new([STUCK]).unwrap();
        let back = TaskStatusMessage::from_json(&json, &classes).unwrap();
        assert_eq!(back, m);
        assert_eq!(back.failure.unwrap().causes[0].class, STUCK);
        match TaskStatusMessage::read(&json, &FailureClasses::default()) {
            Err(Unreadable::UnknownClass(name)) => assert_eq!(name, "drawer-stuck"),
            other => panic!("{other:?}"),
        }
        // A message of the paper's classes reads as it always did.
        let plain: TaskStatusMessage = serde_json::from_slice(
            &serde_json::to_vec(&TaskStatusMessage {
                failure: Some(Failure::new(FailureClass::ObjectUnreachable, "x")),
                ..m.clone()
            })
            .unwrap(),
        )
        .unwrap();
        assert_eq!(
            plain.failure.map(|f| f.class),
            Some(FailureClass::ObjectUnreachable)
        );
    }

    #[test]
    fn the_schema_is_json() {
        let v: serde_json::Value = serde_json::from_str(SCHEMA).unwrap_or_default();
        assert_eq!(v["title"], SCHEMA_NAME);
    }

    #[test]
    fn a_change_before_creation_is_an_error() {
        let mut b = TreeBuilder::default();
        let m = TaskStatusMessage {
            version: 1,
            stream: "reality".into(),
            time_s: 0.0,
            sim_ns: 0,
            wall_ns: 0,
            id: 3,
            parent: None,
            name: "x".into(),
            index: 1,
            path: "x".into(),
            kind: None,
            plan: String::new(),
            prev: Some(Status::Created),
            status: Status::Running,
            given: None,
            grounded: None,
            failure: None,
        };
        assert!(b.add(&m).unwrap_err().contains("before it was created"));
    }
}
