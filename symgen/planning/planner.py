"""The pure-Python reference planner: docs/planner.md "One planner step", literally.

The model terms come from the CasADi `step` Function (evaluated through its buffer
interface into preallocated numpy arrays); the 6x6 linear algebra (Cholesky, triangular
solves, inverse iteration) is written out on Python floats in the order the page states,
which is both the reference for the C runtime and faster than numpy at this size.
"""
from __future__ import annotations

import math
import sys
from enum import IntEnum

import numpy as np

from ..rotations import quat_to_matrix
from .profiles import LinePath, RotationPath, Trapezoid, axis_angle
from .scenario import Scenario

TASK_DIM = 6
SIGMA_ITERATIONS = 8
PIVOT_RTOL = 1e-13
TINY = sys.float_info.min          # "tiny" of the pivot test: the smallest normal double
QUAT_SMALL_ANGLE = 1e-8            # below this |w_0 dt| the exponential is [1, v/2]


class Status(IntEnum):
    """The C enum symgen_status_t (runtime_c/include/symgen_status.h), same integers."""

    OK = 0
    NULL = -1
    NONFINITE = -2
    RANGE = -3
    MODE = -4
    SINGULAR = -5
    FACTOR = -6
    RATE_LIMIT = -7
    JOINT_LIMIT = -8
    MODEL = -9
    DONE = -10


# ----------------------------------------------------------------- 6x6 linear algebra


def cholesky(mc: list[list[float]]):
    """Lower Cholesky factor of mc (list of rows), or None if a pivot is not
    > PIVOT_RTOL * max(trace / 6, TINY) or not finite (step 6)."""
    m = len(mc)
    tr = 0.0
    for i in range(m):
        tr += mc[i][i]
    thr = PIVOT_RTOL * max(tr / m, TINY)
    L = [[0.0] * m for _ in range(m)]
    for j in range(m):
        Lj = L[j]
        acc = 0.0
        for k in range(j):
            acc += Lj[k] * Lj[k]
        d = mc[j][j] - acc
        if not (d > thr and math.isfinite(d)):
            return None
        ljj = math.sqrt(d)
        Lj[j] = ljj
        for i in range(j + 1, m):
            Li = L[i]
            acc = 0.0
            for k in range(j):
                acc += Li[k] * Lj[k]
            Li[j] = (mc[i][j] - acc) / ljj
    return L


def cho_solve(L, x):
    """Solve L L^T y = x: forward then back substitution."""
    m = len(L)
    z = [0.0] * m
    for i in range(m):
        Li = L[i]
        acc = 0.0
        for k in range(i):
            acc += Li[k] * z[k]
        z[i] = (x[i] - acc) / Li[i]
    y = [0.0] * m
    for i in range(m - 1, -1, -1):
        acc = 0.0
        for k in range(i + 1, m):
            acc += L[k][i] * y[k]
        y[i] = (z[i] - acc) / L[i][i]
    return y


def sigma_estimate(L, mc, lam_c2: float) -> float:
    """Smallest singular value of A from the factor of M_c = A A^T + lam_c2 I (step 4)."""
    m = len(L)
    x = [1.0 / math.sqrt(m)] * m
    for _ in range(SIGMA_ITERATIONS):
        y = cho_solve(L, x)
        acc = 0.0
        for v in y:
            acc += v * v
        nrm = math.sqrt(acc)
        x = [v / nrm for v in y]
    mu = 0.0
    for i in range(m):
        row = mc[i]
        acc = 0.0
        for j in range(m):
            acc += row[j] * x[j]
        mu += x[i] * acc
    return math.sqrt(max(mu - lam_c2, 0.0))


def with_diagonal(mrows: list[list[float]], add: float) -> list[list[float]]:
    out = [row[:] for row in mrows]
    for i in range(len(out)):
        out[i][i] += add
    return out


# ----------------------------------------------------------------- quaternions


