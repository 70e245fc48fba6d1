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
