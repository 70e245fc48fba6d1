"""Kinematic trees, mimic joints and several end effectors: the CasADi model against the
numpy reference, Pinocchio (built from the Robot) and MuJoCo (the MJCF of symgen.mjcf),
on random trees with and without prismatic and mimic joints; and the TOML tree format.

Error measure: rel_err(A, B) = ||A - B||_max / max(1, ||B||_max), B the reference.
"""
from __future__ import annotations

import numpy as np
import pytest

import symgen
from _helpers import TWO_LINK_ROBOT, WorstErrors, random_states, rel_err
from symgen.random_robot import random_tree, random_tree_file
from symgen.robot_toml import robot_to_toml
from symgen.reference.numpy_model import numpy_model
from symgen.robot import RobotError, parse_robot_text

REL_TOL = 1e-10   # rel_err bound for every compared quantity
N_STATES = 200    # random states per tree

# (id, links, prismatic, mimic, explicit end effectors, seed)
TREES = [
    ("tree_r", 7, False, False, False, 1),
    ("tree_p", 8, True, False, True, 2),
    ("tree_m", 8, False, True, True, 3),
    ("tree_pm", 9, True, True, False, 4),
    ("tree_pm_ee", 10, True, True, True, 5),
]
ALL = ("r_0", "R_0", "r", "p_e", "R_e", "Jg", "Jlm_v", "Jlm_w", "Hs", "H", "Jm", "Jb", "JTw", "Hw", "Hwphi", "Gv", "Gw")


def _tree(rid):
    _, L, pr, mi, ee, seed = next(t for t in TREES if t[0] == rid)
    return random_tree_file(L, seed, pr, mi, ee)


def test_trees_cover_branches_mimic_prismatic_and_several_end_effectors():
    robots = [_tree(t[0]) for t in TREES]
    assert all(len(set(r.tree.parents)) < len(r.links) for r in robots)          # some link has two children
    assert sum(l.mimic is not None for r in robots for l in r.links) >= 4
    assert sum(l.joint == "prismatic" for r in robots for l in r.links) >= 4
    assert all(r.k >= 2 for r in robots)
    assert any(r.n < len(r.links) for r in robots)


@pytest.mark.parametrize("rid", [t[0] for t in TREES])
def test_tree_agrees_with_numpy_pinocchio_and_mujoco(rid):
    pytest.importorskip("pinocchio")
    pytest.importorskip("mujoco")
    from symgen.reference.mujoco_model import MujocoReference
    from symgen.reference.pinocchio_model import PinocchioReference

    robot = _tree(rid)
    model = symgen.build(robot)
    pin_ref, mj_ref = PinocchioReference(robot), MujocoReference(robot)
    worst = {name: WorstErrors(f"{rid} vs {name}") for name in ("numpy", "pinocchio", "mujoco")}
    for q, th in random_states(robot, N_STATES, 300 + len(rid)):
        worst["numpy"].check_model(model, q, th, numpy_model(robot, q, th), ALL)
        worst["pinocchio"].check_model(model, q, th, vars(pin_ref.evaluate(q, th)),
                                       ("r_0", "R_0", "r", "p_e", "R_e", "Hs", "H", "Jg", "Jlm_v", "Jlm_w"))
        worst["mujoco"].check_model(model, q, th, mj_ref.evaluate(q, th))
    for w in worst.values():
        w.assert_within(REL_TOL)


def test_tree_comparison_can_fail():
    """A mimic multiplier changed in the reference's robot shows up far above REL_TOL."""
    import dataclasses

    robot = _tree("tree_m")
    i = next(i for i, l in enumerate(robot.links) if l.mimic is not None)
    links = list(robot.links)
    links[i] = dataclasses.replace(links[i], mimic=dataclasses.replace(links[i].mimic, multiplier=links[i].mimic.multiplier * 1.01))
    other = dataclasses.replace(robot, links=tuple(links))
    model = symgen.build(robot)
    q, th = next(random_states(robot, 1, 9))
    assert rel_err(np.array(model.Jg(q, th)), numpy_model(other, q, th)["Jg"]) > 1e3 * REL_TOL


