"""Random valid robots (for tests and scaling benchmarks) and a TOML writer for any Robot."""
from __future__ import annotations

import numpy as np

from .joints import PRISMATIC, REVOLUTE
from .robot import Body, Link, Robot, parse_robot_text
from .rotations import axis_angle_matrix


def _random_inertia(rng: np.random.Generator, scale: float) -> np.ndarray:
    """A physically valid inertia: principal moments from a random mass distribution."""
    s = rng.uniform(0.2, 1.0, 3) * scale            # second moments of a box-like body
    moments = np.array([s[1] + s[2], s[0] + s[2], s[0] + s[1]])  # triangle inequality holds
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    m = q @ np.diag(moments) @ q.T
    return 0.5 * (m + m.T)


def _random_rotation(rng: np.random.Generator) -> np.ndarray:
    axis = rng.normal(size=3)
    return axis_angle_matrix(axis / np.linalg.norm(axis), rng.uniform(-np.pi, np.pi))


def random_robot(n: int, seed: int = 0, prismatic: bool = False) -> Robot:
    """A random valid n-link robot: random masses, full inertia tensors, offsets, axes and fixed
    rotations. With prismatic=True about a third of the joints are prismatic."""
    rng = np.random.default_rng(seed)
    base = Body(float(rng.uniform(100, 500)), _random_inertia(rng, 20.0))
    links = []
    for i in range(n):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        kind = PRISMATIC if prismatic and rng.uniform() < 1 / 3 else REVOLUTE
        lim = (-np.pi, np.pi) if kind.rotates else (-0.5, 0.5)  # rad or m
        links.append(
            Link(
                name=f"L{i + 1}", joint=kind.name, axis=axis, rotation=_random_rotation(rng),
                body=Body(float(rng.uniform(1, 10)), _random_inertia(rng, 0.1)),
                a=rng.uniform(-0.4, 0.4, 3), b=rng.uniform(-0.4, 0.4, 3),
                limits=lim, rate_limit=1.0,
            )
        )
    return Robot(f"random{n}_{seed}", "random test robot", base, rng.uniform(-0.5, 0.5, 3),
                 tuple(links), _random_rotation(rng), source=f"<random n={n} seed={seed}>")


def _vec(v) -> str:
    return "[" + ", ".join(repr(float(x)) for x in v) + "]"


def _mat(m) -> str:
    return "[" + ", ".join(_vec(r) for r in m) + "]"


def _inertia(m) -> str:
    f = [repr(float(m[i, j])) for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))]
    return f"{{ ixx = {f[0]}, iyy = {f[1]}, izz = {f[2]}, ixy = {f[3]}, ixz = {f[4]}, iyz = {f[5]} }}"


def robot_to_toml(robot: Robot) -> str:
    """The robot file text for a Robot (round-trips exactly through parse_robot_text)."""
    out = [f'name = "{robot.name}"', f'description = "{robot.description}"', "", "[base]",
           f"mass = {float(robot.base.mass)!r}", f"inertia = {_inertia(robot.base.inertia)}", f"b = {_vec(robot.b0)}"]
    for l in robot.links:
        disp = l.kind.to_display  # robot files give limits and rates in display units
        out += ["", "[[link]]", f'name = "{l.name}"', f'joint = "{l.joint}"', f"axis = {_vec(l.axis)}",
                f"rotation = {_mat(l.rotation)}", f"mass = {float(l.body.mass)!r}",
                f"inertia = {_inertia(l.body.inertia)}", f"a = {_vec(l.a)}", f"b = {_vec(l.b)}",
                f"limits = {_vec(disp(np.array(l.limits)))}", f"rate_limit = {float(disp(l.rate_limit))!r}"]
    out += ["", "[end_effector]", f"rotation = {_mat(robot.ee_rotation)}", ""]
    return "\n".join(out)


def random_robot_file(n: int, seed: int = 0, prismatic: bool = False) -> Robot:
    """A random robot that went through the file format and its validation."""
    return parse_robot_text(robot_to_toml(random_robot(n, seed, prismatic)), f"<random n={n} seed={seed}>")
