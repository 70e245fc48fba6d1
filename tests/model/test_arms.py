"""A TOML base carrying URDF arms ([[arm]] tables): the robot equals the one URDF that
mounts the same arms on the same base by fixed joints (checked against Pinocchio's parse
of that URDF at N_STATES random states, 1e-10), and bad arm tables are one-line errors."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import symgen
from _helpers import WorstErrors, random_states
from symgen.robot import RobotError, parse_robot_text

SMALL_TREE = Path(__file__).resolve().parents[1] / "data" / "urdf" / "small_tree.urdf"
REL_TOL = 1e-10
N_STATES = 200
BASE = dict(mass=500.0, ixx=50.0, iyy=55.0, izz=60.0, ixy=0.5, ixz=-0.3, iyz=0.2)
MOUNTS = [("left_", [0.8, 0.3, 0.5], [0.0, 90.0, 0.0], ["tool"]),
          ("right_", [0.8, -0.3, 0.5], [10.0, 90.0, 30.0], ["tool", "finger"])]


def _toml(urdf: Path, mounts=MOUNTS) -> str:
    b = BASE
    out = ['name = "servicer"', "[base]", f"mass = {b['mass']}",
           "inertia = { " + ", ".join(f"{k} = {b[k]}" for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")) + " }"]
    for prefix, xyz, rpy, ees in mounts:
        out += ["", "[[arm]]", f'urdf = "{urdf}"', f"mount = {{ xyz = {xyz}, rpy = {rpy} }}",
                "end_effector = [" + ", ".join(f'"{e}"' for e in ees) + "]", f'prefix = "{prefix}"']
    return "\n".join(out) + "\n"


def _combined_urdf(out: Path) -> Path:
    """The same robot as one URDF: a base link, each arm's links and joints renamed with its
    prefix and its root fixed to the base at the mount (rpy in rad)."""
    from lxml import etree

    b = BASE
    robot = etree.fromstring(
        f'<robot name="servicer"><link name="base"><inertial><origin xyz="0 0 0" rpy="0 0 0"/>'
        f'<mass value="{b["mass"]}"/><inertia ixx="{b["ixx"]}" iyy="{b["iyy"]}" izz="{b["izz"]}" '
        f'ixy="{b["ixy"]}" ixz="{b["ixz"]}" iyz="{b["iyz"]}"/></inertial></link></robot>')
    for prefix, xyz, rpy, _ in MOUNTS:
        arm = etree.parse(str(SMALL_TREE)).getroot()
        for el in list(arm.iter("visual")):
            el.getparent().remove(el)
        for el in arm.iter("link", "joint"):
            el.set("name", prefix + el.get("name"))
        for el in arm.iter("parent", "child"):
            el.set("link", prefix + el.get("link"))
        for el in arm.iter("mimic"):
            el.set("joint", prefix + el.get("joint"))
        robot.extend(list(arm))
        robot.append(etree.fromstring(
            f'<joint name="{prefix}mount" type="fixed"><parent link="base"/><child link="{prefix}base"/>'
            f'<origin xyz="{" ".join(map(repr, xyz))}" rpy="{" ".join(repr(float(x)) for x in np.radians(rpy))}"/></joint>'))
    out.write_bytes(etree.tostring(robot, pretty_print=True))
    return out


def test_arms_on_a_base_match_pinocchio_on_the_combined_urdf(tmp_path):
    pytest.importorskip("pinocchio")
    from symgen.reference.pinocchio_model import PinocchioUrdfReference

    robot = parse_robot_text(_toml(SMALL_TREE), str(tmp_path / "servicer.toml"))
    assert robot.end_effectors == ["left_tool", "right_tool", "right_finger"]
    assert robot.n == 6 and robot.k == 3 and len(robot.links) == 8
    combined = _combined_urdf(tmp_path / "servicer.urdf")
    same = symgen.load_robot(combined, robot.end_effectors)
    assert same.joint_names == robot.joint_names
    model, ref = symgen.build(robot), PinocchioUrdfReference(robot, combined)
    worst = WorstErrors("servicer (TOML base + 2 URDF arms) vs Pinocchio on the combined URDF")
    for q, th in random_states(robot, N_STATES, 8):
        worst.check_model(model, q, th, ref.evaluate(q, th), ("r_0", "R_0", "p_e", "R_e", "Hs", "H", "Jg"))
    worst.assert_within(REL_TOL)


def test_relative_urdf_path(tmp_path):
    (tmp_path / "arms").mkdir()
    (tmp_path / "arms" / "small_tree.urdf").write_text(SMALL_TREE.read_text())
    toml = tmp_path / "servicer.toml"
    toml.write_text(_toml(Path("arms/small_tree.urdf")))
    assert symgen.load_robot(toml).k == 3


@pytest.mark.parametrize("edit,field,reason", [
    (('prefix = "right_"', 'prefix = "left_"'), "arm[1].prefix", "give the arms different prefixes"),
    (('end_effector = ["tool"]', 'end_effector = ["toool"]'), "arm[0].end_effector",
     "small_tree.urdf (did you mean 'tool'? any of its links can be one)"),
    # an audit: a single UR or Kinova arm (a link named "base") was told "give the arms different prefixes"
    (('prefix = "left_"', 'prefix = ""'), "arm[0].prefix",
     "link 'base' of small_tree.urdf (with prefix '') is the name of the base's own link ('base'): give this arm a "
     "prefix"),
    (("mount = { xyz = [0.8, 0.3, 0.5]", "mount = { xyz = [0.8, 0.3]"), "arm[0].mount.xyz", "must have 3 entries"),
    (('name = "servicer"', 'name = "servicer"\n[[link]]\nname = "x"'), "link", "describes its links and end effectors in the arms"),
])
def test_bad_arm_tables(edit, field, reason, tmp_path):
    text = _toml(SMALL_TREE)
    assert text.count(edit[0]) == 1
    with pytest.raises(RobotError) as e:
        parse_robot_text(text.replace(*edit), "servicer.toml")
    assert any(f == field and reason in why for f, why in e.value.problems), e.value.problems


def test_the_base_tables_and_the_arms_problems_are_reported_together():
    """An audit: a [base] inertia without its products of inertia was reported alone; the
    arms' problems came one fix later."""
    text = _toml(SMALL_TREE).replace(", ixy = 0.5, ixz = -0.3, iyz = 0.2", "").replace('["tool"]', '["toool"]', 1)
    with pytest.raises(RobotError) as e:
        parse_robot_text(text, "servicer.toml")
    fields = [f for f, _ in e.value.problems]
    assert fields == ["base.inertia.ixy", "base.inertia.ixz", "base.inertia.iyz", "arm[0].end_effector"], \
        e.value.problems


