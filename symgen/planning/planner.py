"""The pure-Python reference planner: docs/planner.md "One planner step", literally.

The model terms come from the CasADi `step` Function (evaluated through its buffer
interface into one preallocated numpy array). Everything after that (task matrix, A A^T,
Cholesky, triangular solves, inverse iteration, rates, quaternion update) is written out
on Python floats in a fixed operation order (see `Planner`), which makes it the bit-exact
reference for the C runtime and is faster than numpy at this size.
"""
from __future__ import annotations

import math
import sys
from enum import IntEnum

import numpy as np

from .profiles import LinePath, RotationPath, Trapezoid, axis_angle, quat_matrix
from .scenario import Scenario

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
    """Lower Cholesky factor of mc (list of rows) and its reciprocal pivots 1 / L_jj, or
    None if a pivot is not > PIVOT_RTOL * max(trace / 6, TINY) or not finite (step 6)."""
    m = len(mc)
    tr = 0.0
    for i in range(m):
        tr += mc[i][i]
    thr = PIVOT_RTOL * max(tr / m, TINY)
    L = [[0.0] * m for _ in range(m)]
    rinv = [0.0] * m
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
        rinv[j] = 1.0 / ljj
        for i in range(j + 1, m):
            Li = L[i]
            acc = 0.0
            for k in range(j):
                acc += Li[k] * Lj[k]
            Li[j] = (mc[i][j] - acc) / ljj
    return L, rinv


def cho_solve(factor, x):
    """Solve L L^T y = x: forward then back substitution, each step multiplied by the
    reciprocal pivot 1 / L_ii (factor = cholesky(...))."""
    L, rinv = factor
    m = len(L)
    z = [0.0] * m
    for i in range(m):
        Li = L[i]
        acc = 0.0
        for k in range(i):
            acc += Li[k] * z[k]
        z[i] = (x[i] - acc) * rinv[i]
    y = [0.0] * m
    for i in range(m - 1, -1, -1):
        acc = 0.0
        for k in range(i + 1, m):
            acc += L[k][i] * y[k]
        y[i] = (z[i] - acc) * rinv[i]
    return y


def sigma_estimate(factor, mc, lam_c2: float) -> float:
    """Smallest singular value of A from the factor of M_c = A A^T + lam_c2 I (step 4)."""
    m = len(mc)
    x = [1.0 / math.sqrt(m)] * m
    for _ in range(SIGMA_ITERATIONS):
        y = cho_solve(factor, x)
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


def quat_normalise(q) -> np.ndarray:
    q0, q1, q2, q3 = float(q[0]), float(q[1]), float(q[2]), float(q[3])
    nq = math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    return np.array([q0 / nq, q1 / nq, q2 / nq, q3 / nq])


# ----------------------------------------------------------------- the planner


class Rates:
    """What steps 1-8 produce at one state (the step's info output)."""

    __slots__ = ("status", "qdot", "w0", "b", "Aqdot", "lam", "sigma", "singular")

    def __init__(self, status, qdot=None, w0=None, b=None, Aqdot=None, lam=0.0, sigma=0.0, singular=0):
        self.status, self.qdot, self.w0, self.b, self.Aqdot = status, qdot, w0, b, Aqdot
        self.lam, self.sigma, self.singular = lam, sigma, singular


