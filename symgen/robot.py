"""Robot description: the TOML robot file format, its validation and the Robot data class.

A robot is a base body B0 plus a kinematic tree of bodies B1..BL, each moved by one joint
(SpaceDyn convention generalised to trees: every link names its parent P(i), the base is
the root, and each link carries the attachment vector c_i from its parent's CoM to its
joint, in the parent's frame; in a serial chain c_1 = b_0 and c_i = b_{i-1}):

    A_i = A_P C_i R(axis_i, q_i)      (revolute; prismatic: A_i = A_P C_i)
    p_i = r_P + A_P c_i               (r_base = r_0, A_base = A_0)
    r_i = p_i + A_i a_i            (prismatic: r_i = p_i + k_i q_i + A_i a_i)
    k_i = A_P C_i axis_i           (the joint axis in the inertial frame)
    end effector e on link L:  p_e = r_L + A_L d_e,  R_e = A_L C_e

q_i is the joint coordinate theta_j of link i's own column j, or for a mimic link
q_i = multiplier * theta_master + offset (no column of its own). The n independent joints
(links without mimic, in link order) are the columns of theta and J_g; the k end effectors
(default: every leaf link, at its b, rotation [end_effector].rotation) are J_g's row blocks.

The file format is documented in docs/robot-format.md. Every check runs before anything is
built; all problems found are reported together, each naming the file, the field and why.
"""
from __future__ import annotations

import dataclasses
import hashlib
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import Checker, InputFileError, did_you_mean, not_a_file, parse_toml, read_input_text, resolve_input_path, shipped_names
from . import joints
from .joints import JointKind, joint_kind, kinds_of
from .rotations import ELEMENTARY

ROBOTS_DIR = Path(__file__).parent / "robots"
ORTHONORMAL_TOL = 1e-9
UNIT_AXIS_TOL = 1e-9
ROUNDING_TOL = 8 * float(np.finfo(float).eps)   # below it an axis is unit, a matrix orthonormal
INERTIA_REL_TOL = 1e-12

TOP_KEYS = {"name", "description", "base", "link", "end_effector", "arm"}
BASE_KEYS = {"mass", "inertia", "b"}
LINK_KEYS = {"name", "joint", "axis", "rotation", "mass", "inertia", "a", "b", "limits", "rate_limit",
             "parent", "attach", "mimic", "joint_name"}
EE_KEYS = {"rotation", "link", "offset", "name"}
MIMIC_KEYS = {"master", "multiplier", "offset"}
BASE = -1              # the parent index of a link attached to the base
BASE_NAME = "base"     # how a robot file names the base (as a parent or end-effector link)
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
class Mimic:
    """A joint that follows another: q = multiplier * theta_master + offset."""

    master: int           # index (into Robot.links) of the link whose joint this one follows
    multiplier: float
    offset: float         # the kind's SI unit (rad, m)


@dataclass(frozen=True)
class Link:
    name: str
    joint: str            # a joint kind name (symgen/joints.py JOINT_TYPES)
    axis: np.ndarray      # unit joint axis in the link frame (after C_i)
    rotation: np.ndarray  # C_i, fixed rotation from the parent frame
    body: Body
    a: np.ndarray         # joint i -> CoM i, link frame
    b: np.ndarray         # CoM i -> the default attachment of its children and its default
                          # end-effector point (serial chain: joint i+1 or the end effector), link frame
    limits: tuple[float, float]  # SI: the kind's unit (rad, m)
    rate_limit: float     # the kind's rate unit (rad/s, m/s)
    parent: int | None = None        # index of the parent link, BASE (-1), or None: the previous link
    attach: np.ndarray | None = None  # parent CoM -> joint i, parent frame; None: the parent's b (base: b0)
    mimic: Mimic | None = None       # None: an independent joint (a column of theta)
    joint_name: str | None = None    # the joint's name (default: the link name)

    @property
    def kind(self) -> JointKind:
        return joint_kind(self.joint)


