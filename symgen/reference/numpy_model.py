"""An independent numpy reference of the free-floating model (equations (1)-(7)).

Written from the equations, not from symgen/model.py, and deliberately formulated
differently where that is natural, so that comparing the two is a real cross-check:

- Poses: an explicit loop over 4x4 homogeneous transforms (joint frame -> joint motion ->
  CoM -> next joint), joint rotations from unit quaternions (not Rodrigues' formula).
- The base position from the CoM condition sum_i m_i r_i = 0 (inertial origin at the
  system CoM), applied by translating every pose.
- J_Ti, J_Ri and J_m column by column from the motion each joint alone imposes on the
  bodies outboard of it (a rotation about the line (p_j, k_j), or a slide along k_j).
- H_w from the parallel-axis theorem |d|^2 E - d d^T about the base CoM, H_wphi with
  explicit cross products.
- H_s and H from the composite-body view: the locked system's inertia about the system
  CoM, and the angular momentum about the system CoM per unit joint rate (the base
  translation that keeps P = 0 contributes nothing there because sum m_i r_i = 0).
- J_lm_v, J_lm_w by assembling the 6x6 momentum equations (2) from body-level sums
  (P = sum m_i v_i, L_0 = sum I_i w_i + m_i (r_i - r_0) x v_i with
  v_i = v_0 + w_0 x (r_i - r_0) + J_Ti qdot, w_i = w_0 + J_Ri qdot) and solving them with
  numpy.linalg.solve, not the closed form (6).
- J_g from the end-effector velocity of the moving base plus the arm, J_b and J_m.

Conventions (as in symgen/robot.py), on a kinematic tree: link i hangs from its parent P
(the base or an earlier link) at the attachment c_i (parent CoM -> joint, parent frame);
A_i = A_P C_i R(axis_i, q_i) for a revolute joint, A_i = A_P C_i for a prismatic one;
k_i = A_P C_i axis_i; p_i = r_P + A_P c_i; r_i = p_i + A_i a_i (prismatic: + k_i q_i);
end effector e on link L: p_e = r_L + A_L d_e, R_e = A_L C_e. q_i = theta of the link's own
column, or multiplier * theta_master + offset for a mimic link. The reference works with
every link's coordinate as a variable of its own ("full" coordinates) and maps to the
independent joints at the end with the constant matrix dq_full/dtheta (a mimic link's
column is its master's times its multiplier). Quaternions are w x y z and are normalised here.
Several end effectors: p_e 3 x k, R_e 3 x 3k, J_g and J_m 6k x n with row blocks
[v_1; w_1; v_2; w_2; ...], J_b 6k x 6, G_v = [H; v_1; ...; v_k], G_w = [H; w_1; ...; w_k].

`kinematics` also accepts a base rotation matrix and complex-valued theta (everything in it
is analytic), which lets tests differentiate poses by the complex-step method.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

KEYS = ["r_0", "R_0", "p", "k", "r", "p_e", "R_e", "Jb", "Jm", "JTw", "Hw", "Hwphi",
        "Hs", "H", "Jlm_v", "Jlm_w", "Jg", "Gv", "Gw"]


# --------------------------------------------------------------------------- small helpers


def _quat_mul(a, b):
    """Hamilton product of quaternions w x y z."""
    aw, av = a[0], np.asarray(a[1:])
    bw, bv = b[0], np.asarray(b[1:])
    return np.concatenate([[aw * bw - av @ bv], aw * bv + bw * av + np.cross(av, bv)])


def quat_matrix(q) -> np.ndarray:
    """Rotation matrix of q (normalised) built by rotating the basis vectors: R e_j = q e_j q*."""
    q = np.asarray(q, dtype=float)
    q = q / np.sqrt(q @ q)
    qc = q * np.array([1.0, -1.0, -1.0, -1.0])
    cols = [_quat_mul(_quat_mul(q, np.concatenate([[0.0], e])), qc)[1:] for e in np.eye(3)]
    return np.column_stack(cols)


def axis_quat_matrix(axis, angle) -> np.ndarray:
    """Rotation by `angle` about the unit `axis` via its quaternion (works for complex angle)."""
    w = np.cos(angle / 2)
    x, y, z = np.sin(angle / 2) * np.asarray(axis, dtype=float)
    return np.array([
        [w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z],
    ])


def _homog(rot=None, trans=None, dtype=float) -> np.ndarray:
    t = np.eye(4, dtype=dtype)
    if rot is not None:
        t[:3, :3] = rot
    if trans is not None:
        t[:3, 3] = trans
    return t


def _cross_matrix(v) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _parallel_axis(m: float, d: np.ndarray) -> np.ndarray:
    """Inertia of a point mass m at offset d about the origin: m (|d|^2 E - d d^T)."""
    return m * ((d @ d) * np.eye(3) - np.outer(d, d))


# --------------------------------------------------------------------------- joint kinds


@dataclass(frozen=True)
class _JointMotion:
    """What one joint kind does, written here from its definition (not from symgen.joints):
    its motion as a 4x4 transform in the joint frame, and the velocity of a point / the
    angular velocity per unit joint rate, for the joint at p with world axis k."""

    motion: Callable
    point_velocity: Callable
    angular_velocity: Callable


_JOINT_MOTIONS = {
    "revolute": _JointMotion(
        motion=lambda axis, q, dt: _homog(rot=axis_quat_matrix(axis, q), dtype=dt),
        point_velocity=lambda k, p, point: np.cross(k, point - p),
        angular_velocity=lambda k: k),
    "prismatic": _JointMotion(
        motion=lambda axis, q, dt: _homog(trans=axis * q, dtype=dt),
        point_velocity=lambda k, p, point: k,
        angular_velocity=lambda k: np.zeros(3)),
}


def _kind(link) -> _JointMotion:
    try:
        return _JOINT_MOTIONS[link.joint]
    except KeyError:
        raise ValueError(f"numpy reference: no kinematics for joint kind {link.joint!r}") from None


# --------------------------------------------------------------------------- kinematics


def _tree(robot):
    """Parents, attachments and the coordinate map from the Robot's link data, resolved here
    (parent None = the previous link, attach None = the parent's b, or b0 for the base)."""
    parents, attach = [], []
    for i, link in enumerate(robot.links):
        par = (i - 1 if link.parent is None else link.parent)
        parents.append(par)
        if link.attach is not None:
            attach.append(np.asarray(link.attach, dtype=float))
        else:
            attach.append(np.asarray(robot.b0 if par < 0 else robot.links[par].b, dtype=float))
    G, offset = robot.mimic_map()   # dq_full / dtheta
    return parents, attach, G, offset


def _effectors(robot):
    """(link, offset, rotation) per end effector: the robot's list, else every leaf link at
    its b with rotation ee_rotation."""
    if robot.effectors:
        return [(e.link, np.asarray(e.offset), np.asarray(e.rotation)) for e in robot.effectors]
    parents = _tree(robot)[0]
    return [(i, np.asarray(l.b), np.asarray(robot.ee_rotation)) for i, l in enumerate(robot.links) if i not in parents]


def kinematics(robot, R0, theta) -> dict:
    """Poses in the inertial frame with its origin at the system CoM.

    Returns r_0, R_0, p (3xL joint positions), k (3xL joint axes), r (3xL link CoMs),
    A (list of L link rotations), p_e (3xk), R_e (3x3k), L the number of links. theta (n,
    the independent joints) may be complex (complex-step derivatives).
    """
    theta = np.asarray(theta)
    dt = np.result_type(theta.dtype, np.asarray(R0).dtype, float)
    parents, attach, G, off = _tree(robot)
    q_full = G @ theta + off
    L = len(robot.links)
    # Start with the base CoM at the origin; the shift to the system CoM comes last.
    T_base = _homog(np.asarray(R0), dtype=dt)         # base CoM frame
    p, k, r, A, T_com = [], [], [], [], []
    for i, link in enumerate(robot.links):
        T_par = T_base if parents[i] < 0 else T_com[parents[i]]
        T = T_par @ _homog(trans=attach[i], dtype=dt)  # joint position, parent orientation
        Tj = T @ _homog(rot=link.rotation, dtype=dt)   # joint frame: orientation A_P C_i
        p.append(Tj[:3, 3].copy())
        k.append(Tj[:3, :3] @ link.axis)
        Tm = _kind(link).motion(link.axis, q_full[i], dt)
        Tl = Tj @ Tm                                   # link frame at the joint, orientation A_i
        Tc = Tl @ _homog(trans=link.a, dtype=dt)       # link CoM
        T_com.append(Tc)
        r.append(Tc[:3, 3].copy())
        A.append(Tc[:3, :3].copy())
    pe, Re = [], []
    for link_i, d, C in _effectors(robot):
        Te = (T_base if link_i < 0 else T_com[link_i]) @ _homog(trans=d, dtype=dt) @ _homog(rot=C, dtype=dt)
        pe.append(Te[:3, 3])
        Re.append(Te[:3, :3])

    masses = robot.masses
    M = masses.sum()
    # sum_i m_i (r_i_rel + shift) = 0 with the base CoM r_0_rel = 0
    shift = -sum(masses[i + 1] * r[i] for i in range(L)) / M
    return dict(
        r_0=shift,
        R_0=np.asarray(R0, dtype=dt),
        p=np.column_stack([x + shift for x in p]),
        k=np.column_stack(k),
        r=np.column_stack([x + shift for x in r]),
        A=A,
        p_e=np.column_stack([x + shift for x in pe]),
        R_e=np.hstack(Re),
        parents=parents,
        G=G,
    )


def _moved_by(kin, j: int, link: int) -> bool:
    """Whether joint j (of link j) moves link `link` (-1 the base): j is on its path to the base."""
    while link >= 0:
        if link == j:
            return True
        link = kin["parents"][link]
    return False


def _point_jacobian(robot, kin, point, body: int) -> np.ndarray:
    """3xn: velocity of a point rigidly attached to link `body` (0-based, -1 the base) per
    unit rate of the independent joints."""
    L = len(robot.links)
    J = np.zeros((3, L))
    for j in range(L):
        if _moved_by(kin, j, body):
            J[:, j] = _kind(robot.links[j]).point_velocity(kin["k"][:, j], kin["p"][:, j], point)
    return J @ kin["G"]


def _rot_jacobian(robot, kin, body: int) -> np.ndarray:
    L = len(robot.links)
    J = np.zeros((3, L))
    for j in range(L):
        if _moved_by(kin, j, body):
            J[:, j] = _kind(robot.links[j]).angular_velocity(kin["k"][:, j])
    return J @ kin["G"]


# --------------------------------------------------------------------------- full model


def numpy_model(robot, quat, theta) -> dict:
    """Every quantity of symgen.model (keys in KEYS) at base attitude `quat` (w x y z) and
    joint coordinates `theta`, computed with numpy from the equations."""
    theta = np.asarray(theta, dtype=float).ravel()
    n = theta.size
    kin = kinematics(robot, quat_matrix(quat), theta)
    R0, r0 = kin["R_0"], kin["r_0"]
    L = len(robot.links)
    masses = robot.masses
    ees = _effectors(robot)

    # bodies 0..L: mass, world inertia about own CoM, CoM position, J_T, J_R
    I_world = [R0 @ robot.base.inertia @ R0.T] + [
        kin["A"][i] @ robot.links[i].body.inertia @ kin["A"][i].T for i in range(L)
    ]
    pos = [r0] + [kin["r"][:, i] for i in range(L)]
    JT = [np.zeros((3, n))] + [_point_jacobian(robot, kin, kin["r"][:, i], i) for i in range(L)]
    JR = [np.zeros((3, n))] + [_rot_jacobian(robot, kin, i) for i in range(L)]

    # eq. (1), per end effector
    Jm = np.vstack([np.vstack([_point_jacobian(robot, kin, kin["p_e"][:, e], link), _rot_jacobian(robot, kin, link)])
                    for e, (link, _, _) in enumerate(ees)])
    Jb = np.vstack([np.block([[np.eye(3), -_cross_matrix(kin["p_e"][:, e] - r0)], [np.zeros((3, 3)), np.eye(3)]])
                    for e in range(len(ees))])

    # eq. (2) terms, about the base CoM
    JTw = sum(masses[i] * JT[i] for i in range(L + 1))
    Hw = sum(I_world[i] + _parallel_axis(masses[i], pos[i] - r0) for i in range(L + 1))
    Hwphi = np.zeros((3, n))
    for i in range(1, L + 1):
        Hwphi += I_world[i] @ JR[i]
        Hwphi += masses[i] * np.cross(pos[i] - r0, JT[i], axisa=0, axisb=0, axisc=0)

    # eqs. (4)-(5), composite-body view about the system CoM (the origin)
    Hs = sum(I_world[i] + _parallel_axis(masses[i], pos[i]) for i in range(L + 1))
    H = np.zeros((3, n))
    for i in range(1, L + 1):
        H += I_world[i] @ JR[i] + masses[i] * np.cross(pos[i], JT[i], axisa=0, axisb=0, axisc=0)

    # eq. (2) assembled from body sums and solved for [v_0; w_0] per unit joint rate
    A_base = np.zeros((6, 6))   # momentum [P; L_0] per unit [v_0; w_0]
    A_arm = np.zeros((6, n))    # momentum [P; L_0] per unit qdot
    for i in range(L + 1):
        d = pos[i] - r0
        V_base = np.hstack([np.eye(3), -_cross_matrix(d)])   # v_i = v_0 + w_0 x d
        W_base = np.hstack([np.zeros((3, 3)), np.eye(3)])    # w_i = w_0
        A_base[0:3] += masses[i] * V_base
        A_base[3:6] += I_world[i] @ W_base + masses[i] * _cross_matrix(d) @ V_base
        A_arm[0:3] += masses[i] * JT[i]
        A_arm[3:6] += I_world[i] @ JR[i] + masses[i] * _cross_matrix(d) @ JT[i]
    base_rates = np.linalg.solve(A_base, -A_arm)
    Jlm_v, Jlm_w = base_rates[0:3], base_rates[3:6]

    # eq. (7), per end effector
    Jg = Jm + Jb @ base_rates
    k = len(ees)
    Gv = np.vstack([H] + [Jg[6 * e: 6 * e + 3] for e in range(k)])
    Gw = np.vstack([H] + [Jg[6 * e + 3: 6 * e + 6] for e in range(k)])
    pe = kin["p_e"][:, 0] if k == 1 else kin["p_e"]

    return dict(
        r_0=r0, R_0=R0, p=kin["p"], k=kin["k"], r=kin["r"], p_e=pe, R_e=kin["R_e"],
        Jb=Jb, Jm=Jm, JTw=JTw, Hw=Hw, Hwphi=Hwphi, Hs=Hs, H=H,
        Jlm_v=Jlm_v, Jlm_w=Jlm_w, Jg=Jg, Gv=Gv, Gw=Gw,
    )
