"""Regression: the C planner's run logs against the committed golden logs
(tests/planner/golden/*.npz: every 10th row plus the last of each case's run log).

Any change of the C results fails here until the logs are regenerated on purpose:

    python -m symgen.planning.golden --regenerate        (make golden)

Tolerance: per quantity q of the run log, |new - golden| <= 1e-12 * scale_q, scale_q =
max |golden_q| over the recorded rows (1 for a quantity that is 0 throughout); sigma is compared
as (sigma / epsilon)^2 with a scale of at least 1, epsilon the scenario's singular-region
width: the planner uses sigma only through that ratio (the damping and the singular test),
and in a structurally rank-deficient task such as dualarm-dual-pose-held sigma is the
square root of a rounding-level sigma^2, sqrt(eps)-sized noise whose own maximum is no
scale; statuses,
singular flags, row counts and the recorded row indices exactly. On the machine that
wrote the logs the deviation is 0 (the test prints the largest one seen); the 1e-12 room
is for another libm's last-bit differences in sin/cos/atan2/sqrt only.
"""
from __future__ import annotations

import json

import numpy as np
import pytest

from symgen.planning.backends import run_c
from symgen.planning.golden import GOLDEN_DIR, case_name, golden_cases, golden_path, scenario_variant, subsample

RTOL = 1e-12
EXACT = ("status", "singular", "rows", "n_rows")
SEEN: dict[str, float] = {}


def deviations(new: dict, golden: dict, floor: dict | None = None) -> tuple[dict, list[str]]:
    """(per-quantity max |new - golden| / scale, mismatches of the exact fields); floor:
    a lower bound of the scale per quantity."""
    bad = [k for k in EXACT if not np.array_equal(new[k], golden[k])]
    dev = {}
    for k, g in golden.items():
        if k in EXACT or k == "meta":
            continue
        n, g = np.asarray(new[k], dtype=float), np.asarray(g, dtype=float)
        if n.shape != g.shape:
            bad.append(f"{k} shape {n.shape} != {g.shape}")
            continue
        scale = float(np.nanmax(np.abs(g))) if np.isfinite(g).any() else 0.0
        scale = max(scale, (floor or {}).get(k, 0.0))
        diff = np.where(np.isnan(n) & np.isnan(g), 0.0, np.abs(n - g))
        dev[k] = float(np.max(diff, initial=0.0)) / (scale if scale > 0 else 1.0)
    return dev, bad


def test_every_case_has_a_golden_log():
    expected = {golden_path(n, s).name for n, s in golden_cases()}
    assert {p.name for p in GOLDEN_DIR.glob("*.npz")} == expected
    size = sum(p.stat().st_size for p in GOLDEN_DIR.glob("*.npz"))
    assert size < 2e6, f"golden logs take {size / 1e6:.2f} MB"


@pytest.mark.parametrize("name, solver", golden_cases(), ids=[case_name(*c) for c in golden_cases()])
def test_c_run_matches_golden(name, solver):
    with np.load(golden_path(name, solver)) as z:
        golden = {k: z[k] for k in z.files}
    meta = json.loads(str(golden["meta"]))
    sc = scenario_variant(name, **solver)
    assert meta["robot_sha256"] == sc.robot.sha256, \
        f"{name}: the golden log was recorded with another version of robot {sc.robot.name}"
    new = subsample(run_c(sc))
    for log in (new, golden):
        log["sigma"] = (np.asarray(log["sigma"], dtype=float) / float(sc.epsilon)) ** 2
    dev, bad = deviations(new, golden, {"sigma": 1.0})
    SEEN[case_name(name, solver)] = max(dev.values())
    assert not bad, f"{name} {solver}: {bad} changed (regenerate on purpose: make golden)"
    over = {k: v for k, v in dev.items() if not v <= RTOL}
    assert not over, (f"{name} {solver}: the C results changed (relative to each quantity's scale: {over}); "
                      "if intended, regenerate: python -m symgen.planning.golden --regenerate")


def test_deviations_detects_a_change():
    with np.load(golden_path("paper-4.1", {})) as z:
        golden = {k: z[k] for k in z.files}
    new = {k: v.copy() for k, v in golden.items()}
    assert max(deviations(new, golden)[0].values()) == 0.0
    new["theta"][5, 2] *= 1 + 1e-11
    new["status"][-1] = -7
    dev, bad = deviations(new, golden)
    assert dev["theta"] > RTOL and bad == ["status"]


def test_report_deviation():
    """Prints the largest deviation from the golden logs seen above (run with -s)."""
    assert SEEN, "no golden comparison ran"
    case = max(SEEN, key=SEEN.get)
    print(f"\ngolden logs: largest relative deviation {SEEN[case]:.3g} ({case}), {len(SEEN)} cases")
