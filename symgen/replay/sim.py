"""Physics replay of a joint trajectory in MuJoCo: computed torque on the free-floating robot.

The model is `symgen.mjcf.robot_to_mjcf(robot)` (zero gravity, no contacts, base free
joint; qpos = [r_0; quat_0; q], qvel = [v_0 (world); A_0^T w_0; q_dot], q every link's
joint coordinate in MuJoCo's order, the bodies depth-first as the tree nests them). The
trajectory's theta (the independent joints, in the robot's column order) maps to them as
q = G theta + offset (Robot.mimic_map; MujocoReference's qadr / vadr give each link's
address): a mimic link follows its master, a robot file that lists its links in another
order than depth-first is read at the right addresses.

Control law (evaluated at every integrator stage, so the closed loop is integrated as one
ODE): the desired joint acceleration
    a = theta_ddot_d + K_d (theta_dot_d - theta_dot) + K_p (theta_d - theta)
is produced by the joint torques of the free-floating inverse dynamics (every link's joint
is driven along q_d = G theta_d + offset, so a mimic link tracks its master's motion, which
its joint equality also holds; the torques recorded are the generalised forces on theta,
G^T tau). With the mass
matrix M and bias c = qfrc_bias (MuJoCo, at the current state) partitioned base b / joints j,
    M_bb qacc_b + M_bj a + c_b = 0          (the base is unactuated)
    tau = M_jb qacc_b + M_jj a + c_j,
applied as qfrc_applied on the joint dofs; MuJoCo's forward dynamics then gives qacc (its
joint part equals a to round-off). The torques are internal, so the total momentum stays
at its initial value, zero.

Integrators:
- `rk4` (default): classic RK4 on (qpos, qvel), the control law re-evaluated at each stage,
  positions advanced with mj_integratePos (the free joint's quaternion on the manifold),
  exactly as MuJoCo's own RK4 combines its stages.
- `mujoco`: `mj_step` with the model's RK4 integrator and the torque of the step start held
  over the step (zero-order hold), as a cross-check.

Every interval [t_k, t_k+1] of the trajectory is split into ceil((t_k+1 - t_k) / physics_dt)
equal steps, so the samples fall on physics steps. The state is recorded at every sample.

The MJCF keeps the robot's joint ranges: a trajectory that leaves them meets MuJoCo's limit
constraint (counted as `constraint_evals` in the info; 0 for a valid plan; a mimic joint's
equality constraint is not counted).

Initial state: theta_0 and the base attitude of the first row; base position such that the
system CoM is at the origin; joint rates from the interpolant at t_0 (0 for the planner's
trapezoidal paths) and the base velocity that makes the total momentum zero.
"""
from __future__ import annotations

import contextlib
import math
import time

import mujoco
import numpy as np

from .. import progress
from ..reference.mujoco_model import MujocoReference
from ..robot import Robot
from .defaults import DEFAULT_KD, DEFAULT_KP, DEFAULT_PHYSICS_DT, INTEGRATORS  # noqa: F401
from .interp import joint_interpolant
from .trajectory import Trajectory


