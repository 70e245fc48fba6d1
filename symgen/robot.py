"""Robot description: the TOML robot file format, its validation and the Robot data class.

A robot is a base body B0 plus an n-joint serial chain B1..Bn (SpaceDyn convention):

    A_i = A_{i-1} C_i R(axis_i, theta_i)      (revolute; prismatic: A_i = A_{i-1} C_i)
    p_1 = r_0 + A_0 b_0
    r_i = p_i + A_i a_i            (prismatic: r_i = p_i + k_i theta_i + A_i a_i)
    p_{i+1} = r_i + A_i b_i,       p_e = r_n + A_n b_n,   R_e = A_n C_e
    k_i = A_{i-1} C_i axis_i       (the joint axis in the inertial frame)

The file format is documented in docs/robot-format.md. Every check runs before anything is
built; all problems found are reported together, each naming the file, the field and why.
"""
from __future__ import annotations

import hashlib
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import Checker, InputFileError, parse_toml, read_input_text, resolve_input_path, shipped_names
from . import joints
from .joints import JointKind, joint_kind, kinds_of
from .rotations import ELEMENTARY

ROBOTS_DIR = Path(__file__).parent / "robots"
ORTHONORMAL_TOL = 1e-9
UNIT_AXIS_TOL = 1e-9
INERTIA_REL_TOL = 1e-12

TOP_KEYS = {"name", "description", "base", "link", "end_effector"}
BASE_KEYS = {"mass", "inertia", "b"}
LINK_KEYS = {"name", "joint", "axis", "rotation", "mass", "inertia", "a", "b", "limits", "rate_limit"}
EE_KEYS = {"rotation"}
INERTIA_KEYS = ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")
_ROT_TOKEN = re.compile(r"R([xyz])\(\s*([-+0-9.eE]+)\s*\)")
# Prefixes of names the generated C shares with others: the C runtime's headers
# (runtime_c/include/symgen*.h), functions and types (symgen_*) and macros (SYMGEN_*), and
# CasADi's generated helpers (casadi_*). A robot NAME prefixes the generated files
# (NAME_model.h, NAME_expr.h, ...), symbols (NAME_model, NAME_eval_*) and macros (NAME_N,
# ...), so NAME must not be one of these nor start with one and "_" (any case: file names
# compare without case on some systems).
RESERVED_NAME_PREFIXES = ("symgen", "casadi")


class RobotError(InputFileError):
    """A robot file is invalid. `problems` lists (field, reason) pairs."""

    kind = "robot file"


@dataclass(frozen=True)
class Body:
    """Mass properties of one rigid body; inertia about its CoM in its own frame (kg m^2)."""

    mass: float
    inertia: np.ndarray


@dataclass(frozen=True)
class Link:
    name: str
    joint: str            # a joint kind name (symgen/joints.py JOINT_TYPES)
    axis: np.ndarray      # unit joint axis in the link frame (after C_i)
    rotation: np.ndarray  # C_i, fixed rotation from the parent frame
    body: Body
    a: np.ndarray         # joint i -> CoM i, link frame
    b: np.ndarray         # CoM i -> joint i+1 (or the end effector for the last link), link frame
    limits: tuple[float, float]  # SI: the kind's unit (rad, m)
    rate_limit: float     # the kind's rate unit (rad/s, m/s)

    @property
    def kind(self) -> JointKind:
        return joint_kind(self.joint)


@dataclass(frozen=True)
class Robot:
    name: str
    description: str
    base: Body
    b0: np.ndarray        # base CoM -> joint 1, base frame
    links: tuple[Link, ...]
    ee_rotation: np.ndarray
    source: str = "<memory>"
    sha256: str = ""
    extra: dict = field(default_factory=dict)

    @property
    def n(self) -> int:
        return len(self.links)

    @property
    def total_mass(self) -> float:
        return self.base.mass + sum(l.body.mass for l in self.links)

    @property
    def masses(self) -> np.ndarray:
        return np.array([self.base.mass] + [l.body.mass for l in self.links])

    @property
    def lower_limits(self) -> np.ndarray:
        return np.array([l.limits[0] for l in self.links])

    @property
    def upper_limits(self) -> np.ndarray:
        return np.array([l.limits[1] for l in self.links])

    @property
    def rate_limits(self) -> np.ndarray:
        return np.array([l.rate_limit for l in self.links])

    @property
    def joint_kinds(self) -> tuple[JointKind, ...]:
        """The joint kinds (symgen/joints.py), in joint order."""
        return kinds_of(self.links)


# --------------------------------------------------------------------------- validation


