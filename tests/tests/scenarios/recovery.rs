//! The recovery paths of the plans (issue 4), each on a small scene of its
//! own (tests/scenes/): a blocked base location leads to relocation, an
//! unreachable grasp to another grasp or arm, an undeliverable object raises
//! object-undeliverable, an object that is nowhere raises
//! object-nowhere-to-be-found. Every check reads the task tree through the
//! introspection predicates and the query language.

use prospect_fetch_deliver::ProjectionSettings;
use prospect_fetch_deliver::scenario::{RunOptions, ScenarioRun, run_scenario};
use prospect_introspect::{action_of, task_outcome};
use prospect_plan_core::{FailureClass, Status};

use crate::common::{self, designator_of, failure_of, get, rows, task_of, tasks};

/// A small projection, so that the with-projection runs stay quick.
fn small_projection() -> ProjectionSettings {
    ProjectionSettings {
        rollouts: 4,
        max_rollouts: 4,
        ..ProjectionSettings::default()
    }
}

fn run(case: &Hopeless, seed: u64, projection: bool) -> ScenarioRun {
    let mut scene = common::scene(case.scene);
    if let Some([x, y, z]) = case.moved_to {
        scene
            .initial
            .set_object_pose("milk", nalgebra::Isometry3::translation(x, y, z))
            .unwrap();
    }
    let domain = prospect_fetch_deliver::Domain::new(scene).unwrap();
    run_scenario(
        &domain,
        RunOptions::new(seed).projecting(projection.then(small_projection)),
    )
    .unwrap()
}

#[test]
fn blocked_base_location_leads_to_relocation() {
    let domain = common::domain("blocked_base");
    let mut relocated = 0;
    // Whether a drive ends against a crate is up to the base error and the
    // base sampling: twelve seeds give several such runs.
    let seeds = 1..=12u64;
    for seed in seeds.clone() {
        let run = run_scenario(&domain, RunOptions::new(seed)).unwrap();
        let tree = &run.tree;
        // Navigations of fetching whose goal collided ...
        let blocked = rows(
            tree,
            "action_subtask(_, fetching, F), action_subtask(F, navigating, N), \
             task_failure(N, E), failure_class(E, navigation-goal-in-collision)",
        );
        let mut seen_here = false;
        for row in &blocked {
            let (fetch, nav) = (task_of(tree, get(row, "F")), task_of(tree, get(row, "N")));
            // ... are children of fetching (not of a search inside it) ...
            assert_eq!(nav.parent, Some(fetch.id), "seed {seed}: {}", nav.path);
            let f = failure_of(get(row, "E"));
            assert!(f.is_a(FailureClass::NavigationGoalInCollision));
            assert!(!f.details.colliding_links.is_empty(), "seed {seed}: {f}");
            // ... and a later navigation of the same fetch succeeded: relocation.
            let relocation = tree
                .next_siblings(nav.id)
                .filter(|s| action_of(s, Some("navigating")).is_some())
                .find(|s| task_outcome(s) == Status::Succeeded);
            if let Some(later) = relocation {
                assert!(later.id > nav.id);
                seen_here = true;
            }
        }
        // The crates block the base, not the counter or the walls: some
        // collision names a crate.
        let crates = blocked.iter().any(|row| {
            failure_of(get(row, "E"))
                .details
                .colliding_links
                .iter()
                .any(|(a, b)| a.starts_with("crate") || b.starts_with("crate"))
        });
        if seen_here {
            assert!(crates, "seed {seed}: no collision named a crate");
            relocated += 1;
        }
        // Relocation ends in a successful fetch: fetching succeeded.
        let fetched = tasks(
            tree,
            "action_subtask(_, fetching, F), task_outcome(F, succeeded)",
            "F",
        );
        assert_eq!(fetched.len(), 1, "seed {seed}:\n{tree}");
        assert!(
            run.transports[0].success,
            "seed {seed}: {:?}",
            run.transports[0]
        );
    }
    assert!(
        relocated >= 2,
        "only {relocated} of {} runs relocated after a blocked base location",
        seeds.count()
    );
}

