"""Float runs do not drift by the rounding of the joint update (issue 12, docs/planner.md step 9).

paper-4.5 drives joint 6 through 26 rad in 2,000 steps; one float ulp there is 1.9e-6 rad.
A plain `theta += dt qdot` loses up to half an ulp per step, with one sign over long
stretches: the float run ended 2.1e-4 rad from the double run in joint 6 and 0.0116 deg in
the end-effector orientation (host build, before the compensated sum). The compensated
update keeps the integration at a few ulp, so what is left is the model terms' rounding.
Run: python -m pytest tests/runtime/test_float_drift.py
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from symgen.cbind import planner as cplanner
from symgen.cbind.build import build_library
from symgen.planning import backends
from symgen.planning.scenario import load_scenario
from symgen.rotations import rotation_axis_angle

REPO = Path(__file__).resolve().parents[2]


def _run(sc, precision: str, tmp: Path) -> dict:
    suffix = "" if precision == "double" else "_float"
    lib = build_library(REPO / "generated" / f"xu2008{suffix}", precision=precision, cache_dir=tmp)
    return cplanner.run(lib, "xu2008_model", backends.c_config(sc), np.array(sc.theta0, dtype=float),
                        np.array(sc.quat0, dtype=float), limits=(sc.robot.lower_limits, sc.robot.upper_limits))


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("float_drift")
    sc = load_scenario("paper-4.5")
    return _run(sc, "double", tmp), _run(sc, "float", tmp)


def test_joint_integration_does_not_drift_in_float(runs):
    d, f = runs
    assert len(f["t"]) == len(d["t"]) == 2001 and (f["status"] == 0).all()
    assert abs(d["theta"][-1, 5] - d["theta"][0, 5]) > 20.0          # the long joint travel
    # 2.1e-4 rad uncompensated; compensated the float run ends 2.6e-5 rad away (measured)
    assert np.abs(f["theta"][-1] - d["theta"][-1]).max() <= 6e-5


def test_final_orientation_within_issue_bound(runs):
    d, f = runs
    u, _, vt = np.linalg.svd(f["R_e"][-1].reshape(3, 3).astype(float))  # float R_e: orthonormalise
    _, angle = rotation_axis_angle(d["R_e"][-1].reshape(3, 3), u @ vt)
    # issue 12's bound is 0.01 deg (0.0116 before the compensated sum; measured 0.0015 after)
    assert math.degrees(angle) <= 0.005
