"""The robot file (TOML, docs/robot-format.md) of any Robot: a URDF robot, a TOML base with
[[arm]] URDFs, a tree with mimic joints. It parses back (symgen.robot.parse_robot_text) to
the same robot: every float written with repr; limits and rates in the display units the
format takes (deg, deg/s; m, m/s), so a revolute limit comes back within an ulp; the joints'
own names as `joint_name`. A campaign writes its payload and mass-error variants with it
(symgen.campaign.models), tests write random robots."""
from __future__ import annotations

import numpy as np

from . import tomlw
from .robot import BASE, BASE_NAME, INERTIA_KEYS, Robot


def _vec(v) -> list:
    return [float(x) for x in np.asarray(v, dtype=float).ravel()]


def _mat(m) -> list:
    return [_vec(r) for r in np.asarray(m, dtype=float)]


def _inertia(m) -> dict:
    m = np.asarray(m, dtype=float)
    return {k: float(m[i, j]) for k, (i, j) in zip(INERTIA_KEYS, ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)))}


def robot_tables(robot: Robot) -> dict:
    """The robot file's tables of `robot` (what robot_to_toml writes)."""
    names = [l.name for l in robot.links]
    links = []
    for i, l in enumerate(robot.links):
        disp = l.kind.to_display   # a robot file gives limits and rates in display units
        t = {"name": l.name, "joint": l.joint, "axis": _vec(l.axis), "rotation": _mat(l.rotation),
             "mass": float(l.body.mass), "inertia": _inertia(l.body.inertia), "a": _vec(l.a), "b": _vec(l.b)}
        if l.joint_name is not None and l.joint_name != l.name:
            t["joint_name"] = l.joint_name
        if l.parent is not None and l.parent != i - 1:
            t["parent"] = BASE_NAME if l.parent == BASE else names[l.parent]
        if l.attach is not None:
            t["attach"] = _vec(l.attach)
        if l.mimic is not None:
            m = l.mimic
            t["mimic"] = {"master": names[m.master], "multiplier": float(m.multiplier),
                          "offset": float(disp(m.offset))}
        else:
            t["limits"] = _vec(disp(np.array(l.limits, dtype=float)))
            t["rate_limit"] = float(disp(l.rate_limit))
        links.append(t)
    data = {"name": robot.name, "description": robot.description,
            "base": {"mass": float(robot.base.mass), "inertia": _inertia(robot.base.inertia), "b": _vec(robot.b0)},
            "link": links}
    if robot.effectors:
        data["end_effector"] = [{"name": e.name, "link": BASE_NAME if e.link == BASE else names[e.link],
                                 "offset": _vec(e.offset), "rotation": _mat(e.rotation)} for e in robot.effectors]
    else:
        data["end_effector"] = {"rotation": _mat(robot.ee_rotation)}
    return data


def robot_to_toml(robot: Robot, header: str = "") -> str:
    """The robot file text of `robot` (`header`: comment lines at its top)."""
    return tomlw.dumps(robot_tables(robot), header)
