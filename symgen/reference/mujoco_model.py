"""MuJoCo reference of the free-floating model, loaded from `symgen.mjcf.robot_to_mjcf`.

Conventions (see symgen.mjcf): the base body's frame is its CoM (inertial pos = 0), so the
free joint's qpos[0:3] is the base CoM r_0; qpos[3:7] is the base quaternion (w x y z);
qpos[7:] = theta. qvel = [v_0 (world); A_0^T w_0 (base frame); theta_dot].

- `set_state(quat, theta)` puts the system CoM at the origin (MuJoCo's subtree_com[0]).
- J_g: after mj_forward the first 6 rows of the mass matrix (mj_fullM) are the free
  joint's generalised momentum [P (world); L about the base origin (base frame)]; both are
  zero, so the base velocity is -M[:6, :6]^-1 M[:6, 6:] qdot and
  J_g = J[:, 6:] - J[:, :6] M[:6, :6]^-1 M[:6, 6:], J = [jacp; jacr] of the ee site
  (and J_lm_v, J_lm_w from the same base velocity, the angular part rotated to world).
- Trees: MuJoCo numbers bodies and dofs depth-first, so link i's body, joint, qpos and dof
  are looked up by name (`link<i>`, `joint<i>`). With mimic joints every link keeps its
  own joint in MuJoCo; theta maps to the full coordinates q = G theta + offset (the robot's
  constant mimic map) and the Jacobians are multiplied by G. Several end effectors: one
  site each (`symgen.mjcf.ee_site`), p_e 3 x k, R_e 3 x 3k, J_g 6k x n.
- `MujocoUrdfReference`: MuJoCo's own URDF import of a file (its <mujoco><compiler> element
  should keep static bodies, fusestatic="false", so every link is a body) with a free joint
  added to the root body (mjSpec); H_s and H from mj_subtreeVel's angular momentum about
  the system CoM per unit base angular velocity (joints held) and per unit joint rate
  (base held), J_g from the mass matrix's free-joint rows (zero momentum) and mj_jacBody.
  Mimic joints are independent joints in MuJoCo: theta maps through the robot's constant
  mimic map (by joint name).
- `momentum()`: mj_subtreeVel, P = body_subtreemass[0] subtree_linvel[0],
  L = subtree_angmom[0] (about the system CoM, world axes).
"""
from __future__ import annotations

import mujoco
import numpy as np

from ..mjcf import BASE_BODY, ee_site, joint_name, link_body, robot_to_mjcf
from ..robot import Robot


