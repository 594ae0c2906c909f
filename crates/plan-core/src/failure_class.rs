//! The failure hierarchy of the paper and CRAM, with is-a queries.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

macro_rules! classes {
    ($( $(#[$doc:meta])* $variant:ident = $name:literal : [$($parent:ident),*] ),* $(,)?) => {
        /// A class of plan failure.
        ///
        /// Classes form a small multiple-inheritance hierarchy: a leaf such as
        /// [`NavigationGoalInCollision`](Self::NavigationGoalInCollision) is a
        /// [`NavigationLowLevel`](Self::NavigationLowLevel) failure, which is
        /// both a [`LowLevel`](Self::LowLevel) and a
        /// [`Navigation`](Self::Navigation) failure; all of them are
        /// [`PlanFailure`](Self::PlanFailure)s. Handlers test with
        /// [`is_a`](Self::is_a).
        ///
        /// ```
        /// use prospect_plan_core::FailureClass as F;
        /// assert!(F::NavigationGoalInCollision.is_a(F::Navigation));
        /// assert!(F::NavigationGoalInCollision.is_a(F::LowLevel));
        /// assert!(!F::NavigationGoalInCollision.is_a(F::Manipulation));
        /// assert!(F::ObjectUnfetchable.is_a(F::HighLevel));
        /// assert_eq!(F::ManipulationGoalInCollision.name(), "manipulation-goal-in-collision");
        /// assert_eq!("manipulation-pose-in-collision".parse(), Ok(F::ManipulationGoalInCollision));
        /// ```
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum FailureClass {
            $( $(#[$doc])* $variant, )*
        }

        impl FailureClass {
            /// Every class, parents before children.
            pub const ALL: &'static [FailureClass] = &[$(FailureClass::$variant),*];

            /// The CRAM name, kebab-case.
            pub fn name(self) -> &'static str {
                match self { $(FailureClass::$variant => $name,)* }
            }

            /// The direct parents.
            pub fn parents(self) -> &'static [FailureClass] {
                match self { $(FailureClass::$variant => &[$(FailureClass::$parent),*],)* }
            }
        }
    };
}

classes! {
    /// The root of every plan failure.
    PlanFailure = "plan-failure": [],
    /// A failure of a low-level component (a process module).
    LowLevel = "low-level-failure": [PlanFailure],
    /// A failure a plan raises after its own recovery gave up.
    HighLevel = "high-level-failure": [PlanFailure],
    /// Anything about moving the base.
    Navigation = "navigation-failure": [PlanFailure],
    /// Anything about arms and grippers.
    Manipulation = "manipulation-failure": [PlanFailure],
    /// Anything about seeing and finding objects.
    Perception = "perception-failure": [PlanFailure],
    /// Low-level perception failure.
    PerceptionLowLevel = "perception-low-level-failure": [LowLevel, Perception],
    /// Low-level navigation failure.
    NavigationLowLevel = "navigation-low-level-failure": [LowLevel, Navigation],
    /// Low-level manipulation failure.
    ManipulationLowLevel = "manipulation-low-level-failure": [LowLevel, Manipulation],
    /// Low-level failure of the pan-tilt unit (the head).
    PtuLowLevel = "ptu-low-level-failure": [LowLevel, Perception],
    /// Low-level gripper failure.
    GripperLowLevel = "gripper-low-level-failure": [ManipulationLowLevel],
    /// High-level perception failure.
    PerceptionHighLevel = "perception-high-level-failure": [HighLevel, Perception],
    /// High-level navigation failure.
    NavigationHighLevel = "navigation-high-level-failure": [HighLevel, Navigation],
    /// High-level manipulation failure.
    ManipulationHighLevel = "manipulation-high-level-failure": [HighLevel, Manipulation],
    /// The perception system returned no matching object.
    PerceptionObjectNotFound = "perception-object-not-found": [PerceptionLowLevel],
    /// The navigation trajectory is blocked.
    NavigationPoseUnreachable = "navigation-pose-unreachable": [NavigationLowLevel],
    /// The navigation goal collides with the environment (the paper's
    /// navigation-pose-in-collision).
    NavigationGoalInCollision = "navigation-goal-in-collision": [NavigationLowLevel],
    /// The navigation controller finished but the goal was not reached.
    NavigationGoalNotReached = "navigation-goal-not-reached": [NavigationLowLevel],
    /// The look goal would twist the robot's neck.
    PtuGoalUnreachable = "ptu-goal-unreachable": [PtuLowLevel],
    /// No IK solution exists for a pose.
    ManipulationPoseUnreachable = "manipulation-pose-unreachable": [ManipulationLowLevel],
    /// The manipulation controller finished but the goal was not reached.
    ManipulationGoalNotReached = "manipulation-goal-not-reached": [ManipulationLowLevel],
    /// A manipulation pose collides with the environment (the paper's
    /// manipulation-pose-in-collision).
    ManipulationGoalInCollision = "manipulation-goal-in-collision": [ManipulationLowLevel],
    /// The gripper closed completely although it should hold an object.
    GripperClosedCompletely = "gripper-closed-completely": [GripperLowLevel],
    /// The object was not found despite all failure recovery.
    ObjectNowhereToBeFound = "object-nowhere-to-be-found": [PerceptionHighLevel],
    /// The object cannot be reached from any base location tried.
    ObjectUnreachable = "object-unreachable": [ManipulationHighLevel],
    /// Fetching gave up.
    ObjectUnfetchable = "object-unfetchable": [ManipulationHighLevel],
    /// Delivering gave up.
    ObjectUndeliverable = "object-undeliverable": [ManipulationHighLevel],
    /// A designator has no (more) groundings.
    DesignatorReferenceFailure = "designator-reference-failure": [PlanFailure],
    /// Every alternative of `try_in_order` / `try_all` failed; the
    /// failures are the causes.
    Composite = "composite-failure": [PlanFailure],
    /// A failure with no more specific class.
    Simple = "simple-plan-failure": [PlanFailure],
    /// Not a plan failure: an authoring mistake (see
    /// [`PlanError`](crate::PlanError)) on its way out of the run. No
    /// handler or combinator catches it.
    AuthoringError = "authoring-error": [],
}

impl FailureClass {
    /// Whether `self` is `ancestor` or descends from it.
    pub fn is_a(self, ancestor: FailureClass) -> bool {
        self == ancestor || self.parents().iter().any(|p| p.is_a(ancestor))
    }

    /// Whether plans may handle a failure of this class (everything but
    /// [`AuthoringError`](Self::AuthoringError)).
    pub fn is_recoverable(self) -> bool {
        self.is_a(FailureClass::PlanFailure)
    }

    /// The name the paper's table uses, where it differs from CRAM's.
    pub fn paper_name(self) -> &'static str {
        match self {
            FailureClass::NavigationGoalInCollision => "navigation-pose-in-collision",
            FailureClass::ManipulationGoalInCollision => "manipulation-pose-in-collision",
            c => c.name(),
        }
    }

    /// The class named `name` (its CRAM or paper name), if any.
    pub fn from_name(name: &str) -> Option<FailureClass> {
        FailureClass::ALL
            .iter()
            .copied()
            .find(|c| c.name() == name || c.paper_name() == name)
    }
}

impl std::fmt::Display for FailureClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The name is not a failure class.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownFailureClass(pub String);

impl std::fmt::Display for UnknownFailureClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "unknown failure class {:?}", self.0)
    }
}

impl std::str::FromStr for FailureClass {
    type Err = UnknownFailureClass;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        FailureClass::from_name(s).ok_or_else(|| UnknownFailureClass(s.to_owned()))
    }
}

impl Serialize for FailureClass {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for FailureClass {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        FailureClass::from_name(&name)
            .ok_or_else(|| serde::de::Error::custom(UnknownFailureClass(name)))
    }
}
