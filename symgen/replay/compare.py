"""Planner (or NLP) prediction against the physics replay: per-sample differences and the
summary numbers."""
from __future__ import annotations

import numpy as np

from ..joints import display_scales, display_units
from .trajectory import Trajectory


def quat_mul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
                     w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def quat_angle_deg(qa, qb) -> np.ndarray:
    """Rotation angle (deg) between attitudes qa and qb (rows w x y z, broadcast),
    sign-insensitive, accurate for tiny angles: 2 atan2(|vec|, |w|) of qa qb^-1."""
    qa = np.atleast_2d(np.asarray(qa, dtype=float))
    qb = np.atleast_2d(np.asarray(qb, dtype=float))
    qa = qa / np.linalg.norm(qa, axis=1, keepdims=True)
    qb = qb / np.linalg.norm(qb, axis=1, keepdims=True)
    w1, v1 = qa[:, :1], qa[:, 1:]
    w2, v2 = qb[:, :1], -qb[:, 1:]       # conjugate
    w = w1[:, 0] * w2[:, 0] - np.sum(v1 * v2, axis=1)
    v = w1 * v2 + w2 * v1 + np.cross(v1, v2)
    return np.degrees(2.0 * np.arctan2(np.linalg.norm(v, axis=1), np.abs(w)))


def rot_angle_deg(Ra, Rb) -> np.ndarray:
    """Rotation angle (deg) of Ra Rb^T per row, accurate for tiny angles."""
    D = np.einsum("kij,klj->kil", Ra, Rb)
    e = 0.5 * np.stack([D[:, 2, 1] - D[:, 1, 2], D[:, 0, 2] - D[:, 2, 0], D[:, 1, 0] - D[:, 0, 1]], axis=1)
    return np.degrees(np.arctan2(np.linalg.norm(e, axis=1), 0.5 * (np.trace(D, axis1=1, axis2=2) - 1.0)))


def quats_to_matrices(q) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    w, x, y, z = (q / np.linalg.norm(q, axis=1, keepdims=True)).T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], axis=1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], axis=1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=1),
    ], axis=1)


def matrices_to_euler_deg(R) -> np.ndarray:
    """Z-Y-X Euler angles [z, y, x] (deg) per row, as symgen.rotations.matrix_to_euler_zyx."""
    R = np.asarray(R, dtype=float)
    beta = np.arctan2(-R[:, 2, 0], np.hypot(R[:, 0, 0], R[:, 1, 0]))
    alpha = np.arctan2(R[:, 1, 0], R[:, 0, 0])
    gamma = np.arctan2(R[:, 2, 1], R[:, 2, 2])
    return np.degrees(np.stack([alpha, beta, gamma], axis=1))


def euler_deg(quats) -> np.ndarray:
    return matrices_to_euler_deg(quats_to_matrices(quats))


def wrap_deg(x):
    return (np.asarray(x) + 180.0) % 360.0 - 180.0


def _rel(a, scale):
    return None if a is None or scale is None else (a / scale if scale > 0 else a)


