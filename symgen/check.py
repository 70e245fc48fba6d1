"""`symgen check ROBOT [--end-effector LINK ...]`: validate a robot file (TOML or URDF) and
print a summary."""
from __future__ import annotations

import math
import sys

import numpy as np

from .errors import read_input_text, reports_errors, shown
from .robot import load_robot

# Values that are valid but more likely a unit mistake (`check` warns; nothing refuses them):
# a revolute range within +-RAD_LIKE_DEG deg in a robot TOML file's [[link]] tables (radians
# where degrees are expected), a revolute range beyond +-DEG_LIKE_RAD rad in a URDF (degrees
# where radians are expected: +-170 read as 27 turns; 2 turns leave multi-turn wrists alone),
# a prismatic range or rate beyond SI_LIKE_MM (millimetres where metres are expected), a
# revolute rate beyond FAST_DEG_S deg/s (URDF: degrees per second where rad/s are expected)
RAD_LIKE_DEG = 6.3
DEG_LIKE_RAD = 4.0 * math.pi
# an end effector or joint farther than MM_LIKE_SPAN_M from the system CoM at the zero pose:
# lengths in millimetres (the largest manipulators flown span some 17 m)
MM_LIKE_SPAN_M = 100.0
SI_LIKE_MM = 10.0
FAST_DEG_S = 720.0


def zero_pose(robot) -> dict:
    """The model's fk at the zero pose (base attitude identity, theta = 0; origin at the
    system CoM)."""
    from .model import build

    return build(robot).fk(quat=np.array([1.0, 0.0, 0.0, 0.0]), theta=np.zeros(robot.n))


def span_warnings(robot, fk) -> list[tuple[str, str]]:
    """(field, why) when a joint, a link CoM or an end effector is farther than
    MM_LIKE_SPAN_M from the system CoM at the zero pose (`fk`: zero_pose's)."""
    pts = np.hstack([np.array(fk[k]).reshape(3, -1, order="F") for k in ("p", "r", "p_e")])
    far = float(np.linalg.norm(pts, axis=0).max())
    if far <= MM_LIKE_SPAN_M:
        return []
    return [("<lengths>", f"a point of the robot is {far:.6g} m from its CoM at the zero pose, beyond "
                          f"{MM_LIKE_SPAN_M:g} m: millimetres where metres are expected?")]


def summary(robot, fk=None) -> str:
    fk = zero_pose(robot) if fk is None else fk
    r0 = np.array(fk["r_0"]).ravel()
    pe = np.array(fk["p_e"]).reshape(3, robot.k, order="F")
    joints = ", ".join(f"{nm}:{k.name[0]}" for nm, k in zip(robot.joint_names, robot.joint_kinds))
    mimics = [(l, robot.links[l.mimic.master]) for l in robot.links if l.mimic is not None]
    lines = [
        f"robot      {robot.name}  ({shown(robot.source)})",
        *([f"           {robot.description}"] if str(robot.description).strip() else []),
        f"joints     n = {robot.n}  [{joints}]",
    ]
    if mimics:
        # the offset in the file's unit (deg for a revolute joint, m for a prismatic one)
        lines.append("mimic      " + ", ".join(
            f"{l.joint_name or l.name} = {l.mimic.multiplier:g} * {ml.joint_name or ml.name} "
            f"{'-' if l.mimic.offset < 0 else '+'} {abs(l.mimic.offset) * l.kind.display_scale:g} {l.kind.display_unit}"
            for l, ml in mimics))
    if len(robot.links) != robot.n or any(p != i - 1 for i, p in enumerate(robot.tree.parents)):
        lines.append(f"tree       {len(robot.links)} moving links, {len(robot.tree.children[-1])} on the base")
    lines += [
        f"mass       total {robot.total_mass:.6g} kg (base {robot.base.mass:.6g} kg)",
        "zero pose  (base attitude identity, theta = 0; origin at the system CoM)",
        f"           system CoM offset from the base CoM: {np.array2string(-r0, precision=5)} m",
    ]
    if robot.k == 1:
        lines.append(f"           end effector at {np.array2string(pe[:, 0], precision=5)} m")
    else:
        lines.append(f"           k = {robot.k} end effectors:")
        lines += [f"             {nm} at {np.array2string(pe[:, j], precision=5)} m"
                  for j, nm in enumerate(robot.end_effectors)]
    fixed = fixed_frames(robot)
    if fixed:
        # a URDF's default end effectors are its leaf bodies' link frames: a tool frame on a
        # fixed joint (tool0, a flange) is not one unless selected
        listed = ", ".join(fixed[:8]) + (f", ... ({len(fixed)} in all)" if len(fixed) > 8 else "")
        lines.append(f"frames     end effector{'s' if robot.k > 1 else ''} {', '.join(robot.end_effectors)}; links merged "
                     f"by fixed joints, end effectors only with --end-effector LINK: {listed}")
    lines += limit_lines(robot)
    lines.append(f"C runtime  {c_runtime_fit(robot)}")
    lines.append(f"sha256     {robot.sha256}")
    return "\n".join(lines)


