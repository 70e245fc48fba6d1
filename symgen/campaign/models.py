"""Robot variants of a campaign run and their compiled C planners.

A payload at the end effector, or a mass-property error, is a different robot: the payload
is merged into the last link's body (mass, CoM, inertia by the parallel-axis theorem), the
mass errors scale the masses and inertias of the bodies. The planner's robot and the true
robot (what the MuJoCo replay simulates) can differ (docs/campaigns.md "Models").

The planner's robot needs its own generated model and C library: `planner_library(robot)`
generates it (symgen.codegen.generate, about 0.05 s) and builds it (symgen.cbind.build, about
1.4 s, cached on disk by content hash), once per process per distinct robot (kept in memory
after). Draws of the payload the planner sees are quantised (payload.mass_quantum) so that a
campaign needs few distinct models.
"""
from __future__ import annotations

import tempfile
import tomllib
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..errors import read_input_text
from ..robot import Robot, parse_robot_text
from . import tomlw

INERTIA_KEYS = ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")


def _inertia_dict(I: np.ndarray) -> dict:
    return {"ixx": float(I[0, 0]), "iyy": float(I[1, 1]), "izz": float(I[2, 2]),
            "ixy": float(I[0, 1]), "ixz": float(I[0, 2]), "iyz": float(I[1, 2])}


def _inertia_matrix(d: dict) -> np.ndarray:
    v = {k: float(d.get(k, 0.0)) for k in INERTIA_KEYS}
    return np.array([[v["ixx"], v["ixy"], v["ixz"]], [v["ixy"], v["iyy"], v["iyz"]], [v["ixz"], v["iyz"], v["izz"]]])


@lru_cache(maxsize=8)
def _robot_data(source: str, sha256: str) -> dict:
    return tomllib.loads(read_input_text(source))


def robot_data(robot: Robot) -> dict:
    """The robot file's TOML data (a fresh copy)."""
    import copy

    return copy.deepcopy(_robot_data(str(robot.source), robot.sha256))


def add_payload(data: dict, mass: float, inertia: np.ndarray, com: np.ndarray) -> None:
    """Merge a point-attached rigid payload (mass kg, inertia about its CoM, CoM at com from the
    end-effector point, last link frame) into the last link of robot data `data`, in place."""
    link = data["link"][-1]
    m, I = float(link["mass"]), _inertia_matrix(link.get("inertia", {}))
    a, b = np.array(link["a"], dtype=float), np.array(link["b"], dtype=float)
    r = b + np.asarray(com, dtype=float)          # payload CoM from the link's CoM
    mt = m + mass
    if not mt > 0:
        raise ValueError(f"payload of {mass:g} kg leaves the last link {link.get('name', '')} with mass {mt:g} kg")
    c = mass * r / mt                             # new CoM from the old CoM
    d = r - c
    E = np.eye(3)
    It = I + m * (c @ c * E - np.outer(c, c)) + np.asarray(inertia, dtype=float) + mass * (d @ d * E - np.outer(d, d))
    link["mass"] = mt
    link["inertia"] = _inertia_dict(It)
    link["a"] = [float(x) for x in a + c]
    link["b"] = [float(x) for x in b - c]


def scale_masses(data: dict, mass_rel: np.ndarray | None, inertia_rel: np.ndarray | None) -> None:
    """Body j (0 = base, 1..n links) mass *= 1 + mass_rel[j], inertia *= 1 + inertia_rel[j]."""
    bodies = [data["base"]] + list(data["link"])
    for j, body in enumerate(bodies):
        if mass_rel is not None:
            body["mass"] = float(body["mass"]) * (1.0 + float(mass_rel[j]))
        if inertia_rel is not None:
            I = _inertia_matrix(body.get("inertia", {})) * (1.0 + float(inertia_rel[j]))
            body["inertia"] = _inertia_dict(I)


def variant(robot: Robot, *, payload=None, mass_rel=None, inertia_rel=None, label: str = "") -> Robot:
    """The robot with mass errors applied, then a payload (mass, inertia, com) merged in; the
    robot itself when nothing changes. Its source is a label, its sha256 that of its text."""
    if payload is None and mass_rel is None and inertia_rel is None:
        return robot
    data = robot_data(robot)
    scale_masses(data, mass_rel, inertia_rel)
    if payload is not None:
        add_payload(data, *payload)
    text = tomlw.dumps(data, f"{robot.name} variant: {label}" if label else "")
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
