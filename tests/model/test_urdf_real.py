"""symgen's URDF import against Pinocchio's own URDF parser and MuJoCo's own URDF import,
on real robots from the example-robot-data package (UR5: 6 joints; Panda: 7 joints plus a
mimic finger; Baxter: two 7-joint arms, a head joint and mimic grippers), each mounted on
a spacecraft base (tests/model/urdf_fixtures.py). Compared at N_STATES random states per
robot, per end effector: J_g, H_s, H, p_e, R_e, the base CoM and attitude.

Error measure: rel_err(A, B) = ||A - B||_max / max(1, ||B||_max), B the reference.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")
mujoco = pytest.importorskip("mujoco")

import symgen  # noqa: E402
from _helpers import WorstErrors, random_states, rel_err  # noqa: E402
from symgen.reference.mujoco_model import MujocoUrdfReference  # noqa: E402
from symgen.reference.pinocchio_model import PinocchioUrdfReference  # noqa: E402
from urdf_fixtures import PINOCCHIO_ONLY, REAL_ROBOTS, SPACECRAFT_MASS, spacecraft_urdf, urdf_path  # noqa: E402

REL_TOL = 1e-10
COM_ABS_TOL = 1e-12   # m: the system CoM each reference puts at the origin
N_STATES = 200
TERMS = ("r_0", "R_0", "p_e", "R_e", "Hs", "H", "Jg")


SMALL_TREE = Path(__file__).resolve().parents[1] / "data" / "urdf" / "small_tree.urdf"
# written here: continuous and prismatic joints, an oblique axis, a mimic with an offset
# across branches, rotated inertial frames, fixed links merged into the base and an arm
CASES = [r[0] for r in REAL_ROBOTS] + ["small_tree"]


def _mounted(rid, tmp_path) -> tuple[Path, list]:
    if rid == "small_tree":
        return spacecraft_urdf(SMALL_TREE, tmp_path / "small_tree_on_spacecraft.urdf"), ["tool", "payload", "finger"]
    rel, ees = next((r, e) for i, r, e in REAL_ROBOTS + PINOCCHIO_ONLY if i == rid)
    src = urdf_path(rel)
    if src is None:
        pytest.skip(f"example-robot-data has no {rel}")
    return spacecraft_urdf(src, tmp_path / f"{rid}_on_spacecraft.urdf"), ees


@pytest.mark.parametrize("rid", CASES)
def test_real_urdf_agrees_with_pinocchio_and_mujoco(rid, tmp_path):
    path, ees = _mounted(rid, tmp_path)
    robot = symgen.load_robot(path, ees)
    assert robot.end_effectors == ees and robot.base.mass > SPACECRAFT_MASS
    model = symgen.build(robot)
    refs = {"pinocchio": PinocchioUrdfReference(robot, path), "mujoco": MujocoUrdfReference(robot, path)}
    worst = {name: WorstErrors(f"{rid} (n={robot.n}, k={robot.k}) vs {name}") for name in refs}
    for q, th in random_states(robot, N_STATES, 77):
        for name, ref in refs.items():
            s = ref.evaluate(q, th)
            assert np.abs(s["com"]).max() < COM_ABS_TOL, (name, s["com"])
            worst[name].check_model(model, q, th, s, TERMS)
    for w in worst.values():
        w.assert_within(REL_TOL)


@pytest.mark.parametrize("rid", [r[0] for r in PINOCCHIO_ONLY])
def test_real_urdf_agrees_with_pinocchio(rid, tmp_path):
    path, ees = _mounted(rid, tmp_path)
    robot = symgen.load_robot(path, ees)
    model, ref = symgen.build(robot), PinocchioUrdfReference(robot, path)
    worst = WorstErrors(f"{rid} (n={robot.n}, k={robot.k}, {sum(l.mimic is not None for l in robot.links)} mimic) vs pinocchio")
    for q, th in random_states(robot, N_STATES, 78):
        s = ref.evaluate(q, th)
        assert np.abs(s["com"]).max() < COM_ABS_TOL, s["com"]
        worst.check_model(model, q, th, s, TERMS)
    worst.assert_within(REL_TOL)


def test_robots_are_what_the_issue_asks_for(tmp_path):
    """A 6-joint arm, a 7-joint arm with a mimic finger, a dual-arm robot with mimic grippers."""
    got = {}
    for rid, _, ees in REAL_ROBOTS:
        path, _ = _mounted(rid, tmp_path)
        r = symgen.load_robot(path, ees)
        got[rid] = (r.n, sum(l.mimic is not None for l in r.links))
    assert got["ur5"] == (6, 0)
    assert got["panda"] == (8, 1)          # 7 arm joints + the finger master; finger 2 mimics it
    assert got["baxter"] == (17, 2)        # 2 x 7 arm joints, head pan, 2 finger masters; 2 mimics


def test_real_urdf_comparison_can_fail(tmp_path):
    """A mimic multiplier edited in the file symgen reads (not in the references' file) shows."""
    path, ees = _mounted("panda", tmp_path)
    text = path.read_text()
    assert text.count('<mimic joint="panda_finger_joint1"/>') == 1
    other = tmp_path / "panda_other.urdf"
    other.write_text(text.replace('<mimic joint="panda_finger_joint1"/>',
                                  '<mimic joint="panda_finger_joint1" multiplier="-1"/>'))
    robot = symgen.load_robot(path, ees)
    wrong = symgen.build(symgen.load_robot(other, ees))
    ref = PinocchioUrdfReference(robot, path)
    q, th = next(random_states(robot, 1, 3))
    assert rel_err(np.array(wrong.Jg(q, th)), ref.evaluate(q, th)["Jg"]) > 1e3 * REL_TOL


# a rotor written as mass 0 with a rotational inertia, fixed to the moving link 'fore' (and one
# on the base): the inertia adds to its body's, with no CoM shift (Pinocchio's parser does so)
ROTORS = """
  <link name="rotor"><inertial><origin xyz="0.02 0 0" rpy="0.2 0.4 -0.3"/><mass value="0"/>
    <inertia ixx="0.05" ixy="0.01" ixz="0" iyy="0.07" iyz="0.002" izz="0.09"/></inertial></link>
  <joint name="rotor_mount" type="fixed"><parent link="fore"/><child link="rotor"/>
    <origin xyz="0.1 0.03 0" rpy="0.3 0 0.1"/></joint>
  <link name="wheel"><inertial><mass value="0"/><inertia ixx="0.4" ixy="0" ixz="0" iyy="0.4" iyz="0" izz="0.8"/></inertial></link>
  <joint name="wheel_mount" type="fixed"><parent link="base"/><child link="wheel"/><origin xyz="0 0.2 0"/></joint>
</robot>"""


def test_massless_inertial_adds_its_inertia(tmp_path):
    src = tmp_path / "small_tree_rotors.urdf"
    src.write_text(SMALL_TREE.read_text().replace("</robot>", ROTORS))
    path = spacecraft_urdf(src, tmp_path / "small_tree_rotors_on_spacecraft.urdf")
    ees = ["tool", "payload", "finger"]
    robot, plain = symgen.load_robot(path, ees), symgen.load_robot(_mounted("small_tree", tmp_path)[0], ees)
    # the comparison can fail: the rotors change the bodies' inertias, not their masses or CoMs
    fore = next(i for i, l in enumerate(robot.links) if l.name == "fore")
    assert robot.links[fore].body.mass == plain.links[fore].body.mass
    assert np.abs(robot.links[fore].body.inertia - plain.links[fore].body.inertia).max() > 0.04
    assert np.abs(robot.base.inertia - plain.base.inertia).max() > 0.3
    model, ref = symgen.build(robot), PinocchioUrdfReference(robot, path)
    worst = WorstErrors("small_tree with massless rotors vs pinocchio")
    for q, th in random_states(robot, 50, 79):
        s = ref.evaluate(q, th)
        assert np.abs(s["com"]).max() < COM_ABS_TOL, s["com"]
        worst.check_model(model, q, th, s, TERMS)
    worst.assert_within(REL_TOL)