class MujocoReference:
    """A MuJoCo model + data of one robot."""

    def __init__(self, robot: Robot, timestep: float = 0.001, xml: str | None = None):
        self.robot = robot
        self.n = robot.n
        self.model = mujoco.MjModel.from_xml_string(robot_to_mjcf(robot, timestep) if xml is None else xml)
        self.data = mujoco.MjData(self.model)
        L = len(robot.links)
        k = robot.k
        self.sites = [mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, ee_site(j, k)) for j in range(k)]
        self.site = self.sites[0]
        self.base = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, BASE_BODY)
        self.bodies = [mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, link_body(i + 1)) for i in range(L)]
        jids = [mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, joint_name(i + 1)) for i in range(L)]
        self.qadr = np.array([self.model.jnt_qposadr[j] for j in jids], dtype=int)
        self.vadr = np.array([self.model.jnt_dofadr[j] for j in jids], dtype=int)
        self.G, self.q_off = robot.mimic_map()
        # qvel of the joints per unit theta_dot: nv-6 x n
        self.Gv = np.zeros((self.model.nv - 6, self.n))
        self.Gv[self.vadr - 6] = self.G
        if self.model.nq != 7 + L or self.model.nv != 6 + L or min(self.sites + self.bodies) < 0:
            raise RuntimeError(f"unexpected MuJoCo model: nq={self.model.nq} nv={self.model.nv}")

    # ------------------------------------------------------------------ state
    def full_qpos(self, theta) -> np.ndarray:
        """qpos[7:] for the independent joint coordinates theta."""
        q = np.zeros(self.model.nq - 7)
        q[self.qadr - 7] = self.G @ np.asarray(theta, dtype=float) + self.q_off
        return q

    def set_state(self, quat, theta, qvel=None) -> None:
        """Set qpos from (quat w x y z, theta) with the system CoM at the origin, qvel (or 0;
        6 + n entries: the base, then theta_dot, mapped to every link's joint), and run
        mj_forward."""
        m, d = self.model, self.data
        w = np.asarray(quat, dtype=float)
        d.qpos[:3] = 0.0
        d.qpos[3:7] = w / np.linalg.norm(w)
        d.qpos[7:] = self.full_qpos(theta)
        if qvel is None:
            d.qvel[:] = 0.0
        else:
            qv = np.asarray(qvel, dtype=float)
            d.qvel[:6] = qv[:6]
            d.qvel[6:] = self.Gv @ qv[6:]
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        d.qpos[:3] = -d.subtree_com[0]  # translating the base translates the whole system
        mujoco.mj_forward(m, d)

    def base_qvel(self, v0, w0) -> np.ndarray:
        """Free-joint qvel[0:6] for a world-frame base CoM velocity v0 and angular velocity w0
        (uses the current base attitude)."""
        R0 = self.data.xmat[self.base].reshape(3, 3)
        return np.concatenate([np.asarray(v0, dtype=float), R0.T @ np.asarray(w0, dtype=float)])

    # ------------------------------------------------------------------ readouts (current state)
    def com(self) -> np.ndarray:
        return self.data.subtree_com[0].copy()

    def base_com(self) -> np.ndarray:
        return self.data.xipos[self.base].copy()

    def base_rotation(self) -> np.ndarray:
        return self.data.xmat[self.base].reshape(3, 3).copy()

    def link_coms(self) -> np.ndarray:
        """3 x L CoMs of the links B1..BL (the robot's link order)."""
        return self.data.xipos[self.bodies].T.copy()

    def ee_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """(p_e, R_e): 3-vector and 3x3 for one end effector, else 3 x k and 3 x 3k."""
        d = self.data
        if len(self.sites) == 1:
            return d.site_xpos[self.site].copy(), d.site_xmat[self.site].reshape(3, 3).copy()
        return (np.column_stack([d.site_xpos[s] for s in self.sites]),
                np.hstack([d.site_xmat[s].reshape(3, 3) for s in self.sites]))

    def mass_matrix(self) -> np.ndarray:
        M = np.zeros((self.model.nv, self.model.nv))
        mujoco.mj_fullM(self.model, self.data, M)
        return M

    def site_jacobian(self) -> np.ndarray:
        """6k x nv: [jacp; jacr] of each end-effector site, stacked."""
        blocks = []
        for s in self.sites:
            jacp = np.zeros((3, self.model.nv))
            jacr = np.zeros((3, self.model.nv))
            mujoco.mj_jacSite(self.model, self.data, jacp, jacr, s)
            blocks += [jacp, jacr]
        return np.vstack(blocks)

    def base_map(self) -> np.ndarray:
        """6 x n: free-joint qvel[0:6] per joint rate with zero total momentum."""
        M = self.mass_matrix()
        return -np.linalg.solve(M[:6, :6], M[:6, 6:] @ self.Gv)

    def Jg(self) -> np.ndarray:
        J = self.site_jacobian()
        return J[:, :6] @ self.base_map() + J[:, 6:] @ self.Gv

    def Jlm(self) -> tuple[np.ndarray, np.ndarray]:
        """(J_lm_v, J_lm_w): world-frame base CoM and angular velocity per joint rate."""
        B = self.base_map()
        return B[:3], self.base_rotation() @ B[3:]

    def momentum(self) -> tuple[np.ndarray, np.ndarray]:
        """Total linear momentum P and angular momentum L (about the system CoM), world axes."""
        m, d = self.model, self.data
        mujoco.mj_subtreeVel(m, d)
        return m.body_subtreemass[0] * d.subtree_linvel[0].copy(), d.subtree_angmom[0].copy()

    # ------------------------------------------------------------------ one call
    def evaluate(self, quat, theta) -> dict:
        """Set the state (zero velocity) and return r_0, R_0, r, p_e, R_e, Jg, Jlm_v, Jlm_w, com."""
        self.set_state(quat, theta)
        p_e, R_e = self.ee_pose()
        Jlm_v, Jlm_w = self.Jlm()
        return dict(r_0=self.base_com(), R_0=self.base_rotation(), r=self.link_coms(),
                    p_e=p_e, R_e=R_e, Jg=self.Jg(), Jlm_v=Jlm_v, Jlm_w=Jlm_w, com=self.com())


