"""Checks of a valid scenario against its robot before anything is planned (docs/planner.md
"Refused before planning"): a target the arm cannot reach, an exact solve of a mode with
more task rows than the robot has joints. Each problem is a (scenario field, why) pair;
`check` raises them together as one ScenarioError (one line each, naming the file and the
field). `warnings` lists what runs but is worth saying: a mode with more task rows than
joints is a (damped) least-squares problem that cannot track every row.
"""
from __future__ import annotations

import numpy as np

from .scenario import Scenario, ScenarioError

REACH_MARGIN = 1.0 + 1e-9


def reach_bound(robot) -> float:
    """An upper bound on |p_e| over all configurations and base attitudes (origin at the
    system CoM): |p_e - r_0| <= L = |b_0| + sum(|a_i| + |b_i|) (+ prismatic travel) and
    |r_0| <= (m_arm / M) L, since r_0 = -sum m_i (r_i - r_0) / M."""
    # a tree: the longest way out is at most the largest base attachment plus every link's
    # |a| + |b| and every attachment given explicitly (a serial chain: |b_0| + sum)
    attach = [np.asarray(l.attach, dtype=float) for l in robot.links if getattr(l, "attach", None) is not None]
    L = max([float(np.linalg.norm(robot.b0))] + [float(np.linalg.norm(a)) for a in attach])
    L += sum(float(np.linalg.norm(a)) for a in attach)
    for link in robot.links:
        L += float(np.linalg.norm(link.a) + np.linalg.norm(link.b))
    for link, kind in zip(robot.joint_links, robot.joint_kinds):
        if kind.translates:
            L += max(abs(link.limits[0]), abs(link.limits[1]))
    m_arm = robot.total_mass - robot.base.mass
    return L * (1.0 + m_arm / robot.total_mass)


def reach_bound_of(robot, e: int) -> float:
    """The bound of reach_bound for end effector e of a tree: its own chain
    (robot.chain_lengths: |p_e - r_0| <= L_e) plus |r_0| <= (m_arm / M) L, L the whole-tree
    bound of reach_bound (every link's CoM is within it); a serial arm's is reach_bound."""
    lengths = getattr(robot, "chain_lengths", None)
    if lengths is None or getattr(robot, "k", 1) == 1:
        return reach_bound(robot)
    m_arm = robot.total_mass - robot.base.mass
    whole = reach_bound(robot) / (1.0 + m_arm / robot.total_mass)
    lengths = lengths() if callable(lengths) else lengths
    return float(lengths[e]) + whole * m_arm / robot.total_mass


def _position_field(sc: Scenario, e: int = 0) -> str:
    kinds = sc.position_target_kinds or (sc.position_target_kind,)
    key = "position_displacement" if kinds[e] == "displacement" else "position"
    return f"target.{key}" if sc.position_target_kinds is None else f"target[{sc.robot.end_effectors[e]}].{key}"


def _fitting_modes(sc: Scenario, n: int) -> str:
    fit = [f"{m.id} ({m.name}, {m.m} rows)" for m in sc.modes if m.m <= n and m.ee_count <= sc.k]
    return f"modes that fit: {', '.join(fit)}" if fit else f"no mode has {n} rows or fewer"


def problems(sc: Scenario) -> list[tuple[str, str]]:
    """What makes the scenario impossible for its robot (empty: nothing found)."""
    out = []
    mode, n = sc.mode_info, sc.robot.n
    if mode.m > n and sc.damping == "none":
        out.append(("solver.damping", f"mode {mode.id} ({mode.name}) has {mode.m} task rows but robot {sc.robot.name} "
                                      f"has {n} joints: A A^T is singular at every state, so the exact solve "
                                      f"(damping = 'none') refuses every step; use damping 'constant' or 'adaptive' "
                                      f"for the damped least-squares solution, or a mode with fewer rows "
                                      f"({_fitting_modes(sc, n)})"))
    p_t, _ = sc.targets()
    for e in range(len(p_t)):
        if not mode.tracks_position_of(e):
            continue
        bound = reach_bound_of(sc.robot, e)
        dist = float(np.linalg.norm(p_t[e]))
        if dist > bound * REACH_MARGIN:
            out.append((_position_field(sc, e),
                        f"the target {np.round(p_t[e], 6).tolist()} m is {dist:.4g} m from the system centre "
                        f"of mass, beyond the arm's reach of {bound:.4g} m (|b_0| + sum |a_i| + |b_i|, "
                        f"scaled by 1 + m_arm / M" + ("" if sc.k == 1 else "; its own chain, robot.chain_lengths")
                        + "): unreachable"))
    return out


def warnings(sc: Scenario) -> list[tuple[str, str]]:
    """What runs but is worth saying: (scenario field, why)."""
    mode, n = sc.mode_info, sc.robot.n
    if mode.m > n and sc.damping != "none":
        return [("mode", f"mode {mode.id} ({mode.name}) has {mode.m} task rows but robot {sc.robot.name} has {n} "
                         f"joints: a least-squares problem (rank <= {n} < {mode.m}); the damped solution "
                         f"minimises |A qdot - b|^2 + lambda^2 |qdot|^2 and cannot track every row, sigma = 0 "
                         f"at every step (the C step info's least_squares flag is 1); {_fitting_modes(sc, n)}")]
    return []


def check(sc: Scenario) -> None:
    """ScenarioError listing every problem of `problems(sc)`; nothing when there is none."""
    found = problems(sc)
    if found:
        raise ScenarioError(sc.source, found)
