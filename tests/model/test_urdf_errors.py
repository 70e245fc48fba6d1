"""Bad URDF input (issue 11 point 7): each case is one line `symgen check: FILE: ELEMENT:
REASON` on stderr, exit code 1, no traceback, and `symgen generate` writes nothing.

The cases edit tests/data/urdf/small_tree.urdf, a valid tree (each edited text occurs once
in it)."""
from __future__ import annotations

from pathlib import Path

import pytest

from symgen.cli import main
from symgen.robot import RobotError, load_robot

VALID = (Path(__file__).resolve().parents[1] / "data" / "urdf" / "small_tree.urdf").read_text()
FINGER_INERTIAL = '''<inertial>
      <origin xyz="0.0 0.0 0.05" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.001" iyy="0.001" izz="0.0005" ixy="0.0" ixz="0.0" iyz="0.0"/>
    </inertial>'''
STRAY = '''  <link name="stray">
    <inertial><mass value="1.0"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
</robot>'''
LOOP = '''  <link name="a"/>
  <link name="b"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint>
</robot>'''

# (id, (old, new) replaced once, expected element, expected words in the reason, end effectors)
CASES = [
    ("xml-does-not-parse", ("</robot>", "</robo"), "<xml>", "not well-formed XML", None),
    ("moved-link-without-inertial", (FINGER_INERTIAL, ""), '<link name="finger">', "is moved by joint 'finger_joint' but has no <inertial>", None),
    ("joint-cycle", ("</robot>", LOOP), '<joint name="ba">', "joint cycle", None),
    ("root-is-a-child", ('<parent link="upper"/>\n    <child link="fore"/>', '<parent link="upper"/>\n    <child link="base"/>'),
     '<joint name="elbow">', "joint cycle: links 'base', 'payload', 'upper'", None),
    ("two-roots", ("</robot>", STRAY), "<robot>", "two roots: links 'base', 'stray'", None),
    ("missing-child-link", ('<child link="slider"/>', '<child link="slidr"/>'), '<joint name="slide">', "child link 'slidr' does not exist", None),
    ("missing-parent-link", ('<parent link="slider"/>', '<parent link="sliderr"/>'), '<joint name="finger_joint">', "parent link 'sliderr' does not exist", None),
    ("unknown-joint-type", ('name="elbow" type="continuous"', 'name="elbow" type="ball"'), '<joint name="elbow">', "unknown joint type 'ball'", None),
    ("floating-inside", ('name="elbow" type="continuous"', 'name="elbow" type="floating"'), '<joint name="elbow">', "floating joints are not supported inside the tree", None),
    ("planar-inside", ('name="slide" type="prismatic"', 'name="slide" type="planar"'), '<joint name="slide">', "planar joints are not supported", None),
    ("mimic-master-missing", ('<mimic joint="shoulder"', '<mimic joint="shouldr"'), '<joint name="finger_joint"><mimic>', "master joint 'shouldr' does not exist", None),
    ("mimic-master-is-mimic", ('<axis xyz="0.3 0.4 1.2"/>', '<axis xyz="0.3 0.4 1.2"/>\n    <mimic joint="elbow"/>'),
     '<joint name="finger_joint"><mimic>', "master joint 'shoulder' is itself a mimic joint", None),
    ("non-spd-inertia", ('ixx="0.02" iyy="0.03"', 'ixx="-0.02" iyy="0.03"'), '<link name="fore"><inertial>', "not positive semi-definite", None),
    ("triangle-inequality", ('ixx="0.02" iyy="0.03" izz="0.02"', 'ixx="0.01" iyy="0.03" izz="0.01"'), '<link name="fore"><inertial>', "triangle inequality", None),
    ("unknown-end-effector", None, "end effector 'gripper'", "no link named 'gripper' in the URDF", ["tool", "gripper"]),
    ("revolute-without-limit", ('<limit lower="-0.2" upper="0.3" velocity="0.1" effort="50"/>', ""), '<joint name="slide"><limit>', "needs <limit lower=... upper=...>", None),
    ("zero-axis", ('<axis xyz="1 0 0"/>', '<axis xyz="0 0 0"/>'), '<joint name="finger_joint"><axis>', "non-zero", None),
    ("axis-of-four", ('<axis xyz="0.3 0.4 1.2"/>', '<axis xyz="0.3 0.4 1.2 0"/>'), '<joint name="shoulder"><axis>', "3 numbers expected, got 4", None),
    ("axis-of-two", ('<axis xyz="0.3 0.4 1.2"/>', '<axis xyz="0.3 0.4"/>'), '<joint name="shoulder"><axis>', "3 numbers expected, got 2", None),
    ("nan-joint-origin", ('<origin xyz="0.5 0.0 0.4" rpy="0 0.3 0"/>', '<origin xyz="0.5 nan 0.4" rpy="0 0.3 0"/>'),
     '<joint name="shoulder"><origin>', "must be finite", None),
    ("inf-joint-rpy", ('<origin xyz="0.5 0.0 0.4" rpy="0 0.3 0"/>', '<origin xyz="0.5 0.0 0.4" rpy="0 inf 0"/>'),
     '<joint name="shoulder"><origin>', "must be finite", None),
    ("mass-not-a-number", ('<mass value="4.0"/>', '<mass value="heavy"/>'), '<link name="upper"><inertial><mass>', "value='heavy': not a number", None),
    ("origin-of-two", ('<origin xyz="0.5 0.0 0.4" rpy="0 0.3 0"/>', '<origin xyz="0.5 0.4" rpy="0 0.3 0"/>'),
     '<joint name="shoulder"><origin>', "xyz='0.5 0.4': 3 numbers expected, got 2", None),
    ("limit-not-a-number", ('<limit lower="-2.5" upper="2.5"', '<limit lower="low" upper="2.5"'), '<joint name="shoulder"><limit>', "lower='low': not a number", None),
    ("mimic-not-a-number", ('multiplier="-0.5"', 'multiplier="two"'), '<joint name="finger_joint"><mimic>', "multiplier='two': not a number", None),
    ("link-without-name", ('<link name="upper">', '<link>'), "<link>", "has no name attribute", None),
    ("inf-fixed-joint-origin", ('<origin xyz="-0.4 0.2 0.3" rpy="0.3 -0.1 0.2"/>', '<origin xyz="-0.4 0.2 inf" rpy="0.3 -0.1 0.2"/>'),
     '<joint name="payload_mount"><origin>', "must be finite", None),
    # required attributes (yourdfpy read a missing mass as 0 kg and a missing moment as 1)
    ("mass-without-value", ('<mass value="200.0"/>', '<mass/>'), '<link name="base"><inertial><mass>',
     "value missing (the URDF format requires it)", None),
    ("inertia-without-ixx", ('<inertia ixx="20.0" iyy="22.0"', '<inertia iyy="22.0"'),
     '<link name="base"><inertial><inertia>', "ixx missing (the URDF format requires it)", None),
]