class ComputedTorque:
    """MuJoCo model + data of a robot and the computed-torque control law."""

    def __init__(self, robot: Robot, physics_dt: float = DEFAULT_PHYSICS_DT,
                 kp: float = DEFAULT_KP, kd: float = DEFAULT_KD):
        self.ref = MujocoReference(robot, physics_dt)
        self.m, self.d = self.ref.model, self.ref.data
        self.n = robot.n
        self.kp, self.kd = float(kp), float(kd)
        self.M = np.zeros((self.m.nv, self.m.nv))
        self.tau = np.zeros(self.n)   # the generalised force on theta (G^T tau of every link's joint)
        self.Gv = self.ref.Gv         # link joint rates (MuJoCo's dof order) per theta_dot
        cols = list(robot.tree.columns)
        self.theta_q = self.ref.qadr[cols]   # theta's addresses in qpos and qvel
        self.theta_v = self.ref.vadr[cols]
        self._Lbb = np.zeros((6, 6))
        self._qacc_b = np.zeros(6)
        self.constraint_evals = 0  # control-law evaluations with an active joint-limit constraint

    def torque(self, des) -> np.ndarray:
        """Joint torques at the state in `d` (mj_fwdPosition / mj_fwdVelocity already run)
        that give the joint accelerations of the control law with the base free."""
        m, d, M = self.m, self.d, self.M
        pos, vel, acc = des   # of theta; every link's joint follows them through G
        a = self.Gv @ acc + self.kd * (self.Gv @ vel - d.qvel[6:]) + self.kp * (self.ref.full_qpos(pos) - d.qpos[7:])
        mujoco.mj_fullM(m, d, M)
        y = M[:, 6:] @ a + d.qfrc_bias           # generalised force for qacc = [0; a]
        Lbb = self._Lbb
        Lbb[:] = M[:6, :6]
        if mujoco.mju_cholFactor(Lbb, 0.0) != 6:
            raise FloatingPointError("base block of the mass matrix is not positive definite")
        mujoco.mju_cholSolve(self._qacc_b, Lbb, y[:6])
        return y[6:] - M[6:, :6] @ self._qacc_b  # qacc_b = -M_bb^-1 y_b

    def accel(self, qpos, qvel, des) -> np.ndarray:
        """qacc of the closed loop at (qpos, qvel); sets self.tau."""
        m, d = self.m, self.d
        d.qpos[:] = qpos
        d.qvel[:] = qvel
        mujoco.mj_fwdPosition(m, d)
        mujoco.mj_fwdVelocity(m, d)
        tau = self.torque(des)
        self.tau = self.Gv.T @ tau
        d.qfrc_applied[:6] = 0.0
        d.qfrc_applied[6:] = tau
        mujoco.mj_forwardSkip(m, d, mujoco.mjtStage.mjSTAGE_VEL, 1)
        if d.nefc and np.any(d.efc_type[:d.nefc] == mujoco.mjtConstraint.mjCNSTR_LIMIT_JOINT):
            self.constraint_evals += 1   # a joint at its range limit: MuJoCo adds constraint forces
        return d.qacc.copy()

    def rk4_step(self, qpos, qvel, t, h, spline, k):
        m = self.m
        a1 = self.accel(qpos, qvel, spline(t, k))
        tau1 = self.tau.copy()
        v1 = qvel
        q2 = qpos.copy()
        mujoco.mj_integratePos(m, q2, v1, 0.5 * h)
        v2 = qvel + 0.5 * h * a1
        a2 = self.accel(q2, v2, spline(t + 0.5 * h, k))
        q3 = qpos.copy()
        mujoco.mj_integratePos(m, q3, v2, 0.5 * h)
        v3 = qvel + 0.5 * h * a2
        a3 = self.accel(q3, v3, spline(t + 0.5 * h, k))
        q4 = qpos.copy()
        mujoco.mj_integratePos(m, q4, v3, h)
        v4 = qvel + h * a3
        a4 = self.accel(q4, v4, spline(t + h, k))
        qpos_n = qpos.copy()
        mujoco.mj_integratePos(m, qpos_n, (v1 + 2.0 * v2 + 2.0 * v3 + v4) / 6.0, h)
        qvel_n = qvel + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        return qpos_n, qvel_n, tau1

    def mujoco_step(self, qpos, qvel, t, h, spline, k):
        m, d = self.m, self.d
        self.accel(qpos, qvel, spline(t, k))  # sets qfrc_applied, held over the step
        tau1 = self.tau.copy()
        m.opt.timestep = h
        mujoco.mj_step(m, d)
        return d.qpos.copy(), d.qvel.copy(), tau1

    # ------------------------------------------------------------ readouts at the state in d
    def readout(self, qpos, qvel) -> dict:
        m, d = self.m, self.d
        d.qpos[:] = qpos
        d.qvel[:] = qvel
        d.qfrc_applied[:] = 0.0
        mujoco.mj_fwdPosition(m, d)
        mujoco.mj_fwdVelocity(m, d)
        p_e, R_e = self.ref.ee_pose()
        # every end effector: (k, 3), (k, 3, 3) (a tree robot's sites; p_e, R_e: the first)
        p_ee = np.asarray(p_e).reshape(3, -1).T
        R_ee = np.asarray(R_e).reshape(3, -1, 3).transpose(1, 0, 2)
        P, L = self.ref.momentum()
        # scale for the momentum: what the joint motion would carry with the base held still
        # (rows of the free joint: linear momentum, angular momentum about the base CoM)
        mujoco.mj_fullM(m, d, self.M)
        arm = self.M[:6, 6:] @ qvel[6:]
        return dict(quat=qpos[3:7] / np.linalg.norm(qpos[3:7]), theta=qpos[self.theta_q].copy(),
                    theta_dot=qvel[self.theta_v].copy(), p_e=p_ee[0].copy(), R_e=R_ee[0].copy(), p_e_ee=p_ee, R_e_ee=R_ee,
                    P=P, L=L, com=self.ref.com(),
                    w0=self.ref.base_rotation() @ qvel[3:6], r_0=qpos[:3].copy(),
                    P_arm=np.linalg.norm(arm[:3]), L_arm=np.linalg.norm(arm[3:]))


# the most physics steps one replay may take (a run log's span over the physics step)
MAX_PHYSICS_STEPS = 20_000_000


def check_options(physics_dt: float, kp: float, kd: float) -> None:
    """ValueError naming the option (and its command-line flag) unless the physics step is
    finite and > 0 and the PD gains finite and >= 0."""
    if not (math.isfinite(physics_dt) and physics_dt > 0):
        raise ValueError(f"physics_dt (--physics-dt) must be finite and > 0, got {physics_dt!r}")
    for name, gain in (("kp", kp), ("kd", kd)):
        if not (math.isfinite(gain) and gain >= 0):
            raise ValueError(f"{name} (--{name}) must be finite and >= 0, got {gain!r}")


@contextlib.contextmanager
def _mujoco_warnings_kept(messages: list):
    """MuJoCo's warnings go into `messages` instead of its default handler, which appends
    them to MUJOCO_LOG.TXT in the current folder (the user's)."""
    old = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(lambda text: messages.append(" ".join(str(text).split())))
    try:
        yield messages
    finally:
        mujoco.set_mju_user_warning(old)


