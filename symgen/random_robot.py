"""Random valid robots and kinematic trees (for tests and scaling benchmarks), also through
the file format (symgen.robot_toml)."""
from __future__ import annotations

import numpy as np

from .joints import PRISMATIC, REVOLUTE
from .robot import BASE, Body, EndEffector, Link, Mimic, Robot, parse_robot_text
from .robot_toml import robot_to_toml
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


def _random_joint(rng, prismatic: bool):
    """A random unit axis, a joint kind (about a third prismatic when `prismatic`) and its
    limits (rad or m)."""
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    kind = PRISMATIC if prismatic and rng.uniform() < 1 / 3 else REVOLUTE
    return axis, kind, ((-np.pi, np.pi) if kind.rotates else (-0.5, 0.5))


def random_robot(n: int, seed: int = 0, prismatic: bool = False) -> Robot:
    """A random valid n-link robot: random masses, full inertia tensors, offsets, axes and fixed
    rotations. With prismatic=True about a third of the joints are prismatic."""
    rng = np.random.default_rng(seed)
    base = Body(float(rng.uniform(100, 500)), _random_inertia(rng, 20.0))
    links = []
    for i in range(n):
        axis, kind, lim = _random_joint(rng, prismatic)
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


def random_tree(n_links: int, seed: int = 0, prismatic: bool = False, mimic: bool = False,
                effectors: bool = True) -> Robot:
    """A random valid kinematic tree of `n_links` links: each link hangs from the base (about
    one in five) or a random earlier link, at a random attachment; with prismatic=True about
    a third of the joints are prismatic, with mimic=True about a quarter of the links (not
    the first) follow an earlier independent joint (multiplier in [-2, 2], offset). With
    effectors=True the end effectors are given explicitly: every leaf link at a random
    offset and rotation, plus one on an inner link; else the default (every leaf link)."""
    rng = np.random.default_rng(seed)
    base = Body(float(rng.uniform(100, 500)), _random_inertia(rng, 20.0))
    links = []
    for i in range(n_links):
        axis, kind, lim = _random_joint(rng, prismatic)
        parent = BASE if i == 0 or rng.uniform() < 0.2 else int(rng.integers(0, i))
        masters = [j for j, l in enumerate(links) if l.mimic is None]
        mim = None
        if mimic and i > 0 and masters and rng.uniform() < 0.25:
            master = int(rng.choice(masters))
            mim = Mimic(master, float(rng.uniform(-2, 2)), float(rng.uniform(-0.2, 0.2)))
            ml = links[master]
            ends = sorted(mim.multiplier * x + mim.offset for x in ml.limits)
            lim, rate = (ends[0], ends[1]), abs(mim.multiplier) * ml.rate_limit
        else:
            rate = 1.0
        links.append(
            Link(
                name=f"L{i + 1}", joint=kind.name, axis=axis, rotation=_random_rotation(rng),
                body=Body(float(rng.uniform(1, 10)), _random_inertia(rng, 0.1)),
                a=rng.uniform(-0.4, 0.4, 3), b=rng.uniform(-0.4, 0.4, 3),
                limits=lim, rate_limit=rate, parent=parent, attach=rng.uniform(-0.5, 0.5, 3), mimic=mim,
            )
        )
    ees = ()
    if effectors:
        parents = {l.parent for l in links}
        chosen = [i for i in range(n_links) if i not in parents] + [int(rng.integers(0, n_links))]
        chosen = list(dict.fromkeys(chosen))
        ees = tuple(EndEffector(f"ee_{links[i].name}", i, rng.uniform(-0.3, 0.3, 3), _random_rotation(rng))
                    for i in chosen)
    return Robot(f"tree{n_links}_{seed}", "random test tree", base, rng.uniform(-0.5, 0.5, 3),
                 tuple(links), np.eye(3), source=f"<random tree n={n_links} seed={seed}>", effectors=ees)


def random_tree_file(n_links: int, seed: int = 0, prismatic: bool = False, mimic: bool = False,
                     effectors: bool = True) -> Robot:
    """A random tree that went through the file format and its validation."""
    return parse_robot_text(robot_to_toml(random_tree(n_links, seed, prismatic, mimic, effectors)),
                            f"<random tree n={n_links} seed={seed}>")


def random_robot_file(n: int, seed: int = 0, prismatic: bool = False) -> Robot:
    """A random robot that went through the file format and its validation."""
    return parse_robot_text(robot_to_toml(random_robot(n, seed, prismatic)), f"<random n={n} seed={seed}>")
