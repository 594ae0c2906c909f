//! Plan failures: a class, a message and the details a reasoner needs.

use std::sync::Arc;

use prospect_designators::{Pose, Value};
use serde::{Deserialize, Deserializer, Serialize};

use crate::{FailureClass, FailureClasses, TaskPath};

/// A plan failure: a value, recorded in the task tree of the task that
/// raised it and of every task it propagated through.
///
/// Its message and details are shared, not copied, by those records: a
/// clone takes no allocation. (Copied, they were three quarters of a
/// breakfast rollout's allocations: a failed place attempt's failure is
/// recorded at its motion, its reach and its place task, with the
/// colliding links and the key pose each time.)
///
/// ```
/// use prospect_plan_core::{Failure, FailureClass};
/// let f = Failure::new(FailureClass::ManipulationGoalInCollision, "arm hits the shelf")
///     .with_collision("r_forearm_link", "shelf_2")
///     .with_ik_residual(0.0);
/// assert!(f.is_a(FailureClass::Manipulation));
/// assert_eq!(f.details.colliding_links, [("r_forearm_link".to_owned(), "shelf_2".to_owned())]);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Failure {
    /// What kind of failure.
    pub class: FailureClass,
    /// A human-readable sentence.
    pub message: Arc<str>,
    /// Typed details: colliding links, IK residual, pose, ... (behind a
    /// pointer, to keep `Result<_, Failure>` small and clones cheap).
    #[serde(default)]
    pub details: Arc<FailureDetails>,
    /// The path of the task that raised the failure, set when it is first
    /// recorded. Failures seen at other tasks propagated from there.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<TaskPath>,
    /// For a [`Composite`](FailureClass::Composite) failure, the failures of
    /// the alternatives.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub causes: Vec<Failure>,
}

/// What a failure knows about its cause. Every field is optional.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct FailureDetails {
    /// Pairs of colliding bodies (e.g. a robot link and an environment
    /// link).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub colliding_links: Vec<(String, String)>,
    /// The best IK residual found, for unreachable poses.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ik_residual: Option<f64>,
    /// The pose that failed (a goal, a key pose).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pose: Option<Pose>,
    /// Anything else, by key, in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub extra: Vec<(String, Value)>,
}

impl Failure {
    /// A failure of `class` with a message and no details.
    pub fn new(class: FailureClass, message: impl Into<String>) -> Self {
        Failure {
            class,
            message: Arc::from(message.into()),
            details: Arc::default(),
            origin: None,
            causes: Vec::new(),
        }
    }

    /// A [`Composite`](FailureClass::Composite) failure of `causes`.
    pub fn composite(message: impl Into<String>, causes: Vec<Failure>) -> Self {
        Failure {
            causes,
            ..Failure::new(FailureClass::Composite, message)
        }
    }

    /// Whether the class of this failure is `class` or descends from it.
    pub fn is_a(&self, class: FailureClass) -> bool {
        self.class.is_a(class)
    }

    /// Whether plans may handle this failure (false only for authoring
    /// errors on their way out of the run).
    pub fn is_recoverable(&self) -> bool {
        self.class.is_recoverable()
    }

    /// Adds a pair of colliding bodies.
    #[must_use]
    pub fn with_collision(mut self, a: impl Into<String>, b: impl Into<String>) -> Self {
        Arc::make_mut(&mut self.details)
            .colliding_links
            .push((a.into(), b.into()));
        self
    }

    /// Sets the IK residual.
    #[must_use]
    pub fn with_ik_residual(mut self, residual: f64) -> Self {
        Arc::make_mut(&mut self.details).ik_residual = Some(residual);
        self
    }

    /// Sets the pose that failed.
    #[must_use]
    pub fn with_pose(mut self, pose: Pose) -> Self {
        Arc::make_mut(&mut self.details).pose = Some(pose);
        self
    }

    /// Adds a detail under `key`.
    #[must_use]
    pub fn with_detail(mut self, key: impl Into<String>, value: impl Into<Value>) -> Self {
        Arc::make_mut(&mut self.details)
            .extra
            .push((key.into(), value.into()));
        self
    }

    /// A failure of class `class` caused by `self` (e.g. a fetch plan
    /// turning its last navigation failure into object-unfetchable); `self`
    /// becomes the only cause.
    #[must_use]
    pub fn escalate(self, class: FailureClass, message: impl Into<String>) -> Self {
        Failure {
            causes: vec![self],
            ..Failure::new(class, message)
        }
    }

