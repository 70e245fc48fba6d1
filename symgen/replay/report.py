"""Replay outputs: replay.csv, replay_summary.json and PNG figures."""
from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from ..fileio import atomic_open, atomic_write_bytes, atomic_write_json, csv_header


def ee_columns(name: str) -> list[str]:
    """replay.csv's columns of end effector `name` (robots with k > 1): the sim pose and its
    differences from the plan."""
    return ([f"pe_{name}_{a}" for a in "xyz"] + [f"ee_{name}_{a}_deg" for a in "zyx"]
            + [f"ee_{name}_pos_diff_m", f"ee_{name}_att_diff_deg"])


def csv_columns(n: int, end_effectors=None) -> list[str]:
    """replay.csv's columns (docs/output.md) for n joints; `end_effectors`: the names of a
    robot's k > 1 end effectors, whose columns (ee_columns) follow in that order (the
    unnamed pe_/ee_ columns are the first end effector's, the diff columns the largest over
    all of them)."""
    return (["t"] + [f"theta_{i}" for i in range(1, n + 1)] + [f"theta_err_{i}" for i in range(1, n + 1)]
            + [f"tau_{i}" for i in range(1, n + 1)]
            + ["q_w", "q_x", "q_y", "q_z", "base_z_deg", "base_y_deg", "base_x_deg",
               "dbase_z_deg", "dbase_y_deg", "dbase_x_deg", "base_att_diff_deg", "base_change_deg",
               "pe_x", "pe_y", "pe_z", "ee_z_deg", "ee_y_deg", "ee_x_deg", "ee_pos_diff_m", "ee_att_diff_deg",
               "P_x", "P_y", "P_z", "L_x", "L_y", "L_z", "com_x", "com_y", "com_z"]
            + [c for name in (end_effectors or ()) for c in ee_columns(name)])


def write_csv(path: str | Path, sim: dict, series: dict, scale: np.ndarray) -> Path:
    """replay.csv; `scale`: per-joint SI -> display factors (symgen.joints.display_scales)."""
    path = Path(path)
    n = sim["theta"].shape[1]
    names = series.get("ee_names")
    per_ee = [a for e in range(len(names or ())) for a in (
        sim["p_e_ee"][:, e], series["ee_euler_sim_ee"][:, e], series["ee_pos_diff_ee"][:, e],
        series["ee_att_diff_ee"][:, e])]
    table = np.column_stack([
        sim["t"], sim["theta"] * scale, series["theta_err"], sim["tau"], sim["quat"], series["base_euler_sim"],
        series["base_euler_diff"], series["base_att_diff"], series["base_change_sim"], sim["p_e"],
        series["ee_euler_sim"], series["ee_pos_diff"], series["ee_att_diff"], sim["P"], sim["L"],
        sim["com"],
    ] + per_ee)
    cols = csv_columns(n, names)
    assert table.shape[1] == len(cols)
    # %.17g: every double round-trips exactly
    with atomic_open(path, "w") as f:
        f.write(csv_header(cols))
        np.savetxt(f, table, fmt="%.17g", delimiter=",")
    return path


def write_summary(path: str | Path, summary: dict) -> Path:
    return atomic_write_json(path, summary)


def _title(summary: dict) -> str:
    bits = [summary.get("scenario") or Path(summary["runlog"]).parent.name]
    if summary.get("mode"):
        bits.append(f"mode {summary['mode']}")
    bits.append(f"samples every {summary['sample_dt']:g} s, physics step {summary['physics_dt']:g} s")
    return " | ".join(bits)