@dataclass(frozen=True)
class EndEffector:
    """An end-effector frame rigidly attached to a link (or the base, link = BASE)."""

    name: str
    link: int             # index into Robot.links, or BASE
    offset: np.ndarray    # link CoM -> end-effector point, link frame
    rotation: np.ndarray  # C_e: the end-effector frame in the link frame


class _Tree:
    """The resolved tree of a Robot: parent indices, attachment vectors, children, the
    joint column and multiplier/offset of each link's coordinate, and the end effectors."""

    def __init__(self, robot: "Robot"):
        links = robot.links
        L = len(links)
        self.parents, self.attach = [], []
        for i, l in enumerate(links):
            par = (i - 1 if i > 0 else BASE) if l.parent is None else int(l.parent)
            if not BASE <= par < i:
                raise ValueError(f"link {l.name!r}: parent index {par} must be the base or an earlier link")
            self.parents.append(par)
            if l.attach is not None:
                self.attach.append(np.asarray(l.attach, dtype=float))
            else:
                self.attach.append(np.asarray(robot.b0 if par == BASE else links[par].b, dtype=float))
        self.children = {i: [c for c in range(L) if self.parents[c] == i] for i in [BASE] + list(range(L))}
        self.columns = [i for i, l in enumerate(links) if l.mimic is None]
        col_of = {i: j for j, i in enumerate(self.columns)}
        self.coord = []   # per link: (column, multiplier, offset); multiplier None = independent
        for i, l in enumerate(links):
            if l.mimic is None:
                self.coord.append((col_of[i], None, 0.0))
            else:
                m = l.mimic
                if m.master not in col_of:
                    raise ValueError(f"link {l.name!r}: mimic master {m.master} is not an independent joint")
                self.coord.append((col_of[m.master], float(m.multiplier), float(m.offset)))
        self.ancestors = []  # per link: the set of links from it to the base (itself included)
        for i in range(L):
            par = self.parents[i]
            self.ancestors.append({i} | (self.ancestors[par] if par != BASE else set()))
        if robot.effectors:
            self.effectors = tuple(robot.effectors)
        else:  # every leaf link, at its b, with the file's [end_effector] rotation
            self.effectors = tuple(EndEffector(links[i].name, i, np.asarray(links[i].b, dtype=float),
                                               np.asarray(robot.ee_rotation, dtype=float))
                                   for i in range(L) if not self.children[i])
        for e in self.effectors:
            if not BASE <= e.link < L:
                raise ValueError(f"end effector {e.name!r}: link index {e.link} out of range")

    def chain(self, link: int) -> set:
        """The links whose joints move `link` (its ancestors and itself; empty for the base)."""
        return set() if link == BASE else self.ancestors[link]


def _feed(h, x, skip=()) -> None:
    """Feed value `x` (dataclasses, arrays, numbers, strings, containers) into hash `h`,
    by value and type, fields by name (Robot.content_sha256)."""
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        h.update(type(x).__name__.encode() + b"{")
        for f in dataclasses.fields(x):
            if f.name not in skip:
                h.update(f.name.encode() + b"=")
                _feed(h, getattr(x, f.name))
        h.update(b"}")
    elif isinstance(x, np.ndarray) or isinstance(x, np.generic):
        a = np.ascontiguousarray(x)
        if a.dtype.kind in "fiub":   # little-endian on every host: the hash is the machine's as well
            a = np.ascontiguousarray(a, dtype=a.dtype.newbyteorder("<"))
        h.update(f"a{a.dtype.str}{a.shape}".encode() + a.tobytes())
    elif isinstance(x, (list, tuple)):
        h.update(f"l{len(x)}(".encode())
        for v in x:
            _feed(h, v)
        h.update(b")")
    elif isinstance(x, dict):
        h.update(f"d{len(x)}(".encode())
        for k in sorted(x, key=repr):
            _feed(h, k)
            _feed(h, x[k])
        h.update(b")")
    elif isinstance(x, float):
        h.update(b"f" + x.hex().encode())
    else:   # str, int, bool, None, enums: their repr
        h.update(b"r" + repr(x).encode() + b";")


