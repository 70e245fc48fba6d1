"""URDF input: a URDF robot (read with yourdfpy, no meshes loaded) as a symgen Robot.

- The root link is the free-floating base; the base attitude (`quat`) is the root link
  frame's, the base CoM its merged CoM.
- revolute and continuous joints are revolute, prismatic ones prismatic; each moves one body.
- A fixed joint merges its child link into the parent's body exactly: masses add, the CoM
  is the mass-weighted mean, the inertias (each rotated from its <inertial> frame into the
  body frame) add about the common CoM by the parallel-axis theorem (an <inertial> of mass
  0 adds its inertia only). Every merged link
  keeps its name as a frame that can be an end effector.
- A mimic joint (q = multiplier * q_master + offset) moves its body but has no column of its
  own: its master's column absorbs it (symgen.robot.Mimic).
- floating and planar joints inside the tree are refused with a clear error; a massless root
  link whose only joint is floating (a "world" link marking the floating base) is dropped,
  its child being the base.
- Origins (xyz, rpy), arbitrary axes (normalised), rotated <inertial> frames, position limits
  and velocity limits are read. A continuous joint has no position limits: it gets the
  bookkeeping range +-CONTINUOUS_RANGE rad; a joint without a velocity limit gets
  DEFAULT_RATE_LIMIT.
- End effectors: each a URDF link name (a moving link or one merged into a body); the point
  is the link frame origin and the orientation the link frame (the URDF convention). The
  default is every leaf body (a body no other body hangs from), at its link frame.

Internal frames (symgen.robot): a body's frame is its URDF link frame (the frame of the link
its joint moves); a = the merged CoM in that frame, b = -a (so a body's default end effector
is its link frame origin); the attachment of a child joint is its origin's position (in the
parent body's frame) minus the parent's CoM, and C_i the origin's rotation.

Every problem is reported as one `FILE: ELEMENT: REASON` line (a RobotError), before any
Robot is built.
"""
from __future__ import annotations

import hashlib
import io
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import MAX_MAGNITUDE, did_you_mean, not_a_file, read_input_text, shown
from .joints import PRISMATIC, REVOLUTE
from .robot import BASE, BASE_NAME, Body, EndEffector, Link, Mimic, Robot, RobotError, _Checker, ROBOT_NAME_MAX, reserved_name_prefix

CONTINUOUS_RANGE = 20 * math.pi      # rad: +-3600 deg, as the xu2008 wrist roll's bookkeeping range
DEFAULT_RATE_LIMIT = 1.0             # rad/s or m/s, for a joint whose <limit> gives no velocity
PSD_TOL = 1e-12                      # relative: an <inertial>'s smallest principal moment >= -tol * largest
MOVING = {"revolute": REVOLUTE, "continuous": REVOLUTE, "prismatic": PRISMATIC}
UNSUPPORTED = {"floating", "planar"}


@dataclass
class UJoint:
    """One URDF joint as read (SI units, origin a 4x4 transform parent link -> joint frame)."""

    name: str
    type: str
    parent: str | None
    child: str | None
    origin: np.ndarray
    axis: np.ndarray
    lower: float | None = None
    upper: float | None = None
    velocity: float | None = None
    mimic: tuple | None = None      # (master joint name, multiplier, offset)


@dataclass
class UInertial:
    mass: float
    origin: np.ndarray              # 4x4: link frame -> inertial frame
    inertia: np.ndarray             # 3x3 about the CoM, inertial frame axes


@dataclass
class UModel:
    """A URDF robot as plain data: link name -> inertial (or None), joints in file order."""

    name: str
    links: dict
    joints: list
    where: dict = field(default_factory=dict)   # link / joint name -> where it came from (arms)


def _el(kind: str, name: str, sub: str = "") -> str:
    return f'<{kind} name="{name}">' + (f"<{sub}>" if sub else "")


def _sub_el(kind: str, name: str, el, sub) -> str:
    """The element `sub` inside <kind name=...> `el`, by its path (one level of nesting:
    <joint name="j"><origin>, <link name="l"><inertial><origin>)."""
    parent = sub.getparent()
    return _el(kind, name) + (f"<{parent.tag}>" if parent is not el else "") + f"<{sub.tag}>"


def _tf(m) -> np.ndarray:
    return np.eye(4) if m is None else np.asarray(m, dtype=float)