def test_multi_end_effector_shapes_and_row_blocks():
    """Jg 6k x n with row blocks [v_1; w_1; ...]; fk p_e 3 x k, R_e 3 x 3k; step likewise;
    each block equals the Jacobian of the robot with that end effector alone."""
    import dataclasses

    robot = _tree("tree_p")
    model = symgen.build(robot)
    n, k = robot.n, robot.k
    q, th = next(random_states(robot, 1, 4))
    step = model.step(quat=q, theta=th)
    assert np.array(step["Jg"]).shape == (6 * k, n)
    assert np.array(step["p_e"]).shape == (3, k) and np.array(step["R_e"]).shape == (3, 3 * k)
    assert np.array(model.Gv(q, th)).shape == np.array(model.Gw(q, th)).shape == (3 + 3 * k, n)
    assert np.array(model.Jm(q, th)).shape == (6 * k, n) and np.array(model.Jb(q, th)).shape == (6 * k, 6)
    fk = model.fk(quat=q, theta=th)
    L = len(robot.links)
    assert all(np.array(fk[x]).shape == (3, L) for x in ("p", "k", "r"))
    for j, e in enumerate(robot.end_effector_frames):
        alone = symgen.build(dataclasses.replace(robot, effectors=(e,)))
        assert alone.robot.k == 1
        np.testing.assert_array_equal(np.array(alone.Jg(q, th)), np.array(step["Jg"])[6 * j: 6 * j + 6])
        np.testing.assert_array_equal(np.array(alone.fk(q, th)[5]).ravel(), np.array(step["p_e"])[:, j])


def test_serial_file_is_a_one_end_effector_chain():
    robot = parse_robot_text(TWO_LINK_ROBOT)
    assert robot.tree.parents == [-1, 0] and robot.k == 1 and robot.end_effectors == ["L2"]
    assert robot.joint_names == ["L1", "L2"] and robot.n == 2
    e = robot.end_effector_frames[0]
    np.testing.assert_array_equal(e.offset, robot.links[1].b)
    np.testing.assert_array_equal(e.rotation, robot.ee_rotation)


def test_tree_file_round_trips():
    robot = random_tree(9, 5, prismatic=True, mimic=True)
    again = parse_robot_text(robot_to_toml(robot))
    assert again.tree.parents == robot.tree.parents and again.end_effectors == robot.end_effectors
    for a, b in zip(again.links, robot.links):   # the offset goes through degrees: last bits
        assert (a.mimic is None) == (b.mimic is None)
        if a.mimic is not None:
            assert (a.mimic.master, a.mimic.multiplier) == (b.mimic.master, b.mimic.multiplier)
            assert a.mimic.offset == pytest.approx(b.mimic.offset, rel=1e-15, abs=1e-17)
    q, th = next(random_states(robot, 1, 2))
    assert rel_err(numpy_model(robot, q, th)["Jg"], numpy_model(again, q, th)["Jg"]) < 1e-14


BRANCH = TWO_LINK_ROBOT.replace('[end_effector]\nrotation = "Rz(90) Rx(-90)"\n', "") + '''
[[link]]
name = "L3"
parent = "base"
attach = [-0.5, 0.0, 0.2]
joint = "revolute"
mass = 3.0
inertia = { ixx = 0.2, iyy = 0.2, izz = 0.1, ixy = 0.0, ixz = 0.0, iyz = 0.0 }
a = [0.0, 0.0, 0.1]
b = [0.0, 0.0, 0.2]
limits = [-90.0, 90.0]
rate_limit = 5.0

[[link]]
name = "L4"
mimic = { master = "L3", multiplier = -2.0, offset = 10.0 }
joint = "revolute"
mass = 1.0
inertia = { ixx = 0.02, iyy = 0.02, izz = 0.01, ixy = 0.0, ixz = 0.0, iyz = 0.0 }
a = [0.0, 0.0, 0.05]
b = [0.0, 0.0, 0.1]
'''


