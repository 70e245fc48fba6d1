"""Recorded C planner results the tests compare against (regenerated on purpose, like generated/).

    python -m symgen.planning.golden --regenerate     # rewrite tests/planner/golden/*.npz
    python -m symgen.planning.golden --baseline       # rewrite tests/planner/baseline_summaries.json

- tests/planner/baseline_summaries.json: the summary (symgen.planning.output.summarize) of
  every shipped scenario through both backends, recorded before the issue-10 redesign and
  re-recorded only for an intended change of the numerics (the last, 25 December: the
  compensated attitude update and the axis-angle beyond 90 deg of docs/planner.md); the
  C summaries must stay the same to 1e-12 (tests/planner/test_planner_baseline.py).
- tests/planner/golden/<case>.npz: the C backend's run log of every planner case, every
  GOLDEN_STRIDE-th row plus the last one (tests/planner/test_planner_golden.py fails on any
  change of the C results until this command is run again).
"""
from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

import numpy as np

from .scenario import SCENARIOS_DIR, Scenario, available_scenarios, load_scenario, parse_scenario_text

REPO_ROOT = Path(__file__).resolve().parents[2]
TESTS_DIR = REPO_ROOT / "tests" / "planner"
BASELINE = TESTS_DIR / "baseline_summaries.json"
GOLDEN_DIR = TESTS_DIR / "golden"
MACHINE_KEYS = ("source", "robot_source")   # paths of this checkout: not part of the behaviour
GOLDEN_STRIDE = 10
# solver variants of shipped scenarios recorded besides the scenarios themselves
VARIANTS = (("paper-4.4", {"integrator": "rk4"}), ("paper-4.1", {"feedback_gain": 1.0}),
            ("paper-4.2", {"feedback_gain": 0.5, "integrator": "rk4"}))


def shipped_scenarios() -> list[str]:
    """Every shipped scenario the planner runs (the NLP ones are planner scenarios too)."""
    return available_scenarios()


def golden_cases() -> list[tuple[str, dict]]:
    """(scenario, solver overrides) of every recorded C run."""
    return [(name, {}) for name in shipped_scenarios()] + [(n, dict(s)) for n, s in VARIANTS]


def case_name(name: str, solver: dict) -> str:
    return name + "".join(f"--{k}-{v}" for k, v in solver.items())


def scenario_variant(name: str, **solver) -> Scenario:
    """A shipped scenario with some [solver] values replaced."""
    path = SCENARIOS_DIR / f"{name}.toml"
    text = path.read_text(encoding="utf-8")
    for k, v in solver.items():
        text, count = re.subn(rf"(?m)^{k} = .*$", f"{k} = {json.dumps(v)}", text)
        if count != 1:
            raise ValueError(f"{path}: [solver] {k} appears {count} times (expected once)")
    return parse_scenario_text(text, str(path), SCENARIOS_DIR)


def golden_rows(n_rows: int) -> np.ndarray:
    """Indices of the rows a golden log keeps: every GOLDEN_STRIDE-th and the last."""
    return np.unique(np.append(np.arange(0, n_rows, GOLDEN_STRIDE), n_rows - 1))


def subsample(log: dict) -> dict:
    """The golden part of a run log: its rows at golden_rows, the targets whole."""
    rows = golden_rows(len(log["t"]))
    targets = [k for k in log if k.startswith(("p_target", "R_target", "quat_target"))]
    out = {k: np.asarray(v)[rows] for k, v in log.items() if k not in targets}
    out.update({k: np.asarray(log[k]) for k in targets})
    out["rows"] = rows
    out["n_rows"] = np.array(len(log["t"]))
    return out


def golden_path(name: str, solver: dict) -> Path:
    return GOLDEN_DIR / f"{case_name(name, solver)}.npz"


def write_golden(build_dir: str | Path | None = None, only_missing: bool = False) -> list[Path]:
    """Run every golden case through the C backend and rewrite tests/planner/golden/
    (only_missing: write only the cases that have no golden log yet, keep the others)."""
    from .backends import run_c

    GOLDEN_DIR.mkdir(parents=True, exist_ok=True)
    written = []
    keep = set()
    for name, solver in golden_cases():
        if only_missing and golden_path(name, solver).is_file():
            keep.add(golden_path(name, solver).name)
            continue
        sc = scenario_variant(name, **solver)
        path = golden_path(name, solver)
        data = subsample(run_c(sc, build_dir))
        meta = {"scenario": name, "solver": solver, "robot_sha256": sc.robot.sha256, "stride": GOLDEN_STRIDE,
                "written_by": "python -m symgen.planning.golden --regenerate"}
        tmp = path.with_name(path.name + ".tmp.npz")
        np.savez_compressed(tmp, meta=np.array(json.dumps(meta)), **data)
        tmp.replace(path)
        written.append(path)
        keep.add(path.name)
    for stale in GOLDEN_DIR.glob("*.npz"):
        if stale.name not in keep:
            stale.unlink()
    return written


def baseline_summaries(build_dir: str | Path | None = None, names=None) -> dict:
    """{scenario: {backend: summary}} of every shipped scenario (or of `names`) through both backends."""
    from .backends import BACKENDS, run
    from .output import summarize

    out = {}
    for name in (shipped_scenarios() if names is None else names):
        sc = load_scenario(name)
        out[name] = {}
        for be in BACKENDS:
            s = summarize(sc, run(sc, be, build_dir=build_dir), be)
            out[name][be] = {k: v for k, v in s.items() if k not in MACHINE_KEYS}
    return out


def write_baseline(path: Path = BASELINE, only_missing: bool = False) -> Path:
    """Rewrite the baseline (only_missing: add the shipped scenarios it lacks, keep the rest)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    data = {"note": "summaries of the shipped scenarios, recorded before the issue-10 redesign "
                    "and re-recorded only for an intended change of the numerics (the last: the "
                    "compensated attitude update, 25 December) "
                    "(python -m symgen.planning.golden --baseline); scenarios added later are "
                    "recorded when they are added (--baseline --only-missing)",
            "summaries": {}}
    if only_missing and path.is_file():
        data["summaries"] = json.loads(path.read_text(encoding="utf-8"))["summaries"]
        missing = [n for n in shipped_scenarios() if n not in data["summaries"]]
        data["summaries"].update(baseline_summaries(names=missing))
    else:
        data["summaries"] = baseline_summaries()
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    tmp.replace(path)
    return path


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m symgen.planning.golden", description=__doc__.splitlines()[0])
    p.add_argument("--regenerate", action="store_true",
                   help=f"rerun the C planner and rewrite {GOLDEN_DIR.relative_to(REPO_ROOT)}/*.npz")
    p.add_argument("--baseline", action="store_true", help=f"rewrite {BASELINE.relative_to(REPO_ROOT)}")
    p.add_argument("--only-missing", action="store_true",
                   help="record only the cases that have none yet (new scenarios); keep the rest as they are")
    args = p.parse_args(argv)
    if not (args.regenerate or args.baseline):
        p.error("nothing to do: give --regenerate and/or --baseline")
    if args.regenerate:
        paths = write_golden(only_missing=args.only_missing)
        size = sum(q.stat().st_size for q in paths)
        print(f"wrote {len(paths)} golden run logs ({size / 1e6:.2f} MB) to {GOLDEN_DIR}")
    if args.baseline:
        print(f"wrote {write_baseline(only_missing=args.only_missing)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
