//! The failure hierarchy of the paper and CRAM, the classes a domain adds
//! to it, and is-a queries.
//!
//! A domain adds a class by declaring it as a constant: a
//! [`DomainClass`] (a name and its parents in the hierarchy) behind
//! [`FailureClass::Domain`]. Nothing is registered anywhere: the class
//! value carries its name and parents, so `is_a`, handlers, statistics
//! and recorders work with it as with the paper's. Only reading a name
//! back (a recording, a Python failure) needs to know the domain's
//! classes; the domain hands them over as a [`FailureClasses`] value.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::{PlanError, TaskTree};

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
        ///
        /// A domain adds classes of its own below any of these
        /// ([`Domain`](Self::Domain)); the value is `Copy` and compares by
        /// name and parents.
        ///
        /// ```
        /// use prospect_plan_core::{DomainClass, Failure, FailureClass as F};
        ///
        /// /// The drawer did not follow the pull.
        /// const DRAWER_STUCK: F =
        ///     F::Domain(&DomainClass::new("drawer-stuck", &[F::ManipulationLowLevel]));
        ///
        /// assert!(DRAWER_STUCK.is_a(F::ManipulationLowLevel));
        /// assert!(DRAWER_STUCK.is_a(F::Manipulation));
        /// assert!(DRAWER_STUCK.is_a(F::LowLevel));
        /// assert!(!DRAWER_STUCK.is_a(F::Navigation));
        /// assert_eq!(DRAWER_STUCK.name(), "drawer-stuck");
        /// let f = Failure::new(DRAWER_STUCK, "the drawer did not move");
        /// assert!(f.is_a(F::Manipulation) && f.is_recoverable());
        /// assert_eq!(f.to_string(), "drawer-stuck: the drawer did not move");
        /// ```
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum FailureClass {
            $( $(#[$doc])* $variant, )*
            /// A class a domain adds to the hierarchy (see [`DomainClass`]).
            /// It sorts after the paper's classes.
            Domain(&'static DomainClass),
        }

        impl FailureClass {
            /// Every class of the paper and CRAM, parents before children
            /// (no domain's class: those are in a [`FailureClasses`]).
            pub const ALL: &'static [FailureClass] = &[$(FailureClass::$variant),*];

            /// The CRAM name, kebab-case (a domain class's own name).
            pub fn name(self) -> &'static str {
                match self {
                    $(FailureClass::$variant => $name,)*
                    FailureClass::Domain(d) => d.name,
                }
            }

            /// The direct parents.
            pub fn parents(self) -> &'static [FailureClass] {
                match self {
                    $(FailureClass::$variant => &[$(FailureClass::$parent),*],)*
                    FailureClass::Domain(d) => d.parents(),
                }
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

    /// Whether `self` or one of its ancestors is named `name` (its CRAM or
    /// paper name): [`is_a`](Self::is_a) by name, which needs no list of
    /// classes, since a class carries its ancestors.
    ///
    /// ```
    /// use prospect_plan_core::{DomainClass, FailureClass as F};
    /// const HANDLE_UNREACHABLE: F =
    ///     F::Domain(&DomainClass::new("handle-unreachable", &[F::ManipulationPoseUnreachable]));
    /// assert!(HANDLE_UNREACHABLE.is_a_named("manipulation-failure"));
    /// assert!(HANDLE_UNREACHABLE.is_a_named("handle-unreachable"));
    /// assert!(F::ManipulationGoalInCollision.is_a_named("manipulation-pose-in-collision"));
    /// assert!(!HANDLE_UNREACHABLE.is_a_named("navigation-failure"));
    /// ```
    pub fn is_a_named(self, name: &str) -> bool {
        self.name() == name
            || self.paper_name() == name
            || self.parents().iter().any(|p| p.is_a_named(name))
    }

    /// Whether plans may handle a failure of this class (everything but
    /// [`AuthoringError`](Self::AuthoringError) and what descends from it).
    pub fn is_recoverable(self) -> bool {
        self.is_a(FailureClass::PlanFailure)
    }

    /// Whether a domain added this class ([`Domain`](Self::Domain)).
    pub fn is_domain(self) -> bool {
        matches!(self, FailureClass::Domain(_))
    }

    /// The name the paper's table uses, where it differs from CRAM's.
    pub fn paper_name(self) -> &'static str {
        match self {
            FailureClass::NavigationGoalInCollision => "navigation-pose-in-collision",
            FailureClass::ManipulationGoalInCollision => "manipulation-pose-in-collision",
            c => c.name(),
        }
    }

    /// The class of the paper or CRAM named `name` (its CRAM or paper
    /// name), if any. A domain's classes are found by
    /// [`FailureClasses::from_name`].
    pub fn from_name(name: &str) -> Option<FailureClass> {
        FailureClass::ALL
            .iter()
            .copied()
            .find(|c| c.name() == name || c.paper_name() == name)
    }
}

/// The parents of a domain class declared without any.
const BELOW_THE_ROOT: &[FailureClass] = &[FailureClass::PlanFailure];

/// A failure class that a domain adds to the hierarchy: its name and its
/// parents (classes of the paper or other domain classes). Declare it as a
/// constant (or a `static`) and use it as
/// [`FailureClass::Domain`]`(&CLASS)`:
///
/// ```
/// use prospect_plan_core::{DomainClass, FailureClass as F};
///
/// /// A key pose of the pull cannot be reached or collides.
/// pub const PULL_BLOCKED: F =
///     F::Domain(&DomainClass::new("drawer-pull-blocked", &[F::ManipulationLowLevel]));
/// /// The pull is blocked because the handle came loose (two parents: a
/// /// domain class and a class of the paper).
/// pub const HANDLE_LOOSE: F = F::Domain(&DomainClass::new(
///     "drawer-handle-loose",
///     &[PULL_BLOCKED, F::GripperLowLevel],
/// ));
/// assert!(HANDLE_LOOSE.is_a(PULL_BLOCKED));
/// assert!(HANDLE_LOOSE.is_a(F::GripperLowLevel));
/// assert!(HANDLE_LOOSE > F::AuthoringError); // domain classes sort last
/// ```
///
/// Two values are the same class when name and parents are equal, whoever
/// declared them. A class declared with no parents is a direct child of
/// [`PlanFailure`](FailureClass::PlanFailure). Names are kebab-case
/// (`[a-z][a-z0-9-]*`) and must differ from the paper's;
/// [`FailureClasses::new`] checks both.
#[derive(PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct DomainClass {
    name: &'static str,
    parents: &'static [FailureClass],
}

