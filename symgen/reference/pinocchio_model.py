"""Pinocchio (numeric, `pin` 4.x) reference of the free-floating model.

The robot is rebuilt from the Robot data with Pinocchio's own joint models: a free-flyer
root whose joint frame is the base CoM with orientation A_0 (the base inertia has its CoM
at the joint origin), then for each link (a tree: each joint's parent is its parent link's
joint) a joint placed in its parent joint frame by SE3(C_i, offset) (offset = c_i, the
attachment, after the parent's CoM a_P; serial: b_0 for joint 1, a_{i-1} + b_{i-1} after),
revolute or prismatic about the link's `axis` (aligned RX/RY/RZ, PX/PY/PZ when the axis is
exactly +x, +y or +z, else the Unaligned joint), a body Inertia(m_i, a_i, I_i) appended to
it, and an operational frame per end effector at SE3(C_e, a_L + d_e) on its link's joint
("ee" for one end effector, "ee1".."eek" for several). Every link keeps a joint of its
own; mimic joints enter through the robot's constant map q = G theta + offset (the
Jacobians times G), not through Pinocchio's mimic support (which
`symgen.reference.pinocchio_urdf` exercises on real URDFs).

Nothing here shares code with symgen.model: the paper's quantities are obtained from
Pinocchio's centroidal momentum map Ag (6 x nv, [P; L about the system CoM], world axes)
and frame Jacobian.

- Free-flyer velocity is [R^T v_origin; R^T w]; its position part of q is the world position
  of the base frame origin (= the base CoM here) and its quaternion is stored x y z w.
- With the world-frame base CoM velocity [v0; w0] = v_b, v_ff = T v_b,
  T = [[R^T, R^T [R c]x], [0, R^T]] (c = base CoM in the base frame, 0 here), and
  Aw = Ag[:, :6] T = [[A11, A12], [A21, A22]]: P = 0 eliminates v0 and
  H_s = A22 - A21 A11^-1 A12, H = Ag[3:, 6:] - A21 A11^-1 Ag[:3, 6:].
- J_g = J[:, 6:] - J[:, :6] Ag[:, :6]^-1 Ag[:, 6:] with the EE frame Jacobian in
  LOCAL_WORLD_ALIGNED (independent of the base velocity parametrisation), and
  [J_lm_v; J_lm_w] = -T^-1 Ag[:, :6]^-1 Ag[:, 6:].
- H_s is also the angular block of the centroidal composite inertia (`pin.ccrba`, data.Ig).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..robot import Robot

EE_FRAME = "ee"
_BASE_COM = np.zeros(3)  # base CoM in the base (free-flyer joint) frame


def _skew(v) -> np.ndarray:
    x, y, z = v
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


# Pinocchio's joint models per joint kind (by name): aligned with x, y, z, and unaligned.
_JOINT_MODELS = {
    "revolute": ((pin.JointModelRX, pin.JointModelRY, pin.JointModelRZ), pin.JointModelRevoluteUnaligned),
    "prismatic": ((pin.JointModelPX, pin.JointModelPY, pin.JointModelPZ), pin.JointModelPrismaticUnaligned),
}


def _joint_model(joint: str, axis: np.ndarray):
    if joint not in _JOINT_MODELS:
        raise ValueError(f"Pinocchio reference: no joint model for joint kind {joint!r}")
    aligned, unaligned = _JOINT_MODELS[joint]
    for k in range(3):
        if np.array_equal(axis, np.eye(3)[k]):
            return aligned[k]()
    return unaligned(np.asarray(axis, dtype=float))


def build_pinocchio_model(robot: Robot) -> tuple[pin.Model, list[int]]:
    """The Pinocchio model of `robot` (zero gravity) and the ids of its end-effector frames."""
    model = pin.Model()
    model.name = robot.name or "robot"
    model.gravity = pin.Motion.Zero()
    base = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "base_free")
    model.appendBodyToJoint(base, pin.Inertia(robot.base.mass, _BASE_COM, np.array(robot.base.inertia)),
                            pin.SE3.Identity())
    jid_of = {-1: base}
    for i, link in enumerate(robot.links):
        par = robot.tree.parents[i]
        offset = np.asarray(robot.tree.attach[i], dtype=float)
        if par >= 0:
            offset = np.asarray(robot.links[par].a, dtype=float) + offset
        jid = model.addJoint(jid_of[par], _joint_model(link.joint, link.axis),
                             pin.SE3(np.array(link.rotation), offset), f"joint{i + 1}")
        model.appendBodyToJoint(jid, pin.Inertia(link.body.mass, np.array(link.a, dtype=float),
                                                 np.array(link.body.inertia)), pin.SE3.Identity())
        model.lowerPositionLimit[model.idx_qs[jid]] = link.limits[0]
        model.upperPositionLimit[model.idx_qs[jid]] = link.limits[1]
        jid_of[i] = jid
    ees = robot.end_effector_frames
    fids = []
    for j, e in enumerate(ees):
        lever = (np.asarray(robot.links[e.link].a, dtype=float) if e.link >= 0 else _BASE_COM) + e.offset
        name = EE_FRAME if len(ees) == 1 else f"{EE_FRAME}{j + 1}"
        fids.append(model.addFrame(pin.Frame(name, jid_of[e.link], pin.SE3(np.array(e.rotation), lever),
                                             pin.FrameType.OP_FRAME)))
    return model, fids


def _mimic_map(robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    """(G, offset): every link's coordinate q = G theta + offset."""
    cols = [i for i, l in enumerate(robot.links) if l.mimic is None]
    G = np.zeros((len(robot.links), len(cols)))
    off = np.zeros(len(robot.links))
    for i, l in enumerate(robot.links):
        if l.mimic is None:
            G[i, cols.index(i)] = 1.0
        else:
            G[i, cols.index(l.mimic.master)] = l.mimic.multiplier
            off[i] = l.mimic.offset
    return G, off


