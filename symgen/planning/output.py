"""Run outputs: trajectory.csv (docs/planner.md "Logged per row") and summary.json."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..fileio import atomic_open, atomic_write_json, csv_header, read_json, start_rewrite
from ..joints import display_scales
from ..rotations import matrix_to_euler_zyx, quat_to_matrix
from ..reference.planner_numpy import Status
from .scenario import Scenario
from .stops import stop_report

# the files a run (symgen plan, symgen optimize) writes into --out: its tables, run log and
# figures (symgen.planning.figures; an --animate name other than the default is the user's
# choice, checked with these by plan)
RUN_FILES = ("trajectory.csv", "summary.json", "runlog.npz", "ee_tracking.png", "base_attitude.png", "joints.png",
             "conditioning.png", "end_effectors.png")
# what else a run folder may hold of symgen's: optimize's knot table, --animate's default file
OTHER_RUN_FILES = ("knots.csv", "animation.gif")


def euler_zyx_deg_rows(R: np.ndarray) -> np.ndarray:
    """Z-Y-X Euler angles [z, y, x] in deg of each 3x3 matrix of R (K, 3, 3)."""
    return np.degrees(matrix_to_euler_zyx(np.asarray(R, dtype=float).reshape(-1, 3, 3)))


def base_rotations(log: dict) -> np.ndarray:
    return quat_to_matrix(np.asarray(log["quat"], dtype=float).reshape(-1, 4))


def wrap_deg(a):
    """Angles (deg) wrapped to [-180, 180] (small angles stay exact)."""
    a = np.asarray(a, dtype=float)
    return a - 360.0 * np.round(a / 360.0)


def rotation_angles_deg(Ra: np.ndarray, Rb: np.ndarray) -> np.ndarray:
    """Per row, the angle of the rotation Ra Rb^T in deg (Ra, Rb: (K, 3, 3), broadcast)."""
    d = np.einsum("...ij,...lj->...il", Ra, Rb)
    s = 0.5 * np.linalg.norm(np.stack([d[..., 2, 1] - d[..., 1, 2], d[..., 0, 2] - d[..., 2, 0],
                                       d[..., 1, 0] - d[..., 0, 1]], axis=-1), axis=-1)
    return np.degrees(np.arctan2(s, 0.5 * (np.trace(d, axis1=-2, axis2=-1) - 1.0)))


def joint_scale(sc: Scenario) -> np.ndarray:
    """SI -> display units per joint (rad -> deg for revolute joints, 1 for prismatic ones)."""
    return display_scales(sc.robot.joint_kinds)


def unit_suffix(unit: str) -> str:
    """A unit as a column-name suffix: "deg" -> "_deg", "deg/s" -> "_deg_s", "m/s" -> "_m_s"."""
    return "_" + unit.replace("/", "_")


def ee_columns(name: str) -> list[str]:
    """trajectory.csv's columns of end effector `name` (robots with k > 1): pose, desired pose."""
    return ([f"pe_{name}_{a}_m" for a in "xyz"] + [f"ee_{name}_{a}_deg" for a in "zyx"]
            + [f"pd_{name}_{a}_m" for a in "xyz"] + [f"ed_{name}_{a}_deg" for a in "zyx"])


def columns(kinds, m: int = 6, end_effectors=None) -> list[str]:
    """trajectory.csv columns (docs/output.md) for joints of `kinds` (robot.joint_kinds) and a
    task of dimension m (6 in the paper's modes); every name ends in its unit (joint
    columns: the kind's display unit, deg / deg/s or m / m/s). `end_effectors`: the names of
    a robot's k > 1 end effectors, whose columns (ee_columns) follow, in that order (the
    unnamed pe_/ee_/pd_/ed_ columns are the first end effector's)."""
    per_ee = [c for name in (end_effectors or ()) for c in ee_columns(name)]
    theta = [f"theta_{i + 1}{unit_suffix(k.display_unit)}" for i, k in enumerate(kinds)]
    qdot = [f"qdot_{i + 1}{unit_suffix(k.display_rate_unit)}" for i, k in enumerate(kinds)]
    return (["t_s", "status"] + theta + qdot
            + ["q_w", "q_x", "q_y", "q_z", "base_z_deg", "base_y_deg", "base_x_deg",
               "pe_x_m", "pe_y_m", "pe_z_m", "ee_z_deg", "ee_y_deg", "ee_x_deg"]
            + [f"b_{i + 1}" for i in range(m)] + [f"Aqdot_{i + 1}" for i in range(m)]
            + ["lambda", "sigma_min", "singular_region", "pd_x_m", "pd_y_m", "pd_z_m",
               "ed_z_deg", "ed_y_deg", "ed_x_deg"] + per_ee)


