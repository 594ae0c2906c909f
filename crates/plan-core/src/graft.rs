//! Grafting: recording a segment of plan that ran in a run of its own as if
//! the current task had run it.
//!
//! A segment whose inputs are known before the tasks ahead of it finish
//! (e.g. one base-location attempt of fetching, which starts from the same
//! state whatever the attempts before it did) can run ahead on another
//! thread, in a [`Program::run`](crate::Program::run) of its own. When the
//! plan reaches it, [`Ctx::graft`] appends that run's tasks under the
//! current task, with their times shifted to now and their paths (and the
//! paths their failures name) rewritten to where they would have been, and
//! advances the clock by the segment's length: the tree is the one the
//! plan would have recorded running the segment itself, provided the
//! segment started from the state the plan is in (the caller checks that).

use std::collections::HashMap;

use crate::{
    Ctx, Failure, NodeId, PlanError, Report, SimTime, Status, TaskNode, TaskPath, TaskTree,
    TaskTreeBuilder, Timestamp,
};

/// Where the tasks of a grafted segment went: their paths in the segment's
/// own run, mapped to their paths in the tree they were grafted into.
#[derive(Debug, Default)]
pub(crate) struct PathMap(HashMap<TaskPath, TaskPath>);

impl PathMap {
    /// `failure` (and its causes) with origins rewritten to the grafted
    /// paths.
    fn rewrite(&self, failure: &mut Failure) {
        if let Some(origin) = &failure.origin
            && let Some(p) = self.0.get(origin)
        {
            failure.origin = Some(p.clone());
        }
        for cause in &mut failure.causes {
            self.rewrite(cause);
        }
    }
}

fn shifted(t: Timestamp, at: Timestamp) -> Timestamp {
    Timestamp {
        sim: SimTime(t.sim.0.saturating_add(at.sim.0)),
        wall_ns: t.wall_ns.saturating_add(at.wall_ns),
    }
}

impl TaskTreeBuilder {
    /// Appends the tasks of `segment` (a finished run's tree; its root is
    /// left out) under `parent`, as if they had started at `at`: times
    /// shifted by `at`, ids after the tasks recorded so far, the root's
    /// children numbered after `parent`'s children of the same name, paths
    /// and failure origins rewritten. The observer hears of each grafted
    /// task's creation, start and end, task by task.
    pub(crate) fn graft(&mut self, parent: NodeId, segment: TaskTree, at: Timestamp) -> PathMap {
        let nodes = match segment.into_nodes() {
            Ok(nodes) => nodes,
            Err(shared) => shared.nodes().to_vec(),
        };
        let Some(parent_path) = self.node(parent).map(|n| n.path.clone()) else {
            return PathMap::default();
        };
        let first = self.nodes.len();
        let id_of = |old: NodeId| -> NodeId {
            if old == NodeId::ROOT {
                parent
            } else {
                NodeId(u32::try_from(first + old.index() - 1).unwrap_or(u32::MAX))
            }
        };
        let mut map = PathMap::default();
        map.0.insert(TaskPath::root(), parent_path.clone());
        let mut grafted: Vec<TaskNode> = Vec::with_capacity(nodes.len().saturating_sub(1));
        for mut node in nodes.into_iter().skip(1) {
            let old_parent = node.parent.unwrap_or(NodeId::ROOT);
            let new_parent = id_of(old_parent);
            if old_parent == NodeId::ROOT {
                node.index = self
                    .nodes
                    .get(parent.index())
                    .map(|p| &p.children)
                    .into_iter()
                    .flatten()
                    .rev()
                    .filter_map(|c| {
                        let i = c.index();
                        self.nodes
                            .get(i)
                            .or_else(|| grafted.get(i.checked_sub(first)?))
                    })
                    .find(|c| c.name == node.name)
                    .map_or(1, |c| c.index.saturating_add(1));
            }
            let new_parent_path = if new_parent == parent {
                parent_path.clone()
            } else {
                grafted
                    .get(new_parent.index().saturating_sub(first))
                    .map(|p| p.path.clone())
                    .unwrap_or_default()
            };
            let path = new_parent_path.child(&node.name, node.index);
            map.0.insert(node.path.clone(), path.clone());
            node.id = id_of(node.id);
            node.parent = Some(new_parent);
            node.children = node.children.iter().map(|&c| id_of(c)).collect();
            node.path = path;
            node.created = shifted(node.created, at);
            node.started = node.started.map(|t| shifted(t, at));
            node.ended = node.ended.map(|t| shifted(t, at));
            if new_parent == parent
                && let Some(p) = self.nodes.get_mut(parent.index())
            {
                p.children.push(node.id);
            }
            grafted.push(node);
        }
        for node in &mut grafted {
            if let Some(f) = &mut node.failure {
                map.rewrite(f);
            }
        }
        for node in grafted {
            let id = node.id;
            let (created, started, ended, status) =
                (node.created, node.started, node.ended, node.status);
            self.nodes.push(node);
            self.notify(id, created, None, Status::Created);
            if let Some(t) = started {
                self.notify(id, t, Some(Status::Created), Status::Running);
            }
            if let Some(t) = ended {
                self.notify(id, t, Some(Status::Running), status);
            }
        }
        map
    }
}

