"""The C runtime's rotation helpers (symgen.h "rotation helpers", runtime_c/src/symgen_rotation.c)
against symgen/rotations.py at 2000 random inputs per function, double and float.

Tolerances (absolute, per entry): double 1e-12 (the same formulas, so only libm's last bits
differ: largest seen 1.1e-16, matrices from Euler angles); float 2e-6
for matrices and quaternions, 3e-5 rad for Euler angles with |beta| <= 1.45 rad (float
rounding of R, ~6e-8, amplified by 1 / cos(beta) near the gimbal lock). Quaternions are
compared up to the sign q ~ -q only where w is 0 within the tolerance (both then satisfy
w >= 0). The statuses, untouched outputs and aliasing are checked in C
(runtime_c/tests/test_rotation.c)."""
from __future__ import annotations

import ctypes
import math

import numpy as np
import pytest

from symgen import rotations
from symgen.cbind.build import build_library

N = 2000
TOL = {"double": {"mat": 1e-12, "euler": 1e-12}, "float": {"mat": 2e-6, "euler": 3e-5}}
BETA_MAX = {"double": np.pi / 2, "float": 1.45}


class Lib:
    def __init__(self, precision: str):
        self.real = ctypes.c_double if precision == "double" else ctypes.c_float
        self.dtype = np.float64 if precision == "double" else np.float32
        self.so = ctypes.CDLL(str(build_library(None, precision=precision)))

    def call(self, name: str, *inputs, out: int):
        """The C function's output (column-major arrays as numpy) and its status."""
        res = np.full(out, 12345.0, dtype=self.dtype)
        args = []
        for x in inputs:
            if np.ndim(x) == 0:
                args.append(self.real(float(x)))
            else:
                a = np.ascontiguousarray(np.asarray(x, dtype=self.dtype))
                args.append(a.ctypes.data_as(ctypes.POINTER(self.real)))
                args.append(a)  # keep alive
        fn = getattr(self.so, name)
        fn.restype = ctypes.c_int
        st = fn(*[a for a in args if not isinstance(a, np.ndarray)], res.ctypes.data_as(ctypes.POINTER(self.real)))
        return st, res.astype(np.float64)


@pytest.fixture(scope="module", params=["double", "float"])
def lib(request):
    return request.param, Lib(request.param)


def _random_eulers(rng, beta_max):
    return np.column_stack([rng.uniform(-np.pi, np.pi, N), rng.uniform(-beta_max, beta_max, N),
                            rng.uniform(-np.pi, np.pi, N)])