def trajectory_table(sc: Scenario, log: dict) -> np.ndarray:
    """The rows of trajectory.csv (angles in deg, joint rates in deg/s; prismatic: m, m/s)."""
    js = joint_scale(sc)
    return np.column_stack([
        log["t"], log["status"], log["theta"] * js, log["qdot"] * js, log["quat"],
        euler_zyx_deg_rows(base_rotations(log)), log["p_e"], euler_zyx_deg_rows(log["R_e"]),
        log["b"], log["Aqdot"], log["lam"], log["sigma"], log["singular"], log["p_d"],
        euler_zyx_deg_rows(log["R_d"]),
    ] + [a for e in range(np.shape(log["p_e_ee"])[1] if "p_e_ee" in log else 0) for a in (
        log["p_e_ee"][:, e], euler_zyx_deg_rows(log["R_e_ee"][:, e]),
        log["p_d_ee"][:, e], euler_zyx_deg_rows(log["R_d_ee"][:, e]))])


CSV_CHUNK_ROWS = 10000


def write_trajectory_csv(path: str | Path, sc: Scenario, log: dict) -> Path:
    path = Path(path)
    table = trajectory_table(sc, log)
    names = list(sc.robot.end_effectors) if "p_e_ee" in log else None
    cols = columns(sc.robot.joint_kinds, np.shape(log["b"])[1], names)
    ints = {cols.index("status"), cols.index("singular_region")}
    with atomic_open(path, "w") as f:
        f.write(csv_header(cols))
        for start in range(0, table.shape[0], CSV_CHUNK_ROWS):
            # column by column: Python floats' shortest round-trip repr, the integer columns as ints
            text = [map(str, col.astype(np.int64).tolist()) if j in ints else map(repr, col.tolist())
                    for j, col in enumerate(table[start:start + CSV_CHUNK_ROWS].T)]
            f.write("".join(",".join(row) + "\n" for row in zip(*text)))
    return path


def signed_extreme(d: np.ndarray) -> np.ndarray:
    """Per column, the entry of largest magnitude (with its sign)."""
    idx = np.argmax(np.abs(d), axis=0)
    return d[idx, np.arange(d.shape[1])]


def _r(x, digits=12):
    """JSON-friendly float (rounded for readability; the CSV keeps full precision)."""
    return None if x is None else float(f"{float(x):.{digits}g}")


def _max_rate(per_joint: np.ndarray, kinds, unit: str) -> float | None:
    """The largest of the per-joint rates (display units) of the joints whose rate is in
    `unit`; None when the robot has no such joint."""
    rates = [x for x, k in zip(per_joint, kinds) if k.display_rate_unit == unit]
    return _r(max(rates)) if rates else None


def summarize(sc: Scenario, log: dict, backend: str) -> dict:
    K = len(log["t"]) - 1
    status = Status(int(log["status"][-1]))
    complete = status == Status.OK and K == sc.steps
    # rows that are steps: all but the final state of a complete run (its values are copies)
    steps_rows = slice(0, K) if complete else slice(0, K + 1)
    js = joint_scale(sc)

    R0 = base_rotations(log)
    base_eul = euler_zyx_deg_rows(R0)
    base_change = wrap_deg(base_eul - base_eul[0])
    R0_target = quat_to_matrix(log["quat_target"])

    pos_err = float(np.linalg.norm(log["p_e"][-1] - log["p_target"]))
    ori_err = float(rotation_angles_deg(log["R_e"][-1], log["R_target"]))
    path_pos = np.linalg.norm(log["p_e"] - log["p_d"], axis=1)
    path_ori = rotation_angles_deg(log["R_e"], log["R_d"])
    per_joint = (np.abs(log["qdot"][steps_rows]) * js).max(axis=0)
    out = {
        "scenario": sc.name,
        "description": sc.description,
        "source": sc.source,
        "robot": sc.robot.name,
        "robot_source": str(sc.robot.source),
        "robot_sha256": sc.robot.sha256,
        "backend": backend,
        "mode": sc.mode,
        "mode_description": sc.mode_info.description,
        "damping": sc.damping,
        "integrator": sc.integrator,
        "feedback_gain": sc.feedback_gain,
        "status": status.name,
        "status_code": int(status),
        "complete": bool(complete),
        "steps": int(K),
        "steps_planned": int(sc.steps),
        "t_end_s": _r(K * sc.dt),   # t_k = k dt (a float build's log holds t rounded to float)
        "base_euler_zyx_initial_deg": [_r(x) for x in base_eul[0]],
        "base_euler_zyx_final_deg": [_r(x) for x in base_eul[-1]],
        "base_euler_zyx_max_change_deg": [_r(x) for x in signed_extreme(base_change)],
        "base_final_attitude_error_deg": _r(rotation_angles_deg(R0[-1], R0_target)),
        "ee_final_position_m": [_r(x) for x in log["p_e"][-1]],
        "ee_final_euler_zyx_deg": [_r(x) for x in euler_zyx_deg_rows(log["R_e"][-1:])[0]],
        "ee_target_position_m": [_r(x) for x in log["p_target"]],
        "ee_target_euler_zyx_deg": [_r(x) for x in euler_zyx_deg_rows(log["R_target"][None])[0]],
        "ee_final_position_error_m": _r(pos_err) if sc.tracks_position else None,
        "ee_final_orientation_error_deg": _r(ori_err) if sc.tracks_orientation else None,
        "ee_max_path_position_error_m": _r(path_pos.max()) if sc.tracks_position else None,
        "ee_max_path_orientation_error_deg": _r(path_ori.max()) if sc.tracks_orientation else None,
        # by unit: a revolute joint's deg/s and a prismatic joint's m/s have no common maximum
        "max_joint_rate_deg_s": _max_rate(per_joint, sc.robot.joint_kinds, "deg/s"),
        "max_joint_rate_m_s": _max_rate(per_joint, sc.robot.joint_kinds, "m/s"),
        "max_joint_rate_per_joint_deg_s": [_r(x) for x in per_joint],
        "joint_rate_units": [k.display_rate_unit for k in sc.robot.joint_kinds],
        "min_conditioning": _r(log["sigma"][steps_rows].min()),
        "max_damping": _r(log["lam"][steps_rows].max()),
        "singular_steps": int(log["singular"][steps_rows].sum()),
        "epsilon": sc.epsilon,
        "lambda": sc.lam if sc.damping == "constant" else None,
        "lambda_max": sc.lambda_max if sc.damping == "adaptive" else None,
        # why a stopped run stopped (symgen.planning.stops; null for a complete run)
        "stop": stop_report(sc, log),
    }
    if "p_e_ee" in log:
        out["end_effectors"] = _per_end_effector(sc, log)
        out["least_squares"] = bool(sc.mode_info.m > sc.robot.n)
    return out