def quat_exp_left(w0: np.ndarray, dt: float, q: np.ndarray) -> np.ndarray:
    """normalise(exp(w_0 dt / 2) * q), Hamilton product, increment on the left (step 9)."""
    vx, vy, vz = float(w0[0]) * dt, float(w0[1]) * dt, float(w0[2]) * dt
    nv = math.sqrt(vx * vx + vy * vy + vz * vz)
    if nv < QUAT_SMALL_ANGLE:
        aw, ax, ay, az = 1.0, vx / 2.0, vy / 2.0, vz / 2.0
    else:
        s = math.sin(nv / 2.0)
        aw, ax, ay, az = math.cos(nv / 2.0), s * (vx / nv), s * (vy / nv), s * (vz / nv)
    bw, bx, by, bz = float(q[0]), float(q[1]), float(q[2]), float(q[3])
    return quat_normalise(np.array([
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ]))


def quat_rate(w0: np.ndarray, q: np.ndarray) -> np.ndarray:
    """qdot = 1/2 [0; w_0] * q (inertial-frame w_0, Hamilton product)."""
    wx, wy, wz = float(w0[0]), float(w0[1]), float(w0[2])
    bw, bx, by, bz = float(q[0]), float(q[1]), float(q[2]), float(q[3])
    return 0.5 * np.array([
        -wx * bx - wy * by - wz * bz,
        wx * bw + wy * bz - wz * by,
        -wx * bz + wy * bw + wz * bx,
        wx * by - wy * bx + wz * bw,
    ])


def quat_normalise(q: np.ndarray) -> np.ndarray:
    return q / math.sqrt(float(q @ q))


def orientation_error(R_e: np.ndarray, R_d: np.ndarray) -> np.ndarray:
    """e_o = 1/2 sum_j R_e[:, j] x R_d[:, j] (eq. (11) form)."""
    return 0.5 * (np.cross(R_e[:, 0], R_d[:, 0]) + np.cross(R_e[:, 1], R_d[:, 1])
                  + np.cross(R_e[:, 2], R_d[:, 2]))


# ----------------------------------------------------------------- the planner


class Rates:
    """What steps 1-8 produce at one state (the step's info output)."""

    __slots__ = ("status", "qdot", "w0", "b", "Aqdot", "lam", "sigma", "singular")

    def __init__(self, status, qdot, w0, b, Aqdot, lam, sigma, singular):
        self.status, self.qdot, self.w0, self.b, self.Aqdot = status, qdot, w0, b, Aqdot
        self.lam, self.sigma, self.singular = lam, sigma, singular


