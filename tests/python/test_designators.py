"""Designators from Python: the text syntax both ways, Python values, and
groundings by the breakfast domain's reasoning rules."""

from __future__ import annotations

import numpy as np
import pytest

import prospect

PICK = "(an action (type picking-up) (object (an object (type cup))) (arm left))"


@pytest.fixture(scope="module")
def scene() -> prospect.Scene:
    return prospect.Scene.breakfast()


def test_parse_and_print_round_trip() -> None:
    d = prospect.Designator.parse(PICK)
    assert str(d) == PICK
    assert prospect.Designator.parse(str(d)) == d
    assert (d.kind, d.quantifier, d.type) == ("action", "an", "picking-up")
    assert d.keys() == ["type", "object", "arm"] and len(d) == 3
    assert d["arm"] == "left" and "arm" in d and "grasp" not in d
    assert d.get("grasp") is None and d.get("grasp", "front") == "front"
    assert isinstance(d["object"], prospect.Designator) and d["object"].type == "cup"
    with pytest.raises(KeyError):
        d["grasp"]
    assert hash(d) == hash(prospect.Designator.parse(PICK))
    assert not d.is_grounded and d.solution_index is None and d.source is None


def test_parse_errors_name_line_and_column() -> None:
    with pytest.raises(prospect.ParseError, match="2:7"):
        prospect.Designator.parse("(an action\n  (arm))")
    with pytest.raises(prospect.ParseError):
        prospect.Designator.parse("(an actoin (type x))")
    assert issubclass(prospect.ParseError, prospect.ProspectError)


def test_build_from_python_values() -> None:
    pose = np.eye(4)
    pose[:3, 3] = [1.0, 2.0, 0.5]
    d = prospect.Designator(
        "action",
        "placing",
        {"object": prospect.Designator("object", "milk"), "target": {"kind": "location", "pose": pose}, "count": 3, "speed": 0.5, "arms": ["left", "right"]},
    )
    assert str(d).startswith("(an action (type placing) (object (an object (type milk))) (target (a location (pose #pose(1.0 2.0 0.5 0.0 0.0 0.0 1.0))))")
    assert d["count"] == 3 and d["speed"] == 0.5 and d["arms"] == ["left", "right"]
    assert np.allclose(d["target"]["pose"], pose)
    # to_dict is plain data and reads back to an equal designator.
    plain = d.to_dict()
    assert plain["kind"] == "action" and plain["target"]["pose"] == {"position": [1.0, 2.0, 0.5], "orientation": [0.0, 0.0, 0.0, 1.0]}
    assert prospect.Designator.from_dict(plain) == d
    assert prospect.Designator.parse(str(d)) == d
    # Building returns new values.
    left = d.with_key("arm", "left")
    assert left["arm"] == "left" and "arm" not in d and "arm" not in left.without("arm")
    q = prospect.Designator("object", "cup", [("name", "cup-1")], quantifier="the")
    assert str(q) == "(the object (type cup) (name cup-1))"


def test_bad_values_are_clear_errors() -> None:
    with pytest.raises(TypeError, match="bool"):
        prospect.Designator("object", "cup", {"open": True})
    with pytest.raises(TypeError, match="designator value"):
        prospect.Designator("object", "cup", {"x": object()})
    with pytest.raises(ValueError, match="unknown designator kind"):
        prospect.Designator("thing")
    with pytest.raises(ValueError, match="quantifier"):
        prospect.Designator("object", quantifier="some")
    with pytest.raises(ValueError, match="kind"):
        prospect.Designator.from_dict({"type": "cup"})
    with pytest.raises(prospect.KinematicsError, match="last row"):
        prospect.Designator("location", props={"pose": np.ones((4, 4))})
    squashed = np.eye(4)
    squashed[0, 0] = 2.0
    with pytest.raises(prospect.KinematicsError, match="not a rotation"):
        prospect.Designator("location", props={"pose": squashed})


def test_resolve_base_locations(scene: prospect.Scene) -> None:
    milk = next(o for o in scene.objects if o["name"] == "milk")
    obj = prospect.Designator("object", "milk", {"name": "milk", "pose": milk["pose"]})
    loc = prospect.Designator("location", props={"reachable-for": "robot", "object": obj})
    groundings = scene.resolve(loc, n=4, seed=3)
    assert len(groundings) == 4
    for i, g in enumerate(groundings):
        assert g.is_grounded and g.solution_index == i and g.first == loc
        base = g["pose"]
        distance = np.linalg.norm(base[:2, 3] - milk["pose"][:2, 3])
        # From the ring around the object (0.45-0.85 m) or from the arms'
        # reachability map (within an arm's length), which also says for
        # which arm and grasp; always with the torso height to drive with,
        # the one for the milk's height.
        assert 0.3 <= distance <= 1.2, distance
        inferred = [k for k, _ in g.inferred()]
        assert inferred in (["torso-height", "pose"], ["torso-height", "pose", "reaching-with"]), inferred
        assert g["torso-height"] == groundings[0]["torso-height"]
    assert scene.resolve(loc, n=4, seed=3) == groundings  # seeded
    assert len({str(g) for g in groundings}) == 4


def test_resolve_arms_and_grasps(scene: prospect.Scene) -> None:
    milk = next(o for o in scene.objects if o["name"] == "milk")
    obj = prospect.Designator("object", "milk", {"name": "milk", "pose": milk["pose"]})
    pick = prospect.Designator("action", "picking-up", {"object": obj})
    groundings = scene.resolve(pick, n=100)
    pairs = [(g["arm"], g["grasp"]) for g in groundings]
    assert len(pairs) == len(set(pairs)) == 2 * len(milk["grasps"])
    assert {a for a, _ in pairs} == {"left", "right"} and {g for _, g in pairs} == set(milk["grasps"])
    assert all("gripper-opening" in g and "torso-height" in g for g in groundings)
    assert scene.resolve(pick, n=0) == []


def test_resolve_without_a_rule_is_a_planning_error(scene: prospect.Scene) -> None:
    with pytest.raises(prospect.PlanningError, match="no reasoning rule"):
        scene.resolve(prospect.Designator.parse("(an action (type dancing))"))
