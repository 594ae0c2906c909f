"""Results print as short tables (repr and str alike): an experiment report,
a projection record, a scenario run, a summary and a sweep report, each a
few lines whatever the number of runs, rollouts or configurations, with the
figures of its fields; the fields and to_dict are the full data."""

from __future__ import annotations

import dataclasses
import json
from typing import Any, List

import pytest

import prospect
from prospect import results
from prospect import sweeps as sw


def lines(value: Any) -> List[str]:
    text = repr(value)
    assert str(value) == text
    return text.splitlines()


def ci(e: prospect.Estimate, digits: int, scale: float = 1.0) -> str:
    return f"{e.value * scale:.{digits}f} [{e.ci_low * scale:.{digits}f}, {e.ci_high * scale:.{digits}f}]"


def row(text: List[str], label: str) -> str:
    [found] = [line for line in text if line.strip().startswith(label)]
    return found


@pytest.fixture(scope="module")
def report() -> prospect.ExperimentReport:
    return prospect.experiment(runs=3, run_threads=2)


def test_an_experiment_report_is_figure_7(report: prospect.ExperimentReport) -> None:
    text = lines(report)
    assert len(text) <= 12, "\n".join(text)
    assert text[0].startswith("ExperimentReport: 3 runs each way") and "without projection" in text[1]
    w, p = report.without_projection, report.with_projection
    assert row(text, "runs").split() == ["runs", "3", "3"]
    assert ci(w.success_rate, 1, 100.0) in row(text, "delivered") and ci(p.success_rate, 1, 100.0) in row(text, "delivered")
    for label, field in [("failures per run", "failures_per_run"), ("collision", "collision_failures_per_run"), ("reachability", "reachability_failures_per_run")]:
        line = row(text, label)
        a, b = getattr(w, field), getattr(p, field)
        assert ci(a, 2) in line and ci(b, 2) in line, line
        if b.value > 0 and a.value >= b.value:
            assert line.endswith(f"{a.value / b.value:.1f}x fewer"), line
    assert p.projection_wall_ms_per_object is not None and w.projection_wall_ms_per_object is None
    assert ci(p.projection_wall_ms_per_object, 1) in row(text, "projection per object")


def test_an_experiment_with_reprojection_has_a_third_column() -> None:
    report = prospect.experiment(runs=2, run_threads=2, projection=prospect.ProjectionSettings(reproject=0.02))
    text = lines(report)
    assert len(text) <= 12 and "with re-projection (> 0.02 m)" in text[1]
    assert report.with_reprojection is not None
    assert ci(report.with_reprojection.failures_per_run, 2) in row(text, "failures per run")


def test_nested_results_print_briefly_too(report: prospect.ExperimentReport) -> None:
    s = report.with_projection
    text = lines(s)
    assert len(text) == 4 + len(s.per_object) and text[0] == f"Summary: 3 runs, {s.success_rate.n} transports (95% intervals)"
    for name, o in s.per_object.items():
        assert ci(o.failures_per_run, 2) in row(text, name)
    lines(s.per_object["milk"])
    run = report.first_with
    text = lines(run)
    assert len(text) == 3 + len(run.transports) and run.tree is not None
    assert row(text, "milk").split()[1] == ("delivered" if run.transports[0].success else run.transports[0].failure)
    assert repr(run.tree) in text[-1]
    # A record of a run's projection, and the leaves: a transport, a rollout, an estimate.
    assert lines(run.projections[0])[0].startswith("ProjectionRecord: milk")
    assert repr(run.transports[0]).startswith("TransportResult(object='milk'")
    assert repr(run.projections[0].rollouts[0]).startswith("Rollout(index=0")
    assert repr(s.success_rate).startswith("Estimate(value=")


def test_a_projection_record_has_a_line_per_rollout() -> None:
    record = prospect.project(object="milk", projection=prospect.ProjectionSettings(rollouts=4))
    text = lines(record)
    assert len(text) == 3 + len(record.rollouts), "\n".join(text)
    for r in record.rollouts:
        cells = text[2 + r.index].split()
        assert cells[0] == str(r.index) and (cells[1] == "*") == (r.index == record.chosen)
        if r.parameters is not None:
            assert r.parameters.arm in cells and r.parameters.grasp in cells
        if r.cost is not None:
            assert f"{r.cost:.2f}" in cells
        assert f"{r.wall_ms:.1f}" == cells[-1]
    p = record.chosen_parameters
    assert p is not None and text[-1] == f"  chosen: rollout {record.chosen}, {p.arm} arm, {p.grasp} grasp, cost {record.rollouts[record.chosen or 0].cost:.2f}"


def test_many_rollouts_are_truncated() -> None:
    record = prospect.project(object="milk", projection=prospect.ProjectionSettings(rollouts=4))
    many = [dataclasses.replace(record.rollouts[i % 4], index=i) for i in range(1000)]
    text = lines(dataclasses.replace(record, rollouts=many, chosen=999))
    assert len(text) == 2 + results.MAX_ROWS + 2
    assert text[-2] == f"  ... {1000 - results.MAX_ROWS} more rollouts (.rollouts)" and text[-1].startswith("  chosen: rollout 999")
    none = dataclasses.replace(record, rollouts=[dataclasses.replace(r, success=False, outcome="x" * 100) for r in record.rollouts], chosen=None)
    text = lines(none)
    assert text[-1] == "  chosen: none, no rollout succeeded" and all(len(line) < 120 for line in text)


def test_a_sweep_report_has_a_row_per_configuration() -> None:
    report = sw.sweep(sw.grid(runs=2, rollouts=[1, 4]), backend="local", workers=2)
    text = lines(report)
    assert len(text) == 2 + len(report.configurations) and text[0].startswith("SweepReport: 2 configurations, 8 runs now")
    assert text[1].split()[:3] == ["runs", "rollouts", "cost"]
    for line, c in zip(text[2:], report.configurations):
        assert line.split()[:3] == ["2", str(c.config.projection.rollouts), "distance"]
        assert ci(c.with_projection.success_rate, 1, 100.0) in line and ci(c.with_projection.failures_per_run, 2) in line
    many = dataclasses.replace(report, configurations=report.configurations * 500)
    text = lines(many)
    assert len(text) == 2 + results.MAX_ROWS + 1 and text[-1] == f"  ... {1000 - results.MAX_ROWS} more configurations (.configurations)"
    # A key some configuration sets gets a column.
    c = report.configurations[0]
    other = dataclasses.replace(c, config=dataclasses.replace(c.config, projection=dataclasses.replace(c.config.projection, reproject=0.05)))
    text = lines(dataclasses.replace(report, configurations=[c, other]))
    assert text[1].split()[:4] == ["runs", "rollouts", "cost", "reproject"] and text[2].split()[3] == "-" and text[3].split()[3] == "0.05/0.5"
    text = lines(c)
    assert text[0] == f"ConfigurationResult: runs 2, rollouts 1 (key {c.config.key}, 95% intervals)" and len(text) <= 10


def test_to_dict_is_the_data_not_the_table(report: prospect.ExperimentReport) -> None:
    d = report.to_dict()
    assert d["with_projection"] == report.with_projection.to_dict() and "ExperimentReport" not in json.dumps(d)
    assert [f.name for f in dataclasses.fields(report)][:6] == ["runs", "seed", "rollouts", "cost", "without_projection", "with_projection"]