    /// The detail under `key`, if any.
    pub fn detail(&self, key: &str) -> Option<&Value> {
        self.details
            .extra
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v)
    }
}

/// A failure as serialized, its classes by name.
#[derive(Deserialize)]
struct Serialized {
    class: String,
    message: Arc<str>,
    #[serde(default)]
    details: Arc<FailureDetails>,
    #[serde(default)]
    origin: Option<TaskPath>,
    #[serde(default)]
    causes: Vec<Serialized>,
}

impl Serialized {
    fn resolve(self, classes: &FailureClasses) -> Result<Failure, crate::UnknownFailureClass> {
        Ok(Failure {
            class: classes.parse(&self.class)?,
            message: self.message,
            details: self.details,
            origin: self.origin,
            causes: self
                .causes
                .into_iter()
                .map(|c| c.resolve(classes))
                .collect::<Result<_, _>>()?,
        })
    }
}

impl Failure {
    /// Reads a failure as [`Serialize`] wrote it, its classes (and those of
    /// its causes) resolved by [`FailureClasses::parse`]: the paper's and
    /// `classes`' domain classes. A class name neither knows is an error
    /// ([`UnknownFailureClass`](crate::UnknownFailureClass)'s message),
    /// never another class.
    ///
    /// ```
    /// use prospect_plan_core::{DomainClass, Failure, FailureClass as F, FailureClasses};
    /// const PULL_BLOCKED: F =
    ///     F::Domain(&DomainClass::new("drawer-pull-blocked", &[F::ManipulationLowLevel]));
    /// let f = Failure::new(PULL_BLOCKED, "the arm cannot follow the drawer");
    /// let json = serde_json::to_value(&f).unwrap();
    /// assert_eq!(json["class"], "drawer-pull-blocked");
    ///
    /// let classes = FailureClasses::new([PULL_BLOCKED]).unwrap();
    /// assert_eq!(Failure::deserialize_with(&json, &classes).unwrap(), f);
    /// // Without the domain's classes, the name is not guessed.
    /// let e = serde_json::from_value::<Failure>(json).unwrap_err();
    /// assert_eq!(e.to_string(), "unknown failure class \"drawer-pull-blocked\"");
    /// ```
    pub fn deserialize_with<'de, D: Deserializer<'de>>(
        deserializer: D,
        classes: &FailureClasses,
    ) -> Result<Failure, D::Error> {
        Serialized::deserialize(deserializer)?
            .resolve(classes)
            .map_err(serde::de::Error::custom)
    }
}

/// The paper's classes only; see [`Failure::deserialize_with`] for a
/// domain's.
impl<'de> Deserialize<'de> for Failure {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Failure::deserialize_with(d, &FailureClasses::default())
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.class)?;
        if !self.message.is_empty() {
            write!(f, ": {}", self.message)?;
        }
        for (a, b) in &self.details.colliding_links {
            write!(f, " [{a} × {b}]")?;
        }
        if let Some(r) = self.details.ik_residual {
            write!(f, " [ik residual {r:.3e}]")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::Failure;
    use crate::FailureClass;

    /// A clone shares the message and the details (recording a failure at
    /// every task it passes copies nothing); adding a detail to one copy
    /// leaves the other as it was.
    #[test]
    fn clones_share_the_payload_until_one_changes() {
        let f = Failure::new(
            FailureClass::ManipulationGoalInCollision,
            "arm hits the shelf",
        )
        .with_collision("r_forearm_link", "shelf_2");
        let g = f.clone();
        assert!(Arc::ptr_eq(&f.message, &g.message));
        assert!(Arc::ptr_eq(&f.details, &g.details));
        let h = g.with_ik_residual(0.5);
        assert!(!Arc::ptr_eq(&f.details, &h.details));
        assert_eq!(f.details.ik_residual, None);
        assert_eq!(h.details.ik_residual, Some(0.5));
        assert_eq!(h.details.colliding_links, f.details.colliding_links);
    }

    /// The shared payload serializes as plain values, and reads back equal.
    #[test]
    fn a_failure_round_trips_through_json() {
        let f = Failure::new(FailureClass::ManipulationPoseUnreachable, "too far")
            .with_ik_residual(0.25)
            .with_detail("arm", "left");
        let json = serde_json::to_value(&f).unwrap();
        assert_eq!(json["message"], "too far");
        assert_eq!(json["details"]["ik_residual"], 0.25);
        let back: Failure = serde_json::from_value(json).unwrap();
        assert_eq!(back, f);
    }
}