@dataclass(frozen=True)
class Robot:
    name: str
    description: str
    base: Body
    b0: np.ndarray        # base CoM -> joint 1, base frame
    links: tuple[Link, ...]
    ee_rotation: np.ndarray          # the default end effectors' rotation C_e
    source: str = "<memory>"
    sha256: str = ""
    extra: dict = field(default_factory=dict)
    effectors: tuple = ()            # EndEffector frames; () = every leaf link (see _Tree)

    def __eq__(self, other) -> bool:
        # by value (the dataclass's own == compared arrays with `==` and raised)
        return isinstance(other, Robot) and (self.source, self.sha256, self.content_sha256()) == \
            (other.source, other.sha256, other.content_sha256())

    def __hash__(self) -> int:
        return hash(self.content_sha256())

    def content_sha256(self) -> str:
        """sha256 of what the model is built from (every field but `source` and `sha256`,
        arrays by value, the end effectors as resolved): `sha256` names the robot file's
        bytes, this the Robot itself (a comment or CRLF in the file does not change it), so that a
        Robot changed in Python (dataclasses.replace, an array written into) is not taken
        for its file's (the model cache keys on it; symgen.planning.generated)."""
        h = hashlib.sha256()
        _feed(h, self, skip=("source", "sha256", "effectors"))
        # the end effectors as resolved: the file's default selection named explicitly
        # (`--end-effector B6`) is the same Robot as the default itself
        h.update(b"effectors=")
        _feed(h, self.tree.effectors)
        return h.hexdigest()

    @property
    def tree(self) -> _Tree:
        """The resolved kinematic tree (computed once per Robot)."""
        t = self.__dict__.get("_tree")
        if t is None:
            t = self.__dict__["_tree"] = _Tree(self)  # a cache: not a field, not compared
        return t

    @property
    def n(self) -> int:
        """The number of independent joints (columns of theta and J_g)."""
        return len(self.tree.columns)

    @property
    def joint_links(self) -> tuple[Link, ...]:
        """The links of the independent joints, in column order."""
        return tuple(self.links[i] for i in self.tree.columns)

    @property
    def joint_names(self) -> list[str]:
        """The independent joints' names, in the column order of theta and J_g."""
        return [l.joint_name or l.name for l in self.joint_links]

    def mimic_map(self) -> tuple[np.ndarray, np.ndarray]:
        """(G, offset): every link's joint coordinate q = G theta + offset (L x n, L; G is the
        identity and offset zero without mimic joints). The robot data's meaning, shared by
        the independent references (each computes its own kinematics from it)."""
        cols = list(self.tree.columns)
        G = np.zeros((len(self.links), len(cols)))
        offset = np.zeros(len(self.links))
        for i, l in enumerate(self.links):
            if l.mimic is None:
                G[i, cols.index(i)] = 1.0
            else:
                G[i, cols.index(l.mimic.master)] = l.mimic.multiplier
                offset[i] = l.mimic.offset
        return G, offset

    @property
    def end_effector_frames(self) -> tuple[EndEffector, ...]:
        return self.tree.effectors

    @property
    def end_effectors(self) -> list[str]:
        """The end-effector names, in the row-block order of J_g."""
        return [e.name for e in self.tree.effectors]

    @property
    def k(self) -> int:
        """The number of end effectors."""
        return len(self.tree.effectors)

    @property
    def from_urdf(self) -> bool:
        """A URDF robot, or a TOML base carrying [[arm]] URDFs (both built by symgen.urdf,
        which records the root link): its links are the URDF's, not [[link]] tables (ranges
        in rad; an end effector names a URDF link, whose frame a campaign payload is given in)."""
        return "urdf_root" in (self.extra or {})

    @property
    def chain_lengths(self) -> np.ndarray:
        """(k,): per end effector an upper bound on |p_e - r_0| over every joint value: the
        sum along its chain of |c_i| + |a_i| (+ the largest |q_i| of a prismatic joint),
        plus |d_e| (serial: |b_0| + sum |a_i| + |b_i| + prismatic travel)."""
        t, out = self.tree, []
        for e in t.effectors:
            L = 0.0
            for i in sorted(t.chain(e.link)):
                link = self.links[i]
                L += float(np.linalg.norm(t.attach[i]) + np.linalg.norm(link.a))
                if link.kind.translates:
                    L += max(abs(link.limits[0]), abs(link.limits[1]))
            out.append(L + float(np.linalg.norm(e.offset)))
        return np.array(out)

    @property
    def total_mass(self) -> float:
        return self.base.mass + sum(l.body.mass for l in self.links)

    @property
    def masses(self) -> np.ndarray:
        return np.array([self.base.mass] + [l.body.mass for l in self.links])

    @property
    def lower_limits(self) -> np.ndarray:
        return np.array([l.limits[0] for l in self.joint_links])

    @property
    def upper_limits(self) -> np.ndarray:
        return np.array([l.limits[1] for l in self.joint_links])

    @property
    def rate_limits(self) -> np.ndarray:
        return np.array([l.rate_limit for l in self.joint_links])

    @property
    def joint_kinds(self) -> tuple[JointKind, ...]:
        """The joint kinds (symgen/joints.py) of the independent joints, in column order."""
        return kinds_of(self.joint_links)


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
        # made unit to rounding (the model relies on its rotations being orthogonal); an axis
        # already unit to a few roundings is kept as written (a file round trip is exact)
        return a / nrm if abs(nrm - 1.0) > ROUNDING_TOL else a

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
            # one Newton-Schulz step to the nearest rotation: the error err <= 1e-9 becomes
            # ~err^2, below rounding (the model relies on its rotations being orthogonal); a
            # matrix already orthonormal to a few roundings is kept as written
            return m @ (3.0 * np.eye(3) - m.T @ m) / 2.0 if err > ROUNDING_TOL else m
        return self.fail(fld, f"must be a rotation string like 'Rz(90) Rx(-90)' or a 3x3 matrix, got {v!r}")