impl DomainClass {
    /// The class `name` below `parents`.
    pub const fn new(name: &'static str, parents: &'static [FailureClass]) -> Self {
        DomainClass { name, parents }
    }

    /// Its name.
    pub const fn name(&self) -> &'static str {
        self.name
    }

    /// Its direct parents ([`PlanFailure`](FailureClass::PlanFailure) if it
    /// was declared with none).
    pub fn parents(&self) -> &'static [FailureClass] {
        if self.parents.is_empty() {
            BELOW_THE_ROOT
        } else {
            self.parents
        }
    }
}

impl std::fmt::Debug for DomainClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let parents: Vec<&str> = self.parents().iter().map(|p| p.name()).collect();
        f.debug_struct("DomainClass")
            .field("name", &self.name)
            .field("parents", &parents)
            .finish()
    }
}

/// The failure classes a reader knows by name: the paper's, and the classes
/// one domain added, with their ancestors. The domain hands this value to
/// whatever reads class names back (a recording's loader, the Python
/// process-module layer), usually through
/// [`Program::failure_classes`](crate::Program::failure_classes); there is
/// no process-wide list. The default knows the paper's classes only.
///
/// ```
/// use prospect_plan_core::{DomainClass, FailureClass as F, FailureClasses};
/// const PULL_BLOCKED: F =
///     F::Domain(&DomainClass::new("drawer-pull-blocked", &[F::ManipulationLowLevel]));
/// const HANDLE_LOOSE: F =
///     F::Domain(&DomainClass::new("drawer-handle-loose", &[PULL_BLOCKED]));
///
/// // The ancestors come along: PULL_BLOCKED is known through HANDLE_LOOSE.
/// let classes = FailureClasses::new([HANDLE_LOOSE]).unwrap();
/// assert_eq!(classes.domain(), [HANDLE_LOOSE, PULL_BLOCKED]);
/// assert_eq!(classes.from_name("drawer-pull-blocked"), Some(PULL_BLOCKED));
/// assert_eq!(classes.from_name("object-unfetchable"), Some(F::ObjectUnfetchable));
/// assert_eq!(FailureClasses::default().from_name("drawer-pull-blocked"), None);
/// assert!(classes.parse("drawer-stuck").is_err());
///
/// // A name of the paper's is refused.
/// const CLASH: F = F::Domain(&DomainClass::new("object-unreachable", &[]));
/// assert!(FailureClasses::new([CLASH]).is_err());
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FailureClasses {
    domain: Vec<FailureClass>,
}