class Planner:
    """One scenario's planner: init (paths, model buffers) and `step`."""

    def __init__(self, sc: Scenario):
        self.sc = sc
        n = sc.robot.n
        self.n = n
        f = sc.model.step
        self._buf, self._eval = f.buffer()
        self._quat = np.zeros(4)
        self._theta = np.zeros(n)
        self._buf.set_arg(0, memoryview(self._quat))
        self._buf.set_arg(1, memoryview(self._theta))
        sizes = [f.size1_out(i) * f.size2_out(i) for i in range(f.n_out())]
        self._out = np.zeros(sum(sizes))   # all outputs in one array: one finiteness check
        ends = np.cumsum(sizes)
        outs = [self._out[e - k:e] for k, e in zip(sizes, ends)]
        for i, o in enumerate(outs):
            self._buf.set_res(i, memoryview(o))
        # column-major outputs seen as matrices (views on the buffer)
        out = {f.name_out(i): o.reshape(f.size1_out(i), f.size2_out(i), order="F") for i, o in enumerate(outs)}
        self.Hs, self.H, self.Jg, self.Jlm_w, self.R_e = out["Hs"], out["H"], out["Jg"], out["Jlm_w"], out["R_e"]
        self.p_e = out["p_e"].ravel()

        self.lower, self.upper = sc.robot.lower_limits, sc.robot.upper_limits
        self.rate_limit = sc.robot.rate_limits
        self.profile = Trapezoid(sc.t_f, sc.t_s)
        # paths start at the model's own start pose (what the C runtime computes at init)
        self.eval_terms(sc.quat0, sc.theta0)
        self.line = LinePath(self.p_e.copy(), np.asarray(sc.p_target, dtype=float))
        self.rot = RotationPath(self.R_e.copy(), sc.R_target)
        if sc.steers_base:
            u_b, phi_b = axis_angle(quat_to_matrix(sc.quat0), quat_to_matrix(sc.quat_target))
            self._base_u_phi = u_b * phi_b
        else:
            self._base_u_phi = np.zeros(3)

    # step 1
    def eval_terms(self, quat, theta) -> bool:
        self._quat[:] = quat
        self._theta[:] = theta
        self._eval()
        return bool(np.isfinite(self._out).all())

    def desired(self, t: float):
        """(p_d, R_d) on the path at t."""
        s, _ = self.profile(t)
        return self.line.position(s), self.rot.rotation(s)

    def rates(self, quat, theta, t: float) -> Rates:
        """Steps 1-8 at state (quat, theta), time t."""
        sc = self.sc
        if not self.eval_terms(quat, theta):
            return Rates(Status.MODEL, None, None, None, None, 0.0, 0.0, 0)
        mode = sc.mode
        s, sdot = self.profile(t)
        K = sc.feedback_gain
        # step 2: task matrix and right-hand side
        if mode in (1, 2, 4):
            lin = self.line.velocity(sdot)
            if K != 0.0:
                lin = lin + K * (self.line.position(s) - self.p_e)
        if mode in (1, 3, 5):
            ang = self.rot.angular_velocity(sdot)
            if K != 0.0:
                ang = ang + K * orientation_error(self.R_e, self.rot.rotation(s))
        if mode == 1:
            A = self.Jg
            b = np.concatenate((lin, ang))
        else:
            A = np.vstack((self.H, self.Jg[0:3] if mode in (2, 4) else self.Jg[3:6]))
            top = -(self.Hs @ (self._base_u_phi * sdot)) if mode in (4, 5) else np.zeros(3)
            b = np.concatenate((top, lin if mode in (2, 4) else ang))
        # step 3
        M = (A @ A.T).tolist()
        # steps 4-6: factorisation, conditioning, damping
        eps = sc.epsilon
        damping = sc.damping
        if damping == "constant":
            lam = sc.lam
            lam2 = lam * lam
            mc = with_diagonal(M, lam2)
            L = cholesky(mc)
            if L is None:
                return Rates(Status.FACTOR, None, None, None, None, lam, 0.0, 1)
            sigma = sigma_estimate(L, mc, lam2)
        else:
            L = cholesky(M)
            sigma = 0.0 if L is None else sigma_estimate(L, M, 0.0)
            lam = 0.0
            if damping == "none":
                if L is None or sigma < eps:
                    return Rates(Status.SINGULAR, None, None, None, None, 0.0, sigma, 1)
            elif sigma < eps:
                r = sigma / eps
                lam2 = sc.lambda_max * sc.lambda_max * (1.0 - r * r)
                lam = math.sqrt(lam2)
                if lam > 0.0:
                    L = cholesky(with_diagonal(M, lam2))
                    if L is None:
                        return Rates(Status.FACTOR, None, None, None, None, lam, sigma, 1)
        singular = 1 if sigma < eps else 0
        # step 7
        y = cho_solve(L, b.tolist())
        qdot = A.T @ np.array(y)
        Aqdot = A @ qdot
        # step 8
        status = Status.RATE_LIMIT if (np.abs(qdot) > self.rate_limit).any() else Status.OK
        w0 = self.Jlm_w @ qdot
        return Rates(status, qdot, w0, b, Aqdot, lam, sigma, singular)

    def step(self, quat, theta, k: int):
        """One step from (quat, theta) at t_k = k dt. Returns (info, quat_next, theta_next,
        p_e, R_e), the pose at the given state; the next state is None unless info.status is OK."""
        dt = self.sc.dt
        t = k * dt
        r1 = self.rates(quat, theta, t)
        p_e, R_e = self.p_e.copy(), self.R_e.copy()
        if r1.status != Status.OK:
            return r1, None, None, p_e, R_e
        if self.sc.integrator == "euler":
            theta_n = theta + dt * r1.qdot
            quat_n = quat_exp_left(r1.w0, dt, quat)
        else:
            kt, kq = [r1.qdot], [quat_rate(r1.w0, quat)]
            for c, tc in ((0.5 * dt, t + 0.5 * dt), (0.5 * dt, t + 0.5 * dt), (dt, t + dt)):
                q_c, theta_c = quat + c * kq[-1], theta + c * kt[-1]
                ri = self.rates(q_c, theta_c, tc)
                if ri.status != Status.OK:
                    r1.status = ri.status  # the info output stays stage 1's
                    return r1, None, None, p_e, R_e
                kt.append(ri.qdot)
                kq.append(quat_rate(ri.w0, q_c))
            theta_n = theta + (dt / 6.0) * (kt[0] + 2.0 * kt[1] + 2.0 * kt[2] + kt[3])
            quat_n = quat_normalise(quat + (dt / 6.0) * (kq[0] + 2.0 * kq[1] + 2.0 * kq[2] + kq[3]))
        # step 10
        if ((theta_n < self.lower) | (theta_n > self.upper)).any():
            r1.status = Status.JOINT_LIMIT
            return r1, None, None, p_e, R_e
        return r1, quat_n, theta_n, p_e, R_e


