"""The symbolic model (CasADi Functions) against the independent numpy reference
(symgen/reference/numpy_model.py), and against momentum conservation and finite differences.

Robots: the paper robot xu2008, random valid robots (through the file format) with
n = 1..8, revolute and prismatic joints, and random kinematic trees with mimic joints and
several end effectors.
"""
from __future__ import annotations

import zlib

import numpy as np
import pytest

import symgen
from symgen.random_robot import random_robot_file, random_tree_file
from symgen.reference.numpy_model import axis_quat_matrix, kinematics, numpy_model, quat_matrix

# Relative error of a model output A against the reference B at one state:
#     ||A - B||_max / max(1, ||B||_max)  <= STATE_TOL
# (absolute for entries of order one or smaller, relative for large ones such as H_s).
STATE_TOL = 1e-10
N_STATES = 200        # random states per robot for the Function-vs-reference comparison
N_DYN_STATES = 25     # states per robot for the momentum and finite-difference checks

# Momentum check: the summed momentum of all bodies must vanish relative to the scale of
# the individual terms, sum_i (|I_i w_i| + m_i |r_i| |v_i|) (resp. sum_i m_i |v_i| for P).
# The body velocities come from complex-step derivatives (exact to round-off), so this is
# a round-off tolerance.
MOMENTUM_TOL = 1e-12
# J_g against a central difference of p_e / R_e along qdot (step FD_STEP, error O(h^2) plus
# round-off eps/h): ||Jg qdot - FD||_max / max(1, ||Jg qdot||_max) <= FD_TOL.
FD_STEP = 1e-5
FD_TOL = 1e-8
CS_STEP = 1e-30       # complex step

# (label, loader): random robots chosen by seed to mix revolute and prismatic joints; the
# joint pattern is asserted in test_robot_set_covers_joint_types.
ROBOTS = {
    "xu2008": lambda: symgen.load_robot("xu2008"),
    "n1_r": lambda: random_robot_file(1, 0, prismatic=True),       # r
    "n1_p": lambda: random_robot_file(1, 1, prismatic=True),       # p
    "n2_pr": lambda: random_robot_file(2, 1, prismatic=True),      # pr
    "n3_rrr": lambda: random_robot_file(3, 0, prismatic=False),
    "n4_rrrp": lambda: random_robot_file(4, 2, prismatic=True),
    "n5_rrrpr": lambda: random_robot_file(5, 2, prismatic=True),
    "n6_rrrprp": lambda: random_robot_file(6, 2, prismatic=True),
    "n6_rrrrrr": lambda: random_robot_file(6, 5, prismatic=False),
    "n7_prrrrpr": lambda: random_robot_file(7, 1, prismatic=True),
    "n8_rrrprprr": lambda: random_robot_file(8, 2, prismatic=True),
    "tree8_pm": lambda: random_tree_file(8, 11, prismatic=True, mimic=True),        # explicit end effectors
    "tree7_m": lambda: random_tree_file(7, 12, prismatic=False, mimic=True, effectors=False),  # leaves
}

_CACHE: dict = {}


def robot_and_model(label):
    if label not in _CACHE:
        robot = ROBOTS[label]()
        _CACHE[label] = (robot, symgen.build(robot))
    return _CACHE[label]