impl FailureClasses {
    /// The paper's classes, `classes` and their ancestors.
    ///
    /// `Err(PlanError::FailureClass)` if a domain class's name is not
    /// kebab-case, is a name of the paper's, is the name of another domain
    /// class with other parents, or if the class descends from
    /// [`AuthoringError`](FailureClass::AuthoringError). Classes of the
    /// paper among `classes` are ignored.
    pub fn new(classes: impl IntoIterator<Item = FailureClass>) -> Result<Self, PlanError> {
        let mut known = FailureClasses::default();
        for class in classes {
            known.add(class)?;
        }
        Ok(known)
    }

    fn add(&mut self, class: FailureClass) -> Result<(), PlanError> {
        let FailureClass::Domain(d) = class else {
            return Ok(());
        };
        let bad = |problem: &str| {
            Err(PlanError::FailureClass {
                name: d.name.to_owned(),
                problem: problem.to_owned(),
            })
        };
        if !is_kebab_case(d.name) {
            return bad("a domain class's name is kebab-case: [a-z][a-z0-9-]*");
        }
        if FailureClass::from_name(d.name).is_some() {
            return bad("a class of the paper has this name: choose another");
        }
        if class.is_a(FailureClass::AuthoringError) {
            return bad("it descends from authoring-error: a domain class is a plan failure");
        }
        match self.domain.iter().find(|c| c.name() == d.name) {
            Some(c) if *c == class => return Ok(()),
            Some(_) => return bad("another domain class has this name, with other parents"),
            None => self.domain.push(class),
        }
        for parent in d.parents() {
            self.add(*parent)?;
        }
        Ok(())
    }

    /// The domain classes of `tree`'s failures (their causes included) and
    /// their ancestors: what a reader of the tree can name without being
    /// told the domain. Where two classes of the tree share a name, the
    /// first found is kept.
    pub fn of_tree(tree: &TaskTree) -> Self {
        fn visit(known: &mut FailureClasses, f: &crate::Failure) {
            // A malformed or clashing class is left out (see above).
            known.add(f.class).ok();
            for c in &f.causes {
                visit(known, c);
            }
        }
        let mut known = FailureClasses::default();
        for node in tree.nodes() {
            if let Some(f) = &node.failure {
                visit(&mut known, f);
            }
        }
        known
    }

    /// The domain's classes, in the order given, each followed by its
    /// ancestors not listed before.
    pub fn domain(&self) -> &[FailureClass] {
        &self.domain
    }

    /// Every class known: the paper's, then the domain's.
    pub fn iter(&self) -> impl Iterator<Item = FailureClass> + '_ {
        FailureClass::ALL.iter().chain(&self.domain).copied()
    }

    /// The class named `name`: one of the paper's (by its CRAM or paper
    /// name) or of the domain's.
    pub fn from_name(&self, name: &str) -> Option<FailureClass> {
        FailureClass::from_name(name)
            .or_else(|| self.domain.iter().copied().find(|c| c.name() == name))
    }

    /// [`from_name`](Self::from_name), or the error naming what was asked.
    pub fn parse(&self, name: &str) -> Result<FailureClass, UnknownFailureClass> {
        self.from_name(name)
            .ok_or_else(|| UnknownFailureClass(name.to_owned()))
    }
}

fn is_kebab_case(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_lowercase())
        && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
}

impl std::fmt::Display for FailureClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The name is not a failure class the reader knows: neither the paper's
/// nor one of the [`FailureClasses`] it was given (a domain's class is read
/// back only with that domain's classes).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownFailureClass(pub String);

impl std::fmt::Display for UnknownFailureClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "unknown failure class {:?}", self.0)
    }
}

impl std::error::Error for UnknownFailureClass {}

impl std::str::FromStr for FailureClass {
    type Err = UnknownFailureClass;
    /// The paper's class named `s` (see [`FailureClasses::parse`] for a
    /// domain's).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        FailureClass::from_name(s).ok_or_else(|| UnknownFailureClass(s.to_owned()))
    }
}

/// By name, the paper's classes and a domain's alike.
impl Serialize for FailureClass {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// The paper's classes only: a domain's class name is an error
/// ([`UnknownFailureClass`]). Read failures with a domain's classes with
/// [`Failure::deserialize_with`](crate::Failure::deserialize_with).
impl<'de> Deserialize<'de> for FailureClass {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        FailureClass::from_name(&name)
            .ok_or_else(|| serde::de::Error::custom(UnknownFailureClass(name)))
    }
}