def _independent(robot):
    return [l for l in robot.links if l.mimic is None]


def limit_lines(robot) -> list[str]:
    """Each independent joint's range and rate limit in the units of robot and scenario files
    (deg, deg/s; m, m/s), whatever the file gave (a URDF gives rad), one line per joint."""
    rows = []
    for l in _independent(robot):
        k = l.kind
        lo, hi = (k.to_display(x) for x in l.limits)
        rows.append((l.joint_name or l.name, f"[{lo:.6g}, {hi:.6g}] {k.display_unit}",
                     f"{k.to_display(l.rate_limit):.6g} {k.display_rate_unit}"))
    w0 = max(len(r[0]) for r in rows)
    w1 = max(len(r[1]) for r in rows)
    return [f"{'limits' if i == 0 else '':<11}{nm:<{w0}}  {rng:<{w1}}  rate {rate}" for i, (nm, rng, rate) in enumerate(rows)]


def unit_warnings(robot) -> list[tuple[str, str]]:
    """(field, why) of limits that are valid but look like a unit mistake."""
    from .urdf import CONTINUOUS_RANGE

    in_rad = robot.from_urdf
    out = []
    for l in _independent(robot):
        name = l.joint_name or l.name
        rng = [float(l.kind.to_display(x)) for x in l.limits]
        if l.kind.rotates and not in_rad and max(abs(x) for x in rng) <= RAD_LIKE_DEG:
            out.append((name, f"revolute range [{rng[0]:.6g}, {rng[1]:.6g}] deg within +-{RAD_LIKE_DEG:g} deg: "
                              "radians where a robot TOML file's [[link]] takes degrees?"))
        if l.kind.rotates and in_rad and max(abs(x) for x in l.limits) > DEG_LIKE_RAD \
                and tuple(l.limits) != (-CONTINUOUS_RANGE, CONTINUOUS_RANGE):   # a continuous joint's own
            out.append((name, f"revolute range [{l.limits[0]:.6g}, {l.limits[1]:.6g}] rad, beyond +-2 turns: "
                              "degrees where the URDF format takes radians?"))
        if l.kind.translates and max(abs(x) for x in l.limits) > SI_LIKE_MM:
            out.append((name, f"prismatic range {list(l.limits)} m beyond +-{SI_LIKE_MM:g} m: millimetres where "
                              "metres are expected?"))
        if l.kind.translates and l.rate_limit > SI_LIKE_MM:
            out.append((name, f"rate limit {l.rate_limit:g} m/s: millimetres per second where m/s are expected?"))
        if l.kind.rotates and l.kind.to_display(l.rate_limit) > FAST_DEG_S:
            out.append((name, f"rate limit {l.kind.to_display(l.rate_limit):.6g} deg/s, above {FAST_DEG_S:g} deg/s: "
                              "a unit mistake (robot TOML files give deg/s, URDF velocity rad/s)?"))
    return out


