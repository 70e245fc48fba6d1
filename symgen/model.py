"""The symbolic free-floating model (CasADi SX), equations (1)-(7) of the reference paper.

Inputs of every Function: `quat` (base attitude, unit quaternion w x y z; the rotation is
computed from q / |q| so a slightly denormalised quaternion still gives a rotation) and
`theta` (n joint coordinates, rad or m). The inertial frame has its origin at the system
CoM, so the base position follows from sum_i m_i r_i = 0. All outputs are in the inertial
frame.
"""
from __future__ import annotations

import threading
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .robot import BASE, Robot, check_robot

INPUTS = ["quat", "theta"]


def skew(v):
    return ca.vertcat(
        ca.horzcat(0, -v[2], v[1]),
        ca.horzcat(v[2], 0, -v[0]),
        ca.horzcat(-v[1], v[0], 0),
    )


def quat_to_rot(q):
    """R(q / |q|) without a square root: every term is divided by |q|^2."""
    w, x, y, z = q[0], q[1], q[2], q[3]
    s = 1 / (w * w + x * x + y * y + z * z)
    return s * ca.vertcat(
        ca.horzcat(w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)),
        ca.horzcat(2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)),
        ca.horzcat(2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z),
    )


EXACT_TOL = 8 * np.finfo(float).eps


def exact(a) -> np.ndarray:
    """A constant direction (rotation entries, unit axes) with the entries within EXACT_TOL of
    0 or +-1 made exact: cos(pi/2) rounds to 6.1e-17, not 0, and every such entry would cost
    a multiplication (and an addition) in every product it enters (the values change by
    less than one rounding of the terms they enter)."""
    out = np.array(a, dtype=float)
    for t in (0.0, 1.0, -1.0):
        out[np.abs(out - t) <= EXACT_TOL] = t
    return out