@dataclass
class PinocchioState:
    """Everything the reference computes at one (quat, theta), inertial frame at the system CoM."""

    q: np.ndarray        # Pinocchio configuration (free-flyer xyz, quaternion x y z w, theta)
    com: np.ndarray      # system CoM from pin.centerOfMass (0 up to round-off)
    r_0: np.ndarray      # base CoM
    R_0: np.ndarray      # base attitude
    r: np.ndarray        # 3 x L link CoMs
    p_e: np.ndarray
    R_e: np.ndarray
    Hs: np.ndarray       # 3 x 3, from the centroidal map
    Hs_ccrba: np.ndarray  # 3 x 3, angular block of data.Ig (pin.ccrba)
    H: np.ndarray        # 3 x n
    Jg: np.ndarray       # 6k x n
    Jlm_v: np.ndarray    # 3 x n, base CoM velocity per joint rate (zero momentum)
    Jlm_w: np.ndarray    # 3 x n, base angular velocity per joint rate


class PinocchioReference:
    """Pinocchio model of one robot; `evaluate(quat, theta)` gives a PinocchioState.

    The model comes from the Robot (`build_pinocchio_model`) or is given: `model`,
    `ee_frames` (frame ids, row-block order), `bodies` (joint ids whose body CoMs are `r`),
    `q_of_theta` (theta -> the joint part of Pinocchio's q) and `G` (the joint part of
    Pinocchio's velocity per unit theta_dot), as `symgen.reference.pinocchio_urdf` does
    for a model Pinocchio parsed from a URDF."""

    def __init__(self, robot: Robot, model: pin.Model | None = None, ee_frames=None, bodies=None,
                 q_of_theta=None, G=None):
        self.robot = robot
        self.n = robot.n
        if model is None:
            model, ee_frames = build_pinocchio_model(robot)
            bodies = list(range(2, 2 + len(robot.links)))
            G, off = _mimic_map(robot)
            q_of_theta = lambda th: G @ th + off  # noqa: E731
        self.model, self.ee_frames = model, list(ee_frames)
        self.ee_frame = self.ee_frames[0]
        self.bodies, self.q_of_theta, self.G = list(bodies), q_of_theta, np.asarray(G, dtype=float)
        self.data = self.model.createData()

    def configuration(self, quat, theta) -> np.ndarray:
        """q with the base attitude `quat` (w x y z, normalised here), joint coordinates
        `theta` and the free-flyer position chosen so that the system CoM is at the origin."""
        w = np.asarray(quat, dtype=float)
        w = w / np.linalg.norm(w)
        q = np.concatenate([np.zeros(3), w[1:4], w[:1], self.q_of_theta(np.asarray(theta, dtype=float))])
        com = pin.centerOfMass(self.model, self.data, q)
        q[:3] = -com  # a base translation moves every body alike
        return q

    def evaluate(self, quat, theta) -> PinocchioState:
        model, data = self.model, self.data
        q = self.configuration(quat, theta)
        com = pin.centerOfMass(self.model, self.data, q).copy()
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        base = data.oMi[1]
        R0 = base.rotation.copy()
        r_0 = base.act(_BASE_COM)
        r = np.column_stack([data.oMi[j].act(model.inertias[j].lever) for j in self.bodies])
        ees = [data.oMf[f] for f in self.ee_frames]

        Ag = pin.computeCentroidalMap(model, data, q).copy()
        Agq = Ag[:, 6:] @ self.G                            # per unit theta_dot
        T = np.zeros((6, 6))
        T[:3, :3] = R0.T
        T[:3, 3:] = R0.T @ _skew(R0 @ _BASE_COM)
        T[3:, 3:] = R0.T
        Aw = Ag[:, :6] @ T
        A11, A12, A21, A22 = Aw[:3, :3], Aw[:3, 3:], Aw[3:, :3], Aw[3:, 3:]
        Hs = A22 - A21 @ np.linalg.solve(A11, A12)
        H = Agq[3:] - A21 @ np.linalg.solve(A11, Agq[:3])

        base_map = -np.linalg.solve(Ag[:, :6], Agq)          # v_ff = base_map qdot when P = L = 0
        Jg = np.vstack([J[:, 6:] @ self.G + J[:, :6] @ base_map
                        for J in (pin.computeFrameJacobian(model, data, q, f, pin.LOCAL_WORLD_ALIGNED)
                                  for f in self.ee_frames)])
        Jlm = np.linalg.solve(T, base_map)                  # [v0; w0] in the world frame

        pin.ccrba(model, data, q, np.zeros(model.nv))
        Hs_ccrba = np.array(data.Ig.inertia)
        if len(ees) == 1:
            p_e, R_e = ees[0].translation.copy(), ees[0].rotation.copy()
        else:
            p_e = np.column_stack([e.translation for e in ees])
            R_e = np.hstack([e.rotation for e in ees])
        return PinocchioState(q, com, r_0, R0, r, p_e, R_e, Hs, Hs_ccrba, H, Jg, Jlm[:3], Jlm[3:])

    # Convenience accessors, one quantity each.
    def Hs(self, quat, theta) -> np.ndarray:
        return self.evaluate(quat, theta).Hs

    def H(self, quat, theta) -> np.ndarray:
        return self.evaluate(quat, theta).H

    def Jg(self, quat, theta) -> np.ndarray:
        return self.evaluate(quat, theta).Jg

    def ee_pose(self, quat, theta) -> tuple[np.ndarray, np.ndarray]:
        s = self.evaluate(quat, theta)
        return s.p_e, s.R_e

    def base_com(self, quat, theta) -> np.ndarray:
        return self.evaluate(quat, theta).r_0
