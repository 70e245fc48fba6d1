"""Path profiles (docs/planner.md "Path profile"): the trapezoidal scalar s(t) and the
straight-line / axis-angle paths built on it.

The arithmetic is written out on Python floats, every sum accumulated left to right from
0.0 and no fused multiply-add, so that the C runtime doing the same operations gets the
same bits (the planner's 6x6 solves amplify any rounding difference by cond(A)^2; see
planner.py). symgen.rotations holds the numpy versions of the same formulas
(rotation_axis_angle, axis_angle_matrix, quat_to_matrix) for everything else.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

AXIS_EPS = 1e-8  # below this |vee(D - D^T) / 2| the rotation is treated as 0 or pi


@dataclass(frozen=True)
class Trapezoid:
    """s(t) in [0, 1]: constant acceleration a for t_s, cruise at v = 1 / (t_f - t_s),
    constant deceleration for the last t_s."""

    t_f: float
    t_s: float

    def __post_init__(self):
        if not 0 < self.t_s <= self.t_f / 2:
            raise ValueError(f"trapezoid needs 0 < t_s <= t_f / 2, got t_s = {self.t_s}, t_f = {self.t_f}")

    @property
    def v_max(self) -> float:
        return 1.0 / (self.t_f - self.t_s)

    def __call__(self, t: float) -> tuple[float, float]:
        """(s, sdot) at time t."""
        t_f, t_s = self.t_f, self.t_s
        v = 1.0 / (t_f - t_s)
        a = v / t_s
        if t <= 0.0:
            return 0.0, 0.0
        if t < t_s:
            return a * t * t / 2.0, a * t
        if t <= t_f - t_s:
            return a * t_s * t_s / 2.0 + v * (t - t_s), v
        if t < t_f:
            r = t_f - t
            return 1.0 - a * r * r / 2.0, a * r
        return 1.0, 0.0


# ------------------------------------------------------- 3x3 rotations on Python floats
# Matrices are lists of rows: m[i][j] is row i, column j.


def mat3_mul(a, b):
    """a b, each entry sum_k a_ik b_kj accumulated k = 0, 1, 2."""
    out = []
    for i in range(3):
        ai = a[i]
        row = []
        for j in range(3):
            acc = 0.0
            for k in range(3):
                acc += ai[k] * b[k][j]
            row.append(acc)
        out.append(row)
    return out


def mat3_mul_bt(a, b):
    """a b^T, each entry sum_k a_ik b_jk accumulated k = 0, 1, 2."""
    out = []
    for i in range(3):
        ai = a[i]
        row = []
        for j in range(3):
            acc = 0.0
            bj = b[j]
            for k in range(3):
                acc += ai[k] * bj[k]
            row.append(acc)
        out.append(row)
    return out


def rodrigues(u, angle: float):
    """Rot(u, angle) = I + sin(angle) K + (1 - cos(angle)) K K, K = skew(u)."""
    K = [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]]
    KK = mat3_mul(K, K)
    s, c1 = math.sin(angle), 1.0 - math.cos(angle)
    return [[(1.0 if i == j else 0.0) + s * K[i][j] + c1 * KK[i][j] for j in range(3)] for i in range(3)]


def quat_matrix(q):
    """R(q / |q|), q = [w, x, y, z]."""
    q0, q1, q2, q3 = (float(x) for x in q)
    nq = math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    w, x, y, z = q0 / nq, q1 / nq, q2 / nq, q3 / nq
    return [[1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
            [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
            [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)]]


def axis_angle(r0, rf) -> tuple[list[float], float]:
    """Exact axis-angle (u, phi) of D = R_f R_0^T, phi in [0, pi] (the page's construction:
    u = e / |e| if |e| > 1e-8; phi = 0, u = x for a null rotation; phi = pi for a half turn,
    u from the largest diagonal of (D + I) / 2)."""
    r0 = r0.tolist() if isinstance(r0, np.ndarray) else r0
    rf = rf.tolist() if isinstance(rf, np.ndarray) else rf
    D = mat3_mul_bt(rf, r0)
    e = [0.5 * (D[2][1] - D[1][2]), 0.5 * (D[0][2] - D[2][0]), 0.5 * (D[1][0] - D[0][1])]
    c = 0.5 * ((D[0][0] + D[1][1] + D[2][2]) - 1.0)
    ne = math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
    if ne > AXIS_EPS:
        return [e[0] / ne, e[1] / ne, e[2] / ne], math.atan2(ne, c)
    if c > 0.0:
        return [1.0, 0.0, 0.0], 0.0
    m = [[0.5 * (D[i][j] + (1.0 if i == j else 0.0)) for j in range(3)] for i in range(3)]
    jm = 0
    for j in (1, 2):
        if m[j][j] > m[jm][jm]:
            jm = j
    sq = math.sqrt(m[jm][jm])
    u = [m[i][jm] / sq for i in range(3)]
    nu = math.sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
    return [x / nu for x in u], math.pi


@dataclass(frozen=True)
class LinePath:
    """p_d(t) = p_0 + s(t) d, d = p_f - p_0 (the planner's v_d = sdot(t) d)."""

    p0: np.ndarray
    pf: np.ndarray

    @property
    def d(self) -> np.ndarray:
        return self.pf - self.p0

    def position(self, s: float) -> np.ndarray:
        return self.p0 + s * self.d


class RotationPath:
    """R_d(t) = Rot(u, s(t) phi) R_0, w_d = (u phi) sdot(t), (u, phi) of R_f R_0^T."""

    def __init__(self, r0, rf):
        self.r0 = np.array(r0, dtype=float)
        self.rf = np.array(rf, dtype=float)
        self._r0 = self.r0.tolist()
        self._u, self.angle = axis_angle(self._r0, self.rf.tolist())
        self.axis = np.array(self._u)
        self._u_phi = self.axis * self.angle

    def rotation_rows(self, s: float) -> list[list[float]]:
        return mat3_mul(rodrigues(self._u, s * self.angle), self._r0)

    def rotation(self, s: float) -> np.ndarray:
        return np.array(self.rotation_rows(s))

    def angular_velocity(self, sdot: float) -> np.ndarray:
        return self._u_phi * sdot
