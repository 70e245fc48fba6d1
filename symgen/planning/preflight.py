"""Checks of a valid scenario against its robot before anything is planned (docs/planner.md
"Refused before planning"): a target the arm cannot reach, a mode with more task rows than
the robot has joints. Each problem is a (scenario field, why) pair; `check` raises them
together as one ScenarioError (one line each, naming the file and the field).
"""
from __future__ import annotations

import numpy as np

from .modes import PAPER_MODES
from .scenario import Scenario, ScenarioError

REACH_MARGIN = 1.0 + 1e-9


def reach_bound(robot) -> float:
    """An upper bound on |p_e| over all configurations and base attitudes (origin at the
    system CoM): |p_e - r_0| <= L = |b_0| + sum(|a_i| + |b_i|) (+ prismatic travel) and
    |r_0| <= (m_arm / M) L, since r_0 = -sum m_i (r_i - r_0) / M."""
    L = float(np.linalg.norm(robot.b0))
    for link, kind in zip(robot.links, robot.joint_kinds):
        L += float(np.linalg.norm(link.a) + np.linalg.norm(link.b))
        if kind.translates:
            L += max(abs(link.limits[0]), abs(link.limits[1]))
    m_arm = robot.total_mass - robot.base.mass
    return L * (1.0 + m_arm / robot.total_mass)


def _position_field(sc: Scenario) -> str:
    return "target.position_displacement" if sc.position_target_kind == "displacement" else "target.position"


def problems(sc: Scenario) -> list[tuple[str, str]]:
    """What makes the scenario impossible for its robot (empty: nothing found)."""
    out = []
    mode, n = sc.mode_info, sc.robot.n
    if mode.m > n:
        paper = [m for m in sc.modes if m.id in PAPER_MODES]
        fit = [f"{m.id} ({m.name}, {m.m} rows)" for m in paper if m.m <= n]
        out.append(("mode", f"mode {mode.id} ({mode.name}) has {mode.m} task rows but robot {sc.robot.name} has "
                            f"{n} joints: the damped least squares can never track it (sigma = 0 at every "
                            f"step); " + (f"modes that fit: {', '.join(fit)}" if fit else
                                          f"no mode has {n} rows or fewer: give the arm at least "
                                          f"{min(m.m for m in paper)} joints")))
    if sc.tracks_position:
        bound = reach_bound(sc.robot)
        dist = float(np.linalg.norm(sc.p_target))
        if dist > bound * REACH_MARGIN:
            out.append((_position_field(sc),
                        f"the target {np.round(sc.p_target, 6).tolist()} m is {dist:.4g} m from the system centre "
                        f"of mass, beyond the arm's reach of {bound:.4g} m (|b_0| + sum |a_i| + |b_i|, "
                        f"scaled by 1 + m_arm / M): unreachable"))
    return out


def check(sc: Scenario) -> None:
    """ScenarioError listing every problem of `problems(sc)`; nothing when there is none."""
    found = problems(sc)
    if found:
        raise ScenarioError(sc.source, found)
