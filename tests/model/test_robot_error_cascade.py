"""A robot file's problems are reported once each (docs/robot-format.md: every problem
together): a link with a problem of its own is not reported again where a later link names it
as its parent or mimic master, or an end effector names it (those lines were false: the
link is listed, and the reference is right)."""
from __future__ import annotations

import pytest

from symgen.robot import RobotError, parse_robot_text

LINK = '''
[[link]]
name = "{name}"
joint = "revolute"
axis = {axis}
mass = 2.0
inertia = {{ ixx = 0.1, iyy = 0.12, izz = 0.08, ixy = 0.0, ixz = 0.0, iyz = 0.0 }}
a = [0.0, 0.0, 0.2]
b = [0.1, 0.0, 0.2]
{extra}'''
LIMITS = "limits = [-170.0, 170.0]\nrate_limit = 30.0\n"
HEAD = '''name = "three"
[base]
mass = 100.0
inertia = { ixx = 10.0, iyy = 12.0, izz = 9.0, ixy = 0.0, ixz = 0.0, iyz = 0.0 }
b = [0.3, 0.1, 0.4]
'''


def text(axis0: str) -> str:
    return (HEAD + LINK.format(name="B1", axis=axis0, extra=LIMITS)
            + LINK.format(name="B2", axis="[0.0, 0.0, 1.0]", extra='parent = "B1"\n' + LIMITS)
            + LINK.format(name="B3", axis="[0.0, 0.0, 1.0]", extra='mimic = { master = "B1" }\n')
            + '\n[end_effector]\nlink = "B1"\n')


def test_valid_file():
    robot = parse_robot_text(text("[0.0, 0.0, 1.0]"), "three.toml")
    assert robot.n == 2 and robot.end_effectors


def test_one_problem_one_line():
    with pytest.raises(RobotError) as e:
        parse_robot_text(text("[1.0, 1.0, 0.0]"), "three.toml")
    fields = [f for f, _ in e.value.problems]
    assert fields == ["link[0].axis"], e.value.problems
