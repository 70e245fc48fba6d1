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


def test_attitude_integration_does_not_drift_in_float(tmp_path):
    """The base attitude's update is compensated too (docs/planner.md step 9): paper-4.1 at
    dt = 1 ms (20,000 steps), where the increments are a few float ulp. Uncompensated, the
    float run ended 1.4e-3 deg from the double run in the base attitude (measured, host
    build); compensated 9.8e-7 deg (measured)."""
    from symgen.planning.golden import scenario_variant

    sc = scenario_variant("paper-4.1", dt=0.001)
    d, f = _run(sc, "double", tmp_path), _run(sc, "float", tmp_path)
    assert len(f["t"]) == len(d["t"]) == 20001 and (f["status"] == 0).all()
    qd, qf = d["quat"][-1], f["quat"][-1].astype(float)
    # the angle between the attitudes, 2 |vec(qd^* qf)|
    w = float(qd @ qf)
    angle = 2.0 * np.linalg.norm(qf - w * qd)
    assert math.degrees(angle) <= 1e-4


@pytest.mark.parametrize("short", [1e-4, 1e-5, 2e-5, 3e-6, 1e-7, 0.0])
def test_near_half_turn_float_turns_the_way_double_does(tmp_path, short):
    """An end-effector target at or a hair short of a half turn (pi - short rad about the
    tool's z) is planned the same way in float as in double (docs/planner.md "Path
    profile"): the short way above SYMGEN_HALF_TURN_EPS (4.5e-6) from pi, a fixed sign within
    it (with the band's edge at 1e-5, the first version of the band, pi - 1e-5 flipped
    between the builds again: the edge is now where no round value lies). Before, the float build took the axis within 1e-4 rad of pi from the diagonal with an
    arbitrary sign: at pi - 1e-5 its joint rates had the opposite sign of the double build's
    (difference 2.0 times their scale, measured; 2.7e-7 after the fix). A first fix that took
    e's sign down to exact half turns made an exact half turn flip between the builds (an
    audit: 4 of 7 base axes, 3 of 8 end-effector axes)."""
    sc = load_scenario("paper-4.1")
    lib = {p: build_library(REPO / "generated" / f"xu2008{'' if p == 'double' else '_float'}",
                            precision=p, cache_dir=tmp_path) for p in ("double", "float")}
    cfg = backends.c_config(sc)
    start = cplanner.run(lib["double"], "xu2008_model", dict(cfg, t_f=0.2, t_s=0.1, dt=0.1),
                         np.array(sc.theta0, dtype=float), np.array(sc.quat0, dtype=float))
    p0, R0 = start["p_e"][0], start["R_e"][0].reshape(3, 3)
    z = R0[:, 2]
    K = np.array([[0.0, -z[2], z[1]], [z[2], 0.0, -z[0]], [-z[1], z[0], 0.0]])
    a = math.pi - short
    Rot = np.eye(3) + math.sin(a) * K + (1.0 - math.cos(a)) * (K @ K)
    cfg = dict(cfg, p_target=p0, R_target=Rot @ R0, t_f=2.0, t_s=0.5, dt=0.01)
    runs = {p: cplanner.run(lib[p], "xu2008_model", cfg, np.array(sc.theta0, dtype=float),
                            np.array(sc.quat0, dtype=float)) for p in ("double", "float")}
    qd_d, qd_f = runs["double"]["qdot"][1:50], runs["float"]["qdot"][1:50].astype(float)
    scale = np.abs(qd_d).max()
    assert scale > 1e-3                                       # the wrist turns
    assert np.abs(qd_f - qd_d).max() <= 1e-4 * scale
