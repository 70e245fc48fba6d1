"""The reference planner: docs/planner.md written for clarity with numpy.

This is the algorithm the C runtime implements (runtime_c/, the one implementation the
tools run), written independently: vectorised expressions and np.linalg for the
factorisation and the solves, in whatever operation order numpy uses. It does NOT copy the
C operation order, so the two agree to rounding times the conditioning of the task matrix
(tests/planner/test_planner_reference.py states and checks the tolerance), not bit for bit.

    log = run(scenario)                      # the run log of docs/planner.md "Run log"
    planner = Planner(scenario)              # init: paths from the model's start pose
    info, quat_next, theta_next, p_e, R_e = planner.step(quat, theta, k)

Modes come from a mode table (symgen.planning.modes.Mode rows: end-effector task bits and
what the base does): the C runtime's table when the caller passes it
(symgen.cbind.planner.mode_table), else the scenario's (the paper's modes written out).
Any row is handled the same way: A and b stack the base rows (held: H qdot = 0, steered:
H qdot = -H_s w_0d), then per end effector e its position rows (J_g rows 6e..6e+2) and its
orientation rows (6e+3..6e+5). With k end effectors every one has its own line and rotation
path to its target (the scenario's p_targets / R_targets; one not tracked keeps its start
pose as its target).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from ..planning.modes import BASE_STEERED, Mode, mode_of
from ..rotations import rotation_axis_angle

SIGMA_ITERATIONS = 8               # inverse-iteration sweeps of the sigma estimate (step 4)
SIGMA_BOUND_SLACK = 8.0            # the bound's rounding margin (step 4), as the C runtime
EPS = float(np.finfo(float).eps)
PIVOT_RTOL = 1e-13                 # pivot threshold, relative to |a_k|^2 + lambda_c^2 (step 6)
TINY = np.finfo(float).tiny
QUAT_SMALL_ANGLE = 1e-8            # Euler: below this |w_0 dt| the increment is [1, v/2]


class Status(IntEnum):
    """symgen_status_t: the same integers as the C runtime (tests compare the names with
    symgen_status_name of a built library)."""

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


# ------------------------------------------------------------------ rotations


def skew(u) -> np.ndarray:
    x, y, z = u
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def rotation(u, angle: float) -> np.ndarray:
    """Rot(u, angle), Rodrigues: I + sin(angle) [u]x + (1 - cos(angle)) [u]x^2."""
    K = skew(u)
    return np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * (K @ K)


def quat_matrix(q) -> np.ndarray:
    """R(q / |q|), q = [w, x, y, z]."""
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


# ------------------------------------------------------------------ paths


@dataclass(frozen=True)
class Trapezoid:
    """s(t) in [0, 1]: constant acceleration for t_s, cruise at v = 1 / (t_f - t_s),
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
        v, t_f, t_s = self.v_max, self.t_f, self.t_s
        a = v / t_s
        if t <= 0.0:
            return 0.0, 0.0
        if t < t_s:
            return 0.5 * a * t * t, a * t
        if t <= t_f - t_s:
            return 0.5 * a * t_s * t_s + v * (t - t_s), v
        if t < t_f:
            return 1.0 - 0.5 * a * (t_f - t) ** 2, a * (t_f - t)
        return 1.0, 0.0


@dataclass(frozen=True)
class LinePath:
    """p_d = p_0 + s d, v_d = sdot d, d = p_f - p_0."""

    p0: np.ndarray
    pf: np.ndarray

    @property
    def d(self) -> np.ndarray:
        return self.pf - self.p0

    def position(self, s: float) -> np.ndarray:
        return self.p0 + s * self.d


class RotationPath:
    """R_d = Rot(u, s phi) R_0, w_d = u phi sdot, (u, phi) the axis-angle of R_f R_0^T."""

    def __init__(self, r0, rf):
        self.r0 = np.array(r0, dtype=float)
        self.rf = np.array(rf, dtype=float)
        self.axis, self.angle = rotation_axis_angle(self.r0, self.rf)

    def rotation(self, s: float) -> np.ndarray:
        return rotation(self.axis, s * self.angle) @ self.r0

    def angular_velocity(self, sdot: float) -> np.ndarray:
        return self.axis * (self.angle * sdot)


