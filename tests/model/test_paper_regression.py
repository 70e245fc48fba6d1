"""Regression against the reference paper (Xu et al. 2008) and the reconstruction of its
robot (docs/xu2008.md): poses and orientation errors the paper reports or the
reconstruction is known to give. The expected numbers are the paper's or the
reconstruction's, written down before and independently of this implementation.

Both the symbolic model (CasADi fk) and the numpy reference are checked.
"""
from __future__ import annotations

import numpy as np
import pytest

import symgen
from symgen.reference.numpy_model import numpy_model
from symgen.rotations import (
    euler_zyx_deg_to_quat,
    euler_zyx_to_matrix,
    matrix_to_euler_zyx,
    orientation_error_eq11,
    rotation_axis_angle,
)

POS_TOL = 1e-5          # m: the reconstruction's numbers are given to 5 decimals
POS_TOL_4 = 1e-4        # m: numbers given to 4 decimals
EULER_TOL = 0.01        # deg: the paper's Euler angles are given to 2 decimals
AXIS_TOL = 5e-4         # the paper's axes are given to 4 decimals
ANGLE_TOL = 0.02        # deg: the paper's angles are given to 2 decimals

THETA0_PRINTED = [0.0, 47.72, -93.91, 0.0, -43.82, 0.0]     # deg, as the paper prints it
THETA0 = [0.0, 47.72, -43.82, 0.0, -93.91, 0.0]             # deg, theta_3 and theta_5 exchanged
BASE_TILT = [5.0, 5.0, -5.0]                                 # deg Z-Y-X, sections 4.4-4.5
EE_TARGET = [31.44, -20.31, 153.12]                          # deg Z-Y-X, section 4
PAPER_PE0 = [1.5571, -0.0137, 1.0214]                        # m, section 4


@pytest.fixture(scope="module")
def robot():
    return symgen.load_robot("xu2008")


@pytest.fixture(scope="module")
def model(robot):
    return symgen.build(robot)


@pytest.fixture(scope="module", params=["symbolic", "numpy"])
def pose(request, robot, model):
    """pose(base_euler_deg, theta_deg) -> dict with p_e, R_e, r_0 from one implementation."""

    def symbolic(base_deg, theta_deg):
        f = model.fk(quat=euler_zyx_deg_to_quat(base_deg), theta=np.radians(theta_deg))
        return {k: np.array(v).squeeze() if k in ("p_e", "r_0") else np.array(v) for k, v in f.items()}

    def reference(base_deg, theta_deg):
        return numpy_model(robot, euler_zyx_deg_to_quat(base_deg), np.radians(theta_deg))

    return symbolic if request.param == "symbolic" else reference


def euler_deg(r):
    return np.degrees(matrix_to_euler_zyx(r))


def angle_diff_deg(a, b):
    """Difference of angles in degrees, wrapped to [-180, 180) (so 180 and -180 agree)."""
    return (np.asarray(a) - np.asarray(b) + 180.0) % 360.0 - 180.0


def test_mass(robot):
    assert robot.n == 6
    assert robot.total_mass == pytest.approx(425.0, abs=1e-12)
    assert list(robot.masses) == [400, 6, 5, 5, 4, 3, 2]


def test_zero_pose(pose):
    f = pose([0, 0, 0], np.zeros(6))
    assert np.allclose(f["p_e"], [2.12399, -0.01366, 0.67882], rtol=0, atol=POS_TOL)
    assert np.allclose(f["r_0"], [-0.06371, -0.00416, -0.04018], rtol=0, atol=POS_TOL)
    # joint axes at theta = 0 (the reconstruction's chain): J1 +z; J2, J3, J5 -y; J4 -x; J6 +x
    ex, ey, ez = np.eye(3)
    assert np.allclose(np.asarray(f["k"]).T, [ez, -ey, -ey, -ex, -ey, ex], atol=1e-15)
    # the arm is straight along +x: joint positions and the end effector never step back in x
    p = np.asarray(f["p"])
    assert np.all(np.diff(np.append(p[0], f["p_e"][0])) >= 0)
    # the tool axis (z of the end-effector frame) points along the arm, about J6
    assert np.allclose(f["R_e"][:, 2], ex, atol=1e-15)