def _known_kind(joint) -> bool:
    """A joint kind symgen/joints.py defines (looked up at call time, so a kind registered
    there is accepted without touching this file)."""
    return isinstance(joint, str) and joint in joints.KINDS


# a robot name prefixes every generated C symbol and file: <name>_step, <name>_model.h, ...
ROBOT_NAME_MAX = 200


def robot_name_problem(name) -> str | None:
    """Why `name` cannot be a robot name (None: it can): a C identifier starting with a
    letter, without "__" and not ending with "_" (CasADi refuses a function name holding
    "__", and the generated <name>_step would), at most ROBOT_NAME_MAX characters (file
    names such as <name>_model.h stay within the 255 bytes file systems allow)."""
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name):
        return f"must be a C identifier (letters, digits, _; starting with a letter), got {name!r}"
    if "__" in name or name.endswith("_"):
        return f"must not hold '__' or end with '_' (the generated names <name>_step, ... would hold '__'), got {name!r}"
    if len(name) > ROBOT_NAME_MAX:
        return f"must be at most {ROBOT_NAME_MAX} characters, got {len(name)}"
    return None


def reserved_name_prefix(name: str) -> str | None:
    """The reserved prefix (RESERVED_NAME_PREFIXES) robot name `name` would clash with, or None."""
    low = name.lower() + "_"
    return next((p for p in RESERVED_NAME_PREFIXES if low.startswith(p + "_")), None)