#[test]
fn unreachable_grasp_leads_to_another_grasp_or_arm() {
    let domain = common::domain("unreachable_grasp");
    // More seeds than the other tests: a run regrasps at the base location
    // it stands at only when its first base location leaves another grasp
    // or arm reachable.
    let seeds = [1, 2, 3, 4, 5, 6];
    let mut regrasped = 0;
    for seed in seeds {
        let run = run_scenario(&domain, RunOptions::new(seed)).unwrap();
        let tree = &run.tree;
        // A pick-up that failed for a manipulation reason, followed at the
        // same base location (the same navigating before both) by the next
        // pick-up, which succeeded.
        let found = rows(
            tree,
            "action_subtask(_, fetching, F), action_subtask(F, picking-up, P1, A1), \
             task_failure(P1, E), failure_class(E, manipulation-failure), \
             action_task_next_sibling(F, P1, picking-up, P2), task_outcome(P2, succeeded), \
             action_subtask(F, picking-up, P2, A2), \
             action_task_previous_sibling(F, P1, navigating, N), \
             action_task_previous_sibling(F, P2, navigating, N)",
        );
        for row in &found {
            let f = failure_of(get(row, "E"));
            // A slipped grasp is retried the same way; that is not this path.
            assert!(
                !f.is_a(FailureClass::GripperClosedCompletely),
                "seed {seed}: {f}"
            );
            let (a1, a2) = (designator_of(get(row, "A1")), designator_of(get(row, "A2")));
            let choice = |a: &prospect_designators::Designator| {
                (
                    a.get_symbol("arm").map(str::to_owned),
                    a.get_symbol("grasp").map(str::to_owned),
                )
            };
            assert_ne!(
                choice(a1),
                choice(a2),
                "seed {seed}: the same arm and grasp again"
            );
        }
        if !found.is_empty() {
            regrasped += 1;
        }
        // The board over the milk: no top grasp ever succeeds, and those tried collide.
        let top = rows(
            tree,
            "action_subtask(_, picking-up, P, A), desig_value(A, grasp, top), task_outcome(P, O)",
        );
        for row in &top {
            assert_eq!(
                get(row, "O").as_atom(),
                Some("failed"),
                "seed {seed}: a top grasp succeeded"
            );
        }
        assert!(
            run.transports[0].success,
            "seed {seed}: {:?}\n{tree}",
            run.transports[0]
        );
    }
    assert!(
        regrasped >= 2,
        "only {regrasped} of {} runs took another grasp or arm after an unreachable one",
        seeds.len()
    );
}

/// Scenes whose transport must fail, and with which failure, at which task.
struct Hopeless {
    scene: &'static str,
    /// Where the object truly is when the run starts, if not where the scene put it.
    moved_to: Option<[f64; 3]>,
    task: &'static str,
    failure: &'static str,
}

const HOPELESS: &[Hopeless] = &[
    // A target in the far corner of a table against two walls.
    Hopeless {
        scene: "undeliverable_corner",
        moved_to: None,
        task: "delivering",
        failure: "object-undeliverable",
    },
    // The milk is on the shelf of the closed fridge, which is searched from outside.
    Hopeless {
        scene: "nowhere_fridge",
        moved_to: None,
        task: "searching",
        failure: "object-nowhere-to-be-found",
    },
    // The milk was taken to the table, behind the robot's back; the counter is searched.
    Hopeless {
        scene: "moved_away",
        moved_to: Some([-1.0, -0.8, 0.84]),
        task: "searching",
        failure: "object-nowhere-to-be-found",
    },
];

#[test]
fn hopeless_transports_raise_their_high_level_failure() {
    for case in HOPELESS {
        for projection in [false, true] {
            let r = run(case, 1, projection);
            let tree = &r.tree;
            let what = format!("{} (projection: {projection})", case.scene);
            let t = &r.transports[0];
            assert!(!t.success, "{what}: delivered");
            assert_eq!(t.failure.as_deref(), Some(case.failure), "{what}");
            // The task raised it (by is-a), and the transport failed with it.
            let raised = tasks(
                tree,
                &format!(
                    "action_subtask(_, {}, T), task_failure(T, E), failure_class(E, {})",
                    case.task, case.failure
                ),
                "T",
            );
            // Putting the object down delivers it elsewhere; its tasks are not
            // the transport's.
            let raised: Vec<_> = raised
                .into_iter()
                .filter(|t| !t.path.as_str().contains("putting-down"))
                .collect();
            assert_eq!(raised.len(), 1, "{what}:\n{tree}");
            let failed = tasks(
                tree,
                &format!(
                    "action_subtask(_, transporting, T), task_failure(T, E), failure_class(E, {})",
                    case.failure
                ),
                "T",
            );
            assert_eq!(failed.len(), 1, "{what}");
            match case.task {
                "delivering" => {
                    // Fetching worked; nothing was ever placed.
                    let fetched = tasks(
                        tree,
                        "action_subtask(_, fetching, F), task_outcome(F, succeeded)",
                        "F",
                    );
                    assert_eq!(fetched.len(), 1, "{what}");
                    // Nothing was placed at the target: the only placing
                    // that succeeded put the milk down again.
                    let placed = tasks(
                        tree,
                        "action_subtask(_, placing, P), task_outcome(P, succeeded)",
                        "P",
                    );
                    assert!(
                        placed
                            .iter()
                            .all(|p| p.path.as_str().contains("putting-down")),
                        "{what}:\n{tree}"
                    );
                }
                "searching" => {
                    // Every look failed, and nothing after the search started.
                    let seen = tasks(
                        tree,
                        "action_subtask(_, searching, S), action_subtask(S, detecting, D), \
                         task_outcome(D, succeeded)",
                        "D",
                    );
                    assert!(seen.is_empty(), "{what}");
                    let looked = tasks(tree, "action_subtask(_, detecting, D)", "D");
                    assert!(!looked.is_empty(), "{what}: never looked");
                    let fetched = tasks(tree, "action_subtask(_, fetching, F)", "F");
                    assert!(fetched.is_empty(), "{what}");
                    assert!(r.projections.is_empty(), "{what}: projected");
                }
                other => unreachable!("{other}"),
            }
        }
    }
}