class _Checker(Checker):
    """Collects problems while converting raw TOML values into numpy data (the number,
    vector and positive checks are symgen.errors.Checker's)."""

    def keys(self, table, allowed: set, required: set, where: str):
        if not isinstance(table, dict):
            return self.fail(where, f"must be a table, got {type(table).__name__}")
        for k in sorted(set(table) - allowed):
            self.fail(f"{where}.{k}" if where else k, "unknown field")
        for k in sorted(required - set(table)):
            self.fail(f"{where}.{k}" if where else k, "missing field")
        return table

    def inertia(self, v, fld: str):
        if not isinstance(v, dict):
            return self.fail(fld, "must be a table {ixx, iyy, izz, ixy, ixz, iyz} (kg m^2, about the CoM)")
        self.keys(v, set(INERTIA_KEYS), set(INERTIA_KEYS), fld)
        vals = {k: self.number(v[k], f"{fld}.{k}") for k in INERTIA_KEYS if k in v}
        if len(vals) != 6 or any(x is None for x in vals.values()):
            return None
        m = np.array(
            [
                [vals["ixx"], vals["ixy"], vals["ixz"]],
                [vals["ixy"], vals["iyy"], vals["iyz"]],
                [vals["ixz"], vals["iyz"], vals["izz"]],
            ]
        )
        return self.inertia_matrix(m, fld)

    def inertia_matrix(self, m: np.ndarray, fld: str):
        if not np.allclose(m, m.T, rtol=0.0, atol=INERTIA_REL_TOL * np.abs(m).max()):
            return self.fail(fld, "inertia tensor is not symmetric")
        ev = np.linalg.eigvalsh(m)
        if ev[0] <= 0:
            return self.fail(fld, f"inertia tensor is not positive definite (principal moments {ev.tolist()})")
        tol = INERTIA_REL_TOL * ev[2]  # MuJoCo rejects violations from ~5e-10 relative
        if ev[0] + ev[1] < ev[2] - tol:
            return self.fail(
                fld,
                "principal moments violate the triangle inequality "
                f"I1 + I2 >= I3 ({ev[0]:.6g} + {ev[1]:.6g} < {ev[2]:.6g}): no rigid body has this inertia",
            )
        return m

    def axis(self, v, fld: str):
        a = self.vector(v, fld)
        if a is None:
            return None
        nrm = float(np.linalg.norm(a))
        if nrm == 0.0:
            return self.fail(fld, "joint axis has zero length")
        if abs(nrm - 1.0) > UNIT_AXIS_TOL:
            return self.fail(fld, f"joint axis must be a unit vector, its norm is {nrm:.12g}")
        return a

    def rotation(self, v, fld: str):
        """A rotation: a string of elementary rotations 'Rz(90) Rx(-90)' (deg, multiplied left
        to right; 'I' or '' for identity) or a 3x3 matrix given as a list of rows."""
        if isinstance(v, str):
            text = v.strip()
            if text in ("", "I"):
                return np.eye(3)
            pos, m = 0, np.eye(3)
            for tok in _ROT_TOKEN.finditer(text):
                if text[pos:tok.start()].strip():
                    break
                try:
                    ang = float(tok.group(2))
                except ValueError:
                    return self.fail(fld, f"bad angle {tok.group(2)!r} in {v!r}")
                if not math.isfinite(ang):
                    return self.fail(fld, f"angle must be finite in {v!r}")
                m = m @ ELEMENTARY[tok.group(1)](math.radians(ang))
                pos = tok.end()
            if text[pos:].strip() or pos == 0:
                return self.fail(fld, f"cannot read rotation {v!r}: expected e.g. 'Rz(90) Rx(-90)' or 'I'")
            return m
        if isinstance(v, list):
            if len(v) != 3:
                return self.fail(fld, f"rotation matrix must have 3 rows, got {len(v)}")
            rows = [self.vector(r, f"{fld}[{i}]") for i, r in enumerate(v)]
            if any(r is None for r in rows):
                return None
            m = np.array(rows)
            err = float(np.abs(m.T @ m - np.eye(3)).max())
            if err > ORTHONORMAL_TOL:
                return self.fail(fld, f"rotation matrix is not orthonormal (max |R^T R - I| = {err:.3g})")
            if np.linalg.det(m) < 0:
                return self.fail(fld, "rotation matrix has determinant -1 (a reflection)")
            return m
        return self.fail(fld, f"must be a rotation string like 'Rz(90) Rx(-90)' or a 3x3 matrix, got {v!r}")


def _known_kind(joint) -> bool:
    """A joint kind symgen/joints.py defines (looked up at call time, so a kind registered
    there is accepted without touching this file)."""
    return isinstance(joint, str) and joint in joints.KINDS


def reserved_name_prefix(name: str) -> str | None:
    """The reserved prefix (RESERVED_NAME_PREFIXES) robot name `name` would clash with, or None."""
    low = name.lower() + "_"
    return next((p for p in RESERVED_NAME_PREFIXES if low.startswith(p + "_")), None)


