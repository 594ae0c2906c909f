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
    let mut out = Vec::new();
    let succeeded = |s: Status| s == Status::Succeeded;
    for (fetch, _) in action_subtask(tree, parent, Some("fetching")) {
        if !succeeded(fetch.status) {
            continue;
        }
        let fetch_path = &fetch.path;
        for (pick, pick_action) in action_subtask(tree, fetch_path, Some("picking-up")) {
            if !succeeded(pick.status) {
                continue;
            }
            let Some(pick_nav) = action_task_previous_sibling(tree, fetch_path, pick, "navigating")
            else {
                continue;
            };
            let Some(pick_nav_action) = pick_nav.designator() else {
                continue;
            };
            for (deliver, _) in action_subtask(tree, parent, Some("delivering")) {
                if !succeeded(deliver.status) {
                    continue;
                }
                let deliver_path = &deliver.path;
                for (place, place_action) in action_subtask(tree, deliver_path, Some("placing")) {
                    if !succeeded(place.status) {
                        continue;
                    }
                    let Some(place_nav) =
                        action_task_previous_sibling(tree, deliver_path, place, "navigating")
                    else {
                        continue;
                    };
                    let Some(place_nav_action) = place_nav.designator() else {
                        continue;
                    };
                    out.push(FetchDeliverParams {
                        fetch_task: fetch_path.clone(),
                        deliver_task: deliver_path.clone(),
                        pick_navigating: pick_nav_action.clone(),
                        picking_up: pick_action.clone(),
                        place_navigating: place_nav_action.clone(),
                        placing: place_action.clone(),
                    });
                }
            }
        }
    }
    out
}
