"""Warm starts for the NLP: the DLS planner's solution sampled on the knots, or a joint-space
interpolation from theta_0 to a static inverse-kinematics solution at the target.

Both return knot arrays (theta, qdot, quat: N+1 rows; qddot: N rows) consistent with the
NLP's own integrator (the quaternions are propagated with the transcription's F)."""
from __future__ import annotations

import casadi as ca
import numpy as np

from ..reference.planner_numpy import Trapezoid
from .problem import Transcription, vee_skew


def static_ik(tr: Transcription, quat: np.ndarray, theta_init: np.ndarray, p_t: np.ndarray,
              R_t: np.ndarray, iterations: int = 100, damping: float = 1e-3) -> np.ndarray:
    """Joint vector putting the constrained end effectors (tr.tg.ees) at (p_t (c, 3), R_t
    (c, 3, 3)) with the base held at `quat` (damped Gauss-Newton on [p_e - p_t; vee(R_t^T
    R_e)] of each; best effort, clipped to the limits)."""
    n = tr.n
    th = ca.SX.sym("th", n)
    pe, Re = tr.pose(ca.vertcat(th, ca.SX.zeros(n), ca.DM(quat)))
    p_t = np.asarray(p_t, dtype=float).reshape(-1, 3)
    R_t = np.asarray(R_t, dtype=float).reshape(-1, 3, 3)
    rows = []
    for j in range(p_t.shape[0]):
        Rt = ca.DM(R_t[j])
        rows += [pe[:, j] - ca.DM(p_t[j]), ca.mtimes(Rt, vee_skew(ca.mtimes(Rt.T, Re[:, 3 * j:3 * j + 3])))]
    e = ca.vertcat(*rows)
    m = e.shape[0]
    fe = ca.Function("ik_err", [th], [e, ca.jacobian(e, th)])
    x = np.array(theta_init, dtype=float)
    lo, hi = tr.tg.lower, tr.tg.upper
    for _ in range(iterations):
        err, J = (np.array(v) for v in fe(x))
        err = err.ravel()
        if np.linalg.norm(err) < 1e-12:
            break
        step = J.T @ np.linalg.solve(J @ J.T + damping ** 2 * np.eye(m), err)
        nrm = np.linalg.norm(step)
        if nrm > 0.2:
            step *= 0.2 / nrm
        x = np.clip(x - step, lo, hi)
    return x


def interpolate(tr: Transcription, theta_f: np.ndarray):
    """Rest-to-rest joint motion theta_0 -> theta_f on a trapezoidal velocity profile
    (blend time t_s), piecewise-constant acceleration on the knots."""
    tg, h, N = tr.tg, tr.h, tr.N
    d = np.asarray(theta_f) - tg.theta0
    t_s = min(tg.t_s, tg.t_f / 2)
    prof = Trapezoid(tg.t_f, t_s)
    sdot = np.array([prof(t)[1] for t in tr.t])
    sddot = (sdot[1:] - sdot[:-1]) / h
    qddot = sddot[:, None] * d[None, :]
    theta, qdot, quat = tr.propagate(qddot)
    return theta, qdot, quat, qddot


def from_samples(tr: Transcription, t: np.ndarray, qdot_samples: np.ndarray):
    """Knot trajectory following sampled joint rates (e.g. a planner run): qdot at the knots
    interpolated from the samples, the last one forced to 0, qddot the knot differences."""
    n, N, h = tr.n, tr.N, tr.h
    qd_knots = np.column_stack([np.interp(tr.t, t, qdot_samples[:, i]) for i in range(n)])
    qd_knots[0] = 0.0
    qd_knots[-1] = 0.0
    qddot = (qd_knots[1:] - qd_knots[:-1]) / h
    theta, qdot, quat = tr.propagate(qddot)
    return theta, qdot, quat, qddot