# the numeric attributes symgen reads, per element tag (relative to <link> / <joint>):
# attribute -> the number of values (1: a scalar)
_NUMERIC = {
    "origin": {"xyz": 3, "rpy": 3}, "axis": {"xyz": 3}, "mass": {"value": 1},
    "inertia": {k: 1 for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")},
    "limit": {"lower": 1, "upper": 1, "velocity": 1, "effort": 1}, "mimic": {"multiplier": 1, "offset": 1},
}

# attributes the URDF format requires (urdfdom refuses a file without them; yourdfpy would
# read a missing mass as 0 and a missing moment as 1)
_REQUIRED = {"mass": ("value",), "inertia": ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}


def degree_like_rpys(text: str) -> list[tuple[str, str]]:
    """(element, rpy) of every <origin> of a well-formed URDF text whose rpy has a component
    beyond a full turn (2 pi rad): degrees where the URDF format takes radians, most likely
    (`symgen check` warns of them; they are valid)."""
    from lxml import etree

    try:
        root = etree.fromstring(text.encode(), parser=etree.XMLParser(remove_blank_text=True))
    except etree.XMLSyntaxError:
        return []
    out = []
    for kind in ("link", "joint"):
        for el in root.findall(kind):
            for origin in el.iter("origin"):
                raw = origin.get("rpy")
                try:
                    values = [float(w) for w in (raw or "").split()]
                except ValueError:
                    continue
                if any(math.isfinite(v) and abs(v) > 2.0 * math.pi + 1e-9 for v in values):
                    out.append((_sub_el(kind, el.get("name") or "?", el, origin), raw))
    return out


def _attribute_problems(root) -> list[tuple[str, str]]:
    """(element, why) for every <link> / <joint> without a name, every numeric attribute of
    theirs (origin, axis, inertial, limit, mimic) that is not the right count of numbers, and
    every required attribute (_REQUIRED) that is missing."""
    out = []
    for kind in ("link", "joint"):
        for el in root.findall(kind):
            name = el.get("name")
            if not name:
                out.append((f"<{kind}>", "has no name attribute"))
                continue
            for sub in el.iter():
                spec = _NUMERIC.get(sub.tag)
                if spec is None or sub is el:
                    continue
                where = _sub_el(kind, name, el, sub)
                missing = [a for a in _REQUIRED.get(sub.tag, ()) if sub.get(a) is None]
                if missing:
                    out.append((where, f"{', '.join(missing)} missing (the URDF format requires "
                                       f"{'it' if len(missing) == 1 else 'them'})"))
                for attr, count in spec.items():
                    raw = sub.get(attr)
                    if raw is None:
                        continue
                    words = raw.split()
                    try:
                        values = [float(w) for w in words]
                    except ValueError:
                        out.append((where, f"{attr}={raw!r}: not {'a number' if count == 1 else f'{count} numbers'}"))
                        continue
                    if len(words) != count:
                        out.append((where, f"{attr}={raw!r}: {'a number' if count == 1 else f'{count} numbers'} "
                                           f"expected, got {len(words)}"))
                    elif any(abs(x) > MAX_MAGNITUDE for x in values if math.isfinite(x)):
                        out.append((where, f"{attr}={raw!r}: beyond +-{MAX_MAGNITUDE:g} (a larger value "
                                           "overflows the model's products of lengths and masses)"))
    return out


def read_urdf_text(text: str, source: str) -> UModel:
    """The URDF text of file `source` as a UModel; RobotError when it is not well-formed XML,
    not a <robot>, or yourdfpy cannot read it."""
    from lxml import etree

    from . import interrupts
    with interrupts.remembered(raise_inside=False):   # trimesh's import catches BaseException
        import yourdfpy

    try:
        root = etree.fromstring(text.encode(), parser=etree.XMLParser(remove_blank_text=True))
    except etree.XMLSyntaxError as e:
        raise RobotError(source, [("<xml>", f"not well-formed XML: {e}")]) from None
    if root.tag != "robot":
        raise RobotError(source, [(f"<{root.tag}>", "the root element must be <robot>")])
    attribute_problems = _attribute_problems(root)
    if attribute_problems:   # named by element before yourdfpy's own messages, which name none
        raise RobotError(source, attribute_problems)
    try:  # strict parse done: yourdfpy reads the same text (no scene graph, no meshes); an
        # infinite rpy warns in its cos (the matrix's NaN is reported below, once)
        with np.errstate(all="ignore"):
            u = yourdfpy.URDF.load(io.BytesIO(text.encode()), build_scene_graph=False, load_meshes=False,
                                   build_collision_scene_graph=False, load_collision_meshes=False)
    except Exception as e:  # noqa: BLE001 - yourdfpy raises ValueError, KeyError, its URDFError...
        raise RobotError(source, [("<robot>", f"yourdfpy cannot read it: {type(e).__name__}: {e}")]) from None
    r = u.robot
    links = {}
    problems = []
    for l in r.links:
        if l.name in links:
            problems.append((_el("link", l.name), "duplicate link name"))
        ine = l.inertial
        links[l.name] = None if ine is None else UInertial(
            float(ine.mass if ine.mass is not None else 0.0), _tf(ine.origin),
            np.zeros((3, 3)) if ine.inertia is None else np.asarray(ine.inertia, dtype=float))
    joints, seen = [], set()
    for j in r.joints:
        if j.name in seen:
            problems.append((_el("joint", j.name), "duplicate joint name"))
        seen.add(j.name)
        lim = j.limit
        mim = None if j.mimic is None else (j.mimic.joint, float(1.0 if j.mimic.multiplier is None else j.mimic.multiplier),
                                            float(0.0 if j.mimic.offset is None else j.mimic.offset))
        origin = _tf(j.origin)
        if not np.all(np.isfinite(origin)):
            problems.append((_el("joint", j.name, "origin"), "xyz and rpy must be finite numbers"))
        axis = np.array([1.0, 0.0, 0.0]) if j.axis is None else np.asarray(j.axis, dtype=float).reshape(-1)
        if axis.shape != (3,):
            problems.append((_el("joint", j.name, "axis"), f"xyz must be 3 numbers, got {axis.size}"))
        joints.append(UJoint(j.name, j.type, j.parent, j.child, origin, axis,
                             None if lim is None or lim.lower is None else float(lim.lower),
                             None if lim is None or lim.upper is None else float(lim.upper),
                             None if lim is None or lim.velocity is None else float(lim.velocity), mim))
    if problems:
        raise RobotError(source, problems)
    return UModel(r.name or "robot", links, joints)


def _mimic_limits(moving: list, links: list, c, el) -> list:
    """A mimic joint's own <limit> narrows its master's column (the planner limits the
    columns only): the master's range is cut to where q = multiplier q_m + offset stays in
    the mimic's own [lower, upper], and its rate limit to the mimic's velocity / |multiplier|.
    Every mimic link's range and rate then follow the master's final ones. Mimic limits that
    no master position meets (the PR2 gripper's, written without the multiplier's sign) are
    left out: the master's range stands."""
    import dataclasses

    links = list(links)
    for i, j in enumerate(moving):
        mm = links[i].mimic
        if mm is None:
            continue
        master = links[mm.master]
        (lo, hi), rate = master.limits, master.rate_limit
        if j.type != "continuous" and j.lower is not None and j.upper is not None:
            if not (math.isfinite(j.lower) and math.isfinite(j.upper) and j.lower < j.upper):
                c.fail(el("joint", j.name) + "<limit>", f"lower limit must be below the upper limit, got "
                                                        f"[{j.lower!r}, {j.upper!r}]")
                continue
            a, b = sorted(((j.lower - mm.offset) / mm.multiplier, (j.upper - mm.offset) / mm.multiplier))
            if max(lo, a) < min(hi, b):
                lo, hi = max(lo, a), min(hi, b)
            # else: limits no master position meets (published URDFs have them, e.g. the PR2
            # gripper's mimic joints, written without the multiplier's sign): not a range,
            # the master's stands
        if j.velocity is not None and j.velocity != 0 and math.isfinite(j.velocity) and j.velocity > 0:
            rate = min(rate, j.velocity / abs(mm.multiplier))
        links[mm.master] = dataclasses.replace(master, limits=(float(lo), float(hi)), rate_limit=float(rate))
    for i, lk in enumerate(links):   # each mimic's own range and rate from its master's final ones
        if lk.mimic is not None:
            m = links[lk.mimic.master]
            ends = sorted(lk.mimic.multiplier * x + lk.mimic.offset for x in m.limits)
            links[i] = dataclasses.replace(lk, limits=(float(ends[0]), float(ends[1])),
                                           rate_limit=float(abs(lk.mimic.multiplier) * m.rate_limit))
    return links


def _rot_to_4(R, t) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = t
    return T


def rpy_matrix(rpy) -> np.ndarray:
    """URDF's fixed-axis roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = (float(x) for x in rpy)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def c_identifier(name: str) -> str:
    """`name` as a robot name (a C identifier starting with a letter, not reserved)."""
    s = re.sub(r"[^A-Za-z0-9_]", "_", name) or "robot"
    if not s[0].isalpha() or reserved_name_prefix(s):
        s = "r_" + s
    # runs of '_' as one, none at the end, at most ROBOT_NAME_MAX characters (robot_name_problem)
    s = re.sub(r"_+", "_", s)[:ROBOT_NAME_MAX].rstrip("_")
    return s or "robot"


def drop_floating_root(um: UModel) -> UModel:
    """`um` without a massless root link ("world") whose only joint is a floating one: that
    joint's child is the free-floating base then (the URDF way of marking a floating base)."""
    children = {j.child for j in um.joints}
    roots = [ln for ln in um.links if ln not in children]
    if len(roots) != 1:
        return um
    root = roots[0]
    out = [j for j in um.joints if j.parent == root]
    ine = um.links[root]
    if len(out) == 1 and out[0].type == "floating" and (ine is None or ine.mass == 0):
        links = {k: v for k, v in um.links.items() if k != root}
        return UModel(um.name, links, [j for j in um.joints if j is not out[0]], um.where)
    return um


def structure(um: UModel, source: str, el=None) -> tuple[str, list, dict]:
    """(root link, links in depth-first order, link -> the joint whose child it is) of URDF
    model `um`; RobotError for unknown or unsupported joint types, links that do not exist,
    a link with two parents, no root or two roots, and joint cycles."""
    el = el or _el
    c = _Checker()
    links, joints = um.links, um.joints
    child_of: dict[str, UJoint] = {}
    for j in joints:
        w = el("joint", j.name)
        if j.type == "floating" and j.parent in links and all(k.child != j.parent for k in joints):
            # from the root: dropped with its link only when that link marks the floating base
            # (drop_floating_root); this one has mass or other joints
            ine = links[j.parent]
            others = sum(k.parent == j.parent for k in joints) - 1
            why = " and ".join(x for x in ("it has mass" if ine is not None and ine.mass != 0 else "",
                                           f"it has {others} other joint{'s' if others > 1 else ''}" if others else "")
                               if x)
            c.fail(w, f"a floating joint from root link {j.parent!r} is dropped with that link only when it is "
                      f"massless and this is its only joint, but {why}: the base floats by itself in symgen, so "
                      f"remove the link, or make the base the root")
        elif j.type in UNSUPPORTED:
            c.fail(w, f"{j.type} joints are not supported inside the tree: only the root link floats "
                      "(revolute, continuous, prismatic and fixed joints are)")
        elif j.type not in MOVING and j.type != "fixed":
            c.fail(w, f"unknown joint type {j.type!r} (known: revolute, continuous, prismatic, fixed)")
        for role, ln in (("parent", j.parent), ("child", j.child)):
            if not ln:
                c.fail(w, f"has no <{role} link=...>")
            elif ln not in links:
                c.fail(w, f"{role} link {ln!r} does not exist")
        if j.child not in links:
            continue
        if j.child in child_of:
            c.fail(el("link", j.child), f"is the child of two joints ({child_of[j.child].name!r} and {j.name!r}): "
                                         "a joint cycle or a link with two parents")
        elif j.child:
            child_of[j.child] = j
    if c.problems:   # roots and cycles only mean something once every joint names known links
        raise RobotError(source, c.problems)
    roots = [ln for ln in links if ln not in child_of]
    if not links:
        c.fail("<robot>", "has no <link>")
    elif not roots:
        c.fail("<robot>", "no root link: every link is a joint's child (a joint cycle)")
    elif len(roots) > 1:
        c.fail("<robot>", f"two roots: links {', '.join(repr(r) for r in roots)} are no joint's child "
                          "(a robot has one root link, the free-floating base)")
    if c.problems:
        raise RobotError(source, c.problems)
    root = roots[0]
    kids: dict[str, list[UJoint]] = {ln: [] for ln in links}
    for j in joints:
        kids[j.parent].append(j)
    order, stack = [], [root]     # depth-first preorder, children in file order
    while stack:
        ln = stack.pop()
        order.append(ln)
        stack.extend(j.child for j in reversed(kids[ln]))
    unreached = [ln for ln in links if ln not in set(order)]
    if unreached:
        raise RobotError(source, [(el("joint", child_of[unreached[0]].name),
                                   f"joint cycle: links {', '.join(repr(x) for x in unreached)} are not reachable "
                                   f"from the root link {root!r}")])

    return root, order, child_of


def build_robot(um: UModel, source: str, sha: str, end_effectors=None, name: str | None = None,
                description: str | None = None) -> Robot:
    """The Robot of URDF model `um` (see the module docstring); RobotError listing every problem."""
    c = _Checker()
    links, joints = um.links, um.joints

    def el(kind: str, nm: str, sub: str = "") -> str:
        """The element, prefixed by the file it came from when um merges several (arms)."""
        where = um.where.get(nm)
        return f"{where}: {_el(kind, nm, sub)}" if where else _el(kind, nm, sub)

    root, order, child_of = structure(um, source, el)
    # ---- inertials: finite, mass >= 0, inertia symmetric positive semi-definite
    for ln, ine in links.items():
        if ine is None:
            continue
        w = el("link", ln, "inertial")
        if not (math.isfinite(ine.mass) and np.all(np.isfinite(ine.inertia)) and np.all(np.isfinite(ine.origin))):
            c.fail(w, "mass, origin and inertia must be finite")
            continue
        if ine.mass < 0:
            c.fail(w, f"mass must be >= 0, got {ine.mass!r}")
        ev = np.linalg.eigvalsh(0.5 * (ine.inertia + ine.inertia.T))
        if ev[0] < -PSD_TOL * max(float(np.abs(ev).max()), 1e-300):
            c.fail(w, f"inertia is not positive semi-definite (principal moments {ev.tolist()})")

    if c.problems:   # merged bodies only mean something once every inertial is valid
        raise RobotError(source, c.problems)

    # ---- bodies: the base (the root and links fixed to it) and one per moving joint
    body_of: dict[str, tuple[int, np.ndarray]] = {root: (BASE, np.eye(4))}   # link -> (body, T body->link)
    moving: list[UJoint] = []
    parent_T: list[tuple[int, np.ndarray]] = []    # per moving body: (parent body, T parent body -> joint)
    for ln in order[1:]:
        j = child_of[ln]
        pb, T_pl = body_of[j.parent]
        T_pj = T_pl @ j.origin
        if j.type == "fixed" or j.type not in MOVING:
            body_of[ln] = (pb, T_pj)
        else:
            body_of[ln] = (len(moving), np.eye(4))
            moving.append(j)
            parent_T.append((pb, T_pj))
    jindex = {j.name: i for i, j in enumerate(moving)}

    pieces: dict[int, list] = {b: [] for b in [BASE] + list(range(len(moving)))}
    for ln, ine in links.items():
        # a massless <inertial> with a rotational inertia (a rotor, a flywheel written as
        # mass 0) still adds that inertia: no mass, so no CoM shift and no parallel-axis term
        if ine is not None and (ine.mass > 0 or np.any(ine.inertia != 0)) and ln in body_of:
            b, T = body_of[ln]
            Ti = T @ ine.origin
            R = Ti[:3, :3]
            pieces[b].append((ine.mass, Ti[:3, 3], R @ ine.inertia @ R.T, ln))
    bodies: dict[int, tuple] = {}
    for b, ps in pieces.items():
        head = root if b == BASE else moving[b].child
        merged = [p[3] for p in ps if p[3] != head]
        w = el("link", head, "inertial") + (f" (with the fixed links {', '.join(merged)})" if merged else "")
        M = sum(p[0] for p in ps)
        if M <= 0:
            c.fail(el("link", head), "the root link (the free-floating base) has no mass: no <inertial> with "
                   "mass > 0 on it or on the links fixed to it" if b == BASE else
                   f"is moved by joint {moving[b].name!r} but has no <inertial> with mass > 0 "
                   "(nor does any link fixed to it)")
            continue
        com = sum(p[0] * p[1] for p in ps) / M
        inertia = sum(p[2] + p[0] * ((p[1] - com) @ (p[1] - com) * np.eye(3) - np.outer(p[1] - com, p[1] - com))
                      for p in ps)
        inertia = 0.5 * (inertia + inertia.T)
        if c.inertia_matrix(inertia, w) is not None:
            bodies[b] = (M, com, inertia)

    # ---- joints: axis, limits, mimic
    out_links = []
    for i, j in enumerate(moving):
        w = el("joint", j.name)
        kind = MOVING[j.type]
        nrm = float(np.linalg.norm(j.axis)) if np.all(np.isfinite(j.axis)) else float("nan")
        if not nrm > 0:
            c.fail(w + "<axis>", f"axis must be a finite non-zero vector, got {j.axis.tolist()}")
            continue
        axis = j.axis / nrm
        mimic = None
        if j.mimic is not None:
            master, mult, off = j.mimic
            mw = w + "<mimic>"
            mj = next((x for x in joints if x.name == master), None)
            if mj is None:
                c.fail(mw, f"master joint {master!r} does not exist")
            elif mj.mimic is not None:
                c.fail(mw, f"master joint {master!r} is itself a mimic joint")
            elif master not in jindex:
                c.fail(mw, f"master joint {master!r} is a {mj.type} joint, not a moving one")
            elif not (math.isfinite(mult) and math.isfinite(off)) or mult == 0:
                c.fail(mw, f"multiplier must be finite and non-zero and offset finite, got {mult!r}, {off!r}")
            else:
                mimic = Mimic(jindex[master], mult, off)
            if mimic is None:
                continue
        if j.type == "continuous":
            lo, hi = -CONTINUOUS_RANGE, CONTINUOUS_RANGE
        else:
            lo, hi = j.lower, j.upper
            if mimic is None and (lo is None or hi is None):
                c.fail(w + "<limit>", f"a {j.type} joint needs <limit lower=... upper=...>")
                continue
            if mimic is None and not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                c.fail(w + "<limit>", f"lower limit must be below the upper limit, got [{lo!r}, {hi!r}]")
                continue
        rate = DEFAULT_RATE_LIMIT if j.velocity is None or j.velocity == 0 else j.velocity
        if not (math.isfinite(rate) and rate > 0):
            c.fail(w + "<limit>", f"velocity must be > 0, got {j.velocity!r}")
            continue
        pb, T_pj = parent_T[i]
        if i not in bodies or pb not in bodies:
            continue
        M, com, inertia = bodies[i]
        attach = T_pj[:3, 3] - bodies[pb][1]
        if mimic is not None:
            ml = moving[mimic.master]
            mlo, mhi = ((-CONTINUOUS_RANGE, CONTINUOUS_RANGE) if ml.type == "continuous" else (ml.lower, ml.upper))
            if mlo is None or mhi is None:
                continue   # reported at the master
            ends = sorted(mult * x + off for x in (mlo, mhi))
            lo, hi = ends
            mrate = DEFAULT_RATE_LIMIT if ml.velocity is None or ml.velocity == 0 else ml.velocity
            rate = abs(mult) * mrate
        out_links.append(Link(j.child, kind.name, axis, T_pj[:3, :3].copy(), Body(M, inertia), com, -com,
                              (float(lo), float(hi)), float(rate), parent=pb, attach=attach, mimic=mimic,
                              joint_name=j.name))
    if BASE not in bodies and not c.problems:
        c.fail(el("link", root), "the base inertia is invalid")
    if not c.problems:
        out_links = _mimic_limits(moving, out_links, c, el)

    # ---- end effectors
    leaves = [i for i in range(len(moving)) if not any(p[0] == i for p in parent_T)]
    if isinstance(end_effectors, str):   # one name ("tool"), not its letters
        end_effectors = [end_effectors]
    names = list(end_effectors) if end_effectors else [moving[i].child for i in leaves]
    if not names:
        c.fail("<robot>", "no moving joint: nothing to plan for (the tree has only fixed joints)")
    ees, seen = [], set()
    for ename in names:
        if ename not in body_of:
            ends = [ln for ln in body_of if not any(j.parent == ln for j in joints)]   # tool frames included
            sample = ", ".join(repr(ln) for ln in ends[:6])
            c.fail(f"end effector {ename!r}", f"no link named {ename!r} in the URDF ({did_you_mean(ename, body_of)}"
                                              f"links without children: {sample}{', ...' if len(ends) > 6 else ''}; "
                                              "any link can be one)")
            continue
        if ename in seen:
            c.fail(f"end effector {ename!r}", "named twice")
            continue
        seen.add(ename)
        b, T = body_of[ename]
        if b in bodies:
            ees.append(EndEffector(ename, b, T[:3, 3] - bodies[b][1], T[:3, :3].copy()))
    if c.problems:
        raise RobotError(source, c.problems)
    M0, c0, I0 = bodies[BASE]
    robot_name = name or c_identifier(um.name)
    return Robot(robot_name, description if description is not None else f"URDF robot {um.name!r} ({Path(source).name})",
                 Body(M0, I0), -c0, tuple(out_links), np.eye(3), source, sha,
                 extra={"urdf_root": root, "frames": list(body_of)}, effectors=tuple(ees))


def load_urdf(path, end_effectors=None) -> Robot:
    """The Robot of the URDF file `path` (root link = free-floating base); `end_effectors`:
    URDF link names (default: every leaf body)."""
    path = Path(path)
    text = read_input_text(path, RobotError)
    um = drop_floating_root(read_urdf_text(text, str(path)))
    return build_robot(um, str(path), hashlib.sha256(text.encode()).hexdigest(), end_effectors)


ARM_KEYS = {"urdf", "mount", "end_effector", "prefix", "lock"}
MOUNT_KEYS = {"xyz", "rpy"}


def _joint_motion(j: UJoint, q: float) -> np.ndarray:
    """The 4x4 motion of moving joint j at coordinate q (about / along its unit axis)."""
    a = j.axis / np.linalg.norm(j.axis)
    if MOVING[j.type].translates:
        return _rot_to_4(np.eye(3), a * q)
    K = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return _rot_to_4(np.eye(3) + math.sin(q) * K + (1.0 - math.cos(q)) * (K @ K), np.zeros(3))


def _locked(um: UModel, lock: set) -> UModel:
    """`um` with the joints `lock` (held at 0) and the mimic joints following them (held at
    their offset) made fixed."""
    if not lock:
        return um
    joints = []
    for j in um.joints:
        q = 0.0 if j.name in lock else (j.mimic[2] if j.mimic is not None and j.mimic[0] in lock else None)
        if q is None:
            joints.append(j)
        else:
            joints.append(UJoint(j.name, "fixed", j.parent, j.child, j.origin @ _joint_motion(j, q), j.axis))
    return UModel(um.name, um.links, joints, um.where)


class ArmsError(RobotError):
    """The problems of a TOML base with [[arm]] URDFs and of those URDF files themselves
    (`others`, each a RobotError naming its URDF), reported together: a broken arm URDF hid
    the [base] table's and the other arms' problems (an audit)."""

    def __init__(self, source: str, problems, others):
        self.own, self.others = list(problems), list(others)
        super().__init__(source, self.own + [p for e in self.others for p in e.problems])

    def lines(self) -> list[str]:
        return [f"{shown(self.source)}: {fld}: {why}" for fld, why in self.own] + \
            [line for e in self.others for line in e.lines()]


def robot_from_arms(arms, name: str, description: str, base: Body | None, source: str, sha: str,
                    problems=()) -> Robot:
    """A TOML base (`base`: mass, inertia about its CoM, base frame) carrying URDF arms: each
    arm table {urdf, mount = {xyz (m), rpy (deg)}, end_effector (a link name or a list),
    prefix} mounts its URDF's root link at `mount` in the base CoM frame through a fixed
    joint (so the root link and the links fixed to it merge into the base body). `prefix`
    is put before every link and joint name of the arm (needed when two arms share names).
    `lock`: joint names of the arm held at q = 0 (e.g. gripper fingers): each becomes a fixed
    joint, and so does a mimic joint following a locked one (at q = its offset).
    Paths are relative to the TOML file's folder. RobotError for every problem (a URDF's own
    problems name the URDF file). The robot's sha256 covers the TOML text (`sha`) and every
    arm's URDF text, in arm order: an edited arm URDF is another robot (a stale generated
    folder or cache entry is refused, a run log's robot no longer matches). `problems`: those
    the TOML file's other tables have (`base` is None when [base] has one), reported together
    with the arms'."""
    c = _Checker()
    c.problems.extend(problems)
    arm_sha = []
    if not isinstance(arms, list) or not arms:
        raise RobotError(source, [*c.problems, ("arm", "must be a non-empty array of tables ([[arm]])")])
    links = {} if base is None else {"base": UInertial(base.mass, np.eye(4), np.asarray(base.inertia, dtype=float))}
    joints, where, ees = [], {}, []
    others: list[RobotError] = []   # the arms' URDF files' own errors
    owner = {("link", "base"): "the base"}   # (link | joint, name) -> who has it
    for i, t in enumerate(arms):
        w = f"arm[{i}]"
        before = len(c.problems)   # this arm's own problems stop its assembly, not the next arm's
        if c.keys(t, ARM_KEYS, {"urdf", "mount", "end_effector"}, w) is None:
            continue
        rel = t.get("urdf")
        prefix = t.get("prefix", "")
        if not isinstance(prefix, str):
            c.fail(f"{w}.prefix", f"must be a string, got {prefix!r}")
            continue
        if not isinstance(rel, str) or not rel:
            c.fail(f"{w}.urdf", f"must be a path to a URDF file, got {rel!r}")
            continue
        path = Path(rel) if Path(rel).is_absolute() else Path(source).parent / rel
        why = not_a_file(path)
        if why is not None:
            c.fail(f"{w}.urdf", f"URDF file {path} {why} (paths are relative to the robot file)")
            continue
        try:   # its errors name the URDF: kept, and reported with the TOML file's own
            arm_text = read_input_text(path, RobotError)
            arm_sha.append(hashlib.sha256(arm_text.encode()).hexdigest())
            um = drop_floating_root(read_urdf_text(arm_text, str(path)))
            root, _, _ = structure(um, str(path))
        except RobotError as e:
            others.append(e)
            continue
        mount = t.get("mount")
        T = None
        if mount is not None and c.keys(mount, MOUNT_KEYS, set(), f"{w}.mount") is not None:   # missing: said
            xyz = c.vector(mount.get("xyz", [0.0, 0.0, 0.0]), f"{w}.mount.xyz")
            rpy = c.vector(mount.get("rpy", [0.0, 0.0, 0.0]), f"{w}.mount.rpy")
            if xyz is not None and rpy is not None:
                T = _rot_to_4(rpy_matrix(np.radians(rpy)), xyz)
        eo = t.get("end_effector")
        enames = [eo] if isinstance(eo, str) else eo
        if eo is None:
            enames = []   # the missing field is reported with the table's keys
        elif not (isinstance(enames, list) and enames and all(isinstance(x, str) for x in enames)):
            c.fail(f"{w}.end_effector", f"must be a link name of the arm or a list of them, got {eo!r}")
            enames = []
        for e in enames:
            if e not in um.links:
                c.fail(f"{w}.end_effector", f"no link named {e!r} in {path} ({did_you_mean(e, um.links)}"
                                            "any of its links can be one)")
        lock = t.get("lock", [])
        if not (isinstance(lock, list) and all(isinstance(x, str) for x in lock)):
            c.fail(f"{w}.lock", f"must be a list of joint names, got {lock!r}")
            lock = []
        by_name = {j.name: j for j in um.joints}
        for n, x in enumerate(lock):
            if x not in by_name or by_name[x].type not in MOVING:
                c.fail(f"{w}.lock", f"{x!r} is not a revolute, continuous or prismatic joint of {path}")
            elif x in lock[:n]:
                c.fail(f"{w}.lock", f"{x!r} is listed twice (a typo for another joint?)")
        if T is None or len(c.problems) > before:
            continue
        um = _locked(um, set(lock))
        # the fixed joint that mounts the arm: "mount", unless the arm's URDF has a joint of
        # that name (links and joints are separate name spaces, as in URDF: a root link
        # named "mount" is fine)
        mount_joint = "mount"   # (and not another arm's mount joint: symgen's name, never a clash)
        while mount_joint in {j.name for j in um.joints} or ("joint", prefix + mount_joint) in owner:
            mount_joint += "_"
        clashes = {}   # the arm that already has the name -> this arm's names it has too
        for kind, names in (("link", list(um.links)), ("joint", [j.name for j in um.joints] + [mount_joint])):
            for nm in names:
                full = prefix + nm
                if (kind, full) in owner:
                    clashes.setdefault(owner[(kind, full)], []).append(f"{kind} {full!r}")
                owner[(kind, full)] = f"arm[{i}] ({path.name})"
                where[full] = f"{w} {path}"
        for other, names in clashes.items():   # one line per pair of arms
            shown = ", ".join(names[:3]) + (f" and {len(names) - 3} more" if len(names) > 3 else "")
            count = "1 name" if len(names) == 1 else f"{len(names)} link and joint names"
            if other == "the base":   # one arm alone can meet it: ROS-Industrial's frame link "base"
                c.fail(f"{w}.prefix", f"{shown} of {path.name} (with prefix {prefix!r}) is the name of the base's own "
                                      f"link ({BASE_NAME!r}): give this arm {'another' if prefix else 'a'} prefix "
                                      f"(e.g. prefix = \"arm{i}_\")")
                continue
            c.fail(f"{w}.prefix", f"{count} of {path.name} with prefix {prefix!r} {'is' if len(names) == 1 else 'are'} "
                                  f"also in {other} ({shown}): give the arms different prefixes")
        for ln, ine in um.links.items():
            links[prefix + ln] = ine
        joints.append(UJoint(prefix + mount_joint, "fixed", "base", prefix + root, T, np.array([1.0, 0.0, 0.0])))
        for j in um.joints:
            mim = None if j.mimic is None else (prefix + j.mimic[0], j.mimic[1], j.mimic[2])
            joints.append(UJoint(prefix + j.name, j.type, prefix + j.parent, prefix + j.child, j.origin, j.axis,
                                 j.lower, j.upper, j.velocity, mim))
        ees += [prefix + e for e in enames if e in um.links]
    if others:
        raise ArmsError(source, c.problems, others)
    if c.problems:
        raise RobotError(source, c.problems)
    sha = hashlib.sha256("\0".join([sha, *arm_sha]).encode()).hexdigest()
    return build_robot(UModel(name, links, joints, where), source, sha, ees, name=name, description=description)
