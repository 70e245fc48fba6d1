"""Independent check of an optimized joint trajectory, and the Python reference of the C
playback (runtime_c/src/symgen_playback.c).

The joint trajectory is the cubic Hermite interpolation of its (theta, qdot) knots (for the
NLP's piecewise-constant qddot this reproduces the piecewise-quadratic theta(t) exactly).
The base quaternion is integrated from w_0 = J_lm_w(q, theta(t)) qdot(t) in the inertial
frame (left product, as the planner does, docs/planner.md step 9), calling the model's
casadi Function `Jlm_w` numerically: this code shares nothing with the NLP's integrator
(problem.py integrates the base-frame form inside the NLP).

- `euler`: q_{k+1} = normalise(exp(w_0 dt / 2) * q_k), w_0 at (t_k, q_k);
- `rk4`: classic RK4 on q with stages at t, t + dt/2, t + dt/2, t + dt, normalised at the end.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model import Model

INTEGRATORS = ("euler", "rk4")


@dataclass(frozen=True)
class JointTable:
    """Knots t_j (strictly increasing), theta_j and qdot_j (rows)."""

    t: np.ndarray
    theta: np.ndarray
    qdot: np.ndarray

    def __post_init__(self):
        t = np.asarray(self.t, dtype=float)
        if t.ndim != 1 or t.size < 2 or not np.all(np.diff(t) > 0):
            raise ValueError("joint table needs at least 2 strictly increasing knot times")
        if self.theta.shape != self.qdot.shape or self.theta.shape[0] != t.size:
            raise ValueError("theta and qdot must have one row per knot")

    @property
    def n(self) -> int:
        return self.theta.shape[1]

    def segment(self, t: float) -> int:
        j = int(np.searchsorted(self.t, t, side="right")) - 1
        return min(max(j, 0), self.t.size - 2)

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(theta, qdot) at t (clamped to the table's time range)."""
        t = min(max(t, self.t[0]), self.t[-1])
        j = self.segment(t)
        H = self.t[j + 1] - self.t[j]
        s = (t - self.t[j]) / H
        s2, s3 = s * s, s * s * s
        th0, th1 = self.theta[j], self.theta[j + 1]
        m0, m1 = H * self.qdot[j], H * self.qdot[j + 1]
        theta = (2 * s3 - 3 * s2 + 1) * th0 + (s3 - 2 * s2 + s) * m0 + (3 * s2 - 2 * s3) * th1 + (s3 - s2) * m1
        qdot = ((6 * s2 - 6 * s) * th0 + (3 * s2 - 4 * s + 1) * m0 + (6 * s - 6 * s2) * th1 + (3 * s2 - 2 * s) * m1) / H
        return theta, qdot


def qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ])


def quat_exp_increment(v: np.ndarray) -> np.ndarray:
    """exp(v / 2) for a rotation vector v (docs/planner.md step 9), not yet normalised."""
    a = float(np.linalg.norm(v))
    if a < 1e-8:
        return np.concatenate([[1.0], v / 2])
    return np.concatenate([[np.cos(a / 2)], np.sin(a / 2) * v / a])


def base_rate(model: Model, q: np.ndarray, theta: np.ndarray, qdot: np.ndarray) -> np.ndarray:
    """w_0 = J_lm_w(q, theta) qdot (inertial frame), via the casadi Function."""
    return np.array(model.Jlm_w(q, theta)) @ qdot


def integrate(model: Model, table: JointTable, quat0, dt: float, steps: int,
              integrator: str = "rk4", t0: float | None = None):
    """Integrate the base quaternion along the joint table for `steps` steps of dt from t0
    (default: the first knot). Returns t (steps+1), theta, qdot (steps+1, n), quat (steps+1, 4)."""
    if integrator not in INTEGRATORS:
        raise ValueError(f"integrator must be one of {INTEGRATORS}, got {integrator!r}")
    t0 = table.t[0] if t0 is None else t0
    n = table.n
    ts = t0 + dt * np.arange(steps + 1)
    theta = np.empty((steps + 1, n))
    qdot = np.empty((steps + 1, n))
    quat = np.empty((steps + 1, 4))
    q = np.asarray(quat0, dtype=float) / np.linalg.norm(quat0)

    def f(t, qq):
        th, qd = table(t)
        w = base_rate(model, qq, th, qd)
        return 0.5 * qmul(np.concatenate([[0.0], w]), qq)

    for k in range(steps + 1):
        th, qd = table(ts[k])
        theta[k], qdot[k], quat[k] = th, qd, q
        if k == steps:
            break
        if integrator == "euler":
            w = base_rate(model, q, th, qd)
            q = qmul(quat_exp_increment(w * dt), q)
        else:
            t = ts[k]
            k1 = f(t, q)
            k2 = f(t + dt / 2, q + dt / 2 * k1)
            k3 = f(t + dt / 2, q + dt / 2 * k2)
            k4 = f(t + dt, q + dt * k3)
            q = q + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        q = q / np.linalg.norm(q)
    return ts, theta, qdot, quat


def quat_angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    """Rotation angle (deg) between two unit quaternions (sign-insensitive)."""
    d = abs(float(np.dot(a, b))) / (np.linalg.norm(a) * np.linalg.norm(b))
    v = qmul(np.array([a[0], -a[1], -a[2], -a[3]]), b)
    return float(np.degrees(2 * np.arctan2(np.linalg.norm(v[1:]), d)))


def rotation_angle_deg(Ra: np.ndarray, Rb: np.ndarray) -> float:
    D = Ra.T @ Rb
    e = 0.5 * np.array([D[2, 1] - D[1, 2], D[0, 2] - D[2, 0], D[1, 0] - D[0, 1]])
    return float(np.degrees(np.arctan2(np.linalg.norm(e), 0.5 * (np.trace(D) - 1.0))))
