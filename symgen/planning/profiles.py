"""Path profiles (docs/planner.md "Path profile"): the trapezoidal scalar s(t) and the
straight-line / axis-angle paths built on it."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..rotations import axis_angle_matrix, rotation_axis_angle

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

    @property
    def accel(self) -> float:
        return self.v_max / self.t_s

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


def axis_angle(r0: np.ndarray, rf: np.ndarray) -> tuple[np.ndarray, float]:
    """Exact axis-angle (u, phi) of D = R_f R_0^T, phi in [0, pi], with the page's special
    cases: phi = 0 (u = x) for a null rotation, phi = pi exactly for a half turn."""
    u, phi = rotation_axis_angle(r0, rf)
    d = rf @ r0.T
    e = 0.5 * np.array([d[2, 1] - d[1, 2], d[0, 2] - d[2, 0], d[1, 0] - d[0, 1]])
    if np.linalg.norm(e) <= AXIS_EPS and 0.5 * (np.trace(d) - 1.0) <= 0:
        phi = np.pi  # rotation_axis_angle returns atan2(|e|, c) here, the page says pi
    return u, phi


@dataclass(frozen=True)
class LinePath:
    """p_d(t) = p_0 + s(t) d, v_d = sdot(t) d."""

    p0: np.ndarray
    pf: np.ndarray

    @property
    def d(self) -> np.ndarray:
        return self.pf - self.p0

    def position(self, s: float) -> np.ndarray:
        return self.p0 + s * self.d

    def velocity(self, sdot: float) -> np.ndarray:
        return sdot * self.d


class RotationPath:
    """R_d(t) = Rot(u, s(t) phi) R_0, w_d = u phi sdot(t), (u, phi) of R_f R_0^T."""

    def __init__(self, r0: np.ndarray, rf: np.ndarray):
        self.r0 = np.asarray(r0, dtype=float)
        self.rf = np.asarray(rf, dtype=float)
        self.axis, self.angle = axis_angle(self.r0, self.rf)
        self._u_phi = self.axis * self.angle

    def rotation(self, s: float) -> np.ndarray:
        return axis_angle_matrix(self.axis, s * self.angle) @ self.r0

    def angular_velocity(self, sdot: float) -> np.ndarray:
        return self._u_phi * sdot
