"""Figures of a run (matplotlib, Agg), in the manner of the paper's Figures 3-5:
end-effector tracking, base attitude, joints, damping and conditioning."""
from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from ..fileio import atomic_write_bytes
from ..rotations import quat_to_matrix
from .output import base_rotations, euler_zyx_deg_rows, joint_scale, rotation_angles_deg
from ..reference.planner_numpy import RotationPath, Status, Trapezoid
from .scenario import Scenario

AXES = ("x", "y", "z")
EULER = ("z (yaw)", "y (pitch)", "x (roll)")
COLORS = ("tab:blue", "tab:orange", "tab:green")


def _plt():
    from ..plotting import headless

    return headless()   # no backend selected: the user's session keeps its own


def _unwrap_deg(a: np.ndarray) -> np.ndarray:
    return np.degrees(np.unwrap(np.radians(a), axis=0))


def _title(fig, sc: Scenario, log: dict, what: str):
    status = Status(int(log["status"][-1]))
    stop = "" if status == Status.OK else f", stopped at t = {log['t'][-1]:.2f} s: {status.name}"
    fig.suptitle(f"{sc.name} (mode {sc.mode}): {what}{stop}", fontsize=11)


def _mark_stop(ax, log: dict):
    if int(log["status"][-1]) != 0:
        ax.axvline(log["t"][-1], color="red", lw=0.8, ls=":")


def _finish(fig, axes, sc: Scenario, log: dict, what: str, path: Path, plt) -> Path:
    """Grid and stop marker on every axis, the title, then write and close the figure."""
    for a in axes:
        a.grid(alpha=0.3)
        _mark_stop(a, log)
    _title(fig, sc, log, what)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    return atomic_write_bytes(path, buf.getvalue())


def ee_tracking(sc: Scenario, log: dict, path: Path, plt) -> Path:
    t = log["t"]
    fig, axs = plt.subplots(2, 2, figsize=(11, 7), sharex=True, gridspec_kw={"width_ratios": [1.6, 1]})
    ax = axs[0, 0]
    for i in range(3):
        ax.plot(t, log["p_d"][:, i], ls="--", color=COLORS[i], lw=1.2, label=f"{AXES[i]} desired")
        ax.plot(t, log["p_e"][:, i], color=COLORS[i], lw=2.2, alpha=0.6, label=f"{AXES[i]} achieved")
    ax.set_ylabel("position / m")
    ax.set_title("end-effector position" + ("" if sc.tracks_position else " (not tracked)"), fontsize=10)
    ax.legend(fontsize=8, ncol=3, loc="best")

    ax = axs[1, 0]
    both = _unwrap_deg(np.concatenate([euler_zyx_deg_rows(log["R_d"]), euler_zyx_deg_rows(log["R_e"])]))
    ed, ee = both[: len(t)], both[len(t):]
    for i in range(3):
        ax.plot(t, ed[:, i], ls="--", color=COLORS[i], lw=1.2, label=f"{EULER[i]} desired")
        ax.plot(t, ee[:, i], color=COLORS[i], lw=2.2, alpha=0.6, label=f"{EULER[i]} achieved")
    ax.set_ylabel("Z-Y-X Euler angle / deg")
    ax.set_xlabel("t / s")
    ax.set_title("end-effector orientation" + ("" if sc.tracks_orientation else " (not tracked)"), fontsize=10)
    ax.legend(fontsize=8, ncol=3, loc="best")

    ax = axs[0, 1]
    ax.plot(t, 1e3 * np.linalg.norm(log["p_e"] - log["p_d"], axis=1), color="k")
    ax.set_ylabel("|p_e - p_d| / mm")
    ax.set_title("position deviation from the path", fontsize=10)
    ax = axs[1, 1]
    ax.plot(t, rotation_angles_deg(log["R_e"], log["R_d"]), color="k")
    ax.set_ylabel("angle(R_e R_d^T) / deg")
    ax.set_xlabel("t / s")
    ax.set_title("orientation deviation from the path", fontsize=10)
    return _finish(fig, axs.flat, sc, log, "end-effector tracking, desired (dashed) vs achieved", path, plt)


