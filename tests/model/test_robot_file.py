"""The robot file format: every malformed file is rejected with a RobotError whose message
names the file, the field path and the reason; valid files round-trip; robots load by name
and by path; `symgen check` prints the summary."""
from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from symgen.random_robot import random_robot
from symgen.robot_toml import robot_to_toml
from symgen.robot import RobotError, available_robots, load_robot, parse_robot_text

from _helpers import TWO_LINK_ROBOT

REPO = Path(__file__).resolve().parents[2]

VALID = TWO_LINK_ROBOT  # one revolute and one prismatic link, every optional field used

L1_INERTIA = "inertia = { ixx = 0.2, iyy = 0.2, izz = 0.1, ixy = 0.0, ixz = 0.0, iyz = 0.0 }"
L2_INERTIA = "inertia = { ixx = 0.05, iyy = 0.06, izz = 0.07, ixy = 0.0, ixz = 0.0, iyz = 0.0 }"
BASE_INERTIA = "inertia = { ixx = 10.0, iyy = 11.0, izz = 12.0, ixy = 0.1, ixz = 0.0, iyz = 0.0 }"
L2_ROT = "rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]"


def _no_links(text):
    head = text[: text.index("[[link]]")]
    return head.replace('description = "two-link test robot"\n', 'description = "x"\nlink = []\n')


def _without_links(text):
    return text[: text.index("[[link]]")]


