"""Joint kinds are one object (symgen/joints.py): the claim "adding a joint kind touches
joints.py, the symbolic model and the references, nothing else", checked two ways.

1. Structurally: outside the documented places no module of the package names a kind
   ("revolute", "prismatic", REVOLUTE, PRISMATIC) or writes a degree scale of its own
   (degrees(1), radians(1), pi / 180, 180 / pi); they ask the JointKind instead.
2. By doing it: a test-only kind registered in joints.KINDS (plus its kinematics in the
   independent numpy reference, which keys its own per-kind kinematics by name) goes through
   the robot file, the units, the symbolic model, the reference and the MJCF writer.
"""
from __future__ import annotations

import dataclasses
import io
import re
import tokenize
from pathlib import Path

import numpy as np
import pytest

import symgen
from symgen import joints
from symgen.mjcf import robot_to_mjcf
from symgen.reference import numpy_model as npref
from symgen.robot import RobotError, parse_robot_text

from _helpers import TWO_LINK_ROBOT

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "symgen"
KIND_WORDS = {"revolute", "prismatic"}
KIND_CONSTANTS = {"REVOLUTE", "PRISMATIC"}
DEGREE_SCALE = re.compile(
    r"\b(?:np|numpy|math)\s*\.\s*(?:degrees|radians|deg2rad|rad2deg)\(\s*1(?:\.0*)?\s*\)"
    r"|\bpi\s*/\s*180\b|\b180(?:\.0*)?\s*/\s*(?:np\s*\.\s*|math\s*\.\s*)?pi\b")

# Where naming a kind is the point (paths relative to symgen/).
ALLOWED = {
    "joints.py": "defines the kinds",
    "reference/numpy_model.py": "independent reference: its own per-kind kinematics, keyed by name",
    "reference/pinocchio_model.py": "independent reference: Pinocchio's joint model per kind name",
    "random_robot.py": "picks REVOLUTE / PRISMATIC for random test robots",
    "urdf.py": "maps URDF's joint types (revolute, continuous, prismatic) to kinds",
}
# Degree scales that are not joint units.
NOT_JOINT_UNITS = {
    "nlp/problem.py": "Z-Y-X Euler angles of the base attitude, in deg",
}
# Modules still being converted by other helpers of issue 10 (none left since the runlog
# branch landed). A listed file that is clean fails the test too, so that the list only shrinks.
KNOWN_EXCEPTIONS: set[str] = set()


def _code_and_strings(src: str):
    """The source with comments and string literals blanked, and the string tokens."""
    starts = [0]
    for line in src.splitlines(keepends=True):
        starts.append(starts[-1] + len(line))
    code, strings, names = list(src), [], []
    for tok in tokenize.generate_tokens(io.StringIO(src).readline):
        if tok.type in (tokenize.STRING, tokenize.COMMENT):
            a = starts[tok.start[0] - 1] + tok.start[1]
            b = starts[tok.end[0] - 1] + tok.end[1]
            code[a:b] = [c if c == "\n" else " " for c in code[a:b]]
            if tok.type == tokenize.STRING:
                strings.append((tok.start[0], tok.string))
        elif tok.type == tokenize.NAME:
            names.append((tok.start[0], tok.string))
    return "".join(code), strings, names


def joint_kind_knowledge(path: Path) -> list[str]:
    """Where `path` names a joint kind or converts joint units itself."""
    code, strings, names = _code_and_strings(path.read_text())
    found = []
    for line, text in strings:
        body = re.sub(r"^[rbuf]*('''|\"\"\"|'|\")(.*)\1$", r"\2", text, flags=re.I | re.S)
        if body in KIND_WORDS:
            found.append(f"line {line}: kind name {text}")
    found += [f"line {line}: kind constant {name}" for line, name in names if name in KIND_CONSTANTS]
    rel = path.relative_to(PACKAGE).as_posix()
    if rel not in NOT_JOINT_UNITS:
        for m in DEGREE_SCALE.finditer(code):
            found.append(f"line {code.count(chr(10), 0, m.start()) + 1}: degree scale {m.group(0)!r}")
    return found


