"""Robot variants of a campaign run and their compiled C planners.

A payload at the end effector, or a mass-property error, is a different robot: the payload
is merged into the body of the end effector's link (mass, CoM, inertia by the parallel-axis
theorem), the mass errors scale the masses and inertias of the bodies. The planner's robot and the true
robot (what the MuJoCo replay simulates) can differ (docs/campaigns.md "Models").

The planner's robot needs its own generated model and C library: `planner_library(robot)`
generates it (symgen.codegen.generate, about 0.05 s) and builds it (symgen.cbind.build, about
1.4 s, cached on disk by content hash), once per process per distinct robot (kept in memory
after). Draws of the payload the planner sees are quantised (payload.mass_quantum) so that a
campaign needs few distinct models.
"""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from ..errors import read_input_text
from ..robot import BASE, Body, Robot, parse_robot_text
from ..robot_toml import robot_to_toml


def _moved(v, c):
    return None if v is None else np.asarray(v, dtype=float) - c


def add_payload(robot: Robot, mass: float, inertia: np.ndarray, com: np.ndarray) -> Robot:
    """`robot` with a rigid payload (mass kg, inertia about its CoM, its CoM at `com` from the
    end-effector point) merged into the body that carries its (first) end effector: the base
    when the end effector is on the base. `com` and `inertia` are in the frame of the link the
    end effector names: a TOML robot's [[link]] (its frame, not C_e's); a URDF link's own frame
    (a tool frame fixed to a moving link, e.g. panda_hand: turned into the body's frame by the
    end effector's rotation). The merged body's CoM moves by c (mass-weighted): that body's a
    and b, and every attachment and end effector on it, are given from the new CoM, so every
    joint and end-effector point stays where it was; the inertia by the parallel-axis theorem."""
    import dataclasses

    e = robot.end_effector_frames[0]
    on_base = e.link == BASE
    body = robot.base if on_base else robot.links[e.link].body
    m, I = float(body.mass), np.asarray(body.inertia, dtype=float)
    com, inertia = np.asarray(com, dtype=float), np.asarray(inertia, dtype=float)
    if robot.from_urdf:   # the URDF link's frame -> the body's
        Rl = np.asarray(e.rotation, dtype=float)
        com, inertia = Rl @ com, Rl @ inertia @ Rl.T
    r = np.asarray(e.offset, dtype=float) + com   # payload CoM from the body's CoM
    mt = m + mass
    if not mt > 0:
        where = "the base" if on_base else f"the end effector's link {robot.links[e.link].name}"
        raise ValueError(f"payload of {mass:g} kg leaves {where} with mass {mt:g} kg")
    c = mass * r / mt                             # the new CoM from the old CoM
    d = r - c
    E = np.eye(3)
    It = I + m * (c @ c * E - np.outer(c, c)) + inertia + mass * (d @ d * E - np.outer(d, d))
    merged = Body(mt, 0.5 * (It + It.T))
    links = list(robot.links)
    for i, l in enumerate(links):   # the joints attached to the merged body, from its new CoM
        if robot.tree.parents[i] == e.link and l.attach is not None:
            links[i] = dataclasses.replace(l, attach=_moved(l.attach, c))
    effectors = tuple(dataclasses.replace(x, offset=_moved(x.offset, c)) if x.link == e.link else x
                      for x in robot.effectors)
    if on_base:
        return dataclasses.replace(robot, base=merged, b0=_moved(robot.b0, c), links=tuple(links), effectors=effectors)
    l = links[e.link]
    links[e.link] = dataclasses.replace(l, body=merged, a=np.asarray(l.a, dtype=float) + c, b=_moved(l.b, c))
    return dataclasses.replace(robot, links=tuple(links), effectors=effectors)


def scale_masses(robot: Robot, mass_rel: np.ndarray | None, inertia_rel: np.ndarray | None) -> Robot:
    """`robot` with body j's (0 = base, 1..L = robot.links in order) mass *= 1 + mass_rel[j]
    and inertia *= 1 + inertia_rel[j]."""
    import dataclasses

    def body(b: Body, j: int) -> Body:
        mass = float(b.mass) * (1.0 + float(mass_rel[j])) if mass_rel is not None else float(b.mass)
        inertia = np.asarray(b.inertia, dtype=float)
        return Body(mass, inertia * (1.0 + float(inertia_rel[j])) if inertia_rel is not None else inertia)

    links = tuple(dataclasses.replace(l, body=body(l.body, j + 1)) for j, l in enumerate(robot.links))
    return dataclasses.replace(robot, base=body(robot.base, 0), links=links)


def variant(robot: Robot, *, payload=None, mass_rel=None, inertia_rel=None, label: str = "") -> Robot:
    """The robot with mass errors applied, then a payload (mass, inertia, com) merged in; the
    robot itself when nothing changes. Any robot (TOML chain or tree, URDF, TOML base with
    [[arm]] URDFs): the variant is written as a robot file (symgen.robot_toml) and parsed
    back, so that it is what that file gives (a worst run's folder holds it, robot_text) and
    passes the file's checks. Its source is a label, its sha256 that of its text."""
    if payload is None and mass_rel is None and inertia_rel is None:
        return robot
    out = scale_masses(robot, mass_rel, inertia_rel)
    if payload is not None:
        out = add_payload(out, *payload)
    text = robot_to_toml(out, f"{robot.name} variant: {label}" if label else "")
    out = parse_robot_text(text, f"<{robot.name} variant: {label}>")
    _TEXTS[out.sha256] = text
    return out


_TEXTS: dict = {}


def robot_text(robot: Robot) -> str:
    """The TOML text of a robot made by `variant` in this process, or of a robot file."""
    return _TEXTS.get(robot.sha256) or read_input_text(str(robot.source))


def model_folder_name(robot: Robot) -> str:
    """The generated folder's name for a robot: the build cache names libraries after it, so
    the same name for the same robot finds the library already built."""
    return f"{robot.name}-{robot.sha256[:16]}"


_LIBS: dict = {}
_GEN_ROOT: list = []
_MODELS: dict = {}
MODELS_KEPT = 32   # symbolic models kept per process (the payload levels of a campaign are few)


def planner_model(robot: Robot):
    """The symbolic model (symgen.model.Model) of a robot made by `variant`, built once per
    process (the reference planner re-evaluates a stop with it)."""
    key = robot.content_sha256()
    model = _MODELS.get(key)
    if model is None:
        from ..model import build

        if len(_MODELS) >= MODELS_KEPT:
            _MODELS.pop(next(iter(_MODELS)))
        model = _MODELS[key] = build(robot)
    return model


def planner_library(robot: Robot, cache_dir=None):
    """The loaded C library (symgen.cbind.library.Library) of the runtime + robot's generated
    model; generated and built on first use in this process (the build is cached on disk)."""
    key = robot.sha256
    if key in _LIBS:
        return _LIBS[key]
    from ..cbind.build import build_library
    from ..cbind.library import load
    from ..codegen.generator import generate, write_folder

    if not _GEN_ROOT:
        _GEN_ROOT.append(tempfile.TemporaryDirectory(prefix="symgen-campaign-models-"))
    folder = Path(_GEN_ROOT[0].name) / model_folder_name(robot)
    write_folder(generate(robot), folder)
    _LIBS[key] = load(build_library(folder, cache_dir=cache_dir))
    return _LIBS[key]
