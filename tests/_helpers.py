"""Helpers shared by the reference-comparison tests: the relative error measure and the
worst-error record, the test robots and random states."""
from __future__ import annotations

import dataclasses
from pathlib import Path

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


FK_TERMS = ("r_0", "R_0", "r", "p_e", "R_e")  # the model's fk outputs a reference gives too


class WorstErrors:
    """The largest error per compared quantity over one robot's states, against a reference."""

    def __init__(self, rid: str):
        self.rid = rid
        self.worst: dict[str, float] = {}

    def note(self, name: str, err: float):
        self.worst[name] = max(self.worst.get(name, 0.0), err)

    def check(self, name: str, a, b):
        """Record rel_err(a, b), b the reference."""
        self.note(name, rel_err(a, b))

    def check_model(self, model, q, th, ref, names=FK_TERMS + ("Jg", "Jlm_v", "Jlm_w")):
        """The model's quantities `names` at (q, th) against ref[name]: the fk outputs
        (FK_TERMS) from model.fk, the others from the model function of that name."""
        fk = model.fk(quat=q, theta=th)
        for name in names:
            a = np.array(fk[name] if name in FK_TERMS else getattr(model, name)(q, th))
            b = np.asarray(ref[name])
            self.check(name, a.ravel() if b.ndim == 1 else a, b)

    def assert_within(self, tol: float, tols: dict | None = None):
        """Print the worst errors; fail naming each above its bound (tols[name], else tol)."""
        tols = tols or {}
        print(f"\n{self.rid}: worst " + ", ".join(f"{k}={v:.2e}" for k, v in self.worst.items()))
        bad = {k: v for k, v in self.worst.items() if not v <= tols.get(k, tol)}
        assert not bad, f"{self.rid}: above tolerance {tol} (or its own bound {tols}): {bad}"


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


# A small valid robot file: one revolute and one prismatic link, every optional field used.
# Each line that a test edits is unique in this text (tests/model/test_robot_file.py).
TWO_LINK_ROBOT = (Path(__file__).parent / "data" / "two_link_robot.toml").read_text()


def symgen_subprocess(argv, cwd=None, timeout: float = 60):
    """`python -m symgen ARGV` in a new process, as the installed CLI runs (a command that
    blocks, on a FIFO say, fails the test at `timeout` s instead of hanging the suite)."""
    import os
    import subprocess
    import sys

    env = dict(os.environ, PYTHONPATH=str(Path(symgen.__file__).resolve().parents[1]))
    return subprocess.run([sys.executable, "-m", "symgen", *map(str, argv)], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=timeout)


def folder_state(folder) -> dict:
    """Every entry under `folder`: name -> its kind and, for a regular file, its bytes."""
    import stat

    state = {}
    for p in sorted(Path(folder).rglob("*")):
        st = p.lstat()
        state[p.relative_to(folder).as_posix()] = p.read_bytes() if stat.S_ISREG(st.st_mode) else stat.S_IFMT(st.st_mode)
    return state
