"""Task trees from Python: the paper's introspection predicates and the
query language over the tree of a run."""

from __future__ import annotations

import pytest

import prospect


@pytest.fixture(scope="module")
def run() -> prospect.ScenarioRun:
    return prospect.run(prospect.Scene.breakfast(), seed=1, projection=prospect.ProjectionSettings())


def test_tasks_paths_and_statuses(run: prospect.ScenarioRun) -> None:
    tree = run.tree
    root = tree.root
    assert root.path == "" and root.parent is None and tree.find("") == root
    assert len(tree.nodes) == len(tree) == len(tree.tasks())
    assert len(tree.tasks("")) == len(tree) - 1  # below the root
    transports = [c for c in root.children if c.name == "transporting"]
    assert len(transports) == len(run.transports)
    for t, result in zip(transports, run.transports):
        assert t.kind == "action" and t.is_action and t.parent == root
        assert (t.outcome == "succeeded") == result.success or result.failure == "not-at-target"
        assert t.designator is not None and t.designator.type == "transporting"
        assert t.created_at <= (t.started_at or 0.0) <= (t.ended_at or 0.0)
        assert tree.find(t.path) == t
    with pytest.raises(KeyError, match="no task at path"):
        tree.find("transporting/flying")


def test_action_predicates(run: prospect.ScenarioRun) -> None:
    tree = run.tree
    picks = tree.action_subtask("", "picking-up")
    assert picks and all(d.type == "picking-up" for _, d in picks)
    done = [(t, d) for t, d in picks if t.outcome == "succeeded"]
    assert done and all(d["arm"] in ("left", "right") for _, d in done)
    for task, _ in done:
        nav = tree.action_task_previous_sibling(task, "navigating")
        assert nav is not None and nav.name == "navigating" and nav.parent == task.parent
        assert nav.designator is not None and "location" in nav.designator
    assert tree.last_action() is not None
    params = tree.successful_fetch_and_deliver_params(next(t.path for t in tree.root.children if t.outcome == "succeeded"))
    assert len(params) == 1
    p = params[0]
    assert p["picking_up"].type == "picking-up" and p["placing"].type == "placing"
    assert p["pick_navigating"].type == "navigating" and p["fetch_task"].endswith("fetching")


def test_failures_and_stats(run: prospect.ScenarioRun) -> None:
    tree = run.tree
    failed = [t for t in tree.nodes if t.failure is not None]
    stats = tree.failure_stats()
    assert stats["total"] == sum(t.all_failures for t in run.transports)
    assert bool(failed) == (stats["total"] > 0)
    for t in failed:
        f = t.failure
        assert f is not None and f.is_a("plan-failure") and str(f).startswith(f.failure_class)
        assert f.to_dict()["class"] == f.failure_class
        with pytest.raises(ValueError, match="unknown failure class"):
            f.is_a("no-such-class")


def test_query_language(run: prospect.ScenarioRun) -> None:
    tree = run.tree
    rows = tree.query("action_subtask(P, fetching, T, A), task_outcome(T, succeeded)")
    assert len(rows) == sum(1 for t in tree.nodes if t.name == "fetching" and t.outcome == "succeeded")
    assert all(set(r) == {"P", "T", "A"} and isinstance(r["T"], prospect.Task) and isinstance(r["A"], prospect.Designator) for r in rows)
    arms = tree.query("action_subtask(_, picking-up, T, A), task_outcome(T, succeeded), desig_value(A, arm, Arm)")
    assert {r["Arm"] for r in arms} <= {"left", "right"} and arms
    times = tree.query("task_name(T, fetching), task_ended_at(T, X)")
    assert all(isinstance(r["X"], float) for r in times)
    with pytest.raises(prospect.ParseError, match="unknown predicate"):
        tree.query("task_colour(T, red)")
    with pytest.raises(prospect.ParseError, match="syntax"):
        tree.query("action_subtask(P,")


def test_tree_to_dict_and_text(run: prospect.ScenarioRun) -> None:
    d = run.tree.to_dict()
    assert len(d["nodes"]) == len(run.tree)
    assert d["nodes"][1] == run.tree.nodes[1].to_dict()
    assert str(run.tree).splitlines()[0].startswith("breakfast")