impl<S: 'static> Ctx<S> {
    /// Records `segment` — a finished [`Program::run`](crate::Program::run)
    /// of a segment of this plan, started from the state this run is in
    /// now — as if this task had run it here: its tasks become children of
    /// this task (times shifted to now, paths and failure origins rewritten),
    /// the clock advances by the segment's length, `adopt` takes the state
    /// the segment left (e.g. its world fork) into this run's state, and the
    /// segment's outcome is returned as this code's own.
    ///
    /// The result is the tree the plan would have recorded running the
    /// segment itself if the segment is a function of the state it started
    /// from, and never looks at the absolute time. Only where no other
    /// branch of this run waits on the clock (not inside `par`): otherwise
    /// an authoring error.
    ///
    /// ```
    /// use prospect_designators::Designator;
    /// use prospect_plan_core::{Ctx, Failure, FailureClass, PlanResult, Plans, Program, RunConfig};
    /// use std::time::Duration;
    ///
    /// async fn step(ctx: Ctx<u32>, d: Designator) -> PlanResult {
    ///     ctx.sleep(Duration::from_secs(1)).await;
    ///     ctx.with(|n| *n += 1);
    ///     if d.get_number("fail").is_some() {
    ///         return Err(Failure::new(FailureClass::ManipulationPoseUnreachable, "no"));
    ///     }
    ///     Ok(None)
    /// }
    /// let mut plans = Plans::default();
    /// plans.register_motion("stepping", step);
    /// let program = Program::new(plans, Default::default());
    /// let segment = async |ctx: Ctx<u32>| {
    ///     ctx.perform(Designator::motion("stepping")).await?;
    ///     ctx.perform(Designator::motion("stepping").with("fail", 1.0)).await
    /// };
    /// // The segment run apart (e.g. ahead, on another thread), then grafted ...
    /// let apart = program.run(0u32, RunConfig::default(), segment).unwrap();
    /// let grafted = program
    ///     .run(0u32, RunConfig::default(), async |ctx: Ctx<u32>| {
    ///         ctx.perform(Designator::motion("stepping")).await?;
    ///         ctx.graft(apart, |mine, theirs| *mine += theirs)
    ///     })
    ///     .unwrap();
    /// // ... records what running it in place records.
    /// let inline = program
    ///     .run(0u32, RunConfig::default(), async |ctx: Ctx<u32>| {
    ///         ctx.perform(Designator::motion("stepping")).await?;
    ///         segment(ctx).await
    ///     })
    ///     .unwrap();
    /// assert_eq!(grafted.state, 3);
    /// assert_eq!(grafted.end.sim, inline.end.sim);
    /// assert_eq!(grafted.outcome, inline.outcome);
    /// let paths = |r: &prospect_plan_core::Report<u32>| {
    ///     r.tree.nodes().iter().map(|n| (n.path.to_string(), n.status, n.ended.map(|t| t.sim)))
    ///         .collect::<Vec<_>>()
    /// };
    /// assert_eq!(paths(&grafted), paths(&inline));
    /// ```
    pub fn graft<T>(
        &self,
        segment: Report<S, T>,
        adopt: impl FnOnce(&mut S, S),
    ) -> Result<T, Failure> {
        if self.run.clock.has_timers() {
            return Err(self.authoring_error(PlanError::GraftWhileWaiting));
        }
        let at = self.run.clock.now();
        let map = self
            .run
            .tree
            .borrow_mut()
            .graft(self.task, segment.tree, at);
        self.run
            .clock
            .advance_to(SimTime(at.sim.0.saturating_add(segment.end.sim.0)));
        self.with(|s| adopt(s, segment.state));
        segment.outcome.map_err(|mut f| {
            // The segment's root gave an origin-less failure its own (empty)
            // path; here it is still origin-less, as it would have been.
            if f.origin.as_ref().is_some_and(TaskPath::is_root) {
                f.origin = None;
            }
            map.rewrite(&mut f);
            f
        })
    }
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use prospect_designators::Designator;

    use crate::{
        Ctx, Failure, FailureClass, PlanResult, Plans, Program, Recovery, RunConfig, TaskTree,
        with_failure_handling,
    };

    async fn step(ctx: Ctx<Vec<u32>>, d: Designator) -> PlanResult {
        let n = d.get_number("n").unwrap_or(0.0) as u32;
        ctx.sleep(Duration::from_millis(u64::from(n) * 10 + 5))
            .await;
        ctx.with(|s| s.push(n));
        if n % 3 != 2 {
            return Err(Failure::new(
                FailureClass::ManipulationPoseUnreachable,
                "odd",
            ));
        }
        Ok(None)
    }

    async fn attempt(ctx: Ctx<Vec<u32>>, n: u32) -> PlanResult {
        ctx.perform(Designator::action("trying").with("n", f64::from(n)))
            .await
    }

    async fn trying(ctx: Ctx<Vec<u32>>, d: Designator) -> PlanResult {
        let n = d.get_number("n").unwrap_or(0.0);
        ctx.perform(Designator::motion("stepping").with("n", n))
            .await?;
        ctx.perform(Designator::motion("stepping").with("n", n + 1.0))
            .await
    }

    fn program() -> Program<Vec<u32>> {
        let mut plans = Plans::default();
        plans.register_motion("stepping", step);
        plans.register_action("trying", trying);
        Program::new(plans, Default::default())
    }

    /// Every field of every node but the wall-clock times.
    fn shape(tree: &TaskTree) -> Vec<String> {
        tree.nodes()
            .iter()
            .map(|n| {
                format!(
                    "{:?} {:?} {:?} {} {} {} {:?} {:?} {:?} {:?} {:?} {:?}",
                    n.id,
                    n.parent,
                    n.children,
                    n.name,
                    n.index,
                    n.path,
                    n.status,
                    n.failure,
                    n.result,
                    n.created.sim,
                    n.started.map(|t| t.sim),
                    n.ended.map(|t| t.sim)
                )
            })
            .collect()
    }

    /// A retry loop whose attempts are grafted from runs of their own
    /// records exactly what the loop running them in place records: the
    /// same tasks, paths, sibling numbers, failures (origins included),
    /// times, outcome and state.
    #[test]
    fn grafted_attempts_record_what_attempts_in_place_record() {
        let program = program();
        let run = |grafted: bool| {
            let p = program.clone();
            program
                .run(
                    Vec::new(),
                    RunConfig::default(),
                    async move |ctx: Ctx<Vec<u32>>| {
                        ctx.perform(Designator::motion("stepping").with("n", 2.0))
                            .await?;
                        let mut n = 0u32;
                        with_failure_handling(
                            &mut n,
                            async |n: &mut u32| {
                                if grafted {
                                    let apart = p
                                        .run(Vec::new(), RunConfig::default(), {
                                            let n = *n;
                                            async move |c: Ctx<Vec<u32>>| attempt(c, n).await
                                        })
                                        .map_err(|e| ctx.authoring_error(e))?;
                                    ctx.graft(apart, |mine, theirs| mine.extend(theirs))
                                } else {
                                    attempt(ctx.clone(), *n).await
                                }
                            },
                            async |n: &mut u32, f: Failure| {
                                *n += 1;
                                if *n < 6 {
                                    Recovery::Retry
                                } else {
                                    Recovery::Fail(
                                        f.escalate(FailureClass::ObjectUnreachable, "gave up"),
                                    )
                                }
                            },
                        )
                        .await
                    },
                )
                .unwrap()
        };
        let (inline, grafted) = (run(false), run(true));
        assert_eq!(shape(&grafted.tree), shape(&inline.tree));
        assert_eq!(grafted.outcome, inline.outcome);
        assert_eq!(grafted.state, inline.state);
        assert_eq!(grafted.end.sim, inline.end.sim);
        assert!(
            inline
                .tree
                .nodes()
                .iter()
                .any(|n| n.path.as_str() == "trying#3/stepping#2"
                    && n.failure
                        .as_ref()
                        .and_then(|f| f.origin.as_ref())
                        .map(|o| o.as_str())
                        == Some("trying#3/stepping#2")),
            "the attempts are numbered siblings"
        );
    }

    /// Grafting while another branch waits on the clock is an authoring
    /// error, not a silently wrong clock.
    #[test]
    fn grafting_inside_par_is_an_authoring_error() {
        let program = program();
        let apart = program
            .run(
                Vec::new(),
                RunConfig::default(),
                async |c: Ctx<Vec<u32>>| attempt(c, 1).await,
            )
            .unwrap();
        let r = program.run(
            Vec::new(),
            RunConfig::default(),
            async move |ctx: Ctx<Vec<u32>>| {
                let waiting: std::pin::Pin<Box<dyn std::future::Future<Output = PlanResult>>> =
                    Box::pin(ctx.perform(Designator::motion("stepping").with("n", 2.0)));
                let c = ctx.clone();
                let grafting: std::pin::Pin<Box<dyn std::future::Future<Output = PlanResult>>> =
                    Box::pin(async move { c.graft(apart, |_, _| {}) });
                crate::par([waiting, grafting]).await
            },
        );
        assert!(
            matches!(r, Err(crate::PlanError::GraftWhileWaiting)),
            "{r:?}"
        );
    }
}
