//! The domain's own failure classes, below the paper's: what the paper's
//! names say only in general ("a manipulation low-level failure"), said of
//! the drawer. They are constants, not registered anywhere: a failure
//! carries its class, so the plans' handlers (which catch the paper's
//! `manipulation-failure`), the task tree and the statistics work with them
//! as with the paper's; [`failure_classes`] is what a reader of their names
//! (a recording, a Python process module) is handed, through
//! [`program`](crate::program)'s `failure_classes()`.

use prospect_plan_core::{DomainClass, FailureClass, FailureClasses};

/// The arm cannot reach the handle (its pre-grasp or grasp pose) from this
/// base pose: a `manipulation-pose-unreachable` of the drawer's handle.
pub const HANDLE_UNREACHABLE: FailureClass = FailureClass::Domain(&DomainClass::new(
    "drawer-handle-unreachable",
    &[FailureClass::ManipulationPoseUnreachable],
));

/// The arm holding the handle cannot follow the drawer: a key pose of the
/// pull is out of reach or in collision. A `manipulation-low-level-failure`,
/// whatever the geometric cause (the failure's details say which: an IK
/// residual or the colliding pairs).
pub const PULL_BLOCKED: FailureClass = FailureClass::Domain(&DomainClass::new(
    "drawer-pull-blocked",
    &[FailureClass::ManipulationLowLevel],
));

/// Every class the domain adds.
pub const CLASSES: [FailureClass; 2] = [HANDLE_UNREACHABLE, PULL_BLOCKED];

/// The paper's classes and the domain's ([`CLASSES`]).
pub fn failure_classes() -> FailureClasses {
    // The constants above are well formed (the test
    // `the_domain_s_classes_join_the_hierarchy` checks `FailureClasses::new`
    // accepts them), so the default is never taken.
    FailureClasses::new(CLASSES).unwrap_or_default()
}
