"""Pinocchio (numeric, `pin` 4.x) reference of the free-floating model.

The robot is rebuilt from the Robot data with Pinocchio's own joint models: a free-flyer
root whose joint frame is the base CoM with orientation A_0 (the base inertia has its CoM
at the joint origin), then for each link a joint placed in its parent joint frame by
SE3(C_i, offset) (offset = b_0 for joint 1, a_{i-1} + b_{i-1} after), revolute or prismatic
about the link's `axis` (aligned RX/RY/RZ, PX/PY/PZ when the axis is exactly +x, +y or +z,
else the Unaligned joint), a body Inertia(m_i, a_i, I_i) appended to it, and an operational
frame "ee" at SE3(C_e, a_n + b_n) on the last joint.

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


def build_pinocchio_model(robot: Robot) -> tuple[pin.Model, int]:
    """The Pinocchio model of `robot` (zero gravity) and the id of its end-effector frame."""
    model = pin.Model()
    model.name = robot.name or "robot"
    model.gravity = pin.Motion.Zero()
    parent = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "base_free")
    model.appendBodyToJoint(parent, pin.Inertia(robot.base.mass, _BASE_COM, np.array(robot.base.inertia)),
                            pin.SE3.Identity())
    offset = np.asarray(robot.b0, dtype=float)
    for i, link in enumerate(robot.links, start=1):
        jid = model.addJoint(parent, _joint_model(link.joint, link.axis),
                             pin.SE3(np.array(link.rotation), offset), f"joint{i}")
        model.appendBodyToJoint(jid, pin.Inertia(link.body.mass, np.array(link.a, dtype=float),
                                                 np.array(link.body.inertia)), pin.SE3.Identity())
        model.lowerPositionLimit[model.idx_qs[jid]] = link.limits[0]
        model.upperPositionLimit[model.idx_qs[jid]] = link.limits[1]
        parent = jid
        offset = np.asarray(link.a, dtype=float) + np.asarray(link.b, dtype=float)
    fid = model.addFrame(pin.Frame(EE_FRAME, parent, pin.SE3(np.array(robot.ee_rotation), offset),
                                   pin.FrameType.OP_FRAME))
    return model, fid


@dataclass
class PinocchioState:
    """Everything the reference computes at one (quat, theta), inertial frame at the system CoM."""

    q: np.ndarray        # Pinocchio configuration (free-flyer xyz, quaternion x y z w, theta)
    com: np.ndarray      # system CoM from pin.centerOfMass (0 up to round-off)
    r_0: np.ndarray      # base CoM
    R_0: np.ndarray      # base attitude
    r: np.ndarray        # 3 x n link CoMs
    p_e: np.ndarray
    R_e: np.ndarray
    Hs: np.ndarray       # 3 x 3, from the centroidal map
    Hs_ccrba: np.ndarray  # 3 x 3, angular block of data.Ig (pin.ccrba)
    H: np.ndarray        # 3 x n
    Jg: np.ndarray       # 6 x n
    Jlm_v: np.ndarray    # 3 x n, base CoM velocity per joint rate (zero momentum)
    Jlm_w: np.ndarray    # 3 x n, base angular velocity per joint rate


class PinocchioReference:
    """Pinocchio model of one robot; `evaluate(quat, theta)` gives a PinocchioState."""

    def __init__(self, robot: Robot):
        self.robot = robot
        self.model, self.ee_frame = build_pinocchio_model(robot)
        self.data = self.model.createData()
        self.n = robot.n

    def configuration(self, quat, theta) -> np.ndarray:
        """q with the base attitude `quat` (w x y z, normalised here), joint coordinates
        `theta` and the free-flyer position chosen so that the system CoM is at the origin."""
        w = np.asarray(quat, dtype=float)
        w = w / np.linalg.norm(w)
        q = np.concatenate([np.zeros(3), w[1:4], w[:1], np.asarray(theta, dtype=float)])
        com = pin.centerOfMass(self.model, self.data, q)
        q[:3] = -com  # a base translation moves every body alike
        return q

    def evaluate(self, quat, theta) -> PinocchioState:
        model, data, n = self.model, self.data, self.n
        q = self.configuration(quat, theta)
        com = pin.centerOfMass(self.model, self.data, q).copy()
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        base = data.oMi[1]
        R0 = base.rotation.copy()
        r_0 = base.act(_BASE_COM)
        r = np.column_stack([data.oMi[j].act(model.inertias[j].lever) for j in range(2, n + 2)])
        ee = data.oMf[self.ee_frame]

        Ag = pin.computeCentroidalMap(model, data, q).copy()
        T = np.zeros((6, 6))
        T[:3, :3] = R0.T
        T[:3, 3:] = R0.T @ _skew(R0 @ _BASE_COM)
        T[3:, 3:] = R0.T
        Aw = Ag[:, :6] @ T
        A11, A12, A21, A22 = Aw[:3, :3], Aw[:3, 3:], Aw[3:, :3], Aw[3:, 3:]
        Hs = A22 - A21 @ np.linalg.solve(A11, A12)
        H = Ag[3:, 6:] - A21 @ np.linalg.solve(A11, Ag[:3, 6:])

        J = pin.computeFrameJacobian(model, data, q, self.ee_frame, pin.LOCAL_WORLD_ALIGNED)
        base_map = -np.linalg.solve(Ag[:, :6], Ag[:, 6:])   # v_ff = base_map qdot when P = L = 0
        Jg = J[:, 6:] + J[:, :6] @ base_map
        Jlm = np.linalg.solve(T, base_map)                  # [v0; w0] in the world frame

        pin.ccrba(model, data, q, np.zeros(model.nv))
        Hs_ccrba = np.array(data.Ig.inertia)
        return PinocchioState(q, com, r_0, R0, r, ee.translation.copy(), ee.rotation.copy(),
                              Hs, Hs_ccrba, H, Jg, Jlm[:3], Jlm[3:])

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