def _case(rid):
    return next(c for c in CASES if c[0] == rid)


def _write(tmp_path, rid) -> Path:
    _, edit, *_ = _case(rid)
    text = VALID
    if edit is not None:
        assert VALID.count(edit[0]) == 1, edit[0]
        text = VALID.replace(*edit)
    path = tmp_path / f"{rid}.urdf"
    path.write_text(text)
    return path


def test_valid_file_loads_with_its_limits_masses_and_names():
    import math

    import numpy as np

    from symgen.urdf import CONTINUOUS_RANGE, c_identifier

    robot = load_robot(Path(__file__).resolve().parents[1] / "data" / "urdf" / "small_tree.urdf")
    assert robot.n == 3 and robot.joint_names == ["shoulder", "elbow", "slide"]
    assert [l.name for l in robot.links] == ["upper", "fore", "slider", "finger"]
    assert robot.end_effectors == ["fore", "finger"]                      # the leaf bodies
    # shoulder's own [-2.5, 2.5], cut to where its mimic finger (q = -0.5 q_s + 0.1) stays in
    # the finger's own [-1, 1]: q_s in [-1.8, 2.2]; the finger's velocity 1.0 / 0.5 leaves 0.5
    np.testing.assert_allclose(robot.lower_limits, [-1.8, -CONTINUOUS_RANGE, -0.2], rtol=1e-15)
    np.testing.assert_allclose(robot.upper_limits, [2.2, CONTINUOUS_RANGE, 0.3], rtol=1e-15)
    np.testing.assert_array_equal(robot.rate_limits, [0.5, 0.8, 0.1])
    finger = robot.links[3]
    assert (finger.mimic.master, finger.mimic.multiplier, finger.mimic.offset) == (0, -0.5, 0.1)
    assert np.allclose(finger.limits, (-1.0, 1.0), rtol=0, atol=1e-15) and finger.rate_limit == 0.25
    assert robot.base.mass == 220.0                                       # base + the fixed payload
    assert math.isclose(np.linalg.norm(robot.links[0].axis), 1.0, rel_tol=1e-15)
    assert robot.name == "small_tree" and c_identifier("symgen-arm") == "r_symgen_arm"


