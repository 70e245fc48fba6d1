"""`symgen simulate --runlog DIR/runlog.npz --out DIR2`: replay a planned or NLP-optimised
joint trajectory (its run log, symgen.runlog) in MuJoCo (free-floating base, zero gravity,
computed torque) and compare the physics with the run's own prediction.

The robot is the run log's (its robot_path, checked against its robot_sha256); `--robot FILE`
points at a moved copy of that file (same sha256). Writes DIR2/replay.csv,
DIR2/replay_summary.json and DIR2/replay_*.png; prints the summary.
Exit status 0 on success, 2 if the run log or robot cannot be loaded."""
from __future__ import annotations

import sys
from pathlib import Path

from ..errors import REPORTED, check_run_folder, reports_errors, shown
from .interp import KINDS
from .defaults import DEFAULT_KD, DEFAULT_KP, DEFAULT_PHYSICS_DT, INTEGRATORS

PRINTED = [
    ("scenario", "scenario"), ("producer", "backend"), ("producer_status", "backend status"), ("mode", "mode"),
    ("robot", "robot"), ("rows", "samples"),
    ("sample_dt", "sample dt [s]"), ("physics_dt", "physics step [s]"), ("interpolation", "interpolation"),
    ("max_base_attitude_diff_deg", "max base attitude diff [deg]"),
    ("final_base_attitude_diff_deg", "final base attitude diff [deg]"),
    ("max_base_attitude_change_sim_deg", "max base attitude change, MuJoCo [deg]"),
    ("max_base_attitude_change_plan_deg", "max base attitude change, planned [deg]"),
    ("max_ee_position_diff_m", "max EE position diff [m]"),
    ("max_ee_attitude_diff_deg", "max EE attitude diff [deg]"),
    ("max_linear_momentum", "max |P| [kg m/s]"), ("max_angular_momentum", "max |L| [kg m^2/s]"),
    ("max_joint_tracking_error", "max joint tracking error [deg|m]"),
    ("wall_time_s", "wall time [s]"),
]


def add_arguments(p):
    p.add_argument("--runlog", required=True, type=Path,
                   help="runlog.npz written by `symgen plan` or `symgen optimize` (or the folder holding it)")
    p.add_argument("--out", required=True, type=Path, help="output folder (created if needed)")
    p.add_argument("--robot", default=None, type=Path, metavar="FILE",
                   help="robot file (TOML or URDF, or a shipped robot's name) to use instead of the run "
                        "log's robot_path (e.g. the file moved); "
                        "it must have the sha256 the run log records")
    p.add_argument("--physics-dt", type=float, default=DEFAULT_PHYSICS_DT,
                   help=f"largest physics step [s] (default {DEFAULT_PHYSICS_DT:g}); each sample interval "
                        "is split into equal steps")
    p.add_argument("--interpolation", choices=KINDS, default="auto",
                   help="joint interpolation through the samples (default auto: C2 spline for Euler "
                        "samples, Hermite with the logged rates for piecewise-quadratic ones)")
    p.add_argument("--integrator", choices=INTEGRATORS, default="rk4",
                   help="rk4: RK4 with the control law at every stage (default); mujoco: mj_step, "
                        "torque held over the step")
    p.add_argument("--kp", type=float, default=DEFAULT_KP, help=f"PD position gain [1/s^2] (default {DEFAULT_KP:g})")
    p.add_argument("--kd", type=float, default=DEFAULT_KD, help=f"PD rate gain [1/s] (default {DEFAULT_KD:g})")
    p.add_argument("--no-figures", action="store_true", help="write only replay.csv and replay_summary.json")


def _fmt(v):
    if isinstance(v, float):
        return f"{v:.6g}"
    return "-" if v is None or v == "" else str(v)


@reports_errors("symgen simulate", code=2, errors=REPORTED + (ValueError, FloatingPointError))
def run(args) -> int:
    from . import REPLAY_FILES, REPLAY_SUMMARY, replay_runlog, wrote_replay_folder

    try:
        import mujoco  # noqa: F401
    except ModuleNotFoundError:
        print("symgen simulate: needs MuJoCo (the replay extra: pip install 'symgen[replay]')", file=sys.stderr)
        return 2

    from .sim import check_options

    check_options(args.physics_dt, args.kp, args.kd)   # before anything is read or written
    # a file, under a file, not writable, a user's files under the replay's names: one line before it runs
    check_run_folder(args.out, REPLAY_FILES, wrote_replay_folder, evidence="no symgen replay summary beside them",
                     summary=REPLAY_SUMMARY)
    res = replay_runlog(args.runlog, args.out, robot=args.robot, figures=not args.no_figures,
                        physics_dt=args.physics_dt, kp=args.kp, kd=args.kd, interpolation=args.interpolation,
                        integrator=args.integrator)
    for key, label in PRINTED:
        print(f"{label:42s} {_fmt(res.summary.get(key))}")
    print("wrote " + ", ".join(shown(p) for p in res.written))
    return 0