def fixed_frames(robot) -> list[str]:
    """A URDF robot's links merged into a body by fixed joints (not the root link), in file
    order: each is an end effector only when named (the default is every leaf body). Only a
    robot loaded from a URDF file: a TOML robot's [[arm]] URDFs are merged, and their fixed
    links are no end-effector names of the TOML robot."""
    if not str(getattr(robot, "source", "")).lower().endswith(".urdf"):
        return []
    extra = getattr(robot, "extra", None) or {}
    frames = extra.get("frames") if isinstance(extra, dict) else None
    if not frames:
        return []
    moving = {l.name for l in robot.links}
    return [f for f in frames if f not in moving and f != extra.get("urdf_root") and f not in robot.end_effectors]


def c_runtime_fit(robot) -> str:
    """Whether the C runtime can hold the robot, and the build sizes it needs (a robot
    beyond them is refused by `generate` and the C backend; the python backend plans it)."""
    from .codegen.generator import CodegenError, runtime_sizes
    from .robot import RobotError

    try:
        sizes = runtime_sizes(robot)
    except RobotError as e:
        return f"beyond it: {e.problems[0][1]}; generate and --backend c refuse it (--backend python plans it)"
    except CodegenError as e:
        return f"unknown ({e})"
    return ("fits its default sizes" if not sizes else
            "fits with " + ", ".join(f"-D{k}={v}" for k, v in sizes.items()) + " (the generated build files set them)")


def add_arguments(p):
    p.add_argument("robot", help="shipped robot name (e.g. xu2008), or path to a robot TOML or URDF file")
    p.add_argument("--end-effector", action="append", metavar="LINK", dest="end_effectors",
                   help="an end effector (URDF: a link name; TOML: an end-effector or link name); "
                        "repeat for several, in row-block order (default: the file's, or every leaf link)")


@reports_errors("symgen check")
def run(args) -> int:
    robot = load_robot(args.robot, getattr(args, "end_effectors", None))
    fk = zero_pose(robot)
    print(summary(robot, fk))
    warned = unit_warnings(robot) + span_warnings(robot, fk)
    if str(robot.source).lower().endswith(".urdf"):
        from .urdf import degree_like_rpys

        warned += [(where, f"rpy={raw!r} beyond a full turn: degrees where the URDF format takes radians?")
                   for where, raw in degree_like_rpys(read_input_text(robot.source))]
    elif robot.from_urdf:   # a TOML base with [[arm]] URDFs
        import tomllib

        warned += radian_like_mounts(tomllib.loads(read_input_text(robot.source)))
    for field, why in warned:
        print(f"symgen check: warning: {shown(robot.source)}: {field}: {why}", file=sys.stderr)
    return 0


def radian_like_mounts(data: dict) -> list[tuple[str, str]]:
    """(field, why) of each [[arm]] mount rpy (degrees in a robot TOML file) that looks like
    radians: a component that is not a whole degree but within 1e-4 of a nonzero multiple of
    pi/4 (1.5708 for 90 deg), and none beyond a full turn."""
    out = []
    arms = data.get("arm") if isinstance(data, dict) else None
    for i, arm in enumerate(arms if isinstance(arms, list) else []):
        rpy = arm.get("mount", {}).get("rpy") if isinstance(arm, dict) and isinstance(arm.get("mount"), dict) else None
        if not (isinstance(rpy, list) and rpy and all(isinstance(x, (int, float)) for x in rpy)):
            continue
        q = [x / (math.pi / 4.0) for x in rpy]
        if all(abs(x) <= 2.0 * math.pi + 1e-9 for x in rpy) and any(
                x != round(x) and round(v) != 0 and abs(v - round(v)) < 1e-4 for x, v in zip(rpy, q)):
            out.append((f"arm[{i}].mount.rpy", f"{rpy} deg: radians where a robot TOML file takes degrees "
                                                f"({[round(math.degrees(x), 6) for x in rpy]} deg?)"))
    return out