def test_a_broken_arm_urdf_is_reported_with_the_tomls_own_problems(tmp_path):
    """A re-audit: an arm URDF that is no XML hid the [base] table's and the other arms'
    problems (only its own line was printed)."""
    bad = tmp_path / "bad.urdf"
    bad.write_text(SMALL_TREE.read_text().replace("</robot>", "</robo"))
    text = _toml(SMALL_TREE).replace(f"mass = {BASE['mass']}", "mass = -5.0", 1)
    text = text.replace(f'urdf = "{SMALL_TREE}"', f'urdf = "{bad}"', 1).replace('["tool", "finger"]', '["tol"]', 1)
    assert text.count(str(bad)) == 1   # arm 0 broken, arm 1 a typo
    with pytest.raises(RobotError) as e:
        parse_robot_text(text, "servicer.toml")
    lines = e.value.lines()
    assert [x.split(": ")[1] for x in lines[:2]] == ["base.mass", "arm[1].end_effector"], lines
    assert len(lines) == 3 and lines[2].startswith(f"{bad}: <xml>: not well-formed XML"), lines


def test_missing_and_bad_arm_urdf(tmp_path):
    with pytest.raises(RobotError) as e:
        parse_robot_text(_toml(tmp_path / "none.urdf"), "servicer.toml")
    assert e.value.problems[0][0] == "arm[0].urdf" and "does not exist" in e.value.problems[0][1]
    bad = tmp_path / "bad.urdf"
    bad.write_text(SMALL_TREE.read_text().replace("</robot>", "</robo"))
    with pytest.raises(RobotError) as e:
        parse_robot_text(_toml(bad), "servicer.toml")
    assert e.value.lines()[0].startswith(f"{bad}: <xml>: not well-formed XML")


@pytest.mark.parametrize("lock", [["shoulder"], ["slide", "elbow"]])
def test_locked_joints_equal_the_free_robot_at_zero(lock, tmp_path):
    """An arm with `lock` joints equals the unlocked robot with those joints at 0 (and a
    mimic joint of a locked master at its offset): the other columns of J_g, H_s, H, p_e and
    R_e (not r_0: a locked body next to the base merges into it and moves the base CoM)."""
    mounts = [MOUNTS[0][:3] + (["fore", "finger"],)]
    free = parse_robot_text(_toml(SMALL_TREE, mounts), "free.toml")
    text = _toml(SMALL_TREE, mounts).replace('prefix = "left_"', 'prefix = "left_"\nlock = [' + ", ".join(f'"{x}"' for x in lock) + "]")
    locked = parse_robot_text(text, "locked.toml")
    keep = [i for i, nm in enumerate(free.joint_names) if nm.removeprefix("left_") not in lock]
    assert locked.joint_names == [free.joint_names[i] for i in keep] and locked.n == free.n - len(lock)
    mf, ml = symgen.build(free), symgen.build(locked)
    worst = 0.0
    for q, th in random_states(locked, 20, 4):
        th_free = np.zeros(free.n)
        th_free[keep] = th
        a, b = mf.step(quat=q, theta=th_free), ml.step(quat=q, theta=th)
        for name in ("Hs", "p_e", "R_e"):
            worst = max(worst, float(np.abs(np.array(a[name]) - np.array(b[name])).max()))
        for name in ("H", "Jg"):
            worst = max(worst, float(np.abs(np.array(a[name])[:, keep] - np.array(b[name])).max()))
    assert worst < 1e-12, worst


