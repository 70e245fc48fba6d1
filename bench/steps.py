"""Planner steps of the benchmark in Python: the mode-1 step of docs/planner.md (constant
damping, Euler) with a fixed task velocity b, the same arithmetic as the C++ Pinocchio
variant in bench/src/pinocchio_bench.cpp:

    terms at (q, theta) -> M = Jg Jg^T + lambda^2 I -> Cholesky -> sigma (8 inverse-iteration
    sweeps) -> y = M^-1 b -> qdot = Jg^T y -> rate check -> w_0 = Jlm_w qdot ->
    theta + dt qdot, q <- normalise(exp(w_0 dt / 2) * q) -> joint-limit check.

Two term sources: the numpy reference (symgen/reference/numpy_model.py, which computes
every quantity of the model at once) and the CasADi `step` Function called from Python
(through its buffer interface, the fastest way to call it, as the reference planner does).
"""
from __future__ import annotations

import math

import numpy as np

LAMBDA = 0.01
DT = 0.01
B = np.array([0.001, -0.002, 0.003, 0.0005, -0.001, 0.002])
SIGMA_ITERATIONS = 8


def _quat_update(w0, q, dt):
    v = w0 * dt
    nv = math.sqrt(float(v @ v))
    if nv < 1e-8:
        a = np.array([1.0, v[0] / 2, v[1] / 2, v[2] / 2])
    else:
        s = math.sin(nv / 2) / nv
        a = np.array([math.cos(nv / 2), s * v[0], s * v[1], s * v[2]])
    aw, ax, ay, az = a
    bw, bx, by, bz = q
    out = np.array([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                    aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw])
    return out / math.sqrt(float(out @ out))


def linear_step(Jg, Jlm_w, quat, theta, robot_limits):
    """Steps 3-10 with numpy linear algebra; returns (quat_next, theta_next, sigma, status)."""
    lower, upper, rate = robot_limits
    M = Jg @ Jg.T
    M[np.diag_indices(6)] += LAMBDA * LAMBDA
    L = np.linalg.cholesky(M)
    x = np.full(6, 1.0 / math.sqrt(6.0))
    for _ in range(SIGMA_ITERATIONS):
        y = np.linalg.solve(L.T, np.linalg.solve(L, x))
        x = y / np.linalg.norm(y)
    sigma = math.sqrt(max(float(x @ M @ x) - LAMBDA * LAMBDA, 0.0))
    y = np.linalg.solve(L.T, np.linalg.solve(L, B))
    qdot = Jg.T @ y
    status = 0
    if (np.abs(qdot) > rate).any():
        status = -7  # RATE_LIMIT (the state update is still computed, as a benchmark)
    w0 = Jlm_w @ qdot
    th = theta + DT * qdot
    if status == 0 and ((th < lower) | (th > upper)).any():
        status = -8  # JOINT_LIMIT
    return _quat_update(w0, quat, DT), th, sigma, status


def numpy_step_fn(robot):
    from symgen.reference.numpy_model import numpy_model

    lim = (robot.lower_limits, robot.upper_limits, robot.rate_limits)

    def step(quat, theta):
        t = numpy_model(robot, quat, theta)
        return linear_step(t["Jg"], t["Jlm_w"], quat, theta, lim)

    return step


class CasadiStep:
    """The CasADi `step` Function through its buffer interface into preallocated arrays."""

    def __init__(self, model):
        f = model.step
        self.n = n = model.robot.n
        self.buf, self.eval = f.buffer()
        self.quat, self.theta = np.zeros(4), np.zeros(n)
        self.buf.set_arg(0, memoryview(self.quat))
        self.buf.set_arg(1, memoryview(self.theta))
        self.outs = []
        for i in range(f.n_out()):
            o = np.zeros(f.size1_out(i) * f.size2_out(i))
            self.buf.set_res(i, memoryview(o))
            self.outs.append(o)
        names = [f.name_out(i) for i in range(f.n_out())]
        self.Jg = self.outs[names.index("Jg")].reshape(6, n, order="F")
        self.Jlm_w = self.outs[names.index("Jlm_w")].reshape(3, n, order="F")
        r = model.robot
        self.lim = (r.lower_limits, r.upper_limits, r.rate_limits)

    def terms(self, quat, theta):
        self.quat[:] = quat
        self.theta[:] = theta
        self.eval()

    def __call__(self, quat, theta):
        self.terms(quat, theta)
        return linear_step(self.Jg, self.Jlm_w, quat, theta, self.lim)