def _parse(data: dict, source: str, sha: str) -> Robot:
    c = _Checker()
    c.keys(data, TOP_KEYS, {"name", "base", "link"}, "")
    name = data.get("name")
    if name is not None and (not isinstance(name, str) or not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name)):
        c.fail("name", f"must be a C identifier (letters, digits, _; starting with a letter), got {name!r}")
    elif name is not None and (reserved := reserved_name_prefix(name)):
        c.fail("name", f"{name!r} would clash with the {'C runtime' if reserved == 'symgen' else 'CasADi code'}'s "
                       f"names ({reserved}.h, {reserved}_*): a robot name must not be {reserved!r} "
                       f"or start with '{reserved}_' (any case)")
    description = data.get("description", "")
    if not isinstance(description, str):
        c.fail("description", "must be a string")

    base, b0 = None, None
    if "base" in data and c.keys(data["base"], BASE_KEYS, BASE_KEYS, "base") is not None:
        t = data["base"]
        mass = c.positive(t["mass"], "base.mass") if "mass" in t else None
        inertia = c.inertia(t["inertia"], "base.inertia") if "inertia" in t else None
        b0 = c.vector(t["b"], "base.b") if "b" in t else None
        if mass is not None and inertia is not None:
            base = Body(mass, inertia)

    links = []
    raw_links = data.get("link", [])
    if "link" in data and not isinstance(raw_links, list):
        c.fail("link", "must be an array of tables ([[link]])")
        raw_links = []
    if "link" in data and isinstance(data["link"], list) and len(raw_links) == 0:
        c.fail("link", "the arm needs at least one link (n = 0)")
    seen_names: dict[str, int] = {}
    for i, t in enumerate(raw_links):
        w = f"link[{i}]"
        if c.keys(t, LINK_KEYS, {"joint", "mass", "inertia", "a", "b", "limits", "rate_limit"}, w) is None:
            continue
        lname = t.get("name", f"link{i + 1}")
        if not isinstance(lname, str) or not lname.strip():
            c.fail(f"{w}.name", "must be a non-empty string")
            lname = f"link{i + 1}"
        elif lname in seen_names:
            c.fail(f"{w}.name", f"duplicate link name {lname!r} (also link[{seen_names[lname]}])")
        seen_names.setdefault(lname, i)
        joint = t.get("joint")
        if "joint" in t and not _known_kind(joint):
            c.fail(f"{w}.joint", f"must be one of {tuple(joints.KINDS)}, got {joint!r}")
        axis = c.axis(t.get("axis", [0.0, 0.0, 1.0]), f"{w}.axis")
        rot = c.rotation(t.get("rotation", "I"), f"{w}.rotation")
        mass = c.positive(t["mass"], f"{w}.mass") if "mass" in t else None
        inertia = c.inertia(t["inertia"], f"{w}.inertia") if "inertia" in t else None
        a = c.vector(t["a"], f"{w}.a") if "a" in t else None
        b = c.vector(t["b"], f"{w}.b") if "b" in t else None
        lim = c.vector(t["limits"], f"{w}.limits", 2) if "limits" in t else None
        if lim is not None and not lim[0] < lim[1]:
            c.fail(f"{w}.limits", f"lower limit must be below the upper limit, got {lim.tolist()}")
            lim = None
        rate = c.positive(t["rate_limit"], f"{w}.rate_limit") if "rate_limit" in t else None
        if any(x is None for x in (axis, rot, mass, inertia, a, b, lim, rate)) or not _known_kind(joint):
            continue
        kind = joint_kind(joint)  # the file gives limits and rates in the kind's display units
        links.append(
            Link(lname, joint, axis, rot, Body(mass, inertia), a, b,
                 (kind.from_display(float(lim[0])), kind.from_display(float(lim[1]))), kind.from_display(rate))
        )

    ee = data.get("end_effector", {})
    ee_rot = np.eye(3)
    if "end_effector" in data and c.keys(ee, EE_KEYS, set(), "end_effector") is not None:
        ee_rot = c.rotation(ee.get("rotation", "I"), "end_effector.rotation")

    if c.problems:
        raise RobotError(source, c.problems)
    return Robot(name, description, base, b0, tuple(links), ee_rot, source, sha)


def parse_robot_text(text: str, source: str = "<string>") -> Robot:
    data = parse_toml(text, source, RobotError)
    return _parse(data, source, hashlib.sha256(text.encode()).hexdigest())


def available_robots() -> list[str]:
    return shipped_names(ROBOTS_DIR)


def resolve_robot_path(name_or_path: str | Path) -> Path:
    return resolve_input_path(name_or_path, ROBOTS_DIR, "robot", RobotError)


def load_robot(name_or_path: str | Path = "xu2008") -> Robot:
    """Load and validate a robot by shipped name (e.g. 'xu2008') or by TOML file path."""
    path = resolve_robot_path(name_or_path)
    return parse_robot_text(read_input_text(path, RobotError), str(path))