def _parse(data: dict, source: str, sha: str) -> Robot:
    c = _Checker()
    arms = "arm" in data
    c.keys(data, TOP_KEYS, {"name", "base"} | (set() if arms else {"link"}), "")
    name = data.get("name")
    identifier = isinstance(name, str) and re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name) is not None
    if name is not None and identifier and (reserved := reserved_name_prefix(name)):
        c.fail("name", f"{name!r} would clash with the {'C runtime' if reserved == 'symgen' else 'CasADi code'}'s "
                       f"names ({reserved}.h, {reserved}_*): a robot name must not be {reserved!r} "
                       f"or start with '{reserved}_' (any case)")
    elif name is not None and (why := robot_name_problem(name)):
        c.fail("name", why)
    description = data.get("description", "")
    if not isinstance(description, str):
        c.fail("description", "must be a string")

    base, b0 = None, None
    if "base" in data and c.keys(data["base"], BASE_KEYS, BASE_KEYS - ({"b"} if arms else set()), "base") is not None:
        t = data["base"]
        mass = c.positive(t["mass"], "base.mass") if "mass" in t else None
        inertia = c.inertia(t["inertia"], "base.inertia") if "inertia" in t else None
        b0 = c.vector(t["b"], "base.b") if "b" in t else None
        if mass is not None and inertia is not None:
            base = Body(mass, inertia)

    if arms:   # a TOML base carrying URDF arms (symgen.urdf.robot_from_arms)
        for k in ("link", "end_effector"):
            if k in data:
                c.fail(k, "a robot file with [[arm]] tables describes its links and end effectors in the "
                          "arms (each arm's end_effector), not here")
        from .urdf import robot_from_arms

        # the base's problems and the arms' together (base is None only when it has one)
        return robot_from_arms(data["arm"], name, description, base, source, sha, problems=c.problems)

    links = []
    raw_links = data.get("link", [])
    if "link" in data and not isinstance(raw_links, list):
        c.fail("link", "must be an array of tables ([[link]])")
        raw_links = []
    if "link" in data and isinstance(data["link"], list) and len(raw_links) == 0:
        c.fail("link", "the arm needs at least one link (n = 0)")
    seen_names: dict[str, int] = {}
    seen_joints: dict[str, int] = {}   # joint names (joint_name, else the link's name) -> link index
    index_of: dict[str, int] = {}   # link name -> its index in `links` (parsed so far)
    raw_of: dict[str, dict] = {}
    pending: list = []              # (index, field, master name) of each mimic link, resolved after the loop
    failed: set[str] = set()        # links whose own problems are reported: a later reference to
    #                                 one is not a problem of its own (no follow-on lines)
    for i, t in enumerate(raw_links):
        w = f"link[{i}]"
        mimic_raw = t.get("mimic") if isinstance(t, dict) else None
        required = {"joint", "mass", "inertia", "a", "b"} | (set() if mimic_raw is not None else {"limits", "rate_limit"})
        if c.keys(t, LINK_KEYS, required, w) is None:
            continue
        lname = t.get("name", f"link{i + 1}")
        if not isinstance(lname, str) or not lname.strip():
            c.fail(f"{w}.name", "must be a non-empty string")
            lname = f"link{i + 1}"
        elif lname == BASE_NAME:
            c.fail(f"{w}.name", f"{BASE_NAME!r} names the base (as a parent or end-effector link); pick another name")
        elif lname in seen_names:
            c.fail(f"{w}.name", f"duplicate link name {lname!r} (also link[{seen_names[lname]}])")
        seen_names.setdefault(lname, i)
        jname = t.get("joint_name")
        if "joint_name" in t and (not isinstance(jname, str) or not jname.strip()):
            c.fail(f"{w}.joint_name", f"must be a non-empty string, got {jname!r}")
            jname = None
        elif (jname or lname) in seen_joints and (jname or seen_names[lname] == i):   # (a duplicate link: said)
            c.fail(f"{w}.joint_name" if jname else f"{w}.name",
                   f"the joint name {jname or lname!r} is also link[{seen_joints[jname or lname]}]'s (a link's "
                   "joint is named by joint_name, else by the link's name)")
        seen_joints.setdefault(jname or lname, i)
        joint = t.get("joint")
        if "joint" in t and not _known_kind(joint):
            c.fail(f"{w}.joint", f"must be one of {tuple(joints.KINDS)}, got {joint!r}")
        axis = c.axis(t.get("axis", [0.0, 0.0, 1.0]), f"{w}.axis")
        rot = c.rotation(t.get("rotation", "I"), f"{w}.rotation")
        mass = c.positive(t["mass"], f"{w}.mass") if "mass" in t else None
        inertia = c.inertia(t["inertia"], f"{w}.inertia") if "inertia" in t else None
        a = c.vector(t["a"], f"{w}.a") if "a" in t else None
        b = c.vector(t["b"], f"{w}.b") if "b" in t else None
        parent, parent_ok = None, True
        if "parent" in t:
            pn = t["parent"]
            if pn == BASE_NAME:
                parent = BASE
            elif isinstance(pn, str) and pn in index_of:
                parent = index_of[pn]
            elif isinstance(pn, str) and pn in failed:
                parent_ok = False
            else:
                parent_ok = c.fail(f"{w}.parent", f"must be {BASE_NAME!r} or the name of a link listed before this one, "
                                                  f"got {pn!r}") is not None
        attach = None
        if "attach" in t:
            attach = c.vector(t["attach"], f"{w}.attach")
            parent_ok = parent_ok and attach is not None
        mimic, mimic_ok = None, True
        if mimic_raw is not None:
            mimic_ok = False
            if c.keys(mimic_raw, MIMIC_KEYS, {"master"}, f"{w}.mimic") is not None:
                master = mimic_raw.get("master")
                mult = c.number(mimic_raw.get("multiplier", 1.0), f"{w}.mimic.multiplier")
                off = c.number(mimic_raw.get("offset", 0.0), f"{w}.mimic.offset")
                if not isinstance(master, str) or not master.strip():
                    c.fail(f"{w}.mimic.master", f"must name a link of this robot, got {master!r}")
                elif master == lname:
                    c.fail(f"{w}.mimic.master", f"{master!r} is this link: a joint cannot follow itself")
                elif mult is not None and off is not None and _known_kind(joint):
                    # resolved once every link is read (below): the master may come later (a
                    # URDF's links in its loader's order, written out by symgen.robot_toml)
                    mimic = Mimic(-1, mult, joint_kind(joint).from_display(off))
                    mimic_ok = True
            for k in ("limits", "rate_limit"):
                if k in t:
                    c.fail(f"{w}.{k}", "a mimic joint has no limits of its own (its master's apply)")
                    mimic_ok = False
        if mimic is None and mimic_raw is None:
            lim = c.vector(t["limits"], f"{w}.limits", 2) if "limits" in t else None
            if lim is not None and not lim[0] < lim[1]:
                c.fail(f"{w}.limits", f"lower limit must be below the upper limit, got {lim.tolist()}")
                lim = None
            rate = c.positive(t["rate_limit"], f"{w}.rate_limit") if "rate_limit" in t else None
        else:
            lim, rate = np.zeros(2), 1.0  # replaced by the master's below
        if any(x is None for x in (axis, rot, mass, inertia, a, b, lim, rate)) or not _known_kind(joint) \
                or not parent_ok or not mimic_ok:
            failed.add(lname)
            continue
        kind = joint_kind(joint)  # the file gives limits and rates in the kind's display units
        if mimic is not None:
            limits, rate_si = (0.0, 0.0), 0.0   # the master's, once it is known (below)
            pending.append((len(links), w, mimic_raw.get("master")))
        else:
            limits = (kind.from_display(float(lim[0])), kind.from_display(float(lim[1])))
            rate_si = kind.from_display(rate)
        index_of[lname] = len(links)
        raw_of[lname] = t
        links.append(Link(lname, joint, axis, rot, Body(mass, inertia), a, b, limits, rate_si,
                          parent=parent, attach=attach, mimic=mimic, joint_name=jname))

    for i, w, master in pending:   # every mimic's master: a link of the robot (earlier or later), no mimic
        if master in failed:
            continue   # its own problems are reported
        if master not in index_of:
            c.fail(f"{w}.mimic.master", f"must name a link of this robot, got {master!r} "
                                        f"({did_you_mean(master, index_of)}links: {', '.join(index_of)})")
            continue
        ml = links[index_of[master]]
        if ml.mimic is not None:
            c.fail(f"{w}.mimic.master", f"{master!r} is itself a mimic joint; name the joint it follows")
            continue
        m = dataclasses.replace(links[i].mimic, master=index_of[master])
        ends = sorted(m.multiplier * x + m.offset for x in ml.limits)
        links[i] = dataclasses.replace(links[i], mimic=m, limits=(ends[0], ends[1]),
                                       rate_limit=abs(m.multiplier) * ml.rate_limit)

    ee = data.get("end_effector", {})
    ee_rot = np.eye(3)
    effectors = ()
    if isinstance(ee, list):   # [[end_effector]]: several
        if not ee:
            c.fail("end_effector", "the array of end effectors is empty")
        found, names = [], set()
        for j, t in enumerate(ee):
            w = f"end_effector[{j}]"
            if c.keys(t, EE_KEYS, {"link"}, w) is None:
                continue
            e = _end_effector(c, t, w, links, index_of, data.get("base", {}), default_link=None, failed=failed)
            if e is not None and e.name in names:
                c.fail(f"{w}.name", f"duplicate end-effector name {e.name!r}")
            elif e is not None:
                names.add(e.name)
                found.append(e)
        effectors = tuple(found)
    elif "end_effector" in data and c.keys(ee, EE_KEYS, set(), "end_effector") is not None:
        if set(ee) - {"rotation"}:   # a link, offset or name: one explicit end effector
            e = _end_effector(c, ee, "end_effector", links, index_of, data.get("base", {}),
                              default_link=len(links) - 1 if links else None, failed=failed)
            effectors = (e,) if e is not None else ()
        ee_rot = c.rotation(ee.get("rotation", "I"), "end_effector.rotation")

    if c.problems:
        raise RobotError(source, c.problems)
    return Robot(name, description, base, b0, tuple(links), ee_rot, source, sha, effectors=effectors)