def axis_rot(axis: np.ndarray, c, s):
    """Rodrigues' rotation about a constant unit axis k by the angle whose cosine and sine are
    c and s, entry by entry: R_ij = delta_ij c + s K_ij + (1 - c) k_i k_j, the terms with a
    zero constant left out and the diagonal entry of a coordinate axis exactly 1."""
    k = exact(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    kk = np.outer(k, k)
    one_c = 1 - c
    rows = []
    for i in range(3):
        row = []
        for j in range(3):
            if i == j and kk[i, j] == 1.0:
                row.append(ca.SX(1.0))
                continue
            e = ca.SX(0.0)
            if i == j:
                e = c
            if K[i, j] != 0.0:
                e = e + K[i, j] * s
            if kk[i, j] != 0.0:
                e = e + kk[i, j] * one_c
            row.append(e)
        rows.append(ca.horzcat(*row))
    return ca.vertcat(*rows)


def rotated_inertia(rot, inertia):
    """rot inertia rot^T for a rotation `rot` (SX) and a constant inertia, built symmetric:
    the 6 upper entries, the lower ones the same nodes. A diagonal inertia (principal axes
    along the body frame) uses rot rot^T = E: rot D rot^T = d0 E + sum_k (d_k - d0) a_k a_k^T
    (a_k rot's column k), with d0 the value most axes share, so a symmetric body costs one
    outer product and an asymmetric one two."""
    D = np.asarray(inertia, dtype=float)
    if np.count_nonzero(D - np.diag(np.diag(D))) == 0:
        d = np.diag(D)
        d0 = max(d, key=lambda v: int(np.count_nonzero(d == v)))
        terms = [(float(d[k] - d0), rot[:, k]) for k in range(3) if d[k] != d0]

        def entry(i, j):
            v = d0 if i == j else ca.SX(0.0)
            for c, u in terms:
                v = v + (c * u[i]) * u[j]
            return v
    else:
        RD = ca.mtimes(rot, ca.DM(D))

        def entry(i, j):
            return RD[i, 0] * rot[j, 0] + RD[i, 1] * rot[j, 1] + RD[i, 2] * rot[j, 2]
    e = {}
    for i in range(3):
        for j in range(i, 3):
            e[i, j] = e[j, i] = entry(i, j)
    return ca.vertcat(*[ca.horzcat(*[e[i, j] for j in range(3)]) for i in range(3)])


def inv3_sym(a):
    """Inverse of a symmetric 3x3 matrix by its adjugate (6 cofactors, one division)."""
    c00 = a[1, 1] * a[2, 2] - a[1, 2] * a[1, 2]
    c01 = a[0, 2] * a[1, 2] - a[0, 1] * a[2, 2]
    c02 = a[0, 1] * a[1, 2] - a[0, 2] * a[1, 1]
    c11 = a[0, 0] * a[2, 2] - a[0, 2] * a[0, 2]
    c12 = a[0, 1] * a[0, 2] - a[0, 0] * a[1, 2]
    c22 = a[0, 0] * a[1, 1] - a[0, 1] * a[0, 1]
    inv_det = 1 / (a[0, 0] * c00 + a[0, 1] * c01 + a[0, 2] * c02)
    return inv_det * ca.vertcat(
        ca.horzcat(c00, c01, c02), ca.horzcat(c01, c11, c12), ca.horzcat(c02, c12, c22)
    )


def _motion(kind, rotation, translation):
    """A joint column: the part of the joint's rotation (about its axis) plus the part of its
    translation (along it), as `kind` (symgen.joints) says; each built only when present,
    so a revolute or prismatic joint gives exactly its one term."""
    parts = ([rotation()] if kind.rotates else []) + ([translation()] if kind.translates else [])
    if not parts:
        raise ValueError(f"joint kind {kind.name!r} neither rotates nor translates")
    return parts[0] if len(parts) == 1 else parts[0] + parts[1]


@dataclass
class Expressions:
    """The SX expressions of the model (for builders that need more than the Functions)."""

    quat: ca.SX
    theta: ca.SX
    values: dict
    trig: ca.SX | None = None   # the `trig` input (expressions(robot, trig_input=True)), else None


def trig_columns(robot: Robot) -> list[int]:
    """The joint columns whose cosine and sine the `trig` input carries: those of the links
    that rotate by their column's coordinate itself (an independent joint, or a mimic joint
    with multiplier 1 and offset 0); a mimic joint at multiplier * theta + offset keeps its
    own cos and sin in the expression code."""
    cols = set()
    for i, link in enumerate(robot.links):
        col, mult, off = robot.tree.coord[i]
        if link.kind.rotates and (mult is None or (mult == 1.0 and off == 0.0)):
            cols.add(col)
    return sorted(cols)


def expressions(robot: Robot, trig_input: bool = False) -> Expressions:
    """The model's SX expressions on the robot's kinematic tree (symgen.robot: links in
    parent-before-child order, mimic links sharing their master's column, k end effectors).
    For a serial chain without mimic joints the graph is the serial one, node for node.

    trig_input=True (the generated C): a third input `trig` (2n) carries cos theta_j, sin
    theta_j at trig[2 j], trig[2 j + 1] for the trig_columns, which the generated glue
    computes with the runtime's symgen_sincos (one range reduction per joint, instead of a
    libm sin and a libm cos); the expressions then call no sin or cos for those joints. The
    values are the same functions of (quat, theta)."""
    check_robot(robot)   # a Robot made or changed in Python: the file's checks (TypeError, RobotError)
    n = robot.n
    tree = robot.tree
    L = len(robot.links)
    quat = ca.SX.sym("quat", 4)
    theta = ca.SX.sym("theta", n)
    trig = ca.SX.sym("trig", 2 * n) if trig_input else None
    from_trig = set(trig_columns(robot)) if trig_input else set()
    m = [l.body.mass for l in robot.links]
    M = robot.total_mass
    kinds = [l.kind for l in robot.links]   # per link (a mimic link moves as its own kind)

    def coord(i):
        """Link i's joint coordinate: theta[col] or multiplier * theta[master col] + offset."""
        col, mult, off = tree.coord[i]
        if mult is None:
            return theta[col]
        q = theta[col] if mult == 1.0 else mult * theta[col]
        return q + off if off != 0.0 else q

    # Kinematics with the base CoM at the origin; shifted to the system CoM frame below.
    R0 = quat_to_rot(quat)
    p_rel, k_list, r_rel, A_list = [], [], [], []
    for i, link in enumerate(robot.links):
        par = tree.parents[i]
        if par == BASE:
            A_par = R0
            p = ca.mtimes(R0, ca.DM(tree.attach[i]))
        else:
            A_par = A_list[par]
            p = r_rel[par] + ca.mtimes(A_par, ca.DM(tree.attach[i]))
        q_i = coord(i)
        pre = ca.mtimes(A_par, ca.DM(exact(link.rotation)))
        k = ca.mtimes(pre, ca.DM(exact(link.axis)))
        if kinds[i].rotates:
            col = tree.coord[i][0]
            plain = tree.coord[i][1] is None or (tree.coord[i][1] == 1.0 and tree.coord[i][2] == 0.0)
            c_i, s_i = (trig[2 * col], trig[2 * col + 1]) if col in from_trig and plain else (ca.cos(q_i), ca.sin(q_i))
            A = ca.mtimes(pre, axis_rot(link.axis, c_i, s_i))
        else:
            A = pre
        r = p + k * q_i if kinds[i].translates else p
        r = r + ca.mtimes(A, ca.DM(link.a))
        p_rel.append(p)
        k_list.append(k)
        r_rel.append(r)
        A_list.append(A)
    ees = robot.end_effector_frames
    pe_rel, Re = [], []
    for e in ees:
        if e.link == BASE:
            pe_rel.append(ca.mtimes(R0, ca.DM(e.offset)))
            Re.append(ca.mtimes(R0, ca.DM(exact(e.rotation))))
        else:
            pe_rel.append(r_rel[e.link] + ca.mtimes(A_list[e.link], ca.DM(e.offset)))
            Re.append(ca.mtimes(A_list[e.link], ca.DM(exact(e.rotation))))

    # Centre-of-mass condition: r_g = (m0 r0 + sum m_i r_i) / M = 0.
    inv_M = 1.0 / M   # a constant: products, not divisions, in the code
    r0 = -sum(m[i] * r_rel[i] for i in range(L)) * inv_M
    p_j = [r0 + x for x in p_rel]
    r_b = [r0 + x for x in r_rel]
    p_e = [r0 + x for x in pe_rel]

    # Per-link Jacobians J_Ti (CoM translation) and J_Ri (rotation), eq. (2). A column
    # gathers the joints of that column (an independent joint and the mimic joints that
    # follow it, each times its multiplier) that move the body.
    zero3 = ca.SX.zeros(3, 1)
    cols_links = [[] for _ in range(n)]   # column -> the links whose coordinate it drives
    for i in range(L):
        cols_links[tree.coord[i][0]].append(i)

    def col_T(j, point):
        """Velocity of `point` (on a link outboard of joint j) per unit rate of joint j."""
        return _motion(kinds[j], lambda: ca.cross(k_list[j], point - p_j[j]), lambda: k_list[j])

    def col_R(j):
        return k_list[j] if kinds[j].rotates else zero3

    def column(c, moved, per_link):
        """Column c: sum over its links j in `moved` of multiplier_j * per_link(j)."""
        terms = []
        for j in cols_links[c]:
            if j in moved:
                mult = tree.coord[j][1]
                t = per_link(j)
                terms.append(t if mult is None or mult == 1.0 else mult * t)
        if not terms:
            return zero3
        return terms[0] if len(terms) == 1 else sum(terms[1:], terms[0])

    J_T = [ca.horzcat(*[column(c, tree.ancestors[i], lambda j: col_T(j, r_b[i])) for c in range(n)])
           for i in range(L)]
    J_R = [ca.horzcat(*[column(c, tree.ancestors[i], col_R) for c in range(n)]) for i in range(L)]
    J_m_blocks = []
    for e, pe in zip(ees, p_e):
        moved = tree.chain(e.link)
        J_m_blocks.append(ca.horzcat(*[column(c, moved, lambda j: col_T(j, pe)) for c in range(n)]))
        J_m_blocks.append(ca.horzcat(*[column(c, moved, col_R) for c in range(n)]))
    J_m = ca.vertcat(*J_m_blocks)

    # The paper's per-link form of eq. (2): H_w and H_wphi about the base CoM (exported as
    # Functions of their own; O(n^2) terms, evaluated only where asked for).
    I0 = rotated_inertia(R0, robot.base.inertia)
    I_w = [rotated_inertia(A_list[i], l.body.inertia) for i, l in enumerate(robot.links)]
    r_0i = [r_b[i] - r0 for i in range(L)]
    H_w = I0 + sum(I_w[i] + m[i] * ca.mtimes(skew(r_0i[i]).T, skew(r_0i[i])) for i in range(L))
    H_wphi = sum(ca.mtimes(I_w[i], J_R[i]) + m[i] * ca.mtimes(skew(r_0i[i]), J_T[i]) for i in range(L))

    # J_Tw, H_s and H from composite bodies, from the tips inwards (O(L)): for the subtree
    # outboard of joint j (link j and its descendants), its mass M_j, first moment
    # c_j = sum m_i r_i and inertia about the origin (the system CoM) I_j. Then
    #   J_Tw[:, j] = k_j x (c_j - M_j p_j)            (prismatic: M_j k_j)
    #   H[:, j]    = I_j k_j - c_j x (k_j x p_j)      (prismatic: c_j x k_j)
    # (the angular momentum about the system CoM of joint j's motion with the base held,
    # which equals H_wphi - ~r_0g J_Tw of eq. (4)), and H_s is the inertia of the whole
    # system about its CoM (= M ~r_0g ~r_0g + H_w). A mimic link's column adds to its
    # master's, times its multiplier. tests/model/test_model_numpy.py checks both forms
    # against the independent reference.
    def inertia_about_origin(rot, inertia, mass, r):
        """rot inertia rot^T + mass (|r|^2 E - r r^T), symmetric (the upper entries built)."""
        J = rotated_inertia(rot, inertia)
        rr = ca.dot(r, r)
        e = {}
        for i in range(3):
            for j in range(i, 3):
                e[i, j] = e[j, i] = J[i, j] + mass * ((rr - r[i] * r[i]) if i == j else -(r[i] * r[j]))
        return ca.vertcat(*[ca.horzcat(*[e[i, j] for j in range(3)]) for i in range(3)])

    def children_sum(parent, sub):
        """The sums (M, c, I) of the subtrees of `parent`'s children (zeros for a leaf); for
        one child exactly its sums."""
        acc = None
        for ch in tree.children[parent]:
            acc = sub[ch] if acc is None else tuple(x + y for x, y in zip(acc, sub[ch]))
        return acc if acc is not None else (0.0, ca.SX.zeros(3, 1), ca.SX.zeros(3, 3))

    sub = [None] * L
    T_link, H_link = [None] * L, [None] * L
    for j in range(L - 1, -1, -1):
        link = robot.links[j]
        M_j, c_j, I_j = children_sum(j, sub)
        M_j = M_j + m[j]
        c_j = c_j + m[j] * r_b[j]
        I_j = I_j + inertia_about_origin(A_list[j], link.body.inertia, m[j], r_b[j])
        sub[j] = (M_j, c_j, I_j)
        k = k_list[j]
        T_link[j] = _motion(kinds[j], lambda: ca.cross(k, c_j - M_j * p_j[j]), lambda: M_j * k)
        H_link[j] = _motion(kinds[j], lambda: ca.mtimes(I_j, k) - ca.cross(c_j, ca.cross(k, p_j[j])),
                            lambda: ca.cross(c_j, k))
    everything = set(range(L))
    J_Tw = ca.horzcat(*[column(c, everything, lambda j: T_link[j]) for c in range(n)])
    H = ca.horzcat(*[column(c, everything, lambda j: H_link[j]) for c in range(n)])
    I_all = children_sum(BASE, sub)[2]
    H_s = I_all + inertia_about_origin(R0, robot.base.inertia, robot.base.mass, r0)
    S = skew(-r0)  # ~r_0g, r_g = 0
    Hs_inv_H = ca.mtimes(inv3_sym(H_s), H)
    J_lm_w = -Hs_inv_H                         # eq. (6)
    J_lm_v = -(J_Tw * inv_M + ca.mtimes(S, Hs_inv_H))
    J_b_blocks = []
    for pe in p_e:
        p_0e = pe - r0
        J_b_blocks.append(ca.vertcat(ca.horzcat(ca.DM.eye(3), -skew(p_0e)), ca.horzcat(ca.DM.zeros(3, 3), ca.DM.eye(3))))
    J_b = ca.vertcat(*J_b_blocks)

    # J_g = J_m + J_b [J_lm_v; J_lm_w] (eq. (7)) with eq. (6) substituted. With the origin at
    # the system CoM, v_e = J_m_v qdot + v_0 + w_0 x (p_e - r_0) and v_0 = w_0 x r_0 -
    # J_Tw qdot / M, so the linear rows are J_m_v - J_Tw / M + ~p_e Hs^-1 H (r_0 cancels),
    # and in column j the two products with k_j merge into one:
    #   k_j x ((p_e - p_j) - (c_j - M_j p_j) / M)   (prismatic: (1 - M_j / M) k_j)
    # (p_e - p_j, and the 1, only for the joints that move the end effector). The angular rows
    # are J_m_w + J_lm_w.
    def col_gv(j, pe, moves):
        M_j, c_j, _ = sub[j]
        k = k_list[j]
        lever = (pe - p_j[j]) - (c_j - M_j * p_j[j]) * inv_M if moves else -(c_j - M_j * p_j[j]) * inv_M
        return _motion(kinds[j], lambda: ca.cross(k, lever), lambda: ((1.0 if moves else 0.0) - M_j * inv_M) * k)

    J_g_blocks = []
    for e, (ee, pe) in enumerate(zip(ees, p_e)):
        moved = tree.chain(ee.link)
        J_v = ca.horzcat(*[column(c, everything, lambda j: col_gv(j, pe, j in moved)) for c in range(n)])
        J_g_blocks.append(J_v + ca.mtimes(skew(pe), Hs_inv_H))
        J_g_blocks.append(J_m_blocks[2 * e + 1] + J_lm_w)
    J_g = ca.vertcat(*J_g_blocks)
    k_ee = len(p_e)
    G_v = ca.vertcat(H, *[J_g[6 * e: 6 * e + 3, :] for e in range(k_ee)])
    G_w = ca.vertcat(H, *[J_g[6 * e + 3: 6 * e + 6, :] for e in range(k_ee)])

    values = dict(
        r_0=r0, R_0=R0, p=ca.horzcat(*p_j), k=ca.horzcat(*k_list), r=ca.horzcat(*r_b),
        p_e=ca.horzcat(*p_e), R_e=ca.horzcat(*Re), Jb=J_b, Jm=J_m, JTw=J_Tw, Hw=H_w, Hwphi=H_wphi,
        Hs=H_s, H=H, Jlm_v=J_lm_v, Jlm_w=J_lm_w, Jg=J_g, Gv=G_v, Gw=G_w,
    )
    return Expressions(quat, theta, values, trig)


FK_OUTPUTS = ["r_0", "R_0", "p", "k", "r", "p_e", "R_e"]
MATRIX_FUNCTIONS = ["Jb", "Jm", "JTw", "Hw", "Hwphi", "Hs", "H", "Jlm_v", "Jlm_w", "Jg", "Gv", "Gw"]
# Everything one planner step needs, in one function so the expression graph is shared.
STEP_OUTPUTS = ["Hs", "H", "Jg", "Jlm_w", "p_e", "R_e", "r_0"]
# Function name -> its outputs: fk, the matrices (one output each, named as the function), step.
FUNCTION_OUTPUTS = {"fk": FK_OUTPUTS, **{name: [name] for name in MATRIX_FUNCTIONS}, "step": STEP_OUTPUTS}


def function(ex: Expressions, name: str, outputs: list[str], symbol: str | None = None) -> ca.Function:
    """The casadi Function `symbol` (default `name`) of (quat, theta) -> the dense `outputs`
    (of (quat, theta, trig) for expressions built with trig_input=True).

    Built with CasADi's common-subexpression elimination (`cse`, SXFunction option since
    3.6): the expressions are written for reading, so the same subexpression is often built
    twice (the w*w of R_0 in every diagonal entry, the inertia rotations of eq. (2) and of
    the composite bodies, ...); cse merges nodes that compute the same operation on the
    same operands, which changes no value (measured: step 2053 -> 1998 instructions, fk
    545 -> 507, outputs bit-identical at 2000 random states)."""
    ins, names = [ex.quat, ex.theta], list(INPUTS)
    if ex.trig is not None:
        ins, names = ins + [ex.trig], names + ["trig"]
    return ca.Function(symbol or name, ins, [ca.densify(ex.values[o]) for o in outputs], names, outputs,
                       {"cse": True})


_BUILD_LOCK = threading.RLock()   # Model.__getattr__: one build of a Function at a time


class Model:
    """casadi Functions of one robot: fk, Hs, H, Jg, Gv, Gw, Jlm_v, Jlm_w, Jb, Jm, JTw, Hw,
    Hwphi and `step` (all planner inputs in one call). Every Function takes `quat`, `theta`."""

    def __init__(self, robot: Robot):
        self.robot = robot
        self.expr = expressions(robot)

    def __getattr__(self, name: str):
        """A Function is built on first use (then kept: threads that ask at once get the one
        Function): a planner run needs fk and step of the 14, and building them all took
        1.0 s of a plan's start at n = 32."""
        if name in FUNCTION_OUTPUTS and "expr" in self.__dict__:
            with _BUILD_LOCK:
                if name not in self.__dict__:
                    self.__dict__[name] = function(self.expr, name, FUNCTION_OUTPUTS[name])
            return self.__dict__[name]
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(FUNCTION_OUTPUTS))

    def __reduce__(self):
        # pickled as its robot, built again where it is unpickled (CasADi's SX expressions do
        # not pickle): a Scenario, which holds its Model, goes to a worker process or Dask
        return (Model, (self.robot,))

    @property
    def functions(self) -> dict[str, ca.Function]:
        return {name: getattr(self, name) for name in FUNCTION_OUTPUTS}


def build(robot: Robot) -> Model:
    return Model(robot)