def test_initial_pose_exchanged_theta(pose):
    f = pose([0, 0, 0], THETA0)
    assert np.allclose(f["p_e"], [1.56068, -0.01366, 1.01712], rtol=0, atol=POS_TOL)
    # the paper's [0, 0, -180]: ours is [0, 0.01, 180] (the printed joint angles sum to -90.01)
    assert np.all(np.abs(angle_diff_deg(euler_deg(f["R_e"]), [0.0, 0.01, 180.0])) <= EULER_TOL)
    assert np.all(np.abs(angle_diff_deg(euler_deg(f["R_e"]), [0.0, 0.0, -180.0])) <= 0.01 + EULER_TOL)
    _, ang = rotation_axis_angle(euler_zyx_to_matrix(np.radians([0, 0, -180])), f["R_e"])
    assert np.degrees(ang) == pytest.approx(0.01, abs=1e-6)
    # the known difference to the paper's p_e0: 5.6 mm, y agrees
    gap = np.asarray(f["p_e"]) - PAPER_PE0
    assert np.linalg.norm(gap) == pytest.approx(5.6e-3, abs=0.1e-3)
    assert abs(gap[1]) < 1e-4


def test_initial_pose_tilted_base(pose):
    f = pose(BASE_TILT, THETA0)
    assert np.allclose(f["p_e"], [1.63036, 0.21796, 0.87456], rtol=0, atol=POS_TOL)
    assert np.all(np.abs(angle_diff_deg(euler_deg(f["R_e"]), [5.00, 5.01, 175.00])) <= EULER_TOL)


def test_printed_theta0_misses_the_paper(pose):
    """The printed theta_0 puts the end effector 0.58 m from the paper's p_e0 (only y agrees):
    the reason the paper scenarios use theta_3 and theta_5 exchanged."""
    f = pose([0, 0, 0], THETA0_PRINTED)
    assert np.allclose(f["p_e"], [1.3504, -0.0137, 0.4735], rtol=0, atol=POS_TOL_4)
    assert np.linalg.norm(np.asarray(f["p_e"]) - PAPER_PE0) > 0.5
    exchanged = pose([0, 0, 0], THETA0)
    assert np.linalg.norm(np.asarray(exchanged["p_e"]) - PAPER_PE0) < 0.01


def _assert_axis_angle(axis, angle, axis_expected, angle_expected_deg):
    assert np.allclose(axis, axis_expected, rtol=0, atol=AXIS_TOL), axis
    assert np.degrees(angle) == pytest.approx(angle_expected_deg, abs=ANGLE_TOL)


def test_orientation_error_from_tilted_start(pose):
    """Eq. (11)-(12) from the tilted-base EE start (base [5, 5, -5]) to the target: the
    paper's [-0.3220, -0.7614, 0.5626], 40.45 deg."""
    start = pose(BASE_TILT, THETA0)["R_e"]
    axis, angle = orientation_error_eq11(start, euler_zyx_to_matrix(np.radians(EE_TARGET)))
    _assert_axis_angle(axis, angle, [-0.3220, -0.7614, 0.5626], 40.45)
    # the axis is inertial: A_f = Rot(r, phi) A_0 (exact for a single rotation)
    exact_axis, exact_angle = rotation_axis_angle(start, euler_zyx_to_matrix(np.radians(EE_TARGET)))
    assert np.allclose(exact_axis, axis, atol=1e-12) and exact_angle == pytest.approx(angle, abs=1e-12)


def test_orientation_error_from_rounded_tilted_start():
    axis, angle = orientation_error_eq11(euler_zyx_to_matrix(np.radians([5, 5, 175])),
                                         euler_zyx_to_matrix(np.radians(EE_TARGET)))
    _assert_axis_angle(axis, angle, [-0.3220, -0.7614, 0.5626], 40.45)


def test_base_orientation_error():
    """Sections 4.4-4.5: base from [5, 5, -5] deg to [0, 0, 0]: [0.5934, -0.5438, -0.5934], 8.78 deg."""
    axis, angle = orientation_error_eq11(euler_zyx_to_matrix(np.radians(BASE_TILT)), np.eye(3))
    _assert_axis_angle(axis, angle, [0.5934, -0.5438, -0.5934], 8.78)


def test_orientation_error_from_untilted_start(pose):
    """From the untilted start [0, 0, -180] (section 4.1) the same equations give
    [-0.4817, -0.6294, 0.6097], 42.29 deg, not the paper's quoted [-0.3220, -0.7614, 0.5626],
    40.45 deg: section 4.1 quotes the numbers of the tilted-base case (4.4-4.5), which the
    test above reproduces. We assert our value here."""
    target = euler_zyx_to_matrix(np.radians(EE_TARGET))
    axis, angle = orientation_error_eq11(euler_zyx_to_matrix(np.radians([0, 0, -180])), target)
    _assert_axis_angle(axis, angle, [-0.4817, -0.6294, 0.6097], 42.29)
    assert not np.allclose(axis, [-0.3220, -0.7614, 0.5626], atol=0.05)
    # the model's actual start ([0, 0.01, 180]) agrees to the same digits
    axis, angle = orientation_error_eq11(pose([0, 0, 0], THETA0)["R_e"], target)
    _assert_axis_angle(axis, angle, [-0.4817, -0.6294, 0.6097], 42.29)