def _end_effector(c: _Checker, t: dict, w: str, links: list, index_of: dict, base_raw, default_link,
                  failed=frozenset()):
    """One end effector of the file (table `t` at field `w`), or None after recording why (or
    silently for a link in `failed`, whose own problems are reported)."""
    lname = t.get("link")
    if lname is None:
        idx = default_link
        if idx is None:
            return None
    elif lname == BASE_NAME:
        idx = BASE
    elif isinstance(lname, str) and lname in index_of:
        idx = index_of[lname]
    elif isinstance(lname, str) and lname in failed:
        return None
    else:
        return c.fail(f"{w}.link", f"no link named {lname!r} (links: {', '.join([BASE_NAME, *index_of])})")
    rot = c.rotation(t.get("rotation", "I"), f"{w}.rotation")
    if "offset" in t:
        off = c.vector(t["offset"], f"{w}.offset")
    elif idx == BASE:
        off = c.vector(base_raw.get("b"), f"{w}.offset") if isinstance(base_raw, dict) and "b" in base_raw else None
    else:
        off = links[idx].b
    ename = t.get("name", BASE_NAME if idx == BASE else links[idx].name)
    if not isinstance(ename, str) or not ename.strip():
        return c.fail(f"{w}.name", "must be a non-empty string")
    if rot is None or off is None:
        return None
    return EndEffector(ename, idx, np.asarray(off, dtype=float), rot)