# ------------------------------------------------------------------ quaternions


def quat_mul(p, q) -> np.ndarray:
    """Hamilton product p * q, [w, x, y, z]."""
    pw, px, py, pz = p
    return np.array([[pw, -px, -py, -pz],
                     [px, pw, -pz, py],
                     [py, pz, pw, -px],
                     [pz, -py, px, pw]]) @ np.asarray(q, dtype=float)


def quat_increment(v) -> np.ndarray:
    """exp(v / 2) for the rotation vector v = w_0 dt (step 9)."""
    nv = float(np.linalg.norm(v))
    if nv < QUAT_SMALL_ANGLE:
        return np.concatenate([[1.0], 0.5 * np.asarray(v)])
    return np.concatenate([[math.cos(nv / 2)], math.sin(nv / 2) * np.asarray(v) / nv])


def quat_rate(w0, q) -> np.ndarray:
    """qdot = 1/2 [0; w_0] * q (w_0 in the inertial frame)."""
    return 0.5 * quat_mul(np.concatenate([[0.0], w0]), q)


def normalised(q):
    """q / |q|, or None when |q| is not finite or not > 0."""
    nq = float(np.linalg.norm(q))
    return q / nq if math.isfinite(nq) and nq > 0.0 else None


# ------------------------------------------------------------------ damped least squares


def qr_factor(A: np.ndarray, lam: float):
    """L = R^T of the QR factor of B = [A^T; lam I] (LAPACK Householder QR through
    numpy.linalg.qr, independent of the C kernels), so that L L^T = M_c = A A^T + lam^2 I; or
    None when a pivot R_kk^2 is not finite or not > PIVOT_RTOL * max(|a_k|^2 + lam^2, tiny),
    a_k row k of A (step 6: the rule relative to each row's own norm, as the C runtime), or
    when lam = 0 and A has more rows than columns (R_kk = 0 structurally)."""
    m, n = A.shape
    if lam == 0.0 and m > n:
        return None
    B = np.vstack([A.T, lam * np.eye(m)]) if lam > 0.0 else A.T
    R = np.linalg.qr(B, mode="r")[:m, :m]
    pivots = np.diag(R) ** 2
    threshold = PIVOT_RTOL * np.maximum(np.sum(A * A, axis=1) + lam * lam, TINY)
    return R.T.copy() if np.all(np.isfinite(pivots)) and np.all(pivots > threshold) else None


def cho_solve(L: np.ndarray, x: np.ndarray) -> np.ndarray:
    """(L L^T)^-1 x by a forward and a back substitution."""
    return np.linalg.solve(L.T, np.linalg.solve(L, x))


def sigma_bound(L: np.ndarray, lam_c2: float, eps: float) -> float | None:
    """The certified lower bound of step 4 when it shows sigma >= eps, else None:
    sigma_min(L)^2 >= 1 / |L^-1|_F^2 (L^-1 and R^-1 have the same norm), with the rounding
    margin delta = SLACK m^2 u |L|_F |L^-1|_F (used only when <= 1/2); s2 = (1 - delta) /
    |L^-1|_F^2 - lam_c2 must satisfy s2 - 4u lo2 >= eps^2 (1 + 4u); then sqrt(s2)."""
    m = len(L)
    Li = np.linalg.solve(L, np.eye(m))
    wf2, rf2 = float(np.sum(Li * Li)), float(np.sum(L * L))
    if not (wf2 > 0.0 and math.isfinite(wf2 * rf2)):
        return None
    delta = SIGMA_BOUND_SLACK * m * m * EPS * math.sqrt(wf2 * rf2)
    if not delta <= 0.5:
        return None
    lo2 = (1.0 - delta) / wf2
    s2 = lo2 - lam_c2
    if not (s2 - 4.0 * EPS * lo2 >= eps * eps * (1.0 + 4.0 * EPS)):
        return None
    return math.sqrt(s2)