def test_branch_file_defaults():
    assert "end_effector" not in BRANCH
    robot = parse_robot_text(BRANCH)
    assert robot.tree.parents == [-1, 0, -1, 2]
    assert robot.end_effectors == ["L2", "L4"] and robot.k == 2     # every leaf link
    assert robot.joint_names == ["L1", "L2", "L3"] and robot.n == 3  # L4 follows L3
    m = robot.links[3].mimic
    assert (m.master, m.multiplier, m.offset) == (2, -2.0, pytest.approx(np.radians(10.0)))
    assert robot.links[3].limits == pytest.approx((np.radians(-170.0), np.radians(190.0)))
    np.testing.assert_array_equal(robot.tree.attach[2], [-0.5, 0.0, 0.2])
    np.testing.assert_array_equal(robot.tree.attach[1], robot.links[0].b)


def test_end_effector_array_form():
    text = BRANCH + '''
[[end_effector]]
name = "tool"
link = "L2"
offset = [0.1, 0.0, 0.0]
rotation = "Rz(90)"

[[end_effector]]
link = "base"
offset = [0.0, 0.0, 1.0]
'''
    robot = parse_robot_text(text)
    assert robot.end_effectors == ["tool", "base"]
    ref = numpy_model(robot, [1.0, 0.0, 0.0, 0.0], np.zeros(3))
    fk = symgen.build(robot).fk(quat=[1.0, 0.0, 0.0, 0.0], theta=np.zeros(3))
    np.testing.assert_allclose(np.array(fk["p_e"]), ref["p_e"], rtol=0, atol=1e-14)
    # the base end effector moves only with the base: its Jg block is the base's motion
    np.testing.assert_allclose(ref["p_e"][:, 1] - ref["r_0"], [0.0, 0.0, 1.0], atol=1e-15)


@pytest.mark.parametrize("edit,field,reason", [
    (('parent = "base"', 'parent = "L9"'), "link[2].parent", "must be 'base' or the name of a link listed before"),
    (('master = "L3"', 'master = "L7"'), "link[3].mimic.master", "must name a link of this robot, got 'L7'"),
    (('name = "L3"', 'name = "base"'), "link[2].name", "names the base"),
    (("a = [0.0, 0.0, 0.05]\n", "a = [0.0, 0.0, 0.05]\nlimits = [-1.0, 1.0]\n"), "link[3].limits", "no limits of its own"),
    (("attach = [-0.5, 0.0, 0.2]", "attach = [-0.5, 0.0]"), "link[2].attach", "must have 3 entries"),
    (("multiplier = -2.0", "multiplier = nan"), "link[3].mimic.multiplier", "must be finite"),
])
def test_tree_file_errors(edit, field, reason):
    assert BRANCH.count(edit[0]) == 1
    with pytest.raises(RobotError) as e:
        parse_robot_text(BRANCH.replace(*edit), "bad.toml")
    assert any(f == field and reason in why for f, why in e.value.problems), e.value.problems


def test_mimic_of_a_mimic_and_unknown_end_effector_link():
    text = BRANCH + '''
[[link]]
name = "L5"
mimic = { master = "L4" }
joint = "revolute"
mass = 1.0
inertia = { ixx = 0.02, iyy = 0.02, izz = 0.01, ixy = 0.0, ixz = 0.0, iyz = 0.0 }
a = [0.0, 0.0, 0.05]
b = [0.0, 0.0, 0.1]

[[end_effector]]
link = "L8"
'''
    with pytest.raises(RobotError) as e:
        parse_robot_text(text, "bad.toml")
    lines = e.value.lines()
    assert any("link[4].mimic.master: 'L4' is itself a mimic joint" in x for x in lines), lines
    assert any(x.startswith("bad.toml: end_effector[0].link: no link named 'L8'") for x in lines), lines


