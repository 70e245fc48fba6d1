"""`symgen check ROBOT [--end-effector LINK ...]`: validate a robot file (TOML or URDF) and
print a summary."""
from __future__ import annotations

import numpy as np

from .errors import reports_errors
from .robot import load_robot


def summary(robot) -> str:
    from .model import build

    m = build(robot)
    fk = m.fk(quat=np.array([1.0, 0.0, 0.0, 0.0]), theta=np.zeros(robot.n))
    r0 = np.array(fk["r_0"]).ravel()
    pe = np.array(fk["p_e"]).reshape(3, robot.k, order="F")
    joints = ", ".join(f"{nm}:{k.name[0]}" for nm, k in zip(robot.joint_names, robot.joint_kinds))
    mimics = [(l, robot.links[l.mimic.master]) for l in robot.links if l.mimic is not None]
    lines = [
        f"robot      {robot.name}  ({robot.source})",
        *([f"           {robot.description}"] if str(robot.description).strip() else []),
        f"joints     n = {robot.n}  [{joints}]",
    ]
    if mimics:
        # the offset in the file's unit (deg for a revolute joint, m for a prismatic one)
        lines.append("mimic      " + ", ".join(
            f"{l.joint_name or l.name} = {l.mimic.multiplier:g} * {ml.joint_name or ml.name} + "
            f"{l.mimic.offset * l.kind.display_scale:g} {l.kind.display_unit}" for l, ml in mimics))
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
        shown = ", ".join(fixed[:8]) + (f", ... ({len(fixed)} in all)" if len(fixed) > 8 else "")
        lines.append(f"frames     end effector{'s' if robot.k > 1 else ''} {', '.join(robot.end_effectors)}; links merged "
                     f"by fixed joints, end effectors only with --end-effector LINK: {shown}")
    lines.append(f"C runtime  {c_runtime_fit(robot)}")
    lines.append(f"sha256     {robot.sha256}")
    return "\n".join(lines)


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
    print(summary(load_robot(args.robot, getattr(args, "end_effectors", None))))
    return 0