def _random_quats(rng):
    q = rng.normal(size=(N, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def _cm(R):  # column-major
    return np.asarray(R).ravel(order="F")


def _same_quat(c, py, tol):
    if abs(py[0]) <= tol and np.abs(c + py).max() <= tol:
        return True  # w = 0: q and -q are the same rotation, both with w >= 0
    return np.abs(c - py).max() <= tol


def test_euler_to_matrix_and_back(lib):
    precision, c = lib
    rng = np.random.default_rng(1)
    worst_m = worst_e = 0.0
    for e in _random_eulers(rng, BETA_MAX[precision]):
        e_in = e.astype(c.dtype).astype(np.float64)  # what the C function sees
        st, R = c.call("symgen_rot_euler_zyx_to_matrix", e_in, out=9)
        assert st == 0
        worst_m = max(worst_m, np.abs(R - _cm(rotations.euler_zyx_to_matrix(e_in))).max())
        R_py = rotations.euler_zyx_to_matrix(e_in)
        st, e_c = c.call("symgen_rot_matrix_to_euler_zyx", _cm(R_py), out=3)
        assert st == 0
        R_in = _cm(R_py).astype(c.dtype).astype(np.float64).reshape(3, 3, order="F")
        worst_e = max(worst_e, np.abs(e_c - rotations.matrix_to_euler_zyx(R_in)).max())
        assert -np.pi <= e_c[0] <= np.pi and -np.pi / 2 <= e_c[1] <= np.pi / 2 and -np.pi <= e_c[2] <= np.pi
    assert worst_m <= TOL[precision]["mat"], worst_m
    assert worst_e <= TOL[precision]["euler"], worst_e


def test_quat_to_matrix_and_back(lib):
    precision, c = lib
    rng = np.random.default_rng(2)
    tol = TOL[precision]["mat"]
    worst = 0.0
    for q in _random_quats(rng):
        q_in = q.astype(c.dtype).astype(np.float64)
        st, R = c.call("symgen_rot_quat_to_matrix", q_in, out=9)
        assert st == 0
        worst = max(worst, np.abs(R - _cm(rotations.quat_to_matrix(q_in))).max())
        R_py = rotations.quat_to_matrix(q)
        st, q_c = c.call("symgen_rot_matrix_to_quat", _cm(R_py), out=4)
        assert st == 0 and q_c[0] >= 0 and abs(np.linalg.norm(q_c) - 1) <= tol
        R_in = _cm(R_py).astype(c.dtype).astype(np.float64).reshape(3, 3, order="F")
        assert _same_quat(q_c, rotations.matrix_to_quat(R_in), tol), (q_c, rotations.matrix_to_quat(R_in))
    assert worst <= tol, worst


def test_euler_quat_conversions(lib):
    precision, c = lib
    rng = np.random.default_rng(3)
    tol_q, tol_e = TOL[precision]["mat"], TOL[precision]["euler"]
    for e in _random_eulers(rng, BETA_MAX[precision]):
        e_in = e.astype(c.dtype).astype(np.float64)
        st, q_c = c.call("symgen_rot_euler_zyx_to_quat", e_in, out=4)
        assert st == 0
        q_py = rotations.euler_zyx_deg_to_quat(np.degrees(e_in))
        assert _same_quat(q_c, q_py, tol_q), (e_in, q_c, q_py)
        q_in = q_py.astype(c.dtype).astype(np.float64)
        st, e_c = c.call("symgen_rot_quat_to_euler_zyx", q_in, out=3)
        assert st == 0
        assert np.abs(e_c - np.radians(rotations.quat_to_euler_zyx_deg(q_in))).max() <= tol_e


def test_axis_angle_to_matrix(lib):
    precision, c = lib
    rng = np.random.default_rng(4)
    axes = _random_quats(rng)[:, :3]
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    worst = 0.0
    for u, angle in zip(axes, rng.uniform(-2 * np.pi, 2 * np.pi, N)):
        u_in = u.astype(c.dtype).astype(np.float64)
        a_in = float(np.float64(c.dtype(angle)))
        st, R = c.call("symgen_rot_axis_angle_to_matrix", u_in, a_in, out=9)
        assert st == 0
        worst = max(worst, np.abs(R - _cm(rotations.axis_angle_matrix(u_in / np.linalg.norm(u_in), a_in))).max())
    assert worst <= TOL[precision]["mat"], worst


def test_axis_angle_of_two_rotations(lib):
    """symgen_axis_angle (the planner's path axis, docs/planner.md "Path profile") and the
    reference's rotations.rotation_axis_angle recover (u, phi) of Rf = Rot(u, phi) R0 at
    random angles and at distances from a half turn down to what the precision resolves,
    with the axis's sign (the short way; within rotations.HALF_TURN_EPS of a half turn a
    fixed sign, the same in float and double, past pi when it flips). Tolerances (C; the reference 1e-12 on both): on
    phi double 1e-12, float 2e-6; on u the same over sin(phi) up to 90 deg (e / |e|: R's
    rounding over sin phi) and the same beyond (the symmetric part's axis is as accurate as
    R; before, the float build's axis within 1e-4 rad of pi had an arbitrary sign and an
    error of half the distance)."""
    precision, c = lib
    rng = np.random.default_rng(5)
    axes = _random_quats(rng)[:, :3]
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    # float: down to 1.6e-6, inside the half-turn band (4.5e-6) but above float's noise (~3e-7)
    dist = 10.0 ** rng.uniform(-5.8 if precision == "float" else -12, 0, N)
    angles = np.where(np.arange(N) % 2 == 0, rng.uniform(1e-3, np.pi, N), np.pi - dist)
    R0s = [rotations.quat_to_matrix(q) for q in _random_quats(rng)]
    tol = TOL[precision]["mat"]
    fn = c.so.symgen_axis_angle
    fn.restype = ctypes.c_int
    worst = 0.0
    for u, phi, R0 in zip(axes, angles, R0s):
        Rf = rotations.axis_angle_matrix(u, phi) @ R0
        r0 = np.ascontiguousarray(_cm(R0), dtype=c.dtype)
        rf = np.ascontiguousarray(_cm(Rf), dtype=c.dtype)
        uc = np.zeros(3, dtype=c.dtype)
        phic = c.real(0.0)
        ptr = ctypes.POINTER(c.real)
        st = fn(r0.ctypes.data_as(ptr), rf.ctypes.data_as(ptr), uc.ctypes.data_as(ptr), ctypes.byref(phic))
        assert st == 0
        margin = 0.2 if precision == "float" else 1e-6   # the rounding of u . e near the band's edge
        if abs(math.sin(phi) / rotations.HALF_TURN_EPS - 1.0) <= margin:
            continue
        if math.sin(phi) < rotations.HALF_TURN_EPS:
            # within the half-turn band: the fixed sign (first component above 1/4 positive),
            # the same rotation as Rot(u, phi) with the angle past pi when it flips
            k = next(k for k in range(3) if k == 2 or abs(u[k]) > 0.25)
            u, phi = (-u, 2 * np.pi - phi) if u[k] < 0 else (u, phi)
        up, phip = rotations.rotation_axis_angle(R0, Rf)
        assert np.abs(up - u).max() <= 1e-12 and abs(phip - phi) <= 1e-12, (u, phi, up, phip)
        err = max(np.abs(uc.astype(float) - u).max() * math.sin(min(phi, np.pi / 2)), abs(phic.value - phi))
        worst = max(worst, err)
        assert err <= tol, (precision, phi, np.pi - phi, u, uc, phic.value)
    print(f"{precision}: worst axis / angle error {worst:.2e}")


def test_out_of_domain_inputs_are_refused_untouched(lib):
    _, c = lib
    RANGE, NONFINITE = -3, -2
    st, out = c.call("symgen_rot_quat_to_matrix", [1.01, 0, 0, 0], out=9)
    assert st == RANGE and (out == 12345.0).all()
    st, out = c.call("symgen_rot_matrix_to_quat", _cm(np.diag([1.0, 1.0, -1.0])), out=4)   # a reflection
    assert st == RANGE and (out == 12345.0).all()
    st, out = c.call("symgen_rot_euler_zyx_to_matrix", [0.0, np.nan, 0.0], out=9)
    assert st == NONFINITE and (out == 12345.0).all()
