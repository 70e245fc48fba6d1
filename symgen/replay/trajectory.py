"""What replay reads: a run log (symgen.runlog), never the planner's CSV.

`load_trajectory(source, robot=None)`: a run-log file (`runlog.npz`, or a folder holding one)
or a RunLog already in memory. The robot is the run log's: loaded from its robot_path and
checked against its robot_sha256 (`robot`: a robot file or Robot to use instead, e.g. when
the file moved; it must have the same sha256). Joint values are SI (rad, m), the base
attitude the producer's quaternions [w x y z], the EE pose its p_e / R_e.
"""
from __future__ import annotations

from pathlib import Path

from ..robot import Robot, load_robot
from ..runlog import RunLog, RunLogError, check_robot, load

Trajectory = RunLog      # what the simulator and the comparison read: t, theta, qdot, quat, p_e, R_e


def load_trajectory(source: RunLog | str | Path, robot: Robot | str | Path | None = None) -> tuple[RunLog, Robot]:
    """(run log, robot) of a run log to replay; RunLogError if it cannot be replayed."""
    if isinstance(source, RunLog):
        rl = source
        if robot is not None:
            rob = robot if isinstance(robot, Robot) else load_robot(robot)
            rob = check_robot(rl.meta, rob, rl.source, overridden=True)
        elif rl.robot is not None:
            rob = rl.robot
        else:
            raise RunLogError(rl.source, "robot", "the run log in memory carries no robot: pass robot=")
    else:
        rl = load(source, robot=robot)
        rob = rl.robot
    if len(rl.t) < 2:
        raise RunLogError(rl.source, "t", f"{len(rl.t)} row: replay needs at least two")
    return rl, rob
