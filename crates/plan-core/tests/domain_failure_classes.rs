//! Failure classes a domain adds below the paper's: is-a through them,
//! handlers that catch a parent, the task tree, names read back with the
//! domain's classes and refused without them.

use prospect_designators::{Designator, Rules};
use prospect_plan_core::{
    Ctx, DomainClass, Failure, FailureClass as F, FailureClasses, PlanError, PlanResult, Plans,
    Program, Recovery, RetryCounter, with_failure_handling,
};

/// The drawer did not follow the pull.
const DRAWER_STUCK: F = F::Domain(&DomainClass::new(
    "drawer-stuck",
    &[F::ManipulationLowLevel],
));
/// Stuck because the handle came loose: below a domain class and a class
/// of the paper.
const HANDLE_LOOSE: F = F::Domain(&DomainClass::new(
    "drawer-handle-loose",
    &[DRAWER_STUCK, F::GripperLowLevel],
));
/// Declared with no parents.
const ODD: F = F::Domain(&DomainClass::new("odd-failure", &[]));

#[test]
fn is_a_goes_through_domain_classes() {
    for (class, ancestors) in [
        (
            DRAWER_STUCK,
            &[F::ManipulationLowLevel, F::Manipulation, F::LowLevel][..],
        ),
        (
            HANDLE_LOOSE,
            &[
                DRAWER_STUCK,
                F::GripperLowLevel,
                F::ManipulationLowLevel,
                F::Manipulation,
                F::LowLevel,
            ][..],
        ),
        (ODD, &[][..]),
    ] {
        assert!(class.is_a(class));
        assert!(class.is_a(F::PlanFailure), "{class}");
        assert!(class.is_recoverable());
        assert!(class.is_domain());
        for a in ancestors {
            assert!(class.is_a(*a), "{class} is a {a}");
            assert!(class.is_a_named(a.name()));
            assert!(!a.is_a(class), "{a} is not a {class}");
        }
        for not in [
            F::Navigation,
            F::Perception,
            F::HighLevel,
            F::AuthoringError,
        ] {
            assert!(!class.is_a(not), "{class} is not a {not}");
            assert!(!class.is_a_named(not.name()));
        }
    }
    assert!(!DRAWER_STUCK.is_a(HANDLE_LOOSE));
    assert!(!DRAWER_STUCK.is_a(F::GripperLowLevel));
    assert_eq!(ODD.parents(), [F::PlanFailure]);
    assert_eq!(HANDLE_LOOSE.parents(), [DRAWER_STUCK, F::GripperLowLevel]);
    assert!(!F::ManipulationLowLevel.is_domain());
}

/// A class is its name and parents: the same declaration elsewhere is the
/// same class; the same name with other parents is not.
#[test]
fn domain_classes_compare_by_value_and_sort_after_the_paper_s() {
    const AGAIN: F = F::Domain(&DomainClass::new(
        "drawer-stuck",
        &[F::ManipulationLowLevel],
    ));
    const ELSEWHERE: F = F::Domain(&DomainClass::new("drawer-stuck", &[F::Navigation]));
    assert_eq!(AGAIN, DRAWER_STUCK);
    assert!(HANDLE_LOOSE.is_a(AGAIN));
    assert_ne!(ELSEWHERE, DRAWER_STUCK);
    assert!(!HANDLE_LOOSE.is_a(ELSEWHERE));
    let mut sorted = vec![
        HANDLE_LOOSE,
        F::AuthoringError,
        DRAWER_STUCK,
        F::PlanFailure,
    ];
    sorted.sort();
    assert_eq!(
        sorted,
        [
            F::PlanFailure,
            F::AuthoringError,
            HANDLE_LOOSE,
            DRAWER_STUCK
        ]
    );
}

/// `pulling`: the handle comes loose at the first try, then the drawer
/// follows.
async fn pulling(ctx: Ctx<u32>, _d: Designator) -> PlanResult {
    let tries = ctx.with(|n| {
        *n += 1;
        *n
    });
    if tries == 1 {
        return Err(Failure::new(
            HANDLE_LOOSE,
            "the gripper slipped off the handle",
        ));
    }
    Ok(None)
}

/// `opening`: retries a manipulation low-level failure (the paper's class)
/// once.
async fn opening(ctx: Ctx<u32>, _d: Designator) -> PlanResult {
    let mut retries = RetryCounter::new(1);
    let mut unused = Designator::action("pulling");
    with_failure_handling(
        &mut unused,
        async |_: &mut Designator| ctx.perform(Designator::action("pulling")).await,
        async |_: &mut Designator, f: Failure| {
            if f.is_a(F::ManipulationLowLevel) && retries.take() {
                Recovery::Retry
            } else {
                Recovery::Fail(f)
            }
        },
    )
    .await
}

fn drawer_program() -> Program<u32> {
    let mut plans = Plans::default();
    plans.register_action("opening", opening);
    plans.register_action("pulling", pulling);
    Program::new(plans, Rules::default())
        .with_failure_classes(FailureClasses::new([HANDLE_LOOSE]).unwrap())
}

