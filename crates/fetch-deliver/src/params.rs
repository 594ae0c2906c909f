//! The parameter reader of fetch and deliver: the paper's
//! `successful_fetch_and_deliver_params` rule over a task tree, and the four
//! [`Parameters`] projection chooses from it.

use prospect_designators::{Designator, Pose};
use prospect_introspect::{action_subtask, action_task_previous_sibling};
use prospect_plan_core::{Status, TaskPath, TaskTree};
use prospect_world::BasePose;
use serde::Serialize;

use crate::plans::ArmGrasp;
use crate::pose::base_of;

/// The parameters projection chooses: the paper's four.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Parameters {
    /// Where the base stood to pick the object up.
    pub pick_base: Pose,
    /// The arm it picked with.
    pub arm: String,
    /// The grasp.
    pub grasp: String,
    /// The grasp turn (radians about the object's vertical axis) of a
    /// round object: where around it the grasp took it; 0 for others
    /// ([`SceneObject::turned_reference`](crate::scene::SceneObject::turned_reference)).
    pub grasp_turn: f64,
    /// Where the base stood to place it.
    pub place_base: Pose,
    /// Where it placed the object: the requested target, or the nearby
    /// target that delivering moved on to when the requested one failed
    /// (`None` when the placing names no target pose).
    pub place_target: Option<Pose>,
}

impl Parameters {
    /// The pick base pose as a planar pose.
    pub fn pick_base_pose(&self) -> BasePose {
        base_of(&self.pick_base)
    }

    /// The place base pose as a planar pose.
    pub fn place_base_pose(&self) -> BasePose {
        base_of(&self.place_base)
    }

    /// The arm and grasp it picked with.
    pub fn arm_grasp(&self) -> ArmGrasp {
        ArmGrasp {
            arm: self.arm.clone(),
            grasp: self.grasp.clone(),
        }
    }

    /// The parameters of a successful rollout's task tree, by introspection:
    /// the last transport [`successful_fetch_and_deliver_params`] finds.
    pub fn from_tree(tree: &TaskTree) -> Option<Parameters> {
        let found = successful_fetch_and_deliver_params(tree, &TaskPath::root());
        let p = found.last()?;
        let pose_of = |nav: &Designator| {
            nav.get_designator("location")
                .and_then(|l| l.get_pose("pose"))
                .copied()
        };
        Some(Parameters {
            pick_base: pose_of(&p.pick_navigating)?,
            arm: p.picking_up.get_symbol("arm")?.to_owned(),
            grasp: p.picking_up.get_symbol("grasp")?.to_owned(),
            grasp_turn: p.picking_up.get_number("grasp-turn").unwrap_or(0.0),
            place_base: pose_of(&p.place_navigating)?,
            place_target: p
                .placing
                .get_designator("target")
                .and_then(|t| t.get_pose("pose"))
                .copied(),
        })
    }
}

/// The parameters of one successful fetch and deliver: the action
/// designators, as grounded, of the navigation before the successful
/// pick-up, the pick-up, the navigation before the successful placing,
/// and the placing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FetchDeliverParams {
    /// The fetching task.
    pub fetch_task: TaskPath,
    /// The delivering task.
    pub deliver_task: TaskPath,
    /// The navigating action that last preceded the successful pick-up
    /// (its location is where the base stood).
    pub pick_navigating: Designator,
    /// The successful picking-up action (arm, grasp, trajectories, ...).
    pub picking_up: Designator,
    /// The navigating action that last preceded the successful placing.
    pub place_navigating: Designator,
    /// The successful placing action.
    pub placing: Designator,
}

/// The paper's rule: below `parent` (a transporting task, or the root),
/// find a succeeded fetching task with a succeeded picking-up and the
/// navigating action before it, and a succeeded delivering task with a
/// succeeded placing and the navigating action before it. Returns every
/// combination found (one per successful transport); empty means the run
/// was not successful.
///
/// ```text
/// successful_fetch_and_deliver_params(ParentTaskPath, PickNavAction, PickAction, PlaceNavAction, PlaceAction) :-
///   action_subtask(ParentTaskPath, fetching, FetchTask, FetchAction), task_path(FetchTask, FetchTaskPath),
///   action_subtask(FetchTaskPath, picking-up, PickTask, PickAction), task_outcome(PickTask, succeeded),
///   action_task_previous_sibling(FetchTaskPath, PickTask, navigating, PickNavTask), ...
/// ```
pub fn successful_fetch_and_deliver_params(
    tree: &TaskTree,
    parent: &TaskPath,
) -> Vec<FetchDeliverParams> {
    let fetches = successful_with_navigation(tree, parent, "fetching", "picking-up");
    let delivers = successful_with_navigation(tree, parent, "delivering", "placing");
    let mut out = Vec::new();
    for (fetch_path, picks) in &fetches {
        for (pick_nav, pick) in picks {
            for (deliver_path, places) in &delivers {
                for (place_nav, place) in places {
                    out.push(FetchDeliverParams {
                        fetch_task: fetch_path.clone(),
                        deliver_task: deliver_path.clone(),
                        pick_navigating: (*pick_nav).clone(),
                        picking_up: (*pick).clone(),
                        place_navigating: (*place_nav).clone(),
                        placing: (*place).clone(),
                    });
                }
            }
        }
    }
    out
}

