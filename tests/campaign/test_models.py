"""A campaign's robot variants (symgen/campaign/models.py) on any robot: a payload merged into
the end effector's body and mass errors per body, here on a URDF tree with a mimic joint,
fixed links merged into bodies and an end effector on a fixed tool frame
(tests/data/urdf/small_tree.urdf). The reference is independent of symgen's merge: the
same URDF with the payload as a link of its own, fixed to the end effector's link, and
every inertial scaled by its body's draw, parsed by Pinocchio (free flyer, mimic), compared
at N_STATES random states: r_0, R_0, p_e, R_e, Hs, H, J_g within REL_TOL (rel_err of
tests/_helpers.py)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import symgen
from _helpers import WorstErrors, random_states
from symgen.campaign.models import robot_text, variant
from symgen.robot import parse_robot_text

SMALL_TREE = Path(__file__).resolve().parents[1] / "data" / "urdf" / "small_tree.urdf"
REL_TOL = 1e-10
N_STATES = 60
TERMS = ("r_0", "R_0", "p_e", "R_e", "Hs", "H", "Jg")
# each URDF link's body (0 = the base; i = robot.links[i - 1]): the fixed links merged into one
BODY_OF = {"base": "base", "payload": "base", "upper": "upper", "fore": "fore", "tool": "fore",
           "slider": "slider", "finger": "finger"}


def _reference_urdf(out: Path, scale: dict, payload) -> Path:
    """small_tree.urdf with every inertial's mass and inertia times scale[its body], and the
    payload (mass, inertia, com from the tool point, in tool's frame: docs/campaigns.md) as a
    link fixed to tool (a frame fixed to fore, turned by rpy (0, 90 deg, 0))."""
    from lxml import etree

    tree = etree.parse(str(SMALL_TREE))
    root = tree.getroot()
    for link in root.findall("link"):
        f = float(scale[BODY_OF[link.get("name")]])
        inertial = link.find("inertial")
        if inertial is None:
            continue
        m = inertial.find("mass")
        m.set("value", repr(float(m.get("value")) * f))
        ine = inertial.find("inertia")
        for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"):
            ine.set(k, repr(float(ine.get(k)) * f))
    mass, I, com = payload
    xyz = " ".join(repr(float(x)) for x in com)
    inertia = " ".join(f'{k}="{float(I[i, j])!r}"' for k, (i, j) in
                       zip(("ixx", "iyy", "izz", "ixy", "ixz", "iyz"), ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))))
    for el in etree.fromstring(
            f'<x><link name="carried"><inertial><origin xyz="{xyz}" rpy="0 0 0"/><mass value="{mass!r}"/>'
            f'<inertia {inertia}/></inertial></link><joint name="carried_mount" type="fixed"><parent link="tool"/>'
            f'<child link="carried"/><origin xyz="0 0 0" rpy="0 0 0"/></joint></x>'):
        root.append(el)
    tree.write(str(out))
    return out


def test_a_payload_and_mass_errors_on_a_urdf_tree_match_pinocchio_on_the_edited_urdf(tmp_path):
    pytest.importorskip("pinocchio")
    pytest.importorskip("lxml")
    from symgen.reference.pinocchio_model import PinocchioUrdfReference

    robot = symgen.load_robot(SMALL_TREE, ["tool"])
    names = ["base"] + [l.name for l in robot.links]
    assert names == ["base", "upper", "fore", "slider", "finger"] and robot.n == 3   # finger: a mimic
    rng = np.random.default_rng(5)
    rel = rng.uniform(-0.3, 0.3, len(names))          # one draw per body: the base and every link (L + 1)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    payload = (3.5, q @ np.diag([0.02, 0.03, 0.04]) @ q.T, np.array([0.05, -0.02, 0.1]))
    v = variant(robot, payload=payload, mass_rel=rel, inertia_rel=rel, label="test")
    assert v.joint_names == robot.joint_names and v.end_effectors == ["tool"]
    assert v.total_mass == pytest.approx(float(np.sum(robot.masses * (1 + rel))) + payload[0], rel=1e-14)
    ref = PinocchioUrdfReference(v, _reference_urdf(tmp_path / "edited.urdf", dict(zip(names, 1 + rel)), payload))
    model = symgen.build(v)
    worst = WorstErrors("small_tree variant (payload + mass errors) vs Pinocchio on the edited URDF")
    for quat, th in random_states(v, N_STATES, 3):
        worst.check_model(model, quat, th, ref.evaluate(quat, th), TERMS)
    worst.assert_within(REL_TOL)
    # and the comparison can fail: the variant without its payload is another robot
    bare = variant(robot, mass_rel=rel, inertia_rel=rel, label="no payload")
    miss = WorstErrors("the variant without the payload")
    for quat, th in random_states(v, 3, 3):
        miss.check_model(symgen.build(bare), quat, th, ref.evaluate(quat, th), ("Hs",))
    assert miss.worst["Hs"] > 1e-3, miss.worst


def test_a_variant_is_the_robot_file_it_writes():
    """The worst runs' folders hold a variant as robot.toml: it parses to the variant itself
    (joint names, end effector, every float), so a rerun plans the same robot."""
    robot = symgen.load_robot(SMALL_TREE, ["tool"])
    v = variant(robot, payload=(1.0, np.eye(3) * 1e-3, np.zeros(3)), label="run 7")
    text = robot_text(v)
    assert text.startswith("# small_tree variant: run 7\n")
    again = parse_robot_text(text, "robot.toml")
    assert again.content_sha256() == v.content_sha256() and again.joint_names == ["shoulder", "elbow", "slide"]


def test_a_payload_that_leaves_the_body_massless_is_refused():
    robot = symgen.load_robot(SMALL_TREE, ["tool"])
    with pytest.raises(ValueError, match="end effector's link fore with mass"):
        variant(robot, payload=(-2.0, np.zeros((3, 3)), np.zeros(3)))


def test_a_variant_of_a_urdf_whose_mimic_comes_before_its_master():
    """A re-audit: a URDF whose mimic joint is listed before its master (tiago_pro) could not
    be written as a robot file (a [[link]] mimic had to name an earlier link), so its payload
    and mass-error campaigns were refused. The file's mimic may name a later link now."""
    robot = symgen.load_robot(SMALL_TREE.parent / "mimic_first.urdf", ["fa"])
    fb = next(i for i, l in enumerate(robot.links) if l.name == "fb")
    assert robot.links[fb].mimic is not None and robot.links[fb].mimic.master > fb
    v = variant(robot, mass_rel=np.full(len(robot.links) + 1, 0.1), label="mimic first")
    back = parse_robot_text(robot_text(v), "robot.toml")
    assert back.links[fb].mimic.master == robot.links[fb].mimic.master and back.links[fb].limits == (-1.0, 1.0)
    assert back.joint_names == robot.joint_names and back.total_mass == pytest.approx(1.1 * robot.total_mass)