def parse_robot_text(text: str, source: str = "<string>") -> Robot:
    data = parse_toml(text, source, RobotError)
    return _parse(data, source, hashlib.sha256(text.encode()).hexdigest())


def available_robots() -> list[str]:
    return shipped_names(ROBOTS_DIR)


def resolve_robot_path(name_or_path: str | Path) -> Path:
    return resolve_input_path(name_or_path, ROBOTS_DIR, "robot", RobotError)


def load_robot(name_or_path: str | Path = "xu2008", end_effectors=None) -> Robot:
    """Load and validate a robot by shipped name (e.g. 'xu2008'), by TOML file path or by
    URDF file path (`.urdf`: symgen.urdf). `end_effectors`: the end-effector names to use,
    in row-block order (URDF: link names, default every leaf link; TOML: the file's end
    effectors or link names, default the file's)."""
    if Path(name_or_path).suffix.lower() == ".urdf":
        from .urdf import load_urdf

        p = Path(name_or_path)
        why = not_a_file(p)
        if why == "is a folder":
            raise RobotError(str(p), [("<file>", "is a folder, not a robot file")])
        if why == "does not exist":
            raise FileNotFoundError(f"robot file {p} does not exist")
        if why is not None:
            raise RobotError(str(p), [("<file>", why)])
        return load_urdf(p, end_effectors)
    path = resolve_robot_path(name_or_path)
    robot = parse_robot_text(read_input_text(path, RobotError), str(path))
    return robot if end_effectors is None else select_end_effectors(robot, end_effectors)