def test_lock_names_a_moving_joint():
    text = _toml(SMALL_TREE).replace('prefix = "left_"', 'prefix = "left_"\nlock = ["tool_frame"]')
    with pytest.raises(RobotError) as e:
        parse_robot_text(text, "servicer.toml")
    assert e.value.problems[0][0] == "arm[0].lock" and "'tool_frame' is not a revolute" in e.value.problems[0][1]
    # a joint listed twice (an audit's ["j2", "j2"], passed without a word): a typo for another
    text = _toml(SMALL_TREE).replace('prefix = "left_"', 'prefix = "left_"\nlock = ["elbow", "elbow"]')
    with pytest.raises(RobotError) as e:
        parse_robot_text(text, "servicer.toml")
    assert e.value.problems == [("arm[0].lock", "'elbow' is listed twice (a typo for another joint?)")], e.value.problems


def test_an_arm_whose_root_link_or_a_joint_is_named_mount(tmp_path):
    """The fixed joint that mounts an arm is named `mount` (with the prefix): a root link of
    that name (a common one) was refused as a name clash with it ("joint name 'left_mount' ...
    is also in arm[0]", one arm only), and so was a joint of that name. Links and joints are
    separate name spaces (as in URDF); the mount joint takes another name if the arm has a
    joint called mount."""
    text = SMALL_TREE.read_text()
    root_mount = tmp_path / "root_mount.urdf"
    root_mount.write_text(text.replace('"base"', '"mount"'))
    joint_mount = tmp_path / "joint_mount.urdf"
    joint_mount.write_text(text.replace('name="shoulder"', 'name="mount"').replace('joint="shoulder"', 'joint="mount"'))
    plain = symgen.load_robot(_write_toml(tmp_path, "plain.toml", SMALL_TREE))
    for urdf in (root_mount, joint_mount):
        robot = symgen.load_robot(_write_toml(tmp_path, urdf.stem + ".toml", urdf))
        assert robot.n == plain.n and robot.k == plain.k
        np.testing.assert_allclose(robot.masses, plain.masses)
    assert "left_mount" in symgen.load_robot(_write_toml(tmp_path, "j.toml", joint_mount)).joint_names


def _write_toml(folder: Path, name: str, urdf: Path) -> Path:
    p = folder / name
    p.write_text(_toml(urdf))
    return p


def test_a_shared_prefix_is_one_line_per_pair_of_arms(tmp_path):
    """Two arms of one URDF with the same prefix: one problem naming how many names clash and
    a few of them (there were 20 lines, one per name, one of them symgen's own mount
    joint); two different URDFs without a prefix mount without a clash of the mount joints."""
    text = _toml(SMALL_TREE).replace('prefix = "right_"', 'prefix = "left_"')
    with pytest.raises(RobotError) as e:
        parse_robot_text(text, str(tmp_path / "s.toml"))
    assert len(e.value.problems) == 1, e.value.problems
    field, why = e.value.problems[0]
    assert field == "arm[1].prefix" and "also in arm[0]" in why and "more" in why and "mount" not in why, why
    import re

    copies = []
    for tag in ("a", "b"):   # the same arm under names of its own: no prefix needed
        text = re.sub(r'(name|link|joint)="([^"]+)"', lambda m: f'{m.group(1)}="{tag}_{m.group(2)}"',
                      SMALL_TREE.read_text())
        copies.append(tmp_path / f"{tag}.urdf")
        copies[-1].write_text(text)
    mounts = [("", MOUNTS[0][1], MOUNTS[0][2], ["a_tool"]), ("", MOUNTS[1][1], MOUNTS[1][2], ["b_tool"])]
    two = "\n".join(_toml(copies[0], mounts[:1]).splitlines() + _toml(copies[1], mounts[1:]).splitlines()[4:]) + "\n"
    robot = parse_robot_text(two, str(tmp_path / "two.toml"))
    assert robot.end_effectors == ["a_tool", "b_tool"] and robot.n == 6


def test_three_arms_of_one_prefix_are_reported_together(tmp_path):
    """A clash in arm[1] no longer hides arm[2]'s: each arm that repeats a prefix is a line."""
    three = MOUNTS + [("left_", [0.8, 0.0, -0.5], [0.0, 0.0, 0.0], ["tool"])]
    text = _toml(SMALL_TREE, three).replace('prefix = "right_"', 'prefix = "left_"')
    with pytest.raises(RobotError) as e:
        parse_robot_text(text, str(tmp_path / "s.toml"))
    assert [f for f, _ in e.value.problems] == ["arm[1].prefix", "arm[2].prefix"], e.value.problems