def random_states(robot, count, seed):
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(count, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    th = rng.uniform(robot.lower_limits, robot.upper_limits, size=(count, robot.n))
    return q, th


def rel_err(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape, (a.shape, b.shape)
    return float(np.abs(a - b).max() / max(1.0, np.abs(b).max()))


def eval_mapped(fn, q, th):
    """Evaluate a casadi Function at all states at once; returns {output: [array per state]}."""
    count = q.shape[0]
    res = fn.map(count)(q.T, th.T)
    res = res if isinstance(res, (list, tuple)) else [res]
    out = {}
    for i, name in enumerate(fn.name_out()):
        arr = np.array(res[i])
        cols = fn.size2_out(i)
        out[name] = [arr[:, s * cols:(s + 1) * cols] for s in range(count)]
    return out


def as_column(x):
    x = np.asarray(x, float)
    return x.reshape(-1, 1) if x.ndim == 1 else x


def test_robot_set_covers_joint_types():
    """Each random robot's label names its joint pattern (r revolute, p prismatic)."""
    patterns = {label: "".join(l.joint[0] for l in robot_and_model(label)[0].links) for label in ROBOTS}
    for label, pat in patterns.items():
        if label != "xu2008" and not label.startswith("tree"):
            assert pat == label.split("_")[1], (label, pat)
    assert patterns["xu2008"] == "rrrrrr"
    trees = [robot_and_model(label)[0] for label in ROBOTS if label.startswith("tree")]
    assert all(r.k > 1 and r.n < len(r.links) for r in trees)
    assert sum("p" in p for p in patterns.values()) >= 5
    assert {len(p) for p in patterns.values()} == set(range(1, 9))


# ----------------------------------------------------------------- Functions vs reference


@pytest.mark.parametrize("label", list(ROBOTS))
def test_functions_match_numpy_reference(label):
    robot, model = robot_and_model(label)
    q, th = random_states(robot, N_STATES, seed=zlib.crc32(label.encode()))
    refs = [numpy_model(robot, q[s], th[s]) for s in range(N_STATES)]
    worst = {}
    checked = set()
    for fname, fn in model.functions.items():
        assert fn.name_in() == ["quat", "theta"]
        vals = eval_mapped(fn, q, th)
        for out, arrs in vals.items():
            checked.add(out)
            worst[f"{fname}.{out}"] = max(rel_err(arrs[s], as_column(refs[s][out])) for s in range(N_STATES))
    # every output of every Function was compared, and the reference covers them all
    assert checked == set(refs[0])
    bad = {k: v for k, v in worst.items() if not v <= STATE_TOL}
    assert not bad, f"{label}: outputs above {STATE_TOL}: {bad}"
    print(f"{label}: worst relative error {max(worst.values()):.3g} ({max(worst, key=worst.get)})")


@pytest.mark.parametrize("label", ["xu2008", "n5_rrrpr"])
def test_denormalised_quaternion_is_normalised(label):
    """The model documents R(q / |q|): a scaled quaternion gives the same outputs."""
    robot, model = robot_and_model(label)
    q, th = random_states(robot, 20, seed=7)
    scale = np.random.default_rng(8).uniform(0.9, 1.1, size=(20, 1))
    vals = eval_mapped(model.step, q * scale, th)
    for s in range(20):
        ref = numpy_model(robot, q[s], th[s])
        for out, arrs in vals.items():
            assert rel_err(arrs[s], as_column(ref[out])) <= STATE_TOL, (s, out)


def test_reference_is_not_trivially_equal():
    """The comparison is sensitive: perturbing one link mass changes H_s and J_g far above
    STATE_TOL (guards against a comparison that cannot fail)."""
    import dataclasses

    robot, model = robot_and_model("n4_rrrp")
    q, th = random_states(robot, 1, seed=3)
    links = list(robot.links)
    links[2] = dataclasses.replace(links[2], body=dataclasses.replace(links[2].body, mass=links[2].body.mass * 1.001))
    other = dataclasses.replace(robot, links=tuple(links))
    ref = numpy_model(other, q[0], th[0])
    sym = eval_mapped(model.step, q, th)
    assert rel_err(sym["Hs"][0], ref["Hs"]) > 1e3 * STATE_TOL
    assert rel_err(sym["Jg"][0], ref["Jg"]) > 1e3 * STATE_TOL


# ----------------------------------------------------------------- momentum conservation


def _vee(w):
    return np.array([w[2, 1] - w[1, 2], w[0, 2] - w[2, 0], w[1, 0] - w[0, 1]]) / 2


def _moving_poses(robot, R0, theta, w0, qdot, t):
    """Poses at time t (may be complex) with the base turning at w0 (inertial frame) and the
    joints moving at qdot."""
    nw = np.linalg.norm(w0)
    Rt = axis_quat_matrix(w0 / nw, nw * t) @ R0
    return kinematics(robot, Rt, theta + qdot * t)


@pytest.mark.parametrize("label", list(ROBOTS))
def test_momentum_is_conserved(label):
    """qdot random, base velocity from eq. (6) (the symbolic J_lm_v, J_lm_w): the summed
    linear and angular momentum of all bodies about the system CoM is zero. Each body's CoM
    velocity and angular velocity come from complex-step derivatives of the reference poses."""
    robot, model = robot_and_model(label)
    q, th = random_states(robot, N_DYN_STATES, seed=11)
    rng = np.random.default_rng(12)
    qdot = rng.uniform(-1, 1, size=(N_DYN_STATES, robot.n)) * robot.rate_limits
    sym = eval_mapped(model.step, q, th)
    jlm_v = eval_mapped(model.Jlm_v, q, th)["Jlm_v"]
    masses = robot.masses
    inertias = [robot.base.inertia] + [l.body.inertia for l in robot.links]
    worst_P = worst_L = worst_v0 = 0.0
    for s in range(N_DYN_STATES):
        w0 = sym["Jlm_w"][s] @ qdot[s]
        v0 = jlm_v[s] @ qdot[s]
        kin0 = kinematics(robot, quat_matrix(q[s]), th[s])
        kin = _moving_poses(robot, kin0["R_0"], th[s], w0, qdot[s], 1j * CS_STEP)
        # positions (system-CoM frame) and orientations of bodies 0..n, and their rates
        pos = [kin0["r_0"]] + list(kin0["r"].T)
        rot = [kin0["R_0"]] + kin0["A"]
        dpos = [kin["r_0"].imag / CS_STEP] + list(kin["r"].imag.T / CS_STEP)
        drot = [kin["R_0"].imag / CS_STEP] + [a.imag / CS_STEP for a in kin["A"]]
        # the origin stays the system CoM: the base CoM moves exactly as eq. (6) says
        worst_v0 = max(worst_v0, rel_err(dpos[0], v0))
        # body velocities: the base moves at v0 (eq. 6), the bodies relative to it
        vel = [v0 + (dpos[i] - dpos[0]) for i in range(len(robot.links) + 1)]
        omg = [_vee(drot[i] @ rot[i].T) for i in range(len(robot.links) + 1)]
        assert np.allclose(omg[0], w0, rtol=0, atol=1e-13 * max(1, np.abs(w0).max()))
        P = sum(masses[i] * vel[i] for i in range(len(robot.links) + 1))
        L = sum(rot[i] @ inertias[i] @ rot[i].T @ omg[i] + masses[i] * np.cross(pos[i], vel[i])
                for i in range(len(robot.links) + 1))
        scale_P = sum(masses[i] * np.linalg.norm(vel[i]) for i in range(len(robot.links) + 1))
        scale_L = sum(np.linalg.norm(rot[i] @ inertias[i] @ rot[i].T @ omg[i])
                      + masses[i] * np.linalg.norm(pos[i]) * np.linalg.norm(vel[i]) for i in range(len(robot.links) + 1))
        worst_P = max(worst_P, np.abs(P).max() / scale_P)
        worst_L = max(worst_L, np.abs(L).max() / scale_L)
    print(f"{label}: |P|/scale {worst_P:.3g}, |L|/scale {worst_L:.3g}, v0 err {worst_v0:.3g}")
    assert worst_P <= MOMENTUM_TOL
    assert worst_L <= MOMENTUM_TOL
    assert worst_v0 <= STATE_TOL


def test_momentum_check_detects_a_wrong_base_rate():
    """Sanity of the check above: a base angular velocity 1 % off leaves momentum far above
    MOMENTUM_TOL."""
    robot, model = robot_and_model("xu2008")
    q, th = random_states(robot, 1, seed=5)
    qdot = np.full(robot.n, 0.1)
    w0 = 1.01 * np.array(model.Jlm_w(quat=q[0], theta=th[0])["Jlm_w"]) @ qdot
    kin0 = kinematics(robot, quat_matrix(q[0]), th[0])
    kin = _moving_poses(robot, kin0["R_0"], th[0], w0, qdot, 1j * CS_STEP)
    inertias = [robot.base.inertia] + [l.body.inertia for l in robot.links]
    pos = [kin0["r_0"]] + list(kin0["r"].T)
    rot = [kin0["R_0"]] + kin0["A"]
    vel = [kin["r_0"].imag / CS_STEP] + list(kin["r"].imag.T / CS_STEP)
    drot = [kin["R_0"].imag / CS_STEP] + [a.imag / CS_STEP for a in kin["A"]]
    L = sum(rot[i] @ inertias[i] @ rot[i].T @ _vee(drot[i] @ rot[i].T) + robot.masses[i] * np.cross(pos[i], vel[i])
            for i in range(robot.n + 1))
    assert np.abs(L).max() > 1e-6


# ----------------------------------------------------------------- J_g by finite differences


def _quat_step(q, w, t):
    """q(t) for a constant inertial angular velocity w: q(t) = [cos(|w|t/2), sin(|w|t/2) w/|w|] * q."""
    nw = np.linalg.norm(w)
    dq = np.concatenate([[np.cos(nw * t / 2)], np.sin(nw * t / 2) * w / nw])
    a0, av = dq[0], dq[1:]
    b0, bv = q[0], q[1:]
    return np.concatenate([[a0 * b0 - av @ bv], a0 * bv + b0 * av + np.cross(av, bv)])


@pytest.mark.parametrize("label", list(ROBOTS))
def test_jg_matches_central_difference(label):
    """[v_e; w_e] = J_g qdot against a central difference of the symbolic fk's p_e and R_e
    along qdot, with the base attitude turning at w_0 = J_lm_w qdot (eq. 6). The base
    position follows from the CoM condition, so p_e is the inertial end-effector position."""
    robot, model = robot_and_model(label)
    q, th = random_states(robot, N_DYN_STATES, seed=21)
    rng = np.random.default_rng(22)
    qdot = rng.uniform(-1, 1, size=(N_DYN_STATES, robot.n)) * robot.rate_limits
    sym = eval_mapped(model.step, q, th)
    h = FD_STEP
    qp = np.array([_quat_step(q[s], sym["Jlm_w"][s] @ qdot[s], h) for s in range(N_DYN_STATES)])
    qm = np.array([_quat_step(q[s], sym["Jlm_w"][s] @ qdot[s], -h) for s in range(N_DYN_STATES)])
    fp = eval_mapped(model.fk, qp, th + h * qdot)
    fm = eval_mapped(model.fk, qm, th - h * qdot)
    worst = 0.0
    for s in range(N_DYN_STATES):
        fd = []
        for e in range(robot.k):   # row blocks [v_e; w_e] per end effector
            R = slice(3 * e, 3 * e + 3)
            fd.append((fp["p_e"][s][:, e] - fm["p_e"][s][:, e]) / (2 * h))
            fd.append(_vee((fp["R_e"][s][:, R] - fm["R_e"][s][:, R]) / (2 * h) @ sym["R_e"][s][:, R].T))
        twist = sym["Jg"][s] @ qdot[s]
        worst = max(worst, rel_err(np.concatenate(fd), twist))
    print(f"{label}: J_g vs central difference {worst:.3g}")
    assert worst <= FD_TOL
