"""Physics replay in MuJoCo of planned (`symgen plan`) or NLP-optimised (`symgen optimize`)
joint trajectories: computed torque on the free-floating robot, the base left free.

- `replay_file(trajectory_csv, out_dir)`: replay one trajectory.csv (robot from the
  summary.json beside it, or `robot=`), write replay.csv, replay_summary.json and the
  figures, return a `ReplayResult`.
- `replay_nlp(...)`: the same for an NLP optimiser's output (same files).
- `replay_all(plans_dir, out_dir)` (symgen.replay.demo): every plan folder below a folder,
  and a table of planner-vs-physics differences.

See symgen/replay/sim.py for the physics (control law, integrator, initial state) and
symgen/replay/interp.py for the joint interpolation.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..robot import Robot
from .defaults import DEFAULT_KD, DEFAULT_KP, DEFAULT_PHYSICS_DT, INTEGRATORS  # noqa: F401
from .interp import KINDS as INTERPOLATIONS  # noqa: F401
from .trajectory import Trajectory, TrajectoryError, load_trajectory  # noqa: F401

# MuJoCo (symgen.replay.sim) and matplotlib (symgen.replay.report) are imported on first use.

REPLAY_CSV = "replay.csv"
REPLAY_SUMMARY = "replay_summary.json"


@dataclass
class ReplayResult:
    summary: dict
    series: dict = field(repr=False)      # per-sample comparison (symgen.replay.compare)
    sim: dict = field(repr=False)         # per-sample MuJoCo state (symgen.replay.sim.replay)
    trajectory: Trajectory = field(repr=False)
    robot: Robot = field(repr=False)
    written: list = field(default_factory=list)


def replay_trajectory(traj: Trajectory, robot: Robot, out_dir=None, figures: bool = True,
                      physics_dt: float = DEFAULT_PHYSICS_DT, kp: float = DEFAULT_KP, kd: float = DEFAULT_KD,
                      interpolation: str = "auto", integrator: str = "rk4",
                      producer: str | None = None) -> ReplayResult:
    """Replay a loaded trajectory; write the outputs to out_dir if given. `producer` labels
    where the trajectory came from (default: summary.json's `producer` / `backend`)."""
    from .compare import compare
    from .sim import replay
    from .trajectory import joint_scale

    sim = replay(traj, robot, physics_dt=physics_dt, kp=kp, kd=kd, interpolation=interpolation,
                 integrator=integrator)
    series, summary = compare(traj, sim, robot)
    if producer:
        summary["producer"] = producer
    res = ReplayResult(summary, series, sim, traj, robot)
    if out_dir is not None:
        from .report import write_csv, write_figures, write_summary

        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        res.written.append(write_csv(out / REPLAY_CSV, sim, series, joint_scale(robot)))
        res.written.append(write_summary(out / REPLAY_SUMMARY, summary))
        if figures:
            res.written += write_figures(out, sim, series, summary)
    return res


def replay_file(trajectory_csv, out_dir=None, robot=None, **options) -> ReplayResult:
    """Replay DIR/trajectory.csv (or DIR). `robot`: Robot, name or path; default from the
    summary.json beside the trajectory. `options`: see replay_trajectory."""
    traj, rob = load_trajectory(trajectory_csv, robot)
    return replay_trajectory(traj, rob, out_dir, **options)


def replay_nlp(trajectory_csv, out_dir=None, robot=None, **options) -> ReplayResult:
    """Replay an NLP-optimised trajectory (`symgen optimize` output: the same trajectory.csv
    columns and a summary.json). The comparison is against the optimiser's own predicted
    base attitude and EE pose in the CSV."""
    traj, rob = load_trajectory(trajectory_csv, robot)
    options.setdefault("producer", "nlp")
    return replay_trajectory(traj, rob, out_dir, **options)


def replay_all(*args, **kwargs):
    from .demo import replay_all as _replay_all

    return _replay_all(*args, **kwargs)