def base_attitude(sc: Scenario, log: dict, path: Path, plt) -> Path:
    t = log["t"]
    R0 = base_rotations(log)
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.2))
    ax = axs[0]
    if sc.steers_base:  # the planned base path, R_0d(t) = Rot(u_b, s(t) phi_b) R_0(0)
        prof, rot = Trapezoid(sc.t_f, sc.t_s), RotationPath(R0[0], quat_to_matrix(log["quat_target"]))
        R0d = np.array([rot.rotation(prof(x)[0]) for x in t])
        both = _unwrap_deg(np.concatenate([euler_zyx_deg_rows(R0d), euler_zyx_deg_rows(R0)]))
        desired, eul = both[: len(t)], both[len(t):]
        for i in range(3):
            ax.plot(t, desired[:, i], color=COLORS[i], ls="--", lw=1.2, label=f"{EULER[i]} desired")
        dev, dev_label = rotation_angles_deg(R0, R0d), "deviation from the planned base path / deg"
    else:
        eul = _unwrap_deg(euler_zyx_deg_rows(R0))
        dev, dev_label = rotation_angles_deg(R0, R0[0]), "rotation from the initial attitude / deg"
    for i in range(3):
        ax.plot(t, eul[:, i], color=COLORS[i], lw=2.2, alpha=0.6,
                label=f"{EULER[i]} achieved" if sc.steers_base else EULER[i])
    ax.set_ylabel("base Z-Y-X Euler angle / deg")
    ax.set_title("base attitude" + (", desired (dashed) vs achieved" if sc.steers_base else ""), fontsize=10)
    ax.legend(fontsize=8, ncol=2 if sc.steers_base else 1)
    ax = axs[1]
    ax.plot(t, dev, color="k")
    ax.set_ylabel(dev_label)
    ax.set_title(f"max = {dev.max():.3g} deg", fontsize=10)
    ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4))
    for a in axs:
        a.set_xlabel("t / s")
    return _finish(fig, axs, sc, log, "base attitude", path, plt)


def joints(sc: Scenario, log: dict, path: Path, plt) -> Path:
    """Joint coordinates and rates, one column of panels per display unit (deg for revolute
    joints, m for prismatic ones: a robot with both kinds gets two, so metres are never
    drawn on a degree axis), each with the rate limits of its joints."""
    from ..joints import display_units

    t = log["t"]
    js = joint_scale(sc)
    units = display_units(sc.robot.joint_kinds)
    groups = list(dict.fromkeys(units))   # first-seen order: the robot's first joint's unit on the left
    fig, axs = plt.subplots(2, len(groups), figsize=(10 if len(groups) == 1 else 13, 7), sharex=True, squeeze=False)
    names = list(getattr(sc.robot, "joint_names", None) or [l.name for l in sc.robot.links])
    cmap = plt.get_cmap("tab10")
    # a stopped run's last row has no rates (the refused step): leave it out of the rate plot
    r = slice(None, -1) if int(log["status"][-1]) != 0 else slice(None)
    for g, unit in enumerate(groups):
        cols = [i for i in range(sc.robot.n) if units[i] == unit]
        for i in cols:
            axs[0, g].plot(t, log["theta"][:, i] * js[i], color=cmap(i % 10), label=names[i])
            axs[1, g].plot(t[r], log["qdot"][r, i] * js[i], color=cmap(i % 10), label=names[i])
        limits = np.unique(sc.robot.rate_limits[cols] * js[cols])
        rmax = float(np.abs(log["qdot"][:, cols] * js[cols]).max())
        for lim in limits[limits < 3 * max(rmax, 1e-300)]:
            for sign in (1, -1):
                axs[1, g].axhline(sign * lim, color="red", ls="--", lw=0.8)
        axs[0, g].set_ylabel(f"{'joint angle' if unit == 'deg' else 'joint position'} / {unit}")
        axs[1, g].set_ylabel(f"joint rate / {unit}/s")
        axs[1, g].set_xlabel("t / s")
        axs[1, g].set_title(f"max |rate| = {rmax:.3g} {unit}/s (rate limits: "
                            + ", ".join(f"{x:g}" for x in limits) + ", dashed when in range)", fontsize=10)
        for a in axs[:, g]:
            a.legend(fontsize=8, ncol=min(len(cols), 6), loc="best")
    return _finish(fig, list(axs.ravel()), sc, log, "joint angles and rates", path, plt)