def compare(traj: Trajectory, sim: dict, robot) -> tuple[dict, dict]:
    """(series, summary): per-sample comparison arrays and the summary dict."""
    kinds = robot.joint_kinds
    scale = display_scales(kinds)       # SI -> display units (deg for revolute joints, m for prismatic)
    s = {"t": sim["t"]}
    s["base_euler_sim"] = euler_deg(sim["quat"])
    s["base_euler_plan"] = euler_deg(traj.quat)
    s["base_euler_diff"] = wrap_deg(s["base_euler_sim"] - s["base_euler_plan"])
    s["base_att_diff"] = quat_angle_deg(sim["quat"], traj.quat)
    s["base_change_sim"] = quat_angle_deg(sim["quat"], sim["quat"][:1])
    s["base_change_plan"] = quat_angle_deg(traj.quat, traj.quat[:1])
    s["theta_err"] = (sim["theta"] - traj.theta) * scale
    s["P"], s["L"] = sim["P"], sim["L"]
    s["P_norm"] = np.linalg.norm(sim["P"], axis=1)
    s["L_norm"] = np.linalg.norm(sim["L"], axis=1)
    s["com_norm"] = np.linalg.norm(sim["com"], axis=1)
    per_ee = None
    if "p_e_ee" in traj:   # several end effectors: the largest difference over all of them
        k = traj["p_e_ee"].shape[1]
        pos = [np.linalg.norm(sim["p_e_ee"][:, e] - traj["p_e_ee"][:, e], axis=1) for e in range(k)]
        att = [rot_angle_deg(sim["R_e_ee"][:, e], traj["R_e_ee"][:, e]) for e in range(k)]
        s["ee_pos_diff"], s["ee_att_diff"] = np.max(pos, axis=0), np.max(att, axis=0)
        # each end effector's own, for replay.csv's per-end-effector columns
        s["ee_names"] = list(robot.end_effectors[:k])
        s["ee_pos_diff_ee"], s["ee_att_diff_ee"] = np.stack(pos, axis=1), np.stack(att, axis=1)
        s["ee_euler_sim_ee"] = np.stack([matrices_to_euler_deg(sim["R_e_ee"][:, e]) for e in range(k)], axis=1)
        per_ee = {name: {"max_position_diff_m": float(np.max(pos[e])), "max_attitude_diff_deg": float(np.max(att[e]))}
                  for e, name in enumerate(robot.end_effectors[:k])}
    else:
        s["ee_pos_diff"] = np.linalg.norm(sim["p_e"] - traj.p_e, axis=1)
        s["ee_att_diff"] = rot_angle_deg(sim["R_e"], traj.R_e)
    s["ee_euler_sim"] = matrices_to_euler_deg(sim["R_e"])

    def mx(x):
        return None if x is None else float(np.max(np.abs(x)))

    info = sim["info"]
    summary = {
        "runlog": traj.source,
        "producer": traj.meta["backend"],
        # the producer's own outcome (an NLP without a solution writes its best iterate, every
        # row complete): the replay checks the physics of what was planned, not its success
        "producer_status": traj.meta["status"],
        "scenario": traj.meta["scenario"],
        "mode": traj.meta["mode"],
        "robot": robot.name,
        "robot_source": robot.source,
        "robot_sha256": robot.sha256,
        "rows": int(len(traj.t)),
        "t_f": float(traj.t[-1]),
        "sample_dt": float(np.median(np.diff(traj.t))),
        "trajectory_complete": bool(traj.complete),
        **{k: info[k] for k in ("physics_dt", "physics_steps", "integrator", "interpolation", "kp", "kd",
                                "constraint_evals", "mujoco_version")},
        "max_base_attitude_diff_deg": mx(s["base_att_diff"]),
        "final_base_attitude_diff_deg": float(s["base_att_diff"][-1]),
        "max_base_euler_diff_deg": [float(v) for v in np.max(np.abs(s["base_euler_diff"]), axis=0)],
        "max_base_attitude_change_sim_deg": mx(s["base_change_sim"]),
        "max_base_attitude_change_plan_deg": mx(s["base_change_plan"]),
        "max_ee_position_diff_m": mx(s["ee_pos_diff"]),
        "max_ee_attitude_diff_deg": mx(s["ee_att_diff"]),
        "max_linear_momentum": mx(s["P_norm"]),
        "max_angular_momentum": mx(s["L_norm"]),
        "arm_momentum_scale": [mx(sim["P_arm"]), mx(sim["L_arm"])],
        "max_linear_momentum_rel": _rel(mx(s["P_norm"]), mx(sim["P_arm"])),
        "max_angular_momentum_rel": _rel(mx(s["L_norm"]), mx(sim["L_arm"])),
        "max_com_offset_m": mx(s["com_norm"]),
        "max_joint_tracking_error": mx(s["theta_err"]),
        "max_joint_tracking_error_per_joint": [float(v) for v in np.max(np.abs(s["theta_err"]), axis=0)],
        "max_joint_tracking_error_substep": float(np.max(sim["max_track_substep"] * scale)),
        "joint_units": display_units(kinds),
        "max_torque": [float(v) for v in np.max(np.abs(sim["tau"]), axis=0)],
        "momentum_units": "P: kg m/s, L: kg m^2/s (about the system CoM, world axes); arm_momentum_scale: "
                      "max |P|, |L| of the joint motion with the base held still; *_rel = max / scale",
        "wall_time_s": float(info["wall_time_s"]),
    }
    if per_ee is not None:   # several end effectors: each one's (the max_ee_* above are the largest)
        summary["end_effectors"] = per_ee
    return s, summary
