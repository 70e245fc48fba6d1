"""Joint kinds: the one place that knows what a joint kind means.

Each kind says how its coordinate moves the child frame (rotation about the axis, or
translation along it), its SI units, and how it is shown to people (revolute: deg, deg/s;
prismatic: m, m/s). Everything else asks the kind instead of branching on its name:

    kind = joint_kind(link.joint)
    theta_display = theta * kind.display_scale
    f"theta_1 [{kind.display_unit}]"

Adding a joint kind means adding one `JointKind` here, its kinematics in the symbolic model
(symgen/model.py reads `rotates` / `translates`) and in the independent references, and
nothing else.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np


@dataclass(frozen=True)
class JointKind:
    name: str              # as written in robot files: "revolute", "prismatic"
    rotates: bool          # theta rotates the child frame about the axis
    translates: bool       # theta translates the child frame along the axis
    unit: str              # SI unit of theta: "rad" or "m"
    rate_unit: str         # SI unit of theta-dot
    display_unit: str      # unit shown to people and written in files (robot and scenario
                           # files, CSV columns, tables, figures)
    display_rate_unit: str
    display_scale: float   # display value = SI value * display_scale
    # SI value = display value * si_scale. Stored, not computed as 1 / display_scale, so that
    # from_display is exactly np.radians (x * (pi / 180)): x / (180 / pi) differs from it in
    # the last bit for about one value in nine, which would move limits and planner results.
    si_scale: float

    def to_display(self, value):
        """SI -> display units (also for rates and accelerations: the scale is the same);
        for revolute joints exactly np.degrees."""
        return value * self.display_scale

    def from_display(self, value):
        """Display units (as in robot and scenario files) -> SI; for revolute joints exactly
        np.radians."""
        return value * self.si_scale


REVOLUTE = JointKind("revolute", rotates=True, translates=False, unit="rad", rate_unit="rad/s",
                     display_unit="deg", display_rate_unit="deg/s",
                     display_scale=math.degrees(1.0), si_scale=math.radians(1.0))
PRISMATIC = JointKind("prismatic", rotates=False, translates=True, unit="m", rate_unit="m/s",
                      display_unit="m", display_rate_unit="m/s", display_scale=1.0, si_scale=1.0)

KINDS: dict[str, JointKind] = {k.name: k for k in (REVOLUTE, PRISMATIC)}
JOINT_TYPES = tuple(KINDS)


def joint_kind(name: str) -> JointKind:
    """The kind called `name`; KeyError naming the known kinds otherwise."""
    try:
        return KINDS[name]
    except KeyError:
        raise KeyError(f"unknown joint kind {name!r} (known: {', '.join(KINDS)})") from None


def kinds_of(links: Iterable) -> tuple[JointKind, ...]:
    """The kinds of a robot's links (anything with a `.joint` name), in joint order."""
    return tuple(joint_kind(link.joint) for link in links)


def display_scales(kinds: Sequence[JointKind]) -> np.ndarray:
    """Per-joint SI -> display factors (deg per rad for revolute joints, 1 for prismatic)."""
    return np.array([k.display_scale for k in kinds], dtype=float)


def display_units(kinds: Sequence[JointKind]) -> list[str]:
    return [k.display_unit for k in kinds]
