"""Replay every run log (plan or NLP output) below a folder and print a planner-vs-physics table.

    python -m symgen.replay.demo PLANS_DIR [--out OUT_DIR] [--physics-dt 0.001] [--no-figures]

PLANS_DIR holds one folder per run (e.g. PLANS_DIR/paper-4.1/runlog.npz, as written by
`symgen plan --scenario paper-4.1 --out PLANS_DIR/paper-4.1`); PLANS_DIR itself may be one.
From Python, `replay_all` also takes a mapping run name -> run log (a RunLog in memory,
e.g. symgen.runlog.make(...), or a run-log path).
Each replay goes to OUT_DIR/<run name> (default OUT_DIR = PLANS_DIR/replay); the table
is printed and written to OUT_DIR/replay_table.md and OUT_DIR/replay_table.json.
Exit status: 0 if every run log replayed, 1 otherwise.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ..runlog import FILENAME as RUNLOG
from . import REPLAY_SUMMARY, replay_runlog
from .defaults import DEFAULT_PHYSICS_DT

TABLE = [
    # (header, summary key, format)
    ("run", "run", "{}"),
    ("mode", "mode", "{}"),
    ("complete", "trajectory_complete", "{}"),
    ("t_end s", "t_f", "{:.4g}"),
    ("dt s", "sample_dt", "{:.3g}"),
    ("base diff deg", "max_base_attitude_diff_deg", "{:.3e}"),
    ("base turn (sim) deg", "max_base_attitude_change_sim_deg", "{:.4g}"),
    ("base turn (plan) deg", "max_base_attitude_change_plan_deg", "{:.4g}"),
    ("EE pos diff m", "max_ee_position_diff_m", "{:.3e}"),
    ("EE att diff deg", "max_ee_attitude_diff_deg", "{:.3e}"),
    ("max |P|", "max_linear_momentum", "{:.1e}"),
    ("max |L|", "max_angular_momentum", "{:.1e}"),
    ("joint err", "max_joint_tracking_error", "{:.1e}"),
]


def find_runs(plans_dir: Path) -> dict[str, Path]:
    """run name -> run log: PLANS_DIR's own runlog.npz, then those of its sub-folders (sorted)."""
    plans_dir = Path(plans_dir)
    runs = {plans_dir.name: plans_dir / RUNLOG} if (plans_dir / RUNLOG).is_file() else {}
    runs.update((p.name, p / RUNLOG) for p in sorted(plans_dir.iterdir()) if p.is_dir() and (p / RUNLOG).is_file())
    return runs


def format_table(rows: list[dict]) -> str:
    cells = [[h for h, _, _ in TABLE]]
    for r in rows:
        line = []
        for _, key, fmt in TABLE:
            v = r.get(key)
            line.append("-" if v is None else (fmt.format(v) if not isinstance(v, str) else v))
        cells.append(line)
    widths = [max(len(c[j]) for c in cells) for j in range(len(TABLE))]
    out = ["| " + " | ".join(c.ljust(w) for c, w in zip(cells[0], widths)) + " |",
           "|" + "|".join("-" * (w + 2) for w in widths) + "|"]
    out += ["| " + " | ".join(c.rjust(w) for c, w in zip(line, widths)) + " |" for line in cells[1:]]
    return "\n".join(out)


def replay_all(runs, out_dir=None, figures: bool = True, verbose: bool = True, **options) -> list[dict]:
    """Replay every run: `runs` is a folder (see the module docstring; out_dir defaults to
    runs/replay) or a mapping run name -> RunLog or run-log path (out_dir required). Returns
    one summary per run (with `run` = its name; a failed replay has `error` instead of the
    numbers)."""
    if isinstance(runs, (str, Path)):
        plans_dir = Path(runs)
        out_dir = Path(out_dir) if out_dir is not None else plans_dir / "replay"
        runs = find_runs(plans_dir)
        if not runs:
            raise FileNotFoundError(f"no {RUNLOG} in {plans_dir} or its sub-folders")
    elif out_dir is None:
        raise ValueError("replay_all(mapping of run logs) needs out_dir")
    out_dir = Path(out_dir)
    rows = []
    for name, log in runs.items():
        if verbose:
            print(f"replaying {getattr(log, 'source', log)} ...", flush=True)
        try:
            res = replay_runlog(log, out_dir / name, figures=figures, **options)
            row = dict(res.summary)
        except Exception as e:  # keep going: the table reports it
            row = {"error": f"{type(e).__name__}: {e}"}
        row["run"] = name
        rows.append(row)
    table = format_table(rows)
    out_dir.mkdir(parents=True, exist_ok=True)
    errors = [f"{r['run']}: {r['error']}" for r in rows if "error" in r]
    (out_dir / "replay_table.md").write_text(
        "Planner vs MuJoCo physics replay (max over the samples; diff = MuJoCo - planned)\n\n"
        + table + "\n" + "".join(f"\nFAILED {e}" for e in errors) + "\n")
    (out_dir / "replay_table.json").write_text(json.dumps(rows, indent=2) + "\n")
    if verbose:
        print()
        print(table)
        for e in errors:
            print(f"FAILED {e}")
        print(f"\nper-run outputs: {out_dir}/<run>/ ({REPLAY_SUMMARY}, replay.csv, replay_*.png)")
    return rows


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m symgen.replay.demo", description=__doc__.splitlines()[0])
    p.add_argument("plans_dir", type=Path, help="folder holding the plan outputs (one sub-folder per run)")
    p.add_argument("--out", type=Path, default=None, help="output folder (default PLANS_DIR/replay)")
    p.add_argument("--physics-dt", type=float, default=DEFAULT_PHYSICS_DT, help="largest physics step [s]")
    p.add_argument("--no-figures", action="store_true")
    args = p.parse_args(argv)
    try:
        rows = replay_all(args.plans_dir, args.out, figures=not args.no_figures, physics_dt=args.physics_dt)
    except FileNotFoundError as e:
        print(f"{p.prog}: {e}", file=sys.stderr)
        return 2
    return 1 if any("error" in r for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
