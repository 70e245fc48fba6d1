"""`python -m symgen.demo --out DIR`: the paper's five scenarios and the dual-arm robot's
three through the C planner.

Builds the C planner from generated/xu2008 + runtime_c, runs paper-4.1 .. paper-4.5 with
the C backend, writes each run's trajectory.csv, summary.json, runlog.npz and figures (docs/output.md) to DIR/<scenario>/,
prints one summary table; then the same for the dual-arm servicer (symgen/robots/dualarm.toml,
two 7-joint arms; its model generated into the cache on first use) in its three modes,
with a table per end effector and the figure end_effectors.png; then replays every plan
in MuJoCo and prints the planner-vs-physics differences (`make demo` calls this after
`make generate`)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from . import runlog
from .errors import OutputPathError, check_output_folder, report
from .planning.backends import run as run_backend
from .planning.output import summarize, write_summary, write_trajectory_csv
from .planning.scenario import load_scenario

PAPER = ["paper-4.1", "paper-4.2", "paper-4.3", "paper-4.4", "paper-4.5"]
DUALARM = ["dualarm-pose-balance", "dualarm-dual-pose", "dualarm-dual-pose-held"]


def _vec(v, fmt="{:+.4f}") -> str:
    return "[" + ", ".join(fmt.format(x) for x in v) + "]"


def _opt(v, fmt) -> str:
    return "-" if v is None else fmt.format(v)


def table(rows: list[dict]) -> str:
    head = ["scenario", "mode", "status", "base max change z,y,x (deg)", "base final z,y,x (deg)",
            "EE pos err (m)", "EE ori err (deg)", "max rate (deg/s)", "min sigma"]
    cells = [head] + [[
        s["scenario"], f"{s['mode']} {s['mode_description']}", s["status"],
        _vec(s["base_euler_zyx_max_change_deg"]), _vec(s["base_euler_zyx_final_deg"]),
        _opt(s["ee_final_position_error_m"], "{:.2e}"), _opt(s["ee_final_orientation_error_deg"], "{:.2e}"),
        f"{s['max_joint_rate_deg_s']:.1f}", f"{s['min_conditioning']:.2e}"] for s in rows]
    w = [max(len(c[j]) for c in cells) for j in range(len(head))]
    lines = ["| " + " | ".join(c.ljust(x) for c, x in zip(cells[0], w)) + " |",
             "|" + "|".join("-" * (x + 2) for x in w) + "|"]
    lines += ["| " + " | ".join(c.ljust(x) for c, x in zip(r, w)) + " |" for r in cells[1:]]
    return "\n".join(lines)


def ee_table(rows: list[dict]) -> str:
    """One row per (scenario, end effector) of runs with several end effectors."""
    head = ["scenario", "mode", "m x n", "status", "base max change (deg)", "end effector", "tracked",
            "pos err (m)", "ori err (deg)", "max path pos err (m)", "moved (m)"]
    cells = [head]
    for s in rows:
        for e in s["end_effectors"]:
            tracked = "+".join(w for w, on in (("pos", e["tracks_position"]), ("ori", e["tracks_orientation"])) if on)
            cells.append([s["scenario"], f"{s['mode']}", f"{s['m']} x {s['n']}" + (" LS" if s["least_squares"] else ""),
                          s["status"], f"{max(abs(x) for x in s['base_euler_zyx_max_change_deg']):.3g}", e["name"],
                          tracked or "free", _opt(e["final_position_error_m"], "{:.2e}"),
                          _opt(e["final_orientation_error_deg"], "{:.2e}"),
                          _opt(e["max_path_position_error_m"], "{:.2e}"), f"{e['max_position_change_m']:.3f}"])
    w = [max(len(c[j]) for c in cells) for j in range(len(head))]
    lines = ["| " + " | ".join(c.ljust(x) for c, x in zip(cells[0], w)) + " |",
             "|" + "|".join("-" * (x + 2) for x in w) + "|"]
    lines += ["| " + " | ".join(c.ljust(x) for c, x in zip(r, w)) + " |" for r in cells[1:]]
    return "\n".join(lines)


def _plan(name: str, args, prog: str) -> dict:
    """Plan one scenario, write its outputs to args.out / name; its summary."""
    sc = load_scenario(name)
    log = run_backend(sc, args.backend, build_dir=args.out / "build")
    out = args.out / name
    out.mkdir(parents=True, exist_ok=True)
    summary = summarize(sc, log, args.backend)
    summary["m"], summary["n"] = sc.mode_info.m, sc.robot.n
    write_trajectory_csv(out / "trajectory.csv", sc, log)
    write_summary(out / "summary.json", summary)
    runlog.save(out / runlog.FILENAME, log, robot=sc.robot, scenario=sc, backend=args.backend)
    if not args.no_figures:
        from .planning.figures import write_figures

        write_figures(out, sc, log)
    if summary["stop"] is not None:
        print(f"{prog}: {name}: {summary['stop']['message']}", file=sys.stderr)
    print(f"planned {name} ({args.backend} backend) -> {out}", flush=True)
    return summary


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m symgen.demo", description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=Path("out/demo"))
    p.add_argument("--backend", choices=["c", "python"], default="c")
    p.add_argument("--no-replay", action="store_true", help="skip the MuJoCo physics replay")
    p.add_argument("--no-figures", action="store_true")
    args = p.parse_args(argv)
    try:
        check_output_folder(args.out)
    except OutputPathError as e:
        return report(e, p.prog, 2)
    rows, ok = [], True
    for name in PAPER:
        summary = _plan(name, args, p.prog)
        rows.append(summary)
        ok = ok and bool(summary["complete"])
    print()
    print(f"The paper's five scenarios, {args.backend} planner (xu2008, dt = 0.01 s, explicit Euler, open loop):")
    print(table(rows))
    dual = []
    for name in DUALARM:
        summary = _plan(name, args, p.prog)
        dual.append(summary)
        ok = ok and bool(summary["complete"])
    print()
    print(f"The dual-arm servicer (dualarm: two 7-joint arms, k = 2 end effectors), {args.backend} planner "
          "(dt = 0.01 s, explicit Euler; LS: more task rows than joints, least squares):")
    print(ee_table(dual))
    print(f"\ntrajectory.csv, summary.json and figures in {args.out}/<scenario>/ (end_effectors.png for the dual arm)")
    if not args.no_replay:
        from .replay.demo import replay_all

        print("\nMuJoCo physics replay of the plans:")
        replay = replay_all(args.out, args.out / "replay", figures=not args.no_figures, verbose=True)
        ok = ok and not any("error" in r for r in replay)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