def test_scanner_finds_kind_branches():
    """The scan is not blind: it flags the patterns the package used before joints.py."""
    src = ('x = 1 if link.joint == "revolute" else 0  # "prismatic" in a comment is fine\n'
           'y = np.degrees(1.0) * t\nz = theta * np.pi / 180\nw = "a revolute joint"\n'
           'v = k is joints.PRISMATIC\n')
    code, strings, names = _code_and_strings(src)
    assert [s for _, s in strings if s.strip("\"'") in KIND_WORDS] == ['"revolute"']
    assert len(DEGREE_SCALE.findall(code)) == 2
    assert [n for _, n in names if n in KIND_CONSTANTS] == ["PRISMATIC"]


def test_only_documented_places_know_the_joint_kinds():
    found = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE).as_posix()
        hits = joint_kind_knowledge(path)
        if hits and rel not in ALLOWED:
            found[rel] = hits
    unexpected = {f: h for f, h in found.items() if f not in KNOWN_EXCEPTIONS}
    assert not unexpected, ("ask the JointKind (symgen/joints.py) instead of naming kinds or "
                            f"converting units: {unexpected}")
    stale = sorted(KNOWN_EXCEPTIONS - set(found))
    assert not stale, f"converted now: remove {stale} from KNOWN_EXCEPTIONS"


def test_from_display_is_exactly_numpy_radians():
    x = np.linspace(-720.0, 720.0, 20001)
    assert np.array_equal(joints.REVOLUTE.from_display(x), np.radians(x))
    assert np.array_equal(joints.REVOLUTE.to_display(x), np.degrees(x))
    assert joints.PRISMATIC.from_display(0.3) == 0.3 == joints.PRISMATIC.to_display(0.3)


# --------------------------------------------------------------------------- a new kind

# A slide joint whose files and displays use millimetres (a kind only this test defines).
SLIDE_MM = dataclasses.replace(joints.PRISMATIC, name="slide_mm", display_unit="mm",
                               display_rate_unit="mm/s", display_scale=1000.0, si_scale=1e-3)

def _robot(joint, lo, hi, rate):
    """The two-link test robot with its second (sliding) joint of kind `joint`."""
    text = (TWO_LINK_ROBOT.replace('joint = "prismatic"', f'joint = "{joint}"')
            .replace("limits = [-0.3, 0.4]", f"limits = [{lo}, {hi}]").replace("rate_limit = 0.05", f"rate_limit = {rate}"))
    return parse_robot_text(text, f"<{joint}>")


@pytest.fixture
def slide_mm(monkeypatch):
    monkeypatch.setitem(joints.KINDS, SLIDE_MM.name, SLIDE_MM)
    return SLIDE_MM


def test_unregistered_kind_is_rejected_by_the_file_check():
    with pytest.raises(RobotError, match=r"link\[1\]\.joint.*must be one of.*'slide_mm'"):
        _robot("slide_mm", "-300.0", "400.0", "50.0")


def test_a_kind_registered_in_joints_goes_through_model_and_reference(slide_mm, monkeypatch):
    robot = _robot("slide_mm", "-300.0", "400.0", "50.0")          # file: mm, mm/s
    same = _robot("prismatic", "-0.3", "0.4", "0.05")               # file: m, m/s
    assert robot.joint_kinds[1] is slide_mm
    assert np.allclose(robot.lower_limits, same.lower_limits, rtol=1e-15, atol=0)
    assert np.isclose(robot.rate_limits[1], 0.05, rtol=1e-15)
    assert joints.display_units(robot.joint_kinds) == ["deg", "mm"]

    # the symbolic model needs nothing new: it reads rotates / translates
    m, ref_model = symgen.build(robot), symgen.build(same)
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        th = rng.uniform(same.lower_limits, same.upper_limits)
        for name, f in m.functions.items():
            for a, b in zip(f.call([q, th]), ref_model.functions[name].call([q, th])):
                assert np.array_equal(np.array(a), np.array(b)), name

    # the independent reference keys its own kinematics by kind name: one entry to add
    with pytest.raises(ValueError, match="numpy reference: no kinematics for joint kind 'slide_mm'"):
        npref.numpy_model(robot, q, th)
    monkeypatch.setitem(npref._JOINT_MOTIONS, "slide_mm", npref._JOINT_MOTIONS["prismatic"])
    ref = npref.numpy_model(robot, q, th)
    assert np.allclose(np.array(m.Jg(q, th)), ref["Jg"], rtol=0, atol=1e-12)

    # MuJoCo's model writer follows the kind's kinematics flags
    assert 'name="joint2" type="slide"' in robot_to_mjcf(robot)