def replay(traj: Trajectory, robot: Robot, physics_dt: float = DEFAULT_PHYSICS_DT,
           kp: float = DEFAULT_KP, kd: float = DEFAULT_KD, interpolation: str = "auto",
           integrator: str = "rk4") -> dict:
    """Simulate the trajectory; returns the recorded series at the trajectory's samples
    (numpy arrays, keys below) plus `info` (settings, runtime). FloatingPointError when the
    simulation diverges (non-finite state, or MuJoCo resetting an unstable step); MuJoCo's
    warnings are kept (info["mujoco_warnings"]), not written to MUJOCO_LOG.TXT."""
    with _mujoco_warnings_kept([]) as messages:
        out = _replay(traj, robot, physics_dt, kp, kd, interpolation, integrator)
    out["info"]["mujoco_warnings"] = messages
    return out


def _replay(traj, robot, physics_dt, kp, kd, interpolation, integrator) -> dict:
    if integrator not in INTEGRATORS:
        raise ValueError(f"integrator must be one of {INTEGRATORS}, got {integrator!r}")
    check_options(physics_dt, kp, kd)
    if traj.n != robot.n:
        raise ValueError(f"trajectory has {traj.n} joints, robot {robot.name} has {robot.n}")
    t0_wall = time.perf_counter()
    spline = joint_interpolant(traj.t, traj.theta, traj.qdot, traj.complete, interpolation)
    sim = ComputedTorque(robot, physics_dt, kp, kd)
    step = sim.rk4_step if integrator == "rk4" else sim.mujoco_step

    # initial state: first row, CoM at the origin, zero momentum
    ref = sim.ref
    _, thd0, _ = spline(traj.t[0], 0)
    ref.set_state(traj.quat[0], traj.theta[0])
    qvel = np.concatenate([ref.base_map() @ thd0, sim.Gv @ thd0])
    qpos = sim.d.qpos.copy()

    K = len(traj.t) - 1
    n = robot.n
    dts = np.diff(traj.t)
    nsubs = np.maximum(1.0, np.ceil(dts / physics_dt - 1e-9))   # physics steps per sample interval
    total = int(np.sum(nsubs))
    if total > MAX_PHYSICS_STEPS:
        raise ValueError(f"the replay needs {total:,} physics steps ({traj.t[-1] - traj.t[0]:g} s at physics_dt "
                         f"{physics_dt:g} s), more than {MAX_PHYSICS_STEPS:,}: use a larger physics step")
    h_used = float(np.max(dts / nsubs)) if K > 0 else float(physics_dt)
    bad_qacc = int(mujoco.mjtWarning.mjWARN_BADQACC)
    warned = int(sim.d.warning[bad_qacc].number)
    rec = {key: [] for key in ("quat", "theta", "theta_dot", "p_e", "R_e", "p_e_ee", "R_e_ee", "P", "L", "com",
                               "w0", "r_0", "P_arm", "L_arm")}
    tau = np.zeros((K + 1, n))
    max_track = np.zeros(n)  # |theta - theta_d| at every physics step, per joint
    steps = 0
    for k in progress.iterate(range(K + 1), desc="MuJoCo replay", unit="sample"):
        r = sim.readout(qpos, qvel)
        for key in rec:
            rec[key].append(r[key])
        if k == K:
            tau[k] = sim.Gv.T @ sim.torque(spline(traj.t[k], K - 1))
            break
        tk, dtk = traj.t[k], dts[k]
        nsub = int(nsubs[k])
        h = dtk / nsub
        for j in range(nsub):
            t = tk + j * h if j else tk
            qpos, qvel, tau_j = step(qpos, qvel, t, h, spline, k)
            if j == 0:
                tau[k] = tau_j
            steps += 1
            pos_d = spline(tk + (j + 1) * h, k)[0]
            np.maximum(max_track, np.abs(qpos[sim.theta_q] - pos_d), out=max_track)
        if not (np.isfinite(qpos).all() and np.isfinite(qvel).all()):
            raise FloatingPointError(f"simulation diverged at t = {traj.t[k + 1]:g} s")
        if int(sim.d.warning[bad_qacc].number) != warned:   # MuJoCo reset the state (an unstable step)
            raise FloatingPointError(f"simulation diverged at t = {traj.t[k + 1]:g} s: MuJoCo's integrator found "
                                     "non-finite accelerations and reset the state (gains too stiff for the "
                                     "physics step: lower kp / kd or the physics step, or use integrator rk4)")
    out = {key: np.array(v) for key, v in rec.items()}
    out["tau"] = tau
    out["t"] = traj.t.copy()
    out["max_track_substep"] = max_track
    out["info"] = dict(physics_dt=h_used, physics_dt_requested=float(physics_dt), physics_steps=steps,
                       kp=sim.kp, kd=sim.kd,
                       constraint_evals=sim.constraint_evals,
                       interpolation=spline.kind, integrator=integrator,
                       mujoco_version=mujoco.__version__,
                       wall_time_s=time.perf_counter() - t0_wall)
    return out
