"""The whole-path NLP: direct multiple shooting with RK4, solved by IPOPT (CasADi nlpsol).

Transcription over N intervals of length h = t_f / N:

- knot state x_k = (theta, qdot, q): joint coordinates, joint rates, base quaternion
  (w x y z); control u_k = qddot, constant on interval k, so theta(t) is piecewise
  quadratic and qdot(t) piecewise linear (the joint trajectory is C^1): the joint
  continuity constraints are linear and exact;
- base attitude: q' = 1/2 q * [0; w_b], with the base-frame rate w_b = J_lm_w(1, theta)
  qdot (J_lm_w(q, theta) = R_0(q) J_lm_w(1, theta): H_s and H rotate with the base, so
  this is eq. (6) written in the base frame), integrated by M classic RK4 steps per
  interval, normalised at the end of the interval. theta(t) and qdot(t) are exact
  polynomials, so the RK4 stages need w_b at 2M+1 times per interval only;
- lifting: those rates are decision variables too (w at the knots, shared by neighbouring
  intervals, and at the 2M-1 interior stage times), tied to the joints by
  w - J_lm_w(1, theta(tau)) qdot(tau) = 0. Every nonlinear function then has a handful of
  arguments, and the exact Hessian of the Lagrangian is assembled from their small
  symbolic Hessians (`Transcription._hessian`, passed to IPOPT as hess_lag);
- X_0 fixed (start at rest), qdot_N = 0 (end at rest); joint position bounds and rate
  bounds at every knot (qdot is linear between knots, so the rate bounds hold everywhere;
  theta is a quadratic Bezier curve between knots, kept in its limits by its middle
  control point theta_k + qdot_k h / 2); optional |qddot| bounds;
- problem `pose+base`: p_e(x_N) = p_target, R_e(x_N) = R_target, R_0(x_N) = R_0 target;
  cost: the smoothness integral t_f^3 / n * int |qddot|^2 dt (dimensionless, rad^2);
- `min-disturbance`: the same end-effector end conditions; cost: the base attitude change
  from the start (Z-Y-X Euler angle changes in deg at the knots), its maximum (epigraph
  variable s >= |delta_j(t_k)| for every angle j and knot k) or its mean square
  (1/t_f int |delta|^2 dt, trapezoid rule), plus smooth_weight times the smoothness term;
- several end effectors (a tree whose planner mode tracks more than one, `Targets.ees`): the
  end conditions and the tube below hold for each constrained end effector;
- `track`: as min-disturbance, and the end effector stays in a tube about the planner's path
  (docs/planner.md "Path profile"): |p_e - p_d(t)| <= tol_p and angle(R_d(t)^T R_e) <= tol_o
  at every knot and at tube_points - 1 equally spaced times inside every interval (there
  with theta(t) exact and q(t) the normalised linear interpolation of the knots' q).

The orientation end condition is vee((R_t^T R_e - R_e^T R_t) / 2) = 0 with
tr(R_t^T R_e) >= 0 (which excludes the half-turn root); the base end condition is
vec(conj(q_t) * q_N) = 0 (either sign of q_N is the same attitude).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable

import casadi as ca
import numpy as np

from ..model import Model, quat_to_rot
from ..rotations import matrix_to_euler_zyx, quat_to_matrix
from .config import NLPOptions

SUCCESS_STATUSES = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
RATE_MARGIN = 1e-6   # knot rates are bounded by (1 - RATE_MARGIN) times the limits
LIMIT_MARGIN = 1e-6  # joint positions within the limits less LIMIT_MARGIN times each joint's range


def position_bounds(tg) -> tuple[np.ndarray, np.ndarray]:
    """The joint position bounds the NLP uses after the start: the robot's limits moved
    inwards by LIMIT_MARGIN of each joint's range, so that IPOPT's bound relaxation (about
    1e-8 of a bound) cannot leave an optimum that rests on a limit 1e-10 outside it (the
    verification checks the robot's own limits, strictly). The start is fixed by its own
    bounds; a start closer to a limit than the margin leaves the limit by the first knot
    (at rest there, theta_1 - theta_0 = h^2 qddot_0 / 2)."""
    margin = LIMIT_MARGIN * (tg.upper - tg.lower)
    return tg.lower + margin, tg.upper - margin


def quat_mul(a, b):
    """Hamilton product a * b of [w x y z] quaternions (CasADi)."""
    aw, ax, ay, az = a[0], a[1], a[2], a[3]
    bw, bx, by, bz = b[0], b[1], b[2], b[3]
    return ca.vertcat(
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def euler_change_deg(q, euler0):
    """Z-Y-X Euler angle changes [d_alpha, d_beta, d_gamma] (deg) of R(q) from euler0 (rad),
    each wrapped to (-180, 180] through atan2 (smooth away from beta = +-90 deg)."""
    R = quat_to_rot(q)
    a0, b0, g0 = (float(x) for x in euler0)
    rho = ca.sqrt(R[0, 0] ** 2 + R[1, 0] ** 2)
    da = ca.atan2(R[1, 0] * math.cos(a0) - R[0, 0] * math.sin(a0), R[0, 0] * math.cos(a0) + R[1, 0] * math.sin(a0))
    db = ca.atan2(-R[2, 0] * math.cos(b0) - rho * math.sin(b0), rho * math.cos(b0) - R[2, 0] * math.sin(b0))
    dg = ca.atan2(R[2, 1] * math.cos(g0) - R[2, 2] * math.sin(g0), R[2, 2] * math.cos(g0) + R[2, 1] * math.sin(g0))
    return ca.vertcat(da, db, dg) * (180.0 / math.pi)


def vee_skew(A):
    """vee((A - A^T) / 2)."""
    return 0.5 * ca.vertcat(A[2, 1] - A[1, 2], A[0, 2] - A[2, 0], A[1, 0] - A[0, 1])


def path_parameters(p_d, R_d) -> np.ndarray:
    """The tube's parameters at one time: (p_d, vec(R_d)) of each constrained end effector
    (p_d (c, 3), R_d (c, 3, 3); one end effector's (3,), (3, 3) also taken)."""
    p_d = np.asarray(p_d, dtype=float).reshape(-1, 3)
    R_d = np.asarray(R_d, dtype=float).reshape(-1, 3, 3)
    return np.concatenate([np.concatenate([p, R.ravel(order="F")]) for p, R in zip(p_d, R_d)])


@dataclass
class Targets:
    """What the NLP is asked for (all resolved, SI units)."""

    theta0: np.ndarray
    quat0: np.ndarray
    p_target: np.ndarray                  # (c, 3): the constrained end effectors' positions
    R_target: np.ndarray                  # (c, 3, 3)
    quat_base_target: np.ndarray | None   # pose+base only
    t_f: float
    t_s: float                            # blend time of the warm start's time law
    lower: np.ndarray
    upper: np.ndarray
    rate_limit: np.ndarray
    path: Callable | None = None          # track: t -> (p_d (c, 3), R_d (c, 3, 3)), the planner's paths
    ees: tuple[int, ...] = (0,)           # the constrained end effectors (row-block indices, c of them)

    def __post_init__(self):
        self.p_target = np.asarray(self.p_target, dtype=float).reshape(len(self.ees), 3)
        self.R_target = np.asarray(self.R_target, dtype=float).reshape(len(self.ees), 3, 3)


@dataclass
class Solution:
    """An NLP solution on the knots t_k = k h, k = 0..N (qddot has N rows)."""

    t: np.ndarray            # (N+1,)
    theta: np.ndarray        # (N+1, n)
    qdot: np.ndarray         # (N+1, n)
    quat: np.ndarray         # (N+1, 4)
    qddot: np.ndarray        # (N, n)
    stats: dict = field(default_factory=dict)


@dataclass
class _Block:
    """Instances of one stage function fn(z, p) of gathered variables z = V[idx[c]]."""

    kind: str
    fn: ca.Function
    idx: np.ndarray          # (count, nz) variable indices
    P: np.ndarray            # (np, count) parameters
    offset: int | None       # first row in g (None: an objective term)
    m: int                   # outputs per instance


class Transcription:
    def __init__(self, model: Model, targets: Targets, opts: NLPOptions):
        self.model, self.tg, self.opts = model, targets, opts
        n = model.robot.n
        N = opts.intervals
        M = opts.rk4_substeps
        self.n, self.N, self.M = n, N, M
        self.nx = 2 * n + 4
        self.h = targets.t_f / N
        self.t = self.h * np.arange(N + 1)
        self.t[-1] = targets.t_f
        self.tau = np.arange(1, 2 * M) * (self.h / (2 * M))    # interior stage times
        self.ni = 2 * M - 1                                    # interior rates per interval
        self.euler0 = matrix_to_euler_zyx(quat_to_matrix(targets.quat0))
        self.use_s = opts.problem != "pose+base" and opts.deviation == "max"
        # variable layout: X (nx, N+1) | U (n, N) | Wk (3, N+1) | Wi (3, N ni) | s
        nx, ni = self.nx, self.ni
        self.o_u = nx * (N + 1)
        self.o_wk = self.o_u + n * N
        self.o_wi = self.o_wk + 3 * (N + 1)
        self.o_s = self.o_wi + 3 * N * ni
        self.nv = self.o_s + (1 if self.use_s else 0)
        self._build_functions()
        self._build_nlp()

    # ------------------------------------------------------------------ indices
    def ix(self, k):
        return k * self.nx + np.arange(self.nx)

    def ith(self, k):
        return k * self.nx + np.arange(2 * self.n)              # theta_k, qdot_k

    def iq(self, k):
        return k * self.nx + 2 * self.n + np.arange(4)

    def iu(self, k):
        return self.o_u + k * self.n + np.arange(self.n)

    def iwk(self, k):
        return self.o_wk + 3 * k + np.arange(3)

    def iwi(self, k, j):
        return self.o_wi + 3 * (k * self.ni + j) + np.arange(3)

    # ------------------------------------------------------------------ CasADi functions
    def _build_functions(self):
        n, model, M = self.n, self.model, self.M
        th = ca.SX.sym("theta", n)
        qd = ca.SX.sym("qdot", n)
        Jb = model.Jlm_w(ca.DM([1.0, 0.0, 0.0, 0.0]), th)
        self.Wb = ca.Function("Wb", [th, qd], [ca.mtimes(Jb, qd)], ["theta", "qdot"], ["w_b"])

        q = ca.SX.sym("q", 4)
        W = ca.SX.sym("W", 3, 2 * M + 1)               # w_b at the 2M+1 stage times
        dt = self.h / M

        def f(qq, w):
            return 0.5 * quat_mul(qq, ca.vertcat(0, w))

        qk = q
        for j in range(M):
            w0, wm, w1 = W[:, 2 * j], W[:, 2 * j + 1], W[:, 2 * j + 2]
            k1 = f(qk, w0)
            k2 = f(qk + dt / 2 * k1, wm)
            k3 = f(qk + dt / 2 * k2, wm)
            k4 = f(qk + dt * k3, w1)
            qk = qk + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        self.Qstep = ca.Function("Qstep", [q, W], [qk / ca.norm_2(qk)], ["q", "W"], ["q_next"])

        xs = ca.SX.sym("x", self.nx)
        fk = model.fk(quat=xs[2 * n:], theta=xs[:n])
        # the constrained end effectors' poses: p_e 3 x c, R_e 3 x 3c (columns e, 3e..3e+2
        # of the model's 3 x k and 3 x 3k outputs)
        ees = self.tg.ees
        pe = ca.horzcat(*[fk["p_e"][:, e] for e in ees])
        Re = ca.horzcat(*[fk["R_e"][:, 3 * e:3 * e + 3] for e in ees])
        self.pose = ca.Function("pose", [xs], [pe, Re], ["x"], ["p_e", "R_e"])
        self.dev = ca.Function("dev", [xs], [euler_change_deg(xs[2 * n:], self.euler0)], ["x"], ["delta_deg"])

    def _stage_functions(self) -> dict:
        """Every nonlinear part of the NLP as a function (z, p) -> out of a few variables."""
        n, nx, tg, o, M = self.n, self.nx, self.tg, self.opts, self.M
        none = ca.SX.sym("p", 0)
        fns = {}
        # rates at a knot: z = (theta_k, qdot_k, w_k)
        z = ca.SX.sym("z", 2 * n + 3)
        fns["rate_knot"] = ca.Function("rk", [z, none], [z[2 * n:] - self.Wb(z[:n], z[n:2 * n])])
        # rates at an interior stage time tau (parameter): z = (theta_k, qdot_k, u_k, w)
        z = ca.SX.sym("z", 3 * n + 3)
        tau = ca.SX.sym("tau", 1)
        th_t = z[:n] + z[n:2 * n] * tau + z[2 * n:3 * n] * (tau * tau / 2)
        qd_t = z[n:2 * n] + z[2 * n:3 * n] * tau
        fns["rate_interior"] = ca.Function("ri", [z, tau], [z[3 * n:] - self.Wb(th_t, qd_t)])
        # ... and its Hessian by the chain rule through the linear map A: z -> (theta, qdot)
        # at tau (cheaper than differentiating the composition twice)
        y = ca.SX.sym("y", 2 * n)
        lam = ca.SX.sym("lam", 3)
        Hy = ca.hessian(-ca.dot(lam, self.Wb(y[:n], y[n:])), y)[0]
        hy = ca.Function("hy", [y, lam], [Hy])
        I = ca.SX.eye(n)
        Z0 = ca.SX.zeros(n, n)
        A = ca.vertcat(ca.horzcat(I, tau * I, (tau * tau / 2) * I), ca.horzcat(Z0, I, tau * I))
        Hz = ca.mtimes([A.T, hy(ca.vertcat(th_t, qd_t), lam), A])
        self._hess_override = {"rate_interior": ca.Function(
            "h_ri", [z, tau, lam], [ca.diagcat(Hz, ca.SX(3, 3))])}
        # quaternion continuity: z = (q_k, w_k, w_interior..., w_{k+1}, q_{k+1})
        nw = 3 * (2 * M + 1)
        z = ca.SX.sym("z", 4 + nw + 4)
        W = ca.reshape(z[4:4 + nw], 3, 2 * M + 1)
        fns["continuity_quat"] = ca.Function("cq", [z, none], [z[4 + nw:] - self.Qstep(z[:4], W)])
        # end conditions on x_N
        x = ca.SX.sym("x", nx)
        pe, Re = self.pose(x)
        term = []
        for j in range(len(tg.ees)):                    # 7 rows per constrained end effector
            RtRe = ca.mtimes(ca.DM(tg.R_target[j]).T, Re[:, 3 * j:3 * j + 3])
            term += [pe[:, j] - ca.DM(tg.p_target[j]), vee_skew(RtRe), ca.trace(RtRe)]
        if o.problem == "pose+base":
            qt = tg.quat_base_target
            term.append(quat_mul(ca.DM([qt[0], -qt[1], -qt[2], -qt[3]]), x[2 * n:])[1:])
        fns["terminal"] = ca.Function("term", [x, none], [ca.vertcat(*term)])
        # base attitude change (of q only)
        qv = ca.SX.sym("q", 4 + 1)                      # q_k, s
        xq = ca.vertcat(ca.SX.zeros(2 * n), qv[:4])
        D = self.dev(xq)
        fns["deviation_max"] = ca.Function("devmax", [qv, none], [ca.vertcat(qv[4] - D, qv[4] + D)])
        qq = ca.SX.sym("q", 4)
        w = ca.SX.sym("w", 1)
        fns["deviation_integral"] = ca.Function(
            "devint", [qq, w], [w * ca.sumsqr(self.dev(ca.vertcat(ca.SX.zeros(2 * n), qq)))])
        # tube about the path: p = (p_d, vec(R_d)) per constrained end effector
        nc = len(tg.ees)

        def tube_rows(pe_, Re_, pr_):
            rows = []
            for j in range(nc):
                Rd = ca.reshape(pr_[12 * j + 3:12 * j + 12], 3, 3)
                rows += [ca.sumsqr(pe_[:, j] - pr_[12 * j:12 * j + 3]),
                         ca.trace(ca.mtimes(Rd.T, Re_[:, 3 * j:3 * j + 3]))]
            return ca.vertcat(*rows)

        pr = ca.SX.sym("pr", 12 * nc)
        fns["tube"] = ca.Function("tube", [x, pr], [tube_rows(pe, Re, pr)])
        # ... between the knots: theta(tau) exact, q(tau) the normalised linear interpolation
        # of q_k and q_{k+1} (the base turns slowly: its error is second order in the base's
        # rotation over the interval); z = (theta_k, qdot_k, u_k, q_k, q_{k+1}),
        # p = (tau, tau / h, p_d, vec(R_d))
        z = ca.SX.sym("z", 3 * n + 8)
        pt = ca.SX.sym("pt", 2 + 12 * nc)
        tau_, sig = pt[0], pt[1]
        th_t = z[:n] + z[n:2 * n] * tau_ + z[2 * n:3 * n] * (tau_ * tau_ / 2)
        q_t = (1 - sig) * z[3 * n:3 * n + 4] + sig * z[3 * n + 4:]
        pe_t, Re_t = self.pose(ca.vertcat(th_t, ca.SX.zeros(n), q_t / ca.norm_2(q_t)))
        fns["tube_interior"] = ca.Function("tubei", [z, pt], [tube_rows(pe_t, Re_t, pt[2:])])
        # smoothness: c |u|^2
        uu = ca.SX.sym("u", n)
        c = ca.SX.sym("c", 1)
        fns["smooth"] = ca.Function("smooth", [uu, c], [c * ca.sumsqr(uu)])
        w3 = ca.SX.sym("w", 3)
        fns["smooth3"] = ca.Function("smooth3", [w3, c], [c * ca.sumsqr(w3)])
        return fns

    # ------------------------------------------------------------------ the NLP
    def _build_nlp(self):
        n, N, nx, tg, o, M, ni = self.n, self.N, self.nx, self.tg, self.opts, self.M, self.ni
        h = self.h
        V = ca.MX.sym("V", self.nv)
        self.V = V
        X = ca.reshape(V[: self.o_u], nx, N + 1)
        U = ca.reshape(V[self.o_u: self.o_wk], n, N)
        fns = self._stage_functions()
        g, lbg, ubg, kinds = [], [], [], []
        blocks: list[_Block] = []

        def add_rows(expr, lo, hi, kind):
            m = expr.shape[0]
            g.append(expr)
            lbg.append(np.broadcast_to(np.asarray(lo, dtype=float), (m,)).copy())
            ubg.append(np.broadcast_to(np.asarray(hi, dtype=float), (m,)).copy())
            kinds.extend(kind if isinstance(kind, list) else [kind] * m)

        def stage(kind, idx, P=None, lo=None, hi=None, objective=False, names=None):
            fn = fns[kind]
            idx = np.asarray(idx, dtype=int)
            count = idx.shape[0]
            P = np.zeros((fn.size1_in(1), count)) if P is None else np.asarray(P, dtype=float).reshape(-1, count)
            Z = ca.reshape(V[idx.ravel().tolist()], idx.shape[1], count)
            out = fn.map(count)(Z, ca.DM(P))
            m = fn.size1_out(0)
            if objective:
                blocks.append(_Block(kind, fn, idx, P, None, m))
                return ca.sum2(out)
            blocks.append(_Block(kind, fn, idx, P, sum(x.shape[0] for x in g), m))
            add_rows(ca.vec(out), np.tile(lo, count), np.tile(hi, count), (names or [kind] * m) * count)
            return None

        # joint continuity (linear, exact for piecewise-constant qddot)
        TH, QD = X[:n, :], X[n:2 * n, :]
        linear = [ca.vec(TH[:, 1:] - (TH[:, :-1] + h * QD[:, :-1] + (h * h / 2) * U)),
                  ca.vec(QD[:, 1:] - (QD[:, :-1] + h * U))]
        add_rows(linear[0], 0.0, 0.0, "continuity_theta")
        add_rows(linear[1], 0.0, 0.0, "continuity_qdot")
        # joint limits between the knots: on interval k, theta(t) is the quadratic Bezier
        # curve with control points theta_k, theta_k + qdot_k h / 2, theta_{k+1}, so the
        # middle control point within the limits (and the knots, by the bounds) keeps it there
        mid = ca.vec(TH[:, :-1] + (h / 2) * QD[:, :-1])
        linear.append(mid)
        lo_m, hi_m = position_bounds(tg)
        lo_mid, hi_mid = np.tile(lo_m, N), np.tile(hi_m, N)
        # interval 0 starts at rest, so its middle control point is the start itself
        lo_mid[:n], hi_mid[:n] = np.minimum(lo_m, tg.theta0), np.maximum(hi_m, tg.theta0)
        add_rows(mid, lo_mid, hi_mid, "joint_limits_between_knots")
        n_linear = sum(x.shape[0] for x in linear)
        # lifted base rates
        stage("rate_knot", [np.concatenate([self.ith(k), self.iwk(k)]) for k in range(N + 1)],
              None, np.zeros(3), np.zeros(3))
        idx = [np.concatenate([self.ith(k), self.iu(k), self.iwi(k, j)]) for k in range(N) for j in range(ni)]
        stage("rate_interior", idx, np.tile(self.tau, N)[None, :], np.zeros(3), np.zeros(3))
        idx = [np.concatenate([self.iq(k), self.iwk(k)] + [self.iwi(k, j) for j in range(ni)]
                              + [self.iwk(k + 1), self.iq(k + 1)]) for k in range(N)]
        stage("continuity_quat", idx, None, np.zeros(4), np.zeros(4))

        # end conditions
        m_term = fns["terminal"].size1_out(0)
        c = len(tg.ees)
        hi = np.zeros(m_term)
        hi[6:7 * c:7] = np.inf                          # tr(R_t^T R_e) >= 0, each end effector
        stage("terminal", [self.ix(N)], None, np.zeros(m_term), hi,
              names=(["ee_position"] * 3 + ["ee_orientation"] * 3 + ["ee_orientation_branch"]) * c
              + ["base_attitude"] * (m_term - 7 * c))

        # cost
        c_smooth = (tg.t_f ** 3 / n) * h * (1.0 if o.problem == "pose+base" else o.smooth_weight)
        J = stage("smooth", [self.iu(k) for k in range(N)], np.full((1, N), c_smooth), objective=True)
        if o.problem != "pose+base":
            if self.use_s:
                stage("deviation_max", [np.concatenate([self.iq(k), [self.o_s]]) for k in range(1, N + 1)],
                      None, np.zeros(6), np.full(6, np.inf))
                J = J + V[self.o_s]
            elif o.deviation == "integral":
                w = np.full(N, h / tg.t_f)
                w[-1] = h / 2 / tg.t_f                  # trapezoid rule (delta_0 = 0)
                J = J + stage("deviation_integral", [self.iq(k) for k in range(1, N + 1)], w[None, :],
                              objective=True)
            else:                                       # "rate": 1/t_f int |w_0|^2 dt, (deg/s)^2
                simpson = np.ones(2 * M + 1)
                simpson[1::2], simpson[2:-1:2] = 4.0, 2.0
                simpson *= (h / (6 * M)) / tg.t_f * (180.0 / math.pi) ** 2
                wk = np.zeros(N + 1)
                wk[:-1] += simpson[0]
                wk[1:] += simpson[-1]
                J = J + stage("smooth3", [self.iwk(k) for k in range(N + 1)], wk[None, :], objective=True)
                wi = np.tile(simpson[1:-1], N)
                J = J + stage("smooth3", [self.iwi(k, j) for k in range(N) for j in range(ni)], wi[None, :],
                              objective=True)
        if o.problem == "track" and N > 1:
            P = []
            for k in range(1, N):
                P.append(path_parameters(*tg.path(self.t[k])))
            min_trace = 1.0 + 2.0 * math.cos(o.orientation_tolerance)
            lo, hi = np.array([-np.inf, min_trace]), np.array([o.position_tolerance ** 2, np.inf])
            lo, hi = np.tile(lo, c), np.tile(hi, c)
            stage("tube", [self.ix(k) for k in range(1, N)], np.array(P).T, lo, hi,
                  names=["tube_position", "tube_orientation"] * c)
            if o.tube_points > 1:
                idx, P = [], []
                for k in range(N):
                    for j in range(1, o.tube_points):
                        tau_j = h * j / o.tube_points
                        idx.append(np.concatenate([self.ith(k), self.iu(k), self.iq(k), self.iq(k + 1)]))
                        P.append(np.concatenate([[tau_j, tau_j / h], path_parameters(*tg.path(self.t[k] + tau_j))]))
                stage("tube_interior", idx, np.array(P).T, lo, hi,
                      names=["tube_position_between_knots", "tube_orientation_between_knots"] * c)

        self.G = ca.vertcat(*g)
        self.lbg = np.concatenate(lbg)
        self.ubg = np.concatenate(ubg)
        self.g_kinds = np.array(kinds)
        self.J = J
        self.blocks = blocks
        self.hess_lag = self._hessian(blocks)
        self.jac_g = self._jacobian(blocks, ca.vertcat(*linear), n_linear)
        self.nlp = {"x": V, "f": J, "g": self.G}

        # variable bounds (rates and positions shrunk by a relative margin so that IPOPT's
        # bound relaxation cannot leave a knot above the robot's limits)
        lbX = np.full((nx, N + 1), -np.inf)
        ubX = np.full((nx, N + 1), np.inf)
        rate = tg.rate_limit * o.rate_limit_scale * (1.0 - RATE_MARGIN)
        lo_m, hi_m = position_bounds(tg)
        lbX[:n, :], ubX[:n, :] = lo_m[:, None], hi_m[:, None]
        lbX[n:2 * n, :], ubX[n:2 * n, :] = -rate[:, None], rate[:, None]
        lbX[2 * n:, :], ubX[2 * n:, :] = -1.5, 1.5
        x0 = np.concatenate([tg.theta0, np.zeros(n), tg.quat0])
        lbX[:, 0] = ubX[:, 0] = x0
        lbX[n:2 * n, N] = ubX[n:2 * n, N] = 0.0
        acc = np.full(n, np.inf) if o.accel_limit is None else o.accel_limit
        lb = np.full(self.nv, -np.inf)
        ub = np.full(self.nv, np.inf)
        lb[: self.o_u], ub[: self.o_u] = lbX.ravel(order="F"), ubX.ravel(order="F")
        lb[self.o_u: self.o_wk] = np.tile(-acc, N)
        ub[self.o_u: self.o_wk] = np.tile(acc, N)
        if self.use_s:
            lb[self.o_s] = 0.0
        self.lbx, self.ubx = lb, ub
        self.x0 = x0

    def _hessian(self, blocks: list[_Block]) -> ca.Function:
        """hess_lag for IPOPT: the upper triangle of sum_b lam_b^T d2 out_b / dz2 (objective
        blocks weighted by lam_f), each block's symbolic Hessian mapped over its instances
        and scattered into the global pattern by one constant 0/1 matrix."""
        nv, V = self.nv, self.V
        lam_f = ca.MX.sym("lam_f", 1)
        lam_g = ca.MX.sym("lam_g", self.G.shape[0])
        parts, rows, cols, src = [], [], [], []
        total = 0
        for b in blocks:
            if b.kind in self._hess_override:
                hf = self._hess_override[b.kind]
                Hz = hf.sparsity_out(0)
            else:
                z = ca.SX.sym("z", b.fn.size1_in(0))
                p = ca.SX.sym("p", b.fn.size1_in(1))
                lam = ca.SX.sym("lam", b.m)
                Hz = ca.hessian(ca.dot(lam, b.fn(z, p)), z)[0]
                if Hz.nnz() == 0:
                    continue
                hf = ca.Function("h_" + b.fn.name(), [z, p, lam], [Hz])
                Hz = Hz.sparsity()
            count = b.idx.shape[0]
            Z = ca.reshape(V[b.idx.ravel().tolist()], b.idx.shape[1], count)
            if b.offset is None:
                L = ca.repmat(lam_f, 1, count)
            else:
                L = ca.reshape(lam_g[b.offset:b.offset + b.m * count], b.m, count)
            parts.append(hf.map(count)(Z, ca.DM(b.P), L).nz[:])
            lr, lc = (np.array(a, dtype=int) for a in Hz.get_triplet())
            nnz = lr.size
            for c in range(count):
                gr, gc = b.idx[c, lr], b.idx[c, lc]
                keep = gr <= gc
                rows.append(gr[keep])
                cols.append(gc[keep])
                src.append(total + c * nnz + np.flatnonzero(keep))
            total += count * nnz
        rows, cols, src = np.concatenate(rows), np.concatenate(cols), np.concatenate(src)
        keys = cols.astype(np.int64) * nv + rows                   # column-major order
        ukeys, inv = np.unique(keys, return_inverse=True)
        sp = ca.Sparsity.triplet(nv, nv, (ukeys % nv).tolist(), (ukeys // nv).tolist())
        A = ca.DM(ca.Sparsity.triplet(ukeys.size, total, inv.ravel().tolist(), src.tolist()), 1.0)
        hnz = ca.mtimes(A, ca.vertcat(*parts))
        return ca.Function("hess_lag", [V, ca.MX.sym("p", 0), lam_f, lam_g], [ca.MX(sp, hnz)],
                           ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"])

    def _jacobian(self, blocks: list[_Block], linear: ca.MX, n_linear: int) -> ca.Function:
        """jac_g for IPOPT: (g, dg/dx), the constant Jacobian of the linear rows (the first
        n_linear rows of g) and the mapped symbolic Jacobians of the stage blocks."""
        nv, V = self.nv, self.V
        jl = ca.Function("jl", [V], [ca.jacobian(linear, V)])(np.zeros(nv))
        lr, lc = (np.array(a, dtype=int) for a in jl.sparsity().get_triplet())
        parts = [ca.DM(jl.nonzeros())]
        rows, cols = [lr], [lc]
        for b in blocks:
            if b.offset is None:
                continue
            z = ca.SX.sym("z", b.fn.size1_in(0))
            p = ca.SX.sym("p", b.fn.size1_in(1))
            Jz = ca.jacobian(b.fn(z, p), z)
            jf = ca.Function("j_" + b.fn.name(), [z, p], [Jz])
            count = b.idx.shape[0]
            Z = ca.reshape(V[b.idx.ravel().tolist()], b.idx.shape[1], count)
            parts.append(jf.map(count)(Z, ca.DM(b.P)).nz[:])
            br, bc = (np.array(a, dtype=int) for a in Jz.sparsity().get_triplet())
            for c in range(count):
                rows.append(b.offset + c * b.m + br)
                cols.append(b.idx[c, bc])
        rows, cols = np.concatenate(rows), np.concatenate(cols)
        ng = self.G.shape[0]
        keys = cols.astype(np.int64) * ng + rows
        order = np.argsort(keys, kind="stable")
        if np.any(np.diff(keys[order]) == 0):
            raise AssertionError("duplicate Jacobian entries")
        sp = ca.Sparsity.triplet(ng, nv, rows[order].tolist(), cols[order].tolist())
        A = ca.DM(ca.Sparsity.triplet(rows.size, rows.size, np.arange(rows.size).tolist(), order.tolist()), 1.0)
        jnz = ca.mtimes(A, ca.vertcat(*parts))
        return ca.Function("jac_g", [V, ca.MX.sym("p", 0)], [self.G, ca.MX(sp, jnz)],
                           ["x", "p"], ["g", "jac_g_x"])

    # ------------------------------------------------------------------ numerics
    def _rates(self, theta, qdot, qddot):
        """Lifted rate values (Wk: (N+1, 3), Wi: (N ni, 3)) of a joint trajectory."""
        n, N = self.n, self.N
        Wk = np.array(self.Wb.map(N + 1)(theta.T, qdot.T)).T
        ths, qds = [], []
        for k in range(N):
            for t in self.tau:
                ths.append(theta[k] + qdot[k] * t + qddot[k] * (t * t / 2))
                qds.append(qdot[k] + qddot[k] * t)
        Wi = np.array(self.Wb.map(N * self.ni)(np.array(ths).T, np.array(qds).T)).T
        return Wk, Wi

    def propagate(self, qddot):
        """Knot states from the start under the NLP's own integrator (for warm starts)."""
        n, N, h = self.n, self.N, self.h
        theta = np.empty((N + 1, n))
        qdot = np.empty((N + 1, n))
        theta[0], qdot[0] = self.tg.theta0, 0.0
        for k in range(N):
            theta[k + 1] = theta[k] + h * qdot[k] + h * h / 2 * qddot[k]
            qdot[k + 1] = qdot[k] + h * qddot[k]
        Wk, Wi = self._rates(theta, qdot, qddot)
        quat = np.empty((N + 1, 4))
        quat[0] = self.tg.quat0
        for k in range(N):
            W = np.column_stack([Wk[k]] + [Wi[k * self.ni + j] for j in range(self.ni)] + [Wk[k + 1]])
            quat[k + 1] = np.array(self.Qstep(quat[k], W)).ravel()
        return theta, qdot, quat

    def pack(self, theta, qdot, quat, qddot, s=None) -> np.ndarray:
        v = np.zeros(self.nv)
        v[: self.o_u] = np.hstack([theta, qdot, quat]).ravel()           # row k = x_k
        v[self.o_u: self.o_wk] = np.asarray(qddot).ravel()
        Wk, Wi = self._rates(theta, qdot, qddot)
        v[self.o_wk: self.o_wi] = Wk.ravel()
        v[self.o_wi: self.o_s] = Wi.ravel()
        if self.use_s:
            v[self.o_s] = 0.0 if s is None else s
        return v

    def unpack(self, v: np.ndarray):
        n, N, nx = self.n, self.N, self.nx
        X = v[: self.o_u].reshape(N + 1, nx)
        U = v[self.o_u: self.o_wk].reshape(N, n)
        s = v[self.o_s:]
        return X[:, :n].copy(), X[:, n:2 * n].copy(), X[:, 2 * n:].copy(), U.copy(), s

    def initial_guess(self, theta, qdot, quat, qddot) -> np.ndarray:
        s0 = None
        if self.use_s:
            d = np.array(self.dev.map(self.N)(np.hstack([theta, qdot, quat])[1:].T))
            s0 = float(np.max(np.abs(d))) if d.size else 0.0
        return self.pack(theta, qdot, quat, qddot, s0)

    # ------------------------------------------------------------------ solve
    def solve(self, v0: np.ndarray, verbose: bool = False, hessian: str = "assembled",
              extra_options: dict | None = None) -> Solution:
        """hessian: "assembled" (the block Hessian of `_hessian`) or "casadi" (CasADi's own
        AD of the Lagrangian: the same numbers, several times slower)."""
        o = self.opts
        ipopt = {
            "ipopt.print_level": 5 if verbose else 0,
            "ipopt.sb": "yes",
            "print_time": False,
            "ipopt.max_iter": o.max_iter,
            "ipopt.tol": o.tol,
            "ipopt.constr_viol_tol": o.tol,
            "ipopt.max_wall_time": o.max_wall_time,
            "ipopt.mu_strategy": "adaptive",
        }
        if hessian == "assembled":
            ipopt["hess_lag"] = self.hess_lag
            ipopt["jac_g"] = self.jac_g
        ipopt.update(extra_options or {})
        t_build = time.perf_counter()
        solver = ca.nlpsol("nlp", "ipopt", self.nlp, ipopt)
        t_build = time.perf_counter() - t_build
        v0 = np.clip(v0, self.lbx, self.ubx)
        t0 = time.perf_counter()
        res = solver(x0=v0, lbx=self.lbx, ubx=self.ubx, lbg=self.lbg, ubg=self.ubg)
        wall = time.perf_counter() - t0
        st = solver.stats()
        v = np.array(res["x"]).ravel()
        gval = np.array(res["g"]).ravel()
        viol_g = np.maximum(np.maximum(self.lbg - gval, gval - self.ubg), 0.0)
        viol_x = np.maximum(np.maximum(self.lbx - v, v - self.ubx), 0.0)
        by_kind = {str(k): float(np.max(viol_g[self.g_kinds == k])) for k in dict.fromkeys(self.g_kinds)}
        status = st.get("return_status", "unknown")
        timing = {k[len("t_wall_"):]: float(v_) for k, v_ in st.items() if k.startswith("t_wall_nlp")}
        stats = {
            "ipopt_status": status,
            "success": status in SUCCESS_STATUSES,
            "iterations": int(st.get("iter_count", -1)),
            "solve_time_s": wall,
            "setup_time_s": t_build,
            "function_time_s": timing,
            "objective": float(res["f"]),
            "constraint_violation": float(max(viol_g.max(initial=0.0), viol_x.max(initial=0.0))),
            "constraint_violation_by_kind": by_kind,
            "bound_violation": float(viol_x.max(initial=0.0)),
            "variables": int(self.nv),
            "constraints": int(self.G.shape[0]),
        }
        theta, qdot, quat, qddot, s = self.unpack(v)
        if self.use_s:
            stats["max_deviation_epigraph_deg"] = float(s[0])
        return Solution(self.t.copy(), theta, qdot, quat, qddot, stats)