class Planner:
    """One scenario's planner: init (paths, model buffers) and `step`.

    Steps 2-8 run on Python floats: every sum is accumulated left to right from 0.0 in the
    order below (the C runtime's loops), every product is a plain multiply. With this
    robot's G_v (cond ~ 3e3 .. 1e5) the normal equations amplify a one-ulp difference by
    cond(A)^2, so agreement to 1e-12 over a run needs the same operations, not just the
    same formulas:
      M_ij = sum_k A_ik A_jk;  qdot_k = sum_i A_ik y_i;  (A qdot)_i = sum_k A_ik qdot_k;
      w_0i = sum_k Jlm_w_ik qdot_k;  (H_s w_0d)_i = sum_k H_s,ik w_0d,k;
      e_o = 1/2 ((0 + c_0) + c_1) + c_2), c_j = R_e[:, j] x R_d[:, j];
      triangular solves: z_i = (x_i - sum_k L_ik z_k) * (1 / L_ii), the reciprocal pivots
      computed once per factorisation (cholesky), L_ij itself divided by L_jj.
    """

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
        # offsets of the (column-major) outputs in the buffer, and numpy views of the pose
        self._at = {f.name_out(i): int(e - k) for i, (k, e) in enumerate(zip(sizes, ends))}
        self.p_e = outs[f.index_out("p_e")]
        self.R_e = outs[f.index_out("R_e")].reshape(3, 3, order="F")
        # rows of A as slices of the buffer (start, stop, step) over the n columns
        at = self._at
        jg = [(at["Jg"] + r, at["Jg"] + 6 * n, 6) for r in range(6)]
        h = [(at["H"] + r, at["H"] + 3 * n, 3) for r in range(3)]
        self._rows = jg if sc.mode == 1 else h + (jg[0:3] if sc.mode in (2, 4) else jg[3:6])

        self.lower, self.upper = sc.robot.lower_limits, sc.robot.upper_limits
        self._rate_limit = sc.robot.rate_limits.tolist()
        self.profile = Trapezoid(sc.t_f, sc.t_s)
        # paths start at the model's own start pose (what the C runtime computes at init)
        self.eval_terms(sc.quat0, sc.theta0)
        self.line = LinePath(self.p_e.copy(), np.asarray(sc.p_target, dtype=float))
        self.rot = RotationPath(self.R_e.tolist(), sc.R_target)
        self._p0, self._d = self.line.p0.tolist(), self.line.d.tolist()
        self._w_dir = self.rot.angular_velocity(1.0).tolist()      # u phi
        if sc.steers_base:
            u_b, phi_b = axis_angle(quat_matrix(sc.quat0), quat_matrix(sc.quat_target))
            self._base_dir = [x * phi_b for x in u_b]
        else:
            self._base_dir = [0.0, 0.0, 0.0]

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
            return Rates(Status.MODEL)
        v = self._out.tolist()
        at, n, mode = self._at, self.n, sc.mode
        s, sdot = self.profile(t)
        K = sc.feedback_gain
        # step 2: right-hand side b and task matrix A (rows)
        if mode in (1, 2, 4):
            d = self._d
            task = [sdot * d[0], sdot * d[1], sdot * d[2]]
            if K != 0.0:
                p0, pe = self._p0, v[at["p_e"]:at["p_e"] + 3]
                task = [task[i] + K * ((p0[i] + s * d[i]) - pe[i]) for i in range(3)]
        if mode in (1, 3, 5):
            wd = self._w_dir
            ang = [wd[0] * sdot, wd[1] * sdot, wd[2] * sdot]
            if K != 0.0:
                Rd, re = self.rot.rotation_rows(s), at["R_e"]
                eo = [0.0, 0.0, 0.0]
                for j in range(3):
                    a0, a1, a2 = v[re + 3 * j], v[re + 3 * j + 1], v[re + 3 * j + 2]
                    b0, b1, b2 = Rd[0][j], Rd[1][j], Rd[2][j]
                    eo[0] += a1 * b2 - a2 * b1
                    eo[1] += a2 * b0 - a0 * b2
                    eo[2] += a0 * b1 - a1 * b0
                ang = [ang[i] + K * (0.5 * eo[i]) for i in range(3)]
            task = ang if mode != 1 else task + ang
        if mode == 1:
            b = task
        else:
            top = [0.0, 0.0, 0.0]
            if mode in (4, 5):
                w0d = [x * sdot for x in self._base_dir]
                hs = at["Hs"]
                for i in range(3):
                    acc = 0.0
                    for k in range(3):
                        acc += v[hs + i + 3 * k] * w0d[k]
                    top[i] = -acc
            b = top + task
        A = [v[i:j:k] for i, j, k in self._rows]
        # step 3: M = A A^T
        M = [[0.0] * 6 for _ in range(6)]
        for j in range(6):
            Aj = A[j]
            for i in range(j, 6):
                Ai = A[i]
                acc = 0.0
                for k in range(n):
                    acc += Ai[k] * Aj[k]
                M[i][j] = acc
                M[j][i] = acc
        # steps 4-6: factorisation, conditioning, damping
        eps = sc.epsilon
        damping = sc.damping
        if damping == "constant":
            lam = sc.lam
            lam2 = lam * lam
            mc = with_diagonal(M, lam2)
            F = cholesky(mc)
            if F is None:
                return Rates(Status.FACTOR, lam=lam, sigma=0.0, singular=1)
            sigma = sigma_estimate(F, mc, lam2)
        else:
            F = cholesky(M)
            sigma = 0.0 if F is None else sigma_estimate(F, M, 0.0)
            lam = 0.0
            if damping == "none":
                if F is None or sigma < eps:
                    return Rates(Status.SINGULAR, lam=0.0, sigma=sigma, singular=1)
            elif sigma < eps:
                r = sigma / eps
                lam2 = sc.lambda_max * sc.lambda_max * (1.0 - r * r)
                lam = math.sqrt(lam2)
                if lam > 0.0:
                    F = cholesky(with_diagonal(M, lam2))
                    if F is None:
                        return Rates(Status.FACTOR, lam=lam, sigma=sigma, singular=1)
        singular = 1 if sigma < eps else 0
        # step 7: y = (M + lambda^2 I)^-1 b, qdot = A^T y, achieved A qdot
        y = cho_solve(F, b)
        qdot = [0.0] * n
        for k in range(n):
            acc = 0.0
            for i in range(6):
                acc += A[i][k] * y[i]
            qdot[k] = acc
        Aqdot = [0.0] * 6
        for i in range(6):
            Ai = A[i]
            acc = 0.0
            for k in range(n):
                acc += Ai[k] * qdot[k]
            Aqdot[i] = acc
        jw = at["Jlm_w"]
        w0 = [0.0, 0.0, 0.0]
        for i in range(3):
            acc = 0.0
            for k in range(n):
                acc += v[jw + i + 3 * k] * qdot[k]
            w0[i] = acc
        # step 8
        limit = self._rate_limit
        status = Status.RATE_LIMIT if any(abs(qdot[k]) > limit[k] for k in range(n)) else Status.OK
        return Rates(status, np.array(qdot), w0, np.array(b), np.array(Aqdot), lam, sigma, singular)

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
            h2 = dt / 2.0
            kt, kq = [r1.qdot], [quat_rate(r1.w0, quat)]
            for c, tc in ((h2, t + h2), (h2, t + h2), (dt, t + dt)):
                q_c, theta_c = quat + c * kq[-1], theta + c * kt[-1]
                ri = self.rates(q_c, theta_c, tc)
                if ri.status != Status.OK:
                    r1.status = ri.status  # the info output stays stage 1's
                    return r1, None, None, p_e, R_e
                kt.append(ri.qdot)
                kq.append(quat_rate(ri.w0, q_c))
            h6 = dt / 6.0
            theta_n = theta + h6 * (kt[0] + 2.0 * kt[1] + 2.0 * kt[2] + kt[3])
            quat_n = quat_normalise(quat + h6 * (kq[0] + 2.0 * kq[1] + 2.0 * kq[2] + kq[3]))
        # step 10
        if not (np.isfinite(theta_n).all() and np.isfinite(quat_n).all()):
            r1.status = Status.NONFINITE
            return r1, None, None, p_e, R_e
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