@pytest.mark.parametrize("rid", [c[0] for c in CASES])
def test_bad_urdf_is_one_line_naming_file_element_reason(rid, tmp_path, capsys):
    _, _, element, reason, ees = _case(rid)
    path = _write(tmp_path, rid)
    ee_args = [a for e in (ees or []) for a in ("--end-effector", e)]
    assert main(["check", str(path), *ee_args]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert err[0].startswith(f"symgen check: {path}: {element}: "), err[0]
    assert reason in err[0], err[0]
    assert "Traceback" not in err[0]
    with pytest.raises(RobotError):
        load_robot(path, ees)


@pytest.mark.parametrize("rid", ["xml-does-not-parse", "joint-cycle", "non-spd-inertia"])
def test_generate_writes_nothing(rid, tmp_path, capsys):
    path = _write(tmp_path, rid)
    out = tmp_path / "out"
    assert main(["generate", str(path), "--out", str(out)]) == 1
    assert not out.exists()
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_missing_urdf_file(tmp_path, capsys):
    assert main(["check", str(tmp_path / "nothere.urdf")]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "does not exist" in err[0]


def test_a_world_link_with_a_floating_joint_marks_the_base(tmp_path):
    """A massless root "world" whose only joint is floating is dropped; a floating joint
    anywhere else stays an error."""
    import numpy as np

    world = VALID.replace('<link name="base">', '<link name="world"/>\n  <joint name="float" type="floating">'
                          '<parent link="world"/><child link="base"/></joint>\n  <link name="base">')
    path = tmp_path / "world.urdf"
    path.write_text(world)
    a, b = load_robot(path), load_robot(Path(__file__).resolve().parents[1] / "data" / "urdf" / "small_tree.urdf")
    assert a.joint_names == b.joint_names and a.base.mass == b.base.mass
    np.testing.assert_array_equal(a.base.inertia, b.base.inertia)
    heavy = tmp_path / "heavy_world.urdf"
    heavy.write_text(world.replace('<link name="world"/>', '<link name="world"><inertial><mass value="1"/>'
                                   '<inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>'))
    # an audit: these said "not supported inside the tree" of a joint at the root
    with pytest.raises(RobotError, match="<joint name=\"float\">: a floating joint from root link 'world' is dropped "
                                         "with that link only when it is massless and this is its only joint, but "
                                         "it has mass: "):
        load_robot(heavy)
    busy = tmp_path / "busy_world.urdf"
    busy.write_text(world.replace('<link name="base">', '<link name="mast"><inertial><mass value="1"/><inertia '
                                  'ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>\n  <joint '
                                  'name="w_mast" type="fixed"><parent link="world"/><child link="mast"/></joint>\n  '
                                  '<link name="base">', 1))
    with pytest.raises(RobotError, match="only joint, but it has 1 other joint: "):
        load_robot(busy)


def test_a_mimic_joints_own_limits_narrow_its_master(tmp_path):
    """finger (q = -0.5 q_shoulder + 0.1) with velocity 0.1: shoulder's rate limit becomes
    0.1 / 0.5 = 0.2 (from 0.5), so the planner keeps the finger within its own velocity;
    limits that no shoulder position meets are left out (the master's range stands)."""
    import numpy as np

    old = '<limit lower="-1.0" upper="1.0" velocity="1.0" effort="1"/>'
    assert VALID.count(old) == 1
    path = tmp_path / "slow_finger.urdf"
    path.write_text(VALID.replace(old, '<limit lower="-1.0" upper="1.0" velocity="0.1" effort="1"/>'))
    robot = load_robot(path)
    np.testing.assert_allclose(robot.rate_limits, [0.2, 0.8, 0.1], rtol=1e-15)
    assert robot.links[3].rate_limit == 0.1
    path.write_text(VALID.replace(old, '<limit lower="5.0" upper="6.0" velocity="1.0" effort="1"/>'))
    np.testing.assert_array_equal(load_robot(path).lower_limits[:1], [-2.5])


def test_check_names_the_fixed_frames_that_are_not_end_effectors(capsys):
    """A URDF's default end effector is its leaf body's link frame (l7 here), not the tool
    frame on a fixed joint below it (an audit's robot planned 0.1 m short of its tool): check
    names the default and the merged links that --end-effector can select."""
    from symgen.cli import main

    path = Path(__file__).resolve().parents[1] / "data" / "urdf" / "arm7_slide.urdf"
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out
    assert "frames     end effector l7; links merged by fixed joints, end effectors only with --end-effector " \
           "LINK: tool\n" in out, out
    assert main(["check", str(path), "--end-effector", "tool"]) == 0
    assert "\nframes " not in capsys.readouterr().out   # tool is the end effector: nothing else merged
    assert main(["check", "xu2008"]) == 0
    assert "\nframes " not in capsys.readouterr().out   # a TOML robot has no merged links


def test_check_lists_no_frames_of_a_toml_robots_arm_urdf(tmp_path, capsys):
    """A TOML robot's [[arm]] URDF (its fixed tool frame merged) listed that frame as an
    --end-effector the TOML robot then refused ("no end effector or link named 'tool'")."""
    from symgen.cli import main

    arm = Path(__file__).resolve().parents[1] / "data" / "urdf" / "arm7_slide.urdf"
    (tmp_path / "sat.toml").write_text(
        'name = "sat"\n[base]\nmass = 100.0\ninertia = { ixx = 10.0, iyy = 10.0, izz = 10.0, ixy = 0.0, '
        f'ixz = 0.0, iyz = 0.0 }}\n[[arm]]\nurdf = "{arm}"\nmount = {{ xyz = [0.5, 0.0, 0.0] }}\n')
    assert main(["check", str(tmp_path / "sat.toml")]) == 1     # no end_effector: one line, not two
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "arm[0].end_effector: missing field" in err, err
    with open(tmp_path / "sat.toml", "a") as f:
        f.write('end_effector = "l7"\n')
    assert main(["check", str(tmp_path / "sat.toml")]) == 0, capsys.readouterr().err
    assert "\nframes " not in capsys.readouterr().out


def test_an_unknown_end_effector_names_the_closest_link_and_the_childless_ones(capsys):
    """The list gave the leaf links of the moving joints ('fore', 'finger'), not the tool
    frames fixed to them ('tool'), which are what one usually names; and no suggestion."""
    from symgen.cli import main

    path = Path(__file__).resolve().parents[1] / "data" / "urdf" / "small_tree.urdf"
    assert main(["check", str(path), "--end-effector", "tol"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert "end effector 'tol': no link named 'tol' in the URDF (did you mean 'tool'? links without children: " \
           "'payload', 'tool', 'finger'; any link can be one)" in err, err
    assert main(["check", str(path), "--end-effector", "gripper"]) == 1
    assert "did you mean" not in capsys.readouterr().err    # nothing close: no guess


def test_check_warns_of_an_rpy_in_degrees(tmp_path, capsys):
    """An audit's URDF origin rpy="90 0 0" (degrees; the format takes radians) passed check
    silently: it is a warning now (valid, exit 0), naming the element."""
    old = '<origin xyz="0.5 0.0 0.4" rpy="0 0.3 0"/>'
    assert VALID.count(old) == 1
    path = tmp_path / "deg.urdf"
    err = _checked(path, VALID.replace(old, '<origin xyz="0.5 0.0 0.4" rpy="90 0.3 0"/>'), capsys)
    assert err == (f"symgen check: warning: {path}: <joint name=\"shoulder\"><origin>: rpy='90 0.3 0' beyond a "
                   "full turn: degrees where the URDF format takes radians?\n"), err
    assert _checked(path, VALID, capsys) == ""


def _checked(path, text, capsys) -> str:
    """`symgen check` of `text` written to `path`: exit 0 (warnings are no errors); its stderr."""
    from symgen.cli import main

    path.write_text(text)
    assert main(["check", str(path)]) == 0
    return capsys.readouterr().err


def test_check_warns_of_a_urdf_range_in_degrees_and_not_of_a_small_one_in_radians(tmp_path, capsys):
    """An audit: a URDF's correct +-0.05 rad range got "radians where degrees are expected"
    (the TOML [[link]] rule), and a range written in degrees (+-170, read as 27 turns) none.
    A URDF's, and a TOML base's [[arm]] URDF's, range beyond +-2 turns is the warning now;
    a small one is none; a continuous joint's own range is none."""
    from symgen.cli import main

    arm = (Path(__file__).resolve().parents[1] / "data" / "urdf" / "arm7_slide.urdf").read_text()
    old = '<limit lower="-2.9" upper="2.9" velocity="1.0" effort="100"/>'
    assert arm.count(old) == 1
    path = tmp_path / "deg.urdf"
    err = _checked(path, arm.replace(old, '<limit lower="-170" upper="170" velocity="1.0" effort="100"/>'), capsys)
    assert err == (f"symgen check: warning: {path}: j1: revolute range [-170, 170] rad, beyond +-2 turns: "
                   "degrees where the URDF format takes radians?\n"), err
    assert _checked(path, arm.replace(old, '<limit lower="-0.05" upper="0.05" velocity="1.0" effort="100"/>'),
                    capsys) == ""
    sat = tmp_path / "sat.toml"
    sat.write_text('name = "sat"\n[base]\nmass = 100.0\ninertia = { ixx = 10.0, iyy = 10.0, izz = 10.0, ixy = 0.0, '
                   f'ixz = 0.0, iyz = 0.0 }}\n[[arm]]\nurdf = "{path}"\nmount = {{ xyz = [0.5, 0.0, 0.0] }}\nend_effector = "l7"\n')
    assert main(["check", str(sat)]) == 0
    assert capsys.readouterr().err == ""
    path.write_text(arm.replace(old, '<limit lower="-90" upper="90" velocity="1.0" effort="100"/>'))
    assert main(["check", str(sat)]) == 0
    assert "j1: revolute range [-90, 90] rad, beyond +-2 turns" in capsys.readouterr().err
    # an [[arm]] mount rpy in radians (an audit's [0, 1.5707963, 0]: 1.6 deg), not in degrees
    path.write_text(arm)
    for rpy, warned in (("[0.0, 1.5707963, 0.0]", True), ("[0.0, 90.0, 0.0]", False), ("[0.0, 1.5, 0.0]", False)):
        sat.write_text(sat.read_text().replace("mount = { xyz = [0.5, 0.0, 0.0] }",
                                               f"mount = {{ xyz = [0.5, 0.0, 0.0], rpy = {rpy} }}"))
        err = _checked(sat, sat.read_text(), capsys)
        assert (err == f"symgen check: warning: {sat}: arm[0].mount.rpy: {rpy} deg: radians where a robot TOML "
                       "file takes degrees ([0.0, 89.999998, 0.0] deg?)\n") if warned else err == "", err
        sat.write_text(sat.read_text().replace(f", rpy = {rpy}", ""))
    # an [[arm]] without its mount: one line (it was two, the second "must be a table, got NoneType")
    sat.write_text(sat.read_text().replace("mount = { xyz = [0.5, 0.0, 0.0] }\n", ""))
    assert main(["check", str(sat)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "arm[0].mount: missing field" in err, err


def test_check_shows_a_negative_mimic_offset_with_its_sign(tmp_path, capsys):
    """`check` showed a negative offset as "+ -5.72958 deg" (an audit)."""
    from symgen.cli import main

    old = '<mimic joint="shoulder" multiplier="-0.5" offset="0.1"/>'
    assert VALID.count(old) == 1
    for offset, shown in (("0.1", "+ 5.72958 deg"), ("-0.1", "- 5.72958 deg")):
        path = tmp_path / "m.urdf"
        path.write_text(VALID.replace(old, old.replace('"0.1"', f'"{offset}"')))
        assert main(["check", str(path)]) == 0
        assert f"\nmimic      finger_joint = -0.5 * shoulder {shown}\n" in capsys.readouterr().out


def test_check_warns_of_lengths_in_millimetres_and_quotes_a_non_printable_path(tmp_path, capsys):
    """An audit: a URDF's xyz written in mm (an end effector 570 m away) passed check
    silently, and the new warnings printed a path holding a newline over two lines."""
    import re

    mm = re.sub(r'xyz="([^"]*)"', lambda m: 'xyz="' + " ".join(f"{1000 * float(w):g}" for w in m.group(1).split())
                + '"', VALID)
    assert mm != VALID
    path = tmp_path / "mm.urdf"
    err = _checked(path, mm, capsys)
    assert "<lengths>: a point of the robot is " in err and "beyond 100 m: millimetres where metres are expected?" in err, err
    odd = tmp_path / "new\nline"
    odd.mkdir()
    err = _checked(odd / "mm.urdf", mm, capsys)
    assert err.count("\n") == 1 and f"symgen check: warning: {str(odd / 'mm.urdf')!r}: <lengths>" in err, err
    assert _checked(path, VALID, capsys) == ""