def sigma_estimate(L: np.ndarray, lam_c2: float, eps: float = math.inf) -> float | None:
    """Smallest singular value of A from the factor L of M_c = A A^T + lam_c2 I: inverse
    iteration from e_k, k the (first) largest diagonal entry of M_c^-1, SIGMA_ITERATIONS
    sweeps y = M_c^-1 x, x = y / |y|, then mu = 1 / |y| of the last sweep and sigma =
    sqrt(max(mu - lam_c2, 0)) (step 4). mu_min <= mu <= m mu_min whatever A's singular
    vectors: |y| <= 1 / mu_min for a unit x, and |y| >= x^T M_c^-1 x, a Rayleigh quotient
    of M_c^-1 that the sweeps never decrease from its start (M_c^-1)_kk >= trace / m.
    M_c^-1 is formed once from the factor (the two substitutions on the identity), so a
    sweep is one product. None if the iteration breaks down (|y| zero or not finite).
    First the bound (sigma_bound): when it shows sigma >= eps it is the value (no sweeps)."""
    bound = sigma_bound(L, lam_c2, eps)
    if bound is not None:
        return bound
    Mc_inv = cho_solve(L, np.eye(len(L)))
    x = np.zeros(len(L))
    x[int(np.argmax(np.diag(Mc_inv)))] = 1.0   # the largest diagonal entry of M_c^-1 (the first)
    ny = 0.0
    for _ in range(SIGMA_ITERATIONS):
        y = Mc_inv @ x
        ny = math.sqrt(y @ y)
        if not (math.isfinite(ny) and ny > 0.0):
            return None
        x = y / ny
    mu = 1.0 / ny        # 1 / |M_c^-1 x| of the last sweep's unit x: mu_min <= mu <= m mu_min
    return math.sqrt(max(mu - lam_c2, 0.0))


@dataclass
class Solve:
    """What steps 3-7 give: the status, the factor used for the solve, the report."""

    status: Status
    L: np.ndarray | None
    lam: float
    sigma: float
    singular: int


def damped_factor(A: np.ndarray, damping: str, lam0: float, eps: float, lam_max: float) -> Solve:
    """Steps 4-6: the damping factor, the conditioning estimate and the factor to solve with."""

    def factor(lam2: float, estimate: bool):
        L = qr_factor(A, math.sqrt(lam2))
        if L is None or not estimate:
            return L, 0.0
        sigma = sigma_estimate(L, lam2, eps)
        return (None, 0.0) if sigma is None else (L, sigma)

    if damping == "constant":
        # more task rows than joints: A has rank <= n < m, sigma is 0 (no estimate)
        L, sigma = factor(lam0 * lam0, A.shape[0] <= A.shape[1])
        status = Status.OK if L is not None else Status.FACTOR
        return Solve(status, L, lam0, sigma, int(sigma < eps))
    L, sigma = factor(0.0, True)
    if damping == "none":
        status = Status.SINGULAR if L is None or sigma < eps else Status.OK
        return Solve(status, L, 0.0, sigma, int(sigma < eps))
    if damping != "adaptive":
        raise ValueError(f"unknown damping {damping!r}")
    lam2 = 0.0 if sigma >= eps else lam_max * lam_max * (1.0 - (sigma / eps) ** 2)
    lam = math.sqrt(lam2)
    if lam > 0.0:      # the damped factor for the solve; sigma stays that of M
        L, _ = factor(lam2, False)
    return Solve(Status.OK if L is not None else Status.FACTOR, L, lam, sigma, int(sigma < eps))


# ------------------------------------------------------------------ the planner


@dataclass
class Rates:
    """Steps 1-8 at one state (the step's info output)."""

    status: Status
    qdot: np.ndarray | None = None
    w0: np.ndarray | None = None
    b: np.ndarray | None = None
    Aqdot: np.ndarray | None = None
    lam: float = 0.0
    sigma: float = 0.0
    singular: int = 0
    # what broke a limit (for the stop report): the joint rates that exceeded a rate limit
    # (RATE_LIMIT, from the failing RK4 stage), the next joint values outside a joint limit
    # (JOINT_LIMIT)
    attempted: np.ndarray | None = None