def check_robot(robot) -> None:
    """A Robot made or changed in Python (dataclasses.replace) gets the checks a robot file's
    values get (_Checker: unit axes, rotations, positive masses, physical inertias, finite
    vectors, ordered limits, positive rates), since the model relies on them (a doubled axis
    gave a non-rotation R_e). TypeError for what is no Robot; RobotError naming the fields
    (link[i].axis, base.mass, ...) otherwise. symgen.model.expressions calls it."""
    if not isinstance(robot, Robot):
        raise TypeError(f"a symgen Robot is needed (symgen.load_robot(path) reads one), got {type(robot).__name__}"
                        + (f" {robot!r}" if isinstance(robot, (str, Path)) else ""))
    c = _Checker()

    def vec(v, fld):
        return c.vector([float(x) for x in np.asarray(v, dtype=float).ravel()], fld)

    def rot(m, fld):
        m = np.asarray(m, dtype=float)
        if m.shape != (3, 3):
            return c.fail(fld, f"rotation matrix must be 3 x 3, got shape {m.shape}")
        return c.rotation([[float(x) for x in r] for r in m], fld)

    def body(b, fld):
        c.positive(float(b.mass), f"{fld}.mass")
        ine = np.asarray(b.inertia, dtype=float)
        if ine.shape != (3, 3) or not np.all(np.isfinite(ine)):
            c.fail(f"{fld}.inertia", "must be a finite 3 x 3 matrix")
        else:
            c.inertia_matrix(ine, f"{fld}.inertia")

    body(robot.base, "base")
    vec(robot.b0, "base.b")
    rot(robot.ee_rotation, "end_effector.rotation")
    for i, l in enumerate(robot.links):
        w = f"link[{i}]"
        c.axis([float(x) for x in np.asarray(l.axis, dtype=float).ravel()], f"{w}.axis")
        rot(l.rotation, f"{w}.rotation")
        body(l.body, w)
        vec(l.a, f"{w}.a")
        vec(l.b, f"{w}.b")
        if l.attach is not None:
            vec(l.attach, f"{w}.attach")
        if l.mimic is not None:
            continue   # its limits and rate are its master's, mapped (a URDF's loader judges them)
        lo, hi = (float(x) for x in l.limits)
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            c.fail(f"{w}.limits", f"lower limit must be below the upper limit (both finite), got {[lo, hi]}")
        c.positive(float(l.rate_limit), f"{w}.rate_limit")
    for j, e in enumerate(robot.effectors):
        vec(e.offset, f"end_effector[{j}].offset")
        rot(e.rotation, f"end_effector[{j}].rotation")
    if c.problems:
        raise RobotError(robot.source, c.problems)


def select_end_effectors(robot: Robot, names) -> Robot:
    """`robot` with the end effectors `names` (in this order): each one of the robot's end
    effectors or a link (at its b, rotation ee_rotation). RobotError naming unknown ones."""
    import dataclasses

    if isinstance(names, str):   # one name ("tool"), not its letters
        names = [names]
    have = {e.name: e for e in robot.end_effector_frames}
    links = {l.name: i for i, l in enumerate(robot.links)}
    chosen, problems = [], []
    for nm in names:
        if nm in have:
            chosen.append(have[nm])
        elif nm in links:
            i = links[nm]
            chosen.append(EndEffector(nm, i, np.asarray(robot.links[i].b, dtype=float), np.asarray(robot.ee_rotation)))
        else:
            problems.append((f"end effector {nm!r}", f"no end effector or link named {nm!r} "
                                                     f"({did_you_mean(nm, [*have, *links])}end effectors: "
                                                     f"{', '.join(have)}; links: {', '.join(links)})"))
    if not chosen and not problems:
        problems.append(("end effector", "the list of end effectors is empty"))
    if len(set(e.name for e in chosen)) != len(chosen):
        problems.append(("end effector", "an end effector is named twice"))
    if problems:
        raise RobotError(robot.source, problems)
    return dataclasses.replace(robot, effectors=tuple(chosen))