#[test]
fn a_base_goal_behind_a_wall_is_unreachable() {
    use prospect_fetch_deliver::process_module::ProcessModules;
    use prospect_fetch_deliver::projection::Projection;
    use prospect_fetch_deliver::reality::SimulatedReality;
    use prospect_world::BasePose;

    // The plain room; behind its east wall (x 1.83 .. 1.98) the floor is
    // free, but no path leads there from inside.
    let scene = common::scene("moved_away");
    let domain = prospect_fetch_deliver::Domain::new(scene.clone()).unwrap();
    let outside = BasePose {
        x: 2.6,
        y: 0.1,
        yaw: std::f64::consts::PI,
    };
    let mut projection = Projection::new(
        scene.initial.fork(),
        domain.kinematics.clone(),
        scene.timing.clone(),
    );
    let mut reality = SimulatedReality::new(
        scene.initial.fork(),
        domain.kinematics.clone(),
        scene.noise.clone(),
        scene.timing.clone(),
        1,
    );
    let backends: [&mut dyn ProcessModules; 2] = [&mut projection, &mut reality];
    for pm in backends {
        let r = pm.navigate(outside);
        let f = r.expect_err("drove through the wall");
        assert!(f.is_a(FailureClass::NavigationPoseUnreachable), "{f}");
    }
}

/// The scene, if its robot's files are installed (TIAGo needs
/// example-robot-data); without them the test says so and checks nothing,
/// unless PROSPECT_REQUIRE_REFERENCES=1.
fn scene_if_installed(
    name: &str,
    needs_example_robot_data: bool,
) -> Option<prospect_fetch_deliver::Scene> {
    if needs_example_robot_data && std::env::var_os("PROSPECT_EXAMPLE_ROBOT_DATA").is_none() {
        assert!(
            std::env::var("PROSPECT_REQUIRE_REFERENCES").as_deref() != Ok("1"),
            "PROSPECT_EXAMPLE_ROBOT_DATA is not set and PROSPECT_REQUIRE_REFERENCES=1"
        );
        eprintln!(
            "skipped: PROSPECT_EXAMPLE_ROBOT_DATA is not set ({name} needs example-robot-data)"
        );
        return None;
    }
    Some(common::scene(name))
}

/// A delivery that fails for good puts the object down and frees the hand:
/// the next transport is not hampered by it, on the two-armed PR2 and on the
/// one-armed TIAGo alike, with and without projection.
#[test]
fn a_failed_delivery_puts_the_object_down_and_frees_the_hand() {
    for (name, tiago) in [
        ("undeliverable_first", false),
        ("undeliverable_first_tiago", true),
    ] {
        let Some(scene) = scene_if_installed(name, tiago) else {
            continue;
        };
        let domain = prospect_fetch_deliver::Domain::new(scene).unwrap();
        let mut delivered_cups = 0;
        for (seed, projection) in [(1, false), (2, false), (3, true)] {
            let what = format!("{name}, seed {seed}, projection {projection}");
            let r = run_scenario(
                &domain,
                RunOptions::new(seed).projecting(projection.then(small_projection)),
            )
            .unwrap();
            let tree = &r.tree;
            let (milk, cup) = (&r.transports[0], &r.transports[1]);
            assert_eq!(
                milk.failure.as_deref(),
                Some("object-undeliverable"),
                "{what}"
            );
            assert!(
                !milk.success,
                "{what}: a put-down object counts as not delivered"
            );
            // The tree says what happened: the milk was put down ...
            let put = tasks(
                tree,
                "action_subtask(transporting, putting-down, P), task_outcome(P, succeeded)",
                "P",
            );
            assert_eq!(put.len(), 1, "{what}:\n{tree}");
            // ... out of the hand before the cup's transport began ...
            assert!(milk.held_at_start.is_empty(), "{what}");
            assert!(
                cup.held_at_start.is_empty(),
                "{what}: {:?}",
                cup.held_at_start
            );
            // ... and the cup was fetched with the hand free: delivered, or
            // (its own target is hard to place at) not delivered, never
            // unfetchable.
            assert!(
                cup.success || cup.failure.as_deref() == Some("object-undeliverable"),
                "{what}: cup {:?}\n{tree}",
                cup.failure
            );
            delivered_cups += usize::from(cup.success);
        }
        assert!(
            delivered_cups >= 2,
            "{name}: {delivered_cups} of 3 cups delivered"
        );
    }
}