def run_python(sc: Scenario) -> dict:
    """Run a whole scenario with the reference planner; the run log of docs/planner.md."""
    P = Planner(sc)
    n, N = sc.robot.n, sc.steps
    rows = N + 1
    log = {
        "t": np.zeros(rows), "status": np.zeros(rows, dtype=int),
        "theta": np.zeros((rows, n)), "qdot": np.zeros((rows, n)), "quat": np.zeros((rows, 4)),
        "p_e": np.zeros((rows, 3)), "R_e": np.zeros((rows, 3, 3)),
        "b": np.zeros((rows, 6)), "Aqdot": np.zeros((rows, 6)),
        "lam": np.zeros(rows), "sigma": np.zeros(rows), "singular": np.zeros(rows, dtype=int),
        "p_d": np.zeros((rows, 3)), "R_d": np.zeros((rows, 3, 3)),
    }
    quat, theta = np.array(sc.quat0, dtype=float), np.array(sc.theta0, dtype=float)
    last = N
    for k in range(N + 1):
        t = k * sc.dt
        log["t"][k] = t
        log["theta"][k] = theta
        log["quat"][k] = quat
        log["p_d"][k], log["R_d"][k] = P.desired(t)
        if k == N:  # the final state: pose only, rates 0, lam / sigma copied from the row before
            P.eval_terms(quat, theta)
            log["p_e"][k], log["R_e"][k] = P.p_e, P.R_e
            if k > 0:
                for key in ("lam", "sigma", "singular"):
                    log[key][k] = log[key][k - 1]
            break
        info, quat_n, theta_n, p_e, R_e = P.step(quat, theta, k)
        log["p_e"][k], log["R_e"][k] = p_e, R_e
        log["lam"][k], log["sigma"][k], log["singular"][k] = info.lam, info.sigma, info.singular
        log["status"][k] = int(info.status)
        if info.status != Status.OK:
            last = k
            break
        log["qdot"][k], log["b"][k], log["Aqdot"][k] = info.qdot, info.b, info.Aqdot
        quat, theta = quat_n, theta_n
    out = {key: v[: last + 1].copy() if last < N else v for key, v in log.items()}
    out["p_target"] = np.array(sc.p_target, dtype=float)
    out["R_target"] = np.array(sc.R_target, dtype=float)
    out["quat_target"] = np.array(sc.quat_target, dtype=float)
    return out