def write_figures(out_dir: str | Path, sim: dict, series: dict, summary: dict) -> list[Path]:
    from ..plotting import headless

    plt = headless()   # no backend selected: the user's session keeps its own
    out_dir = Path(out_dir)
    t = sim["t"]
    title = _title(summary)
    written = []
    labels = ["z (yaw)", "y (pitch)", "x (roll)"]
    colors = ["tab:blue", "tab:orange", "tab:green"]

    def save(fig, name):
        fig.suptitle(title, fontsize=10)
        fig.tight_layout()
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=110)
        plt.close(fig)
        written.append(atomic_write_bytes(out_dir / name, buf.getvalue()))

    # 1. base attitude
    fig, ax = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for j in range(3):
        ax[0].plot(t, series["base_euler_sim"][:, j], color=colors[j], lw=1.8, label=f"{labels[j]} MuJoCo")
    for j in range(3):
        ax[0].plot(t, series["base_euler_plan"][:, j], color="k", lw=0.9, ls="--",
                   label="planned" if j == 0 else None)
    ax[0].set_ylabel("base Z-Y-X Euler angle [deg]")
    ax[0].legend(fontsize=8, ncol=4, loc="best")
    ax[0].grid(alpha=0.3)
    ax[0].ticklabel_format(axis="y", useOffset=False)
    for j in range(3):
        ax[1].plot(t, series["base_euler_diff"][:, j], color=colors[j], lw=1.2, label=f"{labels[j]}: MuJoCo - planned")
    ax[1].plot(t, series["base_att_diff"], color="k", lw=1.5, label="attitude difference (angle)")
    ax[1].set_ylabel("difference [deg]")
    ax[1].set_xlabel("t [s]")
    ax[1].legend(fontsize=8, loc="best")
    ax[1].grid(alpha=0.3)
    ax[1].set_title(f"max attitude difference {summary['max_base_attitude_diff_deg']:.3g} deg; "
                    f"MuJoCo base turns {summary['max_base_attitude_change_sim_deg']:.3g} deg, "
                    f"planned {summary['max_base_attitude_change_plan_deg']:.3g} deg", fontsize=9)
    save(fig, "replay_base_attitude.png")

    # 2. end effector
    fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    ax[0].plot(t, 1e3 * series["ee_pos_diff"], color="tab:blue")
    ax[0].set_title(f"max {summary['max_ee_position_diff_m']:.3g} m", fontsize=9)
    ax[0].set_ylabel("|p_e MuJoCo - planned| [mm]")
    ax[0].grid(alpha=0.3)
    ax[1].plot(t, series["ee_att_diff"], color="tab:red")
    ax[1].set_title(f"max {summary['max_ee_attitude_diff_deg']:.3g} deg", fontsize=9)
    ax[1].set_ylabel("EE attitude difference [deg]")
    ax[1].set_xlabel("t [s]")
    ax[1].grid(alpha=0.3)
    save(fig, "replay_end_effector.png")

    # 3. momentum
    fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    def floor(*xs):  # exact zeros (the first sample) would stretch a log axis
        pos = np.concatenate([x[x > 0] for x in xs])
        return max(1e-20, 0.3 * pos.min()) if pos.size else 1e-20

    fl = floor(series["P_norm"], series["L_norm"])
    ax[0].semilogy(t, np.maximum(series["P_norm"], fl), label="|P| [kg m/s]")
    ax[0].semilogy(t, np.maximum(series["L_norm"], fl), label="|L| about the CoM [kg m^2/s]")
    ax[0].set_ylabel("total momentum")
    ax[0].legend(fontsize=8)
    ax[0].grid(alpha=0.3, which="both")
    ax[0].set_title(f"max |P| {summary['max_linear_momentum']:.2g}, max |L| {summary['max_angular_momentum']:.2g} "
                    "(zero up to the integrator's round-off)", fontsize=9)
    ax[1].semilogy(t, np.maximum(series["com_norm"], floor(series["com_norm"])), color="tab:green")
    ax[1].set_ylabel("|system CoM| [m]")
    ax[1].set_xlabel("t [s]")
    ax[1].grid(alpha=0.3, which="both")
    save(fig, "replay_momentum.png")

    # 4. joints
    units = summary.get("joint_units", [])
    n = sim["tau"].shape[1]
    fig, ax = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for i in range(n):
        ax[0].plot(t, series["theta_err"][:, i], lw=1.0, label=f"joint {i + 1}")
        ax[1].plot(t, sim["tau"][:, i], lw=1.0, label=f"joint {i + 1}")
    u = " | ".join(dict.fromkeys(units)) or "SI"
    ax[0].set_ylabel(f"theta MuJoCo - planned [{u}]")
    ax[0].set_title(f"joint tracking at the samples, max {summary['max_joint_tracking_error']:.2g} {u}", fontsize=9)
    ax[0].legend(fontsize=8, ncol=min(n, 6))
    ax[0].grid(alpha=0.3)
    # a revolute joint's torque in N m, a prismatic joint's force in N
    efforts = " | ".join(dict.fromkeys("N" if x == "m" else "N m" for x in units)) or "N m"
    ax[1].set_ylabel(f"joint torque [{efforts}]" if efforts == "N m" else f"joint torque / force [{efforts}]")
    ax[1].set_xlabel("t [s]")
    ax[1].legend(fontsize=8, ncol=min(n, 6))
    ax[1].grid(alpha=0.3)
    save(fig, "replay_joints.png")
    return written