#[test]
fn a_handler_catching_a_paper_class_catches_the_domain_class_below_it() {
    let report = drawer_program()
        .perform(0, Designator::action("opening"))
        .unwrap();
    assert!(report.outcome.is_ok(), "{}", report.tree);
    assert_eq!(report.state, 2);
    let first = report.tree.find(&"opening/pulling".into()).unwrap();
    let f = first.raised_failure().unwrap();
    assert_eq!(f.class, HANDLE_LOOSE);
    assert!(f.is_a(DRAWER_STUCK));
    assert!(
        report
            .tree
            .to_text()
            .contains("drawer-handle-loose: the gripper slipped")
    );
    // A reader of the tree can name the classes it holds.
    let seen = FailureClasses::of_tree(&report.tree);
    assert_eq!(seen.domain(), [HANDLE_LOOSE, DRAWER_STUCK]);
}

#[test]
fn a_run_s_program_keeps_its_domain_s_classes() {
    let mut plans = Plans::default();
    plans.register_action("asking", async |ctx: Ctx<Option<F>>, _d: Designator| {
        let class = ctx.program().failure_classes().from_name("drawer-stuck");
        ctx.with(|s| *s = class);
        Ok(None)
    });
    let program = Program::new(plans, Rules::default())
        .with_failure_classes(FailureClasses::new([DRAWER_STUCK]).unwrap());
    let report = program.perform(None, Designator::action("asking")).unwrap();
    assert_eq!(report.state, Some(DRAWER_STUCK));
}

#[test]
fn failure_classes_refuse_what_cannot_join_the_hierarchy() {
    const CAPS: F = F::Domain(&DomainClass::new("Drawer-Stuck", &[]));
    const EMPTY: F = F::Domain(&DomainClass::new("", &[]));
    const PAPER_S: F = F::Domain(&DomainClass::new("navigation-pose-in-collision", &[]));
    const OTHER_PARENTS: F = F::Domain(&DomainClass::new("drawer-stuck", &[F::Perception]));
    const AUTHORING: F = F::Domain(&DomainClass::new("typo", &[F::AuthoringError]));
    const BELOW_BAD: F = F::Domain(&DomainClass::new("fine-name", &[CAPS]));
    for (classes, name, problem) in [
        (vec![CAPS], "Drawer-Stuck", "kebab-case"),
        (vec![EMPTY], "", "kebab-case"),
        (vec![PAPER_S], "navigation-pose-in-collision", "paper"),
        (
            vec![DRAWER_STUCK, OTHER_PARENTS],
            "drawer-stuck",
            "other parents",
        ),
        (
            vec![HANDLE_LOOSE, OTHER_PARENTS],
            "drawer-stuck",
            "other parents",
        ),
        (vec![AUTHORING], "typo", "authoring-error"),
        (vec![BELOW_BAD], "Drawer-Stuck", "kebab-case"),
    ] {
        match FailureClasses::new(classes) {
            Err(PlanError::FailureClass {
                name: n,
                problem: p,
            }) => {
                assert_eq!(n, name);
                assert!(p.contains(problem), "{p}");
            }
            other => panic!("{name}: {other:?}"),
        }
    }
    // The same class twice, and the paper's classes, are fine.
    let classes =
        FailureClasses::new([DRAWER_STUCK, F::Simple, HANDLE_LOOSE, DRAWER_STUCK]).unwrap();
    assert_eq!(classes.domain(), [DRAWER_STUCK, HANDLE_LOOSE]);
    assert_eq!(classes.iter().count(), F::ALL.len() + 2);
    assert_eq!(
        classes.parse("drawer-jammed").unwrap_err().to_string(),
        "unknown failure class \"drawer-jammed\""
    );
}

#[test]
fn failures_with_domain_classes_read_back_only_with_the_domain_s_classes() {
    let f = Failure::composite(
        "no arm opened it",
        vec![
            Failure::new(HANDLE_LOOSE, "left arm").with_detail("arm", "left"),
            Failure::new(F::ManipulationPoseUnreachable, "right arm").with_ik_residual(0.2),
        ],
    );
    let json = serde_json::to_string(&f).unwrap();
    assert!(json.contains(r#""class":"drawer-handle-loose""#), "{json}");
    let classes = FailureClasses::new([HANDLE_LOOSE]).unwrap();
    let mut de = serde_json::Deserializer::from_str(&json);
    let back = Failure::deserialize_with(&mut de, &classes).unwrap();
    assert_eq!(back, f);
    assert!(back.causes[0].is_a(F::GripperLowLevel));
    // Without them the name is an error, never another class.
    for known in [
        FailureClasses::default(),
        FailureClasses::new([DRAWER_STUCK]).unwrap(),
    ] {
        let mut de = serde_json::Deserializer::from_str(&json);
        let e = Failure::deserialize_with(&mut de, &known).unwrap_err();
        assert!(
            e.to_string()
                .contains("unknown failure class \"drawer-handle-loose\""),
            "{e}"
        );
    }
    assert!(serde_json::from_str::<Failure>(&json).is_err());
}

/// The paper's classes are written and read exactly as before.
#[test]
fn the_paper_s_failures_serialize_as_before() {
    let f = Failure::new(F::ManipulationGoalInCollision, "arm hits the shelf")
        .with_collision("r_forearm_link", "shelf_2");
    let json = serde_json::to_string(&f).unwrap();
    assert_eq!(
        json,
        r#"{"class":"manipulation-goal-in-collision","message":"arm hits the shelf","details":{"colliding_links":[["r_forearm_link","shelf_2"]]}}"#
    );
    assert_eq!(serde_json::from_str::<Failure>(&json).unwrap(), f);
    let paper = r#"{"class":"manipulation-pose-in-collision","message":"m"}"#;
    assert_eq!(
        serde_json::from_str::<Failure>(paper).unwrap().class,
        F::ManipulationGoalInCollision
    );
}