def conditioning(sc: Scenario, log: dict, path: Path, plt) -> Path:
    t = log["t"]
    fig, axs = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    ax = axs[0]
    sigma = np.maximum(log["sigma"], 1e-300)
    ax.semilogy(t, sigma, color="k", label="sigma_min estimate")
    ax.axhline(sc.epsilon, color="red", ls="--", lw=1, label=f"epsilon = {sc.epsilon:g}")
    ax.set_ylabel("smallest singular value")
    ax.legend(fontsize=8)
    ax = axs[1]
    ax.plot(t, log["lam"], color="tab:purple", label="lambda (damping used)")
    ax.set_ylabel("lambda")
    ax.set_ylim(0.0, 1.15 * max(float(np.max(log["lam"])), sc.lam, sc.lambda_max, 1e-12))
    ax.set_xlabel("t / s")
    ax.legend(fontsize=8)
    sing = np.asarray(log["singular"], dtype=bool)
    for a in axs:
        if sing.any():
            a.fill_between(t, 0, 1, where=sing, transform=a.get_xaxis_transform(),
                           color="red", alpha=0.12, lw=0, label="singular region")
    # the whole run's (plotted_log): the rows drawn may be fewer
    steps = int(log["singular_steps"]) if "singular_steps" in log else singular_steps(log)
    return _finish(fig, axs, sc, log,
                   f"conditioning and damping ({sc.damping}; {steps} singular-region steps)", path, plt)


def end_effectors(sc: Scenario, log: dict, path: Path, plt) -> Path:
    """Several end effectors: each one's position (desired dashed) and its deviation from
    its path, and the base rotation from its start (the balance / held-base story)."""
    t = log["t"]
    names = sc.robot.end_effectors
    k = len(names)
    fig, axs = plt.subplots(2, k + 1, figsize=(4.2 * (k + 1), 7), sharex=True)
    md = sc.mode_info
    for e, name in enumerate(names):
        ax = axs[0, e]
        for i in range(3):
            ax.plot(t, log["p_d_ee"][:, e, i], ls="--", color=COLORS[i], lw=1.2)
            ax.plot(t, log["p_e_ee"][:, e, i], color=COLORS[i], lw=2.2, alpha=0.6, label=AXES[i])
        tracked = [w for w, on in (("position", md.tracks_position_of(e)), ("orientation", md.tracks_orientation_of(e))) if on]
        ax.set_title(f"{name}: " + (" + ".join(tracked) + " tracked" if tracked else "not tracked (free)"), fontsize=10)
        ax.set_ylabel("position / m")
        ax.legend(fontsize=8, ncol=3)
        ax = axs[1, e]
        ax.plot(t, 1e3 * np.linalg.norm(log["p_e_ee"][:, e] - log["p_d_ee"][:, e], axis=1), color="k",
                label="|p_e - p_d| / mm")
        ax.plot(t, rotation_angles_deg(log["R_e_ee"][:, e], log["R_d_ee"][:, e]), color="tab:purple",
                label="angle(R_e R_d^T) / deg")
        ax.set_xlabel("t / s")
        ax.set_title("deviation from its path" if tracked else "moves with the other arm", fontsize=10)
        ax.legend(fontsize=8)
    R0 = base_rotations(log)
    dev = rotation_angles_deg(R0, R0[0])
    axs[0, k].plot(t, dev, color="k")
    axs[0, k].set_ylabel("base rotation from the start / deg")
    axs[0, k].set_title(f"base attitude: max {dev.max():.3g} deg", fontsize=10)
    axs[0, k].ticklabel_format(axis="y", style="sci", scilimits=(-3, 4))
    axs[1, k].semilogy(t, np.maximum(log["sigma"], 1e-300), color="k")
    axs[1, k].set_title("sigma_min estimate" + (" (m > n: 0, least squares)" if md.m > sc.robot.n else ""),
                        fontsize=10)
    axs[1, k].set_xlabel("t / s")
    return _finish(fig, axs.flat, sc, log, f"{k} end effectors, m = {md.m} task rows, n = {sc.robot.n} joints",
                   path, plt)


FIGURES = {
    "ee_tracking.png": ee_tracking,
    "base_attitude.png": base_attitude,
    "joints.png": joints,
    "conditioning.png": conditioning,
}


# A figure is about 1,000 pixels wide: a longer run is plotted on at most about PLOT_ROWS of
# its rows, PLOT_BUCKETS consecutive groups of rows each giving its first and last row and the
# rows of every plotted series' smallest and largest value in it (so every peak, such as a
# rate spike at a singularity, is drawn as it is), and every row where the singular-region
# flag or the status changes. The figures of a 1,000,500-row run took 37.5 s and 1.8 GB (3.4 s,
# 0.8 GB so).
PLOT_BUCKETS = 1000
PLOT_ROWS = 4 * PLOT_BUCKETS