# (id, edit, field path, reason): edit is (old, new) replaced exactly once, or a function.
CASES = [
    # missing / unknown fields
    ("top-missing-name", ('name = "testbot"\n', ""), "name", "missing field"),
    ("top-unknown", ('name = "testbot"\n', 'name = "testbot"\ncolour = "red"\n'), "colour", "unknown field"),
    ("top-missing-link", _without_links, "link", "missing field"),
    ("base-missing-mass", ("mass = 100.0\n", ""), "base.mass", "missing field"),
    ("base-unknown", ("b = [0.5, 0.0, 0.2]\n", "b = [0.5, 0.0, 0.2]\nbb = 1.0\n"), "base.bb", "unknown field"),
    ("link-missing-rate", ("rate_limit = 0.05\n", ""), "link[1].rate_limit", "missing field"),
    ("link-missing-joint", ('joint = "prismatic"\n', ""), "link[1].joint", "missing field"),
    ("link-unknown", ('name = "L1"\n', 'name = "L1"\ncolour = 3\n'), "link[0].colour", "unknown field"),
    ("inertia-missing", (L1_INERTIA, L1_INERTIA.replace(", iyz = 0.0", "")), "link[0].inertia.iyz", "missing field"),
    ("inertia-unknown", (BASE_INERTIA, BASE_INERTIA.replace(" }", ", ixx2 = 1.0 }")), "base.inertia.ixx2", "unknown field"),
    ("ee-unknown", ('rotation = "Rz(90) Rx(-90)"', 'rotation = "I"\nscale = 2'), "end_effector.scale", "unknown field"),
    # non-finite numbers
    ("nan-mass", ("mass = 5.0\n", "mass = nan\n"), "link[0].mass", "must be finite"),
    ("inf-vector", ("b = [0.5, 0.0, 0.2]", "b = [inf, 0.0, 0.2]"), "base.b[0]", "must be finite"),
    ("neg-inf-inertia", (L2_INERTIA, L2_INERTIA.replace("izz = 0.07", "izz = -inf")), "link[1].inertia.izz", "must be finite"),
    ("nan-rotation", (L2_ROT, L2_ROT.replace("[0.0, 0.0, 1.0]]", "[0.0, 0.0, nan]]")), "link[1].rotation[2][2]", "must be finite"),
    # an integer too large for a float once crashed with OverflowError; TOML integers are 64-bit
    ("huge-int", ("mass = 2.0\n", "mass = 1" + "0" * 400 + "\n"), "link[1].mass", "must be finite"),
    ("int-above-64-bit", ("mass = 100.0\n", f"mass = {2**63}\n"), "base.mass", "out of the 64-bit range"),
    ("inf-angle", ('rotation = "Rx(90)"', 'rotation = "Rx(1e999)"'), "link[0].rotation", "angle must be finite"),
    # mass properties
    ("mass-zero", ("mass = 2.0\n", "mass = 0.0\n"), "link[1].mass", "must be > 0"),
    ("mass-negative", ("mass = 100.0\n", "mass = -1\n"), "base.mass", "must be > 0"),
    ("inertia-not-pd", (L1_INERTIA, L1_INERTIA.replace("ixy = 0.0", "ixy = 0.3")), "link[0].inertia", "not positive definite"),
    ("inertia-zero", (L2_INERTIA, "inertia = { ixx = 0, iyy = 0, izz = 0, ixy = 0, ixz = 0, iyz = 0 }"), "link[1].inertia", "not positive definite"),
    ("inertia-triangle", (L1_INERTIA, L1_INERTIA.replace("izz = 0.1", "izz = 0.5")), "link[0].inertia", "triangle inequality"),
    ("inertia-not-table", (BASE_INERTIA, "inertia = 5.0"), "base.inertia", "must be a table"),
    # axes and rotations
    ("axis-zero", ("axis = [1.0, 0.0, 0.0]", "axis = [0.0, 0.0, 0.0]"), "link[1].axis", "zero length"),
    ("axis-non-unit", ("axis = [0.0, 0.0, 1.0]", "axis = [0.0, 0.0, 2.0]"), "link[0].axis", "must be a unit vector"),
    ("axis-slightly-non-unit", ("axis = [0.0, 0.0, 1.0]", "axis = [0.0, 0.0, 1.000001]"), "link[0].axis", "must be a unit vector"),
    ("rot-not-orthonormal", (L2_ROT, L2_ROT.replace("[[1.0, 0.0, 0.0]", "[[1.0, 0.1, 0.0]")), "link[1].rotation", "not orthonormal"),
    ("rot-reflection", (L2_ROT, L2_ROT.replace("[0.0, 0.0, 1.0]]", "[0.0, 0.0, -1.0]]")), "link[1].rotation", "determinant -1"),
    ("rot-rows", (L2_ROT, "rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]"), "link[1].rotation", "must have 3 rows"),
    ("rot-row-length", (L2_ROT, L2_ROT.replace("[0.0, 1.0, 0.0]", "[0.0, 1.0]")), "link[1].rotation[1]", "must have 3 entries"),
    ("rot-bad-letter", ('rotation = "Rx(90)"', 'rotation = "Rq(90)"'), "link[0].rotation", "cannot read rotation"),
    ("rot-trailing", ('rotation = "Rz(90) Rx(-90)"', 'rotation = "Rz(90) Rx(-90) junk"'), "end_effector.rotation", "cannot read rotation"),
    ("rot-bad-angle", ('rotation = "Rx(90)"', 'rotation = "Rx(1e)"'), "link[0].rotation", "bad angle"),
    ("rot-type", ('rotation = "Rx(90)"', "rotation = 90"), "link[0].rotation", "must be a rotation string"),
    # vectors and limits
    ("vector-short", ("a = [0.0, 0.0, 0.1]", "a = [0.0, 0.1]"), "link[0].a", "must have 3 entries, got 2"),
    ("vector-long", ("b = [0.2, 0.0, 0.0]", "b = [0.2, 0.0, 0.0, 0.0]"), "link[1].b", "must have 3 entries, got 4"),
    ("vector-not-list", ("b = [0.5, 0.0, 0.2]", "b = 0.5"), "base.b", "must be a list of 3 numbers"),
    ("limits-length", ("limits = [-0.3, 0.4]", "limits = [-0.3, 0.0, 0.4]"), "link[1].limits", "must have 2 entries, got 3"),
    ("limits-reversed", ("limits = [-180.0, 180.0]", "limits = [180.0, -180.0]"), "link[0].limits", "lower limit must be below"),
    ("limits-equal", ("limits = [-0.3, 0.4]", "limits = [0.4, 0.4]"), "link[1].limits", "lower limit must be below"),
    ("rate-zero", ("rate_limit = 10.0", "rate_limit = 0.0"), "link[0].rate_limit", "must be > 0"),
    ("rate-negative", ("rate_limit = 0.05", "rate_limit = -0.05"), "link[1].rate_limit", "must be > 0"),
    # structure, types, names
    ("n-zero", _no_links, "link", "at least one link (n = 0)"),
    ("link-not-array", lambda t: _no_links(t).replace("link = []", "link = 3"), "link", "must be an array of tables"),
    ("joint-type", ('joint = "revolute"', 'joint = "helical"'), "link[0].joint", "must be one of"),
    ("name-space", ('name = "testbot"', 'name = "test bot"'), "name", "must be a C identifier"),
    ("name-digit", ('name = "testbot"', 'name = "1bot"'), "name", "must be a C identifier"),
    ("name-number", ('name = "testbot"', "name = 7"), "name", "must be a C identifier"),
    ("link-name-number", ('name = "L2"', "name = 2"), "link[1].name", "must be a non-empty string"),
    ("joint-name-empty", ('name = "L2"', 'name = "L2"\njoint_name = " "'), "link[1].joint_name", "must be a non-empty string"),
    ("joint-name-twice", ('name = "L2"', 'name = "L2"\njoint_name = "L1"'), "link[1].joint_name",
     "the joint name 'L1' is also link[0]'s"),
    ("description-type", ('description = "two-link test robot"', "description = 1"), "description", "must be a string"),
    ("string-for-number", ("mass = 5.0\n", 'mass = "5.0"\n'), "link[0].mass", "must be a number, got '5.0'"),
    ("bool-for-number", ("rate_limit = 10.0", "rate_limit = true"), "link[0].rate_limit", "must be a number, got True"),
    ("bool-in-vector", ("b = [0.5, 0.0, 0.2]", "b = [false, 0.0, 0.2]"), "base.b[0]", "must be a number, got False"),
    ("string-in-inertia", (L2_INERTIA, L2_INERTIA.replace("ixz = 0.0", 'ixz = "0"')), "link[1].inertia.ixz", "must be a number"),
    ("invalid-toml", ("limits = [-0.3, 0.4]", "limits = [-0.3, 0.4"), "<toml>", "not valid TOML"),
    ("duplicate-key", ("mass = 2.0\n", "mass = 2.0\nmass = 3.0\n"), "<toml>", "not valid TOML"),
]


