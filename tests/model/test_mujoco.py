"""The CasADi model (symgen.build) against MuJoCo, loading the MJCF of symgen.mjcf.

At N_STATES random states per robot: J_g (from the mass matrix's momentum rows and
mj_jacSite), J_lm_v, J_lm_w, EE site position and rotation, base CoM and attitude, link
CoMs. Momentum: with qvel = [J_lm_v qdot; A_0^T J_lm_w qdot; qdot] (MuJoCo's free-joint
convention: base-origin velocity in world, angular velocity in the base frame) the total
momentum read from MuJoCo (mj_subtreeVel) is zero to round-off.

Error measure: rel_err(A, B) = ||A - B||_max / max(1, ||B||_max), B the reference (MuJoCo).
Momentum measure: ||P||_max / max(1, ||P_arm||_max) (same for L), P_arm the momentum of the
same joint rates with the base held still (what the base motion has to cancel).
"""

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

import symgen  # noqa: E402
from _helpers import ROBOTS, WorstErrors, make_robot, rel_err, random_states  # noqa: E402
from symgen.random_robot import random_robot_file  # noqa: E402
from symgen.mjcf import BASE_BODY, EE_SITE, FREE_JOINT, joint_name, link_body, robot_to_mjcf  # noqa: E402
from symgen.reference.mujoco_model import MujocoReference  # noqa: E402

REL_TOL = 1e-10           # rel_err bound for every compared quantity
MOMENTUM_REL_TOL = 1e-10  # bound on the momentum measure above (P and L)
COM_ABS_TOL = 1e-12       # m: |system CoM| in MuJoCo at the state we set
N_STATES = 200            # random states per robot


def momentum_measure(ref, q, th, base6, qd):
    """(||P||, ||L||) relative to the base-still momentum of the same joint rates."""
    ref.set_state(q, th, np.concatenate([np.zeros(6), qd]))
    P_arm, L_arm = ref.momentum()
    ref.set_state(q, th, np.concatenate([base6, qd]))
    P, L = ref.momentum()
    return (np.abs(P).max() / max(1.0, np.abs(P_arm).max()),
            np.abs(L).max() / max(1.0, np.abs(L_arm).max()),
            max(np.abs(P_arm).max(), np.abs(L_arm).max()))


def test_mjcf_structure():
    robot = random_robot_file(4, 104, True)
    xml = robot_to_mjcf(robot, timestep=0.002)
    m = mujoco.MjModel.from_xml_string(xml)
    assert m.opt.timestep == 0.002
    assert np.all(m.opt.gravity == 0)
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    assert m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    names = lambda t, i: mujoco.mj_id2name(m, t, i)  # noqa: E731
    assert names(mujoco.mjtObj.mjOBJ_BODY, 1) == BASE_BODY
    assert names(mujoco.mjtObj.mjOBJ_JOINT, 0) == FREE_JOINT
    assert m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    assert names(mujoco.mjtObj.mjOBJ_SITE, 0) == EE_SITE
    for i, link in enumerate(robot.links, start=1):
        assert names(mujoco.mjtObj.mjOBJ_BODY, i + 1) == link_body(i)
        assert names(mujoco.mjtObj.mjOBJ_JOINT, i) == joint_name(i)
        kind = mujoco.mjtJoint.mjJNT_HINGE if link.joint == "revolute" else mujoco.mjtJoint.mjJNT_SLIDE
        assert m.jnt_type[i] == kind
        assert m.jnt_limited[i]
        np.testing.assert_allclose(m.jnt_range[i], link.limits, rtol=0, atol=1e-15)
        np.testing.assert_allclose(m.jnt_axis[i], link.axis, rtol=0, atol=1e-15)
    # the base frame is the base CoM; masses as given
    np.testing.assert_array_equal(m.body_ipos[1], 0.0)
    np.testing.assert_allclose(m.body_mass[1:], robot.masses, rtol=1e-15)
    with pytest.raises(ValueError):
        robot_to_mjcf(robot, timestep=0.0)


def test_momentum_test_can_fail():
    """Negative controls: joint rates with the base held still, or the base angular velocity
    given in world axes instead of MuJoCo's base-frame convention, leave momentum that the
    momentum test would flag."""
    robot = symgen.load_robot("xu2008")
    model, ref = symgen.build(robot), MujocoReference(robot)
    for q, th, qd in random_states(robot, 5, 7, rates=True):
        v0 = np.array(model.Jlm_v(q, th)) @ qd
        w0 = np.array(model.Jlm_w(q, th)) @ qd
        mp, ml, scale = momentum_measure(ref, q, th, np.zeros(6), qd)
        assert max(mp, ml) > 1e3 * MOMENTUM_REL_TOL and scale > 1e-3
        mp, ml, _ = momentum_measure(ref, q, th, np.concatenate([v0, w0]), qd)  # wrong frame for w0
        assert max(mp, ml) > 1e3 * MOMENTUM_REL_TOL


@pytest.mark.parametrize("rid,n,prismatic,seed", ROBOTS, ids=[r[0] for r in ROBOTS])
def test_agrees_with_mujoco(rid, n, prismatic, seed):
    robot = make_robot(n, prismatic, seed)
    model = symgen.build(robot)
    ref = MujocoReference(robot)
    worst = WorstErrors(rid)
    for q, th, qd in random_states(robot, N_STATES, 2000 + (seed or 0), rates=True):
        s = ref.evaluate(q, th)
        assert np.abs(s["com"]).max() < COM_ABS_TOL, s["com"]
        worst.check_model(model, q, th, s)
        v0, w0 = np.array(model.Jlm_v(q, th)) @ qd, np.array(model.Jlm_w(q, th)) @ qd  # the model's, not MuJoCo's
        base6 = ref.base_qvel(v0, w0)  # [v_0 world; A_0^T w_0]
        mp, ml, _ = momentum_measure(ref, q, th, base6, qd)
        worst.note("P", mp)
        worst.note("L", ml)
    worst.assert_within(REL_TOL, {"P": MOMENTUM_REL_TOL, "L": MOMENTUM_REL_TOL})


def test_mjcf_reproduces_xu2008_numbers():
    """The MJCF alone (no CasADi) gives the xu2008 reconstruction's reference numbers (5 digits)."""
    ref = MujocoReference(symgen.load_robot("xu2008"))
    assert ref.model.body_subtreemass[0] == pytest.approx(425.0, rel=1e-15)
    s = ref.evaluate([1.0, 0.0, 0.0, 0.0], np.zeros(6))
    np.testing.assert_allclose(s["p_e"], [2.12399, -0.01366, 0.67882], rtol=0, atol=6e-6)
    np.testing.assert_allclose(s["r_0"], [-0.06371, -0.00416, -0.04018], rtol=0, atol=6e-6)
    s = ref.evaluate([1.0, 0.0, 0.0, 0.0], np.radians([0, 47.72, -43.82, 0, -93.91, 0]))
    np.testing.assert_allclose(s["p_e"], [1.56068, -0.01366, 1.01712], rtol=0, atol=6e-6)