def _per_end_effector(sc: Scenario, log: dict) -> list[dict]:
    """Every end effector's final pose, target and errors (robot.end_effectors order; the
    errors null for what the mode does not track)."""
    md, rows = sc.mode_info, []
    for e, name in enumerate(sc.robot.end_effectors):
        pe, Re = log["p_e_ee"][:, e], log["R_e_ee"][:, e]
        pd, Rd = log["p_d_ee"][:, e], log["R_d_ee"][:, e]
        pt, Rt = log["p_target_ee"][e], log["R_target_ee"][e]
        tp, to = md.tracks_position_of(e), md.tracks_orientation_of(e)
        rows.append({
            "name": name, "tracks_position": tp, "tracks_orientation": to,
            "final_position_m": [_r(x) for x in pe[-1]],
            "final_euler_zyx_deg": [_r(x) for x in euler_zyx_deg_rows(Re[-1:])[0]],
            "target_position_m": [_r(x) for x in pt],
            "target_euler_zyx_deg": [_r(x) for x in euler_zyx_deg_rows(Rt[None])[0]],
            "final_position_error_m": _r(float(np.linalg.norm(pe[-1] - pt))) if tp else None,
            "final_orientation_error_deg": _r(float(rotation_angles_deg(Re[-1], Rt))) if to else None,
            "max_path_position_error_m": _r(float(np.linalg.norm(pe - pd, axis=1).max())) if tp else None,
            "max_path_orientation_error_deg": _r(float(rotation_angles_deg(Re, Rd).max())) if to else None,
            "max_position_change_m": _r(float(np.linalg.norm(pe - pe[0], axis=1).max())),
        })
    return rows


def previous_animation(out: Path) -> str | None:
    """The animation file name the folder's summary.json (a previous plan --animate's)
    records, if any: a file of the run's that a rerun (plan or optimize) replaces or removes."""
    from ..animate import FORMATS

    summary = read_json(Path(out) / "summary.json")
    name = summary.get("animation") if isinstance(summary, dict) else None
    ok = isinstance(name, str) and Path(name).name == name and Path(name).suffix.lower() in FORMATS
    return name if ok else None


def start_writing(out: Path, also=()) -> None:
    """Before a run writes into folder `out`: its previous run log goes first, so that an
    interrupted write never leaves a new table beside the old run log (which `simulate`
    would replay as this run's), and so do its figures (an interrupted rerun left the new
    tables beside the old run's figures) and `also` (the previous run's animation of a name
    of its own: once the new summary no longer names it, no run would remove it); the
    previous summary keeps the folder a run folder."""
    start_rewrite(out, "summary.json", ("runlog.npz",) + tuple(n for n in RUN_FILES if n.endswith(".png")) + tuple(also))


def remove_stale(out: Path, names, written) -> list[Path]:
    """Remove the files of a previous run in folder `out` (of `names`, the files a run
    writes) that this run did not write (`written`), so that the folder never pairs this
    run's summary with an older run's log, table or figures (plan --no-figures after a run
    with figures; an NLP that failed before a trajectory). check_run_folder made sure such
    files are symgen's. Returns the removed paths."""
    keep = {Path(p).name for p in written}
    gone = []
    for name in names:
        p = Path(out) / name
        if name not in keep and (p.is_file() or p.is_symlink()):
            p.unlink()
            gone.append(p)
    return gone


def write_summary(path: str | Path, summary: dict) -> Path:
    return atomic_write_json(path, summary)