/// A regression: TIAGo's parked arm collides with the cereal box it holds,
/// so it can drive nowhere with it; putting down then places it from where
/// the robot stands, and the bowl and the spoon after it are fetched with
/// the hand free (breakfast_tiago, the first such seed, without projection:
/// projection finds grasps whose parked arm clears the box). TIAGo's
/// description has a carry pose that avoids this, so the test takes it out.
#[test]
fn a_robot_that_cannot_drive_with_what_it_holds_puts_it_down_where_it_stands() {
    // Gated as the scenes of this package are; the scene is in assets/.
    if scene_if_installed("undeliverable_first_tiago", true).is_none() {
        return;
    }
    let assets = common::breakfast_path()
        .parent()
        .and_then(|p| p.parent())
        .unwrap()
        .to_path_buf();
    let dir = std::env::temp_dir().join(format!("prospect-no-carry-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("scenes")).unwrap();
    std::fs::create_dir_all(dir.join("robots/tiago")).unwrap();
    for link in ["kitchen", "objects"] {
        let to = dir.join(link);
        if !to.exists() {
            std::os::unix::fs::symlink(assets.join(link), to).unwrap();
        }
    }
    let description = std::fs::read_to_string(assets.join("robots/tiago/tiago.toml")).unwrap();
    let without_carry: String = description
        .lines()
        .filter(|l| !l.starts_with("carry ="))
        .map(|l| format!("{l}\n"))
        .collect();
    assert_ne!(
        without_carry.len(),
        description.len() + 1,
        "tiago.toml has a carry pose"
    );
    std::fs::write(dir.join("robots/tiago/tiago.toml"), without_carry).unwrap();
    let path = dir.join("scenes/breakfast_tiago.toml");
    std::fs::copy(assets.join("scenes/breakfast_tiago.toml"), &path).unwrap();
    let scene = prospect_fetch_deliver::Scene::load(&path).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let domain = prospect_fetch_deliver::Domain::new(scene).unwrap();
    // The first seed whose cereal box is undeliverable.
    let r = (0..40)
        .map(|seed| run_scenario(&domain, RunOptions::new(seed)).unwrap())
        .find(|r| r.transports[2].failure.as_deref() == Some("object-undeliverable"))
        .expect("no seed in 0..40 leaves the cereal box undeliverable");
    assert_eq!(r.transports[2].object, "breakfast_cereal");
    let put = tasks(
        &r.tree,
        "action_subtask(_, putting-down, P), task_outcome(P, succeeded)",
        "P",
    );
    // The cereal box is put down (a later transport may fail the same way
    // and put its object down too).
    assert!(!put.is_empty(), "{}", r.tree);
    for t in &r.transports[3..] {
        assert!(
            t.held_at_start.is_empty(),
            "{}: {:?}",
            t.object,
            t.held_at_start
        );
    }
}

/// A retreat that fails after the object is released goes back up to the
/// pre-place pose instead, and the placing succeeds: the object stands where
/// it should (a regression: the placing failed and was tried again with the
/// object already on the table). The built-in breakfast without projection
/// has such retreats within its first seeds.
#[test]
fn a_failed_retreat_after_placing_goes_back_up_instead() {
    let domain = prospect_fetch_deliver::Domain::new(common::breakfast()).unwrap();
    let mut recovered = 0;
    for seed in 1..=40 {
        let r = run_scenario(&domain, RunOptions::new(seed)).unwrap();
        let placings = tasks(
            &r.tree,
            "action_subtask(_, placing, P), action_subtask(P, retracting, R), task_outcome(R, failed)",
            "P",
        );
        for p in placings {
            assert_eq!(p.status, Status::Succeeded, "seed {seed}: {}", r.tree);
            recovered += 1;
        }
    }
    assert!(
        recovered > 0,
        "no retreat failed in 40 runs: the test checks nothing"
    );
}
