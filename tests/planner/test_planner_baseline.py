"""Behaviour kept (issue 10): every shipped scenario's summary through the C backend equals
the one recorded before the redesign (tests/planner/baseline_summaries.json, written by
`python -m symgen.planning.golden --baseline` on the pre-redesign code, and re-recorded only
for an intended change of the numerics: on 25 December the compensated attitude update moved
the dual-arm summaries by up to 3.2e-11 relative and the base attitudes' 1e-14 deg noise).

Tolerance: per numeric field, |new - recorded| <= 1e-12 * max(|new|, |recorded|) (relative,
no absolute floor: a recorded 0 must stay 0); strings, booleans and integers exactly.
The summaries round floats to 12 significant digits, so 1e-12 relative allows a change of
one unit in the last printed digit and nothing more.
"""
from __future__ import annotations

import json
import math

import pytest

from symgen.planning import backends
from symgen.planning.golden import BASELINE, MACHINE_KEYS, shipped_scenarios
from symgen.planning.output import summarize
from symgen.planning.scenario import load_scenario

RTOL = 1e-12
# keys added to the summary since the baseline was recorded (nothing recorded to compare):
# "stop" (issue 14: why a run stopped; tests/planner/test_plan_cli.py); the joint rates by
# unit (max_joint_rate_m_s, joint_rate_units: tests/planner/test_summary_units.py; every
# shipped robot is revolute, so max_joint_rate_deg_s keeps its recorded value)
ADDED_KEYS = ("stop", "max_joint_rate_m_s", "joint_rate_units")
RECORDED = json.loads(BASELINE.read_text())["summaries"]


def differences(new, old, path="") -> list[str]:
    """Fields of two summaries that differ beyond RTOL (numbers) or at all (the rest)."""
    if isinstance(old, dict):
        if not isinstance(new, dict) or set(new) != set(old):
            return [f"{path or '<summary>'}: keys differ: {sorted(set(new) ^ set(old))}"]
        return [d for k in old for d in differences(new[k], old[k], f"{path}.{k}" if path else k)]
    if isinstance(old, list):
        if not isinstance(new, list) or len(new) != len(old):
            return [f"{path}: {new!r} != {old!r}"]
        return [d for i, (a, b) in enumerate(zip(new, old)) for d in differences(a, b, f"{path}[{i}]")]
    if isinstance(old, float) and isinstance(new, (int, float)) and not isinstance(new, bool):
        if not abs(new - old) <= RTOL * max(abs(new), abs(old)) and not (math.isnan(new) and math.isnan(old)):
            return [f"{path}: {new!r} != {old!r} (relative {abs(new - old) / max(abs(new), abs(old)):.3g})"]
        return []
    return [] if type(new) is type(old) and new == old else [f"{path}: {new!r} != {old!r}"]


def test_baseline_covers_every_shipped_scenario():
    assert sorted(RECORDED) == sorted(shipped_scenarios())


@pytest.fixture(scope="module")
def c_build(tmp_path_factory):
    return tmp_path_factory.mktemp("baseline_c")


@pytest.mark.parametrize("name", shipped_scenarios())
def test_c_summary_unchanged(c_build, name):
    sc = load_scenario(name)
    new = {k: v for k, v in summarize(sc, backends.run(sc, "c", build_dir=c_build), "c").items()
           if k not in MACHINE_KEYS + ADDED_KEYS}
    bad = differences(new, {k: v for k, v in RECORDED[name]["c"].items() if k not in ADDED_KEYS})
    assert not bad, f"{name}: the C summary changed:\n" + "\n".join(bad)


def test_differences_detects_a_change():
    old = RECORDED["paper-4.1"]["c"]
    new = json.loads(json.dumps(old))
    assert differences(new, old) == []
    new["max_joint_rate_deg_s"] = old["max_joint_rate_deg_s"] * (1 + 1e-11)
    new["status"] = "SINGULAR"
    assert len(differences(new, old)) == 2
