"""Recorded C planner results the tests compare against (regenerated on purpose, like generated/).

    python -m symgen.planning.golden --regenerate     # rewrite tests/planner/golden/*.npz
    python -m symgen.planning.golden --baseline       # rewrite tests/planner/baseline_summaries.json

- tests/planner/baseline_summaries.json: the summary (symgen.planning.output.summarize) of
  every shipped scenario through both backends, recorded before the issue-10 redesign; the
  C summaries must stay the same to 1e-12 (tests/planner/test_planner_baseline.py).
- tests/planner/golden/<case>.npz: the C backend's run log of every planner case, every
  GOLDEN_STRIDE-th row plus the last one (tests/planner/test_planner_golden.py fails on any
  change of the C results until this command is run again).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .scenario import SCENARIOS_DIR, Scenario, available_scenarios, load_scenario, parse_scenario_text

REPO_ROOT = Path(__file__).resolve().parents[2]
TESTS_DIR = REPO_ROOT / "tests" / "planner"
BASELINE = TESTS_DIR / "baseline_summaries.json"
MACHINE_KEYS = ("source", "robot_source")   # paths of this checkout: not part of the behaviour


def shipped_scenarios() -> list[str]:
    """Every shipped scenario the planner runs (the NLP ones are planner scenarios too)."""
    return available_scenarios()


def baseline_summaries(build_dir: str | Path | None = None) -> dict:
    """{scenario: {backend: summary}} of every shipped scenario through both backends."""
    from .backends import BACKENDS, run
    from .output import summarize

    out = {}
    for name in shipped_scenarios():
        sc = load_scenario(name)
        out[name] = {}
        for be in BACKENDS:
            s = summarize(sc, run(sc, be, build_dir=build_dir), be)
            out[name][be] = {k: v for k, v in s.items() if k not in MACHINE_KEYS}
    return out


def write_baseline(path: Path = BASELINE) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    data = {"note": "summaries of the shipped scenarios, recorded before the issue-10 redesign "
                    "(python -m symgen.planning.golden --baseline)",
            "summaries": baseline_summaries()}
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    tmp.replace(path)
    return path


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m symgen.planning.golden", description=__doc__.splitlines()[0])
    p.add_argument("--baseline", action="store_true", help=f"rewrite {BASELINE.relative_to(REPO_ROOT)}")
    args = p.parse_args(argv)
    if args.baseline:
        print(f"wrote {write_baseline()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
