"""Helpers shared by the reference-comparison tests: the relative error measure, the test
robots and random states."""
from __future__ import annotations

import dataclasses

import numpy as np

import symgen
from symgen.random_robot import random_robot_file

# (robot id, n, prismatic, seed): the paper robot, random all-revolute robots n = 2..8,
# random robots with prismatic joints n = 2..8, and xu2008_mixed (aligned slide joints and
# an x-axis hinge, so the references' aligned-joint code paths run too).
ROBOTS = [("xu2008", 6, False, None), ("xu2008_mixed", 6, True, None)]
ROBOTS += [(f"rand_r{n}", n, False, n) for n in range(2, 9)]
ROBOTS += [(f"rand_p{n}", n, True, 100 + n) for n in range(2, 9)]


def rel_err(a, b) -> float:
    """||a - b||_max / max(1, ||b||_max), b the reference."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, (a.shape, b.shape)
    return float(np.abs(a - b).max() / max(1.0, np.abs(b).max()))


def make_robot(n, prismatic, seed):
    if seed is not None:
        return random_robot_file(n, seed, prismatic)
    robot = symgen.load_robot("xu2008")
    if not prismatic:
        return robot
    links = list(robot.links)
    links[2] = dataclasses.replace(links[2], joint="prismatic", limits=(-0.3, 0.3))
    links[4] = dataclasses.replace(links[4], axis=np.array([1.0, 0.0, 0.0]))
    links[5] = dataclasses.replace(links[5], joint="prismatic", axis=np.array([0.0, 1.0, 0.0]), limits=(-0.2, 0.2))
    return dataclasses.replace(robot, name="xu2008_mixed", links=tuple(links))


def random_states(robot, count, seed, rates: bool = False):
    """Random attitudes (every other quaternion off unit length by up to 10 %: the model and
    the references normalise), joint coordinates uniform within the limits and, with
    rates=True, joint rates uniform in [-1, 1]."""
    rng = np.random.default_rng(seed)
    lo, hi = robot.lower_limits, robot.upper_limits
    for k in range(count):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        if k % 2:
            q *= rng.uniform(0.9, 1.1)
        th = rng.uniform(lo, hi)
        yield (q, th, rng.uniform(-1.0, 1.0, robot.n)) if rates else (q, th)


# A small valid robot: one revolute and one prismatic link, every optional field used.
# Each line that a test edits is unique in this text (tests/test_robot_file.py).
TWO_LINK_ROBOT = """\
name = "testbot"
description = "two-link test robot"

[base]
mass = 100.0
inertia = { ixx = 10.0, iyy = 11.0, izz = 12.0, ixy = 0.1, ixz = 0.0, iyz = 0.0 }
b = [0.5, 0.0, 0.2]

[[link]]
name = "L1"
joint = "revolute"
axis = [0.0, 0.0, 1.0]
rotation = "Rx(90)"
mass = 5.0
inertia = { ixx = 0.2, iyy = 0.2, izz = 0.1, ixy = 0.0, ixz = 0.0, iyz = 0.0 }
a = [0.0, 0.0, 0.1]
b = [0.0, 0.0, 0.15]
limits = [-180.0, 180.0]
rate_limit = 10.0

[[link]]
name = "L2"
joint = "prismatic"
axis = [1.0, 0.0, 0.0]
rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
mass = 2.0
inertia = { ixx = 0.05, iyy = 0.06, izz = 0.07, ixy = 0.0, ixz = 0.0, iyz = 0.0 }
a = [0.1, 0.0, 0.0]
b = [0.2, 0.0, 0.0]
limits = [-0.3, 0.4]
rate_limit = 0.05

[end_effector]
rotation = "Rz(90) Rx(-90)"
"""