def _apply(edit, text):
    if callable(edit):
        return edit(text)
    old, new = edit
    assert text.count(old) == 1, f"test setup: {old!r} must occur once"
    return text.replace(old, new)


def test_valid_base_file_loads(tmp_path):
    path = tmp_path / "testbot.toml"
    path.write_text(VALID)
    robot = load_robot(path)
    assert robot.n == 2 and [l.joint for l in robot.links] == ["revolute", "prismatic"]
    assert robot.total_mass == pytest.approx(107.0)
    assert robot.links[0].limits == pytest.approx((-np.pi, np.pi))      # deg in the file
    assert robot.links[0].rate_limit == pytest.approx(np.radians(10.0))
    assert robot.links[1].limits == pytest.approx((-0.3, 0.4))          # m: not scaled
    assert robot.links[1].rate_limit == pytest.approx(0.05)
    assert np.allclose(robot.ee_rotation, [[0, 0, -1], [1, 0, 0], [0, -1, 0]], atol=1e-15)
    assert np.allclose(robot.links[0].rotation, [[1, 0, 0], [0, 0, -1], [0, 1, 0]], atol=1e-15)


assert len(CASES) >= 25


@pytest.mark.parametrize("edit,field,reason", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_malformed_file_is_rejected(tmp_path, edit, field, reason):
    path = tmp_path / "bad_robot.toml"
    path.write_text(_apply(edit, VALID))
    with pytest.raises(RobotError) as info:
        load_robot(path)
    err = info.value
    assert err.source == str(path)
    # one message line names the file, the field path and the reason
    lines = str(err).splitlines()
    hits = [ln for ln in lines if ln.strip().startswith(f"{path}: {field}: ") and reason in ln]
    assert hits, f"no line '{path}: {field}: ...{reason}...' in:\n{err}"
    assert any(f == field and reason in why for f, why in err.problems)


def test_all_problems_reported_together(tmp_path):
    text = VALID.replace("mass = 5.0\n", "mass = -5.0\n").replace("rate_limit = 0.05", "rate_limit = 0")
    text = text.replace('joint = "revolute"', 'joint = "ball"')
    path = tmp_path / "three_problems.toml"
    path.write_text(text)
    with pytest.raises(RobotError) as info:
        load_robot(path)
    fields = [f for f, _ in info.value.problems]
    assert {"link[0].mass", "link[1].rate_limit", "link[0].joint"} <= set(fields)


def test_parse_text_names_its_source():
    with pytest.raises(RobotError, match=r"my_source\.toml: link\[0\]\.mass: must be > 0"):
        parse_robot_text(VALID.replace("mass = 5.0\n", "mass = 0\n"), "my_source.toml")


# ----------------------------------------------------------------- valid files


def _assert_same_robot(a, b):
    assert a.name == b.name and a.description == b.description and a.n == b.n
    assert a.base.mass == b.base.mass
    assert np.array_equal(a.base.inertia, b.base.inertia) and np.array_equal(a.b0, b.b0)
    assert np.array_equal(a.ee_rotation, b.ee_rotation)
    for la, lb in zip(a.links, b.links):
        assert (la.name, la.joint) == (lb.name, lb.joint)
        for attr in ("axis", "rotation", "a", "b"):
            assert np.array_equal(getattr(la, attr), getattr(lb, attr)), attr
        assert la.body.mass == lb.body.mass and np.array_equal(la.body.inertia, lb.body.inertia)
        # limits go through deg -> rad for revolute joints: equal to round-off
        assert np.allclose(la.limits, lb.limits, rtol=1e-15, atol=0)
        assert la.rate_limit == pytest.approx(lb.rate_limit, rel=1e-15)


@pytest.mark.parametrize("n,seed,prismatic", [(1, 0, False), (3, 1, True), (6, 2, True), (8, 4, True)])
def test_round_trip_random_robot(n, seed, prismatic):
    robot = random_robot(n, seed, prismatic)
    text = robot_to_toml(robot)
    back = parse_robot_text(text, "<round trip>")
    _assert_same_robot(back, robot)
    assert robot_to_toml(back) == text  # the text is a fixed point too
    _assert_same_robot(parse_robot_text(robot_to_toml(back)), back)


def test_a_links_joint_name():
    """joint_name names a link's joint (a URDF's joint names, kept by symgen.robot_toml);
    default the link's name."""
    text = VALID.replace('name = "L2"', 'name = "L2"\njoint_name = "elbow"', 1)
    robot = parse_robot_text(text)
    assert robot.joint_names == ["L1", "elbow"] and robot.links[1].name == "L2"
    assert parse_robot_text(robot_to_toml(robot)).joint_names == ["L1", "elbow"]


def test_round_trip_paper_robot():
    robot = load_robot("xu2008")
    _assert_same_robot(parse_robot_text(robot_to_toml(robot), "<xu2008 round trip>"), robot)


def test_load_by_name_and_by_path(tmp_path):
    by_name = load_robot("xu2008")
    assert Path(by_name.source).name == "xu2008.toml"
    assert "xu2008" in available_robots()
    copy = tmp_path / "copy_of_xu2008.toml"
    copy.write_text(Path(by_name.source).read_text())
    by_path = load_robot(copy)
    by_str = load_robot(str(copy))
    assert by_path.source == str(copy) == by_str.source
    assert by_path.sha256 == by_name.sha256 == by_str.sha256 and len(by_name.sha256) == 64
    _assert_same_robot(by_path, by_name)


def test_unknown_robot_name_lists_shipped_robots():
    with pytest.raises(FileNotFoundError) as info:
        load_robot("no_such_robot")
    msg = str(info.value)
    assert "no_such_robot" in msg
    for name in available_robots():
        assert name in msg


def test_missing_robot_path(tmp_path):
    with pytest.raises(FileNotFoundError, match="does not exist"):
        load_robot(tmp_path / "missing.toml")


# ----------------------------------------------------------------- symgen check


def _floats(text):
    return [float(x) for x in re.findall(r"[-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?", text)]


def test_cli_check_paper_robot():
    res = subprocess.run([sys.executable, "-m", "symgen.cli", "check", "xu2008"], cwd=REPO,
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    out = res.stdout
    assert re.search(r"\bn = 6\b", out)
    assert re.search(r"total 425 kg", out)
    # docs/xu2008.md / the reconstruction: base CoM at [-0.06371, -0.00416, -0.04018] m in the
    # system-CoM frame, so the system CoM sits at +[0.06371, 0.00416, 0.04018] from the base CoM
    line = next(ln for ln in out.splitlines() if "system CoM offset" in ln)
    offset = _floats(line.split(":", 1)[1])[:3]
    assert np.allclose(offset, [0.06371, 0.00416, 0.04018], atol=1e-5), line
    line = next(ln for ln in out.splitlines() if "end effector at" in ln)
    assert np.allclose(_floats(line.split("at", 1)[1])[:3], [2.12399, -0.01366, 0.67882], atol=1e-5), line
    assert "C runtime  fits its default sizes" in out


def test_check_says_whether_the_c_runtime_holds_the_robot(capsys):
    """`check` accepted a 65-joint robot silently, which generate and the C backend refuse."""
    from symgen.check import c_runtime_fit

    assert c_runtime_fit(load_robot("dualarm")).startswith("fits with -DSYMGEN_MAX_N=")
    big = random_robot(65, seed=1)
    why = c_runtime_fit(big)
    assert why.startswith("beyond it: the arm has n = 65 joints; the C runtime supports at most SYMGEN_MAX_N = 64"), why


def test_check_prints_the_limits_and_warns_of_values_in_the_wrong_unit(tmp_path, capsys):
    """An audit's robot files with a revolute range written in radians (read as deg), a
    prismatic range in mm and a rate in mm/s passed `check` silently, and its summary showed
    no limits to spot them in. Each joint's range and rate limit is now a line of the
    summary (deg, m), and such values are warnings (stderr; still exit 0)."""
    import symgen.robot as robot_mod
    from symgen.cli import main

    assert main(["check", "xu2008"]) == 0
    out, err = capsys.readouterr()
    assert "limits     B1  [-270, 270] deg    rate 30 deg/s\n" in out and \
           "           B6  [-3600, 3600] deg  rate 360 deg/s\n" in out, out
    assert err == ""
    text = (robot_mod.ROBOTS_DIR / "xu2008.toml").read_text()
    assert text.count("limits = [-270.0, 270.0]") == 5 and text.count("rate_limit = 30.0") == 5
    path = tmp_path / "rad.toml"
    path.write_text(text.replace("limits = [-270.0, 270.0]", "limits = [-2.96, 2.96]", 1)
                    .replace("rate_limit = 30.0", "rate_limit = 1000.0", 1))
    assert main(["check", str(path)]) == 0
    out, err = capsys.readouterr()
    assert "limits     B1  [-2.96, 2.96] deg  rate 1000 deg/s" in out, out
    assert err.splitlines() == [
        f"symgen check: warning: {path}: B1: revolute range [-2.96, 2.96] deg within +-6.3 deg: radians where a robot "
        "TOML file's [[link]] takes degrees?",
        f"symgen check: warning: {path}: B1: rate limit 1000 deg/s, above 720 deg/s: a unit mistake (robot TOML files "
        "give deg/s, URDF velocity rad/s)?"], err


def test_cli_check_bad_file(tmp_path, capsys):
    from symgen.cli import main

    path = tmp_path / "broken.toml"
    path.write_text(VALID.replace("mass = 2.0\n", "mass = 0\n"))
    assert main(["check", str(path)]) == 1
    err = capsys.readouterr().err
    assert f"{path}: link[1].mass: must be > 0" in err


def test_duplicate_link_names_and_near_triangle_violation(tmp_path):
    """Link names are unique; an inertia just past the triangle inequality (which MuJoCo
    would reject) is refused at the robot file already."""
    import symgen.robot as robot_mod

    text = (robot_mod.ROBOTS_DIR / "xu2008.toml").read_text()
    dup = tmp_path / "dup.toml"
    dup.write_text(text.replace('name = "B2"', 'name = "B1"'))
    with pytest.raises(robot_mod.RobotError, match=r"dup\.toml: link\[1\]\.name: duplicate link name 'B1'"):
        robot_mod.load_robot(dup)
    tri = tmp_path / "tri.toml"
    tri.write_text(text.replace("ixx = 0.15, iyy = 0.15, izz = 0.075", "ixx = 0.5, iyy = 0.5, izz = 1.000000001"))
    with pytest.raises(robot_mod.RobotError, match=r"tri\.toml: link\[0\]\.inertia: principal moments violate"):
        robot_mod.load_robot(tri)


# ----------------------------------------------------------------- files that are not robot text


def _check_cli(path):
    """`symgen check PATH` in a fresh interpreter: (exit code, stderr lines, stdout)."""
    res = subprocess.run([sys.executable, "-m", "symgen", "check", str(path)], cwd=REPO,
                         capture_output=True, text=True, timeout=120)
    return res.returncode, res.stderr.strip().splitlines(), res.stdout


@pytest.mark.parametrize("data, why", [
    (b"\x7fELF\x02\x01\x01\x00\x00\x00" + bytes(range(256)), "is a binary file (NUL byte at offset 7)"),
    (VALID.replace('"two-link test robot"', '"caf\u00e9"').encode("latin-1"), "is not UTF-8 text (byte 0xe9 at offset"),
    (b"\xff\xfe" + VALID.encode("utf-16-le"), "is a binary file"),  # UTF-16: NUL bytes
    (VALID.encode()[:40] + b"\xc3", "is not UTF-8 text (byte 0xc3 at offset 40)"),  # cut mid-character
], ids=["elf", "latin-1", "utf-16", "truncated"])
def test_binary_or_non_utf8_robot_file_is_one_line(tmp_path, data, why):
    path = tmp_path / "robot.toml"
    path.write_bytes(data)
    with pytest.raises(RobotError) as info:
        load_robot(path)
    assert info.value.problems[0][0] == "<file>" and why in info.value.problems[0][1], info.value.problems
    rc, err, out = _check_cli(path)
    assert rc == 1 and out == "" and len(err) == 1, err
    assert err[0].startswith(f"symgen check: {path}: <file>: {why}"), err


def test_robot_path_that_is_a_folder(tmp_path):
    (tmp_path / "arm.toml").mkdir()
    rc, err, _ = _check_cli(tmp_path / "arm.toml")
    assert rc == 1 and err == [f"symgen check: {tmp_path / 'arm.toml'}: <file>: is a folder, not a robot file"]


def test_crlf_robot_file_reads_like_lf(tmp_path):
    """Windows line ends are read as newlines (the same text, so the same sha256)."""
    lf, crlf = tmp_path / "lf.toml", tmp_path / "crlf.toml"
    lf.write_bytes(VALID.encode())
    crlf.write_bytes(VALID.replace("\n", "\r\n").encode())
    assert load_robot(crlf).sha256 == load_robot(lf).sha256 == parse_robot_text(VALID).sha256


# ----------------------------------------------------------------- names the generated C shares


@pytest.mark.parametrize("name", ["symgen", "Symgen", "SYMGEN", "symgen_arm", "SymGen_Planner", "symgen_",
                                  "casadi", "casadi_f0", "CasADi_Real"])
def test_robot_name_reserved_by_runtime_or_casadi_is_refused(name):
    with pytest.raises(RobotError) as info:
        parse_robot_text(VALID.replace('name = "testbot"', f'name = "{name}"'), "arm.toml")
    assert info.value.problems == [("name", info.value.problems[0][1])], info.value.problems
    why = info.value.problems[0][1]
    assert repr(name) in why and "must not be" in why and "clash" in why, why


@pytest.mark.parametrize("name", ["symgenbot", "my_symgen", "casadibot", "arm_symgen_x"])
def test_robot_names_near_the_reserved_ones_are_fine(name):
    assert parse_robot_text(VALID.replace('name = "testbot"', f'name = "{name}"')).name == name


def test_no_runtime_header_can_be_a_generated_file_name():
    """Read from the runtime: every header a build puts on the include path
    (runtime_c/include, runtime_c/src) that has the form of a generated header
    (NAME_model.h, NAME_expr.h) has a NAME the validation refuses, and every public header
    is in the reserved namespace."""
    from symgen.codegen.render import TEMPLATES
    from symgen.robot import reserved_name_prefix

    headers = sorted((REPO / "runtime_c" / "include").glob("*.h")) + sorted((REPO / "runtime_c" / "src").glob("*.h"))
    assert any(h.name == "symgen.h" for h in headers)
    generated = [out for out in TEMPLATES.values() if out.endswith(".h")] + ["{p}_expr.h"]
    patterns = [re.compile(re.escape(g).replace(re.escape("{p}"), "(.+)") + "$", re.IGNORECASE) for g in generated]
    clashes = 0
    for h in headers:
        for pat in patterns:
            m = pat.match(h.name)
            if m and re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", m.group(1)):
                clashes += 1
                with pytest.raises(RobotError, match="clash"):
                    parse_robot_text(VALID.replace('name = "testbot"', f'name = "{m.group(1)}"'))
    assert clashes >= 1  # symgen_model.h: the compatibility shim a robot named "symgen" would hide
    for h in (REPO / "runtime_c" / "include").glob("*.h"):
        assert reserved_name_prefix(h.stem) == "symgen", h.name


# ----------------------------------------------------------------- the command line itself


def test_python_m_symgen_help_is_whole_sentences():
    from symgen.cli import COMMANDS, DESCRIPTION

    res = subprocess.run([sys.executable, "-m", "symgen", "--help"], cwd=REPO, capture_output=True, text=True,
                         timeout=120)
    assert res.returncode == 0, res.stderr
    text = " ".join(res.stdout.split())
    assert DESCRIPTION.endswith(".") and " ".join(DESCRIPTION.split()) in text
    for name in COMMANDS:
        assert name in text


def test_every_problem_is_its_own_line(tmp_path, capsys):
    from symgen.cli import main

    path = tmp_path / "two.toml"
    path.write_text(VALID.replace("mass = 2.0\n", "mass = 0\n").replace('name = "testbot"', 'name = "symgen"'))
    assert main(["check", str(path)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(line.startswith(f"symgen check: {path}: ") for line in err), err
    assert {line.split(": ")[2] for line in err} == {"name", "link[1].mass"}


def test_near_orthonormal_rotation_and_near_unit_axis_are_made_exact():
    """Within the 1e-9 the format allows, a matrix is moved to the nearest rotation and an axis
    divided by its norm (the model relies on orthogonal rotations); one already exact to
    rounding is kept as written (round trips stay exact, test_round_trip_random_robot)."""
    c, s = np.cos(0.3), np.sin(0.3)
    given = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]) * (1 + 4e-10)
    rows = ", ".join("[" + ", ".join(repr(float(x)) for x in r) + "]" for r in given)
    text = VALID.replace(L2_ROT, f"rotation = [{rows}]").replace("axis = [1.0, 0.0, 0.0]", "axis = [1.0000000004, 0.0, 0.0]")
    assert "axis = [1.0000000004, 0.0, 0.0]" in text and f"rotation = [{rows}]" in text   # both edits made
    robot = parse_robot_text(text, "near.toml")
    rot, axis = robot.links[1].rotation, robot.links[1].axis
    assert np.abs(given.T @ given - np.eye(3)).max() > 5e-10   # the file's matrix is not orthonormal
    assert np.abs(rot.T @ rot - np.eye(3)).max() <= 4e-16      # the loaded one is, to rounding
    assert np.abs(rot - given).max() <= 1e-9 and np.linalg.det(rot) > 0
    assert axis.tolist() == [1.0, 0.0, 0.0]
    exact = parse_robot_text(VALID, "valid.toml").links[1]
    assert exact.rotation.tolist() == np.eye(3).tolist() and exact.axis.tolist() == [1.0, 0.0, 0.0]


def test_check_shows_a_mimic_offset_in_the_files_units():
    """symgen check prints a mimic joint's offset with its unit, in the display unit of the
    joint (deg for a revolute joint), not a bare number in rad."""
    from symgen.check import summary
    from symgen.robot import load_robot

    robot = load_robot(REPO / "tests" / "data" / "urdf" / "small_tree.urdf")
    line = next(ln for ln in summary(robot).splitlines() if ln.startswith("mimic"))
    mimic = next(l for l in robot.links if l.mimic is not None)
    want = math.degrees(mimic.mimic.offset)
    assert want != 0 and f"+ {want:g} deg" in line, line