/// Every succeeded `outer` task below `parent`, with the succeeded `inner`
/// actions below it paired with the navigating action just before each.
type WithNavigation<'t> = Vec<(TaskPath, Vec<(&'t Designator, &'t Designator)>)>;

fn successful_with_navigation<'t>(
    tree: &'t TaskTree,
    parent: &TaskPath,
    outer: &str,
    inner: &str,
) -> WithNavigation<'t> {
    action_subtask(tree, parent, Some(outer))
        .filter(|(t, _)| t.status == Status::Succeeded)
        .map(|(t, _)| {
            let pairs = action_subtask(tree, &t.path, Some(inner))
                .filter(|(n, _)| n.status == Status::Succeeded)
                .filter_map(|(n, action)| {
                    let nav = action_task_previous_sibling(tree, &t.path, n, "navigating")?;
                    Some((nav.designator()?, action))
                })
                .collect();
            (t.path.clone(), pairs)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use prospect_designators::{Kind, Pose};
    use prospect_plan_core::{Failure, FailureClass, NodeId, TaskTree, TaskTreeBuilder, Timestamp};

    use super::*;

    /// One transport: a failed pick-up from x = 1, a successful one with the
    /// right arm from x = 2, a placing from x = 5 at x = 6; `deliver` says
    /// whether the placing succeeds.
    fn transport(deliver: bool) -> TaskTree {
        let t = Timestamp::default();
        let mut b = TaskTreeBuilder::new("projection", t, None);
        let mut add = |parent: NodeId, d: Designator, ok: bool| {
            let ty = d.get_symbol("type").unwrap_or("?").to_owned();
            let id = b.create(parent, &ty, Some(Kind::Action), &ty, Some(d), t);
            b.start(id, t);
            if ok {
                b.succeed(id, None, t);
            } else {
                b.fail(id, Failure::new(FailureClass::Simple, "scripted"), t);
            }
            id
        };
        let nav = |x: f64| {
            Designator::action("navigating").with(
                "location",
                Designator::location().with("pose", Pose::from_position([x, 0.0, 0.0])),
            )
        };
        let hand = |ty: &str| {
            Designator::action(ty)
                .with("arm", "right")
                .with("grasp", "top")
        };
        let tr = add(NodeId::ROOT, Designator::action("transporting"), deliver);
        let f = add(tr, Designator::action("fetching"), true);
        add(f, nav(1.0), true);
        add(f, hand("picking-up").with("arm", "left"), false);
        add(f, nav(2.0), true);
        add(f, hand("picking-up"), true);
        let d = add(tr, Designator::action("delivering"), deliver);
        add(d, nav(5.0), true);
        let target = Designator::location().with("pose", Pose::from_position([6.0, 0.5, 0.8]));
        add(d, hand("placing").with("target", target), deliver);
        b.finish()
    }

    #[test]
    fn the_parameters_are_those_of_the_successful_pick_up_and_placing() {
        let p = Parameters::from_tree(&transport(true)).unwrap();
        assert_eq!(
            p.arm_grasp(),
            ArmGrasp {
                arm: "right".into(),
                grasp: "top".into()
            }
        );
        assert!((p.pick_base_pose().x - 2.0).abs() < 1e-12, "{p:?}");
        assert!((p.place_base_pose().x - 5.0).abs() < 1e-12, "{p:?}");
        assert_eq!(p.place_target, Some(Pose::from_position([6.0, 0.5, 0.8])));
        let found = successful_fetch_and_deliver_params(&transport(true), &TaskPath::root());
        assert_eq!(found.len(), 1);
        assert_eq!(found[0].fetch_task.as_str(), "transporting/fetching");
    }

    #[test]
    fn a_transport_that_did_not_deliver_has_no_parameters() {
        assert_eq!(Parameters::from_tree(&transport(false)), None);
        assert!(
            successful_fetch_and_deliver_params(&transport(false), &"transporting".into())
                .is_empty()
        );
    }
}
