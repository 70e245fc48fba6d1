"""`symgen plan --scenario NAME_OR_PATH [--backend python|c] --out DIR`: run a planning
scenario, write trajectory.csv, summary.json and the figures, print the summary."""
from __future__ import annotations

import sys
from pathlib import Path

from .backends import BACKENDS, run as run_backend
from .output import summarize, write_summary, write_trajectory_csv
from .scenario import ScenarioError, available_scenarios, load_scenario


def add_arguments(p):
    p.add_argument("--scenario", required=True,
                   help="shipped scenario name (" + ", ".join(available_scenarios()) + ") or path to a scenario TOML file")
    p.add_argument("--backend", choices=BACKENDS, default="python",
                   help="planner: 'c' runs the C runtime (the implementation flight code uses, built "
                        "with the robot's generated model); 'python' runs the numpy reference planner "
                        "(symgen/reference/planner_numpy.py: the same algorithm written for clarity, agreeing "
                        "with C to rounding times the task matrix's conditioning) (default: python)")
    p.add_argument("--out", required=True, type=Path, help="output folder (created if needed)")
    p.add_argument("--no-figures", action="store_true", help="write only trajectory.csv and summary.json")
    p.add_argument("--build-dir", type=Path, default=None, help="C backend: the build cache folder (default $SYMGEN_CACHE_DIR or ~/.cache/symgen/cbind; "
                        "libraries are named by a hash of their sources and flags)")
    p.add_argument("--generated-dir", type=Path, default=None,
                   help="C backend: the robot's generated model folder (default generated/<robot>)")


def _fmt(v):
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, list):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    return str(v)


def run(args) -> int:
    try:
        sc = load_scenario(args.scenario)
    except (ScenarioError, FileNotFoundError) as e:
        print(f"symgen plan: {e}", file=sys.stderr)
        return 2
    try:
        log = run_backend(sc, args.backend, build_dir=args.build_dir, generated_dir=args.generated_dir)
    except (FileNotFoundError, RuntimeError, OSError) as e:
        print(f"symgen plan: the {args.backend} backend failed: {e}", file=sys.stderr)
        return 2
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    summary = summarize(sc, log, args.backend)
    written = [write_trajectory_csv(out / "trajectory.csv", sc, log), write_summary(out / "summary.json", summary)]
    if not args.no_figures:
        from .figures import write_figures

        written += write_figures(out, sc, log)
    keys = ["scenario", "backend", "mode", "status", "steps", "t_end_s", "base_euler_zyx_max_change_deg",
            "base_euler_zyx_final_deg", "base_final_attitude_error_deg", "ee_final_position_error_m",
            "ee_final_orientation_error_deg", "max_joint_rate_deg_s", "min_conditioning", "max_damping",
            "singular_steps"]
    for k in keys:
        print(f"{k:32s} {_fmt(summary[k])}")
    print("wrote " + ", ".join(str(p) for p in written))
    return 0 if summary["complete"] else 1
