"""`symgen check ROBOT`: validate a robot file and print a summary."""
from __future__ import annotations

import numpy as np

from .errors import reports_errors
from .robot import load_robot


def summary(robot) -> str:
    from .model import build

    m = build(robot)
    fk = m.fk(quat=np.array([1.0, 0.0, 0.0, 0.0]), theta=np.zeros(robot.n))
    r0 = np.array(fk["r_0"]).ravel()
    pe = np.array(fk["p_e"]).ravel()
    joints = ", ".join(f"{l.name}:{l.kind.name[0]}" for l in robot.links)
    return "\n".join([
        f"robot      {robot.name}  ({robot.source})",
        f"           {robot.description}",
        f"joints     n = {robot.n}  [{joints}]",
        f"mass       total {robot.total_mass:.6g} kg (base {robot.base.mass:.6g} kg)",
        "zero pose  (base attitude identity, theta = 0; origin at the system CoM)",
        f"           system CoM offset from the base CoM: {np.array2string(-r0, precision=5)} m",
        f"           end effector at {np.array2string(pe, precision=5)} m",
        f"sha256     {robot.sha256}",
    ])


def add_arguments(p):
    p.add_argument("robot", help="shipped robot name (e.g. xu2008) or path to a robot TOML file")


@reports_errors("symgen check")
def run(args) -> int:
    print(summary(load_robot(args.robot)))
    return 0
