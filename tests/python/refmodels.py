"""Helpers shared by the reference comparisons: the URDF read independently
of prospect (xml.etree), random configurations, Pinocchio configurations."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

import numpy as np


@dataclass
class UrdfJoint:
    name: str
    kind: str
    mimic: Optional[tuple[str, float, float]]


def urdf_joints(path: Path) -> dict[str, UrdfJoint]:
    """Every joint of a URDF with its type and mimic rule."""
    out = {}
    for j in ET.parse(path).getroot().findall("joint"):
        m = j.find("mimic")
        mimic = None
        if m is not None:
            mimic = (m.attrib["joint"], float(m.attrib.get("multiplier", 1.0)), float(m.attrib.get("offset", 0.0)))
        out[j.attrib["name"]] = UrdfJoint(j.attrib["name"], j.attrib["type"], mimic)
    return out


def random_configuration(limits: dict[str, tuple[float, float]], rng: np.random.Generator) -> dict[str, float]:
    """Uniform within the limits; continuous joints in [-pi, pi)."""
    q = {}
    for name, (lo, hi) in limits.items():
        if math.isfinite(lo) and math.isfinite(hi):
            q[name] = float(rng.uniform(lo, hi))
        else:
            q[name] = float(rng.uniform(-math.pi, math.pi))
    return q


def all_joint_values(q: dict[str, float], joints: dict[str, UrdfJoint]) -> dict[str, float]:
    """The value of every movable joint: masters as given (0 if not), mimic
    joints as the URDF says (value = multiplier * master + offset)."""
    out: dict[str, float] = {}

    def value(name: str) -> float:
        if name in out:
            return out[name]
        j = joints[name]
        if j.mimic is None:
            v = q.get(name, 0.0)
        else:
            master, mult, off = j.mimic
            v = mult * value(master) + off
        out[name] = v
        return v

    for name, j in joints.items():
        if j.kind != "fixed":
            value(name)
    return out


def pin_configuration(pin: Any, model: Any, values: dict[str, float]) -> np.ndarray:
    """A Pinocchio configuration vector (continuous joints as cos, sin)."""
    q = pin.neutral(model)
    for jid in range(1, model.njoints):
        name = model.names[jid]
        v = values.get(name, 0.0)
        i, nq = model.idx_qs[jid], model.nqs[jid]
        if nq == 1:
            q[i] = v
        elif nq == 2:
            q[i], q[i + 1] = math.cos(v), math.sin(v)
        else:
            raise AssertionError(f"unexpected joint {name} with nq={nq}")
    return q


def rotation_angle(r: np.ndarray) -> float:
    """The angle of a rotation matrix."""
    c = (np.trace(r) - 1.0) / 2.0
    return float(math.acos(max(-1.0, min(1.0, c))))
