"""`symgen optimize --scenario NAME_OR_PATH --out DIR`: optimize a whole path with IPOPT,
verify it by an independent integration and write what `symgen plan` writes (runlog.npz
for the tools, backend "nlp": the verified trajectory, which `symgen simulate --runlog DIR`
replays; trajectory.csv, summary.json and figures for people) plus knots.csv, the
optimized joint table that the C playback (runtime_c/src/symgen_playback.c) interpolates.
`--warm-start RUNLOG` starts IPOPT from a planner run log (`symgen plan` output) instead of
the scenario's own warm start."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from .. import runlog
from ..errors import REPORTED, check_run_folder, reports_errors, shown
from ..fileio import atomic_open, record_written, writing_into
from ..joints import display_scales
from ..planning.generated import GeneratedError, find_generated
from ..planning.output import (OTHER_RUN_FILES, RUN_FILES, previous_animation, remove_stale, start_writing,
                               write_summary, write_trajectory_csv)
from ..planning.scenario import available_scenarios
from .config import load_nlp_scenario
from .optimize import NLPStatus, optimize


def add_arguments(p):
    shipped = [s for s in available_scenarios() if s.startswith("paper-nlp") or "nlp" in s]
    p.add_argument("--scenario", required=True,
                   help="shipped NLP scenario name (" + ", ".join(shipped) + ") or path to a scenario TOML "
                        "file with an [nlp] table")
    p.add_argument("--out", required=True, type=Path, help="output folder (created if needed)")
    p.add_argument("--no-figures", action="store_true", help="write only runlog.npz, the CSV files and summary.json")
    p.add_argument("--warm-start", type=Path, default=None, metavar="RUNLOG",
                   help="start from this planner run log (runlog.npz of `symgen plan` on the same scenario, "
                        "or its folder) instead of the scenario's [nlp].warm_start")
    p.add_argument("--verbose", action="store_true", help="print IPOPT's iteration log")
    p.add_argument("--c-playback", action="store_true",
                   help="also play the optimized joint table in the C runtime (symgen_playback.c, built with "
                        "the robot's generated model) and record its difference from the verification")
    p.add_argument("--build-dir", type=Path, default=None,
                   help="--c-playback: the build cache for the shared library (default: the binding's user cache)")
    p.add_argument("--generated-dir", type=Path, default=None,
                   help="--c-playback: the robot's generated model folder (default: found as `symgen plan` finds it)")


def knot_columns(n: int) -> list[str]:
    return (["t"] + [f"theta_{i + 1}" for i in range(n)] + [f"qdot_{i + 1}" for i in range(n)]
            + [f"qddot_{i + 1}" for i in range(n)])


def write_knots_csv(path: Path, nsc, sol) -> Path:
    """The optimized joint table: knot times, theta (deg), qdot (deg/s) and the constant
    qddot of the interval that starts at the knot (deg/s^2; 0 on the last row); prismatic
    joints in m, m/s, m/s^2."""
    js = display_scales(nsc.scenario.robot.joint_kinds)
    qdd = np.vstack([sol.qddot, np.zeros((1, sol.qddot.shape[1]))])
    table = np.column_stack([sol.t, sol.theta * js, sol.qdot * js, qdd * js])
    with atomic_open(path, "w") as f:
        f.write(",".join(knot_columns(sol.theta.shape[1])) + "\n")
        for row in table:
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    return path


def c_playback(nsc, res, build_dir=None, generated_dir=None) -> dict:
    """Play the optimized table in C (RK4 at the verification's dt) and compare it with the
    verification's Python integration of the same table."""
    from . import playback

    name = nsc.scenario.robot.name
    try:
        # the generated model as `symgen plan` finds it; the library in the binding's cache
        gen, _ = find_generated(nsc.scenario, "double", generated_dir)
        lib = playback.build_library(gen, build_dir)
        ver = res.summary["verification"]
        sol = res.solution
        c = playback.play(lib, f"{name}_model", sol.t, sol.theta, sol.qdot, nsc.scenario.quat0, ver["dt_s"], "rk4")
    except (OSError, RuntimeError, GeneratedError) as e:
        return {"ok": False, "error": str(e)}
    k = min(len(c["quat"]), len(res.log["quat"]))
    return {
        "ok": c["status"] == 0 and c["steps"] == ver["steps"],
        "status": int(c["status"]), "steps": int(c["steps"]), "library": str(lib),
        "max_quat_diff": float(np.abs(c["quat"][:k] - res.log["quat"][:k]).max()),
        "max_theta_diff": float(np.abs(c["theta"][:k] - res.log["theta"][:k]).max()),
    }


def _fmt(v):
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    return str(v)


def write_runlog(path: Path, nsc, res) -> Path:
    """DIR/runlog.npz: the verified trajectory (res.log) in SI units, backend "nlp", the NLP's
    final status, the verification's time step."""
    ver = res.summary["verification"]
    return runlog.save(path, res.log, robot=nsc.scenario.robot, scenario=nsc.scenario, backend="nlp",
                       dt=ver["dt_s"], status=res.status.name, status_code=int(res.status))


def _write_run(out: Path, nsc, res, figures: bool) -> list[Path]:
    """The result's files into run folder `out` (its lock held); returns what it wrote."""
    before = previous_animation(out)   # a previous plan's --animate NAME: not this run's, removed below
    also = (before,) if before else ()
    start_writing(out, also)   # the old run log first, the new one last: never a new table beside an old log
    written = []
    if res.log is not None:
        written.append(write_trajectory_csv(out / "trajectory.csv", nsc.scenario, res.log))
    if res.solution is not None:
        written.append(write_knots_csv(out / "knots.csv", nsc, res.solution))
    written.append(write_summary(out / "summary.json", res.summary))
    if res.log is not None:
        written.append(write_runlog(out / runlog.FILENAME, nsc, res))
    if res.log is not None and figures:
        from ..planning.figures import write_figures

        written += write_figures(out, nsc.scenario, res.log)
    # a previous run's log, tables and figures that this result does not replace (an NLP that
    # failed before a trajectory): removed, or simulate would replay them as this run's
    remove_stale(out, RUN_FILES + OTHER_RUN_FILES + also, written)
    record_written(out / "summary.json", written)   # what the next run may replace
    return written


@reports_errors("symgen optimize", code=2, errors=REPORTED + (GeneratedError,))
def run(args) -> int:
    # a file, under a file, not writable, a user's files under the run's names: one line before the solve
    previous = previous_animation(Path(args.out))   # it replaces (removes) that one too: it must be symgen's
    check_run_folder(args.out, RUN_FILES + OTHER_RUN_FILES + ((previous,) if previous else ()),
                     runlog.wrote_run_folder)
    nsc = load_nlp_scenario(args.scenario)
    if getattr(args, "c_playback", False) and args.generated_dir is not None:
        find_generated(nsc.scenario, "double", args.generated_dir)   # a wrong folder: one line before the solve
    warm = None
    if getattr(args, "warm_start", None) is not None:
        # the scenario's robot (checked against the log's sha256 and joints): the log's robot
        # file may have moved since
        warm = runlog.load(args.warm_start, robot=nsc.scenario.robot)
    res = optimize(nsc, verbose=args.verbose, planned=warm)
    if getattr(args, "c_playback", False) and res.solution is not None and res.log is not None:
        res.summary["c_playback"] = c_playback(nsc, res, args.build_dir, args.generated_dir)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    with writing_into(out):   # a second run into the folder waits for this one's files
        written = _write_run(out, nsc, res, figures=not args.no_figures)
    s = res.summary
    ip = s["nlp"].get("ipopt", {})
    ver = s.get("verification") or {}
    lines = [
        ("scenario", s["scenario"]), ("problem", s["nlp"]["problem"]), ("status", s["status"]),
        ("message", s["message"]),
        ("ipopt_status", ip.get("ipopt_status")), ("iterations", ip.get("iterations")),
        ("solve_time_s", ip.get("solve_time_s")),
        ("presolve (iterations, s)", (ip["presolve"]["iterations"], round(ip["presolve"]["solve_time_s"], 3))
         if "presolve" in ip else None),
        ("total iterations, solve time s", (ip.get("total_iterations"), ip.get("total_solve_time_s"))
         if ip else None),
        ("objective", ip.get("objective")),
        ("constraint_violation", ip.get("constraint_violation")),
        ("warm_start", s["nlp"].get("warm_start", {}).get("used")),
    ]
    for k in ("ee_final_position_error_m", "ee_final_orientation_error_deg", "base_final_attitude_error_deg",
              "base_euler_zyx_max_change_deg", "nlp_vs_verified_max_quat_diff_deg",
              "nlp_vs_verified_final_position_diff_m", "max_rate_ratio", "passed"):
        if k in ver:
            lines.append(("verified " + k, ver[k]))
    if "c_playback" in s:
        cp = s["c_playback"]
        lines.append(("C playback vs verification (max |dq|)", cp.get("max_quat_diff", cp.get("error"))))
    for k, v in lines:
        print(f"{k:46s} {_fmt(v)}")
    print("wrote " + ", ".join(shown(p) for p in written))
    if res.status != NLPStatus.OK:
        print(f"symgen optimize: {s['status']}: {s['message']}", file=sys.stderr)
        return 1
    if "c_playback" in s and not s["c_playback"]["ok"]:
        print(f"symgen optimize: the C playback failed: {s['c_playback'].get('error') or s['c_playback']}",
              file=sys.stderr)
        return 1
    return 0
