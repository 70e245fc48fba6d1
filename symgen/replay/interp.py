"""Piecewise-cubic joint trajectories through the logged samples.

Both kinds are cubic Hermite pieces through every sample theta_k at t_k; they differ in the
knot slopes:

- `spline` (default): the C2 cubic spline (slopes from the continuity of the second
  derivative, one tridiagonal solve per joint), clamped at the ends to the producer's
  rates (first row; last row when the run completed, else the last chord slope). Smooth
  accelerations, so the computed torque is continuous.
- `hermite`: the logged rates qdot_k themselves (C1). Exact for trajectories whose samples
  are the knots of a piecewise-quadratic joint path (constant acceleration per interval,
  theta_k+1 - theta_k = h (qdot_k + qdot_k+1) / 2: the NLP's multiple-shooting
  transcription), where the cubic term vanishes. For the planner's Euler samples qdot_k
  is the chord slope of the interval that *follows* t_k, so these pieces wiggle
  (acceleration -2 .. +4 times the true one inside an interval).
- `auto` (what the replay uses by default): `hermite` if the samples fit the trapezoidal
  rule above better than the Euler rule theta_k+1 - theta_k = h qdot_k, else `spline`.

Every curve through the knots gives the same base attitude to O(dt^2) (the attitude is a
line integral along the joint path), so the choice does not affect what the replay
measures, the planner's O(dt) Euler error.
"""
from __future__ import annotations

import numpy as np

KINDS = ("auto", "spline", "hermite")


def clamped_spline_slopes(t: np.ndarray, y: np.ndarray, m0: np.ndarray, mN: np.ndarray) -> np.ndarray:
    """Knot slopes of the C2 cubic spline through (t, y) (y: (K+1, n)) with end slopes m0, mN."""
    K = len(t) - 1
    h = np.diff(t)
    delta = np.diff(y, axis=0) / h[:, None]
    m = np.zeros_like(y)
    m[0], m[K] = m0, mN
    if K < 2:
        return m
    # interior rows i = 1..K-1: h_i m_{i-1} + 2 (h_{i-1} + h_i) m_i + h_{i-1} m_{i+1}
    #                            = 3 (h_i delta_{i-1} + h_{i-1} delta_i)
    lo = h[1:]            # coefficient of m_{i-1}
    di = 2.0 * (h[:-1] + h[1:])
    up = h[:-1]           # coefficient of m_{i+1}
    rhs = 3.0 * (h[1:, None] * delta[:-1] + h[:-1, None] * delta[1:])
    rhs[0] -= lo[0] * m[0]
    rhs[-1] -= up[-1] * m[K]
    # Thomas algorithm (diagonally dominant, no pivoting needed), vectorised over joints
    nI = K - 1
    c = np.zeros(nI)
    d = np.zeros_like(rhs)
    c[0] = up[0] / di[0]
    d[0] = rhs[0] / di[0]
    for i in range(1, nI):
        den = di[i] - lo[i] * c[i - 1]
        c[i] = up[i] / den
        d[i] = (rhs[i] - lo[i] * d[i - 1]) / den
    x = np.zeros_like(rhs)
    x[-1] = d[-1]
    for i in range(nI - 2, -1, -1):
        x[i] = d[i] - c[i] * x[i + 1]
    m[1:K] = x
    return m


class PiecewiseCubic:
    """theta(t) = c0 + c1 s + c2 s^2 + c3 s^3 on [t_k, t_{k+1}], s = t - t_k."""

    def __init__(self, t: np.ndarray, y: np.ndarray, slopes: np.ndarray):
        self.t = np.asarray(t, dtype=float)
        y = np.asarray(y, dtype=float)
        m = np.asarray(slopes, dtype=float)
        h = np.diff(self.t)[:, None]
        dy = np.diff(y, axis=0)
        self.c0 = y[:-1]
        self.c1 = m[:-1]
        self.c2 = (3.0 * dy / h - 2.0 * m[:-1] - m[1:]) / h
        self.c3 = (m[:-1] + m[1:] - 2.0 * dy / h) / (h * h)
        self.y_end, self.m_end = y[-1], m[-1]
        self._C = np.ascontiguousarray(np.stack([self.c0, self.c1, self.c2, self.c3], axis=1))  # (K, 4, n)

    @property
    def intervals(self) -> int:
        return len(self.t) - 1

    def interval(self, t: float) -> int:
        return int(np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, self.intervals - 1))

    def __call__(self, t: float, k: int | None = None):
        """(theta, theta_dot, theta_ddot) at t (k: the interval, if known)."""
        if k is None:
            k = self.interval(t)
        s = t - self.t[k]
        s2 = s * s
        basis = np.array([[1.0, s, s2, s2 * s], [0.0, 1.0, 2.0 * s, 3.0 * s2], [0.0, 0.0, 2.0, 6.0 * s]])
        return basis @ self._C[k]  # rows: theta, theta_dot, theta_ddot


def sample_rule_residuals(t, theta, qdot) -> tuple[float, float]:
    """(Euler, trapezoidal) residuals max |dtheta - h qdot_k| and max |dtheta - h (qdot_k +
    qdot_k+1) / 2| over the intervals."""
    h = np.diff(t)[:, None]
    d = np.diff(theta, axis=0)
    r_euler = np.abs(d - h * qdot[:-1])
    r_trap = np.abs(d - 0.5 * h * (qdot[:-1] + qdot[1:]))
    return float(r_euler.max()), float(r_trap.max())


def choose_kind(t, theta, qdot) -> str:
    if qdot is None:
        return "spline"
    r_euler, r_trap = sample_rule_residuals(t, theta, qdot)
    return "hermite" if r_trap < r_euler else "spline"


def joint_interpolant(t, theta, qdot=None, complete: bool = True, kind: str = "auto") -> PiecewiseCubic:
    """The joint trajectory through the samples (see the module docstring); its `kind`
    attribute tells which kind was used."""
    t = np.asarray(t, dtype=float)
    theta = np.asarray(theta, dtype=float)
    if kind not in KINDS:
        raise ValueError(f"interpolation must be one of {KINDS}, got {kind!r}")
    if kind == "auto":
        kind = choose_kind(t, theta, None if qdot is None else np.asarray(qdot, dtype=float))
    chord = np.diff(theta, axis=0) / np.diff(t)[:, None]
    if qdot is None:
        if kind == "hermite":
            raise ValueError("hermite interpolation needs the qdot columns")
        m0, mN = chord[0], chord[-1]
    else:
        qdot = np.asarray(qdot, dtype=float)
        m0 = qdot[0]
        mN = qdot[-1] if complete else chord[-1]
    if kind == "spline":
        slopes = clamped_spline_slopes(t, theta, m0, mN)
    else:
        slopes = qdot.copy()
        slopes[-1] = mN
    pc = PiecewiseCubic(t, theta, slopes)
    pc.kind = kind
    return pc