class Planner:
    """One scenario's planner: init (model buffers, paths from the start pose) and `step`."""

    def __init__(self, sc, modes=None):
        self.sc = sc
        self.mode: Mode = mode_of(sc.mode, sc.modes if modes is None else modes)
        self.n = sc.robot.n
        f = sc.model.step
        self._buf, self._eval = f.buffer()          # CasADi's buffer interface: no copies
        self._quat, self._theta = np.zeros(4), np.zeros(self.n)
        self._buf.set_arg(0, memoryview(self._quat))
        self._buf.set_arg(1, memoryview(self._theta))
        self._out = np.zeros(sum(f.nnz_out(i) for i in range(f.n_out())))
        self.terms: dict[str, np.ndarray] = {}      # views of _out, (rows, cols) as the model's
        at = 0
        for i in range(f.n_out()):
            if not f.sparsity_out(i).is_dense():
                raise ValueError(f"the model's step output {f.name_out(i)} is not dense")
            view = self._out[at:at + f.nnz_out(i)]
            self._buf.set_res(i, memoryview(view))
            shape = f.size_out(i)
            # matrices keep their shape when they have one column (H, Jg, Jlm_w of a robot with
            # n = 1); the vectors r_0 and (k = 1) p_e are 1-D
            vector = f.name_out(i) in ("r_0", "p_e") and shape[1] == 1
            self.terms[f.name_out(i)] = view if vector else view.reshape(shape, order="F")
            at += f.nnz_out(i)
        self.lower, self.upper = sc.robot.lower_limits, sc.robot.upper_limits
        self.rate_limit = sc.robot.rate_limits
        self.k = int(getattr(sc.robot, "k", 1))
        self.profile = Trapezoid(sc.t_f, sc.t_s)
        # the paths start at the model's own start pose, one per end effector
        self.eval_terms(sc.quat0, sc.theta0)
        p_t = getattr(sc, "p_targets", None)
        R_t = getattr(sc, "R_targets", None)
        p_t = np.reshape(sc.p_target if p_t is None else p_t, (self.k, 3))
        R_t = np.reshape(sc.R_target if R_t is None else R_t, (self.k, 3, 3))
        self.lines = [LinePath(self.p_e_of(e).copy(), np.asarray(p_t[e], dtype=float)) for e in range(self.k)]
        self.rots = [RotationPath(self.R_e_of(e).copy(), R_t[e]) for e in range(self.k)]
        self.line, self.rot = self.lines[0], self.rots[0]
        self.base_rot = RotationPath(quat_matrix(sc.quat0), quat_matrix(sc.quat_target))

    def p_e_of(self, e: int) -> np.ndarray:
        """End effector e's position (column e of the model's 3 x k p_e)."""
        p = self.terms["p_e"]
        return p if p.ndim == 1 else p[:, e]

    def R_e_of(self, e: int) -> np.ndarray:
        """End effector e's rotation (columns 3e..3e+2 of the model's 3 x 3k R_e)."""
        return self.terms["R_e"][:, 3 * e:3 * e + 3]

    @property
    def p_e(self) -> np.ndarray:
        return self.p_e_of(0)

    @property
    def R_e(self) -> np.ndarray:
        return self.R_e_of(0)

    def poses(self) -> tuple[np.ndarray, np.ndarray]:
        """Every end effector's (p_e (k, 3), R_e (k, 3, 3)) at the state last evaluated."""
        return (np.array([self.p_e_of(e) for e in range(self.k)]),
                np.array([self.R_e_of(e) for e in range(self.k)]))

    def eval_terms(self, quat, theta) -> bool:
        """Step 1: the model's step terms at (quat, theta); False if any is not finite."""
        self._quat[:] = quat
        self._theta[:] = theta
        self._eval()
        return bool(np.isfinite(self._out).all())

    def desired(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(p_d, R_d) of end effector 0 on its path at t."""
        s, _ = self.profile(t)
        return self.line.position(s), self.rot.rotation(s)

    def desired_all(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Every end effector's (p_d (k, 3), R_d (k, 3, 3)) at t."""
        s, _ = self.profile(t)
        return (np.array([ln.position(s) for ln in self.lines]), np.array([r.rotation(s) for r in self.rots]))

    def task(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Step 2: the task matrix A (m x n) and right-hand side b (m) of the mode's rows, at
        the state last evaluated."""
        T, K = self.terms, self.sc.feedback_gain
        s, sdot = self.profile(t)
        rows, rhs = [], []
        for block, e in self.mode.blocks:
            if block == "base":
                rows.append(T["H"])
                w0_d = self.base_rot.angular_velocity(sdot)
                rhs.append(-T["Hs"] @ w0_d if self.mode.base == BASE_STEERED else np.zeros(3))
            elif block == "position":
                line = self.lines[e]
                v = sdot * line.d
                if K > 0.0:
                    v = v + K * (line.position(s) - self.p_e_of(e))
                rows.append(T["Jg"][6 * e:6 * e + 3])
                rhs.append(v)
            else:
                rot = self.rots[e]
                w = rot.angular_velocity(sdot)
                if K > 0.0:     # e_o = 1/2 sum_j R_e[:, j] x R_d[:, j]
                    w = w + K * 0.5 * np.cross(self.R_e_of(e), rot.rotation(s), axis=0).sum(axis=1)
                rows.append(T["Jg"][6 * e + 3:6 * e + 6])
                rhs.append(w)
        return np.vstack(rows), np.concatenate(rhs)

    def rates(self, quat, theta, t: float) -> Rates:
        """Steps 1-8 at state (quat, theta), time t."""
        sc = self.sc
        if not (np.isfinite(quat).all() and np.isfinite(theta).all()):
            return Rates(Status.NONFINITE)
        if not self.eval_terms(quat, theta):
            return Rates(Status.MODEL)
        A, b = self.task(t)
        if not np.isfinite(b).all():
            return Rates(Status.NONFINITE)
        if not np.isfinite(np.sum(A * A, axis=1)).all():   # a row norm of A overflows
            return Rates(Status.NONFINITE)
        f = damped_factor(A, sc.damping, sc.lam, sc.epsilon, sc.lambda_max)
        fail = Rates(f.status, lam=f.lam, sigma=f.sigma, singular=f.singular)
        if f.status != Status.OK:
            return fail
        qdot = A.T @ cho_solve(f.L, b)
        if not np.isfinite(qdot).all():
            fail.status = Status.FACTOR
            return fail
        Aqdot, w0 = A @ qdot, self.terms["Jlm_w"] @ qdot
        if not (np.isfinite(Aqdot).all() and np.isfinite(w0).all()):
            fail.status = Status.NONFINITE
            return fail
        if np.any(np.abs(qdot) > self.rate_limit):
            return Rates(Status.RATE_LIMIT, qdot, w0, b, Aqdot, f.lam, f.sigma, f.singular, attempted=qdot)
        return Rates(Status.OK, qdot, w0, b, Aqdot, f.lam, f.sigma, f.singular)

    def step(self, quat, theta, k: int):
        """One step from (quat, theta) at t_k = k dt: (info, quat_next, theta_next, p_e, R_e),
        p_e (k, 3) and R_e (k, 3, 3) of every end effector at the given state (NaN when the
        model failed there); the next state is
        None unless info.status is OK (RK4: info is stage 1's, the status the first failing
        stage's)."""
        dt = self.sc.dt
        t = k * dt
        quat, theta = np.asarray(quat, dtype=float), np.asarray(theta, dtype=float)
        r1 = self.rates(quat, theta, t)
        if r1.status == Status.MODEL:
            p_e, R_e = np.full((self.k, 3), np.nan), np.full((self.k, 3, 3), np.nan)
        else:
            p_e, R_e = self.poses()
        if r1.status != Status.OK:
            return r1, None, None, p_e, R_e
        if self.sc.integrator == "euler":      # eq. (16)
            theta_n = theta + dt * r1.qdot
            quat_n = normalised(quat_mul(quat_increment(r1.w0 * dt), quat))
        else:                                  # classic RK4 on (theta, q)
            k_theta, k_quat = [r1.qdot], [quat_rate(r1.w0, quat)]
            for c in (dt / 2, dt / 2, dt):
                q_c, theta_c = quat + c * k_quat[-1], theta + c * k_theta[-1]
                ri = self.rates(q_c, theta_c, t + c)
                if ri.status != Status.OK:
                    r1.status, r1.attempted = ri.status, ri.qdot
                    return r1, None, None, p_e, R_e
                k_theta.append(ri.qdot)
                k_quat.append(quat_rate(ri.w0, q_c))
            weights = np.array([1.0, 2.0, 2.0, 1.0]) * (dt / 6)
            theta_n = theta + weights @ np.array(k_theta)
            quat_n = normalised(quat + weights @ np.array(k_quat))
        # step 10
        if quat_n is None or not np.isfinite(theta_n).all():
            r1.status = Status.NONFINITE
            return r1, None, None, p_e, R_e
        if np.any((theta_n < self.lower) | (theta_n > self.upper)):
            r1.status, r1.attempted = Status.JOINT_LIMIT, theta_n
            return r1, None, None, p_e, R_e
        return r1, quat_n, theta_n, p_e, R_e


def run(sc, modes=None) -> dict:
    """A whole scenario with the reference planner: the run log of docs/planner.md."""
    P = Planner(sc, modes)
    n, m, N, ne = sc.robot.n, P.mode.m, sc.steps, P.k
    rows = {
        "t": np.zeros(N + 1), "status": np.zeros(N + 1, dtype=int),
        "theta": np.zeros((N + 1, n)), "qdot": np.zeros((N + 1, n)), "quat": np.zeros((N + 1, 4)),
        "p_e_ee": np.zeros((N + 1, ne, 3)), "R_e_ee": np.zeros((N + 1, ne, 3, 3)),
        "b": np.zeros((N + 1, m)), "Aqdot": np.zeros((N + 1, m)),
        "lam": np.zeros(N + 1), "sigma": np.zeros(N + 1), "singular": np.zeros(N + 1, dtype=int),
        "p_d_ee": np.zeros((N + 1, ne, 3)), "R_d_ee": np.zeros((N + 1, ne, 3, 3)),
    }
    quat, theta = np.array(sc.quat0, dtype=float), np.array(sc.theta0, dtype=float)
    last = N
    for k in range(N + 1):
        t = k * sc.dt
        rows["t"][k], rows["theta"][k], rows["quat"][k] = t, theta, quat
        rows["p_d_ee"][k], rows["R_d_ee"][k] = P.desired_all(t)
        if k == N:     # the final state: its pose; lam, sigma, singular copied from the row before
            if P.eval_terms(quat, theta):
                rows["p_e_ee"][k], rows["R_e_ee"][k] = P.poses()
            else:
                rows["p_e_ee"][k], rows["R_e_ee"][k], rows["status"][k] = np.nan, np.nan, Status.MODEL
            if k > 0:
                for key in ("lam", "sigma", "singular"):
                    rows[key][k] = rows[key][k - 1]
            break
        info, quat_n, theta_n, rows["p_e_ee"][k], rows["R_e_ee"][k] = P.step(quat, theta, k)
        rows["lam"][k], rows["sigma"][k], rows["singular"][k] = info.lam, info.sigma, info.singular
        rows["status"][k] = int(info.status)
        if info.status != Status.OK:
            last = k
            break
        rows["qdot"][k], rows["b"][k], rows["Aqdot"][k] = info.qdot, info.b, info.Aqdot
        quat, theta = quat_n, theta_n
    log = {key: v[: last + 1].copy() for key, v in rows.items()}
    # p_e, R_e, p_d, R_d: end effector 0 (the run log of docs/planner.md); with k > 1 the
    # *_ee arrays of every end effector stay in the log, else they are dropped
    for key in ("p_e", "R_e", "p_d", "R_d"):
        log[key] = log[key + "_ee"][:, 0].copy()
        if ne == 1:
            del log[key + "_ee"]
    order = ("t", "status", "theta", "qdot", "quat", "p_e", "R_e", "b", "Aqdot", "lam", "sigma",
             "singular", "p_d", "R_d")
    log = {**{key: log.pop(key) for key in order}, **log}
    p_t = np.array([ln.pf for ln in P.lines])
    R_t = np.array([r.rf for r in P.rots])
    log["p_target"], log["R_target"] = p_t[0].copy(), R_t[0].copy()
    if ne > 1:
        log["p_target_ee"], log["R_target_ee"] = p_t, R_t
    log["quat_target"] = np.array(sc.quat_target, dtype=float)
    return log
