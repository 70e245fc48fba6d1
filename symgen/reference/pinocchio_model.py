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
Jacobians times G), not through Pinocchio's mimic support (which `PinocchioUrdfReference`
exercises on real URDFs).

`PinocchioUrdfReference` is the independent check of symgen's URDF import: the model is
Pinocchio's own parse of the file (`buildModelFromUrdf` with a free-flyer root and
`mimic=True`: Pinocchio's JointModelMimic, no velocity of its own), the end effectors are
its frames of the same link names, and the quantities come from its centroidal algorithms:
H_s = the angular block of the centroidal composite inertia (`ccrba`), H = the angular
rows of the centroidal map's joint columns (base held), J_g = J_joints + J_base B with
B = -Ag_base^-1 Ag_joints (zero momentum). Nothing of symgen's import is used but the joint
and link names (to line up the columns and the end effectors).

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
    """Pinocchio model of one robot; `evaluate(quat, theta)` gives a PinocchioState."""

    def __init__(self, robot: Robot):
        self.robot = robot
        self.n = robot.n
        self.model, self.ee_frames = build_pinocchio_model(robot)
        self.ee_frame = self.ee_frames[0]
        self.bodies = list(range(2, 2 + len(robot.links)))
        self.G, off = robot.mimic_map()
        self.q_of_theta = lambda th: self.G @ th + off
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


class PinocchioUrdfReference:
    """Pinocchio's own parse of a URDF file (free-flyer root, mimic=True); `evaluate(quat,
    theta)` -> dict r_0, R_0, p_e (3 x k), R_e (3 x 3k), Hs, H, Jg (6k x n), com, for the
    joint order `robot.joint_names` and the end effectors `robot.end_effectors` (link names)."""

    def __init__(self, robot: Robot, urdf_path):
        self.robot = robot
        self.model = pin.buildModelFromUrdf(str(urdf_path), pin.JointModelFreeFlyer(), mimic=True)
        self.model.gravity = pin.Motion.Zero()
        self.data = self.model.createData()
        m = self.model
        self.frames = []
        for name in robot.end_effectors:
            if not m.existFrame(name):
                raise KeyError(f"Pinocchio's model of {urdf_path} has no frame {name!r}")
            self.frames.append(m.getFrameId(name))
        self.iq, self.iv, self.unbounded = [], [], []
        for name in robot.joint_names:
            jid = m.getJointId(name)
            if jid >= m.njoints or m.joints[jid].nv != 1:
                raise KeyError(f"Pinocchio's model of {urdf_path}: joint {name!r} is not a one-dof joint")
            self.iq.append(m.joints[jid].idx_q)
            self.iv.append(m.joints[jid].idx_v)
            self.unbounded.append(m.joints[jid].nq == 2)   # continuous: q = (cos, sin)
        if m.nv != 6 + robot.n:
            raise RuntimeError(f"Pinocchio: nv = {m.nv}, symgen: 6 + {robot.n} independent joints")
        self.G = np.zeros((m.nv - 6, robot.n))
        self.G[np.array(self.iv) - 6, np.arange(robot.n)] = 1.0

    def configuration(self, quat, theta) -> np.ndarray:
        w = np.asarray(quat, dtype=float)
        w = w / np.linalg.norm(w)
        q = pin.neutral(self.model)
        q[3:7] = [w[1], w[2], w[3], w[0]]
        for iq, unb, th in zip(self.iq, self.unbounded, np.asarray(theta, dtype=float)):
            if unb:
                q[iq], q[iq + 1] = np.cos(th), np.sin(th)
            else:
                q[iq] = th
        q[:3] = 0.0
        q[:3] = -pin.centerOfMass(self.model, self.data, q)
        return q

    def evaluate(self, quat, theta) -> dict:
        m, d = self.model, self.data
        q = self.configuration(quat, theta)
        com = pin.centerOfMass(m, d, q).copy()
        pin.forwardKinematics(m, d, q)
        pin.updateFramePlacements(m, d)
        Ag = pin.computeCentroidalMap(m, d, q).copy()
        B = -np.linalg.solve(Ag[:, :6], Ag[:, 6:] @ self.G)
        Jg = []
        for f in self.frames:
            J = pin.computeFrameJacobian(m, d, q, f, pin.LOCAL_WORLD_ALIGNED)
            Jg.append(J[:, 6:] @ self.G + J[:, :6] @ B)
        pin.ccrba(m, d, q, np.zeros(m.nv))
        Hs = np.array(d.Ig.inertia)
        base = d.oMi[1]
        k = len(self.frames)
        p_e = np.column_stack([d.oMf[f].translation for f in self.frames])
        R_e = np.hstack([d.oMf[f].rotation for f in self.frames])
        return dict(r_0=base.act(m.inertias[1].lever), R_0=base.rotation.copy(),
                    p_e=p_e[:, 0] if k == 1 else p_e, R_e=R_e, Hs=Hs, H=Ag[3:, 6:] @ self.G,
                    Jg=np.vstack(Jg), com=com)