class MujocoUrdfReference:
    """MuJoCo's import of a URDF file with a free joint on its root body; `evaluate(quat,
    theta)` -> dict r_0, R_0, p_e (3 x k), R_e (3 x 3k), Hs, H, Jg (6k x n), com, in the
    joint order `robot.joint_names`, end effectors `robot.end_effectors` (link = body names)."""

    def __init__(self, robot: Robot, urdf_path):
        spec = mujoco.MjSpec.from_file(str(urdf_path))
        root = spec.worldbody.first_body()
        root.add_freejoint()
        spec.option.gravity = [0.0, 0.0, 0.0]
        self.model = m = spec.compile()
        self.data = mujoco.MjData(m)
        self.robot = robot
        self.root = root.name
        self.root_id = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, root.name)
        self.ee = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name) for name in robot.end_effectors]
        if min(self.ee) < 0:
            raise KeyError(f"MuJoCo's model of {urdf_path} lacks a body of {robot.end_effectors}")
        G, off = robot.mimic_map()
        self.Gq = np.zeros((m.nq - 7, robot.n))
        self.off = np.zeros(m.nq - 7)
        self.Gv = np.zeros((m.nv - 6, robot.n))
        for i, link in enumerate(robot.links):
            jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, link.joint_name or link.name)
            if jid < 0:
                raise KeyError(f"MuJoCo's model of {urdf_path} has no joint {link.joint_name!r}")
            self.Gq[m.jnt_qposadr[jid] - 7] = G[i]
            self.off[m.jnt_qposadr[jid] - 7] = off[i]
            self.Gv[m.jnt_dofadr[jid] - 6] = G[i]
        # the base: the root body and the bodies fixed to it (no joint on the way to the root)
        self.base_bodies = [b for b in range(1, m.nbody) if self._fixed_to_root(b)]
        if m.nq != 7 + len(robot.links):
            raise RuntimeError(f"MuJoCo: nq = {m.nq}, symgen: 7 + {len(robot.links)} moving links")

    def _fixed_to_root(self, b: int) -> bool:
        m = self.model
        while b != self.root_id:
            if b == 0 or m.body_jntnum[b] > 0:
                return False
            b = m.body_parentid[b]
        return True

    def base_com(self) -> np.ndarray:
        """The CoM of the base (the root body and the bodies fixed to it)."""
        m, d = self.model, self.data
        w = m.body_mass[self.base_bodies]
        return (w[:, None] * d.xipos[self.base_bodies]).sum(axis=0) / w.sum()

    def set_state(self, quat, theta, qvel=None):
        m, d = self.model, self.data
        w = np.asarray(quat, dtype=float)
        d.qpos[:3] = 0.0
        d.qpos[3:7] = w / np.linalg.norm(w)
        d.qpos[7:] = self.Gq @ np.asarray(theta, dtype=float) + self.off
        d.qvel[:] = 0.0 if qvel is None else qvel
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        d.qpos[:3] = -d.subtree_com[0]
        mujoco.mj_forward(m, d)

    def _angmom(self, qvel) -> np.ndarray:
        self.data.qvel[:] = qvel
        mujoco.mj_comVel(self.model, self.data)      # cvel for this qvel (positions unchanged)
        mujoco.mj_subtreeVel(self.model, self.data)
        return self.data.subtree_angmom[0].copy()

    def evaluate(self, quat, theta) -> dict:
        m, d = self.model, self.data
        self.set_state(quat, theta)
        R0 = d.xmat[self.root_id].reshape(3, 3).copy()
        M = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, M)
        B = -np.linalg.solve(M[:6, :6], M[:6, 6:] @ self.Gv)
        Jg = []
        for b in self.ee:
            jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
            mujoco.mj_jacBody(m, d, jacp, jacr, b)
            J = np.vstack([jacp, jacr])
            Jg.append(J[:, 6:] @ self.Gv + J[:, :6] @ B)
        n = self.robot.n
        Hs = np.zeros((3, 3))
        for a in range(3):
            qv = np.zeros(m.nv)
            qv[3:6] = R0.T[:, a]         # base angular velocity e_a (world) in the body frame
            Hs[:, a] = self._angmom(qv)
        H = np.zeros((3, n))
        for j in range(n):
            qv = np.zeros(m.nv)
            qv[6:] = self.Gv[:, j]
            H[:, j] = self._angmom(qv)
        d.qvel[:] = 0.0
        k = len(self.ee)
        p_e = np.column_stack([d.xpos[b] for b in self.ee])
        R_e = np.hstack([d.xmat[b].reshape(3, 3) for b in self.ee])
        return dict(r_0=self.base_com(), R_0=R0, p_e=p_e[:, 0] if k == 1 else p_e, R_e=R_e,
                    Hs=Hs, H=H, Jg=np.vstack(Jg), com=d.subtree_com[0].copy())
