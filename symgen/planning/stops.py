"""Why a run stopped (docs/output.md "stop"): the status, the step and the time, and for
RATE_LIMIT / JOINT_LIMIT the joint (name, 1-based index) and the limit it hit, in the
joint kind's display units (deg, deg/s; m, m/s for prismatic joints).

The run log keeps a stopped row's state and diagnostics but not the rates or joint values
that broke the limit (the step was not taken), so the joint is found by re-evaluating that
step from the row's state with the reference planner (symgen.reference.planner_numpy; for
the C backend it agrees to rounding). The joint reported is the one farthest past its limit
(relative to the limit for rates); should rounding put the re-evaluated step just inside
every limit, it is the one closest to its limit, and `"reevaluated_status"` says so.
"""
from __future__ import annotations

import numpy as np

from ..reference.planner_numpy import Planner, Status
from .scenario import Scenario


def _joint(sc: Scenario, i: int) -> dict:
    """Column i's joint: its number from 1, its name (the URDF joint's; a TOML robot's link
    name), its kind. Column i is the i-th independent joint, not link i (mimic joints and
    fixed links do not have columns)."""
    return {"index": i + 1, "name": sc.robot.joint_names[i], "kind": sc.robot.joint_kinds[i].name}


def stop_report(sc: Scenario, log: dict) -> dict | None:
    """None for a run that did not stop; otherwise the stop's description (summary.json "stop")."""
    code = int(log["status"][-1])
    if code == 0:
        return None
    k = len(log["t"]) - 1
    status = Status(code)
    out = {"status": status.name, "status_code": code, "step": k, "time_s": float(k * sc.dt)}   # t_k = k dt
    if status in (Status.RATE_LIMIT, Status.JOINT_LIMIT):
        info = Planner(sc).step(log["quat"][-1], log["theta"][-1], k)[0]
        if info.attempted is not None:
            # what `attempted` holds follows the re-evaluated status (a C run's JOINT_LIMIT may
            # re-evaluate as RATE_LIMIT: then they are rates)
            kind, attempted = info.status, info.attempted
            if info.status != status:
                out["reevaluated_status"] = info.status.name
        else:   # re-evaluated as OK: the step's values from the planner itself
            info = Planner(sc).rates(log["quat"][-1], log["theta"][-1], k * sc.dt)
            kind = status
            attempted = info.qdot if status == Status.RATE_LIMIT else (
                None if info.qdot is None else log["theta"][-1] + sc.dt * info.qdot)
            out["reevaluated_status"] = info.status.name
        if attempted is not None:
            out.update(_rate(sc, attempted) if kind == Status.RATE_LIMIT else _range(sc, attempted))
    out["message"] = message(out)
    return out


def _rate(sc: Scenario, qdot: np.ndarray) -> dict:
    limit = sc.robot.rate_limits
    i = int(np.argmax(np.abs(qdot) / limit))
    kind = sc.robot.joint_kinds[i]
    return {"joint": _joint(sc, i), "value": float(kind.to_display(qdot[i])),
            "limit": float(kind.to_display(limit[i])), "bound": "rate", "unit": kind.display_rate_unit}


def _range(sc: Scenario, theta_next: np.ndarray) -> dict:
    lo, hi = sc.robot.lower_limits, sc.robot.upper_limits
    over = np.maximum(theta_next - hi, lo - theta_next)      # > 0: past the limit
    i = int(np.argmax(over))
    kind = sc.robot.joint_kinds[i]
    upper = theta_next[i] - hi[i] >= lo[i] - theta_next[i]
    return {"joint": _joint(sc, i), "value": float(kind.to_display(theta_next[i])),
            "limit": float(kind.to_display(hi[i] if upper else lo[i])), "bound": "upper" if upper else "lower",
            "unit": kind.display_unit}


def message(stop: dict) -> str:
    """The one line `symgen plan` prints on stderr for a stopped run."""
    text = f"stopped with {stop['status']} at step {stop['step']}, t = {stop['time_s']:.6g} s"
    if "joint" in stop:
        j, u = stop["joint"], stop["unit"]
        quantity = (f"rate {stop['value']:+.6g} {u}" if stop["bound"] == "rate"
                    else f"next value {stop['value']:.6g} {u}")
        limit = ("its limit" if stop["bound"] == "rate" else f"its {stop['bound']} limit") + f" {stop['limit']:.6g} {u}"
        v, lim = stop["value"], stop["limit"]
        past = abs(v) > lim if stop["bound"] == "rate" else (v > lim if stop["bound"] == "upper" else v < lim)
        # (the reference's re-evaluation of the step may not stop there: rounding at the limit,
        # or a float run whose state the double re-evaluation continues otherwise; then the
        # value is the one nearest to a limit, not past it)
        what = f"{quantity} beyond {limit}" if past else f"closest to {limit}: {quantity}"
        if "reevaluated_status" in stop:
            what += f" (the step re-evaluated in double: {stop['reevaluated_status']})"
        text += f": joint {j['index']} ({j['name']}) {what}"
    return text
