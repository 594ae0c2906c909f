"""Recordings read back by an independent reader (the `mcap` package from
PyPI): topics, schemas, message counts; a projected run holds every rollout
and the execution; an interrupted recording is still a valid file; and the
HTML report renders its charts and map in headless Chromium."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import time
from collections import Counter, defaultdict
from pathlib import Path

import pytest

from conftest import REPO, missing

mcap_reader = pytest.importorskip("mcap.reader")


def prospect_bin() -> Path:
    env = os.environ.get("PROSPECT_BIN")
    candidates = [Path(env)] if env else []
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    candidates += [target / "release" / "prospect", target / "debug" / "prospect"]
    for c in candidates:
        if c.is_file():
            return c
    missing("the prospect binary (set PROSPECT_BIN or build prospect-cli)")
    raise AssertionError("unreachable")


def prospect(*args: str, timeout: float = 600) -> subprocess.CompletedProcess[str]:
    r = subprocess.run([str(prospect_bin()), *args], capture_output=True, text=True, timeout=timeout)
    assert r.returncode == 0, f"prospect {' '.join(args)} exited {r.returncode}: {r.stderr}"
    return r


def read(path: Path) -> tuple[dict[str, Counter[str]], dict[str, list[dict]], dict[str, tuple[str, str]]]:
    """Per topic: message count; per task-tree topic: its decoded messages;
    per topic: (schema name, encoding). Reads through the summary index, so a
    file without a valid footer fails here."""
    counts: Counter[str] = Counter()
    trees: dict[str, list[dict]] = defaultdict(list)
    schemas: dict[str, tuple[str, str]] = {}
    with open(path, "rb") as f:
        reader = mcap_reader.make_reader(f)
        summary = reader.get_summary()
        assert summary is not None, f"{path}: no summary (the file was not closed)"
        for schema, channel, message in reader.iter_messages(log_time_order=True):
            counts[channel.topic] += 1
            schemas[channel.topic] = (schema.name if schema else "", channel.message_encoding)
            if channel.topic.endswith("/task_tree"):
                trees[channel.topic].append(json.loads(message.data))
        # The summary's statistics agree with what we read.
        assert summary.statistics is not None
        assert summary.statistics.message_count == sum(counts.values())
    return counts, trees, schemas  # type: ignore[return-value]


def check_stream(prefix: str, counts: Counter[str], trees: dict[str, list[dict]], schemas: dict[str, tuple[str, str]]) -> list[dict]:
    assert schemas[f"{prefix}/tf"] == ("foxglove.FrameTransforms", "protobuf")
    assert schemas[f"{prefix}/scene"] == ("foxglove.SceneUpdate", "protobuf")
    assert schemas[f"{prefix}/task_tree"] == ("prospect.TaskStatus", "json")
    assert counts[f"{prefix}/scene"] == 1
    msgs = trees[f"{prefix}/task_tree"]
    created = [m for m in msgs if m["prev"] is None]
    # One creation per task, ids 0..n-1, and every task ends completed.
    assert sorted(m["id"] for m in created) == list(range(len(created)))
    final = {m["id"]: m["status"] for m in msgs}
    assert set(final.values()) <= {"succeeded", "failed", "evaporated"}
    # A key pose at the start and after every process-module call: at least
    # one per motion task that succeeded (each calls the process modules once).
    motions = {m["id"] for m in created if m.get("kind") == "motion"}
    succeeded = [i for i in motions if final[i] == "succeeded"]
    failed = [i for i in motions if final[i] == "failed"]
    assert counts[f"{prefix}/tf"] >= len(succeeded) + 1
    # Failed process-module calls are drawn and logged (a motion may also fail
    # after its call, e.g. detecting the wrong object).
    assert counts.get(f"{prefix}/failures", 0) <= len(failed)
    assert counts.get(f"{prefix}/log", 0) >= counts.get(f"{prefix}/failures", 0)
    return msgs


def test_projection_recording_holds_every_rollout(tmp_path: Path) -> None:
    out = tmp_path / "project.mcap"
    r = prospect("project", "--object", "milk", "--rollouts", "4", "--max-rollouts", "4", "--json", "--record", str(out))
    record = json.loads(r.stdout)
    counts, trees, schemas = read(out)
    assert schemas["/environment"] == ("foxglove.SceneUpdate", "protobuf")
    rollouts = {t.split("/")[3] for t in counts if t.startswith("/projection/milk/")}
    assert rollouts == {f"rollout_{i}" for i in range(len(record["rollouts"]))}
    assert sum(n for t, n in counts.items() if t.endswith("/failures")) > 0
    for ro in record["rollouts"]:
        msgs = check_stream(f"/projection/milk/rollout_{ro['index']}", counts, trees, schemas)
        root = [m for m in msgs if m["id"] == 0][-1]
        assert (root["status"] == "succeeded") == ro["success"]
        failures = [m for m in msgs if m["status"] == "failed" and m.get("failure") and m["failure"].get("origin", m["path"]) == m["path"]]
        assert len(failures) == ro["failures"]


def test_projected_run_holds_every_rollout_and_the_execution(tmp_path: Path) -> None:
    out = tmp_path / "run.mcap"
    r = prospect("run", "--projection", "--json", "--no-tree", "--record", str(out))
    run = json.loads(r.stdout)
    counts, trees, schemas = read(out)
    check_stream("/reality", counts, trees, schemas)
    for t in run["transports"]:
        p = t["projection"]
        assert p is not None
        topics = {k for k in counts if k.startswith(f"/projection/{t['object']}/") and k.endswith("/task_tree")}
        assert len(topics) == p["rollouts"], (t["object"], sorted(topics))
        for k in topics:
            check_stream(k.removesuffix("/task_tree"), counts, trees, schemas)
    # Rollouts lie on the run's timeline: each starts when its projection did.
    reality = trees["/reality/task_tree"]
    transports = [m for m in reality if m["name"] == "transporting" and m["prev"] is None]
    assert len(transports) == len(run["transports"])
    # `prospect tree` and `prospect query` read the same file.
    tree = prospect("tree", str(out), "--stream", "reality", "--color", "never").stdout
    assert tree.startswith("== reality (")
    assert tree.count("\n  transporting") == len(run["transports"])
    q = prospect("query", str(out), "--stream", "reality", "action_subtask(P, fetching, T, A), task_outcome(T, succeeded)", "--json")
    answers = json.loads(q.stdout)["reality"]
    succeeded = [m for m in reality if m["name"] == "fetching" and m["status"] == "succeeded"]
    assert len(answers["rows"]) == len(succeeded)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_an_interrupted_recording_is_a_valid_file(tmp_path: Path, sig: signal.Signals) -> None:
    out = tmp_path / "killed.mcap"
    p = subprocess.Popen(
        [str(prospect_bin()), "experiment", "--runs", "200", "--record", str(out), "--record-runs", "200", "--json"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    # Wait until something has been recorded, then interrupt.
    deadline = time.time() + 120
    while time.time() < deadline and (not out.exists() or out.stat().st_size < 200_000):
        time.sleep(0.2)
    time.sleep(0.5)
    p.send_signal(sig)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert "closed with what was recorded so far" in err
    counts, trees, schemas = read(out)
    assert "/environment" in counts
    realities = [t for t in trees if t.endswith("/reality/task_tree")]
    assert realities, sorted(counts)
    assert all(schemas[t] == ("prospect.TaskStatus", "json") for t in trees)


def chromium() -> str:
    for name in ("chromium", "chromium-browser"):
        exe = shutil.which(name)
        if exe:
            return exe
    missing("Debian's chromium (scripts/test installs it)")
    raise AssertionError("unreachable")


def test_report_draws_charts_and_map_in_chromium(tmp_path: Path) -> None:
    html = tmp_path / "report.html"
    prospect("report", "--runs", "2", "-o", str(html))
    text = html.read_text()
    assert "http://" not in text.replace('xmlns="http://www.w3.org/2000/svg"', "")
    assert "https://" not in text and "<script" not in text
    r = subprocess.run(
        [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--dump-dom", html.as_uri()],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    dom = r.stdout
    # Two charts: 2 + 6 bars with whiskers; the map with the environment and base poses.
    assert dom.count("<svg") >= 3
    assert dom.count('class="bar"') == 8
    assert dom.count('class="whisker"') == 8
    assert dom.count('class="env"') >= 5
    assert dom.count('class="pose rollout"') >= 4
    assert dom.count('class="pose reality"') >= 5
    assert dom.count('class="pose chosen"') >= 2
    assert dom.count("<details") >= 5