def _series(log: dict, n: int) -> list[np.ndarray]:
    """The plotted quantities of a log of n rows as (n, c) arrays: every logged array of n
    rows, and the derived ones the figures draw (path deviations, base rotation)."""
    out = [np.asarray(v, dtype=float).reshape(n, -1) for k, v in log.items()
           if isinstance(v, np.ndarray) and v.ndim >= 1 and len(v) == n and k != "t" and v.dtype.kind in "fiub"]
    if "p_e" in log and "p_d" in log:
        out.append(np.linalg.norm(np.asarray(log["p_e"]) - np.asarray(log["p_d"]), axis=1)[:, None])
    if "R_e" in log and "R_d" in log:
        out.append(rotation_angles_deg(np.asarray(log["R_e"]), np.asarray(log["R_d"]))[:, None])
    if "quat" in log:
        R0 = base_rotations(log)
        out += [rotation_angles_deg(R0, R0[0])[:, None], euler_zyx_deg_rows(R0)]
    if "p_e_ee" in log:
        out.append(np.linalg.norm(np.asarray(log["p_e_ee"]) - np.asarray(log["p_d_ee"]), axis=2))
        out.append(rotation_angles_deg(np.asarray(log["R_e_ee"]), np.asarray(log["R_d_ee"])))
    return out


def plotted_rows(log: dict) -> np.ndarray | None:
    """The rows of `log` the figures draw (sorted), None for all of them (PLOT_ROWS or fewer)."""
    n = len(log["t"])
    if n <= PLOT_ROWS:
        return None
    size = -(-n // PLOT_BUCKETS)                     # rows per bucket (the last one may be short)
    starts = np.arange(0, n, size)
    keep = [starts, np.minimum(starts + size, n) - 1, [n - 1]]
    full = (n // size) * size
    for x in _series(log, n):
        head = x[:full].reshape(-1, size, x.shape[1])
        for smallest in (True, False):
            keep.append((_extreme(head, smallest) + starts[: len(head)][:, None]).ravel())
            if full < n:
                keep.append(full + _extreme(x[None, full:], smallest)[0])
    for key in ("singular", "status"):
        if key in log:
            v = np.asarray(log[key])
            keep.append(np.flatnonzero(v[1:] != v[:-1]) + 1)
            keep.append(np.flatnonzero(v[1:] != v[:-1]))
    return np.unique(np.concatenate([np.asarray(k, dtype=np.int64).ravel() for k in keep]))


def _extreme(x: np.ndarray, smallest: bool) -> np.ndarray:
    """Per bucket and column of x (buckets, rows, c): the row of the smallest (or largest)
    value, NaN ignored (a bucket of NaN only: its first row)."""
    filled = np.where(np.isnan(x), np.inf if smallest else -np.inf, x)
    return np.argmin(filled, axis=1) if smallest else np.argmax(filled, axis=1)


def singular_steps(log: dict) -> int:
    """The run's steps in the singular region (a complete run's last row is a copy, no step)."""
    sing = np.asarray(log["singular"], dtype=bool)
    return int((sing[:-1] if int(log["status"][-1]) == 0 else sing).sum())


def plotted_log(log: dict) -> dict:
    """`log` with its per-row arrays taken at plotted_rows (the log itself when short), and
    `singular_steps`, the whole run's count of singular-region steps (a title says it)."""
    rows = plotted_rows(log)
    steps = singular_steps(log)
    if rows is None:
        return dict(log, singular_steps=steps)
    n = len(log["t"])
    out = {k: (v[rows] if isinstance(v, np.ndarray) and v.ndim >= 1 and len(v) == n else v) for k, v in log.items()}
    out["singular_steps"] = steps
    return out


def write_figures(out_dir: str | Path, sc: Scenario, log: dict) -> list[Path]:
    plt = _plt()
    out = Path(out_dir)
    log = plotted_log(log)
    written = [fn(sc, log, out / name, plt) for name, fn in FIGURES.items()]
    if "p_e_ee" in log:
        written.append(end_effectors(sc, log, out / "end_effectors.png", plt))
    return written
