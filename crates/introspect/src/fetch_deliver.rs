//! The paper's `successful_fetch_and_deliver_params` rule.

use prospect_designators::Designator;
use prospect_plan_core::{Status, TaskPath, TaskTree};

use crate::{action_subtask, action_task_previous_sibling};

/// The parameters of one successful fetch and deliver: the action
/// designators, as grounded, of the navigation before the successful
/// pick-up, the pick-up, the navigation before the successful placing,
/// and the placing.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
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