def test_load_robot_end_effectors_for_a_toml_file(tmp_path):
    path = tmp_path / "branch.toml"
    path.write_text(BRANCH)
    robot = symgen.load_robot(path, ["L4", "L1"])
    assert robot.end_effectors == ["L4", "L1"]
    e = robot.end_effector_frames[1]
    assert e.link == 0
    np.testing.assert_array_equal(e.offset, robot.links[0].b)
    with pytest.raises(RobotError) as err:
        symgen.load_robot(path, ["L1", "nope"])
    assert err.value.problems[0][0] == "end effector 'nope'" and "no end effector or link named" in err.value.problems[0][1]


def test_chain_lengths_bound_every_end_effector():
    """|p_e - r_0| <= robot.chain_lengths at random states (and the serial formula for xu2008)."""
    xu = symgen.load_robot("xu2008")
    serial = np.linalg.norm(xu.b0) + sum(np.linalg.norm(l.a) + np.linalg.norm(l.b) for l in xu.links)
    assert xu.chain_lengths == pytest.approx([serial], rel=1e-14)
    for rid in ("tree_p", "tree_pm_ee"):
        robot = _tree(rid)
        worst = 0.0
        for q, th in random_states(robot, 200, 5):
            ref = numpy_model(robot, q, th)
            d = np.linalg.norm(ref["p_e"].reshape(3, -1) - ref["r_0"][:, None], axis=0)
            worst = max(worst, float((d / robot.chain_lengths).max()))
        assert 0.3 < worst <= 1.0, (rid, worst)


def test_a_mimic_may_follow_a_link_listed_after_it():
    """A [[link]] mimic may name a later link (a URDF's loader order, written out by
    symgen.robot_toml): the same robot as with the master first; an unknown master and the
    link itself are one line each."""
    def text(first, second):
        return "\n".join(['name = "fwd"', "[base]", "mass = 100.0",
                          "inertia = { ixx = 10.0, iyy = 10.0, izz = 10.0, ixy = 0.0, ixz = 0.0, iyz = 0.0 }",
                          "b = [0.0, 0.0, 0.5]", first, second, ""])

    link = ('[[link]]\nname = "{name}"\njoint = "revolute"\nmass = 1.0\nparent = "base"\n'
            'inertia = {{ ixx = 0.02, iyy = 0.02, izz = 0.01, ixy = 0.0, ixz = 0.0, iyz = 0.0 }}\n'
            'a = [0.0, 0.0, 0.05]\nb = [0.0, 0.0, 0.1]\n{extra}')
    master = link.format(name="M", extra="limits = [-90.0, 60.0]\nrate_limit = 20.0\n")
    follower = link.format(name="F", extra='mimic = { master = "M", multiplier = -2.0, offset = 5.0 }\n')
    fwd = parse_robot_text(text(follower, master), "fwd.toml")
    f = fwd.links[0]
    assert f.mimic.master == 1 and fwd.n == 1 and fwd.joint_names == ["M"]
    assert np.allclose(np.degrees(f.limits), [-115.0, 185.0]) and np.isclose(np.degrees(f.rate_limit), 40.0)
    usual = parse_robot_text(text(master, follower), "usual.toml")
    assert np.allclose(np.degrees(usual.links[1].limits), np.degrees(f.limits))
    for bad, why in (('master = "M"', "must name a link of this robot, got 'Q'"),
                     ('master = "M"', "'F' is this link: a joint cannot follow itself")):
        wrong = follower.replace(bad, 'master = "Q"' if "'Q'" in why else 'master = "F"')
        with pytest.raises(RobotError) as e:
            parse_robot_text(text(wrong, master), "bad.toml")
        assert any(fld == "link[0].mimic.master" and why in w for fld, w in e.value.problems), e.value.problems
